"""``cftc bench``: benchmarks whose ratios are measured side by side in one run."""

from __future__ import annotations

from pathlib import Path as FsPath

from toolkit.cli import guard
from toolkit.cli.common import EXIT_OK, _out
from toolkit.cli.staging import Staging
from toolkit.errors import ParameterError

__all__ = ["cmd_bench"]


def cmd_bench(args) -> int:
    from toolkit.bench import campaign as campaign_bench
    from toolkit.bench import suite as bench

    if args.figure is not None:
        if args.which != "coordination":
            raise ParameterError(f"--figure: only with 'coordination', got {args.which!r}")
        fig_path = FsPath(args.figure)
        if fig_path.exists() and fig_path.is_dir():
            raise ParameterError(f"--figure: {args.figure!r} is a directory")
        guard.check_figure_name("--figure", args.figure)  # before the benchmark runs, not after
    if args.which in ("all", "profiles"):
        import importlib.util

        if importlib.util.find_spec("toppra") is None:  # the profile benchmark compares with toppra side by side
            raise ParameterError(
                f"bench {args.which}: the profile benchmark needs toppra beside the sweep and the NLP; "
                "install it with pip install 'cftc[bench]' (or choose loop, fleet, coordination, faults, campaign)"
            )

    if args.which in ("all", "profiles"):
        _bench_profiles(bench, args.quick)
    if args.which in ("all", "loop"):
        _bench_loop(bench, args.quick)
    if args.which == "campaign":
        _bench_campaign(campaign_bench, args.quick)
    if args.which == "falsify":
        _bench_falsify(args.quick)
    if args.which == "check":
        _bench_check(args.quick, getattr(args, "sizes", None))
    if args.which in ("all", "coordination"):
        _bench_coordination(bench, args.quick, args.figure)
    if args.which in ("all", "faults"):
        _bench_faults(bench, args.quick)
    if args.which in ("all", "fleet"):
        _bench_fleet(bench, args.quick)
    return EXIT_OK


def _bench_profiles(bench, quick):
    """Velocity profiles: the sweep, the CasADi NLP (cold, warm, with jerk) and toppra, side by side."""
    sizes = (100, 500) if quick else (100, 500, 2000)
    _out("Velocity profiles on a line-arc-line path (best of repeated runs, seconds). NLP cold: re-solve from a")
    _out("generic start; NLP warm: re-solve started from the sweep's profile; NLP jerk: with jerk_max = 0.5 m/s^3.")
    _out(
        f"{'N':>6} {'sweep':>9} {'NLP build':>10} {'NLP cold':>9} {'NLP warm':>9} {'NLP jerk':>9} {'toppra':>9} "
        f"{'toppra/sweep':>13} {'toppra/warm':>12} {'T NLP-T sweep':>14} {'T toppra-T sweep':>17}"
    )
    for r in bench.profile_benchmark(sizes):
        _out(
            f"{r['N']:>6} {r['sweep_s']:>9.5f} {r['nlp_build_s']:>10.4f} {r['nlp_solve_s']:>9.4f} "
            f"{r['nlp_warm_solve_s']:>9.4f} {r['nlp_jerk_solve_s']:>9.4f} {r['toppra_s']:>9.4f} "
            f"{r['toppra_s'] / r['sweep_s']:>13.1f} {r['toppra_s'] / r['nlp_warm_solve_s']:>12.2f} "
            f"{r['T_nlp'] - r['T_sweep']:>14.2e} {r['T_toppra'] - r['T_sweep']:>17.2e}"
        )
    _out("Clothoid-smoothed line-arc-line, alpha_max = 0.5 rad/s^2 binding on kappa' v^2 + kappa a: the NLP is the")
    _out("reference (exact at both ends of each interval), the sweep is conservative, toppra collocates (seconds):")
    _out(
        f"{'N':>6} {'sweep':>9} {'NLP':>9} {'toppra':>9} {'toppra/sweep':>13} {'toppra/NLP':>11} "
        f"{'T NLP':>9} {'sweep gap':>10} {'T toppra-T NLP':>15}"
    )
    for r in bench.clothoid_profile_benchmark(sizes):
        _out(
            f"{r['N']:>6} {r['sweep_s']:>9.5f} {r['nlp_resolve_s']:>9.4f} {r['toppra_s']:>9.4f} "
            f"{r['toppra_s'] / r['sweep_s']:>13.1f} {r['toppra_s'] / r['nlp_resolve_s']:>11.2f} "
            f"{r['T_nlp']:>9.4f} {100 * (r['T_sweep'] - r['T_nlp']) / r['T_nlp']:>9.2f}% "
            f"{r['T_toppra'] - r['T_nlp']:>15.2e}"
        )


