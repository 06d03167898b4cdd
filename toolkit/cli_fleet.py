"""The fleet commands of ``cftc``: scenarios, check, simulate, reproduce, bench.

Kept apart from :mod:`toolkit.cli` for readability; like it, this module is
allowed to print and write files (through the CLI's staging, so a failure
leaves no partial output).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path as FsPath

import numpy as np

from .errors import ParameterError

__all__ = ["add_commands", "experiments_summary"]

EXIT_OK, EXIT_CHECK = 0, 1


def add_commands(sub, staging_cls, out):
    """Register the fleet subcommands on the CLI's subparsers."""
    global Staging, _out
    Staging, _out = staging_cls, out

    s = sub.add_parser("scenarios", help="list the built-in scenarios", description="List the built-in scenarios.")
    s.set_defaults(func=cmd_scenarios)

    c = sub.add_parser("check", help="Theorem 1's hypotheses and the safety analysis of a scenario, before any run "
                                     "(exit 1 if a hypothesis breaks or the verdict is 'fails')",
                       description="Before any run: |v_ref| < v_max, |omega_ref| < omega_max, k_x(t), k_theta(t) > 0 "
                                   "with (18b)-(18c), v_ref uniformly continuous (no jumps), and per time interval "
                                   "which case of Theorem 1 applies. Then the safety analysis: a dry run of the "
                                   "coordination under perfect tracking, the tracking tubes from (19), one line per "
                                   "predicted hazard, and the verdict certified / holds / fails.")
    c.add_argument("scenario", help="scenario YAML file or built-in name (see `cftc scenarios`)")
    c.add_argument("--json", action="store_true", help="print the safety analysis as one JSON object (verdict, hazards, "
                                                        "tubes, smallest margin, sample_time)")
    c.set_defaults(func=cmd_check)

    m = sub.add_parser("simulate", help="run a fleet scenario at its sampling rate and write metrics, series, figures",
                       description="Check the desired references, run the sampled-data fleet (coordination as in the "
                                   "scenario unless overridden), check the coordinated references, and write "
                                   "DIR/metrics.json, DIR/timeseries.csv, DIR/distances.csv and, with --plot, figures.",
                       epilog="Example: cftc simulate paper-exp2 -o out/exp2 --plot")
    m.add_argument("scenario", help="scenario YAML file or built-in name")
    m.add_argument("-o", "--output", required=True, help="output directory")
    g = m.add_mutually_exclusive_group()
    g.add_argument("--no-coordination", action="store_true", help="switch the priority penalties off")
    g.add_argument("--coordination", action="store_true", help="switch the priority penalties on")
    m.add_argument("--plot", action="store_true", help="also write the figures (PNG)")
    m.add_argument("--force", action="store_true", help="run even if the desired references break Theorem 1's hypotheses")
    m.add_argument("--stop-on-collision", action="store_true", help="end the run at the first collision")
    m.add_argument("--duration", type=float, help="override the scenario's duration [s]")
    m.set_defaults(func=cmd_simulate)

    r = sub.add_parser("reproduce", help="the main job: derivations, profiles, checks, the paper's two experiments, reports",
                       description="Run every claim of Theorem 1, build the profiles, check both paper scenarios, run "
                                   "exp1 (no coordination) and exp2 (coordination) and write reports/theorem1.* and "
                                   "reports/experiments/ (the equivalents of the paper's Figs. 2-6 and a summary).")
    r.add_argument("--out", default="reports", help="report directory (default: reports)")
    r.set_defaults(func=cmd_reproduce)

    k = sub.add_parser("compare", help="measure the paper's claimed advantages against baseline laws; write reports/comparison.md",
                       description="Four experiments (large lateral errors, low speed under disturbances, a "
                                   "discontinuous omega_ref, tuning freedom), the same loop and limits for every "
                                   "controller, verdicts on the paper's claims, local modes, and the baselines' "
                                   "symbolic Lyapunov checks.")
    k.add_argument("--out", default="reports", help="report directory (default: reports)")
    k.set_defaults(func=cmd_compare)

    b = sub.add_parser("bench", help="benchmarks with ratios measured side by side in one run",
                       description="profiles: sweep vs CasADi NLP vs toppra; loop: one robot's closed loop vs "
                                   "python-control; fleet: robot-steps/s for random fleets and peak memory.")
    b.add_argument("which", nargs="?", choices=("all", "profiles", "loop", "fleet", "coordination"), default="all")
    b.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    b.add_argument("--figure", help="with 'coordination': also write the six-robot crossroad in both modes "
                                    "(tubes, conflict zones) to this PNG")
    b.set_defaults(func=cmd_bench)


