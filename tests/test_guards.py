"""Guards and caps pinned in-process: the run budget, the overlap at t = 0, the campaign seed on resume,
relative controller paths of the pytest plugin, and subprocesses that run the tree under test."""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import yaml

TREE = pathlib.Path(__file__).resolve().parents[1]


from toolkit.cli import guard as g
from toolkit.cli.app import main
from toolkit.errors import ParameterError


# ---------------------------------------------------------------- the run budget
def test_the_estimate_is_the_closed_form():
    n, duration, T = 5, 60.0, 0.04
    K = duration / T + 1
    est = g.estimate_run(n, duration, T)
    assert est.samples == K and est.robots == n
    assert est.bytes == K * (n * (9 * 8 + 6 * 8 + 2 * 150) + n * (n - 1) / 2 * (8 + 2 * 12))
    assert est.seconds == K * n / 1.0e5
    no_pairs = g.estimate_run(40, duration, T)  # above 32 robots the pair series are not recorded
    assert no_pairs.bytes == K * 40 * (9 * 8 + 6 * 8 + 2 * 150)


def test_the_time_budget_refuses_only_above_the_limit():
    limit = g.TIME_LIMIT_S
    assert limit == 6 * 3600.0
    at = g.RunEstimate("the run", 1.0, 1, 1.0, limit)
    g.check_budget(at, "--duration", limit_bytes=10)  # exactly at the limit: accepted
    over = g.RunEstimate("the run", 1.0, 1, 1.0, limit * (1 + 1e-12))
    with pytest.raises(ParameterError, match=r"^--duration: the run needs about .* longer than the limit of 6 h$"):
        g.check_budget(over, "--duration", limit_bytes=10)
    with pytest.raises(ParameterError, match="longer than the limit of 10 s"):
        g.check_budget(g.RunEstimate("x", 1.0, 1, 1.0, 10.5), "--grid", limit_bytes=10, limit_s=10.0)


def test_the_memory_budget_refuses_above_the_limit_and_a_non_finite_estimate():
    g.check_budget(g.RunEstimate("x", 1.0, 1, 2.0**20, 1.0), "--grid", limit_bytes=2**20)
    for b in (2.0**20 + 1, float("inf"), float("nan")):
        with pytest.raises(ParameterError, match=r"^--grid: .* more than the memory limit of 1 MiB"):
            g.check_budget(g.RunEstimate("x", 1.0, 1, b, 1.0), "--grid", limit_bytes=2**20)


