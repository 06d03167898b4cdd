"""Theorem 1's hypotheses on references: each one broken on purpose is reported."""

import math

import numpy as np
import pytest

from toolkit import Arc, Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.fleet.assumptions import check_desired_references, check_references
from toolkit.fleet.references import FleetReferences, RobotReference


def refs_of(path, profile, start=0.0):
    return FleetReferences([RobotReference("r", path, profile, start)])


def check(path, profile, start=0.0, ctrl=None, duration=40.0, **kw):
    ctrl = ctrl or Kostic2009.paper_experiment()
    return check_desired_references(refs_of(path, profile, start), ctrl, 0.04, duration, **kw)


def free_profile(path, speed, a=0.05, **kw):
    return plan_profile(path, ProfileLimits(v_max=speed, omega_max=1e9, m_x=0.0, a_max=a, **kw), grid=300)


def hyps(rep):
    return {v.hypothesis for v in rep.violations}


def test_a_good_reference_holds_and_reports_its_cases(line_arc_line_path):
    rep = check(line_arc_line_path, free_profile(line_arc_line_path, 0.05), start=2.0)
    assert rep.holds
    cases = [c.case for c in rep.robots[0].intervals]
    assert cases == [None, 1, None]  # waiting, moving, stopped


def test_speed_at_the_limit_breaks_18b(line_arc_line_path):
    rep = check(line_arc_line_path, free_profile(line_arc_line_path, 0.1))
    assert "|v_ref| < v_max" in hyps(rep)
    assert "k_x(t) > 0 (18b)" in hyps(rep)


def test_too_tight_an_arc_breaks_18c():
    path = Path((0, 0, 0), [Line(0.2), Arc(0.05, math.pi / 2), Line(0.2)])
    rep = check(path, free_profile(path, 0.09))  # 0.09/0.05 + 11 * 0.09 = 2.79 > 2
    assert "k_theta(t) > 0 (18c)" in hyps(rep)
    assert rep.robots[0].min_k_theta < 0


def test_turn_rate_above_the_limit():
    path = Path((0, 0, 0), [Line(0.2), Arc(0.02, math.pi), Line(0.2)])
    rep = check(path, free_profile(path, 0.05))  # 0.05 / 0.02 = 2.5 rad/s
    assert "|omega_ref| < omega_max" in hyps(rep)


def test_a_jump_of_v_ref_is_not_uniformly_continuous(line_arc_line_path):
    prof = free_profile(line_arc_line_path, 0.05, v_start=0.05)  # starts moving at once after waiting
    rep = check(line_arc_line_path, prof, start=3.0)
    assert any("uniformly continuous" in h for h in hyps(rep))
    steep = free_profile(line_arc_line_path, 0.05, a=0.5)  # ramps at 0.5 m/s^2 > a_ref_max = 0.1
    rep = check(line_arc_line_path, steep, a_ref_max=0.1)
    assert "v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)" in hyps(rep)
    assert rep.robots[0].lipschitz_v_ref > 0.1


def test_constant_gain_larger_than_the_complement_breaks_18b(line_arc_line_path):
    from toolkit import ConstantGain

    ctrl = Kostic2009.paper_experiment().with_gains(k_x=ConstantGain(0.06))
    rep = check(line_arc_line_path, free_profile(line_arc_line_path, 0.05), ctrl=ctrl)
    assert "|v_ref| + k_x <= v_max (18b)" in hyps(rep)


def test_case_2_is_recognised_on_synthetic_references():
    t = np.linspace(0, 10, 251)
    v = np.where(t < 5, 0.05, 0.0)[:, None] * np.ones((1, 1))
    v = np.minimum(v, 0.05 * np.clip(6 - t, 0, 1)[:, None])
    w = np.full_like(v, 0.3)  # spinning on the spot while v_ref -> 0
    rep = check_references(t, v, w, Kostic2009.paper_experiment(), ["r"])
    assert [c.case for c in rep.robots[0].intervals] == [1, 2]


# ------------------------------------------------------------------ one checker (toolkit.controllers.hypotheses)


def _samples(v, w):
    t = np.arange(len(v)) * 0.04
    return t, np.asarray(v, float)[:, None], np.asarray(w, float)[:, None]


def test_a_margin_sub_domain_is_what_the_pre_run_check_enforces():
    """(18) => (14) states k_x > 0, i.e. |v_ref| < v_max - m_x, as its hypothesis: the check enforces exactly it."""
    from derivations.theorem1 import bounds
    from toolkit import ComplementGain

    ctrl = Kostic2009.paper_experiment().with_gains(k_x=ComplementGain(0.02))
    claim = bounds.claim_input_bounds(ctrl, "margin")
    assert claim.numbers["assumptions"] == ["k_x(t) > 0 (18b)", "k_theta(t) > 0 (18c)"]
    t, v, w = _samples([0.05, 0.079, 0.095], [0.0, 0.0, 0.0])
    rep = check_references(t, v, w, ctrl, ["r"], a_ref_max=10.0)
    bad = [x for x in rep.violations if x.hypothesis == "k_x(t) > 0 (18b)"]
    assert len(bad) == 1 and bad[0].time == pytest.approx(0.08)  # v_ref = 0.095 > 0.08, nothing before
    # and there the law would leave (14): v = 0.11 > v_max
    v_out, _ = ctrl(np.array([-100.0]), np.array([0.0]), np.array([0.0]), np.array([0.095]), np.array([0.0]))
    assert abs(float(v_out[0])) > 0.1


