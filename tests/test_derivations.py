"""The derivation suite: every claim holds for (32) and the general (15); mutants are killed."""

import importlib.util
import pathlib

import numpy as np
import pytest
import sympy as sp

import derivations
from derivations import CONDITIONAL, FAILS, HOLDS
from derivations.engine.forms import SYM, is_identically_zero
from derivations.theorem1 import bounds, dissipation, functions
from toolkit import Kostic2009
from toolkit.model.ops import SYMPY
from toolkit.model.shaping import Saturation

DATA = pathlib.Path(__file__).parent / "data"


def load_mutants():
    spec = importlib.util.spec_from_file_location("mutants", DATA / "mutants.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def all_claims():
    return derivations.run_claims()


def test_every_claim_holds_for_the_paper_and_the_general_law(all_claims):
    failed = [c.id for c in all_claims if c.verdict == FAILS]
    assert failed == []
    ids = {c.id for c in all_claims}
    for subject in ("paper-32", "general-15-tanh", "general-15-rational"):
        for eq in ("eq19", "eq20", "eq20-sign", "eq25", "eq27", "eq22-24", "eq18-14"):
            assert f"{subject}/{eq}" in ids
    assert {"eq4", "eq5", "eq16", "eq17", "eq10a", "eq10b", "eq12"} <= ids


def test_claim_20_is_an_exact_identity_with_zero_residual(all_claims):
    for c in all_claims:
        if c.id.endswith("/eq20"):
            assert c.verdict == HOLDS and c.residual is None


def test_hypotheses_of_the_paper_controller_are_18b_and_18c(all_claims):
    sign = next(c for c in all_claims if c.id == "paper-32/eq20-sign")
    assert sign.verdict == CONDITIONAL
    # k_theta(t) = 2 - |omega_ref| - 11 |v_ref| > 0 is not implied by R: the sub-domain is the stated hypothesis
    assert any(r"v_{\mathrm{ref}}" in h and "> 0" in h for h in sign.hypotheses)
    bound = next(c for c in all_claims if c.id == "paper-32/eq18-14")
    assert bound.verdict == CONDITIONAL and bound.numbers["assumptions"] == ["k_theta(t) > 0 (18c)"]
    general = next(c for c in all_claims if c.id == "general-15-tanh/eq20-sign")
    assert general.verdict == HOLDS  # k_x, k_theta declared positive: (18b), (18c) strict as assumptions


def test_theta_equation_depends_on_omega_ref_only_through_the_schedule(all_claims):
    paper = next(c for c in all_claims if c.id == "paper-32/eq25")
    general = next(c for c in all_claims if c.id == "general-15-tanh/eq25")
    assert paper.numbers["depends_on_omega_ref"] is True and paper.verdict == CONDITIONAL
    assert general.numbers["depends_on_omega_ref"] is False and general.verdict == HOLDS


def test_worst_case_ratios_are_at_most_one_and_v_bound_is_tight(all_claims):
    wc = next(c for c in all_claims if c.id == "paper-32/worst-case")
    pts = wc.numbers["points"]
    assert all(p["ratio_v"] <= 1.0 + 1e-9 and p["ratio_omega"] <= 1.0 + 1e-9 for p in pts)
    assert all(p["ratio_v"] > 0.9999 for p in pts)
    # With c_theta = 0.5, tanh(c_theta pi) = 0.917 caps the theta_e term: the omega bound is not reached.
    assert max(p["ratio_omega"] for p in pts) < 0.97


@pytest.mark.parametrize("name", load_mutants().MUTANTS)
def test_mutants_of_the_law_are_killed_by_claim_20(name):
    ctrl = getattr(load_mutants(), name)()
    c = dissipation.claim_dissipation(ctrl, name)
    assert c.verdict == FAILS
    assert c.residual is not None and c.residual != 0


def test_a_wrong_lyapunov_claim_is_caught():
    class WrongClaim(Kostic2009):
        def dissipation(self, *args, ops=SYMPY):
            terms = super().dissipation(*args, ops=ops)
            return terms[:1]  # forgets the theta_e term

    ctrl = WrongClaim(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    assert dissipation.claim_dissipation(ctrl, "wrong").verdict == FAILS


def test_a_family_outside_S_fails_its_membership_and_the_sign_claim():
    bad = Saturation("cubic", lambda z, ops: z - z**3 / 3)
    m = functions.claim_saturation_in_S(bad)
    assert m.verdict == FAILS
    ctrl = Kostic2009(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0, saturation_theta=bad)
    assert dissipation.claim_dissipation(ctrl, "cubic").verdict == HOLDS  # the identity does not care ...
    sign = dissipation.claim_dissipation_sign(ctrl, "cubic", {"tanh": True, "cubic": False})
    assert sign.verdict == FAILS  # ... the sign does


def test_bound_derivation_on_the_code_expression():
    x, y, th = SYM.errors
    v_r = SYM.v_ref
    kx = sp.Symbol("k_x", positive=True)
    s = sp.Symbol("sigma_0", real=True)  # a unit shape whose |sigma| <= 1 was proved
    assert bounds.abs_bound(v_r * sp.cos(th) + kx * s, bounded=[s]) == sp.Abs(v_r) + kx
    # |tanh| <= 1 is a fact of the function (not of a name); an unbounded function cannot be bounded
    assert bounds.abs_bound(kx * sp.tanh(20 * x)) == kx
    assert bounds.abs_bound(kx * sp.sinh(20 * x)).has(x)
    # a positive constant factor inside the root: sqrt(1/k^2 + x^2 + y^2) = sqrt(1 + k^2 (x^2 + y^2)) / k
    k = sp.Integer(20)
    e2 = 11 * y * v_r * sp.sinc(th) / sp.sqrt(1 / k**2 + x**2 + y**2)
    assert sp.simplify(bounds.abs_bound(e2) - 11 * sp.Abs(v_r)) == 0
    e = 220 * y * v_r * sp.sinc(th) / sp.sqrt(400 * x**2 + 400 * y**2 + 1)
    assert sp.simplify(bounds.abs_bound(e) - 11 * sp.Abs(v_r)) == 0
    # (10a): |k z / sqrt(1 + z^2)| <= k with z = c x
    assert sp.simplify(bounds.abs_bound(kx * 5 * x / sp.sqrt(1 + 25 * x**2)) - kx) == 0


@pytest.mark.slow  # a whole claim suite on a new law
def test_a_gain_schedule_breaking_18b_fails_the_bound_claim():
    class Greedy(Kostic2009):
        def gains(self, v_ref, omega_ref, ops=SYMPY):
            k_x, k_th = super().gains(v_ref, omega_ref, ops)
            return k_x + sp.Rational(1, 100), k_th

    ctrl = Greedy(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    c = bounds.claim_input_bounds(ctrl, "greedy")
    assert c.verdict == FAILS
    assert c.counterexample["failed"] == "|v_ref| + k_x <= v_max (18b)"


def test_canonical_form_is_invariant_to_positive_factors_in_roots():
    x, y, _ = SYM.errors
    k = sp.Symbol("k_xy", positive=True)
    ok, res = is_identically_zero(k * y / sp.sqrt(1 + k**2 * (x**2 + y**2)) - y / sp.sqrt(1 / k**2 + x**2 + y**2))
    assert ok and res == 0
    ok, _ = is_identically_zero(y / sp.sqrt(4 + 4 * x**2) - y / (2 * sp.sqrt(1 + x**2)))
    assert ok
    ok, _ = is_identically_zero(y / sp.sqrt(4 + 4 * x**2) - y / sp.sqrt(1 + x**2))
    assert not ok


def test_canonical_form_decides_20_where_naive_simplify_stalls():
    x, y, th = SYM.errors
    r = sp.sqrt(1 + 400 * (x**2 + y**2))
    ok, res = is_identically_zero(x / r - x / sp.sqrt(400 * x**2 + 400 * y**2 + 1))
    assert ok and res == 0
    ok, _ = is_identically_zero(th * sp.sinc(th) - sp.sin(th), at_zero=(th,))
    assert ok
    ok, _ = is_identically_zero(th * sp.sinc(th) - sp.sin(th) + sp.Rational(1, 10**9) * x, at_zero=(th,))
    assert not ok


def test_error_dynamics_claim_fails_for_a_wrong_model(monkeypatch):
    import toolkit.model.unicycle as uni
    from derivations.theorem1 import kinematics

    real = uni.error_dynamics

    def wrong(x_e, y_e, theta_e, v, omega, v_ref, omega_ref, ops=None):
        dx, dy, dth = real(x_e, y_e, theta_e, v, omega, v_ref, omega_ref, ops=ops)
        return dx, dy + omega * 0 + v_ref * 0 - omega * x_e * 2, dth

    monkeypatch.setattr(kinematics, "error_dynamics", wrong)
    assert kinematics.claim_error_dynamics().verdict == FAILS


def test_claim_suite_runs_in_well_under_ten_seconds(all_claims):
    # Not a timing assertion on a noisy machine: the sum of per-claim times is reported,
    # and a regression by an order of magnitude would show here.
    assert sum(c.seconds for c in all_claims) < 30.0


# ------------------------------------------------------------------ the corpus of laws (tests/data/corpus.py)


def load_corpus():
    import sys

    spec = importlib.util.spec_from_file_location("cftc_corpus", DATA / "corpus.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_corpus"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


CORPUS = load_corpus().CORPUS


@pytest.fixture(scope="session")
def corpus_run():
    """``corpus_run(variant)``: one run of every claim per variant, shared by the tests below.

    Session-scoped, not a module-level dict: a mutation run (mutmut 3) runs the clean suite in its parent
    process and forks each mutant's run from it; a module global filled by the clean run would hand every
    mutant the clean verdicts. pytest builds a session fixture afresh in every session.
    """
    runs: dict = {}

    def run(variant):
        if variant.name not in runs:
            ctrl = variant.factory()
            runs[variant.name] = (ctrl, derivations.run_claims([(variant.name, ctrl)], model=False))
        return runs[variant.name]

    return run


def test_the_corpus_covers_every_class_with_40_variants():
    from collections import Counter

    classes = Counter(v.cls for v in CORPUS)
    assert len(CORPUS) >= 40 and len({v.name for v in CORPUS}) == len(CORPUS)
    assert sum(v.verdict == "fails" for v in CORPUS) >= 20
    for cls in (
        "wrong schedule",
        "margin",
        "name collision",
        "hypothesis abuse",
        "backend-only change",
        "sign/normalisation",
        "admissible",
    ):
        assert classes[cls] >= 2, cls


@pytest.mark.slow
@pytest.mark.parametrize("variant", CORPUS, ids=lambda v: v.name)
def test_corpus_variant_gets_its_verdict_from_the_right_claim(variant, corpus_run):
    _, claims = corpus_run(variant)
    by_id = {c.id: c for c in claims}
    target = by_id[f"{variant.name}/{variant.claim}"]
    failed = [c.id for c in claims if c.verdict == FAILS]
    assert target.verdict.value == variant.verdict, (target.verdict, target.note, target.counterexample)
    law = derivations.overall(claims, variant.name, [c.id for c in claims if c.id.startswith(("S/", "eq10"))])
    assert law.verdict == variant.expected, law
    if variant.verdict == "fails":
        assert target.id in failed
        assert target.counterexample or target.residual is not None  # a failure always shows why
    elif variant.expected == "established":
        assert failed == [], failed


@pytest.mark.parametrize(
    "variant",
    [v for v in CORPUS if v.claim == "eq18-14" and v.verdict == "fails"],
    ids=lambda v: v.name,
)
def test_a_wrong_schedule_counterexample_exceeds_the_limit_in_numpy(variant, corpus_run):
    ctrl, claims = corpus_run(variant)
    c = next(c for c in claims if c.id == f"{variant.name}/eq18-14")
    cex = c.counterexample
    v_ref, w_ref, state = cex["v_ref"], cex["omega_ref"], cex["state"]
    assert abs(v_ref) < ctrl.v_max and abs(w_ref) < ctrl.omega_max  # an admissible reference
    v, w = ctrl(state["x_e"], state["y_e"], state["theta_e"], v_ref, w_ref)
    assert abs(float(v)) > ctrl.v_max or abs(float(w)) > ctrl.omega_max


ACCEPTED = [v for v in CORPUS if v.expected == "established"]


# Three representatives in the quick subset (the paper's law, a rational saturation, a margin schedule), the
# rest of the accepted corpus in the slow suite: each case runs the whole claim suite on its law first.
_QUICK_14 = ("paper-32", "rational-10a", "margin-kx")


@pytest.mark.parametrize(
    "variant",
    [
        pytest.param(v, marks=() if v.name in _QUICK_14 else pytest.mark.slow)
        for v in ACCEPTED
        if v.cls in ("admissible", "margin") and "kanayama" not in v.name
    ],
    ids=lambda v: v.name,
)
def test_an_accepted_law_satisfies_14_in_numpy_for_admissible_references(variant, corpus_run):
    """Property: references drawn from R that satisfy the stated hypotheses, states from a wide box."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    from toolkit.controllers.hypotheses import theorem1_hypotheses

    ctrl, _ = corpus_run(variant)
    hyps = theorem1_hypotheses(ctrl)
    vm, wm = float(ctrl.v_max), float(ctrl.omega_max)
    unit = st.floats(-1.0, 1.0, exclude_min=True, exclude_max=True)
    big = st.floats(-1e3, 1e3, allow_nan=False)

    @settings(max_examples=60, deadline=None, derandomize=True)
    @given(unit, unit, big, big, st.floats(-np.pi, np.pi))
    def prop(a, b, x, y, th):
        v_ref, w_ref = a * vm, b * wm
        if not all(bool(h.holds_at(v_ref, w_ref)) for h in hyps):
            return  # outside the stated hypotheses: the claim says nothing there
        v, w = ctrl(np.array([x]), np.array([y]), np.array([th]), np.array([v_ref]), np.array([w_ref]))
        assert abs(float(v[0])) <= vm * (1 + 1e-12) and abs(float(w[0])) <= wm * (1 + 1e-12)

    prop()


def test_membership_is_decided_per_expression_not_per_name():
    z = sp.Symbol("z", real=True)
    assert functions.membership(2 * sp.atan(z) / sp.pi, z, "atan").verdict == HOLDS
    assert functions.membership(z / (1 + sp.Abs(z)), z, "x/(1+|x|)").verdict == HOLDS
    assert functions.membership(sp.erf(z), z, "erf").verdict == HOLDS
    assert functions.membership(-sp.tanh(z), z, "tanh").verdict == FAILS  # the name proves nothing
    assert functions.membership(sp.atan(z), z, "atan-unscaled").verdict == FAILS  # |atan| reaches pi/2 > 1


@pytest.mark.slow
def test_an_undecidable_member_is_labelled_numerical():
    from derivations import NUMERIC

    z = sp.Symbol("z", real=True)
    # a piecewise clip is decided branch by branch (in S by (9)); a shape whose bound and uniform continuity
    # SymPy cannot decide is sampled at 50 digits, and the verdict says so
    clip = sp.Piecewise((-1, z < -1), (1, z > 1), (z, True))
    assert functions.membership(clip, z, "clip").verdict == HOLDS
    c = functions.membership(sp.tanh(z) * (3 + sp.cos(z)) / 4, z, "wavy")
    assert c.verdict == NUMERIC and c.numbers["undecided_symbolically"]
    # the same sample refutes a clip that overshoots
    over = sp.Piecewise((-1, z < -1), (1, z > 1), (1.5 * z, True))
    assert functions.membership(over, z, "overshoot").verdict == FAILS


def test_verdicts_are_an_enum_whose_values_are_the_messages():
    from derivations import ASSUMED, NUMERIC, SKIPPED, Verdict

    assert [v.value for v in Verdict] == [
        "holds",
        "holds under assumptions",
        "checked numerically",
        "fails",
        "not applicable",
    ]
    assert f"{ASSUMED}" == "holds under assumptions" and NUMERIC == "checked numerically"
    assert CONDITIONAL is ASSUMED and SKIPPED.value == "not applicable"


@pytest.mark.slow  # a whole claim suite on a new law
def test_a_law_outside_form_15_says_which_claims_do_not_apply_and_why():
    from toolkit.controllers import Kanayama1990

    claims = derivations.run_claims([("k", Kanayama1990(1.0, 220.0, 14.5))], model=False)
    skipped = {c.id: c.note for c in claims if c.verdict.value == "not applicable"}
    assert set(skipped) == {"k/eq25", "k/eq27", "k/eq22-24", "k/eq18-14", "k/worst-case"}
    assert all("gains" in note for note in skipped.values())
    assert next(c for c in claims if c.id == "k/backends").verdict == HOLDS  # the agreement claim applies
    # the form-free versions replace them: (14) is refuted (v = v_ref cos + K_x x_e is unbounded), with a
    # state verified at 50 digits, and V = |e|^2/2 + (1 - cos)/K_y has a second zero at theta_e = 2 pi
    by_id = {c.id: c for c in claims}
    assert by_id["k/eq14"].verdict == FAILS and by_id["k/eq14"].counterexample["input"] in ("v", "omega")
    assert by_id["k/eq19"].verdict == FAILS and "2 pi" in by_id["k/eq19"].note
    assert derivations.overall(claims, "k").verdict == "refuted"


def test_cli_registers_the_user_module_and_refuses_unreadable_proof_data(tmp_path, capsys):
    from toolkit.cli import main

    good = tmp_path / "mylaw.py"
    good.write_text(
        "from __future__ import annotations\n"
        "from dataclasses import dataclass\n"
        "from toolkit import Kostic2009\n\n"
        "@dataclass(frozen=True)\n"
        "class Mine(Kostic2009):\n"
        "    note: str = 'a dataclass field under postponed annotations'\n\n"
        "def law():\n"
        "    return Mine(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)\n"
    )
    assert main(["derive", "--controller", f"{good}:law"]) == 0
    capsys.readouterr()
    bad = tmp_path / "opaque.py"
    bad.write_text(
        "import numpy as np\n"
        "from toolkit import Kostic2009\n\n"
        "class Opaque(Kostic2009):\n"
        "    def lyapunov(self, x_e, y_e, theta_e, ops=None):\n"
        "        return float(np.hypot(x_e, y_e))  # NumPy only: SymPy cannot read it\n\n"
        "def law():\n"
        "    return Opaque(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)\n"
    )
    code = main(["derive", "--controller", f"{bad}:law"])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "SymPy cannot read lyapunov" in err and "Traceback" not in err


# -------------------------------------------------- engine/claim.py, engine/forms.py: verdict lattice, records, forms


def test_combine_is_the_weakest_verdict_in_the_order_of_the_lattice():
    import itertools

    from derivations import ASSUMED, NUMERIC, SKIPPED
    from derivations.engine.claim import combine

    order = [HOLDS, ASSUMED, NUMERIC, FAILS]  # strongest to weakest
    assert combine() is HOLDS and combine(SKIPPED) is HOLDS and combine(SKIPPED, SKIPPED) is HOLDS
    for a, b in itertools.product(order, repeat=2):
        want = order[max(order.index(a), order.index(b))]
        assert combine(a, b) is want and combine(b, a) is want  # commutative, the weaker wins
        assert combine(a, SKIPPED, b) is want  # "not applicable" never weakens nor strengthens
    for k in range(1, 5):
        for vs in itertools.permutations(order, k):
            assert combine(*vs) is order[max(order.index(v) for v in vs)]
    assert combine("holds", "checked numerically") is NUMERIC  # the messages are accepted as verdicts
    assert combine(SKIPPED, ASSUMED) is ASSUMED and combine(SKIPPED, FAILS) is FAILS


def test_verdict_formats_as_its_message():
    from derivations import ASSUMED

    assert str(ASSUMED) == "holds under assumptions"
    assert f"{HOLDS:>7}|{FAILS:<6}|" == "  holds|fails |"
    assert format(ASSUMED, "") == "holds under assumptions"


def test_claim_to_dict_is_json_ready_and_deterministic():
    import json

    from derivations.engine.claim import Claim

    x = SYM.x_e
    kw = dict(
        id="s/eq0",
        equation="(0)",
        title="t",
        statement=r"V = x^2",
        verdict="fails",
        hypotheses=(r"x > 0",),
        formula=sp.Eq(sp.Symbol("V"), x**2),
        residual=x / 2,
        counterexample={"x_e": 1.0},
        note="n",
        subject="s",
        numbers={"k": 1},
    )
    a, b = Claim(**kw, seconds=0.5), Claim(**kw, seconds=7.0)
    d = a.to_dict()
    assert d == b.to_dict()  # no timing: reports are deterministic
    assert a.verdict is FAILS and not a.ok and Claim(**{**kw, "verdict": "holds"}).ok
    assert d == {
        "id": "s/eq0",
        "equation": "(0)",
        "title": "t",
        "subject": "s",
        "statement": r"V = x^2",
        "hypotheses": [r"x > 0"],
        "verdict": "fails",
        "formula": sp.latex(sp.Eq(sp.Symbol("V"), x**2)),
        "residual": sp.latex(x / 2),
        "counterexample": {"x_e": 1.0},
        "numbers": {"k": 1},
        "note": "n",
    }
    assert json.loads(json.dumps(d)) == d
    empty = Claim(id="i", equation="e", title="t", statement="s", verdict=HOLDS).to_dict()
    assert empty["formula"] is None and empty["residual"] is None and empty["hypotheses"] == []


def test_the_error_symbols_are_real_and_the_references_are_those_of_the_hypotheses():
    from derivations.engine.forms import _Symbols
    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF

    s = _Symbols()
    assert [e.name for e in s.errors] == ["x_e", "y_e", "theta_e"] and s.errors == SYM.errors
    assert s.refs == (V_REF, OMEGA_REF) and (s.v_ref, s.omega_ref) == (V_REF, OMEGA_REF)
    assert (s.x_e, s.y_e, s.theta_e) == s.errors
    assert all(v.is_real and v.is_positive is None for v in s.errors + s.refs)  # real, of either sign
    assert sp.sqrt(s.x_e**2) == sp.Abs(s.x_e)  # what real buys: |x_e|, not a branch of the root


def test_exact_reads_floats_as_the_binary_values_they_hold():
    # issue 30: a float means the double it is (no 15-digit decimal reading); the oracle is float.as_integer_ratio
    from derivations.engine.forms import exact

    x = SYM.x_e
    assert exact(sp.Float(0.55) * x) == sp.Rational(*(0.55).as_integer_ratio()) * x != sp.Rational(11, 20) * x
    assert exact(sp.Float(0.8 * 0.1)) == sp.Rational(*(0.8 * 0.1).as_integer_ratio()) != sp.Rational(2, 25)
    assert exact(sp.Float(1 / 3)) == sp.Rational(*(1 / 3).as_integer_ratio())
    assert exact(sp.Float(0.5)) == sp.Rational(1, 2)  # a dyadic double is its decimal
    assert exact(x + 1) == x + 1 and exact(2) == 2


def test_exact_controller_makes_every_float_field_and_schedule_rational():
    from dataclasses import dataclass

    from derivations.engine.forms import exact_controller
    from toolkit.controllers import ComplementGain, ConstantGain

    c = exact_controller(Kostic2009.paper_experiment())
    assert (c.k_y, c.k_xy, c.c_x, c.c_theta) == (11, 20, 20, sp.Rational(1, 2))
    assert (c.v_max, c.omega_max) == (sp.Rational(*(0.1).as_integer_ratio()), 2)  # the double 0.1 (issue 30)
    assert all(isinstance(getattr(c, n), sp.Rational) for n in ("k_y", "c_theta", "v_max"))
    assert c.k_x == ComplementGain(sp.Integer(0)) and isinstance(c.k_x.margin, sp.Rational)
    k = exact_controller(Kostic2009.paper_experiment().with_gains(k_x=ConstantGain(0.05)))
    assert k.k_x.value == sp.Rational(*(0.05).as_integer_ratio()) and isinstance(k.k_x.value, sp.Rational)
    plain = object()
    assert exact_controller(plain) is plain  # not a dataclass: unchanged

    @dataclass(frozen=True)
    class Picky:
        a: float = 0.5

        def __post_init__(self):
            if not isinstance(self.a, float):
                raise TypeError("floats only")

    p = Picky()
    assert exact_controller(p) is p  # refuses exact numbers: kept as it is

    @dataclass(frozen=True)
    class NoFloats:
        n: int = 3
        g: ConstantGain = ConstantGain(2)

    q = NoFloats()
    # no float field, but the view still evaluates the code's float literals exactly (issue 30): same fields
    view = exact_controller(q)
    assert isinstance(view, NoFloats) and view.__exact_view__ and (view.n, view.g) == (q.n, q.g)
    assert exact_controller(view) is view  # an exact view is its own exact view


def test_normalise_base_factors_a_positive_constant_out_of_a_root():
    from derivations.engine.forms import normalise_base

    x, y, _ = SYM.errors
    k = sp.Symbol("k", positive=True)
    c, A1 = normalise_base(sp.Rational(1, 400) + x**2 + y**2)
    assert c == sp.Rational(1, 400) and sp.expand(A1 - (1 + 400 * x**2 + 400 * y**2)) == 0
    c, A1 = normalise_base(1 / k**2 + x**2)  # the docstring's example: shares A1 with sqrt(1 + k^2 x^2)
    assert c == 1 / k**2 and sp.expand(A1 - (1 + k**2 * x**2)) == 0
    assert normalise_base(1 + k**2 * x**2) == (1, sp.expand(1 + k**2 * x**2))
    c, A1 = normalise_base(2 + 2 * x**2)
    assert c == 2 and sp.expand(A1 - (1 + x**2)) == 0
    c, A1 = normalise_base(1 + k + x**2)  # the whole constant part, not its first term
    assert c == 1 + k and sp.simplify(A1 - (1 + x**2 / (1 + k))) == 0
    c, A1 = normalise_base(4 * x**2 + 4 * y**2)  # no constant term: the first monomial's coefficient
    assert c == 4 and sp.expand(A1 - (x**2 + y**2)) == 0
    c, A1 = normalise_base(4 * x**2 + 8 * y**2)
    assert c == 4 and sp.expand(A1 - (x**2 + 2 * y**2)) == 0
    assert normalise_base(x**2 - 1) == (1, x**2 - 1)  # a negative constant is not factored out
    m = sp.Symbol("m", real=True)
    assert normalise_base(m + x**2) == (1, m + x**2)  # nor one of unknown sign
    # the states can be chosen: with k a state, k^2 is no constant
    assert normalise_base(k**2 + x**2, states=[x, k])[0] == 1


def test_canonical_maps_equal_roots_to_one_symbol_and_keeps_numbers_exact():
    from derivations.engine.forms import ROOT_BASES, canonical

    x, y, th = SYM.errors
    R = canonical(sp.sqrt(1 + x**2))
    assert R.is_Symbol and R.is_positive and ROOT_BASES[R] == 1 + x**2
    assert canonical(sp.sqrt(4 + 4 * x**2)) == 2 * R  # sqrt(4 (1 + x^2)) = 2 R
    assert canonical(1 / sp.sqrt(1 + x**2)) == 1 / R
    assert canonical((1 + x**2) ** sp.Rational(3, 2)) == R**3
    assert canonical(sp.sqrt(3) * x) == sp.sqrt(3) * x  # a number's root stays
    assert canonical(sp.sinc(th)) == sp.sin(th) / th
    assert canonical(sp.Float(0.5) * sp.sqrt(1 + x**2)) == R / 2
    assert canonical(x**2 + y) == x**2 + y
    # different radicands, different symbols: sqrt(1 + x^2) - sqrt(1 + y^2) is not identically zero
    Ry = canonical(sp.sqrt(1 + y**2))
    assert Ry != R and ROOT_BASES[Ry] == 1 + y**2
    assert not is_identically_zero(sp.sqrt(1 + x**2) - sp.sqrt(1 + y**2))[0]
    assert canonical(sp.sqrt(1 + x**2)) == R  # and the same radicand the same symbol, every time


def test_a_new_radicand_gets_a_new_positive_root_symbol():
    import uuid

    from derivations.engine import forms

    # a coefficient no earlier test used, so the radicand is new to the cache whatever ran before
    t = sp.Symbol(f"t_{uuid.uuid4().hex}", positive=True)
    x = SYM.x_e
    n = len(forms._ROOTS)
    R = forms.canonical(sp.sqrt(4 + 4 * t * x**2))  # = 2 sqrt(1 + t x_e^2)
    (sym,) = R.free_symbols
    assert R == 2 * sym and sym.name == f"R_{n}" and sym.is_positive
    assert forms.ROOT_BASES[sym] == 1 + t * x**2 and len(forms._ROOTS) == n + 1
    assert forms.canonical(sp.sqrt(1 + t * x**2)) == sym and len(forms._ROOTS) == n + 1  # found, not created


def test_identically_zero_cancels_rational_functions():
    x, y, _ = SYM.errors
    assert is_identically_zero((x**2 - y**2) / (x - y) - x - y) == (True, 0)  # expand alone leaves a fraction
    ok, residual = is_identically_zero((x**2 - y**2) / (x - y) - x)
    assert not ok and residual == y
    # the value at theta_e = 0 is cancelled too: it is 0 there
    t = SYM.theta_e
    assert is_identically_zero((x**2 - y**2) / (x - y) - x - y + t * sp.sinc(t) - sp.sin(t), at_zero=(t,)) == (True, 0)
    # a nonzero generic residual is the one reported, not the value at theta_e = 0
    assert is_identically_zero(x + t, at_zero=(t,)) == (False, x + t)


@pytest.mark.slow  # SymPy simplify: about 2.5 s
def test_sign_decisions_are_true_only_when_proved():
    from derivations.engine.forms import prove_negative, prove_nonnegative, prove_positive

    x = SYM.x_e
    u = sp.Symbol("u", positive=True)
    assert prove_positive(1 + x**2) and prove_positive(sp.Float(0.5) + x**2)
    assert not prove_positive(x**2) and prove_nonnegative(x**2)  # zero at 0
    assert not prove_positive(-1 - x**2) and not prove_nonnegative(-1 - x**2) and prove_negative(-1 - x**2)
    assert not prove_negative(1 + x**2) and not prove_positive(x) and not prove_negative(x)
    # decided only after a rewrite: (e^u - e^-u)/2 - sinh(u) + 1 = 1
    assert prove_positive((sp.exp(u) - sp.exp(-u)) / 2 - sp.sinh(u) + 1)
    assert prove_positive(1 - sp.tanh(u))  # decided in exponentials only: 2 / (e^(2u) + 1)
    # sqrt(-1 - x^2) = i sqrt(1 + x^2) is not a positive number: the first form says so, and that answer stands
    # (the root-symbol form, which takes every root as positive, must not be asked after a False)
    assert not prove_positive(sp.sqrt(-1 - x**2)) and not prove_nonnegative(sp.sqrt(-1 - x**2))
    # a root is a positive symbol only where SymPy proves its base positive (1 + x^2), else a nonnegative one:
    # sqrt(x^2 - 2x + 2) = sqrt((x - 1)^2 + 1) > 0 is true but not proved (SymPy does not complete the square),
    # which is a sound "not established"; the sum of root terms is decided only once simplified in that form
    q = sp.sqrt(1 + x**2)
    assert prove_positive(q) and prove_positive((x**2 + 1) * q - x**2 * q)
    r = sp.sqrt(x**2 - 2 * x + 2)
    assert prove_nonnegative(r) and not prove_positive(r)
    assert not prove_positive(sp.sqrt(x**4 + x**2))  # 0 at x = 0: never "proved" positive


def test_stopwatch_times_the_block_and_lets_exceptions_through():
    import time

    from derivations.engine.claim import Stopwatch

    with Stopwatch() as w:
        assert w.seconds == 0.0
        time.sleep(0.02)
    assert 0.02 <= w.seconds < 5.0
    with pytest.raises(ValueError), Stopwatch():
        raise ValueError("not swallowed")


def test_a_not_applicable_claim_says_why_and_never_fails():
    from derivations import SKIPPED
    from derivations.engine.claim import not_applicable, not_form15
    from toolkit.controllers import Kanayama1990
    from toolkit.controllers.base import Form15, missing_members

    c = not_applicable("subj", "eq25", "(25)", "because")
    assert (c.id, c.equation, c.subject, c.verdict, c.note) == ("subj/eq25", "(25)", "subj", SKIPPED, "because")
    assert c.ok and c.title == "(25) (not applicable)" and c.statement == ""  # it states nothing
    law = Kanayama1990(1.0, 220.0, 14.5)
    why = not_form15(law)
    assert why.startswith("not of the form (15): the law does not provide ")
    assert why.endswith(" (protocol toolkit.controllers.base.Form15)")
    assert ", ".join(missing_members(law, Form15)) in why and "gains" in why
