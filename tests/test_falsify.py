"""cftc falsify: the search finds a violation that its scenario file reproduces, finds none on a certified fleet,
keeps what it found on Ctrl-C, and answers bad input with one line and exit 2."""

import json
import math
from importlib import resources

import jsonschema
import numpy as np
import pytest
import yaml

import toolkit
from toolkit.cli import main
from toolkit.errors import ParameterError
from toolkit.falsification import FalsifyStatus, InputSpace, Objective, input_space_from_dict
from toolkit.falsification.objectives import Outcome, Property, robustness
from toolkit.falsification.search import problem_of
from toolkit.scenarios.schema import load_scenario, scenario_from_dict

BOX = (0.03, 0.03, 15.0)  # crossroad6: every robot's initial offset within +-3 cm, +-3 cm, +-15 deg


def crossroad(**over):
    d = yaml.safe_load((resources.files("toolkit.scenarios") / "builtin" / "crossroad6.yaml").read_text())
    d.update(over)
    return d


def schema(name):
    doc = json.loads((resources.files("toolkit") / "schemas" / f"{name}.json").read_text())
    jsonschema.Draft202012Validator.check_schema(doc)
    return jsonschema.Draft202012Validator(doc)


def test_a_point_of_the_cube_is_the_scenario_file_it_writes():
    """The adapter's initial pose of a point is Scenario.setup's pose from the file the point writes, bit for bit."""
    from toolkit.falsification.simulator import _offsets, _pose

    raw = crossroad()
    space = InputSpace(initial_pose=BOX, robots=("E1", "N6"))
    dims = space.dimensions(load_scenario("crossroad6").names)
    assert [d.name for d in dims] == ["E1.dx", "E1.dy", "E1.dtheta", "N6.dx", "N6.dy", "N6.dtheta"]
    z = np.array([[0.0, 1.0, 0.5, 0.1, 0.9, 0.25]])
    v = InputSpace.values(dims, z)[0]
    assert np.allclose(v, [-0.03, 0.03, 0.0, -0.024, 0.024, -7.5])  # affine: lo + z (hi - lo)
    text = yaml.safe_dump(InputSpace.apply(raw, dims, v))
    sc = scenario_from_dict(yaml.safe_load(text), "x")
    x0, y0, th0 = sc.setup().initial_pose
    px, py, pth = _pose(sc.references().start_poses(), _offsets(raw, dims, v))
    assert np.array_equal(px, x0) and np.array_equal(py, y0) and np.array_equal(pth, th0)
    assert sc.robots[0].offset == pytest.approx((-0.02 - 0.03, 0.02 + 0.03, 8.0))  # the file's offset plus the value
    assert sc.robots[1].offset == tuple(raw["robots"][1]["offset"])  # robots left out keep theirs


def test_robustness_signs():
    err = np.array([[0.01, 0.02], [0.015, 0.03]])
    fin = np.array([20.0, 25.0])
    o = Outcome(0.004, 0, err, fin)
    assert robustness(Objective(), o) == 0.004
    assert robustness(Objective(), Outcome(0.0, 1, err, fin)) < 0  # a collision is a violation, even at 0
    assert robustness(Objective(Property.TUBE), o, rho=np.array([0.05, 0.025])) == pytest.approx(-0.005)
    assert robustness(Objective(Property.FINISH, 30.0), o) == 5.0
    assert robustness(Objective(Property.FINISH, 30.0), Outcome(0.0, 0, err, np.array([1.0, np.nan]))) == -math.inf


@pytest.mark.slow
def test_the_search_finds_a_violation_and_its_file_reproduces_it(tmp_path, capsys):
    """crossroad6 in the box: CMA-ES finds a collision; `cftc simulate` on the written file has the same one."""
    out = tmp_path / "f"
    code = main(
        ["falsify", "crossroad6", "--initial-pose", *map(str, BOX), "--budget", "400", "--seed", "2"]
        + ["-o", str(out), "--json"]
    )
    doc = json.loads(capsys.readouterr().out)
    schema("falsify").validate(doc)
    assert code == 1 and doc["falsified"] and doc["best_robustness"] < 0 and doc["simulations"] <= 400
    assert doc["history"][-1][0] == doc["simulations"] and doc["counterexample"] == str(out / "counterexample.yaml")
    assert (out / "robustness.png").stat().st_size > 0
    sim = tmp_path / "s"
    assert main(["simulate", doc["counterexample"], "-o", str(sim)]) == 1  # a coordinated run that collided
    got = json.loads((sim / "metrics.json").read_text())["collisions"]
    first = min(got, key=lambda c: c["time"])
    assert first["robots"] == doc["collision"]["robots"] and first["time"] == pytest.approx(doc["collision"]["time"])
    # the inputs of the file are inside the box
    sc = load_scenario(doc["counterexample"])
    nominal = load_scenario("crossroad6")
    for a, b in zip(sc.robots, nominal.robots):
        d = np.subtract(a.offset, b.offset)
        assert np.all(np.abs(d) <= np.array(BOX) + 1e-12)


def test_the_api_is_callable_and_typed():
    res = toolkit.falsify("crossroad6", initial_pose=BOX, budget=200, seed=3)
    assert res.status is FalsifyStatus.FALSIFIED and res.counterexample.collided
    assert res.counterexample.time > 0 and len(res.counterexample.robots) == 2
    assert "violation found after" in res.message()
    # the same seed gives the same search
    again = toolkit.falsify("crossroad6", initial_pose=BOX, budget=200, seed=3)
    assert again.simulations == res.simulations and again.best_values == res.best_values


