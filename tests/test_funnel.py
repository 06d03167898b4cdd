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


@pytest.mark.slow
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
    assert not bad.certified and "robot" in bad.reason and "blows up" in bad.reason, bad.reason


def _attacks():
    sys.path.insert(0, str(Path(__file__).parent / "data"))
    import funnel_adversary

    return funnel_adversary


@pytest.mark.slow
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
    """The causal induction (toolkit.verify.funnel_causal) proves 1.8 mm / 9 mrad / 1 sample (every robot's funnel
    blows up with 4 pieces of the mean Jacobian and closes with 16: radius 7-15 mm, 56-144 mrad; the global
    induction's limit was 1.25 mm / 5 mrad); the paper's camera, 2 mm / 10 mrad / 1 sample, is still not certified:
    robot 4's funnel blows up at t = 33 s (after its planned hold, where y_e is not corrected and the box remainder
    accumulates), in the heading, while the linear propagation there is 40-45 mrad (the reason names the robot, the
    time and the coordinate)."""
    from toolkit.verify.funnel_fleet import funnel_certificate
    from toolkit.verify.robust import MeasurementBound

    setup, dry = _exp2()
    ok = funnel_certificate(setup, dry, MeasurementBound(0.0018, 0.009, 1), margins=False)
    assert ok.certified and ok.smallest_margin > 0, ok.reason
    assert all(0.005 < r < 0.02 for r in ok.radius_max.values()), ok.radius_max
    cam = funnel_certificate(setup, dry, MeasurementBound(0.002, 0.01, 1), margins=False)
    assert not cam.certified and cam.reason.startswith("robot 4: the funnel blows up"), cam.reason
    assert "theta_e" in cam.reason and "at t = 3" in cam.reason, cam.reason


@cache
def _causal(eps_p, eps_theta, **kw):
    from toolkit.verify.funnel import nominal_run
    from toolkit.verify.funnel_causal import causal_funnel

    setup, dry = _exp2()
    nom = nominal_run(setup, dry.rates, 1)
    return setup, nom, causal_funnel(setup.controller, nom, eps_p, eps_theta, **kw)


@pytest.mark.parametrize("eps", [(0.0005, 0.002), (0.00125, 0.005)])
@pytest.mark.slow
def test_the_causal_funnel_is_a_fixed_point_of_the_independent_global_induction(eps):
    """An independent check of the window bookkeeping: the global induction (funnel.funnel_tube, one pass, all
    samples at once), given the causal funnel's boxes as its guess, closes: every hull of the propagation over those
    boxes is inside them, which proves them again by the global argument. The causal boxes are tighter than the
    global induction's (no 1.25 slack on the quadratic remainder)."""
    from toolkit.verify.funnel import funnel_tube

    setup, nom, tb = _causal(*eps)
    assert tb.ok, tb.reason
    chk = funnel_tube(setup.controller, nom, *eps, guess=tb.boxes, passes=1)
    assert chk.ok, chk.reason
    glob = funnel_tube(setup.controller, nom, *eps)
    assert glob.ok and np.max(tb.radius) < np.max(glob.radius)


@pytest.mark.slow
@pytest.mark.parametrize("where", ["crossroad6", "redteam_planned/23_latency_cross4.yaml"])
def test_the_causal_funnel_at_latency_0_and_3_is_a_fixed_point_of_the_global_induction(where):
    """The zonotope's other latencies (crossroad6 planned: exact pose, d = 0; the red team's 23_latency_cross4: exact
    measurements 3 samples late): the global induction closes on the causal boxes. Without noise the deviation is
    the floating point alone and the boxes are the hulls to the ulp (the pieces' centres summed in another order), so
    the check is given them enlarged by 1e-9 relative."""
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.funnel import funnel_tube, nominal_run
    from toolkit.verify.funnel_causal import causal_funnel
    from toolkit.verify.safety import analyse

    path = where if "/" not in where else str(Path(__file__).parent / "data" / where)
    sc = load_scenario(path)
    setup = dataclasses.replace(sc, method="planned").setup()
    dry = analyse(setup, "planned").dry
    d = int(np.max(np.atleast_1d(getattr(setup.sensor, "latency", 0)))) if setup.sensor is not None else 0
    nom = nominal_run(setup, dry.rates, d)
    assert nom.delay == (3 if "latency" in where else 0)
    tb = causal_funnel(setup.controller, nom, 0.0, 0.0)
    assert tb.ok, tb.reason
    chk = funnel_tube(setup.controller, nom, 0.0, 0.0, guess=tb.boxes * (1.0 + 1e-9), passes=1)
    assert chk.ok, chk.reason


@pytest.mark.slow
def test_a_funnel_without_the_remainder_is_caught():
    """The deliberately wrong variant (remainder dropped: the linear propagation plus the floating point) gives
    smaller boxes, 3.7 mm against 6.1 mm at 1.25 mm / 5 mrad; the global induction over them does not close (the
    first step already leaves them): the remainder is what makes the funnel a proof."""
    from toolkit.verify.funnel import funnel_tube

    setup, nom, good = _causal(0.00125, 0.005)
    _, _, bad = _causal(0.00125, 0.005, remainder=False)
    assert bad.ok and np.max(bad.radius) < 0.75 * np.max(good.radius)
    chk = funnel_tube(setup.controller, nom, 0.00125, 0.005, guess=bad.boxes, passes=1)
    assert not chk.ok and "does not close" in chk.reason, chk.reason


