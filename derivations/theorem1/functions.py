"""Claims about the shaping functions: (16), (17); (10a), (10b) in S; (12) in P_gamma.

Membership in S (9) is decided per function expression (user functions too,
never by a family's name): see :func:`membership`. What SymPy cannot decide is
sampled and labelled "checked numerically".
"""

from __future__ import annotations

import sympy as sp

from toolkit.model.ops import CASADI, NUMPY, SYMPY
from toolkit.model.shaping import Saturation, penalty

from ..engine.claim import FAILS, HOLDS, NUMERIC, Claim, Stopwatch
from ..engine.forms import exact, prove_negative, prove_nonnegative, prove_positive
from ..engine.identities import _branch_sets, evaluate
from .shape_branches import switch_checks
from .shape_signs import (
    _Z,
    _continuous_on_unit,
    _dominant_sector,
    _lipschitz,
    _monotone_on_unit,
    _positive_rational,
    _triangle_bound,
    continuous_on_R,
)

__all__ = [
    "claim_sinc_integral",
    "claim_sinc_limit",
    "claim_saturation_in_S",
    "claim_penalty_in_P",
    "CLAIMS",
    "membership",
    "continuous_on_R",
    "sigma_key",
]


def claim_sinc_integral() -> Claim:
    """(16): sin(t)/t is the integral of cos(s t) over s in [0, 1].

    Returns
    -------
    Claim
        Id ``"eq16"``; verdict ``holds`` or ``fails``.
    """
    with Stopwatch() as w:
        t, s = sp.Symbol("theta_e", real=True), sp.Symbol("s", real=True)
        integral = sp.integrate(sp.cos(s * t), (s, 0, 1))
        code = SYMPY.sinc(t)
        parts = integral.args if isinstance(integral, sp.Piecewise) else ((integral, True),)
        ok = True
        for expr, cond in parts:
            if cond is sp.true:
                ok = ok and sp.simplify(expr - code.subs(t, 0)) == 0  # the t = 0 branch
            else:
                ok = ok and sp.simplify(expr - code.rewrite(sp.sin).args[0][0]) == 0
        ok = (
            ok
            and sp.simplify(integral.subs(t, sp.Rational(7, 3)) - code.rewrite(sp.sin).subs(t, sp.Rational(7, 3))) == 0
        )
    return Claim(
        id="eq16",
        equation="(16)",
        title="sin(t)/t is the integral of cos(s t) over [0, 1], smooth in t",
        statement=r"\frac{\sin\theta_e}{\theta_e} = \int_0^1 \cos(s\,\theta_e)\,ds",
        verdict=HOLDS if ok else FAILS,
        formula=sp.Eq(sp.Integral(sp.cos(s * t), (s, 0, 1)), integral),
        note="The integral of an entire function of t is entire, hence smooth; the code's sinc agrees "
        "with both branches of SymPy's result.",
        seconds=w.seconds,
    )


def claim_sinc_limit() -> Claim:
    """(17): lim sin(t)/t = 1, and every backend's sinc(0) is exactly 1.

    Returns
    -------
    Claim
        A claim about the model (no subject); verdict ``holds`` or ``fails``.
    """
    import casadi as ca

    with Stopwatch() as w:
        t = sp.Symbol("theta_e", real=True)
        lim_r = sp.limit(sp.sin(t) / t, t, 0, dir="+")
        lim_l = sp.limit(sp.sin(t) / t, t, 0, dir="-")
        lim = lim_r if lim_r == lim_l else sp.nan
        z = ca.SX.sym("z")
        fc = ca.Function("s", [z], [CASADI.sinc(z)])
        backends = {
            "numpy": float(NUMPY.sinc(0.0)),
            "sympy": SYMPY.sinc(sp.Integer(0)),
            "casadi": float(fc(0.0)),
        }
        # both sides, in every backend: sinc(+-1e-8) within 1e-15 of 1 (the Taylor remainder is 1.7e-17)
        near = {
            f"{name}({h:+g})": val
            for h in (1e-8, -1e-8)
            for name, val in (
                ("numpy", float(NUMPY.sinc(h))),
                ("sympy", float(SYMPY.sinc(sp.Float(h)))),
                ("casadi", float(fc(h))),
            )
        }
        ok = (
            lim_r == 1
            and lim_l == 1
            and all(v == 1 for v in backends.values())
            and all(abs(v - 1) <= 1e-15 for v in near.values())
        )
    return Claim(
        id="eq17",
        equation="(17)",
        title="sin(t)/t tends to 1 from both sides, and each backend's sinc is 1 at 0 and near it",
        statement=r"\lim_{\theta_e\to 0} \frac{\sin\theta_e}{\theta_e} = 1",
        verdict=HOLDS if ok else FAILS,
        formula=sp.Eq(sp.Limit(sp.sin(t) / t, t, 0), lim),
        counterexample=None if ok else {**{k: float(v) for k, v in backends.items()}, **near},
        note="Both one-sided limits are 1 (SymPy, dir = '+' and '-'); each backend gives exactly 1 at 0 and within "
        "1e-15 of 1 at +-1e-8 (the controller (15) runs at and near theta_e = 0).",
        seconds=w.seconds,
    )


