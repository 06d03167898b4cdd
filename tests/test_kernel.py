"""The compiled fleet kernel against the NumPy loop (the reference): poses, discrete outcomes, operation order.

The kernel is loaded (or compiled once into numba's cache) by one session fixture. What is asserted:
agreement to 1e-12 in pose with identical discrete outcomes (collisions with pair and time, the
minimum-gap pair, finish times, deadlocks, status, priority decisions, neighbour-list rebuilds);
bit-identity once the NumPy side uses libm's tanh (NumPy's SIMD tanh is the only operation that
differs), which pins the operation order; bit-identity run to run, process to process and for any
thread count; and that a configuration the kernel does not cover runs on the NumPy loop and says why.
"""

import hashlib
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from toolkit.fleet import kernel, simulate
from toolkit.fleet.stages.actuation import MotorActuator
from toolkit.fleet.stages.faults import Fault, FaultSchedule
from toolkit.fleet.stages.sensing import CameraSensor, PerfectSensor
from toolkit.scenarios.fleetgen import random_fleet
from toolkit.scenarios.schema import builtin_names, load_scenario, scenario_from_dict

POSE_TOL = 1e-12


@pytest.fixture(scope="session")
def compiled():
    """The kernel, loaded from the cache or compiled once for the whole session."""
    kernel.warm()
    return kernel


def _pair(setup):
    a = simulate(setup, backend="numpy")
    b = simulate(setup, backend="kernel")
    return a, b


def _assert_agree(a, b):
    assert a.backend == "numpy" and b.backend == "kernel", b.backend_reason
    for f in ("x", "y", "theta"):
        u, v = getattr(a, f), getattr(b, f)
        assert u.shape == v.shape
        assert np.max(np.abs(u - v)) <= POSE_TOL, f
    assert a.status == b.status
    # The same collisions (pairs, in order); entry times and depths are continuous: within the pose tolerance.
    assert [c.robots for c in a.collisions] == [c.robots for c in b.collisions]
    for c, d in zip(a.collisions, b.collisions):
        assert abs(c.time - d.time) <= POSE_TOL and abs(c.depth - d.depth) <= POSE_TOL
    assert a.min_distance_pair == b.min_distance_pair and a.min_distance_time == b.min_distance_time
    assert abs(a.min_distance - b.min_distance) <= POSE_TOL
    assert a.finish_time == b.finish_time and a.completed == b.completed
    assert a.longest_stop == b.longest_stop
    assert a.decisions == b.decisions
    assert a.stats["neighbour_rebuilds"] == b.stats["neighbour_rebuilds"]
    assert a.stats["steps"] == b.stats["steps"]


def test_kernel_agrees_with_the_numpy_loop_on_paper_exp2(compiled):
    a, b = _pair(load_scenario("paper-exp2").setup())
    _assert_agree(a, b)
    assert len(a.decisions) > 0  # the rules were exercised
    m = b.metrics()
    assert m["backend"] == "kernel" and m["backend_reason"] == "requested"


@pytest.mark.slow
@pytest.mark.parametrize("name", builtin_names())
def test_kernel_agrees_on_every_builtin_scenario(compiled, name):
    setup = load_scenario(name).setup()
    ok, why = kernel.eligibility(kernel_loop(setup))
    if not ok:  # clothoid lanes (warehouse-turns): the NumPy loop runs, and the result says why
        res = simulate(setup, backend="kernel")
        assert res.backend == "numpy" and res.backend_reason == why and "clothoid" in why
        return
    _assert_agree(*_pair(setup))


def kernel_loop(setup):
    from toolkit.fleet import build_loop

    return build_loop(setup)[0]


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
@pytest.mark.parametrize("method", ["feedback", "planned"])
def test_kernel_agrees_on_random_fleets(compiled, seed, method):
    sc = scenario_from_dict(random_fleet(seed, method=method))
    _assert_agree(*_pair(sc.setup(duration=60.0)))


