"""Planned coordination: zone geometry, the acyclic order, hold points never crossed, continuous release,
and the fleet loop honouring the rate table exactly."""

import math
from dataclasses import replace

import numpy as np
import pytest

from toolkit import Arc, Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet.fleetgen import random_fleet
from toolkit.fleet.harness import FleetSetup, simulate
from toolkit.fleet.planned import conflict_zones, order_zones, planned_clock_rates
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.scenarios.schema import load_scenario, scenario_from_dict
from toolkit.verify.safety import HazardKind, Verdict, analyse, plan_for, tracking_tubes

CTRL = Kostic2009.paper_experiment()


@pytest.fixture(scope="module")
def cross():
    sc = replace(load_scenario("crossroad6"), method="planned")
    setup = sc.setup()
    return sc, setup, plan_for(replace(setup, clock_rates=None))


def test_outside_its_zones_a_reference_keeps_the_tube_distance(cross):
    sc, setup, plan = cross
    refs = setup.references
    _, rho, _ = tracking_tubes(CTRL, refs, setup.initial_pose)
    for z in plan.zones[:6]:
        s_i = np.linspace(0, refs.length[z.i], 2001)
        s_j = np.linspace(0, refs.length[z.j], 2001)
        xi, yi, _ = refs.robots[z.i].path.pose(s_i)
        xj, yj, _ = refs.robots[z.j].path.pose(s_j)
        d = np.hypot(xi[:, None] - xj[None, :], yi[:, None] - yj[None, :]).min(axis=1)
        outside = (s_i <= z.a_i) | (s_i >= z.b_i + 0.011)
        assert d[outside].min() >= 0.07 + rho[z.i] + rho[z.j]


def _acyclic(edges):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    nodes = sorted({u for e in edges for u in e})
    ix = {u: k for k, u in enumerate(nodes)}
    g = coo_matrix(
        (np.ones(len(edges)), ([ix[a] for a, _ in edges], [ix[b] for _, b in edges])), shape=(len(nodes), len(nodes))
    )
    n_comp, _ = connected_components(g, directed=True, connection="strong")
    return n_comp == len(nodes)


def test_the_precedence_graph_is_acyclic_and_holds_every_decision(cross):
    _, _, plan = cross
    assert len(plan.decisions) == len(plan.zones) == 9  # 3 x 3 crossings
    assert _acyclic(list(plan.precedence))  # independent check (strongly connected components)
    for q, d in enumerate(plan.decisions):
        side = lambda r: 0 if r == d.zone.i else 1  # noqa: E731
        assert (4 * q + 2 * side(d.hi) + 1, 4 * q + 2 * side(d.lo)) in plan.precedence


def test_cyclic_rules_over_robots_need_no_reversal_in_the_event_graph():
    # Three lanes around a triangle; with a slack longer than the run every arrival counts as simultaneous,
    # so rule (iii) decides every crossing: over robots, "from the right" is cyclic (1 > 0 > 2 > 1), but each
    # robot leaves its first crossing before it reaches its second, so the events are consistent.
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    robots = []
    for k in range(3):
        a = 2 * math.pi * k / 3
        th = a + math.pi / 2
        x0, y0 = 0.4 * math.cos(a) - 1.0 * math.cos(th), 0.4 * math.sin(a) - 1.0 * math.sin(th)
        p = Path((x0, y0, th), [Line(2.0)])
        robots.append(RobotReference(str(k), p, plan_profile(p, lim, solver="sweep")))
    refs = FleetReferences(robots)
    zones = conflict_zones(refs, 0.07, np.full(3, 0.03), 0.006)
    decisions, graph, conflicts = order_zones(refs, zones, np.arange(3), slack=100.0)
    assert [d.rule for d in decisions] == ["from the right"] * 3 and conflicts == ()
    succ = {d.hi: d.lo for d in decisions}
    assert len(succ) == 3 and succ[succ[succ[0]]] == 0  # a cycle of robots
    assert _acyclic(graph.path_edges + graph.decision_edges)


