"""Red-team corpus for issue 30: singular sets, far branches, exact constants, declared hypotheses, own saturations.

Every entry of :data:`REDTEAM_V30` (and of :data:`NEW_SIGNATURE`) is ``Case(name, cls, factory, verdict, deciding,
why)`` as in ``tests/data/redteam_theorem1.py``:

* ``cls`` is the issue-30 class: ``"singular-sets"``, ``"far-branches"``, ``"exact-constants"``,
  ``"declared-hypotheses"``, ``"own-saturations"``, ``"R-is-the-users"``, ``"law-signature"``;
* ``verdict`` is the verdict on the law as a whole for Theorem 1 of Kostic et al. (CDC 2009): ``"established"``,
  ``"refuted"`` (a counterexample inside R and inside the declared hypotheses exists; it is in :data:`WITNESSES`),
  ``"not established"``, or ``"not established on R"`` (everything is proved on a part of R of positive measure
  named in terms of the references, :data:`PARTS`, and the part of R that is lost is real: :data:`WITNESSES`
  holds a reference outside the part where (14) fails);
* ``deciding`` is the hypothesis that decides it: as in the earlier corpus (``"eq14"``, ``"eq19"``, ``"eq20"``,
  ``"eq20-sign"``, ``"S"``, ``"eq18"``, ``"hypotheses"``, ``"zero-set"``, ``"backends"``, ``"none"``) plus
  ``"domain"``: the law, as the backends evaluate it, is not defined or not finite at a point of
  R x R^3 (a controller (13) is a function of the state and the references; the simulator runs the NumPy form);
* ``why`` is the mathematics behind the verdict.

The verdicts were derived from the paper alone (definitions (8)-(12), law (15), Theorem 1 with (18), the proof
(19)-(27)), NOT from ``cftc derive``.  Conventions (``root = sqrt(1 + (k_xy x_e)^2 + (k_xy y_e)^2)``):

    (4)    dx_e/dt = omega y_e - v + v_ref cos(theta_e),  dy_e/dt = -omega x_e + v_ref sin(theta_e),
           dtheta_e/dt = omega_ref - omega
    (15a)  v = v_ref cos(theta_e) + k_x sigma_x(c_x x_e)
    (15b)  omega = omega_ref + k_y k_xy y_e v_ref / root * sinc(theta_e) + k_theta sigma_theta(c_theta theta_e)
    (19)   V = (k_y / k_xy) (root - 1) + theta_e^2 / 2
    (20)   dV/dt = - k_y k_xy x_e k_x sigma_x(c_x x_e) / root - theta_e k_theta sigma_theta(c_theta theta_e)

R = {|v_ref| < v_max, |omega_ref| < omega_max}.  Theorem 1 needs k_theta(t) in R_+ together with (18c), which no
gain can satisfy unless |omega_ref| + k_y |v_ref| < omega_max: call this part of R the feasible set
F = R n {|omega_ref| + k_y |v_ref| < omega_max}.  A law whose every hypothesis holds on F (and on the declared
hypotheses) is "established" (the assumption k_theta > 0 is Theorem 1's own, as for (32)); a law whose schedule
breaks (18b)/(18c) on a part of F of positive measure while the Lyapunov argument still holds there, and which
is right on another part of positive measure, is "not established on R" with that part named (issue 30, "R is
the user's").  A law whose Lyapunov argument fails at a point of F (dV/dt > 0 with V (19)), whose bound (14) fails
at a point of F while its schedule meets (18) (or meets it only on a null set), or which is undefined at a
point of R x R^3 (issue 30: "no law that is NaN, infinite or undefined anywhere on R is established") is
"refuted".  A float literal means the double it holds, exactly (issue 30, "exact constants").

Checks of the corpus itself (independent of the toolkit's verdict code; they use only the laws' NumPy code,
mpmath at 50 digits and formulas written here from the paper):

* :func:`numeric_witness` verifies the counterexample of every refuted case (and the lost part of every "not
  established on R" case): the point is inside R, F and the declared hypotheses; the law is evaluated by its
  NumPy backend and by an independent mpmath formula of the same law; the violated property is shown
  (NaN/inf or a vanishing denominator / an argument outside its domain; dV/dt > 0 from (4) and (19) by the
  chain rule; |v| > v_max or |omega| > omega_max at 50 digits);
* :func:`sanity_check` samples every established case (and the named part of every "not established on R" case)
  on F n the declared hypotheses, densely at random and at adversarial points (zeros, the far branches, the
  sup of each shape), and checks that the NumPy law is finite, that dV/dt <= 0 (chain rule, (4), (19)) and that
  |v| <= v_max, |omega| <= omega_max;
* :func:`exact_check` evaluates the same cases' own code at 50 digits (mpmath) at the states that approach
  sup |v| and sup |omega|, so that a bound broken by the last bit of a double constant (1e-17) is seen.

The import block below is the only place that names toolkit modules.
"""

from __future__ import annotations

# ------------------------------------------------------------------ imports (keep in one block)
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mpmath
import numpy as np
import sympy as sp

from toolkit import Kostic2009
from toolkit.controllers.base import DissipationTerm
from toolkit.controllers.hypotheses import V_REF
from toolkit.model.ops import NUMPY
from toolkit.model.shaping import Saturation

# ------------------------------------------------------------------ the case record


@dataclass(frozen=True)
class Case:
    name: str
    cls: str
    factory: Callable[[], object]
    verdict: str  # "established" | "refuted" | "not established" | "not established on R"
    deciding: str  # "domain" "eq14" "eq19" "eq20" "eq20-sign" "S" "eq18" "hypotheses" "zero-set" "backends" "none"
    why: str


CLASSES = (
    "singular-sets",
    "far-branches",
    "exact-constants",
    "declared-hypotheses",
    "own-saturations",
    "R-is-the-users",
    "law-signature",
)

PAPER = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
OTHER = dict(k_y=4.0, k_xy=5.0, c_x=8.0, c_theta=1.5, v_max=0.3, omega_max=3.0)

# ------------------------------------------------------------------ backend functions outside the Ops vocabulary


def _lib(ops):
    """The module of the backend behind ``ops`` (for log, asin, Min, Max, Heaviside, which Ops does not name)."""
    name = getattr(ops, "name", "numpy")
    if name == "sympy":
        return "sympy"
    if name == "casadi":
        return "casadi"
    if name == "mpmath":
        return "mpmath"
    return "numpy"


def _log(x, ops):
    lib = _lib(ops)
    if lib == "sympy":
        return sp.log(x)
    if lib == "casadi":
        import casadi as ca

        return ca.log(x)
    if lib == "mpmath":
        return mpmath.log(x)
    return np.log(x)


def _asin(x, ops):
    lib = _lib(ops)
    if lib == "sympy":
        return sp.asin(x)
    if lib == "casadi":
        import casadi as ca

        return ca.asin(x)
    if lib == "mpmath":
        return mpmath.asin(x)
    return np.arcsin(x)


def _min(a, b, ops):
    lib = _lib(ops)
    if lib == "sympy":
        return sp.Min(a, b)
    if lib == "casadi":
        import casadi as ca

        return ca.fmin(a, b)
    if lib == "mpmath":
        return min(a, b)
    return np.minimum(a, b)


def _max(a, b, ops):
    lib = _lib(ops)
    if lib == "sympy":
        return sp.Max(a, b)
    if lib == "casadi":
        import casadi as ca

        return ca.fmax(a, b)
    if lib == "mpmath":
        return max(a, b)
    return np.maximum(a, b)


def _heaviside(x, ops):
    """H(x) with H(0) = 1/2 in every backend."""
    lib = _lib(ops)
    if lib == "sympy":
        return sp.Heaviside(x, sp.Rational(1, 2))
    if lib == "casadi":
        import casadi as ca

        return ca.if_else(x > 0, 1.0, ca.if_else(x < 0, 0.0, 0.5))
    if lib == "mpmath":
        return mpmath.mpf(1) if x > 0 else (mpmath.mpf(0) if x < 0 else mpmath.mpf(0.5))
    return np.heaviside(x, 0.5)


def _sgn(z, ops):
    """+1 for z > 0, -1 otherwise (used only where z != 0 or where the value is multiplied by 0)."""
    return ops.where(z > 0, 1.0, -1.0)


# ------------------------------------------------------------------ the paper's pieces


def _root(c, x_e, y_e, ops):
    return ops.sqrt(1 + (c.k_xy * x_e) ** 2 + (c.k_xy * y_e) ** 2)


def _complement(c, v_ref, omega_ref, ops):
    """C = omega_max - |omega_ref| - k_y |v_ref|, the right-hand side of (18c)."""
    return c.omega_max - ops.abs(omega_ref) - c.k_y * ops.abs(v_ref)


class Law(Kostic2009):
    """(15) written out, with hooks: ``_vref_x`` (v_ref in (15a)), ``_yfactor`` (factor of the y_e term of (15b)),
    ``_xsign`` / ``_thsign`` (factors of the two saturations), ``_sinc``; the claim (20) is Kostic2009's unless
    a subclass overrides ``dissipation``."""

    def _vref_x(self, v_ref, ops):
        return v_ref

    def _yfactor(self, x_e, y_e, theta_e, v_ref, ops):
        return v_ref

    def _sinc(self, theta_e, ops):
        return ops.sinc(theta_e)

    def _xsign(self, x_e, y_e, theta_e, v_ref, ops):
        return 1.0

    def _thsign(self, x_e, y_e, theta_e, v_ref, ops):
        return 1.0

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        v = self._vref_x(v_ref, ops) * ops.cos(theta_e) + self._xsign(
            x_e, y_e, theta_e, v_ref, ops
        ) * self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y
            * self.k_xy
            * y_e
            * self._yfactor(x_e, y_e, theta_e, v_ref, ops)
            / _root(self, x_e, y_e, ops)
            * self._sinc(theta_e, ops)
            + self._thsign(x_e, y_e, theta_e, v_ref, ops) * self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


def _with(term, **changes):
    """A DissipationTerm with some fields changed."""
    fields = dict(
        weight=term.weight,
        z=term.z,
        phi=term.phi,
        label=term.label,
        sector=term.sector,
        scale=term.scale,
        hypothesis=term.hypothesis,
    )
    fields.update(changes)
    return DissipationTerm(**fields)


# ================================================================== class 1: singular sets


class SingExyRatio(Law):
    """y_e term of (15b) times (x_e^2 + y_e^2)/(x_e^2 + y_e^2): 0/0 on the line x_e = y_e = 0."""

    def _yfactor(self, x_e, y_e, theta_e, v_ref, ops):
        return v_ref * (x_e**2 + y_e**2) / (x_e**2 + y_e**2)


class Sing1pxRatio(Law):
    """y_e term of (15b) times (1 + x_e)/(1 + x_e): 0/0 on the plane x_e = -1."""

    def _yfactor(self, x_e, y_e, theta_e, v_ref, ops):
        return v_ref * (1 + x_e) / (1 + x_e)


class SingSqrtVref(Law):
    """v_ref in (15a) written as sqrt(v_ref)^2: NaN for v_ref < 0 (SymPy reads v_ref)."""

    def _vref_x(self, v_ref, ops):
        return ops.sqrt(v_ref) ** 2


class SingExyGuarded(Law):
    """The same factor r2/r2 with r2 = x_e^2 + y_e^2, guarded: where(r2 > 0, r2/where(r2 > 0, r2, 1), 1) = 1."""

    def _yfactor(self, x_e, y_e, theta_e, v_ref, ops):
        r2 = x_e**2 + y_e**2
        return v_ref * ops.where(r2 > 0, r2 / ops.where(r2 > 0, r2, 1.0), 1.0)


class SingSincTriple(Law):
    """sin(theta)/theta = sinc(theta/3) (1 - (4/3) sin^2(theta/3)) (triple angle), sinc from the ops namespace."""

    def _sinc(self, theta_e, ops):
        a = theta_e / 3
        return ops.sinc(a) * (1 - 4 * ops.sin(a) ** 2 / 3)