def _crossroad():
    return load_scenario("crossroad6").setup()


VARIANTS = {
    "noise and latency": dict(sensor=CameraSensor(0.003, 0.02, 2, seed=3)),
    "per-robot latency": dict(sensor=CameraSensor(0.003, 0.02, np.arange(6) % 3, seed=3)),
    "large noise (measured list)": dict(sensor=CameraSensor(0.05, 0.1, 0, seed=3)),
    "motor": dict(actuator=MotorActuator(lag=0.1, deadband=0.002, wheel_speed_max=4.0, axle=0.053, wheel_radius=0.02)),
    "faults": dict(
        faults=FaultSchedule(6, (Fault(0, "stop", 5.0), Fault(1, "blind", 3.0, 2.0), Fault(2, "slow", 4.0, 5.0, 0.5)))
    ),
    "summary": dict(record="summary", sensor=CameraSensor(0.003, 0.02, 1, seed=3)),
    "explicit ranks": dict(ranks=np.arange(6)[::-1].copy()),
    "stop at the first collision": dict(coordination=False, stop_on_collision=True),
}


@pytest.mark.slow
@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_kernel_agrees_on_sensing_actuation_faults_and_recording(compiled, variant):
    a, b = _pair(replace(_crossroad(), **VARIANTS[variant]))
    _assert_agree(a, b)
    if variant == "summary":
        assert a.coordinated.to_dict() == b.coordinated.to_dict()  # the online Theorem 1 check, bit for bit
        assert np.max(np.abs(a.series.rms_position_error - b.series.rms_position_error)) <= POSE_TOL
    else:
        for f in ("x_meas", "v_applied", "v_ref", "omega"):
            u, v = getattr(a.series, f), getattr(b.series, f)
            assert np.array_equal(np.isnan(u), np.isnan(v)) and np.nanmax(np.abs(u - v)) <= POSE_TOL, f


@pytest.mark.slow
def test_kernel_agrees_on_a_large_fleet_with_verlet_rebuilds(compiled):
    from toolkit.bench.suite import random_fleet as dense_fleet

    a, b = _pair(replace(dense_fleet(150, duration=12.0), sensor=CameraSensor(0.003, 0.03, 2, seed=1)))
    _assert_agree(a, b)
    assert a.stats["neighbour_rebuilds"] > 1 and len(a.collisions) > 0


_NP = {"sin": np.sin, "cos": np.cos, "tanh": np.tanh}


@pytest.fixture(scope="module")
def kernel_functions():
    """The kernel's sin, cos and tanh (toolkit.fleet.kernel.trig) as NumPy ufuncs: the same bits as in the kernel."""
    from toolkit.fleet.kernel.trig import numpy_ufuncs

    return numpy_ufuncs()


