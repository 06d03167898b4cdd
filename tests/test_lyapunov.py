"""The identity and sign claims of :mod:`derivations.theorem1`: (20), its sign step, (25), (27), (22)-(24).

Each test compares a claim with an independent computation written here from the paper: the error dynamics
(4) with the law (15) substituted by hand, the closed forms of (20), (25), (27) and of the y_e term of (26),
and the value a wrong law's residual must take at the reported point. Fast (no whole Theorem 1 run), so
that a mutation run of the module can afford them (tools/mutation.sh).
"""

import dataclasses
import math

import pytest
import sympy as sp

from derivations import ASSUMED, FAILS, HOLDS, NUMERIC, SKIPPED, general_controller
from derivations.engine.claim import Claim
from derivations.engine.forms import SYM, exact_controller, is_identically_zero
from derivations.theorem1 import candidate, closed_loop, convergence, dissipation
from toolkit import Kostic2009
from toolkit.controllers.base import ConstantGain, DissipationTerm
from toolkit.controllers.hypotheses import tex
from toolkit.model.ops import NUMPY, SYMPY
from toolkit.model.shaping import Saturation

x, y, th = SYM.errors
v_r, w_r = SYM.refs
PAPER = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
R = sp.Rational
ROOT = sp.sqrt(1 + 400 * x**2 + 400 * y**2)  # sqrt(1 + (k_xy x_e)^2 + (k_xy y_e)^2) of (32)
K_X = R(0.1) - sp.Abs(v_r)  # k_x(t) of (32); v_max = 0.1 is the double it holds (issue 30: exact constants)
K_TH = 2 - sp.Abs(w_r) - 11 * sp.Abs(v_r)  # k_theta(t) of (32)
V32 = R(11, 20) * (sp.sqrt(1 + 400 * (x**2 + y**2)) - 1) + th**2 / 2  # (19) for (32)
V_LAW = v_r * sp.cos(th) + K_X * sp.tanh(20 * x)  # (15a) for (32)
W_LAW = w_r + 220 * y * v_r / ROOT * sp.sinc(th) + K_TH * sp.tanh(th / 2)  # (15b) for (32)


def zero(expr, at_zero=(th,)):
    return is_identically_zero(expr, at_zero=at_zero)[0]


def at(expr, point):
    """``expr`` at a reported counterexample point (its keys are the symbol names)."""
    subs = {s: sp.Rational(repr(point[s.name])) for s in expr.free_symbols}
    return float(sp.N(expr.subs(subs), 30))


def paper():
    return Kostic2009(**PAPER)


# ------------------------------------------------------------------ laws that break one identity


@dataclasses.dataclass(frozen=True)
class DoubleXFeedback(Kostic2009):
    """(15a) with 2 phi_x: the x_e rate is off by -phi_x(c_x x_e), at v_ref = 0 too; (15b) untouched."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        k_x, _ = self.gains(v_ref, omega_ref, ops)
        return v + self.saturation_x(k_x, self.c_x * x_e, ops), w


@dataclasses.dataclass(frozen=True)
class DoubleCoupling(Kostic2009):
    """(15b) with twice the coupling: the theta_e rate is off by -k_y k_xy y_e v_ref / root sinc(theta_e)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        return v, w + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)


@dataclasses.dataclass(frozen=True)
class ForgetsThetaTerm(Kostic2009):
    """The right law, a claimed dV/dt without the theta_e term: (20) misses -theta_e phi_theta(c_theta theta_e)."""

    def dissipation(self, *args, ops=NUMPY):
        return super().dissipation(*args, ops=ops)[:1]


class VOnly:
    """A subject with a Lyapunov function and nothing of (15)."""

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return x_e**2 + y_e**2 + theta_e**2


class Terms:
    """A subject of the sign step only: ``v_max``, ``omega_max`` and the claimed terms of dV/dt."""

    def __init__(self, *terms, v_max=0.1, omega_max=2):
        self.terms, self.v_max, self.omega_max = terms, v_max, omega_max

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        return self.terms


def term(label, weight=1, phi=sp.tanh, scale=None, hypothesis="", sector="tanh"):
    return DissipationTerm(
        weight=weight,
        z=th,
        phi=(lambda z: phi(z)) if scale is None else (lambda z: scale * phi(z)),
        label=label,
        sector=sector,
        scale=scale,
        hypothesis=hypothesis,
    )


# ------------------------------------------------------------------ (4) under the law


def test_closed_loop_rates_are_the_law_in_the_error_dynamics_4():
    (v, w), (dx, dy, dth) = closed_loop.closed_loop_rates(exact_controller(paper()))
    assert zero(v - V_LAW) and zero(w - W_LAW)
    # (4): d e_xy/dt = -omega S e_xy + (v_ref cos theta_e - v, v_ref sin theta_e), theta_e' = omega_ref - omega
    assert zero(dx - (W_LAW * y + v_r * sp.cos(th) - V_LAW))
    assert zero(dy - (-W_LAW * x + v_r * sp.sin(th)))
    assert zero(dth - (w_r - W_LAW))
    assert (dx.free_symbols | dy.free_symbols | dth.free_symbols) == {x, y, th, v_r, w_r}


# ------------------------------------------------------------------ (20): the identity


def test_claim_20_for_32_is_the_closed_form_dissipation_and_proved():
    c = dissipation.claim_dissipation(paper(), "p")
    assert (c.id, c.equation, c.subject, c.verdict) == ("p/eq20", "(20)", "p", HOLDS)
    assert c.residual is None and c.counterexample is None and c.seconds > 0
    # (20): dV/dt = -k_y k_xy x_e phi_x(c_x x_e) / root - theta_e phi_theta(c_theta theta_e)
    closed = -220 * x * K_X * sp.tanh(20 * x) / ROOT - th * K_TH * sp.tanh(th / 2)
    assert c.formula.lhs == sp.Symbol("dV/dt") and zero(c.formula.rhs - closed)
    # and the same from grad V . (4) computed here
    rates = (W_LAW * y + v_r * sp.cos(th) - V_LAW, -W_LAW * x + v_r * sp.sin(th), w_r - W_LAW)
    dV = sum(sp.diff(V32, e) * r for e, r in zip((x, y, th), rates))
    assert zero(dV - closed)
    assert "reduces to 0" in c.note and "dV/dt - claim" in c.note
    assert "\\dot V" in c.statement and "\\phi_{k_x,c_x}(c_x x_e)" in c.statement
    assert "\\theta_e \\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e)" in c.statement
    assert c.hypotheses[0] == r"\text{property (5)}" and "dV/dt" in c.title and "claimed dissipation" in c.title


