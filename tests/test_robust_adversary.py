"""The red team's adversary against every certified fleet of the suite with noise or latency (issue 35).

The fleets: the built-in scenarios and every scenario file under tests/ that declares sensing and the planned
mode. For each one ``cftc check`` certifies, the adversary of tests/data/redteam_robust.py (bang-bang on the bound's
boundary against the gradient of V, constant biases, square waves in the body frame with the latency at its
maximum, random sequences, and the zig-zag at rest) attacks each robot on the sampled loop (ZOH at T, exact) along
the plan's sampled (v_ref, omega_ref), from the robot's initial error, within the declared bound (6 sigma for a
Gaussian std: the certificate's event). V (19) of the true error must stay below the robust tube V_bar, at the
samples and between them. The tube's reference-change bounds cover the held reference the adversary drives (its
change within a sample is 0). Each fleet that is not certified must say why.

The fleets the funnel around the nominal run certified (the second tier, ``robust.by == "funnel"``) are attacked in
the real loop by tests/data/funnel_adversary.py (constant corner biases, square waves with the latency, the greedy
sign adversary along the nominal Jacobian): no sample leaves the funnel, no collision, and the funnel is within a
factor 20 of the largest deviation seen (measured: 23_latency_cross4.yaml has no noise, only a latency of 3: the
attack is the exact run and stays at 0; paper-exp2 planned at 0.5 mm / 2 mrad / 1 sample: ratio 2.2,
tests/test_funnel.py).
"""

from __future__ import annotations

import sys
from functools import cache
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from toolkit.verify.dryrun import tracking_tubes
from toolkit.verify.robust import LawBounds, MeasurementBound, robust_tube
from toolkit.verify.robust_fleet import fleet_intervals

sys.path.insert(0, str(Path(__file__).parent / "data"))
import funnel_adversary as fa  # noqa: E402
import redteam_robust as rt  # noqa: E402

ROOT = Path(__file__).parent
ADV = ("greedy", "random_boundary", "constant", "delay_flip", "rest_zigzag")


def _candidates():
    """Scenario files that declare sensing and planned coordination (by their text: cheap at collection)."""
    files = sorted(ROOT.rglob("*.yaml")) + sorted(
        Path(str(p)) for p in (resources.files("toolkit.scenarios") / "builtin").iterdir() if p.name.endswith(".yaml")
    )
    out = []
    for f in files:
        text = f.read_text(encoding="utf-8", errors="replace")
        if "sensing" in text and "planned" in text and "robots:" in text:
            out.append(f)
    return out


CANDIDATES = _candidates()


@cache
def _checked(f):
    from toolkit.errors import ToolkitError
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.safety import analyse

    try:
        sc = load_scenario(str(f))
    except ToolkitError:
        return None, None, None
    if sc.method != "planned" or sc.sensor() is None:
        return sc, None, None
    setup = sc.setup()
    return sc, setup, analyse(setup, "planned")


def _attack(setup, rep, bound: MeasurementBound):
    """``[(robot, max V of the adversary at the samples, between them, the tube V_bar)]``."""
    T = float(setup.sample_time)
    refs = fleet_intervals(setup, rep.dry)
    V0, _, _ = tracking_tubes(setup.controller, setup.references, setup.initial_pose)
    tube = robust_tube(LawBounds.from_controller(setup.controller), bound, refs, V0)
    gains = rt.Gains.from_toolkit(setup.controller)
    x0, y0, th0 = setup.references.start_poses()
    out = []
    for r, name in enumerate(setup.references.names):
        ref = rt.reference_from_inputs(refs.v_ref[:, r], refs.omega_ref[:, r], T, (x0[r], y0[r], th0[r]))
        e0 = rt.tracking_error(np.array([setup.initial_pose[i][r] for i in range(3)]), ref.pose[0])
        res = rt.adversary(ref, gains, T, bound.eps_p, bound.eps_theta, int(bound.delay), e0, strategies=ADV)
        traj = rt.replay(res)
        out.append((name, traj.V, traj.V_between, tube.V_bar[:, r]))
    return out


