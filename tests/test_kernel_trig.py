"""The kernel's sin, cos and tanh (toolkit.fleet.kernel.trig) against mpmath at 40 digits, and at the edges.

fdlibm's kernels are documented below 1 ulp and Cephes' tanh about an ulp: asserted here against the
exactly rounded value on the ranges the fleet loop evaluates (headings, accumulated headings, small
errors) and where the reduction is hardest (next to multiples of pi / 2), with IEEE's special values.
"""

import math

import mpmath
import numpy as np
import pytest

from toolkit.fleet.kernel.trig import cos, numpy_ufuncs, sin, sincos, sincos_array, tanh

mpmath.mp.dps = 40


def _ulps(got, exact_fn, xs):
    """|got - f(x)| in ulps of the exactly rounded f(x), for each x."""
    out = []
    for g, x in zip(got, xs):
        exact = exact_fn(mpmath.mpf(float(x)))
        ulp = float(np.spacing(abs(float(exact)))) if float(exact) != 0.0 else 5e-324
        out.append(float(abs(mpmath.mpf(float(g)) - exact)) / ulp)
    return np.array(out)


def _near_half_pi_multiples(rng, m):
    k = rng.integers(-200000, 200000, m)
    return np.array([float(q * mpmath.pi / 2) for q in k]) + rng.normal(0.0, 1e-9, m) * (rng.random(m) < 0.5)


_RANGES = {
    "within pi/4": lambda rng, m: rng.uniform(-math.pi / 4, math.pi / 4, m),
    "headings": lambda rng, m: rng.uniform(-math.pi, math.pi, m),
    "accumulated headings": lambda rng, m: rng.uniform(-200.0, 200.0, m),
    "small errors": lambda rng, m: rng.normal(0.0, 1e-3, m),
    "near multiples of pi/2": _near_half_pi_multiples,
    "large": lambda rng, m: rng.uniform(-1.6e6, 1.6e6, m),
}


@pytest.mark.parametrize("name", sorted(_RANGES))
def test_sin_and_cos_are_within_one_ulp_of_the_exact_values(name):
    rng = np.random.default_rng(sorted(_RANGES).index(name))
    x = _RANGES[name](rng, 1500)
    s, c = sincos_array(x)
    assert _ulps(s, mpmath.sin, x).max() < 1.0
    assert _ulps(c, mpmath.cos, x).max() < 1.0


@pytest.mark.parametrize("lo, hi", [(-0.625, 0.625), (0.625, 3.0), (-22.0, -3.0), (-1e-6, 1e-6)])
def test_tanh_is_within_one_and_a_half_ulps_of_the_exact_value(lo, hi):
    rng = np.random.default_rng(7)
    x = rng.uniform(lo, hi, 1500)
    got = np.array([tanh(v) for v in x])
    assert _ulps(got, mpmath.tanh, x).max() < 1.5


def test_special_values_are_ieee_and_libm_takes_over_beyond_the_medium_range():
    for z in (0.0, -0.0, 5e-324, -1e-310, 1e-20):
        assert math.copysign(1.0, sin(z)) == math.copysign(1.0, z) and sin(z) == z and cos(z) == 1.0
        assert tanh(z) == z and math.copysign(1.0, tanh(z)) == math.copysign(1.0, z)
    for z in (math.inf, -math.inf, math.nan):
        assert math.isnan(sin(z)) and math.isnan(cos(z))
    assert math.isnan(tanh(math.nan)) and tanh(math.inf) == 1.0 and tanh(-math.inf) == -1.0
    assert tanh(30.0) == 1.0 and tanh(-22.5) == -1.0 and tanh(22.0) == 1.0  # rounds to 1 from about 19.1 on
    for z in (2.0e6, -7.3e12, 1e300):  # |x| >= 2^20 pi/2: libm's own reduction, the same bits
        assert sincos(z) == (math.sin(z), math.cos(z))
    # The quadrants: exact where the values are exact.
    assert sincos(math.pi / 2)[0] == 1.0 and sincos(-math.pi / 2)[0] == -1.0 and sincos(math.pi)[1] == -1.0
    # Non-decreasing across the switch between the two forms, 2000 doubles either side of it (and at 22).
    for at in (0.625, 22.0):
        x = at + np.arange(-2000, 2001) * np.spacing(at)
        assert np.all(np.diff([tanh(v) for v in x]) >= 0.0)


def test_most_values_equal_libms_and_none_is_more_than_an_ulp_away():
    """glibc's sin and cos are within about half an ulp: the two agree on most arguments, never by more than 1 ulp."""
    rng = np.random.default_rng(11)
    x = rng.uniform(-math.pi, math.pi, 200000)
    s, c = sincos_array(x)
    ls, lc = np.sin(x), np.cos(x)
    for got, ref in ((s, ls), (c, lc)):
        ulps = np.abs(got - ref) / np.spacing(np.abs(ref))
        assert ulps.max() <= 1.0 and np.mean(got == ref) > 0.9


def test_numpy_ufuncs_are_the_same_bits_as_the_compiled_scalars():
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.uniform(-10.0, 10.0, 2000), rng.normal(0.0, 0.3, 2000), [0.0, -0.0, 0.625, 22.0]])
    u = numpy_ufuncs()
    s, c = sincos_array(x)
    assert np.array_equal(u["sin"](x), s) and np.array_equal(u["cos"](x), c)
    assert np.array_equal(u["tanh"](x), np.array([tanh(v) for v in x]))
    assert all(u["sin"](v) == sin(v) and u["cos"](v) == cos(v) for v in x[:50])
