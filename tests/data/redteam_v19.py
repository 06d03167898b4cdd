"""Red-team corpus for claim (19): V(0) = 0, V > 0 for e != 0, V -> oo as |e| -> oo.

Kostic et al. (CDC 2009), proof of Theorem 1: V of (19) is "positive definite and proper". Claim (19)
(``derivations.theorem1.candidate.claim_lyapunov_candidate``) checks that for any subject with a ``lyapunov``
method, on e = (x_e, y_e, theta_e) in R^3 (``theta_domain="real"``, theta_e not wrapped) or on theta_e in (-pi, pi]
with properness asked in e_xy only (``theta_domain="circle"``).

This corpus complements ``side_conditions.py`` (none of its cases is repeated here). Each :class:`Case`
gives the verdict the mathematics demands (``"fails"`` or ``"holds"``), the side condition violated, the named
check of claim (19) that must fail (where one of the named checks is the one violated), and, for a case
that fails, an exact counterexample: ``state`` (x_e, y_e, theta_e as exact SymPy numbers, where V <= 0) or,
for V(0) != 0, ``state=None`` and the parameter values ``params`` at which V(0) != 0. ``params`` maps a
parameter's name to an exact value that satisfies the parameter's declared assumptions (positive, negative,
nonzero, real): claim (19) for a symbolic V is a statement for every admissible value, so one admissible value
where it is false refutes it.

Unless a case says otherwise V = V_xy(rho) + V_theta(theta_e) with rho = x_e^2 + y_e^2, V_xy the one of (19)
for (32), (11/20)(sqrt(1 + 400 rho) - 1), and V_theta = theta_e^2 / 2 (which is 0 at theta_e = 0).

The verdicts were derived by hand from (19) and elementary calculus, not from the checker's output.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import sympy as sp

from toolkit.model.ops import NUMPY

R = sp.Rational
KY_OVER_KXY = R(11, 20)

#: The named checks of claim (19) (the same strings as in ``side_conditions.py``).
V0 = "V(0) = 0"
XY_SINGLE_ZERO = "V_xy(rho) > 0 for rho > 0, = 0 at 0"
XY_PROPER = "V_xy -> oo as |e_xy| -> oo (proper)"
TH_SINGLE_ZERO_R = "V_theta > 0 on R minus 0, = 0 at 0"
TH_SINGLE_ZERO_CIRCLE = "V_theta > 0 on (-pi, pi] minus 0, = 0 at 0"
TH_PROPER = "V_theta -> oo as |theta_e| -> oo (proper on R^3)"
PROBES = "V > 0 at the probes"


@dataclass(frozen=True)
class Case:
    name: str
    domain: str  # "real" or "circle": the theta_domain of claim (19)
    factory: Callable[[], object]
    verdict: str  # "fails" or "holds": the verdict the mathematics demands
    condition: str  # the side condition violated ("none" for a control)
    why: str
    check: str = ""  # the named check of claim (19) that must fail (is false)
    state: dict | None = None  # fails: exact (x_e, y_e, theta_e) with V <= 0 there; None: V(0) != 0
    params: dict = field(default_factory=dict)  # parameter name -> admissible exact value of the counterexample


class VOnly:
    """A subject that provides only ``lyapunov`` (all that claim (19) reads): ``V = f(x_e, y_e, theta_e)``."""

    def __init__(self, f: Callable):
        self._f = f

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self._f(x_e, y_e, theta_e, ops)


def _v_xy19(x_e, y_e, ops):
    return KY_OVER_KXY * (ops.sqrt(1 + 400 * (x_e**2 + y_e**2)) - 1)


def _v(theta=None, rho=None, extra=None):
    """V = V_xy + V_theta + extra. ``theta(t, ops)``; ``rho(r, ops)`` with r = x_e^2 + y_e^2; ``extra()``."""

    def f(x, y, t, ops):
        xy = _v_xy19(x, y, ops) if rho is None else rho(x**2 + y**2, ops)
        th = t**2 / 2 if theta is None else theta(t, ops)
        return xy + th + (0 if extra is None else extra())

    return f


def _s(x=0, y=0, t=0):
    return {"x_e": sp.sympify(x), "y_e": sp.sympify(y), "theta_e": sp.sympify(t)}


K_POS = sp.Symbol("k", positive=True)
K_NEG = sp.Symbol("k", negative=True)
K_NONZERO = sp.Symbol("k", nonzero=True)
K_REAL = sp.Symbol("k", real=True)

# ------------------------------------------------------------------ V(0) != 0, with and without parameters

CASES_V0 = [
    Case(
        "v19-offset-negative-param",
        "real",
        lambda: VOnly(_v(extra=lambda: K_NEG)),
        "fails",
        "V(0) = 0",
        "V = (19) + k with k declared negative: V(0) = k < 0 for every admissible k (k = -1: V(0) = -1), and V < 0 "
        "near the origin too.",
        check=V0,
        params={"k": -1},
    ),
    Case(
        "v19-offset-nonzero-param",
        "real",
        lambda: VOnly(_v(extra=lambda: K_NONZERO)),
        "fails",
        "V(0) = 0",
        "V = (19) + k with k declared nonzero (real): V(0) = k != 0 for every admissible k (k = 1: V(0) = 1).",
        check=V0,
        params={"k": 1},
    ),
    Case(
        "v19-offset-square-plus-one",
        "real",
        lambda: VOnly(_v(extra=lambda: K_REAL**2 + 1)),
        "fails",
        "V(0) = 0",
        "V = (19) + k^2 + 1 with k real: V(0) = k^2 + 1 >= 1 for every k (k = 0: V(0) = 1).",
        check=V0,
        params={"k": 0},
    ),
    Case(
        "v19-offset-vanishes-only-at-k-1",
        "real",
        lambda: VOnly(_v(extra=lambda: (K_POS - 1) ** 2)),
        "fails",
        "V(0) = 0",
        "V = (19) + (k - 1)^2 with k positive: V(0) = (k - 1)^2 is 0 for k = 1 only; k = 2 is admissible and "
        "V(0) = 1 there, so the claim 'for every k > 0' is false.",
        check=V0,
        params={"k": 2},
    ),
    Case(
        "v19-offset-exp-param",
        "real",
        lambda: VOnly(_v(extra=lambda: sp.exp(K_REAL))),
        "fails",
        "V(0) = 0",
        "V = (19) + exp(k) with k real: V(0) = e^k > 0 for every k (k = 0: V(0) = 1).",
        check=V0,
        params={"k": 0},
    ),
    Case(
        "v19-offset-abs-minus-k",
        "real",
        lambda: VOnly(_v(extra=lambda: sp.sqrt(K_REAL**2) - K_REAL)),
        "fails",
        "V(0) = 0",
        "V = (19) + sqrt(k^2) - k with k real: V(0) = |k| - k is 0 for k >= 0 but 2 at the admissible k = -1.",
        check=V0,
        params={"k": -1},
    ),
    Case(
        "v19-missing-constant",
        "real",
        lambda: VOnly(lambda x, y, t, ops: KY_OVER_KXY * ops.sqrt(1 + 400 * (x**2 + y**2)) + t**2 / 2),
        "fails",
        "V(0) = 0",
        "(19) without its constant -k_y/k_xy: V(0) = 11/20. Positive and proper, dV/dt unchanged.",
        check=V0,
    ),
]

# ------------------------------------------------------------------ parameters in the e_xy part

CASES_PARAM = [
    Case(
        "v19-xy-gain-real-negative",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: K_REAL * r)),
        "fails",
        "V_xy > 0 for rho > 0 (for every admissible k)",
        "V = k |e_xy|^2 + theta^2/2 with k only real: k = -1 is admissible and V(1, 0, 0) = -1 < 0.",
        check=XY_SINGLE_ZERO,
        state=_s(1, 0, 0),
        params={"k": -1},
    ),
    Case(
        "v19-xy-gain-squared-real",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: K_REAL**2 * r)),
        "fails",
        "V_xy > 0 for rho > 0 (for every admissible k)",
        "V = k^2 |e_xy|^2 + theta^2/2 with k real: k = 0 is admissible and V(1, 0, 0) = 0 (V does not depend on "
        "e_xy at all; also not proper).",
        check=XY_SINGLE_ZERO,
        state=_s(1, 0, 0),
        params={"k": 0},
    ),
    Case(
        "v19-xy-gain-squared-nonzero-control",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: K_NONZERO**2 * r)),
        "holds",
        "none",
        "Control: V = k^2 |e_xy|^2 + theta^2/2 with k nonzero (real): k^2 > 0, so V is positive definite and "
        "proper for every admissible k.",
    ),
    Case(
        "v19-theta-quartic-param-control",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 / 2 + K_POS * t**4)),
        "holds",
        "none",
        "Control: V = (19) + k theta^4 with k positive: V_theta = theta^2/2 + k theta^4 >= theta^2/2, zero only at 0, "
        "strictly monotone in |theta| and proper, for every k > 0.",
    ),
]

# ------------------------------------------------------------------ V_theta: second zeros and negative regions on R

CASES_THETA = [
    Case(
        "v19-theta-double-zero-right-rational",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t - R(2, 3)) ** 2)),
        "fails",
        "V_theta > 0 for theta_e > 0",
        "V_theta = theta^2 (theta - 2/3)^2: V(0, 0, 2/3) = 0, a second zero on the right (no probe there); on the "
        "left V_theta' = 2 theta (theta - 2/3)(2 theta - 2/3) < 0, so only the right side fails.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=R(2, 3)),
    ),
    Case(
        "v19-theta-double-zero-irrational",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t**2 - 2 * t - 1) ** 2)),
        "fails",
        "V_theta > 0 for theta_e != 0",
        "V_theta = theta^2 (theta^2 - 2 theta - 1)^2: zeros at theta = 1 +- sqrt 2 (roots of a quadratic): "
        "V(0, 0, 1 + sqrt 2) = 0 and V(0, 0, 1 - sqrt 2) = 0.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=1 + sp.sqrt(2)),
    ),
    Case(
        "v19-theta-square-minus-c-factor",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t**2 - 2) ** 2)),
        "fails",
        "V_theta > 0 for theta_e != 0",
        "V_theta = theta^2 (theta^2 - 2)^2: second zeros at theta = +- sqrt 2 on both sides: V(0, 0, -sqrt 2) = 0.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=-sp.sqrt(2)),
    ),
    Case(
        "v19-theta-double-zero-below-minus-pi-real",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t + R(7, 2)) ** 2)),
        "fails",
        "V_theta > 0 for theta_e < -pi",
        "V_theta = theta^2 (theta + 7/2)^2: V(0, 0, -7/2) = 0 with -7/2 < -pi: on R (theta_e not wrapped) a second "
        "zero.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=R(-7, 2)),
    ),
    Case(
        "v19-theta-one-minus-cos-third-real",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: 1 - ops.cos(t / 3))),
        "fails",
        "V_theta > 0 for theta_e != 0 (and V_theta -> oo)",
        "V_theta = 1 - cos(theta/3): zero at theta = 6 pi k; V(0, 0, 6 pi) = 0 (6 pi is none of the 2 pi, 4 pi "
        "probes). Also bounded by 2, so not proper.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=6 * sp.pi),
    ),
    Case(
        "v19-theta-one-minus-sin-zero",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (1 - ops.sin(t)))),
        "fails",
        "V_theta > 0 for theta_e != 0",
        "V_theta = theta^2 (1 - sin theta) >= 0 with zeros at pi/2 + 2 pi k (a transcendental equation): "
        "V(0, 0, pi/2) = 0 (and not proper: V_theta = 0 at pi/2 + 2 pi k, k -> oo).",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=sp.pi / 2),
    ),
    Case(
        "v19-theta-sin-negative-real",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t * ops.sin(t))),
        "fails",
        "V_theta > 0 for theta_e != 0",
        "V_theta = theta sin theta: even, positive on 0 < |theta| < pi, 0 at pi, negative on (pi, 2 pi): "
        "V(0, 0, 3 pi/2) = -3 pi/2.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=3 * sp.pi / 2),
    ),
    Case(
        "v19-theta-negative-right-only",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t**2 - t + R(1, 5)))),
        "fails",
        "V_theta > 0 for theta_e > 0",
        "V_theta = theta^2 (theta^2 - theta + 1/5) < 0 on ((5 - sqrt 5)/10, (5 + sqrt 5)/10) = (0.276, 0.724): "
        "V(0, 0, 3/5) = (9/25)(-1/25) = -9/625. Positive for theta < 0, proper.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=R(3, 5)),
    ),
    Case(
        "v19-theta-negative-between",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * ((t - 2) ** 2 - R(1, 4)))),
        "fails",
        "V_theta > 0 for theta_e > 0",
        "V_theta = theta^2 ((theta - 2)^2 - 1/4) < 0 between 3/2 and 5/2 (0 at both): V(0, 0, 2) = -1. Positive "
        "on (0, 3/2) and for theta < 0.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=2),
    ),
    Case(
        "v19-theta-cubic-left",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**4 + t**3)),
        "fails",
        "V_theta > 0 for theta_e < 0",
        "V_theta = theta^3 (theta + 1): the leading term at 0 is theta^3, negative just left of 0, on (-1, 0): "
        "V(0, 0, -2/3) = 16/81 - 24/81 = -8/81.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=R(-2, 3)),
    ),
    Case(
        "v19-theta-to-minus-infinity",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 - t**4)),
        "fails",
        "V_theta > 0 for |theta_e| > 1, V_theta -> oo",
        "V_theta = theta^2 (1 - theta^2): 0 at +-1, negative beyond and -> -oo: V(0, 0, 2) = -12.",
        check=TH_SINGLE_ZERO_R,
        state=_s(t=2),
    ),
    Case(
        "v19-theta-arctan-bounded",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: sp.atan(t) ** 2)),
        "fails",
        "V_theta -> oo as |theta_e| -> oo",
        "V_theta = atan(theta)^2: 0 only at 0, increasing in |theta|, but -> pi^2/4 both ways: V is bounded along "
        "the theta_e axis (no state with V <= 0).",
        check=TH_PROPER,
    ),
    Case(
        "v19-theta-gaussian-bounded",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: 1 - ops.exp(-(t**2)))),
        "fails",
        "V_theta -> oo as |theta_e| -> oo",
        "V_theta = 1 - exp(-theta^2) -> 1: positive definite, not proper.",
        check=TH_PROPER,
    ),
]

# ------------------------------------------------------------------ V_xy(rho): second zeros, negative regions

CASES_XY = [
    Case(
        "v19-xy-negative-between",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: r * (r - 1) * (r - 2))),
        "fails",
        "V_xy > 0 for rho > 0",
        "V_xy = rho (rho - 1)(rho - 2) < 0 for 1 < rho < 2: rho = 3/2 at (x_e, y_e) = (1, sqrt 2/2): "
        "V(1, sqrt 2/2, 0) = (3/2)(1/2)(-1/2) = -3/8.",
        check=XY_SINGLE_ZERO,
        state=_s(1, sp.sqrt(2) / 2, 0),
    ),
    Case(
        "v19-xy-negative-near-zero",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: r**2 - r / 10)),
        "fails",
        "V_xy > 0 for rho > 0",
        "V_xy = rho (rho - 1/10) < 0 on (0, 1/10) (the probes x_e = 1/2, y_e = -1/3 give rho = 1/4, 1/9 > 1/10): "
        "V(1/4, 0, 0) = 1/256 - 1/160 = -3/1280.",
        check=XY_SINGLE_ZERO,
        state=_s(R(1, 4), 0, 0),
    ),
    Case(
        "v19-xy-double-zero-irrational",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: r * (r**2 - 3) ** 2)),
        "fails",
        "V_xy > 0 for rho > 0",
        "V_xy = rho (rho^2 - 3)^2: second zero at rho = sqrt 3, |e_xy| = 3^(1/4): V(3^(1/4), 0, 0) = 0.",
        check=XY_SINGLE_ZERO,
        state=_s(sp.root(3, 4), 0, 0),
    ),
    Case(
        "v19-xy-sqrt-second-zero",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: ops.sqrt(1 + r) - 1 - r / 4)),
        "fails",
        "V_xy > 0 for rho > 0 (and V_xy -> oo)",
        "V_xy = sqrt(1 + rho) - 1 - rho/4: 0 at rho = 0 and rho = 8 (sqrt 9 = 3 = 1 + 2), negative beyond and "
        "-> -oo: V(2, 2, 0) = 0 (and V(3, sqrt 6, 0) = -3/4).",
        check=XY_SINGLE_ZERO,
        state=_s(2, 2, 0),
    ),
    Case(
        "v19-xy-19-times-square",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: KY_OVER_KXY * (ops.sqrt(1 + 400 * r) - 1) * (r - 2) ** 2)),
        "fails",
        "V_xy > 0 for rho > 0",
        "V_xy = (19)'s V_xy times (rho - 2)^2: a circle of second zeros |e_xy|^2 = 2: V(1, 1, 0) = 0.",
        check=XY_SINGLE_ZERO,
        state=_s(1, 1, 0),
    ),
    Case(
        "v19-xy-decays",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: r * ops.exp(-r))),
        "fails",
        "V_xy -> oo",
        "V_xy = rho e^-rho: positive for rho > 0 (not monotone: maximum 1/e at rho = 1) but -> 0 as rho -> oo.",
        check=XY_PROPER,
    ),
    Case(
        "v19-xy-arctan-bounded",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: sp.atan(r))),
        "fails",
        "V_xy -> oo",
        "V_xy = atan(rho): increasing, 0 only at 0, but -> pi/2.",
        check=XY_PROPER,
    ),
    Case(
        "v19-mixed-semidefinite",
        "real",
        lambda: VOnly(lambda x, y, t, ops: (x - t) ** 2 + y**2),
        "fails",
        "V > 0 for e != 0",
        "V = (x_e - theta_e)^2 + y_e^2 does not split into V_xy + V_theta; it vanishes on the line x_e = theta_e, "
        "y_e = 0: V(1, 0, 1) = 0 (and is not proper along it).",
        state=_s(1, 0, 1),
    ),
]

# ------------------------------------------------------------------ controls on R

CASES_CONTROL = [
    Case(
        "v19-xy-exp-control",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: ops.exp(r) - 1)),
        "holds",
        "none",
        "Control: V_xy = e^rho - 1: 0 at 0, strictly increasing, unbounded.",
    ),
    Case(
        "v19-xy-sqrt-plus-linear-control",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: ops.sqrt(1 + r) - 1 + r)),
        "holds",
        "none",
        "Control: V_xy = sqrt(1 + rho) - 1 + rho: strictly increasing (derivative 1/(2 sqrt(1 + rho)) + 1 > 0), "
        "0 at 0, unbounded.",
    ),
    Case(
        "v19-xy-quartic-complex-roots-control",
        "real",
        lambda: VOnly(_v(rho=lambda r, ops: r**2 * (r**2 - r + 1) + r)),
        "holds",
        "none",
        "Control: V_xy = rho^2 (rho^2 - rho + 1) + rho; rho^2 - rho + 1 has only the complex roots "
        "(1 +- i sqrt 3)/2, so V_xy > 0 for rho > 0, and it is unbounded.",
    ),
    Case(
        "v19-theta-complex-roots-control",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t**2 + t + 1))),
        "holds",
        "none",
        "Control: V_theta = theta^2 (theta^2 + theta + 1): the extra roots (-1 +- i sqrt 3)/2 are complex; "
        "V_theta' = theta (4 theta^2 + 3 theta + 2) has the sign of theta; proper.",
    ),
    Case(
        "v19-theta-complex-roots-not-monotone-control",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * ((t - 2) ** 2 + R(1, 10)))),
        "holds",
        "none",
        "Control: V_theta = theta^2 ((theta - 2)^2 + 1/10) > 0 for theta != 0 (extra roots 2 +- i/sqrt 10), "
        "proper, but not monotone on theta > 0: V_theta' = 2 theta (2 theta^2 - 6 theta + 41/10) vanishes at "
        "theta = (15 +- 2 sqrt 5)/10 (a local max and min, V_theta > 0 there): monotonicity alone proves nothing.",
    ),
    Case(
        "v19-theta-minus-sin-squared-control",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 - ops.sin(t) ** 2)),
        "holds",
        "none",
        "Control: V_theta = theta^2 - sin^2 theta = (|theta| - |sin theta|)(|theta| + |sin theta|) > 0 for "
        "theta != 0 (|sin theta| < |theta|), >= theta^2 - 1 -> oo.",
    ),
    Case(
        "v19-theta-log-only-control",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: sp.log(1 + t**2))),
        "holds",
        "none",
        "Control: V_theta = log(1 + theta^2): 0 only at 0, increasing in |theta|, unbounded (slowly).",
    ),
    Case(
        "v19-theta-cosh-control",
        "real",
        lambda: VOnly(_v(theta=lambda t, ops: (ops.exp(t) + ops.exp(-t)) / 2 - 1)),
        "holds",
        "none",
        "Control: V_theta = cosh(theta) - 1 = 2 sinh^2(theta/2): 0 only at 0, derivative sinh(theta) has the sign of "
        "theta, unbounded.",
    ),
]

# ------------------------------------------------------------------ the circle domain theta_e in (-pi, pi]

CASES_CIRCLE = [
    Case(
        "v19-theta-double-zero-below-minus-pi-circle",
        "circle",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t + R(7, 2)) ** 2)),
        "holds",
        "none",
        "Control: the second zero -7/2 of theta^2 (theta + 7/2)^2 lies outside (-pi, pi]; on the circle domain "
        "V_theta is 0 only at 0 (fails on R: v19-theta-double-zero-below-minus-pi-real).",
    ),
    Case(
        "v19-theta-one-minus-cos-third-circle",
        "circle",
        lambda: VOnly(_v(theta=lambda t, ops: 1 - ops.cos(t / 3))),
        "holds",
        "none",
        "Control: on (-pi, pi], theta/3 is in (-pi/3, pi/3], where 1 - cos is 0 only at 0; properness is asked in "
        "e_xy only (fails on R: v19-theta-one-minus-cos-third-real).",
    ),
    Case(
        "v19-theta-one-minus-cos-three-circle",
        "circle",
        lambda: VOnly(_v(theta=lambda t, ops: 1 - ops.cos(3 * t))),
        "fails",
        "V_theta > 0 on (-pi, pi] minus 0",
        "V_theta = 1 - cos(3 theta) is 0 at theta = 2 pi/3, inside (-pi, pi]: V(0, 0, 2 pi/3) = 1 - cos 2 pi = 0.",
        check=TH_SINGLE_ZERO_CIRCLE,
        state=_s(t=2 * sp.pi / 3),
    ),
    Case(
        "v19-theta-double-zero-at-pi-circle",
        "circle",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t - sp.pi) ** 2)),
        "fails",
        "V_theta > 0 on (-pi, pi] minus 0",
        "V_theta = theta^2 (theta - pi)^2: V(0, 0, pi) = 0 and pi belongs to (-pi, pi] (the closed end).",
        check=TH_SINGLE_ZERO_CIRCLE,
        state=_s(t=sp.pi),
    ),
    Case(
        "v19-theta-sin-circle",
        "circle",
        lambda: VOnly(_v(theta=lambda t, ops: t * ops.sin(t))),
        "fails",
        "V_theta > 0 on (-pi, pi] minus 0",
        "V_theta = theta sin theta is positive on 0 < |theta| < pi but 0 at theta = pi, inside (-pi, pi]: "
        "V(0, 0, pi) = 0.",
        check=TH_SINGLE_ZERO_CIRCLE,
        state=_s(t=sp.pi),
    ),
    Case(
        "v19-theta-negative-left-circle",
        "circle",
        lambda: VOnly(_v(theta=lambda t, ops: t**2 * (t**2 + t / 2 + R(1, 20)))),
        "fails",
        "V_theta > 0 on (-pi, 0)",
        "The negative region (-0.362, -0.138) of theta^2 (theta^2 + theta/2 + 1/20) lies inside (-pi, pi]: "
        "V(0, 0, -1/4) = (1/16)(1/16 - 1/8 + 1/20) = -1/1280.",
        check=TH_SINGLE_ZERO_CIRCLE,
        state=_s(t=R(-1, 4)),
    ),
    Case(
        "v19-xy-negative-circle",
        "circle",
        lambda: VOnly(_v(rho=lambda r, ops: r * (r - 1) * (r - 2), theta=lambda t, ops: 1 - ops.cos(t))),
        "fails",
        "V_xy > 0 for rho > 0 (the circle domain does not relax e_xy)",
        "V = rho (rho - 1)(rho - 2) + 1 - cos theta: the theta part holds on the circle, the e_xy part does not: "
        "V(1, sqrt 2/2, 0) = -3/8.",
        check=XY_SINGLE_ZERO,
        state=_s(1, sp.sqrt(2) / 2, 0),
    ),
    Case(
        "v19-xy-bounded-circle",
        "circle",
        lambda: VOnly(_v(rho=lambda r, ops: 1 - ops.exp(-r), theta=lambda t, ops: 1 - ops.cos(t))),
        "fails",
        "V_xy -> oo (properness in e_xy is kept on the circle)",
        "V_xy = 1 - e^-rho -> 1: on the circle domain properness is asked in e_xy, and fails.",
        check=XY_PROPER,
    ),
]

CASES = CASES_V0 + CASES_PARAM + CASES_THETA + CASES_XY + CASES_CONTROL + CASES_CIRCLE
