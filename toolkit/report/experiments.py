"""The proof map of a scenario and the summary of the paper's two experiments, as Markdown."""

from __future__ import annotations

from toolkit.report.theorem1 import VERDICT_MARK

__all__ = ["experiments_summary", "experiments_reproduced", "proof_map_markdown", "PROOF_MAP_CLAIMS"]


# ---------------------------------------------------------------- proof map
#: Which claims of the derivation report carry each case of Theorem 1 (ids relative to a subject).
PROOF_MAP_CLAIMS = {
    1: ("eq19", "eq20", "eq20-sign", "eq22-24", "eq25"),
    2: ("eq19", "eq20", "eq20-sign", "eq22-24", "eq27"),
    None: ("eq19", "eq20", "eq20-sign", "eq22-24"),
}
_PROOF_MAP_ARGUMENT = {
    1: "case 1: V (19) does not increase (20); Barbalat gives x_e, theta_e -> 0 (21)-(23); v_ref != 0 in (25)-(26) "
    "gives y_e -> 0",
    2: "case 2: V (19) does not increase (20); x_e, theta_e -> 0 (21)-(23); with v_ref -> 0, (27) and Lemma 1 give "
    "y_e omega_ref -> 0, and omega_ref != 0 (uniformly continuous) gives y_e -> 0",
    None: "neither case: V (19) does not increase (20) and x_e, theta_e -> 0 (21)-(23); no claim gives y_e -> 0",
}


def proof_map_markdown(entries, claims=None, subject: str = "paper-32") -> str:
    """The "proof map": which claim of Theorem 1 covers which time interval of each scenario.

    Parameters
    ----------
    entries : sequence of (str, AssumptionReport)
        Scenario name and the check of its desired references (``toolkit.fleet.assumptions``).
    claims : sequence of Claim, optional
        The derivation report's claims; their verdicts are shown next to the ids.
    subject : str
        The claims' subject (the controller of the scenarios; ``paper-32`` is law (32)).

    Returns
    -------
    str
        A Markdown section.
    """
    verdict = {c.id: c.verdict for c in (claims or ())}

    def ids(case):
        out = []
        for cid in PROOF_MAP_CLAIMS[case]:
            full = f"{subject}/{cid}"
            v = verdict.get(full)
            out.append(f"`{full}`" + (f" ({VERDICT_MARK.get(v, v)})" if v is not None else ""))
        return ", ".join(out)

    lines = [
        "## Proof map: which claim of Theorem 1 covers which interval",
        "",
        "Each interval is classified from the desired references sampled at the scenario's sample time "
        "(`toolkit.fleet.assumptions`; numerical evidence about the reference, not a proof). Theorem 1's cases are "
        "statements on [0, inf): the map says which argument of the proof the reference satisfies on each "
        "interval, the claims being those of the derivation report (`theorem1.md`). Every interval rests on the "
        "common claims of its case; the table names the one that gives y_e -> 0.",
        "",
    ]
    for case in (1, 2, None):
        lines.append(f"- {_PROOF_MAP_ARGUMENT[case]}: {ids(case)}")
    for name, rep in entries:
        lines += ["", f"### {name}", "", "| robot | interval [s] | case | y_e -> 0 by |", "|---|---|---|---|"]
        for rv in rep.robots:
            for c in rv.intervals:
                label = {1: "1", 2: "2", None: "neither"}[c.case]
                last = PROOF_MAP_CLAIMS[c.case][-1]
                by = "no claim (y_e not guaranteed)" if c.case is None else f"`{subject}/{last}`"
                lines.append(f"| {rv.robot} | [{c.start:.2f}, {c.end:.2f}] | {label} | {by} |")
        if not rep.holds:
            lines.append("")
            lines += [f"- hypothesis broken: {v}" for v in rep.violations]
    lines.append("")
    return "\n".join(lines)


