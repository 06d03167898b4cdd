"""Planned coordination: zone geometry, the acyclic order, hold points never crossed, continuous release,
and the fleet loop honouring the rate table exactly."""

import math
from dataclasses import replace

import numpy as np
import pytest

from toolkit import Arc, Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet import FleetSetup, simulate
from toolkit.fleet.planning.planned import conflict_zones, order_zones, planned_clock_rates
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.scenarios.fleetgen import random_fleet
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
    from toolkit.fleet.planning.planned import _Precedence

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
    assert rep.continuous_time_certified and all(v is not None for v in rep.finish_time.values())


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


@pytest.mark.slow
def test_the_loop_follows_the_planned_references_exactly(cross):
    sc, setup, plan = cross
    res = simulate(setup)
    rep = analyse(setup, "planned")
    K = len(res.v)
    assert np.array_equal(res.s[:K], rep.dry.s[:K])
    assert rep.continuous_time_certified and res.collisions == () and all(res.completed.values())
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


@pytest.mark.slow
def test_explicit_priorities_decide_every_zone_in_planned_mode(cross):
    sc, setup, _ = cross
    order = ["S5", "N6", "N4", "W2", "E3", "E1"]
    ranks = np.array([order.index(n) for n in sc.names])
    plan = plan_for(replace(setup, clock_rates=None, ranks=ranks))
    assert all(ranks[d.hi] < ranks[d.lo] and d.rule == "explicit priority" for d in plan.decisions)
    rep = analyse(replace(setup, ranks=ranks), "planned")
    assert rep.continuous_time_certified  # the sampled-data loop: V (19) has no robust bound on 90 s (not strict)


def _rt(name):
    from pathlib import Path as FsPath

    from toolkit.scenarios.schema import load_scenario

    return load_scenario(str(FsPath(__file__).parent / "data" / "redteam_planned" / name))


@pytest.mark.slow
def test_an_unplannable_conflict_holds_the_robots_that_cannot_go_first():
    from toolkit.fleet import simulate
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
    assert analyse(setup, "planned").continuous_time_certified


# ---------------------------------------------------------------- the planned mode's terms, one by one


def _zone(a_i, b_i, a_j, b_j):
    from toolkit.fleet.planning.zones import ConflictZone

    return ConflictZone(0, 1, a_i=a_i, b_i=b_i, a_j=a_j, b_j=b_j, reach=0.1, h_i=0.01, h_j=0.01)


def test_a_robot_starts_inside_exactly_when_its_hold_point_is_before_its_start():
    """The hold point is the last sample outside the zone: at s = 0 the start itself is outside (it is the hold
    point); at -h the first sample is already close."""
    from toolkit.fleet.planning.planned import _starts_inside

    z = _zone(0.0, 0.5, -0.01, 0.3)
    assert not _starts_inside(z, 0) and _starts_inside(z, 1)
    z = _zone(-0.01, 0.5, 0.0, 0.3)
    assert _starts_inside(z, 0) and not _starts_inside(z, 1)
    assert not _starts_inside(_zone(0.01, 0.5, 0.2, 0.3), 0)


def test_a_robot_ends_inside_exactly_when_its_exit_is_its_path_end_within_1e_9():
    from toolkit.fleet.planning.planned import _ends_inside

    length = np.array([1.0, 2.0])
    z = _zone(0.1, 0.7, 0.2, 2.0)  # j's exit is its end, i's is not
    assert _ends_inside(z, 1, length) and not _ends_inside(z, 0, length)
    z = _zone(0.1, 1.0, 0.2, 1.5)
    assert _ends_inside(z, 0, length) and not _ends_inside(z, 1, length)
    # the tolerance: an exit computed as N h, 1e-9 short of the end, is the end; further short it is not
    assert _ends_inside(_zone(0.1, 1.0 - 1e-9, 0.2, 0.5), 0, length)
    assert not _ends_inside(_zone(0.1, 1.0 - 3e-9, 0.2, 0.5), 0, length)


def _decision(z, hi, lo, hold=()):
    from toolkit.fleet.planning.planned import ZoneDecision

    return ZoneDecision(z, hi, lo, "rule", hold)


def test_the_checked_graph_of_decisions_is_none_exactly_for_the_cyclic_choice():
    """Two robots crossing twice in opposite orders: of the four choices only 'A first where A is late, B first
    where B is late' is a cycle; every other choice gives the same graph checked or not, and a held zone adds no
    edge while the zones after it still do."""
    from toolkit.fleet.planning.planned import _graph_of

    refs = _crossing_twice()
    zones = conflict_zones(refs, 0.07, np.full(2, 0.03), 0.006)
    late_for_a = max(range(2), key=lambda q: zones[q].a_i)
    for first in ((0, 0), (0, 1), (1, 0), (1, 1)):  # who goes first in zones 0 and 1
        ds = [_decision(zones[q], first[q], 1 - first[q]) for q in range(2)]
        cyclic = first[late_for_a] == 0 and first[1 - late_for_a] == 1
        g = _graph_of(refs, zones, 0.1, ds, check=True)
        assert (g is None) == cyclic, first
        if not cyclic:
            want = _graph_of(refs, zones, 0.1, ds)
            assert g.decision_edges == want.decision_edges and g.path_edges == want.path_edges
            # "hi leaves q before lo enters q": node 4 q + 2 side + (0 enter, 1 leave)
            assert g.decision_edges == [(4 * q + 2 * first[q] + 1, 4 * q + 2 * (1 - first[q])) for q in range(2)]
    ds = [_decision(zones[0], 0, 1, hold=(1,)), _decision(zones[1], 1, 0)]
    assert _graph_of(refs, zones, 0.1, ds).decision_edges == [(4 + 3, 4 + 0)]