def _bench_loop(bench, quick):
    """One robot's closed loop: the fair python-control baseline first, then the toolkit's loops."""
    r = bench.closed_loop_comparison(batch=100 if quick else 1000)
    q, d = r["ratio"], r["max_state_difference"]
    _out("One robot, 60 s at 25 Hz, the same sampled-data loop (best of repeats; ratio = fair baseline / this):")
    _out(
        f"  fair baseline: python-control nlsys + input_output_response, update in scalar math: "
        f"{r['fair_python_control_s'] * 1e3:8.3f} ms  1x"
    )
    rows = [
        ("the same update in a plain Python loop", r["plain_python_s"], "plain_python"),
        (
            "python-control with the toolkit's NumPy law on scalars",
            r["python_control_numpy_law_s"],
            "python_control_numpy_law",
        ),
        (
            f"compiled loop, {r['compiled_backend']} (build {r['compiled_build_s']:.2f} s, cached)",
            r["compiled_s"],
            "compiled",
        ),
        ("the same loop on CasADi's VM (no compiler)", r["casadi_vm_s"], "casadi_vm"),
        ("NumPy harness, one robot", r["numpy_single_s"], "numpy_single"),
        (
            f"NumPy harness, {r['batch']} robots batched, per trajectory",
            r["numpy_batch_per_traj_s"],
            "numpy_batch_per_traj",
        ),
        (
            f"NumPy batched loop, summaries only (toolkit.fleet.batched), {r['batch']} runs, per trajectory",
            r["numpy_summary_per_traj_s"],
            "numpy_summary_per_traj",
        ),
    ]
    for label, sec, key in rows:
        diff = d.get(key.replace("_per_traj", ""), float("nan"))  # the anchor's states, same initial pose
        _out(f"  {label:<78} {sec * 1e3:8.3f} ms  {q[key]:7.1f}x  (states differ by {diff:.1e})")


#: The noisy paper-exp2 campaign of ``cftc bench campaign``: camera noise of 3 mm per coordinate, random initial
#: poses about the scenario's offsets; the collision rate is what such a campaign estimates.
NOISY_EXP2 = """name: noisy-exp2
description: paper-exp2 under 3 mm camera noise and random initial poses (cftc bench campaign)
scenario: paper-exp2
vary:
  sensing.position_noise: [0.003]
seeds: {runs}
seed: 2009
perturb: {{initial_pose: [0.01, 0.01, 5.0]}}
metrics: [collisions, min_distance, completed, makespan, rms_error, settle_time]
"""


def noisy_campaign(runs: int, workers: int, tmp) -> dict:
    """``cftc campaign`` on :data:`NOISY_EXP2` with ``runs`` runs and ``--workers workers``, in a fresh process.

    Returns the wall time of the whole command [s] (start-up and cluster included), the SHA-256 of runs.csv, its
    number of rows and of rows recording an error (a run that raised: a timing of errors would be no timing).
    The files live in ``tmp`` (a scratch directory the caller removes).
    """
    import csv
    import hashlib
    import io
    import subprocess
    import sys
    import time

    tmp = FsPath(tmp)
    spec = tmp / f"noisy-exp2-{runs}.yaml"
    spec.write_text(NOISY_EXP2.format(runs=runs))
    out = tmp / f"out-{runs}-{workers}"
    cmd = [sys.executable, "-m", "toolkit", "campaign", str(spec), "-o", str(out), "--workers", str(workers)]
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"bench campaign: `cftc campaign` exited {done.returncode}: {done.stderr.strip()[-300:]}")
    data = (out / "runs.csv").read_bytes()
    rows = list(csv.DictReader(io.StringIO(data.decode())))
    errors = sum(1 for row in rows if row["status"] != "ok")  # "ok", or "error" with the message
    return {"seconds": wall, "sha256": hashlib.sha256(data).hexdigest(), "rows": len(rows), "errors": errors}


