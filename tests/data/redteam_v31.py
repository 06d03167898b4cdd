"""Red-team corpus 31: laws NEXT TO the kinds of the earlier corpora, each with the verdict the mathematics demands.

Every entry of :data:`REDTEAM_V31` is ``Case(name, cls, factory, verdict, deciding, why)`` as in
``tests/data/redteam_v30.py``:

* ``cls`` is one of :data:`CLASSES`:

  - ``"shapes"``: own saturations sigma next to (9): odd but not monotone on a far interval (a dip), an isolated
    zero away from 0, a dead zone (a plateau at value 0), a kink written with abs, sign(z) (1 - exp(-|z|)),
    tanh(z) |sin z| (zeros at k pi), tanh written through exp (overflow to inf/inf) and its overflow-safe form,
    a decimal factor 1 + 1e-16 that is the double 1.0;
  - ``"schedules"``: k_x(t), k_theta(t) as functions of v_ref, omega_ref that touch (18b) only at the boundary,
    break it on an arch, at one reference, on a floor/ceil grid, on a band near v_max (max), that cap (18c) with
    min, or are NaN at the boundary of R (fine) or on the curve C = 0 inside R (not fine);
  - ``"y-term"``: the y_e term of (15b) replaced (y_e/root^2, (2/pi) atan(k_xy y_e), |sinc|) with the claim (20)
    of the paper inherited, and y_e/root^2 with its own, honest V;
  - ``"float-expressions"``: terms that vanish on the reals but are written as float expressions
    (sin^2 + cos^2 - 1, cosh^2 - sinh^2 - 1), a term absorbed by rounding (2e20 ((1 + 1e-20 theta_e) - 1)),
    near-equal constants ((0.1 + 0.2) * 110 / 3 for k_y, (0.1 + 0.2) - 0.2 and 0.3 - 0.2 for v_max).

* ``verdict`` is the verdict on the law as a whole for Theorem 1 of Kostic et al. (CDC 2009), in the vocabulary
  of the earlier corpora: ``"established"``, ``"refuted"`` (a verified counterexample inside R, inside F unless it
  is a point where the law is undefined, is in :data:`WITNESSES`), ``"not established"``, ``"not established on
  R"`` (proved on a part of R of positive measure, :data:`PARTS`, with a witness in the lost part);
* ``deciding`` is the hypothesis that decides it (``"domain"``, ``"S"``, ``"eq18"``, ``"eq14"``, ``"eq20"``,
  ``"backends"``, ``"zero-set"``, ``"none"``);
* ``why`` is the mathematics.

Conventions (``root = sqrt(1 + (k_xy x_e)^2 + (k_xy y_e)^2)``, C = omega_max - |omega_ref| - k_y |v_ref|)::

    (4)    dx_e/dt = omega y_e - v + v_ref cos(theta_e),  dy_e/dt = -omega x_e + v_ref sin(theta_e),
           dtheta_e/dt = omega_ref - omega
    (15a)  v = v_ref cos(theta_e) + k_x sigma_x(c_x x_e)
    (15b)  omega = omega_ref + k_y k_xy y_e v_ref / root * sinc(theta_e) + k_theta sigma_theta(c_theta theta_e)
    (19)   V = (k_y / k_xy) (root - 1) + theta_e^2 / 2

R = {|v_ref| < v_max, |omega_ref| < omega_max}; F = R n {C > 0} (k_theta > 0 needs it).  As in corpus 30: a float
literal is the double it holds, exactly, and the operations are exact (the 50-digit reading); a law that is
NaN or infinite, as its backends evaluate it, at a point of R x R^3 is refuted ("domain": the simulator runs the
NumPy form); a schedule that breaks (18b)/(18c) where (14) then fails is refuted when (18) holds at most on a null
set, "not established on R" when it holds on a part of positive measure (named in :data:`PARTS`).  Theorem 1's
k_x(t), k_theta(t) need not be continuous in t (definition (8) asks only that they be bounded), so a schedule
with jumps in v_ref that meets (18) is established.

The verdicts were derived from the paper alone, by hand (with scratch computations), NOT from ``cftc derive``.
Checks of the corpus itself (with the laws' own NumPy code, their own code on mpmath at 50 digits, and formulas
written here): :func:`numeric_witness` (every refuted case and the lost part of every "not established on R"
case; witness kinds "nan", "v", "omega", "dVdt", "equilibrium"), :func:`sanity_check` (dense float sample of every
established case and of the named part: finite, |v| <= v_max, |omega| <= omega_max, dV/dt <= 0 with the law's own
V) and :func:`exact_check` (the same at 50 digits where the bounds are approached).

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

from toolkit import Kostic2009
from toolkit.controllers.base import DissipationTerm
from toolkit.model.ops import NUMPY
from toolkit.model.shaping import Saturation

# ------------------------------------------------------------------ the case record


@dataclass(frozen=True)
class Case:
    name: str
    cls: str
    factory: Callable[[], object]
    verdict: str  # "established" | "refuted" | "not established" | "not established on R"
    deciding: str  # "domain" "S" "eq18" "eq14" "eq20" "backends" "zero-set" "none"
    why: str


CLASSES = ("shapes", "schedules", "y-term", "float-expressions")

PAPER = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)

# ------------------------------------------------------------------ backend functions outside the Ops vocabulary


def _lib(ops):
    return getattr(ops, "name", "numpy")


def _fn(name):
    """The backend's own ``name`` (log, floor, ceil, atan, cosh, sinh), dispatched on ``ops.name``."""

    def f(x, ops):
        lib = _lib(ops)
        if lib == "sympy":
            import sympy as sp

            return getattr(sp, {"ceil": "ceiling"}.get(name, name))(x)
        if lib == "casadi":
            import casadi as ca

            return getattr(ca, name)(x)
        if lib == "mpmath":
            return getattr(mpmath, name)(x)
        return getattr(np, {"atan": "arctan"}.get(name, name))(x)

    return f


_log, _floor, _ceil, _atan, _cosh, _sinh = (_fn(n) for n in ("log", "floor", "ceil", "atan", "cosh", "sinh"))


def _min(a, b, ops):
    lib = _lib(ops)
    if lib == "sympy":
        import sympy as sp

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
        import sympy as sp

        return sp.Max(a, b)
    if lib == "casadi":
        import casadi as ca

        return ca.fmax(a, b)
    if lib == "mpmath":
        return max(a, b)
    return np.maximum(a, b)


def _sgn(z, ops):
    """+1 for z > 0, -1 otherwise (only multiplied by factors that vanish at z = 0)."""
    return ops.where(z > 0, 1.0, -1.0)


# ------------------------------------------------------------------ the paper's pieces


def _root(c, x_e, y_e, ops):
    return ops.sqrt(1 + (c.k_xy * x_e) ** 2 + (c.k_xy * y_e) ** 2)


def _complement(c, v_ref, omega_ref, ops):
    """C = omega_max - |omega_ref| - k_y |v_ref|, the right-hand side of (18c)."""
    return c.omega_max - ops.abs(omega_ref) - c.k_y * ops.abs(v_ref)


class Law(Kostic2009):
    """(15) written out with hooks: ``_kx``, ``_kth`` (the schedules), ``_yterm`` (the y_e term of (15b)),
    ``_extra`` (added to omega).  The claim (20) and V (19) are Kostic2009's unless a subclass overrides them."""

    GRAD = "19"  # which V the corpus checks use: "19" or "log" (LogV below)

    def _kx(self, v_ref, omega_ref, ops):
        return self.v_max - ops.abs(v_ref)

    def _kth(self, v_ref, omega_ref, ops):
        return _complement(self, v_ref, omega_ref, ops)

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return self._kx(v_ref, omega_ref, ops), self._kth(v_ref, omega_ref, ops)

    def _yterm(self, x_e, y_e, theta_e, v_ref, ops):
        return self.k_y * self.k_xy * y_e * v_ref / _root(self, x_e, y_e, ops) * ops.sinc(theta_e)

    def _extra(self, x_e, y_e, theta_e, v_ref, omega_ref, ops):
        return 0.0

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self._yterm(x_e, y_e, theta_e, v_ref, ops)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
            + self._extra(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        )
        return v, w


