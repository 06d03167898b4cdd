"""Red-team cases for toolkit.fleet.kernel.trig: the reduction, the quadrants, the branch switches, the special values.

Every expected value comes from mpmath at 60 digits (``mpmath.mpf(float(x))`` is the exact double), never from
the module or from libm. The error is measured in ulps of the exact value, ``|got - exact| / spacing(|exact|)``,
and the contract is asserted as documented: ``sin`` and ``cos`` below 1 ulp for |x| < 2^20 pi / 2 and libm's own
bits beyond, ``tanh`` below 1.5 ulp, IEEE special values bit for bit.
"""

import math

import mpmath
import numpy as np
import pytest

from toolkit.fleet.kernel.trig import cos, sin, sincos, sincos_array, tanh

mpmath.mp.dps = 60

_PIO4 = 0.78539816339744830962  # the kernels' interval in the module (no reduction at or below it)
_TINY = 2.0**-27  # sin x = x, cos x = 1 below it
_MEDIUM = 1647099.3291652855  # the double nearest 2^20 pi / 2: libm beyond it
_CEPHES = 0.625  # tanh: rational form below, 1 - 2 / (e^{2x} + 1) at and above
_TANH_ONE = 22.0  # tanh: exactly +-1 above

# The k <= 2^20 whose nearest double to k pi / 2 cancels the most bits in the reduction (68 to 73 bits), found by
# an exhaustive search over k = 1 .. 2^20 with pi / 2 to 300 bits; the doubles themselves are recomputed below.
_HARD_K = (
    818204, 409102, 204551, 789615, 554999, 1024231, 846793, 761026, 526410, 380513, 263205, 995642, 967053,
    903971, 875382, 732437, 703848, 643718, 583588, 497821, 437691, 351924, 321859, 291794, 175962, 145897,
    87981, 1046916, 1018327, 989738, 961149, 938464, 932560, 909875, 881286, 852697, 755122, 726533, 697944,
    675259, 669355, 640766, 615129, 612177, 586540, 523458, 494869, 469232, 466280, 440643, 377561, 348972,
    320383, 293270, 261729, 234616, 233140, 174486, 146635, 117308,
)  # fmt: skip


# --- measuring -------------------------------------------------------------------------------------------------------


def _ulps(got, exact):
    """``|got - exact|`` in ulps of the exact value (``spacing(0) = 2^-1074`` covers an exact zero)."""
    ulp = float(np.spacing(abs(float(exact))))
    return float(abs(mpmath.mpf(float(got)) - exact) / ulp)


def _nearest(v):
    """The double nearest the mpmath number ``v`` (mpmath rounds to nearest)."""
    return float(v)


def _neighbours(x, m):
    """``x`` and its ``m`` neighbouring doubles on each side."""
    out = [x]
    up = down = x
    for _ in range(m):
        up = float(np.nextafter(up, math.inf))
        down = float(np.nextafter(down, -math.inf))
        out += [up, down]
    return out


def _both_signs(xs):
    xs = np.asarray(xs, dtype=np.float64)
    return np.concatenate([xs, -xs])


def _sincos_errors(xs):
    """``(x, sin got, cos got, sin exact, cos exact, sin ulps, cos ulps)`` for each ``x`` (through the array path)."""
    xs = np.ascontiguousarray(xs, dtype=np.float64)
    s, c = sincos_array(xs)
    es, ec, xs_s, xs_c = [], [], [], []
    for x, gs, gc in zip(xs, s, c):
        ce, se = mpmath.cos_sin(mpmath.mpf(float(x)))
        xs_s.append(se)
        xs_c.append(ce)
        es.append(_ulps(gs, se))
        ec.append(_ulps(gc, ce))
    return xs, s, c, xs_s, xs_c, np.array(es), np.array(ec)


def _tanh_errors(xs):
    xs = np.asarray(xs, dtype=np.float64)
    got = np.array([tanh(float(x)) for x in xs])
    exact = [mpmath.tanh(mpmath.mpf(float(x))) for x in xs]
    return xs, got, exact, np.array([_ulps(g, e) for g, e in zip(got, exact)])


def _report(name, xs, got, exact, err, bound):
    """The failing inputs (worst first, at most 10): ``x``, got, exact and ulps, for the assertion message."""
    bad = np.flatnonzero(~(err < bound))
    bad = bad[np.argsort(-err[bad])][:10]
    lines = [
        f"{name}({float(xs[i])!r}) = {float(got[i])!r}, exact {mpmath.nstr(exact[i], 25)}, {err[i]:.4f} ulp"
        for i in bad
    ]
    return f"{len(np.flatnonzero(~(err < bound)))} of {len(xs)} inputs at or above {bound} ulp:\n" + "\n".join(lines)


