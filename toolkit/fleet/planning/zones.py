"""Conflict zones of a fleet's paths (for :mod:`~toolkit.fleet.planning.planned`): where robots' discs and tubes meet.

Robot i's path is sampled every ``h`` metres. For a pair (i, j) with tube radii ``rho_i``, ``rho_j`` the
*reach* is ``R_ij = D + rho_i + rho_j + 2 h + c`` with a clearance ``c = max v T + 2 mm``. The samples of i
within ``R_ij`` of a sample of j form runs; runs of i and of j linked by a close sample pair form one zone
``Z = ([a_i, b_i], [a_j, b_j])``. Outside its interval a robot's reference is at least ``R_ij - h`` from
every point of the other's path. The close pairs themselves (the zone's shape in the pair's coordination
diagram) give the moving hold point of :func:`moving_hold`.

*Depots closer than the reach.* Two robots whose start poses (or end poses) are closer than ``R_ij`` (a
convoy on one lane, robots parked side by side; closer than ``R_ij + h + 1 mm``, so that the samples next to
the depots are apart too) would start (end) inside each other's zone: no order of
the zone is possible, although the robots stand apart. For such a pair the reach is capped just below
the depots' distance, ``R'_ij = min(R_ij, d_start - h - 1 mm, d_end - h - 1 mm)`` (:func:`depot_caps`), as long as
``R'_ij >= D + h + c`` (perfect tracking then keeps the references ``D + c`` apart): the follower of a convoy
then follows its leader at the headway ``R'_ij`` instead of waiting for it to leave the lane, and robots
parked side by side need no zone. The smaller separation is not "by construction" any more: the safety
analysis checks every capped pair's margin (:func:`toolkit.verify.dryrun._candidate_pairs`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from toolkit.fleet.stages.proximity import close_pairs

__all__ = [
    "ConflictZone",
    "conflict_zones",
    "depot_caps",
    "zone_reach",
    "hold_point",
    "zone_clearance",
    "moving_hold",
]

_FAR = 2**62  # "no sample of the other path is close": a sentinel index above every real one


@dataclass(frozen=True)
class ConflictZone:
    """A stretch of two paths where the robots' discs plus tubes can meet.

    Parameters
    ----------
    i, j : int
        Robot indices, ``i < j``.
    a_i, b_i, a_j, b_j : float
        Arc-length intervals [m] on each robot's path; ``a`` is the hold point
        (the last sample before the zone; negative when the robot starts inside), ``b`` the first sample
        after it (or the path's end).
    reach : float
        ``R_ij`` [m] used to build the zone.
    k_i, k_j : int
        Index of the first sample of each stretch on its path.
    h_i, h_j : float
        Sample steps of the two paths [m].
    near_i : ndarray of int, shape (m_i,)
        For each sample ``k_i + u`` of i's stretch, the first sample of j within ``R_ij`` of it (a large
        number where none is): the lower edge of the zone in the coordination diagram of the pair.
    near_j : ndarray of int, shape (m_j,)
        The same for j's stretch.
    """

    i: int
    j: int
    a_i: float
    b_i: float
    a_j: float
    b_j: float
    reach: float
    k_i: int = 0
    k_j: int = 0
    h_i: float = 0.0
    h_j: float = 0.0
    near_i: np.ndarray | None = field(default=None, compare=False, repr=False)
    near_j: np.ndarray | None = field(default=None, compare=False, repr=False)


def _sample_paths(references, h: float):
    """Uniform arc-length samples of every path: (robot id, s, x, y) of all points."""
    counts = np.maximum(np.ceil(references.length / h).astype(int), 1) + 1
    rid = np.repeat(np.arange(references.n), counts)
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    k = np.arange(len(rid)) - first[rid]
    s = np.minimum(k * (references.length[rid] / (counts[rid] - 1)), references.length[rid])
    # FleetReferences.pose works on (K, n) arrays; evaluate robot by robot column through a padded grid.
    x, y = np.empty(len(rid)), np.empty(len(rid))
    for r in range(references.n):
        sl = slice(first[r], first[r] + counts[r])
        x[sl], y[sl], _ = references.robots[r].path.pose(s[sl])
    return rid, s, x, y, first, counts


def _runs(idx):
    """Maximal runs of consecutive integers in a sorted unique array: (starts, ends) inclusive."""
    cut = np.flatnonzero(np.diff(idx) > 1)
    return np.concatenate([[idx[0]], idx[cut + 1]]), np.concatenate([idx[cut], [idx[-1]]])


def conflict_zones(references, diameter: float, rho, clearance: float, h: float = 0.01):
    """Conflict zones of every pair of paths (see the module docstring).

    Parameters
    ----------
    references : FleetReferences
    diameter : float
        D [m].
    rho : ndarray, shape (n,)
        Tube radii [m].
    clearance : float
        ``c`` [m] added to the reach.
    h : float
        Path sampling step [m].

    Returns
    -------
    tuple of ConflictZone
    """
    rho = np.asarray(rho, dtype=float)
    rid, s, x, y, first, counts = _sample_paths(references, h)
    step = references.length / (counts - 1)
    hh = float(np.max(step))
    base = zone_reach(diameter, hh, clearance)
    pairs = close_pairs(x, y, base + 2 * float(rho.max()), groups=rid)  # samples of two robots' paths
    if len(pairs) == 0:
        return ()
    p, q = pairs[:, 0], pairs[:, 1]
    rp, rq = rid[p], rid[q]
    d = np.hypot(x[p] - x[q], y[p] - y[q])
    thr = base + rho[rp] + rho[rq]
    caps = depot_caps(references, diameter, rho, clearance, hh)
    if caps:
        ck = np.array(sorted(caps), dtype=np.int64)
        cv = np.array([caps[int(k)] for k in ck])
        key = np.minimum(rp, rq).astype(np.int64) * references.n + np.maximum(rp, rq)
        at = np.minimum(np.searchsorted(ck, key), len(ck) - 1)
        thr = np.where(ck[at] == key, np.minimum(thr, cv[at]), thr)
    keep = d < thr
    p, q, rp, rq = p[keep], q[keep], rp[keep], rq[keep]
    if len(p) == 0:
        return ()
    swap = rp > rq
    p, q = np.where(swap, q, p), np.where(swap, p, q)
    rp, rq = np.minimum(rp, rq), np.maximum(rp, rq)
    order = np.lexsort((q, p, rq, rp))
    p, q, rp, rq = p[order], q[order], rp[order], rq[order]
    key = rp.astype(np.int64) * references.n + rq
    bounds = np.flatnonzero(np.diff(key)) + 1
    zones = []
    for a, b in zip(np.concatenate([[0], bounds]), np.concatenate([bounds, [len(key)]])):
        i, j = int(rp[a]), int(rq[a])
        pi, qj = p[a:b] - first[i], q[a:b] - first[j]
        ui, uj = np.unique(pi), np.unique(qj)
        si, ei = _runs(ui)
        sj, ej = _runs(uj)
        run_i = np.searchsorted(si, pi, side="right") - 1
        run_j = np.searchsorted(sj, qj, side="right") - 1
        # Union-find over runs of i (0..m-1) and runs of j (m..): linked by a close sample pair.
        m = len(si)
        parent = list(range(m + len(sj)))

        def find(u):
            while parent[u] != u:
                parent[u] = parent[parent[u]]
                u = parent[u]
            return u

        for u, w in set(zip(run_i.tolist(), (run_j + m).tolist())):
            ru, rw = find(u), find(w)
            if ru != rw:
                parent[ru] = rw
        comps = {}
        for u in range(m + len(sj)):
            comps.setdefault(find(u), []).append(u)
        comp_of = np.array([find(u) for u in range(m)], dtype=np.intp)[run_i] if m else np.zeros(0, np.intp)
        for root, members in comps.items():
            mi = [u for u in members if u < m]
            mj = [u - m for u in members if u >= m]
            if not mi or not mj:
                continue
            lo_i, hi_i = min(si[mi]), max(ei[mi])
            lo_j, hi_j = min(sj[mj]), max(ej[mj])
            sel = comp_of == root
            zi, zj = pi[sel], qj[sel]
            near_i = np.full(hi_i - lo_i + 1, _FAR, dtype=np.int64)
            np.minimum.at(near_i, zi - lo_i, zj)
            near_j = np.full(hi_j - lo_j + 1, _FAR, dtype=np.int64)
            np.minimum.at(near_j, zj - lo_j, zi)
            # The hold point is the last sample outside the zone (-h when the robot starts inside), the exit the
            # first sample after it: every point outside [a, b] is then at least R - h from the other path.
            zones.append(
                ConflictZone(
                    i,
                    j,
                    a_i=hold_point(lo_i, step[i]),
                    b_i=float(min((hi_i + 1) * step[i], references.length[i])),
                    a_j=hold_point(lo_j, step[j]),
                    b_j=float(min((hi_j + 1) * step[j], references.length[j])),
                    reach=float(min(base + rho[i] + rho[j], caps.get(i * references.n + j, np.inf))),
                    k_i=int(lo_i),
                    k_j=int(lo_j),
                    h_i=float(step[i]),
                    h_j=float(step[j]),
                    near_i=near_i,
                    near_j=near_j,
                )
            )
    zones.sort(key=lambda z: (z.i, z.j, z.a_i))
    return tuple(zones)


def depot_caps(references, diameter: float, rho, clearance: float, h: float) -> dict:
    """The capped reach of every pair whose start (or end) poses are closer than its reach (module docstring).

    Parameters
    ----------
    references : FleetReferences
    diameter : float
        D [m].
    rho : ndarray, shape (n,)
        Tube radii [m].
    clearance : float
        ``c`` [m].
    h : float
        Path sampling step [m].

    Returns
    -------
    dict
        ``{i n + j: R'_ij}`` (``i < j``) [m]: only pairs whose cap is below ``R_ij`` and at least ``D + h + c``.
    """
    rho = np.asarray(rho, dtype=float)
    n = references.n
    if n < 2:
        return {}
    base = zone_reach(diameter, h, clearance)
    floor = diameter + h + clearance
    caps = {}
    for s in (np.zeros(n), np.asarray(references.length, dtype=float)):
        if hasattr(references, "pose"):
            px, py, _ = references.pose(s)
        else:  # any object with ``robots[r].path`` and ``length`` (the tests' stand-ins)
            pts = [references.robots[r].path.pose(np.array([s[r]])) for r in range(n)]
            px, py = (np.array([float(np.ravel(q[c])[0]) for q in pts]) for c in (0, 1))
        xy = np.column_stack([px, py])
        pairs = close_pairs(px, py, base + 2 * float(rho.max()) + h + 0.001)
        for i, j in pairs.tolist():
            i, j = min(i, j), max(i, j)
            d = float(np.hypot(*(xy[i] - xy[j])))
            cap = d - h - 0.001  # the neighbouring samples of the depots stay apart too
            if cap < base + rho[i] + rho[j] and cap >= floor:
                k = i * n + j
                caps[k] = min(caps.get(k, np.inf), cap)
    return caps


def zone_reach(diameter: float, h: float, clearance: float) -> float:
    """``D + 2 h + c`` [m]: the reach of a zone before the tubes (``R_ij`` minus ``rho_i + rho_j``)."""
    return diameter + 2 * h + clearance


def hold_point(first: int, step: float) -> float:
    """The hold point [m]: the last path sample before the zone's first sample ``first`` (``-step`` at the start)."""
    return float((first - 1) * step)


def zone_clearance(v_top, sample_time: float) -> float:
    """The clearance ``c = max v T + 2 mm`` added to the reach of every zone [m] (module docstring)."""
    return float(np.max(v_top)) * sample_time + 0.002


def moving_hold(zone: ConflictZone, hi: int, slope: float):
    """lo's hold point as a function of hi's arc length in a zone hi passes first: ``(s0, step, nodes)``.

    The zone forbids the pairs of samples within ``R_ij`` of each other (a blob in the pair's coordination
    diagram). Let ``L(b)`` be the first sample of lo that is close to a sample ``b' >= b`` of hi: while hi's
    reference is at or past sample ``b`` (it never moves back), a reference of lo short of sample ``L(b) - 1``
    is outside the blob, hence at least ``R_ij - h`` from hi, as a robot outside the zone is. The hold point
    therefore moves with hi: node ``u`` (hi at ``s0 + u step``) is ``(L(k_hi + u - 1) - 1) h_lo`` (one node
    late, so the linear interpolation between nodes stays below the step function), capped to grow at most
    ``slope`` metres of lo per metre of hi (the acceleration bound of the release, see :func:`plan`). Before
    hi's stretch the hold point is the zone's ``a_lo``; past its end it stays at the last node (the release
    ramp frees lo from there). A decision of the zone still reads "hi leaves before lo *has passed* the
    zone", so the event precedence graph and the deadlock argument are unchanged: a held robot is at or
    past its entry event and waits for an exit event.

    Parameters
    ----------
    zone : ConflictZone
    hi : int
        The robot that goes first (``zone.i`` or ``zone.j``).
    slope : float
        Largest growth of the hold point per metre of hi's progress, ``0 < slope <= 1``.

    Returns
    -------
    s0 : float
        Arc length of hi at node 0 [m].
    step : float
        Node spacing on hi's path [m].
    nodes : ndarray, shape (m + 1,)
        The hold point of lo at each node [m], nondecreasing.
    """
    if hi == zone.i:
        near, k_hi, h_hi, h_lo, a_lo = zone.near_i, zone.k_i, zone.h_i, zone.h_j, zone.a_j
    else:
        near, k_hi, h_hi, h_lo, a_lo = zone.near_j, zone.k_j, zone.h_j, zone.h_i, zone.a_i
    L = np.minimum.accumulate(np.asarray(near)[::-1])[::-1]  # first close sample of lo over hi's future
    raw = np.array([a_lo] + [hold_point(int(first), h_lo) for first in L])  # node u: hi's cell [u - 1, u], L(u - 1)
    ramp = slope * h_hi * np.arange(len(raw))
    nodes = ramp + np.minimum.accumulate(raw - ramp)  # the largest minorant of raw with that slope
    nodes = np.minimum(np.maximum.accumulate(nodes), raw)  # nondecreasing despite rounding, still below raw
    return float(k_hi * h_hi), float(h_hi), nodes
