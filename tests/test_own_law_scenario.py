"""An own law in a scenario: `cftc check` runs its proof, the fleet runs it (NumPy loop), campaigns sweep it."""

import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

LAWS = '''
from toolkit import ComplementGain, Kostic2009
from toolkit.model.ops import NUMPY
from toolkit.model.shaping import RATIONAL


class MyLaw(Kostic2009):
    """(15) with the rational saturation (10a); the proof data are inherited."""


my_law = MyLaw(k_y=8, k_xy=15, c_x=10, c_theta=0.5, v_max=0.1, omega_max=2.0, saturation_x=RATIONAL,
               saturation_theta=RATIONAL, k_x=ComplementGain(0.01), k_theta=ComplementGain(0.1))


class Flipped(Kostic2009):
    """(15a) with the sign of the x_e feedback flipped: (20) no longer holds."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, omega = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        k_x, _ = self.gains(v_ref, omega_ref, ops)
        return v - 2 * self.saturation_x(k_x, self.c_x * x_e, ops), omega


flipped = Flipped.paper_experiment()
'''

SCENARIO = """name: own-law
robot: {{diameter: 0.07, v_max: 0.1, omega_max: 2.0}}
duration: 30
controller: {{law: {law}}}
coordination: {{gamma: 0.1, method: planned}}
robots:
  - name: A
    path: {{start: [0.0, 0.0, 0.0], segments: [{{line: 1.2}}]}}
    profile: {{constant: 0.05, a_max: 0.05}}
    offset: [-0.02, 0.02, 5.0]
  - name: B
    path: {{start: [0.6, -0.5, 90.0], segments: [{{line: 1.0}}]}}
    profile: {{constant: 0.05, a_max: 0.05}}
    offset: [0.01, 0.0, -5.0]
"""


def cftc(cwd, *args, pythonpath=()):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([ROOT, *map(str, pythonpath)]), "MPLBACKEND": "Agg"}
    return subprocess.run([sys.executable, "-m", "toolkit", *args], cwd=cwd, capture_output=True, text=True, env=env)


@pytest.fixture
def work(tmp_path):
    (tmp_path / "my_laws.py").write_text(LAWS)
    (tmp_path / "own.yaml").write_text(SCENARIO.format(law="my_laws.py:my_law"))
    return tmp_path


@pytest.mark.slow
def test_an_own_law_checks_with_its_proof_simulates_on_numpy_and_runs_a_campaign(work):
    r = cftc(work, "check", "own.yaml", "--json")
    assert r.returncode == 0, r.stdout + r.stderr
    doc = json.loads(r.stdout)
    assert doc["law"]["verdict"] == "established" and doc["law"]["name"] == "my_laws.py:my_law"
    assert doc["safety"] == "certified"
    r = cftc(work, "simulate", "own.yaml", "-o", "run")
    assert r.returncode == 0, r.stderr
    m = json.loads((work / "run" / "metrics.json").read_text())
    assert m["backend"] == "numpy" and "MyLaw" in m["backend_reason"] and m["collisions"] == []
    (work / "camp.yaml").write_text(
        "name: own-sweep\nscenario: own.yaml\nvary:\n  coordination.method: [feedback, planned]\nseeds: 2\nseed: 1\n"
        "perturb: {initial_pose: [0.01, 0.01, 5.0]}\nmetrics: [collisions, min_distance, completed, theorem1]\n"
    )
    r = cftc(work, "campaign", "camp.yaml", "-o", "out", "--workers", "0")
    assert r.returncode == 0, r.stderr
    rows = (work / "out" / "runs.csv").read_text().splitlines()
    assert len(rows) == 5 and all(row.endswith(",ok,") for row in rows[1:])


@pytest.mark.slow
def test_a_refuted_own_law_fails_the_check_and_own_gains_are_refused(work):
    (work / "flip.yaml").write_text(SCENARIO.format(law="my_laws.py:flipped"))
    r = cftc(work, "check", "flip.yaml")
    assert r.returncode == 1 and "Theorem 1 REFUTED" in r.stdout
    (work / "gains.yaml").write_text(SCENARIO.format(law="my_laws.py:my_law, k_y: 3"))
    r = cftc(work, "check", "gains.yaml")
    assert r.returncode == 2 and "controller.k_y" in r.stderr and len(r.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_an_installed_law_is_found_by_its_entry_point_name(work, tmp_path_factory):
    site = tmp_path_factory.mktemp("site")
    (site / "mylaws_pkg.py").write_text(LAWS)
    dist = site / "mylaws_pkg-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: mylaws-pkg\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[cftc.laws]\nrational = mylaws_pkg:my_law\n")
    (work / "ep.yaml").write_text(SCENARIO.format(law="rational"))
    r = cftc(work, "check", "ep.yaml", "--json", pythonpath=[site])
    assert r.returncode == 0, r.stdout + r.stderr
    assert json.loads(r.stdout)["law"]["verdict"] == "established"
