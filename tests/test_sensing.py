"""The measure stage: latency is an exact shift, the noise has its statistics, the same seed the same bytes."""

import numpy as np
import pytest

from toolkit.errors import ParameterError
from toolkit.fleet.stages.sensing import CameraSensor, PerfectSensor, Sensor


def measured_series(sensor, X, Y, TH):
    """Feed a true series (K, n) through the sensor sample by sample."""
    mem = sensor.start(X.shape[1], (X[0], Y[0], TH[0]))
    out = []
    for k in range(len(X)):
        mem, m = sensor.measure(mem, k, X[k], Y[k], TH[k])
        out.append(np.array(m))
    return np.array(out)  # (K, 3, n)


@pytest.fixture
def walk(rng):
    K, n = 700, 5  # 700 samples: several noise blocks of this fleet size
    return tuple(np.cumsum(rng.normal(0, 0.01, (K, n)), axis=0) for _ in range(3))


@pytest.mark.parametrize("d", [1, 2, 3, 7])
def test_a_latency_of_d_samples_shifts_the_measured_series_by_exactly_d(walk, d):
    noisy = dict(position_noise=0.003, heading_noise=0.05, seed=11)
    m0 = measured_series(CameraSensor(latency=0, **noisy), *walk)
    md = measured_series(CameraSensor(latency=d, **noisy), *walk)
    assert np.array_equal(md[d:], m0[:-d])
    assert np.array_equal(md[:d], np.repeat(m0[:1], d, axis=0))  # before the first capture arrives: the first one


def test_per_robot_latency_picks_each_robot_s_own_delay(walk):
    lat = np.array([0, 1, 2, 3, 0])
    m0 = measured_series(CameraSensor(), *walk)
    m = measured_series(CameraSensor(latency=lat), *walk)
    for r, d in enumerate(lat):
        assert np.array_equal(m[d:, :, r], m0[: len(m0) - d, :, r])


def test_noise_statistics_for_a_fixed_seed():
    K, n = 40, 2500  # N = 100 000 draws per coordinate
    X = np.zeros((K, n))
    sig = np.where(np.arange(n) < n // 2, 0.001, 0.01)  # per robot
    m = measured_series(CameraSensor(position_noise=sig, heading_noise=0.05, seed=3), X, X, X)
    for c, scale in ((0, sig), (1, sig), (2, np.full(n, 0.05))):
        z = m[:, c, :] / scale  # standard normal if the model is right
        N = z.size
        # 5-sigma bounds of the sample mean (1/sqrt(N)) and sample std (1/sqrt(2N)) of N standard normals.
        assert abs(z.mean()) < 5 / np.sqrt(N)
        assert abs(z.std() - 1.0) < 5 / np.sqrt(2 * N)
    # x and y noise independent: correlation within 5/sqrt(N)
    assert abs(np.corrcoef(m[:, 0, :].ravel(), m[:, 1, :].ravel())[0, 1]) < 5 / np.sqrt(K * n)


def test_same_seed_same_bytes_other_seed_other_noise(walk):
    a = measured_series(CameraSensor(position_noise=0.002, heading_noise=0.01, seed=7), *walk)
    b = measured_series(CameraSensor(position_noise=0.002, heading_noise=0.01, seed=7), *walk)
    c = measured_series(CameraSensor(position_noise=0.002, heading_noise=0.01, seed=8), *walk)
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a, c)


def test_noise_is_a_function_of_seed_and_sample_only(walk):
    # Counter-based: measuring sample k from a fresh memory gives the same value as after k - 1 others.
    s = CameraSensor(position_noise=0.002, seed=5)
    seq = measured_series(s, *walk)
    X, Y, TH = walk
    for k in (0, 255, 256, 600):
        _, m = s.measure(s.start(X.shape[1], None), k, X[k], Y[k], TH[k])
        assert np.array_equal(np.array(m), seq[k])


def test_perfect_sensor_is_the_identity_without_copies():
    x = np.arange(3.0)
    _, (a, b, c) = PerfectSensor().measure(None, 0, x, x, x)
    assert a is x and isinstance(PerfectSensor(), Sensor) and isinstance(CameraSensor(), Sensor)


@pytest.mark.parametrize(
    "kw, msg",
    [
        ({"latency": 1.5}, "latency: must be a non-negative whole number"),
        ({"latency": -1}, "latency: must be a non-negative whole number"),
        ({"position_noise": -0.1}, "position_noise: must be >= 0"),
        ({"seed": -2}, "seed: must be a non-negative integer"),
    ],
)
def test_bad_sensor_parameters(kw, msg):
    with pytest.raises(ParameterError, match=msg):
        CameraSensor(**kw)


def test_noise_blocks_are_independent_streams():
    """Consecutive noise blocks share no values (with counter=b, block b + 1 was block b shifted by four draws)."""
    from toolkit.fleet.stages.sensing import noise_generator

    for seed in (0, 5, 2009):
        blocks = [noise_generator(seed, b).standard_normal(1024) for b in range(4)]
        for a, c in zip(blocks, blocks[1:]):
            assert not np.intersect1d(a, c).size
        assert np.array_equal(blocks[2], noise_generator(seed, 2).standard_normal(1024))  # a pure function of (seed, b)
