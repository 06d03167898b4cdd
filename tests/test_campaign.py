"""Campaigns: strict files, deterministic rows on any number of workers, streaming and resume, statistics."""

import math
import os
import signal
from pathlib import Path

import numpy as np
import pytest
import yaml

import toolkit.campaign as C
from toolkit.campaign import execution
from toolkit.campaign import runs as campaign_runs
from toolkit.campaign import spec as campaign_spec
from toolkit.cli import main

REPORTS = Path(__file__).resolve().parents[1] / "reports" / "campaigns"

ONE_ROBOT = {
    "name": "one",
    "sample_time": 0.04,
    "duration": 30,
    "coordination": {"enabled": False},
    "robots": [
        {
            "name": "1",
            "path": {"start": [0, 0, 0], "segments": [{"line": 1.0}]},
            "profile": {"constant": 0.05, "a_max": 0.05},
            "offset": [0.0, 0.02, 5.0],
        }
    ],
}


def small(**over):
    d = {
        "name": "small",
        "scenario": ONE_ROBOT,
        "vary": {"sample_time": [0.2, 0.5, 1.2]},
        "seeds": 3,
        "seed": 7,
        "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
        "engine": "fleet",
        "task_seconds": 0.02,
        "metrics": ["completed", "final_error", "rms_error", "settle_time", "max_abs_omega"],
    }
    d.update(over)
    return C.campaign_from_dict(d, source="small.yaml")


# ---------------------------------------------------------------- bad files
@pytest.mark.parametrize(
    "patch, field",
    [
        ({"colour": 1}, "colour: unknown key"),
        ({"vary": {"coordination.methd": ["feedback"]}}, "coordination.methd: unknown key"),
        ({"vary": {"sample_time": []}}, "vary.sample_time: empty list"),
        ({"vary": {"robots[9].offset": [[0, 0, 0]]}}, "robots[9] does not exist"),
        ({"vary": {"sample_time": [0.1, -1.0]}}, "sample_time: must be > 0, got -1.0"),
        ({"seeds": 0}, "seeds: must be an integer >= 1"),
        ({"metrics": ["speed"]}, "metrics[0]: unknown metric"),
    ],
)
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