@pytest.mark.parametrize("which", ["paper-exp2", "noise-motor-faults"])
def test_kernel_is_bit_identical_to_the_numpy_loop_under_its_own_elementary_functions(
    compiled, kernel_functions, which, monkeypatch
):
    """With the kernel's sin, cos and tanh on the NumPy side every sample is bit-identical: the kernel's operation
    order is the loop's (any reordering, a fused or a split operation shows as a difference in the last bit)."""
    if which == "paper-exp2":
        setup = load_scenario("paper-exp2").setup()
    else:
        setup = replace(
            _crossroad(),
            sensor=CameraSensor(0.003, 0.02, 2, seed=5),
            actuator=MotorActuator(lag=0.1, deadband=0.002, wheel_speed_max=4.0, axle=0.053, wheel_radius=0.02),
            faults=FaultSchedule(6, (Fault(3, "slow", 2.0, 6.0, 0.4),)),
            duration=40.0,
        )
    from toolkit.model.ops import NUMPY

    b = simulate(setup, backend="kernel")
    with monkeypatch.context() as m:  # the fused law binds np.tanh, np.sin and np.cos when the loop is built
        for name, f in kernel_functions.items():
            m.setattr(np, name, f)
            object.__setattr__(NUMPY, name, f)  # and toolkit.model.ops' NumPy namespace (a frozen dataclass)
        try:
            a = simulate(setup, backend="numpy")
        finally:
            for name, f in _NP.items():
                object.__setattr__(NUMPY, name, f)
    c = simulate(setup, backend="numpy")  # NumPy's own functions: about an ulp per call from the kernel's
    for f in ("x", "y", "theta", "s", "v_ref", "omega_ref", "v", "omega"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
        assert np.max(np.abs(getattr(c, f) - getattr(b, f))) <= POSE_TOL, f
    assert not all(np.array_equal(getattr(c, f), getattr(b, f)) for f in ("x", "y", "theta"))  # the swap mattered
    assert a.collisions == b.collisions and a.min_distance == b.min_distance and a.decisions == b.decisions


def _digest(res):
    h = hashlib.sha256()
    for a in (res.x, res.y, res.theta, res.v, res.omega):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


_CHILD = """
import hashlib, numpy as np
from toolkit.fleet import simulate
from toolkit.scenarios.schema import load_scenario
r = simulate(load_scenario("crossroad6").setup(), backend="kernel")
h = hashlib.sha256()
for a in (r.x, r.y, r.theta, r.v, r.omega):
    h.update(np.ascontiguousarray(a).tobytes())
print(h.hexdigest())
"""


@pytest.mark.slow
def test_kernel_is_bit_identical_run_to_run_and_process_to_process(compiled):
    setup = _crossroad()
    d1, d2 = _digest(simulate(setup, backend="kernel")), _digest(simulate(setup, backend="kernel"))
    assert d1 == d2
    out = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True, check=True)
    assert out.stdout.split()[-1] == d1


def test_batched_runs_equal_single_runs_for_any_thread_count(compiled):
    from toolkit.fleet import simulate_many

    setup = replace(load_scenario("paper-exp2").setup(), sensor=CameraSensor(0.003, 0.0, 0, seed=0), duration=30.0)
    rng = np.random.default_rng(4)
    poses = [tuple(np.asarray(p) + rng.normal(0.0, 0.01, len(p)) for p in setup.initial_pose) for _ in range(5)]
    seeds = [11, 12, 13, 14, 15]
    one = simulate_many(setup, poses, seeds=seeds, threads=1)
    two = simulate_many(setup, poses, seeds=seeds, threads=2)
    for f in range(5):
        assert np.array_equal(one[f].err, two[f].err) and one[f] == replace(two[f], t=one[f].t, err=one[f].err)
        r = simulate(
            replace(setup, initial_pose=poses[f], sensor=replace(setup.sensor, seed=seeds[f])), backend="kernel"
        )
        m = r.metrics()
        K = len(r.v)
        # |p - p_ref| as sqrt(dx^2 + dy^2) on the kernel's references: hypot's on NumPy's to a few ulps of a metre
        assert np.max(np.abs(one[f].err - np.hypot(r.x[:K] - r.x_ref, r.y[:K] - r.y_ref))) <= 1e-15
        assert one[f].status == m["status"] and one[f].min_distance == m["min_distance"]
        assert one[f].finish_time == m["finish_time"] and one[f].final_position_error == m["final_position_error"]
        assert (one[f].max_abs_v, one[f].max_abs_omega) == (m["max_abs_v"], m["max_abs_omega"])
        assert one[f].theorem1_holds == m["theorem1"]["holds"] and one[f].collisions == len(m["collisions"])


class _UserSensor(PerfectSensor):
    """A user's measure stage (a subclass): the kernel must not pretend to run it."""


def test_a_user_stage_runs_on_the_numpy_loop_and_says_why():
    res = simulate(replace(load_scenario("paper-exp2").setup(), sensor=_UserSensor(), duration=2.0), backend="kernel")
    assert res.backend == "numpy" and "_UserSensor" in res.backend_reason
    assert res.metrics()["backend"] == "numpy"


