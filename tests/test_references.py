"""Packed fleet references agree with each robot's own path and profile."""

import math

import numpy as np
import pytest

from toolkit import Arc, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet.references import FleetReferences, RobotReference


@pytest.fixture
def three_robots(line_arc_line_path, paper_limits):
    p2 = Path((1.0, 2.0, 1.0), [Arc(0.3, -math.pi), Line(0.2)])
    p3 = Path((-1.0, 0.5, -2.0), [Line(2.0)])
    robots = []
    for k, p in enumerate((line_arc_line_path, p2, p3)):
        lim = ProfileLimits(v_max=0.1 - 0.02 * k, omega_max=2.0, k_y=11.0, a_max=0.2 + 0.1 * k)
        robots.append(RobotReference(str(k + 1), p, plan_profile(p, lim, grid=200 + 50 * k), start_time=3.0 * k))
    return robots


def test_profile_lookup_matches_each_profile(three_robots, rng):
    refs = FleetReferences(three_robots)
    for _ in range(50):
        tau = rng.uniform(-1.0, 40.0, 3)
        s, v, a = refs.profile_at(np.maximum(tau, 0.0))
        for r, rob in enumerate(three_robots):
            s1, v1, _ = rob.profile.at_time(max(tau[r], 0.0))
            assert abs(s[r] - s1) < 1e-12 and abs(v[r] - v1) < 1e-12


def test_pose_lookup_matches_each_path(three_robots, rng):
    refs = FleetReferences(three_robots)
    for _ in range(50):
        s = rng.uniform(0.0, 1.0, 3) * refs.length
        x, y, th, kappa = refs.pose_and_curvature(s)
        for r, rob in enumerate(three_robots):
            px, py, pth = rob.path.pose(s[r])
            assert max(abs(x[r] - px), abs(y[r] - py), abs(th[r] - pth)) < 1e-13
            assert kappa[r] == rob.path.curvature(s[r])


def test_pose_of_a_time_by_robot_array(three_robots):
    refs = FleetReferences(three_robots)
    S = np.linspace(0, 1, 7)[:, None] * refs.length[None, :]
    x, y, _ = refs.pose(S)
    assert x.shape == (7, 3)
    assert np.allclose(x[-1], [r.path.end_pose[0] for r in three_robots], atol=1e-13)


def test_desired_reference_waits_for_its_start(three_robots):
    rob = three_robots[2]
    s, v, w, x, y, th = rob.desired_at(np.array([0.0, 5.9, 6.0 + 1e-9, 7.0]))
    assert v[0] == 0.0 and v[1] == 0.0 and s[0] == 0.0
    assert v[3] > 0.0
    assert np.all(w == 0.0)  # a straight path: omega_ref = kappa v_ref = 0


# ------------------------------------------------------------------ state_at on every segment kind
from toolkit.paths.chain import Clothoid, Turn, smooth_junctions  # noqa: E402


@pytest.fixture
def mixed_robots(line_arc_line_path):
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0, m_theta=0.5, a_max=0.1, alpha_max=1.5)
    paths = [
        Path((0.0, 0.0, 0.3), [Line(0.3), Turn(math.pi / 2), Clothoid(0.2, 0.0, 4.0), Arc(0.25, 1.0), Line(0.2)]),
        smooth_junctions(line_arc_line_path, 0.1),
        Path((1.0, -1.0, 2.0), [Turn(-1.0), Turn(0.5), Line(0.4), Turn(2.0)]),
    ]
    return [RobotReference(str(k), p, plan_profile(p, lim, grid=150), start_time=0.0) for k, p in enumerate(paths)]


def test_state_at_satisfies_the_unicycle_reference_model(mixed_robots, rng):
    # (2): d(x_ref, y_ref)/dtau = v_des (cos, sin)(theta_ref), d(theta_ref)/dtau = omega_des, on all kinds.
    refs = FleetReferences(mixed_robots)
    h = 1e-6
    for _ in range(200):
        tau = rng.uniform(0.0, refs.duration)
        _, x1, y1, th1, _, _ = refs.state_at(tau + h)
        _, x0, y0, th0, _, _ = refs.state_at(tau - h)
        _, _, _, th, v, w = refs.state_at(tau)
        ok = (tau > h) & (tau < refs.duration - h)
        assert np.allclose(((x1 - x0) / (2 * h))[ok], (v * np.cos(th))[ok], atol=1e-6)
        assert np.allclose(((y1 - y0) / (2 * h))[ok], (v * np.sin(th))[ok], atol=1e-6)
        assert np.allclose(((th1 - th0) / (2 * h))[ok], w[ok], atol=1e-5)