def _assert_sincos(xs):
    xs, s, c, se, ce, es, ec = _sincos_errors(xs)
    assert np.all(np.isfinite(s)) and np.all(np.isfinite(c))
    assert np.all(es < 1.0), _report("sin", xs, s, se, es, 1.0)
    assert np.all(ec < 1.0), _report("cos", xs, c, ce, ec, 1.0)
    return es.max(), ec.max()


def _assert_tanh(xs):
    xs, got, exact, err = _tanh_errors(xs)
    assert np.all(err < 1.5), _report("tanh", xs, got, exact, err, 1.5)
    return err.max()


# --- sin and cos: the families of inputs -----------------------------------------------------------------------------


def _hard_multiples():
    """The doubles nearest the hardest k pi / 2 (k <= 2^20), both signs, and 3 neighbours either side."""
    out = []
    for k in _HARD_K:
        out += _neighbours(_nearest(k * mpmath.pi / 2), 3)
    return _both_signs(out)


def _small_multiples():
    """k pi / 2 for k = 1 .. 2048 (every quadrant, both signs) and their neighbours."""
    out = []
    for k in range(1, 2049):
        out += _neighbours(_nearest(k * mpmath.pi / 2), 1)
    return _both_signs(out)


def _random_multiples():
    """Log-uniform k up to 2^20 with 2 neighbours, and 300 of them with 24 neighbours: the neighbour at m ulps
    cancels about 52 - log2(m) bits, so this crosses the third round's switch (49 bits) for every k."""
    rng = np.random.default_rng(20240601)
    ks = np.unique(np.round(np.exp(rng.uniform(0.0, math.log(2.0**20), 1500))).astype(np.int64))
    out = []
    for i, k in enumerate(ks):
        out += _neighbours(_nearest(int(k) * mpmath.pi / 2), 24 if i % 5 == 0 else 2)
    signs = np.where(rng.random(len(out)) < 0.5, -1.0, 1.0)
    return np.array(out) * signs


def _top_multiples():
    """The last multiples before 2^20 pi / 2, where ``k * part`` is still exact only just (k up to 2^20)."""
    out = []
    for k in range(2**20 - 64, 2**20 + 1):
        x = _nearest(k * mpmath.pi / 2)
        out += [v for v in _neighbours(x, 2) if abs(v) < _MEDIUM]
    return _both_signs(out)


def _odd_quarter_multiples():
    """The doubles nearest (2j + 1) pi / 4: where the quadrant switches and the reduced argument is +-pi / 4."""
    rng = np.random.default_rng(7)
    js = np.concatenate([np.arange(0, 300), rng.integers(300, 2**20, 300)])
    out = []
    for j in js:
        x = _nearest((2 * int(j) + 1) * mpmath.pi / 4)
        if x < _MEDIUM:
            out += _neighbours(x, 4)
    return _both_signs(out)


def _branch_edges():
    """Hundreds of doubles either side of pi / 4 (and of the module's constant), 2^-27, 2^-27 sqrt 2 and 2^20 pi / 2."""
    out = []
    for at in (_PIO4, _nearest(mpmath.pi / 4), _TINY, _nearest(mpmath.sqrt(2) * mpmath.mpf(2) ** -27)):
        out += _neighbours(at, 300)
    out += _neighbours(_MEDIUM, 1000)
    out += list(np.linspace(_MEDIUM - 2.0, _MEDIUM + 2.0, 401))
    out += [float(np.nextafter(_MEDIUM, 0.0)), _nearest(2**20 * mpmath.pi / 2 - mpmath.pi / 4)]
    return _both_signs(out)


def _tiny_and_subnormal():
    """Subnormals, the smallest normals, and log-uniform doubles from 1e-300 up to 2^-27."""
    rng = np.random.default_rng(3)
    fixed = [5e-324, 1e-323, 2.0**-1074 * 3, 2.0**-1060, 2.0**-1040, 2.2250738585072009e-308, 2.2250738585072014e-308]
    fixed += [float(np.nextafter(2.2250738585072014e-308, 1.0)), 1e-310, 4.9e-320]
    rand = np.exp(rng.uniform(math.log(1e-300), math.log(_TINY), 500))
    sub = rng.integers(1, 2**52, 200).astype(np.float64) * 2.0**-1074
    return _both_signs(np.concatenate([fixed, rand, sub]))