@pytest.mark.slow
def test_claim_20_refutes_a_missing_term_with_its_value_at_the_point():
    c = dissipation.claim_dissipation(ForgetsThetaTerm(**PAPER), "f")
    assert c.verdict == FAILS and c.residual is not None and c.residual != 0
    p = c.counterexample
    # the residual dV/dt - claim is exactly the forgotten term -theta_e k_theta tanh(theta_e / 2)
    assert p["value"] == pytest.approx(at(-th * K_TH * sp.tanh(th / 2), p), rel=1e-9, abs=1e-12)
    assert p["value"] != 0
    assert c.note == (
        "The residual dV/dt - claim is nonzero at the counterexample point (50 digits): "
        "the control law and the proof disagree."
    )


def test_claim_20_of_a_wrong_law_is_refuted_where_its_extra_term_is_not_zero():
    c = dissipation.claim_dissipation(DoubleXFeedback(**PAPER), "dx")
    assert c.verdict == FAILS
    # dV/dt gains dV/dx_e * (-phi_x): -11/20 * 400 x_e / root * k_x tanh(20 x_e)
    extra = -220 * x / ROOT * K_X * sp.tanh(20 * x)
    assert c.counterexample["value"] == pytest.approx(at(extra, c.counterexample), rel=1e-9)


# ------------------------------------------------------------------ the note of an identity claim


def test_the_identity_note_says_how_the_residual_was_decided():
    proved = closed_loop.identity_note("proved", "RES", "WRONG")
    refuted = closed_loop.identity_note("refuted", "RES", "WRONG")
    numeric = closed_loop.identity_note("numeric", "RES", "WRONG")
    assert "the residual RES reduces to 0 in a canonical form" in proved and "WRONG" not in proved
    assert "sinc(t) = sin(t)/t with t = 0 apart" in proved and "roots as symbols" in proved
    assert refuted == "The residual RES is nonzero at the counterexample point (50 digits): WRONG."
    assert "could not reduce the residual RES to 0" in numeric and "WRONG" not in numeric
    assert numeric.endswith("vanishes (50 digits) at every sampled point: checked numerically, not proved.")
    assert closed_loop.IDENTITY == {"proved": HOLDS, "refuted": FAILS, "numeric": NUMERIC}


# ------------------------------------------------------------------ (25)


def test_claim_25_for_32_is_proved_and_depends_on_omega_ref_through_k_theta():
    c = dissipation.claim_theta_equation(paper(), "p")
    assert (c.id, c.equation, c.subject) == ("p/eq25", "(25)", "p")
    assert c.verdict == ASSUMED and c.residual is None and c.counterexample is None and c.seconds > 0
    # (25): theta_e' = -phi_theta(c_theta theta_e) - k_y k_xy y_e v_ref / root * sinc(theta_e)
    assert c.formula.lhs == sp.Symbol("dtheta_e/dt")
    assert zero(c.formula.rhs - (-K_TH * sp.tanh(th / 2) - 220 * y * v_r / ROOT * sp.sinc(th)))
    assert sp.diff(c.formula.rhs, w_r) != 0  # through |omega_ref| in k_theta(t)
    assert c.numbers == {"depends_on_omega_ref": True, "constant_k_theta": False}
    (h,) = c.hypotheses
    assert "constant" in h and "uniformly continuous" in h
    assert "It depends on omega_ref through the scheduled k_theta(t)" in c.note and "reduces to 0" in c.note
    assert "piecewise, between the knots" in c.note and "holds for a constant k_theta only" in c.note
    assert "\\dot\\theta_e = -\\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e)" in c.statement
    assert "\\frac{\\sin\\theta_e}{\\theta_e}" in c.statement and "(25)" in c.title


def test_claim_25_with_constant_gains_does_not_depend_on_omega_ref():
    c = dissipation.claim_theta_equation(general_controller(), "g")
    assert c.verdict == HOLDS and c.hypotheses == ()
    assert c.numbers == {"depends_on_omega_ref": False, "constant_k_theta": True}
    assert sp.diff(c.formula.rhs, w_r) == 0
    assert "It does not depend on omega_ref, so case 1 needs no uniform continuity" in c.note


def test_claim_25_with_only_k_theta_constant_is_independent_of_omega_ref():
    law = Kostic2009(**PAPER, k_theta=ConstantGain(1.0))
    c = dissipation.claim_theta_equation(law, "kt")
    assert c.verdict == HOLDS and c.numbers == {"depends_on_omega_ref": False, "constant_k_theta": True}


def test_claim_25_refutes_a_doubled_coupling_with_its_value():
    c = dissipation.claim_theta_equation(DoubleCoupling(**PAPER), "dc")
    assert c.verdict == FAILS and c.residual is not None
    p = c.counterexample
    extra = -220 * y * v_r / ROOT * sp.sinc(th)  # the rate minus (25)
    assert p["value"] == pytest.approx(at(extra, p), rel=1e-9) and p["value"] != 0
    assert c.note.startswith(
        "The residual the theta_e rate - (25) is nonzero at the counterexample point (50 digits): "
        "the code's theta_e equation is not (25). It depends on omega_ref"
    )


@pytest.mark.parametrize(
    "claim, cid, eq",
    [
        (dissipation.claim_theta_equation, "eq25", "(25)"),
        (convergence.claim_x_equation, "eq27", "(27)"),
        (convergence.claim_limit_facts, "eq22-24", "(22)-(24)"),
    ],
)
def test_the_claims_on_form_15_do_not_apply_to_another_law(claim, cid, eq):
    c = claim(VOnly(), "v")
    assert (c.id, c.equation, c.verdict) == (f"v/{cid}", eq, SKIPPED)
    assert "not of the form (15)" in c.note and "gains" in c.note
    assert "lyapunov" not in c.note  # the members this law lacks, not those it has


# ------------------------------------------------------------------ (27)


def test_claim_27_for_32_is_proved():
    c = convergence.claim_x_equation(paper(), "p")
    assert (c.id, c.equation, c.subject, c.verdict) == ("p/eq27", "(27)", "p", HOLDS)
    assert c.residual is None and c.counterexample is None and c.seconds > 0
    # (27): at v_ref = 0, x_e' = -phi_x(c_x x_e) + y_e (omega_ref + phi_theta(c_theta theta_e)), k_x = v_max,
    # k_theta = omega_max - |omega_ref|
    k_th0 = 2 - sp.Abs(w_r)
    closed = -R(0.1) * sp.tanh(20 * x) + y * (w_r + k_th0 * sp.tanh(th / 2))
    assert c.formula.lhs == sp.Symbol("dx_e/dt") and zero(c.formula.rhs - closed)
    assert v_r not in c.formula.rhs.free_symbols
    assert "y_e omega_ref -> 0" in c.note and "uniformly continuous and bounded away from 0" in c.note
    assert "v_{\\mathrm{ref}}=0" in c.statement and "\\phi_{k_x,c_x}(c_x x_e)" in c.statement
    assert "\\omega_{\\mathrm{ref}} + \\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e)" in c.statement
    assert "(27)" in c.title and "v_ref -> 0" in c.title


