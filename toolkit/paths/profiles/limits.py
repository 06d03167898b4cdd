"""Limits on a velocity profile v(s) along a path, and the speed caps they imply.

Every limit on speed alone caps ``b(s) = v(s)^2`` at each grid point; the
tangential acceleration limit bounds ``db/ds = 2a`` on each interval. The
angular acceleration along the path is ``domega/dt = kappa' v^2 + kappa a``:
on lines and arcs (``kappa' = 0``) it is the interval cap ``|a| <= alpha_max / |kappa|``;
on clothoids it couples ``a`` and ``b``, which the NLP imposes exactly and the
sweep conservatively (half of ``alpha_max`` for each term). The jerk limit
couples neighbouring intervals and needs the NLP. Turns on the spot take
their ``omega_ref(t)`` ramp from ``omega_turn`` (default ``omega_max - m_theta``,
(18c) at ``v_ref = 0``) and ``alpha_max``.

*Defaults*, one place for the API, ``cftc profile`` and a scenario's profiles: :data:`PROFILE_DEFAULTS`
(``m_x = 0.05 v_max``, so ``v_ref <= 0.95 v_max`` keeps ``k_x >= 0.05 v_max > 0`` in (18b);
``m_theta = 0.25 omega_max``, so a turn on the spot peaks at ``0.75 omega_max`` and keeps
``k_theta >= 0.25 omega_max > 0`` in (18c); ``alpha_max = 2 rad/s^2``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from toolkit._validate import nonnegative, positive
from toolkit.errors import ParameterError, fmt

__all__ = ["ProfileLimits", "ProfileDefaults", "PROFILE_DEFAULTS", "CAP_NAMES"]

#: Names of the speed caps, in the order they are reported.
CAP_NAMES = ("v_max", "omega_max", "headroom_18c", "a_lat", "wheel", "alpha_dkappa")


@dataclass(frozen=True)
class ProfileDefaults:
    """The defaults of every profile front end: :class:`ProfileLimits`, ``cftc profile``, scenario profiles.

    Attributes
    ----------
    m_x_fraction : float
        ``m_x = m_x_fraction v_max``: the profile keeps ``v_ref <= (1 - m_x_fraction) v_max`` strictly
        below ``v_max``, so ``k_x = v_max - |v_ref| >= m_x > 0`` in (18b).
    m_theta_fraction : float
        ``m_theta = m_theta_fraction omega_max``: a turn on the spot peaks at ``omega_turn = omega_max -
        m_theta`` and keeps ``k_theta >= m_theta > 0`` in (18c); on paths ``(|kappa| + k_y) v <= omega_max -
        m_theta``. With (32), 1.5 rad/s turns: T* = 0.86 s for the sampled loop (1 s at rest).
    alpha_max : float
        Angular acceleration limit [rad/s^2]: finite, so that ``omega_ref`` ramps continuously into and out
        of a turn on the spot (Theorem 1's case 2 needs ``omega_ref`` uniformly continuous).
    """

    m_x_fraction: float = 0.05
    m_theta_fraction: float = 0.25
    alpha_max: float = 2.0

    def m_x(self, v_max: float) -> float:
        """Default ``m_x`` [m/s] for a speed limit ``v_max`` [m/s]."""
        return float(f"{self.m_x_fraction * float(v_max):.15g}")  # 0.005, not 0.005000000000000001

    def m_theta(self, omega_max: float) -> float:
        """Default ``m_theta`` [rad/s] for a turn-rate limit ``omega_max`` [rad/s]."""
        return float(f"{self.m_theta_fraction * float(omega_max):.15g}")

    def describe(self) -> str:
        """One line for ``--help`` and ``cftc schema``."""
        return (
            f"m_x = {self.m_x_fraction:g} v_max (v_ref < v_max, k_x > 0), m_theta = {self.m_theta_fraction:g} "
            f"omega_max (turns on the spot at {1 - self.m_theta_fraction:g} omega_max, k_theta > 0), "
            f"alpha_max = {self.alpha_max:g} rad/s^2"
        )

    def to_dict(self) -> dict:
        return asdict(self)


#: The one set of profile defaults.
PROFILE_DEFAULTS = ProfileDefaults()

#: Default angular acceleration limit [rad/s^2] (``PROFILE_DEFAULTS.alpha_max``).
ALPHA_MAX_DEFAULT = PROFILE_DEFAULTS.alpha_max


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
    m_x : float or None
        Headroom left for ``k_x`` in (18b): ``v <= v_max - m_x`` [m/s]; ``None``: ``PROFILE_DEFAULTS.m_x(v_max)``
        (0.05 v_max). 0 lets the profile reach ``v_max``, where ``k_x = 0``.
    m_theta : float or None
        Headroom left for ``k_theta`` in (18c) [rad/s]; ``None``: ``PROFILE_DEFAULTS.m_theta(omega_max)``
        (0.25 omega_max).
    a_max : float or None
        Tangential acceleration limit [m/s^2]; ``None`` is unlimited.
    a_lat : float or None
        Lateral acceleration limit ``|kappa| v^2`` [m/s^2].
    axle : float or None
        Axle width ``W`` [m] for the wheel-speed limit.
    v_wheel : float or None
        Wheel rim speed limit [m/s]: ``|v +- (W/2) kappa v| <= v_wheel``.
    alpha_max : float
        Angular acceleration limit [rad/s^2], default ``PROFILE_DEFAULTS.alpha_max`` (2):
        ``|kappa' v^2 + kappa a|`` inside segments (``kappa' = 0`` on lines and
        arcs), and the ramps of a turn on the spot. The jumps of ``omega`` at
        line/arc knots are allowed by Theorem 1 case 1 and are not limited.
    omega_turn : float or None
        Peak ``|omega_ref|`` of a turn on the spot [rad/s]; ``None``: ``omega_max - m_theta``,
        the largest (18c) allows at ``v_ref = 0`` with ``m_theta`` left for ``k_theta``.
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
    m_x: float | None = None
    m_theta: float | None = None
    a_max: float | None = None
    a_lat: float | None = None
    axle: float | None = None
    v_wheel: float | None = None
    alpha_max: float | None = ALPHA_MAX_DEFAULT
    omega_turn: float | None = None
    jerk_max: float | None = None
    v_start: float = 0.0
    v_end: float = 0.0
    v_min: float = 0.0

    def __post_init__(self):
        positive("v_max", self.v_max)
        positive("omega_max", self.omega_max)
        if self.m_x is None:
            object.__setattr__(self, "m_x", PROFILE_DEFAULTS.m_x(self.v_max))
        if self.m_theta is None:
            object.__setattr__(self, "m_theta", PROFILE_DEFAULTS.m_theta(self.omega_max))
        for name in ("k_y", "m_x", "m_theta", "v_start", "v_end", "v_min"):
            nonnegative(name, getattr(self, name))
        for name in ("a_max", "a_lat", "axle", "v_wheel", "alpha_max", "omega_turn", "jerk_max"):
            val = getattr(self, name)
            if val is not None:
                positive(name, val)
        if self.m_x >= self.v_max:
            raise ParameterError(f"m_x: must be < v_max = {fmt(self.v_max)}, got {fmt(self.m_x)}")
        if self.m_theta >= self.omega_max:
            raise ParameterError(f"m_theta: must be < omega_max = {fmt(self.omega_max)}, got {fmt(self.m_theta)}")
        if self.omega_turn is not None and self.omega_turn > self.omega_max - self.m_theta:
            raise ParameterError(
                f"omega_turn: must be <= omega_max - m_theta = {fmt(self.omega_max - self.m_theta)} "
                f"((18c) at v_ref = 0), got {fmt(self.omega_turn)}"
            )
        if (self.axle is None) != (self.v_wheel is None):
            missing = "v_wheel" if self.v_wheel is None else "axle"
            raise ParameterError(f"{missing}: the wheel-speed limit needs both axle and v_wheel, got {missing}=None")

    @property
    def turn_rate(self) -> float:
        """Peak ``|omega_ref|`` of a turn on the spot [rad/s]."""
        return self.omega_max - self.m_theta if self.omega_turn is None else self.omega_turn

    @property
    def turn_accel(self) -> float:
        """Angular acceleration of a turn's ramps [rad/s^2]."""
        return ALPHA_MAX_DEFAULT if self.alpha_max is None else self.alpha_max

    def speed_caps(self, kappa: np.ndarray, dkappa: np.ndarray | None = None) -> np.ndarray:
        """Speed caps at curvatures ``kappa``, one row per cap in :data:`CAP_NAMES`.

        Parameters
        ----------
        kappa : ndarray, shape (N,)
            Curvature [1/m] (at knots, the larger magnitude of the two sides).
        dkappa : ndarray, shape (N,), optional
            ``|dkappa/ds|`` [1/m^2]; with ``alpha_max`` the sweep's conservative cap
            ``|kappa'| v^2 <= alpha_max / 2`` (the other half is left for ``kappa a``).

        Returns
        -------
        ndarray, shape (6, N)
            Caps on ``v`` [m/s]; ``inf`` where a limit is absent.
        """
        k = np.abs(np.asarray(kappa, dtype=float))
        inf = np.full_like(k, np.inf)
        # A cap of +inf (no cap) may come from 1/0 or from overflow with a tiny k_y: both are right.
        with np.errstate(divide="ignore", over="ignore"):
            c_v = np.full_like(k, self.v_max - self.m_x)
            c_w = np.where(k > 0, self.omega_max / k, np.inf)
            c_h = (
                (self.omega_max - self.m_theta) / (k + self.k_y)
                if self.k_y > 0
                else (np.where(k > 0, (self.omega_max - self.m_theta) / k, np.inf))
            )
            c_l = inf if self.a_lat is None else np.where(k > 0, np.sqrt(self.a_lat / np.where(k > 0, k, 1.0)), np.inf)
            c_wh = inf if self.axle is None else self.v_wheel / (1.0 + 0.5 * self.axle * k)
            if dkappa is None or self.alpha_max is None:
                c_dk = inf
            else:
                dk = np.abs(np.asarray(dkappa, dtype=float))
                c_dk = np.where(dk > 0, np.sqrt(0.5 * self.alpha_max / np.where(dk > 0, dk, 1.0)), np.inf)
        return np.vstack([c_v, c_w, c_h, c_l, c_wh, np.broadcast_to(c_dk, k.shape)])

    def accel_caps(self, kappa_interval: np.ndarray, dkappa_b=None) -> np.ndarray:
        """Caps on ``|a|`` per interval [m/s^2]: tangential, and ``(alpha_max - |kappa'| b) / |kappa|``.

        Parameters
        ----------
        kappa_interval : ndarray, shape (N - 1,)
            Largest ``|kappa|`` on each interval [1/m].
        dkappa_b : ndarray, shape (N - 1,), optional
            Largest ``|kappa'| v^2`` on each interval [rad/s^2] (0 on lines and arcs).
        """
        k = np.abs(np.asarray(kappa_interval, dtype=float))
        cap = np.full_like(k, np.inf if self.a_max is None else self.a_max)
        if self.alpha_max is not None:
            room = self.alpha_max - (0.0 if dkappa_b is None else np.asarray(dkappa_b, dtype=float))
            with np.errstate(divide="ignore", invalid="ignore"):
                cap = np.minimum(cap, np.where(k > 0, np.maximum(room, 0.0) / np.where(k > 0, k, 1.0), np.inf))
        return cap

    def to_dict(self) -> dict:
        """Plain data, ``None`` for absent limits."""
        return {k: (None if v is None else float(v)) for k, v in asdict(self).items()}

    def __str__(self) -> str:
        parts = [
            f"{k}={v:g}"
            for k, v in asdict(self).items()
            if v is not None and not (k.startswith(("m_", "v_s", "v_e", "v_min", "k_y")) and v == 0)
        ]
        return ", ".join(parts)
