"""Campaigns: strict files, deterministic rows on any number of workers, streaming and resume, statistics."""

import math
import os
import signal
from pathlib import Path

import numpy as np
import pytest
import yaml

from toolkit import campaign as C
from toolkit.cli import main

REPORTS = Path(__file__).resolve().parents[1] / "reports" / "campaigns"

ONE_ROBOT = {
    "name": "one", "sample_time": 0.04, "duration": 30, "coordination": {"enabled": False},
    "robots": [{"name": "1", "path": {"start": [0, 0, 0], "segments": [{"line": 1.0}]},
                "profile": {"constant": 0.05, "a_max": 0.05}, "offset": [0.0, 0.02, 5.0]}],
}


def small(**over):
    d = {"name": "small", "scenario": ONE_ROBOT, "vary": {"sample_time": [0.2, 0.5, 1.2]}, "seeds": 3, "seed": 7,
         "perturb": {"initial_pose": [0.01, 0.01, 5.0]}, "engine": "fleet", "task_seconds": 0.02,
         "metrics": ["completed", "final_error", "rms_error", "settle_time", "max_abs_omega"]}
    d.update(over)
    return C.campaign_from_dict(d, source="small.yaml")


# ---------------------------------------------------------------- bad files
@pytest.mark.parametrize("patch, field", [
    ({"colour": 1}, "colour: unknown key"),
    ({"vary": {"coordination.methd": ["feedback"]}}, "coordination.methd: unknown key"),
    ({"vary": {"sample_time": []}}, "vary.sample_time: empty list"),
    ({"vary": {"robots[9].offset": [[0, 0, 0]]}}, "robots[9] does not exist"),
    ({"vary": {"sample_time": [0.1, -1.0]}}, "sample_time: must be > 0, got -1.0"),
    ({"seeds": 0}, "seeds: must be an integer >= 1"),
    ({"metrics": ["speed"]}, "metrics[0]: unknown metric"),
])
def test_bad_campaign_file_is_one_line_and_exit_2(tmp_path, capsys, patch, field):
    d = {"name": "bad", "scenario": "paper-exp2", "vary": {"coordination.gamma": [0.1]}, "seeds": 1}
    d.update(patch)
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    out = tmp_path / "out"
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and field in err and "Traceback" not in err
    assert not out.exists()  # no partial output


def test_dotted_keys_reach_lists_and_every_item(tmp_path):
    spec = C.campaign_from_dict({"scenario": "paper-exp2", "vary": {"robots[*].start_time": [1.0],
                                                                    "robots[1].offset": [[0, 0, 0]]}})
    raw = C._combination_dict(spec, spec.combinations[0])
    assert [r["start_time"] for r in raw["robots"]] == [1.0] * 4
    assert raw["robots"][1]["offset"] == [0, 0, 0] and raw["robots"][0]["offset"] != [0, 0, 0]
    assert spec.scenario["robots"][0]["start_time"] == 0.0  # the base mapping is not touched


# ---------------------------------------------------------------- runs and seeds
def test_seeds_are_common_across_combinations_and_distinct_across_replicates():
    runs = C.expand(small())
    assert [r.index for r in runs] == list(range(9))
    by_rep = {}
    for r in runs:
        by_rep.setdefault(r.replicate, set()).add(r.seed)
    assert all(len(s) == 1 for s in by_rep.values()) and len({next(iter(s)) for s in by_rep.values()}) == 3
    assert [r.seed for r in C.expand(small())] == [r.seed for r in runs]


def test_a_run_that_raises_is_recorded_and_the_campaign_goes_on(monkeypatch):
    spec = small()
    real = C._run_one

    def flaky(spec_, r):
        if r.index == 4:
            raise FloatingPointError("boom,\nwith a comma")
        return real(spec_, r)

    monkeypatch.setattr(C, "_run_one", flaky)
    res = C.run(spec)
    assert res.status is C.CampaignStatus.COMPLETE and res.errors == 1
    bad = res.rows[4]
    assert bad["status"] == "error" and bad["error"] == "FloatingPointError: boom, with a comma"
    assert C.parse_rows(spec, res.csv()) == [dict(r) for r in res.rows]  # quoted, one line, round trip


def test_compiled_engine_agrees_with_the_fleet_harness():
    d = dict(scenario=ONE_ROBOT, vary={"robots[0].profile.constant": [0.03, 0.06]}, seeds=2, seed=3,
             perturb={"initial_pose": [0.01, 0.01, 5.0]},
             metrics=["completed", "makespan", "final_error", "rms_error", "settle_time", "max_abs_v",
                      "max_abs_omega", "verdict"])
    fl = C.run(C.campaign_from_dict({**d, "engine": "fleet"}))
    co = C.run(C.campaign_from_dict({**d, "engine": "compiled"}))
    for a, b in zip(fl.rows, co.rows):
        for m in d["metrics"]:
            if m in ("completed", "verdict"):
                assert a[m] == b[m]
            else:
                # metrics() rounds distances to 9 decimals and the rows carry 12 digits.
                assert (a[m] == b[m] == "") or math.isclose(float(a[m]), float(b[m]), rel_tol=1e-9, abs_tol=1e-9)


