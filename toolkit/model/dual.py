"""Forward-mode dual numbers over NumPy arrays: a fifth :class:`~toolkit.model.ops.Ops` namespace, :data:`DUAL`.

The laws are written once against ``ops`` (:mod:`toolkit.model.ops`); called with :data:`DUAL` on :class:`Dual`
arguments they return, for every array element at once, the value and the exact first partial derivatives
(forward-mode algorithmic differentiation, to round-off: no finite differences). The sample-time bound
(:mod:`toolkit.verify.linearisation`) takes the Jacobian of the one-sample ZOH map this way, in NumPy, where
CasADi's symbolic graph costs seconds to build and evaluate at fleet scale.

A :class:`Dual` carries a value of shape ``S`` and its ``p`` partial derivatives, shape ``(p,) + S`` (or the
scalar 0 for a constant). Every dual of one computation has the same ``S``; plain constants (the references, the
gains) broadcast to it. The rules are the textbook ones; where a function is not differentiable the derivative
is CasADi's: ``abs`` has slope ``sign(x)`` (0 at 0) and ``where`` selects the derivative of the branch taken.
Comparisons compare the values (what ``where`` needs).
"""

from __future__ import annotations

import numpy as np

from toolkit.model.ops import NUMPY, Ops

__all__ = ["Dual", "DUAL", "seeds", "dsinc"]

_SERIES = 0.25  # below this |x| the slope of sinc is its Taylor polynomial (see dsinc)


def dsinc(x):
    """``d/dx sin(x)/x = (x cos x - sin x) / x^2``, elementwise, accurate near 0.

    Below :data:`_SERIES` the quotient cancels (relative error ``~1e-16 / x^2``); there the odd Taylor polynomial
    ``-x/3 + x^3/30 - x^5/840 + x^7/45360 - x^9/3991680 + x^11/518918400`` is used, whose truncation is below
    ``14 |x|^13 / 15! < 2e-19`` (relative ``< 3e-18`` at ``|x| = 0.25``).

    Parameters
    ----------
    x : array_like
        Argument [rad].

    Returns
    -------
    ndarray
        The slope, dimensionless [1/rad].
    """
    x = np.asarray(x, dtype=float)
    u = x * x
    small = np.abs(x) < _SERIES
    xs = np.where(small, 1.0, x)
    big = (xs * np.cos(xs) - np.sin(xs)) / (xs * xs)
    poly = x * (-1 / 3 + u * (1 / 30 + u * (-1 / 840 + u * (1 / 45360 + u * (-1 / 3991680 + u / 518918400)))))
    return np.where(small, poly, big)


class Dual:
    """A value with its first partial derivatives, elementwise over arrays.

    Parameters
    ----------
    val : ndarray
        The value, shape S.
    grad : ndarray or float
        The ``p`` partial derivatives, shape ``(p,) + S`` (the scalar 0 for a constant).
    """

    __slots__ = ("val", "grad")
    __array_ufunc__ = None  # NumPy arrays defer to the reflected operators: ``v_ref * Dual`` is a Dual

    def __init__(self, val, grad=0.0):
        self.val, self.grad = val, grad

    def __repr__(self) -> str:
        return f"Dual(shape {np.shape(self.val)}, {np.shape(self.grad)[:1] or 'constant'} directions)"

    # ---------------------------------------------------------------- arithmetic
    def __add__(self, o):
        if isinstance(o, Dual):
            return Dual(self.val + o.val, self.grad + o.grad)
        return Dual(self.val + o, self.grad)

    __radd__ = __add__

    def __neg__(self):
        return Dual(-self.val, -self.grad)

    def __pos__(self):
        return self

    def __sub__(self, o):
        if isinstance(o, Dual):
            return Dual(self.val - o.val, self.grad - o.grad)
        return Dual(self.val - o, self.grad)

    def __rsub__(self, o):
        return Dual(o - self.val, -self.grad)

    def __mul__(self, o):
        if isinstance(o, Dual):
            g, h = self.grad * o.val, o.grad * self.val
            if type(g) is np.ndarray and type(h) is np.ndarray and g.shape == h.shape:
                g += h  # in place on a fresh array: the same sum, one temporary fewer
                return Dual(self.val * o.val, g)
            return Dual(self.val * o.val, g + h)
        return Dual(self.val * o, self.grad * o)

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, Dual):
            q = self.val / o.val
            return Dual(q, (self.grad - o.grad * q) / o.val)
        return Dual(self.val / o, self.grad / o)

    def __rtruediv__(self, o):
        q = o / self.val
        return Dual(q, self.grad * (-q / self.val))

    def __pow__(self, e):
        if isinstance(e, Dual):
            raise TypeError("Dual: a dual exponent is not implemented")
        if e == 2:
            return Dual(self.val * self.val, self.grad * (2.0 * self.val))
        return Dual(self.val**e, self.grad * (e * self.val ** (e - 1)))

    def __rpow__(self, b):
        p = b**self.val
        return Dual(p, self.grad * (np.log(b) * p))

    # ---------------------------------------------------------------- comparisons (of the values)
    def __lt__(self, o):
        return self.val < _value(o)

    def __le__(self, o):
        return self.val <= _value(o)

    def __gt__(self, o):
        return self.val > _value(o)

    def __ge__(self, o):
        return self.val >= _value(o)

    def _chain(self, value, slope):
        """The dual of ``f(self)`` from ``f`` and ``f'`` at the value."""
        return Dual(value, self.grad * slope)


