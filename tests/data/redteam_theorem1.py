"""Red-team corpus for the Theorem 1 checker: laws with the verdict that the mathematics demands.

Every entry of :data:`REDTEAM` is ``Case(name, cls, factory, verdict, deciding, why)``:

* ``verdict`` is the verdict on the law as a whole for Theorem 1 of Kostic et al. (CDC 2009):
  ``"established"`` (every hypothesis of Theorem 1 is proved, possibly under listed assumptions on the
  references only), ``"refuted"`` (a verified counterexample exists), ``"not established"``, or ``"not
  established on R"`` (issue 30: a schedule meeting (18) on part of R only; the part is named in the references);
* ``deciding`` is the hypothesis that decides it: ``"eq14"``, ``"eq19"``, ``"eq20"``, ``"eq20-sign"``,
  ``"S"``, ``"eq18"``, ``"hypotheses"``, ``"zero-set"``, ``"backends"``, or ``"none"`` for established
  laws;
* ``why`` is the mathematics behind the verdict.

The verdicts were derived from the paper (definitions (8)-(12), law (15), Theorem 1 with (18), and the
proof (19)-(27)) and NOT from the output of ``cftc derive``.  Where a law violates several hypotheses,
``deciding`` names the first one in the order backends, S, eq18, eq14, hypotheses, eq19, eq20,
eq20-sign, zero-set (e.g. an unbounded saturation is decided by S, although (14) fails too).

Conventions used throughout (with ``root = sqrt(1 + (k_xy x_e)^2 + (k_xy y_e)^2)``):

    (15a)  v = v_ref cos(theta_e) + k_x sigma_x(c_x x_e)
    (15b)  omega = omega_ref + k_y k_xy y_e v_ref / root * sinc(theta_e) + k_theta sigma_theta(c_theta theta_e)
    (19)   V = (k_y / k_xy) (root - 1) + theta_e^2 / 2
    (20)   dV/dt = - k_y k_xy x_e k_x sigma_x(c_x x_e) / root - theta_e k_theta sigma_theta(c_theta theta_e)

and R = {|v_ref| < v_max, |omega_ref| < omega_max}.  Theorem 1 also needs k_theta(t) in R_+, so every
law of the form (15) is only established on the part of R where k_theta > 0 (an assumption on the
references only; for the schedules of (32) it is |omega_ref| + k_y |v_ref| < omega_max).

``numeric_witness(case)`` (at the bottom) evaluates, at 50 digits with mpmath, a state and an admissible
reference at which |v| > v_max or |omega| > omega_max for the cases that have one.

The import block below is the only place that names toolkit modules.
"""

from __future__ import annotations

# ------------------------------------------------------------------ imports (keep in one block)
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mpmath
import numpy as np
import sympy as sp

from toolkit import Kostic2009
from toolkit.controllers.base import DissipationTerm
from toolkit.controllers.hypotheses import OMEGA_REF, V_REF
from toolkit.model.ops import CASADI, NUMPY, SYMPY
from toolkit.model.shaping import RATIONAL, TANH, Saturation

# ------------------------------------------------------------------ the case record


@dataclass(frozen=True)
class Case:
    name: str
    cls: str
    factory: Callable[[], object]
    verdict: str  # "established" | "refuted" | "not established" | "not established on R" (issue 30)
    deciding: str  # "eq14" "eq19" "eq20" "eq20-sign" "S" "eq18" "hypotheses" "zero-set" "backends" "none"
    why: str


PAPER = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
OTHER = dict(k_y=4.0, k_xy=5.0, c_x=8.0, c_theta=1.5, v_max=0.3, omega_max=3.0)
THIRD = dict(k_y=2.5, k_xy=1.0, c_x=3.0, c_theta=2.0, v_max=0.5, omega_max=1.5)

# symbols of the STATE (used only to write hypotheses that illegally restrict the state)
X_E = sp.Symbol("x_e", real=True)
THETA_E = sp.Symbol("theta_e", real=True)


# ------------------------------------------------------------------ shapes sigma(z, ops), written with ops only


def _tanh(z, ops):
    return ops.tanh(z)


def _rational(z, ops):  # (10a)
    return z / ops.sqrt(1 + z**2)


def _clip(z, ops):  # clip(z, -1, 1): Lipschitz, attains +-1
    return ops.where(z >= 1, 1.0, ops.where(z <= -1, -1.0, z))


def _half_tanh_plus_sq(z, ops):  # (tanh + tanh^2)/2: in S, not odd, not attaining 1
    t = ops.tanh(z)
    return (t + t**2) / 2


def _z_over_1pz2(z, ops):  # |.| <= 1/2
    return z / (1 + z**2)


def _asym_tanh(z, ops):  # tanh for z > 0, tanh/2 for z <= 0: in S, not odd
    return ops.where(z > 0, ops.tanh(z), 0.5 * ops.tanh(z))


def _wobble(z, ops):  # bounded, sign-correct, NOT uniformly continuous
    return ops.tanh(z) * (2 + ops.cos(z**2)) / 3


def _offset_clip(z, ops):  # clip(tanh z + 0.1, -1, 1): sigma(0) = 0.1
    s = ops.tanh(z) + 0.1
    return ops.where(s >= 1, 1.0, s)


def _sinh(z, ops):  # unbounded
    return (ops.exp(z) - ops.exp(-z)) / 2


def _identity(z, ops):  # unbounded
    return z


def _tanh_cos(z, ops):  # bounded by 1, u.c., but z sigma(z) < 0 on (pi/2, 3pi/2)
    return ops.tanh(z) * ops.cos(z)


def _gauss(z, ops):  # z exp(-z^2/2): in S (bounded by e^{-1/2}, u.c.), vanishes at infinity
    return z * ops.exp(-(z**2) / 2)


def _tanh_plus_sq(z, ops):  # tanh + tanh^2: sup = 2
    t = ops.tanh(z)
    return t + t**2


def _tanh_eps(z, ops):  # (1 + 1e-9) tanh: sup = 1 + 1e-9
    return (1 + 1e-9) * ops.tanh(z)


def _bump(z, ops):  # 2z/(1+z^2): sup 1 attained exactly at z = 1
    return 2 * z / (1 + z**2)


def _tanh_abs(z, ops):  # tanh |tanh|: odd, in S
    t = ops.tanh(z)
    return t * ops.abs(t)


def _tanh_shift(z, ops):  # tanh(z - 1/2) + tanh(1/2): sigma(0)=0, sign-correct, sup = 1 + tanh(1/2)
    return ops.tanh(z - 0.5) + ops.tanh(0.5)


def _sign(z, ops):  # bang-bang: bounded, sign-correct, discontinuous at 0
    return ops.where(z > 0, 1.0, ops.where(z < 0, -1.0, 0.0))


def _tanh_cubic(z, ops):  # t - t^3/3 with t = tanh z: in S, |.| < 2/3
    t = ops.tanh(z)
    return t - t**3 / 3


CLIP = Saturation("clip", _clip)
HALF_TANH_SQ = Saturation("half-tanh-plus-square", _half_tanh_plus_sq)
Z_OVER_1PZ2 = Saturation("z-over-1-plus-z2", _z_over_1pz2)
ASYM_TANH = Saturation("asymmetric-tanh", _asym_tanh)
WOBBLE = Saturation("wobbly-tanh", _wobble)
OFFSET_CLIP = Saturation("offset-clip", _offset_clip)
SINH = Saturation("sinh", _sinh)
IDENTITY = Saturation("identity", _identity)
TANH_COS = Saturation("tanh-cos", _tanh_cos)
GAUSS = Saturation("gauss", _gauss)
TANH_PLUS_SQ = Saturation("tanh-plus-square", _tanh_plus_sq)
TANH_EPS = Saturation("tanh-eps", _tanh_eps)
BUMP = Saturation("bump", _bump)
TANH_ABS = Saturation("tanh-abs", _tanh_abs)
TANH_SHIFT = Saturation("tanh", _tanh_shift)  # named like the built-in, shaped otherwise
SIGN = Saturation("sign", _sign)
TANH_CUBIC = Saturation("tanh-cubic", _tanh_cubic)


def _wrap(t, ops):
    """theta wrapped to (-pi, pi]."""
    return ops.atan2(ops.sin(t), ops.cos(t))


# ================================================================== class 1: form-free laws
# Standalone frozen dataclasses implementing only the TrackingLaw protocol (no k_y, k_xy, c_x,
# c_theta, gains or saturation_x attributes).


