"""Seeded generator of rule-abiding random fleets (the benchmarks' and campaigns' fleets).

Warehouse rules, as a new user would design a fleet: every robot drives its own
one-way lane (a line, or line-arc-line) across a square floor; lanes may cross
but never share a stretch (rule (i), one robot per lane and direction, so no
head-on lane and no overtaking); depots (start and end poses) lie outside the
square and off every other lane; profiles are feasible for Theorem 1 (constant
speed below ``v_max`` with an acceleration limit, arc radii large enough for
(18c)). Same seed, same fleet (``numpy.random.default_rng``).

Options break the rules on purpose, to test the planned mode where it is hard:
``conflicts`` adds pairs of lanes that share a stretch head-on (each entering and
leaving it from its own side, depots off the other lane: plannable), pairs on one
lane in the same direction (a follower that stops short of the leader's end:
plannable, no overtaking), and now and then a lane driven the whole way both ways
(depots on each other's lane: unplannable, refused by ``simulate``); ``turns`` puts a
turn on the spot (up to 180 degrees) in the middle of some lanes; ``faults`` gives
some robots a declared stop, blind or slow fault.

Two fleets break the depot rule as users' fleets do: :func:`convoy_fleet` (robots one behind the other
on one lane, each driving the same length, so their goals keep the start spacing: following, faster
robots behind slower ones) and :func:`dense_fleet` (a row of parking slots 10 cm apart, each robot leaving
its slot straight, turning on the spot toward its goal slot in a second row 10 cm apart, driving there
and entering straight: every lane passes close to other robots' depots).
"""

from __future__ import annotations

import math

import numpy as np

from toolkit.paths.chain import Arc, Line, Path, Turn

__all__ = ["random_fleet", "convoy_fleet", "dense_fleet", "DEPOT_CLEARANCE"]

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


def _rotate(pose, phi, c):
    """``pose`` (x, y, theta) rotated by ``phi`` about the point ``c``."""
    x, y, th = pose
    cs, sn = math.cos(phi), math.sin(phi)
    return (c[0] + cs * x - sn * y, c[1] + sn * x + cs * y, th + phi)


def _headon_pair(rng, side):
    """Two lanes sharing a straight stretch head-on, each entering and leaving it from its own side.

    In a local frame the stretch is ``[-w/2, w/2] x {0}``; lane A comes from the lower left and leaves
    to the upper right, lane B is its mirror image about the y axis (so it drives the stretch westward,
    from the lower right to the upper left). The pair is rotated and placed at random.
    """
    w = rng.uniform(0.2, 0.5)
    ang = math.radians(rng.uniform(35.0, 60.0))
    r = rng.uniform(0.15, 0.3)
    l0 = rng.uniform(0.3, 0.5)
    # A's start: back from the stretch's west end through the arc and the first line.
    ex, ey = -w / 2 - r * math.sin(ang), -r * (1 - math.cos(ang))
    sx, sy = ex - l0 * math.cos(ang), ey - l0 * math.sin(ang)
    seg_a = [Line(l0), Arc(r, -ang), Line(w), Arc(r, ang), Line(l0)]
    seg_b = [Line(l0), Arc(r, ang), Line(w), Arc(r, -ang), Line(l0)]
    phi = rng.uniform(-math.pi, math.pi)
    c = (rng.uniform(0.35, 0.65) * side, rng.uniform(0.35, 0.65) * side)
    a = Path(_rotate((sx, sy, ang), phi, c), seg_a)
    b = Path(_rotate((-sx, sy, math.pi - ang), phi, c), seg_b)
    return [a, b]


def _follow_pair(rng, p):
    """A second lane on ``p`` in the same direction: starting 0.25-0.4 m behind, ending 0.25-0.4 m short."""
    back, short = rng.uniform(0.25, 0.4), rng.uniform(0.25, 0.4)
    x0, y0, th0 = p.start_pose if hasattr(p, "start_pose") else p.pose(np.array([0.0]))
    segs = list(p.segments)
    if not isinstance(segs[0], Line) or not isinstance(segs[-1], Line) or segs[-1].length <= short + 0.05:
        return None
    segs[0] = Line(segs[0].length + back)
    segs[-1] = Line(segs[-1].length - short)
    x0, y0, th0 = (float(np.ravel(v)[0]) for v in (x0, y0, th0))
    return Path((x0 - back * math.cos(th0), y0 - back * math.sin(th0), th0), segs)


