"""The closed loop (4) + the law, symbolically, and how an identity about it is decided and reported.

Every expression comes from the controller's own code evaluated with the SymPy backend:
``controller(...)`` for the law, ``controller.lyapunov`` for V, ``controller.dissipation`` for the claimed
right-hand side of dV/dt. The claims work for any object with that protocol (the baselines too). Shared by
the claims (20), (25) (:mod:`derivations.theorem1.dissipation`) and (27) (:mod:`derivations.theorem1.convergence`).
"""

from __future__ import annotations

import sympy as sp

from toolkit.model.ops import SYMPY
from toolkit.model.unicycle import error_dynamics

from ..engine.claim import FAILS, HOLDS, NUMERIC
from ..engine.extras import extras_in
from ..engine.forms import SYM
from ..engine.identities import decide_zero

__all__ = [
    "closed_loop_rates",
    "decide_law_identity",
    "identity_note",
    "law_identity_note",
    "is_kostic_like",
    "IDENTITY",
]


IDENTITY = {"proved": HOLDS, "refuted": FAILS, "numeric": NUMERIC}


def identity_note(status, what, wrong):
    """The note of an identity claim: how it was decided (see :mod:`derivations.engine.identities`)."""
    if status == "proved":
        return (
            f"Exact: the residual {what} reduces to 0 in a canonical form (roots as symbols modulo R^2 = A, "
            "sinc(t) = sin(t)/t with t = 0 apart, one angle per variable, branches of where apart)."
        )
    if status == "refuted":
        return f"The residual {what} is nonzero at the counterexample point (50 digits): {wrong}."
    return (
        f"SymPy could not reduce the residual {what} to 0, and it vanishes (50 digits) at every sampled point: "
        "checked numerically, not proved."
    )


def closed_loop_rates(controller):
    """``(v, omega)`` and the error rates (4) under ``controller``, symbolically.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.

    Returns
    -------
    (v, omega) : (sympy expression, sympy expression)
        The law at ``(x_e, y_e, theta_e, v_ref, omega_ref)`` of :data:`~derivations.engine.forms.SYM`.
    rates : tuple of sympy expression
        ``(dx_e/dt, dy_e/dt, dtheta_e/dt)`` of (4) under the law.
    """
    x, y, th = SYM.errors
    v_r, w_r = SYM.refs
    v, w = controller(x, y, th, v_r, w_r, ops=SYMPY)
    return (v, w), error_dynamics(x, y, th, v, w, v_r, w_r, ops=SYMPY)


def _undefined_when_aligned(law, exact_law):
    """A state on the plane theta_e = 0 where the law that runs is undefined, or None.

    The sinc rewrite excludes theta_e = 0; a law written ``sin(theta_e)/theta_e`` is 0/0 there, so the closed
    loop, dV/dt and (25) do not exist for an aligned robot (the paper's sinc(0) = 1 is a side condition of
    (20)). Refuted only when both the exact law (SymPy: NaN or a pole at theta_e = 0) and the NumPy law (a
    non-finite output at the point) say so.
    """
    import numpy as np

    from toolkit.model.ops import NUMPY

    x, y, th = SYM.errors
    v_r, w_r = SYM.refs
    point = {
        x: sp.Rational(1, 10),
        y: sp.Rational(1, 10),
        th: sp.Integer(0),
        v_r: sp.Rational(1, 20),
        w_r: sp.Rational(1, 10),
    }
    try:
        exact_out = exact_law(x, y, th, v_r, w_r, ops=SYMPY)
        bad = [
            k for k, e in zip(("v", "omega"), exact_out) if sp.sympify(e).subs(point).has(sp.nan, sp.zoo, sp.oo, -sp.oo)
        ]
    except Exception:  # the exact law cannot be evaluated there: nothing shown
        return None
    if not bad:
        return None
    with np.errstate(all="ignore"):
        try:
            out = law(*(np.float64(float(point[s])) for s in (x, y, th, v_r, w_r)), ops=NUMPY)
        except (ZeroDivisionError, FloatingPointError):
            out = (np.nan, np.nan)
    if all(np.isfinite(np.asarray(o, dtype=float)).all() for o in out):
        return None
    return {**{str(s): float(v) for s, v in point.items()}, "undefined": bad}


def domain_of(law):
    """The law's declared hypotheses (D) and the Region they cut from R (for identities decided on D)."""
    from toolkit.controllers.hypotheses import law_hypotheses

    from ..engine.regions import Region

    try:
        dom = law_hypotheses(law, invalid="skip")
        return Region(law.v_max, law.omega_max, dom)
    except Exception:  # symbolic or unreadable hypotheses: R's own cases
        return None


def decide_law_identity(expr, law, exact_law):
    """:func:`decide_zero` on D (each sign case of its references; samples inside R and the hypotheses, far
    states too), with theta_e = 0 checked, then, where that stays numeric, the law itself on the plane
    theta_e = 0: ``(status, residual, point, undefined)``. A law undefined there refutes, ``point`` its state."""
    region = domain_of(law)
    kw = {}
    if region is not None:
        kw["cases"] = region.d_cases
        if region.numeric:
            vm, wm = float(region.v_max), float(region.omega_max)
            kw["refs"] = {SYM.v_ref: sp.Rational(vm), SYM.omega_ref: sp.Rational(wm)}

            def accept(pt):
                v, w = float(pt.get(SYM.v_ref, 0)), float(pt.get(SYM.omega_ref, 0))
                return abs(v) < vm and abs(w) < wm and all(bool(h.holds_at(v, w)) for h in region.domain)

            kw["accept"] = accept
    # sinc(t) = sin(t)/t excludes t = 0: theta_e, and the law's time t (and accelerations), are checked at 0 apart
    status, residual, point = decide_zero(expr, at_zero=(SYM.theta_e, *extras_in(expr)), **kw)
    undefined = _undefined_when_aligned(law, exact_law) if status == "numeric" else None
    if undefined is not None:
        status, point = "refuted", undefined
    return status, residual, point, undefined


def law_identity_note(status, undefined, claim, what, wrong):
    """The note of (20) or (25): the law undefined at theta_e = 0, or how the identity was decided."""
    if undefined is None:
        return identity_note(status, what, wrong)
    return (
        f"The law is undefined at theta_e = 0: {' and '.join(undefined['undefined'])} is 0/0 (NaN) at (x_e, y_e, "
        f"theta_e) = ({undefined['x_e']:g}, {undefined['y_e']:g}, 0), in the exact law and in the NumPy law that "
        f"runs, so {claim} fails for every aligned robot. Write sinc(theta_e) (value 1 at 0, (15b)), not "
        "sin(theta_e)/theta_e."
    )


def is_kostic_like(controller) -> bool:
    from toolkit.controllers.base import Form15

    return isinstance(controller, Form15)
