"""Planned coordination on the fleets users have: convoys on one lane, dense fleets of parking slots, forced runs.

Every planned run here is asserted collision-free from the run's own collisions, and deadlock-free where the
check found no conflict; where it found one, the run must be refused before it starts, and a forced run must
end without a collision.
"""

from dataclasses import replace

import numpy as np
import pytest

from toolkit.fleet import simulate
from toolkit.scenarios.fleetgen import convoy_fleet, dense_fleet
from toolkit.scenarios.schema import scenario_from_dict
from toolkit.verify.safety import HazardKind, analyse


def _run(d, method="planned"):
    sc = replace(scenario_from_dict(d, source=d["name"]), method=method)
    setup = sc.setup()
    rep = analyse(setup, method)
    return sc, setup, rep, simulate(setup)


def _makespan(res):
    ft = list(res.finish_time.values())
    return None if any(v is None for v in ft) else max(ft)


def _kinds(rep):
    return {h.kind for h in rep.blocking}


@pytest.fixture(scope="module")
def straight_convoy():
    seed = next(s for s in range(20) if convoy_fleet(s)["robots"][0]["path"]["segments"][1:] == [])
    return seed, _run(convoy_fleet(seed))


@pytest.mark.slow
def test_a_convoy_of_six_on_one_lane_follows_with_headway_and_completes(straight_convoy):
    """Six robots 10 cm apart (closer than the zones' reach) on one straight lane, speeds in random order."""
    seed, (sc, setup, rep, res) = straight_convoy
    speeds = [r["profile"]["constant"] for r in convoy_fleet(seed)["robots"]]
    assert len(set(speeds)) == 6 and sorted(speeds) != speeds  # faster robots behind slower ones
    assert not (_kinds(rep) & {HazardKind.CONFLICT, HazardKind.DEADLOCK, HazardKind.INCOMPLETE})
    assert res.collisions == () and str(res.status) == "completed" and all(res.completed.values())
    # Following, not overtaking: along the lane, every robot stays behind the one ahead of it by more than D.
    th = float(np.ravel(sc.robots[0].path.pose(np.array([0.0]))[2])[0])
    u = res.x * np.cos(th) + res.y * np.sin(th)  # position along the lane (K + 1, n); robot k starts k gaps back
    gaps = u[:, :-1] - u[:, 1:]
    assert gaps.min() > sc.diameter
    # The leader is the slowest robot ahead of everybody: it cannot finish later than when driving alone.
    lead = rep.plan.finish_time[0]
    assert lead <= sc.robots[0].start_time + sc.robots[0].path.length / speeds[0] + 1.0


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.slow
def test_convoys_plan_within_1_15_of_feedback_and_never_collide(seed):
    d = convoy_fleet(seed)
    _, _, rep, res = _run(d)
    assert res.collisions == () and str(res.status) == "completed"
    assert HazardKind.CONFLICT not in _kinds(rep)
    _, _, _, fb = _run(d, "feedback")
    if fb.collisions == () and _makespan(fb):
        assert _makespan(res) / _makespan(fb) <= 1.15


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.slow
def test_dense_fleets_of_slots_10_cm_apart_are_planned_without_deadlock(seed):
    d = dense_fleet(seed)
    assert 15 <= len(d["robots"]) <= 25
    xs = sorted(r["path"]["start"][0] for r in d["robots"])
    assert np.allclose(np.diff(xs), 0.10)
    _, _, rep, res = _run(d)
    assert rep.plan.conflicts == () and rep.plan.held_for_good == ()
    assert res.collisions == () and str(res.status) == "completed" and all(res.completed.values())


def test_a_dense_fleet_too_tight_to_plan_is_refused_naming_robots_and_a_forced_run_never_collides():
    """Slots 8.5 cm apart: closer than D + h + c, so no depot cap applies and every neighbour starts inside."""
    d = dense_fleet(0, spacing=0.085)
    sc, setup, rep, res = _run(d)
    conflicts = [h for h in rep.hazards if h.kind is HazardKind.CONFLICT]
    assert conflicts and all(len(h.robots) == 2 and h.detail for h in conflicts)  # refused: `simulate` reads these
    assert res.collisions == () and str(res.status) == "deadlock"  # the run as under --force
    named = {r for h in rep.blocking if h.kind is HazardKind.DEADLOCK for r in h.robots}
    assert set(res.deadlocked) <= named
    for h in rep.hazards:  # remedies never suggest the mode already in use
        assert "coordination.method: planned" not in h.remedy
    for nm in res.deadlocked:  # a robot that never finishes has no finish time, and a reason
        assert res.finish_time[nm] is None and "deadlock" in res.unfinished[nm]


def test_a_robot_that_starts_in_the_other_lane_never_waits_there():
    """A decision that makes the robot starting inside a zone wait (reversed by the graph) holds both robots."""
    from toolkit.fleet.planning.planned import ZoneDecision, _no_passing
    from toolkit.fleet.planning.zones import ConflictZone

    z = ConflictZone(0, 1, a_i=-0.01, b_i=0.3, a_j=0.5, b_j=0.8, reach=0.11)
    d_ok, d_bad = ZoneDecision(z, 0, 1, "starts inside"), ZoneDecision(z, 1, 0, "reversed")
    (kept,), parked = _no_passing([d_ok], ("a", "b"))
    assert kept == d_ok and parked == []
    (held,), parked = _no_passing([d_bad], ("a", "b"))
    assert set(held.hold) == {0, 1} and len(parked) == 1 and parked[0][:2] == (1, 0)


def test_a_robot_stopped_for_good_has_no_finish_time_and_says_why():
    d = convoy_fleet(1, robots=3)
    d["robots"][2]["faults"] = [{"at": 5.0, "stop": True}]
    d["coordination"]["method"] = "feedback"
    _, _, _, res = _run(d, "feedback")
    assert res.finish_time["c3"] is None and res.unfinished["c3"] == "stopped for good by a declared fault"
    assert res.completed["c1"] and res.finish_time["c1"] is not None and "c1" not in res.unfinished
    assert res.metrics()["unfinished"] == res.unfinished
