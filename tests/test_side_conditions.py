"""Side conditions of the proof claims (issue 22, item 4): each negative case violates exactly one of them.

The cases and the verdicts the mathematics demands are in tests/data/side_conditions.py. Each is run through
the one claim that decides its side condition (fast: no whole Theorem 1 run). Soundness is asserted for
every case: a claim whose condition is violated is never "holds", and the named check is never proved.
Where the checker is weaker than the mathematics (it says "checked numerically" where a counterexample
exists), the exact verdict is a strict xfail listed in the case's ``gap``.

Below the corpus: the side conditions inside the deciding functions themselves (the ``t = 0`` substitution
of :func:`derivations.engine.forms.is_identically_zero`, both sides of the single-zero proof of (19)).
"""

import importlib.util
import pathlib
import sys
from dataclasses import dataclass

import numpy as np
import pytest
import sympy as sp

from derivations.engine.forms import SYM, is_identically_zero
from derivations.theorem1 import candidate, closed_loop, convergence, dissipation
from toolkit import Kostic2009
from toolkit.model.ops import NUMPY

DATA = pathlib.Path(__file__).parent / "data"


def _load():
    spec = importlib.util.spec_from_file_location("cftc_side_conditions", DATA / "side_conditions.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_side_conditions"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


SC = _load()
CASES = {c.name: c for c in SC.CASES}

CLAIM = {
    "eq19": lambda law, name: candidate.claim_lyapunov_candidate(law, name),
    "eq19-circle": lambda law, name: candidate.claim_lyapunov_candidate(law, name, theta_domain="circle"),
    "eq20": dissipation.claim_dissipation,
    "eq25": dissipation.claim_theta_equation,
    "eq22-24": convergence.claim_limit_facts,
    "eq20-sign": lambda law, name: dissipation.claim_dissipation_sign(law, name),
}

# The quick subset (well under a second each); the rest is slow.
QUICK = {
    "v-offset-half",
    "v-offset-symbolic",
    "v-theta-double-zero-left",
    "v-theta-improper-right",
    "v-xy-bounded",
    "v-xy-log-control",
    "v-theta-log-control",
    "v-mixed-indefinite",
    "v-theta-one-minus-cos-circle",
    "sinc-zero-at-zero-25",
    "sinc-zero-at-zero-24",
    *(c.name for c in SC.CASES_SIGN),
}


def run(name):
    """The claim that decides the case, computed afresh: a cache would hide a mutant from every test but the
    first that reads it (a mutation run selects the tests that reach the mutated function)."""
    case = CASES[name]
    return CLAIM[case.claim](case.factory(), name)


def _params(names, gaps=False):
    out = []
    for n in names:
        marks = [] if n in QUICK else [pytest.mark.slow]
        if gaps and CASES[n].gap:
            marks.append(pytest.mark.xfail(strict=True, reason=f"checker gives {CASES[n].gap!r}"))
        out.append(pytest.param(n, marks=marks, id=n))
    return out


def test_the_corpus_violates_every_side_condition_once_and_has_controls():
    conditions = {c.condition for c in SC.CASES if c.verdict == "fails"}
    for needed in (
        "V(0) = 0",
        "V_theta > 0 for theta_e < 0",
        "V_xy > 0 for rho > 0",
        "V_theta -> oo as theta_e -> -oo",
        "V_theta -> oo as theta_e -> +oo",
        "V_xy -> oo",
        "sinc(0) = 1 (the law is defined at theta_e = 0)",
        "sinc(0) = 1 in (25)",
    ):
        assert needed in conditions, needed
    assert len(CASES) == len(SC.CASES)
    assert {c.verdict for c in SC.CASES} <= {"fails", "holds", "holds under assumptions"}
    assert sum(c.verdict == "holds" for c in SC.CASES) >= 3  # controls: the side condition is not over-applied
    # a gap is only ever a weaker verdict than the demanded one, never a stronger
    assert all(
        c.gap in ("", "checked numerically") or (c.gap, c.verdict) == ("fails", "holds under assumptions")
        for c in SC.CASES
    )


@pytest.mark.parametrize("name", _params(CASES))
def test_a_violated_side_condition_is_never_proved(name):
    case = CASES[name]
    c = run(name)
    if case.verdict == "fails":
        assert c.verdict.value != "holds", (c.verdict, c.note)
        if case.check:
            assert case.check in c.numbers["not_proved"] or case.check in (c.counterexample or {}).get("failed", ())
    else:  # a control: what it shows is right, though a gap may leave it unproved
        assert c.verdict.value in (case.verdict, case.gap), (c.verdict, c.note)
        assert c.verdict.value != "fails" or case.gap == "fails"


@pytest.mark.parametrize("name", _params(CASES, gaps=True))
def test_a_side_condition_case_gets_the_verdict_the_mathematics_demands(name):
    case = CASES[name]
    c = run(name)
    assert c.verdict.value == case.verdict, (c.verdict, c.note, case.why)
    if case.verdict == "fails":
        assert c.counterexample or c.residual is not None  # a failure shows why
        if case.check:
            assert case.check in c.counterexample["failed"]


# ------------------------------------------------------------------ what the failures say


def test_v_at_the_origin_is_reported_with_its_value():
    c = run("v-offset-half")
    assert c.counterexample == {"failed": ["V(0) = 0"], "reasons": ["V(0) = 1/2 != 0"]}  # no probe state
    assert c.seconds > 0


def test_v_not_proper_names_the_finite_limit():
    c = run("v-xy-bounded")
    assert c.counterexample["failed"] == [SC.XY_PROPER]
    assert "V(x_e, 0, 0) -> 1 as |e_xy| -> oo" in c.counterexample["reasons"][0]
    c = run("v-theta-improper-right")
    assert c.counterexample["failed"] == [SC.TH_PROPER]
    assert "V(0, 0, theta_e) -> 0 as |theta_e| -> oo" in c.counterexample["reasons"][0]


def test_a_control_proves_every_check():
    c = run("v-xy-log-control")
    assert c.verdict.value == "holds" and c.numbers["not_proved"] == [] and c.counterexample is None


def test_a_sinc_with_the_wrong_value_at_zero_is_refuted_on_the_plane_theta_e_0():
    c = run("sinc-zero-at-zero-25")
    assert c.counterexample["theta_e"] == 0.0  # the only place where the law differs from (15b)
    # the residual at theta_e = 0 is the missing coupling k_y k_xy y_e v_ref / root (sinc(0) = 1)
    p = c.counterexample
    root = (1 + 400 * (p["x_e"] ** 2 + p["y_e"] ** 2)) ** 0.5
    assert abs(p["value"]) == pytest.approx(abs(11 * 20 * p["y_e"] * p["v_ref"] / root), rel=1e-9)
    facts = run("sinc-zero-at-zero-24")
    assert facts.counterexample["y_e (26)"] == "Reals"  # every y_e: the lateral error never decays
    assert facts.counterexample["x_e"] == facts.counterexample["theta_e"] == "{0}"


# ------------------------------------------------------------------ the t = 0 point of the sinc rewrite


def test_an_expression_undefined_at_theta_0_is_not_identically_zero():
    t = SYM.theta_e
    # sinc(t) = sin(t)/t for t != 0: the rewrite cannot tell them apart, the point t = 0 can (0/0 there)
    ok, residual = is_identically_zero(sp.sinc(t) - sp.sin(t) / t, at_zero=(t,))
    assert not ok and residual is sp.nan
    # without the point the rewrite alone says 0
    assert is_identically_zero(sp.sinc(t) - sp.sin(t) / t) == (True, 0)
    # a removable singularity is still a singularity of the expression: (t^2 + t)/t is 0/0 at t = 0
    assert not is_identically_zero((t**2 + t) / t - t - 1, at_zero=(t,))[0]
    # defined at 0 and zero there: proved, with residual 0
    assert is_identically_zero(t * sp.sinc(t) - sp.sin(t), at_zero=(t,)) == (True, 0)
    assert is_identically_zero(sp.sinc(t) ** 2 * t**2 - sp.sin(t) ** 2, at_zero=(t,)) == (True, 0)


def test_every_excluded_point_is_checked_not_only_the_last():
    x, t = SYM.x_e, SYM.theta_e
    bad_at_t = sp.sinc(t) - sp.sin(t) / t  # 0/0 at t = 0, fine at x = 0
    for order in ((t, x), (x, t)):
        ok, residual = is_identically_zero(bad_at_t, at_zero=order)
        assert not ok and residual is sp.nan


def test_a_nonzero_identity_keeps_its_generic_residual():
    x, t = SYM.x_e, SYM.theta_e
    ok, residual = is_identically_zero(t * sp.sinc(t) - sp.sin(t) + x, at_zero=(t,))
    assert not ok and sp.expand(residual - x) == 0  # the generic residual, not the one at t = 0 (also x)
    ok, residual = is_identically_zero(sp.sinc(t) - 1 + x * t, at_zero=(t,))
    assert not ok and residual != 0
    # sinc(t) - 1 vanishes at t = 0 but not identically: the generic residual is reported
    assert sp.simplify(residual - (sp.sin(t) / t - 1 + x * t)) == 0


# ------------------------------------------------------------------ both sides of the single-zero proof of (19)


def test_the_single_zero_proof_asks_the_left_side_on_the_real_line():
    th = SYM.theta_e
    a = sp.Rational(3, 10)
    probes = [sp.Integer(-1), sp.Integer(1)]
    f = th**2 * (th + a) ** 2  # increasing right of 0, a second zero at -a on the left
    assert candidate._single_zero_at_origin(f, th, sp.S.Reals, probes) == (False, -a)  # the zero is the witness
    mirror = th**2 * (th - a) ** 2  # the same on the right: route A fails on the right, route B finds +a
    assert candidate._single_zero_at_origin(mirror, th, sp.S.Reals, probes) == (False, a)
    # a second zero at an irrational point: theta^2 (theta^2 - 2)^2, the witness is exact (sqrt 2, not 1.414)
    ok, z = candidate._single_zero_at_origin(th**2 * (th**2 - 2) ** 2, th, sp.S.Reals, probes)
    assert ok is False and z**2 == 2
    # both sides proved from f' (route A): solveset cannot reduce theta^2 + log(1 + theta^2) = 0 (route B fails)
    assert candidate._single_zero_at_origin(th**2 + sp.log(1 + th**2), th, sp.S.Reals, probes) == (True, None)
    # a genuine single zero on both sides
    assert candidate._single_zero_at_origin(th**2 / 2, th, sp.S.Reals, probes) == (True, None)
    assert candidate._single_zero_at_origin(th**2 * (1 + th**2), th, sp.S.Reals, probes) == (True, None)
    # f(0) != 0 is undecided here (the part of a split V; claim (19) decides V(0) = 0 on the whole V)
    assert candidate._single_zero_at_origin(th**2 + 1, th, sp.S.Reals, probes) == (None, None)


def test_the_single_zero_proof_on_a_half_line_does_not_ask_the_left_side():
    rho = sp.Symbol("rho", nonnegative=True)
    # increasing on [0, oo), with a log whose zero set solveset does not reduce on the left: route A only
    f = rho + sp.log(1 + rho)
    assert candidate._single_zero_at_origin(f, rho, sp.Interval(0, sp.oo), [sp.Integer(1)]) == (True, None)
    # the left side of 0 is outside the interval: rho (rho - 1/5)^2 is still refused on the right, at 1/5
    g = rho * (rho - sp.Rational(1, 5)) ** 2
    assert candidate._single_zero_at_origin(g, rho, sp.Interval(0, sp.oo), [sp.Integer(1)]) == (
        False,
        sp.Rational(1, 5),
    )
    # a zero left of the interval is no witness: rho (rho + 1)^2 > 0 on (0, oo)
    h = rho * (rho + 1) ** 2
    assert candidate._single_zero_at_origin(h, rho, sp.Interval(0, sp.oo), [sp.Integer(1)]) == (True, None)


def test_a_second_zero_on_a_circle_only_refutes_inside_it():
    th = SYM.theta_e
    circle = sp.Interval.Lopen(-sp.pi, sp.pi)
    probes = [sp.Integer(-1), sp.Integer(1)]
    # 1 - cos: zeros 2 k pi, only 0 in (-pi, pi]: no witness there; on R the image set gives +-2 pi
    assert candidate._single_zero_at_origin(1 - sp.cos(th), th, circle, probes)[0] is not False
    ok, z = candidate._single_zero_at_origin(1 - sp.cos(th), th, sp.S.Reals, probes)
    assert ok is False and abs(z) == 2 * sp.pi
    # a second zero at 4 > pi: outside the circle
    f = th**2 * (th - 4) ** 2
    assert candidate._single_zero_at_origin(f, th, circle, probes)[0] is not False
    assert candidate._single_zero_at_origin(f, th, sp.S.Reals, probes) == (False, 4)


@pytest.mark.slow
def test_the_single_zero_proof_needs_each_probe_positive():
    th = SYM.theta_e
    probes = [sp.Integer(-1), sp.Integer(1)]
    # route A fails (f' changes sign on both sides), solveset finds only 0, and the probes decide:
    f = th**2 * (2 + sp.cos(3 * th))  # > 0 away from 0
    assert candidate._single_zero_at_origin(f, th, sp.S.Reals, probes) == (True, None)
    # -th^2 has the single zero 0 but is negative at the probes: refuted at the first probe
    assert candidate._single_zero_at_origin(-(th**2), th, sp.S.Reals, probes) == (False, -1)


@pytest.mark.slow
def test_a_sector_that_vanishes_away_from_0_is_not_proved():
    """(9) needs s sigma(s) > 0 for every s != 0. sigma = tanh(z) |z - 1| / sqrt(1 + (z - 1)^2), with |z - 1|
    written sqrt(z^2 - 2z + 1), is 0 at z = 1: the sector condition is false there, so it must not be 'proved'."""
    from derivations.theorem1 import functions

    z = sp.Symbol("z", real=True)
    sigma = sp.tanh(z) * sp.sqrt(z**2 - 2 * z + 1) / sp.sqrt(z**2 - 2 * z + 2)
    assert sigma.subs(z, 1) == 0
    m = functions.membership(sigma, z, "notch")
    assert "sector: z sigma(z) > 0 for z != 0: proved" not in m.note


def test_a_root_that_vanishes_somewhere_is_not_proved_positive():
    from derivations.engine.forms import prove_nonnegative, prove_positive

    x, y = SYM.x_e, SYM.y_e
    assert prove_nonnegative(sp.sqrt(x**4 + y**2))  # a root is >= 0: true
    assert not prove_positive(sp.sqrt(x**2))  # |x| = 0 at 0, which SymPy sees


def test_a_root_that_vanishes_at_the_origin_is_not_proved_positive():
    from derivations.engine.forms import prove_positive

    x, y = SYM.x_e, SYM.y_e
    assert not prove_positive(sp.sqrt(x**4 + y**2))  # 0 at x = y = 0


# ------------------------------------------------------------------ (19): V > 0 away from 0, at every probe

PROBES = [
    (0, 0, 2 * sp.pi),
    (0, 0, -2 * sp.pi),
    (0, 0, sp.pi),
    (0, 0, -sp.pi),
    (0, 0, 4 * sp.pi),
    (0, 0, sp.Rational(1, 2)),
    (sp.Rational(1, 2), 0, 0),
    (0, sp.Rational(-1, 3), 0),
    (3, -2, sp.Rational(7, 3)),
    (0, 0, 20),
]


@pytest.mark.parametrize(
    "p",
    [
        pytest.param(p, marks=[] if k in (0, 6) else [pytest.mark.slow], id="({}, {}, {})".format(*p))
        for k, p in enumerate(PROBES)
    ],
)
def test_a_second_zero_of_v_at_a_probe_refutes_19_with_that_state(p):
    # V = |e|^2 |e - p|^2: zero at the origin and at p only. V > 0 elsewhere fails at p, so (19) fails there.
    x, y, th = SYM.errors
    a, b, c = p
    law = SC.VOnly(lambda x_, y_, t_, ops: (x_**2 + y_**2 + t_**2) * ((x_ - a) ** 2 + (y_ - b) ** 2 + (t_ - c) ** 2))
    claim = candidate.claim_lyapunov_candidate(law, "probe")
    assert claim.verdict.value == "fails"
    state = claim.counterexample["state"]
    assert (state["x_e"], state["y_e"], state["theta_e"]) == pytest.approx(tuple(float(v) for v in p), abs=1e-12)
    assert state["V"] == pytest.approx(0.0, abs=1e-30)
    assert claim.counterexample["failed"] == ["V > 0 at the probes"]
    (reason,) = claim.counterexample["reasons"]
    assert reason.startswith("not positive definite: V = ")
    assert reason.endswith(f"at (x_e, y_e, theta_e) = ({float(a):g}, {float(b):g}, {float(c):g})") or "2 pi" in reason
    second_image = abs(abs(float(c)) - 2 * np.pi) < 1e-9
    assert ("theta_e = 2 pi is the origin's image" in reason) is second_image
    assert "not positive definite" in claim.note and claim.numbers["reasons"] == [reason]


def test_a_negative_v_is_refuted_at_an_exact_second_zero_before_any_probe():
    # V = x^2 + y^2 + theta^2 (theta^2 - 1/2) < 0 for 0 < |theta| < 1/sqrt 2: the split finds the zeros
    # theta = +-1/sqrt 2 of V_theta (solveset), and V there is exactly 0 (a second zero), which refutes (19)
    law = SC.VOnly(lambda x_, y_, t_, ops: x_**2 + y_**2 + t_**2 * (t_**2 - sp.Rational(1, 2)))
    claim = candidate.claim_lyapunov_candidate(law, "neg")
    assert claim.verdict.value == "fails"
    assert claim.counterexample["failed"] == [SC.TH_SINGLE_ZERO_R]
    s = claim.counterexample["state"]
    assert (s["x_e"], s["y_e"]) == (0.0, 0.0) and abs(s["theta_e"]) == pytest.approx(2**-0.5, rel=1e-15)
    assert s["V"] == 0.0
    (reason,) = claim.counterexample["reasons"]
    assert reason.startswith("a second zero of V at (x_e, y_e, theta_e) = (0, 0, ") and "sqrt(2)/2" in reason


def test_a_negative_value_at_a_probe_refutes_when_no_zero_is_found():
    # V_theta = theta^2 (cos theta - 2) < 0 away from 0: solveset cannot list the zeros of cos theta - 2 = 0
    # in closed form on R as a finite set, the probes theta = -1 decides, exactly: V(0, 0, -1) = cos 1 - 2 < 0
    law = SC.VOnly(lambda x_, y_, t_, ops: x_**2 + y_**2 + t_**2 * (ops.cos(t_) - 2))
    claim = candidate.claim_lyapunov_candidate(law, "neg-probe")
    assert claim.verdict.value == "fails"
    assert SC.TH_SINGLE_ZERO_R in claim.counterexample["failed"]
    s = claim.counterexample["state"]
    assert s["V"] < 0 and s["V"] == pytest.approx(float(sp.cos(1) - 2), rel=1e-15) and s["theta_e"] == -1.0


def test_a_symbolic_v_is_not_probed_numerically():
    k = sp.Symbol("k", positive=True)
    law = SC.VOnly(lambda x_, y_, t_, ops: k * (x_**2 + y_**2) + t_**2 / 2)
    claim = candidate.claim_lyapunov_candidate(law, "sym")
    assert claim.verdict.value == "holds" and claim.counterexample is None


# ------------------------------------------------------------------ (19): the split V = V_xy(|e_xy|^2) + V_theta


def test_a_function_of_the_position_is_read_as_a_function_of_rho_only_when_it_is_radial():
    x, y = SYM.x_e, SYM.y_e
    rho = sp.Symbol("rho", nonnegative=True)
    assert candidate._rho_part(x**2 + y**2, rho) == rho
    assert candidate._rho_part((x**2 + y**2) ** 2 + 3, rho) == rho**2 + 3
    got = candidate._rho_part(sp.Rational(11, 20) * (sp.sqrt(1 + 400 * (x**2 + y**2)) - 1), rho)
    assert sp.simplify(got - sp.Rational(11, 20) * (sp.sqrt(1 + 400 * rho) - 1)) == 0
    assert candidate._rho_part(x**2 + 2 * y**2, rho) is None  # not a function of |e_xy| alone
    assert candidate._rho_part(x, rho) is None  # odd in x_e: V(x, 0) != V(-x, 0)
    assert candidate._rho_part(y**2, rho) is None


def test_limits_that_do_not_exist_or_are_not_numbers_are_undecided():
    x = SYM.x_e
    k = sp.Symbol("k", real=True)
    assert candidate._safe_limit(x**2, x, sp.oo) is sp.oo
    assert candidate._safe_limit(x**2 / (1 + x**2), x, sp.oo) == 1
    assert candidate._safe_limit(x * sp.exp(x), x, -sp.oo) == 0
    assert candidate._safe_limit(sp.sin(x), x, sp.oo) is None  # no limit (SymPy: AccumBounds(-1, 1))
    assert candidate._safe_limit(k * x**2, x, sp.oo) is None  # the sign of k decides: not a number
    assert candidate._safe_limit(-(x**2), x, sp.oo) is -sp.oo


@pytest.mark.parametrize(
    "name, reason",
    [
        ("w-hyp-none", "no hypothesis declared"),
        ("w-hyp-false", "the hypothesis is false"),
        ("w-hyp-state", "x_e > 0 restricts the state; Theorem 1 is global"),
        ("w-hyp-state-y", "y_e > 0 restricts the state"),
        ("w-hyp-state-theta", "theta_e < 1 restricts the state"),
        ("w-hyp-outside-R", "the hypothesis v_ref > 1 contradicts the domain R"),
        ("w-hyp-wrong-side", "weight not proved >= 0 under the declared hypothesis"),
        ("w-hyp-too-weak", "weight not proved >= 0 under the declared hypothesis"),
        ("w-hyp-not-affine", "the hypothesis v_ref**2 > 0 is not affine in v_ref"),
        ("w-hyp-two-refs", "the hypothesis omega_ref + v_ref > 0 is not a bound on one reference"),
        ("w-hyp-unreadable", "refused: "),
    ],
)
def test_a_refused_weight_hypothesis_says_why(name, reason):
    c = run(name)
    (failed,) = c.counterexample["failed"]
    assert failed.startswith("theta_e term (Kanayama-type): ") and reason in failed


def test_an_accepted_weight_hypothesis_is_listed_unless_r_implies_it():
    c = run("w-hyp-declared")
    assert any(r"v_{\mathrm{ref}} > 0" in h for h in c.hypotheses)  # assumed, not proved from R
    c = run("w-hyp-two-reversed")
    assert any(r"v_{\mathrm{ref}} > 0" in h for h in c.hypotheses)
    assert any(r"v_{\mathrm{ref}} < \frac{3}{10}" in h for h in c.hypotheses)


def test_claim_19_states_its_domain_and_what_it_could_not_decide():
    real, circle = run("v-xy-log-control"), run("v-theta-one-minus-cos-circle")
    assert (real.id, real.equation, real.subject) == ("v-xy-log-control/eq19", "(19)", "v-xy-log-control")
    assert real.hypotheses == () and real.title.endswith("(theta_e in R)") and r"\mathbb{R}^3" in real.statement
    assert circle.hypotheses == (r"\theta_e \in (-\pi, \pi]",) and circle.title.endswith("(theta_e in (-pi, pi])")
    assert r"\theta_e \in (-\pi, \pi]" in circle.statement and r"\mathbb{R}^3" not in circle.statement
    x, y, th = SYM.errors
    assert real.formula == sp.Eq(sp.Symbol("V"), x**2 + y**2 + sp.log(1 + x**2 + y**2) + th**2 / 2)
    assert "on R for theta_e" in real.note and "on (-pi, pi] for theta_e" in circle.note
    open_ = run("v-xy-wavy-control")  # undecided, not refuted: the note says which check
    assert open_.note.endswith(f"Not decided symbolically: {SC.XY_PROPER} (no counterexample at the probes).")
    refuted = run("v-offset-half")  # refuted: the reason, and no "not decided" sentence
    assert "V(0) = 1/2 != 0. " in refuted.note and "Not decided symbolically" not in refuted.note


@pytest.mark.slow
def test_claim_20_names_the_sinc_value_it_uses_and_refutes_a_law_undefined_when_aligned():
    ok, undefined = run("sinc-zero-at-zero-20"), run("sinc-literal-20")
    for c in (ok, undefined):
        assert (c.equation, c.id.rsplit("/", 1)[1]) == ("(20)", "eq20")
        assert any(r"\big|_{\theta_e=0} = 1" in h for h in c.hypotheses)  # the side condition, stated
    assert ok.residual is None and ok.counterexample is None and "reduces to 0" in ok.note
    assert undefined.residual is sp.nan  # 0/0 at theta_e = 0, kept for the report
    p = undefined.counterexample  # the state where the law that runs computes NaN
    assert p["theta_e"] == 0.0 and p["undefined"] == ["omega"] and p["y_e"] != 0
    law = SC.SincLiteral(**SC.PAPER)
    with np.errstate(all="ignore"):
        v, w = law(p["x_e"], p["y_e"], p["theta_e"], p["v_ref"], p["omega_ref"])
    assert np.isfinite(v) and np.isnan(w)  # verified on the NumPy law, independently of the claim
    assert undefined.note.startswith("The law is undefined at theta_e = 0: omega is 0/0 (NaN)")
    assert ok.formula.lhs == sp.Symbol("dV/dt") and ok.formula.rhs != 0
    # (25) is refuted at the same state, for the same reason
    th = run("sinc-literal-25")
    assert th.verdict.value == "fails" and th.counterexample == p


def test_a_law_defined_at_theta_0_by_a_branch_is_not_called_undefined():
    # sin(theta)/theta with the value 1 at 0 by a Piecewise (the NumPy law: where): the sinc side condition holds
    @dataclass(frozen=True)
    class Branch(SC.Kostic2009):
        def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
            k_x, k_theta = self.gains(v_ref, omega_ref, ops)
            v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
            root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
            s = ops.where(ops.abs(theta_e) > 0, ops.sin(theta_e) / ops.where(ops.abs(theta_e) > 0, theta_e, 1), 1)
            coupling = self.k_y * self.k_xy * y_e * v_ref / root * s
            return v, omega_ref + coupling + self.saturation_theta(k_theta, self.c_theta * theta_e, ops)

    c = dissipation.claim_dissipation(Branch(**SC.PAPER), "branch")
    assert c.verdict.value != "fails", c.note
    assert closed_loop._undefined_when_aligned(Branch(**SC.PAPER), Branch(**SC.PAPER)) is None


def test_a_single_zero_that_only_the_zero_set_proves_is_proved():
    # rho^2 (2 + cos 3 rho): V_xy' changes sign, so only the zero set {0} on [0, oo) and the probe rho = 1 prove it
    c = run("v-xy-wavy-control")
    assert SC.XY_SINGLE_ZERO not in c.numbers["not_proved"] and c.numbers["not_proved"] == [SC.XY_PROPER]


def test_the_parameter_values_tried_satisfy_each_symbols_assumptions_in_a_fixed_order():
    I, half = sp.Integer, sp.Rational(1, 2)
    inst = candidate._admissible_instances
    k = {a: sp.Symbol("k", **{a: True}) for a in ("positive", "negative", "nonzero", "real", "nonnegative")}
    assert inst({k["positive"]}) == [{k["positive"]: v} for v in (I(1), I(2), I(3), half)]
    assert inst({k["negative"]}) == [{k["negative"]: v} for v in (I(-1), I(-2))]
    assert inst({k["nonzero"]}) == [{k["nonzero"]: v} for v in (I(1), I(2), I(3), I(-1), I(-2), half)]
    assert inst({k["real"]}) == [{k["real"]: v} for v in (I(1), I(2), I(3), I(0), I(-1), I(-2), half)]
    assert inst({k["nonnegative"]}) == [{k["nonnegative"]: v} for v in (I(1), I(2), I(3), I(0), half)]
    n = sp.Symbol("n", positive=True, integer=True)
    assert inst({n}) == [{n: I(1)}, {n: I(2)}, {n: I(3)}]  # 1/2 is not an integer
    # two symbols: the product, sorted by name, at most n assignments
    a, b = sp.Symbol("a", positive=True), sp.Symbol("b", negative=True)
    got = inst({b, a}, n=3)
    assert got == [{a: I(1), b: I(-1)}, {a: I(1), b: I(-2)}, {a: I(2), b: I(-1)}]
    assert len(inst({b, a})) == 8 and len(inst({k["real"], a}, n=100)) == 7 * 4
    assert len(inst({k["real"], a})) == 8  # at most 8 by default
    # no admissible value among the candidates: nothing is tried
    assert inst({sp.Symbol("p", prime=True, even=False, positive=True)}) == [
        {sp.Symbol("p", prime=True, even=False, positive=True): I(3)}
    ]
    assert inst({sp.Symbol("big", integer=True, positive=True, even=True, prime=False)}) == []


@pytest.mark.slow
def test_a_law_undefined_when_aligned_reports_the_state_and_claim_25_keeps_its_residual():
    th25 = run("sinc-literal-25")
    point = {"x_e": 0.1, "y_e": 0.1, "theta_e": 0.0, "v_ref": 0.05, "omega_ref": 0.1, "undefined": ["omega"]}
    assert th25.counterexample == point and th25.residual is sp.nan
    assert th25.note.startswith(
        "The law is undefined at theta_e = 0: omega is 0/0 (NaN) at (x_e, y_e, theta_e) = (0.1, 0.1, 0), in the exact "
        "law and in the NumPy law that runs, so (25) fails for every aligned robot. Write sinc(theta_e) (value 1 at 0, "
        "(15b)), not sin(theta_e)/theta_e. "
    )
    th20 = run("sinc-literal-20")
    assert th20.counterexample == point and "so (20) fails for every aligned robot" in th20.note


def test_a_law_with_a_wrong_term_is_refuted_by_its_residual_even_if_undefined_when_aligned():
    # sin(theta)/theta (0/0 at 0) and an extra + x_e in omega: (25)'s residual is nonzero at generic states, and
    # that residual (with its point and value), not the undefined plane, is the counterexample
    @dataclass(frozen=True)
    class Worse(SC.SincLiteral):
        def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
            v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
            return v, w + x_e

    c = dissipation.claim_theta_equation(Worse(**SC.PAPER), "worse")
    assert c.verdict.value == "fails" and "value" in c.counterexample and "undefined" not in c.counterexample
    assert c.note.startswith("The residual the theta_e rate - (25) is nonzero at the counterexample point")
    d = dissipation.claim_dissipation(Worse(**SC.PAPER), "worse")
    assert d.verdict.value == "fails" and "value" in d.counterexample and "undefined" not in d.counterexample
    assert d.note.startswith("The residual dV/dt - claim is nonzero at the counterexample point")


def test_a_pole_or_an_undefined_v_at_theta_0_is_named_and_a_numpy_law_defined_there_is_not_refuted():
    # v = v_ref sin(theta)/theta cos... (0/0, NaN) and omega with a pole 1/theta (zoo): both named
    @dataclass(frozen=True)
    class Both(SC.SincLiteral):
        def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
            v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
            return v * ops.sin(theta_e) / theta_e, w + y_e**2 / theta_e

    law = Both(**SC.PAPER)
    with np.errstate(all="ignore"):
        point = closed_loop._undefined_when_aligned(law, law)
    assert point["undefined"] == ["v", "omega"] and point["theta_e"] == 0.0
    assert closed_loop.law_identity_note("refuted", point, "(20)", "", "").startswith(
        "The law is undefined at theta_e = 0: v and omega is 0/0"
    )

    # a pole alone (zoo, not NaN) is undefined too
    @dataclass(frozen=True)
    class Pole(SC.SincZeroAtZero):
        def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
            v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
            return v, w + y_e**2 / theta_e

    with np.errstate(all="ignore"):
        assert closed_loop._undefined_when_aligned(Pole(**SC.PAPER), Pole(**SC.PAPER))["undefined"] == ["omega"]

    # undefined in the exact law only: the NumPy law that runs is defined at theta_e = 0, so nothing is shown
    @dataclass(frozen=True)
    class NumpyDefined(SC.SincLiteral):
        def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
            if ops is NUMPY:
                return Kostic2009.__call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops)
            return super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)

    assert closed_loop._undefined_when_aligned(NumpyDefined(**SC.PAPER), NumpyDefined(**SC.PAPER)) is None