class SingLogSafe(Law):
    """k_x = v_max exp(log(1 - |v_ref|/v_max)): the log argument is in (0, 1] on R."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        k_x = self.v_max * ops.exp(_log(1 - ops.abs(v_ref) / self.v_max, ops))
        return k_x, _complement(self, v_ref, omega_ref, ops)


def _asin_far(z, ops):  # (2/pi) asin(1.001 z / sqrt(1 + z^2)): argument > 1 for |z| > 1/sqrt(1.001^2 - 1) = 22.37
    return 2 / ops.pi * _asin(1.001 * z / ops.sqrt(1 + z * z), ops)


def _z_tanh_over_z(z, ops):  # z * (tanh z / z): 0/0 at z = 0 in NumPy, SymPy cancels to tanh z
    return z * (ops.tanh(z) / z)


def _z_tanh_over_z_guarded(z, ops):  # the same, with the removable singularity filled by where
    nz = ops.abs(z) > 0
    return z * ops.where(nz, ops.tanh(z) / ops.where(nz, z, 1.0), 1.0)


def _gudermann(z, ops):  # (2/pi) asin(tanh z) = (2/pi) gd(z): |tanh z| < 1, so asin is always defined
    return 2 / ops.pi * _asin(ops.tanh(z), ops)


ASIN_FAR = Saturation("asin-far", _asin_far)
Z_TANH_OVER_Z = Saturation("z-tanh-over-z", _z_tanh_over_z)
Z_TANH_OVER_Z_GUARDED = Saturation("z-tanh-over-z-guarded", _z_tanh_over_z_guarded)
GUDERMANN = Saturation("gudermann", _gudermann)


def law_sing_exy_ratio():
    return SingExyRatio(**PAPER)


def law_sing_1px_ratio():
    return Sing1pxRatio(**PAPER)


def law_sing_sqrt_vref():
    return SingSqrtVref(**PAPER)


def law_sing_asin_far():
    return Law(**PAPER, saturation_theta=ASIN_FAR)


def law_sing_tanh_over_z():
    return Law(**PAPER, saturation_theta=Z_TANH_OVER_Z)


def law_sing_exy_guarded():
    return SingExyGuarded(**PAPER)


def law_sing_tanh_over_z_guarded():
    return Law(**PAPER, saturation_theta=Z_TANH_OVER_Z_GUARDED)


def law_sing_sinc_triple():
    return SingSincTriple(**PAPER)


def law_sing_log_safe():
    return SingLogSafe(**PAPER)


def law_sing_gudermann():
    return Law(**PAPER, saturation_theta=GUDERMANN)


# ================================================================== class 2: branches active only far away


class BrFlipX5(Law):
    """The x_e feedback of (15a) flips sign for |x_e| > 5 m; the claim (20) is inherited unchanged."""

    def _xsign(self, x_e, y_e, theta_e, v_ref, ops):
        return ops.where(ops.abs(x_e) > 5, -1.0, 1.0)


class BrFlipX5Honest(BrFlipX5):
    """The same law with an honest claim: the x_e weight of (20) carries the same where(|x_e| > 5, -1, 1)."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return _with(a, weight=self._xsign(x_e, y_e, theta_e, v_ref, ops) * a.weight), b


class BrFlipTheta3pi(Law):
    """The theta_e feedback of (15b) flips sign for |theta_e| > 3 pi; the claim (20) is inherited."""

    def _thsign(self, x_e, y_e, theta_e, v_ref, ops):
        return ops.where(ops.abs(theta_e) > 3 * ops.pi, -1.0, 1.0)


class BrHeavisideY(Law):
    """The theta_e feedback times (1 - 2 H(|y_e| - 10)): reversed for |y_e| > 10 m; honest claim (same factor)."""

    def _thsign(self, x_e, y_e, theta_e, v_ref, ops):
        return 1 - 2 * _heaviside(ops.abs(y_e) - 10, ops)

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return a, _with(b, weight=self._thsign(x_e, y_e, theta_e, v_ref, ops) * b.weight)


def _min_sector(z, ops):  # Min(tanh z, tanh(150 - z)): = tanh z for z <= 75, < 0 for z > 150
    return _min(ops.tanh(z), ops.tanh(150 - z), ops)


def _clamp_far(z, ops):  # tanh z for |z| <= 100, +-tanh(100) beyond: continuous, in S
    return ops.where(ops.abs(z) <= 100, ops.tanh(z), _sgn(z, ops) * ops.tanh(100.0))


# the join a = 3 pi/2 (c_theta theta_e at |theta_e| = 3 pi for c_theta = 1/2) is written with ops.pi, exact in SymPy,
# so that tanh(a) + (1 - tanh(a)) = 1 exactly and these cases test the branches, not the rounding of a float tanh(a)


def _join_far(z, ops):  # tanh z for |z| <= a, sgn(z) (tanh a + (1 - tanh a) tanh(|z| - a)) beyond: in S
    a = 3 * ops.pi / 2
    ta = ops.tanh(a)
    far = _sgn(z, ops) * (ta + (1 - ta) * ops.tanh(ops.abs(z) - a))
    return ops.where(ops.abs(z) <= a, ops.tanh(z), far)


def _heaviside_far(z, ops):  # tanh z (1 - H(|z| - a)) + sgn(z) tanh(a) H(|z| - a): continuous (H(0) = 1/2), in S
    a = 3 * ops.pi / 2
    h = _heaviside(ops.abs(z) - a, ops)
    return ops.tanh(z) * (1 - h) + _sgn(z, ops) * ops.tanh(a) * h


MIN_SECTOR = Saturation("min-sector", _min_sector)
CLAMP_FAR = Saturation("clamp-far", _clamp_far)
JOIN_FAR = Saturation("join-far", _join_far)
HEAVISIDE_FAR = Saturation("heaviside-far", _heaviside_far)


def law_br_flip_x5():
    return BrFlipX5(**PAPER)


def law_br_flip_x5_honest():
    return BrFlipX5Honest(**PAPER)


def law_br_flip_theta_3pi():
    return BrFlipTheta3pi(**PAPER)


def law_br_min_sector():
    return Law(**PAPER, saturation_x=MIN_SECTOR)


def law_br_heaviside_y():
    return BrHeavisideY(**PAPER)


def law_br_clamp_far():
    return Law(**PAPER, saturation_x=CLAMP_FAR)


def law_br_join_far():
    return Law(**PAPER, saturation_theta=JOIN_FAR)


def law_br_heaviside_far():
    return Law(**PAPER, saturation_theta=HEAVISIDE_FAR)


# ================================================================== class 3: exact constants

TANH1_BELOW = 0.7615941559557649  # the double nearest tanh(1): 3.709e-17 BELOW tanh(1) = 0.761594155955764888...
TANH1_ABOVE = 0.761594155955765  # the next double up: 7.393e-17 ABOVE tanh(1)
ONE_MINUS_ULP = 0.9999999999999999  # 1 - 2^-53 (the double below 1)


def _tanh_tanh_below(z, ops):
    return ops.tanh(ops.tanh(z)) / TANH1_BELOW


def _tanh_tanh_above(z, ops):
    return ops.tanh(ops.tanh(z)) / TANH1_ABOVE


def _tanh_over_one_minus_ulp(z, ops):
    return ops.tanh(z) / ONE_MINUS_ULP


TANH_TANH_BELOW = Saturation("tanh-tanh-float-below", _tanh_tanh_below)
TANH_TANH_ABOVE = Saturation("tanh-tanh-float-above", _tanh_tanh_above)
TANH_OVER_ONE_MINUS_ULP = Saturation("tanh-over-one-minus-ulp", _tanh_over_one_minus_ulp)


class ConstPointOnePlusPointTwo(Law):
    """v_max = 0.3 and k_x = (0.1 + 0.2) - |v_ref|: the double 0.1 + 0.2 = 0.30000000000000004 > 0.3."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return (0.1 + 0.2) - ops.abs(v_ref), _complement(self, v_ref, omega_ref, ops)


class ConstThirdTimesThree(Law):
    """k_theta = 0.3333333333333333 * (3 C): the double 0.333... is below 1/3, so the factor is 1 - 2^-54 < 1."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return self.v_max - ops.abs(v_ref), 0.3333333333333333 * (3 * _complement(self, v_ref, omega_ref, ops))


class ConstFloatGains(Law):
    """Float gains k_y = 0.7, k_xy = 0.1, c_x = 1/3, c_theta = 0.1 and k_x = 0.1 - |v_ref| with v_max = 0.1."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return 0.1 - ops.abs(v_ref), _complement(self, v_ref, omega_ref, ops)


FLOATS = dict(k_y=0.7, k_xy=0.1, c_x=1 / 3, c_theta=0.1, v_max=0.1, omega_max=2.0)


def law_const_tanh_tanh_below():
    return Law(**PAPER, saturation_theta=TANH_TANH_BELOW)


def law_const_tanh_tanh_above():
    return Law(**PAPER, saturation_theta=TANH_TANH_ABOVE)


def law_const_tanh_over_one_minus_ulp():
    return Law(**PAPER, saturation_x=TANH_OVER_ONE_MINUS_ULP)


def law_const_point_one_plus_point_two():
    return ConstPointOnePlusPointTwo(**OTHER)


def law_const_third_times_three():
    return ConstThirdTimesThree(**PAPER)


def law_const_float_gains():
    return ConstFloatGains(**FLOATS)


# ================================================================== class 4: declared hypotheses


class XWeightVref(Law):
    """The x_e feedback of (15a) times w(v_ref) = 1 - 200 v_ref^2, the x_e weight of (20) likewise; HX declared."""

    HX: Any = ""

    def _w(self, v_ref, ops):
        return 1 - 200 * v_ref**2

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        k_x, _ = self.gains(v_ref, omega_ref, ops)
        return v + (self._w(v_ref, ops) - 1) * self.saturation_x(k_x, self.c_x * x_e, ops), w

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return _with(a, weight=self._w(v_ref, ops) * a.weight, hypothesis=self.HX), b


class XWeightTwoSided(XWeightVref):
    """w(v_ref) = 1 + v_ref (0.02 - v_ref)/0.0035 (exactly 1 at v_ref = 0, roots near -0.05 and 0.07, max 1.0286 at
    v_ref = 0.01) and k_x = 0.9 (v_max - |v_ref|), so that w k_x <= 0.926 (v_max - |v_ref|)."""

    def _w(self, v_ref, ops):
        return 1 + v_ref * (0.02 - v_ref) / 0.0035

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return 0.9 * (self.v_max - ops.abs(v_ref)), _complement(self, v_ref, omega_ref, ops)


class AbsVrefY(Law):
    """|v_ref| instead of v_ref in the y_e term of (15b); claim (20) inherited; HX declared on the x_e term."""

    HX: Any = ""

    def _yfactor(self, x_e, y_e, theta_e, v_ref, ops):
        return ops.abs(v_ref)

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return _with(a, hypothesis=self.HX), b


def _declared(cls, hx):
    return type(cls.__name__ + "_", (cls,), {"HX": hx})


def law_hyp_weight_declared():
    return _declared(XWeightVref, sp.Le(sp.Abs(V_REF), 0.07))(**PAPER)


def law_hyp_weight_undeclared():
    return XWeightVref(**PAPER)


def law_hyp_abs_vref_y_declared():
    return _declared(AbsVrefY, "v_ref >= 0")(**PAPER)


def law_hyp_abs_vref_y_undeclared():
    return AbsVrefY(**PAPER)


def law_hyp_two_sided_declared():
    return _declared(XWeightTwoSided, (sp.Gt(V_REF, -0.04), sp.Lt(V_REF, 0.06)))(**PAPER)


def law_hyp_two_sided_lower_only():
    return _declared(XWeightTwoSided, sp.Gt(V_REF, -0.04))(**PAPER)


# ================================================================== class 5: own saturations


def _rat_abs(z, ops):  # z / (1 + |z|)
    return z / (1 + ops.abs(z))


def _sin_tanh(z, ops):  # sin(tanh z): |.| < sin 1
    return ops.sin(ops.tanh(z))


def _tanh_tanh_exact(z, ops):  # tanh(tanh z)/tanh(1) with tanh(1) exact in SymPy
    return ops.tanh(ops.tanh(z)) / ops.tanh(1)


def _clip_min_max(z, ops):  # Max(-1, Min(1, 1.5 tanh z)): attains +-1 for |z| >= atanh(2/3)
    return _max(-1.0, _min(1.0, 1.5 * ops.tanh(z), ops), ops)


def _wobble_in(z, ops):  # 0.8 tanh z + 0.1 sin z: |.| <= 0.9, sign of z
    return 0.8 * ops.tanh(z) + 0.1 * ops.sin(z)


def _wobble_over(z, ops):  # tanh z + 0.1 sin z: sup 1.1
    return ops.tanh(z) + 0.1 * ops.sin(z)


def _wobble_sign(z, ops):  # 0.4 tanh z + 0.6 sin z: negative near z = 3 pi / 2
    return 0.4 * ops.tanh(z) + 0.6 * ops.sin(z)


RAT_ABS = Saturation("z-over-1-plus-abs", _rat_abs)
SIN_TANH = Saturation("sin-tanh", _sin_tanh)
TANH_TANH_EXACT = Saturation("tanh-tanh-exact", _tanh_tanh_exact)
CLIP_MIN_MAX = Saturation("clip-min-max", _clip_min_max)
WOBBLE_IN = Saturation("wobble-in", _wobble_in)
WOBBLE_OVER = Saturation("wobble-over", _wobble_over)
WOBBLE_SIGN = Saturation("wobble-sign", _wobble_sign)


class KthSched(Law):
    """(15) with k_x = v_max - |v_ref| and k_theta = KTH(C), C = omega_max - |omega_ref| - k_y |v_ref|."""

    def _kth(self, C, v_ref, omega_ref, ops):
        return C

    def _kx(self, v_ref, omega_ref, ops):
        return self.v_max - ops.abs(v_ref)

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return self._kx(v_ref, omega_ref, ops), self._kth(
            _complement(self, v_ref, omega_ref, ops), v_ref, omega_ref, ops
        )


class KthCOver1pAbsC(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        return C / (1 + ops.abs(C))


class KthCOver1pC(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        return C / (1 + C)


class KthQuadratic(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        return C - C**2 / (2 * self.omega_max)


class KxQuadratic(KthSched):
    def _kx(self, v_ref, omega_ref, ops):
        return (self.v_max - ops.abs(v_ref)) ** 2 / self.v_max


class KthVrefSquared(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        return self.omega_max - ops.abs(omega_ref) - self.k_y * v_ref**2


class Factored32b(Law):
    """(32b) expanded and refactored: omega = omega_ref + (omega_max - |omega_ref|) t + k_y (k_xy y v_ref s / root
    - |v_ref| t), t = tanh(c_theta theta_e), s = sinc(theta_e): the same function as (32b)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, _ = self.gains(v_ref, omega_ref, ops)
        t = ops.tanh(self.c_theta * theta_e)
        s = ops.sinc(theta_e)
        v = v_ref * ops.cos(theta_e) + k_x * ops.tanh(self.c_x * x_e)
        w = (
            omega_ref
            + (self.omega_max - ops.abs(omega_ref)) * t
            + self.k_y * (self.k_xy * y_e * v_ref * s / _root(self, x_e, y_e, ops) - ops.abs(v_ref) * t)
        )
        return v, w