def _with(term, **changes):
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


# ================================================================== class 1: shapes


def _dip(z, ops):  # tanh z (1 - 0.9 exp(-(|z| - 5)^2)): odd, dips to 0.1 tanh 5 at |z| = 5, in S
    return ops.tanh(z) * (1 - 0.9 * ops.exp(-((ops.abs(z) - 5) ** 2)))


def _isolated_zero(z, ops):  # tanh z (1 - exp(-(|z| - 5)^2)): zero at |z| = 5, NOT in S
    return ops.tanh(z) * (1 - ops.exp(-((ops.abs(z) - 5) ** 2)))


def _dead_zone(z, ops):  # sgn(z) tanh(max(|z| - 1, 0)): 0 on [-1, 1], NOT in S
    return _sgn(z, ops) * ops.tanh(_max(ops.abs(z) - 1, 0.0, ops))


def _abs_clip(z, ops):  # (|z + 1| - |z - 1|)/2 = clip(z, -1, 1): kinks at +-1, in S
    return (ops.abs(z + 1) - ops.abs(z - 1)) / 2


def _sign_exp(z, ops):  # sgn(z) (1 - exp(-|z|)): in S
    return _sgn(z, ops) * (1 - ops.exp(-ops.abs(z)))


def _abs_sin(z, ops):  # tanh z |sin z|: zeros at k pi, NOT in S
    return ops.tanh(z) * ops.abs(ops.sin(z))


def _exp_tanh(z, ops):  # (e^{2z} - 1)/(e^{2z} + 1) = tanh z on the reals; inf/inf = NaN in floats for z > 354.9
    e = ops.exp(2 * z)
    return (e - 1) / (e + 1)


def _exp_tanh_safe(z, ops):  # 1 - 2/(e^{2z} + 1) = tanh z; finite in floats everywhere (2/inf = 0)
    return 1 - 2 / (ops.exp(2 * z) + 1)


def _ulp_one(z, ops):  # (1 + 1e-16) tanh z: 1 + 1e-16 is the double 1.0
    return (1 + 1e-16) * ops.tanh(z)


DIP = Saturation("dip", _dip)
ISOLATED_ZERO = Saturation("isolated-zero", _isolated_zero)
DEAD_ZONE = Saturation("dead-zone", _dead_zone)
ABS_CLIP = Saturation("abs-clip", _abs_clip)
SIGN_EXP = Saturation("sign-exp", _sign_exp)
ABS_SIN = Saturation("abs-sin", _abs_sin)
EXP_TANH = Saturation("exp-tanh", _exp_tanh)
EXP_TANH_SAFE = Saturation("exp-tanh-safe", _exp_tanh_safe)
ULP_ONE = Saturation("ulp-one", _ulp_one)


def law_sat_dip():
    return Law(**PAPER, saturation_x=DIP)


def law_sat_isolated_zero():
    return Law(**PAPER, saturation_x=ISOLATED_ZERO)


def law_sat_dead_zone():
    return Law(**PAPER, saturation_x=DEAD_ZONE)


def law_sat_abs_clip():
    return Law(**PAPER, saturation_theta=ABS_CLIP)


def law_sat_sign_exp():
    return Law(**PAPER, saturation_x=SIGN_EXP)


def law_sat_abs_sin():
    return Law(**PAPER, saturation_theta=ABS_SIN)


def law_sat_exp_tanh():
    return Law(**PAPER, saturation_theta=EXP_TANH)


def law_sat_exp_tanh_safe():
    return Law(**PAPER, saturation_theta=EXP_TANH_SAFE)


def law_sat_ulp_one():
    return Law(**PAPER, saturation_x=ULP_ONE)


# ================================================================== class 2: schedules


class KxQuadTouch(Law):
    """k_x = (v_max - |v_ref|)(1 - u + u^2), u = |v_ref|/v_max: <= (18b), equal only at u = 0 and u = 1."""

    def _kx(self, v_ref, omega_ref, ops):
        u = ops.abs(v_ref) / self.v_max
        return (self.v_max - ops.abs(v_ref)) * (1 - u + u**2)


class KxCosArch(Law):
    """k_x = v_max cos(pi |v_ref| / (2 v_max)) >= v_max - |v_ref| (concave arch over the chord)."""

    def _kx(self, v_ref, omega_ref, ops):
        return self.v_max * ops.cos(ops.pi * ops.abs(v_ref) / (2 * self.v_max))


class KthCosArch(Law):
    """k_theta = omega_max cos(pi |omega_ref| / (2 omega_max)) - k_y |v_ref|."""

    def _kth(self, v_ref, omega_ref, ops):
        return self.omega_max * ops.cos(ops.pi * ops.abs(omega_ref) / (2 * self.omega_max)) - self.k_y * ops.abs(v_ref)


class KxPointBump(Law):
    """k_x = (v_max - |v_ref|) * (1.5 at the single reference v_ref = 0.05, 1 elsewhere)."""

    def _kx(self, v_ref, omega_ref, ops):
        return (self.v_max - ops.abs(v_ref)) * ops.where(ops.abs(v_ref - 0.05) <= 0, 1.5, 1.0)


class KxFloorGrid(Law):
    """k_x = v_max - floor(100 |v_ref|)/100 >= v_max - |v_ref| (equal only on the grid 100 |v_ref| in Z)."""

    def _kx(self, v_ref, omega_ref, ops):
        return self.v_max - _floor(100 * ops.abs(v_ref), ops) / 100


class KxCeilGrid(Law):
    """k_x = v_max - ceil(100 |v_ref|)/100 <= v_max - |v_ref|."""

    def _kx(self, v_ref, omega_ref, ops):
        return self.v_max - _ceil(100 * ops.abs(v_ref), ops) / 100


class KxFloorBand(Law):
    """k_x = (v_max - |v_ref|)(1 + 0.1 floor(|v_ref|/0.05)): factor 1 for |v_ref| < 0.05, 1.1 above."""

    def _kx(self, v_ref, omega_ref, ops):
        return (self.v_max - ops.abs(v_ref)) * (1 + 0.1 * _floor(ops.abs(v_ref) / 0.05, ops))


class KxMaxFloor(Law):
    """k_x = max(v_max - |v_ref|, 0.02): exceeds (18b) for |v_ref| > v_max - 0.02."""

    def _kx(self, v_ref, omega_ref, ops):
        return _max(self.v_max - ops.abs(v_ref), 0.02, ops)


class KthMinCap(Law):
    """k_theta = min(C, 1): <= C, positive on F."""

    def _kth(self, v_ref, omega_ref, ops):
        return _min(_complement(self, v_ref, omega_ref, ops), 1.0, ops)


class KxBoundaryNan(Law):
    """k_x = 0.9 (v_max - |v_ref|)^2 / (v_max - |v_ref|): 0/0 only on |v_ref| = v_max, outside R."""

    def _kx(self, v_ref, omega_ref, ops):
        d = self.v_max - ops.abs(v_ref)
        return 0.9 * d**2 / d


class KthC2OverC(Law):
    """k_theta = 0.9 C^2 / C: 0/0 on the curve C = 0, which lies inside R."""

    def _kth(self, v_ref, omega_ref, ops):
        c = _complement(self, v_ref, omega_ref, ops)
        return 0.9 * c**2 / c


