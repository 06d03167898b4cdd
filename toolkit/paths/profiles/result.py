"""The :class:`Profile` result: a velocity profile on a grid, exact between grid points.

Between grid points the acceleration is constant, so ``b = v^2`` is linear in
``s`` and ``v`` is linear in time. The profile is therefore an exact function
of both ``s`` and time, and the references of the fleet read it as such.

A path with turns on the spot adds intervals of zero length (``s`` repeats) on
which ``v = 0`` and the heading turns with a constant angular acceleration
``alpha``: ``psi`` (the heading still to turn, negated: ``theta_ref = theta_path(s) + psi``)
is quadratic and ``omega`` linear in time there, so ``omega_ref`` is continuous
(piecewise linear) and the reference is exact in time as well.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from toolkit.paths.profiles.limits import ProfileLimits

__all__ = ["Profile"]


@dataclass(frozen=True)
class Profile:
    """A velocity profile ``v_des(s)`` with its timing and active constraints.

    Attributes
    ----------
    s : ndarray, shape (N,)
        Grid of arc lengths [m], including every knot.
    v : ndarray, shape (N,)
        Speed at the grid points [m/s].
    a : ndarray, shape (N - 1,)
        Constant tangential acceleration on each interval [m/s^2].
    t : ndarray, shape (N,)
        Time at which each grid point is reached [s].
    active : tuple of str, length N
        The constraint that binds at each grid point (``v_max``, ``omega_max``,
        ``headroom_18c``, ``a_lat``, ``wheel``, ``accel``, ``brake``, ``jerk``,
        ``start``, ``end`` or ``free``).
    limits : ProfileLimits
        The limits used.
    solver : str
        ``"sweep"`` or ``"casadi"``.
    status : str
        ``"optimal"`` or a solver message.
    stats : dict
        Solver timings and counts.
    psi : ndarray, shape (N,), optional
        Heading offset at the grid points [rad]: minus the part of a turn on the spot still to come (0 elsewhere).
    w : ndarray, shape (N,), optional
        Turn rate on the spot at the grid points [rad/s] (0 off turns).
    alpha : ndarray, shape (N - 1,), optional
        Constant angular acceleration of the turn on each interval [rad/s^2] (0 off turns).
    """

    s: np.ndarray
    v: np.ndarray
    a: np.ndarray
    t: np.ndarray
    active: tuple
    limits: ProfileLimits
    solver: str
    status: str = "optimal"
    stats: dict = field(default_factory=dict)
    psi: np.ndarray | None = None
    w: np.ndarray | None = None
    alpha: np.ndarray | None = None

    @property
    def has_turns(self) -> bool:
        """Whether the profile turns on the spot."""
        return self.w is not None

    def spin_tables(self):
        """``(psi, w, alpha)`` arrays (zeros without turns)."""
        if self.w is None:
            n = len(self.s)
            return np.zeros(n), np.zeros(n), np.zeros(n - 1)
        return self.psi, self.w, self.alpha

    def turn_at(self, tau):
        """Heading offset ``psi`` [rad] and turn rate ``omega_spin`` [rad/s] at ``tau`` (0 off turns)."""
        tau = np.clip(np.asarray(tau, dtype=float), 0.0, self.t[-1])
        if self.w is None:
            return np.zeros_like(tau), np.zeros_like(tau)
        i = np.clip(np.searchsorted(self.t, tau, side="right") - 1, 0, len(self.a) - 1)
        dt = tau - self.t[i]
        return self.psi[i] + (self.w[i] + 0.5 * self.alpha[i] * dt) * dt, self.w[i] + self.alpha[i] * dt

    @property
    def traversal_time(self) -> float:
        """Time to traverse the path [s]."""
        return float(self.t[-1])

    @property
    def length(self) -> float:
        """Path length [m]."""
        return float(self.s[-1])

    def __repr__(self) -> str:
        return (
            f"Profile(traversal_time={self.traversal_time:.6g} s, length={self.length:.6g} m, "
            f"points={len(self.s)}, peak v={float(np.max(self.v)):.4g} m/s, solver={self.solver!r}, "
            f"status={self.status!r}, limits: {self.limits})"
        )

    def _repr_markdown_(self) -> str:
        counts: dict = {}
        for a in self.active:
            counts[a] = counts.get(a, 0) + 1
        return (
            f"**Profile** ({self.solver}, {self.status}): traversal time **{self.traversal_time:.6g} s** over "
            f"{self.length:.6g} m, {len(self.s)} grid points, peak speed {float(np.max(self.v)):.4g} m/s\n\n"
            f"limits: {self.limits}\n\nactive constraints: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
        )

    # ---------------------------------------------------------------- evaluation
    def __call__(self, s):
        """``v_des(s)`` [m/s], exact between grid points; clipped to the path."""
        s = np.clip(np.asarray(s, dtype=float), self.s[0], self.s[-1])
        i = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.a) - 1)
        b = self.v[i] ** 2 + 2.0 * self.a[i] * (s - self.s[i])
        return np.sqrt(np.maximum(b, 0.0))

    def acceleration(self, s):
        """Tangential acceleration at ``s`` [m/s^2] (right-continuous)."""
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.a) - 1)
        return self.a[i]

    def at_time(self, tau):
        """State of a point moving with the profile, ``tau`` seconds after it starts.

        Parameters
        ----------
        tau : array_like
            Time since the start [s]; clipped to ``[0, traversal_time]``.

        Returns
        -------
        tuple of ndarray
            ``(s, v, a)``: arc length [m], speed [m/s], acceleration [m/s^2].
        """
        tau = np.clip(np.asarray(tau, dtype=float), 0.0, self.t[-1])
        i = np.clip(np.searchsorted(self.t, tau, side="right") - 1, 0, len(self.a) - 1)
        dt = tau - self.t[i]
        a = self.a[i]
        v = self.v[i] + a * dt
        s = self.s[i] + self.v[i] * dt + 0.5 * a * dt * dt
        done = tau >= self.t[-1]
        return (
            np.where(done, self.s[-1], np.minimum(s, self.s[i + 1])),
            np.where(done, self.v[-1], v),
            np.where(done, 0.0, a),
        )

    def dense(self, per_interval: int = 8):
        """Dense resampling ``(s, v, a)`` with ``per_interval`` points inside each interval."""
        frac = np.linspace(0.0, 1.0, per_interval + 1)[:-1]
        s = (self.s[:-1, None] + frac[None, :] * np.diff(self.s)[:, None]).ravel()
        s = np.append(s, self.s[-1])
        return s, self(s), self.acceleration(s)

    def to_dict(self) -> dict:
        """Plain data for JSON: grid, speeds, times, accelerations, active constraints, limits."""
        return {
            "solver": self.solver,
            "status": self.status,
            "traversal_time": self.traversal_time,
            "length": self.length,
            "limits": self.limits.to_dict(),
            "s": self.s.tolist(),
            "v": self.v.tolist(),
            "t": self.t.tolist(),
            "a": self.a.tolist(),
            "active": list(self.active),
            **(
                {"psi": self.psi.tolist(), "omega_turn": self.w.tolist(), "alpha_turn": self.alpha.tolist()}
                if self.w is not None
                else {}
            ),
            "stats": {k: (float(v) if isinstance(v, (int, float, np.floating)) else v) for k, v in self.stats.items()},
        }


def interval_times(s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Times of the intervals under constant acceleration: ``2 ds / (v_i + v_{i+1})``."""
    ds = np.diff(s)
    den = v[:-1] + v[1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ds > 0, 2.0 * ds / den, 0.0)
