"""Measurements of a fleet under sensing disturbances and failed robots (for ``cftc bench faults``).

:func:`sensing_sweep` runs a setup under camera noise and latency and reports collisions, the minimum
distance, completion and the RMS tracking error (true poses). :func:`stop_in_each_lane` stops each
robot dead halfway along its path, in turn, and reports who deadlocks, what the run reports, whether
anyone collides, and what :func:`~toolkit.fleet.stages.faults.fault_consequences` predicted before the run.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from toolkit.fleet import simulate
from toolkit.fleet.stages.faults import Fault, FaultSchedule, fault_consequences
from toolkit.fleet.stages.sensing import CameraSensor

__all__ = ["sensing_sweep", "stop_in_each_lane", "SENSING_GRID"]

# (position noise std [m], heading noise std [rad]) x latency [samples]
SENSING_GRID = tuple(
    (p, h, d) for p, h in ((0.0, 0.0), (0.001, 0.01), (0.003, 0.03), (0.01, 0.1)) for d in (0, 1, 2, 3)
)


def sensing_sweep(setup, grid=SENSING_GRID, seed: int = 2009):
    """Rows ``{position_noise, heading_noise, latency, status, collisions, min_distance, completed, rms_mm}``.

    ``rms_mm`` is the RMS over samples of the true position error, the largest over the robots [mm];
    ``rms_mean_mm`` its mean over the robots.
    """
    rows = []
    for p, h, d in grid:
        sensor = None if (p == 0 and h == 0 and d == 0) else CameraSensor(p, h, d, seed)
        res = simulate(dataclasses.replace(setup, sensor=sensor))
        rms = np.array(list(res.rms_position_error().values()))
        rows.append(
            {
                "position_noise": p,
                "heading_noise": h,
                "latency": d,
                "status": res.status.value,
                "collisions": len(res.collisions),
                "min_distance": float(res.min_distance),
                "completed": int(sum(res.completed.values())),
                "robots": res.n,
                "rms_mm": float(rms.max() * 1e3),
                "rms_mean_mm": float(rms.mean() * 1e3),
                "reason": res.reason,
                "end_time": float(res.t[-1]),
            }
        )
    return rows


def _crossing_time(refs, r):
    """When robot r's desired reference first reaches a crossing with another robot's path [s].

    A crossing: a point of r's path within 1 mm of another path whose heading there differs by more
    than 30 degrees (a shared lane, where the headings agree, is not one). None if r crosses nobody.
    """
    me = refs.robots[r]
    s = np.linspace(0.0, me.path.length, 600)
    x, y, th = me.path.pose(s)
    first = np.inf
    for j, other in enumerate(refs.robots):
        if j == r:
            continue
        ox, oy, oth = other.path.pose(np.linspace(0.0, other.path.length, 600))
        d = np.hypot(x[:, None] - ox[None, :], y[:, None] - oy[None, :])
        m = np.argmin(d, axis=1)
        turn = np.abs(np.angle(np.exp(1j * (th - oth[m]))))
        hit = (d[np.arange(len(s)), m] < 5e-3) & (turn > np.radians(30))
        if hit.any():
            first = min(first, float(s[np.argmax(hit)]))
    if not np.isfinite(first):
        return None
    t = np.linspace(0.0, me.profile.traversal_time, 4000)
    s_t = me.profile.at_time(t)[0]
    return float(me.start_time + t[int(np.argmax(s_t >= first))])


def stop_in_each_lane(scenario, fraction: float | None = 0.5):
    """Each robot of ``scenario`` in turn stops dead, halfway along its path (``fraction``) or, with
    ``fraction=None``, at the first crossing of its path with another robot's (robots crossing nobody skipped).

    Returns
    -------
    list of dict
        ``{robot, at, status, deadlocked, completed, collisions, predicted}``: the robots held by the
        penalty at the end (deadlocked), the robots that completed, the collisions, and the predictions of
        :func:`~toolkit.fleet.stages.faults.fault_consequences` (robot -> kind).
    """
    base = scenario.setup()
    refs = base.references
    rows = []
    for r, ref in enumerate(refs.robots):
        at = ref.start_time + fraction * ref.profile.traversal_time if fraction is not None else _crossing_time(refs, r)
        if at is None:
            continue
        at = round(at, 2)
        sched = FaultSchedule(refs.n, (Fault(r, "stop", at=at),))
        res = simulate(dataclasses.replace(base, faults=sched))
        held = [n for n in res.names if not res.completed[n] and n != ref.name and res.longest_stop[n] >= 5.0]
        pred = {
            c.robot: c.kind
            for c in fault_consequences(refs, sched, base.diameter, base.gamma, ranks=base.ranks)
            if c.robot != ref.name
        }
        rows.append(
            {
                "robot": ref.name,
                "at": at,
                "status": res.status.value,
                "deadlocked": held,
                "completed": [n for n in res.names if res.completed[n]],
                "collisions": [f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions],
                "min_distance": float(res.min_distance),
                "predicted": pred,
            }
        )
    return rows
