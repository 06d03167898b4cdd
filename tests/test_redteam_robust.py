"""Tests of the robust-tube adversary of issue 35 (tests/data/redteam_robust.py).

They test the adversary itself, independently of the toolkit: its model of the sampled loop (exact ZOH against
RK4 of (1), the sampled decrease of V (19) without noise, the delay bookkeeping), its strength (bang-bang at
least as strong as random noise; the continuous-time tube and a noise-halved or delay-blind level are broken
with replayable counterexamples) and its honesty (a generous level is not broken; counterexamples replay and
are admissible).
"""

import importlib.util
import math
import pathlib
import sys

import numpy as np
import pytest

DATA = pathlib.Path(__file__).parent / "data"


def _load():
    spec = importlib.util.spec_from_file_location("cftc_redteam_robust", DATA / "redteam_robust.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_redteam_robust"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


RR = _load()
G = RR.PAPER
T = 0.04
CAMERA = dict(eps_p=0.005, eps_theta=0.02)
E0_PAPER = (0.03, 0.03, math.radians(15))


def _rk4_hold(pose, v, w, tau, n):
    """RK4 of (1) with (v, omega) held, n sub-steps (scalar math)."""
    x, y, th = pose
    h = tau / n

    def f(th_):
        return v * math.cos(th_), v * math.sin(th_), w

    for _ in range(n):
        k1 = f(th)
        k2 = f(th + 0.5 * h * k1[2])
        k3 = f(th + 0.5 * h * k2[2])
        k4 = f(th + h * k3[2])
        x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        th += h * w
    return np.array((x, y, th))


def _run(ref, delay=0, e0=(0.0, 0.0, 0.0), noise=None, model="current", Ts=T):
    loop = RR._Loop(ref, G, Ts, delay, model)
    p0 = RR.pose_from_error(ref.pose[0], np.asarray(e0, float))
    noise = np.zeros((1, ref.n_steps, 3)) if noise is None else noise
    poses, V, _ = loop.run(p0, noise)
    return poses[0], V[0]


# ------------------------------------------------------------------ the model
def test_gains_match_the_toolkits_paper_controller():
    from toolkit import Kostic2009

    assert RR.Gains.from_toolkit(Kostic2009.paper_experiment()) == G
    with pytest.raises(ValueError, match="k_xy"):
        RR.Gains(k_xy=0.0)
    with pytest.raises(ValueError, match="saturation"):
        RR.Gains(saturation="atan")


@pytest.mark.parametrize("w", [0.0, 1e-13, 1e-7, -0.5, 1.7, -2.0])
def test_zoh_step_is_the_exact_solution_of_the_unicycle(w):
    rng = np.random.default_rng(3)
    for _ in range(5):
        pose = rng.uniform((-1, -1, -math.pi), (1, 1, math.pi))
        v = rng.uniform(-0.1, 0.1)
        exact = RR.zoh_step(pose, v, w, T)
        assert np.max(np.abs(exact - _rk4_hold(pose, v, w, T, 400))) < 1e-9


def test_noise_free_loop_is_the_exact_sampled_data_loop():
    """The whole closed loop (eps = 0, d = 0) against the same loop integrated with RK4 over each held sample."""
    ref = RR.line_arc_line()
    poses, _ = _run(ref, e0=E0_PAPER)
    pose = poses[0].copy()
    worst = 0.0
    for k in range(ref.n_steps):
        v, w = RR.control(RR.tracking_error(pose, ref.pose[k]), ref.v_ref[k], ref.omega_ref[k], G)
        pose = _rk4_hold(pose, float(v), float(w), T, 20)
        worst = max(worst, np.max(np.abs(pose - poses[k + 1])))
    assert worst < 1e-9


def test_reference_helpers_are_exact_and_inconsistent_references_are_refused():
    ref = RR.line_arc_line()
    assert RR.as_reference(ref, T) is ref
    end = ref.pose[-1]
    # line 0.5 m east, a quarter arc of radius 0.2 (rounded to whole samples), line 0.5 m north
    turn = ref.omega_ref[ref.omega_ref > 0].size * 0.5 * T
    assert abs(end[2] - turn) < 1e-12 and abs(turn - math.pi / 2) < 0.5 * 0.5 * T
    bad = RR.Reference(
        ref.t, ref.x_ref + 1e-6 * np.arange(ref.t.size), ref.y_ref, ref.theta_ref, ref.v_ref, ref.omega_ref
    )
    with pytest.raises(ValueError, match="exact ZOH"):
        RR.as_reference(bad, T)
    fast = RR.reference_from_segments([(10, 0.1, 1.0)], T)  # k_theta = 2 - 1 - 1.1 < 0
    with pytest.raises(ValueError, match="18c"):
        RR.adversary(fast, G, T, 0.0, 0.0, 0)


@pytest.mark.parametrize("Ts", [0.01, 0.005])
def test_noise_free_sampled_V_is_non_increasing_up_to_T_squared(Ts):
    """Theorem 1's dV/dt <= 0 (20) survives sampling up to O(T^2) per step, along line-arc-line at 0.1 m/s."""
    ref = RR.line_arc_line(T=Ts)
    _, V = _run(ref, e0=E0_PAPER, Ts=Ts)
    dV = np.diff(V)
    assert dV.max() <= 1e-3 * Ts**2
    assert V[-1] < V[0]
    assert np.sum(dV[dV > 0]) <= 1e-3 * Ts  # N = O(1/T) steps of O(T^2)


def test_delay_models_differ_as_documented():
    """Noise-free from e0 = 0: a pure input delay ('consistent') tracks the first line exactly; a delayed
    measurement against the current reference ('current') sees the d-sample lag and leaves the reference."""
    ref = RR.line_arc_line(v=0.05)
    n_line = int(np.argmax(ref.omega_ref > 0))
    _, V_consistent = _run(ref, delay=2, model="consistent")
    _, V_current = _run(ref, delay=2, model="current")
    assert np.max(V_consistent[: n_line + 1]) < 1e-20
    assert np.max(V_consistent) > 1e-8  # the turn is started d samples late
    assert np.max(V_current[:n_line]) > 1e-6
    _, V0 = _run(ref, delay=0)
    assert np.max(V0) < 1e-20


# ------------------------------------------------------------------ the adversary
def test_counterexamples_replay_exactly_and_are_admissible():
    ref = RR.line_arc_line(v=0.05)
    res = RR.adversary(ref, G, T, **CAMERA, delay=1, e0=(0.002, 0.0, 0.0), strategies=("greedy", "constant"))
    for name in ("greedy", "constant"):
        one = RR.with_worst(res, name)
        traj = RR.replay(one)
        assert np.array_equal(traj.V, one.V)
        assert np.hypot(one.noise[:, 0], one.noise[:, 1]).max() <= CAMERA["eps_p"] * (1 + 1e-12)
        assert np.abs(one.noise[:, 2]).max() <= CAMERA["eps_theta"]
        assert np.allclose(traj.measured - traj.pose[np.maximum(np.arange(ref.n_steps) - 1, 0)], one.noise)
    with pytest.raises(ValueError, match="admissible"):
        RR.replay(res, noise=res.noise * 1.01)


def test_bang_bang_is_at_least_as_strong_as_random_noise():
    ref = RR.line_arc_line(v=0.05)
    greedy = RR.adversary(ref, G, T, **CAMERA, delay=1, strategies=("greedy",)).max_V
    for seed in range(4):
        rand = RR.adversary(ref, G, T, **CAMERA, delay=1, strategies=("random_boundary", "random_ball"), seed=seed)
        assert greedy >= rand.max_V
    assert greedy > 2 * rand.max_V


@pytest.mark.parametrize("delay", [0, 1])
def test_noise_breaks_the_continuous_time_tube(delay):
    """From a small e0 the 5 mm / 0.02 rad camera lifts V above V(0): {V <= V(0)} of (20) is not robust."""
    ref = RR.line_arc_line(v=0.05)
    e0 = (0.002, 0.002, 0.01)
    res = RR.adversary(ref, G, T, **CAMERA, delay=delay, e0=e0, strategies=("greedy",))
    c = RR.naive_tube_level(e0, 0.0, 0.0, G)  # the certificate that ignores noise
    assert c == pytest.approx(res.V0, rel=1e-12)
    breach = RR.breaks(c, res)
    assert breach and breach.value > 2 * c
    traj = RR.replay(res)
    k = breach.index
    if breach.between:
        assert traj.V_between[k].max() > c and np.all(traj.V[: k + 1] <= c * (1 + 1e-12))
    else:
        assert traj.V[k] > c and np.all(traj.V[:k] <= c * (1 + 1e-12))
        assert np.all(traj.V_between[:k] <= c * (1 + 1e-12))


@pytest.mark.slow
def test_wrong_levels_are_caught_and_a_generous_level_is_not():
    ref = RR.line_arc_line(v=0.05)
    kw = dict(gains=G, T=T, **CAMERA, e0=(0.0, 0.0, 0.0))
    res = RR.adversary(ref, delay=3, strategies=("greedy", "constant", "delay_flip"), **kw)
    halved = RR.naive_tube_level((0, 0, 0), **CAMERA, gains=G, delay=3, T=T, v_ref_max=0.05, noise_factor=0.5)
    blind = RR.naive_tube_level((0, 0, 0), **CAMERA, gains=G, delay=0)
    assert halved < blind or blind < halved  # two different wrong levels
    assert RR.breaks(halved, res) and RR.breaks(blind, res)
    # a different seed and strategy set does not break 10x the worst found
    other = RR.adversary(ref, delay=3, strategies=("random_boundary", "random_ball", "receding2"), seed=7, **kw)
    assert not RR.breaks(10 * max(res.max_V, other.max_V), other)
    assert not RR.breaks(10 * res.max_V, res)
    assert RR.breaks(res.max_V * (1 - 1e-9), res)


def test_coordinate_ascent_never_loses_what_it_starts_from():
    ref = RR.reference_from_segments([(40, 0.05, 0.0), (40, 0.05, 0.25)], T)
    res = RR.adversary(ref, G, T, **CAMERA, delay=1, strategies=("constant", "coordinate_ascent"), ca_window=15)
    assert res.attacks["coordinate_ascent"].max_V >= res.attacks["constant"].max_V


def test_the_worst_is_the_largest_attack_and_all_delays_includes_the_maximum():
    ref = RR.line_arc_line(v=0.05, line=0.2)
    res = RR.adversary(ref, G, T, **CAMERA, delay=2, strategies=("greedy", "constant"), all_delays=True)
    assert res.max_V == max(a.max_V for a in res.attacks.values())
    only = RR.adversary(ref, G, T, **CAMERA, delay=2, strategies=("greedy", "constant"))
    assert res.max_V >= only.max_V


def test_tube_radius_is_the_level_set_of_V():
    rho, theta = RR.tube_radius(0.01, G)
    assert RR.lyapunov(np.array([rho, 0.0, 0.0]), G) == pytest.approx(0.01, rel=1e-12)
    assert RR.lyapunov(np.array([0.0, 0.0, theta]), G) == pytest.approx(0.01, rel=1e-12)


# ------------------------------------------------------------------ what the adversary finds on the law (32)
def test_at_rest_the_zigzag_walks_y_e_without_bound_in_time():
    """At rest (15b) has no y_e feedback: flipping (eps_p, eps_theta) walks y_e, so no time-independent tube."""
    ref = RR.at_rest(duration=60)
    res = RR.adversary(ref, G, T, **CAMERA, delay=1, strategies=("rest_zigzag",))
    traj = RR.replay(res)
    y = np.abs(traj.error[:, 1])
    quarter = ref.n_steps // 4
    assert y[quarter] < y[2 * quarter] < y[3 * quarter] < y[-1]
    assert y[-1] > 1e-3  # beyond the 5 mm / 0.02 rad box's own y_e (about eps_p eps_theta = 0.1 mm)


def test_at_v_max_the_lag_grows_without_bound_in_time():
    """At v_ref = v_max, k_x = 0 (32a): the robot cannot catch up a lag, and bang-bang noise keeps adding one."""
    ref = RR.reference_from_segments([(750, 0.1, 0.0)], T)
    res = RR.adversary(ref, G, T, **CAMERA, delay=1, strategies=("greedy",))
    V = res.V
    assert 0 < V[250] < V[500] < V[750]
    assert V[750] - V[500] > 0.5 * (V[500] - V[250])  # not levelling off
    assert res.max_exy > 0.03  # 3 cm of lag from a 5 mm camera
