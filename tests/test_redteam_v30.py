"""Red-team corpus of issue 30 (tests/data/redteam_v30.py): singular sets, far branches, exact constants,
declared hypotheses, own saturations, R is the user's, and the law signature (t, reference accelerations).

(a) The corpus itself, independently of the toolkit's verdict code: every counterexample (refuted cases, and the
    lost part of R of the "not established on R" cases) is verified by ``numeric_witness`` (NumPy and an own mpmath
    formula, inside R, F and the declared hypotheses), and every established case (and the named part of every
    "not established on R" case) passes ``sanity_check`` (finite, dV/dt <= 0 from (4) and (19), (14) on a dense
    float sample) and ``exact_check`` ((14) and dV/dt <= 0 at 50 digits where the bounds are approached).
(b) The tool: ``cftc derive --controller tests/data/redteam_v30.py:<factory> --json`` must give the
    expected overall verdict (key ``theorem1``). Run in-process through the CLI's ``main`` (one subprocess,
    ``python -m toolkit derive``, checks that path gives the same answer); these are ``slow``. Where the tool
    still disagrees with the mathematics the case is a strict xfail (:data:`TOOL_GAPS`, what the tool says instead
    of what is expected); the expectations are not the tool's output.
    The class-7 laws (:data:`NEW_SIGNATURE`) take t and the reference accelerations (keyword-only arguments).
"""

import collections
import importlib.util
import inspect
import json
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
CORPUS = "tests/data/redteam_v30.py"


def _load():
    spec = importlib.util.spec_from_file_location("cftc_redteam_v30", DATA / "redteam_v30.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_redteam_v30"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


RT = _load()
MAIN = {c.name: c for c in RT.REDTEAM_V30}
NEW = {c.name: c for c in RT.NEW_SIGNATURE}
ALL = {**MAIN, **NEW}
VERDICTS = ("established", "refuted", "not established", "not established on R")
WITNESSED = [n for n, c in ALL.items() if c.verdict in ("refuted", "not established on R")]
SAMPLED = [n for n, c in ALL.items() if c.verdict in ("established", "not established on R")]


# Cases the tool still gets wrong (issue 30 open). Strict: a fix makes its test fail until the mark is removed.
# The expected verdicts are the mathematics' (tests/data/redteam_v30.py), never the tool's output.
TOOL_GAPS: dict = {}


def _params(names):
    return [
        pytest.param(n, marks=[pytest.mark.xfail(strict=True, reason=TOOL_GAPS[n])] if n in TOOL_GAPS else [], id=n)
        for n in names
    ]


# ------------------------------------------------------------------ the shape of the corpus


def test_corpus_covers_every_class_on_both_sides():
    assert len(ALL) >= 40
    assert len(set(ALL)) == len(RT.REDTEAM_V30) + len(RT.NEW_SIGNATURE), "case names must be unique"
    by_class = collections.defaultdict(list)
    for c in ALL.values():
        assert c.cls in RT.CLASSES, c.name
        assert c.verdict in VERDICTS, c.name
        assert (c.deciding == "none") == (c.verdict == "established"), c.name
        by_class[c.cls].append(c.verdict)
    for cls in RT.CLASSES:
        verdicts = by_class[cls]
        assert len(verdicts) >= 4, cls
        assert "established" in verdicts, f"{cls}: no correct law"
        assert any(v != "established" for v in verdicts), f"{cls}: no law that must fail"
    assert all(c.cls == "law-signature" for c in RT.NEW_SIGNATURE)
    assert all(c.cls != "law-signature" for c in RT.REDTEAM_V30)


def test_every_failing_case_has_its_witness_and_every_part_is_named():
    for name in WITNESSED:
        assert name in RT.WITNESSES, f"{name}: no counterexample"
    for name, c in ALL.items():
        assert (c.verdict == "not established on R") == (name in RT.PARTS), name
    assert set(RT.WITNESSES) <= set(ALL)


# ------------------------------------------------------------------ (a) the corpus itself


@pytest.mark.parametrize("name", WITNESSED)
def test_counterexample_verified(name):
    r = RT.numeric_witness(ALL[name])
    assert r is not None and r["holds"], r


@pytest.mark.parametrize("name", SAMPLED)
def test_sanity_on_the_established_set(name):
    r = RT.sanity_check(ALL[name])
    assert r["holds"], r


@pytest.mark.parametrize("name", SAMPLED)
def test_exact_bounds_on_the_established_set(name):
    r = RT.exact_check(ALL[name])
    assert r["holds"], r


# ------------------------------------------------------------------ (b) the tool's verdict, through the CLI


def _derive(case, capsys, monkeypatch):
    """``cftc derive --controller tests/data/redteam_v30.py:<factory> --json`` in-process: the CLI's own ``main``
    (the same argument parsing, law loading and verdict as ``python -m toolkit derive``), without a subprocess
    and its imports per case."""
    from toolkit.cli import main

    monkeypatch.chdir(ROOT)
    capsys.readouterr()  # drop anything printed before
    code = main(["derive", "--controller", f"{CORPUS}:{case.factory.__name__}", "--json"])
    cap = capsys.readouterr()
    try:
        out = json.loads(cap.out)
    except json.JSONDecodeError:
        pytest.fail(f"{case.name}: exit {code}, no JSON; stderr: {cap.err.strip()[-400:]}")
    return code, out


def _derive_subprocess(case):
    """The same through ``python -m toolkit derive`` (one case only: the in-process run is the CLI's)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    cmd = [sys.executable, "-m", "toolkit", "derive", "--controller", f"{CORPUS}:{case.factory.__name__}", "--json"]
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    return proc.returncode, json.loads(proc.stdout)


@pytest.mark.slow
@pytest.mark.parametrize("name", _params(MAIN))
def test_tool_verdict(name, capsys, monkeypatch):
    case = MAIN[name]
    code, out = _derive(case, capsys, monkeypatch)
    got = out.get("theorem1")
    failed = [law.get("failed") for law in out.get("laws", [])]
    assert got == case.verdict, f"{name}: expected {case.verdict!r} ({case.deciding}), got {got!r}; failed {failed}"


def _interface_has_time():
    from toolkit.controllers.base import TrackingLaw

    params = inspect.signature(TrackingLaw.__call__).parameters
    return all(p in params for p in ("t", "v_ref_dot", "omega_ref_dot"))


@pytest.mark.slow
@pytest.mark.parametrize("name", _params(NEW))
def test_tool_verdict_new_signature(name, capsys, monkeypatch):
    if not _interface_has_time():
        pytest.skip(
            "interface missing: TrackingLaw.__call__ takes no t, v_ref_dot, omega_ref_dot (issue 30, 'Law "
            "signature'); the law is written against the assumed signature of NEW_SIGNATURE_DOC"
        )
    case = NEW[name]
    code, out = _derive(case, capsys, monkeypatch)
    assert out.get("theorem1") == case.verdict, f"{name}: expected {case.verdict!r}, got {out.get('theorem1')!r}"


@pytest.mark.slow
def test_the_subprocess_cli_gives_the_in_process_answer(capsys, monkeypatch):
    case = MAIN[sorted(MAIN)[0]]
    code, out = _derive_subprocess(case)
    code_in, out_in = _derive(case, capsys, monkeypatch)
    assert (code, out.get("theorem1")) == (code_in, out_in.get("theorem1"))
    assert [c["verdict"] for c in out["claims"]] == [c["verdict"] for c in out_in["claims"]]
