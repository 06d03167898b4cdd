"""The unicycle model (1), its exact zero-order-hold step, the error transform (3)
and the tracking-error dynamics (4).

All functions are vectorised over robots: poses have shape ``(..., 3)`` or are
passed as separate arrays of shape ``(n,)``. Units: metres, radians, seconds.
"""

from __future__ import annotations

import numpy as np

from toolkit.model.ops import NUMPY, Ops

_TWO_PI = 2.0 * np.pi

__all__ = [
    "vector_field",
    "zoh_step",
    "zoh_sinc",
    "ZOH_SINC_SWITCH",
    "ZOH_SINC_COEFFS",
    "zoh_inputs",
    "wrap_angle",
    "tracking_error",
    "error_dynamics",
]


def vector_field(t, x, u, params=None, ops: Ops = NUMPY):
    """Unicycle kinematics (1), in python-control's order ``f(t, x, u, params)``.

    Parameters
    ----------
    t : float
        Time [s] (unused: the model is time-invariant).
    x : array_like, shape (3,) or (3, n)
        State ``(x, y, theta)`` [m, m, rad].
    u : array_like, shape (2,) or (2, n)
        Input ``(v, omega)`` [m/s, rad/s].
    params : dict, optional
        Unused; accepted for python-control compatibility.
    ops : Ops
        Math namespace; with NumPy an array is returned, otherwise a tuple.

    Returns
    -------
    ndarray, shape like ``x`` (or tuple of 3 expressions)
        ``(v cos theta, v sin theta, omega)``.
    """
    theta = x[2]
    v, omega = u[0], u[1]
    f = (v * ops.cos(theta), v * ops.sin(theta), omega + 0 * v)
    return np.array(f) if ops is NUMPY else f


#: Below this |h| the sinc of the ZOH chord is its Taylor polynomial in ``u = h^2`` to ``h^8``: the truncation,
#: below ``h^10 / 11! < 2.4e-20``, is far under one ulp of 1, and the polynomial replaces a libm sine per robot and
#: sample (``omega T / 2`` stays below it up to |omega| = 3.1 rad/s at 25 Hz). NumPy and the compiled kernel evaluate
#: the same expression (:func:`zoh_sinc` and :func:`toolkit.fleet.kernel.formulas.zoh`), so they agree to the bit there.
ZOH_SINC_SWITCH = 0.0625
#: The polynomial's coefficients of ``u``, ``u^2``, ``u^3``, ``u^4``: ``-1/3!, 1/5!, -1/7!, 1/9!``.
ZOH_SINC_COEFFS = (-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0)
_S1, _S2, _S3, _S4 = ZOH_SINC_COEFFS


def zoh_sinc(h):
    """``sin(h) / h`` (1 at 0) for the ZOH chord, elementwise: the polynomial below :data:`ZOH_SINC_SWITCH`."""
    h = np.asarray(h, dtype=float)
    u = h * h
    p = 1.0 + u * (_S1 + u * (_S2 + u * (_S3 + u * _S4)))
    big = np.abs(h) >= ZOH_SINC_SWITCH
    if big.any():
        if p.ndim == 0:
            return np.sin(h) / h
        hb = h[big]
        p[big] = np.sin(hb) / hb
    return p


def zoh_step(x, y, theta, v, omega, T, ops: Ops = NUMPY):
    """Exact motion of (1) over a sample of length ``T`` with ``(v, omega)`` held.

    The robot moves on a circular arc of length ``v T``; its chord has length
    ``v T sinc(omega T / 2)`` at heading ``theta + omega T / 2``. The sinc form
    is exact and loses no precision as ``omega -> 0`` (the straight-line limit).

    Parameters
    ----------
    x, y, theta : array_like, shape (n,)
        Pose at the start of the sample [m, m, rad].
    v, omega : array_like, shape (n,)
        Held inputs [m/s, rad/s].
    T : float or array_like
        Sample length [s]; may be an array of sub-step lengths.
    ops : Ops
        Math namespace.

    Returns
    -------
    tuple of arrays
        ``(x, y, theta)`` at the end of the sample (theta not wrapped).
    """
    if ops is NUMPY and type(omega) is np.ndarray:
        # omega T once: 0.5 (omega T) equals (0.5 omega) T exactly (scaling by 2 commutes with rounding).
        turn = omega * T
        half = 0.5 * turn
        chord = v * T * zoh_sinc(half)
        heading = theta + half
        return x + chord * np.cos(heading), y + chord * np.sin(heading), theta + turn
    half = 0.5 * omega * T
    chord = v * T * (zoh_sinc(half) if ops is NUMPY else ops.sinc(half))
    heading = theta + half
    return x + chord * ops.cos(heading), y + chord * ops.sin(heading), theta + omega * T