def test_claim_27_with_constant_gains_is_proved():
    c = convergence.claim_x_equation(general_controller(), "g")
    k_x, k_th = sp.symbols("k_x k_theta", positive=True)
    c_x, c_th = sp.symbols("c_x c_theta", positive=True)
    assert c.verdict == HOLDS
    assert zero(c.formula.rhs - (-k_x * sp.tanh(c_x * x) + y * (w_r + k_th * sp.tanh(c_th * th))))


def test_claim_27_refutes_a_law_whose_x_rate_at_v_ref_0_is_not_27():
    c = convergence.claim_x_equation(DoubleXFeedback(**PAPER), "dx")
    assert c.verdict == FAILS and c.residual is not None
    p = c.counterexample
    assert "v_ref" not in p  # v_ref = 0 was substituted: the residual does not have it
    assert p["value"] == pytest.approx(at(-R(1, 10) * sp.tanh(20 * x), p), rel=1e-9) and p["value"] != 0


# ------------------------------------------------------------------ (22)-(24)


def test_the_limit_facts_of_32_hold_under_the_uniform_positivity_of_the_schedules():
    c = convergence.claim_limit_facts(paper(), "p")
    assert (c.id, c.equation, c.subject, c.verdict) == ("p/eq22-24", "(22)-(24)", "p", ASSUMED)
    assert c.numbers == {"zero_sets": {"x_e": "{0}", "theta_e": "{0}", "y_e (26)": "{0}"}, "constant_gains": False}
    assert c.counterexample is None and c.seconds > 0
    # the y_e term of (26): omega(0, y_e, 0) - omega_ref = k_y k_xy y_e v_ref / sqrt(1 + (k_xy y_e)^2), v_ref > 0
    v = sp.Symbol("v_ref", positive=True)
    assert c.formula.lhs == sp.Symbol("omega*(0, y_e, 0) - omega_ref")
    assert sp.simplify(c.formula.rhs - 220 * y * v / sp.sqrt(1 + 400 * y**2)) == 0
    assert len(c.hypotheses) == 2 and "v_{\\mathrm{ref}} \\ne 0" in c.hypotheses[0]
    assert "\\inf_t k_x(t) > 0" in c.hypotheses[1] and "\\inf_t k_\\theta(t) > 0" in c.hypotheses[1]
    assert "that is a hypothesis on the references" in c.note and "min k_x, min k_theta > 0" in c.note
    assert "Barbalat's lemma gives (22)" in c.note and "they are constants (18a)" not in c.note
    assert "In case 2, Lemma 1 on (27)" in c.note and "with (17), (23) and v_ref != 0" in c.note
    assert "x_e\\phi_{k_x,c_x}(c_x x_e) = 0 \\Leftrightarrow x_e = 0" in c.statement
    assert "\\Leftrightarrow y_e = 0" in c.statement and "(23)" in c.title


def test_the_limit_facts_with_constant_gains_hold_without_the_uniform_positivity_hypothesis():
    c = convergence.claim_limit_facts(general_controller(), "g")
    assert c.verdict == HOLDS and c.numbers["constant_gains"] is True
    assert c.hypotheses == (r"v_{\mathrm{ref}} \ne 0 \text{ (case 1, for (26))}",)
    assert "they are constants (18a)." in c.note and "hypothesis on the references" not in c.note


@pytest.mark.parametrize("which", ["k_x", "k_theta"])
def test_one_scheduled_gain_is_enough_to_need_the_hypothesis(which):
    law = Kostic2009(**PAPER, **{which: ConstantGain(R(1, 20) if which == "k_x" else 1)})
    c = convergence.claim_limit_facts(law, "one")
    assert c.verdict == ASSUMED and c.numbers["constant_gains"] is False and len(c.hypotheses) == 2


SIN = Saturation("sin", lambda z, ops: ops.sin(z))  # z sin z = 0 at every z = k pi: not a sector


@pytest.mark.parametrize("field, key", [("saturation_x", "x_e"), ("saturation_theta", "theta_e")])
def test_the_limit_facts_refuse_a_dissipation_term_with_more_zeros(field, key):
    c = convergence.claim_limit_facts(Kostic2009(**PAPER, **{field: SIN}), "sin")
    assert c.verdict == FAILS
    zeros = c.counterexample
    assert zeros == c.numbers["zero_sets"] and zeros[key] != "{0}"
    # x_e sin(20 x_e) = 0 at x_e = pi/20; theta_e sin(theta_e / 2) = 0 at theta_e = 2 pi
    var = x if key == "x_e" else th
    other = sp.pi / 20 if key == "x_e" else 2 * sp.pi
    prod = var * sp.sin((20 if key == "x_e" else R(1, 2)) * var)
    assert prod.subs(var, other) == 0
    assert all(v == "{0}" for k, v in zeros.items() if k != key)  # the other zero sets are still {0}


# ------------------------------------------------------------------ (20), sign step


def test_the_sign_step_of_32_lists_exactly_the_k_theta_hypothesis():
    c = dissipation.claim_dissipation_sign(paper(), "p")
    assert (c.id, c.equation, c.subject, c.verdict) == ("p/eq20-sign", "(20), (9)", "p", ASSUMED)
    # k_x = v_max - |v_ref| > 0 on all of R (proved, not listed); k_theta = 2 - |omega_ref| - 11 |v_ref| is not
    assert c.hypotheses == (tex(sp.StrictGreaterThan(K_TH, 0)),)
    assert c.counterexample is None and c.seconds > 0
    assert c.formula == sp.Tuple(220 / (20 * ROOT), 2)  # the weights k_y k_xy / (c_x root), 1 / c_theta
    assert "\\sigma \\in \\mathcal{S}" in c.statement and "r > 0" in c.statement and "<= 0" in c.title


def test_the_sign_step_with_positive_constant_gains_holds_without_hypotheses():
    c = dissipation.claim_dissipation_sign(general_controller(), "g")
    assert c.verdict == HOLDS and c.hypotheses == () and c.counterexample is None


def _member(verdict, names=None):
    def members(sigma, w, name):
        if names is not None:
            names.append((name, sp.simplify(sigma - sp.tanh(w)) == 0))
        return Claim(id="S/x", equation="(9)", title="", statement="", verdict=verdict)

    return members


