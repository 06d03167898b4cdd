"""Sample-time bound: closed forms at rest, agreement with finite differences and with the continuous loop."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit import Kostic2009
from toolkit.analysis.interop import linearize_closed_loop
from toolkit.controllers.base import ConstantGain
from toolkit.errors import ParameterError
from toolkit.model.unicycle import tracking_error, zoh_step
from toolkit.verify.sampling import T_MIN, BoundStatus, discrete_linearisation, sample_time_bound, spectral_radius
from toolkit.verify.sampling_fleet import fleet_sample_time


def test_rest_closed_form_for_the_paper_controller(paper_controller):
    # x_e+ = (1 - T k_x c_x) x_e with k_x c_x = 0.1 * 20 = 2 /s: the loop breaks at T = 1 s.
    b = sample_time_bound(paper_controller, 0.0, 0.0)
    assert b.status is BoundStatus.FOUND and b.at_rest
    assert abs(b.t_star - 1.0) < 1e-8 and b.rest_closed_form == 1.0
    T = 0.37
    A = discrete_linearisation(paper_controller, 0.0, 0.0, T)
    assert np.allclose(A, np.diag([1 - T * 2.0, 1.0, 1 - T * 1.0]), atol=1e-14, rtol=0)


@settings(max_examples=15, deadline=None)
@given(c_x=st.floats(1.0, 40.0), c_theta=st.floats(0.1, 3.0))
def test_rest_bound_is_two_over_the_fastest_gain(c_x, c_theta):
    c = Kostic2009(k_y=11.0, k_xy=20.0, c_x=c_x, c_theta=c_theta, v_max=0.1, omega_max=2.0)
    b = sample_time_bound(c, 0.0, 0.0, rtol=1e-10)
    assert math.isclose(b.t_star, 2.0 / max(0.1 * c_x, 2.0 * c_theta), rel_tol=1e-8)


def _one_step_error(ctrl, e, v_ref, w_ref, T):
    """The nonlinear map F_T with NumPy (independent of the CasADi graph): robot at the origin, reference at e."""
    v, w = ctrl(np.array([e[0]]), np.array([e[1]]), np.array([e[2]]), v_ref, w_ref)
    p = zoh_step(0.0, 0.0, 0.0, v, w, T)
    r = zoh_step(e[0], e[1], e[2], v_ref, w_ref, T)
    return np.array([float(np.squeeze(q)) for q in tracking_error(*p, *r)])


def test_jacobian_matches_central_differences_of_the_nonlinear_step(paper_controller):
    for v_ref, w_ref, T in [(0.05, 0.1, 0.3), (0.08, -0.2, 0.9), (0.02, 0.0, 1.5)]:
        A = discrete_linearisation(paper_controller, v_ref, w_ref, T)
        h = 1e-6
        fd = np.column_stack(
            [
                (
                    _one_step_error(paper_controller, h * np.eye(3)[j], v_ref, w_ref, T)
                    - _one_step_error(paper_controller, -h * np.eye(3)[j], v_ref, w_ref, T)
                )
                / (2 * h)
                for j in range(3)
            ]
        )
        assert np.max(np.abs(A - fd)) < 1e-7


def test_small_T_is_first_order_close_to_the_continuous_linearisation(paper_controller):
    Ac = linearize_closed_loop(paper_controller, 0.05, 0.1).A
    errs = []
    for T in (1e-2, 5e-3):
        Ad = discrete_linearisation(paper_controller, 0.05, 0.1, T)
        errs.append(np.max(np.abs((Ad - np.eye(3)) / T - Ac)))
    assert errs[1] < 0.6 * errs[0] and errs[1] < 0.05  # O(T): halving T halves the gap


def test_bound_is_the_first_crossing_over_the_grid(paper_controller):
    b = sample_time_bound(paper_controller, 0.09, 0.5)
    assert b.status is BoundStatus.FOUND and b.t_star < 1.0  # a moving point breaks before rest does
    assert spectral_radius(paper_controller, b.v_ref, b.omega_ref, b.t_star * (1 + 1e-6)) >= 1.0 - 1e-9
    # Below T* every grid point converges (checked on a coarse subset of T).
    for T in np.linspace(0.01, b.t_star * 0.999, 7):
        assert all(
            spectral_radius(paper_controller, v, w, T) < 1.0
            for v in np.linspace(0, 0.09, 5)
            for w in np.linspace(-0.5, 0.5, 5)
            if (v, w) != (0.0, 0.0)
        )


# ------------------------------------------------------------ an independent oracle: finite differences + numpy
def _fd_radius(ctrl, v_ref, w_ref, T, h=1e-6):
    """Spectral radius of a central-difference Jacobian of the NumPy one-step map, by numpy.linalg.eigvals.

    At rest the y_e mode (eigenvalue exactly 1, the lateral error is not controlled) is left out.
    """
    A = np.column_stack(
        [
            (
                _one_step_error(ctrl, h * np.eye(3)[j], v_ref, w_ref, T)
                - _one_step_error(ctrl, -h * np.eye(3)[j], v_ref, w_ref, T)
            )
            / (2 * h)
            for j in range(3)
        ]
    )
    if v_ref == 0 and w_ref == 0:
        A = A[np.ix_([0, 2], [0, 2])]
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def _fd_t_star(ctrl, v_ref, w_ref, step=0.01, iters=40):
    """First T where the finite-difference radius reaches 1: a uniform scan, then bisection."""
    lo, hi = 0.0, step
    while _fd_radius(ctrl, v_ref, w_ref, hi) < 1.0:
        lo, hi = hi, hi + step
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _fd_radius(ctrl, v_ref, w_ref, mid) < 1.0 else (lo, mid)
    return lo


# T* from a 40-digit mpmath finite-difference Jacobian of the exact one-step map (written apart from the toolkit):
# rest 1 s (closed form 2 / (k_x c_x)), turns on the spot at 0.5 / 1 / 1.5 / 1.7 rad/s, lines at 0.08 / 0.09 m/s.
MPMATH_T_STAR = {
    (0.0, 0.0): 1.0,
    (0.0, 0.5): 0.9799146525,
    (0.0, 1.0): 0.927295218,
    (0.0, 1.5): 0.8580014784,
    (0.0, 1.7): 0.8288165462,
    (0.08, 0.0): 0.7954545455,
    (0.09, 0.0): 0.5667789001,
}


@pytest.mark.parametrize("point", sorted(MPMATH_T_STAR))
def test_t_star_agrees_with_an_independent_eigenvalue_computation(paper_controller, point):
    v, w = point
    b = sample_time_bound(paper_controller, v, w, grid=(2, 1)) if w == 0 else None
    got = fleet_sample_time(paper_controller, ["r"], [0.0, 0.04], [[0.0], [v]], [[0.0], [w]], 0.04).robots[0]
    if (v, w) != (0.0, 0.0):
        assert (got.v_ref, got.omega_ref) == (v, w)  # the moving point binds, not rest
    assert got.t_star == pytest.approx(MPMATH_T_STAR[point], rel=1e-8)
    assert got.t_star == pytest.approx(_fd_t_star(paper_controller, v, w), rel=1e-6)
    assert got.t_star <= MPMATH_T_STAR[point] * (1 + 1e-9)  # rounded down, never up
    if b is not None:
        assert b.t_star == pytest.approx(MPMATH_T_STAR[point], rel=1e-8)
    # Below T* the independent radius is < 1, just above it is >= 1.
    assert _fd_radius(paper_controller, v, w, got.t_star * (1 - 1e-6)) < 1.0
    assert _fd_radius(paper_controller, v, w, got.t_star * (1 + 1e-5)) >= 1.0


def test_spectral_radius_matches_numpy_on_the_finite_difference_jacobian(paper_controller):
    for v, w, T in [(0.0, 1.2, 0.3), (0.05, 0.4, 0.7), (0.09, -0.3, 0.2), (0.0, 0.0, 0.6), (0.03, 1.0, 1.1)]:
        assert spectral_radius(paper_controller, v, w, T) == pytest.approx(
            _fd_radius(paper_controller, v, w, T), abs=1e-8
        )


def test_at_two_over_kx_cx_exactly_the_rest_mode_is_at_minus_one_and_t_star_is_below(paper_controller):
    A = discrete_linearisation(paper_controller, 0.0, 0.0, 1.0)
    assert A[0, 0] == -1.0  # 1 - T k_x c_x at T = 1 s
    b = sample_time_bound(paper_controller, 0.0, 0.0)
    lo, hi = b.t_bracket
    assert b.t_star == lo < 1.0 <= hi and hi - lo <= 1e-9 * hi
    assert spectral_radius(paper_controller, 0.0, 0.0, b.t_star) < 1.0  # T* itself is verified convergent
    f = fleet_sample_time(paper_controller, ["a"], [0.0, 1.0], [[0.0], [0.0]], [[0.0], [0.0]], 1.0)
    assert [h.robots for h in f.hazards()] == [("a",)]  # T = 1 s must not pass: the claim is T < T*


def test_the_search_ends_in_at_most_60_evaluations(paper_controller):
    for args, kw in [((0.0, 0.0), {}), ((0.09, 0.5), {}), ((0.05, 1.7), {}), ((0.09, 0.0), {"kappa_max": 5.0})]:
        for t_max in (20.0, 2.0, 100.0):
            b = sample_time_bound(paper_controller, *args, t_max=t_max, **kw)
            assert 0 < len(b.radius_at) <= 60, (args, t_max, len(b.radius_at))
    c = Kostic2009(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0, k_x=ConstantGain(1e-4))
    b = sample_time_bound(c, 0.0, 0.0, t_max=50.0)  # slow gains: no crossing up to t_max
    assert b.status is BoundStatus.FOUND or b.status is BoundStatus.NOT_FOUND
    assert len(b.radius_at) <= 60


def test_the_box_never_pairs_a_speed_with_a_turn_rate_that_breaks_18c(paper_controller):
    # (0.05, 1.7) has k_theta = 2 - 1.7 - 11 * 0.05 < 0: no reference satisfying (18c) visits it.
    b = sample_time_bound(paper_controller, 0.05, 1.7)
    assert b.status is BoundStatus.FOUND and b.t_star == pytest.approx(MPMATH_T_STAR[(0.0, 1.7)], rel=1e-8)
    V, W = np.meshgrid(np.linspace(0, 0.05, 21), np.linspace(-1.7, 1.7, 21), indexing="ij")
    assert b.excluded == int(np.count_nonzero(2.0 - np.abs(W) - 11.0 * V <= 0))


def test_the_kappa_grid_keeps_omega_ref_nonzero(paper_controller):
    lines = sample_time_bound(paper_controller, 0.09, 1.0, kappa_max=0.0)
    arcs = sample_time_bound(paper_controller, 0.09, 1.0, kappa_max=5.0)
    assert lines.t_star == pytest.approx(MPMATH_T_STAR[(0.09, 0.0)], rel=1e-8) and lines.omega_ref == 0.0
    # The arcs bind at the largest curvature and speed: omega_ref = kappa_max v_ref_max = 0.45 rad/s.
    assert abs(arcs.omega_ref) == pytest.approx(0.45) and arcs.v_ref == pytest.approx(0.09)
    assert arcs.t_star < lines.t_star - 0.1
    assert arcs.t_star == pytest.approx(_fd_t_star(paper_controller, 0.09, 0.45), rel=1e-6)
    capped = sample_time_bound(paper_controller, 0.09, 0.2, kappa_max=5.0)  # omega_ref capped at 0.2, not 0
    assert abs(capped.omega_ref) == pytest.approx(0.2)


@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(v_ref_max=0.1, omega_ref_max=0.0), "v_ref_max"),
        (dict(v_ref_max=0.05, omega_ref_max=0.0, v_ref_min=-0.1), "v_ref_max"),
        (dict(v_ref_max=0.05, omega_ref_max=2.0), "omega_ref_max"),
        (dict(v_ref_max=0.05, omega_ref_max=0.0, v_ref_min=0.06), "v_ref_min"),
        (dict(v_ref_max=-0.01, omega_ref_max=0.0), "v_ref_max"),
    ],
)
def test_the_v_max_and_v_ref_min_guards(paper_controller, kw, field):
    with pytest.raises(ParameterError, match=f"^{field}:"):
        sample_time_bound(paper_controller, **kw)


def test_just_inside_the_limits_is_accepted(paper_controller):
    for kw in (dict(v_ref_max=0.0999, omega_ref_max=0.0), dict(v_ref_max=0.0, omega_ref_max=0.0, v_ref_min=-0.0999)):
        assert sample_time_bound(paper_controller, grid=(3, 3), **kw).t_star > 0


@pytest.mark.parametrize("point", [(0.0, 0.0), (0.0, 1.0), (0.0, 1.5), (0.05, 0.3), (0.09, 0.0)])
def test_convergence_is_monotone_in_T_below_t_star(paper_controller, point):
    # The radius itself is not monotone in T (at rest it falls to a deadbeat minimum at T = 0.5 s and rises),
    # but the set where it is < 1 is the interval (0, T*): every T below converges, T* (1 + 1e-6) does not.
    b = fleet_sample_time(paper_controller, ["r"], [0.0], [[point[0]]], [[point[1]]], 0.04).robots[0]
    Ts = np.linspace(1e-3, b.t_star, 60)
    assert all(spectral_radius(paper_controller, *point, T) < 1.0 for T in Ts)
    assert spectral_radius(paper_controller, *point, b.t_star * (1 + 1e-6)) >= 1.0


def test_t_star_falls_as_the_turn_rate_rises(paper_controller):
    ts = [
        fleet_sample_time(paper_controller, ["r"], [0.0], [[0.0]], [[w]], 0.04).robots[0].t_star
        for w in (0.0, 0.5, 1.0, 1.5, 1.9)
    ]
    assert all(a > b for a, b in zip(ts, ts[1:]))


# ------------------------------------------------------------ fleets: per robot, over the points they visit
def _fleet():
    t = np.arange(6) * 0.04
    V = np.zeros((6, 4))
    W = np.zeros((6, 4))
    V[1:5, 0] = 0.09  # A: a line at 0.09 m/s from 0.04 to 0.16 s
    W[1:4, 1] = [0.5, 1.5, 0.5]  # B: a turn on the spot peaking at 1.5 rad/s at t = 0.08 s
    V[:, 2] = [0, 1e-7, 1e-9, 1e-11, 0, -1e-17]  # C: near rest (round-off and crawling), never a false alarm
    W[2:4, 3] = 2.0  # D: a turn at omega_max: k_theta = 0, no T converges
    return t, V, W


def test_each_robot_gets_its_own_bound_at_the_points_it_visits(paper_controller):
    t, V, W = _fleet()
    f = fleet_sample_time(paper_controller, list("ABC"), t, V[:, :3], W[:, :3], 0.04)
    a, b, c = f.robots
    assert a.t_star == pytest.approx(MPMATH_T_STAR[(0.09, 0.0)], rel=1e-8) and a.binding == ((0.04, 0.16),)
    assert b.t_star == pytest.approx(MPMATH_T_STAR[(0.0, 1.5)], rel=1e-8) and b.binding == ((0.08, 0.08),)
    assert c.t_star == pytest.approx(1.0, rel=1e-8) and c.status is BoundStatus.FOUND
    assert f.binding is a and f.hazards() == [] and f.evaluations <= 60
    # (0.09, 1.5) would have k_theta < 0; no robot visits it, so nothing collapses.
    assert f.t_star > 0.5


def test_the_hazard_names_the_robot_and_the_interval_that_binds(paper_controller):
    t, V, W = _fleet()
    f = fleet_sample_time(paper_controller, list("ABC"), t, V[:, :3], W[:, :3], 0.6)
    (h,) = f.hazards()
    assert h.robots == ("A",) and h.time == pytest.approx(0.04) and "[0.04, 0.16] s" in h.detail
    assert "below 0.5668 s" in h.remedy
    f = fleet_sample_time(paper_controller, list("ABC"), t, V[:, :3], W[:, :3], 0.9)
    assert sorted(h.robots[0] for h in f.hazards()) == ["A", "B"]
    assert "--m-theta" in [h for h in f.hazards() if h.robots == ("B",)][0].remedy


def test_no_sample_time_converges_is_a_clean_hazard_with_a_remedy(paper_controller):
    t, V, W = _fleet()
    f = fleet_sample_time(paper_controller, list("ABCD"), t, V, W, 0.04)
    d = f.robots[3]
    assert d.status is BoundStatus.NO_CONVERGENCE and d.t_star == 0.0 and d.k_theta == 0.0
    (h,) = f.hazards()
    assert h.robots == ("D",) and "no sample time converges" in h.detail and "[0.08, 0.12] s" in h.detail
    assert "omega_turn" in h.remedy and "--m-theta" in h.remedy
    assert f.to_dict()["per_robot"]["D"]["status"] == "no_convergence"


# ------------------------------------------------------------ scenarios with turns on the spot
def _turns_file(tmp_path, m_theta, method="planned", sample_time=0.04):
    import pathlib

    import toolkit

    text = (
        (pathlib.Path(toolkit.__file__).parent / "scenarios" / "builtin" / "warehouse-turns.yaml")
        .read_text()
        .replace("m_theta: 1.0", f"m_theta: {m_theta}")
    )
    text = text.replace("priorities: rules}", f"priorities: rules, method: {method}}}")
    text = text.replace("sample_time: 0.04", f"sample_time: {sample_time}")
    f = tmp_path / f"turns-{m_theta}.cftc.yaml"
    f.write_text(text)
    return f


@pytest.mark.parametrize("m_theta, omega_turn", [(1.0, 1.0), (0.5, 1.5)])
@pytest.mark.slow
def test_check_with_turns_gives_t_star_per_robot_and_no_hazard(tmp_path, m_theta, omega_turn):
    from toolkit.scenarios.schema import load_scenario
    from toolkit.testing.assertions import scenario_checks
    from toolkit.verify.safety import analyse

    f = _turns_file(tmp_path, m_theta)
    sc = load_scenario(str(f))
    rep = analyse(sc.setup(), sc.method)
    st = rep.sample_time
    assert not [h for h in rep.hazards if h.kind.name == "SAMPLE_TIME"]
    assert set(st["per_robot"]) == {"1", "2", "3"} and st["evaluations"] <= 60
    for name, r in st["per_robot"].items():  # every robot's bound is set by its own turn at omega_turn
        assert r["t_star"] == pytest.approx(MPMATH_T_STAR[(0.0, omega_turn)], rel=1e-8), name
        assert (r["v_ref"], abs(r["omega_ref"])) == (0.0, omega_turn) and r["binding"]
    assert sum(line.startswith("  robot ") for line in st["lines"]) == 3
    checks = scenario_checks(str(f)).checks
    assert not [c.id for c in checks if c.id.startswith("hazards::sample-time")]


def test_a_turn_sampled_too_slowly_gives_one_hazard_per_robot_with_its_own_interval(tmp_path):
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.safety import analyse

    # T = 0.9 s: the turns at 1.5 rad/s (T* = 0.858 s) break, the lines at <= 0.06 m/s and rest (T* = 1 s) do not.
    sc = load_scenario(str(_turns_file(tmp_path, 0.5, method="feedback", sample_time=0.9)))
    rep = analyse(sc.setup(), sc.method)
    hz = [h for h in rep.hazards if h.kind.name == "SAMPLE_TIME"]
    per = rep.sample_time["per_robot"]
    # The points are those visited at the sample instants k T: a robot whose samples miss the turn's peak
    # is bound at a lower rate (robot 3 here: 1.2 rad/s, T* = 0.9008 s > T); only robots with T* <= T are named.
    assert sorted(h.robots[0] for h in hz) == sorted(n for n, r in per.items() if not 0.9 < r["t_star"])
    assert {"1", "2"} <= {h.robots[0] for h in hz} and per["3"]["t_star"] > 0.9
    assert all("omega_ref = " in h.detail and "during [" in h.detail and "--m-theta" in h.remedy for h in hz)
    assert len({h.detail.split("during ")[1] for h in hz}) == len(hz)  # each robot's own turn, at its own time
    assert all(rep.sample_time["per_robot"][h.robots[0]]["failing"] for h in hz)


# ------------------------------------------------------------ an exact oracle: the ZOH discretisation by expm
# For constant references the error (3) obeys e' = A e + B du with A = [[0, w_r, 0], [-w_r, 0, v_r], [0, 0, 0]],
# B = [[-1, 0], [0, 0], [0, -1]] (du = u - u_ref), and (15) linearised at e = 0 is du = K e with
# K = [[k_x c_x, 0, 0], [0, k_y k_xy v_r, k_theta c_theta]] (tanh: phi'(0) = k c). The inputs held over [0, T]
# give e_{k+1} = (Phi + Gamma K) e_k, [[Phi, Gamma], [0, I]] = expm([[A, B], [0, 0]] T): scipy, not CasADi.
def _zoh_oracle(ctrl, v_ref, w_ref, T):
    """A_d at one T (a float) or at every T of an array (shape (..., 3, 3))."""
    from scipy.linalg import expm

    kx, kth = (float(g) for g in ctrl.gains(v_ref, w_ref))
    M = np.zeros((5, 5))
    M[:3, :3] = [[0.0, w_ref, 0.0], [-w_ref, 0.0, v_ref], [0.0, 0.0, 0.0]]
    M[:3, 3:] = [[-1.0, 0.0], [0.0, 0.0], [0.0, -1.0]]
    K = np.array([[kx * ctrl.c_x, 0.0, 0.0], [0.0, ctrl.k_y * ctrl.k_xy * v_ref, kth * ctrl.c_theta]])
    E = expm(M * np.asarray(T, dtype=float)[..., None, None])
    return E[..., :3, :3] + E[..., :3, 3:] @ K


def _oracle_radius(ctrl, v_ref, w_ref, T):
    ev = np.linalg.eigvals(_zoh_oracle(ctrl, v_ref, w_ref, T))
    if v_ref == 0 and w_ref == 0:  # the lateral mode at rest: eigenvalue 1, not controlled (left out)
        d = np.abs(ev - 1.0)
        ev = np.where(d == np.min(d, axis=-1, keepdims=True), 0.0, ev)
    return np.max(np.abs(ev), axis=-1)


def _oracle_t_star(ctrl, points, t_hi, dt=0.05):
    """First T where some point's oracle radius reaches 1: a uniform scan by dt, then 8-section, batched."""

    def first_bad(Ts):
        bad = np.any([_oracle_radius(ctrl, v, w, Ts) >= 1.0 for v, w in points], axis=0)
        assert bad.any() and not bad[0], "no crossing in the scan"
        return int(np.argmax(bad))

    Ts = np.arange(1e-3, t_hi, dt)
    k = first_bad(Ts)
    lo, hi = Ts[k - 1], Ts[k]
    for _ in range(13):  # the bracket shrinks 7-fold per pass: 0.05 s / 7^13 ~ 5e-13 s
        Ts = np.linspace(lo, hi, 8)
        k = first_bad(Ts)
        lo, hi = Ts[k - 1], Ts[k]
    return lo