@pytest.mark.slow
def test_a_certified_fleet_gives_nothing(capsys, tmp_path):
    """crossroad6 in planned mode is certified by `cftc check`; a small box around it yields no violation."""
    raw = crossroad(coordination={"enabled": True, "method": "planned", "gamma": 0.1, "priorities": "rules"})
    f = tmp_path / "planned.yaml"
    f.write_text(yaml.safe_dump(raw))
    assert main(["check", str(f)]) == 0 and "certified" in capsys.readouterr().out
    code = main(
        ["falsify", str(f), "--initial-pose", "0.005", "0.005", "2", "--budget", "4", "-o", str(tmp_path / "o")]
    )
    out = capsys.readouterr().out
    assert code == 0 and "no violation found in 4 simulations (not a proof)" in out
    doc = json.loads((tmp_path / "o" / "falsify.json").read_text())
    assert not doc["falsified"] and doc["best_robustness"] > 0 and doc["counterexample"] is None
    assert (tmp_path / "o" / "closest.yaml").is_file()


@pytest.mark.slow
def test_a_certified_fleet_survives_a_longer_search():
    raw = crossroad(coordination={"enabled": True, "method": "planned", "gamma": 0.1, "priorities": "rules"})
    res = toolkit.falsify(raw, initial_pose=(0.005, 0.005, 2.0), budget=60, seed=1)
    assert res.status is FalsifyStatus.NOT_FOUND and res.simulations == 60 and res.best_robustness > 0


def test_ctrl_c_keeps_what_was_found(monkeypatch, tmp_path, capsys):
    import toolkit.falsification.search as search

    real, calls = search.evaluate_on, []

    def interrupted(*a, **kw):
        calls.append(1)
        if len(calls) > 2:
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(search, "evaluate_on", interrupted)
    out = tmp_path / "o"
    code = main(["falsify", "crossroad6", "--initial-pose", "0.001", "0.001", "0.5", "--budget", "500", "-o", str(out)])
    assert code == 130
    doc = json.loads((out / "falsify.json").read_text())
    popsize = 4 + int(3 * math.log(18))  # CMA-ES's default population in 18 dimensions
    assert doc["status"] == "interrupted" and doc["simulations"] == doc["history"][-1][0] == 2 * popsize
    assert len(doc["history"]) == 2 and (out / "closest.yaml").is_file()


@pytest.mark.parametrize(
    "argv, field",
    [
        (["crossroad6", "--initial-pose", "0.01", "-1", "5"], "--initial-pose"),
        (["crossroad6", "--initial-pose", "0", "0", "0"], "initial_pose"),
        (["crossroad6", "--initial-pose", "0.01", "0.01", "5", "--robots", "E1,X9"], "robots"),
        (["crossroad6", "--initial-pose", "0.01", "0.01", "5", "--budget", "0"], "--budget"),
        (["no-such-scenario", "--initial-pose", "0.01", "0.01", "5"], "scenario"),
        (["crossroad6", "--initial-pose", "0.01", "0.01", "5", "--objective", "finish"], "--deadline"),
        (["crossroad6", "--initial-pose", "0.01", "0.01", "5", "--noise-seed"], "noise_seed"),
        (["crossroad6"], "--initial-pose"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, field, tmp_path, capsys):
    out = tmp_path / "o"
    code = main(["falsify", *argv, "-o", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and field in err and "Traceback" not in err
    assert not out.exists()


def test_an_inputs_file_with_an_unknown_key(tmp_path, capsys):
    f = tmp_path / "inputs.yaml"
    f.write_text("uncertain:\n  initial_pose: [0.01, 0.01, 5]\n  start_tim: 0.5\n")
    code = main(["falsify", "crossroad6", "--inputs", str(f), "-o", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "start_tim" in err and len(err.splitlines()) == 1


def test_input_specs_are_validated():
    with pytest.raises(ParameterError, match="speed_factor"):
        input_space_from_dict({"speed_factor": [1.2, 0.9]})
    with pytest.raises(ParameterError, match="fault_onset"):
        input_space_from_dict({"fault_onset": [{"robot": "E1", "range": [5, 1]}]})
    sp = input_space_from_dict({"start_time": 0.5, "speed_factor": [0.9, 1.1], "robots": ["E1"]})
    assert sp.changes_setup and [d.name for d in sp.dimensions(("E1", "W2"))] == ["E1.start_time", "E1.speed_factor"]


def test_timings_and_speeds_are_searched_per_point():
    """A start-time and speed uncertainty: each point is its own scenario; the search still ends typed."""
    pr = problem_of("crossroad6", {"start_time": 1.0, "speed_factor": [0.9, 1.1], "robots": ["E1", "N4"]})
    res = toolkit.falsify(pr, budget=8, seed=1)
    assert res.simulations <= 8 and set(res.best_values) == {
        "E1.start_time",
        "N4.start_time",
        "E1.speed_factor",
        "N4.speed_factor",
    }
    if res.falsified:  # the file states the point: its start times are the scenario's plus the values
        st = [r["start_time"] for r in res.counterexample.scenario["robots"]]
        assert st[0] == pytest.approx(max(0.0, 0.0 + res.best_values["E1.start_time"]))