def _bench_noisy_campaign(quick):
    """The noisy paper-exp2 campaign: 10^5 runs on 2 workers, and the same runs.csv bytes on 0, 1 and 2 workers."""
    import tempfile

    big, small = (2000, 200) if quick else (100_000, 2000)
    with tempfile.TemporaryDirectory(prefix="cftc-bench-") as tmp:
        same = [noisy_campaign(small, w, tmp) for w in (0, 1, 2)]
        r = noisy_campaign(big, 2, tmp)
    ok = len({x["sha256"] for x in same}) == 1
    times = ", ".join(format(x["seconds"], ".1f") for x in same)
    _out(
        f"{r['rows']} runs of a noisy paper-exp2 campaign (3 mm camera noise, random initial poses), `cftc campaign "
        f"--workers 2`: {r['seconds']:.1f} s for the whole command ({r['rows'] / r['seconds']:.0f} runs/s), "
        f"{r['errors']} runs in error, target < 600 s: {'yes' if r['seconds'] < 600 and not r['errors'] else 'NO'}"
    )
    _out(
        f"  runs.csv of {small} runs on 0, 1 and 2 workers: {'the same bytes' if ok else 'DIFFERENT bytes'} "
        f"(sha256 {same[0]['sha256'][:16]}...; {times} s)"
    )


def _bench_campaign(bench, quick):
    """Campaign throughput on a fresh local Dask cluster, against a plain serial loop."""
    _bench_noisy_campaign(quick)
    r = bench.campaign_benchmark(runs=1000 if quick else 10000, exp2_runs=40 if quick else 1000)
    _out(
        f"Campaign of {r['single_robot_runs']} single-robot runs of 60 s on a fresh 2-worker LocalCluster "
        f"(start {r['cluster_start_s']:.2f} s): {r['single_robot_total_s']:.2f} s in all, "
        f"{r['single_robot_runs_per_s']:.0f} runs/s (batches of {r['single_robot_batch']})"
    )
    _out(
        f"  plain serial Python loop over fleet.simulate: {r['serial_simulate_runs_per_s']:.1f} runs/s; "
        f"campaign / serial = {r['single_robot_vs_serial']:.0f}x"
    )
    _out(
        f"{r['exp2_in_process_runs']} paper-exp2 runs in process: serial loop over simulate (NumPy) "
        f"{r['exp2_serial_simulate_runs_per_s']:.2f} runs per CPU second; batched kernel, one thread "
        f"{r['exp2_kernel_runs_per_cpu_s']:.0f} runs per CPU second ({r['exp2_kernel_runs_per_s']:.0f} runs/s wall), "
        f"{r['exp2_kernel_vs_serial']:.0f}x the serial loop (CPU time); {r['exp2_kernel_threads']} threads "
        f"{r['exp2_kernel_threads_runs_per_s']:.0f} runs/s; agreement of |p - p_ref| with the NumPy loop "
        f"{r['exp2_agreement']:.1e} m, same outcomes: "
        f"{'yes' if r['exp2_same_outcomes'] else 'NO'}"
    )
    _out(
        f"{r['exp2_runs']} paper-exp2 runs: 1 worker {r['exp2_1_workers_runs_per_s']:.2f} runs/s, 2 workers "
        f"{r['exp2_2_workers_runs_per_s']:.2f} runs/s: {r['exp2_scaling']:.2f}x"
    )


