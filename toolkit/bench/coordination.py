"""Benchmark of the coordination modes: safety counts on generated fleets, makespans, analysis time.

For every rule-abiding random fleet (:mod:`toolkit.scenarios.fleetgen`) and the built-in
six-robot crossroad, both modes are analysed before the run and then run at
25 Hz: planned collisions, deadlocks (and whether they were predicted),
certified count, completion; feedback collisions and how many of them the
analysis flagged beforehand; the makespan ratio planned / feedback on the
feedback runs that do not collide; and the analysis time against fleet size.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

__all__ = ["run_pair", "coordination_benchmark", "format_rows", "analysis_timing"]


def _makespan(res):
    ft = [v for v in res.finish_time.values()]
    return None if any(v is None for v in ft) else max(ft)


def run_pair(sc) -> dict:
    """Analyse and run a scenario in both modes; one row of counts."""
    from toolkit.fleet import simulate
    from toolkit.verify.safety import analyse, tube_excursion

    row = {"name": sc.name, "robots": len(sc.robots)}
    for method in ("feedback", "planned"):
        s = replace(sc, method=method, coordination=True)
        t0 = time.perf_counter()
        setup = s.setup()  # planned: builds the plan (zones, order, clock table)
        t_plan = time.perf_counter() - t0
        rep = analyse(setup, method)
        res = simulate(setup)
        pairs = {frozenset(c.robots) for c in res.collisions}
        flagged = {frozenset(h.robots) for h in rep.blocking if h.kind.name in ("COLLISION", "CONTACT")}
        deadlock = res.status == "deadlock"
        predicted_dl = any(h.kind.name in ("DEADLOCK", "INCOMPLETE") for h in rep.blocking)
        row[method] = {
            "verdict": rep.verdict.code,
            "continuous_time_certified": rep.continuous_time_certified,
            "collided": bool(res.collisions),
            "collision_flagged": bool(pairs) and rep.verdict.code == "fails",
            "collision_pair_named": bool(pairs) and pairs <= flagged,
            "deadlock": deadlock,
            "deadlock_predicted": predicted_dl,
            "completed": all(res.completed.values()),
            "makespan": _makespan(res),
            "min_distance": float(res.min_distance),
            "analysis_s": rep.seconds,
            "planning_s": t_plan if method == "planned" else None,
        }
        if method == "planned":
            row[method]["tube_excursion"] = tube_excursion(res, sc.controller, rep)["max_over_fleet"]
    return row


def analysis_timing(sizes=(10, 100, 1000), duration: float = 60.0) -> list:
    """Seconds of the safety analysis (feedback and planned) for random fleets of the bench's density.

    Parameters
    ----------
    sizes : sequence of int
        Fleet sizes ``n`` (robots of :func:`toolkit.bench.suite.random_fleet`, seed 1, no priorities).
    duration : float
        Simulated time of each fleet [s].

    Returns
    -------
    list of dict
        One row per ``n``: wall times ``feedback_s``, ``planned_s`` and ``planning_s`` (the plan alone, also
        inside ``planned_s``) [s], the plan's ``zones`` and both verdicts.
    """
    from toolkit.bench.suite import random_fleet
    from toolkit.verify.dryrun import plan_for
    from toolkit.verify.safety import analyse

    rows = []
    for n in sizes:
        setup = replace(random_fleet(n, seed=1, duration=duration), ranks=None)
        t0 = time.perf_counter()
        fb = analyse(setup, "feedback")
        t1 = time.perf_counter()
        pl = analyse(setup, "planned")
        t2 = time.perf_counter()
        plan_for(setup)  # the planning alone (zones, order search, clock table), also inside "planned"
        t3 = time.perf_counter()
        rows.append(
            {
                "n": n,
                "duration": duration,
                "feedback_s": t1 - t0,
                "planned_s": t2 - t1,
                "planning_s": t3 - t2,
                "zones": len(pl.plan.zones),
                "planned_verdict": pl.verdict.value,
                "feedback_verdict": fb.verdict.value,
            }
        )
    return rows


def coordination_benchmark(
    fleets: int = 200, seed0: int = 0, scaling=(10, 100, 1000), convoys: int = 10, dense: int = 10
) -> dict:
    """Counts over ``fleets`` generated fleets plus the crossroad, convoys and dense fleets, and the analysis timing.

    Parameters
    ----------
    fleets : int
        Rule-abiding random fleets (:func:`toolkit.scenarios.fleetgen.random_fleet`) to analyse and run.
    seed0 : int
        Seed of the first fleet; fleet ``k`` uses ``seed0 + k``.
    scaling : sequence of int
        Fleet sizes of :func:`analysis_timing`.
    convoys, dense : int
        Convoys (:func:`toolkit.scenarios.fleetgen.convoy_fleet`, six robots 10 cm apart on one lane) and dense
        fleets (:func:`toolkit.scenarios.fleetgen.dense_fleet`, 15-25 robots from slots 10 cm apart), seeds from 0.

    Returns
    -------
    dict
        ``rows``: one :func:`run_pair` row per fleet (both modes' verdicts, collisions, deadlocks,
        makespans [s], analysis times [s]); ``crossroad``: the row of ``crossroad6``; ``timing``: the rows
        of :func:`analysis_timing`; ``convoys`` and ``dense``: their rows.
    """
    from toolkit.scenarios.fleetgen import convoy_fleet, dense_fleet, random_fleet
    from toolkit.scenarios.schema import load_scenario, scenario_from_dict

    rows = [
        run_pair(scenario_from_dict(random_fleet(seed0 + k), source=f"random_fleet:{seed0 + k}")) for k in range(fleets)
    ]
    cross = run_pair(load_scenario("crossroad6"))
    conv = [run_pair(scenario_from_dict(convoy_fleet(k), source=f"convoy_fleet:{k}")) for k in range(convoys)]
    dens = [run_pair(scenario_from_dict(dense_fleet(k), source=f"dense_fleet:{k}")) for k in range(dense)]
    return {"rows": rows, "crossroad": cross, "timing": analysis_timing(scaling), "convoys": conv, "dense": dens}


def _group_line(label, rows) -> str:
    """One line of counts and makespan ratios for a group of rows (convoys, dense fleets, all the bench's)."""
    s = summarise(rows)
    ratio = (
        f"makespan planned / feedback on {s['ratio_runs']} non-colliding feedback runs: mean "
        f"{s['makespan_ratio_mean']:.3f}, max {s['makespan_ratio_max']:.3f}"
        if s["ratio_runs"]
        else "no non-colliding feedback run"
    )
    return (
        f"  {label} ({s['fleets']}): planned collisions {s['planned_collisions']}, deadlocks "
        f"{s['planned_deadlocks']}, completed {s['planned_completed']}/{s['fleets']}, certified "
        f"{s['planned_certified']}; feedback collisions {s['feedback_collisions']}; {ratio}"
    )


def summarise(rows) -> dict:
    """The counts of a list of rows."""
    P = [r["planned"] for r in rows]
    F = [r["feedback"] for r in rows]
    ratios = [
        p["makespan"] / f["makespan"] for p, f in zip(P, F) if not f["collided"] and p["makespan"] and f["makespan"]
    ]
    every = [p["makespan"] / f["makespan"] for p, f in zip(P, F) if p["makespan"] and f["makespan"]]
    q = np.quantile(every, [0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0]).tolist() if every else None
    plan_s = [p["planning_s"] for p in P if p.get("planning_s") is not None]
    safe_said = [
        (m, r[m]) for r in rows for m in ("feedback", "planned") if r[m]["verdict"] in ("certified", "unproven")
    ]
    return {
        "fleets": len(rows),
        "planned_collisions": sum(p["collided"] for p in P),
        "planned_deadlocks": sum(p["deadlock"] for p in P),
        "planned_unpredicted_deadlocks": sum(p["deadlock"] and not p["deadlock_predicted"] for p in P),
        "planned_certified": sum(p["verdict"] == "certified" for p in P),
        "planned_completed": sum(p["completed"] for p in P),
        "feedback_collisions": sum(f["collided"] for f in F),
        "feedback_collisions_flagged": sum(f["collided"] and f["collision_flagged"] for f in F),
        "feedback_collisions_pair_named": sum(f["collided"] and f["collision_pair_named"] for f in F),
        "planned_unproven": sum(p["verdict"] == "unproven" for p in P),
        "planned_continuous_time_certified": sum(p["continuous_time_certified"] for p in P),
        "feedback_unproven": sum(f["verdict"] == "unproven" for f in F),
        "said_safe_but_collided": sum(x["collided"] for _, x in safe_said),
        "makespan_ratio_mean": float(np.mean(ratios)) if ratios else None,
        "makespan_ratio_median": float(np.median(ratios)) if ratios else None,
        "makespan_ratio_max": float(np.max(ratios)) if ratios else None,
        "ratio_runs": len(ratios),
        "makespan_ratio_all_mean": float(np.mean(every)) if every else None,
        "makespan_ratio_all_quantiles": q,
        "ratio_runs_all": len(every),
        "planning_s_max": max(plan_s) if plan_s else None,
        "planning_s_mean": float(np.mean(plan_s)) if plan_s else None,
        "max_tube_excursion": float(max(p["tube_excursion"] for p in P)),
    }


def format_rows(result) -> list:
    """Readable lines for ``cftc bench coordination``."""
    s = summarise(result["rows"])
    c = result["crossroad"]
    cp, cf = c["planned"], c["feedback"]
    out = [
        f"Coordination on {s['fleets']} rule-abiding random fleets (4-10 robots, 2 m square) and the crossroad:",
        f"  planned:  collisions {s['planned_collisions']}, deadlocks {s['planned_deadlocks']} "
        f"(unpredicted {s['planned_unpredicted_deadlocks']}), certified {s['planned_certified']}/{s['fleets']}, "
        f"completed {s['planned_completed']}/{s['fleets']}, largest max_t V(t) - V(0) {s['max_tube_excursion']:.3g}",
        f"  feedback: collisions {s['feedback_collisions']}, flagged by check beforehand (verdict fails) "
        f"{s['feedback_collisions_flagged']}/{s['feedback_collisions']}, with every colliding pair named in a "
        f"hazard {s['feedback_collisions_pair_named']}/{s['feedback_collisions']}, "
        f"verdict unproven {s['feedback_unproven']}",
        "  scenarios called certified or unproven (no hazard predicted) that collided (both modes): "
        f"{s['said_safe_but_collided']}",
        f"  makespan planned / feedback on {s['ratio_runs']} non-colliding feedback runs: mean "
        f"{s['makespan_ratio_mean']:.3f}, median {s['makespan_ratio_median']:.3f}, max {s['makespan_ratio_max']:.3f}"
        if s["ratio_runs"]
        else "  makespan ratio: no non-colliding feedback run",
        (
            f"  makespan planned / feedback on every fleet where both finish ({s['ratio_runs_all']}, colliding "
            f"feedback runs included): mean {s['makespan_ratio_all_mean']:.3f}; min/p10/p25/median/p75/p90/max "
            + "/".join(f"{v:.3f}" for v in s["makespan_ratio_all_quantiles"])
            if s["ratio_runs_all"]
            else "  makespan ratio: no fleet where both modes finish"
        ),
        (
            f"  planning time (zones, order, clock table): mean {s['planning_s_mean']:.3f} s, max "
            f"{s['planning_s_max']:.3f} s"
            if s["planning_s_max"] is not None
            else "  planning time: -"
        ),
        f"  crossroad6: planned {cp['verdict']}, collided {cp['collided']}, completed {cp['completed']}, makespan "
        f"{cp['makespan']}; feedback {cf['verdict']}, collided {cf['collided']} (min distance "
        f"{cf['min_distance']:.4f} m), makespan {cf['makespan']}"
        + (f"; ratio {cp['makespan'] / cf['makespan']:.3f}" if cp["makespan"] and cf["makespan"] else ""),
    ]
    more = [("convoys", "convoys, six robots 10 cm apart on one lane"), ("dense", "dense fleets, slots 10 cm apart")]
    for key, label in more:
        if result.get(key):
            out.append(_group_line(label, result[key]))
    every = result["rows"] + [c] + [r for key, _ in more for r in result.get(key, [])]
    out.append(_group_line("all the bench's fleets", every))
    out += [
        "Safety analysis time (random straight-lane fleets, 0.7 robot/m^2, 60 s at 25 Hz):",
        f"{'n':>6} {'feedback s':>11} {'planned s':>10} {'of it planning s':>17} {'zones':>7}",
    ]
    for r in result["timing"]:
        out.append(
            f"{r['n']:>6} {r['feedback_s']:>11.3f} {r['planned_s']:>10.3f} {r['planning_s']:>17.3f} {r['zones']:>7}"
        )
    return out


def crossroad_panels(name: str = "crossroad6") -> list:
    """The crossroad run in both modes, as panels for :func:`toolkit.report.plotting.coordination_figure`."""
    from toolkit.fleet import simulate
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.safety import analyse

    sc = load_scenario(name)
    panels = []
    for method in ("feedback", "planned"):
        s = replace(sc, method=method, coordination=True)
        setup = s.setup()
        rep = analyse(setup, method)
        res = simulate(setup)
        zones = []
        if rep.plan is not None:
            for z in rep.plan.zones:
                zones += [(z.i, z.a_i, z.b_i), (z.j, z.a_j, z.b_j)]
        coll = ", ".join(f"{c.robots[0]}-{c.robots[1]}" for c in res.collisions) or "no collision"
        fin = [v for v in res.finish_time.values()]
        span = "-" if any(v is None for v in fin) else f"{max(fin):.1f} s"
        panels.append(
            {
                "title": f"{method}: verdict {rep.verdict.value}, {coll}, makespan {span}",
                "result": res,
                "paths": [r.path for r in sc.robots],
                "rho": rep.rho,
                "zones": zones,
            }
        )
    return panels, sc.diameter


def planned_stress(fleets: int = 200, seed0: int = 0, robots=(4, 8)) -> dict:
    """Planned mode on generated fleets with head-on and shared-lane conflicts, turns and faults.

    For every fleet: the verdict of ``check``, whether ``simulate`` would refuse it (an unplannable
    conflict), and the run as under ``--force``: collisions, status, the deadlocked robots and whether
    ``check`` named each of them in a deadlock hazard; and whether a ``certified`` verdict was given
    although a declared fault or model voids a hypothesis.
    """
    from toolkit.fleet import simulate
    from toolkit.scenarios.fleetgen import random_fleet
    from toolkit.scenarios.schema import scenario_from_dict
    from toolkit.verify.safety import analyse, voided_hypotheses

    rows = []
    for k in range(fleets):
        d = random_fleet(seed0 + k, robots=robots, method="planned", conflicts=True, turns=True, faults=True)
        sc = scenario_from_dict(d, source=f"random_fleet:{seed0 + k}")
        setup = sc.setup()
        t0 = time.perf_counter()
        rep = analyse(setup, "planned")
        t_check = time.perf_counter() - t0
        res = simulate(setup)
        dl_named = {r for h in rep.blocking if h.kind.name == "DEADLOCK" for r in h.robots}
        rows.append(
            {
                "seed": seed0 + k,
                "robots": len(sc.robots),
                "verdict": rep.verdict.code,
                "refused": any(h.kind.name == "CONFLICT" for h in rep.hazards),
                "faulty": bool(voided_hypotheses(setup)),
                "collisions": len(res.collisions),
                "status": str(res.status),
                "deadlocked": list(res.deadlocked),
                "deadlock_predicted": set(res.deadlocked) <= dl_named,
                "check_s": t_check,
            }
        )
    return {
        "rows": rows,
        "fleets": len(rows),
        "collisions": sum(r["collisions"] for r in rows),
        "fleets_with_collisions": sum(r["collisions"] > 0 for r in rows),
        "deadlocks": sum(r["status"] == "deadlock" for r in rows),
        "unpredicted_deadlocks": sum(not r["deadlock_predicted"] for r in rows),
        "refused": sum(r["refused"] for r in rows),
        "certified_with_voided_hypothesis": sum(r["verdict"] == "certified" and r["faulty"] for r in rows),
        "verdicts": {v: sum(r["verdict"] == v for r in rows) for v in ("certified", "unproven", "fails")},
        "status": {s: sum(r["status"] == s for r in rows) for s in ("completed", "deadlock", "incomplete", "collided")},
        "check_s_max": max(r["check_s"] for r in rows) if rows else None,
    }
