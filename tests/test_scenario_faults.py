"""The scenario keys sensing, actuation and robots[].faults: strict, per robot overriding, every error with its path."""

import copy
from importlib import resources

import numpy as np
import pytest
import yaml

from toolkit.cli import main
from toolkit.errors import ScenarioError
from toolkit.scenarios.schema import scenario_from_dict


@pytest.fixture
def base():
    d = yaml.safe_load((resources.files("toolkit.scenarios") / "builtin" / "paper-exp2.yaml").read_text())
    d["robot"].update(axle=0.052, wheel_radius=0.02)
    return d


def test_the_issue_s_example_is_accepted_and_configures_the_stages(base):
    d = copy.deepcopy(base)
    d["sensing"] = {"position_noise": 0.002, "heading_noise": 0.01, "latency": 2, "seed": 7}
    d["actuation"] = {"lag": 0.1, "deadband": 0.005, "wheel_speed_max": 6.28}
    d["robots"][2]["faults"] = [
        {"at": 20.0, "stop": True},
        {"at": 12.0, "blind": 3.0},
        {"at": 30.0, "slow": 0.5, "for": 10.0},
    ]
    d["robots"][0]["sensing"] = {"position_noise": 0.005, "latency": 0}
    d["robots"][1]["actuation"] = {"lag": 0.3}
    sc = scenario_from_dict(d)
    s, a, f = sc.sensor(), sc.actuator(), sc.fault_schedule()
    # The robot's value takes precedence; the others get the fleet's.
    assert list(s.position_noise) == [0.005, 0.002, 0.002, 0.002] and list(s.latency) == [0, 2, 2, 2] and s.seed == 7
    assert list(a.lag) == [0.1, 0.3, 0.1, 0.1] and list(a.wheel_speed_max) == [6.28] * 4
    assert [(x.robot, x.kind, x.at, x.duration, x.fraction) for x in f.faults] == [
        (2, "stop", 20.0, np.inf, 1.0),
        (2, "blind", 12.0, 3.0, 1.0),
        (2, "slow", 30.0, 10.0, 0.5),
    ]
    setup = sc.setup()
    assert (
        np.array_equal(setup.sensor.latency, s.latency)
        and setup.actuator.axle == 0.052
        and setup.faults.faults == f.faults
    )


def test_without_the_keys_the_stages_are_ideal(base):
    sc = scenario_from_dict(base)
    assert sc.sensor() is None and sc.actuator() is None and sc.fault_schedule() is None


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.update(sensing={"position_nois": 0.1}), "sensing.position_nois: unknown key"),
        (lambda d: d.update(sensing={"position_noise": -0.1}), "sensing.position_noise: must be >= 0, got -0.1"),
        (lambda d: d.update(sensing={"latency": 1.5}), "sensing.latency: must be a whole number >= 0, got 1.5"),
        (lambda d: d.update(sensing={"seed": True}), "sensing.seed: must be a whole number >= 0, got True"),
        (lambda d: d.update(actuation={"lag": "fast"}), "actuation.lag: must be a number, got 'fast'"),
        (lambda d: d.update(actuation={"wheel_speed_max": 0}), "actuation.wheel_speed_max: must be > 0, got 0"),
        (
            lambda d: (d["robot"].pop("axle"), d.update(actuation={"deadband": 0.004})),
            "actuation.deadband: needs robot.axle",
        ),
        (
            lambda d: (d["robot"].pop("wheel_radius"), d.update(actuation={"wheel_speed_max": 6.28})),
            "actuation.wheel_speed_max: needs robot.axle and robot.wheel_radius",
        ),
        (lambda d: d["robot"].update(axle=-1), "robot.axle: must be > 0, got -1"),
        (
            lambda d: d["robots"][1].update(sensing={"seed": 3}),
            r"robots\[1\].sensing.seed: unknown key \(the seed is fleet-wide",
        ),
        (lambda d: d["robots"][1].update(actuation={"lagg": 3}), r"robots\[1\].actuation.lagg: unknown key"),
        (lambda d: d["robots"][2].update(faults={"at": 1, "stop": True}), r"robots\[2\].faults: must be a list"),
        (lambda d: d["robots"][2].update(faults=[{"stop": True}]), r"robots\[2\].faults\[0\].at: missing"),
        (
            lambda d: d["robots"][2].update(faults=[{"at": 1, "stop": False}]),
            r"robots\[2\].faults\[0\].stop: must be true",
        ),
        (
            lambda d: d["robots"][2].update(faults=[{"at": 1, "stop": True, "blind": 2}]),
            r"robots\[2\].faults\[0\]: must hold exactly one of stop, blind, slow",
        ),
        (
            lambda d: d["robots"][2].update(faults=[{"at": 1, "blind": 0}]),
            r"robots\[2\].faults\[0\].blind: must be > 0",
        ),
        (
            lambda d: d["robots"][2].update(faults=[{"at": 1, "blind": 2, "for": 3}]),
            r"robots\[2\].faults\[0\].for: only a slow fault has a duration",
        ),
        (
            lambda d: d["robots"][2].update(faults=[{"at": 1, "slow": 1.5}]),
            r"robots\[2\].faults\[0\].slow: must be a fraction in \[0, 1\], got 1.5",
        ),
        (
            lambda d: d["robots"][2].update(faults=[{"at": 0, "stop": True}, {"at": -2, "slow": 0.5}]),
            r"robots\[2\].faults\[1\].at: must be >= 0, got -2",
        ),
        (
            lambda d: d["robots"][2].update(faults=[{"at": 1, "explode": True}]),
            r"robots\[2\].faults\[0\].explode: unknown key",
        ),
    ],
)
def test_every_bad_field_is_named_with_its_path(base, edit, message):
    d = copy.deepcopy(base)
    edit(d)
    with pytest.raises(ScenarioError, match=message):
        scenario_from_dict(d, source="test.yaml")


