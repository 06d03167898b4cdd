"""Faults in the loop (stop, blind, slow) and the guarantees they void, predicted and then simulated."""

import math

import numpy as np
import pytest

from toolkit import Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.errors import ParameterError
from toolkit.fleet import FleetSetup, simulate
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.fleet.stages.faults import Fault, FaultSchedule, fault_consequences
from toolkit.fleet.stages.sensing import CameraSensor

T = 0.04


def lane(n_robots=2, ranks=(0, 1), duration=40.0, faults=(), **kw):
    """Robots one behind the other on the x axis, 0.3 m apart, the first one in front."""
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    x0 = 0.3 * np.arange(n_robots)[::-1]
    robots = []
    for r in range(n_robots):
        p = Path((x0[r], 0.0, 0.0), [Line(1.5)])
        robots.append(RobotReference(str(r + 1), p, plan_profile(p, lim, grid=30)))
    refs = FleetReferences(robots)
    return FleetSetup(
        references=refs,
        controller=Kostic2009.paper_experiment(),
        diameter=0.07,
        sample_time=T,
        duration=duration,
        initial_pose=(x0.astype(float), np.zeros(n_robots), np.zeros(n_robots)),
        coordination=True,
        gamma=0.1,
        ranks=None if ranks is None else np.array(ranks),
        faults=FaultSchedule(n_robots, tuple(faults)) if faults else None,
        **kw,
    )


def test_a_stopped_leader_halts_for_good_and_its_followers_deadlock_behind_it():
    setup = lane(3, ranks=(0, 1, 2), faults=[Fault(0, "stop", at=10.0)])
    res = simulate(setup)
    k_stop = int(round(10.0 / T))
    assert np.all(res.x[k_stop:, 0] == res.x[k_stop, 0])  # not a nanometre after the stop
    assert np.max(np.abs(res.x[k_stop - 1, 0] - res.x[k_stop, 0])) > 0  # moving until then
    assert res.status == "deadlock" and res.collisions == ()
    assert res.completed == {"1": False, "2": False, "3": False}
    assert res.longest_stop["2"] > 20.0 and res.longest_stop["3"] > 15.0 and res.longest_stop["1"] == 0.0
    # Each follower waits behind the one ahead, about D + something of the penalty apart.
    gap = res.x[-1, :-1] - res.x[-1, 1:] - 0.07
    assert np.all((gap > 0) & (gap < 0.1))
    pred = {
        c.robot: c.kind
        for c in fault_consequences(setup.references, setup.faults, 0.07, 0.1, ranks=np.array([0, 1, 2]))
    }
    assert pred == {"1": "theorem 1 void", "2": "predicted deadlock", "3": "predicted deadlock"}


def test_a_stopped_robot_of_lower_priority_is_run_into_and_that_is_predicted():
    # The stopped robot is the *follower's* leader but ranks below it: the follower is never slowed.
    setup = lane(2, ranks=(1, 0), faults=[Fault(0, "stop", at=10.0)])
    res = simulate(setup)
    assert [c.robots for c in res.collisions] == [("1", "2")]
    pred = [
        c
        for c in fault_consequences(setup.references, setup.faults, 0.07, 0.1, ranks=np.array([1, 0]))
        if c.robot == "2"
    ]
    assert pred[0].kind == "predicted collision"


def test_the_rules_predict_the_follower_s_deadlock():
    setup = lane(2, ranks=None, faults=[Fault(0, "stop", at=10.0)])
    res = simulate(setup)
    assert res.status == "deadlock" and res.collisions == ()
    pred = {c.robot: c.kind for c in fault_consequences(setup.references, setup.faults, 0.07, 0.1)}
    assert pred["2"] == "predicted deadlock"


def test_blind_freezes_the_measured_pose_for_its_window():
    setup = lane(
        1,
        ranks=None,
        duration=20.0,
        faults=[Fault(0, "blind", at=4.0, duration=2.0)],
        sensor=CameraSensor(position_noise=0.001, seed=1),
    )
    res = simulate(setup)
    xm = res.series.x_meas[:, 0]
    k0, k1 = int(round(4.0 / T)), int(round(6.0 / T))
    assert np.all(xm[k0:k1] == xm[k0 - 1])  # frozen at the last measurement before the fault
    assert xm[k1] != xm[k0 - 1] and len(np.unique(xm[k0 - 20 : k0])) == 20  # noisy again after, and before
    # Blind, the controller thinks it is behind and speeds up: the true robot runs ahead of its reference.
    err = res.x[: len(res.v), 0] - res.x_ref[:, 0]
    assert err[k1 - 1] > err[k0] + 0.01


