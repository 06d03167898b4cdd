"""Knot-aware grids on a path: a grid point on every junction, with the larger curvature there.

A uniform grid that straddles a line/arc junction lets a solver exceed the
turn-rate limit between samples and report a time shorter than the true
optimum; a point on every knot, whose cap uses the larger of the two
curvatures, makes the caps exact on every interval.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, fmt
from ..paths import Path

__all__ = ["Grid", "knot_grid"]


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
        Signed curvature of the segment holding each interval [1/m].
    """

    s: np.ndarray
    kappa_point: np.ndarray
    kappa_interval: np.ndarray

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
    lengths = np.diff(path.knots)
    m = np.maximum(2, np.round((n - 1) * lengths / path.length).astype(int))
    # np.linspace(knot_i, knot_i+1, m_i + 1)[:-1] for every segment at once: start + k * (delta / m_i),
    # the same arithmetic as linspace (one call per segment took 9 s on a 400 000-segment path).
    seg = np.repeat(np.arange(len(lengths)), m)
    k = np.arange(len(seg)) - np.repeat(np.cumsum(m) - m, m)
    step = lengths / m
    s = np.append(k * step[seg] + path.knots[:-1][seg], path.length)
    kappa_point = path.curvature(s, side="max")
    mid = 0.5 * (s[:-1] + s[1:])
    return Grid(s=s, kappa_point=np.asarray(kappa_point, dtype=float),
                kappa_interval=np.asarray(path.curvature(mid), dtype=float))
