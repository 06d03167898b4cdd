"""Scalar building blocks of the compiled fleet kernel (numba ``@njit(cache=True)``, no fastmath).

Each function performs the floating-point operations of its NumPy counterpart in the loop, in the
same order, on one robot (or one pair): :func:`toolkit.model.unicycle.zoh_step` and ``_np_sinc``,
``wrap_angle`` (NumPy's ``mod``), :func:`toolkit.model.shaping.penalty` (12), the fused law (15)
of :mod:`toolkit.fleet.loop.fused`, and the packed reference tables of
:class:`toolkit.fleet.references.FleetReferences`. The only elementary functions are libm's
are the kernel's inlined ``sincos`` and ``tanh`` (:mod:`toolkit.fleet.kernel.trig`, about an ulp from
libm's) and libm's ``exp``, ``hypot``, ``sqrt`` and ``fmod``: the kernel agrees with the NumPy loop to
about an ulp per elementary call, and to the bit once NumPy evaluates the same ``sin``, ``cos`` and
``tanh`` (see ``tests/test_kernel.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from toolkit.fleet.kernel.trig import sin, sincos, tanh
from toolkit.model.unicycle import ZOH_SINC_COEFFS, ZOH_SINC_SWITCH

__all__ = ["zoh", "wrap", "penalty", "row_walk", "ref_states", "law"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_S1, _S2, _S3, _S4 = ZOH_SINC_COEFFS


# numba's cache of the functions below is keyed by this file's bytes only, not by what they inline or call: the
# digests of their callees' sources are written here so that a callee's change changes this file (and numba
# recompiles). ``tests/test_kernel.py`` checks them and prints the new values.
CALLEES = {"trig.py": "e18ca4f0e141c8bc", "ZOH constants": "1435ab63e5dedd40"}


@njit(cache=True, inline="always")  # inlined, as wrap and penalty: a call per robot and sample cost a fifth at n = 4
def zoh(x, y, theta, v, omega, T):
    """:func:`toolkit.model.unicycle.zoh_step` on floats, in the operation order of its array branch.

    ``turn = omega T``, ``half = turn / 2``, ``chord = (v T) sinc(half)`` with ``zoh_sinc``'s polynomial below
    ``ZOH_SINC_SWITCH``, the chord along ``theta + half``. Returns ``(x, y, theta)`` after ``T`` [m, m, rad].
    """
    turn = omega * T
    half = 0.5 * turn
    if abs(half) < ZOH_SINC_SWITCH:
        u = half * half
        sinc = 1.0 + u * (_S1 + u * (_S2 + u * (_S3 + u * _S4)))
    else:
        sinc = sin(half) / half
    chord = v * T * sinc
    sh, ch = sincos(theta + half)
    return x + chord * ch, y + chord * sh, theta + turn


@njit(cache=True, inline="always")
def wrap(a):
    """``wrap_angle``: ``mod(a + pi, 2 pi) - pi`` with NumPy's floored ``mod``, and ``-pi -> pi``."""
    z = a + _PI
    if -_TWO_PI < z < _TWO_PI:
        m = z  # fmod(z, 2 pi) is z itself for |z| < 2 pi (IEEE): the same bits without the libm call
    else:
        m = np.fmod(z, _TWO_PI)  # exact (IEEE remainder of a truncated quotient): NumPy's mod starts from it
    if m != 0.0:
        if m < 0.0:
            m += _TWO_PI
    else:
        m = 0.0
    m -= _PI
    if m == -_PI:
        return _PI
    return m


@njit(cache=True, inline="always")
def penalty(x, gamma):
    """The penalty function (12) on a distance to collision ``x`` [m] (``toolkit.model.shaping.penalty``)."""
    if x < 0.0:
        return 0.0 * x
    if x > gamma:
        return 0.0 * x + 1.0
    return (x - gamma * sin(2.0 * _PI * x / gamma) / (2.0 * _PI)) / gamma


@njit(cache=True, inline="always")  # inlined: no reference counting of ``keys`` per robot and sample
def row_walk(keys, q, i, lo, hi):
    """``min(searchsorted(keys, q, 'right') - 1, hi)`` within one packed block ``[lo, hi]``, from the row ``i``."""
    if i < lo:
        i = lo
    if i > hi:
        i = hi
    while i < hi and keys[i + 1] <= q:
        i += 1
    while i > lo and keys[i] > q:
        i -= 1
    return i


