"""The bounded sensor (issue 35): the error stays in its bound and fills it, seeded, delayed, on the NumPy loop."""

import numpy as np
import pytest

from toolkit.errors import ParameterError
from toolkit.fleet.stages.sensing import BoundedSensor, CameraSensor


def measured_series(sensor, X, Y, TH):
    mem = sensor.start(X.shape[1], (X[0], Y[0], TH[0]))
    out = []
    for k in range(len(X)):
        mem, m = sensor.measure(mem, k, X[k], Y[k], TH[k])
        out.append(np.array(m))
    return np.array(out)  # (K, 3, n)


@pytest.fixture
def walk(rng):
    K, n = 700, 4
    return tuple(np.cumsum(rng.normal(0, 0.01, (K, n)), axis=0) for _ in range(3))


def test_the_error_is_inside_the_bound_and_fills_it(walk):
    X, Y, TH = walk
    b_p, b_th = np.array([0.002, 0.004, 0.01, 0.0]), 0.03
    m = measured_series(BoundedSensor(b_p, b_th, seed=3), X, Y, TH)
    r = np.hypot(m[:, 0] - X, m[:, 1] - Y)
    h = np.abs(m[:, 2] - TH)
    assert np.all(r <= b_p + 1e-15) and np.all(h <= b_th + 1e-15)
    # uniform in the disc: P(r > 0.9 b) = 0.19, P(|h| > 0.9 b) = 0.1; 700 samples reach the edge
    assert np.all(r[:, :3].max(axis=0) > 0.97 * b_p[:3]) and h.max() > 0.97 * b_th
    # uniform in the disc, not on its radius: the median radius is b / sqrt(2)
    assert np.allclose(np.median(r[:, :3], axis=0) / b_p[:3], 2**-0.5, atol=0.05)
    assert np.all(r[:, 3] == 0.0)


def test_same_seed_same_bytes_and_latency_shifts_exactly(walk):
    X, Y, TH = walk
    a = measured_series(BoundedSensor(0.003, 0.01, seed=5), X, Y, TH)
    assert np.array_equal(a, measured_series(BoundedSensor(0.003, 0.01, seed=5), X, Y, TH))
    assert not np.array_equal(a, measured_series(BoundedSensor(0.003, 0.01, seed=6), X, Y, TH))
    d = measured_series(BoundedSensor(0.003, 0.01, latency=3, seed=5), X, Y, TH)
    assert np.array_equal(d[3:], a[:-3]) and np.array_equal(d[:3], np.repeat(a[:1], 3, axis=0))


def test_the_gaussian_part_is_the_camera_s_own_draw(walk):
    X, Y, TH = walk
    cam = measured_series(CameraSensor(0.002, 0.01, seed=9), X, Y, TH)
    both = measured_series(BoundedSensor(0.001, 0.0, 0.002, 0.01, seed=9), X, Y, TH)
    assert np.all(np.hypot(both[:, 0] - cam[:, 0], both[:, 1] - cam[:, 1]) <= 0.001 + 1e-15)
    assert np.array_equal(both[:, 2], cam[:, 2])  # no heading bound: the heading is the camera's


@pytest.mark.parametrize("kw, msg", [({"position_bound": -0.1}, "position_bound"), ({"latency": 1.5}, "latency")])
def test_bad_parameters(kw, msg):
    with pytest.raises(ParameterError, match=msg):
        BoundedSensor(**kw)


def test_a_scenario_with_bounds_runs_the_bounded_sensor_on_the_numpy_loop(tmp_path):
    from toolkit.fleet.backends import select
    from toolkit.fleet.loop.build import build_loop
    from toolkit.scenarios.schema import load_scenario

    f = tmp_path / "s.yaml"
    f.write_text(
        "name: b\nsample_time: 0.04\nduration: 2\n"
        "sensing: {position_bound: 0.002, heading_bound: 0.01, latency: 1}\n"
        "robots:\n  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 0.2}]}\n"
        "    profile: {constant: 0.05, a_max: 0.05}\n    sensing: {position_bound: 0.004}\n"
    )
    sc = load_scenario(str(f))
    s = sc.sensor()
    assert type(s) is BoundedSensor and list(s.position_bound) == [0.004] and list(s.heading_bound) == [0.01]
    lp, K, _ = build_loop(sc.setup())
    _, backend, why = select(lp, K, backend="auto")
    assert backend == "numpy" and "bounded" in why
