"""The pytest plugin end to end: a temporary project with a sound and a faulty design, run by pytest."""

import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET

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
"""


def _project(tmp_path):
    (tmp_path / "designs").mkdir()
    (tmp_path / "designs" / "sound.cftc.yaml").write_text(SOUND)
    (tmp_path / "designs" / "faulty.cftc.yaml").write_text(FAULTY)
    (tmp_path / "laws.py").write_text(CONTROLLER)
    (tmp_path / "pyproject.toml").write_text(
        textwrap.dedent("""\
        [tool.cftc]
        controllers = ["laws.py:paper"]
        """)
    )
    return tmp_path


def test_a_faulty_design_fails_one_item_and_the_junit_file_says_so(tmp_path, tree_env):
    proj = _project(tmp_path)
    junit = tmp_path / "report.xml"
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rf", f"--junitxml={junit}"],
        cwd=proj,
        capture_output=True,
        text=True,
        env=tree_env,
        timeout=300,
    )
    assert r.returncode == 1, r.stdout + r.stderr
    failed = [ln for ln in r.stdout.splitlines() if ln.startswith("FAILED")]
    assert len(failed) == 1, r.stdout
    assert "faulty.cftc.yaml::hazards::initial-overlap" in failed[0]
    assert "Traceback" not in r.stdout and "sympy" not in r.stdout.lower()
    assert "robots 1-3 overlap at t = 0" in r.stdout
    # every claim of the sound controller and every hypothesis of both scenarios was an item, and passed
    assert "pyproject.toml::theorem1::paper::eq20" in r.stdout or " passed" in r.stdout
    root = ET.parse(junit).getroot()
    suite = root if root.tag == "testsuite" else root.find("testsuite")
    assert int(suite.get("failures")) == 1 and int(suite.get("errors")) == 0
    cases = suite.findall("testcase")
    bad = [c for c in cases if c.find("failure") is not None]
    full = {f"{c.get('classname')}.{c.get('name')}" for c in cases}
    assert (
        len(bad) == 1
        and f"{bad[0].get('classname')}.{bad[0].get('name')}" == "designs.faulty.cftc.yaml.hazards.initial-overlap"
    )
    assert "robots 1-3 overlap at t = 0" in bad[0].find("failure").get("message", "") + bad[0].find("failure").text
    assert {
        "designs.sound.cftc.yaml.theorem1.robot-1.eq18b",
        "designs.faulty.cftc.yaml.theorem1.robot-2.eq18c",
        "pyproject.toml.theorem1.paper.eq20",
    } <= full, sorted(full)
    assert len(cases) > 20


def test_item_ids_are_readable_and_collection_needs_no_conftest(tmp_path, tree_env):
    proj = _project(tmp_path)
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider", "designs/faulty.cftc.yaml"],
        cwd=proj,
        capture_output=True,
        text=True,
        env=tree_env,
        timeout=120,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    ids = [ln for ln in r.stdout.splitlines() if "::" in ln]
    assert "designs/faulty.cftc.yaml::theorem1::robot-3::eq18b" in ids
    assert "designs/faulty.cftc.yaml::hazards::initial-overlap" in ids
    assert len(ids) == 3 * 5 + 1  # five hypotheses per robot, one hazard


def test_a_broken_design_file_is_one_failing_item_naming_the_field(tmp_path, tree_env):
    (tmp_path / "bad.cftc.yaml").write_text(SOUND.replace("duration: 40", "duration: -1"))
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rf"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=tree_env,
        timeout=120,
    )
    assert r.returncode == 1
    assert "duration: must be > 0, got -1" in r.stdout and "Traceback" not in r.stdout
