"""(18) => (14) over the admissible references, and the worst case of (14) searched numerically.

The claim quantifies over the set of admissible references
``R = {|v_ref| < v_max, |omega_ref| < omega_max}`` and every state. It decides,
for the law's own schedules ``k_x(t)``, ``k_theta(t)`` (``Form15.gains``):

- ``k_x > 0`` and ``k_theta > 0``; where a schedule is positive only on part of R
  (a margin), that sub-domain D is stated as a hypothesis on the references
  (the pre-run and online checks of :mod:`toolkit.controllers.hypotheses` enforce exactly it);
- (18b) ``k_x <= v_max - |v_ref|`` and (18c) ``k_theta <= omega_max - |omega_ref| - k_y |v_ref|`` on D;
- (14) itself: ``|v| <= v_max``, ``|omega| <= omega_max`` on D and every state, by a bound walked over
  the law's expression (triangle inequality; ``|cos|, |sin|, |sinc| <= 1``; ``|sigma| <= 1`` for every
  unit shape whose membership in S was proved; ``|s| / sqrt(c + q s^2 + ...) <= 1/sqrt(q)`` for
  ``c >= 0``, ``q > 0``).

Signs on R are decided with ``|v_ref| = v_max p/(1+p)``, ``|omega_ref| = omega_max q/(1+q)``,
``p, q >= 0`` (so both range over ``[0, limit)``) and SymPy's assumptions. What SymPy cannot
decide is searched on a grid of R (near its boundary too); a negative value is a counterexample
(reported with a state where the NumPy law exceeds the limit), none gives "checked numerically".
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from toolkit.controllers.base import Form15
from toolkit.controllers.hypotheses import OMEGA_REF, V_REF, Hypothesis, theorem1_hypotheses
from toolkit.model.ops import NUMPY, SYMPY

from ..engine.claim import ASSUMED, FAILS, HOLDS, NUMERIC, Claim, Stopwatch, not_applicable, not_form15
from ..engine.extras import EXTRAS, call_law, extras_in
from ..engine.forms import SYM, exact, exact_controller, prove_nonnegative
from ..engine.identities import decide_zero
from ..engine.regions import Region, fast_sign, grid_values, positive_on_D, search_excess
from .functions import membership

__all__ = ["abs_bound", "claim_input_bounds", "unit_shape", "unit_shapes"]

_BOUNDED_BY_ONE = (sp.cos, sp.sin, sp.sinc, sp.tanh, sp.erf)


def abs_bound(e, states=None, bounded=()):
    """An upper bound on ``|e|`` by the triangle inequality and the atom bounds.

    Parameters
    ----------
    e : sympy expression
    states : set of symbols
        The state variables (default: the error coordinates).
    bounded : iterable of symbols
        Placeholders known to satisfy ``|s| <= 1`` (proved unit shapes).

    A factor free of the states is kept exact, as ``Abs(factor)``. Returns ``Abs(e)`` for a
    part it cannot bound (the caller then cannot conclude).

    Returns
    -------
    sympy expression
        The bound, free of the states and of ``bounded`` when every part could be bounded.
    """
    states = set(SYM.errors) if states is None else set(states)
    bounded = set(bounded)
    e = sp.sympify(e)
    if not (e.free_symbols & (states | bounded)):
        return sp.Abs(e)
    if e in bounded:
        return sp.Integer(1)
    if isinstance(e, sp.Abs):
        return abs_bound(e.args[0], states, bounded)
    if isinstance(e, _BOUNDED_BY_ONE):
        return sp.Integer(1)
    if isinstance(e, sp.atan):
        return sp.pi / 2
    if isinstance(e, sp.Piecewise):
        return _piecewise_bound(e, states, bounded)
    if e.is_Add:
        groups = {}  # terms with the same state part collected first: |a m + b m| = |a + b| |m|
        for a in e.args:
            const, rest = a.as_independent(*(states | bounded), as_Add=False)
            groups.setdefault(rest, []).append((const, a))
        out = []
        for r, members in groups.items():
            term = sp.Add(*[c for c, _ in members]) * r
            if len(members) > 1 and not term.is_Add:  # a number times a sum would be distributed again
                out.append(abs_bound(term, states, bounded))
            else:
                out += [abs_bound(a, states, bounded) for _, a in members]
        return sp.Add(*out)
    if e.is_Mul:
        const, rest = e.as_independent(*(states | bounded), as_Add=False)
        factors = list(sp.Mul.make_args(rest))
        out = []
        for f in list(factors):
            if f in factors and f.is_Pow and f.exp == -sp.S.Half:
                coef = _square_coefficients(f.base, states)
                for s_, q in coef.items():
                    if s_ in factors:
                        factors.remove(s_)
                        factors.remove(f)
                        out.append(1 / sp.sqrt(q))
                        break
        return sp.Abs(const) * sp.Mul(*out, *[abs_bound(f, states, bounded) for f in factors])
    if e.is_Pow and e.exp.is_Integer and e.exp > 0:
        return abs_bound(e.base, states, bounded) ** e.exp
    return sp.Abs(e)


def _piecewise_bound(e, states, bounded):
    """``max_i sup |e_i|`` over each branch's own set (one state variable in the conditions), else ``Abs(e)``."""
    from sympy.calculus.util import maximum, minimum

    e = sp.piecewise_fold(e)
    if not isinstance(e, sp.Piecewise):
        return abs_bound(e, states, bounded)
    fs = set().union(*(c.free_symbols for _, c in e.args)) & states
    if len(fs) != 1 or set().union(*(c.free_symbols for _, c in e.args)) - fs:
        return sp.Abs(e)
    (var,) = fs
    out, covered = [], sp.EmptySet
    for b, c in e.args:
        try:
            st = sp.S.Reals if c is sp.true else c.as_set()
        except Exception:  # a condition SymPy cannot read as a set
            return sp.Abs(e)
        eff = sp.Intersection(st, sp.S.Reals) - covered
        covered = sp.Union(covered, st)
        if eff is sp.EmptySet:
            continue
        if not (b.free_symbols & (states | set(bounded))):
            out.append(sp.Abs(b))
            continue
        if b.free_symbols == {var} and isinstance(eff, sp.Interval) and eff.inf.is_finite and eff.sup.is_finite:
            try:
                clo = sp.Interval(eff.inf, eff.sup)
                out.append(sp.Max(sp.Abs(maximum(b, var, clo)), sp.Abs(minimum(b, var, clo))))
                continue
            except Exception:  # no closed form of the extrema: fall back to the walker
                pass
        out.append(abs_bound(b, states, bounded))
    return sp.Max(*out) if out else sp.Integer(0)