_MEMBERSHIP: dict = {}
BUILTIN_IDS = {}


def sigma_key(sigma, z) -> str:
    """Cache key of a unit shape: its expression in a fixed symbol."""
    return sp.srepr(sp.sympify(sigma).xreplace({z: _Z}))


def membership(sigma, z=None, name: str = "sigma", equation: str = "(9)", claim_id: str | None = None) -> Claim:
    """``r sigma(z)`` is in ``S_{r,k}`` (9) for every ``r, k > 0``, decided for the expression ``sigma``.

    Symbolic route (verdict ``holds``), with ``u > 0``: ``sigma(0) = 0``; sector ``sigma(u) > 0 > sigma(-u)``;
    bound ``|sigma| <= 1`` from ``1 - sigma(u) >= 0`` and ``1 + sigma(-u) >= 0`` directly, or from
    ``sigma' >= 0`` on each half-line with limits ``+-1`` at ``+-oo``; uniform continuity from continuity on R
    (structural) and finite limits at ``+-oo`` (a continuous function with finite limits at both ends is
    uniformly continuous). A shape with switches (Heaviside, sign, Min, Max, Piecewise) is decided branch by branch
    over R (:func:`~derivations.theorem1.shape_branches.switch_checks`); a sum ``sum c_i f_i(k_i z)`` of bounded
    atoms by the triangle inequality, the dominant-term sector and structural Lipschitz continuity
    (:mod:`.shape_signs`). A condition SymPy cannot decide is checked on a dense sample
    (:func:`toolkit.model.shaping.check_saturation`): no counterexample gives ``checked numerically``, one gives
    ``fails`` with the point. Results are cached per expression.

    Parameters
    ----------
    sigma : sympy expression
        The unit shape ``sigma(z)``.
    z : sympy.Symbol, optional
        Its variable (default: the only free symbol of ``sigma``).
    name : str
        The shape's label in the claim's title.
    equation : str
        The equation number(s) the claim states.
    claim_id : str, optional
        The claim's id (default ``"S/<name>"``).

    Returns
    -------
    Claim
        Verdict ``holds`` (proved), ``checked numerically`` (a sampled condition, no counterexample) or ``fails``
        (with the point).
    """
    z = _Z if z is None else z
    sigma = sp.sympify(sigma).xreplace({z: _Z})
    key = sp.srepr(sigma)
    cid = claim_id or f"S/{name}"
    hit = _MEMBERSHIP.get(key)
    if hit is None:
        hit = _MEMBERSHIP[key] = _decide_membership(sigma)
    checks, undecided, refuted, verdict, seconds = hit
    return Claim(
        id=cid,
        equation=equation,
        title=f"The unit shape {name} gives r sigma(k x) in S_(r,k) for every r, k > 0",
        statement=(
            rf"\phi_{{r,k}}(kx) = r\,\sigma(kx),\quad \sigma(z) = {sp.latex(sigma)},\quad "
            r"\phi_{r,k} \in \mathcal{S}_{r,k}"
        ),
        hypotheses=(r"r > 0,\ k > 0",),
        verdict=verdict,
        formula=sp.Eq(sp.Symbol("sigma(z)"), sigma),
        counterexample={"failed": list(refuted)} if refuted else None,
        numbers={"undecided_symbolically": list(undecided)},
        note=(
            "Decided for this expression (not its name): "
            + "; ".join(
                f"{k}: {'proved' if v is True else 'refuted' if v is False else 'sampled'}" for k, v in checks.items()
            )
            + (
                ". Conditions SymPy could not decide were checked on a dense sample of the real line only."
                if undecided and not refuted
                else "."
            )
        ),
        seconds=seconds,
    )


