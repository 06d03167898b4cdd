"""The compiled kernel's elementary functions: ``sincos`` and ``tanh`` inlined, accurate to about an ulp.

A libm call is opaque to the compiler and pays for generality the kernel does not need: at n = 10 000
glibc's ``sincos`` and ``tanh`` (with its ``expm1``) took 55 % of the kernel's time, 60 ns per robot
and sample. The functions below are inlined into the kernel (numba ``inline="always"``, no fastmath,
no FMA contraction, so the same bits on every call site, thread and process):

- :func:`sincos`: fdlibm's kernels ``__kernel_sin`` and ``__kernel_cos`` (FreeBSD msun, degree 13 and
  14 minimax polynomials on ``[-pi/4, pi/4]``, error below 1 ulp) after a Cody-Waite reduction by
  ``pi/2`` in three parts with fdlibm's constants (the medium branch of ``__ieee754_rem_pio2``, exact
  for ``|x| < 2^20 pi/2``); the quadrant is selected without a branch (headings are in random quadrants
  across robots). ``|x| >= 2^20 pi/2``, infinities and NaN go to libm (its own bits there: glibc is 8 ulp off at the
  hardest double of all for the reduction, 0x1.6ac5b262ca1ffp+849).
- :func:`tanh`: Cephes' rational form ``x + x^3 P(x^2) / Q(x^2)`` for ``|x| < 0.625`` (the law's
  arguments ``c_x x_e`` and ``c_theta theta_e`` are small near the reference) and ``1 - 2 / (e^{2|x|} + 1)``
  with libm's ``exp`` beyond; 1 above ``|x| > 22`` as in fdlibm.

Measured against mpmath (``tests/test_kernel_trig.py``, and the red-team cases of
``tests/test_kernel_trig_redteam.py``: about 230 000 arguments at the reduction's hardest points, the quadrant
and branch switches, subnormals and huge values): ``sin`` and ``cos`` within 0.78 ulp (glibc: 0.51), ``tanh``
within 1.3 ulp (glibc's own ``tanh``: 1.98). The kernel therefore agrees with
the NumPy loop (NumPy's ``sin``, ``cos``, ``tanh``) to about an ulp per call, not to the bit; with these
functions swapped into NumPy (:func:`numpy_ufuncs`) the two loops are bit-identical, which pins the
kernel's operation order (``tests/test_kernel.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["sincos", "sin", "cos", "tanh", "sincos_called", "sincos_array", "numpy_ufuncs"]

# fdlibm k_sin.c and k_cos.c (FreeBSD msun): the minimax coefficients of sin and cos on [-pi/4, pi/4].
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
# e_rem_pio2.c: 2 / pi and pi / 2 in three parts of 33 bits (k * part is exact for |k| < 2^20), with tails.
_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1, _PIO2_2, _PIO2_2T = 1.57079632673412561417e00, 6.07710050630396597660e-11, 2.02226624879595063154e-21
_PIO2_3, _PIO2_3T = 2.02226624871116645580e-21, 8.47842766036889956997e-32
_PIO4 = 0.78539816339744830962  # the kernels' interval, no reduction below it
_MEDIUM = 1647099.3291652855  # 2^20 pi / 2: beyond it k * part is no longer exact (libm reduces)
_ROUND = 6755399441055744.0  # 1.5 * 2^52: x + _ROUND - _ROUND rounds x to an integer (round to nearest)
# Cephes tanh.c: tanh(x) = x + x^3 P(x^2) / Q(x^2) on |x| < 0.625 (Q monic).
_TP0, _TP1, _TP2 = -9.64399179425052238628e-01, -9.92877231001918586564e01, -1.61468768441708447952e03
_TQ0, _TQ1, _TQ2 = 1.12811678491632931402e02, 2.23548839060100448583e03, 4.84406305325125486048e03


@njit(cache=True, inline="always")
def _ksin(x, y):
    """``__kernel_sin(x, y, 1)``: sin(x + y) for ``|x| <= pi/4``, ``y`` the tail of the reduced argument."""
    z = x * x
    w = z * z
    r = _S2 + z * (_S3 + z * _S4) + z * w * (_S5 + z * _S6)
    v = z * x
    return x - ((z * (0.5 * y - v * r) - y) - v * _S1)


@njit(cache=True, inline="always")
def _kcos(x, y):
    """``__kernel_cos(x, y)``: cos(x + y) for ``|x| <= pi/4``."""
    z = x * x
    w = z * z
    r = z * (_C1 + z * (_C2 + z * _C3)) + w * w * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    w = 1.0 - hz
    return w + (((1.0 - w) - hz) + (z * r - x * y))


@njit(cache=True, inline="always")
def sincos(x):
    """``(sin x, cos x)`` [-], ``x`` [rad]: fdlibm's kernels after a three-part Cody-Waite reduction (below 1 ulp)."""
    ax = abs(x)
    if ax <= _PIO4:  # no reduction (fdlibm's iy = 0 form of the sine)
        if ax < 7.450580596923828e-09:  # 2^-27: sin x rounds to x (and keeps the sign of -0), cos x to 1
            return x, 1.0
        z = x * x
        w = z * z
        r = _S2 + z * (_S3 + z * _S4) + z * w * (_S5 + z * _S6)
        return x + (z * x) * (_S1 + z * r), _kcos(x, 0.0)
    if not ax < _MEDIUM:  # huge, infinite or NaN: libm's Payne-Hanek reduction (or its NaN)
        return math.sin(x), math.cos(x)
    fn = x * _INVPIO2 + _ROUND
    fn -= _ROUND
    n = int(fn)
    t = x - fn * _PIO2_1  # exact: fn * _PIO2_1 has at most 53 bits and is within a factor 2 of x
    w = fn * _PIO2_2
    r = t - w
    w = fn * _PIO2_2T - ((t - r) - w)
    y0 = r - w
    if abs(y0) < 1.7763568394002505e-15 * ax:  # over 49 bits cancelled (x next to a multiple of pi / 2): r is
        # exact then (Sterbenz), and the third part of pi / 2 replaces the second's tail (fdlibm's third round)
        t = r
        w = fn * _PIO2_3
        r = t - w
        w = fn * _PIO2_3T - ((t - r) - w)
        y0 = r - w
    y1 = (r - y0) - w
    s = _ksin(y0, y1)
    c = _kcos(y0, y1)
    odd = (n & 1) != 0  # quadrant n mod 4 by selects, not branches: (s, c), (c, -s), (-s, -c), (-c, s)
    a = c if odd else s
    b = s if odd else c
    sa = -1.0 if (n & 2) != 0 else 1.0
    sb = -1.0 if ((n + 1) & 2) != 0 else 1.0
    return sa * a, sb * b


