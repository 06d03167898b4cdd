"""Disturbances of a real robot: camera noise, actuator lag, wheel-friction deadband.

Applied by :func:`toolkit.disturbances.track_disturbed` around the same
sampled-data loop as the harness: the controller sees noisy poses; its
commands pass a first-order lag (exact discretisation) and a deadband on the
wheel rim speeds (Coulomb-like: ``sign(u) max(|u| - d, 0)``) before the exact
ZOH motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import nonnegative, positive
from .unicycle import tracking_error, zoh_step

__all__ = ["Disturbances", "track_disturbed"]


@dataclass(frozen=True)
class Disturbances:
    """Parameters of the disturbances (all zero: the ideal robot).

    Attributes
    ----------
    sigma_xy : float
        Standard deviation of the measured position [m].
    sigma_theta : float
        Standard deviation of the measured heading [rad].
    lag : float
        Time constant of the first-order actuator lag [s] (0: none).
    deadband : float
        Wheel rim speed below which a wheel does not turn [m/s].
    axle : float
        Axle width [m] (E-puck: 0.052).
    seed : int
        Seed of the noise (the same noise for every controller compared).
    """

    sigma_xy: float = 0.0
    sigma_theta: float = 0.0
    lag: float = 0.0
    deadband: float = 0.0
    axle: float = 0.052
    seed: int = 0

    def __post_init__(self):
        for f in ("sigma_xy", "sigma_theta", "lag", "deadband"):
            nonnegative(f, getattr(self, f))
        positive("axle", self.axle)

    def describe(self) -> str:
        return (f"camera noise sigma_xy = {self.sigma_xy * 1e3:g} mm, sigma_theta = {self.sigma_theta:g} rad; "
                f"actuator lag tau = {self.lag:g} s; wheel deadband {self.deadband * 1e3:g} mm/s (axle {self.axle:g} m)")


def _deadband(v, w, d, axle):
    if d <= 0:
        return v, w
    left, right = v - 0.5 * axle * w, v + 0.5 * axle * w
    left = np.sign(left) * np.maximum(np.abs(left) - d, 0.0)
    right = np.sign(right) * np.maximum(np.abs(right) - d, 0.0)
    return 0.5 * (left + right), (right - left) / axle


def track_disturbed(controller, x_ref, y_ref, theta_ref, v_ref, omega_ref, initial_pose, T, dist: Disturbances):
    """The sampled-data loop of :func:`toolkit.fleet.track` with disturbances, vectorised over robots.

    Returns
    -------
    tuple
        ``(x, y, theta)`` of shape (K + 1, n) (true poses), ``(v, omega)`` commands (K, n), and the
        errors ``(x_e, y_e, theta_e)`` of the true pose (K, n).
    """
    K, n = v_ref.shape
    rng = np.random.default_rng(dist.seed)
    X, Y, TH = (np.empty((K + 1, n)) for _ in range(3))
    V, W, XE, YE, TE = (np.empty((K, n)) for _ in range(5))
    x, y, th = (np.array(a, dtype=float) for a in initial_pose)
    va, wa = np.zeros(n), np.zeros(n)  # actuator states
    alpha = np.exp(-T / dist.lag) if dist.lag > 0 else 0.0
    for k in range(K):
        X[k], Y[k], TH[k] = x, y, th
        xm = x + dist.sigma_xy * rng.standard_normal(n)
        ym = y + dist.sigma_xy * rng.standard_normal(n)
        tm = th + dist.sigma_theta * rng.standard_normal(n)
        v, w = controller(*tracking_error(xm, ym, tm, x_ref[k], y_ref[k], theta_ref[k]), v_ref[k], omega_ref[k])
        V[k], W[k] = v, w
        XE[k], YE[k], TE[k] = tracking_error(x, y, th, x_ref[k], y_ref[k], theta_ref[k])
        # The lag state is advanced exactly over the sample for the held command, then held.
        va, wa = alpha * va + (1 - alpha) * v, alpha * wa + (1 - alpha) * w
        ve, we = _deadband(va, wa, dist.deadband, dist.axle)
        x, y, th = zoh_step(x, y, th, ve, we, T)
    X[K], Y[K], TH[K] = x, y, th
    return (X, Y, TH), (V, W), (XE, YE, TE)