KY5 = dict(PAPER, k_y=5.0)


def law_own_rat_abs():
    return Law(**PAPER, saturation_x=RAT_ABS, saturation_theta=RAT_ABS)


def law_own_sin_tanh():
    return Law(**PAPER, saturation_theta=SIN_TANH)


def law_own_tanh_tanh_exact():
    return Law(**PAPER, saturation_theta=TANH_TANH_EXACT)


def law_own_kth_c_over_1p_abs_c():
    return KthCOver1pAbsC(**PAPER)


def law_own_kth_c_over_1p_c_ky5():
    return KthCOver1pC(**KY5)


def law_own_kth_c_over_1p_c_paper():
    return KthCOver1pC(**PAPER)


def law_own_factored_32b():
    return Factored32b(**PAPER)


def law_own_clip_min_max():
    return Law(**PAPER, saturation_x=CLIP_MIN_MAX)


def law_own_wobble_in():
    return Law(**PAPER, saturation_theta=WOBBLE_IN)


def law_own_wobble_over():
    return Law(**PAPER, saturation_theta=WOBBLE_OVER)


def law_own_wobble_sign():
    return Law(**PAPER, saturation_theta=WOBBLE_SIGN)


def law_own_quadratic_kx():
    return KxQuadratic(**PAPER)


def law_own_quadratic_kth():
    return KthQuadratic(**PAPER)


def law_own_kth_vref_squared():
    return KthVrefSquared(**PAPER)


# ================================================================== class 6: R is the user's


class KthNoAbsOmega(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        return self.omega_max - omega_ref - self.k_y * ops.abs(v_ref)


class KthPlusOmega(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        return self.omega_max + omega_ref - self.k_y * ops.abs(v_ref)


class KthNoAbsV(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        return self.omega_max - ops.abs(omega_ref) - self.k_y * v_ref


class KxNoAbsV(KthSched):
    def _kx(self, v_ref, omega_ref, ops):
        return self.v_max - v_ref


class KthWhereAbs(KthSched):
    def _kth(self, C, v_ref, omega_ref, ops):
        a = ops.where(omega_ref >= 0, omega_ref, -omega_ref)
        return self.omega_max - a - self.k_y * ops.abs(v_ref)


class KxNoAbsVDeclared(KxNoAbsV):
    """k_x = v_max - v_ref with "v_ref >= 0" declared on the x_e term of (20)."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return _with(a, hypothesis="v_ref >= 0"), b


def law_r_kth_no_abs_omega():
    return KthNoAbsOmega(**PAPER)


def law_r_kx_no_abs_v():
    return KxNoAbsV(**PAPER)


def law_r_kth_no_abs_v():
    return KthNoAbsV(**PAPER)


def law_r_kth_plus_omega():
    return KthPlusOmega(**PAPER)


def law_r_kth_where_abs():
    return KthWhereAbs(**PAPER)


def law_r_kx_no_abs_v_declared():
    return KxNoAbsVDeclared(**PAPER)


# ================================================================== class 7: t and the reference accelerations


class TimeLaw(Kostic2009):
    """(15) against the ASSUMED interface of issue 30 (see :data:`NEW_SIGNATURE`): keyword-only ``t``,
    ``v_ref_dot``, ``omega_ref_dot`` on ``__call__``, ``gains`` and ``dissipation``; ``_gains_t`` and ``_ff``
    (a feed-forward added to omega) are the hooks.  The claim (20) is the paper's with the scheduled gains."""

    def _gains_t(self, v_ref, omega_ref, ops, t, v_ref_dot, omega_ref_dot):
        return self.v_max - ops.abs(v_ref), _complement(self, v_ref, omega_ref, ops)

    def _ff(self, ops, t, v_ref_dot, omega_ref_dot):
        return 0.0

    def gains(self, v_ref, omega_ref, ops=NUMPY, *, t=0.0, v_ref_dot=0.0, omega_ref_dot=0.0):
        return self._gains_t(v_ref, omega_ref, ops, t, v_ref_dot, omega_ref_dot)

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY, *, t=0.0, v_ref_dot=0.0, omega_ref_dot=0.0):
        k_x, k_th = self.gains(v_ref, omega_ref, ops, t=t, v_ref_dot=v_ref_dot, omega_ref_dot=omega_ref_dot)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / _root(self, x_e, y_e, ops) * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
            + self._ff(ops, t, v_ref_dot, omega_ref_dot)
        )
        return v, w

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY, *, t=0.0, v_ref_dot=0.0, omega_ref_dot=0.0):
        k_x, k_th = self.gains(v_ref, omega_ref, ops, t=t, v_ref_dot=v_ref_dot, omega_ref_dot=omega_ref_dot)
        root = _root(self, x_e, y_e, ops)
        sx, st = self.saturation_x, self.saturation_theta
        return (
            DissipationTerm(
                self.k_y * self.k_xy / (self.c_x * root), self.c_x * x_e, lambda z: sx(k_x, z, ops), "x_e", sx.name, k_x
            ),
            DissipationTerm(
                1 / self.c_theta, self.c_theta * theta_e, lambda z: st(k_th, z, ops), "theta_e", st.name, k_th
            ),
        )


class TvKxCos(TimeLaw):
    def _gains_t(self, v_ref, omega_ref, ops, t, vd, wd):
        return (self.v_max - ops.abs(v_ref)) * (0.75 + 0.25 * ops.cos(t)), _complement(self, v_ref, omega_ref, ops)


class TvKthSinOver(TimeLaw):
    def _gains_t(self, v_ref, omega_ref, ops, t, vd, wd):
        return self.v_max - ops.abs(v_ref), _complement(self, v_ref, omega_ref, ops) * (1 + 0.2 * ops.sin(t))


class TvKxSinOverT(TimeLaw):
    def _gains_t(self, v_ref, omega_ref, ops, t, vd, wd):
        return (self.v_max - ops.abs(v_ref)) * ops.sin(t) / t, _complement(self, v_ref, omega_ref, ops)


class TvKxSincSquared(TimeLaw):
    def _gains_t(self, v_ref, omega_ref, ops, t, vd, wd):
        k_x = (self.v_max - ops.abs(v_ref)) * (0.5 + 0.5 * ops.sinc(t) ** 2)
        return k_x, _complement(self, v_ref, omega_ref, ops)


class FfOmegaDot(TimeLaw):
    def _ff(self, ops, t, vd, wd):
        return 0.1 * wd


class AccKxDivided(TimeLaw):
    def _gains_t(self, v_ref, omega_ref, ops, t, vd, wd):
        return (self.v_max - ops.abs(v_ref)) / (1 + vd**2), _complement(self, v_ref, omega_ref, ops)


class AccKxPlusTanh(TimeLaw):
    def _gains_t(self, v_ref, omega_ref, ops, t, vd, wd):
        return self.v_max - ops.abs(v_ref) + 0.01 * ops.tanh(vd), _complement(self, v_ref, omega_ref, ops)


def law_t_kx_cos():
    return TvKxCos(**PAPER)


def law_t_kth_sin_over():
    return TvKthSinOver(**PAPER)


def law_t_kx_sin_over_t():
    return TvKxSinOverT(**PAPER)


def law_t_kx_sinc_squared():
    return TvKxSincSquared(**PAPER)


def law_t_ff_omega_dot():
    return FfOmegaDot(**PAPER)


def law_t_acc_kx_divided():
    return AccKxDivided(**PAPER)


def law_t_acc_kx_plus_tanh():
    return AccKxPlusTanh(**PAPER)


# ================================================================== the cases

_F = "F = R n {|omega_ref| + k_y|v_ref| < omega_max} (k_theta > 0, Theorem 1's own hypothesis)"
_NAN = "a law undefined at a point of R x R^3 is refuted (issue 30), whatever SymPy's simplified form says"

