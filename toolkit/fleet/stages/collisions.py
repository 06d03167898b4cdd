"""The collision stage of the loop: true poses, between samples, on the exact arcs.

For every pair that can meet within a sample (its gap at the sample is below the distance both can
cover), the centre distance along both exact ZOH arcs is minimised over the sample; a pair whose
distance drops below D is a collision, reported once per contact with its entry time.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from toolkit.model.unicycle import zoh_step

try:  # the clip ufunc itself: np.clip's values without its two Python wrappers
    from numpy._core.umath import clip as _clip
except ImportError:  # pragma: no cover - other NumPy layouts
    _clip = np.clip

__all__ = ["Collision", "CollisionDetector", "ArcCollisions", "min_distance_between_samples", "SUBSTEPS"]

SUBSTEPS = 8
_SUBSTEPS = SUBSTEPS


@dataclass(frozen=True)
class Collision:
    """Two robots closer than their diameter: ``Delta_ij < 0`` first at ``time``.

    Parameters
    ----------
    robots : tuple of str
        The names of the two robots.
    time : float
        When the distance to collision (29) first went below 0 [s].
    depth : float
        The deepest penetration ``-min Delta_ij`` of the contact [m].
    """

    robots: tuple
    time: float
    depth: float

    def to_dict(self) -> dict:
        return {"robots": list(self.robots), "time": round(self.time, 6), "depth": round(self.depth, 9)}


def min_distance_between_samples(x, y, th, v, w, i, j, T, substeps: int = _SUBSTEPS, h=None):
    """Minimum centre distance of pairs over one sample, both robots on their exact arcs.

    Parameters
    ----------
    x, y, th, v, w : ndarray, shape (n,)
        Poses at the start of the sample and the held inputs.
    i, j : ndarray of int, shape (m,)
        Pairs.
    T : float
        Sample length [s].
    substeps : int
        Sub-samples of the sample at which the distance is evaluated before the minimum is refined.
    h : ndarray, shape (substeps + 1, 1), optional
        The sub-sample times (precomputed by the harness).

    Returns
    -------
    dist : ndarray, shape (m,)
        Minimum centre distance over ``[0, T]`` [m].
    when : ndarray, shape (m,)
        Time within the sample where it is attained [s].
    """
    if h is None:
        h = np.linspace(0.0, T, substeps + 1)[:, None]
    # Both robots of every pair in one ZOH evaluation (elementwise: the same values as two calls).
    m = len(i)
    ij = np.concatenate((i, j))
    xs, ys, _ = zoh_step(x[ij], y[ij], th[ij], v[ij], w[ij], h)
    d2 = (xs[:, :m] - xs[:, m:]) ** 2 + (ys[:, :m] - ys[:, m:]) ** 2
    k = np.argmin(d2, axis=0)
    cols = np.arange(len(i))
    # Parabola through the neighbours of the best sub-sample (distance^2 is smooth in time).
    km, kp = _clip(k - 1, 0, substeps), _clip(k + 1, 0, substeps)
    f0, fm, fp = d2[k, cols], d2[km, cols], d2[kp, cols]
    interior = (k > 0) & (k < substeps)
    curv = fm - 2 * f0 + fp
    fit = interior & (curv > 0)
    off = _clip(np.where(fit, 0.5 * (fm - fp) / np.where(fit, curv, 1.0), 0.0), -1.0, 1.0)
    best = np.where(fit, f0 - 0.25 * (fm - fp) * off, f0)
    dt = T / substeps
    return np.sqrt(np.maximum(np.minimum(best, f0), 0.0)), (k + off) * dt


def _entry_time(x, y, th, v, w, a, b, T, D, t_min, fine: int = 256, iters: int = 40):
    """First time within the sample when the centre distance drops below D.

    The first of ``fine`` sub-samples up to ``t_min`` that is below D brackets the entry; bisection on
    the exact arcs narrows the bracket ``iters`` times (to ``T / fine / 2^iters``, round-off): a grazing
    contact bends the distance sharply, where an interpolation is off by microseconds.
    """
    h = np.linspace(0.0, max(t_min, T / fine), fine + 1)
    xa, ya, _ = zoh_step(x[a], y[a], th[a], v[a], w[a], h)
    xb, yb, _ = zoh_step(x[b], y[b], th[b], v[b], w[b], h)
    g = np.hypot(xa - xb, ya - yb) - D
    k = int(np.argmax(g < 0)) if (g < 0).any() else fine
    if k == 0:
        return 0.0
    lo, hi = float(h[k - 1]), float(h[k])
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        pa = zoh_step(x[a], y[a], th[a], v[a], w[a], mid)
        pb = zoh_step(x[b], y[b], th[b], v[b], w[b], mid)
        if float(np.hypot(pa[0] - pb[0], pa[1] - pb[1])) < D:
            hi = mid
        else:
            lo = mid
    return hi


class CollisionDetector(Protocol):
    """The collision stage: ``detect(memory, t, x, y, theta, v, omega, i, j, delta) -> memory'``.

    ``memory`` is ``(best, collisions, in_contact)``: the smallest gap seen ``(gap, (name, name), time)``,
    the tuple of :class:`Collision` so far and the set of index pairs in contact at the last sample.
    Poses are the *true* poses at the sample start, ``(v, omega)`` the delivered rates held over it,
    ``(i, j)`` candidate pairs and ``delta`` their true distances to collision (29) at the sample.
    """

    def start(self) -> tuple: ...

    def detect(self, memory, t, x, y, th, v, w, i, j, delta) -> tuple: ...


class ArcCollisions:
    """Collisions between samples on the exact arcs (the default collision stage).

    Parameters
    ----------
    names : tuple of str
    D : float
        Diameter [m].
    T : float
        Sample time [s].
    """

    def __init__(self, names, D, T):
        self.names, self.D, self.T = names, float(D), float(T)
        self.h = np.linspace(0.0, self.T, _SUBSTEPS + 1)[:, None]

    def start(self):
        return (np.inf, (), 0.0), (), frozenset()

    def detect(self, memory, t, x, y, th, v, w, i, j, delta):
        best, collisions, in_contact = memory
        if not len(i):
            return memory
        T, D, names = self.T, self.D, self.names
        # They can meet within the sample only if their gap is below the distance both can cover.
        speed = np.abs(v)
        cand = delta < (speed[i] + speed[j]) * T + 1e-12
        if np.count_nonzero(cand):
            ci, cj = i[cand], j[cand]
            dmin, when = min_distance_between_samples(x, y, th, v, w, ci, cj, T, h=self.h)
            gap = dmin - D
            m = int(np.argmin(gap))
            if gap[m] < best[0]:
                best = (float(gap[m]), (names[ci[m]], names[cj[m]]), t + float(when[m]))
            hit = np.flatnonzero(gap < 0)
            now = set()
            new = []
            for h in hit:  # only colliding pairs: rare, not the hot path
                key = (int(ci[h]), int(cj[h]))
                now.add(key)
                if key not in in_contact:
                    t_in = _entry_time(x, y, th, v, w, key[0], key[1], T, D, float(when[h]))
                    new.append(Collision((names[key[0]], names[key[1]]), t + t_in, float(-gap[h])))
            if new:
                collisions = collisions + tuple(new)
            in_contact = frozenset(now)
        else:
            in_contact = frozenset()
        dm = float(delta.min())
        if dm < best[0]:
            m = int(np.argmin(delta))
            best = (dm, (names[i[m]], names[j[m]]), t)
        return best, collisions, in_contact