def test_auto_keeps_short_runs_on_the_numpy_loop():
    """`cftc reproduce` and short runs: the NumPy loop, whatever this process compiled before (deterministic)."""
    res = simulate(load_scenario("paper-exp1").setup(), backend="auto")
    assert res.backend == "numpy" and res.backend_reason.startswith("short run")


def test_bad_backend_is_one_line_naming_the_field():
    from toolkit.errors import ParameterError

    with pytest.raises(ParameterError, match="^backend: must be one of auto, numpy, kernel, got 'gpu'$"):
        simulate(replace(load_scenario("paper-exp2").setup(), duration=1.0), backend="gpu")


def test_online_check_in_blocks_equals_sample_by_sample():
    from toolkit.controllers import Kostic2009
    from toolkit.fleet.online import OnlineCheck

    rng = np.random.default_rng(0)
    m, n, T = 300, 5, 0.04
    vr, wr = rng.uniform(-0.12, 0.12, (m, n)), rng.uniform(-1.5, 1.5, (m, n))
    v, w = rng.normal(size=(m, n)), rng.normal(size=(m, n))
    t = np.arange(m) * T
    ctrl = Kostic2009.paper_experiment()
    a, b = OnlineCheck(ctrl, n, T, 1.0), OnlineCheck(ctrl, n, T, 1.0)
    for k in range(m):
        a.update(t[k], vr[k], wr[k], v[k], w[k])
    for lo, hi in ((0, 7), (7, 200), (200, 263), (263, 300)):
        b.update_block(t[lo:hi], vr[lo:hi], wr[lo:hi], v[lo:hi], w[lo:hi])
    names = tuple("abcde")
    assert a.report(names).to_dict() == b.report(names).to_dict()
    assert not a.report(names).holds  # the random references break (18b)/(18c) somewhere: a real comparison


def test_references_hold_equals_the_full_check():
    from toolkit.controllers import Kostic2009
    from toolkit.fleet.assumptions import check_references, references_hold

    rng = np.random.default_rng(1)
    K, n = 400, 12
    t = np.arange(K) * 0.04
    vr = np.clip(np.cumsum(rng.normal(0, 0.004, (K, n)), axis=0), -0.095, 0.095)
    wr = np.cumsum(rng.normal(0, 0.02, (K, n)), axis=0)
    vr[:, 3] = 0.0
    wr[100:, 4] = 3.0  # breaks (18c) and jumps on case 2
    ctrl = Kostic2009.paper_experiment()
    full = check_references(t, vr, wr, ctrl, tuple(map(str, range(n))))
    fast = references_hold(t, vr, wr, ctrl)
    assert [r.holds for r in full.robots] == list(fast)
    assert fast.any() and not fast.all()