def _decide_membership(sigma):
    import time

    t0 = time.perf_counter()
    checks, undecided, refuted, verdict, _ = _decide_membership_untimed(sigma)
    return checks, undecided, refuted, verdict, time.perf_counter() - t0


def _decide_membership_untimed(sigma):
    """``(checks, undecided, refuted, verdict, seconds)`` for a unit shape in the fixed symbol ``z``.

    Each condition of (9) is True (proved), False (refuted: a proof, or a point verified at 50 digits) or
    None (not decided: sampled at 50 digits without a counterexample, "checked numerically").
    """
    with Stopwatch() as w:
        z = _Z
        sigma = exact(sigma)
        quick = _sample_membership(sigma, z)
        if quick:  # a point verified at 50 digits refutes, whatever the symbolic checks would say
            checks = {cond: False for cond, _ in quick}
            refuted = tuple(f"{cond} (at z = {where}, 50 digits)" for cond, where in quick)
            return checks, (), refuted, FAILS, w.seconds
        nuc = _not_uniformly_continuous(sigma, z)
        if nuc is not None:  # a proof (a pair of sequences), not a sample
            return {"uniformly continuous": False}, (), (nuc,), FAILS, w.seconds
        checks = switch_checks(sigma, z)  # Heaviside, sign, Min, Max, Piecewise: branch by branch over R
        if checks is not None and any(v is not True for v in checks.values()):
            checks = None  # not all proved that way: the other routes decide (or sample)
        if checks is None and sigma.has(sp.Piecewise):
            checks = _piecewise_checks(sigma, z)
        if checks is None:
            checks = _smooth_checks(sigma, z)
        undecided = [k for k, v in checks.items() if v is None]
        refuted = [k for k, v in checks.items() if v is False]
        if refuted:
            verdict = FAILS
        elif undecided:
            verdict = NUMERIC
        else:
            verdict = HOLDS
    return checks, tuple(undecided), tuple(refuted), verdict, w.seconds


def _tanh_form(sigma, z):
    """``g`` with ``sigma(z) = g(tanh z)`` (a function of tanh z only), else None."""
    T = sp.Dummy("T", real=True)
    g = sigma.xreplace({sp.tanh(z): T})
    return (g, T) if not g.has(z) and g.has(T) else None


def _smooth_checks(sigma, z):
    u = sp.Symbol("u", positive=True)
    p = sp.Symbol("p", positive=True)
    pos, neg = sigma.subs(z, u), sigma.subs(z, -u)
    lim_p, lim_m = _safe_limit(sigma, z, sp.oo), _safe_limit(sigma, z, -sp.oo)
    checks = {}
    s0 = sigma.subs(z, 0)
    checks["sigma(0) = 0"] = _tri(sp.simplify(s0) == 0) if s0.is_number else None
    tf = _tanh_form(sigma, z)
    if tf is not None:  # sigma = g(tanh z): g on T = +-p/(1+p) in (-1, 1)
        g, T = tf
        gp, gm = g.subs(T, p / (1 + p)), g.subs(T, -p / (1 + p))
        sector = _positive_rational(gp, p) and _positive_rational(-gm, p)
        bound = all(_positive_rational(e, p) for e in (1 - gp, 1 + gp, 1 - gm, 1 + gm))
        num, den = sp.fraction(sp.together(g))
        try:
            dpoly = sp.Poly(den, T)
            no_pole = dpoly.count_roots(-1, 1) == 0
        except Exception:  # not rational in T
            no_pole = False
        uc = no_pole and continuous_on_R(g.subs(T, z), z) if no_pole else False
        if not (sector and bound and uc) and _monotone_on_unit(g, T):
            # g increasing on [-1, 1] with g(0) = 0, g(-1) >= -1, g(1) <= 1 (composition with tanh, a member)
            sector = bound = True
            uc = uc or continuous_on_R(g.subs(T, z), z) or _continuous_on_unit(g, T)
        checks["sector: z sigma(z) > 0 for z != 0"] = True if sector else _refuted_sector(pos, neg)
        checks["bounded: |sigma| <= 1"] = True if bound else None
        # g continuous on the compact [-1, 1], hence uniformly; tanh is Lipschitz: the composition is u.c.
        checks["uniformly continuous"] = True if uc else None
        return checks
    sector = _dominant_sector(sigma, z)  # cheap: a sum of bounded atoms, decided at one number
    if not sector:
        sector = prove_positive(pos) and prove_positive(-neg)
    if not sector:
        sector = _positive_rational(pos, u) and _positive_rational(-neg, u)
    if not sector:
        d = sp.diff(sigma, z)
        sector = checks["sigma(0) = 0"] is True and prove_positive(d.subs(z, u)) and prove_positive(d.subs(z, -u))
    checks["sector: z sigma(z) > 0 for z != 0"] = True if sector else _refuted_sector(pos, neg)
    bound = _triangle_bound(sigma, z)  # cheap: |sigma| <= sum |c_i| sup |f_i|
    if not bound:
        bound = all(prove_nonnegative(e) or _positive_rational(e, u) for e in (1 - pos, 1 + neg))
        if bound and not (prove_nonnegative(1 + pos) or prove_positive(pos)):
            bound = False
    if not bound:
        d = sp.diff(sigma, z)
        bound = (
            prove_nonnegative(d.subs(z, u))
            and prove_nonnegative(d.subs(z, -u))
            and bool(lim_p <= 1)
            and bool(lim_m >= -1)
            if (lim_p is not None and lim_m is not None and lim_p.is_number and lim_m.is_number)
            else False
        )
    if not bound:
        bound = _extrema_bound(sigma, z)
    checks["bounded: |sigma| <= 1"] = True if bound else None
    finite_limits = lim_p is not None and lim_m is not None and lim_p.is_finite and lim_m.is_finite
    # continuous on R with finite limits at +-oo: uniformly continuous
    # or structurally Lipschitz (a bounded wobble sin(k z) has no limit at +-oo)
    checks["uniformly continuous"] = (
        True if (continuous_on_R(sigma, z) and finite_limits) or _lipschitz(sigma, z) else None
    )
    return checks