def _huge():
    """libm's range: 1e22, 2^1023, the largest double, a neighbour of the hardest double for the reduction (that one
    has its own test), powers of 10 and of 2, k pi / 2 just past 2^20, and log-uniform doubles up to 1e308."""
    rng = np.random.default_rng(5)
    fixed = [1e22, 2.0**1023, 1.7976931348623157e308, 5.3193726483265421e255]
    fixed += [1e300, 2.0**1000 * 1.5, 1.0e6 * math.pi, 2.0**52, 2.0**53, 2.0**53 + 2.0, 2.0**62, 2.0**64]
    fixed += [10.0**p for p in range(7, 309)] + [2.0**p for p in range(21, 1024)]
    fixed += [_nearest(k * mpmath.pi / 2) for k in (2**20 + 1, 2**20 + 7, 2**21, 2**30 + 3, 2**40, 2**52 + 1)]
    rand = np.exp(rng.uniform(math.log(_MEDIUM), math.log(1e308), 600))
    return _both_signs(np.concatenate([fixed, rand]))


def _loguniform():
    """Log-uniform over 1e-300 .. 1e6, either sign."""
    rng = np.random.default_rng(11)
    x = np.exp(rng.uniform(math.log(1e-300), math.log(1e6), 20000))
    return x * np.where(rng.random(x.size) < 0.5, -1.0, 1.0)


def _negative_quadrants():
    """Uniform on [-3 pi, 3 pi] (n = -6 .. 6: n & 3 of a negative n), integers +-1 .. +-3000 and halves."""
    rng = np.random.default_rng(13)
    ints = np.arange(1, 3001, dtype=np.float64)
    return np.concatenate([rng.uniform(-3 * math.pi, 3 * math.pi, 6000), _both_signs(ints), _both_signs(ints + 0.5)])


_SINCOS_FAMILIES = {
    "hardest multiples of pi/2": _hard_multiples,
    "small multiples of pi/2": _small_multiples,
    "random multiples of pi/2 (third-round switch)": _random_multiples,
    "multiples of pi/2 next to 2^20": _top_multiples,
    "odd multiples of pi/4 (quadrant switches)": _odd_quarter_multiples,
    "branch edges": _branch_edges,
    "tiny and subnormal": _tiny_and_subnormal,
    "huge (libm)": _huge,
    "log-uniform 1e-300..1e6": _loguniform,
    "negative quadrants and integers": _negative_quadrants,
}


@pytest.mark.parametrize("name", list(_SINCOS_FAMILIES))
def test_sin_and_cos_are_below_one_ulp(name):
    xs = _SINCOS_FAMILIES[name]()
    assert xs.size > 0 and np.all(np.isfinite(xs))
    _assert_sincos(xs)


def test_the_hard_multiples_are_hard():
    """The table is what it says: each double is within 2^-67 |x| of k pi / 2, and sin or cos is tiny there."""
    for k in _HARD_K:
        x = _nearest(k * mpmath.pi / 2)
        assert abs(mpmath.mpf(x) - k * mpmath.pi / 2) < mpmath.mpf(2) ** -67 * x
        s, c = sincos(x)
        assert min(abs(s), abs(c)) < 2.0**-66 * x and max(abs(s), abs(c)) == 1.0


_HARDEST = 6381956970095103.0 * 2.0**797  # 0x1.6ac5b262ca1ffp+849: within 2^-60.9 of a multiple of pi / 2


def test_the_hardest_double_for_the_reduction():
    """Muller's worst case for the reduction by pi / 2 over all doubles (libm's range here), both signs, with its
    neighbours. Beyond 2^20 pi / 2 the contract is libm's own value, bit for bit. Known: glibc's cos of this one
    double is 8 ulp off (mockingbirdnest/Principia#3973: 0 on Windows and macOS), so its cosine is held to libm's
    bits only; its sine and every neighbour are held to the exact value too."""
    xs = _both_signs(_neighbours(_HARDEST, 4))
    for x in xs:
        assert sincos(x) == (math.sin(x), math.cos(x)), x
    _assert_sincos([x for x in xs if abs(x) != _HARDEST])
    for x in (_HARDEST, -_HARDEST):
        assert _ulps(sin(x), mpmath.sin(mpmath.mpf(x))) < 1.0


