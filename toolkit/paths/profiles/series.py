"""The time-parameterised reference a robot consumes: a profile sampled at its controller's rate.

A profile ``v_des(s)`` and its path give, at every sample time ``t_k = k T``,
the reference pose ``(x_ref, y_ref, theta_ref)`` = path pose at ``s(t_k)``,
``v_ref = v_des(s(t_k))`` and ``omega_ref = kappa(s(t_k)) v_ref`` (1); on a turn on the spot
``v_ref = 0``, ``theta_ref`` = path heading plus the turn's offset ``psi`` and ``omega_ref`` the
turn's ramp (accelerating at ``alpha_max`` to ``omega_turn`` and back). The
profile is exact between its grid points (constant acceleration), so ``s(t)``
is exact too. The last row is at the traversal time with the path's exact end
pose (the one accumulated segment by segment), not a pose re-evaluated at an
arc length that carries rounding.
"""

from __future__ import annotations

import math

import numpy as np

from toolkit.errors import ParameterError, fmt

__all__ = ["sampled_reference", "reference_csv", "COLUMNS"]

COLUMNS = ("t", "x_ref", "y_ref", "theta_ref", "v_ref", "omega_ref")


def sampled_reference(path, profile, sample_time: float) -> dict:
    """The reference at ``t = 0, T, 2T, ...`` and at the traversal time.

    Parameters
    ----------
    path : Path
        The path the profile was planned on.
    profile : Profile
        ``v_des(s)`` along ``path``.
    sample_time : float
        ``T`` [s], > 0.

    Returns
    -------
    dict of ndarray, shape (K,)
        Keys :data:`COLUMNS`: time [s], pose [m, m, rad], ``v_ref`` [m/s], ``omega_ref`` [rad/s].
        The last row is at ``t = traversal_time`` with ``path.end_pose`` and the end speed.
    """
    if (
        isinstance(sample_time, bool)
        or not isinstance(sample_time, (int, float))
        or not (math.isfinite(sample_time) and sample_time > 0)
    ):
        raise ParameterError(f"sample_time: must be a finite number > 0, got {fmt(sample_time)}")
    T_end = float(profile.traversal_time)
    k = np.arange(int(math.floor(T_end / sample_time)) + 1)
    t = k * float(sample_time)
    t = t[t < T_end - 1e-9 * sample_time]  # the end row is added exactly below
    s, v, _ = profile.at_time(t)
    x, y, th = path.pose(s)
    # A turn on the spot: the heading offset psi and the ramped rate omega_spin of the turn (v = 0 there),
    # exactly as the fleet's references (RobotReference.desired_at) consume them.
    psi, w_spin = profile.turn_at(t)
    th = th + psi
    omega = path.curvature(s) * v + w_spin
    x_e, y_e, th_e = path.end_pose
    v_e = float(profile.v[-1])
    omega_e = float(path.curvature(np.array([path.length]), side="left")[0]) * v_e
    return {
        "t": np.append(t, T_end),
        "x_ref": np.append(x, x_e),
        "y_ref": np.append(y, y_e),
        "theta_ref": np.append(th, th_e),
        "v_ref": np.append(v, v_e),
        "omega_ref": np.append(omega, omega_e),
    }


def reference_csv(ref: dict) -> str:
    """CSV text of :func:`sampled_reference` (header ``t,x_ref,y_ref,theta_ref,v_ref,omega_ref``)."""
    cols = [ref[c] for c in COLUMNS]
    rows = [",".join(COLUMNS)]
    rows += [",".join(repr(float(c[i])) for c in cols) for i in range(len(cols[0]))]  # shortest exact digits
    return "\n".join(rows) + "\n"
