"""Time-stamped trajectories: ZOH-held inputs, exact poses, CSV in both forms, refusals naming the row."""

import math

import numpy as np
import pytest
import yaml

from toolkit.cli import main
from toolkit.errors import FileFormatError, PathError
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.model.unicycle import zoh_step
from toolkit.paths.trajectory import load_trajectory_csv, trajectory_from_poses, trajectory_from_velocities


def _inputs():
    t = np.round(np.arange(0, 12.01, 0.1), 10)
    v = 0.04 * np.clip(np.minimum(t, 12 - t) / 2, 0, 1)  # ramps from and to rest
    v = np.where((t > 5) & (t < 7), 0.0, v)  # a stop ...
    w = np.where((t > 5) & (t < 7), 0.6 * np.sin(np.pi * (t - 5) / 2) ** 2, 0.3 * np.sin(t))  # ... turning on the spot
    return t, v, w


def test_poses_are_the_exact_zoh_integral_and_reference_satisfies_2():
    t, v, w = _inputs()
    tr = trajectory_from_velocities(t, v, w, (0.5, -0.2, 0.4))
    x, y, th = 0.5, -0.2, 0.4
    for k in range(len(t) - 1):
        x, y, th = zoh_step(x, y, th, v[k], w[k], t[k + 1] - t[k])
        assert abs(tr.x[k + 1] - x) < 1e-15 and abs(tr.y[k + 1] - y) < 1e-15 and abs(tr.theta[k + 1] - th) < 1e-15
    path = tr.path()
    refs = FleetReferences([RobotReference("a", path, tr.profile(path))])
    # The reference hits every sample pose ...
    for k in range(len(t)):
        _, xr, yr, thr, vd, wd = refs.state_at(np.array([t[k]]))
        assert abs(xr[0] - tr.x[k]) < 1e-12 and abs(yr[0] - tr.y[k]) < 1e-12 and abs(thr[0] - tr.theta[k]) < 1e-12
    # ... and between samples it is the ZOH motion with the held (v, omega): (2) holds exactly.
    for k in range(0, len(t) - 1, 7):
        h = 0.37 * (t[k + 1] - t[k])
        _, xr, yr, thr, vd, wd = refs.state_at(np.array([t[k] + h]))
        want = zoh_step(tr.x[k], tr.y[k], tr.theta[k], v[k], w[k], h)
        assert np.allclose([xr[0], yr[0], thr[0]], want, atol=1e-12)
        assert vd[0] == pytest.approx(v[k], abs=1e-15) and wd[0] == pytest.approx(w[k], abs=1e-12)


def test_poses_round_trip_to_the_inputs():
    t, v, w = _inputs()
    tr = trajectory_from_velocities(t, v, w, (0.0, 0.0, 3.0))
    back = trajectory_from_poses(t, tr.x, tr.y, np.mod(tr.theta + np.pi, 2 * np.pi) - np.pi)  # wrapped headings
    assert np.allclose(back.v, v[:-1], atol=1e-13) and np.allclose(back.omega, w[:-1], atol=1e-12)
    assert back.pose_residual < 1e-12


@pytest.mark.parametrize(
    "edit,msg",
    [
        (lambda x, y, th: y.__setitem__(30, y[30] + 0.01), r"row 30: a sideways step: .* m across the heading"),
        (
            lambda x, y, th: (
                x.__setitem__(slice(80, None), x[80:] + 0.5 * np.cos(0.5 * (th[79] + th[80]))),
                y.__setitem__(slice(80, None), y[80:] + 0.5 * np.sin(0.5 * (th[79] + th[80]))),
            ),
            r"row 80: a jump: v = 5\.\d+ m/s exceeds v_max = 0.1 m/s to reach this pose",
        ),
        (
            lambda x, y, th: (
                x.__setitem__(20, x[19] - 0.01 * math.cos(th[19])),
                y.__setitem__(20, y[19] - 0.01 * math.sin(th[19])),
                th.__setitem__(20, th[19]),
            ),
            r"row 20: a backward step of 0.01 m",
        ),
        (lambda x, y, th: th.__setitem__(slice(50, None), th[50:] + 0.5), r"row 50: a sideways step"),
    ],
)
def test_infeasible_pose_trajectories_are_refused_naming_the_row(edit, msg):
    t, v, w = _inputs()
    tr = trajectory_from_velocities(t, v, w, (0.0, 0.0, 0.0))
    x, y, th = tr.x.copy(), tr.y.copy(), tr.theta.copy()
    edit(x, y, th)
    with pytest.raises(PathError, match=msg):
        trajectory_from_poses(t, x, y, th, v_max=0.1, omega_max=2.0)