@settings(derandomize=True, max_examples=25, deadline=None)
@given(v=st.floats(-0.099, 0.099), w=st.floats(-1.99, 1.99), T=st.floats(1e-3, 3.0))
def test_the_linearisation_is_the_exact_zoh_discretisation_of_the_error_dynamics(v, w, T):
    c = Kostic2009.paper_experiment()
    A = discrete_linearisation(c, v, w, T)
    assert A.shape == (3, 3) and A.dtype == np.float64
    assert np.allclose(A, _zoh_oracle(c, v, w, T), rtol=0, atol=1e-12)
    kx, kth = c.gains(v, w)
    if kx > 0 and kth > 0 and (abs(v) > 1e-3 or abs(w) > 1e-2):  # away from the slow near-rest modes
        assert spectral_radius(c, v, w, T) == pytest.approx(_oracle_radius(c, v, w, T), abs=1e-10)


def test_on_a_line_the_x_mode_is_one_minus_T_kx_cx(paper_controller):
    # w_r = 0: x_e decouples, x_e+ = (1 - T k_x c_x) x_e with k_x = v_max - |v_ref|; for |v_ref| <= 0.05 m/s it binds,
    # so T* = 2 / ((v_max - |v_ref|) c_x) on both sides of rest; rest itself is 2 / (v_max c_x) = 1 s.
    for v in (0.02, -0.03, 0.05):
        T = 0.3
        ev = np.linalg.eigvals(discrete_linearisation(paper_controller, v, 0.0, T))
        assert np.min(np.abs(ev - (1 - T * (0.1 - abs(v)) * 20.0))) < 1e-12
    # Range [-0.03, 0.02] with 2 points: the grid holds -0.03 and 0.02 only, and rest is added (it binds, 1 s).
    b = sample_time_bound(paper_controller, 0.02, 0.0, v_ref_min=-0.03, grid=(2, 1))
    assert b.at_rest and (b.v_ref, b.omega_ref) == (0.0, 0.0) and b.t_star == pytest.approx(1.0, rel=1e-8)
    # A range that excludes rest: the slowest speed binds, 2 / ((0.1 - 0.03) 20) = 1/0.7 s, rest is not searched.
    b = sample_time_bound(paper_controller, 0.05, 0.0, v_ref_min=0.03, grid=(3, 1))
    assert not b.at_rest and b.v_ref == 0.03 and b.t_star == pytest.approx(1 / 0.7, rel=1e-8)
    assert b.v_ref_range == (0.03, 0.05) and b.omega_ref_range == (-0.0, 0.0) and b.grid == (3, 1)


