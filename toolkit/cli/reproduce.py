"""``cftc reproduce``: derivations, profiles, checks, the paper's experiments, campaigns; every report at once."""

from __future__ import annotations

import toolkit.report as report
from toolkit.cli.campaign import run_builtin_studies
from toolkit.cli.claims import _run_claims, _stage_theorem1
from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _out, check_out_dir, dumps
from toolkit.cli.progress import phase
from toolkit.cli.scenario import _metrics, _run
from toolkit.cli.staging import Staging
from toolkit.verify.check import desired_check

__all__ = ["cmd_reproduce"]


def cmd_reproduce(args) -> int:
    from toolkit.report.plotting import profile_figure
    from toolkit.scenarios.schema import load_scenario

    out = check_out_dir(args.out)
    exp = out / "experiments"
    stage = Staging()
    _out("1/6 derivations: every claim of Theorem 1 against the code")
    ns = type("A", (), {"controller": None, "name": None, "baselines": False})()
    with phase("derivations"):
        claims, desc, secs = _run_claims(ns, quiet=True)
    failed = [c.id for c in claims if c.verdict == "fails"]
    _out(f"    {len(claims)} claims, {len(failed)} failed ({secs:.2f} s)")
    _stage_theorem1(stage, out, claims, desc)
    _out("2/6 profiles and scenarios")
    with phase("profiles and scenarios"):
        sc1, sc2 = load_scenario("paper-exp1"), load_scenario("paper-exp2")
        r3 = next(r for r in sc2.robots if r.profile_kind == "optimal")
        stage.add_figure(
            exp / "profile_robot3.png",
            profile_figure(r3.profile, r3.path, title=f"paper-exp2, robot {r3.name}: optimal v_des(s) and its caps"),
        )
    _out("3/6 Theorem 1's hypotheses on the desired references")
    with phase("pre-run check"):
        d1, d2 = desired_check(sc1), desired_check(sc2)
    _out(f"    paper-exp1: {'hold' if d1.holds else 'BROKEN'}; paper-exp2: {'hold' if d2.holds else 'BROKEN'}")
    _out("4/6 experiments at 25 Hz")
    with phase("experiments"):
        res1 = _run(sc1, label="paper-exp1")
        res2 = _run(sc2, label="paper-exp2")
    for sc, res, d, key in ((sc1, res1, d1, "exp1"), (sc2, res2, d2, "exp2")):
        m = _metrics(sc, res, d)
        m["coordination"] = bool(sc.coordination)
        stage.add(exp / f"{key}_metrics.json", dumps(m, indent=2, sort_keys=True) + "\n")
        _out(
            f"    {sc.name}: collisions "
            + (", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions) or "none")
            + f"; min distance {res.min_distance:.4f} m; completed {sum(res.completed.values())}/{len(res.completed)}"
        )
    _out("5/6 figures and summary")
    with phase("figures and summary"):
        _stage_paper_figures(stage, exp, sc2, res1, res2)
        summary = report.experiments_summary(sc1, res1, d1, sc2, res2, d2, claims)
        ok = report.experiments_reproduced(sc1, res1, d1, sc2, res2, d2)
        stage.add(exp / "summary.md", summary)
    with phase("warehouse-turns"):
        ok = _reproduce_warehouse(stage, out, claims, [("paper-exp1", d1), ("paper-exp2", d2)]) and ok
    _out("6/6 campaigns (in-process): the built-in studies sample-time, gamma-noise, gains")
    run_builtin_studies(out, client=None, stage=stage)
    with phase("writing the files"):
        stage.commit()
    _out(f"wrote {len(stage.files)} files under {out}/ (summary: {exp / 'summary.md'})")
    _out("reproduced: " + ("yes" if ok and not failed else "NO (see the summary)"))
    return EXIT_OK if ok and not failed else EXIT_CHECK


def _reproduce_warehouse(stage, out, claims, checked):
    """warehouse-turns (turns on the spot: Theorem 1's case 2; clothoid lanes): run, figures, and the proof map."""
    import toolkit.report as report
    from toolkit.report import plotting
    from toolkit.scenarios.schema import load_scenario

    sc = load_scenario("warehouse-turns")
    d = desired_check(sc)
    res = _run(sc, label=sc.name)
    exp = out / "experiments"
    m = _metrics(sc, res, d)
    m["coordination"] = bool(sc.coordination)
    stage.add(exp / "warehouse_metrics.json", dumps(m, indent=2, sort_keys=True) + "\n")
    stage.add_figure(
        exp / "warehouse_paths.png",
        plotting.segment_paths_figure(
            [r.path for r in sc.robots],
            sc.diameter,
            "warehouse-turns: stations (turns on the spot) and clothoid-smoothed lanes",
            names=sc.names,
        ),
    )
    stage.add_figure(
        exp / "warehouse_tracking.png",
        plotting.paths_figure(
            res,
            [r.path for r in sc.robots],
            sc.diameter,
            "warehouse-turns: reference (solid) and actual (dotted) paths",
        ),
    )
    stage.add_figure(
        exp / "warehouse_omega_cases.png",
        plotting.omega_cases_figure(
            res,
            res.coordinated,
            "warehouse-turns: omega_ref, v_ref and Theorem 1's cases along the coordinated references",
        ),
    )
    stage.add(out / "proof_map.md", report.proof_map_markdown(checked + [(sc.name, d)], claims))
    cases = {c.case for rv in d.robots for c in rv.intervals}
    _out(
        f"    {sc.name}: collisions {len(res.collisions)}; "
        f"completed {sum(res.completed.values())}/{len(res.completed)}; "
        f"case 2 intervals {'present' if 2 in cases else 'ABSENT'}"
    )
    return d.holds and not res.collisions and all(res.completed.values()) and 2 in cases


def _stage_paper_figures(stage, exp, sc2, res1, res2):
    """The equivalents of the paper's Figs. 2-6 from experiment 1 (``res1``) and experiment 2 (``sc2``, ``res2``)."""
    from toolkit.report import plotting

    stage.add_figure(
        exp / "fig2_distances_exp1.png",
        plotting.distances_figure(res1, "Fig. 2 equivalent: distances to collision, experiment 1 (no coordination)"),
    )
    stage.add_figure(
        exp / "fig3_paths_exp2.png",
        plotting.paths_figure(
            res2,
            [r.path for r in sc2.robots],
            sc2.diameter,
            "Fig. 3 equivalent: reference (solid) and actual (dotted) paths, experiment 2",
        ),
    )
    stage.add_figure(
        exp / "fig4_distances_exp2.png",
        plotting.distances_figure(res2, "Fig. 4 equivalent: distances to collision, experiment 2 (coordination)"),
    )
    stage.add_figure(
        exp / "fig5_linear_velocities_exp2.png",
        plotting.linear_velocities_figure(
            res2,
            float(sc2.controller.v_max),
            "Fig. 5 equivalent: desired, reference and actual linear velocities, experiment 2",
        ),
    )
    stage.add_figure(
        exp / "fig6_angular_velocities_exp2.png",
        plotting.angular_velocities_figure(
            res2,
            float(sc2.controller.omega_max),
            "Fig. 6 equivalent: reference and actual angular velocities, experiment 2",
        ),
    )