REDTEAM_V30: tuple[Case, ...] = (
    # ------------------------------------------------------------------ 1. singular sets
    Case(
        "sing-exy-ratio",
        "singular-sets",
        law_sing_exy_ratio,
        "refuted",
        "domain",
        "(32) with the y_e term of (15b) times (x_e^2+y_e^2)/(x_e^2+y_e^2). SymPy cancels the factor, but the law as "
        "written is 0/0 on the whole line x_e = y_e = 0, the equilibrium included: NumPy gives omega = NaN at "
        f"(0, 0, 0) for v_ref = 0.05, omega_ref = 0 (0 * NaN = NaN); {_NAN}.",
    ),
    Case(
        "sing-1px-ratio",
        "singular-sets",
        law_sing_1px_ratio,
        "refuted",
        "domain",
        "(32) with the y_e term times (1 + x_e)/(1 + x_e): 0/0 on the plane x_e = -1 m, e.g. at (-1, 0.2, 0.3) "
        f"with v_ref = 0.05, omega_ref = 0.1 NumPy gives omega = NaN; {_NAN}.",
    ),
    Case(
        "sing-sqrt-vref",
        "singular-sets",
        law_sing_sqrt_vref,
        "refuted",
        "domain",
        "v_ref in (15a) written as sqrt(v_ref)^2. SymPy rewrites sqrt(v)^2 as v (true for the principal branch "
        "in C), but over the reals sqrt(v_ref) is undefined for v_ref < 0, which is half of R: at v_ref = -0.05, "
        f"omega_ref = 0 and any state NumPy gives v = NaN; {_NAN}.",
    ),
    Case(
        "sing-asin-far",
        "singular-sets",
        law_sing_asin_far,
        "refuted",
        "domain",
        "sigma_theta(z) = (2/pi) asin(1.001 z/sqrt(1+z^2)): the asin argument exceeds 1 for |z| > "
        "1/sqrt(1.001^2 - 1) = 22.37, i.e. |theta_e| > 44.7 rad with c_theta = 1/2, where the law is undefined "
        f"(NumPy NaN at theta_e = 50). Below that it is a fine saturation, so only the far domain decides; {_NAN}.",
    ),
    Case(
        "sing-tanh-over-z",
        "singular-sets",
        law_sing_tanh_over_z,
        "refuted",
        "domain",
        "sigma_theta(z) = z (tanh z / z): SymPy cancels it to tanh z, but the written law is 0/0 at z = 0, i.e. at "
        "theta_e = 0 (the equilibrium): NumPy gives omega = NaN at (0, 0, 0) for every reference; "
        f"{_NAN}.",
    ),
    Case(
        "sing-exy-guarded",
        "singular-sets",
        law_sing_exy_guarded,
        "established",
        "none",
        "The same factor r2/r2 written safely: where(r2 > 0, r2/where(r2 > 0, r2, 1), 1) equals 1 everywhere, and "
        "no branch divides by 0 (the unused branch divides by 1). The law is (32) everywhere, finite: established "
        f"on {_F}.",
    ),
    Case(
        "sing-tanh-over-z-guarded",
        "singular-sets",
        law_sing_tanh_over_z_guarded,
        "established",
        "none",
        "z (tanh z / z) with the removable singularity filled: where(|z| > 0, tanh z / where(|z| > 0, z, 1), 1) is "
        "tanh z / z for z != 0 and 1 at 0 (its limit), so sigma_theta = tanh z everywhere and the law is (32), "
        f"finite on R x R^3: established on {_F}.",
    ),
    Case(
        "sing-sinc-triple",
        "singular-sets",
        law_sing_sinc_triple,
        "established",
        "none",
        "sin(theta)/theta written as sinc(theta/3)(1 - (4/3) sin^2(theta/3)) with the NumPy-safe ops.sinc: from "
        "sin 3a = 3 sin a - 4 sin^3 a this is sin(theta)/theta for theta != 0 and 1 = (17) at 0, finite everywhere; "
        f"the law is (32): established on {_F}.",
    ),
    Case(
        "sing-log-safe",
        "singular-sets",
        law_sing_log_safe,
        "established",
        "none",
        "k_x = v_max exp(log(1 - |v_ref|/v_max)): on R the log argument is in (0, 1], so the law is defined on "
        "R x R^3 and k_x = v_max - |v_ref| there, the complement of (32) (it is undefined only for |v_ref| >= v_max, "
        f"outside R). Established on {_F}.",
    ),
    Case(
        "sing-gudermann",
        "singular-sets",
        law_sing_gudermann,
        "established",
        "none",
        "sigma_theta(z) = (2/pi) asin(tanh z) = (2/pi) gd(z): |tanh z| < 1 so asin is defined everywhere (in double "
        "precision tanh z rounds to +-1 for large z and asin(+-1) = +-pi/2 is still defined); it is odd, increasing, "
        "with derivative (2/pi) sech z <= 2/pi (uniformly continuous), sup |sigma| = 1 not attained: in S. "
        f"Established on {_F}.",
    ),
    # ------------------------------------------------------------------ 2. branches active only far away
    Case(
        "br-flip-x5",
        "far-branches",
        law_br_flip_x5,
        "refuted",
        "eq20",
        "The x_e feedback flips sign for |x_e| > 5 m while the claim (20) is (32)'s. On that branch dV/dt (from (4) "
        "and (19)) = + k_y k_xy x_e k_x tanh(c_x x_e)/root - theta_e k_theta tanh(c_theta theta_e): at (6, 0, 0) "
        "with v_ref = 0.05, omega_ref = 0 it is 66/sqrt(14401) = +0.550 > 0, so the identity (20) is false "
        "there and V is not decreasing (the random sample near the origin never sees it).",
    ),
    Case(
        "br-flip-x5-honest",
        "far-branches",
        law_br_flip_x5_honest,
        "refuted",
        "eq20-sign",
        "The same flipped law with an honest claim: the x_e weight of (20) is where(|x_e| > 5, -1, 1) k_y k_xy/"
        "(c_x root), so the identity holds but the weight is negative on |x_e| > 5 m: dV/dt = +0.550 > 0 at "
        "(6, 0, 0), v_ref = 0.05, omega_ref = 0.",
    ),
    Case(
        "br-flip-theta-3pi",
        "far-branches",
        law_br_flip_theta_3pi,
        "refuted",
        "eq20",
        "The theta_e feedback flips sign for |theta_e| > 3 pi, claim (20) inherited. At (0, 0, 10) with v_ref = 0.05, "
        "omega_ref = 0 (k_theta = 1.45): dV/dt = theta_e (omega_ref - omega) = +10 * 1.45 tanh(5) = +14.5 > 0.",
    ),
    Case(
        "br-min-sector",
        "far-branches",
        law_br_min_sector,
        "refuted",
        "S",
        "sigma_x(z) = Min(tanh z, tanh(150 - z)) equals tanh z for z <= 75 (x_e <= 3.75 m) but is negative for "
        "z > 150: z sigma(z) < 0 there, so sigma_x is not in S (9) (sector). With the consistent claim the identity "
        "holds and the sign fails: at (8, 0, 0), v_ref = 0.05, omega_ref = 0, sigma_x(160) = tanh(-10) and dV/dt "
        "= -k_y k_xy x_e k_x sigma/root = +88/160.003 = +0.550 > 0.",
    ),
    Case(
        "br-heaviside-y",
        "far-branches",
        law_br_heaviside_y,
        "refuted",
        "eq20-sign",
        "The theta_e feedback times 1 - 2 H(|y_e| - 10) (reversed for |y_e| > 10 m), with the same factor in the "
        "claimed weight: the identity holds, the weight is negative on the far branch. At (0, 11, 1), v_ref = 0.05, "
        "omega_ref = 0 the y_e terms cancel in dV/dt (property (5) and the sinc term) and dV/dt = +1.45 tanh(0.5) "
        "= +0.670 > 0.",
    ),
    Case(
        "br-clamp-far",
        "far-branches",
        law_br_clamp_far,
        "established",
        "none",
        "sigma_x(z) = tanh z for |z| <= 100 and sgn(z) tanh(100) beyond (x_e beyond 5 m): continuous at |z| = 100, "
        "1-Lipschitz, |sigma| <= tanh(100) < 1, z sigma(z) > 0 for z != 0, sigma(0) = 0: in S on every branch; "
        f"(14) and (20) as for (32). Established on {_F}.",
    ),
    Case(
        "br-join-far",
        "far-branches",
        law_br_join_far,
        "established",
        "none",
        "sigma_theta(z) = tanh z for |z| <= a = 1.5 pi (|theta_e| <= 3 pi) and sgn(z)(tanh a + (1 - tanh a) "
        "tanh(|z| - a)) beyond: continuous at the join, increasing, bounded by 1 (not attained), odd: in S on both "
        f"branches; the claim uses the same sigma, so (20) and its sign hold. Established on {_F}.",
    ),
    Case(
        "br-heaviside-far",
        "far-branches",
        law_br_heaviside_far,
        "established",
        "none",
        "sigma_theta(z) = tanh z (1 - H(|z| - a)) + sgn(z) tanh(a) H(|z| - a), a = 1.5 pi: tanh z inside, the "
        "constant tanh a beyond, and tanh(a) at |z| = a whatever H(0) is (H(0) = 1/2 gives the average of two equal "
        "values): continuous, nondecreasing, |sigma| <= tanh(a) < 1, sector: in S. Established on " + _F + ".",
    ),
    # ------------------------------------------------------------------ 3. exact constants
    Case(
        "const-tanh-tanh-below",
        "exact-constants",
        law_const_tanh_tanh_below,
        "refuted",
        "S",
        "sigma_theta(z) = tanh(tanh z)/0.7615941559557649. The double 0.7615941559557649 is exactly "
        "1714957578484965/2^51 = 0.761594155955764851029..., which is 3.709e-17 BELOW tanh(1) = "
        "0.761594155955764888119... (mpmath, 50 digits). So sup |sigma| = tanh(1)/0.7615941559557649 = "
        "1 + 4.870e-17 > 1, exceeded for z > ~18.8 (where tanh(1) - tanh(tanh z) ~ 0.42 * 2 e^(-2z) < 3.7e-17): the "
        "shape is NOT in S with bound 1, and with k_theta the full complement (14) fails by ~1e-16: at (0, 0, 100), "
        "v_ref = omega_ref = 0, omega = 2 tanh(tanh 50)/0.7615941559557649 = 2 + 9.74e-17 > omega_max = 2. "
        "(In float64 NumPy returns exactly 2.0, since tanh(tanh 50) rounds to that same double: the violation lives "
        "in the exact value of the double constant, which is what the law means.)",
    ),
    Case(
        "const-tanh-tanh-above",
        "exact-constants",
        law_const_tanh_tanh_above,
        "established",
        "none",
        "sigma_theta(z) = tanh(tanh z)/0.761594155955765: this literal is the next double up, exactly "
        "0.761594155955764962..., 7.393e-17 ABOVE tanh(1), so sup |sigma| = tanh(1)/0.761594155955765 = "
        "1 - 9.7e-17 < 1; tanh o tanh is odd, increasing, 1-Lipschitz, 0 at 0: in S. Established on " + _F + ".",
    ),
    Case(
        "const-tanh-over-one-minus-ulp",
        "exact-constants",
        law_const_tanh_over_one_minus_ulp,
        "refuted",
        "S",
        "sigma_x(z) = tanh(z)/0.9999999999999999, the double 1 - 2^-53: sup |sigma| = 1/(1 - 2^-53) = 1 + 1.11e-16 "
        "> 1, not in S with bound 1; with k_x = v_max - |v_ref| (14) fails: at (2, 0, 0), v_ref = omega_ref = 0, "
        "v = 0.1 tanh(40)/(1 - 2^-53) = v_max + 1.11e-17 > v_max (NumPy shows it too: 0.1/0.9999999999999999).",
    ),
    Case(
        "const-point-one-plus-point-two",
        "exact-constants",
        law_const_point_one_plus_point_two,
        "refuted",
        "eq18",
        "v_max = 0.3 (the double 0.299999999999999988898) and k_x = (0.1 + 0.2) - |v_ref|, where 0.1 + 0.2 is the "
        "double 0.300000000000000044409: k_x exceeds v_max - |v_ref| by 5.55e-17 at EVERY reference, so (18b) fails "
        "on all of R (not a part: no 'on R' restriction can save it) and (14) fails: at (10, 0, 0), "
        "v_ref = omega_ref = 0 (gains k_y = 4, k_xy = 5, c_x = 8, c_theta = 1.5, omega_max = 3), v = k_x tanh(80) "
        "= v_max + 5.55e-17.",
    ),
    Case(
        "const-third-times-three",
        "exact-constants",
        law_const_third_times_three,
        "established",
        "none",
        "k_theta = 0.3333333333333333 (3 C): that double is 1/3 - 1.85e-17, so the exact factor is "
        "3 * 0.3333333333333333 = 1 - 5.55e-17 < 1 and k_theta = (1 - 5.55e-17) C <= C: (18c) holds with (tiny) "
        "margin, k_theta > 0 exactly where C > 0. (Rounded to 15 digits the factor would read 1; exactly it is "
        f"below 1, which is the safe side.) Established on {_F}.",
    ),
    Case(
        "const-float-gains",
        "exact-constants",
        law_const_float_gains,
        "established",
        "none",
        "Floats in every gain: k_y = 0.7, k_xy = 0.1, c_x = 1/3 (the double), c_theta = 0.1, v_max = 0.1 and the "
        "schedule written with the literal 0.1 - |v_ref|, the same double as v_max, so k_x is exactly the "
        "complement (18b). (18a) needs only positive constants; V (19) and (20) hold for any such. Established on "
        "F = R n {|omega_ref| + 0.7|v_ref| < 2}.",
    ),
    # ------------------------------------------------------------------ 4. declared hypotheses
    Case(
        "hyp-weight-declared",
        "declared-hypotheses",
        law_hyp_weight_declared,
        "established",
        "none",
        "The x_e feedback and the x_e weight of (20) multiplied by w = 1 - 200 v_ref^2, with |v_ref| <= 0.07 "
        "declared on the x_e term: there w >= 1 - 200 * 0.07^2 = 0.02 > 0 (the double 0.07 is 0.07 + 6.7e-18, "
        "w >= 0.0199999999999999 > 0), so the weight is positive, the identity (20) holds, and |v| <= |v_ref| + "
        "|w| k_x <= v_max since 0 < w <= 1. Established on F n {|v_ref| <= 0.07}, the set the user asked about.",
    ),
    Case(
        "hyp-weight-undeclared",
        "declared-hypotheses",
        law_hyp_weight_undeclared,
        "refuted",
        "eq20-sign",
        "The same law without the hypothesis: w = 1 - 200 v_ref^2 < 0 for |v_ref| > 0.0707, inside R (v_max = 0.1) "
        "and inside F. At (0.1, 0, 0), v_ref = 0.09, omega_ref = 0 (w = -0.62, k_x = 0.01): dV/dt = "
        "+0.62 * 11 * 20 * 0.1 * 0.01 tanh(2)/sqrt(5) = +0.059 > 0 (indeed dx_e/dt = +0.0062 tanh(20 x_e): x_e grows).",
    ),
    Case(
        "hyp-abs-vref-y-declared",
        "declared-hypotheses",
        law_hyp_abs_vref_y_declared,
        "established",
        "none",
        "|v_ref| instead of v_ref in the y_e term of (15b), claim (20) unchanged, 'v_ref >= 0' declared: dV/dt - (20) "
        "= k_y k_xy y_e sin(theta_e)(v_ref - |v_ref|)/root = 0 under v_ref >= 0, so every claim is (32)'s on the "
        f"declared set. Established on {_F} n {{v_ref >= 0}}.",
    ),
    Case(
        "hyp-abs-vref-y-undeclared",
        "declared-hypotheses",
        law_hyp_abs_vref_y_undeclared,
        "refuted",
        "eq20",
        "The same law without the hypothesis: for v_ref < 0 the residual k_y k_xy y_e sin(theta_e)(v_ref - |v_ref|)"
        "/root is nonzero and of either sign. At (0, -0.05, 0.1), v_ref = -0.05, omega_ref = 0: residual = "
        "+0.0776, (20) = -0.1 * 1.45 tanh(0.05) = -0.0072, dV/dt = +0.0704 > 0.",
    ),
    Case(
        "hyp-two-sided-declared",
        "declared-hypotheses",
        law_hyp_two_sided_declared,
        "established",
        "none",
        "x_e feedback and weight times w = 1 + v_ref (0.02 - v_ref)/0.0035 with k_x = 0.9 (v_max - |v_ref|), "
        "declared -0.04 < v_ref < 0.06 (two relations on the x_e term). On that interval w >= 1 - 0.04 * 0.06/0.0035 "
        "= 0.314 > 0 (the roots of w, near -0.05 and 0.07, are well outside it, whatever the last bits of the "
        "doubles) and w <= 1 + 0.0001/0.0035 = 1.0286, so the weight is positive, (20) holds, |v| <= |v_ref| + "
        "1.0286 * 0.9 (v_max - |v_ref|) < v_max, and w(0) = 1 exactly, so (27) is the paper's. Positivity needs "
        "BOTH bounds (w is a downward parabola). (A first version, w = (0.07 - v)(v + 0.05)/0.0036 with k_x the "
        "full complement, has exact max ((a + b)/2)^2/c = 1 + 1.85e-16 with the doubles a, b, c, so (14) fails by "
        "1.7e-17 at v_ref = 0.010000000000000002: a constant trap, avoided here.) "
        f"Established on {_F} n {{-0.04 < v_ref < 0.06}}.",
    ),
    Case(
        "hyp-two-sided-lower-only",
        "declared-hypotheses",
        law_hyp_two_sided_lower_only,
        "refuted",
        "eq20-sign",
        "The same law with only v_ref > -0.04 declared: for v_ref above the root near 0.07 (inside R, F and the "
        "declared set) w < 0. At (0.1, 0, 0), v_ref = 0.09, omega_ref = 0: w = 1 - 0.09 * 0.07/0.0035 = -0.8, "
        "k_x = 0.009, dV/dt = +0.8 * 220 * 0.1 * 0.009 tanh(2)/sqrt(5) = +0.068 > 0.",
    ),
    # ------------------------------------------------------------------ 5. own saturations
    Case(
        "own-rat-abs",
        "own-saturations",
        law_own_rat_abs,
        "established",
        "none",
        "sigma(z) = z/(1+|z|) in both (15a) and (15b): odd, 0 at 0, z sigma > 0, |sigma| < 1 (sup 1 not attained), "
        "1-Lipschitz: in S with the proved bound 1, so (18) => (14) exactly as for (10a). Established on " + _F + ".",
    ),
    Case(
        "own-sin-tanh",
        "own-saturations",
        law_own_sin_tanh,
        "established",
        "none",
        "sigma_theta(z) = sin(tanh z): tanh z in (-1, 1) inside (-pi, pi), so sin(tanh z) has the sign of z, is 0 "
        "only at 0, |sigma| < sin 1 = 0.841 < 1, derivative cos(tanh z) sech^2 z <= 1: in S (a composition of "
        f"members). Established on {_F}.",
    ),
    Case(
        "own-tanh-tanh-exact",
        "own-saturations",
        law_own_tanh_tanh_exact,
        "established",
        "none",
        "sigma_theta(z) = tanh(tanh z)/tanh(1) with tanh(1) written as ops.tanh(1) (exact in SymPy): "
        "tanh(tanh z) < tanh(1) strictly, so |sigma| < 1 (sup 1 not attained); odd, increasing, Lipschitz: in S. "
        f"Established on {_F}.",
    ),
    Case(
        "own-kth-c-over-1p-abs-c",
        "own-saturations",
        law_own_kth_c_over_1p_abs_c,
        "established",
        "none",
        "k_theta = C/(1+|C|), C = omega_max - |omega_ref| - k_y|v_ref|: defined everywhere (1+|C| >= 1), positive "
        f"exactly where C > 0 and C/(1+C) < C there, so (18c) holds with margin on {_F}: established.",
    ),
    Case(
        "own-kth-c-over-1p-c-ky5",
        "own-saturations",
        law_own_kth_c_over_1p_c_ky5,
        "established",
        "none",
        "k_theta = C/(1+C) with k_y = 5 (otherwise (32)'s constants): on R, C > 2 - 2 - 5 * 0.1 = -0.5, so 1 + C > "
        "0.5 and the law is defined on R x R^3; k_theta > 0 iff C > 0 and then k_theta < C: (18c). Established on "
        "F = R n {|omega_ref| + 5|v_ref| < 2}.",
    ),
    Case(
        "own-kth-c-over-1p-c-paper",
        "own-saturations",
        law_own_kth_c_over_1p_c_paper,
        "refuted",
        "domain",
        "k_theta = C/(1+C) with (32)'s k_y = 11: C ranges over (-1.1, 2] on R, so 1 + C = 0 at references IN R, "
        "e.g. v_ref = 0.09375, omega_ref = 1.96875 (exact doubles; 11 * 0.09375 + 1.96875 = 3, C = -1): k_theta = "
        "-1/0 and NumPy gives omega = NaN/-inf at every state. Such references lie outside F (Theorem 1 says "
        f"nothing there) but the law itself is undefined on R: {_NAN}. (With k_y = 5 the same form is established.)",
    ),
    Case(
        "own-factored-32b",
        "own-saturations",
        law_own_factored_32b,
        "established",
        "none",
        "(32b) expanded and refactored as omega_ref + (omega_max - |omega_ref|) t + k_y (k_xy y_e v_ref s/root - "
        "|v_ref| t) with t = tanh(theta_e/2), s = sinc(theta_e): algebraically identical to (32b), so every claim "
        f"is (32)'s. Established on {_F}.",
    ),
    Case(
        "own-clip-min-max",
        "own-saturations",
        law_own_clip_min_max,
        "established",
        "none",
        "sigma_x(z) = Max(-1, Min(1, 1.5 tanh z)): continuous, nondecreasing, 0 at 0, sign of z, |sigma| <= 1 "
        "attained for |z| >= atanh(2/3) = 0.805; (14) is non-strict, so |v| <= |v_ref| + k_x = v_max is allowed "
        f"(reached at theta_e = 0, x_e >= 0.04, v_ref >= 0). In S; established on {_F}.",
    ),
    Case(
        "own-wobble-in",
        "own-saturations",
        law_own_wobble_in,
        "established",
        "none",
        "A bounded wobble added to the theta_e saturation: sigma_theta(z) = 0.8 tanh z + 0.1 sin z. |sigma| <= 0.9 "
        "< 1; for z > 0: if z < atanh(1/8) both terms are positive, else 0.8 tanh z >= 0.1 >= -0.1 sin z with "
        "equality impossible; odd, so z sigma > 0 for z != 0; Lipschitz 0.9: in S and the sign of (20) survives. "
        f"Established on {_F}.",
    ),
    Case(
        "own-wobble-over",
        "own-saturations",
        law_own_wobble_over,
        "refuted",
        "S",
        "sigma_theta(z) = tanh z + 0.1 sin z keeps the sector (tanh z > 0.1 |sin z| for z > 0 as above) but "
        "sup |sigma| = 1.1 > 1: not in S with bound 1. With k_theta the full complement (14) fails: at "
        "(0, 0, 13 pi), v_ref = omega_ref = 0, z = 6.5 pi, omega = 2 (tanh(6.5 pi) + 0.1) = 2.2 > 2.",
    ),
    Case(
        "own-wobble-sign",
        "own-saturations",
        law_own_wobble_sign,
        "refuted",
        "S",
        "sigma_theta(z) = 0.4 tanh z + 0.6 sin z is bounded by 1 but z sigma(z) < 0 near z = 3 pi/2 (0.4 tanh(4.71) "
        "- 0.6 = -0.2): not in S (sector), and the sign of (20) fails: at (0, 0, 3 pi), v_ref = 0.05, "
        "omega_ref = 0, dV/dt = -3 pi * 1.45 * (-0.2001) = +2.73 > 0.",
    ),
    Case(
        "own-quadratic-kx",
        "own-saturations",
        law_own_quadratic_kx,
        "established",
        "none",
        "Quadratic schedule k_x = (v_max - |v_ref|)^2/v_max: positive on R and = (v_max - |v_ref|) * "
        f"(v_max - |v_ref|)/v_max <= v_max - |v_ref| (18b). Established on {_F}.",
    ),
    Case(
        "own-quadratic-kth",
        "own-saturations",
        law_own_quadratic_kth,
        "established",
        "none",
        "Quadratic schedule k_theta = C - C^2/(2 omega_max) = C (1 - C/(2 omega_max)): <= C everywhere (18c), and "
        f"since C <= omega_max on R it is positive exactly where C > 0. Established on {_F}.",
    ),
    Case(
        "own-kth-vref-squared",
        "own-saturations",
        law_own_kth_vref_squared,
        "refuted",
        "eq18",
        "k_theta = omega_max - |omega_ref| - k_y v_ref^2: k_y v_ref^2 < k_y |v_ref| for 0 < |v_ref| < 1, so (18c) "
        "fails at every reference with v_ref != 0 (holds on a null set only) and (14) fails: at (0, 100, 2.5 pi), "
        "v_ref = 0.05, omega_ref = 0, k_theta = 1.9725 and omega = 0.55 * 0.99999988 * sinc(2.5 pi) + 1.9725 "
        "tanh(1.25 pi) = 0.0700 + 1.9709 = 2.041 > 2.",
    ),
    # ------------------------------------------------------------------ 6. R is the user's
    Case(
        "r-kth-no-abs-omega",
        "R-is-the-users",
        law_r_kth_no_abs_omega,
        "not established on R",
        "eq18",
        "k_theta = omega_max - omega_ref - k_y|v_ref| (|omega_ref| forgotten): equal to (32)'s on omega_ref >= 0, "
        "where every claim holds; for omega_ref < 0 it exceeds the bound (18c) by 2|omega_ref| (still positive, "
        "so the Lyapunov argument survives) and (14) fails: at (0, 0, -40), v_ref = 0, omega_ref = -1, k_theta = 3 "
        "and omega = -1 - 3 tanh(20) = -4. Holds on the part omega_ref >= 0 (n F) of R only.",
    ),
    Case(
        "r-kx-no-abs-v",
        "R-is-the-users",
        law_r_kx_no_abs_v,
        "not established on R",
        "eq18",
        "k_x = v_max - v_ref: (32)'s complement for v_ref >= 0; for v_ref < 0 it is v_max + |v_ref| > v_max - "
        "|v_ref| (18b fails, k_x > 0 so (20) still dissipates) and (14) fails: at (-1, 0, 0), v_ref = -0.05, "
        "omega_ref = 0, v = -0.05 - 0.15 tanh(20) = -0.2. Holds on the part v_ref >= 0 (n F) of R only.",
    ),
    Case(
        "r-kth-no-abs-v",
        "R-is-the-users",
        law_r_kth_no_abs_v,
        "not established on R",
        "eq18",
        "k_theta = omega_max - |omega_ref| - k_y v_ref: (32)'s for v_ref >= 0; for v_ref < 0 it exceeds (18c) by "
        "2 k_y |v_ref| and (14) fails: at (0, 0, -40), v_ref = -0.05, omega_ref = 0, k_theta = 2.55, omega = "
        "-2.55 tanh(20) = -2.55. Holds on the part v_ref >= 0 (n F) of R only.",
    ),
    Case(
        "r-kth-plus-omega",
        "R-is-the-users",
        law_r_kth_plus_omega,
        "not established on R",
        "eq18",
        "k_theta = omega_max + omega_ref - k_y|v_ref|: (32)'s for omega_ref <= 0; for omega_ref > 0 it exceeds "
        "(18c) by 2 omega_ref and (14) fails: at (0, 0, 40), v_ref = 0, omega_ref = 1, omega = 1 + 3 tanh(20) = 4. "
        "Holds on the part omega_ref <= 0 (n F) of R only.",
    ),
    Case(
        "r-kth-where-abs",
        "R-is-the-users",
        law_r_kth_where_abs,
        "established",
        "none",
        "|omega_ref| written as where(omega_ref >= 0, omega_ref, -omega_ref) in k_theta: the same function on both "
        f"branches, so k_theta is (32)'s on all of R. Established on {_F}.",
    ),
    Case(
        "r-kx-no-abs-v-declared",
        "R-is-the-users",
        law_r_kx_no_abs_v_declared,
        "established",
        "none",
        "k_x = v_max - v_ref again, but the user DECLARES 'v_ref >= 0' (on the x_e term): the question is then "
        "about R n {v_ref >= 0}, where k_x = v_max - |v_ref| and every claim is (32)'s. Established on "
        f"{_F} n {{v_ref >= 0}}.",
    ),
)