def test_wilson_interval():
    z = 1.959963984540054
    assert C.wilson_interval(0, 4) == (0.0, pytest.approx(z * z / (4 + z * z)))  # closed form at p = 0
    lo, hi = C.wilson_interval(4, 4)
    assert hi == 1.0 and lo == pytest.approx(4 / (4 + z * z))
    rng = np.random.default_rng(0)
    for n in rng.integers(1, 500, 50):
        k = int(rng.integers(0, n + 1))
        lo, hi = C.wilson_interval(k, int(n))
        assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_table_is_records_or_a_dataframe():
    res = C.run(small(vary={"sample_time": [0.5]}, seeds=2))
    tab = res.table
    try:
        import pandas

        assert isinstance(tab, pandas.DataFrame) and list(tab["run"]) == [0, 1]
    except ImportError:
        assert [r["run"] for r in tab] == ["0", "1"] and tab[0]["status"] == "ok"


# ---------------------------------------------------------------- workers, streaming, resume
def test_local_cluster_of_two_processes_gives_the_in_process_bytes_even_when_a_worker_dies():
    from distributed import Client, LocalCluster

    spec = small()
    serial = C.run(spec).csv()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        assert C.run(spec, client=client).csv() == serial
        pids = client.run(os.getpid)
        killed = []

        def kill_once(rows):  # a worker dies mid-campaign; its tasks are rescheduled on the other one
            if not killed:
                pid = next(iter(pids.values()))
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)

        res = C.run(spec, client=client, on_rows=kill_once)
        assert killed and res.status is C.CampaignStatus.COMPLETE and res.csv() == serial


def test_the_cli_on_an_existing_scheduler_writes_the_in_process_bytes(tmp_path):
    from distributed import LocalCluster

    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump({"name": "c", "scenario": ONE_ROBOT, "vary": {"sample_time": [0.3, 1.1]}, "seeds": 2,
                                 "seed": 5, "perturb": {"initial_pose": [0.01, 0.01, 5.0]}, "engine": "fleet",
                                 "metrics": ["completed", "final_error", "settle_time"]}))
    assert main(["campaign", str(f), "-o", str(tmp_path / "a"), "--workers", "0"]) == 0
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        assert main(["campaign", str(f), "-o", str(tmp_path / "b"), "--scheduler", cluster.scheduler_address]) == 0
    assert (tmp_path / "a" / "runs.csv").read_bytes() == (tmp_path / "b" / "runs.csv").read_bytes()
    assert "completion rate" in (tmp_path / "b" / "summary.md").read_text()


def test_interrupted_campaign_keeps_what_finished_and_resume_gives_the_same_bytes(tmp_path):
    spec = small()
    full = C.run(spec).csv()
    kept = []

    def stop_after_two(rows):
        kept.extend(rows)
        if len(kept) >= 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        C.run(spec, on_rows=stop_after_two)
    assert 4 <= len(kept) < spec.n_runs
    assert C.run(spec, done=kept).csv() == full

    # Through the CLI: a runs.csv cut in the middle of a line, then --resume.
    f = tmp_path / "small.yaml"
    f.write_text(yaml.safe_dump({"name": "small", "scenario": ONE_ROBOT, "vary": {"sample_time": [0.2, 0.5, 1.2]},
                                 "seeds": 3, "seed": 7, "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
                                 "engine": "fleet", "task_seconds": 0.02,
                                 "metrics": ["completed", "final_error", "rms_error", "settle_time",
                                             "max_abs_omega"]}))
    out = tmp_path / "out"
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0"]) == 0
    whole = (out / "runs.csv").read_text()
    assert whole == full
    lines = whole.splitlines(keepends=True)
    (out / "runs.csv").write_text("".join(lines[:4]) + lines[4][:9])
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0"]) == 2  # refuses without --resume
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0", "--resume"]) == 0
    assert (out / "runs.csv").read_text() == full


# ---------------------------------------------------------------- the sample-time study
def test_sample_time_study_breaks_down_where_the_bound_predicts_and_report_is_fresh():
    spec = C.load_campaign("sample-time")
    res = C.run(spec)
    bound = C.predicted_sample_time_bound(spec)
    seen = C.breakdown(res)
    grid = sorted(float(v) for v in dict(spec.vary)["sample_time"])
    step = max(np.diff(grid))
    assert seen is not None and abs(seen - bound.t_star) <= step
    assert abs(bound.t_star - 1.0) < 1e-6  # rest decides for this path: 2 / (k_x c_x)
    # Beyond T* the rest loop x_e+ = x_e - T k_x tanh(c_x x_e) settles on its period-2 orbit x -> -x, whose
    # amplitude solves 2 x = k_x T tanh(c_x x) (a nonzero root exists iff T k_x c_x / 2 > 1, i.e. T > 1 s).
    from scipy.optimize import brentq

    for r in res.rows:
        T = float(r["sample_time"])
        if 1.0 < T < 2.0:
            amp = brentq(lambda x: 2 * x - 0.1 * T * math.tanh(20.0 * x), 1e-9, 1.0)
            assert abs(float(r["final_error"]) - amp) < 1e-3 * amp
    committed = REPORTS / "sample-time" / "runs.csv"
    assert committed.read_text() == res.csv(), "reports/campaigns is stale: regenerate it (see README)"