def test_rest_closed_form_takes_the_faster_of_the_two_rest_modes():
    # c_theta = 3: k_theta c_theta = 2 * 3 = 6 /s beats k_x c_x = 2 /s; the theta mode 1 - 6 T breaks at 1/3 s.
    c = Kostic2009(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=3.0, v_max=0.1, omega_max=2.0)
    b = sample_time_bound(c, 0.0, 0.0)
    assert b.rest_closed_form == pytest.approx(1 / 3, rel=1e-15)
    assert b.t_star == pytest.approx(1 / 3, rel=1e-8) and b.at_rest


def test_a_zero_gain_converges_at_no_T_and_is_never_a_slow_mode(paper_controller):
    # k_theta = 0 at (0, omega_max): theta_e+ = theta_e exactly; k_x = 0 at (v_max, 0): x_e+ = x_e exactly.
    for v, w in ((0.0, 2.0), (0.1, 0.0)):
        for T in (0.01, 0.3):
            assert spectral_radius(paper_controller, v, w, T) >= 1.0
    f = fleet_sample_time(paper_controller, ["x"], [0.0, 0.04, 0.08], [[0.0], [0.1], [0.0]], [[0.0]] * 3, 0.04)
    (r,) = f.robots
    assert r.status is BoundStatus.NO_CONVERGENCE and r.t_star == 0.0 and r.k_x == 0.0 and r.k_theta > 0
    assert (r.v_ref, r.omega_ref) == (0.1, 0.0) and r.binding == ((0.04, 0.04),)
    assert r.failing == ((0.04, 0.04),)  # at T itself: the x mode is exactly 1, not a slow mode to leave out
    assert f.evaluations <= 27 + 31  # the documented bound: len(ladder) + 31, no bisection towards T = 0
    (h,) = f.hazards()
    assert "--m-x" in h.remedy and "--m-theta" not in h.remedy and h.time == 0.04


