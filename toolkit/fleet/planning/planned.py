"""Planned coordination (beyond the paper): penalties on the references, fixed before the run.

The paper's penalties (30)-(31) act on *measured* distances, so the coordinated
references depend on the tracking errors and are only known after the run. Here
the penalty acts on the reference clocks, computed from the references
themselves, so the coordinated references are a table fixed before the fleet
moves (``FleetSetup.clock_rates``, which the loop reads in place of the penalty) and Theorem 1's hypotheses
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

*Mutual exclusion, with a hold point that moves.* In every zone the robot of lower
priority (``lo``) must stay out of the zone's close pairs while the higher robot
(``hi``) is in them. Its clock rate is multiplied by ``delta_gamma(Delta_Z)`` (the
penalty (12), a member of ``P_gamma``) with the argument

    ``Delta_Z(t) = max(H_Z(s_hi(t)) - s_lo(t), 0) + gamma_Z min(1, max(0, s_hi(t) - b_hi) / l_Z)``.

``H_Z`` is lo's hold point as a function of hi's progress
(:func:`toolkit.fleet.planning.zones.moving_hold`): ``a_lo`` while hi is short of its stretch,
then, as hi moves through it, the last sample of lo short of every sample of lo that
is within ``R_ij`` of hi's current or any later sample (the lower edge of the zone in
the pair's coordination diagram), grown at most ``slope`` metres per metre of hi.
So lo may already move into its stretch behind a hi that is leaving it, and a
reference of lo short of ``H_Z`` is at least ``R_ij - h`` from hi, as one outside the
zone is. While hi has not left its interval the second term is 0 and ``Delta_Z`` is
the distance to the hold point; ``delta_gamma`` vanishes like ``Delta^3`` there, so
the reference approaches the hold point and never reaches it (a sampled clock cannot
jump over it either: one sample advances at most ``2 v T Delta / gamma_Z < Delta``
when ``2 v T < gamma_Z``). Once hi is out the second term grows *continuously* from 0
to ``gamma_Z`` over ``l_Z`` metres of hi's progress, so the release is continuous in
time and, after it, ``Delta_Z >= gamma_Z`` for ever: the zone is cleared.

*Stopping distance and release under a_max.* ``v_ref = v_des delta_gamma(Delta)``.
Braking toward a fixed hold point (``dDelta/dt = -v_ref``) decelerates at
``v_des^2 delta delta' <= 1.2606 v_des^2 / gamma_Z`` (the largest value of
``gamma delta delta'`` for (12), :data:`PENALTY_BRAKE`), the release accelerates at
most at ``2 v_lo v_hi / l_Z`` and the moving hold point at ``2 slope v_lo v_hi /
gamma_Z``. ``gamma_Z = max(gamma, 1.2606 v_lo^2 / a_lo)``, ``l_Z = min(2 v_lo v_hi /
a_lo, l, L_hi - b_hi)`` and ``slope = min(1, a_lo gamma_Z / (2 v_lo v_hi))`` keep all
three within lo's acceleration (its profile's largest |a|) whenever hi's path is long
enough after the zone; the coordinated references are checked against ``a_ref_max``
anyway.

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
only simultaneous arrivals can, and those are the ones reversed. The event "hi
leaves" sits at ``b_hi + l`` with one fleet-wide ``l = max(gamma, 2 v_max^2 / a_min)
>= l_Z``, so a release never ends later than the graph says; a robot held behind a
moving hold point is at or past its "enter" event and waits for a "leave" event that
is not done, so a wait-for cycle would again be a cycle of the graph.

*A faster order.* For fleets of up to :data:`SEARCH_MAX_ROBOTS` robots without
explicit priorities, :func:`toolkit.fleet.planning.ordering.improve_order` then reverses the
decisions that no rule forces, while the planned makespan shrinks and the graph
stays acyclic (a bounded, deterministic local search).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from toolkit.fleet.planning.clock import fault_multipliers, held_for_good, planned_clock_rates
from toolkit.fleet.planning.ordering import improve_order
from toolkit.fleet.planning.precedence import _Precedence
from toolkit.fleet.planning.zones import (
    ConflictZone,
    conflict_zones,
    hold_point,
    moving_hold,
    zone_clearance,
    zone_reach,
)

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
    "moving_hold",
    "same_direction",
]


@dataclass(frozen=True)
class ZoneDecision:
    """Who goes first through a zone, and why.

    Parameters
    ----------
    zone : ConflictZone
    hi, lo : int
        The robot that goes first and the one that waits (fleet indices).
    rule : str
        The rule that decided, in words.
    hold : tuple of int
        Robots held at their hold points for good (a conflict no order resolves).
    advance : tuple or None
        ``lo``'s moving hold point as a function of ``hi``'s arc length (:func:`moving_hold`): ``(s0, step, nodes)``.
    """

    zone: ConflictZone
    hi: int
    lo: int
    rule: str
    hold: tuple = ()  # robots held at their hold points for good (a conflict no order resolves)
    # lo's moving hold point as a function of hi's arc length (:func:`moving_hold`): (s0, step, nodes)
    advance: tuple | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Plan:
    """The planned coordination of a fleet.

    Parameters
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