def test_a_fleet_without_zones_has_empty_margins_and_free_clocks():
    from toolkit.fleet.planning.planned import plan

    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    paths = [Path((0.0, 0.0, 0.0), [Line(1.0)]), Path((0.0, 1.0, 0.0), [Line(1.0)])]
    refs = FleetReferences(
        [RobotReference(str(k), p, plan_profile(p, lim, solver="sweep")) for k, p in enumerate(paths)]
    )
    p = plan(refs, 0.07, np.full(2, 0.03), 0.04, 30.0, 0.1, np.full(2, 0.05), np.arange(2))
    assert p.zones == () and p.decisions == () and p.conflicts == () and p.held_for_good == ()
    assert p.gamma_z.shape == (0,) and p.ramp.shape == (0,)
    assert p.clock_rates.shape == (750, 2) and np.all(p.clock_rates == 1.0)


def _greedy_robot_order(proposals):
    """The fallback's documented greedy, independently: take the proposals in order, reverse one exactly when the
    kept "hi before lo" relation already leads from lo to hi (keeping it would close a cycle of robots)."""
    kept = set()

    def leads(a, b):
        frontier, seen = {a}, {a}
        while frontier:
            frontier = {w for u, w in kept if u in frontier} - seen
            seen |= frontier
        return b in seen

    out, forced = [], []
    for strength, hi, lo, rule, q, hold in proposals:
        rev = not hold and leads(lo, hi) and (hi, lo) not in kept
        if rev:
            if strength == 0:
                forced.append((hi, lo, rule))
            hi, lo = lo, hi
        if not hold:
            kept.add((hi, lo))
        out.append((q, hi, lo, rule, hold, rev))
    return out, forced, kept


def _acyclic_relation(kept, n):
    indeg = {u: sum(1 for a, b in kept if b == u) for u in range(n)}
    done, free = 0, [u for u in range(n) if indeg[u] == 0]
    while free:
        u = free.pop()
        done += 1
        for a, b in kept:
            if a == u:
                indeg[b] -= 1
                if indeg[b] == 0:
                    free.append(b)
    return done == n


def _check_robot_order(proposals, n, tie_rank):
    from toolkit.fleet.planning.planned import _robot_order

    names = tuple(f"r{k}" for k in range(n))
    zones = [f"zone{q}" for q in range(len(proposals))]
    decided, conflicts = _robot_order(zones, proposals, n, tie_rank, names)
    want, forced, kept = _greedy_robot_order(proposals)
    assert len(decided) == len(proposals)
    for q, hi, lo, rule, hold, rev in want:
        d = decided[q]
        assert (d.zone, d.hi, d.lo, d.hold) == (zones[q], hi, lo, hold)
        suffix = "; reversed to keep the priority order of robots acyclic" if rev else ""
        assert d.rule == rule + suffix + " (total order of robots)"
    assert [c[:2] for c in conflicts] == [f[:2] for f in forced]
    for (hi, lo, rule), c in zip(forced, conflicts):
        assert c[2] == f"robots {names[hi]} and {names[lo]}: the forced order ({rule}) contradicts stronger decisions"
    assert _acyclic_relation(kept, n)  # a total order of the robots exists
    return want, forced


def test_the_fallback_total_order_reverses_exactly_the_proposals_that_close_a_cycle():
    """toolkit.fleet.planning.planned._robot_order (used when the event order paints itself into a corner): every
    decision is its proposal or, when keeping it would close a cycle of robots, the reverse; the kept relation is a
    total order's (acyclic); held zones keep their robots as proposed; a reversed forced decision is a conflict."""
    seen = {"reversed": 0, "forced": 0, "hold": 0}
    for seed in range(12):
        rng = np.random.default_rng(seed)
        n, m = int(rng.integers(3, 6)), int(rng.integers(4, 11))
        proposals = []
        for q in range(m):
            hi, lo = (int(v) for v in rng.choice(n, 2, replace=False))
            hold = (lo,) if rng.random() < 0.15 else ()
            proposals.append((int(rng.integers(0, 2)), hi, lo, f"rule{q}", q, hold))
        proposals.sort(key=lambda p: (p[0], p[4]))
        want, forced = _check_robot_order(proposals, n, rng.permutation(n))
        seen["reversed"] += sum(w[5] for w in want)
        seen["forced"] += len(forced)
        seen["hold"] += sum(bool(w[4]) for w in want)
    assert min(seen.values()) >= 2  # the draws reach every branch
    # A held zone against the order of the others keeps its robots: 1 before 0 twice, then 0 held behind... 1.
    held = [(1, 1, 0, "a", 0, ()), (1, 1, 0, "b", 1, ()), (0, 0, 1, "c", 2, (1,)), (0, 2, 1, "d", 3, ())]
    want, _ = _check_robot_order(held, 3, np.array([0, 1, 2]))
    assert [w[1:3] for w in want] == [(1, 0), (1, 0), (0, 1), (2, 1)]