@pytest.mark.slow
def test_the_suite_has_certified_fleets_with_noise_to_attack():
    certified = [f.name for f in CANDIDATES if (rep := _checked(f)[2]) is not None and rep.verdict.code == "certified"]
    assert len(certified) >= 3, certified  # tests/data/robust_certified: bounded, Gaussian, crossing


@pytest.mark.slow
@pytest.mark.parametrize("f", CANDIDATES, ids=[f.name for f in CANDIDATES])
def test_no_certified_fleet_leaves_a_robust_tube_under_the_adversary(f):
    sc, setup, rep = _checked(f)
    if rep is None:
        pytest.skip("not a planned scenario with sensing")
    if rep.verdict.code != "certified":  # every fleet that is not certified says why
        if rep.verdict.code == "fails":  # the dry run's hazards (an unplannable conflict, say) or the reasons
            assert rep.hazards or rep.reasons, f.name
        else:
            assert rep.reasons and "not a proof" in rep.reasons[0], rep.reasons
            assert rep.robust.reason, f.name
        return
    for name, V, V_between, V_bar in _attack(setup, rep, rep.robust.sensing.bound):
        assert np.all(V <= V_bar * (1 + 1e-12)), (f.name, name, float(np.max(V - V_bar)))
        assert np.all(V_between.max(axis=1) <= V_bar[1:] * (1 + 1e-12)), (f.name, name)


@pytest.mark.slow
def test_the_suite_has_a_funnel_certified_fleet_to_attack():
    reps = [(f.name, _checked(f)[2]) for f in CANDIDATES]
    by = [name for name, rep in reps if rep is not None and rep.robust and rep.robust.by == "funnel"]
    assert "23_latency_cross4.yaml" in by, by


@pytest.mark.slow
@pytest.mark.parametrize("f", CANDIDATES, ids=[f.name for f in CANDIDATES])
def test_no_funnel_certified_fleet_leaves_its_funnel_under_attack_in_the_real_loop(f):
    sc, setup, rep = _checked(f)
    if rep is None or rep.robust is None or rep.robust.by != "funnel":
        pytest.skip("not certified by the funnel")
    res = fa.attack(setup, rep.dry, rep.robust.sensing.bound)
    assert all(out == 0 and not hit for _, _, out, hit in res["runs"]), (f.name, res["runs"])
    b = rep.robust.sensing.bound
    if b.eps_p > 0 or b.eps_theta > 0:
        assert res["ratio"] < 20.0, (f.name, res["ratio"])  # sound (no sample outside) and not absurdly loose
    else:
        assert res["worst"] <= float(np.max(res["tube"].radius)), f.name  # only the floating point separates them


def test_the_bias_sensor_errs_by_its_bias_in_the_body_frame_with_its_latency():
    from toolkit.verify.robustness import BiasSensor

    s = BiasSensor(0.003, -0.004, 0.02, latency=2)
    mem = s.start(1, None)
    seen = []
    for k in range(5):
        th = np.array([0.3 * k])
        mem, m = s.measure(mem, k, np.array([0.1 * k]), np.array([0.0]), th)
        seen.append(np.array(m)[:, 0])
    for k in range(5):
        j = max(k - 2, 0)  # the capture of sample k - 2
        c, sn = np.cos(0.3 * j), np.sin(0.3 * j)
        want = (0.1 * j + c * 0.003 + sn * 0.004, sn * 0.003 - c * 0.004, 0.3 * j + 0.02)
        assert np.allclose(seen[k], want, atol=1e-15) and np.hypot(0.003, 0.004) == pytest.approx(0.005)


@pytest.mark.slow
def test_the_bench_attack_keeps_a_certified_fleet_inside_its_tubes():
    from toolkit.verify.robustness import robust_tube_attack

    sc, setup, rep = _checked(ROOT / "data" / "robust_certified" / "lanes_bounded.yaml")
    a = robust_tube_attack(setup, rep, n_dirs=4, seeds=(0,))
    assert rep.verdict.code == "certified" and a["attacks"] == 9
    assert a["breaches"] == 0 and a["collisions"] == 0 and 0 < a["worst_ratio"] <= 1
