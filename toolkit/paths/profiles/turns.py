"""Turns on the spot: the ``omega_ref(t)`` ramp of a rotation at ``v_ref = 0`` (Theorem 1's case 2).

The rotation by ``angle`` accelerates at ``alpha_max`` to the peak rate
``omega_turn`` (default ``omega_max - m_theta``: (18c) at ``v_ref = 0`` leaves
``k_theta >= m_theta``), cruises, and brakes at ``alpha_max`` back to 0: the
time-optimal bang-coast-bang profile under those two limits. ``omega_ref`` is
piecewise linear, hence Lipschitz (``alpha_max``) and uniformly continuous, and
it is 0 at both ends, so it joins the moving stretches (where
``omega_ref = kappa v_ref -> 0`` as the robot comes to rest) continuously.
"""

from __future__ import annotations

import math

import numpy as np

from toolkit.errors import InfeasibleError

__all__ = ["turn_profile"]


def turn_profile(angle: float, omega_turn: float, alpha_max: float, omega_max: float):
    """Time-optimal rotation on the spot by ``angle`` [rad].

    Parameters
    ----------
    angle : float
        Signed rotation [rad] (positive: left), nonzero.
    omega_turn : float
        Peak ``|omega_ref|`` [rad/s].
    alpha_max : float
        ``|domega_ref/dt|`` limit [rad/s^2].
    omega_max : float
        The robot's turn-rate limit [rad/s]; Theorem 1 needs ``|omega_ref| < omega_max``.

    Returns
    -------
    t : ndarray, shape (P,)
        Times of the phase boundaries from 0 [s].
    psi : ndarray, shape (P,)
        Heading still to turn, negated [rad]: ``-angle`` at the start, 0 at the end.
    w : ndarray, shape (P,)
        ``omega_ref`` at the boundaries [rad/s].
    alpha : ndarray, shape (P - 1,)
        Angular acceleration on each phase [rad/s^2].

    Raises
    ------
    InfeasibleError
        ``omega_turn >= omega_max`` (no room for ``k_theta`` in (18c)).
    """
    if not omega_turn < omega_max:
        raise InfeasibleError(
            f"omega_turn = {omega_turn:g} rad/s leaves no headroom below omega_max = "
            f"{omega_max:g} rad/s for k_theta in (18c) at v_ref = 0; set m_theta > 0"
        )
    A, sg = abs(angle), math.copysign(1.0, angle)
    W, al = omega_turn, alpha_max
    if A > W * W / al:
        t_r, t_c = W / al, (A - W * W / al) / W
        t = np.array([0.0, t_r, t_r + t_c, 2 * t_r + t_c])
        w = np.array([0.0, W, W, 0.0])
        alpha = np.array([al, 0.0, -al])
        turned = np.array([0.0, 0.5 * W * t_r, 0.5 * W * t_r + W * t_c, A])
    else:  # the peak is never reached: accelerate then brake
        Wp = math.sqrt(A * al)
        t_r = Wp / al
        t = np.array([0.0, t_r, 2 * t_r])
        w = np.array([0.0, Wp, 0.0])
        alpha = np.array([al, -al])
        turned = np.array([0.0, 0.5 * A, A])
    return t, sg * (turned - A), sg * w, sg * alpha
