"""Disturbances configure the one loop's measure and actuate stages; none reproduces the ideal loop exactly."""

import numpy as np
import pytest

from toolkit import Kostic2009
from toolkit.errors import ParameterError
from toolkit.fleet import track
from toolkit.fleet.stages.actuation import MotorActuator
from toolkit.fleet.stages.disturbances import Disturbances
from toolkit.fleet.stages.sensing import CameraSensor
from toolkit.fleet.tracking.precomputed import track_disturbed


def straight_refs(K=300, n=3, v=0.05, T=0.04):
    t = np.arange(K) * T
    x = np.repeat((v * t)[:, None], n, axis=1)
    z = np.zeros((K, n))
    return x, z, z, np.full((K, n), v), z


P0 = (np.zeros(3), np.array([0.0, 0.1, -0.2]), np.array([0.0, 0.3, -0.5]))


def test_no_disturbance_is_the_ideal_loop():
    ctrl = Kostic2009.paper_experiment()
    refs = straight_refs()
    (X, Y, TH), (V, W) = track(ctrl, *refs, P0, 0.04)
    (X2, Y2, TH2), (V2, W2), _ = track_disturbed(ctrl, *refs, P0, 0.04, Disturbances())
    assert np.array_equal(X, X2) and np.array_equal(W, W2)
    assert Disturbances().sensor() is None and Disturbances().actuator() is None


def test_disturbances_are_the_stages_of_the_one_loop():
    ctrl = Kostic2009.paper_experiment()
    refs = straight_refs()
    d = Disturbances(sigma_xy=0.002, sigma_theta=0.01, lag=0.1, deadband=0.004, seed=5, latency=1)
    a = track_disturbed(ctrl, *refs, P0, 0.04, d)
    b = track(
        ctrl,
        *refs,
        P0,
        0.04,
        sensor=CameraSensor(0.002, 0.01, 1, 5),
        actuator=MotorActuator(lag=0.1, deadband=0.004, axle=0.052),
        errors=True,
    )
    assert all(np.array_equal(p, q) for u, w in zip(a, b) for p, q in zip(u, w))


def test_noise_is_reproducible_by_seed():
    ctrl = Kostic2009.paper_experiment()
    refs = straight_refs()
    d = Disturbances(sigma_xy=0.002, sigma_theta=0.01, lag=0.1, deadband=0.004, seed=5)
    a = track_disturbed(ctrl, *refs, P0, 0.04, d)
    b = track_disturbed(ctrl, *refs, P0, 0.04, d)
    assert a[0][0].tobytes() == b[0][0].tobytes()
    c = track_disturbed(ctrl, *refs, P0, 0.04, Disturbances(sigma_xy=0.002, seed=6))
    assert not np.array_equal(a[0][0], c[0][0])


def test_errors_are_those_of_the_true_pose():
    ctrl = Kostic2009.paper_experiment()
    refs = straight_refs()
    (X, Y, TH), _, (XE, YE, TE) = track_disturbed(ctrl, *refs, P0, 0.04, Disturbances(sigma_xy=0.01, seed=1))
    # Robot frame: |e_xy| is the distance between the true position and the reference.
    assert np.allclose(np.hypot(XE, YE), np.hypot(refs[0] - X[:-1], refs[1] - Y[:-1]), atol=1e-15)


def test_bad_disturbance_parameters():
    with pytest.raises(ParameterError, match="lag: must be >= 0, got -0.1"):
        Disturbances(lag=-0.1)
