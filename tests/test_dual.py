"""The dual namespace (toolkit.model.dual): forward-mode derivatives of every Ops function, exact to round-off."""

import mpmath
import numpy as np
import pytest

from toolkit.model.dual import DUAL, Dual, dsinc, seeds

mpmath.mp.dps = 40


def _x(values):
    """One variable (direction 0 of 1) at the given values."""
    v = np.asarray(values, dtype=float)
    return Dual(v, np.ones((1,) + v.shape))


def _mp_derivative(f, x):
    return np.array([float(mpmath.diff(f, mpmath.mpf(float(t)))) for t in x])


X = np.array([-2.3, -0.7, -0.2, -1e-3, 0.05, 0.3, 0.9, 1.7, 3.1])


@pytest.mark.parametrize(
    "name, mp, rtol",
    [
        ("sin", mpmath.sin, 4e-15),
        ("cos", mpmath.cos, 4e-15),
        # 1 - tanh^2 (CasADi's rule too) cancels where tanh is near 1: eps / (1 - tanh^2) = 3e-14 at x = 3.1
        ("tanh", mpmath.tanh, 1e-13),
        ("exp", mpmath.exp, 4e-15),
    ],
)
def test_elementary_functions_have_their_exact_derivatives(name, mp, rtol):
    got = getattr(DUAL, name)(_x(X))
    assert np.allclose(got.val, [float(mp(mpmath.mpf(float(t)))) for t in X], rtol=1e-15, atol=0)
    assert np.allclose(got.grad[0], _mp_derivative(mp, X), rtol=rtol, atol=1e-300)


def test_sqrt_abs_and_the_quotient_rules():
    x = _x(np.abs(X) + 0.1)
    assert np.allclose(DUAL.sqrt(x).grad[0], 0.5 / np.sqrt(x.val), rtol=1e-15)
    assert np.array_equal(DUAL.abs(_x(X)).grad[0], np.sign(X))
    assert DUAL.abs(_x([0.0])).grad[0][0] == 0.0  # CasADi's slope of fabs at 0
    y = _x(X)
    q = (y * y + 1.0) / (y + 5.0)
    want = _mp_derivative(lambda t: (t * t + 1) / (t + 5), X)
    assert np.allclose(q.grad[0], want, rtol=1e-14)
    r = 3.0 / (y + 5.0)
    assert np.allclose(r.grad[0], _mp_derivative(lambda t: 3 / (t + 5), X), rtol=1e-14)
    p = (y + 5.0) ** 1.5
    assert np.allclose(p.grad[0], _mp_derivative(lambda t: (t + 5) ** 1.5, X), rtol=1e-14)
    s = 1.0 - y
    assert np.array_equal(s.grad[0], -np.ones(len(X))) and np.array_equal(s.val, 1.0 - X)


def test_sinc_and_its_slope_match_high_precision_across_the_series_switch():
    x = np.concatenate([[0.0], np.geomspace(1e-9, 0.2499999, 40), np.geomspace(0.25, 30.0, 60)])
    x = np.concatenate([-x[::-1], x])

    def sinc(t):
        return mpmath.sin(t) / t if t != 0 else mpmath.mpf(1)

    def dsinc_mp(t):
        t = mpmath.mpf(float(t))
        return (t * mpmath.cos(t) - mpmath.sin(t)) / t**2 if t != 0 else mpmath.mpf(0)

    want = np.array([float(dsinc_mp(t)) for t in x])
    got = dsinc(x)
    scale = np.maximum(np.abs(want), 1e-300)
    assert np.max(np.abs(got - want) / scale) < 1e-13
    assert dsinc(np.array([0.0]))[0] == 0.0
    s = DUAL.sinc(_x(x))
    assert np.allclose(s.val, [float(sinc(mpmath.mpf(float(t)))) for t in x], rtol=2e-16, atol=0)
    assert np.array_equal(s.grad[0], got)


def test_atan2_of_sin_and_cos_has_slope_one_and_where_picks_the_branch_taken():
    th = _x(X)
    a = DUAL.atan2(DUAL.sin(th), DUAL.cos(th))
    assert np.allclose(a.grad[0], 1.0, rtol=0, atol=4e-16)
    w = DUAL.where(th > 0.0, th * th, 2.0 + 0 * th)
    assert np.array_equal(w.grad[0], np.where(X > 0, 2 * X, 0.0))
    assert np.array_equal(w.val, np.where(X > 0, X * X, 2.0))
    assert np.array_equal(DUAL.where(X > 0, X, -X), np.abs(X))  # constants: NumPy's where


def test_arrays_defer_to_duals_and_constants_pass_through():
    e = seeds((4,), 3)
    v = np.arange(4.0)
    out = v * e[1] + np.ones(4)
    assert isinstance(out, Dual)
    assert np.array_equal(out.grad, np.stack([np.zeros(4), v, np.zeros(4)]))
    assert np.array_equal(DUAL.sin(v), np.sin(v)) and DUAL.pi == np.pi
    with pytest.raises(TypeError):
        e[0] ** e[1]