def test_the_sign_step_asks_membership_of_each_unit_shape_by_its_family_name():
    names = []
    c = dissipation.claim_dissipation_sign(general_controller(), "g", members=_member(HOLDS, names))
    assert c.verdict == HOLDS
    assert names == [("tanh", True), ("tanh", True)]  # sigma = phi / r = tanh, for both terms


@pytest.mark.parametrize("verdict", [NUMERIC, FAILS])
def test_the_sign_step_is_no_stronger_than_the_membership_of_its_shapes(verdict):
    c = dissipation.claim_dissipation_sign(general_controller(), "g", members=_member(verdict))
    assert c.verdict == verdict
    if verdict == FAILS:
        assert c.counterexample == {
            "failed": [
                "x_e term of (20): its unit shape tanh(z) is not in S",
                "theta_e term of (20): its unit shape tanh(z) is not in S",
            ]
        }


def test_a_unit_shape_outside_S_fails_the_sign_step_with_its_expression():
    cubic = Saturation("cubic", lambda z, ops: z - z**3 / 3)  # z sigma(z) < 0 for |z| > sqrt 3
    c = dissipation.claim_dissipation_sign(Kostic2009(**PAPER, saturation_theta=cubic), "cubic")
    assert c.verdict == FAILS
    (failed,) = c.counterexample["failed"]
    label, shape = failed.split(": its unit shape ")
    assert label == "theta_e term of (20)" and shape.endswith(" is not in S")
    z = sp.Symbol("z")
    assert sp.expand(sp.sympify(shape[: -len(" is not in S")]) - (z - z**3 / 3)) == 0


def test_a_negative_weight_fails_whatever_the_hypothesis():
    c = dissipation.claim_dissipation_sign(Terms(term("neg", weight=-2, hypothesis="v_ref > 0")), "n")
    assert c.verdict == FAILS
    assert c.counterexample == {"failed": ["neg: weight < 0 (SymPy's sign analysis), whatever the hypothesis"]}
    assert c.formula == sp.Tuple(-2)


@pytest.mark.parametrize("weight", [-(1 + v_r**2), (v_r - 1) * (v_r + 1) - v_r**2])
def test_a_weight_negative_on_all_of_R_is_refused(weight):
    # -(1 + v_ref^2) < 0 by SymPy's assumptions; (v_ref - 1)(v_ref + 1) - v_ref^2 = -1 only once expanded
    c = dissipation.claim_dissipation_sign(Terms(term("neg", weight=weight, hypothesis="v_ref > 0")), "n")
    assert c.counterexample == {"failed": ["neg: weight < 0 (SymPy's sign analysis), whatever the hypothesis"]}


def test_a_saturation_level_negative_on_all_of_R_fails_the_sign_step():
    level = -(1 + v_r**2)  # r < 0 for every reference
    c = dissipation.claim_dissipation_sign(Terms(term("lvl", scale=level)), "l")
    assert c.verdict == FAILS
    assert c.counterexample == {"failed": ["lvl: its saturation level r is <= 0 for every reference in R"]}


def test_a_saturation_level_positive_on_part_of_R_is_listed_once_as_a_hypothesis():
    level = R(1, 20) - v_r  # > 0 for v_ref < 1/20 only: a hypothesis, shared by the two terms
    c = dissipation.claim_dissipation_sign(Terms(term("a", scale=level), term("b", scale=level)), "l")
    assert c.verdict == ASSUMED and c.hypotheses == (tex(sp.StrictGreaterThan(level, 0)),)


def test_a_saturation_level_positive_on_all_of_R_needs_no_hypothesis():
    c = dissipation.claim_dissipation_sign(Terms(term("a", scale=R(1, 5) - v_r)), "l")  # > 1/10 on R
    assert c.verdict == HOLDS and c.hypotheses == ()


def test_a_term_without_a_scale_has_the_unit_level():
    seen = []

    def members(sigma, w, name):
        seen.append(sigma.subs(w, 1))
        return Claim(id="S/x", equation="(9)", title="", statement="", verdict=HOLDS)

    c = dissipation.claim_dissipation_sign(Terms(term("u", phi=lambda z: 3 * sp.tanh(z))), "u", members=members)
    assert c.verdict == HOLDS and seen == [3 * sp.tanh(1)]  # sigma = phi / 1, not phi / something else


def test_a_square_term_needs_no_membership():
    def members(*args, **kwargs):
        raise AssertionError("z phi(z) = z^2 >= 0: no S-membership to decide")

    c = dissipation.claim_dissipation_sign(Terms(term("sq", phi=lambda z: z, sector="square")), "sq", members=members)
    assert c.verdict == HOLDS and c.hypotheses == ()


def test_a_square_term_with_a_negative_weight_still_fails():
    c = dissipation.claim_dissipation_sign(Terms(term("sq", weight=-1, phi=lambda z: z)), "sq")
    assert c.counterexample == {"failed": ["sq: weight < 0 (SymPy's sign analysis), whatever the hypothesis"]}


def test_a_failed_weight_keeps_its_reason_before_the_sector_reason():
    cubic = lambda z: z - z**3 / 3  # noqa: E731
    c = dissipation.claim_dissipation_sign(Terms(term("both", weight=-1, phi=cubic)), "b")
    (failed,) = c.counterexample["failed"]
    assert failed == "both: weight < 0 (SymPy's sign analysis), whatever the hypothesis"


# ------------------------------------------------------------------ schedules written with the backend's functions


@dataclasses.dataclass(frozen=True)
class SqrtSchedule(Kostic2009):
    """(32) with |r| written sqrt(r^2): the same law (SymPy writes sqrt(v_ref^2) = |v_ref|), but its schedule
    needs the backend it is given: NumPy's sqrt cannot take a SymPy expression."""

    def gains(self, v_ref, omega_ref, ops=NUMPY):
        av, aw = ops.sqrt(v_ref**2), ops.sqrt(omega_ref**2)
        return self.v_max - av, self.omega_max - aw - self.k_y * av


@pytest.mark.parametrize(
    "claim, verdict",
    [
        (dissipation.claim_theta_equation, ASSUMED),
        (convergence.claim_x_equation, HOLDS),
        (convergence.claim_limit_facts, ASSUMED),
        (dissipation.claim_dissipation, HOLDS),
    ],
)
def test_the_schedule_is_evaluated_with_the_sympy_backend(claim, verdict):
    assert exact_controller(SqrtSchedule(**PAPER)).gains(v_r, w_r, ops=SYMPY) == (K_X, K_TH)
    assert claim(SqrtSchedule(**PAPER), "sqrt").verdict == verdict  # as for (32) itself


