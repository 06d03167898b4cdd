"""Campaign execution: one run, a batch of runs, CSV rows, and the whole campaign in process or on Dask.

The rows are a pure function of the campaign file: a run's row depends on its index only, never on
which worker ran it or in which batch, so sorted rows are identical for any number of workers.
"""

from __future__ import annotations

import itertools
import json
import math
import time
from dataclasses import replace

import numpy as np

from toolkit.campaign.rows import CampaignResult, CampaignStatus, _cell, format_rows, parse_rows
from toolkit.campaign.runs import Run, columns, iter_runs
from toolkit.campaign.spec import (
    _CACHE,
    CampaignSpec,
    _combination_dict,
    _ideal,
    _scenario,
    _sets_sensing_seed,
    load_campaign,
)
from toolkit.startup import interrupt_raised

__all__ = ["CampaignResult", "CampaignStatus", "run", "run_batch", "run_scenario_dict", "format_rows", "parse_rows"]


def run_scenario_dict(spec: CampaignSpec, r: Run) -> dict:
    """The raw scenario mapping that run ``r`` simulates (what :func:`scenario_from_dict` validates).

    The combination's values applied to the base scenario (or to the run's random fleet), and, when
    that scenario has a measure stage (a non-empty ``sensing``), ``sensing.seed`` set to the run's
    seed, so every replicate draws its own noise and the same seed gives the same noise. A varied
    ``sensing.seed`` is kept as given. Runs without sensing get no seed key, so their rows are what
    they were before noise seeds existed. The initial-pose perturbation is not part of the mapping.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    r : Run
        One of its runs (:func:`~toolkit.campaign.runs.iter_runs`).

    Returns
    -------
    dict
        A fresh raw scenario mapping (the caller may change it); units as in the scenario file.
    """
    raw = _combination_dict(spec, r.values, r.replicate)
    if not _sets_sensing_seed(spec) and _prepared(spec, r)["setup"].sensor is not None:
        sensing = raw.get("sensing")
        raw["sensing"] = {**(sensing if isinstance(sensing, dict) else {}), "seed": int(r.seed)}
    return raw


def _prepared(spec: CampaignSpec, r: Run):
    """Per-process cache of a run's combination (and fleet): scenario, setup, compiled references and loop.

    The noise seed is not part of it: :func:`_run_one` sets it on the cached setup's sensor, which is
    what validating :func:`run_scenario_dict` would give (``sensing.seed`` only reaches the sensor).
    """
    key = (spec.digest, json.dumps(list(r.values), default=str), r.replicate if spec.random_fleet else None)
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) > 64:
            _CACHE.clear()
        sc = _scenario(spec, r.values, r.replicate)
        engine = spec.engine
        if engine == "auto":
            engine = "compiled" if len(sc.robots) == 1 and _ideal(sc) else "fleet"
        hit = {"scenario": sc, "engine": engine, "setup": sc.setup()}
        if engine == "compiled":
            hit.update(_compiled_prep(sc))
        _CACHE[key] = hit
    return hit


def _compiled_prep(sc):
    """References of a single uncoordinated robot exactly as the fleet loop computes them (factor 1)."""
    from toolkit.fleet.assumptions import check_references
    from toolkit.fleet.tracking.compiled import CompiledLoop

    refs = sc.references()
    T, K = float(sc.sample_time), int(round(sc.duration / sc.sample_time))
    start = refs.start_time
    tau = np.zeros(refs.n)
    S = np.empty((K + 1, refs.n))
    VR = np.empty((K, refs.n))
    fin = np.full(refs.n, np.nan)
    for k in range(K):  # the loop's own clock arithmetic (not a closed form), so the references are identical
        t = k * T
        s, v_prof, _ = refs.profile_at(tau)
        S[k] = s
        VR[k] = np.where(t >= start, v_prof, 0.0)
        tau = tau + 1.0 * np.clip(t + T - start, 0.0, T)
        newly = np.isnan(fin) & (tau >= refs.duration)
        fin[newly] = t + T
    S[K] = refs.profile_at(tau)[0]
    xr, yr, thr, kappa = refs.pose_and_curvature(S[:K])
    WR = kappa * VR
    R = np.vstack([xr[:, 0], yr[:, 0], thr[:, 0], VR[:, 0], WR[:, 0]])
    t_all = np.arange(K + 1) * T
    chk = check_references(
        t_all[:K], VR, WR, sc.controller, sc.names, label="coordinated references", a_ref_max=sc.a_ref_max
    )
    end_pose = refs.pose(S[K])
    return {
        "R": R,
        "loop": CompiledLoop(sc.controller, K, T),
        "K": K,
        "T": T,
        "t": t_all,
        "tau_done": bool(tau[0] >= refs.duration[0]),
        "finish": fin[0],
        "end_pose": (end_pose[0][0], end_pose[1][0]),
        "verdict_holds": chk.holds,
    }


