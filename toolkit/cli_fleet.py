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

__all__ = ["add_commands", "experiments_summary", "run_builtin_studies"]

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
    m.add_argument("--animate", metavar="RUN.gif", help="also write an animation of the fleet (GIF, Pillow)")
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

    cp = sub.add_parser("campaign",
                        help="Monte Carlo runs and parameter sweeps of a scenario, locally or on a Dask cluster",
                        description="Run every combination of a campaign file's varied keys times its seeds; stream "
                                    "DIR/runs.csv as runs finish; write DIR/summary.md (means, quantiles, Wilson "
                                    "intervals) and figures. Default: a local Dask cluster of this machine.",
                        epilog="Example: cftc campaign gamma-noise -o out/gn; on a cluster: cftc campaign FILE -o DIR "
                               "--scheduler tcp://host:8786. Built-ins: sample-time, gamma-noise, gains.")
    cp.add_argument("file", help="campaign YAML file or built-in name")
    cp.add_argument("-o", "--output", required=True, help="output directory")
    wg = cp.add_mutually_exclusive_group()
    wg.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler (tcp://host:8786)")
    wg.add_argument("--workers", type=int, metavar="N",
                    help="worker processes of the local cluster (default: one per core; 0: in this process)")
    cp.add_argument("--resume", action="store_true", help="keep DIR/runs.csv and run only the missing runs")
    cp.set_defaults(func=cmd_campaign)

    b = sub.add_parser("bench", help="benchmarks with ratios measured side by side in one run",
                       description="profiles: sweep vs CasADi NLP vs toppra; loop: one robot's closed loop vs "
                                   "python-control; fleet: robot-steps/s for random fleets and peak memory.")
    b.add_argument("which", nargs="?", choices=("all", "profiles", "loop", "fleet", "coordination", "faults", "campaign"), default="all")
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
    cons = _fault_check(sc)
    if args.json:
        d = rep.to_dict()  # Theorem 1 on the desired references: holds, violations, robots
        d.update(saf.to_dict())  # the safety analysis: verdict, hazards, tubes, sample_time, ...
        d["scenario"] = sc.name
        d["analysis_seconds"] = round(saf.seconds, 4)
        if cons:
            d["faults_void"] = [c.to_dict() for c in cons]
        _out(json.dumps(d, indent=2, sort_keys=True))
    else:
        _out(f"{sc.name}: {len(sc.robots)} robots, T = {sc.sample_time:g} s, duration {sc.duration:g} s")
        _print_check(rep, _out)
        for line in saf.lines():
            _out(line)
        _print_faults(cons, _out)
    # A fault that is predicted to deadlock or collide a robot is a hazard like any other.
    faulty = any(c.kind.startswith("predicted") for c in cons)
    return EXIT_OK if rep.holds and saf.verdict.value != "fails" and not faulty else EXIT_CHECK


def _fault_check(sc):
    from .faults import scenario_consequences

    return scenario_consequences(sc)


def _print_faults(cons, out):
    if cons:
        out("Guarantees voided by the scenario's sensing, actuation and faults (predicted from the references):")
        for c in cons:
            out(f"  {c.describe()}")


def _commit_uninterrupted(stage):
    """Move the staged files into place with Ctrl-C deferred, so a directory is never half-written."""
    import signal

    caught = []
    try:
        old = signal.signal(signal.SIGINT, lambda *a: caught.append(a))
    except ValueError:  # not the main thread: no signals to defer
        stage.commit()
        return
    try:
        stage.commit()
    finally:
        signal.signal(signal.SIGINT, old)
    if caught:
        raise KeyboardInterrupt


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
    if args.animate is not None and FsPath(args.animate).suffix.lower() != ".gif":
        raise ParameterError(f"--animate: must name a .gif file, got {args.animate!r}")
    _print_faults(_fault_check(sc), _out)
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
    if args.plot and len(res.v):
        _stage_figures(stage, out_dir, sc, res, tag=sc.name)
    if args.animate is not None and len(res.v):
        stage.add(FsPath(args.animate), _animation_bytes(res, sc))
    _commit_uninterrupted(stage)
    if res.status == "aborted":
        _out(f"{sc.name}: aborted: {res.reason}")
        _out("wrote what was computed: " + ", ".join(str(p) for p in stage.files))
        return 130 if "KeyboardInterrupt" in res.reason else 3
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


def _animation_bytes(res, sc) -> bytes:
    import tempfile

    from matplotlib.animation import PillowWriter

    from . import plotting

    anim = plotting.fleet_animation(res, [r.path for r in sc.robots], sc.diameter, title=sc.name)
    with tempfile.TemporaryDirectory() as tmp:
        f = FsPath(tmp) / "run.gif"
        anim.save(f, writer=PillowWriter(fps=10))
        import matplotlib.pyplot as plt

        plt.close(anim._fig)
        return f.read_bytes()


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
    _out("1/6 derivations: every claim of Theorem 1 against the code")
    ns = type("A", (), {"controller": None, "name": None, "baselines": False})()
    claims, desc, secs = core._run_claims(ns, quiet=True)
    failed = [c.id for c in claims if c.verdict == "fails"]
    _out(f"    {len(claims)} claims, {len(failed)} failed ({secs:.2f} s)")
    core._stage_theorem1(stage, out, claims, desc)
    _out("2/6 profiles and scenarios")
    sc1, sc2 = load_scenario("paper-exp1"), load_scenario("paper-exp2")
    r3 = next(r for r in sc2.robots if r.profile_kind == "optimal")
    stage.add_figure(exp / "profile_robot3.png",
                     profile_figure(r3.profile, r3.path, title=f"paper-exp2, robot {r3.name}: optimal v_des(s) and its caps"))
    _out("3/6 Theorem 1's hypotheses on the desired references")
    d1, d2 = _check(sc1), _check(sc2)
    _out(f"    paper-exp1: {'hold' if d1.holds else 'BROKEN'}; paper-exp2: {'hold' if d2.holds else 'BROKEN'}")
    _out("4/6 experiments at 25 Hz")
    res1 = _run(sc1, label="paper-exp1")
    res2 = _run(sc2, label="paper-exp2")
    for sc, res, d, key in ((sc1, res1, d1, "exp1"), (sc2, res2, d2, "exp2")):
        m = _metrics(sc, res, d)
        m["coordination"] = bool(sc.coordination)
        stage.add(exp / f"{key}_metrics.json", json.dumps(m, indent=2, sort_keys=True) + "\n")
        _out(f"    {sc.name}: collisions " + (", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s"
                                                     for c in res.collisions) or "none")
             + f"; min distance {res.min_distance:.4f} m; completed {sum(res.completed.values())}/{len(res.completed)}")
    _out("5/6 figures and summary")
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
    ok = _reproduce_warehouse(stage, out, claims, [("paper-exp1", d1), ("paper-exp2", d2)]) and ok
    _out("6/6 campaigns (in-process): the built-in studies sample-time, gamma-noise, gains")
    run_builtin_studies(out, client=None, stage=stage)
    stage.commit()
    _out(f"wrote {len(stage.files)} files under {out}/ (summary: {exp / 'summary.md'})")
    _out("reproduced: " + ("yes" if ok and not failed else "NO (see the summary)"))
    return EXIT_OK if ok and not failed else EXIT_CHECK


