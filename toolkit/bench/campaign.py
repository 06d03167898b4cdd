"""The campaign benchmarks, measured side by side in one run: 10^4-10^5 noisy runs on Dask workers against the
serial loop, and paper-exp2 runs in process on the compiled kernel against the NumPy loop."""

from __future__ import annotations

import logging
import time

import numpy as np

__all__ = ["campaign_benchmark", "exp2_in_process", "replace_pose"]


def _bench_campaign(seeds, scenario, engine):
    from toolkit.campaign.spec import campaign_from_dict

    return campaign_from_dict(
        {
            "name": "bench",
            "scenario": scenario,
            "seeds": seeds,
            "seed": 1,
            "engine": engine,
            "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
            "metrics": ["collisions", "min_distance", "completed", "rms_error", "settle_time"],
        },
        source="bench",
    )


_BENCH_ROBOT = {
    "name": "one-robot-60s",
    "sample_time": 0.04,
    "duration": 60,
    "coordination": {"enabled": False},
    "robots": [
        {
            "name": "1",
            "path": {
                "start": [0, 0, 0],
                "segments": [{"line": 1.0}, {"arc": {"radius": 0.3, "angle": 90}}, {"line": 1.0}],
            },
            "profile": {"constant": 0.05, "a_max": 0.05},
            "offset": [0.0, 0.02, 5.0],
        }
    ],
}


def campaign_benchmark(runs: int = 10000, exp2_runs: int = 1000, serial_sample: int = 20):
    """Campaign throughput, measured side by side in one run.

    Parameters
    ----------
    runs : int
        Single-robot runs of 60 s at 25 Hz on a fresh 2-worker LocalCluster, wall time including the cluster's
        start, against a plain serial Python loop over ``fleet.simulate``.
    exp2_runs : int
        Paper-exp2 runs (random initial poses) on 1 worker and on 2 workers, and in process
        (:func:`exp2_in_process`).
    serial_sample : int
        Runs of the serial loop that are timed.

    Returns
    -------
    dict
        Rates [runs/s] (``serial_simulate_runs_per_s``, ``single_robot_runs_per_s``, ``exp2_1_workers_runs_per_s``
        ...), their ratios (``single_robot_vs_serial``, ``exp2_scaling``), ``cluster_start_s`` and
        ``single_robot_total_s`` [s], and the entries of :func:`exp2_in_process`.
    """
    from distributed import Client, LocalCluster

    from toolkit import fleet
    from toolkit.campaign.execution import _initial_pose, run
    from toolkit.scenarios.schema import scenario_from_dict

    out = {}
    spec = _bench_campaign(runs, _BENCH_ROBOT, "auto")
    sc = scenario_from_dict(_BENCH_ROBOT)
    setup = sc.setup()
    t0 = time.perf_counter()
    for k in range(serial_sample):
        fleet.simulate(replace_pose(setup, _initial_pose(sc, setup.initial_pose, spec, k)))
    out["serial_simulate_runs_per_s"] = serial_sample / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.CRITICAL
        ) as cl,
        Client(cl) as client,
    ):
        out["cluster_start_s"] = time.perf_counter() - t0
        res = run(spec, client=client)
    out["single_robot_runs"] = runs
    out["single_robot_total_s"] = time.perf_counter() - t0
    out["single_robot_runs_per_s"] = runs / out["single_robot_total_s"]
    out["single_robot_batch"] = res.stats["batch"]
    out["single_robot_vs_serial"] = out["single_robot_runs_per_s"] / out["serial_simulate_runs_per_s"]
    out.update(exp2_in_process(exp2_runs))
    spec2 = _bench_campaign(exp2_runs, "paper-exp2", "fleet")
    for w in (1, 2):
        with (
            LocalCluster(
                n_workers=w, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.CRITICAL
            ) as cl,
            Client(cl) as client,
        ):
            r2 = run(spec2, client=client)
            out[f"exp2_{w}_workers_runs_per_s"] = exp2_runs / r2.stats["seconds"]
    out["exp2_runs"] = exp2_runs
    out["exp2_scaling"] = out["exp2_2_workers_runs_per_s"] / out["exp2_1_workers_runs_per_s"]
    return out


def exp2_in_process(runs: int = 1000, serial_sample: int = 10, seed: int = 1, repeat: int = 3) -> dict:
    """``runs`` paper-exp2 runs (random initial poses) in process: the batched kernel on one thread against a
    serial loop over ``simulate`` (the NumPy loop, timed on ``serial_sample`` runs); with the agreement error.

    Both are timed ``repeat`` times, alternately, in CPU time; the rates are the best of the repeats (the least
    disturbed, as ``timeit`` reports) and the ratio is the ratio of the two best rates.
    """
    import numba

    from toolkit import fleet
    from toolkit.fleet import kernel, simulate_many
    from toolkit.scenarios.schema import load_scenario

    setup = load_scenario("paper-exp2").setup()
    rng = np.random.default_rng(seed)
    sig = (0.01, 0.01, 0.087)  # [m, m, rad] about the scenario's offsets
    poses = [
        tuple(np.asarray(p, dtype=float) + rng.normal(0.0, s, len(p)) for p, s in zip(setup.initial_pose, sig))
        for _ in range(runs)
    ]
    kernel.warm()
    simulate_many(setup, poses[:2], threads=1)  # the batched entry point loaded (or compiled) out of the timing
    serial_rate, cpu_rate, wall_rate = 0.0, 0.0, 0.0
    for _ in range(max(1, repeat)):
        c0 = time.process_time()  # CPU time throughout: on a shared machine the load cancels in the ratios
        serial = [fleet.simulate(replace_pose(setup, poses[k]), backend="numpy") for k in range(serial_sample)]
        serial_rate = max(serial_rate, serial_sample / (time.process_time() - c0))
        c0 = time.process_time()
        t0 = time.perf_counter()
        res = simulate_many(setup, poses, threads=1)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        cpu_rate, wall_rate = max(cpu_rate, runs / cpu), max(wall_rate, runs / wall)
    threads = numba.get_num_threads()
    t0 = time.perf_counter()
    simulate_many(setup, poses, threads=threads)
    wall_threads = time.perf_counter() - t0
    err = 0.0
    same = True
    for k, r in enumerate(serial):
        K = len(r.v)
        e = np.hypot(r.x[:K] - r.x_ref, r.y[:K] - r.y_ref)
        err = max(err, float(np.max(np.abs(e - res[k].err))))
        same = same and res[k].status == r.status.value and res[k].collisions == len(r.collisions)
    return {
        "exp2_in_process_runs": runs,
        "exp2_serial_simulate_runs_per_s": serial_rate,
        "exp2_kernel_runs_per_s": wall_rate,
        "exp2_kernel_runs_per_cpu_s": cpu_rate,
        "exp2_kernel_threads": threads,
        "exp2_kernel_threads_runs_per_s": runs / wall_threads,
        "exp2_kernel_vs_serial": cpu_rate / serial_rate,
        "exp2_agreement": err,
        "exp2_same_outcomes": same,
    }


def replace_pose(setup, pose):
    """A copy of a FleetSetup with another initial pose."""
    from dataclasses import replace

    return replace(setup, initial_pose=pose)
