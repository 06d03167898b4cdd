"""The one loop: a state and a pure step, replaceable stages, planned clock rates, aborted runs keep what they have."""

import json
import math

import numpy as np
import pytest

from toolkit import Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet import FleetSetup, build_loop, simulate
from toolkit.fleet.loop import Status, step
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.fleet.stages.sensing import Sensor
from toolkit.scenarios.schema import load_scenario


@pytest.fixture(scope="module")
def exp2():
    return load_scenario("paper-exp2")


def test_step_returns_a_new_state_and_leaves_the_old_one_alone(exp2):
    lp, K, st = build_loop(exp2.setup())
    for _ in range(300):
        st, _ = step(st, lp)
    before = {f: np.copy(getattr(st, f)) for f in ("x", "y", "th", "tau", "wait_now", "wait_max", "finish")}
    nxt, sample = step(st, lp)
    for f, a in before.items():
        assert np.array_equal(getattr(st, f), a, equal_nan=True), f
    assert nxt.k == st.k + 1 and sample.k == st.k
    assert not np.array_equal(nxt.x, st.x)


def test_status_values_are_the_messages(exp2):
    assert [s.value for s in Status] == ["completed", "deadlock", "incomplete", "collided", "aborted"]
    res = simulate(exp2.setup(duration=5.0))
    assert json.loads(json.dumps(res.metrics()))["status"] == "incomplete" == res.status


class Biased:
    """A user's sensor: a constant 2 cm offset in x (the Sensor protocol, no base class)."""

    def start(self, n, pose0):
        return None

    def measure(self, memory, k, x, y, theta):
        return memory, (x + 0.02, y, theta)


def test_a_user_sensor_plugs_in_and_the_collision_stage_sees_the_truth(exp2):
    assert isinstance(Biased(), Sensor)
    res = simulate(exp2.setup(sensor=Biased(), duration=30.0))
    ideal = simulate(exp2.setup(duration=30.0))
    assert not np.array_equal(res.x, ideal.x)
    K = len(res.v)
    # The controller drives the *measured* position onto the reference: the true one settles 2 cm behind in x.
    i1 = res.names.index("1")
    late = slice(K - 50, K)
    assert np.mean(res.x_ref[late, i1] - res.x[late, i1]) == pytest.approx(0.02, abs=3e-3)
    # Metrics on the true poses: the pair distances are those of the true positions.
    d = np.hypot(res.x[:, 0] - res.x[:, 1], res.y[:, 0] - res.y[:, 1]) - 0.07
    assert np.array_equal(res.pair_distance[:, 0], d)


class Exploding:
    def __init__(self, at, exc):
        self.at, self.exc = at, exc

    def start(self, n, pose0):
        return None

    def measure(self, memory, k, x, y, theta):
        if k == self.at:
            raise self.exc
        return memory, (x, y, theta)


@pytest.mark.parametrize(
    "exc, words",
    [
        (ValueError("camera unplugged"), "ValueError in the loop at t = 4.00 s: camera unplugged"),
        (KeyboardInterrupt(), "interrupted at t = 4.00 s"),
    ],
)
def test_a_failing_stage_aborts_with_what_was_computed(exp2, exc, words):
    res = simulate(exp2.setup(sensor=Exploding(100, exc)))
    assert res.status is Status.ABORTED and words in res.reason
    assert len(res.v) == 100 and res.x.shape == (101, 4) and res.t[-1] == pytest.approx(4.0)
    full = simulate(exp2.setup(duration=4.0))
    assert np.array_equal(res.x, full.x) and np.array_equal(res.v, full.v)  # what it has is right
    m = res.metrics()
    assert m["status"] == "aborted" and words in m["reason"]


def two_on_a_lane(T=0.04, duration=20.0, **kw):
    lim = ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05)
    p1, p2 = Path((0.3, 0.0, 0.0), [Line(1.0)]), Path((0.0, 0.0, 0.0), [Line(1.0)])
    refs = FleetReferences(
        [
            RobotReference("1", p1, plan_profile(p1, lim, grid=20)),
            RobotReference("2", p2, plan_profile(p2, lim, grid=20)),
        ]
    )
    args = dict(
        references=refs,
        controller=Kostic2009.paper_experiment(),
        diameter=0.07,
        sample_time=T,
        duration=duration,
        initial_pose=(np.array([0.3, 0.0]), np.zeros(2), np.zeros(2)),
        coordination=True,
        gamma=0.1,
        ranks=np.array([0, 1]),
    )
    args.update(kw)
    return FleetSetup(**args)


def test_planned_clock_rates_replace_the_feedback_penalty():
    K = 500
    ones = simulate(two_on_a_lane(clock_rates=np.ones((K, 2))))
    free = simulate(two_on_a_lane(coordination=False))
    assert np.array_equal(ones.x, free.x)  # rate 1: the uncoordinated run, bit for bit
    rates = np.ones((K, 2))
    rates[:, 1] = 0.5
    half = simulate(two_on_a_lane(clock_rates=rates))
    assert np.array_equal(half.v_ref[:, 1], 0.5 * half.v_des[:, 1])
    # The clock of robot 2 runs at half rate: its arc length at 2t is robot 1's at t.
    s1, s2 = half.s[:, 0], half.s[:, 1]
    assert np.max(np.abs(s2[2 * np.arange(250)] - s1[np.arange(250)])) < 1e-12
    with pytest.raises(Exception, match=r"clock_rates: must have shape \(K, n\) = \(500, 2\)"):
        simulate(two_on_a_lane(clock_rates=np.ones((10, 2))))


def test_collision_is_a_status_when_stopping_there():
    sc = load_scenario("paper-exp1")
    res = simulate(sc.setup(stop_on_collision=True))
    assert res.status is Status.COLLIDED and len(res.collisions) == 1
    assert res.t[-1] == pytest.approx(math.ceil(res.collisions[0].time / 0.04) * 0.04)