def _reproduce_warehouse(stage, out, claims, checked):
    """warehouse-turns (turns on the spot: Theorem 1's case 2; clothoid lanes): run, figures, and the proof map."""
    from . import plotting, report
    from .scenarios.schema import load_scenario

    sc = load_scenario("warehouse-turns")
    d = _check(sc)
    res = _run(sc, label=sc.name)
    exp = out / "experiments"
    m = _metrics(sc, res, d)
    m["coordination"] = bool(sc.coordination)
    stage.add(exp / "warehouse_metrics.json", json.dumps(m, indent=2, sort_keys=True) + "\n")
    stage.add_figure(exp / "warehouse_paths.png", plotting.segment_paths_figure(
        [r.path for r in sc.robots], sc.diameter,
        "warehouse-turns: stations (turns on the spot) and clothoid-smoothed lanes", names=sc.names))
    stage.add_figure(exp / "warehouse_tracking.png", plotting.paths_figure(
        res, [r.path for r in sc.robots], sc.diameter, "warehouse-turns: reference (solid) and actual (dotted) paths"))
    stage.add_figure(exp / "warehouse_omega_cases.png", plotting.omega_cases_figure(
        res, res.coordinated,
        "warehouse-turns: omega_ref, v_ref and Theorem 1's cases along the coordinated references"))
    stage.add(out / "proof_map.md", report.proof_map_markdown(checked + [(sc.name, d)], claims))
    cases = {c.case for rv in d.robots for c in rv.intervals}
    _out(f"    {sc.name}: collisions {len(res.collisions)}; "
         f"completed {sum(res.completed.values())}/{len(res.completed)}; "
         f"case 2 intervals {'present' if 2 in cases else 'ABSENT'}")
    return d.holds and not res.collisions and all(res.completed.values()) and 2 in cases


