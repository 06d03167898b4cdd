"""The rule-abiding random fleets, and the measurement on a few of them (the full one is `cftc bench coordination`)."""

import numpy as np
import pytest

from toolkit.bench.coordination import analysis_timing, format_rows, run_pair, summarise
from toolkit.fleet.assumptions import check_desired_references
from toolkit.scenarios.fleetgen import DEPOT_CLEARANCE, random_fleet
from toolkit.scenarios.schema import load_scenario, scenario_from_dict


def test_same_seed_same_fleet_and_seeds_differ():
    assert random_fleet(3) == random_fleet(3)
    assert random_fleet(3) != random_fleet(4)


@pytest.mark.parametrize("seed", range(5))
def test_fleets_abide_by_the_rules(seed):
    sc = scenario_from_dict(random_fleet(seed))
    n = len(sc.robots)
    assert 4 <= n <= 10
    dense = [r.path.pose(np.linspace(0, r.path.length, 400))[:2] for r in sc.robots]
    for a, ra in enumerate(sc.robots):
        xa, ya = dense[a]
        for b in range(n):
            if a == b:
                continue
            xb, yb = dense[b]
            d = np.hypot(xa[:, None] - xb[None, :], ya[:, None] - yb[None, :])
            # Depots off every other lane; lanes cross but never share a stretch (one-way, no overtaking).
            assert d[[0, -1]].min() >= DEPOT_CLEARANCE - 0.02
            assert np.count_nonzero(d.min(axis=1) < 0.1) * ra.path.length / 399 <= 0.6
        # Depots outside the 2 m square, the lanes across it.
        assert not (0 < xa[0] < 2 and 0 < ya[0] < 2) and not (0 < xa[-1] < 2 and 0 < ya[-1] < 2)
    assert check_desired_references(sc.references(), sc.controller, sc.sample_time, sc.duration, sc.a_ref_max).holds


@pytest.mark.slow
def test_measurement_on_a_few_fleets_and_the_crossroad():
    rows = [run_pair(scenario_from_dict(random_fleet(s))) for s in (0, 2, 3)]
    rows.append(run_pair(load_scenario("crossroad6")))
    s = summarise(rows)
    assert s["planned_collisions"] == 0 and s["planned_unpredicted_deadlocks"] == 0
    # Every planned fleet completes with the continuous-time certificate (20); ``certified`` also needs the robust
    # certificate of the sampled loop, which the initial offsets can break: then the verdict is unproven, never fails.
    assert s["planned_continuous_time_certified"] == s["planned_completed"] == len(rows)
    assert s["planned_certified"] + s["planned_unproven"] == len(rows)
    assert s["said_safe_but_collided"] == 0
    assert s["feedback_collisions"] >= 1 and s["feedback_collisions_flagged"] == s["feedback_collisions"]
    s3 = summarise(rows[:-1])
    lines = format_rows({"rows": rows[:-1], "crossroad": rows[-1], "timing": analysis_timing((10,), duration=10.0)})
    assert (
        f"planned:  collisions 0, deadlocks 0 (unpredicted 0), certified {s3['planned_certified']}/3, completed 3/3"
        in lines[1]
    )
    assert f"crossroad6: planned {rows[-1]['planned']['verdict']}, collided False" in lines[7]
    # The ratio over every fleet (the colliding feedback runs included), its quantiles, the planning time.
    assert lines[5].startswith("  makespan planned / feedback on every fleet where both finish")
    q = s["makespan_ratio_all_quantiles"]
    assert q == sorted(q) and q[0] <= s["makespan_ratio_all_mean"] <= q[-1]
    assert lines[6].startswith("  planning time") and 0 < s["planning_s_max"] < 5.0


# ---------------------------------------------------------------- conflicts, turns and faults (issue 21.2)
def _hard(seed, **kw):
    from toolkit.scenarios.fleetgen import random_fleet

    return random_fleet(seed, robots=(4, 8), method="planned", conflicts=True, turns=True, faults=True, **kw)


def test_the_options_leave_the_rule_abiding_fleet_alone():
    from toolkit.scenarios.fleetgen import random_fleet

    assert random_fleet(3) == random_fleet(3, conflicts=False, turns=False, faults=False)
    assert _hard(3) == _hard(3)  # seeded


def test_conflicts_turns_and_faults_are_generated():
    from toolkit.scenarios.fleetgen import _headon_pair

    fleets = [_hard(k) for k in range(12)]
    segs = [s for d in fleets for r in d["robots"] for s in r["path"]["segments"]]
    assert any("turn" in s for s in segs)
    kinds = {
        next(k for k in f if k in ("stop", "blind", "slow"))
        for d in fleets
        for r in d["robots"]
        for f in r.get("faults", [])
    }
    assert kinds == {"stop", "blind", "slow"}
    # A head-on pair drives its shared stretch in opposite directions, from depots off the other lane.
    a, b = _headon_pair(np.random.default_rng(0), 2.0)
    s = np.linspace(0, a.length, 400)
    xa, ya, tha = a.pose(s)
    xb, yb, thb = b.pose(np.linspace(0, b.length, 400))
    d = np.hypot(xa[:, None] - xb[None, :], ya[:, None] - yb[None, :])
    ia, ib = np.nonzero(d < 0.005)
    assert len(ia) > 20 and np.all(np.cos(tha[ia] - thb[ib]) < -0.9)
    assert np.min(np.hypot(xb - xa[0], yb - ya[0])) > 0.1 and np.min(np.hypot(xa - xb[0], ya - yb[0])) > 0.1


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 4, 7])
def test_planned_mode_on_hard_fleets_never_collides_and_every_deadlock_is_predicted(seed):
    from toolkit.fleet import simulate
    from toolkit.scenarios.schema import scenario_from_dict
    from toolkit.verify.safety import analyse, voided_hypotheses

    sc = scenario_from_dict(_hard(seed), source=f"hard:{seed}")
    setup = sc.setup()
    rep = analyse(setup, "planned")
    res = simulate(setup)
    assert not res.collisions
    named = {r for h in rep.blocking if h.kind.name == "DEADLOCK" for r in h.robots}
    assert set(res.deadlocked) <= named
    assert not (voided_hypotheses(setup) and rep.verdict.value == "certified")