# ---------------------------------------------------------------- helpers
def _progress(label):
    if not sys.stderr.isatty():
        return None

    def show(k, K):
        frac = k / max(K, 1)
        bar = "#" * int(30 * frac)
        print(f"\r{label} [{bar:<30}] {100 * frac:5.1f}%", end="", file=sys.stderr, flush=True)
        if k + 250 >= K:
            print(file=sys.stderr)

    return show


def _check(scenario):
    from .assumptions import check_desired_references

    return check_desired_references(scenario.references(), scenario.controller, scenario.sample_time,
                                    scenario.duration, scenario.a_ref_max)


def _print_check(rep, out):
    out(f"Theorem 1 hypotheses on the {rep.label}: {'HOLD' if rep.holds else 'BROKEN'}")
    for r in rep.robots:
        out(f"  robot {r.robot}: max|v_ref| {r.max_abs_v_ref:.4g} m/s, max|omega_ref| {r.max_abs_omega_ref:.4g} rad/s, "
            f"min k_x {r.min_k_x:.4g}, min k_theta {r.min_k_theta:.4g}, Lipschitz(v_ref) {r.lipschitz_v_ref:.3g} m/s^2")
        for c in r.intervals:
            out(f"      {c.describe()}")
        for v in r.violations:
            out(f"    VIOLATION {v}")


def cmd_scenarios(args) -> int:
    from .scenarios.schema import builtin_names, load_scenario

    for name in builtin_names():
        sc = load_scenario(name)
        _out(f"{name:<14} {len(sc.robots)} robots, {sc.duration:g} s, coordination "
             f"{'on' if sc.coordination else 'off'}: {sc.description.split('.')[0].strip()}.")
    return EXIT_OK


def _safety(sc):
    from .safety import analyse

    return analyse(sc.setup(), sc.method)


def cmd_check(args) -> int:
    from .scenarios.schema import load_scenario

    sc = load_scenario(args.scenario)
    rep = _check(sc)
    saf = _safety(sc)
    if args.json:
        d = saf.to_dict()
        d["scenario"] = sc.name
        d["analysis_seconds"] = round(saf.seconds, 4)
        _out(json.dumps(d, indent=2, sort_keys=True))
    else:
        _out(f"{sc.name}: {len(sc.robots)} robots, T = {sc.sample_time:g} s, duration {sc.duration:g} s")
        _print_check(rep, _out)
        for line in saf.lines():
            _out(line)
    return EXIT_OK if rep.holds and saf.verdict.value != "fails" else EXIT_CHECK


def _timeseries_csv(res) -> str:
    cols = ["x", "y", "theta", "x_ref", "y_ref", "theta_ref", "s", "v_des", "v_ref", "omega_ref", "v", "omega"]
    K = len(res.v)
    lines = ["t,robot," + ",".join(cols)]
    data = [res.x[:K], res.y[:K], res.theta[:K], res.x_ref, res.y_ref, res.theta_ref, res.s[:K], res.v_des,
            res.v_ref, res.omega_ref, res.v, res.omega]
    for k in range(K):
        for r, name in enumerate(res.names):
            lines.append(f"{res.t[k]:.6g},{name}," + ",".join(f"{d[k, r]:.9g}" for d in data))
    return "\n".join(lines) + "\n"


def _distances_csv(res) -> str:
    head = "t," + ",".join(f"delta_{a}_{b}" for a, b in res.pairs)
    rows = [f"{res.t[k]:.6g}," + ",".join(f"{v:.9g}" for v in res.pair_distance[k]) for k in range(len(res.t))]
    return head + "\n" + "\n".join(rows) + "\n"


def _run(sc, coordination=None, duration=None, stop=False, label="run"):
    from .fleet import simulate

    over = {}
    if duration is not None:
        if not duration > 0:
            raise ParameterError(f"--duration: must be > 0, got {duration}")
        over["duration"] = duration
    if stop:
        over["stop_on_collision"] = True
    return simulate(sc.setup(coordination=coordination, **over), progress=_progress(label))