def _t_fleet():
    """A crosses B and C; B crosses early on its path, A late, and B ends 0.25 m after the crossing (its release
    ramp is cut by its path's end); C ends on A's lane (inside its zone)."""
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    paths = [
        Path((-0.8, 0.0, 0.0), [Line(1.6)]),
        Path((0.0, -0.5, math.pi / 2), [Line(0.75)]),
        Path((0.4, -0.8, math.pi / 2), [Line(0.8)]),
    ]
    return FleetReferences(
        [RobotReference("ABC"[k], p, plan_profile(p, lim, solver="sweep")) for k, p in enumerate(paths)]
    )


def test_stopping_lengths_release_ramps_and_hold_slopes_follow_their_closed_forms():
    """_Timing, term by term (module docstring): gamma_Z = max(gamma, 1.2606 v_lo^2 / a_lo), l_Z = max(min(l,
    2 v_lo v_hi / a_lo, L_hi - b_hi), 1e-6), the moving hold point at slope min(1, a_lo gamma_Z / (2 v_lo v_hi));
    with a robot of the fixed set: gamma_Z at least 2 v_lo^2 / a_lo, l_Z = max(min(l, L_hi - b_hi), 1e-6), no
    moving hold point; a held zone or one without its close pairs keeps the fixed hold point."""
    from toolkit.fleet.planning.planned import PENALTY_BRAKE, ZoneDecision, _Timing
    from toolkit.fleet.planning.zones import moving_hold

    refs = _t_fleet()
    zones = conflict_zones(refs, 0.07, np.full(3, 0.03), 0.006)
    assert [(z.i, z.j) for z in zones] == [(0, 1), (0, 2)]
    v = np.array([0.08, 0.05, 0.03])
    a = np.array([0.05, 0.05, 0.1])
    gamma, l = 0.05, 0.3
    seen = set()
    for fixed in (frozenset(), frozenset({2})):
        timing = _Timing(refs, v, a, gamma, l, fixed)
        for flip in ((0, 0), (0, 1), (1, 0), (1, 1)):
            ds = []
            for z, f in zip(zones, flip):
                hi, lo = (z.i, z.j) if f == 0 else (z.j, z.i)
                ds.append(ZoneDecision(z, hi, lo, "rule"))
            out, gz, ramp = timing(ds)
            for d, g, r in zip(out, gz, ramp):
                z, hi, lo = d.zone, d.hi, d.lo
                b_hi = z.b_i if hi == z.i else z.b_j
                is_fixed = hi in fixed or lo in fixed
                g_want = max(gamma, PENALTY_BRAKE * v[lo] ** 2 / a[lo])
                r_want = max(min(l, 2 * v[lo] * v[hi] / a[lo], refs.length[hi] - b_hi), 1e-6)
                if is_fixed:
                    g_want = max(g_want, 2 * v[lo] ** 2 / a[lo])
                    r_want = max(min(l, refs.length[hi] - b_hi), 1e-6)
                assert g == pytest.approx(g_want, rel=1e-12) and r == pytest.approx(r_want, rel=1e-12)
                if is_fixed:
                    assert d.advance is None
                else:
                    slope = min(1.0, a[lo] * g_want / (2 * v[lo] * v[hi]))
                    s0, step, nodes = moving_hold(z, hi, slope)
                    assert d.advance[0] == s0 and d.advance[1] == step and np.array_equal(d.advance[2], nodes)
                    seen.add("slope<1" if slope < 1 else "slope=1")
                seen.add(("gamma" if g_want == gamma else "brake", int(np.argmin([l, 2 * v[lo] * v[hi] / a[lo],
                         refs.length[hi] - b_hi])) if r_want > 1e-6 else "floor"))  # fmt: skip
    # every term binds somewhere
    assert {"slope<1", "slope=1", ("gamma", 1), ("brake", 1), ("brake", 2)} <= seen
    assert any(s[1] == "floor" for s in seen if isinstance(s, tuple))
    # a held zone and a zone without its close pairs: the fixed hold point
    z0 = zones[0]
    ds = [ZoneDecision(z0, 0, 1, "held", (1,)), ZoneDecision(replace(z0, near_i=None), 0, 1, "no pairs")]
    out, _, _ = _Timing(refs, v, a, gamma, l)(ds)
    assert [d.advance for d in out] == [None, None]
    # a hi at rest: the slope's guard gives 1 (no division by zero)
    out, gz, _ = _Timing(refs, np.array([0.08, 0.0, 0.03]), a, gamma, l)([ZoneDecision(z0, 1, 0, "r")])
    assert np.array_equal(out[0].advance[2], moving_hold(z0, 1, 1.0)[2])