def test_the_candidate_zeros_are_the_smallest_numeric_real_points_of_the_set():
    pts = candidate._some_points
    k = sp.Symbol("k", positive=True)
    n = sp.Symbol("n", integer=True)
    # a finite set: numeric real elements only, smallest magnitude first, at most n
    assert pts(sp.FiniteSet(3, -4, 2, k, sp.I)) == [2, 3, -4]  # by magnitude, not by value
    assert pts(sp.FiniteSet(3, -4, 2), n=2) == [2, 3]
    # f = 0 on a whole interval: one interior point (1 past a finite end, else the middle)
    assert pts(sp.Interval(0, sp.oo)) == [1]
    assert pts(sp.Interval(-sp.oo, 5)) == [4]
    assert pts(sp.Interval(1, 3)) == [2]
    assert pts(sp.Interval(0, sp.Rational(1, 2))) == [sp.Rational(1, 4)]  # an interval shorter than 1 too
    # an image set (the zeros 2 k pi of 1 - cos): enumerated, smallest first, exactly n of them
    zeros = sp.ImageSet(sp.Lambda(n, 2 * n * sp.pi), sp.S.Integers)
    got = pts(zeros, n=3)
    assert len(got) == 3 and got[0] == 0 and sorted(abs(z) for z in got[1:]) == [2 * sp.pi, 2 * sp.pi]
    assert len(pts(zeros)) == 8
    # a parametric image set has no numeric point; a set SymPy does not enumerate gives nothing
    assert pts(sp.ImageSet(sp.Lambda(n, k * (2 * n + 1)), sp.S.Integers)) == []  # odd multiples of k: never numeric
    assert pts(sp.ConditionSet(n, sp.Eq(sp.sin(n) + n**3, 1), sp.S.Reals)) == []
    assert pts(None) == [] and pts(sp.S.EmptySet) == []


