"""``cftc scenarios``, ``cftc check`` and ``cftc simulate``: a fleet scenario checked, then run."""

from __future__ import annotations

import contextlib
import io
import json
import os
import shutil
from pathlib import Path as FsPath

import numpy as np

from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _out, dumps, output_dir
from toolkit.cli.progress import phase
from toolkit.cli.scenario import _metrics, _run
from toolkit.cli.staging import Staging, _commit_uninterrupted, deferred_sigint
from toolkit.errors import ParameterError
from toolkit.verify.check import (
    check,
    desired_check,
    fault_consequences,
    fault_lines,
    safety_analysis,
    theorem1_lines,
)

__all__ = ["cmd_check", "cmd_simulate"]


def _scenario(args):
    """The scenario the command's guard loaded (``args.loaded_scenario``), else loaded from ``args.scenario``."""
    sc = getattr(args, "loaded_scenario", None)
    if sc is None:
        from toolkit.scenarios.schema import load_scenario

        sc = load_scenario(args.scenario)
    return sc


def cmd_check(args) -> int:
    sc = _scenario(args)
    report = check(sc)
    law = _own_law_verdict(sc) if sc.law != "kostic2009" else None
    need = getattr(args, "require", None)
    if args.json:
        doc = report.to_dict()
        if law is not None:
            doc["law"] = {"name": sc.law, **law.to_dict()}
        _out(dumps(doc, indent=2, sort_keys=True))
    else:
        for line in report.lines():
            _out(line)
        if law is not None:
            _out(f"proof of the law {sc.law} (cftc derive): {law.line()}")
        if report.ok and not report.certified:
            _out(
                f"verdict: {report.safety.verdict.value}: exit 0, but no proof covers this run"
                + (
                    " (--require certified: exit 1)"
                    if need == "certified"
                    else " (--require certified makes it exit 1)"
                )
            )
    law_ok = law is None or law.exit_code == 0
    if not report.ok or not law_ok or (need == "certified" and not report.certified):
        return EXIT_CHECK
    return EXIT_OK


def _own_law_verdict(sc):
    """The overall verdict of the derivations on a scenario's own law (what ``cftc derive --controller`` prints):
    a check certifies with an own law only when its proof is established."""
    import derivations

    _, verdicts = derivations.run_theorem1([("law", sc.controller)])
    return verdicts["law"]


