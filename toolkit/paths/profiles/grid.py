"""Knot-aware grids on a path: a grid point on every junction, with the larger curvature there.

A uniform grid that straddles a line/arc junction lets a solver exceed the
turn-rate limit between samples and report a time shorter than the true
optimum; a point on every knot, whose cap uses the larger of the two
curvatures, makes the caps exact on every interval. The curvature comes from
the segment protocol, affine on each interval (constant on lines and arcs,
linear on clothoids): a point's cap uses the largest ``|kappa|`` on the
intervals next to it, which bounds ``b = v^2`` (linear between points) on the
whole interval. On lines and arcs that is exactly the larger side at a knot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from toolkit.errors import ParameterError, fmt
from toolkit.paths.chain import Path

__all__ = ["Grid", "knot_grid", "grid_on"]


@dataclass(frozen=True)
class Grid:
    """A grid on a path.

    Attributes
    ----------
    s : ndarray, shape (N,)
        Arc lengths [m], strictly increasing, including every knot.
    kappa_point : ndarray, shape (N,)
        |curvature| for the caps at each point (the larger side at a knot) [1/m].
    kappa_interval : ndarray, shape (N - 1,)
        Signed curvature at the middle of each interval [1/m].
    kappa_start, kappa_end : ndarray, shape (N - 1,)
        Signed curvature at the two ends of each interval, inside it [1/m].
    dkappa : ndarray, shape (N - 1,)
        ``dkappa/ds`` on each interval [1/m^2] (0 on lines and arcs).
    """

    s: np.ndarray
    kappa_point: np.ndarray
    kappa_interval: np.ndarray
    kappa_start: np.ndarray | None = None
    kappa_end: np.ndarray | None = None
    dkappa: np.ndarray | None = None

    @property
    def kappa_abs_interval(self) -> np.ndarray:
        """Largest ``|kappa|`` on each interval [1/m] (at an end: kappa is affine inside)."""
        return np.maximum(np.abs(self.kappa_start), np.abs(self.kappa_end))

    @property
    def dkappa_point(self) -> np.ndarray:
        """Largest ``|kappa'|`` on the intervals next to each point [1/m^2]."""
        d = np.abs(self.dkappa)
        return np.maximum(np.append(d, 0.0), np.insert(d, 0, 0.0))

    @property
    def n(self) -> int:
        return len(self.s)


def knot_grid(path: Path, n: int = 500) -> Grid:
    """A grid of about ``n`` points with a point on every knot of ``path``.

    Parameters
    ----------
    path : Path
        The path.
    n : int
        Target number of points (>= 2 per segment plus one).

    Returns
    -------
    Grid
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 3:
        raise ParameterError(f"grid: must be an integer >= 3, got {fmt(n)}")
    knots = np.unique(path.knots)  # a turn on the spot repeats a knot: no interval there
    lengths = np.diff(knots)
    m = np.maximum(2, np.round((n - 1) * lengths / path.length).astype(int))
    pieces = [np.linspace(knots[i], knots[i + 1], m[i] + 1)[:-1] for i in range(len(lengths))]
    s = np.concatenate(pieces + [[path.length]])
    return grid_on(path, s)


def grid_on(path: Path, s: np.ndarray) -> Grid:
    """The :class:`Grid` of ``path`` on given points ``s`` (strictly increasing, holding every knot).

    Parameters
    ----------
    path : Path
        The path.
    s : array_like, shape (N,)
        Arc lengths [m] from 0 to ``path.length``, strictly increasing, with a point on every knot
        (not checked here: :func:`knot_grid` builds such points).

    Returns
    -------
    Grid
        The points with their caps' curvatures [1/m] and the curvature slope of each interval [1/m^2].
    """
    s = np.asarray(s, dtype=float)
    k_start = np.asarray(path.curvature(s[:-1], side="right"), dtype=float)
    k_end = np.asarray(path.curvature(s[1:], side="left"), dtype=float)
    dk = np.asarray(path.dcurvature(s[:-1], side="right"), dtype=float)
    big = np.maximum(np.abs(k_start), np.abs(k_end))
    kappa_point = np.maximum(np.append(big, 0.0), np.insert(big, 0, 0.0))
    mid = 0.5 * (s[:-1] + s[1:])
    return Grid(
        s=s,
        kappa_point=kappa_point,
        kappa_interval=np.asarray(path.curvature(mid), dtype=float),
        kappa_start=k_start,
        kappa_end=k_end,
        dkappa=dk,
    )
