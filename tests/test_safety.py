"""Safety analysis: the tube from (19), the dry run's predictions, verdicts, and the paper's numbers unchanged."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit import Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet import FleetSetup, simulate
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


@pytest.mark.slow
def test_far_apart_lanes_hold_in_feedback_and_are_certified_when_planned():
    fb = analyse(_two_robots(1.0), "feedback")
    pl = analyse(_two_robots(1.0), "planned")
    assert fb.verdict is Verdict.UNPROVEN and "not a proof" in fb.reasons[0] and fb.robust is None
    assert pl.continuous_time_certified and pl.smallest_margin["margin"] is None  # no pair within reach
    # The 1 cm offsets: V (19) is not strict, the robust comparison around the references has no bound on 60 s;
    # the funnel around the nominal run (exact sensing, d = 0: only the floating point) proves it, and says so.
    assert pl.robust.certificate.status.name == "NOT_CERTIFIED" and "robot a: no bound" in pl.robust.reason
    assert (
        pl.verdict is Verdict.CERTIFIED and pl.robust.by == "funnel" and "funnels around the nominal" in pl.reasons[0]
    )
    on = analyse(replace(_two_robots(1.0), initial_pose=_two_robots(1.0).references.start_poses()), "planned")
    assert on.verdict is Verdict.CERTIFIED and on.robust.certified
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
    # offsets: no robust tube on 60 s, but the funnel around the nominal run proves the sampled loop
    assert rep.continuous_time_certified and rep.verdict is Verdict.CERTIFIED and rep.robust.by == "funnel"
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
    from toolkit.fleet.stages.coordination import RulePriorities, coordination_penalty, rule_lower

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
    assert pl.continuous_time_certified and pl.plan.decisions[0].rule == "robot a ends inside the zone"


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


@pytest.mark.slow
def test_a_voided_hypothesis_caps_the_planned_verdict_and_is_named():
    sc = _redteam("22_noise_10mm_cross4.yaml")
    rep = analyse(sc.setup(), "planned")
    assert rep.verdict is Verdict.UNPROVEN
    assert any("exact pose measurement" in h for h, _ in rep.voided)
    # the camera (10 mm, 0.05 rad std) is covered at 6 sigma, and the robust tubes break there: said with the bound
    assert "not a proof" in rep.reasons[0]
    assert "the robust tubes at eps_p = 60 mm, eps_theta = 300 mrad, latency 0 samples break" in rep.reasons[0]
    assert rep.robust.sensing.conditional and 0.999 < rep.robust.sensing.probability < 1
    clean = _redteam("22_noise_10mm_cross4.yaml", sensing=None)
    assert analyse(clean.setup(), "planned").continuous_time_certified  # the same fleet without the noise


def test_running_out_of_time_is_incomplete_and_the_suggested_duration_finishes():
    from toolkit.fleet import simulate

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


# ---------------------------------------------------------------- issue 22 class 1: every term of the certificate
def _lanes(p1, p2, coordination=True, start2=0.0, duration=60.0, **kw):
    """Two robots at 0.05 m/s (a = 0.05 m/s^2) on the paths ``p1``, ``p2``, with a 1 cm / 0.05 rad offset."""
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    refs = FleetReferences(
        [
            RobotReference("a", p1, plan_profile(p1, lim, solver="sweep")),
            RobotReference("b", p2, plan_profile(p2, lim, solver="sweep"), start2),
        ]
    )
    x0, y0, th0 = refs.start_poses()
    pose = (x0 + 0.01, y0 - 0.01, th0 + 0.05)
    return FleetSetup(refs, CTRL, 0.07, 0.04, duration, pose, coordination=coordination, gamma=0.1, **kw)


def _crossing_at_half(coordination=False, **kw):
    # a: y = 0.5 eastwards from x = -0.5; b: x = 0.5 northwards from y = -0.5; both reach (0.5, 0.5) at s = 1 m.
    return _lanes(Path((-0.5, 0.5, 0.0), [Line(2.0)]), Path((0.5, -0.5, math.pi / 2), [Line(2.0)]), coordination, **kw)


def test_between_samples_is_the_relative_travel_in_one_sample():
    from toolkit.verify.safety import between_samples

    vi, vj = np.array([0.05, 0.02, 0.0]), np.array([0.03, 0.0, 0.0])
    # Two references moving at most v_i and v_j close their distance by at most (v_i + v_j) T in a sample.
    assert np.allclose(between_samples(vi, vj, 0.25), [0.02, 0.005, 0.0], rtol=0, atol=1e-15)
    assert between_samples(0.05, 0.05, 0.04) == pytest.approx(0.004, rel=1e-12)


def test_the_margin_of_a_symmetric_crossing_is_the_between_sample_bound_in_closed_form():
    # Uncoordinated, same profile: d(s) = sqrt(2) |1 - s|. The samples straddling s = 1 (cruise, v T = 2 mm apart)
    # have d_k + d_k+1 = sqrt(2) v T whatever the phase, so the lower bound is (sqrt(2) v T - 2 v T) / 2.
    setup = _crossing_at_half()
    rep = analyse(setup, "feedback")
    v, T = 0.05, 0.04
    need = 0.07 + float(rep.rho.sum())
    m = rep.smallest_margin
    assert m["margin"] == pytest.approx((math.sqrt(2) - 2) * v * T / 2 - need, abs=2e-9)
    assert m["robots"] == ["a", "b"]
    # At the straddling sample: s_k in (1 - v T, 1], t_k = 1 s (ramp) + (s_k - 0.025) / v.
    t_meet = 1.0 + (1.0 - 0.025) / v
    assert t_meet - T - 1e-3 <= m["time"] <= t_meet + 1e-3
    # "where" is the midpoint of the two references, (s_k / 2, s_k / 2) here.
    s_k = 0.025 + v * (m["time"] - 1.0)
    assert m["where"] == pytest.approx([s_k / 2, s_k / 2], abs=2e-4)


def test_a_collision_is_dated_at_the_first_sample_whose_lower_bound_is_below_D():
    setup = _crossing_at_half()
    rep = analyse(setup, "feedback")
    refs, D, T, v = setup.references, 0.07, 0.04, 0.05
    t = np.arange(int(round(60.0 / T)) + 1) * T
    _, _, _, x, y, _ = refs.desired(t)
    d = np.hypot(x[:, 0] - x[:, 1], y[:, 0] - y[:, 1])
    lb = 0.5 * (d[:-1] + d[1:] - 2 * v * T)
    k = int(np.argmax(np.minimum(d[:-1], lb) < D))
    hit = [h for h in rep.hazards if h.kind is HazardKind.COLLISION]
    assert len(hit) == 1 and set(hit[0].robots) == {"a", "b"} and hit[0].blocking
    assert hit[0].time == pytest.approx(t[k], abs=1e-9)
    assert lb[k] < D <= lb[k - 1]  # the bound, not the sampled distance, crosses first
    assert d[k] > D
    assert hit[0].where == pytest.approx((0.5 * (x[k, 0] + x[k, 1]), 0.5 * (y[k, 0] + y[k, 1])), abs=1e-9)
    assert f"centres {lb[k]:.4f} m apart < D = 0.07 m" in hit[0].detail
    assert "enable coordination" in hit[0].remedy and rep.verdict is Verdict.FAILS


def test_a_parallel_lane_gives_the_exact_contact_margin_and_the_gap_in_the_detail():
    # Side by side at 0.09 m for the whole run (same profile): every sample has d = 0.09, and the bound
    # subtracts (v_a + v_b) T / 2 = 2 mm: margin = 0.088 - (D + rho_a + rho_b), first reached at t = 0.
    setup = _lanes(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 0.09, 0.0), [Line(2.0)]), coordination=False)
    rep = analyse(setup, "feedback")
    rs = float(rep.rho.sum())
    m = rep.smallest_margin
    assert m["margin"] == pytest.approx(0.09 - 0.002 - 0.07 - rs, abs=2e-9)
    assert m["time"] == 0.0 and m["where"] == pytest.approx([-1.0, 0.045], abs=1e-9)
    (h,) = [h for h in rep.hazards if h.kind is HazardKind.CONTACT]
    assert h.time == 0.0 and h.where == pytest.approx((-1.0, 0.045), abs=1e-9)
    assert f"reference gap {0.09 - 0.07:.4f} m < rho_a + rho_b = {rs:.4f} m" in h.detail
    assert f"(smallest margin {m['margin']:.4f} m)" in h.detail
    assert "held there" not in h.detail and "enable coordination" in h.remedy


def _held_at(rep, name, t):
    from toolkit.verify.safety import HELD

    k = int(round(t / float(rep.dry.t[1])))
    return bool(rep.dry.rates[k, list(rep.names).index(name)] < HELD)


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_the_held_robot_named_in_a_hazard_is_the_one_whose_clock_is_held_and_the_remedy_fits_the_mode():
    head_on = analyse(_pair(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((1.0, 0.0, math.pi), [Line(2.0)])), "feedback")
    (hit,) = [h for h in head_on.blocking if h.kind is HazardKind.COLLISION]
    held = "b" if _held_at(head_on, "b", hit.time) else "a"
    other = "a" if held == "b" else "b"
    assert _held_at(head_on, held, hit.time) and not _held_at(head_on, other, hit.time)
    assert f"robot {held} is held there by the penalty inside robot {other}'s lane" in hit.detail
    assert hit.detail.startswith("centres ")  # the hold is said after the distance
    assert f"coordination.method: planned, or a priority for robot {held} over the other" in hit.remedy
    # Feedback coordination on a lane 9 cm away: the tubes overlap from t = 0 (a contact, not a collision).
    side = _lanes(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 0.09, 0.0), [Line(2.0)]))
    fb = analyse(side, "feedback")
    (c,) = [h for h in fb.blocking if h.kind is HazardKind.CONTACT]
    m = fb.smallest_margin["margin"]
    assert m < 0 and c.remedy == (
        f"a margin of {-m:.4f} m more: smaller initial offsets, a larger gamma, or coordination.method: planned"
    )
    assert fb.plan is None and not [h for h in fb.hazards if h.kind is HazardKind.CONFLICT]  # no plan in feedback
    assert "coordination.method: planned" in c.remedy
    # Planned, the same lanes are an unplannable conflict (each depot on the other's lane) and the contact's remedy
    # is about the tubes and the depots; the robot named as held is held (by the plan) and the other is named too.
    pl = analyse(side, "planned")
    (c,) = [h for h in pl.blocking if h.kind is HazardKind.CONTACT]
    (cf,) = [h for h in pl.blocking if h.kind is HazardKind.CONFLICT]
    assert cf.robots == ("a", "b") and cf.time is None and cf.where is None
    assert [(pl.names[a], pl.names[b], why) for a, b, why in pl.plan.conflicts] == [("a", "b", cf.detail)]
    assert cf.remedy == "move a depot (start or end pose) off the other robot's lane"
    assert c.remedy == "smaller initial offsets (smaller tubes) or a depot off the other lane"
    held = [n for n in "ab" if f"robot {n} is held there" in c.detail]
    assert len(held) == 1 and _held_at(pl, held[0], c.time)
    other = "b" if held[0] == "a" else "a"
    assert f"inside robot {other}'s lane" in c.detail and c.detail.startswith("reference gap ")
    # Both held by the plan for good: a wait-for cycle, one deadlock hazard naming both.
    (dl,) = [h for h in pl.blocking if h.kind is HazardKind.DEADLOCK]
    assert set(dl.robots) == {"a", "b"} and dl.time == 60.0
    assert dl.detail == "each waits for the next (a cycle in the wait-for graph)"
    assert (
        dl.remedy == "move a depot or the stopped robot off the other robots' lanes, or another route"
    )  # planned already


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_a_robot_held_for_good_behind_a_finished_one_is_a_deadlock_where_its_reference_stops():
    side = _lanes(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 0.09, 0.0), [Line(2.0)]))
    rep = analyse(side, "feedback")
    assert rep.finish_time["a"] is not None and rep.finish_time["b"] is None
    (dl,) = [h for h in rep.blocking if h.kind is HazardKind.DEADLOCK]
    assert dl.robots == ("b",) and dl.time == 60.0
    assert dl.detail == "held by the penalty for good (waits for robot a)"
    # where: b's reference at the end, on its lane y = 0.09 at x = -1 + s.
    s_end = float(rep.dry.s[-1, 1])
    assert dl.where == pytest.approx((-1.0 + s_end, 0.09), abs=1e-9) and s_end < 2.0
    assert dl.remedy == "explicit priorities, a depot off the lane, or coordination.method: planned"
    # The waits are the maximal runs of held samples (clock rate < HELD) of the started, unfinished robot.
    from toolkit.verify.safety import HELD

    held = rep.dry.rates[:, 1] < HELD
    for a, b in rep.waits["b"]:
        ka, kb = int(round(a / 0.04)), int(round(b / 0.04))
        assert held[ka:kb].all() and (ka == 0 or not held[ka - 1]) and (kb == len(held) or not held[kb])
    assert sum(int(round((b - a) / 0.04)) for a, b in rep.waits["b"]) == int(held.sum())
    assert rep.waits["b"][-1][1] == 60.0 and "a" not in rep.waits


def test_a_robot_held_at_the_end_by_a_moving_one_is_incomplete_not_deadlocked():
    # Coordinated crossing cut at 20.4 s: a is held, waiting for b, which still moves (not finished, not held).
    rep = analyse(_crossing_at_half(True, duration=20.4), "feedback")
    assert rep.waits["a"][-1][1] == pytest.approx(20.4) and "b" not in rep.waits
    kinds = {h.robots: h for h in rep.blocking if h.kind in (HazardKind.DEADLOCK, HazardKind.INCOMPLETE)}
    assert set(kinds) == {("a",), ("b",)} and all(h.kind is HazardKind.INCOMPLETE for h in kinds.values())
    assert "(still waiting for robot b)" in kinds[("a",)].detail
    assert "still waiting" not in kinds[("b",)].detail
    assert kinds[("a",)].time == pytest.approx(20.4) and kinds[("a",)].remedy == "a longer duration"
    # Cut at 30 s instead: a waited for b earlier but moves again at the end, so it is late, not "still waiting".
    later = analyse(_crossing_at_half(True, duration=30.0), "feedback")
    assert later.waits["a"][-1][1] < 30.0 and later.finish_time == {"a": None, "b": None}
    late = {h.robots: h for h in later.blocking if h.kind is HazardKind.INCOMPLETE}
    assert set(late) == {("a",), ("b",)} and not any("still waiting" in h.detail for h in late.values())


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_an_incomplete_robot_reports_its_reference_at_the_end_in_closed_form():
    # Uncoordinated b: s(t) = 0.025 + 0.05 (t - 1) after the 1 s ramp: 1.475 m of 2 m at 30 s.
    fb = analyse(_crossing_at_half(True, duration=30.0), "feedback")
    (inc,) = [h for h in fb.blocking if h.kind is HazardKind.INCOMPLETE and h.robots == ("b",)]
    assert inc.detail == "reference at 1.475 of 2.000 m at the end: the run is too short, not a deadlock"
    assert inc.time == 30.0 and fb.finish_time == {"a": None, "b": None} and fb.suggested_duration is None
    # Planned: the remedy names a duration that covers the plan's last finish plus 2 s, rounded up to a second.
    pl = analyse(_crossing_at_half(True, duration=30.0), "planned")
    fin = float(np.max(pl.plan.finish_time))
    T_end = pl.suggested_duration
    assert T_end == int(T_end) and fin + 2.0 <= T_end < fin + 3.0
    for h in pl.blocking:
        assert h.kind is HazardKind.INCOMPLETE and h.remedy == f"a duration of at least {T_end:g} s"


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_finish_times_are_the_first_sample_at_or_after_each_profile_ends():
    setup = _lanes(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 1.0, 0.0), [Line(2.0)]), start2=10.0)
    rep = analyse(setup, "feedback")
    T, dur = 0.04, setup.references.duration
    # 2 m at 0.05 m/s with a 1 s ramp at each end: 41 s (plus the planned profile's round-off); b starts at 10 s.
    assert np.allclose(dur, 41.0, atol=2e-3)
    for r, (nm, t0) in enumerate((("a", 0.0), ("b", 10.0))):
        assert t0 + dur[r] <= rep.finish_time[nm] < t0 + dur[r] + T
        k = int(round(rep.finish_time[nm] / T))
        assert rep.dry.tau[k, r] >= dur[r] - 1e-9 > rep.dry.tau[k - 1, r]
    assert "never engages the penalties" in rep.reasons[0] and rep.verdict is Verdict.UNPROVEN
    # Cut 0.4 s before b's reference ends: b has not finished (its clock is 0.4 s short, not within 1e-9 s).
    short = analyse(replace(setup, duration=50.6), "feedback")
    assert short.finish_time["a"] == rep.finish_time["a"] and short.finish_time["b"] is None
    assert rep.waits == {} and short.waits == {}


def test_tube_excursion_is_the_largest_lyapunov_value_over_the_recorded_errors_minus_V0():
    from types import SimpleNamespace

    k_y, k_xy = float(CTRL.k_y), float(CTRL.k_xy)

    def V(e, th):  # (19) in closed form
        return k_y / k_xy * (math.sqrt(1 + k_xy**2 * e**2) - 1) + th**2 / 2

    K = 4
    e0 = np.array([0.0, 0.01, 0.0312345678912, 0.02])  # robot p: position error along the reference's heading (0 rad)
    th1 = np.array([0.1, 0.2, -0.3, 0.0])  # robot q: heading error only
    x_ref = np.array([[0.0, 1.0]] * K) + np.arange(K)[:, None] * 0.01
    y_ref = np.array([[0.0, -1.0]] * K)
    th_ref = np.zeros((K, 2))
    # One more recorded pose than inputs (the final sample) with a huge error: not part of the excursion.
    x = np.vstack([x_ref + np.column_stack([e0, np.zeros(K)]), [[5.0, 5.0]]])
    y = np.vstack([y_ref, [[5.0, 5.0]]])
    th = np.vstack([th_ref + np.column_stack([np.zeros(K), th1]), [[3.0, 3.0]]])
    res = SimpleNamespace(
        v=np.zeros((K, 2)), x=x, y=y, theta=th, x_ref=x_ref, y_ref=y_ref, theta_ref=th_ref, names=("p", "q")
    )
    V0 = np.array([1.0 / 3.0, 0.01 / 3.0])
    rep = SimpleNamespace(V0=V0, rho=np.array([0.0123456789123, 0.2]))
    out = tube_excursion(res, CTRL, rep)
    ex = [max(V(e, 0.0) for e in e0) - V0[0], max(V(0.0, a) for a in th1) - V0[1]]
    assert out["per_robot"]["p"] == pytest.approx(ex[0], abs=1e-12) and out["per_robot"]["q"] == pytest.approx(
        ex[1], abs=1e-12
    )
    assert out["per_robot"] == {"p": round(ex[0], 12), "q": round(ex[1], 12)}  # reported to 1e-12
    assert out["max_over_fleet"] == round(max(ex), 12) and ex[1] > ex[0]
    assert out["max_position_error"] == {"p": round(0.0312345678912, 9), "q": 0.0}
    assert out["rho"] == {"p": round(0.0123456789123, 9), "q": 0.2}


def test_a_predicted_hazard_comes_true_by_its_own_kind_of_evidence():
    from types import SimpleNamespace

    from toolkit.verify.safety import Hazard, prediction_outcomes

    def hz(kind, robots, blocking=True, hypothesis=""):
        return Hazard(kind, robots, 1.0, None, "d", "r", blocking=blocking, hypothesis=hypothesis)

    hazards = (
        hz(HazardKind.COLLISION, ("a", "b")),  # the run's collision is (b, a): the same pair
        hz(HazardKind.COLLISION, ("a", "c")),
        hz(HazardKind.CONTACT, ("b", "a")),
        hz(HazardKind.DEADLOCK, ("c",)),  # c did not complete
        hz(HazardKind.INCOMPLETE, ("a",)),  # a completed
        hz(HazardKind.CONFLICT, ("a", "c")),
        hz(HazardKind.INCOMPLETE, ("z",)),  # a robot the run does not know counts as completed
        hz(HazardKind.HYPOTHESIS, ("a",), hypothesis="h1"),  # the run's check found h1 for a
        hz(HazardKind.HYPOTHESIS, ("b",), hypothesis="h1"),
        hz(HazardKind.HYPOTHESIS, ("a",), hypothesis="h2"),
        hz(HazardKind.TIE, ("a", "b"), blocking=False),  # a note: not a prediction
        hz(HazardKind.SAMPLE_TIME, ("a",)),  # no hypothesis of the run matches ("", a)
    )
    viol = (SimpleNamespace(robot="a", hypothesis="h1"), SimpleNamespace(robot="c", hypothesis="h2"))
    result = SimpleNamespace(
        collisions=(SimpleNamespace(robots=("b", "a")),),
        completed={"a": True, "b": True, "c": False},
        coordinated=SimpleNamespace(violations=viol),
    )
    out = prediction_outcomes(SimpleNamespace(hazards=hazards), result)
    assert [d["came_true"] for d in out] == [True, False, True, True, False, True, False, True, False, False, False]
    assert all(type(d["came_true"]) is bool for d in out)
    blocking = [h for h in hazards if h.blocking]
    assert [{k: v for k, v in d.items() if k != "came_true"} for d in out] == [h.to_dict() for h in blocking]
    # Without the run's own check of the coordinated references, no hypothesis hazard can be confirmed.
    result.coordinated = None
    out = prediction_outcomes(SimpleNamespace(hazards=hazards), result)
    assert [d["came_true"] for d in out][7:] == [False, False, False, False]


def _stop(robot, at, n=2, *more):
    from toolkit.fleet.stages.faults import Fault, FaultSchedule

    return FaultSchedule(n, (Fault(robot, "stop", at), *more))


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_a_declared_stop_predicts_a_deadlock_for_the_lower_robot_and_a_collision_for_the_higher():
    from toolkit.verify.safety import _fault_hazards

    # a stops for good at 19.5 s, 2.5 cm short of the crossing at (0.5, 0.5): b's path passes within D of it.
    for ranks, kind in (([0, 1], HazardKind.DEADLOCK), ([1, 0], HazardKind.COLLISION)):
        setup = _crossing_at_half(True, faults=_stop(0, 19.5), ranks=np.array(ranks))
        (h,) = _fault_hazards(setup)  # the "theorem 1 void" consequence of a's stop is not a hazard
        assert h.kind is kind and h.robots == ("b",) and h.time == 19.5 and h.blocking
        assert h.detail.startswith("predicted deadlock: " if kind is HazardKind.DEADLOCK else "predicted collision: ")
        assert "robot a (stopped at" in h.detail and h.remedy == "remove the fault or reroute"
        rep = analyse(setup, "feedback")
        assert h in rep.hazards and rep.verdict is Verdict.FAILS
    assert _fault_hazards(_crossing_at_half(True)) == []
    # Planned: the plan freezes a's clock at its stop. a is then incomplete, a note dated at its stop (not a
    # deadlock, not blocking); the predictions of the feedback rules are not added (the plan holds b instead).
    pl = analyse(_crossing_at_half(True, faults=_stop(0, 19.5)), "planned")
    (inc,) = [x for x in pl.hazards if x.robots == ("a",)]
    assert inc.kind is HazardKind.INCOMPLETE and inc.blocking is False and inc.time == 19.5
    assert inc.detail.startswith("stops for good") and pl.finish_time["a"] is None
    assert not [x for x in pl.hazards if x.detail.startswith("predicted")]


def test_the_stop_time_of_a_robot_is_its_earliest_declared_stop():
    from toolkit.fleet.stages.faults import Fault
    from toolkit.verify.safety import _stopped_robots

    for first, then in ((30.0, 12.5), (12.5, 30.0)):  # the earliest, in either order
        setup = _crossing_at_half(faults=_stop(1, first, 2, Fault(1, "stop", then), Fault(0, "blind", 1.0, 2.0)))
        assert _stopped_robots(setup) == {1: 12.5}
    assert _stopped_robots(_crossing_at_half()) == {}


def test_fault_windows_span_two_samples_either_side_of_a_stop_or_slow_down():
    from toolkit.fleet.stages.faults import Fault
    from toolkit.verify.safety import _fault_windows

    faults = _stop(1, 30.0, 2, Fault(0, "slow", 5.0, 10.0, 0.5), Fault(0, "blind", 1.0, 2.0), Fault(0, "slow", 40.0))
    w = _fault_windows(_crossing_at_half(faults=faults), 0.25)
    assert w == {"b": [(29.5, math.inf)], "a": [(4.5, 15.5), (39.5, math.inf)]}  # a blind robot's clock is not shaped
    assert _fault_windows(_crossing_at_half(), 0.25) == {}


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_a_slow_down_voids_the_coordinated_jump_inside_its_window_only():
    # 21: A's plan follows its declared slow-down (7 s to 22 s): the coordinated references jump there, and the
    # jump is said to be voided (no hazard, not a proof, the fault named), not a hazard.
    sc = _redteam("21_slow_robot_crossing.yaml")
    rep = analyse(sc.setup(), "planned")
    (v,) = rep.coordinated.violations
    assert v.robot == "A" and 7.0 - 2 * 0.04 <= v.time <= 7.0
    assert not [h for h in rep.hazards if h.kind is HazardKind.HYPOTHESIS]
    assert rep.verdict is Verdict.UNPROVEN
    assert rep.voided == (("the commanded input is applied (4)", "robot A: actuators deliver a fraction from t = 7 s"),)
    words = "the robust certificate does not cover robot A: actuators deliver 0.25 of the input from t = 7 s (a slow "
    assert words in rep.reasons[0]


def test_a_broken_hypothesis_is_one_hazard_per_robot_and_reference_set_with_its_value_and_limit():
    # a_ref_max = 0.01 m/s^2 below the profiles' 0.05 m/s^2 ramp: v_ref is "not uniformly continuous" on the desired
    # and on the coordinated references of both robots; each (robot, hypothesis) once per set, at the first sample.
    setup = _lanes(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 1.0, 0.0), [Line(2.0)]), a_ref_max=0.01)
    rep = analyse(setup, "feedback")
    hyp = [h for h in rep.hazards if h.kind is HazardKind.HYPOTHESIS]
    labels = ("desired references", "coordinated references (feedback dry run)")
    assert sorted((h.robots, lab) for h in hyp for lab in labels if f"on the {lab} (" in h.detail) == sorted(
        ((r,), lab) for r in "ab" for lab in labels
    )
    for h in hyp:
        assert h.hypothesis.startswith("v_ref uniformly continuous") and h.blocking and h.time < 1.0
        assert h.detail.startswith(h.hypothesis + " on the ") and h.detail.endswith("(0.05 vs 0.01)")
        assert h.remedy.startswith("a slower or smoother desired profile")
    assert rep.verdict is Verdict.FAILS


def test_voided_hypotheses_name_each_declared_model_and_fault():
    from toolkit.fleet.stages.actuation import IdealActuator
    from toolkit.fleet.stages.faults import Fault
    from toolkit.fleet.stages.sensing import CameraSensor, PerfectSensor
    from toolkit.verify.safety import voided_hypotheses

    assert voided_hypotheses(_crossing_at_half(sensor=PerfectSensor(), actuator=IdealActuator())) == []
    faults = _stop(1, 30.0, 2, Fault(0, "blind", 1.5, 2.0), Fault(0, "slow", 5.0, 10.0, 0.5))
    out = voided_hypotheses(
        _crossing_at_half(sensor=CameraSensor(position_noise=0.01), actuator=_Lagging(), faults=faults)
    )
    assert out == [
        ("exact pose measurement (18), (20)", "sensing noise or latency of every robot"),
        ("the commanded input is the applied one (4)", "the actuator model of every robot"),
        ("the commanded input is applied (4)", "robot b: stops for good from t = 30 s"),
        ("exact pose measurement (18), (20)", "robot a: pose measurement frozen from t = 1.5 s"),
        ("the commanded input is applied (4)", "robot a: actuators deliver a fraction from t = 5 s"),
    ]


class _Lagging:
    exact = False


def test_a_sensing_or_actuation_model_that_does_not_say_it_is_exact_voids_the_certificate():
    from toolkit.verify.safety import voided_hypotheses

    out = voided_hypotheses(_crossing_at_half(sensor=object(), actuator=object()))
    assert [h for h, _ in out] == ["exact pose measurement (18), (20)", "the commanded input is the applied one (4)"]


def test_sample_time_validity_visits_the_desired_and_the_coordinated_operating_points(monkeypatch):
    import toolkit.verify.sampling_fleet as sf
    from toolkit.verify.safety import sample_time_validity

    seen = {}

    def spy(ctrl, names, t, v, w, T, source):
        seen.update(ctrl=ctrl, t=t, v=v, w=w, T=T, source=source, names=names)
        return "report"

    setup = _crossing_at_half(True, start2=1.0, duration=30.0)
    rep = analyse(setup, "feedback")
    monkeypatch.setattr(sf, "fleet_sample_time", spy)
    assert sample_time_validity(setup) == "report"
    K, T = 750, 0.04
    assert seen["source"] == "desired references" and seen["T"] == T and tuple(seen["names"]) == ("a", "b")
    assert seen["ctrl"] is setup.controller
    assert np.allclose(seen["t"], np.arange(K + 1) * T, rtol=0, atol=1e-12)
    _, v, w, _, _, _ = setup.references.desired(np.arange(K + 1) * T)
    assert np.array_equal(seen["v"], v) and np.array_equal(seen["w"], w)
    assert sample_time_validity(setup, rep.dry) == "report"
    assert seen["source"] == "desired and coordinated (dry run) references"
    assert seen["t"].shape == (2 * K + 1,) and np.allclose(seen["t"][K + 1 :], np.arange(K) * T, atol=1e-12)
    # Coordinated: (P v_des, P omega_des) at the dry run's clocks; b is at rest (0) before its start at 1 s.
    vc = seen["v"][K + 1 :]
    _, v_prof, _ = setup.references.profile_at(rep.dry.tau[:K])
    started = np.arange(K)[:, None] * T >= np.array([0.0, 1.0])[None, :]
    assert np.allclose(vc, np.where(started, v_prof * rep.dry.rates, 0.0), rtol=0, atol=1e-15)
    assert np.all(vc[: int(1.0 / T), 1] == 0.0) and vc[int(1.0 / T) + 5, 1] > 0
    assert np.all(seen["w"][K + 1 :] == 0.0)  # straight lanes
    assert rep.dry.rates.min() < 0.05  # the dry run's penalty did act (the coordinated points are not the desired)


def _gap_at_D(setup):
    """The lane gap g (a float) at which the between-sample bound g - (v_a + v_b) T / 2 is D exactly."""
    from toolkit.verify.safety import between_samples

    v = [float(np.max(r.profile.v)) for r in setup.references.robots]
    c, D = float(between_samples(v[0], v[1], 0.04)), 0.07
    g = D + c / 2
    for _ in range(64):  # a few ulps away at most
        lb = 0.5 * ((g + g) - c)
        if lb == D:
            return g
        g = np.nextafter(g, np.inf if lb < D else -np.inf)
    raise AssertionError("no float gap with the bound exactly D")


def test_references_exactly_D_apart_between_samples_touch_and_one_ulp_closer_collide():
    # Zero initial error (rho = 0): the margin is the bound minus D. At the gap where the bound is D exactly the
    # margin is 0 (no hazard); one ulp closer the references collide. With tubes (rho > 0) the same gap is a
    # contact, not a collision: the centres are not closer than D.
    base = _lanes(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 0.5, 0.0), [Line(2.0)]), coordination=False)
    g = _gap_at_D(base)
    exact = replace(base, initial_pose=base.references.start_poses())

    def at(gap, setup):
        p2 = Path((-1.0, gap, 0.0), [Line(2.0)])
        refs = FleetReferences([setup.references.robots[0], replace(setup.references.robots[1], path=p2)])
        x0, y0, th0 = refs.start_poses()
        dx, dy, dth = (np.asarray(a) - np.asarray(b) for a, b in zip(setup.initial_pose, base.references.start_poses()))
        return analyse(replace(setup, references=refs, initial_pose=(x0 + dx, y0 + dy, th0 + dth)), "feedback")

    touch = at(g, exact)
    assert touch.rho.sum() == 0.0 and touch.smallest_margin["margin"] == 0.0
    assert not [h for h in touch.hazards if h.kind in (HazardKind.COLLISION, HazardKind.CONTACT)]
    hit = at(float(np.nextafter(g, 0.0)), exact)
    assert hit.smallest_margin["margin"] == 0.0  # -1 ulp, reported to 1e-9 m
    assert [h.kind for h in hit.hazards if h.kind in (HazardKind.COLLISION, HazardKind.CONTACT)] == [
        HazardKind.COLLISION
    ]
    tubes = at(g, base)
    assert tubes.smallest_margin["margin"] == pytest.approx(-float(tubes.rho.sum()), abs=1e-9)
    assert [h.kind for h in tubes.hazards if h.kind in (HazardKind.COLLISION, HazardKind.CONTACT)] == [
        HazardKind.CONTACT
    ]


def test_the_reported_margin_and_place_are_rounded_to_1e_9_m_and_1e_6():
    setup = _crossing_at_half()
    rep = analyse(setup, "feedback")
    v, T = 0.05, 0.04
    exact = (math.sqrt(2) - 2) * v * T / 2 - 0.07 - float(rep.rho.sum())
    assert rep.smallest_margin["margin"] == round(exact, 9)
    t_k = rep.smallest_margin["time"]
    _, _, _, x, y, _ = setup.references.desired(np.array([t_k]))
    mid = [round(float(0.5 * (x[0, 0] + x[0, 1])), 6), round(float(0.5 * (y[0, 0] + y[0, 1])), 6)]
    assert rep.smallest_margin["where"] == mid and mid[0] != round(float(0.5 * (x[0, 0] + x[0, 1])), 7)


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_a_contact_is_dated_at_the_first_negative_margin_of_the_coordinated_references():
    # Feedback coordination on the crossing: a slows down, so the references never come within D; the tubes
    # (2.9 cm) still overlap for a while. The contact is dated at the first sample whose bound is below
    # D + rho_a + rho_b.
    setup = _crossing_at_half(True)
    rep = analyse(setup, "feedback")
    (c,) = [h for h in rep.hazards if h.kind is HazardKind.CONTACT]
    x, y, _ = (
        np.column_stack(z) for z in zip(*(r.path.pose(rep.dry.s[:, k]) for k, r in enumerate(setup.references.robots)))
    )
    d = np.hypot(x[:, 0] - x[:, 1], y[:, 0] - y[:, 1])
    lb = 0.5 * (d[:-1] + d[1:] - 0.04 * 0.05 * (rep.dry.rates[:, 0] + rep.dry.rates[:, 1]))
    need = 0.07 + float(rep.rho.sum())
    k = int(np.argmax(np.minimum(d[:-1], lb) < need))
    assert k > 0 and c.time == pytest.approx(k * 0.04, abs=1e-9) and d.min() > 0.07
    assert rep.smallest_margin["margin"] == pytest.approx(float(np.min(np.minimum(d[:-1], lb)) - need), abs=1e-9)
    assert rep.verdict is Verdict.FAILS and rep.reasons == ()
    # With exact initial poses (no tubes) the same coordinated crossing holds; the penalties engaged, so it is evidence.
    exact = analyse(replace(setup, initial_pose=setup.references.start_poses()), "feedback")
    assert exact.verdict is Verdict.UNPROVEN and exact.smallest_margin["margin"] > 0
    assert exact.reasons == (
        "no hazard predicted, not a proof: feedback coordination acts on measured poses, so the coordinated references "
        "depend on the tracking errors; the dry run under perfect tracking is evidence, not a proof "
        "(coordination.method: planned can be certified)",
    )


def test_far_apart_lanes_report_no_pair_no_wait_and_the_certificates_statement():
    base = _two_robots(1.0)
    pl = analyse(replace(base, initial_pose=base.references.start_poses()), "planned")
    assert pl.smallest_margin == {"margin": None, "robots": [], "time": None, "where": None}
    assert pl.waits == {} and pl.verdict is Verdict.CERTIFIED and pl.hazards == ()
    assert pl.reasons == (
        "certified: the planned references are fixed before the run, Theorem 1's hypotheses hold on them, and every "
        "pair keeps |p_ref,i - p_ref,j| >= D + rho_i + rho_j (between samples too), so by (20) the continuous-time "
        "loop with the exact pose is collision-free; and the robust tubes of the sampled-data loop at T = 0.04 s with "
        "|dp| <= 0 mm, |dtheta| <= 0 mrad, latency 0 samples (no sensing declared: exact pose, no latency) never "
        "meet (D + rho_i(t) + rho_j(t), between samples too)",
    )


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_an_unbreakable_tie_is_a_note_at_the_time_of_the_decision():
    rep = analyse(_pair(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((1.0, 0.0, math.pi), [Line(2.0)])), "feedback")
    ties = [d for d in rep.dry.decisions if "tie" in d[3]]
    notes = [h for h in rep.hazards if h.kind is HazardKind.TIE]
    assert len(ties) == len(notes) == 1 and len(rep.dry.decisions) >= 1
    (tt, lo, hi, rule), (h,) = ties[0], notes
    assert h.robots == (lo, hi) and h.time == tt and h.blocking is False and h.where is None
    assert h.detail == f"the rules cannot rank them: {rule}" and rule == "tie broken by file order"
    assert h.remedy == "explicit priorities or coordination.tie_break"


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_the_report_names_its_method_its_reference_sets_and_its_own_duration():
    import time

    setup = _crossing_at_half(True)
    t0 = time.perf_counter()
    rep = analyse(setup)  # feedback by default
    wall = time.perf_counter() - t0
    assert rep.method == "feedback" and 0.0 < rep.seconds <= wall
    assert rep.desired.label == "desired references"
    assert rep.coordinated.label == "coordinated references (feedback dry run)"
    assert "desired and coordinated (dry run) references" in rep.sample_time["lines"][0]
    assert analyse(_crossing_at_half(False)).method == "no"  # no coordination: neither method


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_times_are_reported_to_the_microsecond():
    # T = 1/35 s: sample instants have more than 6 decimals, and every reported time is rounded to 1e-6 s.
    setup = replace(_crossing_at_half(), sample_time=1.0 / 35.0)
    rep = analyse(setup, "feedback")
    t = rep.dry.t
    k = int(round(rep.smallest_margin["time"] * 35))
    assert rep.smallest_margin["time"] == round(float(t[k]), 6) != round(float(t[k]), 7)
    for nm in "ab":
        k = int(round(rep.finish_time[nm] * 35))
        assert rep.finish_time[nm] == round(float(t[k]), 6) != round(float(t[k]), 7)
    side = replace(
        _lanes(Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 0.09, 0.0), [Line(2.0)])), sample_time=1.0 / 35.0
    )
    spans = analyse(side, "feedback").waits["b"]
    a, b = spans[0][1], spans[-1][0]
    ka, kb = int(round(a * 35)), int(round(b * 35))
    assert (a, b) == (round(ka / 35, 6), round(kb / 35, 6)) and round(ka / 35, 7) != a and round(kb / 35, 7) != b


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_a_robot_parked_on_a_lane_leaves_the_other_held_at_its_hold_point_and_a_late_one_gets_a_duration():
    # 06: A parks on B's lane and B is held for good at its hold point. Cut at 20 s, A is also late: the suggested
    # duration covers A's planned finish (B never finishes: it does not count).
    sc = _redteam("06_same_lane_overtake_blocked.yaml")
    rep = analyse(sc.setup(duration=20.0), "planned")
    fin = float(rep.plan.finish_time[0])
    assert np.isfinite(fin) and rep.plan.held_for_good == (1,)
    assert rep.suggested_duration == math.ceil(fin + 2.0)
    (dl,) = [h for h in rep.blocking if h.kind is HazardKind.DEADLOCK]
    assert dl.robots == ("B",) and dl.detail == "held at its hold point for good (waits for robot A)"
    assert dl.remedy == "move the depot or the stopped robot off the lane, or another route"
    s_end = float(rep.dry.s[-1, 1])
    x, y, _ = sc.setup().references.robots[1].path.pose(np.array([s_end]))
    assert dl.where == pytest.approx((float(x[0]), float(y[0])), abs=1e-12) and dl.time == 20.0
    (inc,) = [h for h in rep.blocking if h.kind is HazardKind.INCOMPLETE]
    assert inc.robots == ("A",) and inc.remedy == f"a duration of at least {rep.suggested_duration:g} s"


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_a_robot_held_behind_a_stopped_one_is_deadlocked_in_feedback():
    # The crossing of the lanes x = 0.5 (a, northwards) and y = 0.5 (b, eastwards), turned by 30 degrees: b yields to
    # a, which is declared stopped at 20 s. At the end (20.4 s) b is held waiting for a robot that cannot move (not
    # finished, but stopped): a deadlock, placed where b's reference stops.
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    pa = Path((0.5 * c + 0.5 * s, 0.5 * s - 0.5 * c, math.radians(120.0)), [Line(2.0)])
    pb = Path((-0.5 * c - 0.5 * s, 0.5 * c - 0.5 * s, math.radians(30.0)), [Line(2.0)])
    setup = _lanes(pa, pb, duration=20.4, faults=_stop(0, 20.0))
    rep = analyse(setup, "feedback")
    assert rep.finish_time == {"a": None, "b": None} and rep.waits["b"][-1][1] == pytest.approx(20.4)
    (dl,) = [h for h in rep.blocking if h.kind is HazardKind.DEADLOCK and h.robots == ("b",)]
    assert dl.detail == "held by the penalty for good (waits for robot a)"
    x, y, _ = pb.pose(np.array([float(rep.dry.s[-1, 1])]))
    assert dl.where == pytest.approx((float(x[0]), float(y[0])), abs=1e-12) and dl.time == pytest.approx(20.4)
    (st,) = [h for h in rep.hazards if h.robots == ("a",) and h.kind is HazardKind.INCOMPLETE]
    assert st.blocking is False and st.time == 20.0
    assert (st.detail, st.remedy) == (
        "stops for good (a declared fault): its path is not completed",
        "remove the fault",
    )
    # Without the stop, a still moves at the end: b is only late.
    free = analyse(replace(setup, faults=None), "feedback")
    assert [h.kind for h in free.blocking if h.robots == ("b",)] == [HazardKind.INCOMPLETE]


@pytest.mark.slow  # issue 22 class 1: a dry run or two each; the mutation run includes the slow tests
def test_what_the_robust_certificate_does_not_cover_is_named_in_the_planned_reason_and_never_in_the_feedback_one():
    from toolkit.fleet.stages.sensing import CameraSensor

    base = _two_robots(1.0)
    setup = replace(
        base, initial_pose=base.references.start_poses(), sensor=CameraSensor(position_noise=1e-6), actuator=_Lagging()
    )
    pl = analyse(setup, "planned")
    assert pl.verdict is Verdict.UNPROVEN and pl.robust.certificate.status.name == "CERTIFIED"  # the noise: covered
    assert pl.reasons[0].endswith(
        "but the robust certificate does not cover the actuator model (lag, deadband, wheel limits) of every robot: "
        "the tube takes the input applied"
    )
    assert pl.robust.not_covered == (
        "the actuator model (lag, deadband, wheel limits) of every robot: the tube takes the input applied",
    )
    fb = analyse(setup, "feedback")
    assert fb.verdict is Verdict.UNPROVEN and fb.robust is None
    assert fb.reasons == (
        "no hazard predicted, not a proof: the dry run never engages the penalties and keeps every pair outside "
        "the tubes; the margin is positive, but the run's references are not fixed before it (use "
        "coordination.method: planned)",
    )


def test_a_robot_that_starts_at_speed_at_t_0_has_no_jump_in_its_coordinated_references(monkeypatch):
    # v_start = v_max: the reference moves from the first instant. At t = 0 the robot has started (t >= start),
    # so v_ref(0) = v_start: no step from rest, no broken continuity, and (v_start, 0) is a visited operating point.
    import toolkit.verify.sampling_fleet as sf
    from toolkit.verify.safety import sample_time_validity

    fast = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05, v_start=0.05)
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    p1, p2 = Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 1.0, 0.0), [Line(2.0)])
    refs = FleetReferences(
        [
            RobotReference("a", p1, plan_profile(p1, fast, solver="sweep")),
            RobotReference("b", p2, plan_profile(p2, lim, solver="sweep")),
        ]
    )
    setup = FleetSetup(refs, CTRL, 0.07, 0.04, 60.0, refs.start_poses(), gamma=0.1)
    rep = analyse(setup, "feedback")
    assert list(rep.coordinated.violations) == [] and rep.verdict is Verdict.UNPROVEN
    assert rep.coordinated.robots[0].max_abs_v_ref == pytest.approx(0.05)
    seen = {}
    monkeypatch.setattr(sf, "fleet_sample_time", lambda *a, source: seen.update(v=a[3]))
    sample_time_validity(setup, rep.dry)
    K = rep.dry.rates.shape[0]
    assert seen["v"][K + 1, 0] == pytest.approx(0.05)  # the coordinated point at t = 0


@pytest.mark.slow  # issue 22 class 1: a planned dry run
def test_a_voided_jump_of_one_robot_does_not_hide_the_broken_hypothesis_of_another():
    # 21 with B starting at speed at 3 s: its coordinated references jump from rest (0.05 m/s in one sample,
    # 1.25 m/s^2 > a_ref_max = 1), which no declared fault explains; A's jump inside its slow-down window is voided.
    from toolkit.fleet.references import FleetReferences

    setup = _redteam("21_slow_robot_crossing.yaml").setup()
    a, b = setup.references.robots
    fast = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05, v_start=0.05)
    b = replace(b, profile=plan_profile(b.path, fast, solver="sweep"), start_time=3.0)
    rep = analyse(replace(setup, references=FleetReferences([a, b])), "planned")
    assert [v.robot for v in rep.coordinated.violations] == ["A", "B"]
    coord = [h for h in rep.hazards if h.kind is HazardKind.HYPOTHESIS and "coordinated" in h.detail]
    assert [(h.robots, h.time) for h in coord] == [(("B",), pytest.approx(3.0 - 0.04))]
    assert rep.verdict is Verdict.FAILS


@pytest.mark.slow  # issue 22 class 1: two dry runs
def test_a_clock_that_reaches_the_end_up_to_round_off_has_finished_at_that_sample():
    # 2 m at a constant 0.05 m/s (starting and ending at speed): the profile lasts 40 s, i.e. 1000 samples of 0.04 s;
    # the clock's sum of 1000 steps misses 40 s by round-off only (1e-12 s): finished at t = 40 s, not one sample later.
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05, v_start=0.05, v_end=0.05)
    p1, p2 = Path((-1.0, 0.0, 0.0), [Line(2.0)]), Path((-1.0, 1.0, 0.0), [Line(2.0)])
    refs = FleetReferences(
        [RobotReference(n, p, plan_profile(p, lim, solver="sweep")) for n, p in (("a", p1), ("b", p2))]
    )
    assert np.allclose(refs.duration, 40.0, rtol=0, atol=1e-9)
    for duration in (60.0, 40.0):  # the run may end exactly there
        setup = FleetSetup(refs, CTRL, 0.07, 0.04, duration, refs.start_poses(), coordination=False)
        rep = analyse(setup, "feedback")
        assert rep.finish_time == {"a": 40.0, "b": 40.0}
        assert not [h for h in rep.hazards if h.kind is HazardKind.INCOMPLETE]


def test_the_coordinated_turn_rates_are_the_desired_ones_times_the_clock_rate(monkeypatch):
    # A robot on a quarter circle (omega_des = v / 0.5 m) near a straight lane: the coordinated operating points are
    # (P v_des, P omega_des) at the dry run's clocks, zero before the start.
    import toolkit.verify.sampling_fleet as sf
    from toolkit import Arc
    from toolkit.verify.safety import sample_time_validity

    setup = _lanes(
        Path((-1.0, 0.0, 0.0), [Line(0.5), Arc(0.5, math.pi / 2)]), Path((0.5, -1.0, math.pi / 2), [Line(2.0)])
    )
    rep = analyse(setup, "feedback")
    seen = {}
    monkeypatch.setattr(sf, "fleet_sample_time", lambda *a, source: seen.update(w=a[4]))
    sample_time_validity(setup, rep.dry)
    K = rep.dry.rates.shape[0]
    _, _, _, _, _, wd = setup.references.state_at(rep.dry.tau[:K])
    assert np.abs(wd[:, 0]).max() == pytest.approx(0.05 / 0.5, rel=1e-6)
    assert np.array_equal(seen["w"][K + 1 :], wd * rep.dry.rates)


def _three(paths, duration, **kw):
    """Three robots a, b, c at 0.05 m/s (a = 0.05 m/s^2) on ``paths``, with the 1 cm / 0.05 rad offset of _lanes."""
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    refs = FleetReferences([RobotReference(n, p, plan_profile(p, lim, solver="sweep")) for n, p in zip("abc", paths)])
    x0, y0, th0 = refs.start_poses()
    return FleetSetup(refs, CTRL, 0.07, 0.04, duration, (x0 + 0.01, y0 - 0.01, th0 + 0.05), gamma=0.1, **kw)


@pytest.mark.slow  # issue 22 class 1: a dry run; the mutation run includes the slow tests
def test_a_late_robot_after_a_wait_for_cycle_still_gets_its_hazard():
    # a and b: the unplannable side lanes (each depot on the other's lane, a wait-for cycle); c: a 4 m lane far
    # away, which needs about 82 s at 0.05 m/s and is cut at 60 s. The cycle is one hazard; c, listed after the
    # robots of the cycle, is still reported late.
    paths = [
        Path((-1.0, 0.0, 0.0), [Line(2.0)]),
        Path((-1.0, 0.09, 0.0), [Line(2.0)]),
        Path((-1.0, 5.0, 0.0), [Line(4.0)]),
    ]
    rep = analyse(_three(paths, 60.0), "planned")
    (dl,) = [h for h in rep.blocking if h.kind is HazardKind.DEADLOCK]
    assert set(dl.robots) == {"a", "b"} and dl.time == 60.0 and dl.where is None
    assert dl.detail == "each waits for the next (a cycle in the wait-for graph)"
    assert (
        dl.remedy == "move a depot or the stopped robot off the other robots' lanes, or another route"
    )  # planned already
    (late,) = [h for h in rep.blocking if h.kind is HazardKind.INCOMPLETE]
    assert late.robots == ("c",) and late.time == 60.0
    assert rep.finish_time["c"] is None and rep.suggested_duration is not None and rep.suggested_duration > 60.0
    assert late.remedy == f"a duration of at least {rep.suggested_duration:g} s"