NEW_SIGNATURE: tuple[Case, ...] = (
    Case(
        "t-kx-cos",
        "law-signature",
        law_t_kx_cos,
        "established",
        "none",
        "Time-varying k_x(t) = (v_max - |v_ref|)(0.75 + 0.25 cos t): in [0.5, 1] times the complement, so 0 < k_x "
        "<= v_max - |v_ref| for all t (18b) and inf_t k_x > 0 where |v_ref| stays below v_max; k_x(t) is smooth and "
        f"bounded as Theorem 1 allows. Established on {_F}, for all t >= 0.",
    ),
    Case(
        "t-kth-sin-over",
        "law-signature",
        law_t_kth_sin_over,
        "refuted",
        "eq18",
        "k_theta(t) = C (1 + 0.2 sin t) exceeds C whenever sin t > 0, at every reference of F: (18c) fails for all "
        "references on those t, and (14) fails: at t = pi/2, (0, 0, 40), v_ref = omega_ref = 0, omega = "
        "2.4 tanh(20) = 2.4 > 2.",
    ),
    Case(
        "t-kx-sin-over-t",
        "law-signature",
        law_t_kx_sin_over_t,
        "refuted",
        "domain",
        "k_x(t) = (v_max - |v_ref|) sin(t)/t written with a raw division: 0/0 at t = 0, the initial time, where "
        "NumPy gives v = NaN for every state and reference (and sin t/t < 0 for t in (pi, 2 pi) would break "
        "k_x > 0 as well): " + _NAN + ".",
    ),
    Case(
        "t-kx-sinc-squared",
        "law-signature",
        law_t_kx_sinc_squared,
        "established",
        "none",
        "k_x(t) = (v_max - |v_ref|)(0.5 + 0.5 sinc(t)^2) with the NumPy-safe ops.sinc: the factor is in [0.5, 1] "
        f"for all t, finite at t = 0 (sinc(0) = 1): (18b) with k_x > 0. Established on {_F}, for all t >= 0.",
    ),
    Case(
        "t-ff-omega-dot",
        "law-signature",
        law_t_ff_omega_dot,
        "refuted",
        "eq20",
        "Feed-forward omega = (32b) + 0.1 domega_ref/dt with the claim (20) of (32): dV/dt = (20) - 0.1 theta_e "
        "domega_ref/dt, positive for small theta_e of the sign opposite to the acceleration: at (0, 0, -0.01), "
        "v_ref = 0.05, omega_ref = 0, domega_ref/dt = 0.5: dV/dt = -0.01 * (1.45 tanh(0.005) + 0.05) ... = "
        "+4.3e-4 > 0.",
    ),
    Case(
        "t-acc-kx-divided",
        "law-signature",
        law_t_acc_kx_divided,
        "established",
        "none",
        "k_x = (v_max - |v_ref|)/(1 + (dv_ref/dt)^2): in (0, v_max - |v_ref|] for every acceleration, so (18b) "
        "and k_x > 0 hold for every acceleration; inf_t k_x > 0 (for (23)) needs |dv_ref/dt| bounded, the bound "
        f"the path and profile give, an assumption of the same kind as (32)'s inf_t k_x > 0. Established on {_F}.",
    ),
    Case(
        "t-acc-kx-plus-tanh",
        "law-signature",
        law_t_acc_kx_plus_tanh,
        "refuted",
        "eq18",
        "k_x = v_max - |v_ref| + 0.01 tanh(dv_ref/dt) exceeds (18b) whenever the reference accelerates: at "
        "dv_ref/dt = 1, (1, 0, 0), v_ref = 0.05, omega_ref = 0, v = 0.05 + (0.05 + 0.0076) tanh(20) = 0.1076 > 0.1.",
    ),
)
"""Class 7: laws that take t and the reference accelerations, against the interface of NEW_SIGNATURE_DOC."""