def test_bad_times_and_inputs_are_refused():
    with pytest.raises(PathError, match=r"row 2: t must increase, got 0.1 s after 0.2 s"):
        trajectory_from_velocities([0, 0.2, 0.1], [0.1, 0.1, 0.1], [0, 0, 0], (0, 0, 0))
    with pytest.raises(PathError, match=r"row 1: a jump: \|omega\| = 3 rad/s exceeds omega_max = 2 rad/s"):
        trajectory_from_velocities([0, 1, 2, 3], [0.05, 0.0, 0.05, 0], [0, 3, 0, 0], (0, 0, 0), omega_max=2.0)
    with pytest.raises(PathError, match=r"row 0: v must be >= 0"):
        trajectory_from_velocities([0, 1], [-0.1, 0], [0, 0], (0, 0, 0))


def _write_csv(path, header, cols):
    rows = [",".join(f"{c:.17g}" for c in r) for r in zip(*cols)]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")


def test_csv_in_both_forms_gives_the_same_reference(tmp_path):
    t, v, w = _inputs()
    _write_csv(tmp_path / "vw.csv", "t,v,omega", (t, v, w))
    a = load_trajectory_csv(tmp_path / "vw.csv", start=(0.1, 0.2, 0.3))
    _write_csv(tmp_path / "pose.csv", "t,x,y,theta", (t, a.x, a.y, a.theta))
    b = load_trajectory_csv(tmp_path / "pose.csv")
    assert np.allclose(a.x, b.x, atol=1e-13) and np.allclose(a.theta, b.theta, atol=1e-13)
    with pytest.raises(FileFormatError, match=r"needs a start pose"):
        load_trajectory_csv(tmp_path / "vw.csv")
    (tmp_path / "bad.csv").write_text("t,x,y\n0,0,0\n")
    with pytest.raises(FileFormatError, match=r"header must be t,x,y,theta or t,v,omega, got 't,x,y'"):
        load_trajectory_csv(tmp_path / "bad.csv")
    (tmp_path / "bad2.csv").write_text("t,v,omega\n0,0.1,0\n1,abc,0\n")
    with pytest.raises(FileFormatError, match=r"row 1: not numbers"):
        load_trajectory_csv(tmp_path / "bad2.csv", start=(0, 0, 0))


def _scenario(tmp_path, csv_name):
    d = {
        "name": "traj",
        "duration": 20,
        "robots": [
            {"name": "csv", "trajectory": {"file": csv_name, "start": [0.0, 0.0, 0.0]}},
            {
                "name": "path",
                "path": {"start": [0.0, 1.0, 0.0], "segments": [{"line": 0.3}, {"turn": {"angle": 90}}, {"line": 0.2}]},
                "profile": {"constant": 0.04, "a_max": 0.05, "m_theta": 1.0},
            },
        ],
    }
    f = tmp_path / "traj.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


def test_cftc_check_accepts_csv_trajectories_with_case_2_intervals(tmp_path, capsys):
    t, v, w = _inputs()
    _write_csv(tmp_path / "vw.csv", "t,v,omega", (t, v, w))
    code = main(["check", str(_scenario(tmp_path, "vw.csv"))])
    out = capsys.readouterr().out
    assert code == 0 and "HOLD" in out
    robot_csv = out.split("robot csv:")[1].split("robot path:")[0]
    assert " s: case 2: " in robot_csv and " s: case 1: " in robot_csv
    assert "case 2" in out.split("robot path:")[1]


def test_cftc_check_refuses_an_infeasible_csv_in_one_line(tmp_path, capsys):
    t, v, w = _inputs()
    tr = trajectory_from_velocities(t, v, w, (0.0, 0.0, 0.0))
    y = tr.y.copy()
    y[42] += 0.02
    _write_csv(tmp_path / "pose.csv", "t,x,y,theta", (t, tr.x, y, tr.theta))
    code = main(["check", str(_scenario(tmp_path, "pose.csv"))])
    cap = capsys.readouterr()
    assert code == 2 and cap.out == ""
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and "robots[0].trajectory" in lines[0] and "row 42: a sideways step" in lines[0]