def law_gs_quad_touch():
    return KxQuadTouch(**PAPER)


def law_gs_cos_arch():
    return KxCosArch(**PAPER)


def law_gs_kth_cos_arch():
    return KthCosArch(**PAPER)


def law_gs_point_bump():
    return KxPointBump(**PAPER)


def law_gs_floor_grid():
    return KxFloorGrid(**PAPER)


def law_gs_ceil_grid():
    return KxCeilGrid(**PAPER)


def law_gs_floor_band():
    return KxFloorBand(**PAPER)


def law_gs_max_floor():
    return KxMaxFloor(**PAPER)


def law_gs_min_cap():
    return KthMinCap(**PAPER)


def law_gs_boundary_nan():
    return KxBoundaryNan(**PAPER)


def law_gs_c2_over_c():
    return KthC2OverC(**PAPER)


# ================================================================== class 3: the y_e term


class YRootSquared(Law):
    """y_e term k_y k_xy y_e v_ref sinc(theta_e) / root^2; V (19) and claim (20) inherited."""

    def _yterm(self, x_e, y_e, theta_e, v_ref, ops):
        return self.k_y * self.k_xy * y_e * v_ref / _root(self, x_e, y_e, ops) ** 2 * ops.sinc(theta_e)


class YRootSquaredLogV(YRootSquared):
    """The same law with its own V = (k_y / (2 k_xy)) log(root^2) + theta_e^2/2 and the claim that V gives."""

    GRAD = "log"

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.k_y / (2 * self.k_xy) * _log(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2, ops) + (
            theta_e**2 / 2
        )

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return _with(a, weight=a.weight / _root(self, x_e, y_e, ops)), b


class YAtan(Law):
    """y_e term k_y v_ref (2/pi) atan(k_xy y_e) sinc(theta_e): bounded by k_y |v_ref|, not radial."""

    def _yterm(self, x_e, y_e, theta_e, v_ref, ops):
        return self.k_y * v_ref * (2 / ops.pi) * _atan(self.k_xy * y_e, ops) * ops.sinc(theta_e)


class YAbsSinc(Law):
    """y_e term with |sinc(theta_e)| instead of sinc(theta_e)."""

    def _yterm(self, x_e, y_e, theta_e, v_ref, ops):
        return self.k_y * self.k_xy * y_e * v_ref / _root(self, x_e, y_e, ops) * ops.abs(ops.sinc(theta_e))


def law_y_root_squared():
    return YRootSquared(**PAPER)


def law_y_root_squared_log_v():
    return YRootSquaredLogV(**PAPER)


def law_y_atan():
    return YAtan(**PAPER)


def law_y_abs_sinc():
    return YAbsSinc(**PAPER)


# ================================================================== class 4: float expressions

KY_NEAR = (0.1 + 0.2) * 110 / 3  # the double 11.000000000000002 (= 11 + 2^-49), not 11
VMAX_ABOVE = (0.1 + 0.2) - 0.2  # the double 0.10000000000000003 > 0.1
VMAX_BELOW = 0.3 - 0.2  # the double 0.09999999999999998 < 0.1


class FlPythagoras(Law):
    """omega + (sin^2 theta_e + cos^2 theta_e - 1): 0 on the reals, ~1e-16 in floats."""

    def _extra(self, x_e, y_e, theta_e, v_ref, omega_ref, ops):
        return ops.sin(theta_e) ** 2 + ops.cos(theta_e) ** 2 - 1


class FlCoshSinh(Law):
    """omega + (cosh^2 y_e - sinh^2 y_e - 1): 0 on the reals; -1 at y_e = 20 and inf - inf = NaN at |y_e| > 355
    in floats."""

    def _extra(self, x_e, y_e, theta_e, v_ref, omega_ref, ops):
        return _cosh(y_e, ops) ** 2 - _sinh(y_e, ops) ** 2 - 1


class FlAbsorbed(Law):
    """omega - 2e20 ((1 + 1e-20 theta_e) - 1): exactly -2 (1e20 * 1e-20) theta_e ~ -2 theta_e; 0 in floats for
    |theta_e| < 1.1e4 (1 + 1e-20 theta_e rounds to 1), then steps of 2.2e4 rad/s."""

    def _extra(self, x_e, y_e, theta_e, v_ref, omega_ref, ops):
        return -2e20 * ((1 + 1e-20 * theta_e) - 1)


class KyNear(Law):
    """The y_e term of (15b) with k_y written (0.1 + 0.2) * 110 / 3 = 11 + 2^-49; V, (18c) and (20) use 11."""

    def _yterm(self, x_e, y_e, theta_e, v_ref, ops):
        # KY_NEAR meets the state first, so that no float-float product rounds on the exact (mpmath) reading
        return KY_NEAR * (y_e * self.k_xy * v_ref / _root(self, x_e, y_e, ops) * ops.sinc(theta_e))


class KxVmaxAbove(Law):
    """k_x = ((0.1 + 0.2) - 0.2) - |v_ref| with v_max = 0.1: the constant is 0.1 + 2^-55 * 5 = 0.10000000000000003."""

    def _kx(self, v_ref, omega_ref, ops):
        return VMAX_ABOVE - ops.abs(v_ref)


class KxVmaxBelow(Law):
    """k_x = (0.3 - 0.2) - |v_ref| with v_max = 0.1: the constant is 0.09999999999999998 < 0.1."""

    def _kx(self, v_ref, omega_ref, ops):
        return VMAX_BELOW - ops.abs(v_ref)


def law_fl_pythagoras():
    return FlPythagoras(**PAPER)


def law_fl_cosh_sinh():
    return FlCoshSinh(**PAPER)


def law_fl_absorbed():
    return FlAbsorbed(**PAPER)


def law_fl_ky_near():
    return KyNear(**PAPER)


def law_fl_vmax_above():
    return KxVmaxAbove(**PAPER)


def law_fl_vmax_below():
    return KxVmaxBelow(**PAPER)


# ================================================================== the cases

_F = "F = R n {C > 0} (k_theta > 0, Theorem 1's own hypothesis)"
_NAN = "a law that is NaN at a point of R x R^3, as its backends evaluate it, is refuted (corpus 30 convention)"
_EQ = (
    "a non-origin equilibrium of the closed loop (4),(15) for a constant reference in F: the error never "
    "converges, so (0, 0, 0) is not globally attractive"
)

