"""The strict tube of toolkit.verify.robust_strict: each term of dU/dt <= -z'Mz + b'z pinned by brute force, the exact
matrix decision, the tube against the red team's adversary (samples and between), and the growth at rest."""

from __future__ import annotations

import functools
import sys
from pathlib import Path

import numpy as np
import pytest

from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.model.unicycle import error_dynamics
from toolkit.verify.robust import LawBounds, MeasurementBound, ReferenceIntervals
from toolkit.verify.robust_strict import (
    StrictRegion,
    StrictStatus,
    best_strict_tube,
    positive_definite,
    strict_matrices,
    strict_rate,
    strict_tube,
)

sys.path.insert(0, str(Path(__file__).parent / "data"))
import redteam_robust as rt  # noqa: E402

PAPER = Kostic2009.paper_experiment()
LAW = LawBounds.from_controller(PAPER)
T = 0.04
ADV = ("greedy", "random_boundary", "constant", "delay_flip", "rest_zigzag")


@functools.lru_cache(maxsize=8)
def _attack(e0, eps):
    """The red team's adversary on the line-arc-line reference (cached: two tests attack the same loop)."""
    ref = rt.line_arc_line(T=T, v=0.05, radius=0.2, line=0.3, rest=0.5)
    res = rt.adversary(ref, rt.Gains.from_toolkit(PAPER), T, eps[0], eps[1], eps[2], e0, strategies=ADV)
    return ref, rt.replay(res)


def _held(ref):
    return ReferenceIntervals.held(T, ref.v_ref[:-1, None], ref.omega_ref[:-1, None])