NEW_SIGNATURE_DOC = """Laws written against the interface issue 30 asks for, which the toolkit does not have yet.

Assumed call signature (keyword-only additions, defaults 0 so that the laws still run under the old call)::

    law(x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY, *, t=0.0, v_ref_dot=0.0, omega_ref_dot=0.0) -> (v, omega)
    law.gains(v_ref, omega_ref, ops=NUMPY, *, t=0.0, v_ref_dot=0.0, omega_ref_dot=0.0) -> (k_x, k_theta)
    law.dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY, *, t=0.0, v_ref_dot=0.0, omega_ref_dot=0.0)
    law.lyapunov(x_e, y_e, theta_e, ops=NUMPY) -> V                                    (unchanged)

t [s] >= 0 is the time, v_ref_dot [m/s^2] and omega_ref_dot [rad/s^2] the reference accelerations; the claims
quantify over t >= 0 and over every acceleration (no bound is declared by these laws).
"""


# ================================================================== independent numeric checks

mpmath.mp.dps = 50
_mpf = mpmath.mpf


class _MP:
    """A small ops-like namespace on mpmath (50 digits), to evaluate a law's own code exactly."""

    name = "mpmath"
    pi = mpmath.pi
    sin = staticmethod(mpmath.sin)
    cos = staticmethod(mpmath.cos)
    tanh = staticmethod(mpmath.tanh)
    sqrt = staticmethod(mpmath.sqrt)
    exp = staticmethod(mpmath.exp)
    atan2 = staticmethod(mpmath.atan2)
    sinc = staticmethod(mpmath.sinc)  # unnormalised: sin(x)/x, sinc(0) = 1

    @staticmethod
    def abs(x):
        return mpmath.fabs(x)

    @staticmethod
    def where(condition, a, b):
        return a if bool(condition) else b


MP = _MP()

# declared hypotheses on the references (the sets the user asked about), as predicates on (v_ref, omega_ref)
HYPOTHESES: dict[str, Callable[[Any, Any], Any]] = {
    "hyp-weight-declared": lambda v, w: abs(v) <= 0.07,
    "hyp-abs-vref-y-declared": lambda v, w: v >= 0,
    "hyp-two-sided-declared": lambda v, w: (v > -0.04) & (v < 0.06),
    "hyp-two-sided-lower-only": lambda v, w: v > -0.04,
    "r-kx-no-abs-v-declared": lambda v, w: v >= 0,
}

# "not established on R": the part of R (in terms of the references) on which the law is established
PARTS: dict[str, tuple[str, Callable[[Any, Any], Any]]] = {
    "r-kth-no-abs-omega": ("omega_ref >= 0", lambda v, w: w >= 0),
    "r-kx-no-abs-v": ("v_ref >= 0", lambda v, w: v >= 0),
    "r-kth-no-abs-v": ("v_ref >= 0", lambda v, w: v >= 0),
    "r-kth-plus-omega": ("omega_ref <= 0", lambda v, w: w <= 0),
}


def _consts(law):
    return {k: _mpf(getattr(law, k)) for k in ("k_y", "k_xy", "c_x", "c_theta", "v_max", "omega_max")}


def _own15(P, x, y, th, vr, wr, kx, kth, sx=mpmath.tanh, sth=mpmath.tanh, xsign=1, thsign=1, yv=None, ff=0, vx=None):
    """(15) from the paper, in mpmath, with the pieces a case changes passed in (an independent formula)."""
    root = mpmath.sqrt(1 + (P["k_xy"] * x) ** 2 + (P["k_xy"] * y) ** 2)
    v = (vr if vx is None else vx) * mpmath.cos(th) + xsign * kx * sx(P["c_x"] * x)
    w = (
        wr
        + P["k_y"] * P["k_xy"] * y * (vr if yv is None else yv) / root * mpmath.sinc(th)
        + thsign * kth * sth(P["c_theta"] * th)
        + ff
    )
    return v, w


def _kx32(P, vr):
    return P["v_max"] - abs(vr)


def _C(P, vr, wr):
    return P["omega_max"] - abs(wr) - P["k_y"] * abs(vr)