def test_a_parametric_second_zero_is_refuted_at_an_admissible_parameter_value():
    # V_theta = 1 - cos(k theta), k > 0: the zeros 2 n pi / k form a parametric image set (no numeric element,
    # and never-ending: enumerating it must stop). At k = 1 the second zero is 2 pi on R; on the circle it is
    # outside (-pi, pi] for k = 1 but pi is a zero for k = 2: (19) fails on the circle too, for k = 2.
    k = sp.Symbol("k", positive=True)
    law = SC.VOnly(lambda x_, y_, t_, ops: x_**2 + y_**2 + 1 - sp.cos(k * t_))
    real = candidate.claim_lyapunov_candidate(law, "kcos")
    assert real.verdict.value == "fails" and real.counterexample["parameters"] == {"k": 1.0}
    assert real.counterexample["state"] == {"x_e": 0.0, "y_e": 0.0, "theta_e": 2 * np.pi, "V": 0.0}
    assert real.counterexample["reasons"][0].endswith(" with k = 1")
    circle = candidate.claim_lyapunov_candidate(law, "kcos", theta_domain="circle")
    assert circle.verdict.value == "fails" and circle.counterexample["parameters"] == {"k": 2.0}
    assert circle.counterexample["state"]["theta_e"] == np.pi


def test_v_at_the_origin_with_parameters_is_refuted_for_every_or_for_one_admissible_value_and_else_undecided():
    k, a, b = (sp.Symbol(s, positive=True) for s in ("k", "a", "b"))
    base = lambda x_, y_, t_: x_**2 + y_**2 + t_**2  # noqa: E731

    def claim(extra):
        return candidate.claim_lyapunov_candidate(SC.VOnly(lambda x_, y_, t_, ops: base(x_, y_, t_) + extra), "p")

    c = claim(k)  # k > 0: V(0) = k != 0 for every admissible k
    assert c.verdict.value == "fails" and c.counterexample == {
        "failed": ["V(0) = 0"],
        "reasons": ["V(0) = k != 0 for every admissible parameter value"],
    }
    c = claim((k - 1) ** 2)  # zero at k = 1 (the first value tried), 1 at k = 2
    assert c.verdict.value == "fails" and c.counterexample == {
        "failed": ["V(0) = 0"],
        "reasons": ["V(0) = (k - 1)**2 = 1 != 0 at k = 2"],
        "parameters": {"k": 2.0},
    }
    c = claim((a - 1) ** 2 + (b - 1) ** 2)  # two parameters: the product of their values, by name
    assert c.counterexample["reasons"] == ["V(0) = (a - 1)**2 + (b - 1)**2 = 1 != 0 at a = 1, b = 2"]
    assert c.counterexample["parameters"] == {"a": 1.0, "b": 2.0}
    # zero at every value tried (1, 2, 3, 1/2) but not identically: undecided, never refuted (nor proved)
    c = claim((k - 1) * (k - 2) * (k - 3) * (2 * k - 1))
    assert c.verdict.value == "checked numerically" and c.counterexample is None
    assert "V(0) = 0" in c.numbers["not_proved"] and c.numbers["reasons"] == []


def test_a_v_that_does_not_split_is_refuted_at_the_2_pi_probe_with_the_remark():
    # V = x^2 + y^2 + 1 - cos theta + x^2 theta^2: the mixed term stops the split; the probe (0, 0, 2 pi) finds V = 0
    law = SC.VOnly(lambda x_, y_, t_, ops: x_**2 + y_**2 + 1 - ops.cos(t_) + x_**2 * t_**2)
    c = candidate.claim_lyapunov_candidate(law, "mixed")
    assert c.verdict.value == "fails" and c.counterexample["failed"] == ["V > 0 at the probes"]
    (reason,) = c.counterexample["reasons"]
    assert reason.startswith("not positive definite: V = ")  # at 50 digits: 1 - cos(2 pi) is 0 to 1e-40
    assert reason.endswith(
        "at (x_e, y_e, theta_e) = (0, 0, 6.28319) (a second zero of V: theta_e = 2 pi is the origin's image, not the "
        "origin)"
    )
    assert abs(c.counterexample["state"]["theta_e"] - 2 * np.pi) < 1e-12 and abs(c.counterexample["state"]["V"]) < 1e-40
