"""toolkit.testing.assertions: assertions that raise with the failing claim and its counterexample."""

import math
import pathlib
from dataclasses import replace

import pytest

from toolkit import Arc, Line, Path, ProfileLimits
from toolkit.controllers import Kostic2009
from toolkit.scenarios.schema import load_scenario
from toolkit.testing.assertions import assert_profile, assert_scenario, assert_theorem1

DATA = pathlib.Path(__file__).parent / "data"


def _mutant(name):
    import importlib.util

    spec = importlib.util.spec_from_file_location("_mut", DATA / "mutants.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    obj = getattr(mod, name)
    return obj() if callable(obj) and not hasattr(obj, "lyapunov") else obj


def test_assert_theorem1_returns_the_report_for_the_paper():
    rep = assert_theorem1(Kostic2009.paper_experiment(), "paper")
    assert rep.ok and any(c.id == "theorem1::paper::eq20" and c.verdict == "holds" for c in rep.checks)
    # not applicable: the form-free eq14 and zero-set (decided by eq18-14 and eq22-24 for (15)), and no extra shapes
    assert "\n" not in repr(rep) and "all that apply hold, 3 not applicable" in repr(rep)
    assert "| `theorem1::paper::eq20` | holds |" in rep._repr_markdown_()
    (verdict,) = [c for c in rep.checks if c.id == "theorem1::paper::verdict"]
    # (32) is established under k_theta(t) > 0, an assumption on the references (|omega_ref| + 11 |v_ref| < 2)
    assert verdict.verdict == "holds under assumptions" and "omega" in verdict.message


@pytest.mark.slow
def test_assert_theorem1_names_the_failing_claim_and_its_residual():
    with pytest.raises(AssertionError) as e:
        assert_theorem1(_mutant("dropped_y_term"), "mutant")
    msg = str(e.value)
    assert "theorem1::mutant::eq20" in msg and "FAILS" in msg and "residual" in msg and "should be 0" in msg
    # the overall item fails too, naming the refuting claim: a CI gate passes only an established law
    assert "theorem1::mutant::verdict" in msg and "refuted by" in msg and "mutant/eq20" in msg


@pytest.mark.slow
def test_assert_scenario_holds_for_the_paper_and_fails_with_a_counterexample(tmp_path):
    rep = assert_scenario("warehouse-turns")
    assert rep.ok and any(c.id == "safety::verdict" for c in rep.checks)
    # paper-exp2: the hypotheses hold, but its references pass closer than the tracking tubes (19) allow.
    with pytest.raises(AssertionError) as e:
        assert_scenario("paper-exp2")
    assert "hazards::contact::1-2" in str(e.value) and "theorem1::" not in str(e.value)
    from importlib import resources

    import yaml

    d = yaml.safe_load((resources.files("toolkit.scenarios") / "builtin" / "paper-exp2.yaml").read_text())
    d["robots"][2]["profile"] = {"constant": 0.1, "a_max": 0.05}  # |v_ref| = v_max: k_x = 0 breaks (18b)
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    with pytest.raises(AssertionError) as e:
        assert_scenario(f)
    msg = str(e.value)
    assert "theorem1::robot-3::eq18b" in msg and '"robot": "3"' in msg and '"limit": 0.0' in msg
    with pytest.raises(AssertionError, match=r"no hazard predicted \(not a proof\), not certified"):
        assert_scenario("warehouse-turns", certified=True)  # feedback coordination: never certified
    sc = load_scenario("crossroad6")
    planned = replace(sc, method="planned")
    # With the exact pose the sampled-data run is one sequence: the robust tubes give robot E1 no bound (its
    # initial offset), the funnel around the nominal run proves it (its floating point verified), and says so.
    rep = assert_scenario(planned, certified=True)
    (v,) = [c for c in rep.checks if c.id == "safety::verdict"]
    assert v.verdict == "holds under assumptions" and v.message.startswith("certified: ")
    assert "funnels around the nominal run" in v.message
    # with centimetres of measurement error neither tier proves it: not certified, and the term is named
    noisy = replace(planned, sensing={**planned.sensing, "position_bound": 0.03})
    with pytest.raises(AssertionError, match="not certified"):
        assert_scenario(noisy, certified=True)
    cross = tmp_path / "cross2.yaml"  # two robots crossing, planned, started on their references: certified
    cross.write_text(
        "name: cross2\nsample_time: 0.04\nduration: 50\n"
        "robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}\n"
        "coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}\nrobots:\n"
        "  - {name: a, path: {start: [-1.0, 0.0, 0.0], segments: [{line: 2.0}]},\n"
        "     profile: {constant: 0.05, a_max: 0.05}}\n"
        "  - {name: b, path: {start: [0.0, -1.0, 90.0], segments: [{line: 2.0}]},\n"
        "     profile: {constant: 0.05, a_max: 0.05}}\n"
    )
    rep = assert_scenario(cross, certified=True)
    (v,) = [c for c in rep.checks if c.id == "safety::verdict"]
    assert v.verdict == "holds under assumptions" and "robust tubes of the sampled-data loop" in v.message


def test_assert_profile_checks_the_limits_independently():
    path = Path((0, 0, 0), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.5)])
    rep = assert_profile(path, ProfileLimits(v_max=0.1, omega_max=2, k_y=11, a_max=0.5, m_x=0.0, m_theta=0.0))
    prof = rep.result
    # on the arc the (18c) cap binds: (1/0.2 + 11) v <= 2  ->  v <= 0.125, so v_max 0.1 binds there too
    assert abs(prof.traversal_time - 13.3422) < 1e-3
    assert all(c.ok for c in rep.checks)
    with pytest.raises(AssertionError, match=r"profile::feasible.*v_start"):
        assert_profile(path, {"v_max": 0.1, "omega_max": 2, "v_start": 0.3})


