"""Red-team suite of planned coordination and ``cftc check`` (tests/data/redteam_planned/).

Every scenario of ``expected.yaml`` is run in-process through the CLI entry point (``cftc check --json``,
``cftc simulate --json`` and, where prescribed, ``--force``) and compared with what the contract of
README.md in that folder demands: the verdict, the hazards (kind and at least the robots named), the
sample-time bound, the voided guarantees, and the run's exit code, collisions, status and deadlocked
robots. Every robot a planned run reports deadlocked must be named by a deadlock hazard of ``check``.
"""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import pytest
import yaml

from toolkit.cli.app import main

DATA = Path(__file__).parent / "data" / "redteam_planned"
EXPECTED = yaml.safe_load((DATA / "expected.yaml").read_text())["scenarios"]
ORDER = {"certified": 2, "holds": 1, "fails": 0}
# The corpus was written when ``certified`` meant the continuous-time certificate of (20) and ``holds`` meant "no
# hazard predicted". The check now says ``unproven`` for the latter and reserves ``certified`` for the robust
# certificate of the sampled-data loop, and reports the continuous-time one as ``continuous_time_certified``: the
# corpus's words are read in their original meaning: ``certified`` is the continuous-time certificate with no
# hypothesis voided by a declared fault or model (a blind robot voids the exact pose).


def _corpus_word(doc) -> str:
    v = doc["safety"]
    if v == "unproven":
        return "certified" if doc.get("continuous_time_certified") and not doc.get("voided_hypotheses") else "holds"
    return v


# The quick subset: one case of every clause of the contract, each a few seconds.
QUICK = {  # one case per clause of the contract in the quick subset; the rest run in the full suite
    "01_headon_one_lane_blocked.yaml",
    "20_blind_robot.yaml",
    "24_incomplete_waiting.yaml",
    "25_sample_time_1s.yaml",
}


def _cli(*argv):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(list(argv))
    return code, json.loads(buf.getvalue())


def _hazard_robots(doc, kind):
    return [set(h["robots"]) for h in doc["hazards"] if h["kind"] == kind and h.get("blocking", True)]


def check_case(entry, tmp: Path) -> list:
    """Every mismatch between ``cftc`` on the entry's file and ``expected.yaml`` (empty: all as required)."""
    f = str(DATA / entry["file"])
    bad = []
    code, doc = _cli("check", f, "--json")
    exp = entry.get("check", {})
    v = _corpus_word(doc)
    if "verdict" in exp and v != exp["verdict"]:
        bad.append(f"check verdict {v} (want {exp['verdict']})")
    if "verdict_in" in exp and v not in exp["verdict_in"]:
        bad.append(f"check verdict {v} (want one of {exp['verdict_in']})")
    if "verdict_at_most" in exp and ORDER[v] > ORDER[exp["verdict_at_most"]]:
        bad.append(f"check verdict {v} (want at most {exp['verdict_at_most']})")
    if code != (1 if v == "fails" else 0):
        bad.append(f"check exit {code} with verdict {v}")
    for h in exp.get("hazards", []):
        if not any(set(h["robots"]) <= got for got in _hazard_robots(doc, h["kind"])):
            # A hazard naming the robots may be split over several lines (one per robot).
            named = set().union(*_hazard_robots(doc, h["kind"])) if _hazard_robots(doc, h["kind"]) else set()
            if not set(h["robots"]) <= named:
                bad.append(f"no {h['kind']} hazard for {h['robots']}")
    for kind in exp.get("hazards_absent", []):
        if _hazard_robots(doc, kind):
            bad.append(f"spurious {kind} hazard {_hazard_robots(doc, kind)}")
    st = exp.get("sample_time", {})
    t_star = doc["sample_time"]["t_star"]
    if "t_star_gt" in st and not t_star > st["t_star_gt"]:
        bad.append(f"T* = {t_star} (want > {st['t_star_gt']})")
    if "t_star_le" in st and not t_star <= st["t_star_le"]:
        bad.append(f"T* = {t_star} (want <= {st['t_star_le']})")
    if "faults_void" in exp:
        void = {c["robot"] for c in doc.get("faults_void", []) if c["kind"] == "theorem 1 void"}
        if "all" not in void and not set(exp["faults_void"]) <= void:
            bad.append(f"voided guarantees {sorted(void)} (want {exp['faults_void']})")
    predicted_dl = set().union(set(), *_hazard_robots(doc, "deadlock"))
    for key, extra in (("simulate", ()), ("simulate_force", ("--force",))):
        want = entry.get(key)
        if not isinstance(want, dict):
            continue
        out = tmp / f"{Path(f).stem}_{key}"
        code, sim = _cli("simulate", f, "-o", str(out), "--json", *extra)
        if "exit_code" in want and code != want["exit_code"]:
            bad.append(f"{key} exit {code} (want {want['exit_code']})")
        if "exit_code_in" in want and code not in want["exit_code_in"]:
            bad.append(f"{key} exit {code} (want one of {want['exit_code_in']})")
        refused = sim.get("outcome") == "refused"
        if want.get("ran") is False and not refused:
            bad.append(f"{key} ran (want refused before running)")
        if "verdict" in want and want["verdict"] == "refused" and not refused:
            bad.append(f"{key} verdict {sim.get('verdict')} (want refused)")
        if refused:
            if "status" in want or ("status_in" in want and "refused" not in want["status_in"]):
                bad.append(f"{key} refused (want a run)")
            continue
        n_coll = len(sim.get("collisions") or [])
        if n_coll != want.get("collisions", 0):
            bad.append(f"{key} {n_coll} collision(s) (want {want.get('collisions', 0)})")
        status = sim.get("status")
        if "status" in want and status != want["status"]:
            bad.append(f"{key} status {status} (want {want['status']})")
        if "status_in" in want and status not in want["status_in"]:
            bad.append(f"{key} status {status} (want one of {want['status_in']})")
        done = sim["metrics"]["completed"]
        stuck = set(sim["metrics"]["deadlocked"])
        dl = want.get("deadlock_robots", want.get("deadlock_robots_if_run"))
        if dl is not None and status == "deadlock" and stuck != set(dl):
            bad.append(f"{key} deadlocked robots {sorted(stuck)} (want {dl})")
        for r in want.get("completed_robots", []):
            if not done.get(r):
                bad.append(f"{key} robot {r} did not complete")
        if entry["mode"] == "planned" and status == "deadlock" and not stuck <= predicted_dl:
            bad.append(f"{key} deadlock of {sorted(stuck - predicted_dl)} not predicted by check")
    return bad


def _param(entry):
    marks = () if entry["file"] in QUICK else (pytest.mark.slow,)
    return pytest.param(entry, id=entry["file"].removesuffix(".yaml"), marks=marks)


@pytest.mark.parametrize("entry", [_param(e) for e in EXPECTED])
def test_redteam_case(entry, tmp_path):
    assert check_case(entry, tmp_path) == []


def test_every_file_has_an_expectation():
    files = {p.name for p in DATA.glob("*.yaml")} - {"expected.yaml"}
    assert files == {e["file"] for e in EXPECTED}


if __name__ == "__main__":  # a table of the mismatches: python tests/test_redteam_planned.py [FILE ...]
    import sys
    import tempfile
    import time

    with tempfile.TemporaryDirectory() as d:
        for e in EXPECTED:
            if len(sys.argv) > 1 and not any(a in e["file"] for a in sys.argv[1:]):
                continue
            t0 = time.perf_counter()
            res = check_case(e, Path(d))
            print(f"{e['file']:<36} {time.perf_counter() - t0:6.1f} s  {'; '.join(res) or 'ok'}", flush=True)
