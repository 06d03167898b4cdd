"""The admissible references R and a sub-domain D of it: signs decided on them, and (14) searched on them.

Shared by the claims (18) => (14) and the form-free (14), and by the sign step of (20):

- :class:`Region`: R = {|v_ref| < v_max, |omega_ref| < omega_max} (and D, cut by hypotheses on the
  references), symbolically through ``|v_ref| = v_max p/(1+p)``, ``|omega_ref| = omega_max q/(1+q)``,
  ``p, q >= 0``, and on a grid (near its boundary too) when the limits are numbers;
- :func:`fast_sign`: SymPy's assumptions on an expression, then on its factored form;
- :func:`positive_on_D`: ``Abs(g)`` replaced by ``g`` for the schedules proved or assumed positive on D;
- :func:`search_excess`: a counterexample to (14) on a grid of states x references of D, accepted only
  where the SymPy law exceeds the limit at 50 significant digits (:func:`verify_excess`).

An expression that holds the law's extra arguments (``t``, ``v_ref_dot``, ``omega_ref_dot``,
:mod:`derivations.engine.extras`) is decided for every value of them: its signs on the bounded forms of
:func:`~derivations.engine.extras.bounded_forms`, its grid crossed with the samples of the extras (a
counterexample then names their values), and a relation holds at a reference only if it holds at every
sampled value of the extras there.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from toolkit.controllers.hypotheses import OMEGA_REF, V_REF
from toolkit.model.ops import NUMPY

from .extras import bounded_forms, call_law, extras_in, sample_tuples
from .forms import SYM, exact
from .identities import evaluate

__all__ = ["Region", "fast_sign", "positive_on_D", "search_excess", "state_grid", "verify_excess", "rational"]

_P, _Q = sp.Symbol("p_", nonnegative=True), sp.Symbol("q_", nonnegative=True)


def fast_sign(e, attr):
    """SymPy's assumptions on ``e``, then on ``factor(together(e))``: no ``simplify`` (too slow here).

    Parameters
    ----------
    e : sympy expression
    attr : str
        The assumption asked: ``"is_positive"``, ``"is_nonnegative"``, ``"is_negative"``, ...

    Returns
    -------
    bool or None
        SymPy's answer; None when undecided.
    """
    val = getattr(e, attr)
    if val is not None:
        return val
    try:
        return getattr(sp.factor(sp.together(e)), attr)
    except Exception:  # a form factor cannot handle: undecided
        return None


class Region:
    """The admissible references R (and a sub-domain D of it given by hypotheses), symbolic and sampled.

    Parameters
    ----------
    v_max, omega_max : number or sympy expression
        The input limits (14) [m/s, rad/s].
    domain : iterable of Hypothesis
        Hypotheses on the references (:mod:`toolkit.controllers.hypotheses`) that cut D out of R.

    Attributes
    ----------
    numeric : bool
        True when the limits and the hypotheses are numbers: D is then also sampled.
    cases : list of dict
        The four sign cases ``{v_ref: +-v_max p/(1+p), omega_ref: +-omega_max q/(1+q)}``, ``p, q >= 0``.
    grid, full_grid : (ndarray, ndarray)
        Numeric only: ``(v_ref, omega_ref)`` samples of D and of R, shape (n,) each.
    """

    def __init__(self, v_max, omega_max, domain=()):
        self.v_max, self.omega_max = exact(v_max), exact(omega_max)
        self.domain = tuple(domain)
        self.numeric = (
            self.v_max.is_number
            and self.omega_max.is_number
            and all(not (h.relation.free_symbols - {V_REF, OMEGA_REF}) for h in self.domain)
        )
        self.cases = [
            {V_REF: sv * self.v_max * _P / (1 + _P), OMEGA_REF: sw * self.omega_max * _Q / (1 + _Q)}
            for sv in (1, -1)
            for sw in (1, -1)
        ]
        self.d_cases = self._d_cases()
        if self.numeric:
            u = np.unique(np.concatenate([np.linspace(0.0, 1.0, 41)[:-1], [1e-9, 1e-3, 0.999, 1 - 1e-6, 1 - 1e-9]]))
            u = np.concatenate([-u[::-1], u[1:]])
            vv, ww = np.meshgrid(u * float(self.v_max), u * float(self.omega_max), indexing="ij")
            vv, ww = vv.ravel(), ww.ravel()
            keep = np.ones(vv.shape, bool)
            for h in self.domain:
                keep &= h.holds_at(vv, ww)
            self.grid = (vv[keep], ww[keep])
            self.full_grid = (vv, ww)

    def intervals(self):
        """``{v_ref: Interval, omega_ref: Interval}``: R's intervals cut by the one-reference hypotheses of D."""
        box = {
            V_REF: sp.Interval.open(-self.v_max, self.v_max),
            OMEGA_REF: sp.Interval.open(-self.omega_max, self.omega_max),
        }
        for h in self.domain:
            rel = exact(h.relation)
            fs = getattr(rel, "free_symbols", set())
            if len(fs) != 1 or not fs <= {V_REF, OMEGA_REF}:
                continue
            (s_,) = fs
            try:
                box[s_] = sp.Intersection(box[s_], rel.as_set())
            except Exception:  # not reducible to intervals: the cases cover more than D (still sound)
                continue
        return box

    def _d_cases(self):
        """Sign cases of D: each reference over each piece of its interval on one side of 0, parametrised by
        ``p, q >= 0`` (``a + (b - a) p/(1+p)``): on them ``|v_ref|`` resolves and the range is D's."""
        if not self.domain:
            return self.cases
        try:
            box = self.intervals()
        except Exception:  # undecidable intervals: R's own cases
            return self.cases
        pieces = {}
        for s_, par in ((V_REF, _P), (OMEGA_REF, _Q)):
            st = box[s_]
            parts = []
            for half in (sp.Interval(0, sp.oo), sp.Interval(-sp.oo, 0)):
                iv = sp.Intersection(st, half)
                if isinstance(iv, sp.FiniteSet) or iv is sp.EmptySet:
                    continue
                if not isinstance(iv, sp.Interval) or not (iv.inf.is_finite and iv.sup.is_finite):
                    return self.cases
                if iv.measure == 0:
                    continue
                a, b = (iv.inf, iv.sup) if half.inf == 0 else (iv.sup, iv.inf)  # from 0 outwards
                parts.append(a + (b - a) * par / (1 + par))
            if not parts:
                return self.cases
            pieces[s_] = parts
        return [{V_REF: a, OMEGA_REF: b} for a in pieces[V_REF] for b in pieces[OMEGA_REF]]

    def decide(self, expr, strict=False):
        """Sign of ``expr(v_ref, omega_ref) >= 0`` on R: ``"proved"``, ``"refuted"`` (with a point) or ``"open"``.

        Returns
        -------
        (str, dict or None, float or None)
            The status, a counterexample reference, and (numeric) the minimum found on the grid of D.
        """
        expr = exact(expr)
        ok = True
        attr = "is_positive" if strict else "is_nonnegative"
        seen = set()
        extra = extras_in(expr)
        for case in self.d_cases:
            e = expr.xreplace(case)
            if e in seen:  # a function of |v_ref|, |omega_ref| only: the four sign cases coincide
                continue
            seen.add(e)
            if extra:  # every value of the extras: each bounded form proved, else not proved here
                forms = bounded_forms(e)
                if forms is None or not all(fast_sign(f, attr) is True or _sturm_sign(f, strict) for f in forms):
                    ok = False
                continue
            if e.has(sp.Abs):
                e = _resolve_abs(e)
            if fast_sign(e, attr) is not True and not _sturm_sign(e, strict) and not _on_faces(expr, case, strict):
                ok = False
                if fast_sign(e, "is_negative") is True:
                    pt = {str(k): v.xreplace({_P: 1, _Q: 1}) for k, v in case.items()}
                    return "refuted", {k: (float(v) if v.is_number else str(v)) for k, v in pt.items()}, None
        if ok or (not extra and self._multiple_of_hypothesis(expr, strict)):
            return "proved", None, None
        if not self.numeric:
            return "open", None, None
        vv, ww = self.grid
        if vv.size == 0:
            return "refuted", {"reason": "the sub-domain D of R is empty"}, None
        vals, tuples = grid_values(expr, vv, ww)
        k, i = np.unravel_index(int(np.nanargmin(vals)), vals.shape)
        tol = 1e-12 * max(1.0, float(self.v_max), float(self.omega_max))
        if vals[k, i] < -tol or not np.all(np.isfinite(vals)):
            cex = {"v_ref": float(vv[i]), "omega_ref": float(ww[i]), "value": float(vals[k, i])}
            cex.update({str(s_): float(x) for s_, x in zip(extra, tuples[k])})
            return "refuted", cex, float(vals[k, i])
        return "open", None, float(np.nanmin(vals))

    def free_of_extras(self, g):
        """``g0``, free of the extras, with the sign of ``g`` at every value of them; or None.

        ``g0`` is ``g`` with the extras at their defaults (0), and ``g = g0 q`` with ``q > 0`` proved on R for
        every value of the extras (``C (1 + sin(t)/5)`` has the sign of ``C``). A hypothesis ``g > 0`` is then
        the hypothesis ``g0 > 0`` on the references. ``g`` itself when it holds no extra.
        """
        g = exact(g)
        extra = extras_in(g)
        if not extra:
            return g
        g0 = g.xreplace({s_: sp.Integer(0) for s_ in extra})
        if g0 == 0 or g0.has(sp.nan, sp.zoo, sp.oo, -sp.oo) or extras_in(g0):
            return None
        try:
            q = sp.cancel(sp.together(g / g0))
        except Exception:  # not a quotient SymPy can form
            return None
        if q.has(sp.nan, sp.zoo) or not extras_in(q):
            return None
        return g0 if self.decide(q, strict=True)[0] == "proved" else None

    def _multiple_of_hypothesis(self, expr, strict) -> bool:
        """``expr = q G`` with ``G > 0`` a strict hypothesis of D and ``q >= 0`` (``> 0``) on all of R: then
        ``expr >= 0`` (``> 0``) on D. A gap ``(1 - 2^-54) C`` under the hypothesis ``C > 0`` is decided so.
        Only strict hypotheses: where ``G = 0`` the quotient says nothing."""
        for h in self.domain:
            rel = exact(h.relation)
            if not isinstance(rel, (sp.StrictGreaterThan, sp.StrictLessThan)):
                continue
            g = rel.gts - rel.lts
            if g == 0:
                continue
            try:
                q = sp.cancel(sp.together(expr / g))
            except Exception:  # not a quotient SymPy can form: no decision by this rule
                continue
            attr = "is_positive" if strict else "is_nonnegative"
            if all(fast_sign(q.xreplace(c), attr) is True for c in self.cases):
                return True
        return False

    def holds_on_open_set(self, expr) -> bool:
        """True when ``expr >= 0`` (to 1e-12) at a grid point of D and at its 8 neighbours at +-1e-3 of the
        limits: the relation holds on a set of positive measure (with equality allowed, e.g. v_ref >= 0)."""
        if not self.numeric or self.grid[0].size == 0:
            return False
        vv, ww = self.grid

        def f(a, b):  # the least value over the sampled extras (the relation must hold for each)
            return np.min(grid_values(expr, a, b)[0], axis=0)

        dv, dw = 1e-3 * float(self.v_max), 1e-3 * float(self.omega_max)
        tol = 1e-12 * max(1.0, float(self.v_max), float(self.omega_max))
        ok = np.ones(vv.shape, bool)
        with np.errstate(all="ignore"):
            for a in (-1, 0, 1):
                for b in (-1, 0, 1):
                    pv, pw = vv + a * dv, ww + b * dw
                    inside = (np.abs(pv) < float(self.v_max)) & (np.abs(pw) < float(self.omega_max))
                    for h in self.domain:
                        inside &= h.holds_at(pv, pw)
                    val = f(pv, pw)
                    ok &= inside & (val >= -tol)
        return bool(ok.any())

    def somewhere(self, expr, on_D=False):
        """True when ``expr > 0`` (with room, 1e-12) somewhere on R, or on D; None if not numeric."""
        if not self.numeric:
            return None
        vv, ww = self.grid if on_D else self.full_grid
        vals = grid_values(expr, vv, ww)[0]  # > 0 at a reference for every sampled value of the extras
        return bool(np.any(np.min(vals, axis=0) > 1e-12))


