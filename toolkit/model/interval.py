"""Interval arithmetic with first derivatives: a fourth :class:`~toolkit.model.ops.Ops` namespace, :data:`INTERVAL`.

The laws are written once against ``ops`` (:mod:`toolkit.model.ops`); called with :data:`INTERVAL` on
:class:`IDual` arguments they return, for every array element at once, an *enclosure* of the value and of each
partial derivative over the input box: if every input lies in its interval, the exact (real-number) value of the
law and of its gradient lie in the returned intervals. The robust funnel (:mod:`toolkit.verify.funnel`) takes the
Jacobian of the loop's one-sample map this way (forward mode: each :class:`IDual` carries the intervals of its
``p`` partial derivatives, shape ``(p, ...)``).

Rounding is outward. ``+ - * /`` and ``sqrt`` are correctly rounded in IEEE 754, so each result is widened by at
least one ulp (``x -+ (|x| 2^-51 + 2^-1022)``; an infinite bound becomes NaN, which the funnel refuses). ``sin``,
``cos``, ``tanh``, ``exp`` come from the platform's libm, which is not correctly rounded: each is widened by
:data:`LIBM_ULPS` ulps (glibc documents at most 1-2 ulp for these on x86-64; an assumption of the enclosure, stated
here). The ranges of ``sin``/``cos`` over an interval include their extrema when the interval may contain one (the
test errs towards including it).

Operators and functions that are not smooth (``abs``, ``where``, ``atan2`` on an :class:`IDual`) are refused with
``TypeError``: the mean-value argument that uses the Jacobian needs a smooth map. On plain arrays (the references,
which are constants) they act as NumPy does.
"""

from __future__ import annotations

import numpy as np

from toolkit.model.ops import Ops

__all__ = ["IDual", "INTERVAL", "LIBM_ULPS", "seed", "constant", "interval_of_two_pi"]

#: Ulps by which a libm result (sin, cos, tanh, exp) is widened on each side.
LIBM_ULPS = 4
_INF = np.inf
_TWO_PI = 2.0 * np.pi
_SINC_MIN = -0.21723362821122166  # min of sin(x)/x, at x = 4.4934...; -0.2173 below it
_DSINC_BOUND = 0.4362  # max |d/dx sin(x)/x| (at x = 2.0816...: 0.43616...)


_REL = 2.0**-51  # |x| 2^-51 >= 2 ulp(x) for a normal x: x - |x| 2^-51, rounded to nearest, is below x
_TINY = 2.0**-1022  # the smallest normal: above every subnormal's ulp (and exact in the sum for |x| < 2^-1021)


def _dn(x):
    """A float below ``x`` (at least one ulp; a multiply-add, several times cheaper than ``np.nextafter``)."""
    return x - (np.abs(x) * _REL + _TINY)


def _up(x):
    """A float above ``x`` (at least one ulp)."""
    return x + (np.abs(x) * _REL + _TINY)


def _libm(lo, hi):
    """Widen a libm result by LIBM_ULPS ulps each side."""
    return lo - LIBM_ULPS * np.abs(np.spacing(lo)), hi + LIBM_ULPS * np.abs(np.spacing(hi))


def _widen(lo, hi):
    """``_dn(lo), _up(hi)`` in place on fresh arrays of one shape (the same floats, fewer temporaries)."""
    t = np.abs(lo)
    t *= _REL
    t += _TINY
    lo -= t
    np.abs(hi, out=t)
    t *= _REL
    t += _TINY
    hi += t
    return lo, hi


def _add(a0, a1, b0, b1):
    lo, hi = a0 + b0, a1 + b1
    if type(lo) is np.ndarray and type(hi) is np.ndarray and lo.shape == hi.shape:
        return _widen(lo, hi)
    return _dn(lo), _up(hi)