def test_state_at_matches_each_robot_and_turns_at_rest(mixed_robots):
    refs = FleetReferences(mixed_robots)
    tau = np.linspace(0, refs.duration.max(), 3001)
    for r, rob in enumerate(mixed_robots):
        s1, v1, w1, x1, y1, th1 = rob.desired_at(tau)
        for k in range(0, len(tau), 97):
            s, x, y, th, v, w = refs.state_at(np.full(refs.n, tau[k]))
            assert abs(s[r] - s1[k]) < 1e-12 and abs(v[r] - v1[k]) < 1e-12 and abs(w[r] - w1[k]) < 1e-12
            assert abs(x[r] - x1[k]) < 1e-12 and abs(y[r] - y1[k]) < 1e-12 and abs(th[r] - th1[k]) < 1e-12
    # Robot 2 starts with two turns: at rest, heading from 2 to 2 - 1 + 0.5, then drives.
    s, x, y, th, v, w = refs.state_at(np.zeros(3))
    assert th[2] == pytest.approx(2.0) and v[2] == 0 and w[2] == 0
    t_turns = mixed_robots[2].profile.t[np.flatnonzero(np.diff(mixed_robots[2].profile.s) > 0)[0]]
    _, x, y, th, v, _ = refs.state_at(np.full(3, t_turns))
    assert (x[2], y[2]) == pytest.approx((1.0, -1.0)) and th[2] == pytest.approx(1.5, abs=1e-12)
    # ... and at the end, after its last turn.
    _, x, y, th, v, w = refs.state_at(refs.duration + 1.0)
    assert th[2] == pytest.approx(3.5, abs=1e-12) and v[2] == 0 and w[2] == 0


# ------------------------------------------------------------------ Theorem 1's case 2 in simulation
def _turn_loop(W, e0, T=0.04):
    """One robot of controller (32) on a long turn on the spot at rate W; returns t, errors, and the reference."""
    from toolkit import Kostic2009
    from toolkit.model.unicycle import tracking_error, zoh_step

    ctrl = Kostic2009.paper_experiment()
    path = Path((0.0, 0.0, 0.0), [Line(0.05), Turn(6 * math.pi), Line(0.05)])
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0, m_theta=2.0 - W, a_max=0.05, alpha_max=2.0)
    prof = plan_profile(path, lim)
    refs = FleetReferences([RobotReference("r", path, prof)])
    spin = np.flatnonzero(np.diff(prof.s) == 0)
    t0 = prof.t[spin[0]]  # the turn starts: v_ref = 0 from here on
    cruise = (prof.t[spin[1]], prof.t[spin[-1]])  # omega_ref = W constant
    _, xr, yr, thr, _, _ = refs.state_at(np.array([t0]))
    x_e, y_e, th_e = e0  # robot pose = reference minus the error, in the robot frame (3)
    th = thr[0] - th_e
    x, y = xr[0] - (math.cos(th) * x_e - math.sin(th) * y_e), yr[0] - (math.sin(th) * x_e + math.cos(th) * y_e)
    ts, E = [], []
    t = t0
    while t < cruise[1]:
        _, xr, yr, thr, v_ref, w_ref = refs.state_at(np.array([t]))
        e = tracking_error(np.array([x]), np.array([y]), np.array([th]), xr, yr, thr)
        ts.append(t), E.append([float(a[0]) for a in e])
        v, w = ctrl(*e, v_ref, w_ref)
        x, y, th = (float(a[0]) for a in zoh_step(np.array([x]), np.array([y]), np.array([th]), v, w, T))
        t += T
    return np.array(ts), np.array(E), cruise, ctrl


