"""Planned coordination (beyond the paper): penalties on the references, fixed before the run.

The paper's penalties (30)-(31) act on *measured* distances, so the coordinated
references depend on the tracking errors and are only known after the run. Here
the penalty acts on the reference clocks, computed from the references
themselves, so the coordinated references are a table fixed before the fleet
moves (``FleetSetup.clock_rates``, INTERFACES item 3) and Theorem 1's hypotheses
are checked on them beforehand.

Design
------
*Conflict zones.* Robot i's path is sampled every ``h`` metres. For a pair (i, j)
with tube radii ``rho_i``, ``rho_j`` (:func:`toolkit.verify.safety.tube_radius`) the
*reach* is ``R_ij = D + rho_i + rho_j + 2 h + c`` with a clearance ``c``. The
samples of i within ``R_ij`` of a sample of j form runs (intervals of arc length);
runs of i and runs of j that are linked by a close sample pair form one conflict
zone ``Z = ([a_i, b_i], [a_j, b_j])`` (connected components). Outside its interval
a robot's reference is at least ``R_ij - h`` from every point of the other's path
(the distance is 1-Lipschitz in arc length and every path point is within ``h/2``
of a sample), so a pair can only come within ``D + rho_i + rho_j + h + c`` when
both references are inside their intervals of the same zone.

*Mutual exclusion.* In every zone the robot of lower priority (``lo``) must not
enter ``[a_lo, b_lo]`` before the higher robot (``hi``) has left ``[a_hi, b_hi]``.
Its clock rate is multiplied by ``delta_gamma(Delta_Z)`` (the penalty (12), a
member of ``P_gamma``) with the argument

    ``Delta_Z(t) = max(a_lo - s_lo(t), 0) + gamma_Z min(1, max(0, s_hi(t) - b_hi) / l_Z)``.

While hi has not left its interval the second term is 0 and ``Delta_Z`` is the
distance to the hold point ``a_lo``; ``delta_gamma`` vanishes like ``Delta^3`` there,
so the reference approaches the hold point and never reaches it (a sampled clock
cannot jump over it either: one sample advances at most ``2 v T Delta / gamma_Z <
Delta`` when ``2 v T < gamma_Z``). Once hi is out the second term grows
*continuously* from 0 to ``gamma_Z`` over ``l_Z`` metres of hi's progress, so the
release is continuous in time (no jump of the argument from ~0 to large) and,
after it, ``Delta_Z >= gamma_Z`` for ever (the first term is >= 0): the zone is
cleared.

*Stopping distance under a_max.* ``v_ref = v_des delta_gamma(Delta)``; the slope of
``delta_gamma`` is at most ``2 / gamma`` (12), so braking toward a hold point changes
``v_ref`` at most at ``2 v_des^2 / gamma_Z`` and the release at ``2 v_lo v_hi / l_Z``.
``gamma_Z = max(gamma, 2 v_lo^2 / a_lo)`` and ``l_Z = min(l, L_hi - b_hi)`` with one
fleet-wide ``l = max(gamma, 2 v_max^2 / a_min)`` keep both within the robots'
accelerations (their profiles' largest |a|) whenever hi's path is long enough after
the zone; the coordinated references are checked against ``a_ref_max`` anyway.

*An order that makes cycles impossible.* Each zone's priority is decided once,
by the paper's rules on the desired references: a robot that starts inside the
zone must go first and one that ends inside it must go last (forced); if the two
robots' desired occupation windows do not overlap, or their desired arrivals at
the zone are more than a slack (2 s) apart, the first to arrive goes first (it
is already in the crossing when the other arrives); otherwise, for a
simultaneous arrival, (ii) no overtaking on a shared lane (the leader first),
(iii) the robot coming from the right goes first, then the shorter remaining
distance, then the tie-break order. The decisions are inserted in that order of
strength into an *event precedence graph*: its nodes are "robot r enters / leaves
its stretch of zone Z", ordered along each path by arc length (a reference
never moves back), and a decision adds "hi leaves before lo enters". A decision
that would close a cycle is reversed (and recorded so); if both orders would,
the zone is reported as a conflict. The graph is acyclic by construction. A robot
only waits at an "enter" event whose predecessors are not all done; in an
acyclic graph the pending event that is earliest in a topological order has all
its predecessors done, so its robot is not held and moves: the wait-for relation
has no cycle, and no deadlock can occur (robots that end inside a zone go last,
so no "leave" event is pending for ever). Decisions by arrival time never close
a cycle among themselves (they point forward in desired time, like path order);
only simultaneous arrivals can, and those are the ones reversed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from toolkit.fleet.planclock import fault_multipliers, held_for_good, planned_clock_rates
from toolkit.fleet.precedence import _Precedence

__all__ = [
    "ConflictZone",
    "ZoneDecision",
    "Plan",
    "conflict_zones",
    "order_zones",
    "plan",
    "planned_clock_rates",
    "zone_clearance",
    "zone_reach",
    "hold_point",
    "stopping_length",
]


@dataclass(frozen=True)
class ConflictZone:
    """A stretch of two paths where the robots' discs plus tubes can meet.

    Attributes
    ----------
    i, j : int
        Robot indices, ``i < j``.
    a_i, b_i, a_j, b_j : float
        Arc-length intervals [m] on each robot's path; ``a`` is the hold point
        (the last sample before the zone; negative when the robot starts inside), ``b`` the first sample
        after it (or the path's end).
    reach : float
        ``R_ij`` [m] used to build the zone.
    """

    i: int
    j: int
    a_i: float
    b_i: float
    a_j: float
    b_j: float
    reach: float


@dataclass(frozen=True)
class ZoneDecision:
    """Who goes first through a zone, and why."""

    zone: ConflictZone
    hi: int
    lo: int
    rule: str
    hold: tuple = ()  # robots held at their hold points for good (a conflict no order resolves)


@dataclass(frozen=True)
class Plan:
    """The planned coordination of a fleet.

    Attributes
    ----------
    zones : tuple of ConflictZone
    decisions : tuple of ZoneDecision
        One per zone (same order), after cycle removal.
    precedence : tuple of (int, int)
        Edges of the event precedence graph (path order and decisions; node ``4 q + 2 side + exit``
        is robot ``zones[q].i`` (side 0) or ``.j`` (side 1) entering (0) or leaving (1) zone q).
    clock_rates : ndarray, shape (K, n)
        Penalty product on each reference clock during each sample.
    gamma_z, ramp : ndarray, shape (m,)
        Stopping length ``gamma_Z`` and release ramp ``l_Z`` of every decided zone [m].
    conflicts : tuple of (int, int, str)
        Forced decisions that contradict each other (cannot be planned safely): the robots and why.
    held_for_good : tuple of int
        Robots the plan holds at a hold point for ever (a conflict, a stopped robot in their next zone,
        or a robot ahead that is held for good): a deadlock, predicted before the run.
    finish_time : ndarray, shape (n,)
        When each reference reaches its end under the plan, continued past the duration until every robot
        that is not held for good has finished [s]; NaN for robots held for good or stopped by a fault.
    blocked_by : dict
        For every robot held for good, the robots it waits for.
    """

    zones: tuple
    decisions: tuple
    precedence: tuple
    clock_rates: np.ndarray
    gamma_z: np.ndarray
    ramp: np.ndarray
    conflicts: tuple = field(default_factory=tuple)
    held_for_good: tuple = ()
    finish_time: np.ndarray | None = None
    blocked_by: dict = field(default_factory=dict)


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
    tree = cKDTree(np.column_stack([x, y]))
    pairs = tree.query_pairs(base + 2 * float(rho.max()), output_type="ndarray")
    if len(pairs) == 0:
        return ()
    p, q = pairs[:, 0], pairs[:, 1]
    rp, rq = rid[p], rid[q]
    keep = rp != rq
    p, q, rp, rq = p[keep], q[keep], rp[keep], rq[keep]
    d = np.hypot(x[p] - x[q], y[p] - y[q])
    keep = d < base + rho[rp] + rho[rq]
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
        for members in comps.values():
            mi = [u for u in members if u < m]
            mj = [u - m for u in members if u >= m]
            if not mi or not mj:
                continue
            lo_i, hi_i = min(si[mi]), max(ei[mi])
            lo_j, hi_j = min(sj[mj]), max(ej[mj])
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
                    reach=float(base + rho[i] + rho[j]),
                )
            )
    zones.sort(key=lambda z: (z.i, z.j, z.a_i))
    return tuple(zones)


def _time_at(references, r: int, s: float) -> float:
    """Desired (uncoordinated) time at which robot r's reference reaches arc length s [s]."""
    p = references.robots[r].profile
    return float(references.start_time[r] + np.interp(s, p.s, p.t))


def _starts_inside(z: ConflictZone, r: int) -> bool:
    return (z.a_i if r == z.i else z.a_j) < 0.0


def _ends_inside(z: ConflictZone, r: int, length) -> bool:
    return (z.b_i if r == z.i else z.b_j) >= length[r] - 1e-9


def order_zones(references, zones, tie_rank, slack: float = 2.0, ramp_length: float = 0.1, ranks=None):
    """Decide every zone by the rules, then remove cycles (module docstring).

    Parameters
    ----------
    references : FleetReferences
    zones : sequence of ConflictZone
    tie_rank : ndarray of int, shape (n,)
        Tie-break position of every robot (lower goes first).
    slack : float
        Time [s] added to both ends of the desired occupation windows.
    ramp_length : float
        Release ramp ``l`` [m]: a robot has left a zone (for the robot it releases) once it is ``l``
        past its stretch, or at its path's end.
    ranks : ndarray of int, shape (n,), optional
        Explicit priorities (0 highest, ``coordination.priorities`` as a list): they replace the rules
        for every zone that is not forced.

    Returns
    -------
    decisions : tuple of ZoneDecision
        One per zone, in the order of ``zones``.
    graph : _Precedence
        The event precedence graph (acyclic unless ``conflicts`` says otherwise).
    conflicts : tuple of (int, int, str)
    """
    n, length = references.n, references.length
    names = references.names
    proposals = []  # (strength, hi, lo, rule, zone)
    conflicts = []
    for q, z in enumerate(zones):
        i, j = z.i, z.j
        forced = []
        for r, o in ((i, j), (j, i)):
            if _starts_inside(z, r):
                forced.append((r, o, f"robot {names[r]} starts inside the zone"))
            if _ends_inside(z, r, length):
                forced.append((o, r, f"robot {names[r]} ends inside the zone"))
        if forced:
            his = {f[0] for f in forced}
            if len(his) > 1:
                why = f"robots {names[i]} and {names[j]}: " + "; ".join(f[2] for f in forced)
                conflicts.append((i, j, why))
                # No order is safe for both. A robot may still go first when the other does not start inside
                # the zone (the other then waits at its hold point for good: the first one parks inside);
                # when both start inside, neither may move: both are held where they are.
                ok = [r for r, o in ((i, j), (j, i)) if not _starts_inside(z, o)]
                if not ok:
                    proposals.append((0, i, j, why + "; both held at their hold points", q, (i, j)))
                    continue
                hi = ok[0] if len(ok) == 1 else (i if tie_rank[i] <= tie_rank[j] else j)
                lo = j if hi == i else i
                proposals.append((0, hi, lo, why + f"; robot {names[lo]} held at its hold point", q, (lo,)))
                continue
            hi, lo, why = forced[0]
            proposals.append((0, hi, lo, why, q))
            continue
        if ranks is not None:
            hi, lo = (i, j) if ranks[i] < ranks[j] else (j, i)
            proposals.append((1, hi, lo, "explicit priority", q))
            continue
        tin_i, tout_i = _time_at(references, i, z.a_i) - slack, _time_at(references, i, z.b_i) + slack
        tin_j, tout_j = _time_at(references, j, z.a_j) - slack, _time_at(references, j, z.b_j) + slack
        if tout_i < tin_j or tout_j < tin_i:
            hi, lo = (i, j) if tin_i < tin_j else (j, i)
            proposals.append((1, hi, lo, "arrives first (the desired passages do not overlap)", q))
            continue
        if abs(tin_i - tin_j) > slack:
            # Not a simultaneous arrival: the first robot is already in the crossing when the other arrives.
            hi, lo = (i, j) if tin_i < tin_j else (j, i)
            proposals.append((1, hi, lo, "first in the zone (arrivals more than the slack apart)", q))
            continue
        mid_i, mid_j = 0.5 * (z.a_i + z.b_i), 0.5 * (z.a_j + z.b_j)
        _, _, th_i = references.robots[i].path.pose(np.array(mid_i))
        _, _, th_j = references.robots[j].path.pose(np.array(mid_j))
        cos_rel = float(np.cos(th_i - th_j))
        cross = float(np.sin(th_j - th_i))  # cross(h_i, h_j): > 0 when j comes from i's right
        if cos_rel > np.cos(np.radians(30.0)):
            hi, lo = (i, j) if tin_i < tin_j else (j, i)
            proposals.append((2, hi, lo, "no overtaking (the leader on the shared lane first)", q))
        elif abs(cross) > np.sin(np.radians(20.0)):
            hi, lo = (j, i) if cross > 0 else (i, j)
            proposals.append((3, hi, lo, "from the right", q))
        else:
            rem_i, rem_j = length[i] - z.a_i, length[j] - z.a_j
            if abs(rem_i - rem_j) > 1e-9:
                hi, lo = (i, j) if rem_i < rem_j else (j, i)
                proposals.append((4, hi, lo, "shorter remaining", q))
            else:
                hi, lo = (i, j) if tie_rank[i] < tie_rank[j] else (j, i)
                proposals.append((5, hi, lo, "tie broken by the tie-break order", q))
    proposals = [p if len(p) == 6 else p + ((),) for p in proposals]
    proposals.sort(key=lambda p: (p[0], p[4]))
    decided, graph, more = _event_order(references, zones, proposals, names, ramp_length)
    if decided is None:
        # The greedy event order painted itself into a corner (a zone where both orders close a cycle):
        # fall back to one total order of robots, which always exists and is also acyclic.
        decided, more = _robot_order(zones, proposals, n, tie_rank, names)
        graph = _Precedence(references, zones, ramp_length)
        for q, d in enumerate(decided):
            if not d.hold:
                graph.add(q, d.hi, d.lo)
    return tuple(decided), graph, tuple(conflicts + more)


def _event_order(references, zones, proposals, names, ramp_length):
    """Insert the proposals into the event precedence graph; ``None`` if some zone admits neither order."""
    graph = _Precedence(references, zones, ramp_length)
    decided = [None] * len(zones)
    conflicts = []
    for strength, hi, lo, rule, q, hold in proposals:
        if hold:  # held for good: no event of this zone ever completes for the held robots
            decided[q] = ZoneDecision(zones[q], hi, lo, rule, hold)
            continue
        if graph.would_close_cycle(q, hi, lo):
            if graph.would_close_cycle(q, lo, hi):
                return None, None, None
            if strength == 0:
                conflicts.append(
                    (
                        hi,
                        lo,
                        f"robots {names[hi]} and {names[lo]}: the forced order ({rule}) contradicts stronger decisions",
                    )
                )
            hi, lo, rule = lo, hi, rule + "; reversed to keep the precedence graph acyclic"
        graph.add(q, hi, lo)
        decided[q] = ZoneDecision(zones[q], hi, lo, rule)
    return decided, graph, conflicts


def _robot_order(zones, proposals, n, tie_rank, names):
    """One total order of robots consistent with the proposals (reversing those that close a cycle)."""
    import heapq

    succ = [set() for _ in range(n)]  # edges hi -> lo

    def reaches(a, b):
        seen, stack = {a}, [a]
        while stack:
            u = stack.pop()
            if u == b:
                return True
            for w in succ[u]:
                if w not in seen:
                    seen.add(w)
                    stack.append(w)
        return False

    conflicts, decided = [], [None] * len(zones)
    for strength, hi, lo, rule, q, hold in proposals:
        if hold:
            decided[q] = (hi, lo, rule, hold)
            continue
        if lo not in succ[hi] and reaches(lo, hi):
            if strength == 0:
                conflicts.append(
                    (
                        hi,
                        lo,
                        f"robots {names[hi]} and {names[lo]}: the forced order ({rule}) contradicts stronger decisions",
                    )
                )
            hi, lo, rule = lo, hi, rule + "; reversed to keep the priority order of robots acyclic"
        succ[hi].add(lo)
        decided[q] = (hi, lo, rule, ())
    indeg = np.zeros(n, dtype=int)
    for u in range(n):
        for w in succ[u]:
            indeg[w] += 1
    heap = [(int(tie_rank[u]), u) for u in range(n) if indeg[u] == 0]
    heapq.heapify(heap)
    rank, k = np.empty(n, dtype=int), 0
    while heap:
        _, u = heapq.heappop(heap)
        rank[u], k = k, k + 1
        for w in sorted(succ[u]):
            indeg[w] -= 1
            if indeg[w] == 0:
                heapq.heappush(heap, (int(tie_rank[w]), w))
    out = []
    for q, (hi, lo, rule, hold) in enumerate(decided):
        if rank[hi] > rank[lo] and not hold:
            hi, lo, rule = lo, hi, rule + "; reversed by the total order"
        out.append(ZoneDecision(zones[q], hi, lo, rule + " (total order of robots)", hold))
    return out, conflicts


def plan(
    references,
    diameter: float,
    rho,
    sample_time: float,
    duration: float,
    gamma: float,
    a_brake,
    tie_rank,
    h: float | None = None,
    ranks=None,
    faults=None,
) -> Plan:
    """The planned coordination of a fleet: zones, order, rate table.

    Parameters
    ----------
    references : FleetReferences
    diameter : float
        D [m].
    rho : ndarray, shape (n,)
        Tube radii [m] (:func:`toolkit.verify.safety.tube_radius`).
    sample_time, duration : float
        T and the run's duration [s].
    gamma : float
        Smallest penalty threshold [m].
    a_brake : ndarray, shape (n,)
        Acceleration each robot's reference may use to stop and restart [m/s^2].
    tie_rank : ndarray of int, shape (n,)
    h : float, optional
        Path sampling step [m] (default 0.01, 0.025 for very long fleets).
    ranks : ndarray of int, shape (n,), optional
        Explicit priorities (0 highest) instead of the rules.
    faults : FaultSchedule, optional
        Declared faults: a stopped robot's clock stops with it (it stays an obstacle in its zones), a slowed
        robot's clock runs at the delivered fraction (:func:`toolkit.fleet.planclock.fault_multipliers`).

    Returns
    -------
    Plan
    """
    v_top = np.array([float(np.max(r.profile.v)) for r in references.robots])
    if h is None:
        h = 0.01 if float(np.sum(references.length)) < 500.0 else 0.025
    clearance = zone_clearance(v_top, sample_time)
    zones = conflict_zones(references, diameter, rho, clearance, h)
    a_brake = np.asarray(a_brake, dtype=float)
    ramp_length = max(gamma, 2 * float(np.max(v_top)) ** 2 / float(np.min(a_brake)))
    decisions, graph, conflicts = order_zones(
        references, zones, np.asarray(tie_rank), ramp_length=ramp_length, ranks=ranks
    )
    if len(decisions):
        lo = np.array([d.lo for d in decisions], dtype=np.intp)
        hi = np.array([d.hi for d in decisions], dtype=np.intp)
        b_hi = np.array([d.zone.b_i if d.hi == d.zone.i else d.zone.b_j for d in decisions])
        gamma_z = stopping_length(gamma, v_top[lo], a_brake[lo])
        # One ramp length for the fleet (the precedence graph's "has left"), so the release never
        # exceeds a_brake: 2 v_lo v_hi / l <= a.
        ramp = np.maximum(np.minimum(ramp_length, references.length[hi] - b_hi), 1e-6)
    else:
        gamma_z = ramp = np.zeros(0)
    K = int(round(duration / sample_time))
    mult = fault_multipliers(faults, references.n, sample_time)
    rates, tau, S, extra = planned_clock_rates(references, decisions, gamma_z, ramp, sample_time, K, mult, extend=True)
    held, finish, blocked_by = held_for_good(references, decisions, extra, sample_time, mult)
    return Plan(
        zones,
        decisions,
        tuple(graph.path_edges + graph.decision_edges),
        rates,
        gamma_z,
        ramp,
        conflicts,
        held,
        finish,
        blocked_by,
    )


def zone_reach(diameter: float, h: float, clearance: float) -> float:
    """``D + 2 h + c`` [m]: the reach of a zone before the tubes (``R_ij`` minus ``rho_i + rho_j``)."""
    return diameter + 2 * h + clearance


def hold_point(first: int, step: float) -> float:
    """The hold point [m]: the last path sample before the zone's first sample ``first`` (``-step`` at the start)."""
    return float((first - 1) * step)


def zone_clearance(v_top, sample_time: float) -> float:
    """The clearance ``c = max v T + 2 mm`` added to the reach of every zone [m] (module docstring)."""
    return float(np.max(v_top)) * sample_time + 0.002


def stopping_length(gamma: float, v_lo, a_lo):
    """``gamma_Z = max(gamma, 2 v_lo^2 / a_lo)`` [m]: braking to the hold point within the robot's acceleration."""
    return np.maximum(gamma, 2 * np.asarray(v_lo) ** 2 / np.asarray(a_lo))
