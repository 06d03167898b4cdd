"""The pytest plugin end to end: a temporary project with a sound and a faulty design, run by pytest."""

import subprocess
import sys
import textwrap
import time
import xml.etree.ElementTree as ET

import pytest
from conftest import tree_environment

SOUND = """\
name: sound
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
duration: 40
robots:
  - name: "1"
    path: {start: [0, 0, 0], segments: [{line: 1.0}, {arc: {radius: 0.3, angle: 90}}]}
    profile: {constant: 0.05, a_max: 5e-2}
  - name: "2"
    path: {start: [0, 1, 0], segments: [{line: 1.0}]}
    profile: {constant: 0.04}
"""
# Robot 3 starts 4 cm from robot 1: the discs (D = 7 cm) overlap at t = 0; every reference is admissible.
FAULTY = (
    SOUND.replace("name: sound", "name: faulty")
    + """\
  - name: "3"
    path: {start: [0.04, 0, 90], segments: [{line: 0.5}]}
    profile: {constant: 0.03}
"""
)
CONTROLLER = """\
from toolkit.controllers import Kostic2009

def paper():
    return Kostic2009.paper_experiment()


def rational():
    from dataclasses import replace

    return replace(Kostic2009.paper_experiment(), saturation_x="rational", saturation_theta="rational")
"""


def _project(tmp_path):
    (tmp_path / "designs").mkdir()
    (tmp_path / "designs" / "sound.cftc.yaml").write_text(SOUND)
    (tmp_path / "designs" / "faulty.cftc.yaml").write_text(FAULTY)
    (tmp_path / "laws.py").write_text(CONTROLLER)
    (tmp_path / "pyproject.toml").write_text(
        textwrap.dedent("""\
        [tool.cftc]
        controllers = ["laws.py:paper", "laws.py:rational"]
        """)
    )
    return tmp_path


def _junit_cases(junit):
    root = ET.parse(junit).getroot()
    suite = root if root.tag == "testsuite" else root.find("testsuite")
    return suite, suite.findall("testcase")


@pytest.mark.slow
def test_a_faulty_design_fails_one_item_and_the_junit_file_says_so(tmp_path):
    proj = _project(tmp_path)
    junit = tmp_path / "report.xml"
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rfs", f"--junitxml={junit}"],
        cwd=proj,
        capture_output=True,
        text=True,
        env=tree_environment(),  # the tree under test, not the installed package
        timeout=300,
    )
    assert r.returncode == 1, r.stdout + r.stderr
    failed = [ln for ln in r.stdout.splitlines() if ln.startswith("FAILED")]
    assert len(failed) == 1, r.stdout
    assert "faulty.cftc.yaml::hazards::initial-overlap" in failed[0]
    assert "Traceback" not in r.stdout and "sympy" not in r.stdout.lower()
    assert "robots 1-3 overlap at t = 0" in r.stdout
    suite, cases = _junit_cases(junit)
    assert int(suite.get("failures")) == 1 and int(suite.get("errors")) == 0
    full = [f"{c.get('classname')}.{c.get('name')}" for c in cases]
    # Unique ids: the model's claims once for the project, not once per controller.
    assert len(full) == len(set(full)), sorted(x for x in full if full.count(x) > 1)
    assert sum(x.endswith(".theorem1.model.eq4") for x in full) == 1
    bad = [c for c in cases if c.find("failure") is not None]
    assert (
        len(bad) == 1
        and f"{bad[0].get('classname')}.{bad[0].get('name')}" == "designs.faulty.cftc.yaml.hazards.initial-overlap"
    )
    text = bad[0].find("failure").get("message", "") + bad[0].find("failure").text
    assert "robots 1-3 overlap at t = 0" in text
    assert text.count("no two robots closer than D") <= 2  # the title once (message attribute and body)
    assert {
        "designs.sound.cftc.yaml.theorem1.robot-1.eq18b",
        "designs.faulty.cftc.yaml.theorem1.robot-2.eq18c",
        "pyproject.toml.theorem1.paper.eq20",
        "pyproject.toml.theorem1.rational.eq20",
        "pyproject.toml.theorem1.paper.verdict",
        "pyproject.toml.theorem1.rational.verdict",
    } <= set(full), sorted(full)
    # What does not apply is skipped with its reason, never passed: the faulty fleet's safety analysis
    # (the robots overlap at t = 0) and the custom-shape claim of laws that use only tanh / rational.
    skipped = {
        f"{c.get('classname')}.{c.get('name')}": c.find("skipped") for c in cases if c.find("skipped") is not None
    }
    assert set(skipped) == {
        "designs.faulty.cftc.yaml.hazards.predicted",
        "designs.faulty.cftc.yaml.safety.verdict",
        "pyproject.toml.theorem1.paper.shapes",
        "pyproject.toml.theorem1.rational.shapes",
        # laws of the form (15): the form-free (14) and zero-set claims are decided by eq18-14 and eq22-24
        "pyproject.toml.theorem1.paper.eq14",
        "pyproject.toml.theorem1.paper.zero-set",
        "pyproject.toml.theorem1.rational.eq14",
        "pyproject.toml.theorem1.rational.zero-set",
    }, sorted(skipped)
    assert "overlap at t = 0" in skipped["designs.faulty.cftc.yaml.safety.verdict"].get("message")
    assert "only the built-in shapes" in skipped["pyproject.toml.theorem1.paper.shapes"].get("message")
    assert len(cases) == 13 + 18 + 7 + 2 * 14  # per controller: 12 claims, the shapes, the overall verdict