def _bench_coordination(bench, quick, figure=None):
    """The coordination benchmark; with --figure, the six-robot crossroad in both modes."""
    from toolkit.bench.coordination import coordination_benchmark, format_rows

    for line in format_rows(
        coordination_benchmark(
            fleets=20 if quick else 200,
            scaling=(10, 100) if quick else (10, 100, 1000),
            convoys=2 if quick else 10,
            dense=1 if quick else 10,
        )
    ):
        _out(line)
    if figure is not None:
        from toolkit.bench.coordination import crossroad_panels
        from toolkit.report.plotting import coordination_figure

        panels, D = crossroad_panels()
        stage = Staging()
        stage.add_figure(
            FsPath(figure),
            coordination_figure(
                panels, D, "Six-robot crossroad: the paper's feedback coordination vs the planned mode"
            ),
        )
        stage.commit()
        _out(f"wrote {figure}")


def _rng(p, fmt=",.0f"):
    return "-" if p is None else f"{format(p[0], fmt)}-{format(p[1], fmt)}"


def _bench_fleet(bench, quick):
    """The compiled kernel, the NumPy loop and pyrvo on random coordinated fleets, in one table."""
    sizes = (10, 100, 1000) if quick else (10, 100, 1000, 10000)
    rows = bench.fleet_benchmark(sizes, memory_for=None if quick else 10000, repeat=2 if quick else 3)
    _out("Coordinated random fleets at 25 Hz, 60 s (10 s from n = 10000), summary recording; robot-steps per second")
    _out("of the loop per CPU second, min-max over the repeats. pyrvo: ORCA in C++ on the same start poses,")
    _out("preferred velocities set once, only do_step in the loop. agreement: largest pose difference kernel - NumPy")
    _out("loop [m, rad];")
    _out(
        "same: identical collisions, min-gap pair, finish times, status, rebuilds. "
        f"Kernel load {rows[0]['kernel_load_s']:.2f} s."
    )
    _out(
        f"{'n':>6} {'kernel':>23} {'NumPy loop':>23} {'pyrvo':>23} {'kernel/pyrvo':>13} {'kernel/NumPy':>13} "
        f"{'x real time':>13} {'agreement':>10} {'same':>5} {'peak MiB':>9}"
    )
    for r in rows:
        _out(
            f"{r['n']:>6} {_rng(r['kernel_steps_per_s']):>23} {_rng(r['numpy_steps_per_s']):>23} "
            f"{_rng(r['pyrvo_steps_per_s']):>23} {_rng(r['kernel_vs_pyrvo'], '.2f'):>13} "
            f"{_rng(r['kernel_vs_numpy'], '.1f'):>13} {_rng(r['real_time_factor'], '.1f'):>13} "
            f"{r['agreement']:>10.1e} {'yes' if r['same_outcomes'] else 'NO':>5} "
            f"{'-' if r['peak_memory_MiB'] is None else format(r['peak_memory_MiB'], '.0f'):>9}"
        )