def test_slow_delivers_the_fraction_of_the_command():
    setup = lane(1, ranks=None, duration=20.0, faults=[Fault(0, "slow", at=5.0, duration=2.0, fraction=0.25)])
    res = simulate(setup)
    k0, k1 = int(round(5.0 / T)), int(round(7.0 / T))
    step = np.diff(res.x[:, 0])[: len(res.v)]  # a straight lane: the x step is v_a T
    assert np.allclose(step[k0:k1], 0.25 * res.v[k0:k1, 0] * T, rtol=1e-9, atol=1e-15)
    assert np.allclose(step[:k0], res.v[:k0, 0] * T, rtol=1e-9, atol=1e-15)


def test_faults_take_effect_at_the_first_sample_at_or_after_their_time():
    s = FaultSchedule(2, (Fault(1, "stop", at=0.1), Fault(0, "slow", at=0.08, duration=0.08, fraction=0.5)))
    assert list(s.delivered(0.04)) == [1.0, 1.0]
    assert list(s.delivered(0.08)) == [0.5, 1.0]
    assert list(s.delivered(0.12)) == [0.5, 0.0]
    assert list(s.delivered(0.16)) == [1.0, 0.0]


@pytest.mark.parametrize(
    "kw, msg",
    [
        ({"kind": "melt", "at": 1.0}, "kind: must be stop, blind or slow"),
        ({"kind": "slow", "at": 1.0, "fraction": 1.5}, r"fraction: must be in \[0, 1\]"),
        ({"kind": "blind", "at": -1.0, "duration": 1.0}, "at: must be >= 0"),
    ],
)
def test_bad_faults(kw, msg):
    with pytest.raises(ParameterError, match=msg):
        Fault(0, **kw)
    with pytest.raises(ParameterError, match=r"robot index must be in \[0, 2\)"):
        FaultSchedule(2, (Fault(2, "stop", at=1.0),))


def test_nothing_breaks_numerically_under_every_fault_at_once():
    setup = lane(
        3,
        ranks=None,
        faults=[
            Fault(0, "slow", at=3.0, fraction=0.0),
            Fault(1, "blind", at=2.0, duration=5.0),
            Fault(2, "stop", at=math.pi),
        ],
        sensor=CameraSensor(0.003, 0.05, 2, seed=4),
    )
    res = simulate(setup)
    assert np.all(np.isfinite(res.x)) and np.all(np.isfinite(res.v)) and res.status in ("deadlock", "incomplete")


def test_the_stop_prediction_of_a_planned_fleet_uses_the_planned_timing():
    """B stops at 18.5 s while the plan holds it short of the crossing for A. On B's uncoordinated reference it
    would stand in the crossing (A predicted to meet it); on the planned one it stands at its hold point,
    off A's path: no prediction for A, and the stop is placed where the plan's dry run has B."""
    import copy
    from pathlib import Path as FsPath

    from toolkit.fleet.stages.faults import scenario_consequences
    from toolkit.scenarios.schema import scenario_from_dict
    from toolkit.verify.safety import analyse
    from toolkit.yamlio import loads

    f = FsPath(__file__).parent / "data" / "redteam_planned" / "18_stop_in_crossing.yaml"
    d = copy.deepcopy(loads(f.read_text()))
    d["robots"][0].pop("faults")
    d["robots"][1]["faults"] = [{"at": 18.5, "stop": True}]
    sc = scenario_from_dict(d, source="x")
    rep = analyse(sc.setup(), "planned")
    plain = scenario_consequences(sc)
    planned = scenario_consequences(sc, rep.dry)
    assert any(c.robot == "A" and c.kind.startswith("predicted") for c in plain)
    assert not any(c.robot == "A" and c.kind.startswith("predicted") for c in planned)
    k = int(round(18.5 / sc.sample_time))
    s_b = float(rep.dry.s[k, 1])
    assert s_b < rep.plan.zones[0].a_j + 1e-9  # B at (or short of) its hold point when it stops