def _square_coefficients(base, states) -> dict:
    """For ``c + q1 s1^2 + q2 s2^2 + ...`` (``c >= 0``, ``q > 0``, free of states) return ``{s: q}``, else ``{}``.

    Any positive constant factor is allowed (``1/k^2 + x^2`` as well as ``1 + k^2 x^2``).
    """
    A = sp.expand(base)
    const = sp.Add(*[t for t in sp.Add.make_args(A) if not (t.free_symbols & states)])
    if const != 0 and not prove_nonnegative(const):
        return {}
    out = {}
    for term in sp.Add.make_args(sp.expand(A - const)):
        coeff, powers = term.as_independent(*states, as_Add=False)
        p = powers
        if not (p.is_Pow and p.exp == 2 and p.base in states):
            return {}
        if coeff.is_positive is not True:
            return {}
        out[p.base] = out.get(p.base, 0) + coeff
    return out


def unit_shape(val, scale, w):
    """``sigma(w) = phi(w) / r``, free of everything but ``w`` when the code writes ``phi = r sigma``."""
    sigma = exact(sp.sympify(val) / exact(scale))
    if sigma.free_symbols - {w}:
        sigma = sp.cancel(sigma)
    if sigma.free_symbols - {w}:
        sigma = sp.simplify(sigma)
    return sigma


