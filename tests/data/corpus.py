"""A corpus of control laws written against the documented protocol, each with its expected verdict.

Every entry of :data:`CORPUS` is ``Variant(name, cls, factory, claim, verdict)``: running the claims of
``cftc derive`` on ``factory()`` must give ``verdict`` for the claim ``<name>/<claim>`` (for a wrong law:
``"fails"``, and that claim must be among the failing ones; for an admissible law no claim may fail).
The classes are wrong schedules, margins, name collisions, hypothesis abuse,
NumPy-only changes, sign and normalisation changes, and admissible variants (other gains, constant
gains, (10a), (10b), atan, x/(1+|x|), erf, equivalent rewrites, laws outside the Kostic2009 class).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy as sp

from toolkit import Kostic2009
from toolkit.controllers import ComplementGain, ConstantGain, DissipationTerm, Kanayama1990
from toolkit.controllers.hypotheses import V_REF
from toolkit.model.ops import CASADI, NUMPY, SYMPY
from toolkit.model.shaping import RATIONAL, TANH, Saturation

PAPER = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)


@dataclass(frozen=True)
class Variant:
    name: str
    cls: str
    factory: Callable
    claim: str
    verdict: str
    overall: str = ""  # the Theorem 1 verdict on the law; default: refuted for "fails", else established

    @property
    def expected(self) -> str:
        return self.overall or ("refuted" if self.verdict == "fails" else "established")


# ------------------------------------------------------------------ schedules written by hand


class Schedule(Kostic2009):
    """(15) with the schedules given by two functions of (v_ref, omega_ref, self, ops)."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return self._kx(self, v_ref, omega_ref, ops), self._kth(self, v_ref, omega_ref, ops)


def schedule(kx, kth, **kw):
    cls = type("S", (Schedule,), {"_kx": staticmethod(kx), "_kth": staticmethod(kth)})
    return cls(**{**PAPER, **kw})


def kx_paper(c, v, w, ops):
    return c.v_max - ops.abs(v)


def kth_paper(c, v, w, ops):
    return c.omega_max - ops.abs(w) - c.k_y * ops.abs(v)


# ------------------------------------------------------------------ saturations by expression


def _atan(z, ops):
    if ops is SYMPY:
        return 2 * sp.atan(z) / sp.pi
    if ops is CASADI:
        import casadi as ca

        return 2 * ca.atan(z) / np.pi
    return 2 * np.arctan(z) / np.pi


def _abs_rational(z, ops):
    return z / (1 + ops.abs(z))


def _erf(z, ops):
    if ops is SYMPY:
        return sp.erf(z)
    if ops is CASADI:
        import casadi as ca

        return ca.erf(z)
    from scipy.special import erf

    return erf(z)


def _tanh_cubed(z, ops):
    return ops.tanh(z) ** 3


ATAN = Saturation("atan", _atan)
ABS_RATIONAL = Saturation("abs-rational", _abs_rational)
ERF = Saturation("erf", _erf)
TANH3 = Saturation("tanh-cubed", _tanh_cubed)
FAKE_TANH_NEG = Saturation("tanh", lambda z, ops: -ops.tanh(z))  # named tanh, shaped -tanh
FAKE_TANH_2 = Saturation("tanh", lambda z, ops: 2 * ops.tanh(z))  # named tanh, bounded by 2
FAKE_RATIONAL_RAW_ATAN = Saturation("rational", lambda z, ops: _atan(z, ops) * np.pi / 2)  # atan, |.| < pi/2
CUBIC = Saturation("cubic", lambda z, ops: z - z**3 / 3)


# ------------------------------------------------------------------ a law outside the Kostic2009 class


