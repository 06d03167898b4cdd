"""The funnel around the nominal run (toolkit.verify.funnel, issue 35): enclosures, the certificate, an attack."""

from __future__ import annotations

import dataclasses
import sys
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.model.interval import INTERVAL, seed
from toolkit.model.ops import NUMPY
from toolkit.model.unicycle import zoh_step

PAPER = Kostic2009.paper_experiment()


def _map(e, vr, wr, ops):
    v, w = PAPER(e[0], e[1], e[2], vr, wr, ops=ops)
    return zoh_step(0.1, 0.2, e[2], v, w, 0.04, ops=ops)


def test_interval_enclosures_contain_the_law_the_map_and_their_derivatives():
    rng = np.random.default_rng(0)
    S = 500
    c = rng.normal(0, 0.05, (3, S))
    c[2] *= 10
    r = rng.uniform(0, 0.02, (3, S))
    r[2] *= 10
    vr, wr = rng.uniform(0, 0.06, S), rng.uniform(-0.2, 0.2, S)
    out = _map([seed(c[i] - r[i], c[i] + r[i], i, 3) for i in range(3)], vr, wr, INTERVAL)
    h = 1e-6
    for _ in range(10):
        e = c + rng.uniform(-1, 1, (3, S)) * r
        for o, val in zip(out, _map(e, vr, wr, NUMPY)):
            assert np.all((o.lo <= val) & (val <= o.hi))
        for i in range(3):
            ep, em = e.copy(), e.copy()
            ep[i] += h
            em[i] -= h
            for o, a, b in zip(out, _map(ep, vr, wr, NUMPY), _map(em, vr, wr, NUMPY)):
                fd = (a - b) / (2 * h)
                assert np.all((o.glo[i] - 1e-6 <= fd) & (fd <= o.ghi[i] + 1e-6))


def test_interval_refuses_what_is_not_smooth():
    x = seed(np.array([-1.0]), np.array([1.0]), 0, 1)
    with pytest.raises(TypeError):
        INTERVAL.abs(x)
    assert float(INTERVAL.abs(np.array([-2.0]))[0]) == 2.0


@cache
def _exp2():
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.safety import analyse

    sc = dataclasses.replace(load_scenario("paper-exp2"), method="planned")
    setup = sc.setup()
    return setup, analyse(setup, "planned").dry


def test_the_nominal_at_another_latency_is_the_loops_own_run_bit_for_bit():
    """nominal_with_delay (the one-sample map on the recorded references) gives the loop's nominal run exactly."""
    from toolkit.verify.funnel import nominal_run, nominal_with_delay

    setup, dry = _exp2()
    base = nominal_run(setup, dry.rates, 1)
    for d in (0, 2):
        loop, fast = nominal_run(setup, dry.rates, d), nominal_with_delay(base, setup.controller, d)
        for f in ("pose", "measured", "reference", "v_ref", "omega_ref"):
            assert np.array_equal(getattr(loop, f), getattr(fast, f)), (d, f)
        assert fast.delay == d


@pytest.mark.slow
def test_paper_exp2_planned_is_certified_by_the_funnel_at_half_a_millimetre_and_not_at_5_cm():
    from toolkit.verify.funnel_fleet import funnel_certificate
    from toolkit.verify.robust import MeasurementBound

    setup, dry = _exp2()
    ok = funnel_certificate(setup, dry, MeasurementBound(0.0005, 0.002, 1), margins=False)
    assert ok.certified and ok.smallest_margin > 0, ok.reason
    assert all(0 < r < 0.01 for r in ok.radius_max.values())
    bad = funnel_certificate(setup, dry, MeasurementBound(0.05, 0.01, 1), margins=False)
    assert not bad.certified and "robot" in bad.reason and "does not close" in bad.reason, bad.reason


def _attacks():
    sys.path.insert(0, str(Path(__file__).parent / "data"))
    import funnel_adversary

    return funnel_adversary