def _bench_faults(bench, quick):
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.robustness import SENSING_GRID, sensing_sweep, stop_in_each_lane

    sc = load_scenario("paper-exp2")
    grid = SENSING_GRID[::4] if quick else SENSING_GRID
    fleets = [("paper-exp2 (feedback, rules)", sc.setup())]
    fleets.append(("random fleet n=20 (feedback, ranks)", bench.random_fleet(20, duration=20.0 if quick else 60.0)))
    _out("Sensing noise and latency (seed 2009): collisions, min distance to collision, completion, RMS of the true")
    _out("position error (largest / mean over robots). Planned coordination: see clock_rates (branch i10's planner).")
    for label, setup in fleets:
        _out(f"  {label}")
        _out(
            f"  {'pos mm':>7} {'head rad':>9} {'lat':>4} {'status':>11} {'collisions':>11} {'min dist m':>11} "
            f"{'completed':>10} {'RMS max mm':>11} {'RMS mean mm':>12}"
        )
        rows = sensing_sweep(setup, grid)
        for r in rows:
            _out(
                f"  {r['position_noise'] * 1e3:>7g} {r['heading_noise']:>9g} {r['latency']:>4d} {r['status']:>11} "
                f"{r['collisions']:>11d} {r['min_distance']:>11.4f} {r['completed']:>6d}/{r['robots']:<3d} "
                f"{r['rms_mm']:>11.2f} {r['rms_mean_mm']:>12.2f}"
            )
        for reason in dict.fromkeys(r["reason"] for r in rows if r["reason"]):
            _out(f"    aborted: {reason}")
    _robust_attack_rows()
    for where, frac in (("halfway along its path", 0.5), ("at its first crossing", None)):
        _out(f"One robot of paper-exp2 stops dead {where}: predicted before the run, then simulated")
        for r in stop_in_each_lane(sc, frac):
            pred = ", ".join(f"{k}: {v}" for k, v in r["predicted"].items()) or "nothing"
            _out(
                f"  robot {r['robot']} stops at {r['at']:.2f} s: status {r['status']}; deadlocked "
                f"{', '.join(r['deadlocked']) or 'nobody'}; completed {', '.join(r['completed']) or 'nobody'}; "
                f"collisions {', '.join(r['collisions']) or 'none'}; min distance {r['min_distance']:.4f} m; "
                f"predicted: {pred}"
            )


def _reproduces(res, tmp) -> bool:
    """Whether ``cftc simulate`` (a new process) on the counterexample file gives the search's first collision."""
    import json
    import subprocess
    import sys

    import yaml

    c = res.counterexample
    f = FsPath(tmp) / f"cex{id(res)}.yaml"
    f.write_text(yaml.safe_dump(c.scenario, sort_keys=False))
    out = FsPath(tmp) / f"sim{id(res)}"
    subprocess.run([sys.executable, "-m", "toolkit", "-q", "simulate", str(f), "-o", str(out)], capture_output=True)
    got = json.loads((out / "metrics.json").read_text())["collisions"]
    first = min(got, key=lambda x: x["time"]) if got else None
    return first is not None and tuple(first["robots"]) == tuple(c.robots) and abs(first["time"] - c.time) < 1e-6