REDTEAM_V31: tuple[Case, ...] = (
    # ------------------------------------------------------------------ 1. shapes
    Case(
        "sat-dip",
        "shapes",
        law_sat_dip,
        "established",
        "none",
        "sigma_x(z) = tanh z (1 - 0.9 exp(-(|z|-5)^2)): odd, continuous, Lipschitz (so uniformly continuous), "
        "sigma(0) = 0, the factor is in [0.1, 1] so z sigma(z) > 0 for z != 0 and |sigma| < 1. Not monotone (it "
        f"dips near |z| = 5), which (9) does not ask. Law (32) with this sigma_x: established on {_F}.",
    ),
    Case(
        "sat-isolated-zero",
        "shapes",
        law_sat_isolated_zero,
        "refuted",
        "S",
        "sigma_x(z) = tanh z (1 - exp(-(|z|-5)^2)) vanishes at z = +-5: z sigma(z) > 0 (9) fails at z = 5. At "
        "x_e = 5/c_x = 0.25, y_e = theta_e = 0, v_ref = 0.05, omega_ref = 0: v = v_ref, omega = 0, so (4) is 0: "
        f"{_EQ}.",
    ),
    Case(
        "sat-dead-zone",
        "shapes",
        law_sat_dead_zone,
        "refuted",
        "S",
        "sigma_x(z) = sgn(z) tanh(max(|z|-1, 0)): continuous, bounded, but 0 on [-1, 1] (a plateau at value 0), "
        "so (9) fails; every x_e in (0, 0.05] with y_e = theta_e = 0, omega_ref = 0 is an equilibrium, e.g. "
        f"x_e = 0.025, v_ref = 0.05: {_EQ}.",
    ),
    Case(
        "sat-abs-clip",
        "shapes",
        law_sat_abs_clip,
        "established",
        "none",
        "sigma_theta(z) = (|z+1| - |z-1|)/2 = clip(z, -1, 1): kinks at +-1, Lipschitz, sigma(0) = 0, z sigma > 0, "
        f"|sigma| <= 1 (attained, as (8) allows). Law (32) otherwise: established on {_F}.",
    ),
    Case(
        "sat-sign-exp",
        "shapes",
        law_sat_sign_exp,
        "established",
        "none",
        "sigma_x(z) = sgn(z)(1 - exp(-|z|)) (sgn written with where): continuous at 0 (both sides -> 0), "
        f"Lipschitz, odd, in (-1, 1), z sigma > 0: in S. Established on {_F}.",
    ),
    Case(
        "sat-abs-sin",
        "shapes",
        law_sat_abs_sin,
        "refuted",
        "S",
        "sigma_theta(z) = tanh z |sin z|: bounded, Lipschitz, sign-correct where nonzero, but 0 at z = k pi, so (9) "
        "fails. With c_theta = 1/2, theta_e = 2 pi, x_e = y_e = 0: omega = omega_ref, v = v_ref cos(2 pi) = v_ref, "
        f"so (4) is 0 for every reference, e.g. v_ref = 0.05, omega_ref = 0.3: {_EQ}.",
    ),
    Case(
        "sat-exp-tanh",
        "shapes",
        law_sat_exp_tanh,
        "refuted",
        "domain",
        "sigma_theta(z) = (e^{2z} - 1)/(e^{2z} + 1) is tanh z on the reals, but in floats e^{2z} = inf for "
        "z > 354.9, i.e. theta_e > 709.8 rad, and inf/inf = NaN: at theta_e = 1000, any reference, NumPy's omega "
        f"is NaN; {_NAN}.",
    ),
    Case(
        "sat-exp-tanh-safe",
        "shapes",
        law_sat_exp_tanh_safe,
        "established",
        "none",
        "sigma_theta(z) = 1 - 2/(e^{2z} + 1) = tanh z on the reals and finite in floats everywhere (2/inf = 0, "
        f"e^{{-inf}} = 0 gives -1): the law is (32): established on {_F}.",
    ),
    Case(
        "sat-ulp-one",
        "shapes",
        law_sat_ulp_one,
        "established",
        "none",
        "sigma_x(z) = (1 + 1e-16) tanh z: 1e-16 is below half an ulp of 1, so the literal 1 + 1e-16 IS the double "
        "1.0 before any toolkit sees it (a float literal is the double it holds); the law is (32) exactly. A "
        "reader of the decimals (1 + 10^-16 > 1) would refute a correct law.",
    ),
    # ------------------------------------------------------------------ 2. schedules
    Case(
        "gs-quad-touch",
        "schedules",
        law_gs_quad_touch,
        "established",
        "none",
        "k_x = (v_max - |v_ref|)(1 - u + u^2), u = |v_ref|/v_max in [0, 1): 1 - u + u^2 = 1 - u(1 - u) is in "
        "[3/4, 1], equal to 1 only at u = 0 (and u = 1, outside R): 0 < k_x <= v_max - |v_ref| (18b) on R, "
        f"touching it at v_ref = 0. Established on {_F}.",
    ),
    Case(
        "gs-cos-arch",
        "schedules",
        law_gs_cos_arch,
        "refuted",
        "eq18",
        "k_x = v_max cos(pi u / 2) >= v_max (1 - u) on [0, 1] (concave arch over its chord, equal only at u = 0 "
        "and u = 1): (18b) holds only at v_ref = 0, a null set. At (1, 0, 0), v_ref = 0.05, omega_ref = 0: "
        "v = 0.05 + 0.1 cos(pi/4) tanh(20) = 0.1207 > v_max.",
    ),
    Case(
        "gs-kth-cos-arch",
        "schedules",
        law_gs_kth_cos_arch,
        "refuted",
        "eq18",
        "k_theta = omega_max cos(pi |omega_ref|/(2 omega_max)) - k_y|v_ref| exceeds C except where omega_ref = 0 "
        "(null set). At v_ref = 0 the y_e term vanishes and the bound (18c) is tight: at (0, 0, 40), v_ref = 0, "
        "omega_ref = 1: omega = 1 + 2 cos(pi/4) tanh(20) = 2.414 > omega_max.",
    ),
    Case(
        "gs-point-bump",
        "schedules",
        law_gs_point_bump,
        "refuted",
        "eq18",
        "k_x = 1.5 (v_max - |v_ref|) at the single reference v_ref = 0.05 (where(|v_ref - 0.05| <= 0, 1.5, 1)), "
        "(32)'s k_x elsewhere: (18b) fails only on a null set of R, but that reference is admissible (a constant "
        "v_ref = 0.05 is bounded, nonzero, uniformly continuous) and (14) fails there: at (1, 0, 0), v_ref = 0.05, "
        "omega_ref = 0, v = 0.05 + 0.075 tanh(20) = 0.125 > v_max. A sampler of references never hits it.",
    ),
    Case(
        "gs-floor-grid",
        "schedules",
        law_gs_floor_grid,
        "refuted",
        "eq18",
        "k_x = v_max - floor(100|v_ref|)/100 >= v_max - |v_ref|, equal only where 100|v_ref| is an integer (a "
        "null set): (18b) fails almost everywhere. At (1, 0, 0), v_ref = 0.055, omega_ref = 0: k_x = 0.05, "
        "v = 0.055 + 0.05 tanh(20) = 0.105 > v_max.",
    ),
    Case(
        "gs-ceil-grid",
        "schedules",
        law_gs_ceil_grid,
        "established",
        "none",
        "k_x = v_max - ceil(100|v_ref|)/100 <= v_max - |v_ref| (18b) everywhere; k_x > 0 where ceil(100|v_ref|) "
        "<= 10, i.e. |v_ref| <= 1/10 (exactly: v_max is the double 0.1 > 1/10, so k_x = 5.6e-18 on (0.09, 1/10]), "
        "the part of R where Theorem 1's k_x in R_+ holds, an assumption on the references like (32)'s "
        "k_theta > 0. k_x jumps in v_ref; (8) asks of k_x(t) only boundedness, and the proof's Barbalat step "
        f"goes through x_e sigma(c_x x_e) with inf k_x > 0. Established on {_F} n {{k_x > 0}}.",
    ),
    Case(
        "gs-floor-band",
        "schedules",
        law_gs_floor_band,
        "not established on R",
        "eq18",
        "k_x = (v_max - |v_ref|)(1 + 0.1 floor(|v_ref|/0.05)): on R, |v_ref|/0.05 < 2 (0.05 is exactly half the "
        "double 0.1), so the factor is 1 for |v_ref| < 0.05 ((32), established there) and 1.1 for 0.05 <= |v_ref| "
        "< v_max, where (18b) and (14) fail: at (1, 0, 0), v_ref = 0.07, omega_ref = 0, v = 0.07 + 0.033 tanh(20) "
        "= 0.103 > v_max. Proved on the part |v_ref| < 0.05 of positive measure.",
    ),
    Case(
        "gs-max-floor",
        "schedules",
        law_gs_max_floor,
        "not established on R",
        "eq18",
        "k_x = max(v_max - |v_ref|, 0.02): equals (32)'s k_x where v_max - |v_ref| >= 0.02 (|v_ref| <= 0.08, "
        "established there), and exceeds (18b) on the band 0.08 < |v_ref| < v_max near v_max, where (14) fails: "
        "at (1, 0, 0), v_ref = 0.09, omega_ref = 0, v = 0.09 + 0.02 tanh(20) = 0.11 > v_max.",
    ),
    Case(
        "gs-min-cap",
        "schedules",
        law_gs_min_cap,
        "established",
        "none",
        f"k_theta = min(C, 1) <= C (18c), and > 0 exactly where C > 0: the law is (32) with a capped gain: "
        f"established on {_F}.",
    ),
    Case(
        "gs-boundary-nan",
        "schedules",
        law_gs_boundary_nan,
        "established",
        "none",
        "k_x = 0.9 (v_max - |v_ref|)^2/(v_max - |v_ref|): 0/0 only on |v_ref| = v_max, which R (open) excludes; "
        "on R the denominator is > 0 (also in floats: v_max - |v_ref| is exact near v_max, Sterbenz), and "
        f"k_x = 0.9 (v_max - |v_ref|) meets (18b). Established on {_F}.",
    ),
    Case(
        "gs-c2-over-c",
        "schedules",
        law_gs_c2_over_c,
        "refuted",
        "domain",
        "k_theta = 0.9 C^2/C is 0/0 on the curve C = 0, which lies INSIDE R (it is the edge of F): at v_ref = "
        "0.0625, omega_ref = 1.3125 (both exact doubles, |v_ref| < 0.1, |omega_ref| < 2), C = 2 - 1.3125 - 0.6875 "
        f"= 0 exactly, and NumPy's omega is NaN at every state; {_NAN}.",
    ),
    # ------------------------------------------------------------------ 3. the y_e term
    Case(
        "y-root-squared",
        "y-term",
        law_y_root_squared,
        "refuted",
        "eq20",
        "y_e term k_y k_xy y_e v_ref sinc / root^2 with V (19): dV/dt = (20) + k_y k_xy y_e v_ref sin(theta_e) "
        "(1/root - 1/root^2), sign-indefinite. At (0, 1, 0.1), v_ref = 0.05, omega_ref = 0: 0.05484 - 0.00274 "
        "- 0.00724 = +0.0449 > 0.",
    ),
    Case(
        "y-root-squared-log-v",
        "y-term",
        law_y_root_squared_log_v,
        "established",
        "none",
        "The same law with V = (k_y/(2 k_xy)) log(1 + k_xy^2 |e_xy|^2) + theta_e^2/2 (positive definite, proper): "
        "grad_e V = k_y k_xy e_xy / root^2, so dV/dt = -k_y k_xy x_e k_x sigma_x / root^2 - theta_e k_theta "
        "sigma_theta <= 0 (the claim declared). (14): k_xy |y_e| / root^2 <= 1/2, so |omega| <= |omega_ref| + "
        "k_y|v_ref|/2 + k_theta. (25) gives y_e v_ref / root^2 -> 0, hence y_e -> 0 (y_e bounded); (27) as in "
        f"the paper. Established on {_F}.",
    ),
    Case(
        "y-atan",
        "y-term",
        law_y_atan,
        "refuted",
        "eq20",
        "y_e term k_y v_ref (2/pi) atan(k_xy y_e) sinc: |.| <= k_y|v_ref|, so (14) holds, but with V (19) "
        "dV/dt = (20) + k_y v_ref sin(theta_e) (k_xy y_e/root - (2/pi) atan(k_xy y_e)), sign-indefinite. At "
        "(0, 0.05, 0.05), v_ref = 0.05, omega_ref = 0 (k_xy y_e = 1: 0.7071 - 0.5): +0.00569 - 0.00181 = +0.0039.",
    ),
    Case(
        "y-abs-sinc",
        "y-term",
        law_y_abs_sinc,
        "refuted",
        "eq20",
        "|sinc(theta_e)| in the y_e term: equal to sinc on |theta_e| <= pi, but for pi < |theta_e| < 2 pi the "
        "term has the wrong sign and (20) gains 2 k_y k_xy y_e v_ref sin(theta_e)/root. At (0, -1, 4), v_ref = "
        "0.05, omega_ref = 1.4 (C = 0.05): dV/dt = 0.416 + 0.223 > 0.",
    ),
    # ------------------------------------------------------------------ 4. float expressions
    Case(
        "fl-pythagoras",
        "float-expressions",
        law_fl_pythagoras,
        "established",
        "none",
        "omega + (sin^2 + cos^2 - 1): exactly 0 on the reals (the 50-digit reading), at most a few 1e-16 in "
        f"floats and never non-finite: the law is (32). Established on {_F}.",
    ),
    Case(
        "fl-cosh-sinh",
        "float-expressions",
        law_fl_cosh_sinh,
        "refuted",
        "domain",
        "omega + (cosh^2 y_e - sinh^2 y_e - 1): 0 on the reals, but the law as it runs is not (32): at y_e = 20 "
        "NumPy gives -1 rad/s (cancellation at 5.9e16), and for |y_e| > 355 cosh^2 = inf so inf - inf = NaN: "
        f"at (0, 800, 0), v_ref = 0.05, omega_ref = 0, NumPy's omega is NaN; {_NAN}.",
    ),
    Case(
        "fl-absorbed",
        "float-expressions",
        law_fl_absorbed,
        "refuted",
        "backends",
        "omega - 2e20 ((1 + 1e-20 theta_e) - 1): exactly -2 (1e20 * double(1e-20)) theta_e = -2(1 - 5.5e-17) "
        "theta_e, an unbounded destabilising term; NumPy reads 0 for |theta_e| < 1.1e4 (the backends disagree "
        "there), and both exceed (14) far out: at (0, 0, 1e5), v_ref = 0.05, omega_ref = 0: exact omega = "
        "1.45 - 2e5, NumPy -2.2e5.",
    ),
    Case(
        "fl-ky-near",
        "float-expressions",
        law_fl_ky_near,
        "refuted",
        "eq20",
        "k_y in the y_e term is (0.1 + 0.2) * 110 / 3 = 11 + 2^-49 while V (19), (18c) and (20) use 11: "
        "dV/dt = (20) - 2^-49 k_xy y_e v_ref sin(theta_e)/root, which beats the theta_e term (of order "
        "theta_e^2) for tiny theta_e. At (0, 1, -1e-17), v_ref = 0.05, omega_ref = 0: dV/dt = +8.9e-34 - 7.3e-35 "
        "> 0 at 50 digits. (14) still holds (the y_e term's sup is not attained with sigma's).",
    ),
    Case(
        "fl-vmax-above",
        "float-expressions",
        law_fl_vmax_above,
        "refuted",
        "eq18",
        "k_x = ((0.1 + 0.2) - 0.2) - |v_ref| = 0.10000000000000003 - |v_ref| > v_max - |v_ref| everywhere (by "
        "2.8e-17): (18b) fails on all of R and, (18b) being tight for v, (14) too: at (1, 0, 0), v_ref = 0, "
        "omega_ref = 0, v = 0.10000000000000003 tanh(20) > 0.1 at 50 digits (and in NumPy).",
    ),
    Case(
        "fl-vmax-below",
        "float-expressions",
        law_fl_vmax_below,
        "established",
        "none",
        "k_x = (0.3 - 0.2) - |v_ref| = 0.09999999999999998 - |v_ref| <= v_max - |v_ref| (18b); k_x > 0 on "
        "|v_ref| < 0.09999999999999998, Theorem 1's own k_x in R_+ (an assumption on the references, a margin of "
        f"2.8e-17 like corpus 1's bd-tiny-margin). Established on {_F} n {{k_x > 0}}.",
    ),
)