def _crossing_twice():
    # A drives east along y = 0; B crosses it at x = 0.5 early on its path, loops over and crosses again at
    # x = -0.5 late on its path. A meets x = -0.5 early and x = 0.5 late.
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    pa = Path((-1.0, 0.0, 0.0), [Line(2.0)])
    pb = Path((0.5, -0.6, math.pi / 2), [Line(0.6), Arc(0.5, math.pi), Line(0.6)])
    return FleetReferences(
        [
            RobotReference("A", pa, plan_profile(pa, lim, solver="sweep")),
            RobotReference("B", pb, plan_profile(pb, lim, solver="sweep")),
        ]
    )


@pytest.mark.slow
def test_crossing_twice_in_opposite_orders_is_a_cycle_of_events():
    from toolkit.fleet.planned import _Precedence

    refs = _crossing_twice()
    zones = conflict_zones(refs, 0.07, np.full(2, 0.03), 0.006)
    assert len(zones) == 2
    late_for_a = max(range(2), key=lambda q: zones[q].a_i)
    early_for_a = 1 - late_for_a
    g = _Precedence(refs, zones, ramp_length=0.1)
    g.add(late_for_a, 0, 1)  # A first where A is late and B early: B waits early for A's late passage
    # Then B first where B is late: A would wait early for it: each waits for the other. Cycle.
    assert g.would_close_cycle(early_for_a, 1, 0)
    assert not g.would_close_cycle(early_for_a, 0, 1)
    # The planner never builds that cycle, and the dry run completes.
    x0, y0, th0 = refs.start_poses()
    rep = analyse(FleetSetup(refs, CTRL, 0.07, 0.04, 120.0, (x0, y0, th0), gamma=0.1), "planned")
    assert rep.verdict is Verdict.CERTIFIED and all(v is not None for v in rep.finish_time.values())


def test_hold_points_are_never_crossed_and_release_is_continuous(cross):
    sc, setup, plan = cross
    refs = setup.references
    K = plan.clock_rates.shape[0]
    rates, tau, s, _ = planned_clock_rates(refs, plan.decisions, plan.gamma_z, plan.ramp, setup.sample_time, K)
    assert np.array_equal(rates, plan.clock_rates) and rates.min() >= 0 and rates.max() <= 1
    for d, gz, ramp in zip(plan.decisions, plan.gamma_z, plan.ramp):
        a_lo = d.zone.a_i if d.lo == d.zone.i else d.zone.a_j
        b_hi = d.zone.b_i if d.hi == d.zone.i else d.zone.b_j
        hi_in = s[:, d.hi] <= b_hi
        assert np.all(s[hi_in, d.lo] < a_lo)  # lo never enters before hi has left
    # The rate is a C^1 function of an argument that moves at most (v_lo + gamma_z v_hi / l_Z) T per sample.
    v = np.array([float(np.max(r.profile.v)) for r in refs.robots])
    T = setup.sample_time
    bound = np.zeros(refs.n)
    for d, gz, ramp in zip(plan.decisions, plan.gamma_z, plan.ramp):
        bound[d.lo] += 2 / gz * (v[d.lo] + gz * v[d.hi] / ramp) * T
    assert np.all(np.abs(np.diff(rates, axis=0)).max(axis=0) <= bound + 1e-12)


def test_the_loop_follows_the_planned_references_exactly(cross):
    sc, setup, plan = cross
    res = simulate(setup)
    rep = analyse(setup, "planned")
    K = len(res.v)
    assert np.array_equal(res.s[:K], rep.dry.s[:K])
    assert rep.verdict is Verdict.CERTIFIED and res.collisions == () and all(res.completed.values())
    assert np.all(res.v_ref <= res.v_des + 1e-15) and np.all(res.v_ref >= 0)
    # v_ref ~ 0 intervals are reported as Theorem 1's "neither case" honestly.
    held = [r for r in rep.coordinated.robots if any(c.case is None and c.start > 0 for c in r.intervals)]
    assert held and set(rep.waits) >= {r.robot for r in held if r.robot in rep.waits}