@njit(cache=True, inline="always")
def sin(x):
    """``sin x`` of :func:`sincos`."""
    return sincos(x)[0]


@njit(cache=True, inline="always")
def cos(x):
    """``cos x`` of :func:`sincos`."""
    return sincos(x)[1]


@njit(cache=True)
def sincos_called(x):
    """:func:`sincos` as a call, not inlined: for rare branches (a new encounter's headings, the arcs between
    samples of pairs within reach). Every inlined copy lengthens the compile: inlined everywhere the kernel took
    40 s to compile, with these two sites as calls 19 s, at the same speed."""
    return sincos(x)


@njit(cache=True, inline="always")
def tanh(x):
    """``tanh x`` [-]: Cephes' rational form below 0.625, ``1 - 2 / (exp(2|x|) + 1)`` above (about an ulp)."""
    z = abs(x)
    if z < 0.625:
        s = x * x
        p = (_TP0 * s + _TP1) * s + _TP2
        q = ((s + _TQ0) * s + _TQ1) * s + _TQ2
        u = x + x * s * (p / q)
        return u if x != 0.0 else x  # tanh(-0) = -0 (the sum gives +0)
    if not z <= 22.0:  # |tanh| rounds to 1 (fdlibm's bound), or NaN
        if z != z:
            return x + x
        return 1.0 if x > 0.0 else -1.0
    e = math.exp(2.0 * z)
    u = 1.0 - 2.0 / (e + 1.0)
    return u if x > 0.0 else -u


@njit(cache=True)
def sincos_array(a):
    """:func:`sincos` of every element of a 1-D float array: ``(sin, cos)`` arrays (the kernel's packed constants)."""
    s = np.empty(a.shape[0])
    c = np.empty(a.shape[0])
    for i in range(a.shape[0]):
        s[i], c[i] = sincos(a[i])
    return s, c


_UFUNCS = {}


def numpy_ufuncs():
    """``{"sin", "cos", "tanh"}``: NumPy ufuncs compiled from the same scalar functions (the same bits).

    Swapped for ``np.sin``, ``np.cos`` and ``np.tanh`` they make the NumPy loop evaluate the kernel's elementary
    functions, so that any difference left between the loops is one of operation order.
    """
    if not _UFUNCS:
        from numba import vectorize

        for name, f in (("sin", sin), ("cos", cos), ("tanh", tanh)):
            _UFUNCS[name] = vectorize(["float64(float64)"])(f.py_func)
    return dict(_UFUNCS)