def _metrics(sc, res, desired) -> dict:
    m = res.metrics()
    m["scenario"] = sc.name
    m["theorem1_desired"] = desired.to_dict()
    m["limits"] = {"v_max": float(sc.controller.v_max), "omega_max": float(sc.controller.omega_max),
                   "diameter": sc.diameter, "gamma": sc.gamma, "sample_time": sc.sample_time}
    m["stats"] = {k: v for k, v in m["stats"].items() if "second" not in k and "per_s" not in k}  # deterministic
    return m


def cmd_simulate(args) -> int:
    from .scenarios.schema import load_scenario

    out_dir = FsPath(args.output)
    if out_dir.exists() and not out_dir.is_dir():
        raise ParameterError(f"-o: {args.output!r} exists and is not a directory")
    sc = load_scenario(args.scenario)
    desired = _check(sc)
    if not desired.holds and not args.force:
        _print_check(desired, _out)
        _out(f"refusing to run {sc.name}: the desired references break Theorem 1's hypotheses (use --force)")
        return EXIT_CHECK
    coord = True if args.coordination else (False if args.no_coordination else None)
    res = _run(sc, coord, args.duration, args.stop_on_collision, label=sc.name)
    stage = Staging()
    metrics = _metrics(sc, res, desired)
    metrics["coordination"] = bool(sc.coordination if coord is None else coord)
    from dataclasses import replace as _replace

    from .safety import prediction_outcomes, tube_excursion

    run_sc = sc if coord is None else _replace(sc, coordination=coord)
    saf = _safety(run_sc)
    metrics["coordination_method"] = run_sc.method if metrics["coordination"] else None
    metrics["verdict"] = saf.verdict.value
    metrics["hazards_predicted"] = prediction_outcomes(saf, res)
    if metrics["coordination"] and run_sc.method == "planned":
        metrics["tube_excursion"] = tube_excursion(res, sc.controller, saf)
    stage.add(out_dir / "metrics.json", json.dumps(metrics, indent=2, sort_keys=True) + "\n")
    stage.add(out_dir / "timeseries.csv", _timeseries_csv(res))
    if res.pair_distance is not None:
        stage.add(out_dir / "distances.csv", _distances_csv(res))
    if args.plot:
        _stage_figures(stage, out_dir, sc, res, tag=sc.name)
    stage.commit()
    _out(f"{sc.name}: {res.status}, {res.stats['steps']} samples of {len(res.names)} robots in "
         f"{res.stats['seconds']:.2f} s, coordination {'on' if metrics['coordination'] else 'off'}")
    _out("  collisions: " + (", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions) or "none"))
    _out(f"  min distance to collision {res.min_distance:.4f} m ({'-'.join(res.min_distance_pair)} at "
         f"{res.min_distance_time:.2f} s); max|v| {metrics['max_abs_v']:.4g} m/s, max|omega| {metrics['max_abs_omega']:.4g} rad/s")
    _out(f"  Theorem 1 on the coordinated references: {'holds' if res.coordinated.holds else 'BROKEN'}")
    _out(f"  safety verdict before the run: {saf.verdict.value}; predicted hazards: "
         + (", ".join(f"{h['what']} ({'-'.join(h['robots'])}: {'came true' if h['came_true'] else 'did not happen'})"
                      for h in metrics["hazards_predicted"]) or "none"))
    if "tube_excursion" in metrics:
        _out(f"  largest tube excursion max_t V_i(t) - V_i(0): {metrics['tube_excursion']['max_over_fleet']:.3g}")
    _out("wrote " + ", ".join(str(p) for p in stage.files))
    bad = metrics["coordination"] and (bool(res.collisions) or res.status == "deadlock")
    if bad:
        _out(f"coordinated run {'collided' if res.collisions else 'deadlocked'}: exit 1 (all output written)")
    return EXIT_CHECK if bad else EXIT_OK


def _stage_figures(stage, out_dir, sc, res, tag, names=None):
    from . import plotting

    names = names or {}
    lim = sc.controller
    paths = [r.path for r in sc.robots]
    files = {}
    if res.pair_distance is not None:
        files["distances"] = plotting.distances_figure(res, f"{tag}: distances to collision (29)")
    files["paths"] = plotting.paths_figure(res, paths, sc.diameter,
                                           f"{tag}: reference (solid) and actual (dotted) paths")
    files["linear_velocities"] = plotting.linear_velocities_figure(res, float(lim.v_max),
                                                                   f"{tag}: desired, reference and actual linear velocities")
    files["angular_velocities"] = plotting.angular_velocities_figure(res, float(lim.omega_max),
                                                                     f"{tag}: reference and actual angular velocities")
    for key, fig in files.items():
        stage.add_figure(out_dir / names.get(key, f"{key}.png"), fig)


# ---------------------------------------------------------------- reproduce
def cmd_reproduce(args) -> int:
    from . import cli as core
    from .plotting import profile_figure
    from .scenarios.schema import load_scenario

    out = core.check_out_dir(args.out)
    exp = out / "experiments"
    stage = Staging()
    _out("1/5 derivations: every claim of Theorem 1 against the code")
    ns = type("A", (), {"controller": None, "name": None, "baselines": False})()
    claims, desc, secs = core._run_claims(ns, quiet=True)
    failed = [c.id for c in claims if c.verdict == "fails"]
    _out(f"    {len(claims)} claims, {len(failed)} failed ({secs:.2f} s)")
    core._stage_theorem1(stage, out, claims, desc)
    _out("2/5 profiles and scenarios")
    sc1, sc2 = load_scenario("paper-exp1"), load_scenario("paper-exp2")
    r3 = next(r for r in sc2.robots if r.profile_kind == "optimal")
    stage.add_figure(exp / "profile_robot3.png",
                     profile_figure(r3.profile, r3.path, title=f"paper-exp2, robot {r3.name}: optimal v_des(s) and its caps"))
    _out("3/5 Theorem 1's hypotheses on the desired references")
    d1, d2 = _check(sc1), _check(sc2)
    _out(f"    paper-exp1: {'hold' if d1.holds else 'BROKEN'}; paper-exp2: {'hold' if d2.holds else 'BROKEN'}")
    _out("4/5 experiments at 25 Hz")
    res1 = _run(sc1, label="paper-exp1")
    res2 = _run(sc2, label="paper-exp2")
    for sc, res, d, key in ((sc1, res1, d1, "exp1"), (sc2, res2, d2, "exp2")):
        m = _metrics(sc, res, d)
        m["coordination"] = bool(sc.coordination)
        stage.add(exp / f"{key}_metrics.json", json.dumps(m, indent=2, sort_keys=True) + "\n")
        _out(f"    {sc.name}: collisions " + (", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s"
                                                     for c in res.collisions) or "none")
             + f"; min distance {res.min_distance:.4f} m; completed {sum(res.completed.values())}/{len(res.completed)}")
    _out("5/5 figures and summary")
    from . import plotting

    stage.add_figure(exp / "fig2_distances_exp1.png", plotting.distances_figure(
        res1, "Fig. 2 equivalent: distances to collision, experiment 1 (no coordination)"))
    stage.add_figure(exp / "fig3_paths_exp2.png", plotting.paths_figure(
        res2, [r.path for r in sc2.robots], sc2.diameter,
        "Fig. 3 equivalent: reference (solid) and actual (dotted) paths, experiment 2"))
    stage.add_figure(exp / "fig4_distances_exp2.png", plotting.distances_figure(
        res2, "Fig. 4 equivalent: distances to collision, experiment 2 (coordination)"))
    stage.add_figure(exp / "fig5_linear_velocities_exp2.png", plotting.linear_velocities_figure(
        res2, float(sc2.controller.v_max), "Fig. 5 equivalent: desired, reference and actual linear velocities, experiment 2"))
    stage.add_figure(exp / "fig6_angular_velocities_exp2.png", plotting.angular_velocities_figure(
        res2, float(sc2.controller.omega_max), "Fig. 6 equivalent: reference and actual angular velocities, experiment 2"))
    summary, ok = experiments_summary(sc1, res1, d1, sc2, res2, d2, claims)
    stage.add(exp / "summary.md", summary)
    stage.commit()
    _out(f"wrote {len(stage.files)} files under {out}/ (summary: {exp / 'summary.md'})")
    _out("reproduced: " + ("yes" if ok and not failed else "NO (see the summary)"))
    return EXIT_OK if ok and not failed else EXIT_CHECK


def experiments_summary(sc1, res1, d1, sc2, res2, d2, claims):
    """The Markdown summary of the two experiments, and whether they reproduce the paper."""
    c12 = [c for c in res1.collisions if set(c.robots) == {"1", "2"}]
    ok = bool(c12) and not res2.collisions and all(res2.completed.values()) and d1.holds and d2.holds
    vmax, wmax = float(sc2.controller.v_max), float(sc2.controller.omega_max)
    lines = ["# The paper's experiments, reproduced in simulation", "",
             "Generated by `cftc reproduce` from the built-in scenarios `paper-exp1` and `paper-exp2` "
             "(`toolkit/scenarios/builtin/`): the paper's controller (32), v_max = 0.1 m/s, omega_max = 2 rad/s, "
             f"25 Hz, E-puck diameter D = {sc2.diameter:g} m, penalty threshold gamma = {sc2.gamma:g} m. "
             "The paper's layout is not published; this is a warehouse-like layout with one-way lanes, a crossing, "
             "lines and arcs, different start times and speeds and initial poses off the reference.", "",
             f"**Reproduced: {'yes' if ok else 'NO'}.** "
             + (f"Without coordination robots 1 and 2 collide at {c12[0].time:.2f} s (the paper: after 27 s). "
                if c12 else "Robots 1 and 2 do not collide without coordination. ")
             + (f"With coordination nobody collides (minimum distance to collision {res2.min_distance:.4f} m, centres "
                f"{res2.min_distance + sc2.diameter:.3f} m apart) and every path is completed."
                if not res2.collisions else "With coordination there are collisions."), "",
             "| | experiment 1 (no coordination) | experiment 2 (coordination) |", "|---|---|---|"]

    def coll(res):
        return ", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions) or "none"

    lines += [f"| collisions | {coll(res1)} | {coll(res2)} |",
              f"| min distance to collision [m] | {res1.min_distance:.4f} ({'-'.join(res1.min_distance_pair)}) | "
              f"{res2.min_distance:.4f} ({'-'.join(res2.min_distance_pair)} at {res2.min_distance_time:.2f} s) |",
              f"| max abs(v) [m/s] (limit {vmax:g}) | {np.max(np.abs(res1.v)):.4f} | {np.max(np.abs(res2.v)):.4f} |",
              f"| max abs(omega) [rad/s] (limit {wmax:g}) | {np.max(np.abs(res1.omega)):.4f} | {np.max(np.abs(res2.omega)):.4f} |",
              f"| paths completed | {sum(res1.completed.values())}/{len(res1.completed)} | "
              f"{sum(res2.completed.values())}/{len(res2.completed)} |",
              f"| Theorem 1, desired references | {'hold' if d1.holds else 'BROKEN'} | {'hold' if d2.holds else 'BROKEN'} |",
              f"| Theorem 1, coordinated references | {'hold' if res1.coordinated.holds else 'BROKEN'} | "
              f"{'hold' if res2.coordinated.holds else 'BROKEN'} |",
              f"| derivations (`reports/theorem1.md`) | {sum(c.verdict != 'fails' for c in claims)}/{len(claims)} hold | |", ""]
    lines += ["## Per robot (experiment 2)", "", "| robot | desired profile | start [s] | finish [s] | max abs(v) | "
              "max abs(omega) | max abs(v_ref) | max abs(omega_ref) | min k_x | min k_theta |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for i, r in enumerate(sc2.robots):
        rv = res2.coordinated.robots[i]
        fin = res2.finish_time[r.name]
        lines.append(f"| {r.name} | {r.profile_kind} | {r.start_time:g} | {'-' if fin is None else f'{fin:.2f}'} | "
                     f"{np.max(np.abs(res2.v[:, i])):.4f} | {np.max(np.abs(res2.omega[:, i])):.4f} | "
                     f"{rv.max_abs_v_ref:.4f} | {rv.max_abs_omega_ref:.4f} | {rv.min_k_x:.4f} | {rv.min_k_theta:.4f} |")
    lines += ["", "## Priority decisions (experiment 2, the paper's rules)", ""]
    lines += [f"- t = {t:.2f} s: robot {lo} yields to robot {hi} ({rule})" for t, lo, hi, rule in res2.decisions] or ["- none"]
    lines += ["", "## Theorem 1's cases along the coordinated references (experiment 2)", ""]
    for rv in res2.coordinated.robots:
        lines.append(f"- robot {rv.robot}: " + "; ".join(c.describe() for c in rv.intervals))
    lines += ["", "Before a robot starts and after it stops, v_ref = 0 and, on a path, omega_ref = kappa v_ref = 0 too: "
              "neither case of Theorem 1 covers these intervals (x_e and theta_e still converge; y_e is not "
              "guaranteed to). The paper's remark that a robot stopped by the penalty keeps asymptotic stability "
              "when omega_ref is nonzero cannot apply to path-following references, whose omega_ref vanishes "
              "with v_ref.", "",
              "## Figures", "",
              "- Fig. 2: ![distances, experiment 1](fig2_distances_exp1.png)",
              "- Fig. 3: ![paths, experiment 2](fig3_paths_exp2.png)",
              "- Fig. 4: ![distances, experiment 2](fig4_distances_exp2.png)",
              "- Fig. 5: ![linear velocities, experiment 2](fig5_linear_velocities_exp2.png)",
              "- Fig. 6: ![angular velocities, experiment 2](fig6_angular_velocities_exp2.png)",
              "- Robot 3's optimal profile: ![profile](profile_robot3.png)", ""]
    return "\n".join(lines), ok


# ---------------------------------------------------------------- compare
def _baseline_laws():
    from .controllers import JLN2001, Jiang1997, Kanayama1990

    return [("kanayama1990", Kanayama1990(1.0, 220.0, 14.5)), ("jiang1997", Jiang1997(0.725, 1.0, 220.0)),
            ("jln2001-reconstructed", JLN2001(22.0, 0.05, 20.0, 1.45, 0.5))]


def baseline_subjects():
    """``(subjects, descriptions)`` of the baseline laws for ``cftc derive --baselines``."""
    laws = _baseline_laws()
    desc = {"kanayama1990": "Kanayama et al. 1990, K_x = 1, K_y = 220, K_theta = 14.5",
            "jiang1997": "Jiang & Nijmeijer 1997, c_1 = 0.725, c_2 = 1, gamma = 220",
            "jln2001-reconstructed": "Jiang, Lefeber & Nijmeijer 2001 (RECONSTRUCTED), l = 22, tanh saturations"}
    return laws, desc


def baseline_claims():
    """The Lyapunov claims (19), (20) and the sign of (20) for each baseline law."""
    import derivations
    from derivations import functions, lyapunov

    laws = _baseline_laws()
    from .shaping import TANH

    proved = {"tanh": functions.claim_saturation_in_S(TANH).verdict == derivations.HOLDS}
    out = []
    for name, law in laws:
        out += [lyapunov.claim_lyapunov_candidate(law, name), lyapunov.claim_dissipation(law, name),
                lyapunov.claim_dissipation_sign(law, name, proved)]
    return out


def cmd_compare(args) -> int:
    from . import cli as core
    from . import compare, plotting, report

    out = core.check_out_dir(args.out)
    _out("running the four experiments (about 10 s)")
    res = compare.run_all()
    verdicts = compare.verdicts(res["lateral"][0], res["low_speed"][0], res["blend"][0], res["tuning"][0])
    claims = baseline_claims()
    stage = Staging()
    stage.add(out / "comparison.md", report.comparison_markdown(res, verdicts, claims, compare.DIST.describe()))
    fig_dir = out / "comparison"
    y0s = sorted({r["y0"] for r in res["lateral"][0]})
    stage.add_figure(fig_dir / "lateral_y0_1.png", plotting.comparison_lateral_figure(res["lateral"][1], y0s.index(1.0), 1.0))
    stage.add_figure(fig_dir / "low_speed.png", plotting.comparison_low_speed_figure(res["low_speed"][0]))
    stage.add_figure(fig_dir / "blend.png", plotting.comparison_blend_figure(res["blend"][1]))
    stage.add_figure(fig_dir / "tuning.png", plotting.comparison_tuning_figure(res["tuning"][0]))
    stage.commit()
    for claim, verdict, _ in verdicts:
        _out(f"  {verdict:<14} {claim}")
    bad = [c.id for c in claims if c.verdict == "fails"]
    _out(f"  baselines' Lyapunov claims: {len(claims) - len(bad)}/{len(claims)} hold" + (f" (failed: {bad})" if bad else ""))
    _out("wrote " + ", ".join(str(p) for p in stage.files))
    return EXIT_CHECK if bad else EXIT_OK


# ---------------------------------------------------------------- bench
def cmd_bench(args) -> int:
    from . import bench

    if args.figure is not None:
        if args.which != "coordination":
            raise ParameterError(f"--figure: only with 'coordination', got {args.which!r}")
        fig_path = FsPath(args.figure)
        if fig_path.exists() and fig_path.is_dir():
            raise ParameterError(f"--figure: {args.figure!r} is a directory")

    if args.which in ("all", "profiles"):
        sizes = (100, 500) if args.quick else (100, 500, 2000)
        _out("Velocity profiles on a line-arc-line path (best of repeated runs, seconds). NLP cold: re-solve from a")
        _out("generic start; NLP warm: re-solve started from the sweep's profile; NLP jerk: with jerk_max = 0.5 m/s^3.")
        _out(f"{'N':>6} {'sweep':>9} {'NLP build':>10} {'NLP cold':>9} {'NLP warm':>9} {'NLP jerk':>9} {'toppra':>9} "
             f"{'toppra/sweep':>13} {'toppra/warm':>12} {'T NLP-T sweep':>14} {'T toppra-T sweep':>17}")
        for r in bench.profile_benchmark(sizes):
            _out(f"{r['N']:>6} {r['sweep_s']:>9.5f} {r['nlp_build_s']:>10.4f} {r['nlp_solve_s']:>9.4f} "
                 f"{r['nlp_warm_solve_s']:>9.4f} {r['nlp_jerk_solve_s']:>9.4f} {r['toppra_s']:>9.4f} "
                 f"{r['toppra_s'] / r['sweep_s']:>13.1f} {r['toppra_s'] / r['nlp_warm_solve_s']:>12.2f} "
                 f"{r['T_nlp'] - r['T_sweep']:>14.2e} {r['T_toppra'] - r['T_sweep']:>17.2e}")
    if args.which in ("all", "loop"):
        r = bench.closed_loop_comparison(batch=100 if args.quick else 1000)
        _out("One robot, 60 s at 25 Hz, the same sampled-data loop (seconds):")
        _out(f"  python-control nlsys input_output_response: {r['python_control_nlsys_s']:.4f}")
        _out(f"  toolkit, CasADi-compiled loop:              {r['casadi_loop_s']:.5f}  "
             f"({r['casadi_vs_nlsys']:.1f}x faster; one-time build {r['casadi_build_s']:.3f} s)")
        _out(f"  toolkit, NumPy harness, one robot:          {r['numpy_single_s']:.4f}  ({r['numpy_single_vs_nlsys']:.2f}x)")
        _out(f"  toolkit, NumPy harness, {r['batch']} robots batched: {r['numpy_batch_s']:.4f} total, "
             f"{r['numpy_batch_per_traj_s'] * 1e3:.3f} ms per trajectory ({r['batch_per_traj_vs_nlsys']:.0f}x faster per trajectory)")
        _out(f"  max state difference to python-control: CasADi {r['max_state_difference_casadi']:.1e}, "
             f"NumPy {r['max_state_difference_numpy']:.1e}")
    if args.which in ("all", "coordination"):
        from .bench_coordination import coordination_benchmark, format_rows

        for line in format_rows(coordination_benchmark(fleets=20 if args.quick else 200,
                                                       scaling=(10, 100) if args.quick else (10, 100, 1000))):
            _out(line)
        if args.figure is not None:
            from .bench_coordination import crossroad_panels
            from .plotting import coordination_figure

            panels, D = crossroad_panels()
            stage = Staging()
            stage.add_figure(FsPath(args.figure), coordination_figure(
                panels, D, "Six-robot crossroad: the paper's feedback coordination vs the planned mode"))
            stage.commit()
            _out(f"wrote {args.figure}")
    if args.which in ("all", "fleet"):
        sizes = (10, 100, 1000) if args.quick else (10, 100, 1000, 10000)
        _out("Coordinated fleets of random robots, 60 s at 25 Hz (summary recording; memory with full recording):")
        _out(f"{'n':>6} {'loop s':>8} {'robot-steps/s':>14} {'x real time':>12} {'peak MiB':>9} {'collisions':>11}")
        for r in bench.fleet_benchmark(sizes, memory_for=None if args.quick else 10000):
            _out(f"{r['n']:>6} {r['loop_s']:>8.3f} {r['robot_steps_per_s']:>14,.0f} {r['real_time_factor']:>12.1f} "
                 f"{'-' if r['peak_memory_MiB'] is None else format(r['peak_memory_MiB'], '.0f'):>9} {r['collisions']:>11}")
    return EXIT_OK