def _v_fleet(lengths=(1.6, 0.75, 0.8), v_max=(0.05, 0.04, 0.03)):
    paths = [
        Path((-0.8, 0.0, 0.0), [Line(lengths[0])]),
        Path((0.0, -0.5, math.pi / 2), [Line(lengths[1])]),
        Path((0.4, -0.8, math.pi / 2), [Line(lengths[2])]),
    ]
    lims = [ProfileLimits(v_max=v, omega_max=1e9, m_x=0.0, a_max=0.05) for v in v_max]
    return FleetReferences(
        [
            RobotReference("ABC"[k], p, plan_profile(p, lim, solver="sweep"))
            for k, (p, lim) in enumerate(zip(paths, lims))
        ]
    )


def test_the_plan_uses_the_v_t_clearance_the_stopping_length_and_the_fleet_wide_ramp():
    """plan(): zones of reach D + 2 h + (max v T + 2 mm) + rho_i + rho_j with v the profiles' top speeds, h = 0.01
    on a short fleet; gamma_Z = max(gamma, 1.2606 v_lo^2 / a_lo); a blind robot's zones release over the
    fleet-wide ramp l = max(gamma, 2 max v^2 / min a) (cut by hi's path end)."""
    from toolkit.fleet.planning.planned import PENALTY_BRAKE, plan
    from toolkit.fleet.stages.faults import Fault, FaultSchedule

    refs = _v_fleet()
    v = np.array([0.05, 0.04, 0.03])
    assert np.allclose([np.max(r.profile.v) for r in refs.robots], v, rtol=0, atol=1e-12)
    rho, T, gamma, a = np.array([0.02, 0.03, 0.025]), 0.04, 0.05, np.array([0.05, 0.08, 0.1])
    for faults in (None, FaultSchedule(3, (Fault(0, "blind", 1.0, 2.0),))):
        p = plan(refs, 0.07, rho, T, 60.0, gamma, a, np.arange(3), faults=faults, search=False)
        assert len(p.zones) == 2
        hh = max(L / math.ceil(L / 0.01) for L in refs.length)
        for z, d, g, r in zip(p.zones, p.decisions, p.gamma_z, p.ramp):
            assert z.h_i == pytest.approx(refs.length[z.i] / math.ceil(refs.length[z.i] / 0.01), abs=1e-15)
            assert z.reach == pytest.approx(0.07 + 2 * hh + (0.05 * T + 0.002) + rho[z.i] + rho[z.j], abs=1e-12)
            b_hi = z.b_i if d.hi == z.i else z.b_j
            g_want = max(gamma, PENALTY_BRAKE * v[d.lo] ** 2 / a[d.lo])
            if faults is None:
                assert g == pytest.approx(g_want, rel=1e-9)
                assert r == pytest.approx(
                    max(min(0.3, 2 * v[d.lo] * v[d.hi] / a[d.lo], refs.length[d.hi] - b_hi), 1e-6)
                )
            else:  # robot 0 is in both zones
                l = max(gamma, 2 * 0.05**2 / 0.05)
                assert g == pytest.approx(max(g_want, 2 * v[d.lo] ** 2 / a[d.lo]), rel=1e-9)
                assert r == pytest.approx(max(min(l, refs.length[d.hi] - b_hi), 1e-6), rel=1e-9)
                assert d.advance is None
    assert any(max(min(0.1, refs.length[d.hi] - (z.b_i if d.hi == z.i else z.b_j)), 1e-6) == pytest.approx(0.1)
               for z, d in zip(p.zones, p.decisions))  # fmt: skip
    # gamma above 2 max v^2 / min a: the ramp is gamma (where hi's path is long enough after the zone)
    faults = FaultSchedule(3, (Fault(0, "blind", 1.0, 2.0),))
    p = plan(refs, 0.07, rho, T, 60.0, 0.2, a, np.arange(3), faults=faults, search=False)
    want = [
        max(min(0.2, refs.length[d.hi] - (z.b_i if d.hi == z.i else z.b_j)), 1e-6) for z, d in zip(p.zones, p.decisions)
    ]
    assert np.allclose(p.ramp, want, rtol=1e-12, atol=0) and 0.2 in want


