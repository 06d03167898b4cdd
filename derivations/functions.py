"""Claims about the shaping functions: (16), (17); (10a), (10b) in S; (12) in P_gamma.

Membership in S (9) of a family ``r sigma(z)`` is proved by the route that
needs no sampling: ``sigma(0) = 0``, ``sigma' > 0`` everywhere (so
``z sigma(z) > 0`` for ``z != 0``), ``sigma(+-oo) = +-1`` (so ``|r sigma| < r``),
and ``sup |sigma'|`` finite (Lipschitz, hence uniformly continuous), the
supremum taken over the critical points of ``sigma'`` and the limits at infinity.
"""

from __future__ import annotations

import sympy as sp

from toolkit.ops import CASADI, NUMPY, SYMPY
from toolkit.shaping import Saturation, penalty

from .claims import FAILS, HOLDS, Claim, Stopwatch, prove_nonnegative, prove_positive

__all__ = ["claim_sinc_integral", "claim_sinc_limit", "claim_saturation_in_S", "claim_penalty_in_P", "CLAIMS"]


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
        ok = ok and sp.simplify(integral.subs(t, sp.Rational(7, 3)) - code.rewrite(sp.sin).subs(t, sp.Rational(7, 3))) == 0
    return Claim(
        id="eq16", equation="(16)", title="sin(t)/t is the integral of cos(s t) over [0, 1], smooth in t",
        statement=r"\frac{\sin\theta_e}{\theta_e} = \int_0^1 \cos(s\,\theta_e)\,ds",
        verdict=HOLDS if ok else FAILS, formula=sp.Eq(sp.Integral(sp.cos(s * t), (s, 0, 1)), integral),
        note="The integral of an entire function of t is entire, hence smooth; the code's sinc agrees "
             "with both branches of SymPy's result.",
        seconds=w.seconds,
    )


def claim_sinc_limit() -> Claim:
    """(17): lim sin(t)/t = 1, and every backend's sinc(0) is exactly 1."""
    import casadi as ca

    with Stopwatch() as w:
        t = sp.Symbol("theta_e", real=True)
        lim = sp.limit(sp.sin(t) / t, t, 0)
        z = ca.SX.sym("z")
        backends = {
            "numpy": float(NUMPY.sinc(0.0)),
            "sympy": SYMPY.sinc(sp.Integer(0)),
            "casadi": float(ca.Function("s", [z], [CASADI.sinc(z)])(0.0)),
        }
        ok = lim == 1 and all(v == 1 for v in backends.values())
    return Claim(
        id="eq17", equation="(17)", title="sin(t)/t tends to 1 at 0, and each backend's sinc(0) is exactly 1",
        statement=r"\lim_{\theta_e\to 0} \frac{\sin\theta_e}{\theta_e} = 1",
        verdict=HOLDS if ok else FAILS, formula=sp.Eq(sp.Limit(sp.sin(t) / t, t, 0), lim),
        counterexample=None if ok else {k: float(v) for k, v in backends.items()},
        note="Evaluated at 0 exactly in NumPy, SymPy and CasADi (the controller (15) runs at theta_e = 0).",
        seconds=w.seconds,
    )


def _sup_abs(expr, z):
    """sup |expr| over the real line: critical points and the limits at +-oo."""
    cands = [sp.limit(expr, z, sp.oo), sp.limit(expr, z, -sp.oo)]
    try:
        crit = sp.solve(sp.diff(expr, z), z)
    except NotImplementedError:
        return None
    cands += [expr.subs(z, c) for c in crit if c.is_real]
    vals = [sp.Abs(sp.simplify(c)) for c in cands]
    return sp.Max(*vals)


def claim_saturation_in_S(family: Saturation) -> Claim:
    """A saturation family r sigma(z) is in S_{r,k} (9), from its code with the SymPy backend."""
    with Stopwatch() as w:
        z = sp.Symbol("z", real=True)
        sigma = family.sigma(z, SYMPY)
        d = sp.diff(sigma, z)
        checks = {
            "sigma(0) = 0": sp.simplify(sigma.subs(z, 0)) == 0,
            "sigma' > 0 on R (strictly increasing, so z sigma(z) > 0 for z != 0)": prove_positive(d),
            "sigma(+oo) = 1": sp.limit(sigma, z, sp.oo) == 1,
            "sigma(-oo) = -1": sp.limit(sigma, z, -sp.oo) == -1,
        }
        lip = _sup_abs(d, z)
        checks["sup |sigma'| finite (Lipschitz, so uniformly continuous)"] = bool(lip is not None and lip.is_finite)
        ok = all(checks.values())
    failed = [k for k, v in checks.items() if not v]
    return Claim(
        id=f"eq{family.equation.strip('()') or family.name}", equation=family.equation or "(9)",
        title=f"The {family.name} saturation r sigma(k x) is in S_(r,k)",
        statement=rf"\phi_{{r,k}}(kx) = r\,{sp.latex(sigma.subs(z, sp.Symbol('kx')))} \in \mathcal{{S}}_{{r,k}}",
        hypotheses=(r"r > 0,\ k > 0",),
        verdict=HOLDS if ok else FAILS,
        formula=sp.Eq(sp.Symbol("phi'(z)/r"), sp.simplify(d)),
        counterexample=None if ok else {"failed": failed},
        numbers={"lipschitz_sigma": None if lip is None else float(lip)},
        note="Bounded by r since sigma is increasing with limits -1 and 1; sector condition from "
             "sigma(0) = 0 and sigma' > 0; Lipschitz constant r k sup|sigma'| = r k "
             f"{'?' if lip is None else sp.latex(lip)}.",
        seconds=w.seconds,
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
            "C1 at the joins: inner'(0) = inner'(gamma) = 0": sp.simplify(d.subs(x, 0)) == 0 and sp.simplify(d.subs(x, g)) == 0,
            "monotone: inner' >= 0": prove_nonnegative(sp.simplify(d)),
            "max slope 2/gamma at gamma/2": sp.simplify(d.subs(x, g / 2) - 2 / g) == 0,
        }
        # Monotone from 0 to 1 implies the range [0, 1]; the slope bound gives uniform continuity.
        ok = all(checks.values())
    failed = [k for k, v in checks.items() if not v]
    return Claim(
        id="eq12", equation="(11), (12)", title="The penalty (12) is in P_gamma: C1, monotone, from 0 to 1",
        statement=r"\delta_\gamma(x) = \tfrac{1}{\gamma}\big(x - \tfrac{\gamma}{2\pi}\sin\tfrac{2\pi x}{\gamma}\big) \text{ on } [0,\gamma] \in \mathcal{P}_\gamma",
        hypotheses=(r"\gamma > 0",),
        verdict=HOLDS if ok else FAILS,
        formula=sp.Eq(sp.Symbol("delta'(x)"), sp.simplify(d)),
        counterexample=None if ok else {"failed": failed},
        note="The range [0, 1] follows from monotonicity and the end values; |delta'| <= 2/gamma makes "
             "v_ref = v_des * delta uniformly continuous, as Section IV needs.",
        seconds=w.seconds,
    )


CLAIMS = (claim_sinc_integral, claim_sinc_limit, claim_penalty_in_P)