def _verdict_counts(claims) -> str:
    """``"26 hold, 10 hold under assumptions, 1 checked numerically, 6 not applicable"`` (none failed)."""
    order = ("holds", "holds under assumptions", "checked numerically", "not applicable", "fails")
    names = {"holds": "hold", "holds under assumptions": "hold under assumptions", "fails": "fail"}
    counts = {v: sum(str(getattr(c.verdict, "value", c.verdict)) == v for c in claims) for v in order}
    return ", ".join(f"{counts[v]} {names.get(v, v)}" for v in order if counts[v]) + f" ({len(claims)} claims)"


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
              f"| derivations (`reports/theorem1.md`) | {_verdict_counts(claims)} | |", ""]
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
        _out("Clothoid-smoothed line-arc-line, alpha_max = 0.5 rad/s^2 binding on kappa' v^2 + kappa a: the NLP is the")
        _out("reference (exact at both ends of each interval), the sweep is conservative, toppra collocates (seconds):")
        _out(f"{'N':>6} {'sweep':>9} {'NLP':>9} {'toppra':>9} {'toppra/sweep':>13} {'toppra/NLP':>11} "
             f"{'T NLP':>9} {'sweep gap':>10} {'T toppra-T NLP':>15}")
        for r in bench.clothoid_profile_benchmark(sizes):
            _out(f"{r['N']:>6} {r['sweep_s']:>9.5f} {r['nlp_resolve_s']:>9.4f} {r['toppra_s']:>9.4f} "
                 f"{r['toppra_s'] / r['sweep_s']:>13.1f} {r['toppra_s'] / r['nlp_resolve_s']:>11.2f} "
                 f"{r['T_nlp']:>9.4f} {100 * (r['T_sweep'] - r['T_nlp']) / r['T_nlp']:>9.2f}% "
                 f"{r['T_toppra'] - r['T_nlp']:>15.2e}")
    if args.which in ("all", "loop"):
        r = bench.closed_loop_comparison(batch=100 if args.quick else 1000)
        q, d = r["ratio"], r["max_state_difference"]
        _out("One robot, 60 s at 25 Hz, the same sampled-data loop (best of repeats; ratio = fair baseline / this):")
        _out(f"  fair baseline: python-control nlsys + input_output_response, update in scalar math: "
             f"{r['fair_python_control_s'] * 1e3:8.3f} ms  1x")
        rows = [("the same update in a plain Python loop", r["plain_python_s"], "plain_python"),
                ("python-control with the toolkit's NumPy law on scalars", r["python_control_numpy_law_s"],
                 "python_control_numpy_law"),
                (f"compiled loop, {r['compiled_backend']} (build {r['compiled_build_s']:.2f} s, cached)",
                 r["compiled_s"], "compiled"),
                ("the same loop on CasADi's VM (no compiler)", r["casadi_vm_s"], "casadi_vm"),
                ("NumPy harness, one robot", r["numpy_single_s"], "numpy_single"),
                (f"NumPy harness, {r['batch']} robots batched, per trajectory", r["numpy_batch_per_traj_s"],
                 "numpy_batch_per_traj"),
                (f"NumPy batched loop, summaries only (toolkit.batched), {r['batch']} runs, per trajectory",
                 r["numpy_summary_per_traj_s"], "numpy_summary_per_traj")]
        for label, sec, key in rows:
            diff = d.get(key.replace("_per_traj", ""), float("nan"))  # the anchor's states, same initial pose
            _out(f"  {label:<78} {sec * 1e3:8.3f} ms  {q[key]:7.1f}x  (states differ by {diff:.1e})")
    if args.which == "campaign":
        r = bench.campaign_benchmark(runs=1000 if args.quick else 10000, exp2_runs=40 if args.quick else 1000)
        _out(f"Campaign of {r['single_robot_runs']} single-robot runs of 60 s on a fresh 2-worker LocalCluster "
             f"(start {r['cluster_start_s']:.2f} s): {r['single_robot_total_s']:.2f} s in all, "
             f"{r['single_robot_runs_per_s']:.0f} runs/s (batches of {r['single_robot_batch']})")
        _out(f"  plain serial Python loop over fleet.simulate: {r['serial_simulate_runs_per_s']:.1f} runs/s; "
             f"campaign / serial = {r['single_robot_vs_serial']:.0f}x")
        _out(f"{r['exp2_runs']} paper-exp2 runs: 1 worker {r['exp2_1_workers_runs_per_s']:.2f} runs/s, 2 workers "
             f"{r['exp2_2_workers_runs_per_s']:.2f} runs/s: {r['exp2_scaling']:.2f}x")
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
    if args.which in ("all", "faults"):
        _bench_faults(bench, args.quick)
    if args.which in ("all", "fleet"):
        sizes = (10, 100, 1000) if args.quick else (10, 100, 1000, 10000)
        _out("Coordinated fleets of random robots, 60 s at 25 Hz (summary recording; memory with full recording):")
        _out("(median of 5 runs up to n = 1000; pyrvo: ORCA in C++ on the same start poses, preferred velocities set")
        _out(" from Python each step; noise+latency: 3 mm, 0.03 rad, 2 samples)")
        _out(f"{'n':>6} {'loop s':>8} {'robot-steps/s':>14} {'x real time':>12} {'peak MiB':>9} {'collisions':>11} "
             f"{'noise+latency slowdown':>23} {'pyrvo steps/s':>14} {'vs pyrvo':>9}")
        for r in bench.fleet_benchmark(sizes, memory_for=None if args.quick else 10000):
            _out(f"{r['n']:>6} {r['loop_s']:>8.3f} {r['robot_steps_per_s']:>14,.0f} {r['real_time_factor']:>12.1f} "
                 f"{'-' if r['peak_memory_MiB'] is None else format(r['peak_memory_MiB'], '.0f'):>9} {r['collisions']:>11} "
                 f"{r['noisy_slowdown']:>22.2f}x "
                 + ("{:>14} {:>9}".format("-", "-") if r["pyrvo_steps_per_s"] is None else
                    f"{r['pyrvo_steps_per_s']:>14,.0f} {r['vs_pyrvo']:>8.2f}x"))
    return EXIT_OK


