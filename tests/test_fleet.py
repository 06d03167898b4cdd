"""The harness: the paper's experiments, penalties on the lower priority, collisions between samples."""

import math

import numpy as np
import pytest

from toolkit import Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet import FleetSetup, simulate, track
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.fleet.stages.collisions import min_distance_between_samples
from toolkit.model.unicycle import zoh_step
from toolkit.scenarios.schema import load_scenario


@pytest.fixture(scope="module")
def exp1():
    return simulate(load_scenario("paper-exp1").setup())


@pytest.fixture(scope="module")
def exp2():
    return simulate(load_scenario("paper-exp2").setup())


def test_exp1_robots_1_and_2_collide_near_27_s(exp1):
    assert [set(c.robots) for c in exp1.collisions] == [{"1", "2"}]
    assert 25.0 <= exp1.collisions[0].time <= 29.0


def test_exp2_no_collision_and_every_path_completed(exp2):
    assert exp2.collisions == ()
    assert exp2.min_distance > 0
    assert all(exp2.completed.values())


def test_inputs_respect_14_in_both_experiments(exp1, exp2):
    for res in (exp1, exp2):
        assert np.max(np.abs(res.v)) <= 0.1 and np.max(np.abs(res.omega)) <= 2.0
        assert res.coordinated.holds


def test_coordination_slows_only_the_robot_that_yields(exp1, exp2):
    # v_ref = v_des * penalty: robot 2 has priority over 1 at the crossing and is never slowed.
    i1, i2 = exp2.names.index("1"), exp2.names.index("2")
    assert np.all(exp2.v_ref[:, i2] == exp2.v_des[:, i2])
    slowed = exp2.v_ref[:, i1] < exp2.v_des[:, i1] - 1e-12
    assert slowed.any()
    assert np.all(exp2.v_ref <= exp2.v_des + 1e-15)
    assert np.all(exp1.v_ref == exp1.v_des)  # no coordination: the references are the desired ones


def test_reference_poses_lie_on_the_paths(exp2):
    sc = load_scenario("paper-exp2")
    for r, rob in enumerate(sc.robots):
        x, y, th = rob.path.pose(exp2.s[:-1, r])
        assert np.max(np.abs(x - exp2.x_ref[:, r])) < 1e-12
        assert np.max(np.abs(y - exp2.y_ref[:, r])) < 1e-12


def two_robot_setup(x0, y0, th0, coordination=False, ranks=None, speed=0.05, T=0.04, duration=6.0):
    lim = ProfileLimits(v_max=speed, omega_max=1e9, m_x=0.0, a_max=10.0, v_start=speed, v_end=speed)
    robots = []
    for k in range(2):
        p = Path((x0[k], y0[k], th0[k]), [Line(speed * duration * 1.2)])
        robots.append(RobotReference(str(k + 1), p, plan_profile(p, lim, grid=10)))
    return FleetSetup(
        references=FleetReferences(robots),
        controller=Kostic2009.paper_experiment(),
        diameter=0.07,
        sample_time=T,
        duration=duration,
        initial_pose=(np.array(x0), np.array(y0), np.array(th0)),
        coordination=coordination,
        gamma=0.1,
        ranks=ranks,
    )


def test_collision_found_between_samples():
    # Two robots cross at right angles with a long sample: at every sample they are apart,
    # between two samples they overlap; the harness must see it.
    # At 0.09 m/s robot 1 is at the crossing at t = 10 s, robot 2 at t = 11 s: their centres come
    # within 0.09/sqrt(2) = 0.064 m < D at t = 10.5 s, but with T = 2 s every sample sees >= 0.09 m.
    setup = two_robot_setup([-0.9, 0.0], [0.0, -0.99], [0.0, math.pi / 2], speed=0.09, T=2.0, duration=20.0)
    res = simulate(setup)
    at_samples = res.pair_distance[:, 0].min()
    assert at_samples > 0.015, "the test must be one that samples alone miss"
    assert len(res.collisions) == 1
    assert res.min_distance == pytest.approx(0.09 / math.sqrt(2) - 0.07, abs=2e-4)
    # Entry when |p1 - p2| = D: 0.09^2 ((t-10)^2 + (t-11)^2) = 0.07^2, the earlier root.
    disc = math.sqrt(2 * (0.07 / 0.09) ** 2 - 1)
    assert res.collisions[0].time == pytest.approx(10.5 - disc / 2, abs=1e-3)


