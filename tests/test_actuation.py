"""The actuate stage against closed forms: the lag's exact first-order response, deadband, wheel limits."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from toolkit.errors import ParameterError
from toolkit.fleet import track
from toolkit.fleet.stages.actuation import Actuator, MotorActuator, deadband


def open_loop(v_cmd, w_cmd, K, T, actuator):
    """Constant command through the one loop (no feedback): true poses (K + 1,)."""

    def constant(x_e, y_e, theta_e, v_ref, omega_ref):
        return np.full_like(x_e, v_cmd), np.full_like(x_e, w_cmd)

    z = np.zeros((K, 1))
    (X, Y, TH), _ = track(constant, z, z, z, z, z, (np.zeros(1), np.zeros(1), np.zeros(1)), T, actuator=actuator)
    return X[:, 0], Y[:, 0], TH[:, 0]


@pytest.mark.parametrize("tau, T", [(0.3, 0.04), (0.1, 0.04), (0.05, 0.2)])
def test_lag_is_the_exact_first_order_response(tau, T):
    # tau du/dt = u_cmd - u, u(0) = 0: u(t) = u_cmd (1 - exp(-t/tau)); its integral is the distance travelled,
    # u_cmd (t - tau (1 - exp(-t/tau))), exactly at every sample (and the same for the heading).
    K, v, w = 150, 0.05, 0.0
    X, _, _ = open_loop(v, w, K, T, MotorActuator(lag=tau))
    t = np.arange(K + 1) * T
    assert np.max(np.abs(X - v * (t - tau * (1 - np.exp(-t / tau))))) < 1e-14
    _, _, TH = open_loop(0.0, 1.2, K, T, MotorActuator(lag=tau))
    assert np.max(np.abs(TH - 1.2 * (t - tau * (1 - np.exp(-t / tau))))) < 1e-13


def test_lag_state_at_the_samples_is_the_exact_response():
    act, T, tau = MotorActuator(lag=0.2), 0.04, 0.2
    mem = act.start(1)
    u = np.array([0.07])
    for k in range(1, 60):
        mem, _ = act.apply(mem, k, u, np.zeros(1), T)
        assert mem[1][0][0] == pytest.approx(0.07 * (1 - math.exp(-k * T / tau)), rel=1e-13)


def test_deadband_stops_slow_wheels_and_offsets_fast_ones():
    v, w = deadband(np.array([0.003, 0.05]), np.array([0.0, 0.0]), 0.004, 0.052)
    assert v[0] == 0.0 and v[1] == pytest.approx(0.046, abs=1e-15)
    v, w = deadband(np.array([0.0]), np.array([1.0]), 0.004, 0.052)  # spinning: rims at +-0.026
    assert w[0] == pytest.approx((0.026 - 0.004) * 2 / 0.052, rel=1e-12)


@given(st.floats(-0.3, 0.3), st.floats(-8.0, 8.0))
def test_wheel_limits_cap_the_fastest_wheel_and_keep_the_arc(v, w):
    b, r, top = 0.052, 0.02, 6.28
    act = MotorActuator(wheel_speed_max=top, axle=b, wheel_radius=r)
    _, (va, wa) = act.apply(act.start(1), 0, np.array([v]), np.array([w]), 0.04)
    fastest = max(abs(va[0] - 0.5 * b * wa[0]), abs(va[0] + 0.5 * b * wa[0])) / r
    demanded = max(abs(v - 0.5 * b * w), abs(v + 0.5 * b * w)) / r
    assert fastest <= top * (1 + 1e-12)
    if demanded <= top:
        assert (va[0], wa[0]) == (v, w)
    else:
        assert fastest == pytest.approx(top, rel=1e-12)
        assert va[0] * w == pytest.approx(wa[0] * v, abs=1e-12)  # same curvature: the commanded arc


def test_e_puck_cannot_reach_v_max_and_omega_max_at_once():
    # facts: 0.1 m/s and 2 rad/s need a rim speed of 0.152 m/s, above 6.28 rad/s * 0.02 m = 0.1256 m/s.
    act = MotorActuator(wheel_speed_max=6.28, axle=0.052, wheel_radius=0.02)
    _, (va, wa) = act.apply(act.start(1), 0, np.array([0.1]), np.array([2.0]), 0.04)
    assert va[0] == pytest.approx(0.1 * 0.1256 / 0.152, rel=1e-12) and isinstance(act, Actuator)


@pytest.mark.parametrize(
    "kw, msg",
    [
        ({"lag": -0.1}, "lag: must be >= 0"),
        ({"deadband": 0.004}, "deadband: needs the axle width"),
        ({"wheel_speed_max": 6.0, "axle": 0.05}, "wheel_speed_max: needs robot.axle and robot.wheel_radius"),
        ({"wheel_speed_max": -1.0, "axle": 0.05, "wheel_radius": 0.02}, "wheel_speed_max: must be > 0"),
    ],
)
def test_bad_actuator_parameters(kw, msg):
    with pytest.raises(ParameterError, match=msg):
        MotorActuator(**kw)
