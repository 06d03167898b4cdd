"""Benchmarks are not timed here; what is tested is that they compare like with like."""

import numpy as np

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
    from toolkit.fleet.harness import simulate

    res = simulate(bench.random_fleet(80, duration=2.0, record="summary"))
    assert res.stats["steps"] == 50 and res.x.shape == (2, 80)
    full = simulate(bench.random_fleet(80, duration=2.0))
    assert np.array_equal(res.x[-1], full.x[-1])
    assert res.min_distance == full.min_distance