def _scheduled(k_x, k_theta):
    """(15) with the schedules ``k_x(v_ref, omega_ref)``, ``k_theta(v_ref, omega_ref)`` (SymPy only)."""

    @dataclasses.dataclass(frozen=True)
    class Law(Kostic2009):
        def gains(self, v_ref, omega_ref, ops=NUMPY):
            return k_x(v_ref, omega_ref) + 0 * v_ref, k_theta(v_ref, omega_ref) + 0 * omega_ref

    return Law(**PAPER)


@pytest.mark.parametrize(
    "k_x, k_theta, constant",
    [
        (lambda v, w: R(1, 20), lambda v, w: 1, True),
        (lambda v, w: R(1, 20) - sp.Abs(w) / 100, lambda v, w: 1, False),  # k_x(omega_ref) only
        (lambda v, w: R(1, 10) - sp.Abs(v), lambda v, w: 1, False),  # k_x(v_ref) only
        (lambda v, w: R(1, 20), lambda v, w: 1 - 5 * sp.Abs(v), False),  # k_theta(v_ref) only
        (lambda v, w: R(1, 20), lambda v, w: 2 - sp.Abs(w), False),  # k_theta(omega_ref) only
    ],
    ids=["constant", "k_x(omega_ref)", "k_x(v_ref)", "k_theta(v_ref)", "k_theta(omega_ref)"],
)
def test_a_level_that_varies_with_either_reference_needs_the_uniform_positivity_hypothesis(k_x, k_theta, constant):
    # (23) needs inf_t k_x(t) > 0 and inf_t k_theta(t) > 0: automatic for constants, a hypothesis as soon as a
    # level varies with a reference, whichever one
    c = convergence.claim_limit_facts(_scheduled(k_x, k_theta), "s")
    assert c.numbers["constant_gains"] is constant
    assert c.verdict == (HOLDS if constant else ASSUMED) and len(c.hypotheses) == (1 if constant else 2)


def test_an_undecided_zero_set_is_not_a_proof(monkeypatch):
    def cannot(*args, **kwargs):
        raise NotImplementedError("solveset gives up")

    monkeypatch.setattr(sp, "solveset", cannot)
    c = convergence.claim_limit_facts(paper(), "u")
    assert c.verdict == NUMERIC  # issue 30: an undecided zero set is not a refutation (no counterexample)
    assert c.counterexample is None  # nothing refuted: the zero sets SymPy could not solve are undecided


# ------------------------------------------------------------------ the report text of each claim
# The title, statement (the paper's equation in LaTeX), hypotheses and note are what the report prints as the
# proof: pinned here as reviewed text (against the paper's (20), (25), (27), (21)-(24)), so that a change to
# the proof's wording is deliberate. "paper" is (32) (scheduled gains), "general" (15) with constant gains.

