"""Benchmark of the analysis against the run it protects (``cftc bench check``).

On the same fleets, side by side in one run: ``cftc check`` (its whole analysis), the compiled loop
alone (the kernel warmed first, so neither compilation nor the cache load is counted) and ``cftc
simulate`` end to end. The fleets tile rule-abiding random fleets of :mod:`toolkit.scenarios.fleetgen`
(lanes with crossings and turns on the spot) and convoys (six robots 10 cm apart on one lane) over a
grid of 3.5 m cells, so one fleet of any size has the mix of a warehouse floor. The commands themselves
run in child processes (:mod:`toolkit.cli.bench` writes the scenario and starts them); this module
makes the fleets and times the loop.
"""

from __future__ import annotations

import math

__all__ = ["tiled_fleet", "loop_seconds", "PITCH"]

PITCH = 3.5  # cell pitch [m]: a 2 m fleetgen square, its 0.3 m depot margins and room between cells


def _shifted(path: dict, dx: float, dy: float) -> dict:
    x, y, th = path["start"]
    return {**path, "start": [round(x + dx, 9), round(y + dy, 9), th]}


def tiled_fleet(n: int, seed: int = 0, method: str = "feedback") -> dict:
    """A scenario of ``n`` robots: fleetgen fleets (lanes, crossings, turns) and convoys on a grid of cells.

    Parameters
    ----------
    n : int
        Robots (the last cell is cut to size).
    seed : int
        Seed of the first cell; cell ``k`` uses ``seed + k``. Every fourth cell is a convoy.
    method : {"feedback", "planned"}
        ``coordination.method``.

    Returns
    -------
    dict
        A scenario (``scenario_from_dict``), 25 Hz, its duration the longest of its cells'.
    """
    from toolkit.scenarios.fleetgen import convoy_fleet, random_fleet

    cells = []
    k = 0
    while sum(len(c["robots"]) for c in cells) < n:
        c = (
            convoy_fleet(seed + k, method=method)
            if k % 4 == 3
            else random_fleet(seed + k, robots=(6, 10), method=method, turns=True)
        )
        cells.append(c)
        k += 1
    side = max(int(math.ceil(math.sqrt(len(cells)))), 1)
    robots = []
    for k, c in enumerate(cells):
        dx, dy = PITCH * (k % side), PITCH * (k // side)
        if c["name"].startswith("convoy"):
            dx, dy = dx + 1.0, dy + 1.0  # the convoy's lane around the cell's middle
        for r in c["robots"]:
            robots.append({**r, "name": f"{k}.{r['name']}", "path": _shifted(r["path"], dx, dy)})
    robots = robots[:n]
    first = cells[0]
    return {
        **first,
        "name": f"tiled-{n}",
        "description": f"{n} robots: {len(cells)} cells of fleetgen lanes (crossings, turns) and convoys",
        "duration": float(max(c["duration"] for c in cells)),
        "coordination": {**first["coordination"], "method": method},
        "robots": robots,
    }


def loop_seconds(scenario, repeat: int = 1) -> dict:
    """The compiled loop alone on a scenario: wall seconds of the loop (best of ``repeat``), the kernel warmed.

    Parameters
    ----------
    scenario : Scenario
        A loaded scenario (``scenario_from_dict``).
    repeat : int
        Runs; the best loop time is kept.

    Returns
    -------
    dict
        ``loop_s`` [s], ``backend`` (which loop ran), ``steps`` and ``robots``.
    """
    from dataclasses import replace

    from toolkit.fleet import simulate
    from toolkit.fleet.kernel.driver import warm

    setup = replace(scenario.setup(), record="summary")
    warm()
    best, res = math.inf, None
    for _ in range(max(int(repeat), 1)):
        res = simulate(setup, backend="kernel")
        best = min(best, float(res.stats["seconds"]))
    return {"loop_s": best, "backend": res.backend, "steps": res.stats["steps"], "robots": res.stats["robots"]}