def _bench_faults(bench, quick):
    from .robustness import SENSING_GRID, sensing_sweep, stop_in_each_lane
    from .scenarios.schema import load_scenario

    sc = load_scenario("paper-exp2")
    grid = SENSING_GRID[::4] if quick else SENSING_GRID
    fleets = [("paper-exp2 (feedback, rules)", sc.setup())]
    fleets.append(("random fleet n=20 (feedback, ranks)", bench.random_fleet(20, duration=20.0 if quick else 60.0)))
    _out("Sensing noise and latency (seed 2009): collisions, min distance to collision, completion, RMS of the true")
    _out("position error (largest / mean over robots). Planned coordination: see clock_rates (branch i10's planner).")
    for label, setup in fleets:
        _out(f"  {label}")
        _out(f"  {'pos mm':>7} {'head rad':>9} {'lat':>4} {'status':>11} {'collisions':>11} {'min dist m':>11} "
             f"{'completed':>10} {'RMS max mm':>11} {'RMS mean mm':>12}")
        rows = sensing_sweep(setup, grid)
        for r in rows:
            _out(f"  {r['position_noise'] * 1e3:>7g} {r['heading_noise']:>9g} {r['latency']:>4d} {r['status']:>11} "
                 f"{r['collisions']:>11d} {r['min_distance']:>11.4f} {r['completed']:>6d}/{r['robots']:<3d} "
                 f"{r['rms_mm']:>11.2f} {r['rms_mean_mm']:>12.2f}")
        for reason in dict.fromkeys(r["reason"] for r in rows if r["reason"]):
            _out(f"    aborted: {reason}")
    for where, frac in (("halfway along its path", 0.5), ("at its first crossing", None)):
        _out(f"One robot of paper-exp2 stops dead {where}: predicted before the run, then simulated")
        for r in stop_in_each_lane(sc, frac):
            pred = ", ".join(f"{k}: {v}" for k, v in r["predicted"].items()) or "nothing"
            _out(f"  robot {r['robot']} stops at {r['at']:.2f} s: status {r['status']}; deadlocked "
                 f"{', '.join(r['deadlocked']) or 'nobody'}; completed {', '.join(r['completed']) or 'nobody'}; "
                 f"collisions {', '.join(r['collisions']) or 'none'}; min distance {r['min_distance']:.4f} m; "
                 f"predicted: {pred}")