def _mul(a0, a1, b0, b1):
    p, q, r, s = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    if not all(type(z) is np.ndarray and z.shape == p.shape for z in (p, q, r, s)):
        return _dn(np.minimum(np.minimum(p, q), np.minimum(r, s))), _up(np.maximum(np.maximum(p, q), np.maximum(r, s)))
    hi = np.maximum(p, q)
    np.minimum(p, q, out=p)
    np.maximum(hi, np.maximum(r, s, out=q), out=hi)
    np.minimum(r, s, out=r)
    np.minimum(p, r, out=p)
    return _widen(p, hi)


def _square(a0, a1):
    p, q = a0 * a0, a1 * a1
    lo = np.where((a0 <= 0) & (a1 >= 0), 0.0, np.minimum(p, q))
    return np.maximum(_dn(lo), 0.0), _up(np.maximum(p, q))


def _recip(a0, a1):
    """``1 / [a0, a1]``; an interval that may contain 0 gives (-inf, inf)."""
    bad = (a0 <= 0) & (a1 >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        lo, hi = _dn(1.0 / a1), _up(1.0 / a0)
    return np.where(bad, -_INF, lo), np.where(bad, _INF, hi)


def _has_point(lo, hi, phase):
    """May ``[lo, hi]`` contain a point ``phase + 2 pi k``? (Errs towards yes.)"""
    k = np.ceil((lo - phase) / _TWO_PI - 1e-9)
    return phase + _TWO_PI * k <= hi + 1e-9


def _sin_range(lo, hi):
    a, b = np.sin(lo), np.sin(hi)
    mn, mx = _libm(np.minimum(a, b), np.maximum(a, b))
    wide = ~(hi - lo < _TWO_PI)
    mx = np.where(wide | _has_point(lo, hi, 0.5 * np.pi), 1.0, np.minimum(mx, 1.0))
    mn = np.where(wide | _has_point(lo, hi, -0.5 * np.pi), -1.0, np.maximum(mn, -1.0))
    return mn, mx


def _cos_range(lo, hi):
    a, b = np.cos(lo), np.cos(hi)
    mn, mx = _libm(np.minimum(a, b), np.maximum(a, b))
    wide = ~(hi - lo < _TWO_PI)
    mx = np.where(wide | _has_point(lo, hi, 0.0), 1.0, np.minimum(mx, 1.0))
    mn = np.where(wide | _has_point(lo, hi, np.pi), -1.0, np.maximum(mn, -1.0))
    return mn, mx


def _tanh_range(lo, hi):
    a, b = _libm(np.tanh(lo), np.tanh(hi))
    return np.maximum(a, -1.0), np.minimum(b, 1.0)


def _exp_range(lo, hi):
    a, b = _libm(np.exp(lo), np.exp(hi))
    return np.maximum(a, 0.0), b


def _sqrt_range(lo, hi):
    with np.errstate(invalid="ignore"):
        a, b = _dn(np.sqrt(np.maximum(lo, 0.0))), _up(np.sqrt(hi))
    return np.where(lo < 0, np.nan, np.maximum(a, 0.0)), b


def _sinc_point(x):
    """``sin(x) / x`` with a bound of its rounding: (value, absolute error bound)."""
    x = np.asarray(x, dtype=float)
    u = x * x
    small = np.abs(x) < 0.25
    with np.errstate(divide="ignore", invalid="ignore"):
        big = np.sin(x) / np.where(small, 1.0, x)
    # Taylor to x^10: the remainder x^12 / 13! < 2e-17 for |x| < 0.25
    poly = 1.0 + u * (-1 / 6 + u * (1 / 120 + u * (-1 / 5040 + u * (1 / 362880 - u / 39916800))))
    return np.where(small, poly, big), np.where(small, 1e-16, 8e-16 + 4 * np.abs(np.spacing(big)))


def _sinc_range(lo, hi):
    """Range of ``sin(x)/x`` on ``[lo, hi]``: even, decreasing in |x| on [0, pi]; beyond pi, [-0.2173, 1]."""
    alo, ahi = np.abs(lo), np.abs(hi)
    near = np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(alo, ahi))
    far = np.maximum(alo, ahi)
    top, e_top = _sinc_point(near)
    bot, e_bot = _sinc_point(far)
    inside = far <= np.pi
    return np.where(inside, bot - e_bot, _SINC_MIN - 1e-4), np.minimum(1.0, top + e_top)