def test_check_refuses_a_run_over_the_time_budget_before_any_work(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("CFTC_MEMORY_LIMIT_GIB", "1e9")  # memory never binds: only the time limit can refuse
    # 2 robots for 1.1e4 s at 100 kHz: 1.1e9 samples x 2 / 1e5 per s = 2.2e4 s > 6 h.
    f = tmp_path / "long.yaml"
    f.write_text(
        yaml.safe_dump(
            {
                "duration": 1.1e4,
                "sample_time": 1e-5,
                "robots": [
                    {
                        "name": n,
                        "path": {"start": [0, y, 0], "segments": [{"line": 0.5}]},
                        "profile": {"constant": 0.05},
                    }
                    for n, y in (("a", 0.0), ("b", 0.5))
                ],
            }
        )
    )
    assert main(["check", str(f)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "duration/sample_time:" in err[0] and "longer than the limit of 6 h" in err[0]


# ---------------------------------------------------------------- robots that overlap at t = 0
def test_the_initial_overlap_threshold_is_the_diameter():
    D = 0.07
    x = np.array([0.0, D, 0.0, 10.0])
    y = np.array([0.0, 0.0, D - 1e-12, 10.0])
    hits = g.initial_overlaps(("a", "b", "c", "d"), x, y, D)
    # a-b exactly D apart: touching is not overlapping; a-c a hair inside; b-c at D sqrt(2) apart.
    assert hits == [("a", "c", pytest.approx(D - 1e-12, abs=1e-15))]
    assert g.initial_overlaps(("a",), [0.0], [0.0], D) == []
    assert g.initial_overlaps(("a", "b"), [0.0, 0.0], [0.0, 0.0], D) == [("a", "b", 0.0)]


def test_check_fails_on_robots_closer_than_d_at_t_0_and_passes_at_d(tmp_path, capsys):
    def scenario(gap):
        return {
            "duration": 20,
            "robot": {"diameter": 0.07, "v_max": 0.1, "omega_max": 2.0},
            "robots": [
                {"name": "a", "path": {"start": [0, 0, 0], "segments": [{"line": 0.5}]}, "profile": {"constant": 0.05}},
                {
                    "name": "b",
                    "path": {"start": [0, gap, 0], "segments": [{"line": 0.5}]},
                    "profile": {"constant": 0.05},
                },
            ],
        }

    f = tmp_path / "close.yaml"
    f.write_text(yaml.safe_dump(scenario(0.069)))
    assert main(["check", str(f), "--json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["overlaps"] == [{"robots": ["a", "b"], "distance": pytest.approx(0.069)}]
    f.write_text(yaml.safe_dump(scenario(0.0701)))
    main(["check", str(f), "--json"])
    assert "overlaps" not in json.loads(capsys.readouterr().out)


# ---------------------------------------------------------------- the campaign seed on --resume
ONE_ROBOT = {
    "name": "one",
    "sample_time": 0.04,
    "duration": 20,
    "coordination": {"enabled": False},
    "robots": [
        {
            "name": "1",
            "path": {"start": [0, 0, 0], "segments": [{"line": 0.5}]},
            "profile": {"constant": 0.05, "a_max": 0.05},
            "offset": [0.0, 0.02, 5.0],
        }
    ],
}


def test_resume_refuses_a_campaign_that_differs_only_in_its_seed(tmp_path, capsys):
    spec = {
        "name": "seeded",
        "scenario": ONE_ROBOT,
        "vary": {"sample_time": [0.5]},
        "seeds": 2,
        "seed": 7,
        "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
        "engine": "fleet",
        "metrics": ["completed", "final_error"],
    }
    f, out = tmp_path / "c.yaml", tmp_path / "out"
    f.write_text(yaml.safe_dump(spec))
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0"]) == 0
    before = (out / "runs.csv").read_text()
    f.write_text(yaml.safe_dump({**spec, "seed": 8}))  # other perturbations: the rows would not be this campaign's
    capsys.readouterr()
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0", "--resume"]) == 2
    assert "is from another campaign" in capsys.readouterr().err
    assert (out / "runs.csv").read_text() == before
    f.write_text(yaml.safe_dump(spec))  # the same campaign again resumes (nothing left to run)
    assert main(["campaign", str(f), "-o", str(out), "--workers", "0", "--resume"]) == 0


# ---------------------------------------------------------------- subprocesses run this tree
def test_a_subprocess_with_tree_env_imports_the_tree_under_test(tree_env):
    r = subprocess.run(
        [sys.executable, "-c", "import toolkit; print(toolkit.__file__)"],
        capture_output=True,
        text=True,
        env=tree_env,
        timeout=60,
        cwd="/",
    )
    assert r.returncode == 0 and r.stdout.strip() == str(TREE / "toolkit" / "__init__.py")


def test_the_plugin_finds_a_relative_controller_next_to_its_pyproject_from_another_cwd(tmp_path, tree_env):
    proj, elsewhere = tmp_path / "proj", tmp_path / "elsewhere"
    (proj / "laws").mkdir(parents=True)
    elsewhere.mkdir()
    (proj / "laws" / "mine.py").write_text(
        "from toolkit.controllers import Kostic2009\n\ndef paper():\n    return Kostic2009.paper_experiment()\n"
    )
    (proj / "pyproject.toml").write_text('[tool.cftc]\ncontrollers = ["laws/mine.py:paper"]\n')
    # Also a decoy next to the cwd with the same relative name: the plugin must not pick it up.
    (elsewhere / "laws").mkdir()
    (elsewhere / "laws" / "mine.py").write_text("raise SystemExit('the cwd copy was imported')\n")
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "--collect-only",
            "-q",
            "-p",
            "no:cacheprovider",
            str(proj / "pyproject.toml"),
        ],
        cwd=elsewhere,
        capture_output=True,
        text=True,
        env=tree_env,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "pyproject.toml::theorem1::paper::eq20" in r.stdout and "load" not in r.stdout
