"""The overall Theorem 1 verdict (established / not established / refuted) on the red-team corpus.

Each red-team case (tests/data/redteam_theorem1.py, written from the paper's definitions alone) names the
verdict the mathematics demands and the hypothesis that decides it. A refuted case must have its deciding
claim among the failing ones; an established case no failing and no unproved claim. A quick subset runs
unmarked; the whole corpus is ``slow``. Known gaps of the checker are listed in ``GAPS`` (strict xfail: the
test fails as soon as the gap is closed, so the list stays true).
"""

import importlib.util
import pathlib
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp

import derivations
from toolkit.controllers.hypotheses import OMEGA_REF, V_REF, theorem1_hypotheses
from toolkit.model.ops import SYMPY

DATA = pathlib.Path(__file__).parent / "data"


def _load(name, file):
    spec = importlib.util.spec_from_file_location(name, DATA / file)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


RT = _load("cftc_redteam_theorem1", "redteam_theorem1.py")
CASES = {c.name: c for c in RT.REDTEAM}

# Claim ids (suffix after "<subject>/") that decide each red-team "deciding" hypothesis.
DECIDES = {
    "eq14": ("eq14", "eq18-14", "worst-case"),
    "eq18": ("eq18-14",),
    "eq19": ("eq19",),
    "eq20": ("eq20",),
    "eq20-sign": ("eq20-sign",),
    "S": ("S/", "eq10"),
    "hypotheses": ("hypotheses",),
    "zero-set": ("zero-set", "eq22-24"),
    "backends": ("backends",),
}

# Cases the checker does not yet decide as the mathematics demands (each "not established": no wrong
# verdict, never an exit 0 for a wrong law). Strict: closing a gap makes its test fail until removed here.
GAPS: dict[str, str] = {}

QUICK = [
    "free-32",
    "free-double-kx",
    "free-unnormalised-omega",
    "free-one-minus-cos",
    "rw-sinc-half-angle",
    "rw-root-rotated-const",
    "bd-free-v-exceeds-1e-9",
    "hyp-empty-interval",
    "hyp-single-point",
    "hyp-state-x",
    "hyp-two-sided-split",
    "zs-free-no-x-feedback",
    "be-numpy-sinc-over-pi",
]

_RUNS: dict = {}


def run(case):
    if case.name not in _RUNS:
        law = case.factory()
        claims, verdicts = derivations.run_theorem1([(case.name, law)], model=False)
        _RUNS[case.name] = (law, claims, verdicts[case.name])
    return _RUNS[case.name]


def _params(names):
    out = []
    for n in names:
        marks = [pytest.mark.xfail(strict=True, reason=GAPS[n])] if n in GAPS else []
        if n not in QUICK:
            marks.append(pytest.mark.slow)
        out.append(pytest.param(n, marks=marks, id=n))
    return out


def check_case(name):
    case = CASES[name]
    _, claims, law = run(case)
    assert law.verdict == case.verdict, (law, case.why)
    if case.verdict == "refuted":
        keys = DECIDES[case.deciding]
        deciding = [f for f in law.failed if f.split("/", 1)[-1].startswith(keys) or f.startswith(keys)]
        assert deciding, (case.deciding, law.failed)
        by_id = {c.id: c for c in claims}
        for f in deciding:  # a refutation carries its counterexample or residual
            c = by_id[f]
            assert c.counterexample or c.residual is not None, c
    elif case.verdict == "established":
        assert law.failed == () and law.missing == (), law
    elif case.verdict == "not established on R":  # issue 30: the part of R where it holds, named in the references
        assert law.failed == () and law.part_of_R, law


def test_the_red_team_corpus_has_91_cases_in_every_class():
    from collections import Counter

    classes = Counter(c.cls for c in RT.REDTEAM)
    assert len(RT.REDTEAM) == 91 and len(CASES) == 91
    assert all(n >= 2 for n in classes.values()), classes
    assert {c.verdict for c in RT.REDTEAM} <= {"established", "refuted", "not established", "not established on R"}


@pytest.mark.parametrize("name", _params(list(CASES)))
def test_red_team_case_gets_its_overall_verdict(name):
    check_case(name)


# ------------------------------------------------------------------ refutations are verified at 50 digits


@pytest.mark.parametrize("name", ["free-double-kx", "bd-free-v-exceeds-1e-9", "free-unnormalised-omega"])
def test_a_14_counterexample_exceeds_the_limit_at_50_digits(name):
    law, claims, _ = run(CASES[name])
    c = next(c for c in claims if c.id == f"{name}/eq14")
    cex = c.counterexample
    x, y, th = sp.symbols("x_e y_e theta_e", real=True)
    v, w = law(x, y, th, V_REF, OMEGA_REF, ops=SYMPY)
    expr, lim = (v, law.v_max) if cex["input"] == "v" else (w, law.omega_max)
    pt = {x: cex["x_e"], y: cex["y_e"], th: cex["theta_e"], V_REF: cex["v_ref"], OMEGA_REF: cex["omega_ref"]}
    pt = {k: sp.Rational(repr(float(val))) for k, val in pt.items()}
    assert abs(cex["v_ref"]) < law.v_max and abs(cex["omega_ref"]) < law.omega_max
    assert abs(sp.N(expr.subs(pt), 50)) - sp.Rational(repr(float(lim))) > 0


def test_a_law_attaining_v_max_exactly_is_not_refuted_by_rounding():
    """clip attains |v| = v_max exactly: (14) is non-strict, so no counterexample may be reported."""
    law, claims, verdict = run(CASES["bd-free-clip-attains"])
    assert next(c for c in claims if c.id == "bd-free-clip-attains/eq14").verdict != "fails"
    assert verdict.verdict != "refuted"