def _dsinc_point(x):
    """``d/dx sin(x)/x = (x cos x - sin x) / x^2`` with a bound of its rounding."""
    x = np.asarray(x, dtype=float)
    u = x * x
    small = np.abs(x) < 0.5
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = np.where(small, 1.0, x)
        big = (xs * np.cos(xs) - np.sin(xs)) / (xs * xs)
    # -x/3 + x^3/30 - x^5/840 + x^7/45360 - x^9/3991680 + ..., alternating and decreasing for |x| < 0.5
    poly = x * (-1 / 3 + u * (1 / 30 + u * (-1 / 840 + u * (1 / 45360 - u / 3991680))))
    return np.where(small, poly, big), np.where(small, 1e-15 + 1e-12 * np.abs(x) ** 11, 1e-14)


def _dsinc_range(lo, hi):
    """Range of ``(sin x / x)'`` on ``[lo, hi]``: odd and decreasing on [-2, 2]; elsewhere within +-0.4362."""
    a, ea = _dsinc_point(lo)
    b, eb = _dsinc_point(hi)
    inside = (lo >= -2.0) & (hi <= 2.0)
    return np.where(inside, b - eb, -_DSINC_BOUND), np.where(inside, a + ea, _DSINC_BOUND)


class IDual:
    """An interval value with interval partial derivatives, elementwise over arrays.

    Parameters
    ----------
    lo, hi : ndarray
        The value's enclosure, shape S.
    glo, ghi : ndarray or float
        The enclosures of the ``p`` partial derivatives, shape ``(p,) + S`` (or a scalar 0 for a constant).
    """

    __slots__ = ("lo", "hi", "glo", "ghi")
    __array_ufunc__ = None  # NumPy arrays defer to the reflected operators: ``v_ref * IDual`` is an IDual

    def __init__(self, lo, hi, glo=0.0, ghi=0.0):
        self.lo, self.hi, self.glo, self.ghi = lo, hi, glo, ghi

    def __repr__(self) -> str:
        return f"IDual([{np.min(self.lo)!r}, {np.max(self.hi)!r}], shape {np.shape(self.lo)})"

    @property
    def mid(self):
        """The midpoint of the value's enclosure (rounded to nearest)."""
        return 0.5 * (self.lo + self.hi)

    # ---------------------------------------------------------------- arithmetic
    def __add__(self, o):
        if not isinstance(o, IDual):
            return IDual(_dn(self.lo + o), _up(self.hi + o), self.glo, self.ghi)
        lo, hi = _add(self.lo, self.hi, o.lo, o.hi)
        return IDual(lo, hi, *_add(self.glo, self.ghi, o.glo, o.ghi))

    __radd__ = __add__

    def __neg__(self):
        return IDual(-self.hi, -self.lo, -self.ghi, -self.glo)

    def __sub__(self, o):
        return self + (-o)

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, o):
        if not isinstance(o, IDual):
            o = np.asarray(o, dtype=float)
            lo, hi = _mul(self.lo, self.hi, o, o)
            return IDual(lo, hi, *_mul(self.glo, self.ghi, o, o))
        lo, hi = _mul(self.lo, self.hi, o.lo, o.hi)
        g1 = _mul(self.glo, self.ghi, o.lo, o.hi)
        g2 = _mul(o.glo, o.ghi, self.lo, self.hi)
        return IDual(lo, hi, *_add(*g1, *g2))

    __rmul__ = __mul__

    def reciprocal(self):
        """``1 / self`` (an enclosure that may contain 0 gives an unbounded interval)."""
        lo, hi = _recip(self.lo, self.hi)
        s0, s1 = _square(lo, hi)
        return IDual(lo, hi, *_mul(-self.ghi, -self.glo, s0, s1))

    def __truediv__(self, o):
        if not isinstance(o, IDual):
            o = np.asarray(o, dtype=float)
            return self * IDual(*_recip(o, o))
        return self * o.reciprocal()

    def __rtruediv__(self, o):
        return self.reciprocal() * o

    def __pow__(self, e):
        if e != 2:
            raise TypeError(f"IDual: only the power 2 is implemented, got {e!r}")
        lo, hi = _square(self.lo, self.hi)
        return IDual(lo, hi, *_mul(self.glo, self.ghi, *_mul(self.lo, self.hi, 2.0, 2.0)))

    def _chain(self, value, slope):
        """The IDual of ``f(self)`` from the range of f and the range of f' over ``[lo, hi]``."""
        return IDual(value[0], value[1], *_mul(self.glo, self.ghi, slope[0], slope[1]))