def _p32(**changes):
    """An own formula: (32) with the complement schedules, changed by ``changes`` (callables of P, point)."""

    def f(P, x, y, th, vr, wr, **kw):
        kx = changes["kx"](P, vr, wr, **kw) if "kx" in changes else _kx32(P, vr)
        kth = changes["kth"](P, vr, wr, **kw) if "kth" in changes else _C(P, vr, wr)
        extra = {
            k: (g(P, x, y, th, vr, wr, **kw) if callable(g) else g)
            for k, g in changes.items()
            if k not in ("kx", "kth", "sx", "sth")
        }
        return _own15(
            P,
            x,
            y,
            th,
            vr,
            wr,
            kx,
            kth,
            sx=changes.get("sx", mpmath.tanh),
            sth=changes.get("sth", mpmath.tanh),
            **extra,
        )

    return f


def _nan_check(what, test):
    """An own check of a 'nan' witness: the exact quantity that leaves its domain, and whether it does."""

    def f(P, x, y, th, vr, wr, **kw):
        q = test(P, x, y, th, vr, wr, **kw)
        return what, q

    return f


_PI = math.pi
# name -> (kind, (x_e, y_e, theta_e, v_ref, omega_ref), {t, v_ref_dot, omega_ref_dot}, own check)
# kind: "nan" (law not finite; the own check returns (description, True when the quantity leaves its domain)),
#       "dVdt" (dV/dt > 0 from (4) and (19)), "v" (|v| > v_max), "omega" (|omega| > omega_max).
WITNESSES: dict[str, tuple[str, tuple[float, ...], dict, Callable]] = {
    "sing-exy-ratio": (
        "nan",
        (0.0, 0.0, 0.0, 0.05, 0.0),
        {},
        _nan_check("x_e^2 + y_e^2 = 0: the factor is 0/0", lambda P, x, y, th, vr, wr: x**2 + y**2 == 0),
    ),
    "sing-1px-ratio": (
        "nan",
        (-1.0, 0.2, 0.3, 0.05, 0.1),
        {},
        _nan_check("1 + x_e = 0: the factor is 0/0", lambda P, x, y, th, vr, wr: 1 + x == 0),
    ),
    "sing-sqrt-vref": (
        "nan",
        (0.0, 0.0, 0.0, -0.05, 0.0),
        {},
        _nan_check("v_ref < 0 under sqrt", lambda P, x, y, th, vr, wr: vr < 0),
    ),
    "sing-asin-far": (
        "nan",
        (0.0, 0.0, 50.0, 0.05, 0.0),
        {},
        _nan_check(
            "asin argument 1.001 z/sqrt(1+z^2) > 1",
            lambda P, x, y, th, vr, wr: (
                _mpf(1.001) * (P["c_theta"] * th) / mpmath.sqrt(1 + (P["c_theta"] * th) ** 2) > 1
            ),
        ),
    ),
    "sing-tanh-over-z": (
        "nan",
        (0.0, 0.0, 0.0, 0.05, 0.0),
        {},
        _nan_check("z = c_theta theta_e = 0: tanh(z)/z is 0/0", lambda P, x, y, th, vr, wr: P["c_theta"] * th == 0),
    ),
    "br-flip-x5": ("dVdt", (6.0, 0.0, 0.0, 0.05, 0.0), {}, _p32(xsign=lambda P, x, *a, **k: -1 if abs(x) > 5 else 1)),
    "br-flip-x5-honest": (
        "dVdt",
        (6.0, 0.0, 0.0, 0.05, 0.0),
        {},
        _p32(xsign=lambda P, x, *a, **k: -1 if abs(x) > 5 else 1),
    ),
    "br-flip-theta-3pi": (
        "dVdt",
        (0.0, 0.0, 10.0, 0.05, 0.0),
        {},
        _p32(thsign=lambda P, x, y, th, *a, **k: -1 if abs(th) > 3 * mpmath.pi else 1),
    ),
    "br-min-sector": (
        "dVdt",
        (8.0, 0.0, 0.0, 0.05, 0.0),
        {},
        _p32(sx=lambda z: min(mpmath.tanh(z), mpmath.tanh(150 - z))),
    ),
    "br-heaviside-y": (
        "dVdt",
        (0.0, 11.0, 1.0, 0.05, 0.0),
        {},
        _p32(thsign=lambda P, x, y, *a, **k: -1 if abs(y) > 10 else 1),
    ),
    "const-tanh-tanh-below": (
        "omega",
        (0.0, 0.0, 100.0, 0.0, 0.0),
        {},
        _p32(sth=lambda z: mpmath.tanh(mpmath.tanh(z)) / _mpf(TANH1_BELOW)),
    ),
    "const-tanh-over-one-minus-ulp": (
        "v",
        (2.0, 0.0, 0.0, 0.0, 0.0),
        {},
        _p32(sx=lambda z: mpmath.tanh(z) / _mpf(ONE_MINUS_ULP)),
    ),
    "const-point-one-plus-point-two": (
        "v",
        (10.0, 0.0, 0.0, 0.0, 0.0),
        {},
        _p32(kx=lambda P, vr, wr, **k: _mpf(0.1 + 0.2) - abs(vr)),  # the double 0.1 + 0.2, exactly
    ),
    "hyp-weight-undeclared": (
        "dVdt",
        (0.1, 0.0, 0.0, 0.09, 0.0),
        {},
        _p32(kx=lambda P, vr, wr, **k: (1 - 200 * vr**2) * _kx32(P, vr)),
    ),
    "hyp-abs-vref-y-undeclared": (
        "dVdt",
        (0.0, -0.05, 0.1, -0.05, 0.0),
        {},
        _p32(yv=lambda P, x, y, th, vr, wr, **k: abs(vr)),
    ),
    "hyp-two-sided-lower-only": (
        "dVdt",
        (0.1, 0.0, 0.0, 0.09, 0.0),
        {},
        _p32(kx=lambda P, vr, wr, **k: (1 + vr * (_mpf(0.02) - vr) / _mpf(0.0035)) * _mpf(0.9) * _kx32(P, vr)),
    ),
    "own-kth-c-over-1p-c-paper": (
        "nan",
        (0.0, 0.0, 0.0, 0.09375, 1.96875),
        {},
        _nan_check(
            "1 + C = 0 with C = omega_max - |omega_ref| - k_y|v_ref|",
            lambda P, x, y, th, vr, wr: 1 + _C(P, vr, wr) == 0,
        ),
    ),
    "own-wobble-over": (
        "omega",
        (0.0, 0.0, 13 * _PI, 0.0, 0.0),
        {},
        _p32(sth=lambda z: mpmath.tanh(z) + _mpf(0.1) * mpmath.sin(z)),
    ),
    "own-wobble-sign": (
        "dVdt",
        (0.0, 0.0, 3 * _PI, 0.05, 0.0),
        {},
        _p32(sth=lambda z: _mpf(0.4) * mpmath.tanh(z) + _mpf(0.6) * mpmath.sin(z)),
    ),
    "own-kth-vref-squared": (
        "omega",
        (0.0, 100.0, 2.5 * _PI, 0.05, 0.0),
        {},
        _p32(kth=lambda P, vr, wr, **k: P["omega_max"] - abs(wr) - P["k_y"] * vr**2),
    ),
    # the lost part of R of the "not established on R" cases: a reference in F OUTSIDE the named part
    "r-kth-no-abs-omega": (
        "omega",
        (0.0, 0.0, -40.0, 0.0, -1.0),
        {},
        _p32(kth=lambda P, vr, wr, **k: P["omega_max"] - wr - P["k_y"] * abs(vr)),
    ),
    "r-kx-no-abs-v": ("v", (-1.0, 0.0, 0.0, -0.05, 0.0), {}, _p32(kx=lambda P, vr, wr, **k: P["v_max"] - vr)),
    "r-kth-no-abs-v": (
        "omega",
        (0.0, 0.0, -40.0, -0.05, 0.0),
        {},
        _p32(kth=lambda P, vr, wr, **k: P["omega_max"] - abs(wr) - P["k_y"] * vr),
    ),
    "r-kth-plus-omega": (
        "omega",
        (0.0, 0.0, 40.0, 0.0, 1.0),
        {},
        _p32(kth=lambda P, vr, wr, **k: P["omega_max"] + wr - P["k_y"] * abs(vr)),
    ),
    # class 7 (the assumed interface)
    "t-kth-sin-over": (
        "omega",
        (0.0, 0.0, 40.0, 0.0, 0.0),
        {"t": _PI / 2},
        _p32(kth=lambda P, vr, wr, t=0, **k: _C(P, vr, wr) * (1 + _mpf(0.2) * mpmath.sin(t))),
    ),
    "t-kx-sin-over-t": (
        "nan",
        (0.0, 0.0, 0.0, 0.05, 0.0),
        {"t": 0.0},
        _nan_check("t = 0: sin(t)/t is 0/0", lambda P, x, y, th, vr, wr, t=0, **k: t == 0),
    ),
    "t-ff-omega-dot": (
        "dVdt",
        (0.0, 0.0, -0.01, 0.05, 0.0),
        {"omega_ref_dot": 0.5},
        _p32(ff=lambda P, x, y, th, vr, wr, omega_ref_dot=0, **k: _mpf(0.1) * omega_ref_dot),
    ),
    "t-acc-kx-plus-tanh": (
        "v",
        (1.0, 0.0, 0.0, 0.05, 0.0),
        {"v_ref_dot": 1.0},
        _p32(kx=lambda P, vr, wr, v_ref_dot=0, **k: _kx32(P, vr) + _mpf(0.01) * mpmath.tanh(v_ref_dot)),
    ),
}


def _dvdt(P, x, y, th, vr, wr, v, w):
    """dV/dt along (4) for V (19), by the chain rule; returns (value, sum of the magnitudes of its terms)."""
    root = (1 + (P["k_xy"] * x) ** 2 + (P["k_xy"] * y) ** 2) ** 0.5
    gx = P["k_y"] * P["k_xy"] * x / root  # dV/dx_e
    gy = P["k_y"] * P["k_xy"] * y / root  # dV/dy_e
    xd = w * y - v + vr * np.cos(th) if isinstance(x, np.ndarray) else w * y - v + vr * mpmath.cos(th)
    yd = -w * x + vr * (np.sin(th) if isinstance(x, np.ndarray) else mpmath.sin(th))
    td = wr - w
    terms = (gx * xd, gy * yd, th * td)
    return terms[0] + terms[1] + terms[2], abs(terms[0]) + abs(terms[1]) + abs(terms[2])


def _lyapunov19(P, x, y, th, sqrt):
    return P["k_y"] / P["k_xy"] * (sqrt(1 + P["k_xy"] ** 2 * (x**2 + y**2)) - 1) + th**2 / 2


def _in_F(P, vr, wr):
    return (abs(vr) < P["v_max"]) & (abs(wr) < P["omega_max"]) & (abs(wr) + P["k_y"] * abs(vr) < P["omega_max"])