def test_min_distance_between_samples_matches_dense_sampling(rng):
    for _ in range(20):
        x, y = rng.uniform(-0.1, 0.1, 2), rng.uniform(-0.1, 0.1, 2)
        th, v, w = rng.uniform(-3, 3, 2), rng.uniform(-0.1, 0.1, 2), rng.uniform(-2, 2, 2)
        d, when = min_distance_between_samples(x, y, th, v, w, np.array([0]), np.array([1]), 0.5)
        h = np.linspace(0, 0.5, 20001)[:, None]
        xa, ya, _ = zoh_step(x[0], y[0], th[0], v[0], w[0], h)
        xb, yb, _ = zoh_step(x[1], y[1], th[1], v[1], w[1], h)
        dense = np.hypot(xa - xb, ya - yb).min()
        assert abs(d[0] - dense) < 2e-4  # the parabolic refinement errs, if at all, on the safe side


def test_explicit_priorities_penalise_the_lower_rank():
    # Head-on on one lane: with ranks, robot 2 (rank 1) stops for robot 1 (rank 0).
    setup = two_robot_setup([0.0, 0.6], [0.0, 0.0], [0.0, math.pi], coordination=True, ranks=np.array([0, 1]))
    res = simulate(setup)
    assert np.all(res.v_ref[:, 0] == res.v_des[:, 0])
    assert res.v_ref[:, 1].min() < 0.01


def test_harness_matches_batched_tracking_without_coordination():
    sc = load_scenario("paper-exp1")
    res = simulate(sc.setup(duration=20.0))
    (X, Y, TH), (V, W) = track(
        sc.controller,
        res.x_ref,
        res.y_ref,
        res.theta_ref,
        res.v_ref,
        res.omega_ref,
        (res.x[0], res.y[0], res.theta[0]),
        sc.sample_time,
    )
    assert np.max(np.abs(X - res.x)) < 1e-12 and np.max(np.abs(V - res.v)) < 1e-15


def test_summary_recording_gives_the_same_metrics(exp2):
    sc = load_scenario("paper-exp2")
    small = simulate(sc.setup(record="summary"))
    for a, b in zip(small.coordinated.robots, exp2.coordinated.robots):  # online (blocked) check = full check
        assert (a.max_abs_v_ref, a.max_abs_omega_ref, a.min_k_x, a.min_k_theta) == (
            b.max_abs_v_ref,
            b.max_abs_omega_ref,
            b.min_k_x,
            b.min_k_theta,
        )
        assert a.lipschitz_v_ref == pytest.approx(b.lipschitz_v_ref, rel=1e-12)
    assert small.collisions == exp2.collisions
    assert small.min_distance == exp2.min_distance
    assert small.completed == exp2.completed
    assert np.allclose(small.v[0], np.max(np.abs(exp2.v), axis=0), rtol=0, atol=0)
    assert small.coordinated.holds == exp2.coordinated.holds


def test_stop_on_collision_ends_the_run():
    sc = load_scenario("paper-exp1")
    res = simulate(sc.setup(stop_on_collision=True))
    assert res.status == "collided"
    assert res.t[-1] < 28.0 and len(res.collisions) == 1


def test_a_robot_held_for_ever_is_reported_as_deadlock():
    # Robot 1 (higher priority) parks on the lane after 0.1 m; robot 2 follows it on the same lane and
    # wants to drive 1 m: the penalty holds it behind the parked robot until the end.
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    p1, p2 = Path((0.2, 0.0, 0.0), [Line(0.1)]), Path((0.0, 0.0, 0.0), [Line(1.0)])
    refs = FleetReferences(
        [
            RobotReference("1", p1, plan_profile(p1, lim, grid=20)),
            RobotReference("2", p2, plan_profile(p2, lim, grid=50)),
        ]
    )
    setup = FleetSetup(
        references=refs,
        controller=Kostic2009.paper_experiment(),
        diameter=0.07,
        sample_time=0.04,
        duration=20.0,
        initial_pose=(np.array([0.2, 0.0]), np.zeros(2), np.zeros(2)),
        coordination=True,
        gamma=0.1,
        ranks=np.array([0, 1]),
    )
    res = simulate(setup)
    assert res.status == "deadlock" and res.collisions == ()
    assert res.longest_stop["2"] > 10.0 and res.longest_stop["1"] == 0.0
    assert res.completed == {"1": True, "2": False}