def _value(x):
    return x.val if isinstance(x, Dual) else x


def _sin(x):
    if not isinstance(x, Dual):
        return np.sin(x)
    return x._chain(np.sin(x.val), np.cos(x.val))


def _cos(x):
    if not isinstance(x, Dual):
        return np.cos(x)
    return x._chain(np.cos(x.val), -np.sin(x.val))


def _tanh(x):
    if not isinstance(x, Dual):
        return np.tanh(x)
    t = np.tanh(x.val)
    return x._chain(t, 1.0 - t * t)


def _exp(x):
    if not isinstance(x, Dual):
        return np.exp(x)
    e = np.exp(x.val)
    return x._chain(e, e)


def _sqrt(x):
    if not isinstance(x, Dual):
        return np.sqrt(x)
    r = np.sqrt(x.val)
    return x._chain(r, 0.5 / r)


def _abs(x):
    if not isinstance(x, Dual):
        return np.abs(x)
    return x._chain(np.abs(x.val), np.sign(x.val))


def _sinc(x):
    if not isinstance(x, Dual):
        return NUMPY.sinc(x)
    return x._chain(NUMPY.sinc(x.val), dsinc(x.val))  # the value NumPy's namespace gives (exactly 1 at 0)


def _atan2(y, x):
    if not isinstance(y, Dual) and not isinstance(x, Dual):
        return np.arctan2(y, x)
    yv, xv = _value(y), _value(x)
    gy = y.grad if isinstance(y, Dual) else 0.0
    gx = x.grad if isinstance(x, Dual) else 0.0
    r2 = xv * xv + yv * yv
    return Dual(np.arctan2(yv, xv), (gy * xv - gx * yv) / r2)


def _where(cond, a, b):
    if not isinstance(a, Dual) and not isinstance(b, Dual):
        return np.where(cond, a, b)
    ga = a.grad if isinstance(a, Dual) else 0.0
    gb = b.grad if isinstance(b, Dual) else 0.0
    return Dual(np.where(cond, _value(a), _value(b)), np.where(cond, ga, gb))


DUAL = Ops(
    name="dual",
    sin=_sin,
    cos=_cos,
    tanh=_tanh,
    sqrt=_sqrt,
    abs=_abs,
    atan2=_atan2,
    exp=_exp,
    sinc=_sinc,
    where=_where,
    pi=np.pi,
)


def seeds(shape, p: int) -> list:
    """``p`` independent variables at 0: ``Dual(zeros(shape), e_j)`` for ``j < p``.

    Parameters
    ----------
    shape : tuple of int
        The shape S of every value.
    p : int
        The number of variables (derivative directions).

    Returns
    -------
    list of Dual
    """
    zero = np.zeros(shape)
    out = []
    for j in range(p):
        g = np.zeros((p,) + tuple(shape))
        g[j] = 1.0
        out.append(Dual(zero, g))
    return out