def test_a_law_without_scheduled_gains_is_searched_on_every_point(paper_controller):
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Unscheduled:  # the paper's law with no sector_gains: nothing to leave out
        inner: Kostic2009

        def __call__(self, *args, **kw):
            return self.inner(*args, **kw)

        def gains(self, *args, **kw):
            return self.inner.gains(*args, **kw)

        c_x = property(lambda self: self.inner.c_x)
        c_theta = property(lambda self: self.inner.c_theta)
        v_max = property(lambda self: self.inner.v_max)
        omega_max = property(lambda self: self.inner.omega_max)

    u = Unscheduled(paper_controller)
    a, b = sample_time_bound(u, 0.05, 0.5, grid=(3, 3)), sample_time_bound(paper_controller, 0.05, 0.5, grid=(3, 3))
    assert a.excluded == 0 == b.excluded and a.t_star == b.t_star and (a.v_ref, a.omega_ref) == (b.v_ref, b.omega_ref)
    assert spectral_radius(u, 0.0, 0.0, 0.37) == pytest.approx(max(abs(1 - 0.74), abs(1 - 0.37)), abs=1e-14)
    # (0.05, 1.7) breaks (18c); the law that schedules nothing keeps it, and it does not converge
    assert sample_time_bound(paper_controller, 0.05, 1.7, grid=(3, 3)).excluded > 0
    assert sample_time_bound(u, 0.05, 1.7, grid=(3, 3)).excluded == 0


# ------------------------------------------------------------ the search: ladder, bisection, windows, reports
def _rest_radius(T):  # at rest, the x and theta modes 1 - 2T and 1 - T of (32)
    return max(abs(1 - 2 * T), abs(1 - T))


def test_every_recorded_evaluation_is_the_radius_at_its_T(paper_controller):
    b = sample_time_bound(paper_controller, 0.0, 0.0)
    assert 0 < len(b.radius_at) <= 55  # len(ladder) + 31 for the defaults
    for T, r in b.radius_at:
        assert T_MIN <= T <= 20.0 and r == pytest.approx(_rest_radius(T), abs=1e-12)
    assert b.to_dict()["evaluations"] == len(b.radius_at)