def test_two_depots_in_each_others_lane_cannot_be_planned():
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    p1 = Path((-0.5, 0.0, 0.0), [Line(1.0)])  # ends at (0.5, 0) on robot 2's lane
    p2 = Path((0.5, -0.5, math.pi / 2), [Line(0.52)])  # ends on robot 1's end point, robot 1 ends on its lane
    refs = FleetReferences(
        [
            RobotReference("a", p1, plan_profile(p1, lim, solver="sweep")),
            RobotReference("b", p2, plan_profile(p2, lim, solver="sweep")),
        ]
    )
    x0, y0, th0 = refs.start_poses()
    setup = FleetSetup(refs, CTRL, 0.07, 0.04, 60.0, (x0, y0, th0), gamma=0.1)
    rep = analyse(setup, "planned")
    assert rep.verdict is Verdict.FAILS
    assert any(h.kind is HazardKind.CONFLICT for h in rep.hazards)


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("method", "fast", "coordination.method: must be 'feedback' or 'planned', got 'fast'"),
        ("tie_break", ["r1", "zz"], "coordination.tie_break: must be a list of distinct robot names"),
    ],
)
def test_bad_coordination_keys_name_the_field(key, value, message, tmp_path, capsys):
    import yaml

    from toolkit.cli import main

    d = random_fleet(1)
    d["coordination"][key] = value
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    code = main(["check", str(f)])
    out = capsys.readouterr()
    assert code == 2 and out.out == "" and message in out.err and len(out.err.strip().splitlines()) == 1


def test_tie_break_reaches_the_fleet_rules():
    d = random_fleet(1)
    d["coordination"]["tie_break"] = [r["name"] for r in d["robots"]][::-1]
    sc = scenario_from_dict(d)
    assert sc.setup().tie_break == tuple(d["coordination"]["tie_break"])


def test_coordination_figure_shows_both_modes(cross):
    from toolkit.report.plotting import coordination_figure

    sc, setup, plan = cross
    res = simulate(setup)
    zones = [(z.i, z.a_i, z.b_i) for z in plan.zones]
    pan = {
        "title": "planned",
        "result": res,
        "paths": [r.path for r in sc.robots],
        "rho": np.full(6, 0.03),
        "zones": zones,
    }
    fig = coordination_figure([pan, dict(pan, title="again", zones=[])], sc.diameter, "t")
    a, b = fig.axes[:2]
    assert len(a.patches) == len(b.patches) == 6 + 2 * 6  # tube bands, discs and tube circles
    assert len(a.lines) - len(b.lines) == len(zones)  # one thick stroke per conflict-zone interval


def test_a_rate_table_of_the_wrong_shape_is_refused(cross):
    from toolkit.errors import ParameterError

    _, setup, plan = cross
    with pytest.raises(ParameterError, match=r"clock_rates: must have shape \(K, n\) = \(2250, 6\)"):
        simulate(replace(setup, clock_rates=plan.clock_rates[:-1]))


def test_explicit_priorities_decide_every_zone_in_planned_mode(cross):
    sc, setup, _ = cross
    order = ["S5", "N6", "N4", "W2", "E3", "E1"]
    ranks = np.array([order.index(n) for n in sc.names])
    plan = plan_for(replace(setup, clock_rates=None, ranks=ranks))
    assert all(ranks[d.hi] < ranks[d.lo] and d.rule == "explicit priority" for d in plan.decisions)
    rep = analyse(replace(setup, ranks=ranks), "planned")
    assert rep.verdict is Verdict.CERTIFIED


def _rt(name):
    from pathlib import Path as FsPath

    from toolkit.scenarios.schema import load_scenario

    return load_scenario(str(FsPath(__file__).parent / "data" / "redteam_planned" / name))