TEXT = {
    ("eq20", "paper"): dict(
        title=("dV/dt along the closed loop equals the claimed dissipation, exactly"),
        statement=(
            "\\dot V = \\nabla V \\cdot f_{(4)}(e, v^*, \\omega^*) = -\\frac{k_y k_{xy} x_e \\phi_{k_x,c_x}(c_x "
            "x_e)}{\\sqrt{1 + (k_{xy}x_e)^2 + (k_{xy}y_e)^2}} - \\theta_e "
            "\\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e)"
        ),
        hypotheses=("\\text{property (5)}", "\\frac{\\sin\\theta_e}{\\theta_e}\\big|_{\\theta_e=0} = 1"),
        note=(
            "Exact: the residual dV/dt - claim reduces to 0 in a canonical form (roots as symbols modulo R^2 = "
            "A, sinc(t) = sin(t)/t with t = 0 apart, one angle per variable, branches of where apart)."
        ),
    ),
    ("eq20", "general"): dict(
        title=("dV/dt along the closed loop equals the claimed dissipation, exactly"),
        statement=(
            "\\dot V = \\nabla V \\cdot f_{(4)}(e, v^*, \\omega^*) = -\\frac{k_y k_{xy} x_e \\phi_{k_x,c_x}(c_x "
            "x_e)}{\\sqrt{1 + (k_{xy}x_e)^2 + (k_{xy}y_e)^2}} - \\theta_e "
            "\\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e)"
        ),
        hypotheses=("\\text{property (5)}", "\\frac{\\sin\\theta_e}{\\theta_e}\\big|_{\\theta_e=0} = 1"),
        note=(
            "Exact: the residual dV/dt - claim reduces to 0 in a canonical form (roots as symbols modulo R^2 = "
            "A, sinc(t) = sin(t)/t with t = 0 apart, one angle per variable, branches of where apart)."
        ),
    ),
    ("eq20-sign", "paper"): dict(
        title=("Each term of dV/dt is <= 0: a nonnegative weight times z phi(z) of a function in S"),
        statement=(
            "-w\\, z\\, \\phi(z) \\le 0 \\text{ for } w \\ge 0,\\ \\phi = r\\sigma,\\ \\sigma \\in "
            "\\mathcal{S},\\ r > 0"
        ),
        hypotheses=("- \\left|{\\omega_{\\mathrm{ref}}}\\right| - 11 \\left|{v_{\\mathrm{ref}}}\\right| + 2 > 0",),
        note=(
            "Weights decided by SymPy's assumptions (a declared hypothesis must be a relation, consistent with "
            "R, and is proved from R or listed); sector terms by the S-membership of each unit shape's "
            "expression; the saturation levels k_x, k_theta positive on R or, where a schedule is positive only "
            "on part of R, by the hypothesis on the references that the pre-run and online checks enforce."
        ),
    ),
    ("eq20-sign", "general"): dict(
        title=("Each term of dV/dt is <= 0: a nonnegative weight times z phi(z) of a function in S"),
        statement=(
            "-w\\, z\\, \\phi(z) \\le 0 \\text{ for } w \\ge 0,\\ \\phi = r\\sigma,\\ \\sigma \\in "
            "\\mathcal{S},\\ r > 0"
        ),
        hypotheses=(),
        note=(
            "Weights decided by SymPy's assumptions (a declared hypothesis must be a relation, consistent with "
            "R, and is proved from R or listed); sector terms by the S-membership of each unit shape's "
            "expression; the saturation levels k_x, k_theta positive on R or, where a schedule is positive only "
            "on part of R, by the hypothesis on the references that the pre-run and online checks enforce."
        ),
    ),
    ("eq25", "paper"): dict(
        title=("The closed-loop theta_e equation (25), derived from the code"),
        statement=(
            "\\dot\\theta_e = -\\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e) - \\frac{k_y k_{xy} y_e "
            "v_{\\mathrm{ref}}}{\\sqrt{1+(k_{xy}x_e)^2+(k_{xy}y_e)^2}}\\frac{\\sin\\theta_e}{\\theta_e}"
        ),
        hypotheses=("k_\\theta \\text{ constant, or } \\omega_{\\mathrm{ref}} \\text{ uniformly continuous}",),
        note=(
            "Exact: the residual the theta_e rate - (25) reduces to 0 in a canonical form (roots as symbols "
            "modulo R^2 = A, sinc(t) = sin(t)/t with t = 0 apart, one angle per variable, branches of where "
            "apart). It depends on omega_ref through the scheduled k_theta(t) = omega_max - |omega_ref| - "
            "k_y|v_ref|: the paper's remark that (25) does not depend on omega_ref holds for a constant k_theta "
            "only. With this schedule a jump of omega_ref (a line/arc knot) makes k_theta(t), hence phi_theta, "
            "jump, so the uniform continuity used by Lemma 1 and Barbalat's lemma holds piecewise, between the "
            "knots."
        ),
    ),
    ("eq25", "general"): dict(
        title=("The closed-loop theta_e equation (25), derived from the code"),
        statement=(
            "\\dot\\theta_e = -\\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e) - \\frac{k_y k_{xy} y_e "
            "v_{\\mathrm{ref}}}{\\sqrt{1+(k_{xy}x_e)^2+(k_{xy}y_e)^2}}\\frac{\\sin\\theta_e}{\\theta_e}"
        ),
        hypotheses=(),
        note=(
            "Exact: the residual the theta_e rate - (25) reduces to 0 in a canonical form (roots as symbols "
            "modulo R^2 = A, sinc(t) = sin(t)/t with t = 0 apart, one angle per variable, branches of where "
            "apart). It does not depend on omega_ref, so case 1 needs no uniform continuity of omega_ref."
        ),
    ),
    ("eq27", "paper"): dict(
        title=("With v_ref -> 0 the x_e equation is (27), derived from the code"),
        statement=(
            "\\dot x_e\\big|_{v_{\\mathrm{ref}}=0} = -\\phi_{k_x,c_x}(c_x x_e) + "
            "y_e\\big(\\omega_{\\mathrm{ref}} + \\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e)\\big)"
        ),
        hypotheses=(),
        note=(
            "Lemma 1 applied to (27) with (23) gives y_e omega_ref -> 0; this needs omega_ref uniformly "
            "continuous and bounded away from 0 (case 2, as the pre-run check classifies it)."
        ),
    ),
    ("eq27", "general"): dict(
        title=("With v_ref -> 0 the x_e equation is (27), derived from the code"),
        statement=(
            "\\dot x_e\\big|_{v_{\\mathrm{ref}}=0} = -\\phi_{k_x,c_x}(c_x x_e) + "
            "y_e\\big(\\omega_{\\mathrm{ref}} + \\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e)\\big)"
        ),
        hypotheses=(),
        note=(
            "Lemma 1 applied to (27) with (23) gives y_e omega_ref -> 0; this needs omega_ref uniformly "
            "continuous and bounded away from 0 (case 2, as the pre-run check classifies it)."
        ),
    ),
    ("eq22-24", "paper"): dict(
        title=("The zero sets used by the limit arguments (from the code), and (23)'s uniformly positive levels"),
        statement=(
            "x_e\\phi_{k_x,c_x}(c_x x_e) = 0 \\Leftrightarrow x_e = 0;\\quad "
            "\\theta_e\\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e) = 0 \\Leftrightarrow \\theta_e = 0;\\quad "
            "\\omega^*|_{x_e=\\theta_e=0} - \\omega_{\\mathrm{ref}} = 0,\\ v_{\\mathrm{ref}} \\ne 0 "
            "\\Leftrightarrow y_e = 0"
        ),
        hypotheses=(
            "v_{\\mathrm{ref}} \\ne 0 \\text{ (case 1, for (26))}",
            "\\inf_t k_x(t) > 0,\\ \\inf_t k_\\theta(t) > 0 \\text{ (for (23))}",
        ),
        note=(
            "The limit steps themselves are analysis, stated here in words. (21): V is nonincreasing and "
            "bounded below, so the integral of -dV/dt is finite and x_e phi_x, theta_e phi_theta are in L1. "
            "Barbalat's lemma gives (22) where they are uniformly continuous (between the knots of the "
            "references if k_theta(t) is scheduled on omega_ref). (23) follows from the x_e and theta_e zero "
            "sets only if the levels k_x(t), k_theta(t) stay above a positive constant: with these schedules "
            "that is a hypothesis on the references (|v_ref| and |omega_ref| + k_y|v_ref| bounded away from "
            "their limits), checked by the pre-run check as min k_x, min k_theta > 0. In case 1, Lemma 1 on "
            "(25) gives (26); with (17), (23) and v_ref != 0 the y_e zero set gives (24). In case 2, Lemma 1 on "
            "(27) gives y_e omega_ref -> 0, and omega_ref bounded away from 0 gives (24)."
        ),
    ),
    ("eq22-24", "general"): dict(
        title=("The zero sets used by the limit arguments (from the code), and (23)'s uniformly positive levels"),
        statement=(
            "x_e\\phi_{k_x,c_x}(c_x x_e) = 0 \\Leftrightarrow x_e = 0;\\quad "
            "\\theta_e\\phi_{k_\\theta,c_\\theta}(c_\\theta\\theta_e) = 0 \\Leftrightarrow \\theta_e = 0;\\quad "
            "\\omega^*|_{x_e=\\theta_e=0} - \\omega_{\\mathrm{ref}} = 0,\\ v_{\\mathrm{ref}} \\ne 0 "
            "\\Leftrightarrow y_e = 0"
        ),
        hypotheses=("v_{\\mathrm{ref}} \\ne 0 \\text{ (case 1, for (26))}",),
        note=(
            "The limit steps themselves are analysis, stated here in words. (21): V is nonincreasing and "
            "bounded below, so the integral of -dV/dt is finite and x_e phi_x, theta_e phi_theta are in L1. "
            "Barbalat's lemma gives (22) where they are uniformly continuous (between the knots of the "
            "references if k_theta(t) is scheduled on omega_ref). (23) follows from the x_e and theta_e zero "
            "sets only if the levels k_x(t), k_theta(t) stay above a positive constant: they are constants "
            "(18a). In case 1, Lemma 1 on (25) gives (26); with (17), (23) and v_ref != 0 the y_e zero set "
            "gives (24). In case 2, Lemma 1 on (27) gives y_e omega_ref -> 0, and omega_ref bounded away from 0 "
            "gives (24)."
        ),
    ),
}