def grid_values(expr, vv, ww):
    """``(values, tuples)``: ``expr`` at the references ``(vv, ww)`` for each sample of its extras.

    Parameters
    ----------
    expr : sympy expression
        In ``v_ref``, ``omega_ref`` and possibly the extras (``t``, ``v_ref_dot``, ``omega_ref_dot``).
    vv, ww : ndarray
        The references, shape (n,).

    Returns
    -------
    values : ndarray, shape (k, n)
        One row per sample of the extras (one row when ``expr`` holds none).
    tuples : list of tuple
        The samples (:func:`~derivations.engine.extras.sample_tuples`), in the order of the rows.
    """
    expr = exact(expr)
    extra = extras_in(expr)
    tuples = sample_tuples(extra)
    f = sp.lambdify([V_REF, OMEGA_REF, *extra], expr, ["scipy", "numpy"])
    rows = []
    with np.errstate(all="ignore"):
        for tup in tuples:
            rows.append(np.broadcast_to(np.asarray(f(vv, ww, *tup), dtype=float), np.shape(vv)))
    return np.array(rows), tuples


def _resolve_abs(e):
    """``e`` with each ``Abs(a)`` of a rational ``a(p)`` of one parameter replaced by ``a`` or ``-a`` where Sturm
    proves ``a >= 0`` or ``a <= 0`` on all of ``p >= 0`` (then ``|a|`` is that branch at every point of the case);
    an ``Abs`` it cannot decide is kept. Innermost first."""

    def rep(a):
        arg = a.args[0]
        if _sturm_sign(arg, False):
            return arg
        if _sturm_sign(-arg, False):
            return -arg
        return a

    def one_param(a):
        return isinstance(a, sp.Abs) and len(a.args[0].free_symbols) == 1 and not a.args[0].has(sp.Abs)

    for _ in range(4):  # nested Abs: resolve from the inside out
        new = e.replace(one_param, rep)
        if new == e:
            break
        e = new
    return e