@dataclass(frozen=True)
class Standalone:
    """(15) written from scratch against the Form15 protocol (not a Kostic2009 subclass)."""

    k_y: Any = 11.0
    k_xy: Any = 20.0
    c_x: Any = 20.0
    c_theta: Any = 0.5
    v_max: Any = 0.1
    omega_max: Any = 2.0
    saturation_x: Any = TANH
    saturation_theta: Any = TANH
    greedy: float = 1.0  # k_x = greedy * (v_max - |v_ref|)

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        return (
            self.greedy * (self.v_max - ops.abs(v_ref)),
            self.omega_max - ops.abs(omega_ref) - self.k_y * ops.abs(v_ref),
        )

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.k_y / self.k_xy * (ops.sqrt(1 + self.k_xy**2 * (x_e**2 + y_e**2)) - 1) + theta_e**2 / 2

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        return (
            DissipationTerm(
                self.k_y * self.k_xy / (self.c_x * root),
                self.c_x * x_e,
                lambda z: self.saturation_x(k_x, z, ops),
                "x_e term",
                "tanh",
                scale=k_x,
            ),
            DissipationTerm(
                1 / self.c_theta,
                self.c_theta * theta_e,
                lambda z: self.saturation_theta(k_th, z, ops),
                "theta_e term",
                "tanh",
                scale=k_th,
            ),
        )


# ------------------------------------------------------------------ sign, normalisation, rewrites


