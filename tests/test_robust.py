"""The robust tube of the sampled-data loop (toolkit.verify.robust) and its claims (derivations.robust).

The adversary of tests/data/redteam_robust.py (written from the paper alone) attacks the tubes; each term of the
bound is pinned by a test that fails when the term is dropped or halved.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.model.unicycle import tracking_error, zoh_step
from toolkit.verify.robust import (
    LawBounds,
    MeasurementBound,
    ReferenceIntervals,
    TubeStatus,
    gaussian_bound,
    measurement_error,
    robust_tube,
    sup_sector,
)

sys.path.insert(0, str(Path(__file__).parent / "data"))
import redteam_robust as rt  # noqa: E402

PAPER = Kostic2009.paper_experiment()
LAW = LawBounds.from_controller(PAPER)
T = 0.04


def _held(ref):
    return ReferenceIntervals.held(T, ref.v_ref[:-1, None], ref.omega_ref[:-1, None])


# ------------------------------------------------------------------ step 3: the sup in closed form
@pytest.mark.parametrize("sat", ["tanh", "rational"])
def test_sup_sector_bounds_the_brute_force_sup_and_is_close(sat):
    rng = np.random.default_rng(1)
    ratios = []
    for _ in range(400):
        delta, k, c, cap = rng.uniform(0, 0.2), rng.uniform(1e-3, 0.2), rng.choice([0.5, 20.0]), rng.uniform(0, 1)
        z = np.linspace(0, cap, 40001)
        s = np.tanh(c * z) if sat == "tanh" else c * z / np.sqrt(1 + (c * z) ** 2)
        brute = float(np.max(z * np.maximum(delta - k * s, 0)))
        bound = float(sup_sector(delta, k, c, sat, cap))
        assert bound >= brute - 1e-15
        if brute > 1e-9:
            ratios.append(bound / brute)
    # a bound, and not a loose one: the chord of a concave sigma; a factor 1/4 -> 1/8 would fail above
    assert np.median(ratios) < 1.5


def test_sup_sector_is_zero_without_a_deviation():
    assert float(sup_sector(0.0, 0.05, 20.0, "tanh", 0.1)) == 0.0


# ------------------------------------------------------------------ step 2a: the measurement error, each term
def _measured_error(d, eps_p, eps_th, v, w, e0):
    """A robot driving (v, w) for d samples from a pose with error e0; measured = the capture d samples back."""
    x, y, th = 0.0, 0.0, 0.3
    past = [(x, y, th)]
    for _ in range(d):
        x, y, th = (float(a) for a in zoh_step(np.float64(x), np.float64(y), np.float64(th), v, w, T))
        past.append((x, y, th))
    # the reference is placed so that the true error now is e0
    c, s = np.cos(th), np.sin(th)
    xr, yr, thr = x + c * e0[0] - s * e0[1], y + s * e0[0] + c * e0[1], th + e0[2]
    xc, yc, thc = past[0]
    cm, sm = np.cos(thc), np.sin(thc)
    meas = (xc - eps_p * cm, yc - eps_p * sm, thc - eps_th)  # noise against the captured heading
    e_true = tracking_error(x, y, th, xr, yr, thr)
    e_hat = tracking_error(*meas, xr, yr, thr)
    return np.array(e_hat) - np.array(e_true)


@pytest.mark.parametrize("d", [0, 1, 3])
def test_measurement_error_bound_holds_and_is_attained_along_the_motion(d):
    eps_p, v = 0.003, 0.08
    diff = _measured_error(d, eps_p, 0.0, v, 0.0, (0.0, 0.0, 0.0))
    K = 5
    vb, wb = np.full((K, 1), v), np.zeros((K, 1))
    mx, my, mxy, mth = measurement_error(MeasurementBound(eps_p, 0.0, d), T, vb, wb, np.zeros((K, 1)))
    k = K - 1  # a sample with the full window behind it
    assert abs(diff[0]) <= mx[k, 0] + 1e-15
    # attained: straight motion along the heading and noise along it give exactly eps_p + d T v
    assert abs(diff[0]) == pytest.approx(eps_p + d * T * v, rel=1e-12)
    # halving the noise term or dropping the delay term breaks the bound
    half = measurement_error(MeasurementBound(eps_p / 2, 0.0, d), T, vb, wb, np.zeros((K, 1)))[0]
    assert abs(diff[0]) > half[k, 0]
    if d:
        nodelay = measurement_error(MeasurementBound(eps_p, 0.0, 0), T, vb, wb, np.zeros((K, 1)))[0]
        assert abs(diff[0]) > nodelay[k, 0]


def test_measurement_error_rotation_and_heading_terms():
    e0, eps_th, w, d = (0.02, 0.0, 0.0), 0.02, 1.0, 2
    diff = _measured_error(d, 0.0, eps_th, 0.0, w, e0)
    K = 4
    rho = np.full((K, 1), 0.02)
    mx, my, mxy, mth = measurement_error(MeasurementBound(0.0, eps_th, d), T, np.zeros((K, 1)), np.full((K, 1), w), rho)
    assert abs(diff[2]) <= mth[-1, 0] + 1e-15 and abs(diff[2]) == pytest.approx(eps_th + d * T * w, rel=1e-12)
    assert np.hypot(diff[0], diff[1]) <= mxy[-1, 0] + 1e-15
    # without the rotation term (rho = 0) the bound of y_e is broken by the turn alone
    no_rot = measurement_error(MeasurementBound(0.0, eps_th, d), T, np.zeros((K, 1)), np.full((K, 1), w), 0 * rho)
    assert abs(diff[1]) > no_rot[1][-1, 0]


# ------------------------------------------------------------------ steps 1-4 against the adversary
ADV = ("greedy", "random_boundary", "constant", "delay_flip", "rest_zigzag")


@pytest.mark.parametrize(
    ("ref", "e0", "eps"),
    [
        pytest.param(
            rt.line_arc_line(T=T, v=0.05, radius=0.2, line=0.05, rest=0.5),
            (0.01, 0.01, 0.1),
            (0.0005, 0.002, 0),
            marks=pytest.mark.slow,
        ),
        (rt.at_rest(T, 3.0), (0.002, 0.002, 0.02), (0.001, 0.005, 1)),
        (rt.at_rest(T, 3.0), (0.01, 0.01, 0.1), (0.002, 0.01, 2)),
    ],
)
def test_adversary_never_pushes_V_above_the_robust_tube(ref, e0, eps):
    V0 = float(rt.lyapunov(np.array(e0)))
    tube = robust_tube(LAW, MeasurementBound(*eps), _held(ref), np.array([V0]))
    assert tube.status == (TubeStatus.BOUNDED,)
    res = rt.adversary(ref, rt.Gains.from_toolkit(PAPER), T, eps[0], eps[1], eps[2], e0, strategies=ADV)
    traj = rt.replay(res)
    Vb = tube.V_bar[:, 0]
    assert np.all(traj.V <= Vb * (1 + 1e-12))
    assert np.all(traj.V_between.max(axis=1) <= Vb[1:] * (1 + 1e-12))  # between samples: V_bar[k+1] bounds it
    assert not rt.breaks(float(Vb[-1]), res)


@pytest.mark.parametrize(("delay", "factor"), [(0, 1.0), pytest.param(1, 0.5, marks=pytest.mark.slow)])
def test_adversary_breaks_a_wrong_bound(delay, factor):
    """The delay ignored, or the noise term halved: the adversary finds a sequence above the claimed level."""
    ref = rt.line_arc_line(T=T, v=0.05, radius=0.2, line=0.05, rest=0.5)
    e0, eps_p, eps_th, d = (0.0, 0.0, 0.0), 0.002, 0.01, 1
    res = rt.adversary(ref, rt.Gains.from_toolkit(PAPER), T, eps_p, eps_th, d, e0, strategies=ADV)
    vmax = float(ref.v_ref.max())
    wrong = rt.naive_tube_level(e0, eps_p, eps_th, delay=delay, T=T, v_ref_max=vmax, noise_factor=factor)
    assert rt.breaks(wrong, res)
    right = rt.naive_tube_level(e0, eps_p, eps_th, delay=d, T=T, v_ref_max=vmax)
    assert wrong < right  # the wrong one drops a term of the naive level


def test_tube_grows_with_noise_and_latency_and_is_flat_without_them_at_rest():
    ref = rt.at_rest(T, 3.0)
    V0 = np.array([float(rt.lyapunov(np.array((0.01, 0.0, 0.05))))])
    still = robust_tube(LAW, MeasurementBound(0.0, 0.0, 0), _held(ref), V0)
    noisy = robust_tube(LAW, MeasurementBound(0.001, 0.005, 0), _held(ref), V0)
    late = robust_tube(LAW, MeasurementBound(0.001, 0.005, 1), _held(ref), V0)
    assert still.V_bar[-1, 0] < noisy.V_bar[-1, 0] < late.V_bar[-1, 0]
    assert np.all(np.diff(noisy.V_bar[:, 0]) > 0)  # V (19) is not strict: the bound grows with time


def test_gaussian_bound_probability():
    eps_p, eps_th, p = gaussian_bound(0.001, 0.01, 6.0, 4 * 1875)
    assert (eps_p, eps_th) == (0.006, 0.06)
    assert p == pytest.approx(1 - 4 * 1875 * (np.exp(-18) + 1.973e-9), rel=1e-6)
    z = np.random.default_rng(0).standard_normal((200000, 2))
    assert np.mean(np.hypot(z[:, 0], z[:, 1]) > 2.0) == pytest.approx(np.exp(-2.0), abs=3e-3)


def test_bad_inputs_name_the_field():
    from toolkit.errors import ParameterError

    with pytest.raises(ParameterError, match="eps_p"):
        MeasurementBound(-1.0)
    with pytest.raises(ParameterError, match="delay"):
        MeasurementBound(0.0, 0.0, 1.5)


# ------------------------------------------------------------------ the claims
@pytest.mark.slow
def test_robust_claims_hold_for_the_paper_law():
    from derivations.robust import robust_claims

    cl = robust_claims(PAPER, "paper-32")
    stated = ("robust-comparison", "robust-strict-comparison")  # statements with their float64 assumption
    assert [c.verdict.value for c in cl if c.id not in stated] == ["holds"] * (len(cl) - len(stated))
    assert {c.id for c in cl} >= {"paper-32/robust-strict-identity", "robust-strict-terms", "robust-strict-matrix"}


def test_identity_claim_fails_when_the_law_and_V_disagree():
    from derivations.robust import claim_identity

    wrong = dataclasses.replace(PAPER, k_y=12.0)

    class Mixed:  # the law of k_y = 12, the V and dissipation of k_y = 11
        def __init__(self):
            self.k_y, self.k_xy = PAPER.k_y, PAPER.k_xy

        def __call__(self, *a, **k):
            return wrong(*a, **k)

        def lyapunov(self, *a, **k):
            return PAPER.lyapunov(*a, **k)

        def dissipation(self, *a, **k):
            return PAPER.dissipation(*a, **k)

    assert claim_identity(Mixed(), "mixed").verdict.value == "fails"


# ------------------------------------------------------------------ the fleet certificate on a plan
@pytest.mark.slow
def test_fleet_certificate_of_paper_exp2_on_its_plan():
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.robust_fleet import RobustStatus, robust_certificate
    from toolkit.verify.safety import analyse

    sc = dataclasses.replace(load_scenario("paper-exp2"), method="planned")
    aligned = dataclasses.replace(sc, robots=tuple(dataclasses.replace(r, offset=(0.0, 0.0, 0.0)) for r in sc.robots))
    setup = aligned.setup()
    rep = analyse(setup, "planned")
    exact = robust_certificate(setup, rep.dry, MeasurementBound(0.0, 0.0, 0))
    assert exact.status is RobustStatus.CERTIFIED and exact.smallest_margin > 0
    assert 0 < exact.margins["eps_p"] < 0.002 and exact.margins["delay"] == 0
    camera = robust_certificate(setup, rep.dry, MeasurementBound(0.002, 0.01, 1), steps=4)
    assert camera.status is RobustStatus.NOT_CERTIFIED and "robot" in camera.reason
    # the scenario's own 3 cm offsets: V (19) is not strict, the comparison has no bound on 75 s
    rep3 = analyse(sc.setup(), "planned")
    assert robust_certificate(sc.setup(), rep3.dry, MeasurementBound(), steps=2).status is RobustStatus.NOT_CERTIFIED