def test_online_check_at_block_maxima_equals_the_full_evaluation():
    """The bounds and levels (18b), (18c) are checked at each robot's block maxima first: same first violations."""
    from toolkit.controllers import Kostic2009
    from toolkit.controllers.base import ConstantGain
    from toolkit.fleet.online import OnlineCheck

    rng = np.random.default_rng(3)
    m, n, T = 500, 7, 0.04
    vr = rng.uniform(-0.08, 0.08, (m, n))
    wr = rng.uniform(-0.5, 0.5, (m, n))
    vr[130:140, 1] = 0.1  # |v_ref| = v_max exactly: (18b) and the bound fail, not before
    vr[300, 2] = -0.1000000000000001
    wr[70:, 3] = 2.0 - 11.0 * np.abs(vr[70:, 3])  # k_theta = 0 to the last bit (or +-1 ulp) from t = 2.8 s
    wr[450, 4] = np.nan  # NaN: every comparison fails, checked in full
    v, w = rng.normal(size=(m, n)), rng.normal(size=(m, n))
    t = np.arange(m) * T
    names = tuple("abcdefg")
    ctrls = (
        Kostic2009.paper_experiment(),
        Kostic2009.paper_experiment().with_gains(k_theta=ConstantGain(0.5)),
    )
    for ctrl in ctrls:
        fast, full = OnlineCheck(ctrl, n, T, 1.0), OnlineCheck(ctrl, n, T, 1.0)
        assert any(fast._monotone)
        full._monotone = (False,) * len(full.hypotheses)
        for lo, hi in ((0, 64), (64, 100), (100, 300), (300, 500)):
            fast.update_block(t[lo:hi], vr[lo:hi], wr[lo:hi], v[lo:hi], w[lo:hi])
            full.update_block(t[lo:hi], vr[lo:hi], wr[lo:hi], v[lo:hi], w[lo:hi])
        a, b = fast.report(names).to_dict(), full.report(names).to_dict()
        assert repr(a) == repr(b)  # NaN (robot e) compares by its repr
        assert set(fast.first) == set(full.first) and len(fast.first) >= 2
        for key in full.first:
            np.testing.assert_array_equal(fast.first[key], full.first[key])


@pytest.mark.parametrize("n", [12, 70])
def test_online_theorem1_report_is_the_numpy_loops(compiled, n):
    """Summary recording: the kernel's online Theorem 1 report equals the NumPy loop's, violations included."""
    from toolkit.bench.suite import random_fleet as bench_fleet

    setup = bench_fleet(n, duration=8.0, speed=0.12, record="summary")  # |v_ref| > v_max = 0.1 once it has sped up
    a, b = _pair(setup)
    _assert_agree(a, b)
    ra, rb = a.coordinated.to_dict(), b.coordinated.to_dict()
    assert repr(ra) == repr(rb)
    assert not a.coordinated.holds and any(r.violations for r in b.coordinated.robots)
    if n >= 64:
        assert b.stats["neighbour_rebuilds"] >= 1  # kernel chunks split by rebuilds: partial blocks fed


def test_compiled_chunk_reductions_equal_the_sample_by_sample_check(compiled):
    """``chunk_stats`` + ``merge_chunk`` over uneven chunks: the report of per-sample ``update``, to the bit.

    The references jump (rate violations inside and across the 64-sample blocks, stamped as the blocks stamp
    them) and break (18b), (18c) and the bounds; the RMS sum agrees to rounding.
    """
    from toolkit.controllers import Kostic2009
    from toolkit.controllers.base import ConstantGain
    from toolkit.fleet.kernel.driver import _feed_summary, _gain_table
    from toolkit.fleet.loop.recorders import SummaryRecorder
    from toolkit.fleet.online import OnlineCheck

    rng = np.random.default_rng(5)
    m, n, T = 700, 6, 0.04
    vr = np.cumsum(rng.normal(0.0, 0.003, (m, n)), axis=0)
    wr = rng.uniform(-0.5, 0.5, (m, n))
    vr[63:, 1] += 0.2  # a jump at the first block boundary: pair (62, 63) stamped t_62
    vr[64:, 2] += 0.2  # pair (63, 64): the second block's stamp t_64 - T
    vr[300:, 3] += 0.09  # |v_ref| grows past v_max there: the bound and (18b)
    wr[500:, 4] = 2.5  # |omega_ref| > omega_max: (18c)
    v, w = rng.normal(size=(m, n)), rng.normal(size=(m, n))
    ex, ey = rng.normal(0, 0.01, (m, n)), rng.normal(0, 0.01, (m, n))
    t = np.arange(m) * T
    names = tuple("abcdef")
    state = type("S", (), {"x": np.zeros(n), "y": np.zeros(n), "th": np.zeros(n)})()
    for ctrl in (Kostic2009.paper_experiment(), Kostic2009.paper_experiment().with_gains(k_x=ConstantGain(0.05))):
        ref = SummaryRecorder(ctrl, T, 1.0, names)
        fast = SummaryRecorder(ctrl, T, 1.0, names)
        ref.start(m, n, state)
        fast.start(m, n, state)
        for k in range(m):
            ref.online.update(t[k], vr[k], wr[k], v[k], w[k])
            ref._ex[ref._m], ref._ey[ref._m] = ex[k], ey[k]
            ref._m += 1
            if ref._m == ref.BLOCK:
                ref._flush()
        gains = _gain_table(ctrl)
        for lo, hi in ((0, 40), (40, 63), (63, 64), (64, 65), (65, 400), (400, 700)):
            O = (t[lo:hi, None], vr[lo:hi], wr[lo:hi], v[lo:hi], w[lo:hi], ex[lo:hi], ey[lo:hi])
            _feed_summary(fast, O, hi - lo, lo, gains)
        a, b = ref.online.report(names), fast.online.report(names)
        assert repr(a.to_dict()) == repr(b.to_dict())
        assert list(ref.online.first) == list(fast.online.first)
        rate = OnlineCheck.RATE
        assert fast.online.first[rate][1] == t[62] and fast.online.first[rate][2] == t[64] - T
        assert len(fast.online.first) >= 3 and not b.holds
        ref._flush()
        assert ref.count == fast.count == m
        np.testing.assert_allclose(fast.e2, ref.e2, rtol=1e-13, atol=0)