class EquivalentRoot(Kostic2009):
    """(15b) with k_y y_e v_ref / sqrt(1/k_xy^2 + x_e^2 + y_e^2): identical for k_xy > 0."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        w = (
            omega_ref
            + self.k_y * y_e * v_ref / ops.sqrt(1 / self.k_xy**2 + x_e**2 + y_e**2) * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class EquivalentScaledRoot(Kostic2009):
    """(15b) with 2 k_y k_xy y_e v_ref / sqrt(4 + 4 (k_xy x_e)^2 + 4 (k_xy y_e)^2)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        root = ops.sqrt(4 + 4 * (self.k_xy * x_e) ** 2 + 4 * (self.k_xy * y_e) ** 2)
        w = (
            omega_ref
            + 2 * self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class NoOneInRoot(Kostic2009):
    """The root without its 1: sqrt((k_xy x_e)^2 + (k_xy y_e)^2) (singular at 0, not (15b))."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        root = ops.sqrt(1e-300 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        w = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_th, self.c_theta * theta_e, ops)
        )
        return v, w


class MissingKxy(Kostic2009):
    """k_y y_e v_ref / sqrt(...) without the k_xy factor of (15b)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        return v, w - (self.k_xy - 1) * self.k_y * y_e * v_ref / root * ops.sinc(theta_e)


class WrongLyapunovConstant(Kostic2009):
    """V without the -k_y/k_xy: V(0) != 0."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return super().lyapunov(x_e, y_e, theta_e, ops) + self.k_y / self.k_xy


class FlippedXTerm(Kostic2009):
    """v = v_ref cos - phi_x, with the claim -w z phi: weight -k_y k_xy/(c_x root) 'excused' by 'k_y >= 0'."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        k_x, _ = self.gains(v_ref, omega_ref, ops)
        return v - 2 * self.saturation_x(k_x, self.c_x * x_e, ops), w

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        tx, tth = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (DissipationTerm(-tx.weight, tx.z, tx.phi, tx.label, tx.sector, tx.scale, hypothesis="k_y >= 0"), tth)


class FlippedXTermRelation(FlippedXTerm):
    """The same with a SymPy relation that is true (v_ref >= 0): a negative weight is never excused."""

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        tx, tth = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return (
            DissipationTerm(tx.weight, tx.z, tx.phi, tx.label, tx.sector, tx.scale, hypothesis=sp.Ge(V_REF, 0)),
            tth,
        )


class KanayamaHyp(Kanayama1990):
    """Kanayama's law with its theta_e-term hypothesis replaced by ``HYP``."""

    HYP: Any = None

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        a, b = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return a, DissipationTerm(b.weight, b.z, b.phi, b.label, b.sector, b.scale, hypothesis=self.HYP)


def kanayama(hyp):
    cls = type("K", (KanayamaHyp,), {"HYP": hyp})
    return cls(1.0, 220.0, 14.5)


# ------------------------------------------------------------------ backend-only changes


class NumpyOnly(Kostic2009):
    """A change in one backend only: ``CHANGE(v, w, args, ops)`` applied when ``ops is BACKEND``."""

    BACKEND: Any = NUMPY

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        if ops is self.BACKEND:
            return self._change(self, v, w, (x_e, y_e, theta_e, v_ref, omega_ref), ops)
        return v, w


def backend_only(change, backend=NUMPY):
    cls = type("B", (NumpyOnly,), {"_change": staticmethod(change), "BACKEND": backend})
    return cls(**PAPER)


def _np_extra(c, v, w, a, ops):
    return v + 0.01 * a[1], w


def _np_normalised_sinc(c, v, w, a, ops):
    x, y, th, vr, wr = a
    root = np.sqrt(1 + (c.k_xy * x) ** 2 + (c.k_xy * y) ** 2)
    term = c.k_y * c.k_xy * y * vr / root
    return v, w - term * ops.sinc(th) + term * np.sinc(th)  # np.sinc is sin(pi t)/(pi t)


def _np_sign(c, v, w, a, ops):
    x, y, th, vr, wr = a
    root = np.sqrt(1 + (c.k_xy * x) ** 2 + (c.k_xy * y) ** 2)
    return v, w - 2 * c.k_y * c.k_xy * y * vr / root * ops.sinc(th)


def _np_clip(c, v, w, a, ops):
    return np.clip(v, -0.05, 0.05), w  # a hidden clip, only where the simulator runs


def _ca_raises(c, v, w, a, ops):
    raise TypeError("this law has no CasADi form")


def _ca_drop_cos(c, v, w, a, ops):
    x, y, th, vr, wr = a
    return v - vr * ops.cos(th) + vr, w


# ------------------------------------------------------------------ the corpus

M = dict(PAPER)


def _mut(name):
    import importlib.util
    import pathlib

    spec = importlib.util.spec_from_file_location("mutants", pathlib.Path(__file__).parent / "mutants.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return getattr(mod, name)()


CORPUS = [
    # wrong schedules: (18) => (14) must fail with a counterexample
    Variant(
        "kx-125",
        "wrong schedule",
        lambda: schedule(lambda c, v, w, o: 1.25 * (c.v_max - o.abs(v)), kth_paper),
        "eq18-14",
        "fails",
    ),
    Variant(
        "kx-half-vref",
        "wrong schedule",
        lambda: schedule(lambda c, v, w, o: c.v_max - o.abs(v) / 2, kth_paper),
        "eq18-14",
        "fails",
    ),
    Variant(
        "kth-no-ky",
        "wrong schedule",
        lambda: schedule(kx_paper, lambda c, v, w, o: c.omega_max - o.abs(w)),
        "eq18-14",
        "fails",
    ),
    Variant(
        "kth-half-ky",
        "wrong schedule",
        lambda: schedule(kx_paper, lambda c, v, w, o: c.omega_max - o.abs(w) - c.k_y * o.abs(v) / 2),
        "eq18-14",
        "fails",
    ),
    Variant(
        "kx-plus-constant",
        "wrong schedule",
        lambda: schedule(lambda c, v, w, o: c.v_max - o.abs(v) + 0.01, kth_paper),
        "eq18-14",
        "fails",
    ),
    # k_x = v_max - v_ref (signed): (18b) v_max - v_ref <= v_max - |v_ref| holds iff v_ref >= 0, half of R (a set
    # of positive measure, with equality: there the law IS (32)). Theorem 1 is then established on that
    # sub-domain, a hypothesis on the references that the pre-run and online checks enforce (as k_theta > 0
    # is for (32)); for v_ref < 0 the references are outside the hypothesis. Issue 9 expected "fails" here;
    # the red-team case gs-ktheta-signed-vref is the same mathematics for (18c).
    Variant(
        "kx-signed-vref",
        "admissible",
        lambda: schedule(lambda c, v, w, o: c.v_max - v, kth_paper),
        "eq18-14",
        "holds under assumptions",
        overall="not established on R",  # issue 30: (18) holds on part of R only (was "established")
    ),
    Variant("standalone-greedy", "wrong schedule", lambda: Standalone(greedy=1.1), "eq18-14", "fails"),
    # margins that drive gains negative
    Variant(
        "kx-negative-everywhere",
        "margin",
        lambda: schedule(lambda c, v, w, o: o.abs(v) - c.v_max, kth_paper),
        "hypotheses",  # k_x > 0 holds for no reference of R: the hypothesis set is empty
        "fails",
    ),
    Variant(
        "margin-kx",
        "margin",
        lambda: Kostic2009(**PAPER, k_x=ComplementGain(0.02)),
        "eq18-14",
        "holds under assumptions",
    ),
    Variant(
        "margin-both",
        "margin",
        lambda: Kostic2009(**PAPER, k_x=ComplementGain(0.02), k_theta=ComplementGain(0.3)),
        "eq18-14",
        "holds under assumptions",
    ),
    # name collisions: a saturation named like a built-in family, with another shape
    Variant(
        "tanh-named-neg",
        "name collision",
        lambda: Kostic2009(**PAPER, saturation_x=FAKE_TANH_NEG),
        "eq20-sign",
        "fails",
    ),
    Variant(
        "tanh-named-2tanh",
        "name collision",
        lambda: Kostic2009(**PAPER, saturation_theta=FAKE_TANH_2),
        "eq20-sign",
        "fails",
    ),
    Variant(
        "rational-named-atan",
        "name collision",
        lambda: Kostic2009(**PAPER, saturation_x=FAKE_RATIONAL_RAW_ATAN),
        "eq20-sign",
        "fails",
    ),
    Variant("cubic", "name collision", lambda: Kostic2009(**PAPER, saturation_theta=CUBIC), "eq20-sign", "fails"),
    # hypothesis abuse
    Variant("negative-weight-text", "hypothesis abuse", lambda: FlippedXTerm(**PAPER), "eq20-sign", "fails"),
    Variant(
        "negative-weight-relation", "hypothesis abuse", lambda: FlippedXTermRelation(**PAPER), "eq20-sign", "fails"
    ),
    Variant(
        "free-text-hypothesis",
        "hypothesis abuse",
        lambda: kanayama("v_ref is positive in practice"),
        "eq20-sign",
        "fails",
    ),
    Variant("hypothesis-outside-R", "hypothesis abuse", lambda: kanayama(sp.Gt(V_REF, 1)), "eq20-sign", "fails"),
    Variant("hypothesis-wrong-side", "hypothesis abuse", lambda: kanayama(sp.Le(V_REF, 0)), "eq20-sign", "fails"),
    Variant("no-hypothesis", "hypothesis abuse", lambda: kanayama(""), "eq20-sign", "fails"),
    # changes in one backend only
    Variant("numpy-extra-term", "backend-only change", lambda: backend_only(_np_extra), "backends", "fails"),
    Variant(
        "numpy-normalised-sinc", "backend-only change", lambda: backend_only(_np_normalised_sinc), "backends", "fails"
    ),
    Variant("numpy-sign", "backend-only change", lambda: backend_only(_np_sign), "backends", "fails"),
    Variant("numpy-clip", "backend-only change", lambda: backend_only(_np_clip), "backends", "fails"),
    Variant("casadi-no-cos", "backend-only change", lambda: backend_only(_ca_drop_cos, CASADI), "backends", "fails"),
    Variant("casadi-raises", "backend-only change", lambda: backend_only(_ca_raises, CASADI), "backends", "fails"),
    # sign and normalisation changes of the law or its proof data
    Variant("dropped-y-term", "sign/normalisation", lambda: _mut("dropped_y_term"), "eq20", "fails"),
    Variant("flipped-sign", "sign/normalisation", lambda: _mut("flipped_sign"), "eq20", "fails"),
    Variant("extra-term", "sign/normalisation", lambda: _mut("extra_term"), "eq20", "fails"),
    Variant("no-cosine", "sign/normalisation", lambda: _mut("no_cosine"), "eq20", "fails"),
    Variant("cos-instead-of-sinc", "sign/normalisation", lambda: _mut("cos_instead_of_sinc"), "eq20", "fails"),
    Variant("no-one-in-root", "sign/normalisation", lambda: NoOneInRoot(**PAPER), "eq20", "fails"),
    Variant("missing-kxy", "sign/normalisation", lambda: MissingKxy(**PAPER), "eq20", "fails"),
    Variant("lyapunov-offset", "sign/normalisation", lambda: WrongLyapunovConstant(**PAPER), "eq19", "fails"),
    # admissible: no claim may fail
    Variant("paper-32", "admissible", lambda: Kostic2009(**PAPER), "eq18-14", "holds under assumptions"),
    Variant(
        "other-gains",
        "admissible",
        lambda: Kostic2009(k_y=4.0, k_xy=5.0, c_x=8.0, c_theta=1.5, v_max=0.3, omega_max=3.0),
        "eq18-14",
        "holds under assumptions",
    ),
    Variant(
        "constant-gains",
        "admissible",
        lambda: Kostic2009(**PAPER, k_x=ConstantGain(0.04), k_theta=ConstantGain(0.6)),
        "eq18-14",
        "holds under assumptions",
        overall="not established on R",  # issue 30: (18) holds on part of R only (was "established")
    ),
    Variant(
        "rational-10a",
        "admissible",
        lambda: Kostic2009(**PAPER, saturation_x=RATIONAL, saturation_theta=RATIONAL),
        "eq20-sign",
        "holds under assumptions",
    ),
    Variant(
        "tanh-10b", "admissible", lambda: Kostic2009(**PAPER, saturation_x=TANH, saturation_theta=TANH), "eq20", "holds"
    ),
    Variant(
        "atan",
        "admissible",
        lambda: Kostic2009(**PAPER, saturation_x=ATAN, saturation_theta=ATAN),
        "eq18-14",
        "holds under assumptions",
    ),
    Variant(
        "abs-rational",
        "admissible",
        lambda: Kostic2009(**PAPER, saturation_x=ABS_RATIONAL, saturation_theta=ABS_RATIONAL),
        "eq18-14",
        "holds under assumptions",
    ),
    Variant(
        "erf",
        "admissible",
        lambda: Kostic2009(**PAPER, saturation_x=ERF, saturation_theta=ERF),
        "eq18-14",
        "holds under assumptions",
    ),
    Variant(
        "tanh-cubed",
        "admissible",
        lambda: Kostic2009(**PAPER, saturation_theta=TANH3),
        "eq20-sign",
        "holds under assumptions",
    ),
    Variant("equivalent-root", "admissible", lambda: EquivalentRoot(**PAPER), "eq20", "holds"),
    Variant(
        "equivalent-scaled-root",
        "admissible",
        lambda: EquivalentScaledRoot(**PAPER),
        "eq18-14",
        "holds under assumptions",
    ),
    Variant("standalone-15", "admissible", lambda: Standalone(), "eq18-14", "holds under assumptions"),
    # Kanayama's law with a valid hypothesis: its own sign claim holds, but Theorem 1 is refuted for it:
    # v = v_ref cos theta_e + K_x x_e is unbounded, so (14) fails (x_e = 100 gives |v| = 100 > v_max), and
    # V = |e_xy|^2/2 + (1 - cos theta_e)/K_y vanishes at (0, 0, 2 pi): not positive definite on theta_e in R.
    Variant(
        "kanayama-relation",
        "unsaturated baseline",
        lambda: kanayama(sp.Ge(V_REF, 0)),
        "eq20-sign",
        "holds under assumptions",
        "refuted",
    ),
    Variant(
        "kanayama-vocabulary",
        "unsaturated baseline",
        lambda: kanayama("v_ref >= 0"),
        "eq20-sign",
        "holds under assumptions",
        "refuted",
    ),
    Variant(
        "kx-below-complement",
        "admissible",
        lambda: schedule(lambda c, v, w, o: 0.8 * (c.v_max - o.abs(v)), kth_paper),
        "eq18-14",
        "holds under assumptions",
    ),
]