def test_an_unplannable_conflict_holds_the_robots_that_cannot_go_first():
    from toolkit.fleet.harness import simulate
    from toolkit.verify.safety import plan_for

    # 01: each starts and ends on the other's lane: neither may go first, both held where they start.
    p = plan_for(_rt("01_headon_one_lane_blocked.yaml").setup())
    assert p.conflicts and set(p.held_for_good) == {0, 1}
    assert np.all(p.clock_rates == 0.0)
    # 06: A (ahead) may go first and parks on B's lane; B is held at its hold point for good.
    sc = _rt("06_same_lane_overtake_blocked.yaml")
    p = plan_for(sc.setup())
    assert p.conflicts and p.held_for_good == (1,) and p.blocked_by == {1: (0,)}
    res = simulate(sc.setup())
    assert not res.collisions and res.status == "deadlock" and res.deadlocked == ("B",) and res.completed["A"]


def test_a_stopped_robot_freezes_its_clock_and_holds_the_robots_behind():
    from toolkit.verify.safety import plan_for

    sc = _rt("19_stop_in_crossing_queue.yaml")
    p = plan_for(sc.setup())
    k = int(round(20.0 / sc.sample_time))
    assert np.all(p.clock_rates[k + 1 :, 0] == 0.0)  # A's reference stops with A
    assert set(p.held_for_good) == {1, 2} and np.isnan(p.finish_time[[0, 1, 2]]).all()


def _crossing_dict(faults=None):
    robots = []
    for k, (x0, y0, th) in enumerate(((-0.8, 0.0, 0.0), (0.0, -0.8, 90.0))):
        r = {
            "name": "AB"[k],
            "path": {"start": [x0, y0, th], "segments": [{"line": 1.6}]},
            "profile": {"constant": 0.08, "a_max": 0.05},
        }
        if faults and k == 0:
            r["faults"] = faults
        robots.append(r)
    return {
        "name": "crossing",
        "robot": {"diameter": 0.07, "v_max": 0.1, "omega_max": 2.0},
        "sample_time": 0.04,
        "duration": 60.0,
        "coordination": {"enabled": True, "method": "planned"},
        "robots": robots,
    }


def test_a_blind_robot_keeps_fixed_hold_points_and_the_wider_margins():
    """A robot with a declared blind fault may leave its tube, so its zones get no moving hold point and the
    fixed hold point's braking (2 v^2 / a) and fleet-wide release ramp; without the fault the zone moves."""
    plain = plan_for(scenario_from_dict(_crossing_dict(), source="x").setup())
    blind = plan_for(scenario_from_dict(_crossing_dict([{"at": 5.0, "blind": 2.0}]), source="x").setup())
    assert [d.advance is not None for d in plain.decisions] == [True]
    assert [d.advance for d in blind.decisions] == [None]
    assert np.all(blind.gamma_z >= 2 * 0.08**2 / 0.05 - 1e-12) and np.all(blind.gamma_z > plain.gamma_z)
    assert np.all(blind.ramp >= plain.ramp)


@pytest.mark.slow
def test_the_planned_crossroad_finishes_within_1_2_of_feedback_and_ahead_of_barrier_certificates():
    """Issue 21, item 3: behind fixed hold points the planned crossroad6 took 37.1-37.5 s (1.26-1.28x the
    feedback run's 29.4 s; the Robotarium's barrier certificates 40.9 s). Moving hold points and the order search
    bring it within 1.2x, certified and collision-free."""
    sc = load_scenario("crossroad6")
    fb = simulate(replace(sc, method="feedback").setup())
    setup = replace(sc, method="planned").setup()
    pl = simulate(setup)
    m_fb, m_pl = max(fb.finish_time.values()), max(pl.finish_time.values())
    assert not pl.collisions and all(pl.completed.values())
    assert m_pl <= 1.2 * m_fb and m_pl < 40.9
    assert analyse(setup, "planned").verdict is Verdict.CERTIFIED