def test_a_user_law_hypothesis_is_checked_before_and_during_a_run_without_editing_the_harness():
    import sympy as sp

    from toolkit.controllers import DissipationTerm, Kanayama1990
    from toolkit.controllers.hypotheses import V_REF
    from toolkit.fleet.online import OnlineCheck

    class Mine(Kanayama1990):  # declares v_ref >= 0 as a SymPy relation
        def dissipation(self, *a, **k):
            x, th = super().dissipation(*a, **k)
            return x, DissipationTerm(th.weight, th.z, th.phi, th.label, th.sector, hypothesis=sp.Ge(V_REF, 0))

    law = Mine(1.0, 220.0, 14.5)
    v = np.array([0.05, 0.02, -0.01, 0.03])
    w = np.zeros(4)
    t, vv, ww = _samples(v, w)
    pre = check_references(t, vv, ww, law, ["r"], a_ref_max=10.0)
    online = OnlineCheck(law, 1, 0.04, a_ref_max=10.0)
    for k in range(4):
        online.update(t[k], vv[k], ww[k], vv[k], ww[k])
    on = online.report(["r"])
    name = "theta_e term: weight >= 0"
    assert [x.time for x in pre.violations if x.hypothesis == name] == [pytest.approx(0.08)]
    assert [x.time for x in on.violations if x.hypothesis == name] == [pytest.approx(0.08)]
    assert np.isnan(pre.robots[0].min_k_x)  # not of the form (15): no saturation levels to report


def test_online_and_pre_run_checks_flag_the_same_hypotheses_on_the_same_samples():
    from toolkit.fleet.online import OnlineCheck

    rng = np.random.default_rng(3)
    ctrl = Kostic2009.paper_experiment()
    K, n = 200, 5
    v = rng.uniform(-0.11, 0.11, (K, n))
    w = rng.uniform(-2.1, 2.1, (K, n))
    t = np.arange(K) * 0.04
    pre = check_references(t, v, w, ctrl, [str(i) for i in range(n)], a_ref_max=1e9)
    online = OnlineCheck(ctrl, n, 0.04, a_ref_max=1e9)
    for k in range(K):
        online.update(t[k], v[k], w[k], v[k], w[k])
    on = online.report([str(i) for i in range(n)])
    key = lambda rep: sorted((x.robot, x.hypothesis, round(x.time, 6)) for x in rep.violations)  # noqa: E731
    assert key(pre) == key(on) and len(key(pre)) > 0


def test_case_hypotheses_are_stated_as_they_are_checked():
    from toolkit.fleet.assumptions import CASE_1, CASE_2, CaseInterval

    assert CaseInterval(0.0, 1.0, 1).describe().endswith(CASE_1)
    assert CaseInterval(0.0, 1.0, 2).describe().endswith(CASE_2)
    t, v, w = _samples([0.05, 0.5e-4, 0.5e-4, 0.0], [0.0, 0.5, 0.5, 0.0])
    rep = check_references(t, v, w, Kostic2009.paper_experiment(), ["r"], a_ref_max=10.0)
    assert [c.case for c in rep.robots[0].intervals] == [1, 2, None]  # 1e-3 v_max and 1e-3 omega_max


def test_free_text_hypotheses_are_refused_by_the_checks():
    from toolkit.controllers import DissipationTerm, Kanayama1990
    from toolkit.errors import ParameterError

    class Vague(Kanayama1990):
        def dissipation(self, *a, **k):
            x, th = super().dissipation(*a, **k)
            return x, DissipationTerm(th.weight, th.z, th.phi, th.label, th.sector, hypothesis="usually fine")

    t, v, w = _samples([0.05], [0.0])
    with pytest.raises(ParameterError, match="usually fine"):
        check_references(t, v, w, Vague(1.0, 220.0, 14.5), ["r"])


def test_case_2_needs_omega_ref_uniformly_continuous_and_case_1_does_not():
    # Lemma 1 on (27) needs omega_ref uniformly continuous when v_ref -> 0 (case 2); with v_ref != 0 (case 1)
    # the proof goes through (25), where a jump of omega_ref is allowed (the paper's advantage (iv)).
    from toolkit.controllers import Kostic2009
    from toolkit.fleet.assumptions import check_references

    ctrl = Kostic2009.paper_experiment()
    t = np.arange(200) * 0.04
    step = np.where(t >= 4.0, 0.8, 0.0)[:, None]  # omega_ref jumps by 0.8 rad/s in one sample: 20 rad/s^2 ...
    ramp = np.clip((t - 4.0) * 0.5, 0.0, 0.8)[:, None]  # ... against a ramp at 0.5 rad/s^2
    hyp = "omega_ref uniformly continuous on case 2"
    still = np.zeros_like(step)
    turning_step = check_references(t, still, step + 0.01, ctrl, ("r",), a_ref_max=0.1)
    driving_step = check_references(t, still + 0.05, step, ctrl, ("r",), a_ref_max=0.1)
    turning_ramp = check_references(t, still, ramp + 0.01, ctrl, ("r",), a_ref_max=0.1)
    assert any(v.hypothesis.startswith(hyp) and abs(v.time - 3.96) < 1e-9 for v in turning_step.violations)
    assert not any(v.hypothesis.startswith(hyp) for v in driving_step.violations)
    assert not any(v.hypothesis.startswith(hyp) for v in turning_ramp.violations)
