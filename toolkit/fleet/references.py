"""References of a fleet: each robot's path and desired profile, evaluated for all robots at once.

Robot i follows its path with arc length ``s_i``; its reference speed is
``v_ref,i = v_des,i(s_i) * P_i`` where ``P_i`` is the coordination penalty
(31). The reference is parameterised by the profile's own clock ``tau_i``,
advanced at rate ``P_i``: ``ds/dt = v_prof(tau) dtau/dt = v_des(s) P``. This is
exactly the paper's reference and avoids the rest-start singularity of
``ds/dt = v_des(s)`` with ``v_des(0) = 0``. The reference pose is
``path(s_i)`` (heading plus the profile's offset ``psi`` during a turn on the
spot) and the desired turn rate is ``omega_des = kappa(s_i) v_des + omega_spin``:
``kappa v_des`` on lines, arcs and clothoids, the turn's ramp on a turn (where
``v_des = 0``). The loop applies the penalty to both: ``v_ref = v_des P``,
``omega_ref = omega_des P``.

All robots' profiles and paths are packed into concatenated arrays so that one
``searchsorted`` serves the whole fleet: no Python loop over robots. The pose
on a segment is :func:`toolkit.paths.segments.affine_curvature_pose`, the toolkit's one
closed form (the unicycle's exact ZOH step on lines and arcs).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from toolkit.paths import segments as _segments
from toolkit.paths.chain import Path
from toolkit.paths.profiles import Profile
from toolkit.paths.segments import affine_curvature_pose

# From this many robots the row cache of FleetReferences._rows is kept (it pays from one robot on:
# two comparisons and a count against a search, a minimum and a gather of the table).
_CACHE_ROWS_FROM = 1

try:  # the clip ufunc itself: the values of np.clip without its Python dispatch (two wrappers per call)
    from numpy._core.umath import clip as _clip
except ImportError:  # pragma: no cover - other NumPy layouts
    _clip = np.clip

__all__ = ["RobotReference", "FleetReferences"]

# Rows of a (K, n) query evaluated at once by pose_and_curvature and state_at (bounds their temporaries).
_ROWS_AT_ONCE = 256


def _by_rows(f, q, outputs: int, rows: int):
    """``f(q)`` for a (K, n) query, ``rows`` rows at a time: ``outputs`` arrays of shape (K, n)."""
    out = [np.empty(q.shape) for _ in range(outputs)]
    for a in range(0, q.shape[0], rows):
        for o, part in zip(out, f(q[a : a + rows])):
            o[a : a + rows] = part
    return tuple(out)


@dataclass(frozen=True)
class RobotReference:
    """One robot's desired reference.

    Parameters
    ----------
    name : str
    path : Path
    profile : Profile
        ``v_des(s)`` along ``path`` (and the turns' ``omega`` ramps).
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
        tau = t - self.start_time
        s, v, _ = self.profile.at_time(tau)
        psi, w_spin = self.profile.turn_at(tau)
        before = t < self.start_time
        v = np.where(before, 0.0, v)
        kappa = self.path.curvature(s)
        x, y, th = self.path.pose(s)
        return s, v, np.where(before, 0.0, kappa * v + w_spin), x, y, th + psi


def _pack(blocks: Sequence[np.ndarray]):
    """Concatenate non-decreasing blocks into one non-decreasing key array with block offsets."""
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
        # Turns on the spot: heading offset, rate and angular acceleration per grid point (zeros elsewhere).
        self.has_turns = any(p.has_turns for p in prof)
        spins = [p.spin_tables() for p in prof]
        self._p_spin = np.vstack(
            [
                np.concatenate([sp[0] for sp in spins]),
                np.concatenate([sp[1] for sp in spins]),
                np.concatenate([np.append(sp[2], 0.0) for sp in spins]),
            ]
        )
        self._pt_hi = self._pt_start + self._pt_len - 2
        self.duration = np.array([p.traversal_time for p in prof])
        self.length = np.array([r.path.length for r in self.robots])
        # Paths, keyed by arc length: one row per segment (plus the end knot, padded with the last segment).
        paths = [r.path for r in self.robots]
        self._k_keys, self._k_start, self._k_len, self._k_shift, _ = _pack([p.knots for p in paths])

        def per_knot(a):
            return np.concatenate([np.append(a(p.table), a(p.table)[-1]) for p in paths])

        self._k_tab = np.vstack(
            [
                np.concatenate([p.knots for p in paths]),
                per_knot(lambda tb: tb.x0),
                per_knot(lambda tb: tb.y0),
                per_knot(lambda tb: tb.th0),
                per_knot(lambda tb: tb.kappa0),
                per_knot(lambda tb: tb.kappa1),
            ]
        )
        self._k_hi = self._k_start + self._k_len - 2
        # No clothoid anywhere: affine_curvature_pose is the ZOH step for every row, called directly.
        self._clothoids = bool(np.any(self._k_tab[5] != 0))
        self._row_cache = [None, None]  # (rows, lower keys, upper keys, table[:, rows]): profiles, paths
        self._desired_cache = None  # (key of the instants, the arrays) of the last desired()

    # ------------------------------------------------------------ profiles
    def _profile_rows(self, tau):
        # Clipped on both sides: a clock below 0 would otherwise land in the previous robot's packed block.
        tau = _clip(tau, 0.0, self.duration)
        return (tau,) + self._rows(0, self._pt_keys, tau + self._pt_shift, self._pt_hi, self._p_tab)

    def _rows(self, which, keys, q, hi, tab):
        """``i = min(searchsorted(keys, q, 'right') - 1, hi)``, the packed row of every query, and ``tab[:, i]``.

        The loop asks at clocks that move by at most one sample, so the rows rarely change: the last
        answer is kept with the bounds it is valid for (``keys[i] <= q < keys[i + 1]``, or only
        ``keys[hi] <= q`` for a row clipped to ``hi``), which accept exactly the queries the search maps
        to the same rows. Only the robots whose query left its bounds are searched again, and only their
        columns of the gathered table are replaced. The gathered table is read-only (shared between calls).
        """
        c = self._row_cache[which]
        if c is not None and c[0].shape == q.shape:
            i, lo, up, g = c
            ok = lo <= q
            ok &= q < up
            good = np.count_nonzero(ok)
            if good == ok.size:
                return i, g
            if 4 * good >= 3 * ok.size:  # a few robots moved on: search and gather those only
                bad = np.flatnonzero(~ok)
                hb = hi[bad]
                ib = np.minimum(keys.searchsorted(q[bad], side="right") - 1, hb)
                if ib.min() >= 0:
                    i = i.copy()
                    i[bad] = ib
                    lo, up = lo.copy(), up.copy()  # new arrays: a reader of the old entry sees it whole
                    lo[bad] = keys[ib]
                    ub = keys[ib + 1]
                    ub[ib == hb] = np.inf
                    up[bad] = ub
                    g = g.copy()
                    g[:, bad] = tab[:, ib]
                    g.flags.writeable = False
                    self._row_cache[which] = (i, lo, up, g)
                    return i, g
        i = np.minimum(keys.searchsorted(q, side="right") - 1, hi)
        g = tab[:, i]
        if q.ndim == 1 and q.size >= _CACHE_ROWS_FROM and i.min() >= 0:
            up = keys[i + 1]
            up[i == hi] = np.inf
            g.flags.writeable = False
            self._row_cache[which] = (i, keys[i], up, g)
        return i, g

    def profile_at(self, tau):
        """Arc length, profile speed and acceleration of every robot at its clock ``tau``, shape (n,)."""
        tau, i, rows = self._profile_rows(tau)
        t0, s0, v0, a, s1 = rows
        dt = tau - t0
        # Past the end tau is clipped to the duration: dt reaches the last interval's end,
        # so s and v land on the end values without a separate branch.
        return np.minimum(s0 + (v0 + 0.5 * a * dt) * dt, s1), v0 + a * dt, a

    def state_at(self, tau):
        """The reference of every robot at its clock ``tau``, before any penalty (the penalty slows the clock).

        Parameters
        ----------
        tau : ndarray, shape (n,)
            Profile clocks [s] (clipped to each profile's duration).

        Returns
        -------
        tuple of ndarray, shape (n,)
            ``(s, x_ref, y_ref, theta_ref, v_des, omega_des)``: arc length [m], reference
            pose (2) [m, m, rad], desired speed [m/s] and turn rate [rad/s]. On lines, arcs
            and clothoids ``omega_des = kappa(s) v_des``; on a turn on the spot ``v_des = 0``
            and ``omega_des`` is the turn's ramp, ``theta_ref`` the path heading plus the
            turn's offset ``psi``. Exact: ``d(theta_ref)/dtau = omega_des`` and
            ``d(x_ref, y_ref)/dtau = v_des (cos, sin)(theta_ref)``.
        """
        tau = np.asarray(tau)
        if tau.ndim == 2 and tau.size > _ROWS_AT_ONCE * self.n and tau.shape[0] > 1:
            return _by_rows(self.state_at, tau, 6, max(1, _ROWS_AT_ONCE))  # elementwise, as above
        tau, i, rows = self._profile_rows(tau)
        t0, s0, v0, a, s1 = rows
        dt = tau - t0
        s = np.minimum(s0 + (v0 + 0.5 * a * dt) * dt, s1)
        v = v0 + a * dt
        x, y, th, kappa = self.pose_and_curvature(_clip(s, 0.0, self.length))
        if self.has_turns:
            psi0, w0, alpha = self._p_spin[:, i]
            th = th + psi0 + (w0 + 0.5 * alpha * dt) * dt
            w = kappa * v + w0 + alpha * dt
        else:
            w = kappa * v
        return s, x, y, th, v, w

    # ------------------------------------------------------------ paths
    def pose(self, s):
        """Path pose ``(x, y, theta)`` at arc lengths ``s`` of shape (n,) or (K, n), clipped to the paths.

        During a turn on the spot the reference heading adds the profile's offset: use :meth:`state_at`.
        """
        return self.pose_and_curvature(_clip(s, 0.0, self.length))[:3]

    def curvature(self, s):
        """Curvature of every robot's path at ``s`` [1/m] (right-continuous)."""
        return self.pose_and_curvature(_clip(s, 0.0, self.length))[3]

    def pose_and_curvature(self, s):
        """``(x, y, theta, kappa)`` in one segment lookup; ``s`` of shape (n,) or (K, n), within [0, length]."""
        s = np.asarray(s)
        if s.ndim == 2 and s.size > _ROWS_AT_ONCE * self.n and s.shape[0] > 1:
            # elementwise: blocks of rows give the same values with a bounded set of temporaries
            return _by_rows(self.pose_and_curvature, s, 4, max(1, _ROWS_AT_ONCE))
        _, rows = self._rows(1, self._k_keys, s + self._k_shift, self._k_hi, self._k_tab)
        k0, x0, y0, th0, kappa0, kappa1 = rows
        ds = s - k0
        if self._clothoids:
            x, y, th = affine_curvature_pose(x0, y0, th0, kappa0, kappa1, ds)
        else:
            x, y, th = _segments.zoh_step(x0, y0, th0, 1.0, kappa0, ds)  # what affine_curvature_pose calls
        return x, y, th, kappa0 + kappa1 * ds

    def start_poses(self):
        """Start pose of every reference, shape (n,) each (before a first turn on the spot)."""
        _, x, y, th, _, _ = self.state_at(np.zeros(self.n))
        return x, y, th

    def desired(self, t):
        """Uncoordinated references at times ``t`` of shape (K,): arrays of shape (K, n), read-only.

        Returns ``(s, v_ref, omega_ref, x, y, theta)``. The last answer is kept: the pre-run check and the
        sample-time bound ask for the same instants.
        """
        t = np.asarray(t, dtype=float)
        key = (t.shape, t.tobytes())
        if self._desired_cache is not None and self._desired_cache[0] == key:
            return self._desired_cache[1]
        cols = [r.desired_at(t) for r in self.robots]
        out = tuple(np.stack([c[k] for c in cols], axis=1) for k in range(6))
        for a in out:
            a.flags.writeable = False
        self._desired_cache = (key, out)
        return out
