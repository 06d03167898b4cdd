"""The neighbour list's pairs on a cell grid, compiled (numba ``@njit(cache=True)``, no fastmath).

:meth:`toolkit.fleet.stages.coordination.NeighbourList.update` finds the pairs whose centres are at most
``r = reach + skin`` apart with SciPy's kd-tree and returns them sorted by ``(i, j)``. Building a
tree for every rebuild costs about 0.1 ms at n = 100 and 0.45 ms at n = 1000 (a tenth to a fifth of a
compiled run). :func:`grid_pairs` finds the same pairs, in the same order, on a grid of cells of side
``r``: a pair is kept when ``dx * dx + dy * dy <= r * r``, the kd-tree's own test (its squared
Euclidean distance, summed in the same order, against the squared radius), so the two lists are
equal element for element.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["grid_pairs"]


@njit(cache=True)
def grid_pairs(x, y, r):  # noqa: C901 - one pass: cells, candidates, sorted output
    """Pairs ``i < j`` with ``(x_i - x_j)^2 + (y_i - y_j)^2 <= r^2``, sorted by ``(i, j)``.

    Parameters
    ----------
    x, y : ndarray (n,)
        Positions [m] (finite).
    r : float
        Search radius [m], > 0.

    Returns
    -------
    tuple of ndarray (E,) of int64
        ``(i, j)``.
    """
    n = x.shape[0]
    r2 = r * r
    if n < 2:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    x0, y0 = x[0], y[0]
    x1, y1 = x[0], y[0]
    for q in range(n):
        if x[q] < x0:
            x0 = x[q]
        if x[q] > x1:
            x1 = x[q]
        if y[q] < y0:
            y0 = y[q]
        if y[q] > y1:
            y1 = y[q]
    nx = int(math.floor((x1 - x0) / r)) + 1
    ny = int(math.floor((y1 - y0) / r)) + 1
    if nx * ny > 4 * n + 16:  # sparse: a coarser grid (cells of side >= r keep the 3 x 3 search exact)
        f = math.sqrt(nx * ny / (4.0 * n + 16.0))
        nx = max(1, int(nx / f))
        ny = max(1, int(ny / f))
    hx = max((x1 - x0) / nx, r) * (1.0 + 1e-9)  # widened: a rounded cell index never skips a cell within r
    hy = max((y1 - y0) / ny, r) * (1.0 + 1e-9)
    cell = np.empty(n, np.int64)
    count = np.zeros(nx * ny + 1, np.int64)
    for q in range(n):
        cx = min(int((x[q] - x0) / hx), nx - 1)
        cy = min(int((y[q] - y0) / hy), ny - 1)
        c = cy * nx + cx
        cell[q] = c
        count[c + 1] += 1
    for c in range(nx * ny):
        count[c + 1] += count[c]
    order = np.empty(n, np.int64)
    fill = np.empty(nx * ny, np.int64)
    for c in range(nx * ny):
        fill[c] = count[c]
    for q in range(n):  # robots by cell, increasing index within a cell
        order[fill[cell[q]]] = q
        fill[cell[q]] += 1
    cap = 4 * n + 16
    oi = np.empty(cap, np.int64)
    oj = np.empty(cap, np.int64)
    m = 0
    found = np.empty(n, np.int64)
    for i in range(n):
        c = cell[i]
        cx, cy = c % nx, c // nx
        nf = 0
        for gy in range(max(cy - 1, 0), min(cy + 2, ny)):
            for gx in range(max(cx - 1, 0), min(cx + 2, nx)):
                g = gy * nx + gx
                for s in range(count[g], count[g + 1]):
                    j = order[s]
                    if j <= i:
                        continue
                    dx = x[i] - x[j]
                    dy = y[i] - y[j]
                    d = 0.0 + dx * dx  # the kd-tree's sum: 0, then each coordinate's square in turn
                    d += dy * dy
                    if d <= r2:  # insertion into the sorted neighbours of i (a handful: no sort routine)
                        z = nf
                        while z > 0 and found[z - 1] > j:
                            found[z] = found[z - 1]
                            z -= 1
                        found[z] = j
                        nf += 1
        if nf:
            if m + nf > cap:
                cap = 2 * (m + nf)
                bi = np.empty(cap, np.int64)
                bj = np.empty(cap, np.int64)
                for q in range(m):
                    bi[q], bj[q] = oi[q], oj[q]
                oi, oj = bi, bj
            for q in range(nf):
                oi[m + q] = i
                oj[m + q] = found[q]
            m += nf
    ri = np.empty(m, np.int64)
    rj = np.empty(m, np.int64)
    for q in range(m):
        ri[q], rj[q] = oi[q], oj[q]
    return ri, rj
