"""Every term of the certificate pinned (issue 35): each test fails when its term is dropped or weakened.

- the ``zone_clearance(v_top, T)`` term of the candidate-pair reach (verify/safety.py): replaced by its constant,
  a pair whose references pass within ``D + v T`` is no longer analysed;
- the between-samples term ``(v_i + v_j) T`` of the pair margin (verify/safety.py and the robust pair margin);
- the robust tube in the robust pair margin (the nominal tube of (20) instead certifies a pair the sampled loop
  does not);
- the measurement bound handed to the robust certificate: the declared bound plus 6 sigma, the largest latency
  (a halved noise term or an ignored delay is caught);
- a fault never certified.
"""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path as FilePath

import numpy as np
import pytest

from toolkit import Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet import FleetSetup
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.verify.robust import MeasurementBound
from toolkit.verify.robust_check import K_SIGMA, sensing_bound
from toolkit.verify.safety import Verdict, analyse

CTRL = Kostic2009.paper_experiment()


def _parallel(gap, T=0.04, coordination=False, duration=30.0, v=(0.05, 0.05)):
    """Two robots on parallel lanes ``gap`` apart [m] (centre to centre), side by side, started on their references."""
    refs = FleetReferences(
        [
            RobotReference(n, p, plan_profile(p, ProfileLimits(v_max=vv, omega_max=1e9, m_x=0.0, a_max=0.05), "sweep"))
            for n, p, vv in (
                ("a", Path((-0.5, 0.0, 0.0), [Line(1.0)]), v[0]),
                ("b", Path((-0.5, gap, 0.0), [Line(1.0)]), v[1]),
            )
        ]
    )
    return FleetSetup(refs, CTRL, 0.07, T, duration, refs.start_poses(), coordination=coordination, gamma=0.1)


def test_the_v_T_term_of_the_pair_reach_brings_a_pair_closer_than_D_plus_vT_into_the_analysis():
    # The reach of a pair is D + rho_i + rho_j + 2 h + c (h = 1 cm, the zones' grid), c = zone_clearance = v T + 2 mm.
    # At T = 0.5 s, v T = 25 mm > 2 h + 2 mm: lanes 93 mm apart are beyond D + 2 h + 2 mm = 92 mm, yet between two
    # samples the references can come (v_a + v_b) T / 2 = 25 mm closer, to 68 mm < D: a possible collision. With
    # zone_clearance(v_top, T) replaced by its constant 2 mm the pair is out of reach and nothing is predicted.
    T, gap = 0.5, 0.093
    rep = analyse(_parallel(gap, T=T), "feedback")
    m = rep.smallest_margin
    assert m["robots"] == ["a", "b"], "the pair within D + v T + 2 mm must be analysed (zone_clearance's v T)"
    assert m["margin"] == pytest.approx(gap - 0.07 - 0.5 * (0.05 + 0.05) * T, abs=1e-9)  # the between-samples term
    assert rep.verdict is Verdict.FAILS and any(h.robots == ("a", "b") for h in rep.blocking)


def test_the_between_samples_term_is_in_the_margin_at_25_hz():
    # 0.074 m apart, T = 0.04 s: sampled margin 4 mm, between samples (v_a + v_b) T / 2 = 2 mm less
    rep = analyse(_parallel(0.074), "feedback")
    assert rep.smallest_margin["margin"] == pytest.approx(0.074 - 0.07 - 0.002, abs=1e-9)


@pytest.mark.slow
def test_the_robust_tube_not_the_nominal_one_is_in_the_robust_pair_margin():
    # Lanes 10 cm apart, started on the references: the nominal tubes of (20) are 0 and no zone is within the plan's
    # reach. The robust certificate's smallest margin is the gap less D, less the between-samples term
    # (v_a + v_b) T / 2 = 2 mm, less both robust tubes at their widest (the sampled loop's drift, > 0 without noise).
    from toolkit.fleet.stages.sensing import BoundedSensor

    base = _parallel(0.1, coordination=True)
    rep = analyse(base, "planned")
    c = rep.robust.certificate
    assert rep.verdict is Verdict.CERTIFIED and float(np.max(rep.rho)) == 0.0 and rep.plan.zones == ()
    assert min(c.rho_max.values()) > 1e-3
    assert c.smallest_margin == pytest.approx(0.1 - 0.07 - 0.002 - c.rho_max["a"] - c.rho_max["b"], abs=1e-6)
    # Noise 1.2 times its margin: the tubes stay bounded but meet; the nominal tubes (0) would still certify.
    noisy = analyse(replace(base, sensor=BoundedSensor(1.2 * c.margins["eps_p"])), "planned")
    # (the continuous-time certificate is void with noise, c947950: the exact pose is its hypothesis)
    assert [h for h, _ in noisy.voided] == ["exact pose measurement (18), (20)"] and not noisy.blocking
    assert noisy.robust.certificate.status.name == "NOT_CERTIFIED"
    assert (
        "break: robots a and b at t = " in noisy.robust.reason
        and "reference gap 0.0280 m < rho + rho = " in noisy.robust.reason
    )
    # The funnel around the nominal run (the second tier) proves this bound; the greedy adversary in the real loop
    # (tests/data/funnel_adversary.py) stays inside it and does not collide.
    assert noisy.verdict is Verdict.CERTIFIED and noisy.robust.by == "funnel"
    sys.path.insert(0, str(FilePath(__file__).parent / "data"))
    import funnel_adversary

    setup = replace(base, sensor=BoundedSensor(1.2 * c.margins["eps_p"]))
    res = funnel_adversary.attack(setup, noisy.dry, noisy.robust.sensing.bound, kinds=("greedy",))
    assert all(out == 0 and not hit for _, _, out, hit in res["runs"]), res["runs"]