def _extrema_bound(sigma, z) -> bool:
    """``-1 <= min sigma`` and ``max sigma <= 1`` on R from SymPy's calculus (critical points), when it can."""
    from sympy.calculus.util import maximum, minimum

    if sigma.has(sp.Abs, sp.Piecewise, sp.sign, sp.tanh, sp.atan, sp.erf):
        return False  # (monotone shapes are decided by the derivative route; critical points of these are slow)
    try:
        hi, lo = maximum(sigma, z, sp.S.Reals), minimum(sigma, z, sp.S.Reals)
    except Exception:  # no closed form of the critical points
        return False
    return bool(hi.is_number and lo.is_number and hi <= 1 and lo >= -1)


def _branches(sigma, z):
    pw = sp.piecewise_fold(sigma)
    if not isinstance(pw, sp.Piecewise) or pw.has(sp.Piecewise) and any(b.has(sp.Piecewise) for b, _ in pw.args):
        return None
    return _branch_sets(pw, z)


def _intervals(st):
    if isinstance(st, sp.FiniteSet):
        return []  # isolated points: measure zero, their values enter through the continuity at the joins
    if isinstance(st, sp.Interval):
        return [st]
    if isinstance(st, sp.Union) and all(isinstance(a, (sp.Interval, sp.FiniteSet)) for a in st.args):
        return [a for a in st.args if isinstance(a, sp.Interval)]
    return None