def _sturm_sign(e, strict) -> bool:
    """``e(p) > 0`` (``>= 0``) for every ``p >= 0``, ``e`` a rational function of one parameter: no root of the
    numerator and the denominator in ``(0, oo)`` (Sturm), and the sign at ``p = 1``; ends checked apart."""
    fs = e.free_symbols
    if len(fs) != 1 or not fs <= {_P, _Q} or e.has(sp.Abs, sp.Piecewise):
        return False
    (p,) = fs
    try:
        num, den = sp.fraction(sp.together(sp.expand(e)))
        polys = [sp.Poly(sp.expand(q), p) for q in (num, den)]
        for poly in polys:
            if poly.count_roots(0, None) - (1 if poly.eval(0) == 0 else 0) != 0:
                return False
        val = e.subs(p, 1)
        at0 = e.subs(p, 0)
        ok0 = (at0 > 0) if strict else (at0 >= 0)
        return bool(val > 0) and bool(ok0) and all(poly.eval(0) != 0 for poly in polys[1:])
    except Exception:  # not a rational function of p: undecided
        return False


_P_OPEN, _Q_OPEN = sp.Symbol("p_open", positive=True), sp.Symbol("q_open", positive=True)


def _on_faces(expr, case, strict) -> bool:
    """``expr >= 0`` (``> 0``) on a sign case, decided face by face: ``p = 0`` or ``p > 0``, ``q = 0`` or ``q > 0``.

    On each face the sign of every reference is fixed (``v_ref = -v_max p/(1+p)`` is negative for ``p > 0``), so
    a branch condition (``Piecewise``, ``Heaviside``, ``sign``) on the references evaluates exactly; the open face
    is then decided over ``p >= 0`` (which contains it). The four faces cover the case: a proof on each is a proof
    on the case. Only for expressions with branches (otherwise the case's own decision is the same).
    """
    if not expr.has(sp.Piecewise, sp.Heaviside, sp.sign):
        return False
    attr = "is_positive" if strict else "is_nonnegative"
    back = {_P_OPEN: _P, _Q_OPEN: _Q}
    for pf in (sp.Integer(0), _P_OPEN):
        for qf in (sp.Integer(0), _Q_OPEN):
            face = {k: sp.sympify(val).xreplace({_P: pf, _Q: qf}) for k, val in case.items()}
            e = expr.xreplace(face).xreplace(back)
            if fast_sign(e, attr) is not True and not _sturm_sign(e, strict):
                return False
    return True