def test_the_sampling_step_is_coarser_from_500_m_of_paths():
    """h = 0.01 below 500 m of paths in all, 0.025 from 500 m (both sides of the boundary), and plan() uses it."""
    from toolkit.fleet.planning.planned import plan, sampling_step

    assert sampling_step(499.99) == 0.01 and sampling_step(np.nextafter(500.0, 0)) == 0.01
    assert sampling_step(500.0) == 0.025 and sampling_step(1e4) == 0.025
    refs = _v_fleet(lengths=(3.0, 2.0, 0.8))
    p = plan(refs, 0.07, np.full(3, 0.02), 0.04, 1.0, 0.05, np.full(3, 0.05), np.arange(3), search=False)
    assert p.zones
    for z in p.zones:  # the step of a short fleet: each path cut into ceil(L / 0.01) equal pieces
        assert z.h_i == pytest.approx(refs.length[z.i] / math.ceil(refs.length[z.i] / 0.01 - 1e-9), abs=1e-12)


def _pair(angle_deg, t_b=0.0, len_a=1.6, len_b=1.6):
    """A east along y = 0 from x = -0.8; B through the origin at ``angle_deg``, 0.8 m before it, starting at t_b."""
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    th = math.radians(angle_deg)
    pa = Path((-0.8, 0.0, 0.0), [Line(len_a)])
    pb = Path((-0.8 * math.cos(th), -0.8 * math.sin(th), th), [Line(len_b)])
    return FleetReferences(
        [
            RobotReference("A", pa, plan_profile(pa, lim, solver="sweep")),
            RobotReference("B", pb, plan_profile(pb, lim, solver="sweep"), start_time=t_b),
        ]
    )


@pytest.mark.parametrize(
    "angle, t_b, lens, tie, first, rule",
    [
        (90.0, 100.0, (1.6, 1.6), (0, 1), 0, "arrives first (the desired passages do not overlap)"),
        (90.0, -100.0, (1.6, 1.6), (0, 1), 1, "arrives first (the desired passages do not overlap)"),
        (90.0, 5.0, (1.6, 1.6), (0, 1), 0, "first in the zone (arrivals more than the slack apart)"),
        (90.0, -5.0, (1.6, 1.6), (0, 1), 1, "first in the zone (arrivals more than the slack apart)"),
        (90.0, 2.5, (1.6, 1.6), (0, 1), 0, "first in the zone (arrivals more than the slack apart)"),
        (90.0, 1.5, (1.6, 1.6), (0, 1), 1, "from the right"),
        (29.5, 0.5, (1.6, 1.6), (1, 0), 0, "no overtaking (the leader on the shared lane first)"),
        (29.5, -0.5, (1.6, 1.6), (0, 1), 1, "no overtaking (the leader on the shared lane first)"),
        (30.5, 0.5, (1.6, 1.6), (0, 1), 1, "from the right"),  # B comes from A's right: B first
        (90.0, 0.5, (1.6, 1.6), (0, 1), 1, "from the right"),
        (-90.0, -0.5, (1.6, 1.6), (1, 0), 0, "from the right"),  # B from A's left: A first
        (159.5, 0.0, (1.6, 1.6), (0, 1), 1, "from the right"),
        (160.5, 0.0, (1.6, 2.0), (1, 0), 0, "shorter remaining"),
        (165.0, 0.0, (2.0, 1.6), (0, 1), 1, "shorter remaining"),
        (165.0, 0.0, (1.6, 1.6), (0, 1), 0, "tie broken by the tie-break order"),
        (165.0, 0.0, (1.6, 1.6), (1, 0), 1, "tie broken by the tie-break order"),
    ],
)
def test_each_rule_decides_its_zone_on_its_side_of_every_threshold(angle, t_b, lens, tie, first, rule):
    """The rules of the module docstring on one crossing, each threshold from both sides: the desired windows
    (with a 2 s slack) apart; arrivals more than the slack apart; headings within 30 degrees (a shared lane, the
    leader first); more than 20 degrees off head-on (from the right first); else the shorter remaining path, then
    the tie-break order."""
    refs = _pair(angle, t_b, *lens)
    zones = conflict_zones(refs, 0.07, np.full(2, 0.03), 0.006)
    assert len(zones) == 1
    z = zones[0]
    assert z.a_i >= 0 and z.a_j >= 0 and z.b_i < refs.length[0] and z.b_j < refs.length[1]  # nothing forced
    (d,), _, conflicts = order_zones(refs, zones, np.array(tie))
    assert (d.hi, d.lo, d.rule) == (first, 1 - first, rule) and conflicts == ()
    # the rule's own premise, computed independently from the desired times and the headings
    t = [refs.start_time[r] + np.interp([a, b], refs.robots[r].profile.s, refs.robots[r].profile.t)
         for r, a, b in ((0, z.a_i, z.b_i), (1, z.a_j, z.b_j))]  # fmt: skip
    apart = t[0][1] + 2 < t[1][0] - 2 or t[1][1] + 2 < t[0][0] - 2
    assert apart == rule.startswith("arrives first")
    if not apart:
        assert (abs(t[0][0] - t[1][0]) > 2) == rule.startswith("first in the zone")
    # The rules are invariant under a rotation of the whole fleet (they read relative headings only).
    for rot in (37.0, -121.0):
        c, sn, th = math.cos(math.radians(rot)), math.sin(math.radians(rot)), math.radians(rot)
        lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
        turned = []
        for r in refs.robots:
            (x0, y0, h0) = r.path.start
            p = Path((c * x0 - sn * y0, sn * x0 + c * y0, h0 + th), list(r.path.segments))
            turned.append(RobotReference(r.name, p, plan_profile(p, lim, solver="sweep"), start_time=r.start_time))
        refs_r = FleetReferences(turned)
        (dr,), _, _ = order_zones(refs_r, conflict_zones(refs_r, 0.07, np.full(2, 0.03), 0.006), np.array(tie))
        assert (dr.hi, dr.lo, dr.rule) == (d.hi, d.lo, d.rule), rot