def _piecewise_checks(sigma, z):
    """(9) for a piecewise shape, branch by branch on its own interval (None when the branches are not intervals)."""
    br = _branches(sigma, z)
    if br is None:
        return None
    p = sp.Symbol("p", positive=True)
    pieces = []
    for e, st in br:
        iv = _intervals(st)
        if iv is None:
            return None
        pieces += [(e, i) for i in iv]
    s0 = sp.piecewise_fold(sigma).subs(z, 0)
    checks = {"sigma(0) = 0": True if s0 == 0 else (False if s0.is_number else None)}

    def param(i, lo_side):
        """z over the part of the interval i on one side of 0, as a function of p > 0 (or None if empty)."""
        a, b = (sp.Max(i.inf, 0), i.sup) if lo_side == "pos" else (i.inf, sp.Min(i.sup, 0))
        if not (a.is_number and b.is_number) or a >= b:
            return None
        if b is sp.oo:
            return a + p
        if a is sp.S.NegativeInfinity:
            return b - p
        return a + (b - a) * p / (1 + p)

    sector, bound, cont = True, True, True
    for e, i in pieces:
        for side, sgn in (("pos", 1), ("neg", -1)):
            zz = param(i, side)
            if zz is None:
                continue
            val = e.subs(z, zz)
            if not (prove_positive(sgn * val) or _positive_rational(sgn * val, p)):
                sector = False
            for b_ in (1 - val, 1 + val):
                if not (prove_nonnegative(b_) or _positive_rational(b_, p)):
                    bound = False
        if not continuous_on_R(e, z):
            cont = False
    # continuity at the joins: adjacent branches agree at every finite end point
    ends = sorted({x for _, i in pieces for x in (i.inf, i.sup) if x.is_finite}, key=float)
    for x0 in ends:
        vals = {sp.nsimplify(sp.simplify(e.subs(z, x0))) for e, i in pieces if x0 in sp.Interval(i.inf, i.sup)}
        if len(vals) > 1:
            cont = False
            checks["continuous at the joins"] = False
    # the limits at +-oo are those of the outermost branches
    top = [e for e, i in pieces if i.sup is sp.oo]
    bot = [e for e, i in pieces if i.inf is sp.S.NegativeInfinity]
    lim_p = _safe_limit(top[0], z, sp.oo) if len(top) == 1 else None
    lim_m = _safe_limit(bot[0], z, -sp.oo) if len(bot) == 1 else None
    finite = lim_p is not None and lim_m is not None and lim_p.is_finite and lim_m.is_finite
    checks["sector: z sigma(z) > 0 for z != 0"] = True if sector else None
    checks["bounded: |sigma| <= 1"] = True if bound else None
    checks["uniformly continuous"] = (
        True if (cont and finite) else (False if "continuous at the joins" in checks else None)
    )
    return checks


def _not_uniformly_continuous(sigma, z):
    """A proof that sigma is NOT uniformly continuous, or None.

    If ``sigma = A(z) + B(z) f(P(z))`` with ``f`` = sin or cos, ``P`` a polynomial of degree >= 2 and ``A``,
    ``B`` with finite limits at +oo, ``lim B != 0``: take ``P(z_n) = 2 pi n`` and ``P(z_n') = 2 pi n + pi``;
    ``z_n' - z_n -> 0`` (``P' -> oo``) while ``|sigma(z_n) - sigma(z_n')| -> 2 |lim B| > 0``.
    """
    e = sp.expand(sigma)
    for f in e.atoms(sp.sin, sp.cos):
        P = f.args[0]
        try:
            deg = sp.Poly(P, z).degree()
        except Exception:
            continue
        if deg < 2:
            continue
        B = e.coeff(f)
        A = sp.expand(e - B * f)
        if B == 0 or A.has(f) or B.has(f):
            continue
        la, lb = _safe_limit(A, z, sp.oo), _safe_limit(B, z, sp.oo)
        if la is not None and lb is not None and la.is_finite and lb.is_finite and lb != 0:
            return (
                f"not uniformly continuous: sigma = A + B {f.func.__name__}({sp.sstr(P)}) with lim B = {sp.sstr(lb)}; "
                f"z_n, z_n' with {sp.sstr(P)} = 2 pi n and 2 pi n + pi get arbitrarily close while "
                f"|sigma(z_n) - sigma(z_n')| -> {sp.sstr(2 * abs(lb))}"
            )
    return None


def _tri(v):
    return None if v is None else bool(v)


def _safe_limit(expr, z, where):
    try:
        lim = sp.limit(expr, z, where)
    except Exception:  # SymPy cannot take this limit: undecided
        return None
    return lim if (lim.is_number or lim.is_infinite) and not lim.has(sp.AccumBounds) else None


def _refuted_sector(pos, neg):
    if prove_negative(pos) or prove_negative(-neg):
        return False
    return None


_SAMPLE = sorted({s * m * 10.0**e for s in (1, -1) for m in (1.0, 2.5, 5.0, 7.5, 9.0) for e in range(-4, 4)} | {0.0})


