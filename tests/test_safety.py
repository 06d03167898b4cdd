"""Safety analysis: the tube from (19), the dry run's predictions, verdicts, and the paper's numbers unchanged."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit import Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet.harness import FleetSetup, simulate
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.model.unicycle import tracking_error
from toolkit.scenarios.schema import load_scenario
from toolkit.verify.safety import HazardKind, Verdict, analyse, tracking_tubes, tube_excursion, tube_radius

CTRL = Kostic2009.paper_experiment()


@settings(max_examples=50, deadline=None)
@given(st.floats(1e-6, 5.0))
def test_tube_radius_inverts_the_lyapunov_function_19(V0):
    rho = tube_radius(V0, CTRL.k_y, CTRL.k_xy)
    # V at a pure position error rho (theta_e = 0) is exactly V0: the tube is the level set of (19).
    assert float(CTRL.lyapunov(rho, 0.0, 0.0)) == pytest.approx(V0, rel=1e-9)
    # Any error with the same V has |e_xy| <= rho (theta_e takes part of V).
    th = math.sqrt(V0)
    r_th = tube_radius(V0 - th**2 / 2, CTRL.k_y, CTRL.k_xy)
    assert r_th <= rho


@pytest.fixture(scope="module")
def exp():
    sc1, sc2 = load_scenario("paper-exp1"), load_scenario("paper-exp2")
    return sc1, simulate(sc1.setup()), sc2, simulate(sc2.setup())


def test_the_papers_experiments_are_unchanged(exp):
    _, r1, _, r2 = exp
    assert [set(c.robots) for c in r1.collisions] == [{"1", "2"}] and round(r1.collisions[0].time, 2) == 26.82
    assert r2.collisions == () and round(r2.min_distance, 4) == 0.0144


def test_tubes_bound_the_measured_errors_of_exp2(exp):
    _, _, sc2, r2 = exp
    V0, rho, th_b = tracking_tubes(sc2.controller, sc2.references(), sc2.setup().initial_pose)
    assert np.all((rho > 0.033) & (rho < 0.039))  # the 3.4-3.8 cm
    K = len(r2.v)
    err = np.hypot(r2.x[:K] - r2.x_ref, r2.y[:K] - r2.y_ref).max(axis=0)
    assert np.all(err <= rho) and np.all(err >= 0.5 * rho)
    _, _, th_e = tracking_error(r2.x[:K], r2.y[:K], r2.theta[:K], r2.x_ref, r2.y_ref, r2.theta_ref)
    assert np.all(np.abs(th_e).max(axis=0) <= th_b)


def test_exp1_collision_is_predicted_before_the_run(exp):
    sc1, r1, _, _ = exp
    rep = analyse(sc1.setup(), "feedback")
    assert rep.verdict is Verdict.FAILS
    hit = [h for h in rep.hazards if h.kind is HazardKind.COLLISION]
    assert [set(h.robots) for h in hit] == [{"1", "2"}]
    assert abs(hit[0].time - r1.collisions[0].time) < 0.5
    assert "remedy: enable coordination" in hit[0].describe()


def _two_robots(y2, start2=0.0, coordination=True, crossing=False):
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    p1 = Path((-1.0, 0.0, 0.0), [Line(2.0)])
    p2 = Path((0.0, -1.0, math.pi / 2), [Line(2.0)]) if crossing else Path((-1.0, y2, 0.0), [Line(2.0)])
    refs = FleetReferences(
        [
            RobotReference("a", p1, plan_profile(p1, lim, solver="sweep")),
            RobotReference("b", p2, plan_profile(p2, lim, solver="sweep"), start2),
        ]
    )
    x0, y0, th0 = refs.start_poses()
    return FleetSetup(
        refs, CTRL, 0.07, 0.04, 60.0, (x0 + 0.01, y0 - 0.01, th0 + 0.05), coordination=coordination, gamma=0.1
    )


def test_far_apart_lanes_hold_in_feedback_and_are_certified_when_planned():
    fb = analyse(_two_robots(1.0), "feedback")
    pl = analyse(_two_robots(1.0), "planned")
    assert fb.verdict is Verdict.HOLDS and "not certified" in fb.reasons[0]
    assert pl.verdict is Verdict.CERTIFIED and pl.smallest_margin["margin"] is None  # no pair within reach
    assert fb.blocking == [] and pl.blocking == []


def test_a_close_parallel_lane_is_a_contact_hazard_with_the_shortfall():
    setup = _two_robots(0.09, coordination=False)
    rep = analyse(setup, "feedback")
    h = [h for h in rep.hazards if h.kind is HazardKind.CONTACT]
    assert rep.verdict is Verdict.FAILS and len(h) == 1
    need = 0.07 + rep.rho.sum()
    # The sampled gap is 0.09 m; between samples the bound subtracts at most (v_a + v_b) T / 2 = 0.002 m.
    assert 0.09 - need - 0.002 - 1e-9 <= rep.smallest_margin["margin"] <= 0.09 - need + 1e-9 < 0


def test_planned_crossing_is_certified_and_the_run_stays_in_the_tubes():
    setup = _two_robots(0.0, crossing=True)
    rep = analyse(setup, "planned")
    assert rep.verdict is Verdict.CERTIFIED
    res = simulate(replace(setup, clock_rates=rep.plan.clock_rates))
    assert res.collisions == () and all(res.completed.values())
    ex = tube_excursion(res, CTRL, rep)
    K = len(res.v)
    err = np.hypot(res.x[:K] - res.x_ref, res.y[:K] - res.y_ref).max(axis=0)
    assert np.all(err <= rep.rho) and ex["max_over_fleet"] <= 1e-9
    # Certified margin: the measured separation exceeds D by at least the margin (robots inside their tubes).
    assert res.min_distance >= rep.smallest_margin["margin"]


@pytest.mark.parametrize("seed", range(5))
def test_pose_noise_of_1_cm_on_exp2_never_aborts_and_never_re_ranks(seed):
    # The paper's feedback coordination on exp2's references seen through 1 cm of position noise: the finished
    # robots tie on remaining distance (0 m = 0 m) and pairs jitter around gamma. No tie may abort, and a pair
    # decided once keeps its order for the whole encounter.
    from toolkit.fleet.coordination import RulePriorities, coordination_penalty, rule_lower

    sc = load_scenario("paper-exp2")
    refs, D, gamma, T = sc.references(), sc.diameter, sc.gamma, sc.sample_time
    rng = np.random.default_rng(seed)
    rules = RulePriorities(refs.names, lane_width=D)
    i, j = np.triu_indices(refs.n, k=1)
    tau = np.zeros(refs.n)
    for k in range(int(round(sc.duration / T))):
        s, _, _ = refs.profile_at(tau)
        x, y, th, _ = refs.pose_and_curvature(s)
        x, y = x + rng.normal(0, 0.01, refs.n), y + rng.normal(0, 0.01, refs.n)
        lower = rule_lower(rules, i, j, x, y, th, refs.length - s, k * T, D, gamma)
        f, _ = coordination_penalty(x, y, D, gamma, i, j, lower, refs.n)
        tau = tau + f * np.clip(k * T + T - refs.start_time, 0.0, T)
    assert np.all(tau >= refs.duration - 1e-9)  # every robot finishes
    # A pair may meet again after its encounter ended (Delta >= 1.5 gamma), but noise never re-ranks it.
    per_pair = {}
    for t, lo, hi, rule in rules.decisions:
        per_pair.setdefault(frozenset((lo, hi)), set()).add(lo)
    assert per_pair and all(len(v) == 1 for v in per_pair.values())


def test_a_wait_for_cycle_is_a_deadlock_and_a_chain_is_not():
    from toolkit.verify.safety import _cycles

    assert _cycles([(0, 1), (1, 2), (2, 0), (3, 0)]) == [[0, 1, 2]]
    assert _cycles([(0, 1), (1, 2), (3, 2)]) == []
    assert _cycles([(0, 1), (1, 0), (2, 3), (3, 2), (4, 0)]) == [[0, 1], [2, 3]]


def _pair(p1, p2, start2=0.0):
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    refs = FleetReferences(
        [
            RobotReference("a", p1, plan_profile(p1, lim, solver="sweep")),
            RobotReference("b", p2, plan_profile(p2, lim, solver="sweep"), start2),
        ]
    )
    x0, y0, th0 = refs.start_poses()
    return FleetSetup(refs, CTRL, 0.07, 0.04, 60.0, (x0, y0, th0), gamma=0.1)


def test_head_on_is_predicted_as_the_held_robot_being_hit():
    # One lane, both directions: the tie is broken (a note), the lower robot is held inside the higher
    # one's lane and the higher one, which never yields, drives into it: the mechanism, predicted.
    rep = analyse(_pair(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((1.0, 0.0, math.pi), [Line(2.0)])), "feedback")
    hit = [h for h in rep.blocking if h.kind is HazardKind.COLLISION]
    assert rep.verdict is Verdict.FAILS and len(hit) == 1 and "held there by the penalty" in hit[0].detail
    assert [h.kind for h in rep.hazards if not h.blocking] == [HazardKind.TIE]


def test_a_robot_parked_on_a_lane_is_predicted_as_a_deadlock_and_planned_avoids_it():
    setup = _pair(Path((0.0, -1.0, math.pi / 2), [Line(1.0)]), Path((-1.0, 0.0, 0.0), [Line(2.0)]), start2=10.0)
    rep = analyse(setup, "feedback")
    dl = [h for h in rep.blocking if h.kind is HazardKind.DEADLOCK]
    assert rep.verdict is Verdict.FAILS and [h.robots for h in dl] == [("b",)]
    assert "held by the penalty for good (waits for robot a)" in dl[0].detail
    res = simulate(setup)
    assert res.status == "deadlock"  # the prediction comes true
    # Planned: robot a ends inside the zone, so it must go last; b passes first and nobody waits for ever.
    pl = analyse(setup, "planned")
    assert pl.verdict is Verdict.CERTIFIED and pl.plan.decisions[0].rule == "robot a ends inside the zone"


@pytest.mark.slow
@pytest.mark.parametrize("T, flagged", [(0.04, False), (0.9, False), (1.2, True), (2.0, True)])
def test_a_sample_time_beyond_the_zoh_bound_is_a_hazard(T, flagged):
    # At rest the x_e loop of (32) is x_e+ = (1 - T k_x c_x) x_e with k_x c_x = 0.1 * 20 = 2 /s: it loses
    # convergence at T = 2 / 2 = 1 s (facts.md measured oscillation at 1.2 s). The check must say so before a run.
    sc = load_scenario("paper-exp2")
    setup = sc.setup(sample_time=T)
    rep = analyse(setup, "feedback")
    assert rep.sample_time["t_star"] == pytest.approx(1.0, rel=1e-6) and rep.sample_time["worst_at_rest"]
    kinds = [h.kind for h in rep.hazards]
    assert (HazardKind.SAMPLE_TIME in kinds) is flagged
    if flagged:
        assert rep.verdict is Verdict.FAILS


# ---------------------------------------------------------------- issue 21 items 2 and 4
def _redteam(name, **edit):
    import copy
    from pathlib import Path as FsPath

    from toolkit.scenarios.schema import scenario_from_dict
    from toolkit.yamlio import loads

    f = FsPath(__file__).parent / "data" / "redteam_planned" / name
    d = copy.deepcopy(loads(f.read_text()))
    d.update(edit)
    d = {k: v for k, v in d.items() if v is not None}
    return scenario_from_dict(d, source=str(f))


def test_a_voided_hypothesis_caps_the_planned_verdict_and_is_named():
    sc = _redteam("22_noise_10mm_cross4.yaml")
    rep = analyse(sc.setup(), "planned")
    assert rep.verdict is Verdict.HOLDS
    assert any("exact pose measurement" in h for h, _ in rep.voided)
    assert "not certified" in rep.reasons[0] and "exact pose measurement" in rep.reasons[0]
    clean = _redteam("22_noise_10mm_cross4.yaml", sensing=None)
    assert analyse(clean.setup(), "planned").verdict is Verdict.CERTIFIED  # the same fleet without the noise


def test_running_out_of_time_is_incomplete_and_the_suggested_duration_finishes():
    from toolkit.fleet.harness import simulate

    sc = _redteam("24_incomplete_waiting.yaml")
    rep = analyse(sc.setup(), "planned")
    kinds = {h.kind for h in rep.blocking}
    assert HazardKind.DEADLOCK not in kinds and HazardKind.INCOMPLETE in kinds
    T_end = rep.suggested_duration
    assert T_end is not None and T_end > 20.0
    assert all(f"{T_end:g} s" in h.remedy for h in rep.blocking if h.kind is HazardKind.INCOMPLETE)
    res = simulate(sc.setup(duration=T_end))
    assert res.status == "completed" and all(res.completed.values()) and not res.collisions


def test_T_star_is_rounded_down_so_T_equal_to_2_over_kx_cx_fails():
    sc = _redteam("25_sample_time_1s.yaml")
    rep = analyse(sc.setup(), "planned")
    # T* is the largest T shown to converge (the bisection's lower end): strictly below 2 / (k_x c_x) = 1 s
    assert 1.0 - 1e-6 < rep.sample_time["t_star"] < 1.0
    assert rep.verdict is Verdict.FAILS and any(h.kind is HazardKind.SAMPLE_TIME for h in rep.blocking)
    assert any("not below T*" in h.detail for h in rep.blocking)