@pytest.mark.parametrize("W", [0.8, 1.5])
def test_case_2_y_e_converges_at_the_linearised_rate(W):
    # At v_ref = 0 and omega_ref = W the loop linearises to x_e' = -k_x c_x x_e + W y_e, y_e' = -W x_e
    # (theta_e decouples), k_x c_x = (v_max - 0) * 20 = 2 /s: eigenvalues -1 +- sqrt(1 - W^2).
    from scipy.linalg import expm

    T = 0.04
    t, E, (c0, c1), ctrl = _turn_loop(W, (0.004, 0.006, 0.02), T)
    A = np.array([[-2.0, W], [-W, 0.0]])
    rate_ct = -np.max(np.linalg.eigvals(A).real)
    # The exact discrete-time linearisation of the sampled loop: (v, omega) held over T, e_xy' = S e_xy - (dv, 0).
    aug = np.zeros((3, 3))
    aug[:2, :2] = [[0.0, W], [-W, 0.0]]
    aug[0, 2] = -1.0
    F = expm(aug * T)
    M = F[:2, :2] + np.outer(F[:2, 2], [2.0, 0.0])
    mu, V = np.linalg.eig(M)
    rate_dt = -np.log(np.max(np.abs(mu))) / T
    # In M's eigen-coordinates the slowest mode's modulus decays exactly at rate_dt (no beating of a complex pair).
    m = (t > c0 + 3.0) & (t < c1 - 0.5)
    z = np.linalg.solve(V, E[m, :2].T)
    r = np.max(np.abs(z), axis=0)
    slope = -np.polyfit(t[m] - t[m][0], np.log(r), 1)[0]
    assert slope == pytest.approx(rate_dt, rel=0.02)
    assert slope == pytest.approx(rate_ct, rel=0.05)
    # y_e converges, as case 2 promises (v_ref = 0 here: case 1's argument (25)-(26) does not apply).
    assert abs(E[-1, 1]) < 1e-3 * 0.006 and abs(E[-1, 0]) < 1e-3 * 0.004


# ------------------------------------------------------------------ end to end: profile, check, simulate, report
@pytest.mark.slow
def test_all_segment_kinds_end_to_end(tmp_path, capsys):
    import json

    import yaml

    import toolkit.report as report
    from toolkit.cli import main
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.check import desired_check as _check

    path = {
        "start": [0, 0, 0],
        "segments": [
            {"line": 0.3},
            {"turn": {"angle": 90}},
            {"clothoid": {"length": 0.1, "curvature": [0, 5]}},
            {"arc": {"radius": 0.2, "angle": 45}},
            {"line": 0.2},
        ],
        "smooth": 0.05,
    }
    (tmp_path / "p.yaml").write_text(yaml.safe_dump(path))
    for solver in ("sweep", "casadi"):
        assert (
            main(
                [
                    "profile",
                    str(tmp_path / "p.yaml"),
                    "--v-max",
                    "0.1",
                    "--omega-max",
                    "2",
                    "--k-y",
                    "11",
                    "--m-theta",
                    "0.5",
                    "--a-max",
                    "0.05",
                    "--alpha-max",
                    "1",
                    "--solver",
                    solver,
                    "-o",
                    str(tmp_path / f"{solver}.json"),
                ]
            )
            == 0
        )
        prof = json.loads((tmp_path / f"{solver}.json").read_text())
        # 90 deg at alpha_max = 1 never reaches omega_max - m_theta = 1.5: the peak is sqrt(angle alpha_max).
        assert max(abs(w) for w in prof["omega_turn"]) == pytest.approx(math.sqrt(math.pi / 2 * 1.0), rel=1e-12)
    capsys.readouterr()
    assert main(["check", "warehouse-turns"]) == 0
    out = capsys.readouterr().out
    assert out.count(" s: case 2: ") == 3
    out_dir = tmp_path / "run"
    assert main(["simulate", "warehouse-turns", "-o", str(out_dir)]) == 0
    m = json.loads((out_dir / "metrics.json").read_text())
    assert m["collisions"] == [] and all(m["completed"].values())
    # The coordinated references keep the case 2 intervals, and the tracking error is small through the turns.
    assert all(any(c["case"] == 2 for c in r["intervals"]) for r in m["theorem1"]["robots"])
    assert max(m["final_position_error"].values()) < 1e-4
    sc = load_scenario("warehouse-turns")
    text = report.proof_map_markdown([(sc.name, _check(sc))])
    assert text.count("| 2 | `paper-32/eq27` |") == 3