def write(tmp_path, d, name="s.yaml"):
    f = tmp_path / name
    f.write_text(yaml.safe_dump(d))
    return str(f)


def test_cftc_check_says_which_guarantees_the_faults_void(base, tmp_path, capsys):
    d = copy.deepcopy(base)
    d["robots"][0]["faults"] = [{"at": 15.0, "stop": True}]  # robot 1 dies on its lane; robot 4 follows it
    code = main(["check", write(tmp_path, d)])
    out = capsys.readouterr().out
    assert code == 1  # a predicted deadlock is a failed check
    assert "robot 1: theorem 1 void from t = 15.00 s: stops for good" in out
    assert "robot 4: predicted deadlock" in out


def test_bad_keys_exit_2_with_one_line(base, tmp_path, capsys):
    d = copy.deepcopy(base)
    d["sensing"] = {"latency": -1}
    code = main(["simulate", write(tmp_path, d), "-o", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "sensing.latency: must be a whole number >= 0, got -1" in err
    assert not (tmp_path / "out").exists()


def test_an_interrupted_run_writes_what_it_has_with_status_aborted(base, tmp_path, capsys, monkeypatch):
    from toolkit.fleet.stages import sensing

    def interrupt(self, memory, k, x, y, theta):
        if k == 200:
            raise KeyboardInterrupt
        return orig(self, memory, k, x, y, theta)

    orig = sensing.CameraSensor.measure
    monkeypatch.setattr(sensing.CameraSensor, "measure", interrupt)
    d = copy.deepcopy(base)
    d["sensing"] = {"position_noise": 0.001, "seed": 1}
    out = tmp_path / "out"
    code = main(["simulate", write(tmp_path, d), "-o", str(out)])
    assert code == 130
    m = __import__("json").loads((out / "metrics.json").read_text())
    assert m["status"] == "aborted" and "interrupted at t = 8.00 s" in m["reason"]
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert len(rows) == 1 + 200 * 4  # header + every completed sample of every robot
    assert sorted(p.name for p in out.iterdir()) == ["distances.csv", "metrics.json", "timeseries.csv"]  # no temp files


def test_progress_bar_on_a_terminal_only(monkeypatch):
    import io
    import sys

    from toolkit.cli import common

    class Tty(io.StringIO):
        def isatty(self):
            return True

    monkeypatch.setattr(sys, "stderr", io.StringIO())
    assert common._progress("run") is None  # not a terminal: silent
    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    show = common._progress("run")
    show(500, 1000)
    assert "run [###############               ]  50.0%" in tty.getvalue()


def test_timeseries_writes_the_delivered_rates_and_replays_the_run(tmp_path):
    """After A stops for good its delivered v and omega are 0, and every true pose of the
    file follows from the previous row by the exact ZOH arc of the written (delivered) rates."""
    import csv
    from pathlib import Path as FsPath

    from toolkit.cli.app import main
    from toolkit.model.unicycle import zoh_step

    f = FsPath(__file__).parent / "data" / "redteam_planned" / "18_stop_in_crossing.yaml"
    out = tmp_path / "run"
    assert main(["simulate", str(f), "-o", str(out), "--force"]) == 1  # B waits for the stopped A: a deadlock
    rows = list(csv.DictReader((out / "timeseries.csv").open()))
    a = [r for r in rows if r["robot"] == "A"]
    late = [r for r in a if float(r["t"]) >= 20.0]
    assert late and all(float(r["v"]) == 0.0 and float(r["omega"]) == 0.0 for r in late)
    assert all("v_cmd" in r for r in late)  # the command is written beside (planned: A's clock stops with it)
    T = 0.04
    for r0, r1 in zip(a[:-1], a[1:]):
        x, y, th = zoh_step(float(r0["x"]), float(r0["y"]), float(r0["theta"]), float(r0["v"]), float(r0["omega"]), T)
        assert abs(x - float(r1["x"])) < 1e-8 and abs(y - float(r1["y"])) < 1e-8


def test_timeseries_writes_the_measured_pose_where_sensing_is_not_exact(tmp_path):
    from pathlib import Path as FsPath

    from toolkit.cli.app import main

    f = FsPath(__file__).parent / "data" / "redteam_planned" / "22_noise_10mm_cross4.yaml"
    out = tmp_path / "run"
    main(["simulate", str(f), "-o", str(out), "--duration", "2"])
    head = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert {"x_meas", "y_meas", "theta_meas", "v_cmd", "omega_cmd"} <= set(head)