def test_a_bracket_already_within_rtol_is_not_bisected(paper_controller):
    # Ladder 0.5, 0.75, 1.0 (t_max): the rest mode is at -1 at T = 1 exactly; [0.75, 1] has width 0.25 = rtol * 1.
    b = sample_time_bound(paper_controller, 0.0, 0.0, t_min=0.5, t_max=1.0, rtol=0.25)
    assert b.status is BoundStatus.FOUND and b.t_bracket == (0.75, 1.0) and b.t_star == 0.75
    assert [T for T, _ in b.radius_at] == [0.5, 0.75, 1.0, 0.75]  # three rungs and the check at T*
    assert [r for _, r in b.radius_at] == pytest.approx([_rest_radius(T) for T in (0.5, 0.75, 1.0, 0.75)], abs=1e-14)


def test_bisection_stops_at_the_first_bracket_within_rtol(paper_controller):
    rtol = 1e-3
    b = sample_time_bound(paper_controller, 0.09, 0.0, grid=(2, 1), rtol=rtol)  # binds at 0.5668 s, not near 1
    lo, hi = b.t_bracket
    assert rtol * hi / 2 < hi - lo <= rtol * hi and b.t_star == lo
    assert lo < MPMATH_T_STAR[(0.09, 0.0)] < hi


def test_a_midpoint_at_radius_exactly_one_fails(paper_controller):
    # Ladder 0.8, 1.2: the first midpoint is T = 1 exactly, where the rest mode is at -1: it is not convergent.
    b = sample_time_bound(paper_controller, 0.0, 0.0, t_min=0.8, t_max=1.2)
    assert b.t_bracket[1] <= 1.0 and b.t_star == pytest.approx(1.0, rel=1e-9) and b.t_star < 1.0
    assert len(b.radius_at) <= 2 + 31  # len(ladder) + 31: one pass of bisection
    assert spectral_radius(paper_controller, 0.0, 0.0, b.t_star) < 1.0


def test_no_crossing_up_to_t_max_reports_not_found(paper_controller):
    b = sample_time_bound(paper_controller, 0.0, 0.0, t_max=0.9)  # rest breaks at 1 s only
    assert b.status is BoundStatus.NOT_FOUND and b.t_star == math.inf and b.t_bracket == (0.9, math.inf)
    assert math.isnan(b.v_ref) and math.isnan(b.omega_ref) and b.at_rest is False
    d = b.to_dict()
    assert d["status"] == BoundStatus.NOT_FOUND.value and d["t_star"] == math.inf and d["worst_at_rest"] is False
    # default t_max = 20 s: slow gains put rest at 2 / max(0.1 * 0.1, 2 * 0.04) = 25 s, beyond it
    slow = Kostic2009(k_y=11.0, k_xy=20.0, c_x=0.1, c_theta=0.04, v_max=0.1, omega_max=2.0)
    b = sample_time_bound(slow, 0.0, 0.0)
    assert b.status is BoundStatus.NOT_FOUND and b.t_bracket == (20.0, math.inf)
    assert b.rest_closed_form == pytest.approx(25.0, rel=1e-14)


def test_the_report_names_what_was_searched(paper_controller):
    b = sample_time_bound(paper_controller, 0.09, 1.0, grid=(3, 5), kappa_max=5.0, rtol=1e-6)
    assert b.v_ref_range == (0.0, 0.09) and b.omega_ref_range == (-1.0, 1.0) and b.grid == (3, 5)
    assert b.kappa_max == 5.0 and not b.at_rest
    d = b.to_dict()
    assert d == {
        "status": BoundStatus.FOUND.value,
        "t_star": b.t_star,
        "worst_v_ref": b.v_ref,
        "worst_omega_ref": b.omega_ref,
        "worst_at_rest": False,
        "rest_closed_form": 1.0,
        "v_ref_range": [0.0, 0.09],
        "omega_ref_range": [-1.0, 1.0],
        "grid": [3, 5],
        "kappa_max": 5.0,
        "excluded": b.excluded,
        "evaluations": len(b.radius_at),
        "evidence": d["evidence"],
    }
    assert d["evidence"].startswith("spectral radius of the exact ZOH linearisation") and d["evidence"].endswith(
        "the statement is T < T*"
    )
    # a turn on the spot binds: not at rest (omega_ref != 0)
    t = sample_time_bound(paper_controller, 0.0, 1.5, grid=(1, 3))
    assert (t.v_ref, abs(t.omega_ref)) == (0.0, 1.5) and t.at_rest is False
    assert t.t_star == pytest.approx(MPMATH_T_STAR[(0.0, 1.5)], rel=1e-8)


def test_the_kappa_grid_has_the_documented_points(paper_controller):
    # v in linspace(0, 0.09, 5), kappa in linspace(-30, 30, 4) and 0, omega_ref = clip(kappa v, -1.9, 1.9):
    # the excluded points are those where k_theta = 2 - |omega_ref| - 11 v_ref <= 0.
    b = sample_time_bound(paper_controller, 0.09, 1.9, grid=(5, 4), kappa_max=30.0)
    V, K = np.meshgrid(np.linspace(0, 0.09, 5), [-30.0, -10.0, 0.0, 10.0, 30.0], indexing="ij")
    W = np.clip(K * V, -1.9, 1.9)
    assert b.excluded == int(np.count_nonzero(2.0 - np.abs(W) - 11.0 * V <= 0)) > 0
    # Only rest (omega_ref = kappa * 0): the report says +0.0, never -0.0.
    r = sample_time_bound(paper_controller, 0.0, 1.0, kappa_max=5.0)
    assert r.at_rest and math.copysign(1.0, r.omega_ref) == 1.0 and r.t_star == pytest.approx(1.0, rel=1e-8)


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(omega_ref_max=-1.0), r"^omega_ref_max: must be a finite number >= 0, got -1\.0$"),
        (dict(t_max=math.inf), r"^t_max: must be a finite number >= 0, got inf$"),
        (dict(t_min=0.0), r"^t_min: must be a finite number > 0, got 0\.0$"),
        (dict(t_min=-1e-3), r"^t_min: must be a finite number > 0, got -0\.001$"),
        (dict(t_min=True), r"^t_min: must be a finite number > 0, got True$"),
        (dict(t_min=1.0, t_max=1.0), r"^t_max: must be > t_min = 1 s, got 1\.0$"),
        (dict(rtol=0), r"^rtol: must be a finite number > 0, got 0$"),
        (dict(rtol=math.inf), r"^rtol: must be a finite number > 0, got inf$"),
        (dict(rtol="1e-9"), r"^rtol: must be a finite number > 0, got '1e-9'$"),
    ],
)
def test_search_parameters_are_checked_by_name(paper_controller, kw, match):
    with pytest.raises(ParameterError, match=match):
        sample_time_bound(paper_controller, **{"v_ref_max": 0.05, "omega_ref_max": 0.5, **kw})


def test_no_points_no_radii(paper_controller):
    from toolkit.verify.sampling import _evaluate

    r = _evaluate(paper_controller, np.zeros(0), np.zeros(0), 0.1, np.zeros(0, dtype=bool))
    assert r.shape == (0,)


# A window: (v_ref, omega_ref) = (-0.063, 0.796) loses convergence on (1.3597, 1.7414) s, converges again up to
# 2.0649 s, then not. The line at 0.04 m/s breaks at 2 / ((0.1 - 0.04) 20) = 5/3 s, inside the window. With the
# ladder's rungs at 1.25 and 1.875 s (t_min = 1.25 / 1.5^10) no rung falls in the window.
_WINDOW, _LINE, _T_MIN_W = (-0.063, 0.796), (0.04, 0.0), 1.25 / 1.5**10