def test_a_failure_message_says_each_thing_once_and_counts_in_the_right_number():
    from importlib import resources

    import yaml

    from toolkit.scenarios.schema import scenario_from_dict
    from toolkit.testing.assertions import plural

    assert (plural(0, "hazard"), plural(1, "hazard"), plural(2, "hazard")) == ("0 hazards", "1 hazard", "2 hazards")
    d = yaml.safe_load((resources.files("toolkit.scenarios") / "builtin" / "paper-exp2.yaml").read_text())
    d["robots"] = [r for r in d["robots"] if str(r["name"]) != "4"]  # only the 1-2 contact is left
    if "coordination" in d and isinstance(d["coordination"].get("priorities"), list):
        d["coordination"]["priorities"] = [p for p in d["coordination"]["priorities"] if str(p) != "4"]
    with pytest.raises(AssertionError) as e:
        assert_scenario(scenario_from_dict(d, source="three"))
    msg = str(e.value)
    assert "1 blocking hazard predicted: hazards::contact::1-2" in msg and "(1 hazard predicted)" in msg
    assert "1 hazards" not in msg and "1 checks" not in msg
    for line in msg.splitlines()[1:]:
        cid, claim = line.split(": ", 2)[:2]
        assert line.count(claim) == 1, line  # the title is not repeated in the reason


def test_a_check_that_does_not_apply_is_not_a_pass(tmp_path):
    from toolkit.testing.assertions import scenario_checks

    f = tmp_path / "overlap.yaml"
    f.write_text(
        "robot: {diameter: 0.07}\nrobots:\n"
        "  - {name: a, path: {start: [0, 0, 0], segments: [{line: 1}]}, profile: {constant: 0.05}}\n"
        "  - {name: b, path: {start: [0.03, 0, 90], segments: [{line: 1}]}, profile: {constant: 0.05}}\n"
    )
    rep = scenario_checks(f)
    na = {c.id: c for c in rep.skipped}
    assert set(na) == {"hazards::predicted", "safety::verdict"} and all(not c.applies and c.ok for c in na.values())
    assert "overlap at t = 0" in na["safety::verdict"].message
    assert "1 FAIL, 2 not applicable" in repr(rep) and "all hold" not in repr(rep)


def test_the_testing_namespace_exports_its_api_only():
    import toolkit.testing as t
    import toolkit.testing.assertions as a
    import toolkit.testing.plugin as p

    for mod in (t, a, p):
        assert set(mod.__all__) <= set(dir(mod))
    assert set(t.__all__) >= {"assert_theorem1", "assert_scenario", "assert_profile", "DesignReport", "Check"}
    # "@": names of pytest's assertion rewriting
    public = {n for n in dir(t) if n[0] not in "_@"} - {
        "assertions",
        "plugin",
        "design",
        "profiles",
    }  # @: pytest rewriting
    assert public == set(t.__all__), public - set(t.__all__)
    for name in ("np", "json", "re", "math", "dataclass"):
        assert not hasattr(t, name) and name not in a.__all__