def unit_shapes(controller):
    """``[(sigma(w), w, z, scale)]`` of the law's saturated dissipation terms: the unit shape of each.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.

    Returns
    -------
    list of (sympy expression, sympy.Dummy, sympy expression, sympy expression)
        ``(sigma(w), w, z, scale)`` per saturated term; the identity terms (``z phi(z) = z^2``) are left out.
    """
    x, y, th = SYM.errors
    out = []
    for t in controller.dissipation(x, y, th, V_REF, OMEGA_REF, ops=SYMPY):
        w = sp.Dummy("w", real=True)
        val = sp.sympify(t.phi(w))
        if not val.has(w) or sp.expand(val - w) == 0:
            continue  # the identity ("square"): z phi(z) = z^2
        scale = t.scale if t.scale is not None else sp.Integer(1)
        out.append((unit_shape(val, scale, w), w, t.z, exact(scale)))
    return out


_STATES = None


def _state_grid():
    global _STATES
    if _STATES is None:
        s = np.array([0.0, 1e-6, 1e-3, 0.01, 0.05, 0.1, 0.3, 1.0, 3.0, 10.0, 100.0])
        s = np.concatenate([-s[:0:-1], s])
        th = np.array([0.0, 1e-6, 0.3, 0.8, 1.2, math.pi / 2, 2.0, 2.6, 3.0, math.pi])
        th = np.concatenate([-th[:0:-1], th])
        X, Y, TH = np.meshgrid(s, s, th, indexing="ij")
        _STATES = (X.ravel(), Y.ravel(), TH.ravel())
    return _STATES


def reached(controller, v_ref, omega_ref, which, extra=None):
    """The state of a grid where the NumPy law gives the largest ``|v|`` (``which="v"``) or ``|omega|``.

    ``extra`` holds the values of ``t``, ``v_ref_dot``, ``omega_ref_dot`` at the point (default 0).
    """
    X, Y, TH = _state_grid()
    vals = {k: float(val) for k, val in (extra or {}).items() if k in ("t", "v_ref_dot", "omega_ref_dot")}
    v, w = call_law(controller, X, Y, TH, np.full(X.shape, v_ref), np.full(X.shape, omega_ref), ops=NUMPY, values=vals)
    val = np.abs(np.broadcast_to(v if which == "v" else w, X.shape))
    i = int(np.nanargmax(val))
    return {
        "x_e": float(X[i]),
        "y_e": float(Y[i]),
        "theta_e": float(TH[i]),
        which: float(np.broadcast_to(v if which == "v" else w, X.shape)[i]),
    }