@pytest.mark.slow  # many exact radii on a fine bracket (7 s under load)
def test_a_window_found_at_the_bisected_bound_moves_the_bound_down(paper_controller):
    # Robot r visits the line and the window point; robot s only the line: the window is r's alone.
    t = [0.0, 0.04]
    V, W = [[_LINE[0], _LINE[0]], [_WINDOW[0], _LINE[0]]], [[_LINE[1], _LINE[1]], [_WINDOW[1], _LINE[1]]]
    f = fleet_sample_time(paper_controller, ["r", "s"], t, V, W, 0.04, t_min=_T_MIN_W)
    r, s = f.robots
    assert s.t_star == pytest.approx(5 / 3, rel=1e-8) and (s.v_ref, s.omega_ref) == _LINE
    assert s.binding == ((0.0, 0.04),) and f.binding is r
    truth = _oracle_t_star(paper_controller, [_LINE, _WINDOW], t_hi=2.0)
    assert truth == pytest.approx(1.3597126602850, rel=1e-10)  # the window's start, below the line's 5/3 s
    assert r.status is BoundStatus.FOUND and r.t_star == pytest.approx(truth, rel=1e-8) and r.t_star <= truth
    assert (r.v_ref, r.omega_ref) == _WINDOW and r.binding == ((0.04, 0.04),)
    for p in (_LINE, _WINDOW):  # T* itself is verified on every point
        assert _oracle_radius(paper_controller, *p, r.t_star) < 1.0


def test_a_window_at_the_scenario_sample_time_is_never_stepped_over(paper_controller):
    # One point, the window only. The scenario's T = 1.5 s is inside it: the loop at T does not converge.
    assert _oracle_radius(paper_controller, *_WINDOW, 1.5) >= 1.0
    f = fleet_sample_time(paper_controller, ["w"], [0.0], [[_WINDOW[0]]], [[_WINDOW[1]]], 1.5, t_min=_T_MIN_W)
    (r,) = f.robots
    assert r.t_star == pytest.approx(1.3597126602850, rel=1e-8) and r.t_star < 1.5
    assert r.failing == ((0.0, 0.0),) and [h.robots for h in f.hazards()] == [("w",)]


def test_a_robot_without_a_crossing_has_no_binding_point(paper_controller):
    # t_max = 0.9 s: robot a (rest only, T* = 1 s) has no crossing; robot b (a line at 0.09 m/s) crosses at 0.5668 s.
    f = fleet_sample_time(paper_controller, ["a", "b"], [0.0, 0.04], [[0.0, 0.0], [0.0, 0.09]], np.zeros((2, 2)), 0.04,
                          t_max=0.9)  # fmt: skip
    a, b = f.robots
    assert a.status is BoundStatus.NOT_FOUND and a.t_star == math.inf and a.t_max == 0.9
    assert math.isnan(a.v_ref) and math.isnan(a.omega_ref) and math.isnan(a.k_x) and math.isnan(a.k_theta)
    assert a.binding == () and a.failing == () and a.points == 1
    assert a.line() == "robot a: T* > 0.9 s (no crossing; 1 operating points)"
    assert a.where() == "no operating point loses convergence"
    assert a.to_dict()["t_star"] is None and a.to_dict()["v_ref"] is None and a.to_dict()["status"] == "not_found"
    assert b.t_star == pytest.approx(MPMATH_T_STAR[(0.09, 0.0)], rel=1e-8) and b.binding == ((0.04, 0.04),)
    assert f.binding is b and f.t_star == b.t_star and f.hazards() == []


# ------------------------------------------------------------ sampling_fleet: per-robot reports, hazards, guards
def test_a_verified_sample_time_is_a_rung_and_t_star_equal_to_it_is_still_flagged(paper_controller):
    # rtol = 0.3 leaves the bracket coarse: rest breaks at 1 s, the rungs below are 0.985 s and the scenario's 0.995 s.
    # T = 0.995 s is verified convergent, so T* >= T; the claim is strict (T < T*), so T* = T is a hazard.
    f = fleet_sample_time(paper_controller, ["a"], [0.0, 0.04], [[0.0], [0.0]], [[0.0], [0.0]], 0.995, rtol=0.3)
    (r,) = f.robots
    assert r.t_star == 0.995 and r.failing == () and spectral_radius(paper_controller, 0.0, 0.0, 0.995) < 1.0
    assert f.violated() == (r,) and [h.robots for h in f.hazards()] == [("a",)]
    assert (r.v_ref, r.omega_ref, r.k_x, r.k_theta) == (0.0, 0.0, 0.1, 2.0)  # its only point, rest
    assert f.at_rest and f.to_dict()["worst_at_rest"] is True
    (h,) = f.hazards()
    assert h.time == 0.0 and h.remedy == (
        "a sample time below 0.995 s, or smaller gains k_x c_x, k_theta c_theta (at rest T* = 2 / max(k_x c_x, "
        "k_theta c_theta))"
    )


def test_the_late_check_at_the_sample_time_is_one_evaluation(paper_controller):
    # T = 1.6 s is above the first failing rung (1.478 s), so it changes nothing in the search; T = 0.04 s adds a
    # rung that passes. The late check at T = 1.6 s (T >= T*) is one more evaluation: the totals agree.
    one = lambda T: fleet_sample_time(paper_controller, ["a"], [0.0], [[0.0]], [[0.0]], T)  # noqa: E731
    early, late = one(0.04), one(1.6)
    assert early.robots[0].t_star == late.robots[0].t_star and late.violated() and not early.violated()
    assert late.evaluations == early.evaluations and late.robots[0].failing == ((0.0, 0.0),)


def test_each_late_robot_gets_the_instants_where_the_loop_at_T_fails(paper_controller):
    t, V, W = _fleet()
    f = fleet_sample_time(paper_controller, list("ABCD"), t, V, W, 0.9)
    a, b, c, d = f.robots
    assert a.failing == ((0.04, 0.16),)  # 0.09 m/s: T* = 0.5668 s < 0.9 s
    assert b.failing == ((0.08, 0.08),)  # 1.5 rad/s: T* = 0.858 s < 0.9 s; 0.5 rad/s (0.98 s) converges at 0.9 s
    assert c.failing == () and c.t_star > 0.9
    assert d.failing == ((0.08, 0.12),) and d.binding == ((0.08, 0.12),)  # k_theta = 0: radius exactly 1
    assert a.points == 2 and b.points == 3 and c.points == 4 and d.points == 2  # -1e-17 m/s is rest
    assert a.where() == "v_ref = 0.09 m/s, omega_ref = 0 rad/s during [0.04, 0.16] s"
    assert b.where() == "v_ref = 0 m/s, omega_ref = 1.5 rad/s during [0.08, 0.08] s"
    assert a.line() == f"robot A: T < T* = {a.t_star:.6g} s, bound by {a.where()}"
    assert d.line() == f"robot D: no T converges at {d.where()}"
    assert d.to_dict() == {
        "status": "no_convergence",
        "t_star": 0.0,
        "v_ref": 0.0,
        "omega_ref": 2.0,
        "k_x": 0.1,
        "k_theta": 0.0,
        "binding": [[0.08, 0.12]],
        "failing": [[0.08, 0.12]],
        "points": 2,
        "line": d.line(),
    }
    hz = {h.robots[0]: h for h in f.hazards()}
    assert sorted(hz) == ["A", "B", "D"]
    assert hz["A"].remedy == (
        "a sample time below 0.5668 s, or a lower speed there (a larger m_x: --m-x on the command line), or smaller "
        "gains"
    )
    assert (
        hz["B"].remedy
        == "a sample time below 0.858 s, or a lower omega_turn there (a larger m_theta: --m-theta on the command line)"
    )
    assert hz["D"].remedy == (
        "a lower omega_turn (a larger m_theta: --m-theta on the command line) so that k_theta = omega_max - "
        "|omega_ref| - k_y |v_ref| > 0"
    )
    assert hz["A"].time == 0.04 and hz["B"].time == 0.08 and hz["D"].time == 0.08
    # The same robots in another order: a robot that is not late (C) first changes nothing for the others.
    g = fleet_sample_time(paper_controller, list("CABD"), t, V[:, [2, 0, 1, 3]], W[:, [2, 0, 1, 3]], 0.9)
    assert [r.failing for r in g.robots] == [(), a.failing, b.failing, d.failing]