@njit(cache=True, inline="always")  # inlined: its tables unpacked once per call of the kernel, not per sample
def ref_states(
    n,
    tau,
    ptab,
    pkeys,
    pshift,
    pstart,
    phi,
    duration,
    length,
    ktab,
    kkeys,
    kshift,
    kstart,
    khi,
    spin,
    turns,
    rows,
    s,
    xr,
    yr,
    thr,
    vd,
    wd,
):
    """``FleetReferences.state_at`` for robots ``0 .. n - 1``: ``s, x_ref, y_ref, theta_ref, v_des, omega_des``.

    The tables (row-major: ``ptab[i, :]`` is a profile piece, ``ktab[j, :]`` a segment) are the elements of
    :func:`toolkit.fleet.kernel.pack.pack_references`' tuple, unpacked by the
    caller once per kernel call and inlined into it: a tuple element read inside the sample loop is reference-
    counted there (atomic operations that took a quarter of the kernel's time at n = 1000 when unpacked per robot,
    and a tenth of a 4-robot run when unpacked per sample). ``rows`` (2, n) caches each robot's profile and segment
    rows (any start gives the same row). On a line the turn is +-0, so the chord is ``ds`` and the heading ``th0``
    exactly: the row's cos and sin (the kernel's, in the table) give the same bits as ``zoh(x0, y0, th0, 1, 0, ds)``.
    """
    for r in range(n):
        d = duration[r]
        tau_r = tau[r]
        if tau_r < 0.0:
            tau_r = 0.0
        if tau_r > d:
            tau_r = d
        i = row_walk(pkeys, tau_r + pshift[r], rows[0, r], pstart[r], phi[r])
        rows[0, r] = i
        t0, s0, v0, a, s1 = ptab[i, 0], ptab[i, 1], ptab[i, 2], ptab[i, 3], ptab[i, 4]
        dt = tau_r - t0
        sr = s0 + (v0 + 0.5 * a * dt) * dt
        if s1 < sr:
            sr = s1
        v = v0 + a * dt
        sc = sr
        if sc < 0.0:
            sc = 0.0
        if sc > length[r]:
            sc = length[r]
        j = row_walk(kkeys, sc + kshift[r], rows[1, r], kstart[r], khi[r])
        rows[1, r] = j
        k0, x0, y0, th0, kap0, kap1 = ktab[j, 0], ktab[j, 1], ktab[j, 2], ktab[j, 3], ktab[j, 4], ktab[j, 5]
        ds = sc - k0
        if kap0 == 0.0:
            x = x0 + ds * ktab[j, 6]
            y = y0 + ds * ktab[j, 7]
            th = th0 + kap0 * ds
        else:
            x, y, th = zoh(x0, y0, th0, 1.0, kap0, ds)
        kappa = kap0 + kap1 * ds
        if turns:
            psi0, w0, alpha = spin[i, 0], spin[i, 1], spin[i, 2]
            th = th + psi0 + (w0 + 0.5 * alpha * dt) * dt
            w = kappa * v + w0 + alpha * dt
        else:
            w = kappa * v
        s[r], xr[r], yr[r], thr[r], vd[r], wd[r] = sr, x, y, th, v, w


@njit(cache=True, inline="always", error_model="numpy")  # x / 0 is inf or NaN, as in NumPy (no zero check)
def law(x_e, y_e, th_e, v_ref, w_ref, k_y, k_xy, c_x, c_th, v_max, w_max, kx_val, kth_val, k_yxy, f0, f1, f2, f3):
    """The fused law (15) of :func:`toolkit.fleet.loop.fused.fused_law` on one robot: ``(v, omega)``.

    Constants ``k_y, k_xy, c_x, c_theta, v_max, omega_max, kx_val, kth_val, k_y k_xy`` and flags ``kx_const,
    kth_const, tanh_x, tanh_theta`` as scalars: an array argument would be reference-counted per robot and sample.
    """
    av = abs(v_ref)
    if f0:
        k_x = kx_val + 0.0 * v_ref
    else:
        k_x = v_max - av
        if kx_val != 0.0:
            k_x -= kx_val
    if f1:
        k_th = kth_val + 0.0 * w_ref
    else:
        k_th = w_max - abs(w_ref)
        k_th -= k_y * av
        if kth_val != 0.0:
            k_th -= kth_val
    z = c_x * x_e
    if f2:
        sx = tanh(z)
    else:
        sx = z / math.sqrt(1.0 + z * z)
    sin_th, cos_th = sincos(th_e)
    v = v_ref * cos_th
    v += k_x * sx
    a = k_xy * x_e
    a = a * a
    a += 1.0
    b = k_xy * y_e
    b = b * b
    a += b
    root = math.sqrt(a)
    g = k_yxy * y_e
    g *= v_ref
    g = g / root
    # sin(theta_e) / theta_e unconditionally (NaN at 0 under the caller's NumPy error model), then the select.
    q = sin_th / th_e
    sn = q if th_e != 0.0 else 1.0
    g *= sn
    w = w_ref + g
    z = c_th * th_e
    if f3:
        st = tanh(z)
    else:
        st = z / math.sqrt(1.0 + z * z)
    w += k_th * st
    return v, w
