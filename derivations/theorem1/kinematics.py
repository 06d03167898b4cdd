"""Claims about the model: (1) and (3) give (4); property (5) of S."""

from __future__ import annotations

import sympy as sp

from toolkit.model.ops import SYMPY
from toolkit.model.unicycle import error_dynamics, tracking_error, vector_field

from ..engine.claim import FAILS, HOLDS, Claim, Stopwatch

__all__ = ["claim_error_dynamics", "claim_skew_property", "CLAIMS"]


def claim_error_dynamics() -> Claim:
    """(4) follows from (1) and (3): differentiate (3) along two unicycles and compare.

    Returns
    -------
    Claim
        Id ``"eq4"``; verdict ``holds`` or ``fails`` (with the residual).
    """
    with Stopwatch() as w:
        t = sp.Symbol("t", real=True)
        v, omega, v_r, omega_r = sp.symbols("v omega v_ref omega_ref", real=True)
        x, y, th = (sp.Function(n, real=True)(t) for n in ("x", "y", "theta"))
        xr, yr, thr = (sp.Function(n, real=True)(t) for n in ("x_ref", "y_ref", "theta_ref"))
        e = tracking_error(x, y, th, xr, yr, thr, ops=SYMPY, wrap=False)
        robot = vector_field(t, (x, y, th), (v, omega), ops=SYMPY)  # (1) for the robot ...
        ref = (v_r * sp.cos(thr), v_r * sp.sin(thr), omega_r)  # ... and for the reference (2)
        rates = {sp.Derivative(q, t): f for q, f in zip((x, y, th), robot)}
        rates.update({sp.Derivative(q, t): f for q, f in zip((xr, yr, thr), ref)})
        de = [sp.diff(ei, t).subs(rates) for ei in e]
        claimed = error_dynamics(*e, v, omega, v_r, omega_r, ops=SYMPY)
        residual = [sp.simplify(sp.expand_trig(sp.expand(d - c))) for d, c in zip(de, claimed)]
        ok = all(r == 0 for r in residual)
    return Claim(
        id="eq4",
        equation="(1), (3) => (4)",
        title="The error dynamics (4) follow from the kinematics (1) and the error transform (3)",
        statement=r"\frac{d}{dt}\,T(\theta)\,(p_{\mathrm{ref}} - p) = \text{(4)} \text{ along (1) for robot "
        r"and reference}",
        hypotheses=(
            r"\dot p = (v\cos\theta, v\sin\theta, \omega),\ \dot p_{\mathrm{ref}} = "
            r"(v_{\mathrm{ref}}\cos\theta_{\mathrm{ref}}, v_{\mathrm{ref}}\sin\theta_{\mathrm{ref}}, "
            r"\omega_{\mathrm{ref}})",
        ),
        verdict=HOLDS if ok else FAILS,
        formula=sp.Eq(
            sp.Matrix([sp.Derivative(sp.Function(n)(t), t) for n in ("x_e", "y_e", "theta_e")]),
            sp.Matrix(error_dynamics(*sp.symbols("x_e y_e theta_e"), v, omega, v_r, omega_r, ops=SYMPY)),
        ),
        residual=None if ok else sp.Matrix(residual),
        note="Differentiated symbolically from toolkit.model.unicycle.tracking_error and compared with "
        "toolkit.model.unicycle.error_dynamics; residual simplified to 0 componentwise.",
        seconds=w.seconds,
    )


def claim_skew_property() -> Claim:
    """(5): x^T S x = 0 for the S of (4b).

    Returns
    -------
    Claim
        Id ``"eq5"``; verdict ``holds`` or ``fails``.
    """
    with Stopwatch() as w:
        a, b = sp.symbols("a b", real=True)
        S = sp.Matrix([[0, -1], [1, 0]])
        X = sp.Matrix([a, b])
        q = sp.expand((X.T * S * X)[0])
        # S as the code uses it: the omega terms of (4a) are omega * (y_e, -x_e) = -omega S e.
        dx, dy, _ = error_dynamics(a, b, 0, 0, sp.Symbol("omega"), 0, 0, ops=SYMPY)
        code_S = sp.expand(a * dx + b * dy)
        ok = q == 0 and code_S == 0
    return Claim(
        id="eq5",
        equation="(5)",
        title="The skew-symmetric S has x^T S x = 0",
        statement=r"x^{T} S x \equiv 0,\quad S = \begin{bmatrix}0 & -1\\ 1 & 0\end{bmatrix}",
        verdict=HOLDS if ok else FAILS,
        formula=sp.Eq(
            sp.MatrixSymbol("x", 2, 1).T * sp.MatrixSymbol("S", 2, 2) * sp.MatrixSymbol("x", 2, 1), sp.ZeroMatrix(1, 1)
        ),
        residual=None if ok else sp.Matrix([q, code_S]),
        note="Also checked on the code: the omega terms of (4a) contribute e^T(-omega S e) = 0.",
        seconds=w.seconds,
    )


CLAIMS = (claim_error_dynamics, claim_skew_property)