# ------------------------------------------------------------------ the exact decision
def test_positive_definite_is_exact_at_the_boundary():
    rng = np.random.default_rng(3)
    for _ in range(200):
        A = rng.normal(size=(3, 3))
        A = A @ A.T + rng.uniform(-1, 1) * np.eye(3)
        A = 0.5 * (A + A.T)
        ev = np.linalg.eigvalsh(A)
        if abs(ev[0]) > 1e-9:
            assert positive_definite(A) == (ev[0] > 0)
    # exactly singular (rank 2) in binary: refused; numpy's eigenvalue can come out a few ulp positive
    S = np.array([[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    assert not positive_definite(S)
    assert positive_definite(S + 2.0**-40 * np.eye(3))


# ------------------------------------------------------------------ dU/dt <= -z'Mz + b'z on B, each term pinned
RANGES = {"v_lo": 0.03, "v_hi": 0.06, "w_hi": 0.3}


def _ranges():
    v_lo, v_hi, w_hi = RANGES["v_lo"], RANGES["v_hi"], RANGES["w_hi"]
    return {
        "v_lo": v_lo,
        "v_hi": v_hi,
        "kx_lo": LAW.v_max - v_hi,
        "kt_lo": LAW.omega_max - w_hi - LAW.k_y * v_hi,
        "kt_hi": LAW.omega_max - LAW.k_y * v_lo,
        "omega_bar": LAW.omega_max,
    }


def _excess(mats, region, n=400000, seed=0):
    """max over random states in B of dU/dt - (-z'Mz + b'z), with the exact law (15) and rates (4)."""
    rng = np.random.default_rng(seed)
    r, tm, mu = region.r, region.theta_m, region.mu
    ang = rng.uniform(0, 2 * np.pi, n)
    mag = r * rng.uniform(0, 1, n) ** rng.choice([0.5, 3.0], n)
    x, y = mag * np.cos(ang), mag * np.sin(ang)
    th = tm * rng.uniform(-1, 1, n) ** rng.choice([1, 3], n)
    v_r = rng.choice([RANGES["v_lo"], RANGES["v_hi"]], n) * np.where(
        rng.uniform(size=n) < 0.5, 1, rng.uniform(0.5, 1, n)
    )
    v_r = np.clip(v_r, RANGES["v_lo"], RANGES["v_hi"])
    w_r = RANGES["w_hi"] * rng.choice([-1.0, 1.0, 0.0], n)
    dv = rng.choice([0.0, 0.003], n) * rng.choice([-1, 1], n)
    dw = rng.choice([0.0, 0.05], n) * rng.choice([-1, 1], n)
    v, w = PAPER(x, y, th, v_r, w_r)
    ok = np.abs(w + dw) <= mats["omega_bar_used"]
    rates = error_dynamics(x, y, th, v + dv, w + dw, v_r, w_r)
    root = np.sqrt(1 + LAW.k_xy**2 * (x**2 + y**2))
    gx = LAW.k_y * LAW.k_xy * x / root
    gy = LAW.k_y * LAW.k_xy * y / root + mu * th
    gt = th + mu * y
    dU = gx * rates[0] + gy * rates[1] + gt * rates[2]
    z = np.stack([np.abs(x), np.abs(y), np.abs(th)])
    M = mats["M"]
    b = np.stack([LAW.k_y * LAW.k_xy * np.abs(dv), mu * np.abs(dw), np.abs(dw)])
    bound = -np.einsum("in,ij,jn->n", z, M, z) + np.sum(b * z, axis=0)
    return float(np.max((dU - bound)[ok]))


REGION = StrictRegion(r=0.01, theta_m=0.3, mu=2.0, v_lo=0.03)


def _mats():
    m = strict_matrices(LAW, REGION, _ranges())
    m["omega_bar_used"] = LAW.omega_max
    return m


def test_dU_bound_holds_on_B():
    assert _excess(_mats(), REGION) <= 1e-15


@pytest.mark.parametrize(
    "mutant",
    [
        "drop c_xt (mu omega x_e theta_e)",
        "drop c_yt (mu y_e phi_theta)",
        "drop mu v_hi",
        "a_y at root 1",
        "a_x at root 1",
    ],
)
def test_each_term_of_M_is_needed(mutant):
    m = _mats()
    M = m["M"].copy()
    if mutant.startswith("drop c_xt"):
        M[0, 2] = M[2, 0] = 0.0
    elif mutant.startswith("drop c_yt"):
        M[1, 2] = M[2, 1] = 0.0
    elif mutant == "drop mu v_hi":
        M[2, 2] += REGION.mu * RANGES["v_hi"]
    elif mutant == "a_y at root 1":
        M[1, 1] *= m["R"]
    else:
        M[0, 0] *= m["R"]
    m["M"] = M
    assert _excess(m, REGION) > 0, mutant


def test_perturbation_terms_are_needed():
    """Dropping b (the input deviation's terms) breaks the bound: dU/dt exceeds -z'Mz somewhere in B."""
    m = _mats()
    r = np.random.default_rng(1)
    n = 200000
    x, y = r.uniform(-0.007, 0.007, (2, n))
    th = r.uniform(-0.3, 0.3, n)
    v_r, w_r = np.full(n, 0.045), np.zeros(n)
    dv, dw = 0.003 * np.sign(x), 0.05 * np.sign(th + REGION.mu * y)
    v, w = PAPER(x, y, th, v_r, w_r)
    rates = error_dynamics(x, y, th, v - dv, w - dw, v_r, w_r)
    root = np.sqrt(1 + LAW.k_xy**2 * (x**2 + y**2))
    mu = REGION.mu
    dU = (LAW.k_y * LAW.k_xy * x / root) * rates[0] + (LAW.k_y * LAW.k_xy * y / root + mu * th) * rates[1]
    dU = dU + (th + mu * y) * rates[2]
    z = np.abs(np.stack([x, y, th]))
    assert np.max(dU + np.einsum("in,ij,jn->n", z, m["M"], z)) > 0


def test_rate_is_decided_exactly_and_refused_beyond_lambda_max():
    m = _mats()
    lam, Q = strict_rate(m, 0.5)
    assert lam > 0 and Q is not None
    N = m["M"] - lam * m["P_hi"]
    assert np.all(np.linalg.eigvalsh(Q - np.linalg.inv(N)) > 0)
    assert strict_rate(m, 1.02)[1] is None  # past lambda_max N is indefinite: refused


# ------------------------------------------------------------------ the tube against the adversary
@pytest.mark.parametrize(
    ("e0", "eps"),
    [
        pytest.param((0.005, 0.005, 0.05), (0.0002, 0.001, 0), marks=pytest.mark.slow),
        pytest.param((0.01, 0.01, 0.1), (0.0005, 0.002, 0), marks=pytest.mark.slow),
        pytest.param((0.0, 0.0, 0.0), (0.0005, 0.002, 0), marks=pytest.mark.slow),
    ],
)
def test_adversary_never_leaves_the_strict_tube(e0, eps):
    ref, traj = _attack(e0, eps)
    V0 = float(rt.lyapunov(np.array(e0)))
    tube = best_strict_tube(LAW, MeasurementBound(*eps), _held(ref), 0, V0)
    assert tube.status is StrictStatus.BOUNDED and tube.moving.any() and tube.lam > 0
    assert np.all(traj.V[1:] <= tube.V_eq * (1 + 1e-12))
    assert np.all(traj.V_between.max(axis=1) <= tube.V_eq * (1 + 1e-12))


def test_adversary_breaks_a_strict_tube_with_half_the_noise():
    """A deliberately wrong strict tube (computed for half the declared noise) is broken by the adversary."""
    eps = (0.0005, 0.002, 0)
    ref, traj = _attack((0.0, 0.0, 0.0), eps)
    seen = np.maximum(traj.V[1:], traj.V_between.max(axis=1))
    wrong = best_strict_tube(LAW, MeasurementBound(0.5 * eps[0], 0.5 * eps[1], 0), _held(ref), 0, 0.0)
    assert wrong.bounded and np.any(seen > wrong.V_eq)
    right = best_strict_tube(LAW, MeasurementBound(*eps), _held(ref), 0, 0.0)
    assert right.bounded and np.all(seen <= right.V_eq * (1 + 1e-12))


def test_applied_omega_is_bounded_on_B():
    """|omega_k| <= omega_held (the bound of the term mu omega x_e theta_e on B) by brute force on the measured error
    within the box grown by the measurement error, attained within 10 % (root and tanh); (14) is far looser."""
    from toolkit.verify.robust import deviation_bounds

    r, tm, eps = 0.02, 0.3, MeasurementBound(0.002, 0.02, 0)
    refs = ReferenceIntervals.held(T, np.array([[0.05]]), np.array([[0.2]]))
    dev = deviation_bounds(LAW, eps, refs, None, (r, tm))
    rng = np.random.default_rng(5)
    n = 200000
    ang, mag = rng.uniform(0, 2 * np.pi, n), (r + eps.eps_p) * np.sqrt(rng.uniform(0, 1, n))
    th = (tm + eps.eps_theta) * rng.uniform(-1, 1, n)
    _, w = PAPER(mag * np.cos(ang), mag * np.sin(ang), th, 0.05, 0.2)
    bound = float(dev["omega_held"][0, 0])
    assert np.max(np.abs(w)) <= bound and np.max(np.abs(w)) > 0.9 * bound
    assert bound < 0.6 * float(LAW.input_bounds(0.05, 0.2)[1])


def test_strict_tube_forgets_the_initial_error():
    """Without noise the U-bound decays on the moving samples (V (19) alone can only stay or grow)."""
    ref = rt.line_arc_line(T=T, v=0.05, radius=0.2, line=0.3, rest=0.5)
    V0 = float(rt.lyapunov(np.array((0.01, 0.01, 0.1))))
    tube = best_strict_tube(LAW, MeasurementBound(), _held(ref), 0, V0)
    k = np.flatnonzero(tube.moving)
    assert tube.bound[k[-1] + 1] < 0.8 * tube.bound[k[0]]


def test_growth_at_rest_is_needed():
    """At rest U is not strict: the zigzag drifts y_e, so a bound that does not grow (V_bar = V0) is broken."""
    ref = rt.at_rest(T, 10.0)
    eps = (0.001, 0.005, 0)
    tube = strict_tube(LAW, MeasurementBound(*eps), _held(ref), 0, 0.0, StrictRegion(0.03, 0.5, 0.0, np.inf))
    assert tube.status is StrictStatus.BOUNDED and not tube.moving.any()
    res = rt.adversary(ref, rt.Gains.from_toolkit(PAPER), T, eps[0], eps[1], eps[2], (0.0, 0.0, 0.0), strategies=ADV)
    traj = rt.replay(res)
    assert traj.V.max() > 0.0  # the flat bound V0 = 0 is broken
    assert np.all(traj.V[1:] <= tube.V_eq * (1 + 1e-12))  # the growing one holds


def test_tube_outside_its_region_is_refused():
    ref = rt.line_arc_line(T=T, v=0.05, radius=0.2, line=0.3, rest=0.5)
    V0 = float(rt.lyapunov(np.array((0.01, 0.01, 0.1))))
    tight = StrictRegion(r=0.005, theta_m=0.05, mu=1.0, v_lo=0.025)
    assert strict_tube(LAW, MeasurementBound(), _held(ref), 0, V0, tight).status is StrictStatus.LEAVES_REGION


def test_strict_identity_claim_fails_when_the_law_and_U_disagree():
    import dataclasses

    from derivations.robust_strict import claim_strict_identity

    assert claim_strict_identity(PAPER, "paper-32").verdict.value == "holds"
    wrong = dataclasses.replace(PAPER, k_y=12.0)

    class Mixed:  # the law of k_y = 12, V and the dissipation of k_y = 11
        k_y, k_xy = PAPER.k_y, PAPER.k_xy
        saturation_theta = PAPER.saturation_theta
        c_theta = PAPER.c_theta

        def __call__(self, *a, **k):
            return wrong(*a, **k)

        def gains(self, *a, **k):
            return PAPER.gains(*a, **k)

        def lyapunov(self, *a, **k):
            return PAPER.lyapunov(*a, **k)

        def dissipation(self, *a, **k):
            return PAPER.dissipation(*a, **k)

    assert claim_strict_identity(Mixed(), "mixed").verdict.value == "fails"
