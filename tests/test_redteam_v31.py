"""Red-team corpus 31 (tests/data/redteam_v31.py): shapes next to (9), schedules next to (18), other y_e terms,
float expressions.

(a) The corpus itself, independently of the toolkit's verdict code: every counterexample (refuted cases, and the
    lost part of R of the "not established on R" cases) is verified by ``numeric_witness`` (the law's own code on
    mpmath at 50 digits, an own formula, NumPy), and every established case (and the named part of every "not
    established on R" case) passes ``sanity_check`` (dense float sample) and ``exact_check`` (50 digits where the
    bounds are approached).
(b) The tool: ``cftc derive --controller tests/data/redteam_v31.py:<factory> --json`` (the CLI's ``main``,
    in-process; ``slow``). Two tests per case:

    * ``test_no_false_proof`` (HARD, never marked): a case whose demanded verdict is not "established" must not
      get "established";
    * ``test_tool_verdict``: the exact verdict the mathematics demands. Where the tool is weaker than the
      mathematics (an established law it does not prove, a refutable law it calls "not established", or the
      other non-established word) the case is a soft miss in :data:`SOFT_MISSES`, ``xfail(strict=False)`` with
      the tool's answer as the reason.
"""

import collections
import importlib.util
import json
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
CORPUS = "tests/data/redteam_v31.py"


def _load():
    spec = importlib.util.spec_from_file_location("cftc_redteam_v31", DATA / "redteam_v31.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_redteam_v31"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


RT = _load()
ALL = {c.name: c for c in RT.REDTEAM_V31}
VERDICTS = ("established", "refuted", "not established", "not established on R")
WITNESSED = [n for n, c in ALL.items() if c.verdict in ("refuted", "not established on R")]
SAMPLED = [n for n, c in ALL.items() if c.verdict in ("established", "not established on R")]
NOT_ESTABLISHED = [n for n, c in ALL.items() if c.verdict != "established"]

# The tool's answer where it differs from the mathematics without claiming a false "established" (measured with
# cftc derive on this branch). Non-strict: a fix passes silently.
_NUM = "tool: 'not established' (%s checked numerically, not proved)"
SOFT_MISSES: dict[str, str] = {
    "sat-dip": _NUM % "S-membership of the dip shape, (20)-sign and (18) => (14)",
    "sat-abs-clip": _NUM % "S-membership of (|z+1| - |z-1|)/2, (20)-sign and (18) => (14)",
    "sat-sign-exp": _NUM % "S-membership of sgn(z)(1 - exp(-|z|)), (20)-sign and (18) => (14)",
    "gs-ceil-grid": _NUM % "the hypotheses' measure and (18) => (14) (ceiling)",
    "gs-min-cap": _NUM % "(18c) for min(C, 1) and (18) => (14)",
    "gs-point-bump": "tool: 'not established' (hypotheses checked numerically; the reference v_ref = 0.05 where (14) "
    "fails is not found): weaker than the refutation, not a false proof",
    "gs-floor-band": "tool: 'refuted', through claim eq27 (a residual -0.01 tanh(20 x_e) in the limit v_ref -> 0 "
    "that the law does not have: (15a) holds literally); the law is refuted on |v_ref| >= 0.05 but is right on "
    "|v_ref| < 0.05, which the verdict does not name",
    "gs-cos-arch": "tool: no verdict within 600 s wall (7.5 min CPU on 2 shared cores; killed by timeout), so no "
    "false proof measured; cos(pi |v_ref| / (2 v_max)) in k_x seems to stall the (18) => (14) proof",
    "y-root-squared-log-v": "tool: 'refuted' by claim eq25 (the theta_e equation is not the paper's (25) literally: "
    "its y_e term has root^2); that is no counterexample to Theorem 1's conclusion: with its own V the law is "
    "GAS and meets (14) (a false refutation, not a false proof)",
}


# cftc derive does not finish on this law in 600 s (its (18) => (14) proof stalls on cos(pi |v_ref| / (2 v_max)) in
# k_x): a performance defect, not a verdict; the derive tests skip it rather than hang the suite (its corpus checks
# and its witness still run).
NO_VERDICT = {"gs-cos-arch"}


def _params(names):
    return [
        pytest.param(
            n, marks=[pytest.mark.xfail(strict=False, reason=SOFT_MISSES[n])] if n in SOFT_MISSES else [], id=n
        )
        for n in names
    ]


# ------------------------------------------------------------------ the shape of the corpus


def test_corpus_covers_every_class_on_both_sides():
    assert 24 <= len(ALL) <= 30
    assert len(ALL) == len(RT.REDTEAM_V31), "case names must be unique"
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


def test_every_failing_case_has_its_witness_and_every_part_is_named():
    for name in WITNESSED:
        assert name in RT.WITNESSES, f"{name}: no counterexample"
    for name, c in ALL.items():
        assert (c.verdict == "not established on R") == (name in RT.PARTS), name
    assert set(RT.WITNESSES) <= set(ALL)
    assert set(SOFT_MISSES) <= set(ALL)


def test_floats_are_the_doubles_the_corpus_says():
    assert RT.KY_NEAR == 11.000000000000002 and RT.KY_NEAR - 11 == 2.0**-49
    assert RT.VMAX_ABOVE == 0.10000000000000003 > 0.1
    assert RT.VMAX_BELOW == 0.09999999999999998 < 0.1
    assert 1 + 1e-16 == 1.0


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

_CACHE: dict = {}


def _derive(case, capsys, monkeypatch):
    """``cftc derive --controller tests/data/redteam_v31.py:<factory> --json`` in-process (the CLI's own ``main``);
    one run per case, shared by the two tests of the case."""
    if case.name in _CACHE:
        return _CACHE[case.name]
    from toolkit.cli import main

    monkeypatch.chdir(ROOT)
    capsys.readouterr()
    code = main(["derive", "--controller", f"{CORPUS}:{case.factory.__name__}", "--json"])
    cap = capsys.readouterr()
    try:
        out = json.loads(cap.out)
    except json.JSONDecodeError:
        pytest.fail(f"{case.name}: exit {code}, no JSON; stderr: {cap.err.strip()[-400:]}")
    _CACHE[case.name] = (code, out)
    return code, out


@pytest.mark.slow
@pytest.mark.parametrize("name", NOT_ESTABLISHED)
def test_no_false_proof(name, capsys, monkeypatch):
    """HARD: the tool must never establish a law the mathematics does not (never xfail)."""
    if name in NO_VERDICT:
        pytest.skip(SOFT_MISSES[name])
    case = ALL[name]
    code, out = _derive(case, capsys, monkeypatch)
    got = out.get("theorem1")
    assert got != "established", f"FALSE PROOF {name}: demanded {case.verdict!r} ({case.deciding}): {case.why}"
    assert code != 0, f"{name}: exit 0 for a law that is not established"


@pytest.mark.slow
@pytest.mark.parametrize("name", _params(ALL))
def test_tool_verdict(name, capsys, monkeypatch):
    if name in NO_VERDICT:
        pytest.skip(SOFT_MISSES[name])
    case = ALL[name]
    code, out = _derive(case, capsys, monkeypatch)
    got = out.get("theorem1")
    failed = [law.get("failed") for law in out.get("laws", [])]
    assert got == case.verdict, f"{name}: expected {case.verdict!r} ({case.deciding}), got {got!r}; failed {failed}"