def positive_on_D(expr, positives):
    """Replace ``Abs(g)`` by ``g`` for each ``g`` of ``positives`` (schedules positive on D).

    Parameters
    ----------
    expr : sympy expression
    positives : list of sympy expression
        Expressions (the schedules k_x, k_theta) proved or assumed positive on D.

    Returns
    -------
    sympy expression
        ``expr`` with each ``Abs(g)`` or ``Abs(-g)`` of a ``g`` in ``positives`` replaced by ``g``: matched as the
        same rational function (``Abs(-C/(C - 1))`` is ``Abs`` of ``C/(1 + C)`` written otherwise), and also in the
        form SymPy evaluates ``Abs(g)`` to (``Abs(C/(1 + |C|))`` is the product ``|C|/(1 + |C|)``).
    """

    memo = {}

    def same(a, g):
        if (a, g) not in memo:
            memo[(a, g)] = _same(a, g)
        return memo[(a, g)]

    def _same(a, g):
        if a == g or a == -g:
            return True
        if a.free_symbols != g.free_symbols:  # not matched (at worst the bound keeps its Abs: sound, and cheap)
            return False
        if sp.expand(a - g) == 0 or sp.expand(a + g) == 0:
            return True
        try:
            return sp.cancel(sp.together(a - g)) == 0 or sp.cancel(sp.together(a + g)) == 0
        except Exception:  # not a quotient SymPy can form: not matched (the bound keeps its Abs)
            return False

    def is_abs_of_positive(e):
        return isinstance(e, sp.Abs) and any(same(e.args[0], g) for g in positives)

    def rep(e):
        return next(g for g in positives if same(e.args[0], g))

    out = expr.replace(is_abs_of_positive, rep)
    for g in positives:
        ev = sp.Abs(g)
        if not isinstance(ev, sp.Abs):  # SymPy split it (|a b| = |a| |b|): the evaluated form stands for |g|
            out = out.xreplace({ev: g}).subs(ev, g)
    return out