def claim_input_bounds(controller, subject: str, members=None) -> Claim:
    """(18) => (14) on the admissible references R, for a law of the form (15).

    Parameters
    ----------
    controller : Form15
        The law; a law that is not of the form (15) (:class:`~toolkit.controllers.base.Form15`) gets a
        ``not applicable`` claim.
    subject : str
        The name the claim's id starts with.
    members : callable, optional
        ``members(sigma, w) -> Claim``: S-membership of a unit shape (cached); default
        :func:`derivations.theorem1.functions.membership`.

    Returns
    -------
    Claim
        Id ``"<subject>/eq18-14"``; verdict ``not applicable`` for a law that is not of the form (15); else ``holds``,
        ``holds under assumptions`` (hypotheses on the references), ``checked numerically`` or ``fails`` (with a
        counterexample).
    """
    cid = f"{subject}/eq18-14"
    if not isinstance(controller, Form15):
        return not_applicable(subject, "eq18-14", "(18) => (14)", not_form15(controller) + ", so (18) is not defined")
    if members is None:
        members = membership
    ctrl = exact_controller(controller)
    with Stopwatch() as w:
        hyps = theorem1_hypotheses(ctrl, invalid="skip")
        law_h = hyps[6:]
        v_max, w_max = exact(ctrl.v_max), exact(ctrl.omega_max)
        k_x, k_th = (exact(g) for g in ctrl.gains(V_REF, OMEGA_REF, ops=SYMPY))
        rows, assumptions, failures, numeric, parts = [], [], [], [], []
        # 1. positivity of the saturation levels: proved on R, else the sub-domain D is a hypothesis
        region_R = Region(v_max, w_max, law_h)
        domain = list(law_h)
        positives = []
        for h, g in ((hyps[2], k_x), (hyps[3], k_th)):
            status, cex, _ = region_R.decide(g, strict=True)
            if status == "proved":
                rows.append((h.name, "proved on R"))
                positives.append(g)
                continue
            if extras_in(g):  # for every t and acceleration: through the same sign free of them, else numeric
                g0 = region_R.free_of_extras(g)
                if g0 is None:
                    if status == "refuted" and region_R.somewhere(g) is False:
                        failures.append((h.name, {"reason": f"{h.name} fails at every reference in R", **cex}))
                        rows.append((h.name, "fails on R (at some t or acceleration for each reference)"))
                    else:
                        _record(h, "numeric", None, rows, assumptions, failures, numeric, controller, "v")
                        positives.append(g)
                    continue
                positives.append(g)
                g, h = g0, Hypothesis(h.name, sp.Gt(g0, 0))
                status, cex, _ = region_R.decide(g, strict=True)
                if status == "proved":
                    rows.append((h.name, "proved on R"))
                    continue
                positives.pop()
            anywhere = region_R.somewhere(g)
            if anywhere is False or (
                not region_R.numeric and all(fast_sign(-g.xreplace(c), "is_nonnegative") for c in region_R.cases)
            ):
                failures.append((h.name, {"reason": f"{h.name} fails for every reference in R", **(cex or {})}))
                rows.append((h.name, "fails on R"))
                continue
            rows.append((h.name, "hypothesis on the references (sub-domain D of R)"))
            assumptions.append(h)
            domain.append(h)
            positives.append(g)
        region = Region(v_max, w_max, domain)
        # 2. (18b), (18c) on D
        gaps = {}
        for h in hyps[4:6]:
            rel = h.relation
            if rel is sp.true:
                rows.append((h.name, "proved (identity)"))
                continue
            if rel is sp.false:  # SymPy evaluated it to False for every reference
                status, mn = "refuted", None
                cex = (
                    {"v_ref": 0.5 * float(v_max), "omega_ref": 0.0}
                    if region.numeric
                    else {"reason": "false for every reference"}
                )
                _record(
                    h,
                    status,
                    cex,
                    rows,
                    assumptions,
                    failures,
                    numeric,
                    controller,
                    "v" if "18b" in h.name else "omega",
                )
                continue
            gap = rel.gts - rel.lts
            which = "v" if "18b" in h.name else "omega"
            status, cex, mn = region.decide(gap)
            if status == "proved":
                gaps[which] = (gap, h.name)
                _record(h, status, cex, rows, assumptions, failures, numeric, controller, which)
                continue
            if extras_in(gap) and status != "refuted" or extras_in(gap) and region.somewhere(gap, on_D=True):
                # not proved for every t and acceleration, or holds for all sampled ones on part of D only
                # (a part that cannot be named by the references alone): checked numerically, never assumed
                _record(h, "numeric", None, rows, assumptions, failures, numeric, controller, which)
                continue
            # Not on all of D: a hypothesis on the references if it holds with room somewhere on D
            # (a constant gain: |v_ref| <= v_max - k_x), a failure if only on a null set (v_ref = 0) or nowhere.
            room = (
                (region.somewhere(gap, on_D=True) or region.holds_on_open_set(gap))
                if region.numeric
                else not all(fast_sign(-gap.xreplace(c), "is_nonnegative") for c in region.cases)
            )
            if status == "open" and region.numeric:
                _record(h, "numeric", None, rows, assumptions, failures, numeric, controller, which)
            elif room and not region.numeric:  # symbolic limits and gains: (18) is the theorem's hypothesis
                gaps[which] = (gap, h.name)
                rows.append((h.name, "hypothesis on the references (sub-domain of R)"))
                assumptions.append(h)
                domain.append(h)
            elif room:
                # holds on a part of R of positive measure only: the law is not established on R (the user asked
                # about R), and the part is stated in terms of the references
                gaps[which] = (gap, h.name)
                part = part_of_R(gap, region)
                parts.append(part)
                rows.append((h.name, f"holds only on the part of R where {part}"))
                domain.append(h)
            else:
                if cex is None or "v_ref" not in cex:
                    cex = _any_point(region, gap) or cex or {"reason": f"{h.name} fails on all of R but a null set"}
                _record(h, "refuted", cex, rows, assumptions, failures, numeric, controller, which)
        region = Region(v_max, w_max, domain)
        # 3. (14) itself, from the law's expression
        x, y, th = SYM.errors
        v, om = (exact(e) for e in ctrl(x, y, th, V_REF, OMEGA_REF, ops=SYMPY))
        bounded, subs = [], {}
        for sigma, wv, z, _scale in unit_shapes(ctrl):
            m = members(sigma, wv)
            if m.verdict == NUMERIC:  # the bound |sigma| <= 1 below is then numerical evidence only
                numeric.append(f"|sigma| <= 1 for {sp.sstr(sigma.subs(wv, sp.Symbol('z')))} (sampled)")
            if m.verdict in (HOLDS, NUMERIC):
                s = sp.Symbol(f"sigma_{len(bounded)}", real=True)
                bounded.append(s)
                subs[sp.expand(sigma.subs(wv, z))] = s
                subs.setdefault(sigma.subs(wv, z), s)  # the law may hold it unexpanded
        # An exact rewrite of (15) (half angles, a rotated norm, sign(v)|v|, a guarded sinc) is bounded through
        # the (15) it equals: the identity is decided first (derivations.engine.identities), so the bound is the law's.
        vs, oms = _as_form15(ctrl, v, om)
        for pat, s in subs.items():
            vs, oms = vs.subs(pat, s), oms.subs(pat, s)
        B_v, B_w = abs_bound(vs, bounded=bounded), abs_bound(oms, bounded=bounded)
        derived = not (B_v.free_symbols | B_w.free_symbols) & (set(SYM.errors) | set(bounded))
        bounds_txt = {}
        for name, B, lim, which in (
            ("(14) |v| <= v_max", B_v, v_max, "v"),
            ("(14) |omega| <= omega_max", B_w, w_max, "omega"),
        ):
            if not derived:
                found = search_excess(controller, (v, om), (v_max, w_max), region) if region.numeric else None
                found = found if found is not None and found["input"] == which else None
                status, cex = (
                    ("verified", found)
                    if found is not None
                    else (
                        "numeric" if region.numeric else "open",
                        None,
                    )
                )
                bounds_txt[which] = "not derived (a part of the law is not bounded by the walker)"
            else:
                slack = positive_on_D(lim - B, positives)
                bounds_txt[which] = sp.sstr(positive_on_D(B, positives))
                same = gaps.get(which)
                if same is not None and sp.expand(slack - same[0]) == 0:
                    rows.append((name, f"the bound equals that of {same[1]}: follows from it"))
                    continue
                status, cex, _ = region.decide(slack)
            if status != "proved" and region.numeric:
                # the bound is not the law: only a state where the SymPy law exceeds the limit at 50 digits
                # refutes (14); none found is numerical evidence
                found = search_excess(controller, (v, om), (v_max, w_max), region)
                found = found if found is not None and found["input"] == which else None
                status, cex = ("verified", found) if found is not None else ("numeric", None)
            _record(
                _Named(name),
                status,
                cex,
                rows,
                assumptions,
                failures,
                numeric,
                controller,
                which,
                assume_open=not derived,
            )
    # proved on a part of R only: conditional on that part (the overall verdict is then "not established on R")
    verdict = FAILS if failures else NUMERIC if numeric else ASSUMED if (assumptions or parts) else HOLDS
    cex = None
    if failures:
        cex = {"failed": failures[0][0], **failures[0][1]}
    return Claim(
        id=cid,
        equation="(18) => (14)",
        subject=subject,
        title="For every admissible reference and state: 0 < k_x <= v_max - |v_ref|, 0 < k_theta <= "
        "omega_max - |omega_ref| - k_y |v_ref|, |v| <= v_max, |omega| <= omega_max",
        statement=(
            r"\forall (v_{\mathrm{ref}}, \omega_{\mathrm{ref}}) \in R = \{|v_{\mathrm{ref}}| < v_{\max},\ "
            r"|\omega_{\mathrm{ref}}| < \omega_{\max}\},\ \forall e:\ 0 < k_x \le v_{\max} - |v_{\mathrm{ref}}|,"
            r"\ 0 < k_\theta \le \omega_{\max} - |\omega_{\mathrm{ref}}| - k_y|v_{\mathrm{ref}}|,"
            r"\ |v| \le v_{\max},"
            r"\ |\omega| \le \omega_{\max}"
        ),
        hypotheses=tuple(h.latex() for h in assumptions),
        verdict=verdict,
        formula=sp.Tuple(
            sp.LessThan(sp.Symbol("|v|"), positive_on_D(B_v, positives)),
            sp.LessThan(sp.Symbol("|omega|"), positive_on_D(B_w, positives)),
        )
        if derived
        else None,
        counterexample=cex,
        numbers={
            "steps": [f"{a}: {b}" for a, b in rows],
            "bound_v": bounds_txt.get("v"),
            "bound_omega": bounds_txt.get("omega"),
            "assumptions": [h.name for h in assumptions],
            "numerical": [n for n in numeric],
            "part_of_R": list(dict.fromkeys(parts)),
        },
        note=(
            "Decided on R with |v_ref| = v_max p/(1+p), |omega_ref| = omega_max q/(1+q), p, q >= 0. "
            + "; ".join(f"{a}: {b}" for a, b in rows)
            + "."
            + (
                " Assumed (enforced on the references by the pre-run and online checks): "
                + "; ".join(h.name for h in assumptions)
                + "."
                if assumptions
                else ""
            )
            + (
                " Numerical evidence only (grid of D, no counterexample): " + "; ".join(numeric) + "."
                if numeric
                else ""
            )
            + (" Established on part of R only: where " + " and ".join(dict.fromkeys(parts)) + "." if parts else "")
        ),
        seconds=w.seconds,
    )