# ---------------------------------------------------------------- campaign
def _campaign_figures(stage, out_dir, result, mark=None):
    from . import plotting

    spec = result.spec
    if not spec.vary:
        return
    for metric in ("collisions", "completed"):
        if metric in spec.metrics:
            stage.add_figure(out_dir / f"{'collision' if metric == 'collisions' else 'completion'}_rate.png",
                             plotting.campaign_rate_figure(result, metric, mark=mark))
    for metric in ("min_distance", "settle_time", "max_abs_omega", "final_error"):
        if metric in spec.metrics:
            stage.add_figure(out_dir / f"{metric}_distribution.png",
                             plotting.campaign_distribution_figure(result, metric))


def _sample_time_note(result):
    from .campaign import breakdown, predicted_sample_time_bound

    b = predicted_sample_time_bound(result.spec)
    seen = breakdown(result)
    values = sorted(float(v) for v in dict(result.spec.vary)["sample_time"])
    step = max(np.diff(values)) if len(values) > 1 else float("nan")
    text = (f"**Sample-time bound** (`toolkit.sampling.sample_time_bound`, the exact ZOH linearisation over v_ref in "
            f"[0, {b.v_ref_range[1]:g}] m/s and omega_ref = kappa v_ref, |kappa| <= {b.kappa_max:.4g} 1/m, rest "
            f"included): T* = {b.t_star:.6g} s, reached at v_ref = {b.v_ref:g} m/s, omega_ref = {b.omega_ref:g} rad/s"
            f"{' (rest: the x_e loop x_e+ = (1 - T k_x c_x) x_e)' if b.at_rest else ''}; closed form at rest "
            f"2 / max(k_x c_x, k_theta c_theta) = {b.rest_closed_form:g} s. Observed breakdown (smallest T where a "
            f"run fails to track): {'none' if seen is None else f'{seen:g} s'}; grid step {step:g} s. "
            + ("The observed breakdown is within one grid step of T*." if seen is not None and abs(seen - b.t_star)
               <= step + 1e-9 else "The observed breakdown is NOT within one grid step of T*.")
            + " The bound is local (linearised, references held constant at grid points): numerical evidence, "
              "not a proof for time-varying references.")
    return text, b, seen


def run_builtin_studies(out_dir, client=None, stage=None):
    """Run the built-in campaigns and stage ``OUT/campaigns/<name>/{runs.csv, summary.md, *.png}``.

    Returns the (uncommitted) staging area, for ``cftc reproduce`` to commit with its other files.
    """
    from . import campaign

    from .cli import Staging as _Staging

    stage = stage if stage is not None else _Staging()
    base = FsPath(out_dir) / "campaigns"
    for name in campaign.builtin_campaigns():
        spec = campaign.load_campaign(name)
        res = campaign.run(spec, client=client)
        extra, mark = "", None
        if name == "sample-time":
            extra, b, _ = _sample_time_note(res)
            mark = (b.t_star, "T* (linearised bound)")
        stage.add(base / name / "runs.csv", res.csv())
        stage.add(base / name / "summary.md", campaign.summary_markdown(res, extra=extra))
        _campaign_figures(stage, base / name, res, mark=mark)
    return stage


def _campaign_progress():
    if not sys.stderr.isatty():
        return None

    def show(done, total, elapsed):
        frac = done / max(total, 1)
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else float("nan")
        print(f"\r[{'#' * int(30 * frac):<30}] {done}/{total} runs, {rate:.1f} runs/s, ETA {eta:.0f} s ",
              end="", file=sys.stderr, flush=True)
        if done >= total:
            print(file=sys.stderr)

    return show