_GRID = None


def state_grid():
    """``(x_e, y_e, theta_e)`` arrays: errors from 1e-6 to 100 of both signs, theta_e up to 100 rad."""
    global _GRID
    if _GRID is None:
        s = np.array([0.0, 1e-3, 0.01, 0.05, 0.1, 0.3, 1.0, 2.0, 5.0, 10.0, 100.0])
        s = np.concatenate([-s[:0:-1], s])
        th = np.array([0.0, 0.3, 1.0, math.pi / 2, 2.0, 3.0, math.pi, 4.0, 2 * math.pi, 7.0, 20.0, 100.0])
        th = np.concatenate([-th[:0:-1], th])
        X, Y, TH = np.meshgrid(s, s, th, indexing="ij")
        _GRID = (X.ravel(), Y.ravel(), TH.ravel())
    return _GRID


def rational(x: float):
    """The exact rational value of the double ``x`` (the point NumPy evaluates)."""
    return sp.Rational(float(x))


def verify_excess(expr, limit, point):
    """``|expr| - limit`` at ``point`` with 50 digits (SymPy law, exact rational point), or None."""
    val = evaluate(expr, point)
    if val is None:
        return None
    return abs(val) - sp.N(exact(limit), 50)


def search_excess(ctrl, exprs, limits, region, extra_refs=()):
    """A verified counterexample to (14) on the grid of states x references of D, or None.

    Every grid point where the NumPy law exceeds a limit (at all, even by an ulp) is a candidate; the
    largest few are re-evaluated with the SymPy law at 50 digits and accepted only if they exceed it there.

    Parameters
    ----------
    ctrl : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    exprs : (sympy expression, sympy expression)
        The SymPy law ``(v, omega)`` in the error coordinates and the references.
    limits : (number, number)
        ``(v_max, omega_max)``.
    region : Region
        The admissible set D (numeric).
    extra_refs : iterable of (float, float)
        More references ``(v_ref, omega_ref)`` to search at.

    Returns
    -------
    dict or None
        ``{"input", "x_e", "y_e", "theta_e", "v_ref", "omega_ref", <input>, "limit", "excess (50 digits)"}`` for
        the verified excess, or None.
    """
    vv, ww = region.grid
    if vv.size == 0:
        return None
    idx = np.unique(np.linspace(0, vv.size - 1, min(vv.size, 41)).astype(int))
    refs = [(float(vv[i]), float(ww[i])) for i in idx] + list(extra_refs)
    X, Y, TH = state_grid()
    extra = tuple(dict.fromkeys(extras_in(exprs[0]) + extras_in(exprs[1])))
    tuples = sample_tuples(extra)
    names = [str(s_) for s_ in extra]
    with np.errstate(all="ignore"):
        probe = call_law(ctrl, X[:8], Y[:8], TH[:8], np.zeros(8), np.zeros(8), ops=NUMPY)
    if any(np.asarray(a).dtype == object for a in probe):
        # the NumPy law computes with Python objects (a SymPy number in a schedule): a coarser grid of states
        X, Y, TH = X[::13], Y[::13], TH[::13]
        refs = refs[::4]
    cands = []
    with np.errstate(all="ignore"):
        for i, (v_r, w_r) in enumerate(refs):
            # the extras at their defaults and at two samples per reference (cycled)
            n = len(tuples) - 1
            picks = [0] if n == 0 else dict.fromkeys([0, 1 + i % n, 1 + (7 * i + 3) % n])
            for m in picks:
                vals = dict(zip(names, tuples[m]))
                out = call_law(ctrl, X, Y, TH, np.full(X.shape, v_r), np.full(X.shape, w_r), ops=NUMPY, values=vals)
                for k, (name, lim) in enumerate(zip(("v", "omega"), limits)):
                    val = np.abs(np.broadcast_to(np.asarray(out[k], dtype=float), X.shape))
                    val = np.where(np.isfinite(val), val, np.inf)
                    j = int(np.argmax(val))
                    if val[j] >= float(lim) * (1 - 1e-12):
                        cands.append((float(val[j]) / float(lim), name, k, j, v_r, w_r, m))
    cands.sort(reverse=True)
    x, y, th = SYM.errors
    for _, name, k, j, v_r, w_r, m in cands[:6]:
        pt = {x: rational(X[j]), y: rational(Y[j]), th: rational(TH[j]), V_REF: rational(v_r), OMEGA_REF: rational(w_r)}
        pt.update({s_: rational(val) for s_, val in zip(extra, tuples[m])})
        ex = verify_excess(exprs[k], limits[k], pt)
        if ex is not None and ex > 0:
            val = evaluate(exprs[k], pt)
            return {
                "input": name,
                "x_e": float(X[j]),
                "y_e": float(Y[j]),
                "theta_e": float(TH[j]),
                "v_ref": v_r,
                "omega_ref": w_r,
                **{n: float(val_) for n, val_ in zip(names, tuples[m])},
                name: float(val),
                "limit": float(limits[k]),
                "excess (50 digits)": sp.sstr(sp.N(ex, 12)),
            }
    return None