def test_the_greedy_adversary_in_the_real_loop_stays_inside_the_funnel():
    """paper-exp2 planned at 0.5 mm / 2 mrad / 1 sample: the greedy sign adversary (tests/data/funnel_adversary.py)
    reaches 0.74 mm; the funnel's largest radius is 1.8 mm (ratio 2.4)."""
    from toolkit.verify.robust import MeasurementBound

    setup, dry = _exp2()
    res = _attacks().attack(setup, dry, MeasurementBound(0.0005, 0.002, 1), kinds=("greedy",))
    assert all(out == 0 and not hit for _, _, out, hit in res["runs"]), res["runs"]
    assert 1.0 <= res["ratio"] < 20.0, res["ratio"]


@pytest.mark.slow
def test_attacks_within_the_bound_never_leave_the_funnel_and_the_funnel_is_not_absurdly_loose():
    """Constant corner biases, square waves with the latency and the greedy sign adversary on paper-exp2 planned at
    0.5 mm / 2 mrad / 1 sample, in the real loop: none leaves the funnel, none collides. Measured: the worst is a
    constant bias, 0.81 mm and 8.5 mrad, against the funnel's 1.8 mm and 20 mrad: ratio 2.2 (asserted < 20)."""
    from toolkit.verify.robust import MeasurementBound

    setup, dry = _exp2()
    res = _attacks().attack(setup, dry, MeasurementBound(0.0005, 0.002, 1))
    assert len(res["runs"]) == 21
    assert all(out == 0 and not hit for _, _, out, hit in res["runs"]), res["runs"]
    assert 1.0 <= res["ratio"] < 20.0, res["ratio"]


@pytest.mark.slow
def test_the_largest_bound_certified_and_the_papers_camera_which_is_not():
    """1.25 mm / 5 mrad / 1 sample closes (the largest tried); the paper's camera, 2 mm / 10 mrad / 1 sample, does
    not: the linear propagation alone is 7-9 mm and 75-90 mrad there, and the second-order remainder over boxes of
    that size is as large as the linear part (the reason names the robot, the time and the coordinate)."""
    from toolkit.verify.funnel_fleet import funnel_certificate
    from toolkit.verify.robust import MeasurementBound

    setup, dry = _exp2()
    ok = funnel_certificate(setup, dry, MeasurementBound(0.00125, 0.005, 1), margins=False)
    assert ok.certified and ok.smallest_margin > 0, ok.reason
    cam = funnel_certificate(setup, dry, MeasurementBound(0.002, 0.01, 1), margins=False)
    assert not cam.certified and "robot" in cam.reason and "does not close" in cam.reason, cam.reason


@pytest.mark.slow
def test_cftc_check_of_paper_exp2_planned_with_5_cm_of_bounded_noise_is_not_certified_and_says_what_broke(tmp_path):
    """The check itself (scenario file, sensing.position_bound 5 cm): the verdict is not certified, the robust step
    names both tiers' broken terms, the funnel's with the robot, time and coordinate, and no margin is claimed."""
    from importlib import resources

    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.safety import analyse

    text = (resources.files("toolkit.scenarios") / "builtin" / "paper-exp2.yaml").read_text(encoding="utf-8")
    old = "coordination: {enabled: true, gamma: 0.1, priorities: rules}"
    assert old in text
    text = text.replace(
        old,
        "coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}\n"
        "sensing: {position_bound: 0.05, heading_bound: 0.01, latency: 1}",
    )
    f = tmp_path / "exp2_5cm.yaml"
    f.write_text(text, encoding="utf-8")
    rep = analyse(load_scenario(str(f)).setup(), "planned")
    r = rep.robust
    assert rep.verdict.code == "unproven" and not r.certified
    assert "the robust tubes at eps_p = 50 mm" in r.reason and "the funnel around the nominal run breaks" in r.reason
    assert "does not close" in r.funnel.reason and "at t = " in r.funnel.reason, r.funnel.reason
    assert r.funnel.margins["eps_p"] is None and r.funnel.smallest_margin is None