@pytest.mark.parametrize("case", ["uniform", "sparse", "clustered", "on the radius", "one line"])
def test_grid_pairs_are_the_kd_trees_in_the_same_order(compiled, case):
    """The kernel's cell grid finds the kd-tree's pairs (``d^2 <= r^2`` as the tree tests it), sorted by (i, j)."""
    from scipy.spatial import cKDTree

    from toolkit.fleet.kernel.grid import grid_pairs
    from toolkit.fleet.stages.coordination import NeighbourList

    rng = np.random.default_rng(11)
    n, r = 700, 0.33
    if case == "uniform":
        x, y = rng.uniform(0, 30, n), rng.uniform(0, 30, n)
    elif case == "sparse":
        x, y = rng.uniform(-1e4, 1e4, n), rng.uniform(0, 5, n)  # a coarser grid than r
        x[:20] = x[20] + rng.uniform(0, 0.3, 20)
    elif case == "clustered":
        x, y = rng.normal(0, 0.5, n), rng.normal(0, 0.5, n)
        x[::7] = x[1::7][: len(x[::7])]  # duplicated positions: distance 0
        y[::7] = y[1::7][: len(y[::7])]
    elif case == "on the radius":
        x, y = np.arange(n) * r, np.zeros(n)  # neighbours exactly r apart (as rounded), and 2 r
    else:
        x, y = rng.uniform(0, 100, n), np.full(n, 2.0)
    want = cKDTree(np.column_stack([x, y])).query_pairs(r, output_type="ndarray")
    want = want[np.lexsort((want[:, 1], want[:, 0]))].T
    got = np.vstack(grid_pairs(x, y, r))
    assert got.shape[1] > 0
    np.testing.assert_array_equal(got, want)
    a = NeighbourList(r - 0.1, 0.1, brute_force_below=0)
    b = NeighbourList(r - 0.1, 0.1, brute_force_below=0)
    ia, ja = a.update(x, y)
    ib, jb = b.update(x, y, grid_pairs)
    np.testing.assert_array_equal(ia, ib)
    np.testing.assert_array_equal(ja, jb)