def same_direction(references, z: ConflictZone) -> bool:
    """Do the two robots drive their stretches of zone ``z`` in the same direction (within 30 degrees, at their
    middles)? A shared lane driven one behind the other: following, not crossing."""
    _, _, th_i = references.robots[z.i].path.pose(np.array(0.5 * (max(z.a_i, 0.0) + z.b_i)))
    _, _, th_j = references.robots[z.j].path.pose(np.array(0.5 * (max(z.a_j, 0.0) + z.b_j)))
    return bool(np.cos(float(th_i) - float(th_j)) > np.cos(np.radians(30.0)))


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
    decided, parked = _no_passing(decided, names)
    if parked or graph is None:
        graph = _graph_of(references, zones, ramp_length, decided)
    return tuple(decided), graph, tuple(conflicts + more + parked)


def _no_passing(decisions, names):
    """Hold both robots of every decision whose waiting robot starts inside the zone (in the other's lane).

    A robot that starts inside a zone cannot wait outside it: only a decision reversed to keep the graph acyclic
    (or by the fallback order) can make it wait, and the robot going first would then drive past it. Both are
    held for good instead, the first one at its hold point, outside the zone (outside the other's lane), the
    other where it stands: a conflict reported before the run, and a forced run that ends in a deadlock, not a
    collision.
    """
    out, parked = [], []
    for d in decisions:
        z = d.zone
        if not d.hold and _starts_inside(z, d.lo):
            why = (
                f"robots {names[d.hi]} and {names[d.lo]}: robot {names[d.lo]} starts inside robot {names[d.hi]}'s "
                f"lane and may not wait there ({d.rule})"
            )
            parked.append((d.hi, d.lo, why))
            d = replace(d, rule=why + "; both held at their hold points", hold=(d.hi, d.lo))
        out.append(d)
    return out, parked


def _graph_of(references, zones, ramp_length, decisions, check: bool = False):
    """The event precedence graph of ``decisions`` (held-for-good zones add no edge); with ``check``, ``None``
    as soon as a decision would close a cycle."""
    graph = _Precedence(references, zones, ramp_length)
    for q, d in enumerate(decisions):
        if d.hold:
            continue
        if check and graph.would_close_cycle(q, d.hi, d.lo):
            return None
        graph.add(q, d.hi, d.lo)
    return graph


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


SEARCH_STEP = 0.5  # time step [s] of the clock tables the order search compares (the plan is timed at T)
SEARCH_MAX_ROBOTS = 32  # larger fleets keep the rules' order (each evaluation is a whole clock table)


class _Timing:
    """Stopping lengths, release ramps and moving hold points of a set of decisions (see :func:`plan`)."""

    def __init__(self, references, v_top, a_brake, gamma, ramp_length, fixed=frozenset()):
        self.refs, self.v_top, self.a, self.gamma, self.l = references, v_top, a_brake, gamma, ramp_length
        self.fixed = fixed  # robots whose zones keep the fixed hold point

    def __call__(self, decisions):
        if not len(decisions):
            return tuple(decisions), np.zeros(0), np.zeros(0)
        v_top, a_brake = self.v_top, self.a
        lo = np.array([d.lo for d in decisions], dtype=np.intp)
        hi = np.array([d.hi for d in decisions], dtype=np.intp)
        b_hi = np.array([d.zone.b_i if d.hi == d.zone.i else d.zone.b_j for d in decisions])
        gamma_z = stopping_length(self.gamma, v_top[lo], a_brake[lo])
        # The release of each zone within lo's acceleration: 2 v_lo v_hi / l_Z <= a_lo. The precedence graph's
        # "has left" keeps the fleet-wide ramp_length >= l_Z, so a release never ends later than the graph says.
        ramp = np.maximum(
            np.minimum(np.minimum(self.l, 2.0 * v_top[lo] * v_top[hi] / a_brake[lo]), self.refs.length[hi] - b_hi),
            1e-6,
        )
        fixed = np.array([d.hi in self.fixed or d.lo in self.fixed for d in decisions], dtype=bool)
        if fixed.any():
            # A robot that may leave its tube: the wider margins of a fixed hold point, braking over 2 v^2 / a
            # and the fleet-wide release ramp (room for a robot that lags its reference, not a proof).
            gamma_z = np.where(fixed, np.maximum(gamma_z, 2.0 * v_top[lo] ** 2 / a_brake[lo]), gamma_z)
            ramp = np.where(fixed, np.maximum(np.minimum(self.l, self.refs.length[hi] - b_hi), 1e-6), ramp)
        # lo's hold point follows hi through the zone (moving_hold) at a slope that keeps the release within
        # lo's acceleration: d v_lo / dt <= v_lo (2 / gamma_Z) slope v_hi <= a_lo.
        slope = np.minimum(1.0, a_brake[lo] * gamma_z / (2.0 * v_top[lo] * np.maximum(v_top[hi], 1e-12)))
        # Following on a shared lane: a hold point that grows slower than hi moves falls behind for good (the lag
        # grows with the lane's length), so lo follows at slope 1; its acceleration is then at most
        # v_lo max(delta') v_hi, which the check of the coordinated references bounds by a_ref_max.
        follow = np.array([same_direction(self.refs, d.zone) for d in decisions], dtype=bool)
        slope = np.where(follow, 1.0, slope)
        decisions = tuple(
            d if d.hold or d.zone.near_i is None or f else replace(d, advance=moving_hold(d.zone, d.hi, float(c)))
            for d, c, f in zip(decisions, slope, fixed)
        )
        return decisions, gamma_z, ramp