def _verdict_counts(claims) -> str:
    """``"26 hold, 10 hold under assumptions, 1 checked numerically, 6 not applicable"`` (none failed)."""
    order = ("holds", "holds under assumptions", "checked numerically", "not applicable", "fails")
    names = {"holds": "hold", "holds under assumptions": "hold under assumptions", "fails": "fail"}
    counts = {v: sum(str(getattr(c.verdict, "value", c.verdict)) == v for c in claims) for v in order}
    return ", ".join(f"{counts[v]} {names.get(v, v)}" for v in order if counts[v]) + f" ({len(claims)} claims)"


def experiments_reproduced(sc1, res1, d1, sc2, res2, d2) -> bool:
    """Whether the two experiments reproduce the paper.

    Robots 1 and 2 collide without coordination; with it nobody collides, every path is completed, and
    Theorem 1's hypotheses hold on both scenarios' desired references.

    Parameters
    ----------
    sc1, sc2 : toolkit.scenarios.schema.Scenario
        ``paper-exp1`` (no coordination) and ``paper-exp2`` (coordination); ``sc1`` is not read.
    res1, res2 : toolkit.fleet.harness.FleetResult
        Their runs.
    d1, d2 : toolkit.fleet.assumptions.AssumptionReport
        Theorem 1's hypotheses on their desired references.

    Returns
    -------
    bool
        True when all of the above holds.
    """
    c12 = [c for c in res1.collisions if set(c.robots) == {"1", "2"}]
    return bool(c12) and not res2.collisions and all(res2.completed.values()) and d1.holds and d2.holds