def test_quadrant_signs_for_every_n_both_signs():
    """At x = n pi / 2 + d (d = +-0.3, well inside a quadrant) the signs are sin(d) and cos(d) rotated by n."""
    for n in list(range(-40, 41)) + [-(2**20) + 1, 2**20 - 1, -777777, 777777, -3, -2, -1]:
        for d in (-0.3, 0.3, -0.7, 0.7):
            x = _nearest(n * mpmath.pi / 2 + d)
            s, c = sincos(x)
            ce, se = mpmath.cos_sin(mpmath.mpf(x))
            assert math.copysign(1.0, s) == math.copysign(1.0, float(se)), (x, n, s)
            assert math.copysign(1.0, c) == math.copysign(1.0, float(ce)), (x, n, c)
            assert _ulps(s, se) < 1.0 and _ulps(c, ce) < 1.0, (x, n, s, c)


def test_odd_and_even_bit_for_bit():
    """sin(-x) = -sin(x) and cos(-x) = cos(x) bit for bit (the reduction rounds half to even, symmetric)."""
    rng = np.random.default_rng(17)
    x = np.concatenate([np.exp(rng.uniform(math.log(1e-300), math.log(1e300), 4000)), _odd_quarter_multiples()[:800]])
    s, c = sincos_array(x)
    sn, cn = sincos_array(-x)
    assert np.array_equal(sn, -s) and np.array_equal(cn, c)


def test_the_array_and_the_scalars_are_the_same_bits():
    rng = np.random.default_rng(19)
    x = np.concatenate(
        [
            rng.uniform(-10.0, 10.0, 300),
            _branch_edges()[::50],
            [0.0, -0.0, 5e-324, -5e-324, 1e22, -(2.0**1023), math.inf, -math.inf, math.nan, _MEDIUM, -_MEDIUM],
        ]
    )
    s, c = sincos_array(x)
    for i, v in enumerate(x):
        ps, pc = sincos(float(v))
        for a, b in ((ps, s[i]), (pc, c[i]), (sin(float(v)), s[i]), (cos(float(v)), c[i])):
            assert (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1.0, a) == math.copysign(1.0, b))
    # Strided and reversed views, and an empty array.
    s2, c2 = sincos_array(x[::-3])
    assert np.array_equal(s2, s[::-3], equal_nan=True) and np.array_equal(c2, c[::-3], equal_nan=True)
    e = sincos_array(np.empty(0))
    assert e[0].shape == (0,) and e[1].shape == (0,)


# --- sin and cos: the special values ---------------------------------------------------------------------------------