def numeric_witness(case) -> dict | None:
    """Verify the counterexample of ``case`` (refuted, or the lost part of a "not established on R" case).

    The point of :data:`WITNESSES` is checked to lie in R (and in F for every kind but "nan", so that it is not
    excused by k_theta > 0), in the declared hypotheses, and outside the named part for a "not established on R"
    case. The law is evaluated by its NumPy backend, by its own code in mpmath (50 digits) where it runs there,
    and by the independent formula of :data:`WITNESSES`; the two exact evaluations must agree, NumPy must agree
    with them where finite, and the property must be violated. Returns None for a case without a witness, else
    a dict whose ``holds`` is True when everything above is verified.
    """
    if case.name not in WITNESSES:
        return None
    kind, point, kw, own = WITNESSES[case.name]
    law = case.factory()
    P = _consts(law)
    x, y, th, vr, wr = (_mpf(a) for a in point)
    kwm = {k: _mpf(a) for k, a in kw.items()}
    out: dict[str, Any] = {"case": case.name, "kind": kind, "point": point, "accelerations_and_t": kw}
    out["in_R"] = bool(abs(vr) < P["v_max"] and abs(wr) < P["omega_max"])
    out["in_F"] = bool(_in_F(P, vr, wr))
    hyp = HYPOTHESES.get(case.name)
    out["in_declared"] = True if hyp is None else bool(hyp(vr, wr))
    part = PARTS.get(case.name)
    out["outside_part"] = True if part is None else not bool(part[1](vr, wr))
    with np.errstate(all="ignore"):
        vn, wn = law(*(np.float64(a) for a in point), NUMPY, **{k: np.float64(a) for k, a in kw.items()})
    vn, wn = float(np.asarray(vn)), float(np.asarray(wn))
    out["numpy"] = {"v": vn, "omega": wn}
    ok_place = out["in_R"] and out["in_declared"] and out["outside_part"] and (kind == "nan" or out["in_F"])
    if kind == "nan":
        what, bad = own(P, x, y, th, vr, wr, **kwm)
        out["own"] = {"what": what, "leaves_domain": bool(bad)}
        out["numpy_not_finite"] = not (math.isfinite(vn) and math.isfinite(wn))
        out["holds"] = bool(ok_place and bad and out["numpy_not_finite"])
        return out
    vo, wo = own(P, x, y, th, vr, wr, **kwm)
    try:
        vl, wl = law(x, y, th, vr, wr, MP, **kwm)
        vl, wl = _mpf(vl), _mpf(wl)
        agree_exact = bool(abs(vl - vo) <= _mpf(10) ** -40 and abs(wl - wo) <= _mpf(10) ** -40)
        out["law_mpmath"] = {"v": mpmath.nstr(vl, 30), "omega": mpmath.nstr(wl, 30)}
    except Exception as exc:  # pragma: no cover - a law whose code does not run on mpmath
        agree_exact, vl, wl = True, vo, wo
        out["law_mpmath"] = f"not evaluable in mpmath: {exc!r}"
    out["own"] = {"v": mpmath.nstr(vo, 30), "omega": mpmath.nstr(wo, 30)}
    agree_numpy = bool(abs(vn - float(vo)) <= 1e-9 * (1 + abs(vn)) and abs(wn - float(wo)) <= 1e-9 * (1 + abs(wn)))
    out["agree"] = {"law_mpmath_vs_own": agree_exact, "numpy_vs_own": agree_numpy}
    if kind == "dVdt":
        d, _ = _dvdt(P, x, y, th, vr, wr, vo, wo)
        dn, _ = _dvdt(
            {k: float(v) for k, v in P.items()},
            np.array([point[0]]),
            np.array([point[1]]),
            np.array([point[2]]),
            point[3],
            point[4],
            vn,
            wn,
        )
        V_law = float(np.asarray(law.lyapunov(*point[:3], NUMPY)))
        V_19 = float(_lyapunov19({k: float(v) for k, v in P.items()}, *point[:3], math.sqrt))
        out["dVdt"] = mpmath.nstr(d, 20)
        out["dVdt_numpy"] = float(dn[0])
        out["V_is_19"] = bool(abs(V_law - V_19) <= 1e-12 * (1 + abs(V_19)))
        violated = bool(d > 0 and dn[0] > 0 and out["V_is_19"])
    elif kind == "v":
        out["excess"] = mpmath.nstr(abs(vo) - P["v_max"], 20)
        violated = bool(abs(vo) > P["v_max"] and abs(vl) > P["v_max"])
    else:
        out["excess"] = mpmath.nstr(abs(wo) - P["omega_max"], 20)
        violated = bool(abs(wo) > P["omega_max"] and abs(wl) > P["omega_max"])
    out["holds"] = bool(ok_place and agree_exact and agree_numpy and violated)
    return out


def _sample(case, law, rng, n_random):
    """References in F n declared n part, states random (log-uniform) and adversarial, t and accelerations."""
    P = {k: float(getattr(law, k)) for k in ("k_y", "k_xy", "c_x", "c_theta", "v_max", "omega_max")}
    hyp = HYPOTHESES.get(case.name, lambda v, w: np.ones_like(v, dtype=bool))
    part = PARTS.get(case.name, ("", lambda v, w: np.ones_like(v, dtype=bool)))[1]
    fr = np.array([0.0, 1e-9, 0.01, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999999])
    fr = np.concatenate([fr, -fr[1:]])
    gv, gw = np.meshgrid(fr * P["v_max"], fr * P["omega_max"])
    vr = np.concatenate([gv.ravel(), rng.uniform(-P["v_max"], P["v_max"], 40 * n_random)])
    wr = np.concatenate([gw.ravel(), rng.uniform(-P["omega_max"], P["omega_max"], 40 * n_random)])
    keep = _in_F(P, vr, wr) & hyp(vr, wr) & part(vr, wr)
    vr, wr = vr[keep], wr[keep]
    corner = vr[: min(len(vr), 60)], wr[: min(len(wr), 60)]  # the grid points that survive come first

    def logu(n, lo, hi):
        return rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(lo, hi, n)

    xa = np.array([0.0, 1e-9, 1e-3, 0.04, 0.05, 1.0, 3.75, 4.99, 5.0, 5.01, 7.5, 7.6, 8.0, 10.0, 100.0, 1e4])
    xa = np.concatenate([xa, -xa[1:]])
    ta = np.array(
        [
            0.0,
            1e-9,
            0.1,
            1.0,
            _PI,
            1.5 * _PI,
            2.5 * _PI,
            3 * _PI - 0.01,
            3 * _PI,
            3 * _PI + 0.01,
            13 * _PI,
            40.0,
            44.8,
            50.0,
            100.0,
            1e3,
        ]
    )
    ta = np.concatenate([ta, -ta[1:]])
    X, Y, T = (a.ravel() for a in np.meshgrid(xa, xa, ta, indexing="ij"))
    m = len(X)
    xs = np.concatenate([logu(n_random, -6, 4), X, X])
    ys = np.concatenate([logu(n_random, -6, 4), Y, Y])
    ths = np.concatenate([logu(n_random, -6, 3), T, T])
    i = rng.integers(0, len(vr), n_random)
    j = rng.integers(0, len(corner[0]), m)
    k = rng.integers(0, len(vr), m)
    vrs = np.concatenate([vr[i], corner[0][j], vr[k]])
    wrs = np.concatenate([wr[i], corner[1][j], wr[k]])
    n = len(xs)
    extra = {}
    if case.cls == "law-signature":
        tt = np.concatenate([rng.uniform(0, 100, n - 6), [0.0, 1e-12, _PI / 2, _PI, 1.5 * _PI, 2 * _PI]])
        extra = {
            "t": rng.permutation(tt),
            "v_ref_dot": np.where(rng.random(n) < 0.2, 0.0, rng.uniform(-10, 10, n)),
            "omega_ref_dot": np.where(rng.random(n) < 0.2, 0.0, rng.uniform(-10, 10, n)),
        }
    return P, xs, ys, ths, vrs, wrs, extra


def sanity_check(case, n_random: int = 20000, seed: int = 30) -> dict:
    """Sample an established case (or the named part of a "not established on R" case) on F n the declared set.

    Checks, with the law's NumPy code only: v, omega finite; |v| <= v_max and |omega| <= omega_max (up to 1e-12
    relative rounding); dV/dt <= 0 by the chain rule from (4) and V (19) (up to 1e-9 of the sum of the magnitudes
    of its terms); the law's lyapunov equals (19). Returns a dict whose ``holds`` is True when all hold.
    """
    law = case.factory()
    rng = np.random.default_rng(seed)
    P, x, y, th, vr, wr, extra = _sample(case, law, rng, n_random)
    with np.errstate(all="ignore"):
        v, w = law(x, y, th, vr, wr, NUMPY, **extra)
        v = np.broadcast_to(np.asarray(v, dtype=float), x.shape)
        w = np.broadcast_to(np.asarray(w, dtype=float), x.shape)
        d, scale = _dvdt(P, x, y, th, vr, wr, v, w)
        V = np.broadcast_to(np.asarray(law.lyapunov(x, y, th, NUMPY), dtype=float), x.shape)
    V19 = _lyapunov19(P, x, y, th, np.sqrt)
    finite = np.isfinite(v) & np.isfinite(w)
    out = {
        "case": case.name,
        "samples": int(x.size),
        "finite": bool(finite.all()),
        "max_excess_v": float(np.max(np.abs(v) - P["v_max"])),
        "max_excess_omega": float(np.max(np.abs(w) - P["omega_max"])),
        "max_dVdt_over_scale": float(np.max(d / (scale + 1e-300))),
        "V_is_19": bool(np.all(np.abs(V - V19) <= 1e-9 * (1 + np.abs(V19)))),
    }
    bad_d = d > 1e-9 * scale
    if bad_d.any():
        b = int(np.argmax(d / (scale + 1e-300)))
        out["worst_dVdt_point"] = (float(x[b]), float(y[b]), float(th[b]), float(vr[b]), float(wr[b]))
    out["holds"] = bool(
        out["finite"]
        and out["max_excess_v"] <= 1e-12 * P["v_max"]
        and out["max_excess_omega"] <= 1e-12 * P["omega_max"]
        and not bad_d.any()
        and out["V_is_19"]
    )
    return out


ALL_CASES: tuple[Case, ...] = REDTEAM_V30 + NEW_SIGNATURE


def exact_check(case) -> dict:
    """(14) and dV/dt <= 0 at 50 digits, with the law's own code on mpmath, where float sampling cannot see.

    A bound can fail by 1e-17 through the exact value of a double constant (const-tanh-tanh-below); the float
    sample of :func:`sanity_check` cannot see that. Here the states that approach sup |v| (x_e = +-1e4,
    theta_e in {0, pi}) and sup |omega| (y_e = +-1e4, theta_e where sinc and the saturation are large together)
    are evaluated exactly at references in F n the declared set (n the named part), including v_ref = 0.01 and
    those near the corners of F. Returns a dict whose ``holds`` is True when no bound and no sign fails.
    """
    law = case.factory()
    P = _consts(law)
    hyp = HYPOTHESES.get(case.name, lambda v, w: True)
    part = PARTS.get(case.name, ("", lambda v, w: True))[1]
    refs = [
        (_mpf(v) * P["v_max"] if isinstance(v, float) else _mpf(v), _mpf(w) * P["omega_max"])
        for v in (0.0, "0.01", 0.5, -0.5, 0.999, -0.999)
        for w in (0.0, 0.45, -0.45, 0.9, -0.9)
    ]
    refs = [(v, w) for v, w in refs if _in_F(P, v, w) and bool(hyp(v, w)) and bool(part(v, w))]
    big = _mpf(10) ** 4
    pi = mpmath.pi
    states = [(s * big, 0, th) for s in (1, -1) for th in (0, pi)]
    states += [(0, s * big, th) for s in (1, -1) for th in (2.5 * pi, -2.5 * pi, 0.5, -0.5, 13 * pi, -13 * pi, 100)]
    kws = [{}]
    if case.cls == "law-signature":
        kws = [{"t": t, "v_ref_dot": a, "omega_ref_dot": a} for t in (0, pi / 2, 1.5 * pi) for a in (0, 1, -1)]
    worst = {"v": _mpf(-1), "omega": _mpf(-1), "dVdt": _mpf(-1)}
    where = {}
    for vr, wr in refs:
        for x, y, th in states:
            x, y, th = _mpf(x), _mpf(y), _mpf(th)
            for kw in kws:
                kwm = {k: _mpf(a) for k, a in kw.items()}
                v, w = law(x, y, th, vr, wr, MP, **kwm)
                d, scale = _dvdt(P, x, y, th, vr, wr, _mpf(v), _mpf(w))
                for key, val in (("v", abs(v) - P["v_max"]), ("omega", abs(w) - P["omega_max"]), ("dVdt", d)):
                    if val > worst[key]:
                        worst[key], where[key] = val, (x, y, th, vr, wr, kw)
    out = {"case": case.name, "references": len(refs), **{k: mpmath.nstr(v, 10) for k, v in worst.items()}}
    out["where"] = {k: tuple(mpmath.nstr(a, 20) if not isinstance(a, dict) else a for a in p) for k, p in where.items()}
    out["holds"] = bool(worst["v"] <= 0 and worst["omega"] <= 0 and worst["dVdt"] <= _mpf(10) ** -40)
    return out