def _initial_pose(sc, setup_pose, spec: CampaignSpec, seed: int):
    if spec.perturb_pose is None:
        return setup_pose
    rng = np.random.default_rng(seed)
    sx, sy, sdeg = spec.perturb_pose
    n = len(sc.robots)
    noise = rng.normal(0.0, 1.0, (3, n)) * np.array([sx, sy, math.radians(sdeg)])[:, None]
    return tuple(np.asarray(p, dtype=float) + noise[i] for i, p in enumerate(setup_pose))


def _settle(t, err, tol):
    """Time after which every robot's position error stays below ``tol`` (NaN if it ends above)."""
    above = err > tol  # (K, n)
    if above[-1].any():
        return math.nan
    if not above.any():
        return 0.0
    last = np.max(np.where(above.any(axis=1))[0])
    return float(t[last + 1])


def _run_one(spec: CampaignSpec, r: Run) -> dict:
    from toolkit.fleet.outcome import Outcome

    prep = _prepared(spec, r)
    sc, setup = prep["scenario"], prep["setup"]
    if setup.sensor is not None and not _sets_sensing_seed(spec):
        setup = replace(setup, sensor=replace(setup.sensor, seed=int(r.seed)))  # sensing.seed = the run's seed
    pose0 = _initial_pose(sc, setup.initial_pose, spec, r.seed)
    if prep["engine"] == "compiled":
        X, U = prep["loop"](np.array([p[0] for p in pose0]), prep["R"])
        R, t = prep["R"], prep["t"]
        K = prep["K"]
        x = np.concatenate([[pose0[0][0]], X[0]])
        y = np.concatenate([[pose0[1][0]], X[1]])
        err = np.hypot(x[:K] - R[0], y[:K] - R[1])[:, None]
        ex, ey = prep["end_pose"]
        done = prep["tau_done"] and float(np.hypot(x[K] - ex, y[K] - ey)) <= setup.completion_tolerance
        # As FleetResult.metrics(): the final pose against the reference of the last sample.
        final = float(np.hypot(x[K] - R[0, K - 1], y[K] - R[1, K - 1]))
        m = {
            "collisions": 0,
            "min_distance": math.inf,
            "completed": done,
            "makespan": prep["finish"] if done else math.nan,
            "final_error": final,
            "max_abs_v": float(np.max(np.abs(U[0]))),
            "max_abs_omega": float(np.max(np.abs(U[1]))),
            "theorem1": "holds" if prep["verdict_holds"] else "fails",
            "outcome": Outcome.NO_COLLISION.value,  # one robot: no pair
            "run_status": "completed" if done else "incomplete",
        }
    else:
        from toolkit import fleet

        res = fleet.simulate(replace(setup, initial_pose=pose0))
        if res.status.value == "aborted" and "KeyboardInterrupt" in res.reason:
            raise KeyboardInterrupt  # the loop caught Ctrl-C to save a single run; a campaign must stop, not store it
        mt = res.metrics()
        K = len(res.v)
        err = np.hypot(res.x[:K] - res.x_ref, res.y[:K] - res.y_ref)
        t = res.t
        fin = list(mt["finish_time"].values())
        done = all(mt["completed"].values())
        m = {
            "collisions": len(mt["collisions"]),
            "min_distance": float(mt["min_distance"]),
            "completed": done,
            "makespan": max(fin) if done and all(f is not None for f in fin) else math.nan,
            "final_error": max(mt["final_position_error"].values()),
            "max_abs_v": mt["max_abs_v"],
            "max_abs_omega": mt["max_abs_omega"],
            "theorem1": "holds" if (mt.get("theorem1") or {}).get("holds") else "fails",
            "outcome": mt["outcome"],
            "run_status": mt["status"],
        }
    m["robots"] = len(sc.robots)
    m["rms_error"] = float(np.sqrt(np.mean(err**2)))
    m["settle_time"] = _settle(t, err, spec.settle_tolerance)
    return m