@pytest.mark.slow
def test_attacks_at_the_largest_certified_bound_stay_inside_the_causal_funnel():
    """1.8 mm / 9 mrad / 1 sample (certified by the causal induction): the constant corner biases, the square waves
    and the greedy adversary in the real loop stay inside the funnel and collide nowhere. Measured: the greedy
    adversary reaches 3.4 mm and 53 mrad, the funnel 7.2-14.7 mm and 56-144 mrad (ratio 4.3: the box remainder,
    not the clearance, limits the certificate)."""
    from toolkit.verify.robust import MeasurementBound

    setup, dry = _exp2()
    res = _attacks().attack(setup, dry, MeasurementBound(0.0018, 0.009, 1))
    assert all(out == 0 and not hit for _, _, out, hit in res["runs"]), res["runs"]
    assert 1.0 <= res["ratio"] < 20.0, res["ratio"]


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
    assert "blows up" in r.funnel.reason and "at t = " in r.funnel.reason, r.funnel.reason
    assert r.funnel.margins["eps_p"] is None and r.funnel.smallest_margin is None


def test_a_radius_or_speed_that_is_not_a_number_fails_the_pairs_and_names_the_robot():
    """NaN slips through every comparison (NaN < x is False): a funnel radius or speed bound that is not finite must
    fail the pair check with the robot's name, never pass as a margin (review of the causal funnel, F1)."""
    from types import SimpleNamespace

    from toolkit.verify.funnel_fleet import pair_margin

    K = 50
    pose = np.zeros((K + 1, 3, 2))
    pose[:, 0, 1] = 1.0  # two robots parked 1 m apart
    nom = SimpleNamespace(pose=pose, T=0.04)
    ok = SimpleNamespace(radius=np.full((K + 1, 2), 0.01), speed=np.zeros((K, 2)))
    assert pair_margin(nom, ok, 0.07, ["a", "b"]) == (None, "")  # no pair within reach of the other: no margin
    near = SimpleNamespace(pose=pose * 0.08, T=0.04)  # 8 cm apart: within reach, margin 0.08 - 0.02 - 0.07
    m, why = pair_margin(near, ok, 0.07, ["a", "b"])
    assert m == pytest.approx(0.08 - 0.02 - 0.07, abs=1e-12) and "robots a and b" in why
    for field, shape in (("radius", (K + 1, 2)), ("speed", (K, 2))):
        bad = np.array(getattr(ok, field))
        bad[K // 2, 1] = np.nan
        tube = SimpleNamespace(**{**vars(ok), field: bad})
        m, why = pair_margin(nom, tube, 0.07, ["a", "b"])
        assert m == -np.inf and "robot b" in why and "not finite" in why, (field, m, why)


@pytest.mark.slow
def test_the_causal_funnel_blows_up_on_a_radius_that_is_not_a_number(monkeypatch):
    """A NaN in the radius the pairs read (with a finite hull) is a blow-up, not a proven sample (review, F1)."""
    from toolkit.verify import funnel_causal, zonotope
    from toolkit.verify.funnel import nominal_run

    setup, dry = _exp2()
    nom = nominal_run(setup, dry.rates, 1)
    real = zonotope.Zonotope.advance

    def poisoned(self, *a, **kw):
        hull, radius = real(self, *a, **kw)
        if radius.shape[0] > 3:
            radius = radius.copy()
            radius[3, 0] = np.nan
        return hull, radius

    monkeypatch.setattr(zonotope.Zonotope, "advance", poisoned)
    tb = funnel_causal.causal_funnel(setup.controller, nom, 0.0005, 0.002)
    assert not tb.ok and "blows up" in tb.reason, tb.reason


@pytest.mark.slow
def test_a_guess_below_the_start_box_is_raised_to_it():
    """The global induction checks its guess from sample 1 on; sample 0's box is delta_0's, the verified start: a guess
    below it (here 0) must not let the induction close on a smaller set (review, F2). With the guess's sample 0 at
    zero the funnel is the funnel of the same guess with the start box there."""
    from toolkit.verify.funnel import _base, funnel_tube

    setup, nom, tb = _causal(0.0005, 0.002)
    start = _base(setup.controller, nom)[4]
    g = np.array(tb.boxes) * (1.0 + 1e-9)
    zero, at_start = g.copy(), g.copy()
    zero[0] = 0.0
    at_start[0] = start.T
    a = funnel_tube(setup.controller, nom, 0.0005, 0.002, guess=zero, passes=1)
    b = funnel_tube(setup.controller, nom, 0.0005, 0.002, guess=at_start, passes=1)
    assert a.ok == b.ok and np.array_equal(a.radius, b.radius) and np.array_equal(a.heading, b.heading)
