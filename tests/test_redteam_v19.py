"""Red-team corpus for claim (19) (positive definite and proper V): tests/data/redteam_v19.py.

For every case:

1. soundness, unconditionally: a case that fails is never "holds", a control is never "fails"; a named check
   that is false is never reported proved;
2. the exact verdict the mathematics demands; for "fails" a non-empty counterexample naming the check, and any
   state the claim reports is verified exactly (V <= 0 there, not the origin, inside the domain);
3. the corpus itself: the counterexample written in the case is verified with SymPy, independently of the claim.

Where the checker is weaker than the mathematics (it says "checked numerically" where the mathematics decides),
the case is listed in ``GAPS`` and that weaker verdict is pinned; soundness is asserted for every case.
"""

import importlib.util
import itertools
import pathlib
import sys
import time
import types

import pytest
import sympy as sp

from derivations.theorem1 import candidate

DATA = pathlib.Path(__file__).parent / "data"


def _load():
    spec = importlib.util.spec_from_file_location("cftc_redteam_v19", DATA / "redteam_v19.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_redteam_v19"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


RT = _load()
CASES = {c.name: c for c in RT.CASES}
NAMES = list(CASES)

# SymPy functions for ``ops``, built here (not the toolkit's) so that the corpus check is independent.
SYMOPS = types.SimpleNamespace(
    sqrt=sp.sqrt, cos=sp.cos, sin=sp.sin, tan=sp.tan, exp=sp.exp, log=sp.log, abs=sp.Abs, tanh=sp.tanh, atan=sp.atan
)
X, Y, T = sp.symbols("x_e y_e theta_e", real=True)
R = sp.Rational
ASSUMPTIONS = ("real", "positive", "negative", "nonzero", "nonnegative", "nonpositive")


def run(name):
    case = CASES[name]
    start = time.perf_counter()
    claim = candidate.claim_lyapunov_candidate(case.factory(), name, theta_domain=case.domain)
    elapsed = time.perf_counter() - start
    assert elapsed < 10, f"{name}: {elapsed:.1f} s"
    return claim


def v_expr(case):
    return sp.sympify(case.factory().lyapunov(X, Y, T, SYMOPS))


def substitute_params(expr, params):
    """Substitute parameter values by name (the symbol's assumptions differ from case to case)."""
    subs = {s: sp.sympify(params[s.name]) for s in expr.free_symbols if s.name in params}
    return expr.subs(subs)


def exact_candidates(value):
    """Exact SymPy numbers a reported state coordinate may denote: a SymPy number as given; for a float, the
    surd or pi-multiple it is (if nsimplify finds one within 1e-12) and its exact binary value."""
    value = sp.sympify(value)
    if not isinstance(value, sp.Float):
        return [value]
    out = []
    for guess in (sp.nsimplify(value, tolerance=1e-12), sp.nsimplify(value, [sp.pi], tolerance=1e-12)):
        if abs(float(guess) - float(value)) <= 1e-12 * (1 + abs(float(value))) and guess not in out:
            out.append(guess)
    return out + [sp.Rational(float(value))]


def is_nonpositive(v):
    v = sp.simplify(v)
    return bool(v.is_zero or v.is_negative)


def v_at(case, state, params):
    v = v_expr(case).subs({X: state["x_e"], Y: state["y_e"], T: state["theta_e"]})
    return substitute_params(v, params)


def assert_a_true_counterexample_state(case, state, params):
    """The state the claim reports is a counterexample: exactly V <= 0 there (at the float's exact value or at
    the surd / pi-multiple it denotes), not the origin, and inside the domain."""
    keys = ("x_e", "y_e", "theta_e")
    for coords in itertools.product(*(exact_candidates(state[k]) for k in keys)):
        point = dict(zip(keys, coords))
        if all(c == 0 for c in coords):
            continue
        if case.domain == "circle" and not (-sp.pi < point["theta_e"] <= sp.pi):
            continue
        if is_nonpositive(v_at(case, point, params)):
            return
    raise AssertionError(f"the claim's state {state} is not a verified counterexample (V > 0, origin or outside)")


#: Cases where the checker is weaker than the mathematics (never stronger: the soundness tests run on all).
GAPS = {
    "v19-mixed-semidefinite": "V = (x_e - theta_e)^2 + y_e^2 does not split into a part in |e_xy|^2 and one in "
    "theta_e, and no probe lies on its zero line x_e = theta_e, y_e = 0: checked numerically",
    "v19-theta-minus-sin-squared-control": "V_theta = theta^2 - sin^2 theta > 0 for theta != 0, but SymPy cannot "
    "decide the sign of V_theta' = 2 theta - sin 2 theta: checked numerically",
}


#: The quick subset: one case of each kind (the whole corpus runs in the slow suite).
QUICK = {
    "v19-offset-vanishes-only-at-k-1",
    "v19-xy-gain-real-negative",
    "v19-theta-double-zero-irrational",
    "v19-theta-one-minus-cos-third-real",
    "v19-theta-negative-between",
    "v19-xy-double-zero-irrational",
    "v19-xy-arctan-bounded",
    "v19-theta-complex-roots-control",
    "v19-theta-one-minus-cos-three-circle",
    "v19-theta-double-zero-below-minus-pi-circle",
}


def _params(names):
    return [pytest.param(n, id=n, marks=[] if n in QUICK else [pytest.mark.slow]) for n in names]


# ------------------------------------------------------------------ the corpus


def test_the_corpus_is_large_new_and_has_controls():
    assert len(RT.CASES) >= 24 and len(CASES) == len(RT.CASES)
    assert QUICK <= set(CASES) and not set(GAPS) - set(CASES)  # no typo drops a case from the quick subset
    assert sum(c.verdict == "holds" for c in RT.CASES) >= 8
    assert {c.verdict for c in RT.CASES} <= {"fails", "holds"}
    assert {c.domain for c in RT.CASES} == {"real", "circle"}
    checks = {RT.V0, RT.XY_SINGLE_ZERO, RT.XY_PROPER, RT.TH_SINGLE_ZERO_R, RT.TH_SINGLE_ZERO_CIRCLE, RT.TH_PROPER}
    assert {c.check for c in RT.CASES if c.check} == checks  # every named check is the target of some case
    spec = importlib.util.spec_from_file_location("cftc_side_conditions_names", DATA / "side_conditions.py")
    sc = importlib.util.module_from_spec(spec)
    sys.modules["cftc_side_conditions_names"] = sc
    spec.loader.exec_module(sc)
    assert not set(CASES) & {c.name for c in sc.CASES}
    for c in RT.CASES:
        assert (c.verdict == "holds") == (c.condition == "none"), c.name
        assert c.verdict == "fails" or (c.state is None and not c.check), c.name


@pytest.mark.parametrize("name", _params(NAMES))
def test_the_corpus_counterexample_is_exact(name):
    """(3) The corpus's own counterexample, verified with SymPy without the claim."""
    case = CASES[name]
    v = v_expr(case)
    free = {n: s for n, s in {s.name: s for s in v.free_symbols}.items() if n not in ("x_e", "y_e", "theta_e")}
    # every parameter value is admissible: it satisfies the assumptions declared on its symbol
    assert set(case.params) <= set(free), (case.params, free)
    for n, value in case.params.items():
        value = sp.sympify(value)
        assert value.is_Rational, (n, value)
        for a in ASSUMPTIONS:
            if getattr(free[n], "is_" + a):
                assert getattr(value, "is_" + a), f"{n} = {value} violates {a}"
    at0 = substitute_params(v.subs({X: 0, Y: 0, T: 0}), case.params)
    if case.verdict == "holds":
        assert sp.simplify(at0) == 0, at0  # a control is 0 at the origin for every parameter value
        for p in ((R(1, 2), R(1, 3), R(1, 5)), (0, 0, R(-7, 5)), (R(-2, 3), 0, 0), (1, 1, R(5, 2))):
            value = v.subs(dict(zip((X, Y, T), p)))
            for s in value.free_symbols:  # parameters: one admissible value
                value = value.subs(s, 2 if s.is_positive else -2 if s.is_negative else 3)
            assert sp.simplify(value).is_positive, (p, value)
        return
    if case.state is None and case.check in (RT.V0, ""):
        assert sp.simplify(at0) != 0, f"V(0) = {at0} at {case.params}"
        return
    if case.state is None:  # a properness failure: V_theta or V_xy has a finite limit (no state with V <= 0)
        direction = {RT.TH_PROPER: (0, 0, T), RT.XY_PROPER: (X, 0, 0)}[case.check]
        along = v.subs(dict(zip((X, Y, T), direction)))
        s = T if case.check == RT.TH_PROPER else X
        limit = sp.limit(along, s, sp.oo)
        assert limit.is_finite, limit
        return
    state = case.state
    assert set(state) == {"x_e", "y_e", "theta_e"}
    assert not all(state[k] == 0 for k in state), "the counterexample is the origin"
    if case.domain == "circle":
        assert -sp.pi < state["theta_e"] <= sp.pi
    value = v_at(case, state, case.params)
    assert is_nonpositive(value), (state, sp.simplify(value))


# ------------------------------------------------------------------ the claim


@pytest.mark.parametrize("name", _params(NAMES))
def test_the_claim_is_sound_and_gets_the_verdict_the_mathematics_demands(name):
    """(1) Never the opposite verdict: a violated (19) is never 'holds', a valid one never 'fails', and a named
    check that is false is never reported proved. (2) The exact verdict; a failure names the check and a
    reported state is a verified counterexample. Where the checker is weaker (``GAPS``), its weaker verdict is
    pinned instead, so that an improvement shows. One claim per case, computed once."""
    case = CASES[name]
    c = run(name)
    if case.verdict == "fails":
        assert c.verdict.value != "holds", (c.verdict, c.note, case.why)
    else:
        assert c.verdict.value != "fails", (c.verdict, c.note, c.counterexample, case.why)
    if case.check:
        not_proved = list((c.numbers or {}).get("not_proved", ()))
        failed = list((c.counterexample or {}).get("failed", ()))
        assert case.check in not_proved or case.check in failed, (c.verdict.value, c.numbers, c.note, case.why)
    if name in GAPS:
        assert c.verdict.value == "checked numerically", (c.verdict.value, c.note, GAPS[name])
        return
    assert c.verdict.value == case.verdict, (c.verdict.value, c.note, case.why)
    if case.verdict == "holds":
        return
    assert c.counterexample, c.note
    if case.check:
        assert case.check in c.counterexample["failed"], (c.counterexample, case.why)
    state = c.counterexample.get("state")
    if state is not None:
        params = c.counterexample.get("parameters") or case.params
        assert_a_true_counterexample_state(case, state, params)
