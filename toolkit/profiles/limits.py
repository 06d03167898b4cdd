"""Limits on a velocity profile v(s) along a path, and the speed caps they imply.

Every limit on speed alone caps ``b(s) = v(s)^2`` at each grid point; the
tangential acceleration limit (and, inside a segment of constant curvature,
the angular acceleration ``|kappa a| <= alpha_max``) bounds ``db/ds = 2a`` on
each interval. The jerk limit couples neighbouring intervals and needs the NLP.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .._validate import nonnegative, positive
from ..errors import ParameterError, fmt

__all__ = ["ProfileLimits", "CAP_NAMES"]

#: Names of the speed caps, in the order they are reported.
CAP_NAMES = ("v_max", "omega_max", "headroom_18c", "a_lat", "wheel")


@dataclass(frozen=True)
class ProfileLimits:
    """Limits of a velocity profile.

    Parameters
    ----------
    v_max : float
        Forward speed limit [m/s] (14).
    omega_max : float
        Turn-rate limit [rad/s] (14).
    k_y : float
        The controller's gain ``k_y``; (18c) then caps ``(|kappa| + k_y) v <= omega_max - m_theta``.
    m_x : float
        Headroom left for ``k_x`` in (18b): ``v <= v_max - m_x`` [m/s].
    m_theta : float
        Headroom left for ``k_theta`` in (18c) [rad/s].
    a_max : float or None
        Tangential acceleration limit [m/s^2]; ``None`` is unlimited.
    a_lat : float or None
        Lateral acceleration limit ``|kappa| v^2`` [m/s^2].
    axle : float or None
        Axle width ``W`` [m] for the wheel-speed limit.
    v_wheel : float or None
        Wheel rim speed limit [m/s]: ``|v +- (W/2) kappa v| <= v_wheel``.
    alpha_max : float or None
        Angular acceleration limit ``|kappa' v^2 + kappa a|`` [rad/s^2], enforced
        inside segments (``kappa' = 0`` on lines and arcs); the jumps of ``omega``
        at knots are allowed by Theorem 1 case 1 and are not limited.
    jerk_max : float or None
        Tangential jerk limit [m/s^3] (needs the CasADi solver).
    v_start, v_end : float
        Boundary speeds [m/s] (rest to rest by default).
    v_min : float
        Smallest admissible cap [m/s]: a point whose cap falls below it is infeasible.
    """

    v_max: float
    omega_max: float
    k_y: float = 0.0
    m_x: float = 0.0
    m_theta: float = 0.0
    a_max: float | None = None
    a_lat: float | None = None
    axle: float | None = None
    v_wheel: float | None = None
    alpha_max: float | None = None
    jerk_max: float | None = None
    v_start: float = 0.0
    v_end: float = 0.0
    v_min: float = 0.0

    def __post_init__(self):
        positive("v_max", self.v_max)
        positive("omega_max", self.omega_max)
        for name in ("k_y", "m_x", "m_theta", "v_start", "v_end", "v_min"):
            nonnegative(name, getattr(self, name))
        for name in ("a_max", "a_lat", "axle", "v_wheel", "alpha_max", "jerk_max"):
            val = getattr(self, name)
            if val is not None:
                positive(name, val)
        if self.m_x >= self.v_max:
            raise ParameterError(f"m_x: must be < v_max = {fmt(self.v_max)}, got {fmt(self.m_x)}")
        if self.m_theta >= self.omega_max:
            raise ParameterError(f"m_theta: must be < omega_max = {fmt(self.omega_max)}, got {fmt(self.m_theta)}")
        if (self.axle is None) != (self.v_wheel is None):
            missing = "v_wheel" if self.v_wheel is None else "axle"
            raise ParameterError(f"{missing}: the wheel-speed limit needs both axle and v_wheel, got {missing}=None")

    def speed_caps(self, kappa: np.ndarray) -> np.ndarray:
        """Speed caps at curvatures ``kappa``, one row per cap in :data:`CAP_NAMES`.

        Parameters
        ----------
        kappa : ndarray, shape (N,)
            Curvature [1/m] (at knots, the larger magnitude of the two sides).

        Returns
        -------
        ndarray, shape (5, N)
            Caps on ``v`` [m/s]; ``inf`` where a limit is absent.
        """
        k = np.abs(np.asarray(kappa, dtype=float))
        inf = np.full_like(k, np.inf)
        # A cap of +inf (no cap) may come from 1/0 or from overflow with a tiny k_y: both are right.
        with np.errstate(divide="ignore", over="ignore"):
            c_v = np.full_like(k, self.v_max - self.m_x)
            c_w = np.where(k > 0, self.omega_max / k, np.inf)
            c_h = (self.omega_max - self.m_theta) / (k + self.k_y) if self.k_y > 0 else (
                np.where(k > 0, (self.omega_max - self.m_theta) / k, np.inf))
            c_l = inf if self.a_lat is None else np.where(k > 0, np.sqrt(self.a_lat / np.where(k > 0, k, 1.0)), np.inf)
            c_wh = inf if self.axle is None else self.v_wheel / (1.0 + 0.5 * self.axle * k)
        return np.vstack([c_v, c_w, c_h, c_l, c_wh])

    def accel_caps(self, kappa_interval: np.ndarray) -> np.ndarray:
        """Caps on ``|a|`` per interval [m/s^2] (tangential, and ``alpha_max / |kappa|``)."""
        k = np.abs(np.asarray(kappa_interval, dtype=float))
        cap = np.full_like(k, np.inf if self.a_max is None else self.a_max)
        if self.alpha_max is not None:
            with np.errstate(divide="ignore"):
                cap = np.minimum(cap, np.where(k > 0, self.alpha_max / np.where(k > 0, k, 1.0), np.inf))
        return cap

    def to_dict(self) -> dict:
        """Plain data, ``None`` for absent limits."""
        return {k: (None if v is None else float(v)) for k, v in asdict(self).items()}

    def __str__(self) -> str:
        parts = [f"{k}={v:g}" for k, v in asdict(self).items() if v is not None and not (k.startswith(("m_", "v_s", "v_e", "v_min", "k_y")) and v == 0)]
        return ", ".join(parts)