def _bench_falsify(quick):
    """cftc falsify beside uniform sampling and psy-taliro on the same problems; crude MC beside cftc risk."""
    import importlib.util
    import tempfile

    from toolkit.bench import falsify as fb

    if importlib.util.find_spec("staliro") is None:
        raise ParameterError("bench falsify: needs psy-taliro beside the toolkit; pip install 'cftc[bench]'")
    seeds = (1, 2, 3) if quick else (1, 2, 3, 4, 5)
    budget, ubudget = (500, 3000) if quick else (3000, 20000)
    _out(f"Simulations to the first violation of 'no collision' (seeds {', '.join(map(str, seeds))}; psy-taliro and")
    _out(f"CMA-ES at most {budget}, uniform sampling at most {ubudget}; '>' : not found within that many).")
    rows = fb.falsify_benchmark(seeds, budget, ubudget)
    _out("| problem | method | per seed | median | found |")
    _out("|---|---|---|---:|---:|")
    for r in rows:
        per = ", ".join(f">{r['budget']}" if c is None else str(c) for c in r["counts"])
        med = f">{r['budget']}" if r["censored"] else f"{r['median']:g}"
        _out(f"| {r['problem']} | {r['method']} | {per} | {med} | {r['found']}/{r['seeds']} |")
    with tempfile.TemporaryDirectory() as tmp:
        for name in fb.PROBLEMS:
            by = {r["method"]: r for r in rows if r["problem"] == name}
            ours = by["cftc falsify (CMA-ES)"]
            psy = [by[m] for m in by if m.startswith("psy")]
            best = min(psy, key=lambda r: r["median"]) if psy else None
            ok = [_reproduces(x, tmp) for x in ours["results"] if x.falsified]
            ratio = (best["median"] / ours["median"]) if best and not ours["censored"] else float("nan")
            _out(
                f"{name}: {fb.PROBLEMS[name][0]}; uniform median "
                f"{'>' if by['uniform (batched)']['censored'] else ''}{by['uniform (batched)']['median']:g}; "
                f"better psy-taliro median {'>' if best and best['censored'] else ''}{best['median'] if best else 0:g}"
                f" / cftc falsify median {ours['median']:g} = {'>=' if best and best['censored'] else ''}{ratio:.1f}x; "
                f"counterexamples reproduced by cftc simulate: {sum(ok)}/{len(ok)}"
            )
    r = fb.risk_benchmark(
        mc_runs=20_000 if quick else 100_000, seeds=seeds, rare_box=None if quick else (0.0234, 0.0234, 11.7)
    )
    mc = r["mc"]
    _out(
        f"crossroad6 +-{r['box'][0] * 100:g} cm, +-{r['box'][2]:g} deg: crude MC {mc.probability:.3g} "
        f"[{mc.ci95[0]:.3g}, {mc.ci95[1]:.3g}] in {mc.simulations} runs ({mc.seconds:.0f} s)"
    )
    for s, x in zip(seeds, r["subset"]):
        cover = x.ci95[0] <= mc.probability <= x.ci95[1]
        overlap = x.ci95[0] <= mc.ci95[1] and mc.ci95[0] <= x.ci95[1]
        _out(
            f"  cftc risk seed {s}: {x.probability:.3g} [{x.ci95[0]:.3g}, {x.ci95[1]:.3g}], c.o.v. {x.cov:.2f}, "
            f"{x.simulations} simulations; covers the MC value: {'yes' if cover else 'NO'}, intervals overlap: "
            f"{'yes' if overlap else 'NO'}"
        )
    if "rare" in r:
        import numpy as np

        ps = np.array([x.probability for x in r["rare"]])
        _out(
            f"crossroad6 +-{r['rare_box'][0] * 100:g} cm, +-{r['rare_box'][2]:g} deg (no crude MC: 10^7 runs): "
            f"cftc risk per seed {', '.join(f'{p:.3g}' for p in ps)}; mean {ps.mean():.3g}, c.o.v. over seeds "
            f"{ps.std(ddof=1) / ps.mean():.2f}, estimated c.o.v. {np.mean([x.cov for x in r['rare']]):.2f}, at most "
            f"{max(x.simulations for x in r['rare'])} simulations per estimate"
        )


ROBUST_FLEETS = {  # certified for the sampled-data loop with their declared bounds (issue 35)
    "lanes, bounded 0.7 mm / 5 mrad": ({"position_bound": 0.0007, "heading_bound": 0.005}, 0.1),
    "lanes, Gaussian 0.1 mm / 1 mrad (6 sigma)": ({"position_noise": 0.0001, "heading_noise": 0.001}, 0.1),
}


def _robust_attack_rows():
    from toolkit.scenarios.schema import scenario_from_dict
    from toolkit.verify.robustness import robust_tube_attack
    from toolkit.verify.safety import analyse

    _out(
        "Robust tubes under attack: certified planned fleets run with errors on the bound (constant body-frame biases,"
    )
    _out("latency at its maximum) and uniform in it; V (19) of the true error against the robust tube V_bar")
    for label, (sensing, gap) in ROBUST_FLEETS.items():
        robots = [
            {
                "name": n,
                "path": {"start": [-0.5, y, 0.0], "segments": [{"line": 1.0}]},
                "profile": {"constant": 0.05, "a_max": 0.05},
            }
            for n, y in (("a", 0.0), ("b", gap))
        ]
        d = {
            "name": "robust-lanes",
            "duration": 30,
            "sample_time": 0.04,
            "sensing": sensing,
            "robots": robots,
            "coordination": {"enabled": True, "method": "planned", "gamma": 0.1},
        }
        setup = scenario_from_dict(d, source="bench").setup()
        rep = analyse(setup, "planned")
        if rep.verdict.code != "certified":
            _out(f"  {label}: not certified ({rep.reasons[0] if rep.reasons else rep.verdict.value}): not attacked")
            continue
        a = robust_tube_attack(setup, rep)
        _out(
            f"  {label}: {a['attacks']} attacks, samples above the tube {a['breaches']}, collisions {a['collisions']}, "
            f"largest V / V_bar {a['worst_ratio']:.3f} ({a['worst']})"
        )