def _sin(x):
    if not isinstance(x, IDual):
        return np.sin(x)
    return x._chain(_sin_range(x.lo, x.hi), _cos_range(x.lo, x.hi))


def _cos(x):
    if not isinstance(x, IDual):
        return np.cos(x)
    s0, s1 = _sin_range(x.lo, x.hi)
    return x._chain(_cos_range(x.lo, x.hi), (-s1, -s0))


def _tanh(x):
    if not isinstance(x, IDual):
        return np.tanh(x)
    t0, t1 = _tanh_range(x.lo, x.hi)
    q0, q1 = _square(t0, t1)
    return x._chain((t0, t1), (np.maximum(_dn(1.0 - q1), 0.0), _up(1.0 - q0)))


def _exp(x):
    if not isinstance(x, IDual):
        return np.exp(x)
    e = _exp_range(x.lo, x.hi)
    return x._chain(e, e)


def _sqrt(x):
    if not isinstance(x, IDual):
        return np.sqrt(x)
    r0, r1 = _sqrt_range(x.lo, x.hi)
    i0, i1 = _recip(*_mul(r0, r1, 2.0, 2.0))
    return x._chain((r0, r1), (i0, i1))


def _sinc(x):
    if not isinstance(x, IDual):
        return _sinc_point(x)[0]
    return x._chain(_sinc_range(x.lo, x.hi), _dsinc_range(x.lo, x.hi))


def _smooth_only(name):
    def f(*args):
        if any(isinstance(a, IDual) for a in args):
            raise TypeError(f"INTERVAL.{name}: not smooth, no enclosure of its derivative (a constant argument only)")
        return getattr(np, {"abs": "abs", "atan2": "arctan2", "where": "where"}[name])(*args)

    return f


INTERVAL = Ops(
    name="interval",
    sin=_sin,
    cos=_cos,
    tanh=_tanh,
    sqrt=_sqrt,
    abs=_smooth_only("abs"),
    atan2=_smooth_only("atan2"),
    exp=_exp,
    sinc=_sinc,
    where=_smooth_only("where"),
    pi=np.pi,
)


def seed(lo, hi, index: int, p: int) -> IDual:
    """An input variable of a box: the value ``[lo, hi]`` and the gradient ``e_index`` of ``R^p``.

    Parameters
    ----------
    lo, hi : ndarray, shape S
        The box's sides for this input.
    index : int
        Which of the ``p`` inputs it is.
    p : int
        The number of inputs (derivative directions).

    Returns
    -------
    IDual
    """
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    g = np.zeros((p,) + lo.shape)
    g[index] = 1.0
    return IDual(lo, hi, g, g)


def constant(lo, hi=None) -> IDual:
    """A constant known to lie in ``[lo, hi]`` (a point when ``hi`` is None): derivatives 0."""
    lo = np.asarray(lo, dtype=float)
    return IDual(lo, lo if hi is None else np.asarray(hi, dtype=float))


def interval_of_two_pi(n) -> IDual:
    """``2 pi n`` for integers ``n`` (array), as an enclosure: ``2 np.pi`` is below 2 pi by less than one ulp."""
    n = np.asarray(n, dtype=float)
    lo2, hi2 = _TWO_PI, _up(_TWO_PI)
    return IDual(*_mul(n, n, lo2, hi2))
