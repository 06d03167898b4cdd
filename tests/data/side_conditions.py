"""Side conditions of the proof of Theorem 1: laws and functions that violate exactly one of them.

Every negative case of ``redteam_theorem1.py`` and ``mutants.py`` breaks something big (the identity (20),
a bound (14), S-membership). The proof also rests on side conditions that a checker can skip without any
of those cases noticing (issue 22, item 4):

* (19) V(0) = 0, V > 0 elsewhere (on the left of 0 as well as on the right, in theta_e and in
  |e_xy|^2), and V proper in each direction;
* (20), (25) the value sinc(0) = 1 that the canonical rewrite ``sinc(t) -> sin(t)/t`` excludes: a law
  must be defined at theta_e = 0 and take the value (15b) there;
* (24) the y_e term of (26) vanishes only at y_e = 0, which is sinc(0) = 1 again.

Each :class:`Case` satisfies everything else (in particular the identity (20) wherever it is defined)
and violates exactly ``condition``. ``claim`` names the claim that decides the condition, ``verdict`` the
verdict of that claim the mathematics demands (``"fails"``, ``"holds"``, ``"holds under assumptions"``),
``check`` (for (19)) the named check of that claim that must not be proved, and ``why`` the
mathematics. Where the checker today gives another verdict than the mathematics demands (never a stronger
one: "checked numerically" where a counterexample exists, or "fails" for a valid weight hypothesis it
cannot combine), ``gap`` says what it gives; those verdicts are strict xfails in the tests, and the
soundness half (a violated condition is never proved) is asserted unconditionally.

The verdicts were derived by hand from the paper's (8), (9), (15), (19), (20), (24)-(26), not from the
checker's output.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from toolkit import Kostic2009
from toolkit.model.ops import NUMPY

PAPER = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)

# V of (19) for (32): (k_y/k_xy)(root - 1), k_y/k_xy = 11/20, with root = sqrt(1 + 400 (x_e^2 + y_e^2)).
KY_OVER_KXY = sp.Rational(11, 20)

#: The named checks of claim (19) (``derivations.theorem1.candidate.claim_lyapunov_candidate``).
V0 = "V(0) = 0"
XY_SINGLE_ZERO = "V_xy(rho) > 0 for rho > 0, = 0 at 0"
XY_PROPER = "V_xy -> oo as |e_xy| -> oo (proper)"
TH_SINGLE_ZERO_R = "V_theta > 0 on R minus 0, = 0 at 0"
TH_SINGLE_ZERO_CIRCLE = "V_theta > 0 on (-pi, pi] minus 0, = 0 at 0"
TH_PROPER = "V_theta -> oo as |theta_e| -> oo (proper on R^3)"


@dataclass(frozen=True)
class Case:
    name: str
    claim: str  # "eq19", "eq19-circle", "eq20", "eq25", "eq22-24"
    factory: Callable[[], object]
    verdict: str  # the claim's verdict the mathematics demands
    condition: str  # the side condition violated (or "none" for a control that violates nothing)
    why: str
    check: str = ""  # eq19: the check that must not be proved (it is false)
    gap: str = ""  # the verdict the checker gives today where it is weaker than ``verdict``


# ------------------------------------------------------------------ (19): V-only subjects


class VOnly:
    """A subject that provides only ``lyapunov`` (all that claim (19) reads): ``V = f(x_e, y_e, theta_e)``."""

    def __init__(self, f: Callable):
        self._f = f

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self._f(x_e, y_e, theta_e, ops)


def _root(x_e, y_e, ops):
    return ops.sqrt(1 + 400 * (x_e**2 + y_e**2))


def _v_xy(x_e, y_e, ops):
    return KY_OVER_KXY * (_root(x_e, y_e, ops) - 1)


def _v(theta_part=None, xy_part=None, extra=0):
    th = (lambda t, ops: t**2 / 2) if theta_part is None else theta_part
    xy = _v_xy if xy_part is None else xy_part
    return lambda x, y, t, ops: xy(x, y, ops) + th(t, ops) + extra


A = sp.Rational(3, 10)  # the second zero theta_e = -A is none of the probes of claim (19)
B = sp.Rational(1, 5)  # the second zero |e_xy|^2 = B (x_e = 0.447), none of the probes either

CASES19 = [
    Case(
        "v-offset-half",
        "eq19",
        lambda: VOnly(_v(extra=sp.Rational(1, 2))),
        "fails",
        "V(0) = 0",
        "V = (19) + 1/2: V(0) = 1/2. Positive everywhere, proper, and dV/dt unchanged (a constant), so the only "
        "side condition violated is V(0) = 0 (and a V_xy that is 1/2 at rho = 0 has no zero there).",
        check=V0,
    ),
    Case(
        "v-offset-symbolic",
        "eq19",
        lambda: VOnly(_v(extra=sp.Symbol("k_y", positive=True))),
        "fails",
        "V(0) = 0",
        "V = (19) + k_y with k_y > 0 declared positive: V(0) = k_y > 0, so V(0) != 0 for every admissible k_y.",
        check=V0,
    ),
    Case(
        "v-theta-double-zero-left",
        "eq19",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 * (t + A) ** 2)),
        "fails",
        "V_theta > 0 for theta_e < 0",
        "V_theta = theta^2 (theta + 3/10)^2: V(0, 0, -3/10) = 0 exactly, a second zero (and a second equilibrium "
        "set of V). On the right of 0, V_theta' = 2 theta (theta + a)(2 theta + a) > 0: only the left side fails.",
        check=TH_SINGLE_ZERO_R,
    ),
    Case(
        "v-theta-double-zero-beyond-pi",
        "eq19",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 * (t - 4) ** 2)),
        "fails",
        "V_theta > 0 for theta_e > pi",
        "V_theta = theta^2 (theta - 4)^2: V(0, 0, 4) = 0, a second zero outside (-pi, pi] and at none of the probes; "
        "on R (theta_e is not wrapped) it refutes positive definiteness.",
        check=TH_SINGLE_ZERO_R,
    ),
    Case(
        "v-xy-wavy-control",
        "eq19",
        lambda: VOnly(_v(xy_part=lambda x, y, ops: (x**2 + y**2) ** 2 * (2 + ops.cos(3 * (x**2 + y**2))))),
        "holds",
        "none",
        "Control: V_xy = rho^2 (2 + cos 3 rho) >= rho^2 > 0 for rho > 0 (not monotone: V_xy' changes sign), -> oo "
        "(SymPy cannot take the limit of the oscillating factor).",
        gap="checked numerically",
    ),
    Case(
        "v-theta-negative-left",
        "eq19",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 * (t**2 + t / 2 + sp.Rational(1, 20)))),
        "fails",
        "V_theta > 0 for theta_e < 0",
        "V_theta = theta^2 (theta^2 + theta/2 + 1/20) < 0 for theta in ((-5 - sqrt 5)/20, (-5 + sqrt 5)/20) "
        "= (-0.362, -0.138): V(0, 0, -1/4) = -1/1280. V_theta' = 4 theta^3 + 3 theta^2/2 + theta/10 > 0 "
        "for theta > 0 and V_theta -> oo both ways.",
        check=TH_SINGLE_ZERO_R,
    ),
    Case(
        "v-xy-double-zero",
        "eq19",
        lambda: VOnly(_v(xy_part=lambda x, y, ops: (x**2 + y**2) * (x**2 + y**2 - B) ** 2)),
        "fails",
        "V_xy > 0 for rho > 0",
        "V_xy = rho (rho - 1/5)^2 with rho = |e_xy|^2: V(1/sqrt 5, 0, 0) = 0, a circle of second zeros; "
        "V_xy(0) = 0 and V_xy -> oo, V_theta = theta^2/2 is (19).",
        check=XY_SINGLE_ZERO,
    ),
    Case(
        "v-theta-improper-left",
        "eq19",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 * ops.exp(t))),
        "fails",
        "V_theta -> oo as theta_e -> -oo",
        "V_theta = theta^2 e^theta is 0 only at 0 and positive elsewhere, and -> oo as theta -> +oo, but -> 0 as "
        "theta -> -oo: V is not radially unbounded on R^3 (one direction suffices).",
        check=TH_PROPER,
    ),
    Case(
        "v-theta-improper-right",
        "eq19",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 * ops.exp(-t))),
        "fails",
        "V_theta -> oo as theta_e -> +oo",
        "V_theta = theta^2 e^-theta: the mirror image, -> 0 as theta -> +oo.",
        check=TH_PROPER,
    ),
    Case(
        "v-xy-bounded",
        "eq19",
        lambda: VOnly(_v(xy_part=lambda x, y, ops: (x**2 + y**2) / (1 + x**2 + y**2))),
        "fails",
        "V_xy -> oo",
        "V_xy = rho/(1 + rho) < 1: positive definite in e_xy, but bounded, so V is not proper.",
        check=XY_PROPER,
    ),
    Case(
        "v-xy-log-control",
        "eq19",
        lambda: VOnly(_v(xy_part=lambda x, y, ops: x**2 + y**2 + sp.log(1 + x**2 + y**2))),
        "holds",
        "none",
        "Control: V_xy = rho + log(1 + rho) is 0 at rho = 0, strictly increasing on [0, oo) and unbounded; "
        "nothing to the left of rho = 0 exists, so the left-side test must not be asked there.",
    ),
    Case(
        "v-theta-log-control",
        "eq19",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 + sp.log(1 + t**2))),
        "holds",
        "none",
        "Control: V_theta = theta^2 + log(1 + theta^2) is 0 only at 0, V_theta' = 2 theta (1 + 1/(1 + theta^2)) has "
        "the sign of theta on both sides, and V_theta -> oo both ways: both sides of the single-zero proof hold.",
    ),
    Case(
        "v-theta-one-minus-cos-circle",
        "eq19-circle",
        lambda: VOnly(_v(theta_part=lambda t, ops: 1 - ops.cos(t), xy_part=lambda x, y, ops: x**2 + y**2)),
        "holds",
        "none",
        "Control: V = |e_xy|^2 + 1 - cos theta_e. On theta_e in (-pi, pi] (the local statement), 1 - cos theta "
        "is 0 only at 0 and positive on both sides; properness is asked in e_xy only. (On R it fails: "
        "V(0, 0, 2 pi) = 0.)",
    ),
    Case(
        "v-theta-one-minus-cos-circle-split",
        "eq19-circle",
        lambda: VOnly(_v(theta_part=lambda t, ops: 1 - ops.cos(t))),
        "holds",
        "none",
        "The same V with the V_xy of (19), whose constant -k_y/k_xy sits beside the 1 of 1 - cos: V is the sum of "
        "two functions with a single zero at 0 each, so (19) on the circle holds.",
    ),
    Case(
        "v-theta-improper-left-circle",
        "eq19-circle",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 * ops.exp(t))),
        "holds",
        "none",
        "Control: on (-pi, pi] properness in theta_e is not part of the local statement, and theta^2 e^theta has its "
        "single zero at 0 there.",
    ),
    Case(
        "v-mixed-positive-definite",
        "eq19",
        lambda: VOnly(lambda x, y, t, ops: x**2 + y**2 + t**2 + x * t),
        "holds",
        "none",
        "V = y^2 + (x + theta/2)^2 + 3 theta^2/4: positive definite and proper, but it does not split into a part in "
        "|e_xy|^2 and a part in theta_e, so the split proof does not apply.",
        gap="checked numerically",
    ),
    Case(
        "v-mixed-indefinite",
        "eq19",
        lambda: VOnly(lambda x, y, t, ops: x**2 + y**2 + t**2 - 3 * x * t),
        "fails",
        "V > 0 for e != 0",
        "V = x^2 + y^2 + theta^2 - 3 x theta is indefinite: V(3, -2, 7/3) = 9 + 4 + 49/9 - 21 = -23/9 < 0.",
        check="V > 0 at the probes",
    ),
    Case(
        "v-theta-double-zero-left-circle",
        "eq19-circle",
        lambda: VOnly(_v(theta_part=lambda t, ops: t**2 * (t + A) ** 2)),
        "fails",
        "V_theta > 0 for theta_e in (-pi, 0)",
        "The left second zero theta = -3/10 lies inside (-pi, pi]: the local statement fails too.",
        check=TH_SINGLE_ZERO_CIRCLE,
    ),
]


# ------------------------------------------------------------------ sinc(0) = 1: laws


@dataclass(frozen=True)
class SincLiteral(Kostic2009):
    """(15) with sinc(theta_e) written sin(theta_e)/theta_e: the same law for theta_e != 0, undefined at 0."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_theta = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        coupling = self.k_y * self.k_xy * y_e * v_ref / root * ops.sin(theta_e) / theta_e
        return v, omega_ref + coupling + self.saturation_theta(k_theta, self.c_theta * theta_e, ops)