def test_the_declared_bound_is_passed_whole_a_std_at_6_sigma_and_the_largest_latency():
    from toolkit.fleet.stages.sensing import BoundedSensor, CameraSensor

    s = sensing_bound(BoundedSensor([0.001, 0.002], [0.01, 0.0], [0.0, 0.0005], 0.001, [1, 3]), 2, 100)
    assert s.bound == MeasurementBound(0.002 + K_SIGMA * 0.0005, 0.01 + K_SIGMA * 0.001, 3) and K_SIGMA == 6.0
    assert s.conditional and s.probability == pytest.approx(
        1 - 200 * (math.exp(-18) + math.erfc(6 / math.sqrt(2))), rel=1e-12
    )
    hard = sensing_bound(BoundedSensor(0.001, 0.01), 2, 100)
    assert hard.bound == MeasurementBound(0.001, 0.01, 0) and not hard.conditional and hard.probability == 1.0
    assert sensing_bound(CameraSensor(latency=2), 2, 100).bound == MeasurementBound(0.0, 0.0, 2)
    assert sensing_bound(None, 2, 100).bound == MeasurementBound()
    assert sensing_bound(object(), 2, 100) is None  # a sensor the certificate does not model


@pytest.mark.slow
def test_a_halved_noise_term_or_an_ignored_delay_changes_the_verdict():
    # The crossing is certified up to its margins; at the margin's double it is not: the bound is what decides.
    from toolkit.fleet.stages.sensing import BoundedSensor

    base = _parallel(0.1, coordination=True)
    m = analyse(base, "planned").robust.certificate.margins
    assert m["eps_p"] > 0 and m["delay"] == 0
    inside = analyse(replace(base, sensor=BoundedSensor(0.9 * m["eps_p"])), "planned")
    outside = analyse(replace(base, sensor=BoundedSensor(1.9 * m["eps_p"])), "planned")  # halved: 0.95 < 1
    assert inside.verdict is Verdict.CERTIFIED and inside.robust.by == "tubes"
    assert outside.robust.certificate.status.name == "NOT_CERTIFIED"
    late = analyse(replace(base, sensor=BoundedSensor(0.0, latency=1)), "planned")
    assert late.robust.certificate.status.name == "NOT_CERTIFIED" and "latency 1 sample" in late.robust.reason
    # The second tier, the funnel around the nominal run (proven sample by sample in time since the causal
    # induction), proves the doubled bound by its own argument, not by the tubes' terms (their verdict is above); at
    # 10 times the margin (14 mm on each robot of a 2.8 cm reference gap) neither proves it, and it says why. The
    # latency alone the funnel proves (the exact sensor one sample late), and says so.
    assert outside.verdict is Verdict.CERTIFIED and outside.robust.by == "funnel"
    far = analyse(replace(base, sensor=BoundedSensor(10 * m["eps_p"])), "planned")
    assert far.verdict is Verdict.UNPROVEN and "the funnel around the nominal run breaks" in far.robust.reason
    assert late.verdict is Verdict.CERTIFIED and late.robust.by == "funnel" and "funnels around" in late.reasons[0]


@pytest.mark.parametrize("kind", ["stop", "blind", "slow"])
def test_a_declared_fault_is_never_certified_and_is_named(kind):
    from toolkit.fleet.stages.faults import Fault, FaultSchedule

    f = Fault(1, kind, 25.0, math.inf if kind == "stop" else 1.0, 0.5 if kind == "slow" else 1.0)
    setup = replace(_parallel(0.124, coordination=True), faults=FaultSchedule(2, (f,)))
    rep = analyse(setup, "planned")
    assert rep.verdict is not Verdict.CERTIFIED
    assert f"(a {kind} fault" in rep.reasons[0] and rep.robust.not_covered[0].startswith("robot b: ")
