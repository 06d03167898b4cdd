"""References of a fleet: each robot's path and desired profile, evaluated for all robots at once.

Robot i follows its path with arc length ``s_i``; its reference speed is
``v_ref,i = v_des,i(s_i) * P_i`` where ``P_i`` is the coordination penalty
(31). The reference is parameterised by the profile's own clock ``tau_i``,
advanced at rate ``P_i``: ``ds/dt = v_prof(tau) dtau/dt = v_des(s) P``. This is
exactly the paper's reference and avoids the rest-start singularity of
``ds/dt = v_des(s)`` with ``v_des(0) = 0``. The reference pose is
``path(s_i)`` and ``omega_ref = kappa(s_i) v_ref``.

All robots' profiles and paths are packed into concatenated arrays so that one
``searchsorted`` serves the whole fleet: no Python loop over robots.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .ops import NUMPY
from .paths import Path
from .profiles import Profile

__all__ = ["RobotReference", "FleetReferences"]


@dataclass(frozen=True)
class RobotReference:
    """One robot's desired reference.

    Attributes
    ----------
    name : str
    path : Path
    profile : Profile
        ``v_des(s)`` along ``path``.
    start_time : float
        Time [s] at which the reference starts moving.
    """

    name: str
    path: Path
    profile: Profile
    start_time: float = 0.0

    def desired_at(self, t):
        """The uncoordinated reference at times ``t`` (exact): ``(s, v_ref, omega_ref, x, y, theta)``."""
        t = np.asarray(t, dtype=float)
        s, v, _ = self.profile.at_time(t - self.start_time)
        v = np.where(t < self.start_time, 0.0, v)
        kappa = self.path.curvature(s)
        x, y, th = self.path.pose(s)
        return s, v, kappa * v, x, y, th


def _pack(blocks: Sequence[np.ndarray]):
    """Concatenate strictly increasing blocks into one increasing key array with block offsets."""
    lengths = np.array([len(b) for b in blocks])
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    span = max(float(np.max([b[-1] - b[0] for b in blocks])), 1.0)
    shift = np.arange(len(blocks)) * (2.0 * span + 1.0)
    keys = np.concatenate([b - b[0] + sh for b, sh in zip(blocks, shift)])
    base = np.array([b[0] for b in blocks])
    return keys, starts, lengths, shift, base


class FleetReferences:
    """The references of ``n`` robots, packed for vectorised evaluation.

    Parameters
    ----------
    robots : sequence of RobotReference
    """

    def __init__(self, robots: Sequence[RobotReference]):
        self.robots = tuple(robots)
        self.n = len(self.robots)
        self.names = tuple(r.name for r in self.robots)
        self.start_time = np.array([r.start_time for r in self.robots], dtype=float)
        # Profiles, keyed by their clock tau.
        prof = [r.profile for r in self.robots]
        self._pt_keys, self._pt_start, self._pt_len, self._pt_shift, _ = _pack([p.t for p in prof])
        self._p_t = np.concatenate([p.t for p in prof])
        self._p_s = np.concatenate([p.s for p in prof])
        self._p_v = np.concatenate([p.v for p in prof])
        self._p_a = np.concatenate([np.append(p.a, 0.0) for p in prof])
        # One row per grid point (t, s, v, a, s_next): one gather serves a lookup.
        s_next = np.concatenate([np.append(p.s[1:], p.s[-1]) for p in prof])
        # Column-major (5, M): a gather along axis 1 yields contiguous rows for the arithmetic that follows.
        self._p_tab = np.vstack([self._p_t, self._p_s, self._p_v, self._p_a, s_next])
        self._pt_hi = self._pt_start + self._pt_len - 2
        self.duration = np.array([p.traversal_time for p in prof])
        self.length = np.array([r.path.length for r in self.robots])
        # Paths, keyed by arc length.
        paths = [r.path for r in self.robots]
        self._k_keys, self._k_start, self._k_len, self._k_shift, _ = _pack([p.knots for p in paths])
        # Per knot (padded with the last segment): start arc length, start pose, curvature.
        def per_knot(a):
            return np.concatenate([np.append(a(p), a(p)[-1]) for p in paths])

        self._k_tab = np.vstack([np.concatenate([p.knots for p in paths]), per_knot(lambda p: p._x0),
                                 per_knot(lambda p: p._y0), per_knot(lambda p: p._th0), per_knot(lambda p: p._kappa)])
        self._k_hi = self._k_start + self._k_len - 2

    # ------------------------------------------------------------ profiles
    def profile_at(self, tau):
        """Arc length, profile speed and acceleration of every robot at its clock ``tau``, shape (n,)."""
        tau = np.minimum(tau, self.duration)
        i = np.searchsorted(self._pt_keys, tau + self._pt_shift, side="right") - 1
        i = np.minimum(i, self._pt_hi)
        t0, s0, v0, a, s1 = self._p_tab[:, i]
        dt = tau - t0
        # Past the end tau is clipped to the duration: dt reaches the last interval's end,
        # so s and v land on the end values without a separate branch.
        return np.minimum(s0 + (v0 + 0.5 * a * dt) * dt, s1), v0 + a * dt, a

    def state_at(self, tau):
        """The reference of every robot at its clock ``tau`` before any penalty (INTERFACES item 4).

        Parameters
        ----------
        tau : ndarray, shape (n,)
            Reference clocks [s].

        Returns
        -------
        tuple of 6 ndarrays, shape (n,)
            ``(s, x_ref, y_ref, theta_ref, v_des, omega_des)``: arc length [m], reference pose (2)
            [m, m, rad], desired speed [m/s] and ``omega_des = kappa(s) v_des`` [rad/s] (lines and arcs).
            The loop uses ``v_ref = v_des P`` and ``omega_ref = omega_des P`` with the penalty P (31).
        """
        s, v_des, _ = self.profile_at(tau)
        x, y, th, kappa = self.pose_and_curvature(s)
        return s, x, y, th, v_des, kappa * v_des

    # ------------------------------------------------------------ paths
    def pose(self, s):
        """Reference pose ``(x, y, theta)`` at arc lengths ``s`` of shape (n,) or (K, n), clipped to the paths."""
        return self.pose_and_curvature(np.clip(s, 0.0, self.length))[:3]

    def curvature(self, s):
        """Curvature of every robot's path at ``s`` [1/m] (right-continuous)."""
        return self.pose_and_curvature(np.clip(s, 0.0, self.length))[3]

    def pose_and_curvature(self, s):
        """``(x, y, theta, kappa)`` in one segment lookup; ``s`` of shape (n,) or (K, n), within [0, length]."""
        i = np.minimum(np.searchsorted(self._k_keys, s + self._k_shift, side="right") - 1, self._k_hi)
        k0, x0, y0, th0, kappa = self._k_tab[:, i]
        ds = s - k0
        half = 0.5 * kappa * ds
        chord = ds * NUMPY.sinc(half)
        mid = th0 + half
        return x0 + chord * np.cos(mid), y0 + chord * np.sin(mid), th0 + kappa * ds, kappa

    def start_poses(self):
        """Start pose of every path, shape (n,) each."""
        return self.pose(np.zeros(self.n))

    def desired(self, t):
        """Uncoordinated references at times ``t`` of shape (K,): arrays of shape (K, n).

        Returns ``(s, v_ref, omega_ref, x, y, theta)``.
        """
        t = np.asarray(t, dtype=float)
        cols = [r.desired_at(t) for r in self.robots]
        return tuple(np.stack([c[k] for c in cols], axis=1) for k in range(6))