def part_of_R(gap, region) -> str:
    """The part of R where ``gap >= 0``, in terms of the references (``"omega_ref >= 0"``), decided by sign quadrant.

    Each of the four quadrants ``sign(v_ref), sign(omega_ref)`` (``|v_ref| = v_max p/(1+p)``, ...) on which the
    gap is proved >= 0 belongs to the part; the union is named by the half-planes it makes, else the relation.
    """
    names = {(1, 1): (1, 1), (1, -1): (1, -1), (-1, 1): (-1, 1), (-1, -1): (-1, -1)}
    signs = list(names)
    ok = []
    for (sv, sw), case in zip(signs, region.cases):
        if fast_sign(sp.expand(exact(gap).xreplace(case)), "is_nonnegative") is True:
            ok.append((sv, sw))
    ok = set(ok)
    if ok == {(1, 1), (1, -1)}:
        return "v_ref >= 0"
    if ok == {(-1, 1), (-1, -1)}:
        return "v_ref <= 0"
    if ok == {(1, 1), (-1, 1)}:
        return "omega_ref >= 0"
    if ok == {(1, -1), (-1, -1)}:
        return "omega_ref <= 0"
    if len(ok) == 1:
        (sv, sw) = next(iter(ok))
        return f"v_ref {'>=' if sv > 0 else '<='} 0 and omega_ref {'>=' if sw > 0 else '<='} 0"
    return f"{sp.sstr(sp.factor(exact(gap)))} >= 0"