def test_the_precedence_graph_orders_each_path_s_events_with_the_fleet_wide_ramp():
    """Along a path the events sit at the hold point (enter) and at b + l (leave, the end of the release), with
    the fleet-wide l = max(gamma, 2 max v^2 / min a): with l = 0.05 A leaves its first zone (b = 0.96) before it
    enters its second (a = 1.04); with 0.1 it would not."""
    from toolkit.fleet.planning.planned import plan

    refs = _v_fleet(v_max=(0.05, 0.05, 0.05))
    p = plan(refs, 0.07, np.full(3, 0.03), 0.04, 60.0, 0.03, np.full(3, 0.1), np.arange(3), search=False)
    l = max(0.03, 2 * 0.05**2 / 0.1)
    events = []  # robot A's events: (position, node)
    for q, z in enumerate(p.zones):
        if z.i == 0:
            events += [(max(z.a_i, 0.0), 4 * q), (min(z.b_i + l, refs.length[0]), 4 * q + 1)]
    events.sort()
    assert len(events) == 4 and events[1][0] < events[2][0]  # the leave of zone 0 before the enter of zone 1
    nodes = {n for _, n in events}
    chain = [(u, v) for u, v in p.precedence if u in nodes and v in nodes]
    assert sorted(chain) == sorted((events[k][1], events[k + 1][1]) for k in range(3))


def test_the_event_order_reverses_a_decision_that_would_close_a_cycle():
    """_event_order inserts the proposals in order; the one that closes a cycle of events is reversed (and, if it
    was forced, reported as a conflict); the graph stays acyclic."""
    from toolkit.fleet.planning.planned import _event_order

    refs = _crossing_twice()
    zones = conflict_zones(refs, 0.07, np.full(2, 0.03), 0.006)
    late, early = max(range(2), key=lambda q: zones[q].a_i), min(range(2), key=lambda q: zones[q].a_i)
    names = refs.names
    for strength in (0, 1):
        proposals = [(0, 0, 1, "first", late, ()), (strength, 1, 0, "second", early, ())]
        decided, graph, conflicts = _event_order(refs, zones, proposals, names, 0.1)
        d_late, d_early = decided[late], decided[early]
        assert (d_late.hi, d_late.lo, d_late.rule) == (0, 1, "first")
        assert (d_early.hi, d_early.lo) == (0, 1)
        assert d_early.rule == "second; reversed to keep the precedence graph acyclic"
        assert d_early.zone is zones[early] and d_late.zone is zones[late] and d_early.hold == ()
        assert _acyclic(graph.path_edges + graph.decision_edges)
        want = [(1, 0, "robots B and A: the forced order (second) contradicts stronger decisions")]
        assert conflicts == (want if strength == 0 else [])
    # without the contradiction nothing is reversed
    proposals = [(0, 0, 1, "first", late, ()), (1, 0, 1, "second", early, ())]
    decided, graph, conflicts = _event_order(refs, zones, proposals, names, 0.1)
    assert [d.rule for d in decided if d.zone is zones[early]] == ["second"] and conflicts == []
    assert len(graph.decision_edges) == 2


def test_the_search_reaches_the_uncoordinated_makespan_where_the_rules_do_not():
    """A long path crossing a short one that comes from its right: the rules send the short one first and the long
    one finishes late; the search (on by default, off with search=False) reverses the zone, and the makespan
    falls to its lower bound, the long reference's own desired finish (on the plan's grid T, within one step)."""
    from toolkit.fleet.planning.planned import plan

    refs = _pair(90.0, 0.0, 3.0, 1.0)
    args = (refs, 0.07, np.full(2, 0.03), 0.04, 120.0, 0.05, np.full(2, 0.05), np.arange(2))
    rules, searched = plan(*args, search=False), plan(*args)
    assert [(d.hi, d.lo, d.rule) for d in rules.decisions] == [(1, 0, "from the right")]
    assert [(d.hi, d.lo) for d in searched.decisions] == [(0, 1)]
    bound = float(np.max(refs.start_time + refs.duration))
    assert np.max(rules.finish_time) > bound + 1.0
    assert bound - 1e-9 <= np.max(searched.finish_time) <= bound + 0.04 + 1e-9
    # explicit priorities are never searched
    ranked = plan(*args, ranks=np.array([1, 0]))
    assert [(d.hi, d.lo, d.rule) for d in ranked.decisions] == [(1, 0, "explicit priority")]