def test_no_convergence_remedies_name_each_gain_that_is_not_positive():
    c = Kostic2009.paper_experiment()
    # (v_max, 1 rad/s): k_x = 0 and k_theta = 2 - 1 - 1.1 < 0: both fixes, joined
    f = fleet_sample_time(c, ["b"], [0.0], [[0.1]], [[1.0]], 0.04)
    (h,) = f.hazards()
    assert h.remedy == (
        "a lower omega_turn (a larger m_theta: --m-theta on the command line) so that k_theta = omega_max - "
        "|omega_ref| - k_y |v_ref| > 0, or a lower speed (a larger m_x: --m-x on the command line) so that k_x > 0"
    )
    # both gains positive, but k_x c_x = 0.1 * 20000 = 2000 /s: the rest mode 1 - 2000 T is at -1 already at 1 ms
    fast = Kostic2009(k_y=11.0, k_xy=20.0, c_x=20000.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    f = fleet_sample_time(fast, ["z"], [0.0], [[0.0]], [[0.0]], 0.04)
    (r,) = f.robots
    assert (
        r.status is BoundStatus.NO_CONVERGENCE
        and r.k_x > 0
        and r.k_theta > 0
        and r.line().endswith("(rest) during [0.00, 0.00] s")
    )
    (h,) = f.hazards()
    assert h.remedy == "a sample time below 0.001 s, or smaller gains k_x c_x, k_theta c_theta"
    assert h.detail.startswith(
        "no sample time converges: the exact ZOH linearisation has spectral radius >= 1 down to T = 0.001 s"
    )


def test_a_hazard_is_dated_by_the_first_failure_at_T_else_by_the_binding_instant(paper_controller):
    # Rest at 0 and 0.08 s, a line at 0.09 m/s at 0.04 s (it binds, T* = 0.5668 s). At T = 1.2 s rest fails too
    # (T* = 1 s there), first at t = 0: the hazard starts there, before the binding instant.
    f = fleet_sample_time(paper_controller, ["a"], [0.0, 0.04, 0.08], [[0.0], [0.09], [0.0]], np.zeros((3, 1)), 1.2)
    (r,) = f.robots
    assert r.binding == ((0.04, 0.04),) and r.failing[0][0] == 0.0
    assert [h.time for h in f.hazards()] == [0.0]
    # The window point alone: T* = 1.3597 s (the default ladder has a rung, 1.478 s, in the window). At T = 1.8 s
    # the loop converges again, so nothing fails at T, but T >= T*: the hazard is dated by the binding instant.
    g = fleet_sample_time(paper_controller, ["w"], [0.04], [[_WINDOW[0]]], [[_WINDOW[1]]], 1.8)
    (w,) = g.robots
    assert w.t_star == pytest.approx(1.3597126602850, rel=1e-8) and w.failing == () and w.binding == ((0.04, 0.04),)
    assert [h.time for h in g.hazards()] == [0.04]


def test_runs_of_instants_are_cut_at_a_missing_sample_only(paper_controller):
    # A line at 0.09 m/s binds; it is visited at 0.04, 0.08, then (0.12 at rest) 0.16, 0.20: two runs.
    t = np.arange(7) * 0.04
    v = np.array([0.0, 0.09, 0.09, 0.0, 0.09, 0.09, 0.0])
    f = fleet_sample_time(paper_controller, ["a"], t, v[:, None], np.zeros((7, 1)), 0.04)
    (r,) = f.robots
    assert r.binding == ((0.04, 0.08), (0.16, 0.2))
    assert r.where() == "v_ref = 0.09 m/s, omega_ref = 0 rad/s during [0.04, 0.08] s (and 1 more)"
    # References sampled more coarsely than T (every 0.5 s): runs are counted in the instants given.
    f = fleet_sample_time(paper_controller, ["a"], [0.0, 0.5, 1.0], [[0.09]] * 3, [[0.0]] * 3, 0.04)
    assert f.robots[0].binding == ((0.0, 1.0),)
    f = fleet_sample_time(paper_controller, ["a"], [0.0, 1.0], [[0.09]] * 2, [[0.0]] * 2, 0.04)
    assert f.robots[0].binding == ((0.0, 1.0),)
    # Irregular instants 0, 1, 2.5 s: no instant lies between 1 and 2.5, so they are consecutive.
    f = fleet_sample_time(paper_controller, ["a"], [0.0, 1.0, 2.5], [[0.09]] * 3, [[0.0]] * 3, 0.04)
    assert f.robots[0].binding == ((0.0, 2.5),)


def test_round_off_of_zero_is_rest_and_nothing_else(paper_controller):
    tol_v, tol_w = 1e-12 * 0.1, 1e-12 * 2.0  # 1e-12 of v_max and of omega_max
    V = np.array([[0.0], [tol_v], [-tol_v], [1e-11], [0.0]])
    W = np.array([[0.0], [0.0], [tol_w], [0.0], [-1e-17]])
    (r,) = fleet_sample_time(paper_controller, ["c"], np.arange(5) * 0.04, V, W, 0.04).robots
    assert r.points == 2  # rest (four samples) and the crawl at 1e-11 m/s
    assert r.t_star == pytest.approx(1.0, rel=1e-8) and (r.v_ref, r.omega_ref) == (0.0, 0.0)
    assert math.copysign(1.0, r.v_ref) == 1.0 and math.copysign(1.0, r.omega_ref) == 1.0


def test_fleet_inputs_are_checked(paper_controller):
    with pytest.raises(ParameterError, match=r"^sample_time: must be a finite number > 0, got 0$"):
        fleet_sample_time(paper_controller, ["a"], [0.0], [[0.0]], [[0.0]], 0)
    with pytest.raises(ParameterError, match=r"^v_ref, omega_ref: must have shape \(K, 2\), got \(1, 2\)$"):
        fleet_sample_time(paper_controller, ["a", "b"], [0.0], [[0.0, 0.0]], [[0.0]], 0.04)
    with pytest.raises(ParameterError, match=r"^v_ref, omega_ref: must have shape \(K, 1\), got \(1, 2\)$"):
        fleet_sample_time(paper_controller, ["a"], [0.0], [[0.0, 0.0]], [[0.0, 0.0]], 0.04)
    for bad in ([[math.nan]], [[math.inf]]):
        with pytest.raises(ParameterError, match=r"^v_ref, omega_ref: must be finite$"):
            fleet_sample_time(paper_controller, ["a"], [0.0], [[0.0]], bad, 0.04)
        with pytest.raises(ParameterError, match=r"^v_ref, omega_ref: must be finite$"):
            fleet_sample_time(paper_controller, ["a"], [0.0], bad, [[0.0]], 0.04)


def test_the_fleet_report_as_data(paper_controller):
    t, V, W = _fleet()
    f = fleet_sample_time(paper_controller, list("ABC"), t, V[:, :3], W[:, :3], 0.6)
    a = f.robots[0]
    assert f.source == "references" and f.rest_closed_form == 1.0 and f.binding is a and not f.at_rest
    assert f.lines()[0].startswith(
        "sample time: T = 0.6 s; T* per robot over the (v_ref, omega_ref) its references visit"
    )
    d = f.to_dict()
    assert d == {
        "status": BoundStatus.FOUND.value,
        "t_star": a.t_star,
        "robot": "A",
        "worst_v_ref": 0.09,
        "worst_omega_ref": 0.0,
        "worst_at_rest": False,
        "binding": [[0.04, 0.16]],
        "rest_closed_form": 1.0,
        "sample_time": 0.6,
        "per_robot": {r.robot: r.to_dict() for r in f.robots},
        "source": "references",
        "evaluations": f.evaluations,
        "lines": f.lines(),
        "evidence": d["evidence"],
    }
    assert d["evidence"] == (
        "spectral radius of the exact ZOH linearisation at the operating points each robot's references visit "
        "(checked numerically, local); the statement is T < T*"
    )
    # No robot: nothing binds.
    from toolkit.verify.sampling_fleet import FleetSampleTime

    e = FleetSampleTime((), 0.04, 1.0, "references", 0)
    assert e.t_star == math.inf and e.to_dict() == {
        "status": None,
        "t_star": None,
        "robot": None,
        "worst_v_ref": None,
        "worst_omega_ref": None,
        "worst_at_rest": False,
        "binding": [],
        "rest_closed_form": 1.0,
        "sample_time": 0.04,
        "per_robot": {},
        "source": "references",
        "evaluations": 0,
        "lines": e.lines(),
        "evidence": d["evidence"],
    }
    # Every robot without a crossing (default t_max = 20 s; slow gains put rest at 25 s): T* = inf is None in JSON.
    slow = Kostic2009(k_y=11.0, k_xy=20.0, c_x=0.1, c_theta=0.04, v_max=0.1, omega_max=2.0)
    g = fleet_sample_time(slow, ["s"], [0.0], [[0.0]], [[0.0]], 0.04)
    assert g.robots[0].t_max == 20.0 and g.robots[0].line() == "robot s: T* > 20 s (no crossing; 1 operating points)"
    gd = g.to_dict()
    assert gd["t_star"] is None and gd["worst_v_ref"] is None and gd["worst_omega_ref"] is None
    assert gd["status"] == BoundStatus.NOT_FOUND.value and gd["robot"] == "s" and gd["worst_at_rest"] is False


def test_the_deduplicated_evaluation_is_the_pointwise_one(paper_controller):
    """_evaluate's dedup of (v_ref, omega_ref, T) points (a lexsort) gives the radii of one point at a time."""
    from toolkit.verify.sampling import _evaluate, _gains_positive, spectral_radius

    rng = np.random.default_rng(5)
    V = rng.choice([0.0, -0.0, 0.05, 0.1], 40)
    W = rng.choice([0.0, 0.5, -0.5], 40)
    T = rng.choice([0.04, 0.5], 40)
    got = _evaluate(paper_controller, V, W, T, _gains_positive(paper_controller, V, W))
    want = [spectral_radius(paper_controller, v, w, tt) for v, w, tt in zip(V, W, T)]
    assert np.array_equal(got, np.array(want))


@pytest.mark.parametrize(
    "rows",
    [
        [(0.05, 0.04, 0.04), (0.05, 0.5, 0.04)],  # a turn rate equal to the previous row's T
        [(0.05, 0.0, 0.5), (0.05, 0.5, 0.5)],  # a turn rate equal to the previous row's T, the other way
        [(0.0, 0.5, 0.3), (0.05, 0.0, 0.3), (0.05, 0.5, 0.3)],  # a turn rate equal to the first row's
        [(0.0, 0.2, 0.5), (0.05, 0.2, 0.3), (0.05, 0.2, 0.5)],  # a T equal to the first row's
    ],
)
def test_points_that_share_some_coordinates_are_not_merged(paper_controller, rows):
    from toolkit.verify.sampling import _evaluate, _gains_positive

    V, W, T = (np.array(c) for c in zip(*rows))
    got = _evaluate(paper_controller, V, W, T, _gains_positive(paper_controller, V, W))
    want = [_oracle_radius(paper_controller, v, w, t) for v, w, t in rows]
    assert np.allclose(got, want, rtol=0, atol=1e-10)
    assert len(set(np.round(want, 6))) == len(rows)  # the rows really differ


def test_jury_certificate_never_certifies_a_matrix_lapack_puts_near_or_outside_the_unit_circle(paper_controller):
    """_inside (Jury's conditions with rounding margins) certifies spectral radius < 1 - 1e-7: on random matrices
    and on the loop's own Jacobians (near rest, at rest, cruising; T from 1 ms to 2 s) LAPACK agrees."""
    from toolkit.verify.linearisation import jacobians
    from toolkit.verify.sampling import _inside

    rng = np.random.default_rng(7)
    A = rng.standard_normal((100_000, 3, 3)) * rng.choice([0.1, 0.3, 0.5, 1.0], size=(100_000, 1, 1))
    ok = _inside(A)
    radius = np.abs(np.linalg.eigvals(A)).max(axis=1)
    assert ok.any() and not np.any(ok & (radius >= 1 - 5e-8))
    assert not np.any(~ok & (radius < 1 - 1e-6))  # what it leaves in doubt is near the circle or outside
    m = 4000
    v = np.concatenate([rng.random(m // 2) * 0.07, rng.random(m // 4) * 1e-4, np.zeros(m // 4)])
    w = np.concatenate([rng.random(m // 2) * 1.4 - 0.7, rng.random(m // 4) * 1e-3, rng.random(m // 4) * 1.5 - 0.75])
    for T in (1e-3, 0.05, 0.5, 0.9, 1.0, 2.0):
        J = jacobians(paper_controller, v, w, np.full(m, T))
        ok = _inside(J)
        assert not np.any(ok & (np.abs(np.linalg.eigvals(J)).max(axis=1) >= 1 - 5e-8)), T


def test_fleet_bound_with_the_certificate_equals_lapack_everywhere(paper_controller, monkeypatch):
    """fleet_sample_time decides radius >= 1 with the certificate where it holds: the same report as LAPACK's radii."""
    from toolkit.verify import sampling

    rng = np.random.default_rng(3)
    K, n = 400, 4
    t = np.arange(K) * 0.04
    v = np.clip(np.cumsum(rng.normal(0, 0.002, (K, n)), axis=0), 0.0, 0.065)
    w = np.clip(np.cumsum(rng.normal(0, 0.05, (K, n)), axis=0), -1.4, 1.4) * (rng.random((K, n)) < 0.8)
    names = [f"r{k}" for k in range(n)]
    fast = fleet_sample_time(paper_controller, names, t, v, w, 0.04).to_dict()
    monkeypatch.setattr(sampling, "_inside", lambda A: np.zeros(len(A), dtype=bool))
    exact = fleet_sample_time(paper_controller, names, t, v, w, 0.04).to_dict()
    assert fast == exact