CLAIMS = {
    "eq20": dissipation.claim_dissipation,
    "eq20-sign": dissipation.claim_dissipation_sign,
    "eq25": dissipation.claim_theta_equation,
    "eq27": convergence.claim_x_equation,
    "eq22-24": convergence.claim_limit_facts,
}


@pytest.mark.parametrize("key", list(TEXT), ids=lambda k: "-".join(k))
def test_the_report_text_of_each_claim(key):
    eq, which = key
    c = CLAIMS[eq](paper() if which == "paper" else general_controller(), "s")
    got = {f: getattr(c, f) for f in ("title", "statement", "hypotheses", "note")}
    assert got == TEXT[key]


def test_a_level_that_vanishes_inside_R_is_a_hypothesis_not_a_proof():
    # r = v_ref^2 >= 0 on R but r = 0 at v_ref = 0: phi = r sigma needs r > 0, which R does not give
    c = dissipation.claim_dissipation_sign(Terms(term("sq", scale=v_r**2)), "z")
    assert c.verdict == ASSUMED and c.hypotheses == (tex(sp.StrictGreaterThan(v_r**2, 0)),)


def test_the_complement_schedules_with_symbolic_limits_are_listed_as_hypotheses():
    from derivations import general_complement_controller

    c = dissipation.claim_dissipation_sign(general_complement_controller(), "gc")
    # k_x = v_max - |v_ref| - m_x, k_theta = omega_max - |omega_ref| - k_y |v_ref| - m_theta: not positive for
    # every symbolic margin, so both are hypotheses
    assert c.verdict == ASSUMED and len(c.hypotheses) == 2
    assert all("m_{x}" in h or "m_{\\theta}" in h for h in c.hypotheses)


def test_a_term_without_a_family_label_is_decided_as_sigma():
    import types

    names = []
    bare = types.SimpleNamespace(weight=1, z=th, phi=lambda z: sp.tanh(z), label="bare", scale=None, hypothesis="")
    c = dissipation.claim_dissipation_sign(Terms(bare), "b", members=_member(HOLDS, names))
    assert c.verdict == HOLDS and names == [("sigma", True)]


# ------------------------------------------------------------------ (19): what the report says


class VOnlyLaw:
    """``V = f(x_e, y_e, theta_e)`` and nothing else (all that claim (19) reads)."""

    def __init__(self, f):
        self.f = f

    def lyapunov(self, x_e, y_e, theta_e, ops=NUMPY):
        return self.f(x_e, y_e, theta_e, ops)


TITLE19 = "The Lyapunov candidate V is zero at the origin, positive elsewhere and proper"
STATEMENT19 = r"V(0) = 0,\quad V > 0 \text{ for } e \ne 0,\quad V \to \infty \text{ as } |e| \to \infty,"
NOTE19 = (
    "V splits as V_xy(|e_xy|^2) + V_theta(theta_e); each must have a single zero at 0 and be positive "
    "elsewhere ({} for theta_e), and tend to infinity (proper). "
)


def test_claim_19_reports_every_violated_condition_with_its_reason():
    # V = rho/(1 + rho) + theta^2 e^theta + 1/2: V(0) = 1/2; along the axes V(x_e, 0, 0) -> 1 + 1/2 and
    # V(0, 0, theta_e) -> 0 + 1/2 as theta -> -oo (the limits of V itself, wherever the split puts the 1/2)
    f = lambda x_, y_, t, ops: (x_**2 + y_**2) / (1 + x_**2 + y_**2) + t**2 * ops.exp(t) + R(1, 2)  # noqa: E731
    c = candidate.claim_lyapunov_candidate(VOnlyLaw(f), "three")
    reasons = [
        "V(0) = 1/2 != 0",
        "not proper: V(x_e, 0, 0) -> 3/2 as |e_xy| -> oo",
        "not proper: V(0, 0, theta_e) -> 1/2 as |theta_e| -> oo",
    ]
    assert c.verdict == FAILS and c.counterexample == {
        "failed": [
            "V(0) = 0",
            "V_xy -> oo as |e_xy| -> oo (proper)",
            "V_theta -> oo as |theta_e| -> oo (proper on R^3)",
        ],
        "reasons": reasons,
    }
    assert c.note == NOTE19.format("on R") + "; ".join(reasons) + ". "
    assert (c.title, c.statement, c.hypotheses) == (
        TITLE19 + " (theta_e in R)",
        STATEMENT19 + r"\quad e = (x_e, y_e, \theta_e) \in \mathbb{R}^3",
        (),
    )
    assert c.seconds > 0 and c.id == "three/eq19" and c.equation == "(19)"


@pytest.mark.slow
def test_claim_19_lists_every_check_it_could_not_decide():
    # rho^2 (2 + cos 3 rho) + theta^2 - sin^2 theta: positive definite and proper, but SymPy can take neither the
    # limit of the oscillating factor nor the sign of (theta^2 - sin^2 theta)' = 2 theta - sin 2 theta
    f = lambda x_, y_, t, ops: (x_**2 + y_**2) ** 2 * (2 + ops.cos(3 * (x_**2 + y_**2))) + t**2 - ops.sin(t) ** 2  # noqa: E731
    c = candidate.claim_lyapunov_candidate(VOnlyLaw(f), "two")
    open_ = ["V_xy -> oo as |e_xy| -> oo (proper)", "V_theta > 0 on R minus 0, = 0 at 0"]
    assert c.verdict == NUMERIC and c.numbers == {"not_proved": open_, "reasons": []} and c.counterexample is None
    assert c.note == (
        NOTE19.format("on R") + "Not decided symbolically: " + "; ".join(open_) + " (no counterexample at the probes)."
    )


def test_claim_19_refutes_every_second_zero_it_finds_exactly():
    # rho (rho - 1/5)^2 + theta^2 (theta + 3/10)^2: second zeros at rho = 1/5 and theta = -3/10, at no probe;
    # solveset finds both, and V is exactly 0 at each state
    f = lambda x_, y_, t, ops: (x_**2 + y_**2) * (x_**2 + y_**2 - R(1, 5)) ** 2 + t**2 * (t + R(3, 10)) ** 2  # noqa: E731
    c = candidate.claim_lyapunov_candidate(VOnlyLaw(f), "two")
    reasons = [
        "a second zero of V at (x_e, y_e, theta_e) = (sqrt(5)/5, 0, 0), exactly",
        "a second zero of V at (x_e, y_e, theta_e) = (0, 0, -3/10), exactly",
    ]
    assert c.verdict == FAILS and c.counterexample == {
        "failed": ["V_xy(rho) > 0 for rho > 0, = 0 at 0", "V_theta > 0 on R minus 0, = 0 at 0"],
        "reasons": reasons,
        "state": {"x_e": 5**-0.5, "y_e": 0.0, "theta_e": 0.0, "V": 0.0},
    }
    assert c.note == NOTE19.format("on R") + "; ".join(reasons) + ". "


