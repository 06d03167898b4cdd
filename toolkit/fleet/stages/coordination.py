"""Collision-free coordination (Section IV): distances (29), priorities, penalties (30)-(31).

Only the robot of lower priority in a pair is penalised:
``v_ref,i = v_des,i * prod_{j higher than i, within reach} delta_gamma(Delta_ij)``.
Eq. (31) is written as a product over all ``j != i``, but the text around (30)
penalises only the lower-priority robot; penalising both robots of a pair
deadlocks them (both stop when ``Delta <= 0``), so the product runs over the
robots of higher priority.

Priorities are explicit ranks, or decided per encounter by the paper's rules:
(ii) no overtaking: a follower on the same lane ranks below the robot ahead
(one-way lanes, rule (i), make every same-lane pair a leader/follower pair);
(iii) at a crossing the robot coming from the right goes first; otherwise the
shorter remaining distance to the target goes first. Beyond the paper: a robot
that has finished its path is an obstacle, not a competitor (the moving robot
yields to it); a tie that the rules cannot break (equal remaining distance,
e.g. two finished robots at 0 m) is broken deterministically by the tie-break
order (file order, or ``coordination.tie_break``) and recorded, never an error.
A decision is latched for the whole encounter: it is kept while the pair stays
within ``gamma + hysteresis`` (see :func:`rule_lower`), so measurement noise on a
pair jittering around ``Delta = gamma`` cannot re-rank it.

Neighbours are found with a Verlet list: pairs within ``reach + skin`` from a
k-d tree, rebuilt only when some robot may have moved ``skin / 2``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from toolkit.model.shaping import penalty

__all__ = [
    "distances_to_collision",
    "pair_count",
    "NeighbourList",
    "RulePriorities",
    "coordination_penalty",
    "rule_lower",
    "FINISHED_TOLERANCE",
    "Coordinator",
    "Uncoordinated",
    "FeedbackCoordinator",
    "PlannedCoordinator",
]

# Remaining path below which a robot counts as finished [m] (its reference clock reached the end).
FINISHED_TOLERANCE = 1e-9

_count = np.count_nonzero  # a C call, several times cheaper than ndarray.any() on small arrays


def pair_count(n: int) -> int:
    """Number of distances E = n (n - 1) / 2 (28)."""
    return n * (n - 1) // 2


def distances_to_collision(x, y, D, i=None, j=None):
    """Distances to collision (29): ``Delta_ij = |p_i - p_j| - D``.

    Parameters
    ----------
    x, y : ndarray, shape (n,)
        Robot positions [m].
    D : float
        Robot diameter [m].
    i, j : ndarray of int, optional
        Pairs; default all ``i < j`` (E of them, in ``np.triu_indices`` order).

    Returns
    -------
    ndarray, shape (E,)
    """
    if i is None:
        i, j = np.triu_indices(len(x), k=1)
    return np.hypot(x[i] - x[j], y[i] - y[j]) - D


class NeighbourList:
    """Candidate pairs within ``reach``, kept valid with a skin (Verlet list).

    Parameters
    ----------
    reach : float
        Centre distance below which a pair matters [m].
    skin : float
        Extra radius; the list is rebuilt once any robot moved ``skin / 2``.
    brute_force_below : int
        Below this many robots every pair is a candidate (no tree).
    """

    def __init__(self, reach: float, skin: float, brute_force_below: int = 64):
        self.reach, self.skin = float(reach), float(skin)
        self.brute = brute_force_below
        self._anchor = None
        self.i = self.j = np.zeros(0, dtype=np.intp)
        self.rebuilds = 0

    def update(self, x, y, find_pairs=None):
        """Candidate pairs ``(i, j)``, ``i < j``, sorted by ``(i, j)``, valid for the current positions.

        ``find_pairs(x, y, r)``, if given, returns the pairs at most ``r`` apart as arrays ``(i, j)`` sorted by
        ``(i, j)`` in place of the kd-tree (the compiled kernel's grid, :mod:`toolkit.fleet.kernel.grid`).
        """
        n = len(x)
        if n < self.brute:
            if self._anchor is None:
                self.i, self.j = np.triu_indices(n, k=1)
                self._anchor = True
            return self.i, self.j
        if self._anchor is not None:
            ax, ay = self._anchor
            d2 = np.subtract(x, ax)
            d2 *= d2
            dy = np.subtract(y, ay)
            dy *= dy
            d2 += dy  # (x - ax)^2 + (y - ay)^2 in place: the same values, no temporaries
            if np.maximum.reduce(d2) < (0.5 * self.skin) ** 2:
                return self.i, self.j
        r = self.reach + self.skin
        if find_pairs is not None:
            i, j = find_pairs(x, y, r)
            self.i, self.j = i.astype(np.intp), j.astype(np.intp)
        else:
            # the kd-tree's pairs, sorted by (i, j), on a cell grid: no import of scipy.spatial (0.5-1 s, more than
            # a 100-robot cftc check's dry run); the order does not depend on the search (the kernel's grid gives
            # the same list)
            from toolkit.fleet.stages.proximity import close_pairs

            pairs = close_pairs(x, y, r)
            self.i, self.j = pairs[:, 0].astype(np.intp), pairs[:, 1].astype(np.intp)
        self._anchor = (x.copy(), y.copy())
        self.rebuilds += 1
        return self.i, self.j


@dataclass
class RulePriorities:
    """Per-encounter priorities from the paper's rules, latched while the pair stays in reach.

    Parameters
    ----------
    names : tuple of str
        Robot names, for the decisions.
    lane_angle : float
        Headings within this angle [rad] and a lateral offset below ``lane_width``, measured across
        the bisector of the two headings (the same whichever robot comes first), make two robots
        "on the same lane"; the one behind along the bisector yields.
    lane_width : float
        [m].
    tie_break : tuple of str or None
        The order that breaks a tie the rules cannot (first wins); None: the file order of ``names``.
    """

    names: tuple
    lane_angle: float = np.radians(30.0)
    lane_width: float = 0.07
    tie_break: tuple | None = None

    def __post_init__(self):
        # Tie-break rank of every robot: position in ``tie_break`` (names, first wins), else file order.
        order = list(self.names) if self.tie_break is None else [str(n) for n in self.tie_break]
        pos = {name: k for k, name in enumerate(order)}
        self._tie_rank = np.array([pos.get(name, len(order) + k) for k, name in enumerate(self.names)])
        self._keys = np.zeros(0, dtype=np.int64)
        self._lower = np.zeros(0, dtype=np.intp)
        self.decisions = []  # (time, lower, higher, rule), for the report

    def lower_of(self, i, j, x, y, th, remaining, t: float):
        """For each pair ``(i, j)`` in reach, the index of the robot to penalise."""
        n = len(x)
        keys = i.astype(np.int64) * n + j
        known = _member(keys, self._keys)
        lower = np.empty(len(i), dtype=np.intp)
        if known.any():
            pos = np.searchsorted(self._keys, keys[known])
            lower[known] = self._lower[pos]
        new = ~known
        if new.any():
            lower[new] = self._decide(i[new], j[new], x, y, th, remaining, t)
        order = np.argsort(keys)
        self._keys, self._lower = keys[order], lower[order]  # forget pairs out of reach
        return lower

    def _decide(self, i, j, x, y, th, remaining, t):
        hx_i, hy_i, hx_j, hy_j = np.cos(th[i]), np.sin(th[i]), np.cos(th[j]), np.sin(th[j])
        dx, dy = x[j] - x[i], y[j] - y[i]
        cos_rel = hx_i * hx_j + hy_i * hy_j
        # The lane's direction is the bisector of the two headings, u = h_i + h_j: the lateral offset
        # |u x d| / |u| and who is ahead (the sign of u . d) are then the same whichever robot is called i (the
        # sums commute and d changes sign exactly), so the rule never depends on the file order. The offset is
        # compared as |u x d| < w |u| (no division: |u| = 0 only for opposite headings, which share no lane).
        ux, uy = hx_i + hx_j, hy_i + hy_j
        along = ux * dx + uy * dy
        ahead_j = along > 0  # j is ahead of i along the lane
        same_lane = (cos_rel > np.cos(self.lane_angle)) & (
            np.abs(ux * dy - uy * dx) < self.lane_width * np.hypot(ux, uy)
        )
        # Crossing: j on i's right means cross(h_i, p_j - p_i) < 0.
        j_right_of_i = hx_i * dy - hy_i * dx < 0
        i_right_of_j = hx_j * (-dy) - hy_j * (-dx) < 0
        right_decides = j_right_of_i != i_right_of_j
        rem_i, rem_j = remaining[i], remaining[j]
        fin_i, fin_j = rem_i <= FINISHED_TOLERANCE, rem_j <= FINISHED_TOLERANCE
        one_finished = fin_i != fin_j
        # A tie: abreast on one lane (neither is ahead), or a meeting no rule decides with equal remaining paths.
        tie = (same_lane & (along == 0)) | (~same_lane & ~right_decides & (np.abs(rem_i - rem_j) <= 1e-9))
        # The robot later in the tie-break order yields; both finished: nobody moves, the choice is moot.
        tie_lower = np.where(self._tie_rank[i] > self._tie_rank[j], i, j)
        lower = np.where(
            same_lane,
            np.where(ahead_j, i, j),
            np.where(right_decides, np.where(j_right_of_i, i, j), np.where(rem_i < rem_j, j, i)),
        )
        lower = np.where(tie | (fin_i & fin_j), tie_lower, lower)
        # A finished robot is an obstacle: the moving robot yields to it, whatever the other rules say.
        lower = np.where(one_finished, np.where(fin_i, j, i), lower)
        tie_rule = "tie broken by file order" if self.tie_break is None else "tie broken by tie_break"
        rule = np.where(same_lane, "no overtaking", np.where(right_decides, "from the right", "shorter remaining"))
        rule = np.where(tie, tie_rule, rule)
        rule = np.where(one_finished, "finished robot is an obstacle", rule)
        for a, b, lo, r, moot in zip(i, j, lower, rule, fin_i & fin_j):
            if moot:  # two finished robots: nobody moves, there is nothing to decide or report
                continue
            hi = b if lo == a else a
            self.decisions.append((round(float(t), 6), self.names[lo], self.names[hi], str(r)))
        return lower


def _member(keys, sorted_keys):
    """``np.isin(keys, sorted_keys)`` for a sorted ``sorted_keys``, by binary search (isin sorts both, every step)."""
    if len(sorted_keys) == 0:
        return np.zeros(len(keys), dtype=bool)
    pos = np.minimum(np.searchsorted(sorted_keys, keys), len(sorted_keys) - 1)
    return sorted_keys[pos] == keys


def coordination_penalty(x, y, D, gamma, i, j, lower, n):
    """The product (31) for every robot, penalising only the lower-priority robot of each pair.

    Parameters
    ----------
    x, y : ndarray, shape (n,)
        Measured positions [m].
    D, gamma : float
        Diameter and threshold [m].
    i, j : ndarray of int, shape (m,)
        Candidate pairs.
    lower : ndarray of int, shape (m,)
        The robot to penalise in each pair.
    n : int
        Number of robots.

    Returns
    -------
    factor : ndarray, shape (n,)
        ``prod delta_gamma(Delta_ij)`` over the robots of higher priority; 1 where none is in reach.
    delta : ndarray, shape (m,)
        Distances to collision of the pairs.
    """
    delta = distances_to_collision(x, y, D, i, j)
    factor = np.ones(n)
    near = delta < gamma
    if near.any():
        np.multiply.at(factor, lower[near], penalty(delta[near], gamma))
    return factor, delta


def rule_lower(
    rules: RulePriorities, i, j, x, y, th, remaining, t: float, D: float, gamma: float, hysteresis: float | None = None
):
    """The robot to penalise in each candidate pair, from latched rule decisions (Section IV, with hysteresis).

    A pair enters an encounter when ``Delta_ij < gamma`` (29) and leaves it only once
    ``Delta_ij >= gamma + hysteresis``; the decision made on entry is kept for the whole encounter.
    Pairs outside an encounter get a placeholder (they are not penalised: ``delta_gamma = 1`` there).

    Parameters
    ----------
    rules : RulePriorities
    i, j : ndarray of int, shape (m,)
        Candidate pairs.
    x, y, th : ndarray, shape (n,)
        Poses used by the rules [m, m, rad].
    remaining : ndarray, shape (n,)
        Remaining path length of every robot [m]; ``<= FINISHED_TOLERANCE`` means finished.
    t : float
        Time [s], for the decisions.
    D, gamma : float
        Diameter and threshold [m].
    hysteresis : float, optional
        Extra distance before an encounter ends [m]; default ``gamma / 2``.

    Returns
    -------
    ndarray of int, shape (m,)
    """
    h = 0.5 * gamma if hysteresis is None else float(hysteresis)
    lower = np.minimum(i, j)
    delta = distances_to_collision(x, y, D, i, j)
    keys = i.astype(np.int64) * len(x) + j
    latched = _member(keys, rules._keys)
    engaged = (delta < gamma) | (latched & (delta < gamma + h))
    if engaged.any():
        lower[engaged] = rules.lower_of(i[engaged], j[engaged], x, y, th, remaining, t)
    else:
        rules.lower_of(i[:0], j[:0], x, y, th, remaining, t)
    return lower


# ---------------------------------------------------------------- the coordinate stage of the loop
class Coordinator(Protocol):
    """The coordinate stage: measured poses -> clock rates ``P`` of shape (n,) in [0, 1].

    ``coordinate(memory, k, t, xm, ym, thm, s, i, j, delta) -> (memory', P)`` with the candidate pairs
    ``(i, j)`` and their *measured* distances to collision ``delta`` (29).
    """

    def start(self) -> object: ...

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta) -> tuple: ...


class Uncoordinated:
    """Every clock runs at rate 1 (no penalties).

    Parameters
    ----------
    n : int
        Number of robots.
    """

    def __init__(self, n):
        self.ones = np.ones(n)

    def start(self):
        return None

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta):
        return None, self.ones


class FeedbackCoordinator:
    """The paper's feedback coordination: the penalty product (31) over the robots of higher priority.

    Parameters
    ----------
    D, gamma : float
        Diameter and penalty threshold [m].
    n : int
    ranks : ndarray of int, shape (n,), or None
        Explicit priorities (0 highest).
    rules : RulePriorities or None
        The paper's rules (used when ``ranks`` is None), latched per encounter.
    remaining : callable
        ``remaining(s) -> path length left`` [m], for the rules.
    """

    def __init__(self, D, gamma, n, ranks=None, rules=None, remaining=None):
        self.D, self.gamma, self.n = float(D), float(gamma), n
        self.ranks, self.rules, self.remaining = ranks, rules, remaining
        self._pairs, self._lower = (None, None), None
        self._ones = np.ones(n)

    def start(self):
        return self.rules

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta):
        factor = self._ones.copy()
        if not len(i):
            return memory, factor
        near = delta < self.gamma
        if self.ranks is not None:
            # The neighbour list hands back the same pair arrays until it is rebuilt: decide once per list.
            if i is not self._pairs[0] or j is not self._pairs[1]:
                self._pairs, self._lower = (i, j), np.where(self.ranks[i] > self.ranks[j], i, j)
            lower = self._lower
        else:
            # Rule decisions latched per encounter, with hysteresis; ties broken deterministically.
            lower = rule_lower(memory, i, j, xm, ym, thm, self.remaining(s), t, self.D, self.gamma)
        if _count(near):
            np.multiply.at(factor, lower[near], penalty(delta[near], self.gamma))
        return memory, factor


class PlannedCoordinator:
    """Planned coordination: the clock rates ``clock_rates[k]`` of a table of shape (K, n), computed before the run.

    Parameters
    ----------
    clock_rates : ndarray, shape (K, n)
        The clock rate of robot i during sample k, in [0, 1] (in place of the feedback penalty).
    """

    def __init__(self, clock_rates):
        self.rates = np.asarray(clock_rates, dtype=float)

    def start(self):
        return None

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta):
        return None, self.rates[k]