def test_batched_theorem1_verdicts_equal_references_hold(compiled):
    """The batched check (compiled rates and maxima, hypotheses at the maxima first): references_hold's verdicts."""
    from toolkit.controllers import Kostic2009
    from toolkit.fleet.assumptions import references_hold
    from toolkit.fleet.kernel.summary import batch_references_hold

    rng = np.random.default_rng(2)
    F, K, n, T = 40, 300, 4, 0.04
    t = np.arange(K + 1) * T
    VR = np.clip(np.cumsum(rng.normal(0, 0.003, (F, K, n)), axis=1), -0.099, 0.099)
    WR = np.cumsum(rng.normal(0, 0.002, (F, K, n)), axis=1)
    VR[1, 100:, 2] += 0.01  # a jump: the rate bound
    VR[2, 50:60, 0] = 0.0
    WR[2, 50:60, 0] = 0.5 + np.arange(10) * 0.1  # case 2 with |d omega_ref / dt| = 2.5 rad/s^2
    WR[3, 200, 1] = 2.5  # |omega_ref| > omega_max, and (18c)
    VR[4, 10, 3] = np.nan
    VR[5, :, :] = 0.0999  # (18c) fails where |omega_ref| > 2 - 11 * 0.0999 only
    VR[6, :, 0] = 0.0
    WR[6, :, 0] = 1e-3 * np.arange(K)  # case 2 from sample 2 on, |d omega_ref / dt| = 0.025: holds
    for ctrl in (Kostic2009.paper_experiment(), Kostic2009.paper_experiment().with_gains(omega_max=3.0)):
        for a_ref_max in (1.0, 0.1):
            runs = np.arange(F)
            got = batch_references_hold(t, VR, WR, runs, K, ctrl, a_ref_max)
            want = [bool(references_hold(t[:K], VR[f], WR[f], ctrl, a_ref_max).all()) for f in runs]
            assert list(got) == want
            assert any(want) and not all(want)


def test_batched_runs_stopped_at_a_collision_equal_single_runs(compiled):
    """Runs that stop early (their end-of-run values computed run by run) next to runs that do not."""
    from toolkit.fleet import simulate_many

    base = load_scenario("paper-exp2").setup()
    setup = replace(base, coordination=False, stop_on_collision=True, duration=40.0)
    rng = np.random.default_rng(6)
    poses = [tuple(np.asarray(p) + rng.normal(0.0, 0.01, len(p)) for p in setup.initial_pose) for _ in range(3)]
    poses.append(tuple(np.asarray(p) + np.array([0.0, 0.0, 0.0, 3.0][: len(p)]) for p in setup.initial_pose))
    got = simulate_many(setup, poses, threads=1)
    stopped = 0
    for f, pose in enumerate(poses):
        m = simulate(replace(setup, initial_pose=pose), backend="kernel").metrics()
        stopped += m["status"] == "collided"
        assert got[f].status == m["status"] and got[f].collisions == len(m["collisions"])
        assert got[f].final_position_error == m["final_position_error"]
        assert (got[f].max_abs_v, got[f].max_abs_omega) == (m["max_abs_v"], m["max_abs_omega"])
        assert got[f].theorem1_holds == m["theorem1"]["holds"] and got[f].completed == m["completed"]
    assert stopped >= 1


def _source_digest(name):
    import hashlib
    import pathlib

    if name == "ZOH constants":  # numba freezes globals into the compiled code
        from toolkit.model.unicycle import ZOH_SINC_COEFFS, ZOH_SINC_SWITCH

        data = repr((ZOH_SINC_SWITCH, ZOH_SINC_COEFFS)).encode()
    else:
        data = (pathlib.Path(kernel.__file__).parent / name).read_bytes()
    return hashlib.sha256(data).hexdigest()[:16]


@pytest.mark.parametrize("module", ["formulas", "pairs", "step", "many"])
def test_each_cached_kernel_module_carries_its_callees_digests(module):
    """numba keys a cached function by its own file only: a callee changed without this digest would load stale code."""
    import importlib

    mod = importlib.import_module(f"toolkit.fleet.kernel.{module}")
    want = {name: _source_digest(name) for name in mod.CALLEES}
    assert mod.CALLEES == want, f"set CALLEES in toolkit/fleet/kernel/{module}.py to {want}"
