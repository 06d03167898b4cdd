"""Seeded generator of rule-abiding random fleets (INTERFACES item 6).

Warehouse rules, as a new user would design a fleet: every robot drives its own
one-way lane (a line, or line-arc-line) across a square floor; lanes may cross
but never share a stretch (rule (i), one robot per lane and direction, so no
head-on lane and no overtaking); depots (start and end poses) lie outside the
square and off every other lane; profiles are feasible for Theorem 1 (constant
speed below ``v_max`` with an acceleration limit, arc radii large enough for
(18c)). Same seed, same fleet (``numpy.random.default_rng``).
"""

from __future__ import annotations

import math

import numpy as np

from toolkit.paths.chain import Arc, Line, Path

__all__ = ["random_fleet", "DEPOT_CLEARANCE"]

# Depots keep this far [m] from every other lane: D plus two tubes of ~4 cm plus room to spare.
DEPOT_CLEARANCE = 0.2
_SHARED = 0.12  # two lanes closer than this [m] ...
_MAX_SHARED = 0.5  # ... over more than this length [m] would share a stretch: rejected


def _exit_length(x, y, th, lo, hi):
    """Distance along heading ``th`` from (x, y) until the point leaves the square [lo, hi]^2 (0 if outside)."""
    c, s = math.cos(th), math.sin(th)
    ts = []
    for p, d in ((x, c), (y, s)):
        if abs(d) > 1e-12:
            ts.append(max((lo - p) / d, (hi - p) / d))
    return max(0.0, min(ts)) if ts else 0.0


def _lane(rng, side: float, margin: float):
    """One lane: from a depot outside one edge, across the square, to a depot outside."""
    edge = int(rng.integers(4))
    u = rng.uniform(0.15, 0.85) * side
    inward = [math.pi / 2, math.pi, -math.pi / 2, 0.0][edge]  # bottom, right, top, left edges
    entry = [(u, 0.0), (side, u), (u, side), (0.0, u)][edge]
    th0 = th = inward + math.radians(rng.uniform(-25.0, 25.0))
    x0, y0 = entry[0] - margin * math.cos(th), entry[1] - margin * math.sin(th)
    l1 = margin + rng.uniform(0.2, 0.6) * side
    segs = [Line(l1)]
    x, y = x0 + l1 * math.cos(th), y0 + l1 * math.sin(th)
    if rng.random() < 0.6:
        r = rng.uniform(0.3, 0.8)
        ang = math.radians(rng.uniform(20.0, 70.0)) * (1 if rng.random() < 0.5 else -1)
        segs.append(Arc(r, ang))
        x, y, th = Path((x0, y0, th0), segs).end_pose
    segs.append(Line(max(_exit_length(x, y, th, -margin, side + margin), 0.05)))
    return Path((x0, y0, th0), segs)


def _samples(path, h=0.02):
    s = np.linspace(0.0, path.length, max(int(path.length / h), 2) + 1)
    x, y, _ = path.pose(s)
    return np.column_stack([x, y]), path.length / (len(s) - 1)


def _compatible(p, others, D):
    """Rule checks of a new lane against the accepted ones (crossing only, depots off lanes)."""
    from scipy.spatial import cKDTree

    pts, hp = _samples(p)
    ends = np.array([pts[0], pts[-1]])
    for q in others:
        qp, hq = _samples(q)
        tq = cKDTree(qp)
        if np.min(tq.query(ends)[0]) < DEPOT_CLEARANCE:
            return False
        q_ends = np.array([qp[0], qp[-1]])
        if np.min(cKDTree(pts).query(q_ends)[0]) < DEPOT_CLEARANCE:
            return False
        near = tq.query(pts)[0] < _SHARED
        if np.count_nonzero(near) * hp > _MAX_SHARED:
            return False
    return True


def _plain(obj):
    """Plain Python numbers (YAML and JSON safe), rounded to 12 digits so files are stable."""
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, (float, np.floating)):
        return round(float(obj), 12)
    return obj


def random_fleet(
    seed: int,
    robots=(4, 10),
    side: float = 2.0,
    method: str = "feedback",
    gamma: float = 0.1,
    speeds=(0.03, 0.08),
    a_max: float = 0.05,
    start_times=(0.0, 8.0),
    max_tries: int = 400,
) -> dict:
    """A random rule-abiding fleet as a scenario dict (accepted by ``scenario_from_dict``).

    Parameters
    ----------
    seed : int
        Seed of ``numpy.random.default_rng``; same seed, same scenario.
    robots : int or (int, int)
        Number of robots, or the inclusive range it is drawn from.
    side : float
        Side of the square floor [m].
    method : {"feedback", "planned"}
        ``coordination.method`` of the scenario.
    gamma : float
        Penalty threshold [m].
    speeds : (float, float)
        Range of the constant desired speeds [m/s] (below the paper's v_max = 0.1).
    a_max : float
        Profile acceleration limit [m/s^2].
    start_times : (float, float)
        Range of the start times [s].
    max_tries : int
        Lane draws before giving up on a robot (the fleet is then smaller).

    Returns
    -------
    dict
    """
    rng = np.random.default_rng(seed)
    n = int(robots) if np.isscalar(robots) else int(rng.integers(robots[0], robots[1] + 1))
    D = 0.07
    lanes = []
    tries = 0
    while len(lanes) < n and tries < max_tries:
        tries += 1
        p = _lane(rng, side, margin=0.3)
        if _compatible(p, lanes, D):
            lanes.append(p)
    items, finish = [], []
    for k, p in enumerate(lanes):
        v = float(np.round(rng.uniform(*speeds), 4))
        t0 = float(np.round(rng.uniform(*start_times), 2))
        off = [
            float(np.round(rng.uniform(-0.02, 0.02), 4)),
            float(np.round(rng.uniform(-0.02, 0.02), 4)),
            float(np.round(rng.uniform(-10.0, 10.0), 2)),
        ]
        d = _plain(p.to_dict())
        items.append(
            {
                "name": f"r{k + 1}",
                "path": d,
                "profile": {"constant": v, "a_max": a_max},
                "start_time": t0,
                "offset": off,
            }
        )
        finish.append(t0 + p.length / v + 2 * v / a_max)
    duration = float(math.ceil(1.6 * max(finish) + 10.0))
    return {
        "name": f"random-{seed}",
        "description": f"Rule-abiding random fleet (seed {seed}): {len(items)} robots on "
        f"one-way crossing lanes in a {side:g} m square, depots off the lanes.",
        "robot": {"diameter": D, "v_max": 0.1, "omega_max": 2.0},
        "sample_time": 0.04,
        "duration": duration,
        "coordination": {"enabled": True, "method": method, "gamma": gamma, "priorities": "rules"},
        "robots": items,
    }