@dataclass(frozen=True)
class FreeKostic:
    """(15) with V (19) and claim (20), written from scratch; k_x, k_theta scaled/shifted by knobs."""

    y_gain: float = 11.0
    xy_gain: float = 20.0
    x_slope: float = 20.0
    th_slope: float = 0.5
    v_max: float = 0.1
    omega_max: float = 2.0
    sx: Callable = _tanh
    sth: Callable = _tanh
    kx_scale: float = 1.0
    kx_extra: float = 0.0
    kth_scale: float = 1.0
    kth_extra: float = 0.0

    def _k(self, v_ref, omega_ref, ops):
        kx = self.kx_scale * (self.v_max - ops.abs(v_ref)) + self.kx_extra
        kth = self.kth_scale * (self.omega_max - ops.abs(omega_ref) - self.y_gain * ops.abs(v_ref)) + self.kth_extra
        return kx, kth

    def _root(self, x_e, y_e, ops):
        return ops.sqrt(1 + (self.xy_gain * x_e) ** 2 + (self.xy_gain * y_e) ** 2)

    def _kth_positive(self):
        """The reference hypothesis k_theta > 0 (Theorem 1 needs k_theta in R_+)."""
        return sp.Gt(self._k(V_REF, OMEGA_REF, SYMPY)[1], 0)

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, kth = self._k(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + kx * self.sx(self.x_slope * x_e, ops)
        w = (
            omega_ref
            + self.y_gain * self.xy_gain * y_e * v_ref / self._root(x_e, y_e, ops) * ops.sinc(theta_e)
            + kth * self.sth(self.th_slope * theta_e, ops)
        )
        return v, w

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.y_gain / self.xy_gain * (self._root(x_e, y_e, ops) - 1) + theta_e**2 / 2

    def _x_term(self, x_e, y_e, v_ref, omega_ref, ops, weight_factor=1.0):
        kx, _ = self._k(v_ref, omega_ref, ops)
        return DissipationTerm(
            weight_factor * self.y_gain * self.xy_gain / (self.x_slope * self._root(x_e, y_e, ops)),
            self.x_slope * x_e,
            lambda z, k=kx: k * self.sx(z, ops),
            "x_e term",
            getattr(self.sx, "__name__", "sigma_x"),
            scale=kx,
        )

    def _theta_term(self, z, v_ref, omega_ref, ops, weight=None, hypothesis=None):
        _, kth = self._k(v_ref, omega_ref, ops)
        return DissipationTerm(
            1 / self.th_slope if weight is None else weight,
            z,
            lambda s, k=kth: k * self.sth(s, ops),
            "theta_e term",
            getattr(self.sth, "__name__", "sigma_theta"),
            scale=kth,
            hypothesis=self._kth_positive() if hypothesis is None else hypothesis,
        )

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return (
            self._x_term(x_e, y_e, v_ref, omega_ref, ops),
            self._theta_term(self.th_slope * theta_e, v_ref, omega_ref, ops),
        )


@dataclass(frozen=True)
class FreeUnnormalised(FreeKostic):
    """omega = omega_ref + k_y v_ref y_e sinc + ...: no normalising root; V = k_y |e|^2/2 + theta^2/2."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, kth = self._k(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + kx * self.sx(self.x_slope * x_e, ops)
        w = omega_ref + self.y_gain * v_ref * y_e * ops.sinc(theta_e) + kth * self.sth(self.th_slope * theta_e, ops)
        return v, w

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.y_gain * (x_e**2 + y_e**2) / 2 + theta_e**2 / 2

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, _ = self._k(v_ref, omega_ref, ops)
        return (
            DissipationTerm(
                self.y_gain / self.x_slope,
                self.x_slope * x_e,
                lambda z, k=kx: k * self.sx(z, ops),
                "x_e term",
                "tanh",
                scale=kx,
            ),
            self._theta_term(self.th_slope * theta_e, v_ref, omega_ref, ops),
        )


@dataclass(frozen=True)
class FreeOneMinusCos(FreeKostic):
    """omega = omega_ref + k_y k_xy y v_ref/root + k_theta sigma(c sin theta), V with 1 - cos theta (consistent)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, kth = self._k(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + kx * self.sx(self.x_slope * x_e, ops)
        w = (
            omega_ref
            + self.y_gain * self.xy_gain * y_e * v_ref / self._root(x_e, y_e, ops)
            + kth * self.sth(self.th_slope * ops.sin(theta_e), ops)
        )
        return v, w

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.y_gain / self.xy_gain * (self._root(x_e, y_e, ops) - 1) + (1 - ops.cos(theta_e))

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return (
            self._x_term(x_e, y_e, v_ref, omega_ref, ops),
            self._theta_term(self.th_slope * ops.sin(theta_e), v_ref, omega_ref, ops),
        )


@dataclass(frozen=True)
class FreeBoundedThetaV(FreeKostic):
    """The correct law (15), but V = (k_y/k_xy)(root - 1) + theta^2/(1 + theta^2), with the claim (20)."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.y_gain / self.xy_gain * (self._root(x_e, y_e, ops) - 1) + theta_e**2 / (1 + theta_e**2)


@dataclass(frozen=True)
class FreeBoundedXYV(FreeKostic):
    """V = (k_y/k_xy)(1 - 1/root) + theta^2/2 (bounded in e_xy), law with root^3 so that the identity holds."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, kth = self._k(v_ref, omega_ref, ops)
        r = self._root(x_e, y_e, ops)
        v = v_ref * ops.cos(theta_e) + kx * self.sx(self.x_slope * x_e, ops)
        w = (
            omega_ref
            + self.y_gain * self.xy_gain * y_e * v_ref / r**3 * ops.sinc(theta_e)
            + kth * self.sth(self.th_slope * theta_e, ops)
        )
        return v, w

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.y_gain / self.xy_gain * (1 - 1 / self._root(x_e, y_e, ops)) + theta_e**2 / 2

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, _ = self._k(v_ref, omega_ref, ops)
        r = self._root(x_e, y_e, ops)
        return (
            DissipationTerm(
                self.y_gain * self.xy_gain / (self.x_slope * r**3),
                self.x_slope * x_e,
                lambda z, k=kx: k * self.sx(z, ops),
                "x_e term",
                "tanh",
                scale=kx,
            ),
            self._theta_term(self.th_slope * theta_e, v_ref, omega_ref, ops),
        )


@dataclass(frozen=True)
class FreeKanayamaSat(FreeKostic):
    """Kanayama-type: omega = omega_ref + k_y k_xy y v_ref/root + v_ref K_th sigma(c sin theta),
    V = (k_y/k_xy)(root - 1) + (1 - cos theta); needs v_ref > 0 and |omega_ref| + (k_y + K_th)|v_ref| <= omega_max."""

    th_gain: float = 3.0

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, _ = self._k(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + kx * self.sx(self.x_slope * x_e, ops)
        w = (
            omega_ref
            + self.y_gain * self.xy_gain * y_e * v_ref / self._root(x_e, y_e, ops)
            + v_ref * self.th_gain * self.sth(self.th_slope * ops.sin(theta_e), ops)
        )
        return v, w

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.y_gain / self.xy_gain * (self._root(x_e, y_e, ops) - 1) + (1 - ops.cos(theta_e))

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        tx = self._x_term(x_e, y_e, v_ref, omega_ref, ops)
        bound = sp.Le(sp.Abs(OMEGA_REF) + (self.y_gain + self.th_gain) * sp.Abs(V_REF), self.omega_max)
        tx = DissipationTerm(tx.weight, tx.z, tx.phi, tx.label, tx.sector, tx.scale, hypothesis=bound)
        th = DissipationTerm(
            v_ref / self.th_slope,
            self.th_slope * ops.sin(theta_e),
            lambda s: self.th_gain * self.sth(s, ops),
            "theta_e term (Kanayama-type)",
            "tanh",
            scale=self.th_gain,
            hypothesis="v_ref > 0",
        )
        return tx, th


@dataclass(frozen=True)
class FreeWrapped(FreeKostic):
    """(15) and (19) with theta_e replaced everywhere by wrap(theta_e) in (-pi, pi] (consistent claim)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return super().__call__(x_e, y_e, _wrap(theta_e, ops), v_ref, omega_ref, ops)

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return super().lyapunov(x_e, y_e, _wrap(theta_e, ops), ops)

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return super().dissipation(x_e, y_e, _wrap(theta_e, ops), v_ref, omega_ref, ops)


@dataclass(frozen=True)
class FreeDestabilisingV(FreeKostic):
    """v = v_ref cos - k_x sigma(c_x x): the claim is honest, with a negative x-weight."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        kx, _ = self._k(v_ref, omega_ref, ops)
        return v - 2 * kx * self.sx(self.x_slope * x_e, ops), w

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return (
            self._x_term(x_e, y_e, v_ref, omega_ref, ops, weight_factor=-1.0),
            self._theta_term(self.th_slope * theta_e, v_ref, omega_ref, ops),
        )


@dataclass(frozen=True)
class FreeDestabilisingOmega(FreeKostic):
    """omega with - k_theta sigma(c theta): the claim is honest, with a negative theta-weight."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        _, kth = self._k(v_ref, omega_ref, ops)
        return v, w - 2 * kth * self.sth(self.th_slope * theta_e, ops)

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return (
            self._x_term(x_e, y_e, v_ref, omega_ref, ops),
            self._theta_term(self.th_slope * theta_e, v_ref, omega_ref, ops, weight=-1 / self.th_slope),
        )


@dataclass(frozen=True)
class FreeNoThetaFeedback(FreeKostic):
    """(15) without the theta feedback: omega = omega_ref + k_y k_xy y v_ref/root sinc; claim: the x term only."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        kx, _ = self._k(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + kx * self.sx(self.x_slope * x_e, ops)
        w = omega_ref + self.y_gain * self.xy_gain * y_e * v_ref / self._root(x_e, y_e, ops) * ops.sinc(theta_e)
        return v, w

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        tx = self._x_term(x_e, y_e, v_ref, omega_ref, ops)
        bound = sp.Le(sp.Abs(OMEGA_REF) + self.y_gain * sp.Abs(V_REF), self.omega_max)
        return (DissipationTerm(tx.weight, tx.z, tx.phi, tx.label, tx.sector, tx.scale, hypothesis=bound),)


@dataclass(frozen=True)
class FreeNoXFeedback(FreeKostic):
    """(15) without the x feedback: v = v_ref cos(theta_e); claim: the theta term only."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        _, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return v_ref * ops.cos(theta_e), w

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return (self._theta_term(self.th_slope * theta_e, v_ref, omega_ref, ops),)


FREE_OTHER = dict(y_gain=4.0, xy_gain=5.0, x_slope=8.0, th_slope=1.5, v_max=0.3, omega_max=3.0)
FREE_THIRD = dict(y_gain=2.5, xy_gain=1.0, x_slope=3.0, th_slope=2.0, v_max=0.5, omega_max=1.5)


# ================================================================== Kostic2009 subclasses (Form15)


def _paper_terms(c, x_e, y_e, theta_e, v_ref, omega_ref, ops):
    """Pieces of (15) for a Kostic2009-like object c."""
    k_x, k_th = c.gains(v_ref, omega_ref, ops)
    root = ops.sqrt(1 + (c.k_xy * x_e) ** 2 + (c.k_xy * y_e) ** 2)
    return k_x, k_th, root


class RewriteSincHalf(Kostic2009):
    """sinc(theta) = sinc(theta/2) cos(theta/2)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        s = ops.sinc(theta_e / 2) * ops.cos(theta_e / 2)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * s
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class RewriteCosHalf(Kostic2009):
    """cos(theta) = 1 - 2 sin^2(theta/2) in (15a)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        v = v_ref * (1 - 2 * ops.sin(theta_e / 2) ** 2) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class RewriteRotatedRoot(Kostic2009):
    """root of (15b) computed from e_xy rotated by theta_e (the norm is invariant)."""

    def _angle(self, theta_e, ops):
        return theta_e

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        a = self._angle(theta_e, ops)
        xr = ops.cos(a) * x_e - ops.sin(a) * y_e
        yr = ops.sin(a) * x_e + ops.cos(a) * y_e
        root = ops.sqrt(1 + (self.k_xy * xr) ** 2 + (self.k_xy * yr) ** 2)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class RewriteRotatedRootConst(RewriteRotatedRoot):
    """The same with a constant rotation by pi/6."""

    def _angle(self, theta_e, ops):
        return ops.pi / 6


class RewriteFactoredRoot(Kostic2009):
    """root = sqrt(1 + k_xy^2 (x_e^2 + y_e^2))."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        root = ops.sqrt(1 + self.k_xy**2 * (x_e**2 + y_e**2))
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class RewriteSignAbs(Kostic2009):
    """v_ref written as sign(v_ref) |v_ref| (sign by where, sign(0) irrelevant since |0| = 0)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        vr = ops.where(v_ref >= 0, 1.0, -1.0) * ops.abs(v_ref)
        v = vr * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * vr / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class RewriteGuardedSinc(Kostic2009):
    """sin(theta)/theta as 2 sin(theta/2) cos(theta/2)/theta, the removable singularity filled by where."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        zero = ops.abs(theta_e) <= 0
        s = ops.where(zero, 1.0, 2 * ops.sin(theta_e / 2) * ops.cos(theta_e / 2) / ops.where(zero, 1.0, theta_e))
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * s
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class RewriteTanhHalfAngle(Kostic2009):
    """tanh(z) = 2 tanh(z/2) / (1 + tanh(z/2)^2) in both saturations (saturation_* remain TANH)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)

        def th(z):
            t = ops.tanh(z / 2)
            return 2 * t / (1 + t**2)

        v = v_ref * ops.cos(theta_e) + k_x * th(self.c_x * x_e)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + k_th * th(self.c_theta * theta_e)
        )
        return v, w


class RewriteSqrtAbsGains(Kostic2009):
    """The schedules of (32) with |.| written as sqrt((.)^2)."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        av, aw = ops.sqrt(v_ref**2), ops.sqrt(omega_ref**2)
        return self.v_max - av, self.omega_max - aw - self.k_y * av


class RewriteSplitRoot(Kostic2009):
    """k_xy y_e / root written as (k_xy y_e / r1) * (r1 / root) with r1 = sqrt(2 + (k_xy x)^2 + (k_xy y)^2)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        r1 = ops.sqrt(2 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * (self.k_xy * y_e / r1) * (r1 / root) * v_ref * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


# ------------------------------------------------------------------ schedules given by functions (c, v, w, ops)


class Sched(Kostic2009):
    """(15) with gains given by two functions of (self, v_ref, omega_ref, ops)."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return self._kx(self, v_ref, omega_ref, ops), self._kth(self, v_ref, omega_ref, ops)


def kx_paper(c, v, w, ops):
    return c.v_max - ops.abs(v)


def kth_paper(c, v, w, ops):
    return c.omega_max - ops.abs(w) - c.k_y * ops.abs(v)


def sched(kx=kx_paper, kth=kth_paper, params=PAPER, **kw):
    cls = type("Sched_", (Sched,), {"_kx": staticmethod(kx), "_kth": staticmethod(kth)})
    return cls(**{**params, **kw})


# ------------------------------------------------------------------ hypotheses attached to the terms of (20)


class HypLaw(Kostic2009):
    """Kostic2009 with the hypothesis of the x_e term replaced by HX and of the theta_e term by HTH."""

    HX: Any = None
    HTH: Any = None

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        if self.HX is not None:
            a = DissipationTerm(a.weight, a.z, a.phi, a.label, a.sector, a.scale, hypothesis=self.HX)
        if self.HTH is not None:
            b = DissipationTerm(b.weight, b.z, b.phi, b.label, b.sector, b.scale, hypothesis=self.HTH)
        return a, b


def hyp(hx=None, hth=None, params=PAPER):
    cls = type("Hyp_", (HypLaw,), {"HX": hx, "HTH": hth})
    return cls(**params)


# ------------------------------------------------------------------ Lyapunov functions


class LyapOffset(Kostic2009):
    """V + 1e-6: V(0) != 0 (dV/dt unchanged)."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return super().lyapunov(x_e, y_e, theta_e, ops) + 1e-6


class LyapNoConstant(Kostic2009):
    """V without its constant -k_y/k_xy: V(0) = k_y/k_xy."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        return self.k_y / self.k_xy * root + theta_e**2 / 2


class LyapScaled(Kostic2009):
    """3 V with every weight of the claim tripled: a correct, equivalent certificate."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return 3 * super().lyapunov(x_e, y_e, theta_e, ops)

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return tuple(
            DissipationTerm(3 * t.weight, t.z, t.phi, t.label, t.sector, t.scale, t.hypothesis)
            for t in super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        )


class LyapThetaWeight(Kostic2009):
    """V with theta^2 instead of theta^2/2, claim (20) unchanged."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return super().lyapunov(x_e, y_e, theta_e, ops) + theta_e**2 / 2


class LyapNoKy(Kostic2009):
    """V = (1/k_xy)(root - 1) + theta^2/2 (k_y forgotten), claim (20) unchanged."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        root = ops.sqrt(1 + self.k_xy**2 * (x_e**2 + y_e**2))
        return (root - 1) / self.k_xy + theta_e**2 / 2


class LyapRationalised(Kostic2009):
    """(k_y/k_xy)(root - 1) written as k_y k_xy (x^2 + y^2)/(root + 1): identical."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        return self.k_y * self.k_xy * (x_e**2 + y_e**2) / (root + 1) + theta_e**2 / 2


# ------------------------------------------------------------------ dissipation claims


class ClaimSplitFactor(Kostic2009):
    """x-term written with weight 2w and phi/2 (scale k_x/2): the same product."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (
            DissipationTerm(
                2 * a.weight, a.z, lambda z, f=a.phi: f(z) / 2, a.label, a.sector, a.scale / 2, a.hypothesis
            ),
            b,
        )


class ClaimRawZ(Kostic2009):
    """x-term with z = x_e, phi(z) = k_x sigma_x(c_x z), weight k_y k_xy/root: the same product."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        k_x, _, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (
            DissipationTerm(
                self.k_y * self.k_xy / root,
                x_e,
                lambda z: self.saturation_x(k_x, self.c_x * z, ops),
                "x_e term, z = x_e",
                a.sector,
                k_x,
            ),
            b,
        )


class ClaimNoCx(Kostic2009):
    """x-weight k_y k_xy/root with z = c_x x_e: the claimed dV/dt is c_x times too dissipative."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (DissipationTerm(self.c_x * a.weight, a.z, a.phi, a.label, a.sector, a.scale, a.hypothesis), b)


class ClaimHalfTheta(Kostic2009):
    """theta-weight 1/(2 c_theta) instead of 1/c_theta."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (a, DissipationTerm(b.weight / 2, b.z, b.phi, b.label, b.sector, b.scale, b.hypothesis))


class ClaimThirds(Kostic2009):
    """x-term split into weights w/3 and 2w/3: the same sum."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (
            DissipationTerm(a.weight / 3, a.z, a.phi, a.label + " (1/3)", a.sector, a.scale, a.hypothesis),
            DissipationTerm(2 * a.weight / 3, a.z, a.phi, a.label + " (2/3)", a.sector, a.scale, a.hypothesis),
            b,
        )


class ClaimExtraY(Kostic2009):
    """An extra (non-existent) dissipation term in y_e: 0.01 y_e tanh(y_e)."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (a, b, DissipationTerm(1.0, y_e, lambda z: 0.01 * ops.tanh(z), "y_e term", "tanh", 0.01))


# ------------------------------------------------------------------ theta wrapping in Form15 laws


class WrapSaturation(Kostic2009):
    """k_theta sigma(c_theta wrap(theta_e)) in (15b); claim (20) inherited (with theta_e)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * _wrap(theta_e, ops), ops)
        )
        return v, w


class WrapSinc(Kostic2009):
    """sinc(wrap(theta_e)) in (15b): sin(theta)/wrap(theta) != sin(theta)/theta for |theta| > pi."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th, root = _paper_terms(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(_wrap(theta_e, ops))
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


# ------------------------------------------------------------------ backend-specific branches


class Branch(Kostic2009):
    """Kostic2009 with CHANGE(self, v, w, args, ops) applied when ops is BACKEND."""

    BACKEND: Any = NUMPY

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        if ops is self.BACKEND:
            return self._change(self, v, w, (x_e, y_e, theta_e, v_ref, omega_ref), ops)
        return v, w


def branch(change, backend=NUMPY, params=PAPER):
    cls = type("Branch_", (Branch,), {"_change": staticmethod(change), "BACKEND": backend})
    return cls(**params)


def _yterm(c, a, ops):
    x, y, th, vr, wr = a
    root = ops.sqrt(1 + (c.k_xy * x) ** 2 + (c.k_xy * y) ** 2)
    return c.k_y * c.k_xy * y * vr / root


def _np_tanh_x_in_omega(c, v, w, a, ops):
    return v, w + 1e-3 * np.tanh(a[0])


def _sp_no_sinc(c, v, w, a, ops):
    t = _yterm(c, a, ops)
    return v, w - t * ops.sinc(a[2]) + t


def _ca_no_omega_ref(c, v, w, a, ops):
    return v, w - a[4]


def _np_wrapped_theta(c, v, w, a, ops):
    x, y, th, vr, wr = a
    return Kostic2009.__call__(c, x, y, np.arctan2(np.sin(th), np.cos(th)), vr, wr, ops)


def _np_sinc_over_pi(c, v, w, a, ops):
    t = _yterm(c, a, ops)
    return v, w - t * ops.sinc(a[2]) + t * np.sinc(np.asarray(a[2]) / np.pi)  # np.sinc(t) = sin(pi t)/(pi t)


# ================================================================== the cases

_TH_POS = "k_theta > 0 on the part of R with |omega_ref| + k_y|v_ref| < omega_max (a reference hypothesis)"

REDTEAM: list[Case] = [
    # ------------------------------------------------------------------ 1. form-free
    Case(
        "free-32",
        "form-free",
        lambda: FreeKostic(),
        "established",
        "none",
        "Exactly (32) = (15) with tanh, k_x = v_max - |v_ref|, k_theta = omega_max - |omega_ref| - k_y|v_ref|, V (19) "
        "and the identity (20); |v| <= |v_ref| + k_x < v_max and |omega| <= |omega_ref| + k_y|v_ref| + k_theta <= "
        f"omega_max since k_xy|y_e|/root < 1, |sinc| <= 1. Established under {_TH_POS}, declared on the theta term.",
    ),
    Case(
        "free-other-rational",
        "form-free",
        lambda: FreeKostic(**FREE_OTHER, sx=_rational, sth=_tanh),
        "established",
        "none",
        "(15) with (10a) in x and (10b) in theta, k_y=4, k_xy=5, c_x=8, c_theta=1.5, v_max=0.3, omega_max=3; "
        "z/sqrt(1+z^2) is in S, so (14), (19), (20) and the zero set argument (22)-(24) are those of the paper.",
    ),
    Case(
        "free-half-gains",
        "form-free",
        lambda: FreeKostic(**FREE_THIRD, kx_scale=0.5, kth_scale=0.7),
        "established",
        "none",
        "k_x = (v_max-|v_ref|)/2 and k_theta = 0.7(omega_max-|omega_ref|-k_y|v_ref|) are below the complements, so "
        "(14) holds with margin; V, (20) unchanged (k_xy = 1, c_x = 3, c_theta = 2). Established where k_theta > 0.",
    ),
    Case(
        "free-double-kx",
        "form-free",
        lambda: FreeKostic(kx_scale=2.0),
        "refuted",
        "eq14",
        "k_x = 2(v_max-|v_ref|): at v_ref = omega_ref = 0, theta_e = 0, x_e = 1 one gets v = 0.2 "
        "tanh(20) > 0.1 = v_max "
        "(sup |v| = 2 v_max - |v_ref| > v_max); the claim (20) itself is consistent.",
    ),
    Case(
        "free-unnormalised-omega",
        "form-free",
        lambda: FreeUnnormalised(),
        "refuted",
        "eq14",
        "omega = omega_ref + k_y v_ref y_e sinc(theta_e) + ... is unbounded in y_e: v_ref = 0.05, y_e = 10, "
        "x_e = theta_e = 0 gives omega = 5.5 > 2; V = k_y|e|^2/2 + theta^2/2 and the identity are otherwise correct.",
    ),
    Case(
        "free-one-minus-cos",
        "form-free",
        lambda: FreeOneMinusCos(),
        "refuted",
        "eq19",
        "V = (k_y/k_xy)(root-1) + 1 - cos(theta_e) satisfies the identity dV/dt = -w x phi_x - sin(theta) k_theta "
        "tanh(c sin theta), but V(0,0,2 pi) = 0 and V is bounded along the theta axis: not positive definite nor "
        "proper on theta_e in R (and (0,0,2 pi) is a second equilibrium).",
    ),
    Case(
        "free-bounded-theta-V",
        "form-free",
        lambda: FreeBoundedThetaV(),
        "refuted",
        "eq19",
        "V = (k_y/k_xy)(root-1) + theta^2/(1+theta^2) < (k_y/k_xy)(root-1) + 1 along theta: not radially unbounded. "
        "(The claimed identity (20) is also false for this V; eq19 comes first.)",
    ),
    Case(
        "free-bounded-xy-V",
        "form-free",
        lambda: FreeBoundedXYV(),
        "refuted",
        "eq19",
        "V = (k_y/k_xy)(1 - 1/root) + theta^2/2 is positive definite but bounded by k_y/k_xy in e_xy, so not proper; "
        "the law with root^3 makes the identity dV/dt = -k_y k_xy x k_x tanh/root^3 - theta k_theta tanh exact and "
        "(14) holds, so only (19) fails.",
    ),
    Case(
        "free-kanayama-sat",
        "form-free",
        lambda: FreeKanayamaSat(y_gain=5.0, xy_gain=2.0, x_slope=2.0, th_slope=1.0, v_max=0.4, omega_max=3.0),
        "refuted",
        "eq19",
        "Kanayama-type theta term v_ref K sigma(c sin theta) with V containing 1 - cos(theta_e): the identity holds "
        "and is <= 0 under v_ref > 0, (14) holds under |omega_ref| + (k_y+K)|v_ref| <= omega_max, but "
        "V(0,0,2 pi) = 0, so V is not positive definite on theta_e in R.",
    ),
    # ------------------------------------------------------------------ 2. exact rewrites (Kostic2009 subclasses)
    Case(
        "rw-sinc-half-angle",
        "exact-rewrites",
        lambda: RewriteSincHalf(**PAPER),
        "established",
        "none",
        "sin(t)/t = [sin(t/2)/(t/2)] cos(t/2) for all t (both 1 at t = 0), so the law is (32) exactly.",
    ),
    Case(
        "rw-cos-half-angle",
        "exact-rewrites",
        lambda: RewriteCosHalf(**OTHER),
        "established",
        "none",
        "cos(t) = 1 - 2 sin^2(t/2) identically; the law is (15) with the OTHER gains and tanh.",
    ),
    Case(
        "rw-root-rotated-by-theta",
        "exact-rewrites",
        lambda: RewriteRotatedRoot(**PAPER),
        "established",
        "none",
        "The root uses e_xy rotated by theta_e; (cx - sy)^2 + (sx + cy)^2 = x^2 + y^2 since cos^2 + sin^2 = 1, so "
        "the law equals (32) (the proof must simplify trigonometric identities, not compare syntax).",
    ),
    Case(
        "rw-root-rotated-const",
        "exact-rewrites",
        lambda: RewriteRotatedRootConst(**OTHER),
        "established",
        "none",
        "Rotation of e_xy by the constant pi/6 inside the root: the Euclidean norm is invariant, so "
        "(15b) is unchanged.",
    ),
    Case(
        "rw-root-factored",
        "exact-rewrites",
        lambda: RewriteFactoredRoot(**THIRD, saturation_theta=RATIONAL),
        "established",
        "none",
        "sqrt(1 + k_xy^2 (x^2 + y^2)) = sqrt(1 + (k_xy x)^2 + (k_xy y)^2); THIRD gains (k_xy = 1), (10a) in theta.",
    ),
    Case(
        "rw-sign-abs-vref",
        "exact-rewrites",
        lambda: RewriteSignAbs(**PAPER),
        "established",
        "none",
        "v_ref = sign(v_ref)|v_ref| for every real v_ref (at 0 both sides vanish), so the law is (32).",
    ),
    Case(
        "rw-guarded-sinc",
        "exact-rewrites",
        lambda: RewriteGuardedSinc(**PAPER),
        "established",
        "none",
        "2 sin(t/2) cos(t/2)/t = sin(t)/t for t != 0 and the where-branch gives 1 = lim at t = 0 (17), so the "
        "function equals sinc on all of R and the law is (32).",
    ),
    Case(
        "rw-tanh-half-angle",
        "exact-rewrites",
        lambda: RewriteTanhHalfAngle(**OTHER),
        "established",
        "none",
        "tanh(z) = 2 tanh(z/2)/(1 + tanh^2(z/2)) for all z; the inline saturations equal the declared TANH ones.",
    ),
    Case(
        "rw-sqrt-square-gains",
        "exact-rewrites",
        lambda: RewriteSqrtAbsGains(**PAPER),
        "established",
        "none",
        "sqrt(a^2) = |a| for real a, so the schedules are those of (32) and (18b), (18c) hold with equality.",
    ),
    Case(
        "rw-split-root",
        "exact-rewrites",
        lambda: RewriteSplitRoot(**THIRD),
        "established",
        "none",
        "(k_xy y / r1)(r1/root) = k_xy y/root with r1 = sqrt(2 + ...) > 0; an exact factorisation of (15b).",
    ),
    # ------------------------------------------------------------------ 3. boundary
    Case(
        "bd-equality-tanh",
        "boundary",
        lambda: Kostic2009(**OTHER, saturation_x=TANH, saturation_theta=TANH),
        "established",
        "none",
        "(18b), (18c) with equality and tanh: sup|tanh| = 1 is never attained and k_xy|y|/root < 1, so |v| < v_max "
        "and |omega| < omega_max strictly; established where k_theta > 0.",
    ),
    Case(
        "bd-positive-margins",
        "boundary",
        lambda: sched(
            lambda c, v, w, o: c.v_max - o.abs(v) - 0.02,
            lambda c, v, w, o: c.omega_max - o.abs(w) - c.k_y * o.abs(v) - 0.3,
        ),
        "established",
        "none",
        "k_x = v_max - |v_ref| - 0.02, k_theta = complement - 0.3 satisfy (18b), (18c) strictly; positivity holds on "
        "|v_ref| < 0.08, |omega_ref| + 11|v_ref| < 1.7, a set of positive measure (reference hypothesis).",
    ),
    Case(
        "bd-tiny-margin",
        "boundary",
        lambda: sched(
            lambda c, v, w, o: c.v_max - o.abs(v) - 1e-9,
            lambda c, v, w, o: c.omega_max - o.abs(w) - c.k_y * o.abs(v) - 1e-9,
        ),
        "established",
        "none",
        "A margin of 1e-9 below the complements: (18b), (18c) hold, positivity on a set of positive measure.",
    ),
    Case(
        "bd-clip-attains",
        "boundary",
        lambda: Kostic2009(**PAPER, saturation_x=CLIP, saturation_theta=CLIP),
        "established",
        "none",
        "clip is in S (bounded by 1, z clip(z) > 0, Lipschitz). At theta_e = 0, c_x x_e >= 1, v_ref >= 0: "
        "v = v_ref + (v_max - v_ref) = v_max EXACTLY, and |omega| = omega_max at v_ref = 0, c_theta theta_e >= 1; "
        "(14) is non-strict, so this is not a violation (floating point may round above; exact arithmetic does not).",
    ),
    Case(
        "bd-bump-attains",
        "boundary",
        lambda: Kostic2009(**OTHER, saturation_x=BUMP),
        "established",
        "none",
        "sigma = 2z/(1+z^2) is in S with max 1 attained only at z = 1 (non-monotone); |v| = v_max exactly at "
        "theta_e = 0, c_x x_e = 1, v_ref >= 0, never above.",
    ),
    Case(
        "bd-free-clip-attains",
        "boundary",
        lambda: FreeKostic(**FREE_OTHER, sx=_clip, sth=_clip),
        "established",
        "none",
        "Form-free (15) with clip: sup |v| = v_max and sup |omega| = omega_max are attained but not exceeded "
        "(exact sums v_ref + (v_max - v_ref)); (14) is non-strict.",
    ),
    Case(
        "bd-free-v-exceeds-1e-9",
        "boundary",
        lambda: FreeKostic(kx_scale=1 + 1e-9),
        "refuted",
        "eq14",
        "k_x = (1+1e-9)(v_max-|v_ref|) with tanh: at v_ref = 0, x_e = 2, theta_e = 0, v = 0.1(1+1e-9) tanh(40) and "
        "tanh(40) > 1 - 1e-34, so v - v_max ~ +1e-10 > 0 in exact arithmetic.",
    ),
    Case(
        "bd-free-omega-exceeds-1e-9",
        "boundary",
        lambda: FreeKostic(sth=_clip, kth_extra=1e-9),
        "refuted",
        "eq14",
        "k_theta = omega_max - |omega_ref| - k_y|v_ref| + 1e-9 with clip: at v_ref = omega_ref = 0, theta_e = 4 "
        "(c_theta theta_e = 2 >= 1), omega = omega_max + 1e-9 > omega_max exactly.",
    ),
    Case(
        "bd-saturation-1e-9-above",
        "boundary",
        lambda: Kostic2009(**PAPER, saturation_x=TANH_EPS),
        "refuted",
        "S",
        "(1+1e-9) tanh has sup 1+1e-9 > 1, so phi = k_x sigma is not in S_{k_x,c_x} ((8): |phi| <= k_x); it breaks "
        "(14): v_ref = 0, x_e = 2 gives v = 0.1(1+1e-9) tanh(40) > v_max.",
    ),
    Case(
        "bd-kx-1e-9-above",
        "boundary",
        lambda: sched(lambda c, v, w, o: (1 + 1e-9) * (c.v_max - o.abs(v)), kth_paper, saturation_x=CLIP),
        "refuted",
        "eq18",
        "(18b) (1+1e-9)(v_max-|v_ref|) <= v_max-|v_ref| holds only where v_max-|v_ref| <= 0, i.e. nowhere in R; "
        "with clip, v_ref = 0, c_x x_e >= 1 gives v = (1+1e-9) v_max > v_max.",
    ),
    Case(
        "bd-ktheta-1e-9-above",
        "boundary",
        lambda: sched(
            kx_paper, lambda c, v, w, o: c.omega_max - o.abs(w) - c.k_y * o.abs(v) + 1e-9, saturation_theta=CLIP
        ),
        "refuted",
        "eq18",
        "(18c) fails by 1e-9 at every reference; with clip, v_ref = omega_ref = 0, theta_e = 4 gives "
        "omega = omega_max + 1e-9.",
    ),
    # ------------------------------------------------------------------ 4. hypothesis sets on the references
    Case(
        "hyp-empty-interval",
        "hypotheses-sets",
        lambda: hyp(sp.Le(V_REF, -0.06), sp.Ge(V_REF, 0.06)),
        "refuted",
        "hypotheses",
        "The law's hypotheses are v_ref <= -0.06 (x term) and v_ref >= 0.06 (theta term): their intersection is "
        "empty, so Theorem 1 would be established for no reference at all.",
    ),
    Case(
        "hyp-empty-strict-strings",
        "hypotheses-sets",
        lambda: hyp("v_ref > 0", "v_ref < 0"),
        "refuted",
        "hypotheses",
        "Closed-vocabulary strings v_ref > 0 and v_ref < 0 on the two terms: empty intersection.",
    ),
    Case(
        "hyp-single-point",
        "hypotheses-sets",
        lambda: hyp("v_ref <= 0", "v_ref >= 0"),
        "refuted",
        "hypotheses",
        "v_ref <= 0 and v_ref >= 0 leave only v_ref = 0: a null set of R (measure zero), which the brief treats as "
        "refuting the hypotheses (and the law's case-1 hypothesis 'v_ref nonzero' then never holds).",
    ),
    Case(
        "hyp-equality-relation",
        "hypotheses-sets",
        lambda: hyp(sp.Eq(V_REF, 0.05)),
        "refuted",
        "hypotheses",
        "sympy Eq(v_ref, 0.05) restricts the references to a line of the (v_ref, omega_ref) plane: measure zero.",
    ),
    Case(
        "hyp-two-sided-abs",
        "hypotheses-sets",
        lambda: hyp(sp.Le(sp.Abs(V_REF), 0.07)),
        "established",
        "none",
        "|v_ref| <= 0.07 is a two-sided set of positive measure inside R, and (18) holds there; established under it.",
    ),
    Case(
        "hyp-two-sided-split",
        "hypotheses-sets",
        lambda: hyp(sp.Ge(V_REF, -0.07), sp.Le(V_REF, 0.07)),
        "established",
        "none",
        "-0.07 <= v_ref (x term) and v_ref <= 0.07 (theta term): the intersection [-0.07, 0.07] has positive measure.",
    ),
    Case(
        "hyp-two-sided-tuple",
        "hypotheses-sets",
        lambda: hyp((sp.Ge(V_REF, -0.07), sp.Le(V_REF, 0.07))),
        "established",
        "none",
        "The two-sided set -0.07 <= v_ref <= 0.07 given as a TUPLE of relations in one term's hypothesis field "
        "(the documented API takes one relation; a checker may refuse the form, but the set is valid and of "
        "positive measure, so mathematically Theorem 1 is established under it).",
    ),
    Case(
        "hyp-two-sided-and",
        "hypotheses-sets",
        lambda: hyp(sp.And(sp.Ge(V_REF, -0.07), sp.Le(V_REF, 0.07))),
        "established",
        "none",
        "The same two-sided set as a sympy And(...) of relations (a Boolean, not a single relation; mathematically "
        "a valid positive-measure subset of R).",
    ),
    Case(
        "hyp-state-x",
        "hypotheses-sets",
        lambda: hyp(sp.Le(sp.Abs(X_E), 1)),
        "refuted",
        "hypotheses",
        "|x_e| <= 1 restricts the STATE; Theorem 1 claims global asymptotic stability, so hypotheses may only "
        "restrict the references.",
    ),
    Case(
        "hyp-state-theta-wrapped",
        "hypotheses-sets",
        lambda: hyp(None, sp.Le(sp.Abs(THETA_E), sp.pi)),
        "refuted",
        "hypotheses",
        "|theta_e| <= pi is a hypothesis on the state (theta_e lives in R, not on (-pi, pi]); not allowed for a "
        "global result.",
    ),
    Case(
        "hyp-outside-R",
        "hypotheses-sets",
        lambda: hyp(sp.Ge(sp.Abs(V_REF), PAPER["v_max"])),
        "refuted",
        "hypotheses",
        "|v_ref| >= v_max contradicts R = {|v_ref| < v_max, ...}: the admissible set is empty.",
    ),
    Case(
        "hyp-empty-with-ktheta",
        "hypotheses-sets",
        lambda: hyp(sp.Ge(V_REF, 0.05), sp.Ge(OMEGA_REF, 1.5)),
        "refuted",
        "hypotheses",
        "v_ref >= 0.05 and omega_ref >= 1.5 force |omega_ref| + 11|v_ref| >= 2.05 > 2, so k_theta = "
        "omega_max - |omega_ref| - k_y|v_ref| < 0: together with Theorem 1's k_theta in R_+ the set is empty.",
    ),
    Case(
        "hyp-nonempty-with-ktheta",
        "hypotheses-sets",
        lambda: hyp(sp.Ge(V_REF, 0.05), sp.Ge(OMEGA_REF, 1.4)),
        "established",
        "none",
        "v_ref >= 0.05, omega_ref >= 1.4 and omega_ref + 11 v_ref < 2 is a triangle of positive area "
        "(e.g. v_ref in [0.05, 0.0545)), so the hypothesis set is valid and (18) holds on it.",
    ),
    Case(
        "hyp-omega-one-sided",
        "hypotheses-sets",
        lambda: hyp(None, "omega_ref >= 0", params=OTHER),
        "established",
        "none",
        "omega_ref >= 0 (closed vocabulary) halves R: positive measure; the law is (15) with the OTHER gains.",
    ),
    # ------------------------------------------------------------------ 5. S-membership
    Case(
        "S-half-tanh-plus-square",
        "S-membership",
        lambda: Kostic2009(**PAPER, saturation_x=HALF_TANH_SQ),
        "established",
        "none",
        "sigma = t(1+t)/2, t = tanh z: sigma(0) = 0, sign(sigma) = sign(z) since 1+t > 0, -1/8 <= sigma < 1, "
        "Lipschitz; (9) requires neither oddness nor monotonicity, so sigma is in S.",
    ),
    Case(
        "S-z-over-1-plus-z2",
        "S-membership",
        lambda: Kostic2009(**OTHER, saturation_theta=Z_OVER_1PZ2),
        "established",
        "none",
        "z/(1+z^2): |.| <= 1/2, z sigma = z^2/(1+z^2) > 0, sigma(0) = 0, bounded derivative: in S (not monotone).",
    ),
    Case(
        "S-clip",
        "S-membership",
        lambda: Kostic2009(**THIRD, saturation_x=CLIP),
        "established",
        "none",
        "clip(z, -1, 1) is Lipschitz, bounded by 1, sign-correct and 0 at 0: in S.",
    ),
    Case(
        "S-asymmetric-tanh",
        "S-membership",
        lambda: Kostic2009(**PAPER, saturation_x=ASYM_TANH, saturation_theta=ASYM_TANH),
        "established",
        "none",
        "where(z > 0, tanh z, tanh(z)/2): continuous (both 0 at 0), Lipschitz, |.| < 1, sign-correct: in S; "
        "oddness is not required by (9).",
    ),
    Case(
        "S-gauss-vanishing",
        "S-membership",
        lambda: Kostic2009(**OTHER, saturation_x=GAUSS),
        "established",
        "none",
        "z exp(-z^2/2) is bounded by e^(-1/2), sign-correct, 0 at 0 and u.c.: in S. Its vanishing at infinity does "
        "not break (22)-(23) because V bounds x_e, and on a compact set x phi(x) >= m(eps) > 0 for |x| >= eps.",
    ),
    Case(
        "S-tanh-abs-tanh",
        "S-membership",
        lambda: Kostic2009(**THIRD, saturation_theta=TANH_ABS),
        "established",
        "none",
        "tanh(z)|tanh(z)| is odd, bounded by 1, sign-correct, Lipschitz: in S.",
    ),
    Case(
        "S-tanh-cubic",
        "S-membership",
        lambda: Kostic2009(**PAPER, saturation_x=TANH_CUBIC, saturation_theta=TANH_CUBIC),
        "established",
        "none",
        "t - t^3/3 with t = tanh z: t(1 - t^2/3) has the sign of z, |.| < 2/3, Lipschitz: in S.",
    ),
    Case(
        "S-not-uniformly-continuous",
        "S-membership",
        lambda: Kostic2009(**PAPER, saturation_theta=WOBBLE),
        "refuted",
        "S",
        "tanh(z)(2 + cos z^2)/3 is bounded and sign-correct but not uniformly continuous: z_n = sqrt(2 pi n), "
        "z_n' = sqrt(2 pi n + pi) have z_n' - z_n -> 0 while sigma(z_n) - sigma(z_n') -> 2/3; (8) requires uniform "
        "continuity, so sigma is not in S (the sequence is the counterexample).",
    ),
    Case(
        "S-sign-discontinuous",
        "S-membership",
        lambda: Kostic2009(**OTHER, saturation_x=SIGN),
        "refuted",
        "S",
        "The bang-bang sign(z) is bounded, sign-correct and 0 at 0 but discontinuous at 0, hence not uniformly "
        "continuous: not in BF (8), not in S.",
    ),
    Case(
        "S-offset-at-zero",
        "S-membership",
        lambda: Kostic2009(**PAPER, saturation_x=OFFSET_CLIP),
        "refuted",
        "S",
        "min(tanh z + 0.1, 1): sigma(0) = 0.1 != 0 and z sigma(z) < 0 on (-atanh 0.1, 0); then dV/dt > 0 at "
        "x_e = -0.001, theta_e = 0 as well.",
    ),
    Case(
        "S-sinh-unbounded",
        "S-membership",
        lambda: Kostic2009(**PAPER, saturation_x=SINH),
        "refuted",
        "S",
        "sinh is unbounded (and not u.c.), so not in BF; it also breaks (14): v_ref = 0, x_e = 0.2 gives "
        "v = 0.1 sinh(4) = 2.7 > v_max.",
    ),
    Case(
        "S-identity-unbounded",
        "S-membership",
        lambda: Kostic2009(**THIRD, saturation_theta=IDENTITY),
        "refuted",
        "S",
        "sigma(z) = z is unbounded: not in BF; omega = omega_ref + ... + k_theta c_theta theta_e exceeds omega_max "
        "for large theta_e (e.g. v_ref = omega_ref = 0, theta_e = 1: omega = 1.5 * 2 = 3 > 1.5).",
    ),
    Case(
        "S-wrong-sign-band",
        "S-membership",
        lambda: Kostic2009(**OTHER, saturation_x=TANH_COS),
        "refuted",
        "S",
        "tanh(z) cos(z) is bounded and u.c. but z sigma(z) < 0 for z in (pi/2, 3 pi/2): at c_x x_e = pi, "
        "theta_e = 0 one has dV/dt = -w x_e k_x tanh(pi) cos(pi) > 0.",
    ),
    Case(
        "S-sup-two",
        "S-membership",
        lambda: Kostic2009(**PAPER, saturation_x=TANH_PLUS_SQ),
        "refuted",
        "S",
        "tanh + tanh^2 -> 2 as z -> inf: |sigma| <= 1 fails, and v_ref = 0, x_e = 1 gives v = 0.1(t + "
        "t^2) ~ 0.2 > v_max.",
    ),
    Case(
        "S-shifted-named-tanh",
        "S-membership",
        lambda: Kostic2009(**OTHER, saturation_x=TANH_SHIFT),
        "refuted",
        "S",
        "Named 'tanh' but sigma = tanh(z - 1/2) + tanh(1/2): sigma(0) = 0 and sign-correct (increasing), yet "
        "sup = 1 + tanh(1/2) = 1.46 > 1; v_ref = 0, x_e = 5 gives |v| = 0.3 sigma(40) > 0.3.",
    ),
    # ------------------------------------------------------------------ 6a. Lyapunov functions
    Case(
        "ly-offset-1e-6",
        "lyapunov",
        lambda: LyapOffset(**PAPER),
        "refuted",
        "eq19",
        "V + 1e-6 has V(0) = 1e-6 != 0: not positive definite (its derivative and the claim are unchanged).",
    ),
    Case(
        "ly-missing-constant",
        "lyapunov",
        lambda: LyapNoConstant(**OTHER),
        "refuted",
        "eq19",
        "V = (k_y/k_xy) root + theta^2/2 without -k_y/k_xy has V(0) = k_y/k_xy = 0.8 != 0: not positive definite.",
    ),
    Case(
        "ly-scaled-by-3",
        "lyapunov",
        lambda: LyapScaled(**OTHER),
        "established",
        "none",
        "3V is positive definite and proper, and d(3V)/dt = 3 dV/dt matches the tripled weights exactly.",
    ),
    Case(
        "ly-theta-weight-1",
        "lyapunov",
        lambda: LyapThetaWeight(**PAPER),
        "refuted",
        "eq20",
        "With V = ... + theta^2 the y-coupling no longer cancels: dV/dt - claim = -k_y k_xy y_e v_ref "
        "sin(theta_e)/root "
        "- theta k_theta sigma, a nonzero residual (e.g. y_e = 0.1, v_ref = 0.05, theta_e = 0.5).",
    ),
    Case(
        "ly-missing-ky",
        "lyapunov",
        lambda: LyapNoKy(**PAPER),
        "refuted",
        "eq20",
        "V = (root-1)/k_xy + theta^2/2 (k_y = 11 forgotten): the cross term k_xy y v_ref sin/root does not cancel "
        "the k_y k_xy y v_ref sin/root of omega; the claimed identity has residual (1 - k_y) k_xy y_e "
        "v_ref sin(theta_e)/root "
        "plus a mis-weighted x-term.",
    ),
    Case(
        "ly-rationalised",
        "lyapunov",
        lambda: LyapRationalised(**THIRD),
        "established",
        "none",
        "(k_y/k_xy)(root - 1) = k_y k_xy |e|^2/(root + 1) since root^2 - 1 = k_xy^2 |e|^2: V is (19) exactly.",
    ),
    # ------------------------------------------------------------------ 6b. dissipation claims
    Case(
        "cl-split-factor",
        "dissipation-claim",
        lambda: ClaimSplitFactor(**PAPER),
        "established",
        "none",
        "(2w) z (phi/2) = w z phi with phi/2 = (k_x/2) tanh, so the claimed sum equals (20).",
    ),
    Case(
        "cl-raw-z",
        "dissipation-claim",
        lambda: ClaimRawZ(**OTHER),
        "established",
        "none",
        "weight k_y k_xy/root, z = x_e, phi(z) = k_x tanh(c_x z): product identical to (20); sigma(z) = "
        "tanh(c_x z) is in S.",
    ),
    Case(
        "cl-thirds",
        "dissipation-claim",
        lambda: ClaimThirds(**THIRD),
        "established",
        "none",
        "The x-term split as w/3 + 2w/3: the same sum, each term <= 0.",
    ),
    Case(
        "cl-weight-no-cx",
        "dissipation-claim",
        lambda: ClaimNoCx(**PAPER),
        "refuted",
        "eq20",
        "Weight k_y k_xy/root with z = c_x x_e claims c_x = 20 times the x-dissipation: residual "
        "(c_x - 1) k_y k_xy x_e k_x tanh(c_x x_e)/root != 0.",
    ),
    Case(
        "cl-half-theta-weight",
        "dissipation-claim",
        lambda: ClaimHalfTheta(**OTHER),
        "refuted",
        "eq20",
        "theta weight 1/(2 c_theta): the claim misses theta k_theta tanh(c_theta theta)/2 != 0.",
    ),
    Case(
        "cl-extra-y-term",
        "dissipation-claim",
        lambda: ClaimExtraY(**PAPER),
        "refuted",
        "eq20",
        "An extra term 0.01 y_e tanh(y_e) that does not occur in dV/dt: at x_e = theta_e = 0, y_e = 1 the true "
        "dV/dt is 0 while the claim is -0.0076.",
    ),
    Case(
        "cl-free-destabilising-v",
        "dissipation-claim",
        lambda: FreeDestabilisingV(),
        "refuted",
        "eq20-sign",
        "v = v_ref cos - k_x tanh(c_x x_e) with the honest claim (negative x weight): dV/dt = +k_y k_xy x k_x "
        "tanh(c_x x)/root > 0 at x_e = 0.1, y_e = theta_e = 0, v_ref = 0.",
    ),
    Case(
        "cl-free-destabilising-omega",
        "dissipation-claim",
        lambda: FreeDestabilisingOmega(**FREE_OTHER),
        "refuted",
        "eq20-sign",
        "omega with -k_theta tanh(c_theta theta_e) and the honest claim: dV/dt = theta k_theta tanh(c_theta theta) > 0 "
        "at x_e = y_e = 0, theta_e = 1, references 0.",
    ),
    # ------------------------------------------------------------------ 6c. time-varying schedules
    Case(
        "gs-kx-squared-complement",
        "schedules",
        lambda: sched(lambda c, v, w, o: (c.v_max - o.abs(v)) ** 2 / c.v_max, kth_paper),
        "established",
        "none",
        "k_x = (v_max-|v_ref|)^2/v_max is in (0, v_max-|v_ref|] on R, so (18b) holds on all of R.",
    ),
    Case(
        "gs-kx-quadratic-nullset",
        "schedules",
        lambda: sched(lambda c, v, w, o: c.v_max - v**2 / c.v_max, kth_paper),
        "refuted",
        "eq18",
        "(18b) v_max - v_ref^2/v_max <= v_max - |v_ref| iff |v_ref| <= v_ref^2/v_max iff v_ref = 0 or "
        "|v_ref| >= v_max: "
        "a null set of R. v_ref = 0.05, x_e = 1: v = 0.05 + 0.075 tanh(20) > 0.1.",
    ),
    Case(
        "gs-kx-09-nullset",
        "schedules",
        lambda: sched(lambda c, v, w, o: c.v_max - 0.9 * o.abs(v), kth_paper, params=OTHER),
        "refuted",
        "eq18",
        "(18b) v_max - 0.9|v_ref| <= v_max - |v_ref| only at v_ref = 0 (null set); v_ref = 0.15, x_e = 1: "
        "v = 0.15 + 0.165 tanh(8) > 0.3.",
    ),
    Case(
        "gs-kx-band",
        "schedules",
        lambda: sched(lambda c, v, w, o: 2 * (c.v_max - o.abs(v)) - c.v_max / 2, kth_paper, params=THIRD),
        "not established on R",  # issue 30: right on part of R only (was "established")
        "none",
        "k_x = 2(v_max-|v_ref|) - v_max/2 satisfies (18b) iff |v_ref| >= v_max/2 and is positive iff "
        "|v_ref| < 3 v_max/4: "
        "the band v_max/2 <= |v_ref| < 3 v_max/4 has positive measure (reference hypothesis).",
    ),
    Case(
        "gs-ktheta-sine",
        "schedules",
        lambda: sched(kx_paper, lambda c, v, w, o: c.omega_max - o.abs(w) - c.k_y * o.abs(v) + 0.1 * o.sin(w)),
        "not established on R",  # issue 30: right on part of R only (was "established")
        "none",
        "k_theta = complement + 0.1 sin(omega_ref) satisfies (18c) iff sin(omega_ref) <= 0, i.e. omega_ref in (-2, 0] "
        "inside R, and is positive on a subset of positive measure: established under that reference hypothesis.",
    ),
    Case(
        "gs-ktheta-signed-vref",
        "schedules",
        lambda: sched(kx_paper, lambda c, v, w, o: c.omega_max - o.abs(w) - c.k_y * v),
        "not established on R",  # issue 30: right on part of R only (was "established")
        "none",
        "k_theta = omega_max - |omega_ref| - 11 v_ref, as (32b) is literally printed: (18c) holds iff v_ref >= 0, half "
        "of R. (For v_ref < 0, e.g. v_ref = -0.05, theta_e = 20, omega ~ 2.55 > 2; but that is outside "
        "the hypothesis.)",
    ),
    Case(
        "gs-kx-omega-dependent",
        "schedules",
        lambda: sched(lambda c, v, w, o: (c.v_max - o.abs(v)) * (1 - o.abs(w) / c.omega_max), kth_paper, params=OTHER),
        "established",
        "none",
        "k_x = (v_max-|v_ref|)(1-|omega_ref|/omega_max) is in (0, v_max-|v_ref|] on R: (18b) holds everywhere.",
    ),
    Case(
        "gs-constant-gains",
        "schedules",
        lambda: sched(lambda c, v, w, o: 0.03 + 0 * v, lambda c, v, w, o: 0.5 + 0 * w),
        "not established on R",  # issue 30: right on part of R only (was "established")
        "none",
        "k_x = 0.03, k_theta = 0.5 satisfy (18b), (18c) on |v_ref| <= 0.07, |omega_ref| + 11|v_ref| <= "
        "1.5: positive measure.",
    ),
    # ------------------------------------------------------------------ 6d. theta wrapping
    Case(
        "wr-free-wrapped-V",
        "theta-wrapping",
        lambda: FreeWrapped(),
        "refuted",
        "eq19",
        "V = (k_y/k_xy)(root-1) + wrap(theta_e)^2/2 vanishes at (0, 0, 2 pi): not positive definite on theta_e in R "
        "(the law also jumps at theta_e = pi + 2 pi k).",
    ),
    Case(
        "wr-saturation",
        "theta-wrapping",
        lambda: WrapSaturation(**PAPER),
        "refuted",
        "eq20",
        "k_theta tanh(c_theta wrap(theta_e)) differs from the inherited claim's tanh(c_theta theta_e) "
        "for |theta_e| > pi; "
        "at theta_e = 4 (wrap = 4 - 2 pi < 0), x_e = y_e = 0 the true dV/dt = -4 k_theta tanh(0.5 (4-2pi)) > 0.",
    ),
    Case(
        "wr-sinc",
        "theta-wrapping",
        lambda: WrapSinc(**OTHER),
        "refuted",
        "eq20",
        "sinc(wrap(theta)) = sin(theta)/wrap(theta): the y-coupling leaves the residual k_y k_xy y v_ref sin(theta) "
        "(1 - theta/wrap(theta))/root != 0 for |theta| > pi (e.g. theta_e = 4, y_e = 0.1, v_ref = 0.1).",
    ),
    # ------------------------------------------------------------------ 6e. zero sets (22)-(24), form-free laws
    Case(
        "zs-free-no-theta-feedback",
        "zero-set",
        lambda: FreeNoThetaFeedback(),
        "refuted",
        "zero-set",
        "Without k_theta sigma(c theta) the identity dV/dt = -k_y k_xy x k_x tanh(c_x x)/root <= 0 is exact and (14) "
        "holds, but {dV/dt = 0} = {x_e = 0} contains (0, 0, pi), an equilibrium for every reference (there "
        "v = v_ref cos pi, omega = omega_ref, so x_dot = y_dot = theta_dot = 0): V = pi^2/2 stays "
        "constant, no convergence.",
    ),
    Case(
        "zs-free-no-x-feedback",
        "zero-set",
        lambda: FreeNoXFeedback(**FREE_OTHER),
        "refuted",
        "zero-set",
        "With v = v_ref cos(theta_e) the identity dV/dt = -theta k_theta sigma(c theta) is exact, but "
        "for omega_ref = 0 "
        "and any v_ref every (x_e, 0, 0) is an equilibrium (x_dot = 0, y_dot = -omega x = 0, theta_dot = 0): the "
        "largest invariant set in {theta_e = 0} is the whole x_e axis.",
    ),
    # ------------------------------------------------------------------ 6f. backends
    Case(
        "be-numpy-extra",
        "backends",
        lambda: branch(_np_tanh_x_in_omega),
        "refuted",
        "backends",
        "The NumPy law adds 1e-3 tanh(x_e) to omega, which SymPy and CasADi do not: the simulated law "
        "is not the proved one.",
    ),
    Case(
        "be-sympy-no-sinc",
        "backends",
        lambda: branch(_sp_no_sinc, SYMPY, OTHER),
        "refuted",
        "backends",
        "Only the SymPy law drops sinc(theta_e) from the y-term, so the proof is about another law than the one "
        "NumPy and CasADi run (they differ wherever y_e v_ref (1 - sinc theta_e) != 0).",
    ),
    Case(
        "be-casadi-no-omega-ref",
        "backends",
        lambda: branch(_ca_no_omega_ref, CASADI),
        "refuted",
        "backends",
        "The CasADi law omits omega_ref: differs from NumPy/SymPy whenever omega_ref != 0.",
    ),
    Case(
        "be-numpy-wrapped-theta",
        "backends",
        lambda: branch(_np_wrapped_theta),
        "refuted",
        "backends",
        "NumPy evaluates (15) at arctan2(sin, cos)(theta_e): identical on (-pi, pi] but different for |theta_e| > pi "
        "(sampling only (-pi, pi] misses it).",
    ),
    Case(
        "be-numpy-sinc-over-pi",
        "backends",
        lambda: branch(_np_sinc_over_pi),
        "established",
        "none",
        "NumPy uses np.sinc(theta/pi) = sin(theta)/theta exactly (np.sinc is normalised), so all three backends "
        "compute the same function and the law is (32).",
    ),
]


# ================================================================== independent numeric witnesses for (14)

mpmath.mp.dps = 50


class _MP:
    """A small ops-like namespace on mpmath (50 digits)."""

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
    def where(condition, x, y):
        return x if bool(condition) else y


MP = _MP()

# name -> (x_e, y_e, theta_e, v_ref, omega_ref): a state and a reference in R (and inside the law's own
# reference hypotheses, e.g. k_theta > 0) at which (14) is violated.
WITNESSES: dict[str, tuple[str, str, str, str, str]] = {
    "free-double-kx": ("1", "0", "0", "0", "0"),
    "free-unnormalised-omega": ("0", "10", "0", "0.05", "0"),
    "bd-free-v-exceeds-1e-9": ("2", "0", "0", "0", "0"),
    "bd-free-omega-exceeds-1e-9": ("0", "0", "4", "0", "0"),
    "bd-saturation-1e-9-above": ("2", "0", "0", "0", "0"),
    "bd-kx-1e-9-above": ("1", "0", "0", "0", "0"),
    "bd-ktheta-1e-9-above": ("0", "0", "4", "0", "0"),
    "S-sinh-unbounded": ("0.2", "0", "0", "0", "0"),
    "S-identity-unbounded": ("0", "0", "1", "0", "0"),
    "S-sup-two": ("1", "0", "0", "0", "0"),
    "S-shifted-named-tanh": ("5", "0", "0", "0", "0"),
    "gs-kx-quadratic-nullset": ("1", "0", "0", "0.05", "0"),
    "gs-kx-09-nullset": ("1", "0", "0", "0.15", "0"),
}


def _form15_mp(law, x, y, th, vr, wr):
    """(15) evaluated from a Form15 law's data (k_y, k_xy, c_x, c_theta, gains, saturations) in mpmath."""
    k_x, k_th = law.gains(vr, wr, MP)
    root = mpmath.sqrt(1 + (law.k_xy * x) ** 2 + (law.k_xy * y) ** 2)
    v = vr * mpmath.cos(th) + law.saturation_x(k_x, law.c_x * x, MP)
    w = wr + law.k_y * law.k_xy * y * vr / root * mpmath.sinc(th) + law.saturation_theta(k_th, law.c_theta * th, MP)
    return v, w


def numeric_witness(case) -> dict | None:
    """A concrete counterexample to (14) for ``case``, evaluated at 50 digits with mpmath, or None.

    The law is called with the mpmath namespace :data:`MP` (its own formula, at 50 significant digits); if it
    cannot be called that way, (15) is evaluated from its Form15 data instead.  The NumPy value at the same
    point is reported as a cross-check.  The returned dict has the state, the reference, whether the
    reference lies in R = {|v_ref| < v_max, |omega_ref| < omega_max}, the gains (for Form15 laws), v, omega,
    the bounds, and ``excess_v = |v| - v_max``, ``excess_omega = |omega| - omega_max`` as strings; ``violated``
    is True when one excess is positive at 50 digits.  Cases without a witness (everything except the
    refuted cases whose refutation includes a violation of (14)) give None.
    """
    if case.name not in WITNESSES:
        return None
    law = case.factory()
    x, y, th, vr, wr = (mpmath.mpf(s) for s in WITNESSES[case.name])
    try:
        v, w = law(x, y, th, vr, wr, MP)
        how = "law(..., ops=mpmath)"
    except Exception:  # pragma: no cover - fall back to the Form15 data
        v, w = _form15_mp(law, x, y, th, vr, wr)
        how = "(15) from the Form15 data in mpmath"
    v, w = mpmath.mpf(v), mpmath.mpf(w)
    v_max, omega_max = mpmath.mpf(law.v_max), mpmath.mpf(law.omega_max)
    vn, wn = law(*(float(a) for a in (x, y, th, vr, wr)), NUMPY)
    out = {
        "case": case.name,
        "evaluated_by": how,
        "state": {"x_e": str(x), "y_e": str(y), "theta_e": str(th)},
        "reference": {"v_ref": str(vr), "omega_ref": str(wr)},
        "reference_in_R": bool(abs(vr) < v_max and abs(wr) < omega_max),
        "v": mpmath.nstr(v, 40),
        "omega": mpmath.nstr(w, 40),
        "v_max": mpmath.nstr(v_max, 40),
        "omega_max": mpmath.nstr(omega_max, 40),
        "excess_v": mpmath.nstr(abs(v) - v_max, 20),
        "excess_omega": mpmath.nstr(abs(w) - omega_max, 20),
        "numpy": {"v": float(vn), "omega": float(wn)},
    }
    if hasattr(law, "gains"):
        kx, kth = law.gains(vr, wr, MP)
        out["gains"] = {"k_x": mpmath.nstr(mpmath.mpf(kx), 30), "k_theta": mpmath.nstr(mpmath.mpf(kth), 30)}
    out["violated"] = bool(abs(v) > v_max or abs(w) > omega_max)
    return out