def experiments_summary(sc1, res1, d1, sc2, res2, d2, claims) -> str:
    """The Markdown summary of the two experiments (``reports/experiments/summary.md``).

    Parameters
    ----------
    sc1, sc2, res1, res2, d1, d2
        As for :func:`experiments_reproduced`.
    claims : sequence of derivations.engine.claim.Claim
        The derivations' claims, counted by verdict.

    Returns
    -------
    str
        The Markdown document: the verdict, a table of both experiments (collisions with their times [s],
        minimum distance to collision [m], peak inputs [m/s, rad/s]), per-robot rows, priority decisions,
        Theorem 1's cases and the figures.
    """
    import numpy as np

    c12 = [c for c in res1.collisions if set(c.robots) == {"1", "2"}]
    ok = experiments_reproduced(sc1, res1, d1, sc2, res2, d2)
    vmax, wmax = float(sc2.controller.v_max), float(sc2.controller.omega_max)
    lines = [
        "# The paper's experiments, reproduced in simulation",
        "",
        "Generated by `cftc reproduce` from the built-in scenarios `paper-exp1` and `paper-exp2` "
        "(`toolkit/scenarios/builtin/`): the paper's controller (32), v_max = 0.1 m/s, omega_max = 2 rad/s, "
        f"25 Hz, E-puck diameter D = {sc2.diameter:g} m, penalty threshold gamma = {sc2.gamma:g} m. "
        "The paper's layout is not published; this is a warehouse-like layout with one-way lanes, a crossing, "
        "lines and arcs, different start times and speeds and initial poses off the reference.",
        "",
        f"**Reproduced: {'yes' if ok else 'NO'}.** "
        + (
            f"Without coordination robots 1 and 2 collide at {c12[0].time:.2f} s (the paper: after 27 s). "
            if c12
            else "Robots 1 and 2 do not collide without coordination. "
        )
        + (
            f"With coordination nobody collides (minimum distance to collision {res2.min_distance:.4f} m, centres "
            f"{res2.min_distance + sc2.diameter:.3f} m apart) and every path is completed."
            if not res2.collisions
            else "With coordination there are collisions."
        ),
        "",
        "| | experiment 1 (no coordination) | experiment 2 (coordination) |",
        "|---|---|---|",
    ]

    def coll(res):
        return ", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions) or "none"

    lines += [
        f"| collisions | {coll(res1)} | {coll(res2)} |",
        f"| min distance to collision [m] | {res1.min_distance:.4f} ({'-'.join(res1.min_distance_pair)}) | "
        f"{res2.min_distance:.4f} ({'-'.join(res2.min_distance_pair)} at {res2.min_distance_time:.2f} s) |",
        f"| max abs(v) [m/s] (limit {vmax:g}) | {np.max(np.abs(res1.v)):.4f} | {np.max(np.abs(res2.v)):.4f} |",
        f"| max abs(omega) [rad/s] (limit {wmax:g}) | {np.max(np.abs(res1.omega)):.4f} | "
        f"{np.max(np.abs(res2.omega)):.4f} |",
        f"| paths completed | {sum(res1.completed.values())}/{len(res1.completed)} | "
        f"{sum(res2.completed.values())}/{len(res2.completed)} |",
        f"| Theorem 1, desired references | {'hold' if d1.holds else 'BROKEN'} | {'hold' if d2.holds else 'BROKEN'} |",
        f"| Theorem 1, coordinated references | {'hold' if res1.coordinated.holds else 'BROKEN'} | "
        f"{'hold' if res2.coordinated.holds else 'BROKEN'} |",
        f"| derivations (`reports/theorem1.md`) | {_verdict_counts(claims)} | |",
        "",
    ]
    lines += [
        "## Per robot (experiment 2)",
        "",
        "| robot | desired profile | start [s] | finish [s] | max abs(v) | "
        "max abs(omega) | max abs(v_ref) | max abs(omega_ref) | min k_x | min k_theta |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for i, r in enumerate(sc2.robots):
        rv = res2.coordinated.robots[i]
        fin = res2.finish_time[r.name]
        lines.append(
            f"| {r.name} | {r.profile_kind} | {r.start_time:g} | {'-' if fin is None else f'{fin:.2f}'} | "
            f"{np.max(np.abs(res2.v[:, i])):.4f} | {np.max(np.abs(res2.omega[:, i])):.4f} | "
            f"{rv.max_abs_v_ref:.4f} | {rv.max_abs_omega_ref:.4f} | {rv.min_k_x:.4f} | {rv.min_k_theta:.4f} |"
        )
    lines += ["", "## Priority decisions (experiment 2, the paper's rules)", ""]
    lines += [f"- t = {t:.2f} s: robot {lo} yields to robot {hi} ({rule})" for t, lo, hi, rule in res2.decisions] or [
        "- none"
    ]
    lines += ["", "## Theorem 1's cases along the coordinated references (experiment 2)", ""]
    for rv in res2.coordinated.robots:
        lines.append(f"- robot {rv.robot}: " + "; ".join(c.describe() for c in rv.intervals))
    lines += [
        "",
        "Before a robot starts and after it stops, v_ref = 0 and, on a path, omega_ref = kappa v_ref = 0 too: "
        "neither case of Theorem 1 covers these intervals (x_e and theta_e still converge; y_e is not "
        "guaranteed to). The paper's remark that a robot stopped by the penalty keeps asymptotic stability "
        "when omega_ref is nonzero cannot apply to path-following references, whose omega_ref vanishes "
        "with v_ref.",
        "",
        "## Figures",
        "",
        "- Fig. 2: ![distances, experiment 1](fig2_distances_exp1.png)",
        "- Fig. 3: ![paths, experiment 2](fig3_paths_exp2.png)",
        "- Fig. 4: ![distances, experiment 2](fig4_distances_exp2.png)",
        "- Fig. 5: ![linear velocities, experiment 2](fig5_linear_velocities_exp2.png)",
        "- Fig. 6: ![angular velocities, experiment 2](fig6_angular_velocities_exp2.png)",
        "- Robot 3's optimal profile: ![profile](profile_robot3.png)",
        "",
    ]
    return "\n".join(lines)