def _same(a, b):
    """Bit-for-bit equality of two floats, NaN equal to NaN, the sign of zero kept."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@pytest.mark.parametrize("z", [0.0, -0.0, 5e-324, -5e-324, 1e-310, -1e-310, 2.0**-1022, -(2.0**-1022), 1e-20, -1e-20])
def test_sin_and_cos_of_zero_and_tiny_keep_the_sign(z):
    s, c = sincos(z)
    assert _same(s, z) and _same(c, 1.0)
    assert _same(sin(z), z) and _same(cos(z), 1.0)
    sa, ca = sincos_array(np.array([z]))
    assert _same(float(sa[0]), z) and _same(float(ca[0]), 1.0)


_NANS = [
    math.nan,
    float(np.copysign(np.nan, -1.0)),
    float(np.array([0x7FF0000000000001], dtype=np.int64).view(np.float64)[0]),
]


@pytest.mark.parametrize("z", [math.inf, -math.inf, *_NANS])
def test_sin_and_cos_of_inf_and_nan_are_nan(z):
    s, c = sincos(z)
    assert math.isnan(s) and math.isnan(c)
    assert math.isnan(sin(z)) and math.isnan(cos(z))
    sa, ca = sincos_array(np.array([z, 1.0, z]))
    assert math.isnan(sa[0]) and math.isnan(ca[0]) and math.isnan(sa[2]) and math.isnan(ca[2])
    assert not math.isnan(sa[1]) and not math.isnan(ca[1])


def test_the_largest_finite_doubles_are_finite_and_bounded():
    for x in (1.7976931348623157e308, -1.7976931348623157e308, 2.0**1023, 8.98846567431158e307):
        s, c = sincos(x)
        assert -1.0 <= s <= 1.0 and -1.0 <= c <= 1.0
        ce, se = mpmath.cos_sin(mpmath.mpf(x))
        assert _ulps(s, se) < 1.0 and _ulps(c, ce) < 1.0


# --- tanh ------------------------------------------------------------------------------------------------------------


def _tanh_switches():
    """Thousands of doubles either side of 0.625 and 22, and either side of where tanh rounds to 1."""
    out = _neighbours(_CEPHES, 3000) + _neighbours(_TANH_ONE, 500)
    out += _neighbours(_nearest(mpmath.atanh(1 - mpmath.mpf(2) ** -54)), 300)  # the midpoint below 1
    rng = np.random.default_rng(23)
    out += list(rng.uniform(18.5, 20.5, 2000)) + list(rng.uniform(20.5, 23.0, 500))
    return _both_signs(out)


def _tanh_binades():
    """Where the result changes binade (x = atanh 2^-j) and where x does (x = 2^-j), 40 doubles either side."""
    out = []
    for j in range(1, 61):
        out += _neighbours(_nearest(mpmath.atanh(mpmath.mpf(2) ** -j)), 40)
        out += _neighbours(2.0**-j, 10)
    for j in range(0, 5):
        out += _neighbours(2.0**j, 10)
    out += _neighbours(_nearest(mpmath.atanh(mpmath.mpf(1) / 2)), 200)  # tanh = 1/2 inside the rational range
    return _both_signs(out)


def _tanh_dense():
    rng = np.random.default_rng(29)
    return np.concatenate(
        [
            rng.uniform(-_CEPHES, _CEPHES, 12000),
            _both_signs(rng.uniform(_CEPHES, 1.2, 8000)),
            _both_signs(rng.uniform(1.2, _TANH_ONE, 4000)),
            _both_signs(rng.uniform(0.5, _CEPHES, 3000)),
        ]
    )


def _tanh_loguniform():
    rng = np.random.default_rng(31)
    x = np.exp(rng.uniform(math.log(1e-300), math.log(40.0), 15000))
    x = x * np.where(rng.random(x.size) < 0.5, -1.0, 1.0)
    sub = rng.integers(1, 2**52, 200).astype(np.float64) * 2.0**-1074
    return np.concatenate([x, _both_signs(sub), _both_signs(_neighbours(_TINY, 50))])


_TANH_FAMILIES = {
    "switches at 0.625, 22 and the rounding to 1": _tanh_switches,
    "binade crossings": _tanh_binades,
    "dense on each branch": _tanh_dense,
    "log-uniform 1e-300..40 and subnormals": _tanh_loguniform,
}


@pytest.mark.parametrize("name", list(_TANH_FAMILIES))
def test_tanh_is_below_one_and_a_half_ulps(name):
    _assert_tanh(_TANH_FAMILIES[name]())


def test_tanh_is_odd_bit_for_bit_and_monotone_across_its_switches():
    rng = np.random.default_rng(37)
    x = np.concatenate([np.exp(rng.uniform(math.log(1e-300), math.log(30.0), 4000)), _tanh_switches()[:4000]])
    assert all(_same(tanh(-float(v)), -tanh(float(v))) for v in x)
    for at in (_CEPHES, _TANH_ONE, 19.0615, 0.5493061443340549):
        pts = np.array(sorted(_both_signs(_neighbours(at, 1500))))
        vals = np.array([tanh(float(v)) for v in pts])
        assert np.all(np.diff(vals) >= 0.0), at
    assert all(abs(tanh(float(v))) <= 1.0 for v in x)


@pytest.mark.parametrize("z", [0.0, -0.0, 5e-324, -5e-324, 1e-310, -1e-310, 2.0**-1022, -(2.0**-1022), 1e-200, -1e-200])
def test_tanh_of_zero_and_tiny_is_the_argument_with_its_sign(z):
    assert _same(tanh(z), z)


def test_tanh_special_values():
    assert _same(tanh(math.inf), 1.0) and _same(tanh(-math.inf), -1.0)
    assert all(math.isnan(tanh(z)) for z in _NANS)
    for z in (22.0, 22.000000000000004, 30.0, 710.0, 1e300, 1.7976931348623157e308):
        assert _same(tanh(z), 1.0) and _same(tanh(-z), -1.0)
    # Around where the exact value starts to round to 1 (about 19.06), both signs, and never beyond +-1.
    x1 = _nearest(mpmath.atanh(1 - mpmath.mpf(2) ** -54))
    for v in _both_signs(_neighbours(x1, 30)):
        v = float(v)
        assert _ulps(tanh(v), mpmath.tanh(mpmath.mpf(v))) < 1.5 and abs(tanh(v)) <= 1.0
