"""Benchmarks are not timed here; what is tested is that they compare like with like."""

import numpy as np
import pytest

from toolkit.bench import campaign as bench_campaign
from toolkit.bench import suite as bench


def test_closed_loop_benchmark_compares_the_same_trajectory():
    r = bench.closed_loop_comparison(batch=8, repeat=1)
    assert r["samples"] == 1500
    # Every loop (fair scalar baseline, plain Python, compiled C, CasADi VM, NumPy) is the same sampled-data loop.
    assert max(r["max_state_difference"].values()) < 1e-12


def test_profile_benchmark_solvers_agree():
    (row,) = bench.profile_benchmark(sizes=(60,), repeat=1)
    assert abs(row["T_nlp"] - row["T_sweep"]) / row["T_sweep"] < 1e-6
    assert abs(row["T_toppra"] - row["T_sweep"]) / row["T_sweep"] < 1e-4


def test_random_fleet_and_summary_recording():
    from toolkit.fleet import simulate

    res = simulate(bench.random_fleet(80, duration=2.0, record="summary"))
    assert res.stats["steps"] == 50 and res.x.shape == (2, 80)
    full = simulate(bench.random_fleet(80, duration=2.0))
    assert np.array_equal(res.x[-1], full.x[-1])
    assert res.min_distance == full.min_distance


def test_fleet_benchmark_compares_the_kernel_with_the_numpy_loop_on_the_same_runs():
    (a, b) = bench.fleet_benchmark(sizes=(10, 70), duration=4.0, memory_for=None, repeat=1, pyrvo=False)
    for r in (a, b):
        assert r["agreement"] <= 1e-12 and r["same_outcomes"]
        lo, hi = r["kernel_steps_per_s"]
        assert 0 < lo <= hi and r["pyrvo_steps_per_s"] is None
    assert b["neighbour_rebuilds"] >= 1  # n = 70: the Verlet list path, not every pair


@pytest.mark.slow
def test_exp2_in_process_benchmark_runs_the_same_runs_on_both_loops():
    r = bench_campaign.exp2_in_process(runs=6, serial_sample=3, repeat=1)
    assert r["exp2_agreement"] <= 1e-12 and r["exp2_same_outcomes"]
    assert r["exp2_in_process_runs"] == 6 and r["exp2_kernel_runs_per_s"] > 0


@pytest.mark.slow
def test_the_noisy_campaign_bench_runs_cftc_campaign_and_hashes_its_rows(tmp_path):
    """``cftc bench campaign``'s noisy paper-exp2 campaign: the CLI's own runs.csv, the same bytes in process and on
    a one-worker cluster (the hash is of the file the command wrote, one row per run)."""
    import hashlib

    from toolkit.cli.bench import noisy_campaign

    a, b = noisy_campaign(6, 0, tmp_path), noisy_campaign(6, 1, tmp_path)
    assert a["rows"] == b["rows"] == 6 and a["sha256"] == b["sha256"] and a["errors"] == b["errors"] == 0
    data = (tmp_path / "out-6-0" / "runs.csv").read_bytes()
    assert hashlib.sha256(data).hexdigest() == a["sha256"] and len(data.splitlines()) == 7  # the header and 6 runs


def test_the_check_bench_tiles_fleetgen_cells_and_convoys_to_the_size_asked():
    """``cftc bench check``'s fleets: exactly n robots, unique names, every fourth cell a convoy, valid scenarios."""
    from toolkit.bench.check import PITCH, tiled_fleet
    from toolkit.scenarios.schema import scenario_from_dict

    for n in (10, 37):
        doc = tiled_fleet(n)
        names = [r["name"] for r in doc["robots"]]
        assert len(names) == n == len(set(names))
        sc = scenario_from_dict(doc, source="tiled")
        assert len(sc.robots) == n
    doc = tiled_fleet(40)
    cells = {r["name"].split(".")[0] for r in doc["robots"]}
    convoy = [r for r in doc["robots"] if r["name"].startswith("3.")]
    assert len(cells) >= 4 and len(convoy) == 6 and all(r["name"].endswith(f"c{k + 1}") for k, r in enumerate(convoy))
    # Cells do not interact: starts of different cells are at least a pitch minus the 2.6 m fleetgen span apart.
    import numpy as np

    xy = np.array([r["path"]["start"][:2] for r in doc["robots"]])
    cell = np.array([int(r["name"].split(".")[0]) for r in doc["robots"]])
    d = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
    assert d[cell[:, None] != cell[None, :]].min() > PITCH - 2.7
