"""Time-stamped trajectories as references: ``(t, v, omega)`` held between samples, poses by the exact ZOH.

A planner hands over samples ``t_0 < t_1 < ... < t_K`` with either the inputs
``(v_k, omega_k)`` (and a start pose) or the poses ``(x_k, y_k, theta_k)``. The
reference holds ``(v_k, omega_k)`` on ``[t_k, t_{k+1})`` -- a zero-order hold --
so on each interval the reference pose moves exactly as the unicycle (1) does
under ZOH: an arc of length ``v_k dt`` and curvature ``omega_k / v_k``, a line
(``omega_k = 0``), a turn on the spot (``v_k = 0``) or a wait (both 0). The
pose is the integral of ``(v, omega)`` by :func:`toolkit.model.unicycle.zoh_step`,
so the reference satisfies (2) exactly, with no kinematic mismatch.

From poses, ``(v_k, omega_k)`` are the inverse of that step: ``omega_k = dtheta / dt``
and the chord ``(dx, dy)`` must point along ``theta_k + dtheta / 2`` (that is the
arc's chord). A chord with a lateral part beyond ``tol`` (a sideways step), a
backward one, a chord needing ``|v| > v_max`` or ``|omega| > omega_max`` (a jump),
or a turn of ``2 pi`` or more within one interval is refused, naming the row.

The reference is handed to the fleet as a :class:`~toolkit.paths.chain.Path` (one
segment per interval) and a :class:`~toolkit.paths.profiles.Profile` timing it
(``a = 0``; turns carry their constant rate), so it is checked against
Theorem 1's hypotheses like every other reference.

CSV format (header required, one sample per row, SI units, heading in radians)::

    t,x,y,theta          or          t,v,omega
    0.0,0.0,0.0,0.0                  0.0,0.05,0.0
    0.1,0.005,0.0,0.0                0.1,0.05,0.2
    ...                              ...

With ``t,v,omega`` the last row's inputs are not used (nothing follows them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path as _FsPath

import numpy as np

from toolkit.errors import FileFormatError, PathError, fmt
from toolkit.model.unicycle import zoh_inputs, zoh_step
from toolkit.paths.chain import Path
from toolkit.paths.profiles import Profile, ProfileLimits
from toolkit.paths.segments import Arc, Line, Turn

__all__ = ["Trajectory", "trajectory_from_velocities", "trajectory_from_poses", "load_trajectory_csv"]


@dataclass(frozen=True)
class Trajectory:
    """A time-stamped reference with inputs held between samples.

    Attributes
    ----------
    t : ndarray, shape (K + 1,)
        Sample times [s], strictly increasing.
    v, omega : ndarray, shape (K,)
        Inputs held on each interval [m/s, rad/s].
    x, y, theta : ndarray, shape (K + 1,)
        Reference poses at the samples, integrated exactly from ``(v, omega)`` [m, m, rad].
    pose_residual : float
        Largest distance between the given poses and the integrated ones [m] (0 from inputs).
    """

    t: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    pose_residual: float = 0.0

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def path(self) -> Path:
        """The geometry: one line, arc or turn per interval that moves or turns (waits add none)."""
        segs = []
        dt = np.diff(self.t)
        for v, w, h in zip(self.v, self.omega, dt):
            if v > 0:
                segs.append(Line(float(v * h)) if w == 0 else Arc(float(v / abs(w)), float(w * h)))
            elif w != 0:
                segs.append(Turn(float(w * h)))
        return Path((float(self.x[0]), float(self.y[0]), float(self.theta[0])), segs)

    def profile(self, path: Path | None = None) -> Profile:
        """The timing of :meth:`path`: ``v`` held (``a = 0``), turns at their constant rate."""
        path = self.path() if path is None else path
        dt = np.diff(self.t)
        # The arc lengths exactly as the path's knots sum them (so a sample lands on its knot, not one ulp off).
        it = iter(seg.length for seg in path.segments if seg.length > 0)
        step = np.array([next(it) if v > 0 else 0.0 for v in self.v])
        s = np.concatenate([[0.0], np.cumsum(step)])
        # Heading offset from the path's (right-continuous) heading: nonzero only before/inside turns on the spot.
        _, _, th_path = path.pose(s)
        psi = np.where(np.append(self.v, 0.0) > 0, 0.0, self.theta - th_path)
        w = np.append(np.where(self.v > 0, 0.0, self.omega), 0.0)
        v = np.append(self.v, 0.0)
        lim = ProfileLimits(
            v_max=max(float(np.max(self.v)), 1e-9) * (1 + 1e-12) + 1e-12,
            omega_max=max(float(np.max(np.abs(self.omega))), 1e-9) * 2 + 1.0,
            m_x=0.0,  # a record of the samples' own rates, not limits with headroom
            m_theta=0.0,
        )
        return Profile(
            s=s,
            v=v,
            a=np.zeros(len(dt)),
            t=self.t - self.t[0],
            active=("free",) * len(s),
            limits=lim,
            solver="trajectory",
            stats={"samples": int(len(self.t)), "pose_residual_m": self.pose_residual},
            psi=psi,
            w=w,
            alpha=np.zeros(len(dt)),
        )


def _times(t, where):
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or len(t) < 2:
        raise PathError(f"{where}t: needs at least 2 samples, got {fmt(t.tolist())}")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise PathError(f"{where}row {bad[0]}: t must be finite, got {fmt(t[bad[0]])}")
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise PathError(f"{where}row {k}: t must increase, got {t[k]:g} s after {t[k - 1]:g} s")
    return t


def _limits(v, omega, v_max, omega_max, where, what="", row=0):
    bad = np.flatnonzero(v < 0)
    if bad.size:
        k = int(bad[0])
        raise PathError(f"{where}row {k}: v must be >= 0 (forward references), got {v[k]:.6g} m/s{what}")
    if v_max is not None:
        bad = np.flatnonzero(v > v_max)
        if bad.size:
            k = int(bad[0])
            raise PathError(f"{where}row {k + row}: a jump: v = {v[k]:.6g} m/s exceeds v_max = {v_max:g} m/s{what}")
    if omega_max is not None:
        bad = np.flatnonzero(np.abs(omega) > omega_max)
        if bad.size:
            k = int(bad[0])
            raise PathError(
                f"{where}row {k + row}: a jump: |omega| = {abs(omega[k]):.6g} rad/s exceeds omega_max = "
                f"{omega_max:g} rad/s{what}"
            )


def _integrate(t, v, omega, start):
    x, y, th = np.empty(len(t)), np.empty(len(t)), np.empty(len(t))
    x[0], y[0], th[0] = start
    dt = np.diff(t)
    for k in range(len(dt)):  # sequential by nature: each step starts where the last one ended
        x[k + 1], y[k + 1], th[k + 1] = zoh_step(x[k], y[k], th[k], v[k], omega[k], dt[k])
    return x, y, th


def trajectory_from_velocities(t, v, omega, start, v_max=None, omega_max=None, where: str = "") -> Trajectory:
    """A trajectory from sampled inputs held between samples (the last sample's inputs are unused).

    Parameters
    ----------
    t : array_like, shape (K + 1,)
        Sample times [s].
    v, omega : array_like, shape (K + 1,) or (K,)
        Inputs [m/s, rad/s]; ``v >= 0``.
    start : sequence of 3 floats
        Pose at ``t_0`` [m, m, rad].
    v_max, omega_max : float, optional
        Input limits (14) [m/s, rad/s]; an input beyond them is refused.
    where : str
        Prefix of error messages (a file name).

    Returns
    -------
    Trajectory
        The inputs on the ``K`` intervals and the poses integrated from ``start`` by the exact ZOH step.

    Raises
    ------
    PathError
        Naming the row or field: times not increasing, a non-finite value, an input beyond the limits,
        a bad start pose, or ``v = 0`` throughout.
    """
    t = _times(t, where)
    K = len(t) - 1
    v, omega = np.asarray(v, dtype=float), np.asarray(omega, dtype=float)
    for name, arr in (("v", v), ("omega", omega)):
        if arr.shape not in ((K + 1,), (K,)):
            raise PathError(f"{where}{name}: must have {K + 1} samples like t, got {arr.shape[0] if arr.ndim else 1}")
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise PathError(f"{where}row {bad[0]}: {name} must be finite, got {fmt(arr[bad[0]])}")
    v, omega = v[:K], omega[:K]
    _limits(v, omega, v_max, omega_max, where)
    start = tuple(float(a) for a in start)
    if len(start) != 3 or not all(math.isfinite(a) for a in start):
        raise PathError(f"{where}start: must be [x, y, theta] finite, got {fmt(list(start))}")
    if not np.any(v > 0):
        raise PathError(f"{where}v: the trajectory never moves (v = 0 throughout)")
    x, y, th = _integrate(t, v, omega, start)
    return Trajectory(t=t, v=v, omega=omega, x=x, y=y, theta=th)


def trajectory_from_poses(t, x, y, theta, tol: float = 1e-6, v_max=None, omega_max=None, where: str = "") -> Trajectory:
    """A trajectory through sampled poses, each interval the exact ZOH arc between them.

    Parameters
    ----------
    t : array_like, shape (K + 1,)
        Sample times [s].
    x, y, theta : array_like, shape (K + 1,)
        Poses [m, m, rad] (theta may wrap: steps are taken modulo 2 pi into (-pi, pi]).
    tol : float
        Largest lateral offset [m] of a chord from the arc's chord heading ``theta_k + dtheta / 2``.
    v_max, omega_max : float, optional
        Input limits (14) [m/s, rad/s].
    where : str
        Prefix of error messages (a file name).

    Returns
    -------
    Trajectory
        The inverse ZOH inputs of each interval and the poses re-integrated from them; ``pose_residual``
        [m] is the largest distance between those and the given poses.

    Raises
    ------
    PathError
        Naming the row: a sideways step, a backward step, a jump beyond the limits, times not increasing.
    """
    t = _times(t, where)
    arrs = []
    for name, arr in (("x", x), ("y", y), ("theta", theta)):
        arr = np.asarray(arr, dtype=float)
        if arr.shape != t.shape:
            raise PathError(f"{where}{name}: must have {len(t)} samples like t, got {arr.shape[0] if arr.ndim else 1}")
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise PathError(f"{where}row {bad[0]}: {name} must be finite, got {fmt(arr[bad[0]])}")
        arrs.append(arr)
    x, y, theta = arrs
    dt = np.diff(t)
    dth = np.mod(np.diff(theta) + np.pi, 2 * np.pi) - np.pi  # the shortest rotation: (-pi, pi]
    dth = np.where(dth == -np.pi, np.pi, dth)
    v, omega, along, lateral = zoh_inputs(x[:-1], y[:-1], theta[:-1], x[1:], y[1:], dth, dt)
    # The first row with a problem is reported (in time order), sideways before backward within a row.
    sideways, backward = np.abs(lateral) > tol, along < -tol
    bad = np.flatnonzero(sideways | backward)
    if bad.size:
        k = int(bad[0])
        if sideways[k]:
            raise PathError(
                f"{where}row {k + 1}: a sideways step: {lateral[k]:+.6g} m across the heading "
                f"(the unicycle cannot move sideways; tolerance {tol:g} m)"
            )
        raise PathError(f"{where}row {k + 1}: a backward step of {-along[k]:.6g} m (forward references only)")
    v = np.maximum(v, 0.0)  # a backward step within the tolerance is a stop
    _limits(v, omega, v_max, omega_max, where, what=" to reach this pose", row=1)
    if not np.any(v > 0):
        raise PathError(f"{where}x, y: the trajectory never moves")
    xi, yi, thi = _integrate(t, v, omega, (x[0], y[0], theta[0]))
    resid = float(np.max(np.hypot(xi - x, yi - y)))
    return Trajectory(t=t, v=v, omega=omega, x=xi, y=yi, theta=thi, pose_residual=resid)


def load_trajectory_csv(file, start=None, tol: float = 1e-6, v_max=None, omega_max=None) -> Trajectory:
    """Read a trajectory CSV (``t,x,y,theta`` or ``t,v,omega``; the latter needs ``start``).

    Parameters
    ----------
    file : str or os.PathLike
        The CSV file (format in the module's docstring; SI units, heading in radians).
    start : sequence of 3 floats, optional
        Pose at the first sample [m, m, rad]; required for ``t,v,omega``, unused for ``t,x,y,theta``.
    tol : float
        Largest sideways offset of a pose step [m] (``t,x,y,theta`` only), see :func:`trajectory_from_poses`.
    v_max, omega_max : float, optional
        Input limits (14) [m/s, rad/s].

    Returns
    -------
    Trajectory
        From :func:`trajectory_from_poses` or :func:`trajectory_from_velocities`.

    Raises
    ------
    FileFormatError, PathError
        One line naming the file and the row or field.
    """
    from toolkit.yamlio import read_text

    p = _FsPath(file)
    lines = [ln.strip() for ln in read_text(p, "trajectory file (CSV)").splitlines()]
    lines = [ln for ln in lines if ln and not ln.startswith("#")]
    if not lines:
        raise FileFormatError(f"{p}: empty (expected a header t,x,y,theta or t,v,omega)")
    header = [h.strip() for h in lines[0].split(",")]
    if header not in (["t", "x", "y", "theta"], ["t", "v", "omega"]):
        raise FileFormatError(f"{p}: header must be t,x,y,theta or t,v,omega, got {fmt(lines[0])}")
    rows = []
    for k, ln in enumerate(lines[1:]):
        cells = ln.split(",")
        if len(cells) != len(header):
            raise FileFormatError(f"{p}: row {k}: expected {len(header)} values, got {len(cells)}: {fmt(ln)}")
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            raise FileFormatError(f"{p}: row {k}: not numbers: {fmt(ln)}") from None
    if len(rows) < 2:
        raise FileFormatError(f"{p}: needs at least 2 rows, got {len(rows)}")
    a = np.array(rows)
    where = f"{p}: "
    if header[1] == "x":
        return trajectory_from_poses(
            a[:, 0], a[:, 1], a[:, 2], a[:, 3], tol=tol, v_max=v_max, omega_max=omega_max, where=where
        )
    if start is None:
        raise FileFormatError(f"{p}: a t,v,omega trajectory needs a start pose [x, y, heading]")
    return trajectory_from_velocities(a[:, 0], a[:, 1], a[:, 2], start, v_max=v_max, omega_max=omega_max, where=where)