@pytest.fixture
def search_spy(monkeypatch):
    """What ``plan`` hands to the order search: the rules' decisions, the flippable flags, the evaluation, the
    acyclicity test and the bound (the real search still runs)."""
    from toolkit.fleet.planning import planned as P

    seen = {}
    real = P.improve_order

    def spy(decisions, flippable, evaluate, acyclic, **kw):
        seen.update(decisions=tuple(decisions), flippable=list(flippable), evaluate=evaluate, acyclic=acyclic, **kw)
        return real(decisions, flippable, evaluate, acyclic, **kw)

    monkeypatch.setattr(P, "improve_order", spy)
    return seen


def _plan_args(refs, duration=120.0):
    return (refs, 0.07, np.full(refs.n, 0.03), 0.04, duration, 0.05, np.full(refs.n, 0.05), np.arange(refs.n))


def test_the_order_search_is_bounded_by_the_uncoordinated_makespan_and_sees_the_declared_faults(search_spy):
    from toolkit.fleet.planning.planned import SEARCH_STEP, plan
    from toolkit.fleet.stages.faults import Fault, FaultSchedule

    refs = _pair(90.0, 0.0, 3.0, 1.0)
    free = plan(*_plan_args(refs))
    # The bound: no order finishes before the last uncoordinated reference, plus one step of the search's grid.
    T_c = max(0.04, SEARCH_STEP)
    assert search_spy["bound"] == float(np.max(refs.start_time + refs.duration)) + T_c + 1e-9
    # The search's evaluation is the plan's clock table on the coarse grid: each finish within one coarse step.
    ev = np.asarray(search_spy["evaluate"](free.decisions), dtype=float)
    assert np.all(np.isfinite(ev)) and np.all(np.abs(ev - free.finish_time) <= T_c + 1e-9)
    # With B (robot 1) stopped for good at 5 s, the evaluation sees the stop: B never finishes, on any order.
    stopped = plan(*_plan_args(refs), faults=FaultSchedule(2, (Fault(1, "stop", 5.0),)))
    for ds in (stopped.decisions, search_spy["decisions"]):
        ev = np.asarray(search_spy["evaluate"](ds), dtype=float)
        assert not np.isfinite(ev[1]) and np.isfinite(ev[0])
    assert not np.isfinite(stopped.finish_time[1])
    # A slowed robot is slower in the search's table too: A at half speed from t = 0 finishes later.
    slow = plan(*_plan_args(refs), faults=FaultSchedule(2, (Fault(0, "slow", 0.0, fraction=0.5),)))
    ev_slow = np.asarray(search_spy["evaluate"](slow.decisions), dtype=float)
    assert ev_slow[0] > ev[0] + 10.0 and np.isfinite(ev_slow).all()


def test_the_order_search_may_only_try_acyclic_orders(search_spy):
    from toolkit.fleet.planning.planned import plan

    refs = _crossing_twice()
    p = plan(*_plan_args(refs))
    assert len(p.decisions) == 2 and search_spy["acyclic"](p.decisions)
    # The same robot first at both crossings is acyclic; opposite orders at the two crossings are a cycle.
    d0, d1 = search_spy["decisions"]
    for q in (0, 1):
        d = (d0, d1)[q]
        flipped = replace(d, hi=d.lo, lo=d.hi)
        trial = (flipped, d1) if q == 0 else (d0, flipped)
        same = len({x.hi for x in trial}) == 1
        assert search_spy["acyclic"](trial) is same, (q, [(x.hi, x.lo) for x in trial])
    assert search_spy["acyclic"]((replace(d0, hi=d0.lo, lo=d0.hi), replace(d1, hi=d1.lo, lo=d1.hi))) is (
        len({d0.hi, d1.hi}) == 1
    )


def test_the_order_search_never_flips_a_zone_a_robot_starts_or_ends_inside(search_spy):
    from toolkit.fleet.planning.planned import _ends_inside, _starts_inside, plan

    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)

    def fleet(a_start, a_len):
        pa = Path((a_start, 0.0, 0.0), [Line(a_len)])
        pb = Path((0.0, -0.8, math.pi / 2), [Line(1.6)])
        return FleetReferences(
            [
                RobotReference("A", pa, plan_profile(pa, lim, solver="sweep")),
                RobotReference("B", pb, plan_profile(pb, lim, solver="sweep")),
            ]
        )

    # A starts 2 cm before the crossing (inside the zone), ends far beyond it: the zone is forced, not searched.
    # A starts far before it and ends 1 cm past it (inside): forced as well. Far on both sides: free.
    for a_start, a_len, inside in ((-0.02, 1.0, "start"), (-0.8, 0.81, "end"), (-0.8, 1.6, None)):
        refs = fleet(a_start, a_len)
        plan(*_plan_args(refs))
        (d,) = search_spy["decisions"]
        z = d.zone
        starts = any(_starts_inside(z, r) for r in (z.i, z.j))
        ends = any(_ends_inside(z, r, refs.length) for r in (z.i, z.j))
        assert (starts, ends) == (inside == "start", inside == "end")
        assert not d.hold and search_spy["flippable"] == [inside is None]
    # A held zone (06: A parks on B's lane, B held for good) is never flipped either.
    sc = _rt("06_same_lane_overtake_blocked.yaml")
    plan_for(sc.setup())
    assert search_spy["flippable"] and not any(search_spy["flippable"])