def _as_form15(ctrl, v, om):
    """``(v, omega)`` of (15) from the law's Form15 data where the law's own expression is proved equal to it."""
    x, y, th = SYM.errors
    try:
        k_x, k_th = (exact(g) for g in ctrl.gains(V_REF, OMEGA_REF, ops=SYMPY))
        root = sp.sqrt(1 + (ctrl.k_xy * x) ** 2 + (ctrl.k_xy * y) ** 2)
        v15 = exact(V_REF * sp.cos(th) + ctrl.saturation_x(k_x, ctrl.c_x * x, SYMPY))
        w15 = exact(
            OMEGA_REF
            + ctrl.k_y * ctrl.k_xy * y * V_REF / root * sp.sinc(th)
            + ctrl.saturation_theta(k_th, ctrl.c_theta * th, SYMPY)
        )
    except Exception:  # the Form15 data cannot be evaluated: walk the law's own expression
        return v, om
    out = []
    for e, e15 in ((v, v15), (om, w15)):
        same = sp.expand(e - e15) == 0 or decide_zero(e - e15, at_zero=(th,), n_points=0)[0] == "proved"
        out.append(e15 if same else e)
    return tuple(out)


def _any_point(region, gap):
    """A grid point of D where ``gap < 0`` (numeric), else None."""
    if not region.numeric or region.grid[0].size == 0:
        return None
    vv, ww = region.grid
    vals, tuples = grid_values(gap, vv, ww)
    k, i = np.unravel_index(int(np.argmin(vals)), vals.shape)
    if not vals[k, i] < 0:
        return None
    return {
        "v_ref": float(vv[i]),
        "omega_ref": float(ww[i]),
        **{str(s_): float(x) for s_, x in zip(extras_in(gap), tuples[k])},
        "value": float(vals[k, i]),
    }