def test_exp2_waits_are_short(exp2):
    assert max(exp2.longest_stop.values()) < 5.0


def test_online_check_finds_the_first_violation_across_blocks():
    from toolkit.fleet.online import OnlineCheck as _OnlineCheck

    ctrl = Kostic2009.paper_experiment()
    chk = _OnlineCheck(ctrl, 2, 0.04, a_ref_max=1.0)
    for k in range(200):
        v = np.array([0.05, 0.12 if k >= 130 else 0.05])  # robot 2 exceeds v_max from sample 130 (a jump too)
        chk.update(k * 0.04, v, np.zeros(2), v, np.zeros(2))
    rep = chk.report(["a", "b"])
    assert rep.robots[0].violations == ()
    hyps = {v.hypothesis: v.time for v in rep.robots[1].violations}
    assert hyps["|v_ref| < v_max"] == pytest.approx(130 * 0.04)
    assert hyps["v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)"] == pytest.approx(129 * 0.04)
    assert rep.settings["samples"] == 200


def test_theta_ref_follows_the_clock_through_turns_on_the_spot():
    # On a turn the heading of the reference moves while s stands still: rebuilt from s alone it would lag by
    # the turn's angle. Recorded clocks give the reference the controller tracked, so the heading error of a
    # converged robot stays small through every turn.
    from toolkit.model.unicycle import wrap_angle
    from toolkit.scenarios.schema import load_scenario

    sc = load_scenario("warehouse-turns")
    res = simulate(sc.setup())
    err = np.abs(wrap_angle(res.theta[: len(res.v)] - res.theta_ref))
    late = res.t[: len(res.v)] > 5.0
    s = res.s[: len(res.v)]
    turning = late[:, None] & (np.abs(res.omega_ref) > 0.1) & (np.abs(np.diff(res.s, axis=0)) < 1e-12)
    assert turning.any()  # the scenario does turn on the spot
    assert float(err[late].max()) < 0.2  # transients only: a turn of 90 degrees is 1.57 rad
    _, _, th_s = res.references.pose(s)  # the heading rebuilt from s alone misses the turn's progress
    assert float(np.abs(wrap_angle(th_s - res.theta_ref))[turning].max()) > 1.0
    # and on a turn the reference heading moves while s does not
    r = int(np.flatnonzero(turning.any(axis=0))[0])
    k = np.flatnonzero(turning[:, r])
    assert np.ptp(res.theta_ref[k, r]) > 0.5 and np.ptp(s[k, r]) < 1e-9


def test_waiting_for_good_on_a_tree_equals_the_dense_test():
    """Deadlock detection of large fleets (candidates from a tree) keeps the dense ``hypot < reach`` test's answer."""
    from toolkit.fleet.simulation import _waiting_for_good

    rng = np.random.default_rng(3)
    n, reach = 3000, 0.25
    x, y = rng.uniform(0, 20, n), rng.uniform(0, 20, n)
    x[1::50], y[1::50] = x[::50] + reach, y[::50]  # neighbours at exactly the reach (as rounded): not near
    x[2::50], y[2::50] = x[::50] + 0.5 * reach, y[::50]
    held = rng.uniform(size=n) < 0.3
    immobile = held | (rng.uniform(size=n) < 0.5)
    got = _waiting_for_good(x, y, held, immobile, reach)
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    near = (d < reach) & ~np.eye(n, dtype=bool)
    want = [r for r in np.flatnonzero(held) if near[r].any() and np.all(immobile[near[r]])]
    assert got == want and len(want) >= 10