def _timeseries_csv(res) -> str:
    """One row per sample and robot: true pose, reference, the *delivered* rates ``v, omega`` (what moved the
    robot: a stopped robot shows 0), the commanded ``v_cmd, omega_cmd``, and the measured pose where sensing
    is not exact, so that a run can be replayed from its own files."""
    ser = res.series
    K = len(res.v)
    v_del = getattr(ser, "v_applied", None)
    w_del = getattr(ser, "omega_applied", None)
    v_del = res.v if v_del is None else v_del
    w_del = res.omega if w_del is None else w_del
    cols = ["x", "y", "theta", "x_ref", "y_ref", "theta_ref", "s", "v_des", "v_ref", "omega_ref", "v", "omega"]
    data = [
        res.x[:K],
        res.y[:K],
        res.theta[:K],
        res.x_ref,
        res.y_ref,
        res.theta_ref,
        res.s[:K],
        res.v_des,
        res.v_ref,
        res.omega_ref,
        v_del,
        w_del,
    ]
    cols += ["v_cmd", "omega_cmd"]
    data += [res.v, res.omega]
    xm = getattr(ser, "x_meas", None)
    if xm is not None and xm is not ser.x[:K] and not np.shares_memory(xm, ser.x):
        cols += ["x_meas", "y_meas", "theta_meas"]
        data += [xm, ser.y_meas, ser.theta_meas]
    lines = ["t,robot," + ",".join(cols)]
    # '%.9g' % x is f"{x:.9g}" (one C formatting routine), applied to a row's Python floats at once
    row = ",".join(["%.9g"] * len(data))
    names = [str(n) for n in res.names]
    step = max(1, 65536 // max(1, len(names) * len(data)))  # samples per block: bounded Python lists
    for k0 in range(0, K, step):
        block = np.stack([np.asarray(d[k0 : k0 + step], dtype=float) for d in data], axis=-1).tolist()
        for k, values in zip(range(k0, K), block):
            t = f"{float(res.t[k]):.6g}"
            lines += [f"{t},{name}," + row % tuple(v) for name, v in zip(names, values)]
    return "\n".join(lines) + "\n"


def _distances_csv(res) -> str:
    head = "t," + ",".join(f"delta_{a}_{b}" for a, b in res.pairs)
    row = ",".join(["%.9g"] * len(res.pairs))
    t = np.asarray(res.t, dtype=float).tolist()
    dist = np.asarray(res.pair_distance, dtype=float).reshape(len(t), len(res.pairs)).tolist()
    rows = [f"{t[k]:.6g}," + row % tuple(dist[k]) for k in range(len(t))]
    return head + "\n" + "\n".join(rows) + "\n"


BACKEND_HELP = (
    "the loop that runs: numpy (the reference), kernel (compiled, numba; compiles once into the cache) or auto "
    "(default: the kernel when the configuration is supported and the run repays loading or compiling it); "
    "metrics.json says which ran and why"
)


@contextlib.contextmanager
def _backend(name):
    """``--backend``: the default of :func:`toolkit.fleet.backends.select` (``$CFTC_BACKEND``) during the run."""
    if name is None:
        yield
        return
    old = os.environ.get("CFTC_BACKEND")
    os.environ["CFTC_BACKEND"] = name
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("CFTC_BACKEND", None)
        else:
            os.environ["CFTC_BACKEND"] = old


# What `cftc simulate -o DIR` writes into DIR (the animation goes where --animate says).
SIMULATE_OUTPUTS = (
    "metrics.json",
    "timeseries.csv",
    "distances.csv",
    "distances.png",
    "paths.png",
    "linear_velocities.png",
    "angular_velocities.png",
    "run.mcap",
)


def cmd_simulate(args) -> int:
    # One policy for every command that writes a directory: a non-empty one is refused unless --overwrite,
    # which removes only what simulate writes there (no stale figure of an earlier --plot is left).
    if getattr(args, "mcap", False):
        from toolkit.report.ros2 import require_ros2

        require_ros2("--mcap")
    target = output_dir(args.output, command="simulate", owned=SIMULATE_OUTPUTS, overwrite=args.overwrite)
    with target:  # a lock: a second `simulate -o DIR` at the same time is refused, not mixed in
        return _simulate(args, target, _scenario(args))


def _simulate(args, target, sc) -> int:
    out_dir = target.path
    with phase("Theorem 1 on the desired references"):
        desired = desired_check(sc)
    if not desired.holds and not args.force:
        for line in theorem1_lines(desired):
            _out(line)
        _out(f"refusing to run {sc.name}: the desired references break Theorem 1's hypotheses (use --force)")
        return EXIT_CHECK
    if args.animate is not None and FsPath(args.animate).suffix.lower() not in (".gif", ".mp4"):
        raise ParameterError(f"--animate: must name a .gif or an .mp4 file, got {args.animate!r}")
    if args.animate is not None and FsPath(args.animate).suffix.lower() == ".mp4" and not shutil.which("ffmpeg"):
        raise ParameterError("--animate: an .mp4 file needs ffmpeg on the PATH (a .gif needs only Pillow)")
    if args.duration is not None and not args.duration > 0:
        raise ParameterError(f"--duration: must be > 0, got {args.duration}")
    coord = True if args.coordination else (False if args.no_coordination else None)
    run_sc = _as_run(sc, coord, args.duration)
    with phase("pre-run safety analysis"):
        saf = safety_analysis(run_sc)
    conflicts = [h for h in saf.hazards if h.kind.name == "CONFLICT"]
    if conflicts and not args.force:
        for h in conflicts:
            _out(f"HAZARD {h.describe()}")
        _out(
            f"refusing to run {sc.name}: the planned coordination has an unplannable conflict (use --force: the "
            "robots involved are then held at their hold points, and the run ends in a reported deadlock)"
        )
        return EXIT_CHECK
    for line in fault_lines(fault_consequences(sc, saf)):
        _out(line)
    with _backend(getattr(args, "backend", None)):
        res = _run(sc, coord, args.duration, args.stop_on_collision, label=sc.name)
    metrics = _simulate_metrics(sc, res, desired, coord, saf)
    series = _timeseries_csv(res)
    dist = _distances_csv(res) if res.pair_distance is not None else None
    run_id = _run_id(metrics, series, dist)
    metrics["run_id"] = run_id
    stage = Staging()
    stage.add(out_dir / "metrics.json", dumps(metrics, indent=2, sort_keys=True) + "\n")
    stage.add(out_dir / "timeseries.csv", _with_run_id(series, run_id))
    if getattr(args, "mcap", False) and len(res.v):
        from toolkit.cli.ros2 import run_mcap_bytes

        with phase("MCAP (ROS 2 messages)"):
            tubes = {nm: float(r) for nm, r in zip(saf.names, saf.rho)}
            stage.add(out_dir / "run.mcap", run_mcap_bytes(series, metrics, tubes))
    if dist is not None:
        stage.add(out_dir / "distances.csv", _with_run_id(dist, run_id))
    if args.plot and len(res.v):
        with phase("figures"):
            _stage_figures(stage, out_dir, sc, res, tag=sc.name, run_id=run_id)
    if args.animate is not None and len(res.v):
        stage.add(FsPath(args.animate), _animation_bytes(res, sc, FsPath(args.animate).suffix.lower()))
    target.clear()
    _commit_uninterrupted(stage)
    if res.status == "aborted":
        _out(f"{sc.name}: aborted: {res.reason}")
        _out("wrote what was computed: " + ", ".join(str(p) for p in stage.files))
        return 130 if "KeyboardInterrupt" in res.reason else 3
    _print_run(sc, res, metrics, saf)
    if res.status == "incomplete" and saf.suggested_duration is not None:
        _out(f"  incomplete, not a deadlock: a duration of at least {saf.suggested_duration:g} s would let it finish")
    elif res.status == "deadlock":
        _out(f"  deadlock: robot(s) {', '.join(res.deadlocked)} wait for good")
    _out("wrote " + ", ".join(str(p) for p in stage.files))
    bad = metrics["coordination"] and (bool(res.collisions) or res.status == "deadlock")
    if bad:
        _out(f"coordinated run {'collided' if res.collisions else 'deadlocked'}: exit 1 (all output written)")
    return EXIT_CHECK if bad else EXIT_OK


def _as_run(sc, coord, duration=None):
    """The scenario as run: ``coord`` overrides its coordination, ``duration`` its duration."""
    from dataclasses import replace as _replace

    over = {}
    if coord is not None:
        over["coordination"] = coord
    if duration is not None and duration > 0:
        over["duration"] = float(duration)
    return _replace(sc, **over) if over else sc


def _simulate_metrics(sc, res, desired, coord, saf):
    """The metrics of a run: the run's own, the verdict and predicted hazards of the scenario as run
    (``saf``, its safety analysis), and the tube excursion of a planned run."""
    metrics = _metrics(sc, res, desired)
    metrics["coordination"] = bool(sc.coordination if coord is None else coord)
    from toolkit.verify.safety import prediction_outcomes, tube_excursion

    run_sc = _as_run(sc, coord)
    metrics["coordination_method"] = run_sc.method if metrics["coordination"] else None
    metrics["safety"] = saf.verdict.code  # the pre-run safety verdict of the scenario as run: its JSON word
    metrics["safety_message"] = saf.verdict.value
    metrics["hazards_predicted"] = prediction_outcomes(saf, res)
    if metrics["coordination"] and run_sc.method == "planned":
        metrics["tube_excursion"] = tube_excursion(res, sc.controller, saf)
    if res.status == "incomplete":
        metrics["suggested_duration"] = saf.suggested_duration
    return metrics


def _print_run(sc, res, metrics, saf):
    """The human summary of a finished run: status, collisions, distances, Theorem 1, predicted hazards."""
    _out(
        f"{sc.name}: {res.status}, {res.stats['steps']} samples of {len(res.names)} robots in "
        f"{res.stats['seconds']:.2f} s, coordination {'on' if metrics['coordination'] else 'off'}"
    )
    _out(
        "  collisions: "
        + (", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions) or "none")
    )
    _out(
        f"  min distance to collision {res.min_distance:.4f} m ({'-'.join(res.min_distance_pair)} at "
        f"{res.min_distance_time:.2f} s); max|v| {metrics['max_abs_v']:.4g} m/s, max|omega| "
        f"{metrics['max_abs_omega']:.4g} rad/s"
    )
    _out(f"  Theorem 1 on the coordinated references: {'holds' if res.coordinated.holds else 'BROKEN'}")
    _out(
        f"  safety verdict before the run: {saf.verdict.value}; predicted hazards: "
        + (
            ", ".join(
                f"{h['what']} ({'-'.join(h['robots'])}: {'came true' if h['came_true'] else 'did not happen'})"
                for h in metrics["hazards_predicted"]
            )
            or "none"
        )
    )
    if "tube_excursion" in metrics:
        _out(f"  largest tube excursion max_t V_i(t) - V_i(0): {metrics['tube_excursion']['max_over_fleet']:.3g}")


def _animation_bytes(res, sc, suffix=".gif") -> bytes:
    """The animation file's bytes (GIF or MP4), a bar per frame on a terminal."""
    import tempfile

    from toolkit.report import animation

    n = len(animation.frame_indices(res))
    with tempfile.TemporaryDirectory() as tmp, phase(f"animation ({n} frames)", total=n) as bar:
        f = FsPath(tmp) / f"run{suffix}"
        # Ctrl-C is raised between frames, not inside matplotlib's renderer (which reports it as a ValueError)
        with deferred_sigint() as caught:

            def tick(*a):
                bar.update(*a)
                if caught:
                    raise KeyboardInterrupt

            animation.write_animation(res, [r.path for r in sc.robots], sc.diameter, f, title=sc.name, progress=tick)
        return f.read_bytes()


def _run_id(metrics: dict, *texts) -> str:
    """The run id written into every file of a run: a hash of what the run computed (deterministic).

    Two runs of the same inputs compute the same files and get the same id; files of different runs in
    one directory (a mix left by hand or by a crash) carry different ids. No clock and no random number
    goes in, so committed outputs (reports/) stay byte-identical from run to run.
    """
    import hashlib

    h = hashlib.sha256(dumps(metrics, sort_keys=True).encode())
    for t in texts:
        h.update(b"\0" if t is None else t.encode())
    return h.hexdigest()[:16]


def _with_run_id(csv_text: str, run_id: str) -> str:
    """The CSV with a last column ``run_id`` (the same value on every row)."""
    head, _, body = csv_text.partition("\n")
    rows = body.split("\n")[:-1]
    return "\n".join([head + ",run_id", *(r + "," + run_id for r in rows)]) + "\n"


def _stage_figures(stage, out_dir, sc, res, tag, names=None, run_id=None):
    from toolkit.report import plotting

    names = names or {}
    lim = sc.controller
    paths = [r.path for r in sc.robots]
    files = {}
    if res.pair_distance is not None:
        files["distances"] = plotting.distances_figure(res, f"{tag}: distances to collision (29)")
    files["paths"] = plotting.paths_figure(
        res, paths, sc.diameter, f"{tag}: reference (solid) and actual (dotted) paths"
    )
    files["linear_velocities"] = plotting.linear_velocities_figure(
        res, float(lim.v_max), f"{tag}: desired, reference and actual linear velocities"
    )
    files["angular_velocities"] = plotting.angular_velocities_figure(
        res, float(lim.omega_max), f"{tag}: reference and actual angular velocities"
    )
    for key, fig in files.items():
        stage.add_figure(out_dir / names.get(key, f"{key}.png"), fig, run_id=run_id)


def _simulate_json(args) -> int:
    import contextlib

    from toolkit.cli.guard import simulate_json

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):  # the human lines are replaced by the JSON document
        code = args.func(args)
    out_dir = FsPath(args.output)
    lines = buf.getvalue().splitlines()
    written = [p for p in sorted(out_dir.iterdir())] if out_dir.is_dir() else []
    metrics_file = out_dir / "metrics.json"
    if code == EXIT_CHECK and not metrics_file.exists():
        from toolkit.scenarios.schema import load_scenario

        doc = simulate_json(
            None,
            code,
            [],
            refused=lines[-1] if lines else "refused",
            desired=desired_check(load_scenario(args.scenario)).to_dict(),
        )
    else:
        doc = simulate_json(json.loads(metrics_file.read_text()), code, written)
    _out(dumps(doc, indent=2, sort_keys=True))
    return code