def _kernel_batch(spec: CampaignSpec, runs: list) -> dict:
    """``{run index: metrics}`` of the fleet runs of ``runs`` that the batched kernel runs (many fleets per call).

    Only when :func:`toolkit.fleet.backends.campaign_backend` chooses the kernel for this campaign (a campaign
    whose NumPy loop would take longer than a cold compile, or ``$CFTC_BACKEND=kernel``); the metrics are those
    of :func:`_run_one` with the kernel backend. A group that cannot run there is left to :func:`_run_one`.
    """
    from toolkit.fleet import backends as _kernel
    from toolkit.fleet.outcome import run_outcome

    groups = {}
    for r in runs:
        prep = _prepared(spec, r)
        if prep["engine"] == "fleet":
            groups.setdefault(id(prep), (prep, []))[1].append(r)
    out = {}
    for prep, members in groups.values():
        sc, setup = prep["scenario"], prep["setup"]
        if not _kernel.campaign_backend(spec.digest, setup, lambda: spec.n_runs):
            continue
        from toolkit.fleet.kernel.batched import kernel_batch_reason, simulate_many

        if kernel_batch_reason(setup):
            continue
        poses = [_initial_pose(sc, setup.initial_pose, spec, r.seed) for r in members]
        noisy = setup.sensor is not None and not _sets_sensing_seed(spec)
        seeds = [int(r.seed) for r in members] if noisy else None
        try:
            res = simulate_many(setup, poses, seeds=seeds, threads=1)  # a task is one core: parallel over workers
        except Exception:  # noqa: BLE001 - the runs are left to _run_one, which records any error per run
            continue
        for r, o in zip(members, res):
            fin = list(o.finish_time.values())
            done = all(o.completed.values())
            m = {
                "collisions": o.collisions,
                "min_distance": float(o.min_distance),
                "completed": done,
                "makespan": max(fin) if done and all(f is not None for f in fin) else math.nan,
                "final_error": max(o.final_position_error.values()) if o.final_position_error else math.nan,
                "max_abs_v": o.max_abs_v,
                "max_abs_omega": o.max_abs_omega,
                "theorem1": "holds" if o.theorem1_holds else "fails",
                "outcome": run_outcome(o.collisions, o.status).value,
                "run_status": o.status,
                "robots": len(sc.robots),
                "rms_error": float(np.sqrt(np.mean(o.err**2))),
                "settle_time": _settle(o.t, o.err, spec.settle_tolerance),
            }
            out[r.index] = m
    return out


def run_batch(spec: CampaignSpec, runs: list) -> list[dict]:
    """Run a batch (on a worker or in-process); a run that raises becomes a row with its error.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    runs : list of Run
        The runs of the batch; fleet runs that share a setup are advanced together on the compiled kernel.

    Returns
    -------
    list of dict
        One row per run (the columns of :func:`columns`), values already formatted as strings.
    """
    rows = []
    try:
        done = _kernel_batch(spec, runs)  # fleet runs that share a setup, advanced together on the compiled kernel
        for r in runs:
            rows.append(_row(spec, r, done))
    except KeyboardInterrupt:
        raise Interrupted(rows) from None  # the finished rows of the batch go with it; the interrupted run does not
    return rows


class Interrupted(KeyboardInterrupt):
    """Ctrl-C inside :func:`run_batch`: ``rows`` are the runs of the batch that finished before it."""

    def __init__(self, rows):
        super().__init__()
        self.rows = rows


def _row(spec: CampaignSpec, r: Run, done: dict) -> dict:
    """The runs.csv row of run ``r`` (from ``done`` when the batched kernel ran it)."""
    row = {
        "run": r.index,
        "combination": r.combination,
        "replicate": r.replicate,
        "seed": r.seed,
        "fleet_seed": r.fleet_seed,
        "robots": "",
    }
    row.update({k: v for (k, _), v in zip(spec.vary, r.values)})
    try:
        m = done[r.index] if r.index in done else _run_one(spec, r)
        row.update({k: m[k] for k in spec.metrics})
        row["robots"] = m["robots"]
        row["status"], row["error"] = "ok", ""
    except Exception as exc:  # recorded, not fatal: a campaign must survive one bad run
        if interrupt_raised():  # a Ctrl-C that a C extension reported as another error: never a row
            raise KeyboardInterrupt from None
        row.update({k: "" for k in spec.metrics})
        msg = " ".join(str(exc).split())[:300]
        row["status"], row["error"] = "error", f"{type(exc).__name__}: {msg}"
    return {c: _cell(row[c]) for c in columns(spec)}