def test_state_at_clips_the_clock(mixed_robots):
    refs = FleetReferences(mixed_robots)
    below, at0 = refs.state_at(np.full(3, -5.0)), refs.state_at(np.zeros(3))
    for a, b in zip(below, at0):
        assert np.array_equal(a, b)


@pytest.mark.parametrize(
    "profile",
    [
        {"constant": 0.04, "a_max": 0.05, "m_theta": 0.5},
        {"segments": [0.03, 0.05, 0.04, 0.05, 0.03], "m_theta": 0.5, "alpha_max": 1.0},
        {"optimal": {"a_max": 0.05, "m_theta": 0.5, "alpha_max": 1.0}},
    ],
)
def test_every_profile_kind_accepts_turns_and_clothoids(profile):
    from toolkit.scenarios.schema import scenario_from_dict

    path = {
        "start": [0, 0, 0],
        "segments": [
            {"line": 0.3},
            {"turn": {"angle": 90}},
            {"line": 0.2},
            {"clothoid": {"length": 0.1, "curvature": [0, 4]}},
            {"arc": {"radius": 0.25, "angle": 60}},
            {"line": 0.2},
        ],
    }
    sc = scenario_from_dict({"robots": [{"name": "a", "path": path, "profile": profile}]})
    prof = sc.robots[0].profile
    assert prof.has_turns and np.max(np.abs(prof.w)) <= 1.5 + 1e-12
    rep_w = sc.references().desired(np.linspace(0, prof.traversal_time, 2001))[2]
    assert np.max(np.abs(rep_w)) < 2.0


@pytest.mark.parametrize(
    "seg,msg",
    [
        ({"turn": {"angle": 0}}, r"robots\[0\]\.path\.segments\[1\]\.turn\.angle: must be nonzero, got 0"),
        (
            {"clothoid": {"length": 0.1, "curvature": [0, "x"]}},
            r"robots\[0\]\.path\.segments\[1\]\.clothoid\.curvature\[1\]: must be a number",
        ),
    ],
)
def test_scenario_errors_name_the_segment_field(seg, msg):
    from toolkit.errors import ScenarioError
    from toolkit.scenarios.schema import scenario_from_dict

    path = {"start": [0, 0, 0], "segments": [{"line": 0.3}, seg, {"line": 0.2}]}
    with pytest.raises(ScenarioError, match=msg):
        scenario_from_dict({"robots": [{"name": "a", "path": path, "profile": {"constant": 0.04}}]})


def test_case_figures_shade_exactly_the_reported_intervals():
    from matplotlib.patches import Circle

    from toolkit.fleet import simulate
    from toolkit.report import plotting
    from toolkit.scenarios.schema import load_scenario

    sc = load_scenario("warehouse-turns")
    res = simulate(sc.setup(duration=14.0))
    fig = plotting.omega_cases_figure(res, res.coordinated, "t")
    axes = [ax for ax in fig.axes if ax.get_ylabel().startswith("omega_ref")]
    assert len(axes) == 3
    for r, ax in enumerate(axes):
        spans = [p for p in ax.patches]
        assert len(spans) == len(res.coordinated.robots[r].intervals)
        line = next(ln for ln in ax.get_lines() if ln.get_label() == "omega_ref")
        assert np.array_equal(line.get_ydata(), res.omega_ref[:, r])
    assert any(c.case == 2 for rv in res.coordinated.robots for c in rv.intervals)
    fig2 = plotting.segment_paths_figure([r.path for r in sc.robots], sc.diameter, "p", names=sc.names)
    rings = [p for p in fig2.axes[0].patches if isinstance(p, Circle)]
    assert len(rings) == sum(int(np.count_nonzero(r.path.table.spin)) for r in sc.robots) == 3
