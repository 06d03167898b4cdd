"""Scenario files: built-ins load; every bad field is named with its path and value."""

import copy

import pytest
import yaml

from toolkit.errors import FileFormatError, ScenarioError
from toolkit.scenarios.schema import builtin_names, load_scenario, scenario_from_dict


def test_builtins_are_shipped_and_load():
    assert {"paper-exp1", "paper-exp2"} <= set(builtin_names())
    sc = load_scenario("paper-exp2")
    assert sc.names == ("1", "2", "3", "4") and sc.coordination and sc.priorities == "rules"
    assert sc.sample_time == 0.04 and sc.controller == type(sc.controller).paper_experiment()
    assert len({r.start_time for r in sc.robots}) == 4
    assert len({r.profile.v.max() for r in sc.robots}) == 4
    assert all(any(o != 0 for o in r.offset) for r in sc.robots)
    assert not load_scenario("paper-exp1").coordination


@pytest.fixture
def base():
    return yaml.safe_load(
        (
            __import__("importlib.resources").resources.files("toolkit.scenarios") / "builtin" / "paper-exp2.yaml"
        ).read_text()
    )


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.update(robts=[]), "robts: unknown key"),
        (lambda d: d["robot"].update(diameter=-0.07), "robot.diameter: must be > 0, got -0.07"),
        (lambda d: d["controller"].update(k_y=-11), "controller.k_y: must be > 0, got -11"),
        (lambda d: d["controller"].update(k_yy=11), "controller.k_yy: unknown key"),
        (
            lambda d: d["coordination"].update(priorities=["1", "2"]),
            "coordination.priorities: must be 'rules' or a list",
        ),
        (lambda d: d["coordination"].update(enabled="yes"), "coordination.enabled: must be true or false"),
        (lambda d: d["robots"][1].update(start_time=-1), r"robots\[1\].start_time: must be >= 0, got -1"),
        (
            lambda d: d["robots"][0]["path"]["segments"][1]["arc"].update(radius=0),
            r"robots\[0\].path.segments\[1\].arc.radius: must be > 0, got 0.0",
        ),
        (
            lambda d: d["robots"][2].update(profile={"constant": 0.05, "optimal": {}}),
            r"robots\[2\].profile: must hold exactly one",
        ),
        (
            lambda d: d["robots"][2].update(profile={"optimal": {"v_max": 0.5}}),
            r"robots\[2\].profile.optimal.v_max: must be <= robot.v_max",
        ),
        (
            lambda d: d["robots"][0].update(profile={"segments": [0.05, 0.04]}),
            r"robots\[0\].profile.segments: must list one speed per path segment \(3\)",
        ),
        (lambda d: d["robots"][3].update(name="1"), "robot names must be unique, got '1' twice"),
        (lambda d: d["robots"][0].update(offset=[0, 0]), r"robots\[0\].offset: must be \[dx, dy, dheading_deg\]"),
        (lambda d: d.update(duration=0.01), "duration: must be at least one sample_time"),
    ],
)
def test_bad_fields_are_named(base, edit, message):
    d = copy.deepcopy(base)
    edit(d)
    with pytest.raises(ScenarioError, match=message):
        scenario_from_dict(d, source="test.yaml")


def test_missing_files_and_names(tmp_path):
    with pytest.raises(FileFormatError, match="no such scenario file or built-in"):
        load_scenario("paper-exp9")
    with pytest.raises(FileFormatError, match="no such scenario file"):
        load_scenario(str(tmp_path / "x.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("robots: [")
    with pytest.raises(FileFormatError, match="not valid YAML"):
        load_scenario(str(bad))


def test_path_files_are_relative_to_the_scenario(tmp_path, base):
    (tmp_path / "lane.yaml").write_text(yaml.safe_dump(base["robots"][0]["path"]))
    d = copy.deepcopy(base)
    d["robots"][0]["path"] = "lane.yaml"
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(d))
    sc = load_scenario(str(tmp_path / "s.yaml"))
    assert abs(sc.robots[0].path.length - load_scenario("paper-exp2").robots[0].path.length) < 1e-15


def test_segment_speeds_profile(base):
    d = copy.deepcopy(base)
    d["robots"][0]["profile"] = {"segments": [0.06, 0.03, 0.06], "a_max": 0.05}
    sc = scenario_from_dict(d)
    r = sc.robots[0]
    mid_arc = (r.path.knots[1] + r.path.knots[2]) / 2
    assert abs(r.profile(mid_arc) - 0.03) < 1e-12 and abs(r.profile(0.3) - 0.06) < 1e-12