def _campaign_client(args):
    """``(client, closer)``: None in-process, an existing scheduler, or a fresh local cluster."""
    if args.scheduler:
        from distributed import Client

        try:
            client = Client(args.scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise ParameterError(f"--scheduler: cannot connect to {args.scheduler!r} ({type(exc).__name__})") from None
        return client, client.close
    n = args.workers
    if n is not None and n < 0:
        raise ParameterError(f"--workers: must be >= 0, got {n}")
    if n == 0:
        return None, lambda: None
    import os

    from distributed import Client, LocalCluster

    import logging

    # Workers' own logs (heartbeats lost while the cluster shuts down) are not the user's business.
    cluster = LocalCluster(n_workers=n or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.CRITICAL)
    client = Client(cluster)

    def close():
        client.close()
        cluster.close()

    return client, close


def cmd_campaign(args) -> int:
    import os

    from . import campaign
    from .errors import FileFormatError

    out_dir = FsPath(args.output)
    if out_dir.exists() and not out_dir.is_dir():
        raise ParameterError(f"-o: {args.output!r} exists and is not a directory")
    if args.workers is not None and args.workers < 0:
        raise ParameterError(f"--workers: must be >= 0, got {args.workers}")
    spec = campaign.load_campaign(args.file)
    runs_csv, meta = out_dir / "runs.csv", out_dir / "campaign.json"
    done = []
    if runs_csv.exists():
        if not args.resume:
            raise FileFormatError(f"-o: {str(out_dir)!r} already holds runs.csv (use --resume, or another directory)")
        old = json.loads(meta.read_text()).get("digest") if meta.is_file() else None
        if old != spec.digest:
            raise FileFormatError(f"--resume: {runs_csv} is from another campaign "
                                  f"(digest {old}, this file {spec.digest})")
        text = runs_csv.read_text()
        done = campaign.parse_rows(spec, text)
        keep = text[: text.rfind("\n") + 1] if not text.endswith("\n") else text
        if keep != text:
            runs_csv.write_text(keep)  # drop a line cut off when the previous run was killed
    client, close = _campaign_client(args)  # before writing anything: an unreachable scheduler is bad input
    out_dir.mkdir(parents=True, exist_ok=True)
    meta.write_text(json.dumps({"name": spec.name, "source": spec.source, "digest": spec.digest,
                                "runs": spec.n_runs}, indent=2, sort_keys=True) + "\n")
    fh = open(runs_csv, "a", encoding="utf-8")
    if fh.tell() == 0:
        fh.write(campaign.format_rows(spec, [], header=True))

    def append(rows):  # streamed as they arrive: a killed campaign keeps every finished batch
        fh.write(campaign.format_rows(spec, rows, header=False))
        fh.flush()
        os.fsync(fh.fileno())

    where = ("in-process" if client is None else
             f"{len(client.scheduler_info()['workers'])} workers at {client.scheduler.address}")
    _out(f"{spec.name}: {spec.n_runs} runs ({len(done)} already done), {where}")
    try:
        res = campaign.run(spec, client=client, done=done, on_rows=append, progress=_campaign_progress())
    except KeyboardInterrupt:
        fh.close()
        close()
        kept = len(campaign.parse_rows(spec, runs_csv.read_text()))
        print(f"cftc: interrupted: {kept} of {spec.n_runs} runs kept in {runs_csv}; "
              f"`cftc campaign {args.file} -o {args.output} --resume` runs the rest", file=sys.stderr)
        return 130
    except Exception as exc:  # a cluster failure (KilledWorker, lost scheduler): what finished is on disk
        fh.close()
        close()
        print(f"cftc: campaign stopped: {type(exc).__name__}: {' '.join(str(exc).split())[:200]}; "
              f"finished runs are in {runs_csv} (--resume)", file=sys.stderr)
        return 3
    fh.close()
    close()
    stage = Staging()
    stage.add(runs_csv, res.csv())  # canonical order: identical bytes for any worker count and across resumes
    extra, mark = "", None
    if "sample_time" in dict(spec.vary) and "completed" in spec.metrics:
        extra, b, _ = _sample_time_note(res)
        mark = (b.t_star, "T* (linearised bound)")
    stage.add(out_dir / "summary.md", campaign.summary_markdown(res, extra=extra))
    _campaign_figures(stage, out_dir, res, mark=mark)
    stage.commit()
    st = res.stats
    _out(f"{spec.name}: {res.status.value}; {st['ran']} runs in {st['seconds']:.2f} s "
         f"({st['runs_per_s'] or 0:.1f} runs/s, batches of {st['batch']}), {res.errors} raised")
    _out("wrote " + ", ".join(str(p) for p in stage.files))
    return EXIT_OK if res.status is campaign.CampaignStatus.COMPLETE else EXIT_CHECK