@pytest.mark.parametrize("tie", [(0, 1), (1, 0)])
def test_a_forced_conflict_holds_exactly_the_robots_that_cannot_go_first(tie):
    """A zone two rules force in opposite directions (a start or an end inside it) is a conflict. Both held
    when both start inside; otherwise the one whose partner does not start inside goes first, and the partner
    waits at its hold point for good; when both may, the tie-break chooses. The rule says all of it."""
    refs = _pair(90.0)  # A and B, 1.6 m each: only the names and the lengths are read for a forced zone
    tie_rank = np.array(tie)
    cases = [
        # (a_i, b_i, a_j, b_j), hi, lo, rule suffix, hold, reasons
        ((-0.01, 0.5, -0.02, 0.5), 0, 1, "both held at their hold points", (0, 1), ["A starts", "B starts"]),
        # B starts and ends inside: A may not go first (B is already there), B may (A does not start inside)
        ((0.1, 0.5, -0.01, 1.6), 1, 0, "robot A held at its hold point", (0,), ["B starts", "B ends"]),
        ((-0.01, 1.6, 0.1, 0.5), 0, 1, "robot B held at its hold point", (1,), ["A starts", "A ends"]),
        # both end inside, neither starts inside: either may go first, the tie-break decides
        ((0.1, 1.6, 0.1, 1.6), tie.index(0), 1 - tie.index(0), None, None, ["A ends", "B ends"]),
    ]
    for (a_i, b_i, a_j, b_j), hi, lo, suffix, hold, reasons in cases:
        z = _zone(a_i, b_i, a_j, b_j)
        (d,), _, conflicts = order_zones(refs, [z], tie_rank)
        said = "; ".join(f"robot {r.split()[0]} {r.split()[1]} inside the zone" for r in reasons)
        why = f"robots A and B: {said}"
        if suffix is None:
            suffix = f"robot {'AB'[lo]} held at its hold point"
            hold = (lo,)
        assert (d.hi, d.lo, d.hold) == (hi, lo, hold), (a_i, b_i, a_j, b_j)
        assert d.rule == f"{why}; {suffix}"
        assert conflicts == ((0, 1, why),)
    # A single forced direction is no conflict: A starts inside, B ends inside, both say A first.
    (d,), _, conflicts = order_zones(refs, [_zone(-0.01, 0.5, 0.1, 1.6)], tie_rank)
    assert (d.hi, d.lo, d.hold, d.rule) == (0, 1, (), "robot A starts inside the zone") and conflicts == ()


def test_when_the_event_order_paints_itself_into_a_corner_the_robot_order_decides_every_zone(monkeypatch):
    """order_zones falls back to one total order of robots (``_robot_order``) when ``_event_order`` finds a zone
    that admits neither order; the fallback gets the same proposals and tie-break, and its graph is acyclic."""
    from toolkit.fleet.planning import planned as P

    refs = _crossing_twice()
    zones = conflict_zones(refs, 0.07, np.full(2, 0.03), 0.006)
    tie = np.array([1, 0])
    normal, _, _ = order_zones(refs, zones, tie)
    seen = {}
    real = P._robot_order

    def spy(zones_, proposals, n, tie_rank, names):
        seen.update(zones=zones_, proposals=list(proposals), n=n, tie_rank=tie_rank, names=names)
        return real(zones_, proposals, n, tie_rank, names)

    monkeypatch.setattr(P, "_event_order", lambda *a: (None, None, []))
    monkeypatch.setattr(P, "_robot_order", spy)
    decided, graph, conflicts = order_zones(refs, zones, tie)
    assert seen["zones"] is zones and seen["n"] == 2 and list(seen["tie_rank"]) == [1, 0]
    assert seen["names"] == refs.names and len(seen["proposals"]) == len(zones)
    # The event order lets A go first at one crossing and B at the other; one total order of robots puts the same
    # robot first at both, so it keeps the stronger proposal and reverses the other, and says so in the rule.
    assert len({d.hi for d in decided}) == 1 and {d.hi for d in normal} == {0, 1}
    first = "arrives first (the desired passages do not overlap)"
    assert [d.rule for d in normal] == [first, first]
    assert [d.rule for d in decided] == [
        f"{first} (total order of robots)",
        f"{first}; reversed to keep the priority order of robots acyclic (total order of robots)",
    ]
    assert [(d.zone, d.hi) for d in decided] == [(zones[0], normal[0].hi), (zones[1], normal[0].hi)]
    assert conflicts == () and _acyclic(graph.path_edges + graph.decision_edges)
