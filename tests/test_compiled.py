"""The compiled single-robot loop is the NumPy harness's loop, to round-off; fallback and cache."""

import shutil

import numpy as np
import pytest

from toolkit import Kostic2009
from toolkit.bench.suite import _one_robot_refs
from toolkit.fleet import track
from toolkit.fleet.tracking.compiled import CompiledLoop


@pytest.fixture(scope="module")
def refs():
    return _one_robot_refs(0.04, 20.0)


def test_compiled_vm_and_numpy_agree(tmp_path, refs):
    ctrl = Kostic2009.paper_experiment()
    t, R = refs
    K = R.shape[1]
    pose0 = np.array([0.03, -0.02, 0.2])
    vm = CompiledLoop(ctrl, K, 0.04, compiler=None)
    assert vm.backend == "CasADi VM" and vm.fallback_reason
    (X, Y, TH), (V, W) = track(ctrl, *(R[i][:, None] for i in range(5)), tuple(np.array([p]) for p in pose0), 0.04)
    x_vm, u_vm = vm(pose0, R)
    assert np.max(np.abs(x_vm - np.vstack([X[1:, 0], Y[1:, 0], TH[1:, 0]]))) < 1e-12
    assert np.max(np.abs(u_vm - np.vstack([V[:, 0], W[:, 0]]))) < 1e-12
    if shutil.which("gcc") is None:
        pytest.skip("no C compiler: only the VM fallback is tested")
    c = CompiledLoop(ctrl, K, 0.04, cache=tmp_path)
    assert c.backend == "C (gcc)" and not c.cached
    x_c, u_c = c(pose0, R)
    assert np.max(np.abs(x_c - x_vm)) < 1e-13 and np.max(np.abs(u_c - u_vm)) < 1e-13
    again = CompiledLoop(ctrl, K, 0.04, cache=tmp_path)
    assert again.cached and again.library == c.library
    other = CompiledLoop(ctrl.with_gains(k_y=5.0), K, 0.04, cache=tmp_path)
    assert other.library != c.library  # the gains are in the hash


def test_missing_compiler_falls_back(tmp_path, refs):
    ctrl = Kostic2009.paper_experiment()
    _, R = refs
    loop = CompiledLoop(ctrl, R.shape[1], 0.04, compiler="no-such-cc-cftc", cache=tmp_path)
    assert loop.backend == "CasADi VM" and "not found" in loop.fallback_reason
    x, u = loop(np.zeros(3), R)
    assert x.shape == (3, R.shape[1]) and np.all(np.isfinite(x))


def test_summary_loop_equals_the_recorded_harness(refs):
    from toolkit.fleet import track_summary

    ctrl = Kostic2009.paper_experiment()
    _, R = refs
    n = 64
    rng = np.random.default_rng(4)
    p0 = (rng.normal(0, 0.03, n), rng.normal(0, 0.03, n), rng.normal(0, 0.3, n))
    s = track_summary(ctrl, R, p0, 0.04, tol=0.005)
    (X, Y, TH), (V, W) = track(ctrl, *(np.repeat(R[i][:, None], n, axis=1) for i in range(5)), p0, 0.04)
    assert np.array_equal(s.x, X[-1]) and np.array_equal(s.theta, TH[-1])  # the same operations, bit for bit
    assert np.array_equal(s.max_abs_omega, np.abs(W).max(axis=0)) and np.array_equal(s.max_abs_v, np.abs(V).max(axis=0))
    err = np.hypot(X[:-1] - R[0][:, None], Y[:-1] - R[1][:, None])
    assert np.allclose(s.rms_error, np.sqrt(np.mean(err**2, axis=0)), rtol=1e-13, atol=0)
    t = np.arange(R.shape[1]) * 0.04
    for j in range(n):
        above = np.flatnonzero(err[:, j] > 0.005)
        want = np.nan if len(above) and above[-1] == len(t) - 1 else (0.0 if not len(above) else t[above[-1]] + 0.04)
        assert (np.isnan(want) and np.isnan(s.settle_time[j])) or abs(s.settle_time[j] - want) < 1e-12