def _sample_membership(sigma, z):
    """``[(condition, z)]`` refuted at a sample point evaluated with 50 digits (a float rounding never counts).

    sigma(0) != 0, z sigma(z) < 0 (strictly, beyond 1e-40), |sigma| > 1 + 1e-40; uniform continuity is never
    decided by samples.
    """
    import mpmath

    out = []
    tol = mpmath.mpf("1e-30")
    try:
        f = sp.lambdify([z], sigma, "mpmath")
    except Exception:  # not printable for mpmath: exact evaluation, point by point
        f = None

    def at(q):
        try:
            return mpmath.mpf(f(mpmath.mpf(q))) if f is not None else evaluate(sigma, {z: sp.Rational(repr(q))})
        except Exception:
            return None

    with mpmath.workdps(50):
        s0 = evaluate(sigma, {z: sp.Integer(0)})
        # 1e-12: a constant the code computed in floating point (tanh(0.5) as a float) is not an offset
        if s0 is not None and abs(s0) > sp.Float("1e-12", 50):
            out.append(("sigma(0) = 0", "0"))
        for x in _SAMPLE:
            if x == 0:
                continue
            q = mpmath.mpf(repr(x))
            val = at(x)
            if val is None:
                continue
            if q * val < -tol and not any(c[0].startswith("sector") for c in out):
                out.append(("sector: z sigma(z) > 0 for z != 0", f"{x:g}"))
            if abs(val) > 1 + tol and not any(c[0].startswith("bounded") for c in out):
                out.append(("bounded: |sigma| <= 1", f"{x:g}"))
    return out


def claim_saturation_in_S(family: Saturation) -> Claim:
    """A saturation family r sigma(z) is in S_{r,k} (9), decided for its expression (SymPy backend).

    Parameters
    ----------
    family : Saturation
        A saturation family of :mod:`toolkit.model.shaping` (``TANH``, ``RATIONAL``, or a user's).

    Returns
    -------
    Claim
        The membership claim of its unit shape (:func:`membership`), with the family's equation id for the
        built-in ones (``eq10a``, ``eq10b``).
    """
    z = _Z
    sigma = family.sigma(z, SYMPY)
    eq = family.equation.strip("()")
    return membership(
        sigma, z, name=family.name, equation=family.equation or "(9)", claim_id=f"eq{eq}" if eq else f"S/{family.name}"
    )


def claim_penalty_in_P() -> Claim:
    """(12) is in P_gamma (11): values and slopes at the joins, monotone, range [0, 1].

    Returns
    -------
    Claim
        A claim about the model (no subject); verdict ``holds`` or ``fails``.
    """
    with Stopwatch() as w:
        x = sp.Symbol("x", real=True)
        g = sp.Symbol("gamma", positive=True)
        pw = sp.piecewise_fold(penalty(x, g, ops=SYMPY))

        def piece(point):
            for expr, cond in pw.args:
                if sp.simplify(cond.subs(x, point)) == sp.true:
                    return expr
            raise AssertionError("no branch")  # pragma: no cover

        below, inner, above = piece(-g), piece(g / 2), piece(2 * g)
        d = sp.diff(inner, x)
        checks = {
            "delta = 0 for x < 0": below == 0,
            "delta = 1 for x > gamma": above == 1,
            "continuous at 0: inner(0) = 0": sp.simplify(inner.subs(x, 0)) == 0,
            "continuous at gamma: inner(gamma) = 1": sp.simplify(inner.subs(x, g)) == 1,
            "C1 at the joins: inner'(0) = inner'(gamma) = 0": sp.simplify(d.subs(x, 0)) == 0
            and sp.simplify(d.subs(x, g)) == 0,
            "monotone: inner' >= 0": prove_nonnegative(sp.simplify(d)),
            "max slope 2/gamma at gamma/2": sp.simplify(d.subs(x, g / 2) - 2 / g) == 0,
        }
        # Monotone from 0 to 1 implies the range [0, 1]; the slope bound gives uniform continuity.
        ok = all(checks.values())
    failed = [k for k, v in checks.items() if not v]
    return Claim(
        id="eq12",
        equation="(11), (12)",
        title="The penalty (12) is in P_gamma: C1, monotone, from 0 to 1",
        statement=r"\delta_\gamma(x) = \tfrac{1}{\gamma}\big(x - \tfrac{\gamma}{2\pi}\sin\tfrac{2\pi "
        r"x}{\gamma}\big) \text{ on } [0,\gamma] \in \mathcal{P}_\gamma",
        hypotheses=(r"\gamma > 0",),
        verdict=HOLDS if ok else FAILS,
        formula=sp.Eq(sp.Symbol("delta'(x)"), sp.simplify(d)),
        counterexample=None if ok else {"failed": failed},
        note="The range [0, 1] follows from monotonicity and the end values; |delta'| <= 2/gamma makes "
        "v_ref = v_des * delta uniformly continuous, as Section IV needs.",
        seconds=w.seconds,
    )


CLAIMS = (claim_sinc_integral, claim_sinc_limit, claim_penalty_in_P)