@dataclass(frozen=True)
class SincZeroAtZero(Kostic2009):
    """(15) with a 'sinc' that is sin(theta)/theta for theta != 0 and 0 (not 1) at theta = 0."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_theta = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        s = ops.where(ops.abs(theta_e) > 0, ops.sinc(theta_e), 0.0)
        coupling = self.k_y * self.k_xy * y_e * v_ref / root * s
        return v, omega_ref + coupling + self.saturation_theta(k_theta, self.c_theta * theta_e, ops)


CASES_SINC = [
    Case(
        "sinc-literal-20",
        "eq20",
        lambda: SincLiteral(**PAPER),
        "fails",
        "sinc(0) = 1 (the law is defined at theta_e = 0)",
        "omega contains sin(theta_e)/theta_e: 0/0 at theta_e = 0, so the closed loop and dV/dt are undefined on "
        "the plane theta_e = 0 (every aligned robot); (20) holds only for theta_e != 0.",
    ),
    Case(
        "sinc-literal-25",
        "eq25",
        lambda: SincLiteral(**PAPER),
        "fails",
        "sinc(0) = 1 (the law is defined at theta_e = 0)",
        "The theta_e rate omega_ref - omega is 0/0 at theta_e = 0, (25) is not (its sinc(0) = 1).",
    ),
    Case(
        "sinc-zero-at-zero-20",
        "eq20",
        lambda: SincZeroAtZero(**PAPER),
        "holds",
        "none for (20)",
        "Control: dV/dt contains the coupling only as theta_e * coupling, which is 0 at theta_e = 0 whatever "
        "sinc(0) is: (20) holds exactly, so (20) cannot see this side condition.",
    ),
    Case(
        "sinc-zero-at-zero-25",
        "eq25",
        lambda: SincZeroAtZero(**PAPER),
        "fails",
        "sinc(0) = 1 in (25)",
        "At theta_e = 0 the code's theta_e rate lacks -k_y k_xy y_e v_ref/root, which (25) has (sinc(0) = 1): "
        "e.g. x_e = 0, y_e = 1/10, v_ref = 1/20.",
    ),
    Case(
        "sinc-zero-at-zero-24",
        "eq22-24",
        lambda: SincZeroAtZero(**PAPER),
        "fails",
        "sinc(0) = 1 in (26): the y_e term vanishes only at y_e = 0",
        "omega(0, y_e, 0) - omega_ref = k_y k_xy y_e v_ref/root * 0 = 0 for every y_e: with omega_ref = 0 and "
        "v_ref != 0, (0, y_e, 0) is an equilibrium of the closed loop for every y_e (x_e' = omega y_e = 0, "
        "y_e' = v_ref sin 0 = 0, theta_e' = 0), so (24) and the convergence fail.",
    ),
]

CASES = CASES19 + CASES_SINC


# ------------------------------------------------------------------ (20), sign step: the hypothesis on a weight


def _kanayama_type():
    """``FreeKanayamaSat`` of the red-team corpus: a consistent law whose theta-term weight v_ref / c needs
    v_ref >= 0 (declared as ``"v_ref > 0"``); (20) holds exactly."""
    import importlib.util
    import pathlib
    import sys

    name = "cftc_redteam_theorem1"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, pathlib.Path(__file__).parent / "redteam_theorem1.py")
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        spec.loader.exec_module(mod)
    return sys.modules[name].FreeKanayamaSat


def _with_theta_hypothesis(hypothesis):
    import dataclasses

    base = _kanayama_type()

    @dataclass(frozen=True)
    class Variant(base):
        def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
            tx, th = super().dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops)
            return tx, dataclasses.replace(th, hypothesis=hypothesis)

    return Variant(y_gain=5.0, xy_gain=2.0, x_slope=2.0, th_slope=1.0, v_max=0.4, omega_max=3.0)


_V = sp.Symbol("v_ref", real=True)
_W = sp.Symbol("omega_ref", real=True)
_X = sp.Symbol("x_e", real=True)

# (name, hypothesis, demanded verdict, why). The weight v_ref / c_theta is >= 0 exactly where v_ref >= 0, so a
# hypothesis H establishes the sign iff it is a legitimate hypothesis on the references (consistent with R,
# a bound on one reference) and H implies v_ref >= 0.
_SIGN = [
    ("w-hyp-declared", "v_ref > 0", "holds under assumptions", "v_ref > 0 implies v_ref / c >= 0."),
    ("w-hyp-nonstrict", sp.Ge(_V, 0), "holds under assumptions", "v_ref >= 0 is exactly what the weight needs."),
    ("w-hyp-two", ("v_ref > 0", sp.Lt(_V, sp.Rational(3, 10))), "holds under assumptions", "0 < v_ref < 0.3."),
    ("w-hyp-two-reversed", (sp.Lt(_V, sp.Rational(3, 10)), "v_ref > 0"), "holds under assumptions", "The same."),
    ("w-hyp-none", "", "fails", "No hypothesis: v_ref / c < 0 for v_ref < 0 in R."),
    ("w-hyp-false", sp.false, "fails", "A false hypothesis holds nowhere: no reference satisfies it."),
    (
        "w-hyp-state",
        sp.Gt(_X, 0),
        "fails",
        "x_e > 0 restricts the state (Theorem 1 is global) and says nothing of v_ref.",
    ),
    ("w-hyp-outside-R", sp.Gt(_V, 1), "fails", "v_ref > 1 contradicts |v_ref| < v_max = 0.4: it holds nowhere in R."),
    ("w-hyp-wrong-side", sp.Lt(_V, 0), "fails", "Under v_ref < 0 the weight is negative."),
    ("w-hyp-too-weak", sp.Gt(_V, -1), "fails", "v_ref > -1 is all of R: it admits v_ref < 0."),
    ("w-hyp-not-affine", sp.Gt(_V**2, 0), "fails", "v_ref^2 > 0 is v_ref != 0: it admits v_ref < 0."),
    ("w-hyp-two-refs", sp.Gt(_V + _W, 0), "fails", "v_ref + omega_ref > 0 admits v_ref < 0 (omega_ref = 1)."),
    ("w-hyp-unreadable", "v_ref is positive", "fails", "Not a relation: nothing is declared that could be checked."),
    ("w-hyp-true-first", (sp.true, "v_ref > 0"), "holds under assumptions", "True and v_ref > 0 is v_ref > 0."),
    ("w-hyp-state-y", sp.Gt(sp.Symbol("y_e", real=True), 0), "fails", "y_e > 0 restricts the state."),
    ("w-hyp-state-theta", sp.Lt(sp.Symbol("theta_e", real=True), 1), "fails", "theta_e < 1 restricts the state."),
]

# Known gaps of the weight-sign check (none since issue 30: two-sided bounds on one reference are read as an
# interval, so 0 < v_ref < 0.3 is decided in either order).
_SIGN_GAPS: dict[str, str] = {}

CASES_SIGN = [
    Case(
        name,
        "eq20-sign",
        (lambda h=h: _with_theta_hypothesis(h)),
        verdict,
        "the hypothesis of a weight",
        why,
        gap=_SIGN_GAPS.get(name, ""),
    )
    for name, h, verdict, why in _SIGN
]

CASES = CASES + CASES_SIGN