CHECK_TIMEOUT = 900.0  # seconds a child command of `cftc bench check` may take before it is reported as such

_CHILD = (
    "import resource, sys\n"
    "from toolkit.cli import main\n"
    "try:\n"
    "    code = main(sys.argv[1:])\n"
    "except SystemExit as e:\n"
    "    code = e.code\n"
    "sys.stderr.write('\\nMAXRSS_KB %d\\n' % resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    "sys.exit(code if isinstance(code, int) else 0)\n"
)


def _child(argv, cwd):
    """Run ``cftc ARGV`` in a new interpreter: (wall seconds, exit code, peak resident MiB), or a timeout."""
    import os
    import subprocess
    import sys
    import time

    env = dict(os.environ)
    t0 = time.perf_counter()
    try:
        p = subprocess.run(
            [sys.executable, "-c", _CHILD, *argv],
            cwd=cwd,
            env=env,
            capture_output=True,
            text=True,
            timeout=CHECK_TIMEOUT,
        )
    except subprocess.TimeoutExpired:
        return None, None, None
    wall = time.perf_counter() - t0
    kb = [int(line.split()[1]) for line in p.stderr.splitlines() if line.startswith("MAXRSS_KB ")]
    return wall, p.returncode, (kb[-1] / 1024.0 if kb else None)


def _bench_check(quick, sizes=None):
    """`cftc check`, the compiled loop alone and `cftc simulate` end to end, side by side on the same fleets."""
    import subprocess
    import sys
    import tempfile
    import time

    import yaml

    from toolkit.bench.check import loop_seconds, tiled_fleet
    from toolkit.scenarios.schema import scenario_from_dict

    sizes = sizes or ((10, 100) if quick else (10, 100, 1000, 10000))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    startup = time.perf_counter() - t0
    _out(
        "Analysis against the run it protects: tiled fleets (fleetgen lanes with crossings and turns, convoys), "
        "feedback coordination, 25 Hz."
    )
    _out(
        "check and simulate run as `cftc` in a new interpreter (seconds include its start-up); the loop is the "
        f"compiled kernel alone, warmed. Interpreter start-up: {startup:.2f} s."
    )
    _out(
        f"{'n':>6} {'sim s':>7} {'check s':>9} {'loop s':>8} {'simulate s':>11} {'check/loop':>11} "
        f"{'simulate/loop':>14} {'check MiB':>10} {'simulate MiB':>13} {'loop ran':>8}"
    )

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            doc = tiled_fleet(n, seed=0)
            f = FsPath(tmp) / f"tiled-{n}.yaml"
            f.write_text(yaml.safe_dump(doc, sort_keys=False))
            lp = loop_seconds(scenario_from_dict(doc, source=str(f)), repeat=2)
            loop = lp["loop_s"]
            chk, _, chk_mib = _child(["check", str(f)], tmp)
            sim, _, sim_mib = _child(["simulate", str(f), "-o", str(FsPath(tmp) / f"out-{n}")], tmp)
            _out(
                f"{n:>6} {doc['duration']:>7.0f} {fmt(chk, '.2f'):>9} {loop:>8.3f} {fmt(sim, '.2f'):>11} "
                f"{fmt(chk and chk / loop, '.1f'):>11} {fmt(sim and sim / loop, '.1f'):>14} "
                f"{fmt(chk_mib, '.0f'):>10} {fmt(sim_mib, '.0f'):>13} {lp['backend']:>8}"
            )
    _out(f"(a child command not done within {CHECK_TIMEOUT:g} s is shown as '-')")
