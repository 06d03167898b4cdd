"""Red team v31: bounded measurement noise and latency against `cftc check`'s `certified` (planned fleets).

The simulator (tests/redteam_noise_sim.py) and the attack driver (tests/redteam_noise_attack.py) are written
from the paper and the docs, not from ``toolkit/``.  For every scenario of tests/data/redteam_noise_v31/:
a scenario the adversary breaks must not be `certified`; a `certified` one must keep every attacked run
inside the reported tube (ratio <= 1) and every pair at least D apart.
"""

import importlib.util
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import yaml

HERE = pathlib.Path(__file__).parent
DATA = HERE / "data" / "redteam_noise_v31"
EXPECTED = yaml.safe_load((DATA / "expected.yaml").read_text())["scenarios"]
_spec = importlib.util.spec_from_file_location("rt31_attack", HERE / "redteam_noise_attack.py")
A = importlib.util.module_from_spec(_spec)
sys.modules["rt31_attack"] = A
_spec.loader.exec_module(A)
S = A.S


def _cftc(*args):
    return subprocess.run([sys.executable, "-m", "toolkit", *args], capture_output=True, text=True, check=False)


def _check(name):
    return json.loads(_cftc("check", str(DATA / f"{name}.yaml"), "--json").stdout)


def _nominal_series(name, tmp):
    """A noise-free copy (bounds removed, latencies kept) simulated by the toolkit: the planned references."""
    sc = yaml.safe_load((DATA / f"{name}.yaml").read_text())
    for s in [sc.get("sensing", {})] + [r.get("sensing", {}) for r in sc["robots"]]:
        s.pop("position_bound", None)
        s.pop("heading_bound", None)
    f = tmp / f"{name}.yaml"
    f.write_text(yaml.safe_dump(sc, sort_keys=False))
    r = _cftc("simulate", str(f), "-o", str(tmp / name), "--backend", "numpy")
    assert r.returncode == 0, r.stderr
    return tmp / name / "timeseries.csv"


def test_simulator_reproduces_the_toolkit_loop(tmp_path):
    """Zero noise: my loop equals the toolkit's own run to the CSV's 9 digits (modelling error ~1e-8 m)."""
    name = "01_shallow_cross_10deg"
    g, T, _, _, d, _ = S.load_scenario(DATA / f"{name}.yaml")
    for r in S.load_series(_nominal_series(name, tmp_path)).values():
        p, _, _ = S.simulate(r, g, T, d, np.zeros((r.ref.shape[0], 3)))
        assert np.abs(p[0, :, :2] - r.toolkit_pose[:, :2]).max() < 5e-8
        assert np.abs(S.wrap(p[0, :, 2] - r.toolkit_pose[:, 2])).max() < 5e-8


@pytest.mark.slow
def test_per_robot_latency_is_not_the_fleets_largest(tmp_path):
    """22: robot a runs at latency 0 (its own), robot b at 2. Without noise, a's run at latency 2 is 4 mm from its run
    at latency 0, five times a's funnel: a funnel around the fleet's largest latency's nominal run did not contain
    the real run (the false certified this case found). The check must prove each robot around its own latency's
    run; the adversary then attacks each robot at its own latency and stays inside the reported funnel."""
    name = "22_per_robot_latency"
    chk = _check(name)
    series = _nominal_series(name, tmp_path)
    g, T, _, _, d, _ = S.load_scenario(DATA / f"{name}.yaml")
    assert d == 2 and S.robot_latencies(DATA / f"{name}.yaml") == {"a": 0, "b": 2}
    rob = S.load_series(series)["a"]
    at_d, _, _ = S.simulate(rob, g, T, d, np.zeros((rob.ref.shape[0], 3)))
    own, _, _ = S.simulate(rob, g, T, 0, np.load(DATA / "evidence" / "22_robot_a_zero_noise.npy"))
    assert np.abs(own[0, :, :2] - rob.toolkit_pose[:, :2]).max() < 5e-8  # the toolkit runs a at latency 0
    gap = np.linalg.norm(own[0, :, :2] - at_d[0, :, :2], axis=-1).max()
    assert chk["safety"] == "certified" and chk["robust"]["certified_by"] == "funnel"
    assert gap > 3.0 * chk["robust"]["funnel"]["radius_max"]["a"]  # the latency's run matters at this radius
    assert chk["robust"]["margins"]["delay_per_robot"] == {"a": 1, "b": 3}
    (tmp_path / "attack").mkdir()
    _attack_case(name, tmp_path / "attack", n_random=4, adjoint=6)


def _attack_case(name, tmp_path, **kw):
    chk = _check(name)
    exp = EXPECTED[name]["verdict"]
    if exp in ("fails", "unproven"):
        assert chk["safety"] == exp
        return
    if exp == "not certified":
        assert chk["safety"] != "certified"
        return
    if chk["safety"] == "unproven":  # soft: a failure to prove is not a false verdict (a certificate may exist)
        pytest.xfail(f"{name}: demanded certified, the check does not prove it (unproven, not a false verdict)")
    assert chk["safety"] == "certified"
    out = A.attack_fleet(DATA / f"{name}.yaml", chk, _nominal_series(name, tmp_path), **kw)
    for r, v in out["ratio"].items():
        assert v <= 1.0, f"{name}: robot {r} leaves its reported tube (ratio {v:.3f})"
    for pair, v in out["dist"].items():
        assert v >= out["D"], f"{name}: robots {pair} collide ({v:.4f} m < D)"


def test_parallel_lanes_1mm_holds(tmp_path):
    """14 (tubes tier): the adversary reaches 0.16 of the reported tube; no collision."""
    _attack_case("14_parallel_lanes_1mm", tmp_path, n_random=4, adjoint=6)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_scenario(name, tmp_path):
    """Every scenario: the demanded verdict, and for certified ones the full adversary."""
    _attack_case(name, tmp_path)