class _Named:
    def __init__(self, name):
        self.name = name

    def latex(self):
        return r"\text{" + self.name + "}"


def _record(h, status, cex, rows, assumptions, failures, numeric, ctrl, which, assume_open=False):
    if status == "proved":
        rows.append((h.name, "proved on D" if assumptions else "proved on R"))
    elif status == "verified":  # a state and a reference where the law exceeds the limit (50 digits)
        failures.append((h.name, dict(cex)))
        rows.append((h.name, "fails (verified counterexample)"))
    elif status == "refuted":
        info = dict(cex or {})
        if "v_ref" in info and isinstance(info["v_ref"], float) and isinstance(info.get("omega_ref"), float):
            try:
                info["state"] = reached(ctrl, info["v_ref"], info["omega_ref"], which, info)
                info["limit"] = float(ctrl.v_max if which == "v" else ctrl.omega_max)
            except Exception as exc:  # the NumPy law fails at that point: say so in the counterexample
                info["state"] = f"NumPy law raised {type(exc).__name__}"
        failures.append((h.name, info))
        rows.append((h.name, "fails"))
    elif status == "numeric":
        numeric.append(h.name)
        rows.append((h.name, "checked numerically"))
    else:  # open: symbolic parameters (an assumption) or numeric with no counterexample
        if getattr(ctrl, "v_max", None) is not None and exact(ctrl.v_max).is_number and not _has_symbols(ctrl):
            numeric.append(h.name)
            rows.append((h.name, "checked numerically (grid of D, no counterexample)"))
        else:
            assumptions.append(h)
            rows.append((h.name, "hypothesis on the references"))


def _has_symbols(ctrl):
    try:
        k_x, k_th = ctrl.gains(V_REF, OMEGA_REF, ops=SYMPY)
    except Exception:
        return False
    fs = sp.sympify(k_x).free_symbols | sp.sympify(k_th).free_symbols | sp.sympify(ctrl.k_y).free_symbols
    return bool(fs - {V_REF, OMEGA_REF} - set(EXTRAS))