# ------------------------------------------------------------------ running
def _batch_size(spec, seconds_per_run, remaining, workers, in_process=False):
    per_task = max(1, int(spec.task_seconds / max(seconds_per_run, 1e-6)))
    if in_process:  # rows reach runs.csv after each batch: about task_seconds of work is all a kill can lose
        return per_task
    # At least two tasks per worker, so a slow task does not leave a worker idle at the end.
    return max(1, min(per_task, math.ceil(remaining / max(2 * workers, 1))))


def _chunks(runs, size):
    """Lists of ``size`` runs from an iterator of runs, made as they are asked for."""
    while True:
        chunk = list(itertools.islice(runs, size))
        if not chunk:
            return
        yield chunk


def run(spec: CampaignSpec, client=None, done=None, on_rows=None, progress=None) -> CampaignResult:
    """Run a campaign in-process (``client=None``) or on a Dask cluster.

    Parameters
    ----------
    spec : CampaignSpec or str
        A validated campaign, or a campaign file / built-in name to load.
    client : distributed.Client, optional
        Any client: a ``LocalCluster``'s, a remote scheduler's, or a notebook user's own.
    done : iterable of dict, optional
        Rows already finished (``--resume``): only the missing runs are run.
    on_rows : callable, optional
        Called with each list of finished rows as it arrives (the CLI appends them to runs.csv).
    progress : callable, optional
        ``progress(done, total, elapsed_s)`` after each batch.

    Returns
    -------
    CampaignResult
        Status PARTIAL when interrupted.

    Raises
    ------
    KeyboardInterrupt
        Ctrl-C, re-raised after ``on_rows`` got every run that finished (in process also those of the
        interrupted batch); the run it interrupted is not among them, never stored as a result.

    The runs are listed lazily (:func:`~toolkit.campaign.runs.iter_runs`) and at most a few tasks per
    worker are submitted at a time, so the memory does not grow with the number of runs.
    """
    if not isinstance(spec, CampaignSpec):
        spec = load_campaign(str(spec))
    have = {int(r["run"]): r for r in (done or [])}
    todo = (r for r in iter_runs(spec) if r.index not in have)
    total = spec.n_runs
    t0 = time.perf_counter()
    new = []

    def got(rows):
        new.extend(rows)
        if on_rows is not None:
            on_rows(rows)
        if progress is not None:
            progress(len(have) + len(new), total, time.perf_counter() - t0)

    def local(runs):
        try:
            got(run_batch(spec, runs))
        except Interrupted as exc:
            got(exc.rows)
            raise KeyboardInterrupt from None

    batch = 1
    pilot = list(itertools.islice(todo, 2))
    if pilot:
        # A pilot run in this process: it sizes the batches (and compiles what the workers will load from the cache).
        tp = time.perf_counter()
        local(pilot[:1])
        per_run = time.perf_counter() - tp
        if len(pilot) > 1:
            tp = time.perf_counter()
            local(pilot[1:])
            per_run = time.perf_counter() - tp  # the second run has warm caches: the steady cost
        remaining = total - len(have) - len(pilot)
        workers = 1 if client is None else max(1, len(client.scheduler_info().get("workers", {})))
        batch = _batch_size(spec, per_run, remaining, workers, in_process=client is None)
        chunks = _chunks(todo, batch)
        if client is None:
            for ch in chunks:
                local(ch)
        else:
            from distributed import as_completed

            futs = as_completed()
            for ch in itertools.islice(chunks, 4 * workers):  # a bounded window of tasks in flight
                futs.add(client.submit(run_batch, spec, ch, pure=False))
            try:
                for fut in futs:
                    got(fut.result())
                    nxt = next(chunks, None)
                    if nxt is not None:
                        futs.add(client.submit(run_batch, spec, nxt, pure=False))
            except BaseException:
                client.cancel(list(futs.futures))
                raise
    rows = sorted(list(have.values()) + new, key=lambda r: int(r["run"]))
    el = time.perf_counter() - t0
    status = CampaignStatus.COMPLETE if len(rows) == total else CampaignStatus.PARTIAL
    return CampaignResult(
        spec,
        tuple(rows),
        status,
        {
            "runs": total,
            "ran": len(new),
            "seconds": el,
            "batch": batch,
            "runs_per_s": len(new) / el if el > 0 else None,
        },
    )
