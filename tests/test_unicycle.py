"""Model (1), its exact ZOH step, error coordinates (3) and error dynamics (4)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from toolkit.model.unicycle import error_dynamics, tracking_error, vector_field, wrap_angle, zoh_step


@pytest.mark.parametrize("omega", [0.0, 1e-14, 1e-9, 1e-5, 0.3, -2.0, 7.5])
def test_zoh_step_matches_solve_ivp(omega):
    x0 = np.array([0.3, -0.2, 2.9])
    v, T = 0.1, 0.04

    sol = solve_ivp(lambda t, x: vector_field(t, x, (v, omega)), (0.0, T), x0, rtol=1e-13, atol=1e-15, method="DOP853")
    xe = sol.y[:, -1]
    x1, y1, th1 = zoh_step(x0[0], x0[1], x0[2], v, omega, T)
    assert np.max(np.abs(np.array([x1, y1, th1]) - xe)) < 1e-14


def test_zoh_straight_line_limit_keeps_full_precision():
    # For |omega T| ~ 1e-12 the naive (sin(th + wT) - sin(th)) / w loses ~4 digits; the sinc form loses none.
    import mpmath

    mpmath.mp.dps = 40
    for w in (1e-10, 1e-13, 3e-16):
        x, y, th = zoh_step(0.0, 0.0, 0.7, 0.1, w, 0.04)
        wm, th0 = mpmath.mpf(w), mpmath.mpf(0.7)
        x_exact = mpmath.mpf(0.1) * (mpmath.sin(th0 + wm * mpmath.mpf(0.04)) - mpmath.sin(th0)) / wm
        y_exact = -mpmath.mpf(0.1) * (mpmath.cos(th0 + wm * mpmath.mpf(0.04)) - mpmath.cos(th0)) / wm
        assert abs(x - float(x_exact)) <= 2e-18
        assert abs(y - float(y_exact)) <= 2e-18


def test_zoh_is_vectorised_over_robots(rng):
    n = 1000
    p = rng.normal(size=(3, n))
    v, w = rng.uniform(-0.1, 0.1, n), rng.uniform(-2, 2, n)
    x, y, th = zoh_step(p[0], p[1], p[2], v, w, 0.04)
    assert x.shape == (n,)
    i = 17
    xi, yi, ti = zoh_step(p[0, i], p[1, i], p[2, i], v[i], w[i], 0.04)
    assert (x[i], y[i], th[i]) == (xi, yi, ti)


@given(st.floats(-1e6, 1e6, allow_nan=False))
def test_wrap_angle_range_and_congruence(a):
    w = float(wrap_angle(a))
    assert -np.pi < w <= np.pi
    k = (a - w) / (2 * np.pi)
    assert abs(k - round(k)) < 1e-9 * max(1.0, abs(a))


def test_wrap_angle_maps_minus_pi_to_pi():
    assert float(wrap_angle(-np.pi)) == np.pi
    assert float(wrap_angle(np.pi)) == np.pi


def test_error_dynamics_match_finite_differences_of_the_transform(rng):
    # Simulate a robot and a reference, both unicycles, with smooth inputs; the derivative
    # of (3) along the motion must equal (4).
    def both(t, z):
        v, w = 0.1 + 0.03 * np.sin(t), 0.8 * np.cos(0.7 * t)
        vr, wr = 0.08 + 0.02 * np.cos(1.3 * t), -0.5 + 0.4 * np.sin(0.4 * t)
        return np.concatenate([vector_field(t, z[:3], (v, w)), vector_field(t, z[3:], (vr, wr))])

    z0 = np.array([0.0, 0.0, 0.3, 0.2, -0.1, -0.4])
    ts = np.linspace(0.0, 10.0, 41)
    sol = solve_ivp(both, (0, 10), z0, t_eval=ts, rtol=1e-12, atol=1e-14, dense_output=True)
    h = 1e-5
    for t in ts[1:-1]:
        zp, zm, z = sol.sol(t + h), sol.sol(t - h), sol.sol(t)
        ep = np.array(tracking_error(*zp[:3], *zp[3:], wrap=False))
        em = np.array(tracking_error(*zm[:3], *zm[3:], wrap=False))
        fd = (ep - em) / (2 * h)
        e = tracking_error(*z[:3], *z[3:], wrap=False)
        v, w = 0.1 + 0.03 * np.sin(t), 0.8 * np.cos(0.7 * t)
        vr, wr = 0.08 + 0.02 * np.cos(1.3 * t), -0.5 + 0.4 * np.sin(0.4 * t)
        assert np.max(np.abs(np.array(error_dynamics(*e, v, w, vr, wr)) - fd)) < 1e-8


def test_tracking_error_is_zero_on_the_reference_and_wraps():
    x_e, y_e, th_e = tracking_error(1.0, 2.0, 3.0, 1.0, 2.0, 3.0 - 2 * np.pi)
    assert (x_e, y_e) == (0.0, 0.0) and abs(th_e) < 1e-15
    _, _, th_e = tracking_error(0.0, 0.0, -3.0, 0.0, 0.0, 3.0)
    assert abs(th_e - (6.0 - 2 * np.pi)) < 1e-15


def test_the_chord_sinc_is_sin_h_over_h_to_within_an_ulp_and_one_expression_in_both_forms():
    """zoh_sinc against mpmath's sin(h)/h at 50 digits, on both sides of the polynomial's switch; the scalar form
    compiled by the kernel (kernel.formulas.zoh, with the kernel's cosine) and the array form give the same bits."""
    import math

    import mpmath

    from toolkit.fleet.kernel.formulas import zoh
    from toolkit.fleet.kernel.trig import cos as kernel_cos
    from toolkit.model.unicycle import ZOH_SINC_SWITCH, zoh_sinc

    mpmath.mp.dps = 50
    rng = np.random.default_rng(3)
    sw = ZOH_SINC_SWITCH
    h = np.concatenate([rng.uniform(-sw, sw, 400), [0.0, 1e-300, 1e-9, -1e-9, np.nextafter(sw, 0), sw, -sw, 0.3, -2.0]])
    got = zoh_sinc(h)
    for hk, gk in zip(h, got):
        exact = mpmath.mpf(1) if hk == 0 else mpmath.sin(mpmath.mpf(hk)) / mpmath.mpf(hk)
        assert abs(mpmath.mpf(gk) - exact) <= 2.3e-16 * abs(exact)  # within one ulp of the exact value
        assert zoh(0.0, 0.0, 0.0, 1.0, 2.0 * hk, 1.0)[0] == kernel_cos(hk) * float(gk)  # v T sinc cos(h)
    assert zoh_sinc(0.0) == 1.0 and float(zoh_sinc(np.float64(0.5))) == math.sin(0.5) / 0.5
    assert np.isnan(zoh_sinc(np.array([np.nan, 0.01]))[0])
