"""The event precedence graph of a plan (:mod:`toolkit.fleet.planning.planned`).

Nodes are "robot r enters / leaves its interval of zone q", ordered along each path by arc length; a
zone decision adds "hi leaves before lo enters". An acyclic graph means no deadlock (the planned
module's docstring gives the argument).
"""

from __future__ import annotations

import numpy as np

__all__ = []


def _times(references, robots, s):
    """Desired times at arc lengths ``s`` of ``robots`` (arrays of the same shape) [s]."""
    out = np.empty(len(s))
    for r in np.unique(robots):
        m = robots == r
        p = references.robots[r].profile
        out[m] = references.start_time[r] + np.interp(s[m], p.s, p.t)
    return out


class _Precedence:
    """Event precedence graph of a plan: nodes are "robot r enters / leaves its interval of zone q".

    Along each path the events are ordered by arc length (a reference never moves back); a zone
    decision adds "hi leaves before lo enters". The plan is deadlock-free when this graph is acyclic:
    then some pending event always has all its predecessors done, so some robot can move.
    Node ids: ``4 q + 0/1`` enter/leave of ``zones[q].i``, ``4 q + 2/3`` of ``zones[q].j``.

    Cycle checks prune with the desired times: path edges never go back in desired time, so a path
    from u to v can only visit nodes whose desired time is at most ``t(v) + W``, where ``W`` is the sum
    of the backward time steps of the decision edges added so far.
    """

    def __init__(self, references, zones, ramp_length: float):
        self.zones = tuple(zones)
        self.succ = {}
        self.time = {}
        rob, pos, node = [], [], []
        for q, z in enumerate(zones):
            for side, (r, a, b) in enumerate(((z.i, z.a_i, z.b_i), (z.j, z.a_j, z.b_j))):
                # "Leaves" means: has released the other robot fully (the end of the release ramp).
                b = min(b + ramp_length, float(references.length[r]))
                rob += [r, r]
                pos += [max(a, 0.0), b]
                node += [4 * q + 2 * side, 4 * q + 2 * side + 1]
        rob, pos, node = np.array(rob, dtype=np.intp), np.array(pos), np.array(node, dtype=np.intp)
        t = _times(references, rob, pos)
        self.time = dict(zip(node.tolist(), t.tolist()))
        self.path_edges = []
        order = np.lexsort((pos, rob))
        rob, pos, node = rob[order].tolist(), pos[order].tolist(), node[order].tolist()
        prev_group, group = [], []
        for k in range(len(rob)):
            if k and (rob[k] != rob[k - 1] or pos[k] > pos[k - 1]):
                if rob[k] == rob[k - 1]:
                    prev_group = group
                else:
                    prev_group = []
                group = []
            group.append(node[k])
            for u in prev_group:  # every event of the previous position precedes this one
                self._edge(u, node[k])
                self.path_edges.append((u, node[k]))
        self.back = 0.0
        self.decision_edges = []

    def _edge(self, u, v):
        self.succ.setdefault(u, []).append(v)

    @staticmethod
    def _nodes(q, hi, lo, z):
        side_hi = 0 if hi == z.i else 1
        side_lo = 0 if lo == z.i else 1
        return 4 * q + 2 * side_hi + 1, 4 * q + 2 * side_lo  # hi leaves, lo enters

    def would_close_cycle(self, q, hi, lo) -> bool:
        """Would "hi leaves zone q before lo enters it" close a cycle (does lo's entry reach hi's exit)?"""
        z = self._zone(q)
        x_hi, e_lo = self._nodes(q, hi, lo, z)
        limit = self.time[x_hi] + self.back + 1e-9
        seen, stack = {e_lo}, [e_lo]
        while stack:
            u = stack.pop()
            if u == x_hi:
                return True
            for w in self.succ.get(u, ()):
                if w not in seen and self.time[w] <= limit:
                    seen.add(w)
                    stack.append(w)
        return False

    def add(self, q, hi, lo):
        z = self._zone(q)
        x_hi, e_lo = self._nodes(q, hi, lo, z)
        self._edge(x_hi, e_lo)
        self.decision_edges.append((x_hi, e_lo))
        self.back += max(0.0, self.time[x_hi] - self.time[e_lo])

    def _zone(self, q):
        return self.zones[q]