@pytest.mark.parametrize(
    "d, field",
    [
        (
            {"random_fleet": {"robots": [2, 3], "count": 2}, "scenario": "paper-exp2"},
            "scenario: not allowed with random",
        ),
        ({"random_fleet": {"robots": [2, 3], "count": 2}, "seeds": 3}, "seeds: not allowed with random_fleet"),
        ({"random_fleet": {"robots": [2, 3], "count": 0}}, "random_fleet.count: must be an integer >= 1, got 0"),
        ({"random_fleet": {"robots": [3, 2], "count": 1}}, "random_fleet.robots[1]: must be an integer >= 3, got 2"),
        ({"random_fleet": {"robots": [2, 3], "count": 1, "colour": 1}}, "random_fleet.colour: unknown key"),
        ({"random_fleet": {"count": 1}}, "random_fleet.robots: missing"),
        (
            {"scenario": {**ONE_ROBOT, "sensing": {"position_noise": 0.003}}, "engine": "compiled"},
            "engine: compiled runs the ideal loop only",
        ),
    ],
)
def test_bad_random_fleet_or_engine_is_one_line_and_exit_2(tmp_path, capsys, d, field):
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump({"name": "bad", **d}))
    assert main(["campaign", str(f), "-o", str(tmp_path / "out"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and field in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_dotted_keys_reach_lists_and_every_item(tmp_path):
    spec = C.campaign_from_dict(
        {"scenario": "paper-exp2", "vary": {"robots[*].start_time": [1.0], "robots[1].offset": [[0, 0, 0]]}}
    )
    raw = campaign_spec._combination_dict(spec, spec.combinations[0])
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


def _simulate_raw(raw, pose=None):
    """A run simulated from its raw scenario mapping alone, outside the campaign machinery."""
    from dataclasses import replace

    from toolkit import fleet
    from toolkit.scenarios.schema import scenario_from_dict

    setup = scenario_from_dict(raw).setup()
    return fleet.simulate(setup if pose is None else replace(setup, initial_pose=pose))


@pytest.mark.slow
def test_sensing_noise_is_seeded_per_run_and_the_row_is_its_scenario_with_that_seed():
    spec = small(
        vary={"sensing.position_noise": [0.0, 0.003]},
        perturb=None,
        seeds=3,
        task_seconds=1.0,
        metrics=["final_error", "rms_error", "max_abs_omega"],
    )
    res = C.run(spec)
    noisy = [r for r in res.rows if float(r["sensing.position_noise"]) == 0.003]
    quiet = [r for r in res.rows if float(r["sensing.position_noise"]) == 0.0]
    assert len(noisy) == len(quiet) == 3
    # Without noise and perturbation every replicate is the same run; with noise each seed draws its own.
    assert len({r["rms_error"] for r in quiet}) == 1
    assert len({r["rms_error"] for r in noisy}) == 3 and len({r["max_abs_omega"] for r in noisy}) == 3
    assert C.run(spec).csv() == res.csv()  # same seeds, same bytes
    for r in C.expand(spec):
        raw = C.run_scenario_dict(spec, r)
        assert raw["sensing"]["seed"] == r.seed and spec.scenario.get("sensing") is None
        # The row is the scenario of run_scenario_dict, validated and simulated independently.
        m = _simulate_raw(raw).metrics()
        assert math.isclose(
            float(res.rows[r.index]["final_error"]),
            max(m["final_position_error"].values()),
            rel_tol=1e-9,
            abs_tol=1e-12,
        )
    # A noisy row differs from the noiseless one of the same replicate by a measurement-driven amount only.
    assert all(float(a["rms_error"]) != float(b["rms_error"]) for a, b in zip(noisy, quiet))
    # A varied sensing.seed is the file's choice and is kept.
    fixed = small(
        vary={"sensing.position_noise": [0.003], "sensing.seed": [11]}, perturb=None, seeds=2, metrics=["rms_error"]
    )
    assert [C.run_scenario_dict(fixed, r)["sensing"]["seed"] for r in C.expand(fixed)] == [11, 11]
    assert len({r["rms_error"] for r in C.run(fixed).rows}) == 1


def test_runs_without_sensing_keep_their_scenario_and_auto_engine():
    spec = small()
    assert all("sensing" not in C.run_scenario_dict(spec, r) for r in C.expand(spec))
    assert execution._prepared(spec, C.expand(spec)[0])["setup"].sensor is None
    noisy = small(vary={"sensing.position_noise": [0.003]}, engine="auto")
    # The compiled loop is the ideal loop: with a sensor, auto must pick the fleet loop.
    assert execution._prepared(noisy, C.expand(noisy)[0])["engine"] == "fleet"


def test_random_fleets_run_fleet_k_in_every_combination():
    from toolkit.scenarios.fleetgen import random_fleet

    d = {
        "name": "rf",
        "random_fleet": {"robots": [2, 3], "count": 2, "seed": 4},
        "seed": 9,
        "vary": {"duration": [12, 16]},
        "metrics": ["collisions", "min_distance", "final_error"],
    }
    spec = C.campaign_from_dict(d)
    res = C.run(spec)
    assert res.errors == 0 and spec.n_runs == 4 and C.columns(spec)[4:6] == ["fleet_seed", "robots"]
    rows = res.rows
    # Replicate k is the same fleet in both combinations; the two fleets differ.
    assert rows[0]["fleet_seed"] == rows[2]["fleet_seed"] != rows[1]["fleet_seed"] == rows[3]["fleet_seed"]
    seeds = {int(r["fleet_seed"]) for r in rows}
    assert seeds == {spec.random_fleet.fleet_seed(9, k) for k in (0, 1)} and len(seeds) == 2
    # Fleet seeds are their own stream: never a run seed (SeedSequence([c, S, 0]) alone would equal the
    # entropy [c, S] of replicate S's run seed), and distinct across fleets and generator seeds.
    for S in range(4):
        fl = {C.RandomFleets((2, 3), 40, S).fleet_seed(9, k) for k in range(40)}
        assert len(fl) == 40 and fl.isdisjoint({campaign_runs._replicate_seed(9, k) for k in range(40)})
    for r in rows:
        raw = random_fleet(int(r["fleet_seed"]), robots=(2, 3))
        assert int(r["robots"]) == len(raw["robots"]) and 2 <= len(raw["robots"]) <= 3
        raw["duration"] = int(r["duration"])
        m = _simulate_raw(raw).metrics()  # the row is that fleet, generated and simulated independently
        assert int(r["collisions"]) == len(m["collisions"])
        assert math.isclose(float(r["min_distance"]), m["min_distance"], rel_tol=1e-9, abs_tol=1e-12)
        assert math.isclose(float(r["final_error"]), max(m["final_position_error"].values()), rel_tol=1e-9)
    # A different generator seed gives other fleets; the same file gives the same bytes.
    other = C.campaign_from_dict({**d, "random_fleet": {**d["random_fleet"], "seed": 5}})
    assert {r.fleet_seed for r in C.expand(other)}.isdisjoint(seeds)
    assert C.run(C.campaign_from_dict(d)).csv() == res.csv()
    assert "random fleets of 2-3 robots" in C.summary_markdown(res)


def test_a_run_that_raises_is_recorded_and_the_campaign_goes_on(monkeypatch):
    spec = small()
    real = execution._run_one

    def flaky(spec_, r):
        if r.index == 4:
            raise FloatingPointError("boom,\nwith a comma")
        return real(spec_, r)

    monkeypatch.setattr(execution, "_run_one", flaky)
    res = C.run(spec)
    assert res.status is C.CampaignStatus.COMPLETE and res.errors == 1
    bad = res.rows[4]
    assert bad["status"] == "error" and bad["error"] == "FloatingPointError: boom, with a comma"
    assert C.parse_rows(spec, res.csv()) == [dict(r) for r in res.rows]  # quoted, one line, round trip


def test_compiled_engine_agrees_with_the_fleet_harness():
    d = dict(
        scenario=ONE_ROBOT,
        vary={"robots[0].profile.constant": [0.03, 0.06]},
        seeds=2,
        seed=3,
        perturb={"initial_pose": [0.01, 0.01, 5.0]},
        metrics=[
            "completed",
            "makespan",
            "final_error",
            "rms_error",
            "settle_time",
            "max_abs_v",
            "max_abs_omega",
            "theorem1",
        ],
    )
    fl = C.run(C.campaign_from_dict({**d, "engine": "fleet"}))
    co = C.run(C.campaign_from_dict({**d, "engine": "compiled"}))
    for a, b in zip(fl.rows, co.rows):
        for m in d["metrics"]:
            if m in ("completed", "theorem1"):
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


def test_table_has_typed_columns_and_converts_where_installed():
    res = C.run(small(vary={"sample_time": [0.5]}, seeds=2, metrics=["collisions", "min_distance", "rms_error"]))
    tab = res.table
    assert [r["run"] for r in tab] == [0, 1] and tab[0]["status"] == "ok" and len(tab) == 2
    assert tab["min_distance"] == [math.inf, math.inf] and tab["collisions"] == [0, 0]  # one robot: inf
    assert tab["sample_time"] == [0.5, 0.5] and tab["error"] == ["", ""]
    for r, row in zip(tab, res.rows):  # the same numbers as runs.csv
        assert all(str(r[c]) == row[c] or float(r[c]) == float(row[c]) for c in ("rms_error", "seed"))
    assert "\n" not in repr(tab) and repr(tab).startswith("CampaignTable(2 runs")
    assert repr(res) == f"CampaignResult({res.spec.name!r}: 2 of 2 runs, 0 raised, complete)"
    for conv, lib in (("to_pandas", "pandas"), ("to_xarray", "xarray")):
        try:
            __import__(lib)
        except ImportError:
            with pytest.raises(ImportError, match=f"pip install {lib}"):
                getattr(tab, conv)()
            continue
        out = getattr(tab, conv)()
        assert list(out["rms_error"].values) == tab["rms_error"]


# ---------------------------------------------------------------- workers, streaming, resume
@pytest.mark.slow
def test_local_cluster_of_two_processes_gives_the_in_process_bytes_even_when_a_worker_dies():
    from distributed import Client, LocalCluster

    # With camera noise on: each worker draws a run's noise from its seed alone.
    spec = small(vary={"sample_time": [0.2, 0.5, 1.2], "sensing.position_noise": [0.003]})
    serial = C.run(spec).csv()
    quiet = C.run(small()).rows  # the same runs without the camera: every row must differ (the noise is on)
    assert all(a["rms_error"] != b["rms_error"] for a, b in zip(C.parse_rows(spec, serial), quiet))
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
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


@pytest.mark.slow
def test_the_cli_on_an_existing_scheduler_writes_the_in_process_bytes(tmp_path):
    from distributed import LocalCluster

    f = tmp_path / "c.yaml"
    f.write_text(
        yaml.safe_dump(
            {
                "name": "c",
                "scenario": ONE_ROBOT,
                "vary": {"sample_time": [0.3, 1.1]},
                "seeds": 2,
                "seed": 5,
                "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
                "engine": "fleet",
                "metrics": ["completed", "final_error", "settle_time"],
            }
        )
    )
    assert main(["campaign", str(f), "-o", str(tmp_path / "a"), "--workers", "0"]) == 0
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        assert main(["campaign", str(f), "-o", str(tmp_path / "b"), "--scheduler", cluster.scheduler_address]) == 0
    assert (tmp_path / "a" / "runs.csv").read_bytes() == (tmp_path / "b" / "runs.csv").read_bytes()
    assert "completion rate" in (tmp_path / "b" / "summary.md").read_text()


@pytest.mark.slow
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
    f.write_text(
        yaml.safe_dump(
            {
                "name": "small",
                "scenario": ONE_ROBOT,
                "vary": {"sample_time": [0.2, 0.5, 1.2]},
                "seeds": 3,
                "seed": 7,
                "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
                "engine": "fleet",
                "task_seconds": 0.02,
                "metrics": ["completed", "final_error", "rms_error", "settle_time", "max_abs_omega"],
            }
        )
    )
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
@pytest.mark.slow
def test_sample_time_study_breaks_down_where_the_bound_predicts_and_report_is_fresh():
    spec = C.load_campaign("sample-time")
    res = C.run(spec)
    bound = C.predicted_sample_time_bound(spec)
    seen = C.breakdown(res)
    grid = sorted(float(v) for v in dict(spec.vary)["sample_time"])
    step = max(np.diff(grid))
    # T* is rounded down by the bisection's relative tolerance (the claim is T < T*), hence the 1e-6 slack
    assert seen is not None and abs(seen - bound.t_star) <= step * (1 + 1e-6)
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


# ---------------------------------------------------------------- the output directory, progress
def _small_file(tmp_path):
    f = tmp_path / "small.yaml"
    d = {
        "name": "small",
        "scenario": ONE_ROBOT,
        "vary": {"sample_time": [0.5]},
        "seeds": 2,
        "engine": "fleet",
        "metrics": ["completed", "rms_error", "settle_time"],
    }
    f.write_text(yaml.safe_dump(d))
    return f


def test_a_non_empty_directory_is_refused_unless_overwrite_which_clears_only_the_campaigns_files(tmp_path, capsys):
    f = _small_file(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert "is not empty" in err and "--overwrite" in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]  # nothing written
    (out / "old_distribution.png").write_bytes(b"stale figure of an earlier campaign")
    (out / "runs.csv").write_text("not this campaign's\n")
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0", "--overwrite"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert "notes.txt" in names and "old_distribution.png" not in names and (out / "notes.txt").read_text() == "mine"
    first = (out / "runs.csv").read_text()
    assert first.startswith("run,combination,") and len(first.splitlines()) == 3
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0", "--overwrite"]) == 0
    assert (out / "runs.csv").read_text() == first  # replaced, not appended
    assert main(["campaign", str(f), "-o", str(out), "--overwrite", "--resume"]) == 2  # one or the other
    assert "not allowed with argument" in capsys.readouterr().err
    from toolkit.cli.common import output_dir

    assert output_dir(tmp_path / "new", command="x").path == tmp_path / "new"  # a new directory is fine


def test_progress_is_quiet_without_a_tty_and_v_logs_each_phase(tmp_path, capsys):
    f = _small_file(tmp_path)
    assert main(["campaign", str(f), "-o", str(tmp_path / "a"), "--workers", "0"]) == 0
    assert capsys.readouterr().err == ""  # stderr is not a terminal here: no bar
    assert main(["-v", "campaign", str(f), "-o", str(tmp_path / "b"), "--workers", "0"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert any(ln.startswith("cftc: campaign small: ") and ln.endswith(" s") for ln in err), err
    assert any(ln.startswith("cftc: campaign small: summary and figures: ") for ln in err), err


def test_progress_bar_on_a_terminal_and_not_with_quiet():
    import io

    from toolkit.cli import progress

    class Tty(io.StringIO):
        def isatty(self):
            return True

    for quiet in (False, True):
        progress.configure(quiet=quiet)
        s = Tty()
        with progress.phase("work", total=3, stream=s) as p:
            for _ in range(3):
                p.update()
        assert ("work" in s.getvalue()) is (not quiet)
    progress.configure()
    plain = io.StringIO()
    with progress.phase("work", stream=plain):
        pass
    assert plain.getvalue() == ""


def test_committed_campaign_reports_have_this_codes_columns():
    """Cheap staleness check of every built-in study (the slow test above reruns sample-time in full)."""
    for name in C.builtin_campaigns():
        spec = C.load_campaign(name)
        header = (REPORTS / name / "runs.csv").read_text().splitlines()[0]
        assert header == ",".join(C.columns(spec)), f"reports/campaigns/{name} is stale: regenerate it (see README)"
        assert "verdict" not in header.split(",")


def test_a_fleet_campaign_on_the_batched_kernel_writes_the_numpy_loops_bytes(monkeypatch):
    """Every metric a fleet campaign can ask for, Theorem 1's verdict included, on both backends: the same rows."""
    spec = C.campaign_from_dict(
        {
            "name": "exp2-both-loops",
            "scenario": "paper-exp2",
            "vary": {"sensing.position_noise": [0.0, 0.003], "duration": [20]},
            "seeds": 3,
            "seed": 5,
            "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
            "metrics": list(campaign_spec.METRICS),
        },
        source="exp2-both-loops.yaml",
    )
    out = {}
    for backend in ("numpy", "kernel"):
        monkeypatch.setenv("CFTC_BACKEND", backend)
        out[backend] = C.run(spec)
    assert all(r["outcome"] not in ("", "error") and r["theorem1"] in ("holds", "fails") for r in out["kernel"].rows)
    assert out["kernel"].csv() == out["numpy"].csv()
