"""Pairs of points within a radius, on a cell grid in NumPy: SciPy's kd-tree ``query_pairs`` without SciPy.

Importing ``scipy.spatial`` costs 0.4-1 s, more than a 10-robot ``cftc check`` itself. :func:`close_pairs`
finds the pairs whose squared distance, summed as the kd-tree sums it (``dx * dx``, then ``+ dy * dy``), is at
most ``r * r``: the kd-tree's own test, so the two give the same pairs (the compiled kernel's
:func:`toolkit.fleet.kernel.grid.grid_pairs` makes the same test). Points are binned in cells of side ``r``
(widened by 1e-9 so that a rounded cell index never skips a cell within ``r``); each point is compared with
the later points of its own cell and with the points of four neighbouring cells (half of the 3 x 3 stencil,
so each pair is met once), in chunks that bound the memory. From :data:`TREE_FROM` points on, the kd-tree
itself is faster by more than its import: it is used there (the same pairs either way).
"""

from __future__ import annotations

import numpy as np

__all__ = ["close_pairs", "TREE_FROM"]

#: From this many points :func:`close_pairs` asks SciPy's kd-tree (the grid costs about 3x its time per point).
TREE_FROM = 100_000

# Candidate pairs examined at once (bounds the temporaries to a few tens of MB).
_CHUNK = 1 << 21
_HALF_STENCIL = ((1, -1), (1, 0), (1, 1), (0, 1))


def close_pairs(x, y, r: float, groups=None):
    """Pairs ``i < j`` with ``(x_i - x_j)^2 + (y_i - y_j)^2 <= r^2``, sorted by ``(i, j)``.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Coordinates [m] (finite).
    r : float
        Radius [m], > 0.
    groups : array_like of int, shape (n,), optional
        A label per point; pairs within one group are left out (e.g. two samples of one robot's path).

    Returns
    -------
    ndarray of int64, shape (E, 2)
        The pairs, one per row, ``i < j``, in increasing ``(i, j)``: ``cKDTree.query_pairs(r)``'s set (without
        the pairs of one group), sorted.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = len(x)
    if n < 2:
        return np.zeros((0, 2), dtype=np.int64)
    r = float(r)
    if n >= TREE_FROM:
        return _tree_pairs(x, y, r, groups)
    side = r * (1.0 + 1e-9)
    cx = np.floor((x - x.min()) / side).astype(np.int64)
    cy = np.floor((y - y.min()) / side).astype(np.int64)
    width = int(cy.max()) + 3  # cy + 1 and cy - 1 stay within a column: keys of neighbours never alias
    key = cx * width + cy
    order = np.argsort(key, kind="stable")
    ks = key[order]
    xs, ys = x[order], y[order]
    gs = None if groups is None else np.asarray(groups)[order]
    r2 = r * r
    pos = np.arange(n)
    out = []
    ranges = [(pos + 1, np.searchsorted(ks, ks, side="right"))]  # the later points of one's own cell
    for dx, dy in _HALF_STENCIL:
        target = ks + (dx * width + dy)
        ranges.append((np.searchsorted(ks, target, side="left"), np.searchsorted(ks, target, side="right")))
    for lo, hi in ranges:
        count = np.maximum(hi - lo, 0)
        ends = np.cumsum(count)
        a = 0
        while a < n:
            # points a..b-1 whose candidates fit in one chunk (at least one point)
            b = int(np.searchsorted(ends, (ends[a - 1] if a else 0) + _CHUNK, side="right"))
            b = max(b, a + 1)
            c = count[a:b]
            total = int(c.sum())
            if total:
                p = np.repeat(pos[a:b], c)
                start = np.cumsum(c) - c
                q = lo[a:b][p - a] + (np.arange(total) - np.repeat(start, c))
                ddx = xs[p] - xs[q]
                ddy = ys[p] - ys[q]
                d = ddx * ddx
                d += ddy * ddy
                keep = d <= r2
                if gs is not None:
                    keep &= gs[p] != gs[q]
                p, q = order[p[keep]], order[q[keep]]
                out.append(np.column_stack([np.minimum(p, q), np.maximum(p, q)]))
            a = b
    pairs = np.concatenate(out) if out else np.zeros((0, 2), dtype=np.int64)
    pairs = pairs.astype(np.int64, copy=False)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def _tree_pairs(x, y, r, groups):
    from scipy.spatial import cKDTree  # here, not at import: scipy.spatial costs 0.5-1 s

    pairs = cKDTree(np.column_stack([x, y])).query_pairs(r, output_type="ndarray").astype(np.int64, copy=False)
    if groups is not None:
        g = np.asarray(groups)
        pairs = pairs[g[pairs[:, 0]] != g[pairs[:, 1]]]
    pairs = np.sort(pairs, axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