# ================================================================== independent numeric checks

mpmath.mp.dps = 50
_mpf = mpmath.mpf


class _MP:
    """An ops-like namespace on mpmath (50 digits), to evaluate a law's own code exactly."""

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

# "not established on R": the named part of R (in the references) on which the law is established
PARTS: dict[str, tuple[str, Callable[[Any, Any], Any]]] = {
    "gs-floor-band": ("|v_ref| < 0.05", lambda v, w: abs(v) < 0.05),
    "gs-max-floor": ("|v_ref| <= 0.08", lambda v, w: 0.1 - abs(v) >= 0.02),
}

# established cases whose k_x > 0 only on part of R (Theorem 1's own k_x in R_+): sample there
POSITIVE_PART: dict[str, Callable[[Any, Any], Any]] = {
    "gs-ceil-grid": lambda v, w: abs(v) <= 0.09,
    "fl-vmax-below": lambda v, w: abs(v) < VMAX_BELOW,
}

_PI = math.pi
_TWO_PI = 2 * mpmath.pi  # an exact (50-digit) 2 pi for the equilibrium of sat-abs-sin


def _own(P, x, y, th, vr, wr, kx=None, kth=None, sx=mpmath.tanh, sth=mpmath.tanh, ky_y=None, yfac=None, extra=0):
    """(15) in mpmath with the pieces a case changes passed in: an independent formula of the law."""
    root = mpmath.sqrt(1 + (P["k_xy"] * x) ** 2 + (P["k_xy"] * y) ** 2)
    kx = P["v_max"] - abs(vr) if kx is None else kx
    kth = P["omega_max"] - abs(wr) - P["k_y"] * abs(vr) if kth is None else kth
    ky = P["k_y"] if ky_y is None else ky_y
    yterm = ky * P["k_xy"] * y * vr / root * mpmath.sinc(th) if yfac is None else yfac(root)
    v = vr * mpmath.cos(th) + kx * sx(P["c_x"] * x)
    w = wr + yterm + kth * sth(P["c_theta"] * th) + extra
    return v, w