def test_unbounded_omega_is_refuted_with_state_reference_and_value():
    _, claims, verdict = run(CASES["free-unnormalised-omega"])
    c = next(c for c in claims if c.id == "free-unnormalised-omega/eq14")
    assert verdict.verdict == "refuted" and c.counterexample["input"] == "omega"
    assert {"x_e", "y_e", "theta_e", "v_ref", "omega_ref", "omega", "limit"} <= set(c.counterexample)
    assert abs(c.counterexample["omega"]) > c.counterexample["limit"]


@pytest.mark.slow
def test_v_with_one_minus_cos_names_the_second_zero_and_bounded_v_is_not_proper():
    _, claims, _ = run(CASES["free-one-minus-cos"])
    c = next(c for c in claims if c.id == "free-one-minus-cos/eq19")
    assert c.verdict == "fails" and abs(c.counterexample["state"]["theta_e"] - 2 * np.pi) < 1e-12
    _, claims, _ = run(CASES["free-bounded-theta-V"])
    c = next(c for c in claims if c.id == "free-bounded-theta-V/eq19")
    assert c.verdict == "fails" and any("not proper" in r for r in c.counterexample["reasons"])


def test_a_hypothesis_on_the_state_is_refused_in_one_line():
    _, claims, verdict = run(CASES["hyp-state-x"])
    c = next(c for c in claims if c.id == "hyp-state-x/hypotheses")
    assert verdict.verdict == "refuted" and "restricts the state" in c.counterexample["reason"]
    assert "\n" not in c.counterexample["reason"] and "global" in c.counterexample["reason"]


def test_identities_sympy_cannot_reduce_are_refuted_at_a_point_or_checked_numerically():
    from derivations.engine.identities import decide_zero

    t = sp.Symbol("theta_e", real=True)
    assert decide_zero(sp.sinc(t / 2) * sp.cos(t / 2) - sp.sinc(t), at_zero=(t,))[0] == "proved"
    assert decide_zero(1 - 2 * sp.sin(t / 2) ** 2 - sp.cos(t))[0] == "proved"
    status, _, point = decide_zero(sp.sin(t) - t * sp.cos(t))
    assert status == "refuted" and abs(point["value"]) > 1e-6
    # an identity no canonical form here reduces (Gamma reflection): zero at every point, never "proved"
    assert decide_zero(sp.gamma(t) * sp.gamma(1 - t) - sp.pi / sp.sin(sp.pi * t))[0] in ("numeric", "proved")


# ------------------------------------------------------------------ property: accepted laws keep (14)

ESTABLISHED = [n for n in QUICK if CASES[n].verdict == "established" and n not in GAPS]


@pytest.mark.parametrize("name", ESTABLISHED)
def test_every_established_law_keeps_14_at_50_digits(name):
    """Property (Hypothesis): random states (theta_e in R) and references of D, the SymPy law at 50 digits."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    law, _, verdict = run(CASES[name])
    assert verdict.verdict == "established"
    hyps = theorem1_hypotheses(law, invalid="skip")  # R, k_x, k_theta > 0, (18b), (18c), the law's own
    x, y, th = sp.symbols("x_e y_e theta_e", real=True)
    from derivations.engine.forms import exact

    # the law's floats as the exact binary values they hold, evaluated at 50 digits
    v, w = (exact(e) for e in law(x, y, th, V_REF, OMEGA_REF, ops=SYMPY))
    f = sp.lambdify([x, y, th, V_REF, OMEGA_REF], [v, w], "mpmath")
    with mpmath.workdps(50):
        # the limits as the doubles they are (issue 30: a float means its exact binary value, in the law too)
        vm, wm = (mpmath.mpf(float(q)) for q in (law.v_max, law.omega_max))
        tol = mpmath.mpf("1e-40")
    unit = st.floats(-1.0, 1.0, exclude_min=True, exclude_max=True)
    big = st.floats(-1e3, 1e3, allow_nan=False)

    @settings(max_examples=40, deadline=None, derandomize=True)
    @given(unit, unit, big, big, st.floats(-50.0, 50.0))
    def prop(a, b, xe, ye, te):
        v_ref, w_ref = a * float(law.v_max), b * float(law.omega_max)
        if not all(bool(h.holds_at(v_ref, w_ref)) for h in hyps):
            return
        with mpmath.workdps(50):
            vv, ww = f(*(mpmath.mpf(repr(q)) for q in (xe, ye, te, v_ref, w_ref)))
            assert abs(vv) <= vm * (1 + tol) and abs(ww) <= wm * (1 + tol)

    prop()


def test_json_keeps_the_why_of_every_claim_and_backends_is_not_labelled_15_for_other_forms(tmp_path, capsys):
    import json

    from toolkit.cli import main

    law = tmp_path / "freelaw.py"
    law.write_text(
        "import importlib.util, pathlib, sys\n"
        f"spec = importlib.util.spec_from_file_location('rt_free', {str(DATA / 'redteam_theorem1.py')!r})\n"
        "rt = importlib.util.module_from_spec(spec); sys.modules['rt_free'] = rt; spec.loader.exec_module(rt)\n"
        "def law():\n    return rt.FreeUnnormalised()\n"
    )
    code = main(["derive", "--json", "--controller", f"{law}:law", "--name", "free"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1 and doc["theorem1"] == "refuted" and doc["laws"][0]["verdict"] == "refuted"
    by_id = {c["id"]: c for c in doc["claims"]}
    assert by_id["free/eq18-14"]["verdict"] == "not applicable" and "form (15)" in by_id["free/eq18-14"]["note"]
    assert by_id["free/backends"]["equation"] != "(15)"
    assert by_id["free/eq14"]["verdict"] == "fails" and by_id["free/eq14"]["counterexample"]["input"] == "omega"