def zoh_inputs(x, y, theta, x1, y1, dtheta, T):
    """The inverse of :func:`zoh_step`: the held ``(v, omega)`` that move ``(x, y, theta)`` to ``(x1, y1)``
    while turning by ``dtheta`` in ``T``, and how far off the arc's chord the target lies.

    The chord of the step points along ``theta + dtheta / 2`` and has length
    ``v T sinc(dtheta / 2)``; its component along that heading gives ``v``, the
    component across it must vanish for the target to be reachable.

    Parameters
    ----------
    x, y, theta : array_like
        Start pose [m, m, rad].
    x1, y1 : array_like
        Target position [m].
    dtheta : array_like
        Heading change [rad], ``|dtheta| < 2 pi``.
    T : array_like
        Step length [s], > 0.

    Returns
    -------
    tuple of ndarray
        ``(v, omega, along, lateral)``: inputs [m/s, rad/s] and the chord's components
        along and across the arc's chord heading [m]; ``v`` is computed from ``along``.
    """
    half = 0.5 * np.asarray(dtheta, dtype=float)
    heading = theta + half
    dx, dy = x1 - x, y1 - y
    along = np.cos(heading) * dx + np.sin(heading) * dy
    lateral = -np.sin(heading) * dx + np.cos(heading) * dy
    v = along / (T * NUMPY.sinc(half))
    return v, 2.0 * half / T, along, lateral


def wrap_angle(a):
    """Wrap angles to ``(-pi, pi]``.

    Parameters
    ----------
    a : array_like
        Angles [rad].

    Returns
    -------
    ndarray
        ``a + 2 pi k`` in ``(-pi, pi]``.
    """
    a = np.asarray(a, dtype=float)
    w = np.mod(a + np.pi, _TWO_PI)
    w -= np.pi  # in [-pi, pi); in place: the same values as ``mod(...) - pi``, one temporary fewer
    if w.ndim == 0:
        return np.where(w == -np.pi, np.pi, w)
    np.copyto(w, np.pi, where=w == -np.pi)
    return w


def tracking_error(x, y, theta, x_ref, y_ref, theta_ref, ops: Ops = NUMPY, wrap: bool = True):
    """Error coordinates (3) in the robot frame.

    Parameters
    ----------
    x, y, theta : array_like, shape (n,)
        Robot pose [m, m, rad].
    x_ref, y_ref, theta_ref : array_like, shape (n,)
        Reference pose (2) [m, m, rad].
    ops : Ops
        Math namespace.
    wrap : bool
        Wrap ``theta_e`` to ``(-pi, pi]`` (NumPy: exact modulo; other backends:
        ``atan2(sin, cos)``). The derivations pass ``wrap=False``.

    Returns
    -------
    tuple
        ``(x_e, y_e, theta_e)``.
    """
    dx, dy = x_ref - x, y_ref - y
    c, s = ops.cos(theta), ops.sin(theta)
    if ops is NUMPY and type(dx) is np.ndarray and type(theta) is np.ndarray and dx.shape == theta.shape == dy.shape:
        # In place, and (-s dx) + c dy as c dy - s dx: the same IEEE result (negation is exact), one call fewer.
        x_e = c * dx
        x_e += s * dy
        y_e = c * dy
        y_e -= s * dx
    else:
        x_e = c * dx + s * dy
        y_e = -s * dx + c * dy
    theta_e = theta_ref - theta
    if wrap:
        theta_e = wrap_angle(theta_e) if ops is NUMPY else ops.atan2(ops.sin(theta_e), ops.cos(theta_e))
    return x_e, y_e, theta_e


def error_dynamics(x_e, y_e, theta_e, v, omega, v_ref, omega_ref, ops: Ops = NUMPY):
    """Tracking-error dynamics (4a)-(4b).

    ``de_xy/dt = -omega S e_xy + (v_ref cos theta_e - v, v_ref sin theta_e)``,
    ``dtheta_e/dt = omega_ref - omega``, with ``S = [[0, -1], [1, 0]]``.

    Parameters
    ----------
    x_e, y_e : array_like, shape (n,) or scalar
        Position error (3) in the robot's frame [m].
    theta_e : array_like, shape (n,) or scalar
        Heading error ``theta_ref - theta`` [rad].
    v, omega : array_like, shape (n,) or scalar
        The robot's inputs: linear [m/s] and angular [rad/s] velocity.
    v_ref, omega_ref : array_like, shape (n,) or scalar
        The reference's linear [m/s] and angular [rad/s] velocity.
    ops : Ops
        Math namespace (NumPy, SymPy or CasADi).

    Returns
    -------
    tuple
        ``(dx_e/dt, dy_e/dt, dtheta_e/dt)`` [m/s, m/s, rad/s], each broadcast like the arguments.
    """
    dx_e = omega * y_e + v_ref * ops.cos(theta_e) - v
    dy_e = -omega * x_e + v_ref * ops.sin(theta_e)
    dtheta_e = omega_ref - omega
    return dx_e, dy_e, dtheta_e
