"""Claims about the shaping functions: (16), (17); (10a), (10b) in S; (12) in P_gamma.

Membership in S (9) is decided per function expression (user functions too,
never by a family's name): see :func:`membership`. What SymPy cannot decide is
sampled and labelled "checked numerically".
"""

from __future__ import annotations

import sympy as sp

from toolkit.model.ops import CASADI, NUMPY, SYMPY
from toolkit.model.shaping import Saturation, penalty

from .claims import FAILS, HOLDS, NUMERIC, Claim, Stopwatch, prove_negative, prove_nonnegative, prove_positive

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
    """(16): sin(t)/t is the integral of cos(s t) over s in [0, 1]."""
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
    """(17): lim sin(t)/t = 1, and every backend's sinc(0) is exactly 1."""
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


_CONTINUOUS = (sp.tanh, sp.atan, sp.erf, sp.exp, sp.sin, sp.cos, sp.Abs, sp.sinc, sp.asinh, sp.erfc)


def continuous_on_R(expr, z) -> bool:
    """Structural proof that ``expr`` is continuous on the real line.

    Sums, products and compositions of functions continuous on R are continuous; a power with a
    negative or fractional exponent is continuous where its base is proved positive for every real z.
    """
    expr = sp.sympify(expr)
    if not expr.has(z):
        return bool(expr.is_finite is not False)
    if expr == z:
        return True
    if expr.is_Add or expr.is_Mul:
        return all(continuous_on_R(a, z) for a in expr.args)
    if expr.is_Pow:
        b, e = expr.args
        if e.has(z):
            return False
        if e.is_Integer and e >= 0:
            return continuous_on_R(b, z)
        u = sp.Symbol("u_", real=True)
        return continuous_on_R(b, z) and prove_positive(b.subs(z, u))
    if isinstance(expr, _CONTINUOUS):
        return all(continuous_on_R(a, z) for a in expr.args)
    return False


_MEMBERSHIP: dict = {}
BUILTIN_IDS = {}


def sigma_key(sigma, z) -> str:
    """Cache key of a unit shape: its expression in a fixed symbol."""
    return sp.srepr(sp.sympify(sigma).xreplace({z: _Z}))


_Z = sp.Symbol("z", real=True)


def membership(sigma, z=None, name: str = "sigma", equation: str = "(9)", claim_id: str | None = None) -> Claim:
    """``r sigma(z)`` is in ``S_{r,k}`` (9) for every ``r, k > 0``, decided for the expression ``sigma``.

    Symbolic route (verdict ``holds``), with ``u > 0``: ``sigma(0) = 0``; sector ``sigma(u) > 0 > sigma(-u)``;
    bound ``|sigma| <= 1`` from ``1 - sigma(u) >= 0`` and ``1 + sigma(-u) >= 0`` directly, or from
    ``sigma' >= 0`` on each half-line with limits ``+-1`` at ``+-oo``; uniform continuity from continuity on R
    (structural) and finite limits at ``+-oo`` (a continuous function with finite limits at both ends is
    uniformly continuous). A condition SymPy cannot decide is checked on a dense sample
    (:func:`toolkit.model.shaping.check_saturation`): no counterexample gives ``checked numerically``, one gives
    ``fails`` with the point. Results are cached per expression.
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
    """``(checks, undecided, refuted, verdict, seconds)`` for a unit shape in the fixed symbol ``z``."""
    with Stopwatch() as w:
        z = _Z
        u = sp.Symbol("u", positive=True)
        pos, neg = sigma.subs(z, u), sigma.subs(z, -u)
        lim_p, lim_m = _safe_limit(sigma, z, sp.oo), _safe_limit(sigma, z, -sp.oo)
        checks = {}
        checks["sigma(0) = 0"] = _tri(sp.simplify(sigma.subs(z, 0)) == 0 if sigma.subs(z, 0).is_number else None)
        sector = prove_positive(pos) and prove_positive(-neg)
        if not sector:
            d = sp.diff(sigma, z)
            sector = checks["sigma(0) = 0"] is True and prove_positive(d.subs(z, u)) and prove_positive(d.subs(z, -u))
        checks["sector: z sigma(z) > 0 for z != 0"] = True if sector else _refuted_sector(pos, neg)
        bound = prove_nonnegative(1 - pos) and prove_nonnegative(1 + neg)
        if not bound:
            d = sp.diff(sigma, z)
            bound = (
                prove_nonnegative(d.subs(z, u))
                and prove_nonnegative(d.subs(z, -u))
                and lim_p is not None
                and lim_m is not None
                and bool(lim_p <= 1)
                and bool(lim_m >= -1)
                if (lim_p is not None and lim_m is not None and lim_p.is_number and lim_m.is_number)
                else False
            )
        checks["bounded: |sigma| <= 1"] = True if bound else None
        finite_limits = lim_p is not None and lim_m is not None and lim_p.is_finite and lim_m.is_finite
        checks["uniformly continuous: continuous on R, finite limits at +-oo"] = (
            True if (continuous_on_R(sigma, z) and finite_limits) else None
        )
        undecided = [k for k, v in checks.items() if v is None]
        refuted = [k for k, v in checks.items() if v is False]
        sample = None
        if undecided or refuted:
            sample = _numeric_membership(sigma, z)
            for cond in sample.failed:
                refuted.append(f"{cond.name} (sample: at {cond.where}, {cond.detail})")
        if refuted:
            verdict = FAILS
        elif undecided:
            verdict = NUMERIC
        else:
            verdict = HOLDS
    return checks, tuple(undecided), tuple(refuted), verdict, w.seconds


def _tri(v):
    return None if v is None else bool(v)


def _safe_limit(expr, z, where):
    try:
        lim = sp.limit(expr, z, where)
    except Exception:  # SymPy cannot take this limit: undecided
        return None
    return lim if lim.is_number or lim.is_infinite else None


def _refuted_sector(pos, neg):
    if prove_negative(pos) or prove_negative(-neg):
        return False
    return None


def _numeric_membership(sigma, z):
    import numpy as np

    from toolkit.model.shaping import check_saturation

    f = sp.lambdify([z], sigma, ["scipy", "numpy"])

    def g(x):
        return np.broadcast_to(np.asarray(f(x), dtype=float), np.shape(x))

    return check_saturation(g, r=1.0, k=1.0, span=1e6)


def claim_saturation_in_S(family: Saturation) -> Claim:
    """A saturation family r sigma(z) is in S_{r,k} (9), decided for its expression (SymPy backend)."""
    z = _Z
    sigma = family.sigma(z, SYMPY)
    eq = family.equation.strip("()")
    return membership(
        sigma, z, name=family.name, equation=family.equation or "(9)", claim_id=f"eq{eq}" if eq else f"S/{family.name}"
    )


def claim_penalty_in_P() -> Claim:
    """(12) is in P_gamma (11): values and slopes at the joins, monotone, range [0, 1]."""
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