def test_claim_19_on_the_circle_states_its_domain_and_says_nothing_more_when_proved():
    f = lambda x_, y_, t, ops: x_**2 + y_**2 + 1 - ops.cos(t)  # noqa: E731
    c = candidate.claim_lyapunov_candidate(VOnlyLaw(f), "c", theta_domain="circle")
    assert c.verdict == HOLDS and c.note == NOTE19.format("on (-pi, pi]")
    assert (c.title, c.statement, c.hypotheses) == (
        TITLE19 + " (theta_e in (-pi, pi])",
        STATEMENT19 + r"\quad \theta_e \in (-\pi, \pi]",
        (r"\theta_e \in (-\pi, \pi]",),
    )
    # on R the same V has the second zero theta_e = 2 pi (solveset's image set): the reason says it is the
    # origin's image
    c = candidate.claim_lyapunov_candidate(VOnlyLaw(f), "r")
    (reason,) = c.counterexample["reasons"]
    assert reason == (
        "a second zero of V at (x_e, y_e, theta_e) = (0, 0, 2*pi), exactly (a multiple of 2 pi: the origin's image "
        "on the circle, not the origin)"
    )
    assert c.counterexample["state"] == {"x_e": 0.0, "y_e": 0.0, "theta_e": 2 * math.pi, "V": 0.0}
    assert c.note == NOTE19.format("on R") + reason + ". "


def test_claim_19_names_the_split_it_could_not_make():
    f = lambda x_, y_, t, ops: x_**2 + y_**2 + t**2 + x_ * t  # noqa: E731  positive definite, not split
    c = candidate.claim_lyapunov_candidate(VOnlyLaw(f), "m")
    assert c.numbers["not_proved"] == ["V separates into a part in |e_xy|^2 and a part in theta_e"]


@pytest.mark.parametrize(
    "hypothesis, reason",
    [
        ("", "weight not proved >= 0 and no hypothesis declared"),
        (sp.false, "the hypothesis is false"),
        (sp.Lt(v_r, 0), "weight not proved >= 0 under the declared hypothesis"),
        ("v_ref is positive", "refused: w.hypothesis: "),
    ],
)
def test_a_refused_weight_hypothesis_gives_its_reason_after_the_term(hypothesis, reason):
    # weight v_ref >= 0 only for v_ref >= 0: each hypothesis here fails to establish it
    c = dissipation.claim_dissipation_sign(Terms(term("w", weight=v_r, phi=lambda z: z, hypothesis=hypothesis)), "h")
    (failed,) = c.counterexample["failed"]
    assert failed.startswith("w: " + reason) and (failed == "w: " + reason or reason.startswith("refused"))


def test_a_hypothesis_that_contradicts_a_symbolic_domain_is_refused():
    # R = {|v_ref| < v_max, |omega_ref| < omega_max} with symbolic limits: v_ref > v_max holds nowhere in R,
    # which only the symbolic proof (no grid) can show
    vm, wm = sp.Symbol("v_max", positive=True), sp.Symbol("omega_max", positive=True)
    law = Terms(term("w", weight=v_r, phi=lambda z: z, hypothesis=sp.Gt(v_r, vm)), v_max=vm, omega_max=wm)
    c = dissipation.claim_dissipation_sign(law, "s")
    assert c.counterexample == {"failed": ["w: the hypothesis v_ref > v_max contradicts the domain R"]}


def test_a_hypothesis_that_R_implies_is_not_listed():
    # the weight v_ref + 1 >= 0 under v_ref > -1/2, which every reference of R (|v_ref| < 1/10) satisfies
    law = Terms(term("w", weight=v_r + 1, phi=lambda z: z, hypothesis=sp.Gt(v_r, -R(1, 2))))
    c = dissipation.claim_dissipation_sign(law, "s")
    assert c.verdict == HOLDS and c.hypotheses == ()


def test_claim_19_probes_the_left_of_theta_0_on_the_circle():
    # V_theta = theta^3 has the single zero 0 but V(0, 0, -1) = -1: the left probe must see it, exactly
    f = lambda x_, y_, t, ops: x_**2 + y_**2 + t**3  # noqa: E731
    c = candidate.claim_lyapunov_candidate(VOnlyLaw(f), "cube", theta_domain="circle")
    assert c.verdict == FAILS and c.numbers["not_proved"] == []
    assert c.counterexample == {
        "failed": ["V_theta > 0 on (-pi, pi] minus 0, = 0 at 0"],
        "reasons": ["V = -1 < 0 at (x_e, y_e, theta_e) = (0, 0, -1), exactly"],
        "state": {"x_e": 0.0, "y_e": 0.0, "theta_e": -1.0, "V": -1.0},
    }


def test_the_single_zero_proof_without_the_zero_set_is_not_a_proof(monkeypatch):
    def cannot(*args, **kwargs):
        raise NotImplementedError("solveset gives up")

    # f' > 0 right of 0 proves the right side; the left side (a second zero at -3/10) needs the zero set
    f = th**2 * (th + R(3, 10)) ** 2
    monkeypatch.setattr(sp, "solveset", cannot)
    # undecided (no zero set, the probes -1 and 1 are positive): neither proved nor refuted
    assert candidate._single_zero_at_origin(f, th, sp.S.Reals, [sp.Integer(-1), sp.Integer(1)]) == (None, None)


def test_a_hypothesis_that_holds_at_one_reference_of_R_does_not_contradict_it():
    # v_ref^2 <= 0 holds at v_ref = 0, inside R: it is refused as no bound on v_ref, not as contradicting R
    # (-gap = v_ref^2 >= 0 on R, but not > 0: the contradiction test must be strict)
    vm, wm = sp.Symbol("v_max", positive=True), sp.Symbol("omega_max", positive=True)
    law = Terms(term("w", weight=v_r, phi=lambda z: z, hypothesis=sp.Le(v_r**2, 0)), v_max=vm, omega_max=wm)
    c = dissipation.claim_dissipation_sign(law, "s")
    assert c.verdict == FAILS and c.counterexample["failed"][0].startswith("w: ")  # not proved >= 0 under v_ref**2 <= 0