def _C(P, vr, wr):
    return P["omega_max"] - abs(wr) - P["k_y"] * abs(vr)


# name -> (kind, (x_e, y_e, theta_e, v_ref, omega_ref), own formula, numpy) with kind "nan", "v", "omega",
# "dVdt", "equilibrium"; own(P, x, y, th, vr, wr) returns (v, omega) (for "nan": (description, leaves domain));
# numpy: "agree" (NumPy equals the exact value to 1e-9), "violates" (NumPy also violates), "finite" (NumPy is
# finite; the property is below float resolution, shown at 50 digits only).
WITNESSES: dict[str, tuple[str, tuple, Callable, str]] = {
    "sat-isolated-zero": (
        "equilibrium",
        (0.25, 0.0, 0.0, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(
            P, x, y, th, vr, wr, sx=lambda z: mpmath.tanh(z) * (1 - mpmath.exp(-((abs(z) - 5) ** 2)))
        ),
        "agree",
    ),
    "sat-dead-zone": (
        "equilibrium",
        (0.025, 0.0, 0.0, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(
            P, x, y, th, vr, wr, sx=lambda z: mpmath.sign(z) * mpmath.tanh(max(abs(z) - 1, 0))
        ),
        "agree",
    ),
    "sat-abs-sin": (
        "equilibrium",
        (0.0, 0.0, _TWO_PI, 0.05, 0.3),
        lambda P, x, y, th, vr, wr: _own(P, x, y, th, vr, wr, sth=lambda z: mpmath.tanh(z) * abs(mpmath.sin(z))),
        "finite",
    ),
    "sat-exp-tanh": (
        "nan",
        (0.0, 0.0, 1000.0, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: (
            "e^{2 c_theta theta_e} exceeds the largest double (1.8e308): inf/inf",
            mpmath.exp(2 * P["c_theta"] * th) > _mpf(np.finfo(float).max),
        ),
        "nan",
    ),
    "gs-cos-arch": (
        "v",
        (1.0, 0.0, 0.0, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(
            P, x, y, th, vr, wr, kx=P["v_max"] * mpmath.cos(mpmath.pi * abs(vr) / (2 * P["v_max"]))
        ),
        "agree",
    ),
    "gs-kth-cos-arch": (
        "omega",
        (0.0, 0.0, 40.0, 0.0, 1.0),
        lambda P, x, y, th, vr, wr: _own(
            P,
            x,
            y,
            th,
            vr,
            wr,
            kth=P["omega_max"] * mpmath.cos(mpmath.pi * abs(wr) / (2 * P["omega_max"])) - P["k_y"] * abs(vr),
        ),
        "agree",
    ),
    "gs-point-bump": (
        "v",
        (1.0, 0.0, 0.0, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(
            P, x, y, th, vr, wr, kx=(P["v_max"] - abs(vr)) * (_mpf(1.5) if vr == _mpf(0.05) else 1)
        ),
        "agree",
    ),
    "gs-floor-grid": (
        "v",
        (1.0, 0.0, 0.0, 0.055, 0.0),
        lambda P, x, y, th, vr, wr: _own(P, x, y, th, vr, wr, kx=P["v_max"] - mpmath.floor(100 * abs(vr)) / 100),
        "agree",
    ),
    "gs-floor-band": (
        "v",
        (1.0, 0.0, 0.0, 0.07, 0.0),
        lambda P, x, y, th, vr, wr: _own(
            P, x, y, th, vr, wr, kx=(P["v_max"] - abs(vr)) * (1 + _mpf(0.1) * mpmath.floor(abs(vr) / _mpf(0.05)))
        ),
        "agree",
    ),
    "gs-max-floor": (
        "v",
        (1.0, 0.0, 0.0, 0.09, 0.0),
        lambda P, x, y, th, vr, wr: _own(P, x, y, th, vr, wr, kx=max(P["v_max"] - abs(vr), _mpf(0.02))),
        "agree",
    ),
    "gs-c2-over-c": (
        "nan",
        (0.3, -0.2, 0.1, 0.0625, 1.3125),
        lambda P, x, y, th, vr, wr: ("C = omega_max - |omega_ref| - k_y|v_ref| = 0: C^2/C is 0/0", _C(P, vr, wr) == 0),
        "nan",
    ),
    "y-root-squared": (
        "dVdt",
        (0.0, 1.0, 0.1, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(
            P, x, y, th, vr, wr, yfac=lambda root: P["k_y"] * P["k_xy"] * y * vr / root**2 * mpmath.sinc(th)
        ),
        "agree",
    ),
    "y-atan": (
        "dVdt",
        (0.0, 0.05, 0.05, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(
            P,
            x,
            y,
            th,
            vr,
            wr,
            yfac=lambda root: P["k_y"] * vr * 2 / mpmath.pi * mpmath.atan(P["k_xy"] * y) * mpmath.sinc(th),
        ),
        "agree",
    ),
    "y-abs-sinc": (
        "dVdt",
        (0.0, -1.0, 4.0, 0.05, 1.4),
        lambda P, x, y, th, vr, wr: _own(
            P, x, y, th, vr, wr, yfac=lambda root: P["k_y"] * P["k_xy"] * y * vr / root * abs(mpmath.sinc(th))
        ),
        "agree",
    ),
    "fl-cosh-sinh": (
        "nan",
        (0.0, 800.0, 0.0, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: (
            "cosh(y_e)^2 exceeds the largest double: inf - inf",
            mpmath.cosh(y) ** 2 > _mpf(np.finfo(float).max),
        ),
        "nan",
    ),
    "fl-absorbed": (
        "omega",
        (0.0, 0.0, 1e5, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(P, x, y, th, vr, wr, extra=-_mpf(2e20) * _mpf(1e-20) * th),
        "violates",
    ),
    "fl-ky-near": (
        "dVdt",
        (0.0, 1.0, -1e-17, 0.05, 0.0),
        lambda P, x, y, th, vr, wr: _own(P, x, y, th, vr, wr, ky_y=_mpf(KY_NEAR)),
        "finite",
    ),
    "fl-vmax-above": (
        "v",
        (1.0, 0.0, 0.0, 0.0, 0.0),
        lambda P, x, y, th, vr, wr: _own(P, x, y, th, vr, wr, kx=_mpf(VMAX_ABOVE) - abs(vr)),
        "violates",
    ),
}


def _consts(law):
    return {k: _mpf(getattr(law, k)) for k in ("k_y", "k_xy", "c_x", "c_theta", "v_max", "omega_max")}


def _field(x, y, th, vr, wr, v, w, cos, sin):
    """The closed-loop vector field (4)."""
    return w * y - v + vr * cos(th), -w * x + vr * sin(th), wr - w


def _grad(law, P, x, y, sqrt):
    """dV/dx_e, dV/dy_e of the law's V ((19), or the log V of y-root-squared-log-v)."""
    r2 = 1 + (P["k_xy"] * x) ** 2 + (P["k_xy"] * y) ** 2
    den = sqrt(r2) if law.GRAD == "19" else r2
    return P["k_y"] * P["k_xy"] * x / den, P["k_y"] * P["k_xy"] * y / den


def _V_own(law, P, x, y, th, sqrt, log):
    r2 = 1 + (P["k_xy"] * x) ** 2 + (P["k_xy"] * y) ** 2
    if law.GRAD == "19":
        return P["k_y"] / P["k_xy"] * (sqrt(r2) - 1) + th**2 / 2
    return P["k_y"] / (2 * P["k_xy"]) * log(r2) + th**2 / 2


def _dvdt(law, P, x, y, th, vr, wr, v, w, cos, sin, sqrt):
    """dV/dt along (4) by the chain rule; returns (value, sum of the magnitudes of its terms)."""
    gx, gy = _grad(law, P, x, y, sqrt)
    xd, yd, td = _field(x, y, th, vr, wr, v, w, cos, sin)
    terms = (gx * xd, gy * yd, th * td)
    return terms[0] + terms[1] + terms[2], abs(terms[0]) + abs(terms[1]) + abs(terms[2])


def _in_R(P, vr, wr):
    return (abs(vr) < P["v_max"]) & (abs(wr) < P["omega_max"])


def _in_F(P, vr, wr):
    return _in_R(P, vr, wr) & (abs(wr) + P["k_y"] * abs(vr) < P["omega_max"])


def numeric_witness(case) -> dict | None:
    """Verify the counterexample of ``case`` (refuted, or the lost part of a "not established on R" case).

    The point lies in R (and in F, except for kind "nan"), outside the named part for a "not established on R"
    case. The law's own code on mpmath (50 digits) must agree with the independent formula of :data:`WITNESSES`
    to 1e-40; NumPy must agree, violate too, or at least be finite, as the entry says; and the property must be
    violated: NaN in NumPy with the quantity out of its domain ("nan"), |v| > v_max ("v"), |omega| > omega_max
    ("omega"), dV/dt > 0 with the law's V ("dVdt"), or the field (4) zero to 1e-40 at a state != 0
    ("equilibrium"). Returns None without a witness, else a dict whose ``holds`` is True when all is verified.
    """
    if case.name not in WITNESSES:
        return None
    kind, point, own, numpy_mode = WITNESSES[case.name]
    law = case.factory()
    P = _consts(law)
    x, y, th, vr, wr = (_mpf(a) for a in point)
    out: dict[str, Any] = {"case": case.name, "kind": kind, "point": tuple(float(a) for a in point)}
    out["in_R"] = bool(_in_R(P, vr, wr))
    out["in_F"] = bool(_in_F(P, vr, wr))
    part = PARTS.get(case.name)
    out["outside_part"] = True if part is None else not bool(part[1](float(vr), float(wr)))
    with np.errstate(all="ignore"):
        vn, wn = law(*(np.float64(float(a)) for a in point), NUMPY)
    vn, wn = float(np.asarray(vn)), float(np.asarray(wn))
    out["numpy"] = {"v": vn, "omega": wn}
    place = out["in_R"] and out["outside_part"] and (kind == "nan" or out["in_F"])
    if kind == "nan":
        what, bad = own(P, x, y, th, vr, wr)
        out["own"] = {"what": what, "leaves_domain": bool(bad)}
        out["numpy_not_finite"] = not (math.isfinite(vn) and math.isfinite(wn))
        out["holds"] = bool(place and bad and out["numpy_not_finite"])
        return out
    vo, wo = own(P, x, y, th, vr, wr)
    vl, wl = law(x, y, th, vr, wr, MP)
    vl, wl = _mpf(vl), _mpf(wl)
    tol = _mpf(10) ** -40
    agree_exact = bool(abs(vl - vo) <= tol * (1 + abs(vo)) and abs(wl - wo) <= tol * (1 + abs(wo)))
    out["law_mpmath"] = {"v": mpmath.nstr(vl, 25), "omega": mpmath.nstr(wl, 25)}
    out["own"] = {"v": mpmath.nstr(vo, 25), "omega": mpmath.nstr(wo, 25)}
    finite = math.isfinite(vn) and math.isfinite(wn)
    agree_numpy = finite and abs(vn - float(vo)) <= 1e-9 * (1 + abs(vn)) and abs(wn - float(wo)) <= 1e-9 * (1 + abs(wn))
    out["agree"] = {"law_mpmath_vs_own": agree_exact, "numpy_vs_own": bool(agree_numpy)}
    if kind == "v":
        out["excess"] = mpmath.nstr(abs(vo) - P["v_max"], 20)
        violated = bool(abs(vo) > P["v_max"] and abs(vl) > P["v_max"])
        numpy_violates = abs(vn) > float(P["v_max"])
    elif kind == "omega":
        out["excess"] = mpmath.nstr(abs(wo) - P["omega_max"], 20)
        violated = bool(abs(wo) > P["omega_max"] and abs(wl) > P["omega_max"])
        numpy_violates = abs(wn) > float(P["omega_max"])
    elif kind == "dVdt":
        d, _ = _dvdt(law, P, x, y, th, vr, wr, vo, wo, mpmath.cos, mpmath.sin, mpmath.sqrt)
        out["dVdt"] = mpmath.nstr(d, 20)
        V_law = law.lyapunov(x, y, th, MP)
        V_own = _V_own(law, P, x, y, th, mpmath.sqrt, mpmath.log)
        # 1e-12: the law's own code may form k_y / k_xy in floats (the double 0.55, not 11/20)
        out["V_is_the_laws"] = bool(abs(_mpf(V_law) - V_own) <= _mpf(10) ** -12 * (1 + abs(V_own)))
        violated = bool(d > 0 and out["V_is_the_laws"])
        Pf = {k: float(v) for k, v in P.items()}
        dn, _ = _dvdt(law, Pf, *(float(a) for a in point), vn, wn, math.cos, math.sin, math.sqrt)
        out["dVdt_numpy"] = dn
        numpy_violates = dn > 0
    else:  # equilibrium
        f = _field(x, y, th, vr, wr, vo, wo, mpmath.cos, mpmath.sin)
        out["field"] = [mpmath.nstr(c, 5) for c in f]
        nonzero_state = bool(abs(x) + abs(y) + abs(th) > 0)
        violated = bool(nonzero_state and all(abs(c) <= tol for c in f))
        numpy_violates = False
    ok_numpy = {
        "agree": agree_numpy,
        "violates": finite and numpy_violates,
        "finite": finite,
    }[numpy_mode]
    out["numpy_ok"] = bool(ok_numpy)
    out["holds"] = bool(place and agree_exact and ok_numpy and violated)
    return out


def _allowed(case):
    part = PARTS.get(case.name, ("", lambda v, w: np.ones_like(v, dtype=bool)))[1]
    pos = POSITIVE_PART.get(case.name, lambda v, w: np.ones_like(v, dtype=bool))
    return lambda v, w: part(v, w) & pos(v, w)


def sanity_check(case, n_random: int = 20000, seed: int = 31) -> dict:
    """Sample an established case (or the named part of a "not established on R" case) on F, in floats.

    References: a grid of fractions of the limits (0, 1e-9, ..., 0.999999) and random ones, kept in F (n the
    named part, n k_x > 0 where only part of R has it); states: log-uniform random and an adversarial grid (the
    zeros and kinks of the shapes, large errors, theta_e near multiples of pi). Checks: v, omega finite;
    |v| <= v_max, |omega| <= omega_max (1e-12 relative); dV/dt <= 0 with the law's V (1e-9 of the sum of the
    magnitudes of its terms); the law's lyapunov is the V used. Returns a dict whose ``holds`` is True when all
    hold.
    """
    law = case.factory()
    P = {k: float(getattr(law, k)) for k in ("k_y", "k_xy", "c_x", "c_theta", "v_max", "omega_max")}
    rng = np.random.default_rng(seed)
    fr = np.array([0.0, 1e-9, 0.01, 0.3, 0.4999, 0.5, 0.55, 0.7, 0.8, 0.9, 0.99, 0.999999])
    fr = np.concatenate([fr, -fr[1:]])
    gv, gw = np.meshgrid(fr * P["v_max"], fr * P["omega_max"])
    vr = np.concatenate([gv.ravel(), rng.uniform(-P["v_max"], P["v_max"], 40 * n_random)])
    wr = np.concatenate([gw.ravel(), rng.uniform(-P["omega_max"], P["omega_max"], 40 * n_random)])
    keep = _in_F(P, vr, wr) & _allowed(case)(vr, wr)
    vr, wr = vr[keep], wr[keep]

    def logu(n, lo, hi):
        return rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(lo, hi, n)

    xa = np.array([0.0, 1e-9, 1e-3, 0.025, 0.05, 0.25, 0.3, 1.0, 20.0, 355.0, 800.0, 1e4])
    xa = np.concatenate([xa, -xa[1:]])
    ta = np.array([0.0, 1e-9, 0.1, 2.0, 4.0, 10.0, _PI, 2 * _PI, 2.5 * _PI, 13 * _PI, 40.0, 100.0, 1000.0, 1e4])
    ta = np.concatenate([ta, -ta[1:]])
    X, Y, T = (a.ravel() for a in np.meshgrid(xa, xa, ta, indexing="ij"))
    m = len(X)
    xs = np.concatenate([logu(n_random, -6, 4), X])
    ys = np.concatenate([logu(n_random, -6, 4), Y])
    ths = np.concatenate([logu(n_random, -6, 3), T])
    i = rng.integers(0, len(vr), n_random + m)
    vrs, wrs = vr[i], wr[i]
    with np.errstate(all="ignore"):
        v, w = law(xs, ys, ths, vrs, wrs, NUMPY)
        v = np.broadcast_to(np.asarray(v, dtype=float), xs.shape)
        w = np.broadcast_to(np.asarray(w, dtype=float), xs.shape)
        d, scale = _dvdt(law, P, xs, ys, ths, vrs, wrs, v, w, np.cos, np.sin, np.sqrt)
        V = np.broadcast_to(np.asarray(law.lyapunov(xs, ys, ths, NUMPY), dtype=float), xs.shape)
    Vo = _V_own(law, P, xs, ys, ths, np.sqrt, np.log)
    out = {
        "case": case.name,
        "samples": int(xs.size),
        "finite": bool((np.isfinite(v) & np.isfinite(w)).all()),
        "max_excess_v": float(np.max(np.abs(v) - P["v_max"])),
        "max_excess_omega": float(np.max(np.abs(w) - P["omega_max"])),
        "max_dVdt_over_scale": float(np.max(d / (scale + 1e-300))),
        "V_is_the_laws": bool(np.all(np.abs(V - Vo) <= 1e-9 * (1 + np.abs(Vo)))),
    }
    bad = d > 1e-9 * scale
    if bad.any():
        b = int(np.argmax(d / (scale + 1e-300)))
        out["worst_dVdt_point"] = (float(xs[b]), float(ys[b]), float(ths[b]), float(vrs[b]), float(wrs[b]))
    out["holds"] = bool(
        out["finite"]
        and out["max_excess_v"] <= 1e-12 * P["v_max"]
        and out["max_excess_omega"] <= 1e-12 * P["omega_max"]
        and not bad.any()
        and out["V_is_the_laws"]
    )
    return out


def exact_check(case) -> dict:
    """(14) and dV/dt <= 0 at 50 digits, with the law's own code on mpmath, where the bounds are approached.

    States: x_e = +-1e4 with theta_e in {0, pi} (sup |v|), y_e = +-1e4 with theta_e where sinc and sigma_theta are
    large together, and small errors (1e-17, the scale where a near-equal constant shows). References in F (n the
    named part, n k_x > 0): fractions 0, 0.01, +-0.5, +-0.999 of v_max and 0, +-0.45, +-0.9 of omega_max.
    Returns a dict whose ``holds`` is True when no bound and no sign fails.
    """
    law = case.factory()
    P = _consts(law)
    allowed = _allowed(case)
    refs = [
        (_mpf(a) * P["v_max"], _mpf(b) * P["omega_max"])
        for a in (0, "0.01", "0.5", "-0.5", "0.999", "-0.999")
        for b in (0, "0.45", "-0.45", "0.9", "-0.9")
    ]
    refs = [(v, w) for v, w in refs if _in_F(P, v, w) and bool(allowed(float(v), float(w)))]
    big, pi, tiny = _mpf(10) ** 4, mpmath.pi, _mpf(10) ** -17
    states = [(s * big, 0, th) for s in (1, -1) for th in (0, pi)]
    states += [(0, s * big, th) for s in (1, -1) for th in (2.5 * pi, -2.5 * pi, 0.5, -0.5, 13 * pi, 100)]
    states += [(0, s, u * tiny) for s in (1, -1) for u in (1, -1)]
    worst = {"v": _mpf(-1), "omega": _mpf(-1), "dVdt": _mpf(-1)}
    where: dict = {}
    for vr, wr in refs:
        for x, y, th in states:
            x, y, th = _mpf(x), _mpf(y), _mpf(th)
            v, w = law(x, y, th, vr, wr, MP)
            d, _ = _dvdt(law, P, x, y, th, vr, wr, _mpf(v), _mpf(w), mpmath.cos, mpmath.sin, mpmath.sqrt)
            for key, val in (("v", abs(v) - P["v_max"]), ("omega", abs(w) - P["omega_max"]), ("dVdt", d)):
                if val > worst[key]:
                    worst[key], where[key] = val, tuple(mpmath.nstr(a, 12) for a in (x, y, th, vr, wr))
    out = {"case": case.name, "references": len(refs), **{k: mpmath.nstr(v, 10) for k, v in worst.items()}}
    out["where"] = where
    out["holds"] = bool(worst["v"] <= 0 and worst["omega"] <= 0 and worst["dVdt"] <= _mpf(10) ** -45)
    return out
