"""Theorem 1's hypotheses on references: each one broken on purpose is reported."""

import math

import numpy as np

from toolkit import Arc, Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.assumptions import check_desired_references, check_references
from toolkit.references import FleetReferences, RobotReference


def refs_of(path, profile, start=0.0):
    return FleetReferences([RobotReference("r", path, profile, start)])


def check(path, profile, start=0.0, ctrl=None, duration=40.0, **kw):
    ctrl = ctrl or Kostic2009.paper_experiment()
    return check_desired_references(refs_of(path, profile, start), ctrl, 0.04, duration, **kw)


def free_profile(path, speed, a=0.05, **kw):
    return plan_profile(path, ProfileLimits(v_max=speed, omega_max=1e9, a_max=a, **kw), grid=300)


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