def _with_turn(rng, p):
    """``p`` with a turn on the spot (45-180 degrees, either way) at a point of its first line, then on."""
    segs = list(p.segments)
    if not isinstance(segs[0], Line) or segs[0].length < 0.4:
        return p
    cut = rng.uniform(0.2, segs[0].length - 0.1)
    ang = math.radians(rng.choice([45.0, 90.0, 180.0])) * (1 if rng.random() < 0.5 else -1)
    x0, y0, th0 = (float(np.ravel(v)[0]) for v in p.pose(np.array([0.0])))
    back = Turn(-ang)
    return Path((x0, y0, th0), [Line(cut), Turn(ang), back, Line(segs[0].length - cut)] + segs[1:])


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
    conflicts: bool = False,
    turns: bool = False,
    faults: bool = False,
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
    conflicts, turns, faults : bool
        Head-on and shared-lane conflicts, turns on the spot, declared faults (module docstring). Each
        option draws from its own seeded stream, so the fleet without it is unchanged.

    Returns
    -------
    dict
    """
    rng = np.random.default_rng(seed)
    n = int(robots) if np.isscalar(robots) else int(rng.integers(robots[0], robots[1] + 1))
    D = 0.07
    lanes = []
    tries = 0
    # Conflict groups are drawn first (their members are exempt from the rules among themselves).
    if conflicts:
        extra = np.random.default_rng([seed, 1])
        while len(lanes) + 2 <= n and extra.random() < 0.7 and tries < max_tries:
            tries += 1
            kind = extra.random()
            if kind < 0.5:
                group = _headon_pair(extra, side)
            else:
                base = _lane(extra, side, margin=0.3)
                if kind < 0.85:
                    second = _follow_pair(extra, base)
                else:  # the whole lane both ways: depots on each other's lane (unplannable)
                    (x1, y1, th1) = (float(np.ravel(v)[0]) for v in base.pose(np.array([base.length])))
                    second = Path((x1, y1, th1 + math.pi), [Line(base.length)]) if len(base.segments) == 2 else None
                group = None if second is None else [base, second]
            if group is not None and all(_compatible(p, lanes, D) for p in group):
                lanes += group
    while len(lanes) < n and tries < max_tries:
        tries += 1
        p = _lane(rng, side, margin=0.3)
        if _compatible(p, lanes, D):
            lanes.append(p)
    if turns:
        extra = np.random.default_rng([seed, 2])
        lanes = [_with_turn(extra, p) if extra.random() < 0.4 else p for p in lanes]
    items, finish = [], []
    fault_rng = np.random.default_rng([seed, 3])
    for k, p in enumerate(lanes):
        v = float(np.round(rng.uniform(*speeds), 4))
        t0 = float(np.round(rng.uniform(*start_times), 2))
        off = [
            float(np.round(rng.uniform(-0.02, 0.02), 4)),
            float(np.round(rng.uniform(-0.02, 0.02), 4)),
            float(np.round(rng.uniform(-10.0, 10.0), 2)),
        ]
        d = _plain(p.to_dict())
        item = {
            "name": f"r{k + 1}",
            "path": d,
            "profile": {"constant": v, "a_max": a_max},
            "start_time": t0,
            "offset": off,
        }
        if turns:
            item["profile"].update(m_theta=0.5, alpha_max=2.0)
        if faults and fault_rng.random() < 0.25:
            kind = fault_rng.choice(["stop", "blind", "slow"])
            at = float(np.round(t0 + fault_rng.uniform(0.2, 0.9) * p.length / v, 2))
            if kind == "stop":
                item["faults"] = [{"at": at, "stop": True}]
            elif kind == "blind":
                item["faults"] = [{"at": at, "blind": float(np.round(fault_rng.uniform(0.5, 3.0), 2))}]
            else:
                frac = float(np.round(fault_rng.uniform(0.3, 0.7), 2))
                item["faults"] = [{"at": at, "slow": frac, "for": float(np.round(fault_rng.uniform(3.0, 12.0), 2))}]
        items.append(item)
        finish.append(t0 + p.length / v + 2 * v / a_max + (8.0 if turns else 0.0))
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


def _scenario(name, description, items, duration, method, gamma):
    return {
        "name": name,
        "description": description,
        "robot": {"diameter": 0.07, "v_max": 0.1, "omega_max": 2.0},
        "sample_time": 0.04,
        "duration": float(duration),
        "coordination": {"enabled": True, "method": method, "gamma": gamma, "priorities": "rules"},
        "robots": items,
    }


def _offset(rng, scale=1.0):
    return [
        float(np.round(rng.uniform(-0.005, 0.005) * scale, 4)),
        float(np.round(rng.uniform(-0.005, 0.005) * scale, 4)),
        float(np.round(rng.uniform(-3.0, 3.0) * scale, 2)),
    ]


def convoy_fleet(
    seed: int, robots: int = 6, gap: float = 0.10, length: float = 2.0, method: str = "planned", gamma: float = 0.1
) -> dict:
    """Robots one behind the other on one lane (a line, or line-arc-line), each driving ``length`` metres.

    Parameters
    ----------
    seed : int
    robots : int
        Robots in the convoy.
    gap : float
        Centre spacing of the starts, and so of the goals [m].
    length : float
        Length of every robot's path [m].
    method : {"feedback", "planned"}
    gamma : float
        Penalty threshold [m].

    Returns
    -------
    dict
        A scenario (``scenario_from_dict``): speeds 0.03-0.09 m/s in random order (faster robots behind slower
        ones), start times 0-2 s, offsets of a few millimetres and degrees.
    """
    rng = np.random.default_rng([seed, 10])
    th = float(rng.uniform(-math.pi, math.pi))
    bend = rng.random() < 0.5
    items, finish = [], []
    for k in range(robots):
        x0, y0 = -(gap * k) * math.cos(th), -(gap * k) * math.sin(th)
        first = 0.3 + gap * k
        if bend:
            rest = length - first - 0.5 * math.pi * 0.6
            segs = [Line(first), Arc(0.6, 0.5 * math.pi), Line(max(rest, 0.05))]
        else:
            segs = [Line(length)]
        p = Path((x0, y0, th), segs)
        v = float(np.round(rng.uniform(0.03, 0.09), 4))
        t0 = float(np.round(rng.uniform(0.0, 2.0), 2))
        items.append(
            {
                "name": f"c{k + 1}",
                "path": _plain(p.to_dict()),
                "profile": {"constant": v, "a_max": 0.05},
                "start_time": t0,
                "offset": _offset(rng),
            }
        )
        finish.append(t0 + p.length / v)
    desc = f"Convoy (seed {seed}): {robots} robots {gap:g} m apart on one lane, {length:g} m each."
    return _scenario(f"convoy-{seed}", desc, items, math.ceil(1.6 * max(finish) + 10.0), method, gamma)


def dense_fleet(
    seed: int, robots=(15, 25), spacing: float = 0.10, depth: float = 1.2, method: str = "planned", gamma: float = 0.1
) -> dict:
    """Parking slots ``spacing`` apart in two rows ``depth`` apart; each robot drives from its slot to a goal slot.

    A robot leaves its slot straight (0.2 m), turns on the spot toward the approach point of its goal, drives
    there, turns back and enters its goal slot straight (0.2 m). Goal slots are a seeded permutation of a row
    shifted sideways at random, so lanes cross each other and pass close to other robots' slots.

    Parameters
    ----------
    seed : int
    robots : int or (int, int)
        Number of robots, or the inclusive range it is drawn from.
    spacing : float
        Distance between neighbouring slots in a row [m].
    depth : float
        Distance between the rows [m].
    method : {"feedback", "planned"}
    gamma : float
        Penalty threshold [m].

    Returns
    -------
    dict
        A scenario (``scenario_from_dict``).
    """
    rng = np.random.default_rng([seed, 11])
    n = int(robots) if np.isscalar(robots) else int(rng.integers(robots[0], robots[1] + 1))
    shift = float(rng.uniform(-0.3, 0.3))
    goal_slot = rng.permutation(n)
    l0 = 0.2
    items, finish = [], []
    for k in range(n):
        x0, xg = spacing * k, spacing * float(goal_slot[k]) + shift
        dx, dy = xg - x0, depth - 2 * l0
        phi = math.atan2(dy, dx) - 0.5 * math.pi
        segs = [Line(l0)]
        if abs(phi) > 1e-9:
            segs.append(Turn(phi))
        segs.append(Line(math.hypot(dx, dy)))
        if abs(phi) > 1e-9:
            segs.append(Turn(-phi))
        segs.append(Line(l0))
        p = Path((x0, 0.0, 0.5 * math.pi), segs)
        v = float(np.round(rng.uniform(0.03, 0.08), 4))
        t0 = float(np.round(rng.uniform(0.0, 4.0), 2))
        items.append(
            {
                "name": f"d{k + 1}",
                "path": _plain(p.to_dict()),
                "profile": {"constant": v, "a_max": 0.05, "m_theta": 0.5, "alpha_max": 2.0},
                "start_time": t0,
                "offset": _offset(rng),
            }
        )
        finish.append(t0 + p.length / v + 8.0)
    desc = f"Dense fleet (seed {seed}): {n} robots from slots {spacing:g} m apart to slots {depth:g} m away."
    return _scenario(f"dense-{seed}", desc, items, math.ceil(1.6 * max(finish) + 10.0), method, gamma)
