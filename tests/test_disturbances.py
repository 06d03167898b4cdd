"""The disturbance model: none reproduces the ideal loop; deadband and lag behave as defined."""

import numpy as np
import pytest

from toolkit import Kostic2009
from toolkit.disturbances import Disturbances, _deadband, track_disturbed
from toolkit.errors import ParameterError
from toolkit.fleet import track


def straight_refs(K=300, n=3, v=0.05, T=0.04):
    t = np.arange(K) * T
    x = np.repeat((v * t)[:, None], n, axis=1)
    z = np.zeros((K, n))
    return x, z, z, np.full((K, n), v), z


def test_no_disturbance_is_the_ideal_loop():
    ctrl = Kostic2009.paper_experiment()
    refs = straight_refs()
    p0 = (np.zeros(3), np.array([0.0, 0.1, -0.2]), np.array([0.0, 0.3, -0.5]))
    (X, Y, TH), (V, W) = track(ctrl, *refs, p0, 0.04)
    (X2, Y2, TH2), (V2, W2), _ = track_disturbed(ctrl, *refs, p0, 0.04, Disturbances())
    assert np.max(np.abs(X - X2)) == 0.0 and np.max(np.abs(W - W2)) == 0.0


def test_deadband_stops_slow_wheels_and_offsets_fast_ones():
    v, w = _deadband(np.array([0.003, 0.05]), np.array([0.0, 0.0]), 0.004, 0.052)
    assert v[0] == 0.0 and v[1] == pytest.approx(0.046, abs=1e-15)
    v, w = _deadband(np.array([0.0]), np.array([1.0]), 0.004, 0.052)  # spinning: rims at +-0.026
    assert w[0] == pytest.approx((0.026 - 0.004) * 2 / 0.052, rel=1e-12)


def test_noise_is_reproducible_by_seed():
    ctrl = Kostic2009.paper_experiment()
    refs = straight_refs()
    p0 = (np.zeros(3), np.zeros(3), np.zeros(3))
    d = Disturbances(sigma_xy=0.002, sigma_theta=0.01, lag=0.1, deadband=0.004, seed=5)
    a = track_disturbed(ctrl, *refs, p0, 0.04, d)
    b = track_disturbed(ctrl, *refs, p0, 0.04, d)
    assert np.array_equal(a[0][0], b[0][0])
    c = track_disturbed(ctrl, *refs, p0, 0.04, Disturbances(sigma_xy=0.002, seed=6))
    assert not np.array_equal(a[0][0], c[0][0])


def test_lag_is_the_exact_first_order_discretisation():
    # Open loop, a constant command v: the lag state after k samples is v (1 - a^k), a = exp(-T/tau),
    # and each sample moves the robot by T times the lag state it ends with.
    K, T, tau, v = 200, 0.04, 0.3, 0.05

    def constant(x_e, y_e, theta_e, v_ref, omega_ref):
        return np.full_like(x_e, v), np.zeros_like(x_e)

    refs = straight_refs(K=K, n=1, v=v, T=T)
    (X, _, _), _, _ = track_disturbed(constant, *refs, (np.zeros(1), np.zeros(1), np.zeros(1)), T,
                                      Disturbances(lag=tau))
    a = np.exp(-T / tau)
    k = np.arange(1, K + 1)
    assert np.max(np.abs(X[1:, 0] - T * np.cumsum(v * (1 - a**k)))) < 1e-15


def test_bad_disturbance_parameters():
    with pytest.raises(ParameterError, match="lag: must be >= 0, got -0.1"):
        Disturbances(lag=-0.1)
