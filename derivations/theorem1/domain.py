"""The law is defined and finite on R x R^3 as the backends evaluate it: its singular sets, found and checked.

Every other claim reads the SymPy law, which SymPy simplifies as it is built: ``(x^2 + y^2)/(x^2 + y^2)``
is 1 there, while the NumPy law that the simulator runs is 0/0 = NaN on the line ``x_e = y_e = 0``. This
claim reads the law AS WRITTEN (the SymPy law built under ``sympy.evaluate(False)``, so nothing cancels) and
collects its domain conditions, each with the branch conditions of the ``where`` it sits in:

- a denominator (a power with a negative exponent) must not vanish (be > 0 for a fractional exponent);
- the argument of a square root (a fractional power) must be >= 0, of a logarithm > 0, of ``asin``/``acos``
  in [-1, 1], of ``atanh`` in (-1, 1), of ``acosh`` >= 1; ``tan`` needs ``cos(arg) != 0``.

Each condition is proved (SymPy's signs with the root symbols of :mod:`derivations.engine.forms`, the
references over R, a bound ``|arg| <= 1`` walked over the expression, or the condition of the branch it sits
in), or searched: the equilibrium and the axes always, the points where the quantity vanishes (solved
symbolically for each variable with the others at dyadic anchors, so that the double NumPy evaluates is the
exact zero, and its neighbours to 3 ulps), and a grid of far states and references for the inequalities.
A candidate inside R and the declared hypotheses is a counterexample only when the NumPy law or the CasADi
law is not finite there (both values are reported). The NumPy law is also evaluated on the whole grid and on a
grid of far errors (up to 1e20; ``|theta_e|`` past 1420 rad, where an exponential of ``theta_e / 2`` overflows):
a non-finite value there is a counterexample the same way. So are the points where an ``exp``, ``cosh`` or ``sinh``
of the law overflows (its argument solved for at the double's edges, as the zeros above): a law finite on the
reals may be ``inf / inf`` in floating point (``(e^{2z} - 1) / (e^{2z} + 1)`` for ``tanh z``). Overflow is searched
for, never proved absent (a power overflows only past errors of 1e154, which are not searched).
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from toolkit.controllers.hypotheses import OMEGA_REF, V_REF
from toolkit.model.ops import CASADI, NUMPY, SYMPY

from ..engine.claim import FAILS, HOLDS, NUMERIC, SKIPPED, Claim, Stopwatch
from ..engine.forms import SYM, canonical, exact
from ..engine.regions import Region, fast_sign, state_grid
from .signature import extra_symbols, law_call

__all__ = ["claim_domain", "domain_conditions", "written_law"]

_KINDS = {
    "nonzero": "a denominator must not vanish",
    "positive": "must be > 0 (a logarithm, or a root in a denominator)",
    "nonnegative": "must be >= 0 (a square root)",
    "unit": "must be in [-1, 1] (asin, acos)",
    "open unit": "must be in (-1, 1) (atanh)",
    "at least one": "must be >= 1 (acosh)",
}


def written_law(controller):
    """``(v, omega)`` as written: the SymPy law built under ``sympy.evaluate(False)`` (nothing cancels).

    Falls back to the evaluated law when the code cannot be run unevaluated (the conditions of its
    denominators, square roots and logarithms are then those SymPy keeps).
    """
    args = (*SYM.errors, *SYM.refs)
    extra = extra_symbols(controller)
    try:
        with sp.evaluate(False):
            out = law_call(controller, *args, ops=SYMPY, **extra)
        return tuple(sp.sympify(e) for e in out), True
    except Exception:  # the code needs evaluated arithmetic: read the evaluated law
        return tuple(sp.sympify(e) for e in law_call(controller, *args, ops=SYMPY, **extra)), False


def _walk(e, path, out):
    """Collect ``(kind, quantity, path)``: the domain conditions of ``e``, with the branch conditions on the way."""
    if not isinstance(e, sp.Basic) or e.is_Atom:
        return
    if isinstance(e, sp.Piecewise):
        before = []
        for expr, cond in e.args:
            _walk(cond, path + tuple(before), out)
            _walk(expr, path + tuple(before) + ((cond, True),), out)
            before.append((cond, False))
        return
    if e.is_Pow:
        b, x = e.args
        if x.is_number and x.is_negative:
            out.append(("nonzero" if x.is_integer else "positive", b, path))
        elif x.is_number and not x.is_integer:
            out.append(("nonnegative", b, path))
    elif isinstance(e, sp.log):
        out.append(("positive", e.args[0], path))
    elif isinstance(e, (sp.asin, sp.acos)):
        out.append(("unit", e.args[0], path))
    elif isinstance(e, sp.atanh):
        out.append(("open unit", e.args[0], path))
    elif isinstance(e, sp.acosh):
        out.append(("at least one", e.args[0], path))
    elif isinstance(e, (sp.tan, sp.sec)):
        out.append(("nonzero", sp.cos(e.args[0], evaluate=False), path))
    elif isinstance(e, (sp.cot, sp.csc)):
        out.append(("nonzero", sp.sin(e.args[0], evaluate=False), path))
    for a in e.args:
        _walk(a, path, out)


def domain_conditions(exprs):
    """``[(kind, quantity, path)]`` of the expressions as written (duplicates removed); see the module docstring."""
    out = []
    for e in exprs:
        _walk(e, (), out)
    seen, uniq = set(), []
    for kind, q, path in out:
        key = (kind, sp.srepr(q), tuple((sp.srepr(c), s) for c, s in path))
        if key not in seen:
            seen.add(key)
            uniq.append((kind, q, path))
    return uniq


def _evaluated(e):
    """The quantity with its floats exact, then evaluated (``|v|/0.1`` is divided by that double exactly)."""
    e = exact(sp.sympify(e))
    try:
        return e.doit()
    except Exception:  # leave it as written
        return e


def _guarded(kind, q, path) -> bool:
    """The condition of an enclosing branch implies the domain condition (``where(g > 0, 1/g, ...)``)."""
    q = _evaluated(q)
    if q == 0:
        return False
    for cond, holds in path:
        c = _evaluated(cond if holds else sp.Not(cond))
        rels = c.args if isinstance(c, sp.And) else (c,)
        for r in rels:
            if not isinstance(r, sp.core.relational.Relational) or isinstance(r, sp.Eq):
                continue
            G = sp.expand(r.lhs - r.rhs)  # r: G > 0, G >= 0, G < 0, G <= 0 or G != 0
            strict = isinstance(r, (sp.StrictGreaterThan, sp.StrictLessThan, sp.Unequality))
            sign = 1 if isinstance(r, (sp.StrictGreaterThan, sp.GreaterThan)) else -1
            ratio = sp.cancel(q / G) if G != 0 else None
            if ratio is not None and ratio.is_number and ratio != 0:
                if kind == "nonzero" and strict:
                    return True
                if isinstance(r, sp.Unequality):
                    continue
                if kind in ("positive", "nonnegative") and (ratio * sign) > 0 and (strict or kind == "nonnegative"):
                    return True
            if kind == "nonzero" and strict:
                # c |h| > 0, c h^2 > 0 or |h| != 0: h does not vanish
                coeff, rest = G.as_coeff_Mul()
                inner = None
                if isinstance(rest, sp.Abs):
                    inner = rest.args[0]
                elif rest.is_Pow and rest.exp.is_even:
                    inner = rest.base
                if inner is not None and coeff != 0:
                    ratio = sp.cancel(q / inner)
                    if ratio.is_number and ratio != 0:
                        return True
    return False


def _prove(kind, q, path, region) -> bool:
    """The domain condition proved on R x R^3 (and every t >= 0, every reference acceleration)."""
    if _guarded(kind, q, path):
        return True
    if isinstance(q, sp.Piecewise):  # each branch under its own condition (and the earlier ones false)
        before = []
        for expr, cond in q.args:
            if not _prove(kind, expr, path + tuple(before) + ((cond, True),), region):
                return False
            before.append((cond, False))
        return True
    g = _evaluated(q)
    if kind in ("unit", "open unit"):
        from .bounds import abs_bound

        B = abs_bound(g)
        if B.free_symbols - {V_REF, OMEGA_REF}:
            return False
        strict = kind == "open unit"
        status, _, _ = region.decide(1 - B, strict=strict)
        if status == "proved":
            return True
        # |tanh| < 1 strictly: asin(tanh z) and atanh(tanh z / c) with c >= 1
        return False
    if kind == "at least one":
        g = g - 1
        kind = "nonnegative"
    c = canonical(g)
    refs_only = not (g.free_symbols - {V_REF, OMEGA_REF})
    if kind == "nonzero":
        if c.is_number:
            return bool(c != 0)
        if fast_sign(c, "is_positive") is True or fast_sign(c, "is_negative") is True:
            return True
        if not refs_only:
            return False
        return region.decide(g, strict=True)[0] == "proved" or region.decide(-g, strict=True)[0] == "proved"
    strict = kind == "positive"
    if c.is_number:
        return bool(c > 0) if strict else bool(c >= 0)
    if fast_sign(c, "is_positive" if strict else "is_nonnegative") is True:
        return True
    return refs_only and region.decide(g, strict=strict)[0] == "proved"


def _dyadic(x: float, bits: int = 6) -> float:
    """``x`` rounded to ``bits`` significant bits: a double whose small multiples are exact."""
    if x == 0:
        return 0.0
    m, e = math.frexp(x)
    return math.ldexp(round(m * 2**bits), e - bits)


def _anchors(vm, wm):
    """Values of each variable at which the others are held while one is solved for (dyadic, inside R)."""
    refs_v = sorted(
        {0.0, *(s * _dyadic(vm * f, b) for f in (0.5, 0.75, 0.9, 0.95, 0.99) for b in (3, 6) for s in (1, -1))}
    )
    refs_w = sorted(
        {0.0, *(s * _dyadic(wm * f, b) for f in (0.5, 0.75, 0.9, 0.95, 0.99) for b in (3, 6) for s in (1, -1))}
    )
    refs_v = [v for v in refs_v if abs(v) < vm]
    refs_w = [w for w in refs_w if abs(w) < wm]
    states = [0.0, 1.0, -1.0, 0.5]
    return states, refs_v, refs_w


class _Evaluator:
    """The NumPy and CasADi laws at points ``(x_e, y_e, theta_e, v_ref, omega_ref, *extra)``."""

    def __init__(self, controller, extra):
        self.controller, self.extra = controller, extra
        self._ca = None

    def numpy(self, pts):
        pts = np.asarray(pts, dtype=float)
        kw = {name: pts[:, 5 + i] for i, name in enumerate(self.extra)}
        with np.errstate(all="ignore"):
            try:
                out = law_call(self.controller, *(pts[:, i] for i in range(5)), ops=NUMPY, **kw)
                v, w = (np.broadcast_to(np.asarray(a, dtype=float), (len(pts),)) for a in out)
            except (ZeroDivisionError, FloatingPointError, ValueError, OverflowError):
                v = w = np.full(len(pts), np.nan)
        return v, w

    def casadi(self, pt):
        import casadi as ca

        if self._ca is None:
            e = ca.SX.sym("e", 5 + len(self.extra))
            kw = {name: e[5 + i] for i, name in enumerate(self.extra)}
            v, w = law_call(self.controller, *(e[i] for i in range(5)), ops=CASADI, **kw)
            self._ca = ca.Function("law", [e], [v, w])
        out = self._ca(np.asarray(pt, dtype=float))
        return float(out[0]), float(out[1])


def _inside(pt, region, extra) -> bool:
    v, w = pt[3], pt[4]
    if not (abs(v) < float(region.v_max) and abs(w) < float(region.omega_max)):
        return False
    if "t" in extra and pt[5 + extra.index("t")] < 0:
        return False
    return all(bool(h.holds_at(v, w)) for h in region.domain)


def _candidates(kind, q, region, extra, syms):
    """Points where the domain condition of ``q`` may fail: zeros solved per variable, and a grid (inequalities)."""
    vm, wm = float(region.v_max), float(region.omega_max)
    states, refs_v, refs_w = _anchors(vm, wm)
    g = _evaluated(q)
    if kind == "at least one":
        g = g - 1
    free = [s for s in syms if s in g.free_symbols]
    out = []
    base = {s: 0.0 for s in syms}
    anchor_sets = []
    for k in range(4):
        pt = dict(base)
        for s_ in syms:
            if s_ is V_REF:
                pt[s_] = refs_v[(k * 3 + 1) % len(refs_v)]
            elif s_ is OMEGA_REF:
                pt[s_] = refs_w[(k * 5 + 2) % len(refs_w)]
            else:
                pt[s_] = states[k % len(states)] if k else 0.0
        anchor_sets.append(pt)
    for pt in ({s: 0.0 for s in syms}, *({**{s: 0.0 for s in syms}, V_REF: v} for v in refs_v)):
        anchor_sets.append(pt)
    targets = [g] if kind in ("nonzero", "positive", "nonnegative") else [g - 1, g + 1]
    for var in free:
        for pt in anchor_sets[:10]:
            for tgt in targets:
                e = tgt.xreplace({s: sp.Rational(pt[s]) for s in syms if s is not var})
                if not e.has(var):
                    continue
                try:
                    sols = sp.solveset(sp.Eq(e, 0), var, sp.S.Reals)
                except Exception:  # noqa: BLE001 - SymPy cannot solve it: the grid below
                    continue
                if not isinstance(sols, sp.FiniteSet) or len(sols) > 8:
                    continue
                for s0 in sols:
                    try:
                        x0 = float(s0)
                    except (TypeError, ValueError):
                        continue
                    for k in range(-3, 4):
                        x1 = x0
                        for _ in range(abs(k)):
                            x1 = float(np.nextafter(x1, np.inf if k > 0 else -np.inf))
                        out.append(tuple(pt[s] if s is not var else x1 for s in syms))
    if kind != "nonzero" and free:
        # a grid of far states and of references: where the inequality fails in floating point
        X, Y, TH = state_grid()
        u = np.array([0.0, 0.3, -0.3, 0.9, -0.9, 0.99, -0.99])
        cols = {SYM.x_e: X, SYM.y_e: Y, SYM.theta_e: TH}
        try:
            f = sp.lambdify(list(syms), g, ["scipy", "numpy"])
        except Exception:  # noqa: BLE001 - not printable: only the solved zeros
            f = None
        if f is not None:
            for a in u:
                for b in u:
                    args = [cols.get(s, None) for s in syms]
                    n = X.size
                    vals = []
                    for s_, col in zip(syms, args):
                        if col is not None:
                            vals.append(col)
                        elif s_ is V_REF:
                            vals.append(np.full(n, a * vm))
                        elif s_ is OMEGA_REF:
                            vals.append(np.full(n, b * wm))
                        else:
                            vals.append(np.zeros(n))
                    with np.errstate(all="ignore"):
                        try:
                            r = np.broadcast_to(np.asarray(f(*vals), dtype=float), (n,))
                        except Exception:  # noqa: BLE001
                            continue
                    bad = {
                        "positive": r <= 0,
                        "nonnegative": r < 0,
                        "unit": np.abs(r) > 1,
                        "open unit": np.abs(r) >= 1,
                        "at least one": r < 0,
                    }[kind]
                    for i in np.flatnonzero(bad)[:3]:
                        out.append(tuple(float(v[i]) for v in vals))
    return out


#: Arguments at and past which exp overflows to inf (710, 800) or underflows to 0 (-746, -800) in double precision.
_EXP_EDGES = (710.0, 800.0, -746.0, -800.0)
#: The same for cosh and sinh (both signs overflow).
_HYP_EDGES = (711.0, -711.0, 800.0, -800.0)
#: Far values of each error in the finiteness grid [m, m, rad]: an exponential of theta_e / 2 overflows past
#: |theta_e| = 1420, a power of x_e past |x_e|^p = 1.8e308.
_FAR = (0.0, 1.0, -1.0, 1e3, -1e3, 3e3, -3e3, 1e6, -1e6, 1e20, -1e20)


def _overflow_sites(exprs):
    """``[(argument, edges)]``: each exp, cosh and sinh of the law with the arguments it overflows (underflows) at.

    A power overflows only past ``|base| = 1e154`` (a square), errors no robot has; an exponential of ``c theta_e``
    or ``c_x x_e`` overflows at arguments of 710, which an unwrapped heading error or a gain of 20 1/m reach.
    """
    out, seen = [], set()
    for e in exprs:
        for f in sp.preorder_traversal(e):
            arg, edges = None, ()
            if isinstance(f, sp.exp) or (f.is_Pow and f.base == sp.E):
                arg, edges = (f.args[0] if isinstance(f, sp.exp) else f.exp), _EXP_EDGES
            elif isinstance(f, (sp.cosh, sp.sinh)):
                arg, edges = f.args[0], _HYP_EDGES
            if arg is not None and arg.free_symbols and sp.srepr(arg) not in seen:
                seen.add(sp.srepr(arg))
                out.append((arg, edges))
    return out[:8]


def _far_grid():
    """``(x_e, y_e, theta_e)`` arrays of the far values :data:`_FAR` (every combination)."""
    X, Y, TH = np.meshgrid(_FAR, _FAR, _FAR, indexing="ij")
    return X.ravel(), Y.ravel(), TH.ravel()


def claim_domain(controller, subject: str, domain=()) -> Claim:
    """The law, as NumPy and CasADi evaluate it, is defined and finite at every point of R x R^3.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``).
    subject : str
        The name the claim's id starts with.
    domain : tuple of Hypothesis
        The law's declared hypotheses on the references (a counterexample must satisfy them).

    Returns
    -------
    Claim
        Id ``"<subject>/domain"``; verdict ``holds`` (every condition proved), ``fails`` (a point of R x R^3
        inside the hypotheses where NumPy or CasADi gives NaN or inf; both values reported), ``checked
        numerically`` (a condition neither proved nor broken at any candidate), or ``not applicable`` (symbolic
        limits: the numeric instances run the same code).
    """
    cid = f"{subject}/domain"
    try:
        float(controller.v_max), float(controller.omega_max)
    except TypeError:
        return Claim(
            id=cid,
            equation="(13)",
            subject=subject,
            title="The law is defined and finite on R x R^3",
            statement="",
            verdict=SKIPPED,
            note="symbolic parameters: the singular sets are searched on the numeric subjects (a numeric "
            "instance runs the same code)",
        )
    extra = extra_symbols(controller)
    syms = [*SYM.errors, *SYM.refs, *extra.values()]
    with Stopwatch() as w:
        region = Region(controller.v_max, controller.omega_max, domain)
        exprs, as_written = written_law(controller)
        conds = domain_conditions(exprs)
        ev = _Evaluator(controller, list(extra))
        rows, unproved, cex = [], [], None
        for kind, q, path in conds:
            if not (q.free_symbols & set(syms)) and not q.is_number:
                continue
            ok = _prove(kind, q, path, region)
            rows.append((kind, q, ok))
            if not ok:
                unproved.append((kind, q, path))
        # candidates: the equilibrium and the axes always, then the solved zeros and grids of the unproved
        vm, wm = float(region.v_max), float(region.omega_max)
        _, refs_v, refs_w = _anchors(vm, wm)
        pts = []
        n_extra = len(extra)
        for v in (0.0, refs_v[len(refs_v) // 2 + 1] if len(refs_v) > 1 else 0.0, refs_v[0]):
            for wr in (0.0, refs_w[-1]):
                for p in ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)):
                    pts.append((*map(float, p), v, wr, *([0.0] * n_extra)))
        for kind, q, _path in unproved:
            pts += _candidates(kind, q, region, extra, syms)
        for arg, edges in _overflow_sites(exprs):  # where an exponential or a power overflows: is the law finite?
            for c in edges:
                pts += _candidates("nonzero", arg - sp.Float(c), region, extra, syms)
        pts = [p for p in dict.fromkeys(pts) if _inside(p, region, list(extra))]
        if pts:
            vn, wn = ev.numpy(pts)
            bad = np.flatnonzero(~(np.isfinite(vn) & np.isfinite(wn)))
            if bad.size:
                i = int(bad[0])
                cex = _report(pts[i], vn[i], wn[i], ev, syms, exprs, conds)
        if cex is None:
            # the NumPy law on the grid of far states at a few references (an overflow is a singular value too)
            X, Y, TH = (np.concatenate(ab) for ab in zip(state_grid(), _far_grid()))
            for v in (0.0, refs_v[-1] if refs_v else 0.0):
                for wr in (0.0, refs_w[0] if refs_w else 0.0):
                    grid = np.column_stack(
                        [X, Y, TH, np.full(X.size, v), np.full(X.size, wr)] + [np.zeros(X.size)] * n_extra
                    )
                    if not _inside(tuple(grid[0]), region, list(extra)):
                        continue
                    vn, wn = ev.numpy(grid)
                    bad = np.flatnonzero(~(np.isfinite(vn) & np.isfinite(wn)))
                    if bad.size:
                        i = int(bad[0])
                        cex = _report(tuple(grid[i]), vn[i], wn[i], ev, syms, exprs, conds)
                        break
                if cex is not None:
                    break
    steps = [f"{q_txt(q)} {_KINDS[k]}: {'proved' if ok else 'not proved'}" for k, q, ok in rows]
    if cex is not None:
        verdict = FAILS
    elif unproved:
        verdict = NUMERIC
    else:
        verdict = HOLDS
    note = (
        f"The law as written{'' if as_written else ' (evaluated: the code needs evaluated arithmetic)'} has "
        f"{len(rows)} domain condition(s) (denominators, roots, logarithms, inverse trigonometric arguments). "
        + (
            "The NumPy or CasADi law is not finite at a point of R x R^3 inside the hypotheses: the law is not "
            "defined there, whatever its simplified form (which every other claim reads) says."
            if cex
            else "Each is proved on R x R^3."
            if verdict == HOLDS
            else "Some are not proved, and no candidate point (the equilibrium, the axes, the solved zeros, a grid of "
            "far states) breaks them: checked numerically, not proved."
        )
    )
    return Claim(
        id=cid,
        equation="(13)",
        subject=subject,
        title="The law, as NumPy and CasADi evaluate it, is defined and finite on R x R^3",
        statement=r"\forall e \in \mathbb{R}^3,\ \forall (v_{\mathrm{ref}}, \omega_{\mathrm{ref}}) \in D:\ "
        r"(v, \omega)(e, v_{\mathrm{ref}}, \omega_{\mathrm{ref}}) \in \mathbb{R}^2",
        hypotheses=tuple(h.latex() for h in domain),
        verdict=verdict,
        counterexample=cex,
        numbers={"conditions": steps, "as_written": as_written},
        note=note,
        seconds=w.seconds,
    )


def q_txt(q) -> str:
    return sp.sstr(q)[:80]


def _report(pt, vn, wn, ev, syms, exprs, conds):
    try:
        vc, wc = ev.casadi(pt)
    except Exception as exc:  # noqa: BLE001 - CasADi cannot evaluate the law there: say so
        vc = wc = f"raised {type(exc).__name__}"
    names = [str(s) for s in syms]
    sub = {s: sp.Rational(float(x)) for s, x in zip(syms, pt)}
    why = []
    for kind, q, _path in conds:
        try:
            val = _evaluated(q).xreplace(sub)
            val = sp.N(val, 30)
        except Exception:  # noqa: BLE001
            continue
        if not val.is_number:
            continue
        broken = {
            "nonzero": val == 0,
            "positive": val <= 0,
            "nonnegative": val < 0,
            "unit": abs(val) > 1,
            "open unit": abs(val) >= 1,
            "at least one": val < 1,
        }[kind]
        if broken:
            why.append(f"{q_txt(q)} = {sp.sstr(sp.N(val, 6))} ({_KINDS[kind]})")
    return {
        **{n: float(x) for n, x in zip(names, pt)},
        "numpy": {"v": float(vn), "omega": float(wn)},
        "casadi": {"v": vc if isinstance(vc, str) else float(vc), "omega": wc if isinstance(wc, str) else float(wc)},
        "why": why[:3] or ["not finite (an overflow or an undefined operation)"],
    }