def _collect(cwd, *args):
    t0 = time.perf_counter()
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        env=tree_environment(),  # the tree under test, not the installed package
        timeout=120,
    )
    return r, time.perf_counter() - t0


def test_item_ids_are_readable_and_collection_needs_no_conftest(tmp_path):
    proj = _project(tmp_path)
    r, _ = _collect(proj, "designs/faulty.cftc.yaml")
    assert r.returncode == 0, r.stdout + r.stderr
    ids = [ln for ln in r.stdout.splitlines() if "::" in ln]
    assert "designs/faulty.cftc.yaml::theorem1::robot-3::eq18b" in ids
    assert "designs/faulty.cftc.yaml::hazards::initial-overlap" in ids
    assert len(ids) == 3 * 5 + 3  # five hypotheses per robot, the overlap, the dry run's hazards, the verdict


@pytest.mark.slow
def test_collection_is_cheap_and_computes_nothing(tmp_path):
    """``--collect-only`` reads names only: no claim, no dry run (it took 28 s when it computed the reports)."""
    proj = _project(tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()
    _, base = _collect(empty)  # pytest's and its plugins' own start-up on this machine, now
    r, took = _collect(proj)
    ids = [ln for ln in r.stdout.splitlines() if "::" in ln]
    assert r.returncode == 0 and len(ids) == len(set(ids)) == 13 + 18 + 7 + 2 * 14, r.stdout
    # <= 2 s on an idle machine; on a loaded one, what collecting the example adds to pytest's start-up.
    assert took <= max(2.0, base + 1.0), (took, base)


@pytest.mark.slow
def test_a_broken_design_file_is_one_failing_item_naming_the_field(tmp_path):
    (tmp_path / "bad.cftc.yaml").write_text(SOUND.replace("duration: 40", "duration: -1"))
    (tmp_path / "unreadable.cftc.yaml").write_text("robots: [1, 2")
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rfs"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=tree_environment(),  # the tree under test, not the installed package
        timeout=120,
    )
    assert r.returncode == 1
    assert "duration: must be > 0, got -1" in r.stdout and "Traceback" not in r.stdout
    failed = [ln for ln in r.stdout.splitlines() if ln.startswith("FAILED")]
    assert len(failed) == 2, r.stdout  # one per file; the bad file's other items are skipped, naming the first
    assert any("unreadable.cftc.yaml::load" in ln for ln in failed)
    assert "bad.cftc.yaml does not load (reported by bad.cftc.yaml::" in r.stdout
    assert "2 failed, 12 skipped" in r.stdout


@pytest.mark.slow
def test_the_collected_ids_are_the_ids_the_checks_produce():
    """The ids are written down for cheap collection; they must be what the derivations and checks give."""
    import derivations
    from toolkit.controllers import Kostic2009
    from toolkit.testing.assertions import (
        MODEL_CHECK_IDS,
        controller_check_ids,
        scenario_check_ids,
        scenario_checks,
        theorem1_checks,
    )

    assert [c.id for c in derivations.run_claims([], model=True)] == list(MODEL_CHECK_IDS)
    rep = theorem1_checks(Kostic2009.paper_experiment(), "paper-32")
    assert [c.id for c in rep.checks] == [f"theorem1::model::{c}" for c in MODEL_CHECK_IDS] + controller_check_ids(
        "paper-32"
    )
    sc = scenario_checks("paper-exp2")
    assert [c.id for c in sc.checks] == scenario_check_ids(["1", "2", "3", "4"])


@pytest.mark.slow
def test_the_safety_item_passes_on_no_proof_unless_certified_is_required(tmp_path):
    # "sound" has no coordination: its verdict is "no hazard predicted (not a proof)"; the item passes, labelled so,
    # and fails with --cftc-require certified (and with the ini option), naming the verdict.
    (tmp_path / "sound.cftc.yaml").write_text(SOUND)

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rf", "-k", "verdict", *args],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            env=tree_environment(),
            timeout=300,
        )

    r = run()
    assert r.returncode == 0 and "1 passed" in r.stdout, r.stdout + r.stderr
    r = run("--cftc-require", "certified")
    assert r.returncode == 1 and "no hazard predicted (not a proof), not certified" in r.stdout, r.stdout
    (tmp_path / "pytest.ini").write_text("[pytest]\ncftc_require = certified\n")
    r = run()
    assert r.returncode == 1 and "not certified" in r.stdout, r.stdout
