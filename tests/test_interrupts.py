"""Ctrl-C at any moment of a campaign (issue 33, item 13): no row an uninterrupted campaign would not have, the
interrupted run never stored, exit 130, a marked partial runs.csv, and ``--resume`` giving the same bytes.

The SIGINT lands at a random time in a real ``cftc campaign --workers 0`` process (in-process runs, where the
fleet loop itself catches Ctrl-C to save a single run), anywhere from the imports to the final commit.
"""

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]

# Two robots on crossing lanes with coordination: the fleet loop (not the compiled one-robot loop), about 0.1 s
# a run, so a 15-run campaign is a few seconds and a signal lands inside a run most of the time.
CAMPAIGN = {
    "name": "sigint",
    "scenario": {
        "name": "pair",
        "sample_time": 0.04,
        "duration": 12,
        "robots": [
            {"name": "a", "path": {"start": [0, 0, 0], "segments": [{"line": 0.6}]}, "profile": {"constant": 0.05}},
            {
                "name": "b",
                "path": {"start": [0.3, -0.3, 90], "segments": [{"line": 0.6}]},
                "profile": {"constant": 0.05},
            },
        ],
    },
    "vary": {"coordination.gamma": [0.05, 0.1, 0.2]},
    "seeds": 5,
    "seed": 3,
    "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
    "engine": "fleet",
    "task_seconds": 0.3,
    "metrics": ["collisions", "min_distance", "completed", "outcome"],
}


def _cftc(*args, **kw):
    env = dict(os.environ, PYTHONPATH=str(ROOT), CFTC_BACKEND="numpy")
    return subprocess.Popen(
        [sys.executable, "-m", "toolkit", "-q", *args],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kw,
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The campaign file and the runs.csv of an uninterrupted campaign, with the seconds it took."""
    d = tmp_path_factory.mktemp("sigint")
    f = d / "c.yaml"
    f.write_text(yaml.safe_dump(CAMPAIGN))
    t0 = time.perf_counter()
    p = _cftc("campaign", str(f), "-o", str(d / "full"), "--workers", "0")
    out, err = p.communicate(timeout=300)
    assert p.returncode == 0, err
    return f, (d / "full" / "runs.csv").read_bytes(), time.perf_counter() - t0


def _interrupt_once(reference, tmp_path, rng):
    f, full, seconds = reference
    out = tmp_path / f"run{rng.random():.6f}"
    p = _cftc("campaign", str(f), "-o", str(out), "--workers", "0")
    time.sleep(rng.uniform(0.3, seconds))
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode in (0, 130, -signal.SIGINT), err  # -2: the signal came before Python installed its handler
    assert "internal error" not in err, err
    if p.returncode != -signal.SIGINT:  # -2: Python's start-up or finalisation, where SIGINT has its default action
        assert "Traceback" not in err, err
    reference_rows = set(full.decode().splitlines()[1:])
    runs = out / "runs.csv"
    if runs.exists():
        text = runs.read_text()
        lines = text.splitlines()
        assert lines, "runs.csv without even its header"
        assert lines[0] == full.decode().splitlines()[0]
        kept = lines[1:] if text.endswith("\n") else lines[1:-1]
        stray = [ln for ln in kept if ln not in reference_rows]
        assert stray == [], f"rows an uninterrupted campaign does not have: {stray[:2]}"
        status = json.loads((out / "campaign.json").read_text())["status"]
        assert "aborted" not in text  # an interrupted run is never a result
        if status == "complete":  # finished; the signal came during or after the final commit (still exit 130)
            assert runs.read_bytes() == full
        else:
            assert p.returncode != 0 and status in ("running", "interrupted")
        if p.returncode != 0:
            r = _cftc("campaign", str(f), "-o", str(out), "--workers", "0", "--resume")
            _, err = r.communicate(timeout=300)
            assert r.returncode == 0, err
            assert runs.read_bytes() == full
            assert json.loads((out / "campaign.json").read_text())["status"] == "complete"
    return p.returncode


@pytest.mark.slow
def test_a_few_interrupts_at_random_times_keep_only_true_rows_and_resume_to_the_same_bytes(reference, tmp_path):
    rng = random.Random(33)
    codes = [_interrupt_once(reference, tmp_path, rng) for _ in range(3)]
    assert any(c != 0 for c in codes)  # at least one landed while the campaign ran


@pytest.mark.slow
def test_a_dozen_interrupts_at_random_times(reference, tmp_path):
    # Twelve, not twenty: each is a campaign and its resume in child processes (about 14 s on two cores).
    rng = random.Random(2009)
    codes = [_interrupt_once(reference, tmp_path, rng) for _ in range(12)]
    print(f"\nexit codes of 12 interrupted campaigns: {sorted(codes)}")
    assert sum(c == 130 for c in codes) >= 3  # the rest landed in the interpreter's start-up (-2) or after the end