def sampling_step(total_length: float) -> float:
    """The path sampling step of :func:`plan` [m]: 0.01 below 500 m of paths in all, 0.025 from 500 m on (the
    zones' sample count, and so the planning time, stays bounded for very long fleets)."""
    return 0.01 if total_length < 500.0 else 0.025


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
    search: bool = True,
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
        robot's clock runs at the delivered fraction (:func:`toolkit.fleet.planning.clock.fault_multipliers`).
    search : bool
        Improve the rules' order for a shorter makespan (:mod:`toolkit.fleet.planning.ordering`); never with ``ranks``.

    Returns
    -------
    Plan
    """
    v_top = np.array([float(np.max(r.profile.v)) for r in references.robots])
    if h is None:
        h = sampling_step(float(np.sum(references.length)))
    clearance = zone_clearance(v_top, sample_time)
    zones = conflict_zones(references, diameter, rho, clearance, h)
    a_brake = np.asarray(a_brake, dtype=float)
    ramp_length = max(gamma, 2 * float(np.max(v_top)) ** 2 / float(np.min(a_brake)))
    decisions, graph, conflicts = order_zones(
        references, zones, np.asarray(tie_rank), ramp_length=ramp_length, ranks=ranks
    )
    # A robot with a declared blind fault may leave its tube (it drives on stale measurements): its zones keep
    # the fixed hold point, which keeps the zone's whole stretch between the two, not only the tubes' margin.
    blind = frozenset(f.robot for f in faults.faults if f.kind == "blind") if faults is not None else frozenset()
    timing = _Timing(references, v_top, a_brake, gamma, ramp_length, blind)
    if ranks is None and search and len(decisions) and references.n <= SEARCH_MAX_ROBOTS:
        length = references.length
        flippable = [
            not d.hold
            and not any(_starts_inside(d.zone, r) or _ends_inside(d.zone, r, length) for r in (d.zone.i, d.zone.j))
            for d in decisions
        ]
        T_c = max(float(sample_time), SEARCH_STEP)
        K_c = int(round(duration / T_c))
        mult_c = fault_multipliers(faults, references.n, T_c)

        def evaluate(ds):
            ds, gz, rp = timing(ds)
            return planned_clock_rates(references, ds, gz, rp, T_c, K_c, mult_c, extend=True)[3]["finish"]

        def acyclic(ds):
            return _graph_of(references, zones, ramp_length, ds, check=True) is not None

        # No order finishes before the uncoordinated references do (on the search's grid, one step late at most).
        bound = float(np.max(references.start_time + references.duration)) + T_c + 1e-9
        decisions, _ = improve_order(decisions, flippable, evaluate, acyclic, bound=bound)
        graph = _graph_of(references, zones, ramp_length, decisions)
    decisions, gamma_z, ramp = timing(decisions)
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


# max over x of gamma delta_gamma(x) delta_gamma'(x) for the penalty (12): 1.26057633 at x = 0.6166 gamma, rounded up.
# A reference slowed by delta_gamma(Delta) toward a hold point (d Delta / dt = -v) decelerates at
# v_des^2 delta delta' <= PENALTY_BRAKE v_des^2 / gamma.
PENALTY_BRAKE = 1.2606


def stopping_length(gamma: float, v_lo, a_lo):
    """``gamma_Z = max(gamma, PENALTY_BRAKE v_lo^2 / a_lo)`` [m]: braking to the hold point within ``a_lo``."""
    return np.maximum(gamma, PENALTY_BRAKE * np.asarray(v_lo) ** 2 / np.asarray(a_lo))
