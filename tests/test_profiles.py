"""Velocity profiles: closed forms, convergence, dense limits, NLP and toppra agreement, infeasibility."""

import math

import numpy as np
import pytest

from toolkit import Arc, InfeasibleError, Line, ParameterError, Path, ProfileLimits, knot_grid, plan_profile
from toolkit.paths.profiles import solve_nlp, sweep
from toolkit.paths.profiles.limits import CAP_NAMES, PROFILE_DEFAULTS


def Limits(**kw) -> ProfileLimits:
    """The limits as given, without the default headroom m_x, m_theta (the closed forms below assume none)."""
    return ProfileLimits(**{"m_x": 0.0, "m_theta": 0.0, **kw})


def assert_within_limits(path, prof, limits, rtol=1e-9):
    """Every output sample and a dense resampling obey every speed cap and |a| <= a_max."""
    s, v, a = prof.dense(16)
    for side in ("left", "right"):
        caps = limits.speed_caps(path.curvature(s, side=side)).min(axis=0)
        on_knot = np.isin(s, path.knots) if side == "left" else np.zeros_like(s, bool)
        ok = (v <= caps * (1 + rtol)) | (on_knot & (side == "left") & False)
        assert ok.all(), f"cap exceeded at s = {s[~ok][0]}"
    if limits.a_max is not None:
        assert np.max(np.abs(prof.a)) <= limits.a_max * (1 + rtol)
    assert prof.v[0] == pytest.approx(limits.v_start) and prof.v[-1] == pytest.approx(limits.v_end)


def test_trapezoid_on_a_line_is_exact_on_an_aligned_grid():
    path = Path((0, 0, 0), [Line(1.0)])
    lim = Limits(v_max=0.1, omega_max=2.0, a_max=0.5)
    prof = plan_profile(path, lim, grid=101)  # ds = 0.01 m = the ramp length v^2 / (2 a)
    assert abs(prof.traversal_time - (1.0 / 0.1 + 0.1 / 0.5)) < 1e-12
    assert prof.active[1:-1].count("v_max") == 99


def test_triangle_on_a_short_line():
    path = Path((0, 0, 0), [Line(0.004)])
    lim = Limits(v_max=0.1, omega_max=2.0, a_max=0.5)
    prof = plan_profile(path, lim, grid=3)  # peak at the midpoint: v = sqrt(a L) < v_max
    assert abs(prof.traversal_time - 2 * math.sqrt(0.004 / 0.5)) < 1e-14


def test_capped_speed_on_an_arc_is_the_18c_headroom():
    path = Path((0, 0, 0), [Arc(0.1, math.pi / 2)])
    lim0 = Limits(v_max=0.1, omega_max=2.0)
    cap = 2.0 / (1 / 0.1 + 11.0)  # (|kappa| + k_y) v <= omega_max
    lim = Limits(v_max=0.1, omega_max=2.0, k_y=11.0, v_start=cap, v_end=cap)
    prof = plan_profile(path, lim, grid=50)
    assert np.allclose(prof.v, cap, rtol=0, atol=1e-16)
    assert abs(prof.traversal_time - path.length / cap) < 1e-13
    assert set(prof.active) == {"headroom_18c"}
    # Without the controller's gain k_y only omega_max itself caps: omega_max * R = 0.2 > v_max.
    assert plan_profile(path, lim0).v.max() == pytest.approx(0.1)


def line_arc_time(L1, R, L2, v_max, a, cap):
    """Closed-form optimal time of line L1 - arc (cap) - line L2, rest to rest (assumes long lines)."""
    t_acc, d_acc = v_max / a, v_max**2 / (2 * a)
    t_dec, d_dec = (v_max - cap) / a, (v_max**2 - cap**2) / (2 * a)
    t1 = t_acc + t_dec + (L1 - d_acc - d_dec) / v_max
    t_arc = R * math.pi / 2 / cap
    t2 = t_dec + t_acc + (L2 - d_acc - d_dec) / v_max
    return t1 + t_arc + t2


def test_line_arc_line_converges_to_the_closed_form_at_first_order():
    R, a = 0.1, 0.5
    path = Path((0, 0, 0), [Line(0.5), Arc(R, math.pi / 2), Line(0.5)])
    lim = Limits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=a)
    exact = line_arc_time(0.5, R, 0.5, 0.1, a, 2.0 / (1 / R + 11.0))
    ns = np.array([100, 200, 400, 800, 1600, 3200])
    err = np.array([plan_profile(path, lim, grid=int(n)).traversal_time - exact for n in ns])
    assert np.all(err >= -1e-12), "a grid optimum can only be slower than the continuous one"
    slope = np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert slope < -0.9, f"convergence order {-slope:.2f} < 1"
    assert err[-1] / exact < 1e-4


def test_dense_resampling_obeys_all_limits(line_arc_line_path):
    lim = Limits(
        v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.2, a_lat=0.04, axle=0.052, v_wheel=0.11, m_x=0.005, m_theta=0.1
    )
    prof = plan_profile(line_arc_line_path, lim, grid=300)
    assert_within_limits(line_arc_line_path, prof, lim)
    assert {"wheel", "a_lat"} & set(prof.active) or "headroom_18c" in prof.active


def test_alpha_max_limits_acceleration_inside_arcs():
    path = Path((0, 0, 0), [Arc(0.5, math.pi)])
    lim = Limits(v_max=0.1, omega_max=2.0, a_max=0.5, alpha_max=0.2)
    prof = plan_profile(path, lim, grid=200)
    kappa = 2.0
    assert np.max(np.abs(kappa * prof.a)) <= 0.2 * (1 + 1e-12)
    exact = path.length / 0.1 + 0.1 / 0.1  # ramps at a = alpha / kappa = 0.1 m/s^2
    assert 0 <= prof.traversal_time - exact < 2e-3  # first order in ds (the ramp ends between points)


def test_at_time_inverts_the_timing(line_arc_line_path, paper_limits):
    prof = plan_profile(line_arc_line_path, paper_limits, grid=200)
    s, v, a = prof.at_time(prof.t)
    assert np.max(np.abs(s - prof.s)) < 1e-12
    assert np.max(np.abs(v - prof.v)) < 1e-12
    tau = np.linspace(1e-3, prof.traversal_time - 1e-3, 5001)
    s, v, a = prof.at_time(tau)
    h = 1e-7
    ds_dt = (prof.at_time(tau + h)[0] - prof.at_time(tau - h)[0]) / (2 * h)
    assert np.max(np.abs(ds_dt - v)) < 1e-7
    assert np.max(np.abs(prof(s) - v)) < 1e-9


@pytest.mark.parametrize("n", [60, 301])
def test_nlp_agrees_with_the_sweep(line_arc_line_path, paper_limits, n):
    g = knot_grid(line_arc_line_path, n)
    a, b = sweep(g, paper_limits), solve_nlp(g, paper_limits)
    assert abs(a.traversal_time - b.traversal_time) / a.traversal_time < 1e-5
    assert_within_limits(line_arc_line_path, b, paper_limits, rtol=1e-7)


def test_toppra_agrees_with_the_sweep(line_arc_line_path):
    pytest.importorskip("toppra")
    from toolkit.paths.profiles.toppra_ref import toppra_profile

    for lim in (
        Limits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.5),
        Limits(v_max=0.3, omega_max=1.0, k_y=2.0, a_max=0.05),
        Limits(v_max=0.2, omega_max=2.0, k_y=11.0, a_max=0.1, v_start=0.05),
    ):
        g = knot_grid(line_arc_line_path, 400)
        ours = sweep(g, lim).traversal_time
        theirs, _, _ = toppra_profile(g, lim)
        assert abs(ours - theirs) / ours < 1e-4


def test_jerk_limit_is_honoured_and_costs_time(line_arc_line_path, paper_limits):
    jl = ProfileLimits(**{**paper_limits.to_dict(), "jerk_max": 0.5})
    prof = plan_profile(line_arc_line_path, jl, grid=200)
    free = plan_profile(line_arc_line_path, paper_limits, grid=200)
    dt = np.diff(prof.t)
    jerk = np.diff(prof.a) / (0.5 * (dt[:-1] + dt[1:]))
    assert np.max(np.abs(jerk)) <= 0.5 * (1 + 1e-5)
    assert prof.traversal_time > free.traversal_time
    assert "jerk" in prof.active
    assert_within_limits(line_arc_line_path, prof, jl, rtol=1e-7)
    loose = plan_profile(line_arc_line_path, ProfileLimits(**{**paper_limits.to_dict(), "jerk_max": 1e4}), grid=200)
    assert abs(loose.traversal_time - free.traversal_time) / free.traversal_time < 1e-5


def test_nlp_is_built_once_per_grid_size(line_arc_line_path, paper_limits):
    other = Path((1, 1, 0.3), [Line(1.0), Arc(0.4, -math.pi / 2), Line(1.0)])  # same proportions
    jl = ProfileLimits(**{**paper_limits.to_dict(), "jerk_max": 0.7})
    g1, g2 = knot_grid(line_arc_line_path, 157), knot_grid(other, 157)
    assert g1.n == g2.n
    solve_nlp(g1, jl)
    second = solve_nlp(g2, jl)
    assert second.stats["build_time_s"] == 0.0


@pytest.mark.parametrize(
    "limits, match",
    [
        (dict(v_start=0.2), r"v_start = 0.2 m/s exceeds the cap 0.1 m/s \(v_max\) at s = 0 m"),
        (dict(v_end=0.11), r"v_end = 0.11 m/s exceeds the cap"),
        (
            dict(omega_max=1.0, v_start=0.09, a_max=0.003),
            r"v_start = 0.09 m/s cannot brake for the cap 0.0625 m/s \(headroom_18c\) at s = 0.5 m",
        ),
        (dict(omega_max=1.0, v_min=0.09), r"no positive speed satisfies headroom_18c at s = 0.5 m"),
    ],
)
def test_infeasible_requests_name_cause_and_place(line_arc_line_path, limits, match):
    lim = Limits(**{**dict(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.5), **limits})
    with pytest.raises(InfeasibleError, match=match):
        plan_profile(line_arc_line_path, lim)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(v_max=-0.1, omega_max=2.0), "v_max: must be > 0, got -0.1"),
        (dict(v_max=0.1, omega_max=2.0, a_max=0.0), "a_max: must be > 0, got 0.0"),
        (dict(v_max=0.1, omega_max=2.0, m_x=0.1), "m_x: must be < v_max"),
        (dict(v_max=0.1, omega_max=2.0, axle=0.05), "v_wheel: the wheel-speed limit needs both"),
    ],
)
def test_bad_limits_name_the_field(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        Limits(**kwargs)


def test_sweep_refuses_jerk(line_arc_line_path, paper_limits):
    jl = ProfileLimits(**{**paper_limits.to_dict(), "jerk_max": 0.5})
    with pytest.raises(ParameterError, match="solver: 'sweep' cannot honour jerk_max"):
        plan_profile(line_arc_line_path, jl, solver="sweep")


def test_cap_names_are_reported(line_arc_line_path, paper_limits):
    prof = plan_profile(line_arc_line_path, paper_limits)
    assert set(prof.active) <= set(CAP_NAMES) | {"start", "end", "accel", "brake", "free"}


# ---------------------------------------------------------------- properties and nasty cases
import pathlib

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

CASES = yaml.safe_load((pathlib.Path(__file__).parent / "data" / "profile_cases.yaml").read_text())


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_nasty_profile_cases(case):
    path = Path.from_dict(case["path"])
    lim = Limits(**case["limits"])
    if "error" in case:
        with pytest.raises(InfeasibleError, match=case["error"].replace("(", r"\(").replace(")", r"\)")):
            plan_profile(path, lim)
        return
    prof = plan_profile(path, lim, grid=300)
    assert_within_limits(path, prof, lim)
    if "time" in case:
        assert prof.traversal_time == pytest.approx(case["time"], rel=1e-12)


segment = st.one_of(
    st.builds(Line, st.floats(0.01, 1.0)),
    st.builds(Arc, st.floats(0.03, 1.0), st.floats(0.1, 3.0).flatmap(lambda a: st.sampled_from([a, -a]))),
)


@settings(max_examples=25, deadline=None)
@given(
    segs=st.lists(segment, min_size=1, max_size=4),
    v_max=st.floats(0.05, 0.5),
    w_max=st.floats(0.5, 3.0),
    k_y=st.floats(0.0, 12.0),
    a_max=st.floats(0.02, 1.0),
)
def test_sweep_obeys_every_limit_and_matches_the_nlp(segs, v_max, w_max, k_y, a_max):
    path = Path((0.0, 0.0, 0.0), segs)
    lim = Limits(v_max=v_max, omega_max=w_max, k_y=k_y, a_max=a_max)
    g = knot_grid(path, 80)
    prof = sweep(g, lim)
    assert_within_limits(path, prof, lim)
    nlp = solve_nlp(g, lim)
    assert abs(nlp.traversal_time - prof.traversal_time) <= 1e-5 * prof.traversal_time
    # The sweep is pointwise maximal: the NLP's (feasible) optimum is nowhere faster.
    assert np.all(nlp.v <= prof.v * (1 + 1e-6) + 1e-9)


# ------------------------------------------------------------------ clothoids and turns on the spot
from toolkit.paths.chain import Turn, smooth_junctions  # noqa: E402
from toolkit.paths.profiles import turn_profile  # noqa: E402
from toolkit.paths.profiles.limits import ALPHA_MAX_DEFAULT  # noqa: E402
from toolkit.paths.profiles.toppra_ref import toppra_profile  # noqa: E402


def _angular_accel_at_ends(grid, prof):
    b = prof.v**2
    return (grid.kappa_start * prof.a + grid.dkappa * b[:-1], grid.kappa_end * prof.a + grid.dkappa * b[1:])


@pytest.fixture
def clothoid_path(line_arc_line_path):
    return smooth_junctions(line_arc_line_path, 0.1)


@pytest.mark.parametrize("alpha", [0.05, 0.5])
def test_clothoid_profiles_sweep_feasible_nlp_reference_toppra_agrees(clothoid_path, alpha):
    lim = Limits(v_max=0.1, omega_max=2.0, k_y=11.0, m_theta=0.05, a_max=0.5, alpha_max=alpha)
    g = knot_grid(clothoid_path, 400)
    sw, nlp = sweep(g, lim), solve_nlp(g, lim)
    # Both keep |kappa' v^2 + kappa a| <= alpha_max at both ends of every interval, hence on all of it (affine).
    for prof in (sw, nlp):
        for w_dot in _angular_accel_at_ends(g, prof):
            assert np.max(np.abs(w_dot)) <= alpha * (1 + 1e-6)
    # The sweep is conservative on clothoids: the NLP is faster, never slower, and the sweep says so.
    assert nlp.traversal_time <= sw.traversal_time + 1e-9
    assert sw.status.startswith("feasible") and nlp.status == "optimal"
    # toppra imposes the same coupled constraint at interval starts only (collocation), a relaxation of the
    # NLP's both ends: never slower, and within O(1/N) (the shrinking is the next test).
    T_top, _, _ = toppra_profile(g, lim)
    assert T_top <= nlp.traversal_time * (1 + 1e-6)
    assert (nlp.traversal_time - T_top) / nlp.traversal_time < 1e-2


def test_toppra_nlp_gap_on_clothoids_shrinks_with_the_grid(clothoid_path):
    lim = Limits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.5, alpha_max=0.05)
    gaps = []
    for n in (100, 400):
        g = knot_grid(clothoid_path, n)
        gaps.append(abs(toppra_profile(g, lim)[0] - solve_nlp(g, lim).traversal_time))
    assert gaps[1] < 0.5 * gaps[0]


def test_caps_hold_between_grid_points_on_clothoids(clothoid_path):
    lim = Limits(v_max=0.1, omega_max=0.4, k_y=0.0, a_max=0.5)
    prof = plan_profile(clothoid_path, lim, grid=120)
    s = np.linspace(0, clothoid_path.length, 20001)
    omega = np.abs(clothoid_path.curvature(s)) * prof(s)
    assert np.max(omega) <= 0.4 * (1 + 1e-9)


def test_kappa_prime_term_is_in_the_cap(clothoid_path):
    # A steep clothoid at high speed: kappa' v^2 alone would exceed alpha_max without the term.
    from toolkit.paths.chain import Clothoid

    p = Path((0, 0, 0), [Line(0.3), Clothoid(0.02, 0.0, 2.0), Clothoid(0.02, 2.0, 0.0), Line(0.3)])
    lim = Limits(v_max=0.1, omega_max=2.0, a_max=1.0, alpha_max=0.3)
    g = knot_grid(p, 300)
    prof = sweep(g, lim)
    dk = np.abs(g.dkappa)
    assert np.max(dk) == pytest.approx(100.0)
    for w_dot in _angular_accel_at_ends(g, prof):
        assert np.max(np.abs(w_dot)) <= 0.3 * (1 + 1e-9)
    assert np.max(prof.v) > 0.09  # the straights still reach full speed
    assert np.min(prof.v[np.isin(np.arange(g.n), np.flatnonzero(np.append(dk, 0) > 0))]) < 0.06


@pytest.mark.parametrize("angle", [0.3, math.pi / 2, -3 * math.pi])
def test_turn_profile_is_time_optimal_continuous_and_within_limits(angle):
    W, al = 1.2, 2.0
    t, psi, w, alpha = turn_profile(angle, W, al, omega_max=2.0)
    A = abs(angle)
    T_opt = A / W + W / al if A > W * W / al else 2 * math.sqrt(A / al)
    assert t[-1] == pytest.approx(T_opt, rel=1e-14)
    assert w[0] == 0 and w[-1] == 0 and np.max(np.abs(w)) <= W and psi[0] == -angle and psi[-1] == 0
    # Exact integrals on each phase: w and psi are what alpha integrates to.
    dt = np.diff(t)
    assert np.allclose(w[1:], w[:-1] + alpha * dt, atol=1e-14)
    assert np.allclose(psi[1:], psi[:-1] + w[:-1] * dt + 0.5 * alpha * dt**2, atol=1e-14)
    assert np.all(np.abs(alpha) <= al)


def test_turn_needs_headroom_for_k_theta():
    with pytest.raises(InfeasibleError, match=r"leaves no headroom .* \(18c\)"):
        turn_profile(1.0, 2.0, 1.0, omega_max=2.0)


def test_alpha_max_has_a_finite_default():
    lim = Limits(v_max=0.1, omega_max=2.0)
    assert lim.alpha_max == ALPHA_MAX_DEFAULT and math.isfinite(ALPHA_MAX_DEFAULT)
    assert lim.turn_rate == 2.0 and Limits(v_max=0.1, omega_max=2.0, m_theta=0.5).turn_rate == 1.5


@pytest.mark.parametrize("solver", ["sweep", "casadi"])
def test_paths_with_turns_stop_turn_and_go(solver):
    from toolkit.paths.chain import Clothoid

    p = Path((0, 0, 0), [Line(0.3), Turn(math.pi / 2), Clothoid(0.1, 0.0, 5.0), Arc(0.2, 1.0), Turn(-1.0), Line(0.2)])
    lim = Limits(v_max=0.1, omega_max=2.0, k_y=11.0, m_theta=0.5, a_max=0.05, alpha_max=1.0)
    prof = plan_profile(p, lim, solver=solver, grid=300)
    assert np.all(np.diff(prof.t) > 0)
    on_turn = np.diff(prof.s) == 0
    assert on_turn.sum() > 0 and np.all(prof.a[on_turn] == 0)
    assert np.all(prof.v[:-1][on_turn] == 0) and np.all(prof.v[1:][on_turn] == 0)
    assert np.max(np.abs(prof.w)) <= 1.5 + 1e-12
    # omega is continuous: the turn ramps start and end at 0, where the moving stretches are at rest.
    tau = np.linspace(0, prof.traversal_time, 20001)
    s, v, _ = prof.at_time(tau)
    psi, w_spin = prof.turn_at(tau)
    omega = p.curvature(s) * v + w_spin
    assert np.max(np.abs(np.diff(omega))) < 1.5 * 1.0 * (tau[1] - tau[0]) + 5 * 0.1 * (tau[1] - tau[0]) + 1e-9
    # The total turned on the spot is what the turns say; psi is 0 off turns at the end.
    assert psi[-1] == 0
    turned = np.sum(np.diff(tau) * 0.5 * (w_spin[1:] + w_spin[:-1]))
    assert turned == pytest.approx(math.pi / 2 - 1.0, abs=1e-6)


def test_a_start_speed_into_a_turn_is_refused():
    p = Path((0, 0, 0), [Turn(1.0), Line(0.3)])
    with pytest.raises(InfeasibleError, match="v_start = 0.05 m/s: the path starts with a turn"):
        plan_profile(p, Limits(v_max=0.1, omega_max=2.0, m_theta=0.1, v_start=0.05))


@pytest.mark.parametrize("alpha,binds", [(0.05, True), (5.0, False)])
def test_auto_takes_the_nlp_exactly_where_the_conservative_bound_binds(clothoid_path, alpha, binds):
    lim = Limits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.05, alpha_max=alpha)
    g = knot_grid(clothoid_path, 300)
    sw, nlp = sweep(g, lim), solve_nlp(g, lim)
    auto = plan_profile(clothoid_path, lim, grid=300)
    assert (sw.status != "optimal") == binds
    assert auto.solver == ("casadi" if binds else "sweep")
    if binds:
        assert nlp.traversal_time < sw.traversal_time * (1 - 1e-3)
    else:  # nothing conservative binds: the sweep is the exact problem's optimum
        assert abs(nlp.traversal_time - sw.traversal_time) < 1e-6 * sw.traversal_time


# ---------------------------------------------------------------- defaults, caps, the sampled reference of a turn
def test_one_set_of_defaults_keeps_v_ref_below_v_max_and_headroom_for_turns():
    from toolkit.paths.profiles.series import sampled_reference

    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0)
    assert lim.m_x == PROFILE_DEFAULTS.m_x(0.1) == 0.005 and lim.m_theta == PROFILE_DEFAULTS.m_theta(2.0) == 0.5
    assert lim.alpha_max == PROFILE_DEFAULTS.alpha_max == 2.0 and lim.turn_rate == 1.5
    prof = plan_profile(Path((0, 0, 0), [Line(1.0)]), lim)
    # (18b) strict: the peak is v_max - m_x, so k_x = v_max - v_ref >= m_x > 0 everywhere.
    assert prof.v.max() == pytest.approx(0.1 - 0.005, abs=1e-12) and 0.1 - prof.v.max() >= 0.005 - 1e-12
    ref = sampled_reference(
        Path((0, 0, 0), [Line(0.2), Turn(math.pi / 2), Line(0.2)]),
        plan_profile(Path((0, 0, 0), [Line(0.2), Turn(math.pi / 2), Line(0.2)]), lim),
        0.04,
    )
    assert np.max(np.abs(ref["omega_ref"])) == pytest.approx(2.0 - 0.5)  # k_theta >= m_theta at the turn


def test_v_max_minus_m_x_and_the_wheel_cap_in_closed_form():
    W, vw = 0.053, 0.095
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=0.0, m_x=0.013, m_theta=0.0, axle=W, v_wheel=vw)
    kappa = np.array([0.0, 1.0, 5.0, -12.5])
    caps = dict(zip(CAP_NAMES, lim.speed_caps(kappa)))
    assert np.array_equal(caps["v_max"], np.full(4, 0.1 - 0.013))
    # |v| + (W/2) |kappa| |v| <= v_wheel, the outer wheel: v <= v_wheel / (1 + W |kappa| / 2)
    assert np.allclose(caps["wheel"], vw / (1 + 0.5 * W * np.abs(kappa)), rtol=1e-15, atol=0)
    path = Path((0, 0, 0), [Line(0.3), Arc(0.08, math.pi / 2), Line(0.3)])
    prof = plan_profile(path, lim, grid=400)
    k = np.abs(path.curvature(prof.s))
    assert np.all(prof.v * (1 + 0.5 * W * k) <= vw * (1 + 1e-9))
    assert np.any(np.isclose(prof.v * (1 + 0.5 * W * k), vw, rtol=1e-9) & (k > 0))  # binding on the arc
    assert prof.v.max() <= 0.1 - 0.013 + 1e-12 and np.any(np.isclose(prof.v, 0.1 - 0.013, rtol=1e-12))


@pytest.mark.parametrize("T", [0.04, 0.1, 0.013])
def test_the_sampled_reference_carries_the_ramped_turn(T):
    from toolkit.paths.profiles.series import sampled_reference

    al, m_theta = 2.0, 0.5
    path = Path((0, 0, 0), [Line(0.3), Turn(-math.pi / 2), Line(0.3)])
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0, m_theta=m_theta, a_max=0.1, alpha_max=al)
    prof = plan_profile(path, lim)
    ref = sampled_reference(path, prof, T)
    t, th, v, w = ref["t"], ref["theta_ref"], ref["v_ref"], ref["omega_ref"]
    spin = v == 0
    assert np.min(w) == pytest.approx(-(2.0 - m_theta))  # the turn reaches omega_turn = omega_max - m_theta
    dt = np.diff(t)
    # theta_ref is continuous: no jump of -90 deg in one sample; each step is the integral of the ramp.
    assert np.max(np.abs(np.diff(th))) <= (2.0 - m_theta) * T + 1e-12
    assert np.all(np.abs(np.diff(th) - 0.5 * (w[1:] + w[:-1]) * dt) <= al * dt**2 / 4 + 1e-12)
    assert np.all(np.abs(np.diff(w)) <= al * dt + 1e-12)  # omega_ref ramps at alpha_max, never jumps
    assert th[-1] == pytest.approx(-math.pi / 2, abs=1e-12)
    # No standstill: between the start and the end, v_ref = omega_ref = 0 at one sample at most per junction.
    still = np.flatnonzero(spin & (w == 0))[1:-1]
    assert len(still) <= 2 and np.all(np.diff(still) > 1)
    # The turn takes its closed-form time: ramps W/alpha and a cruise (A - W^2/alpha)/W.
    W, A = 2.0 - m_theta, math.pi / 2
    turning = t[spin & (w != 0)]
    assert turning[-1] - turning[0] == pytest.approx(2 * W / al + (A - W * W / al) / W, abs=2 * T)


def test_cli_profile_uses_the_defaults_and_names_the_flag(tmp_path, capsys):
    import json

    from toolkit.cli.app import main

    f = tmp_path / "turn.yaml"
    f.write_text("start: [0, 0, 0]\nsegments:\n  - line: 0.3\n  - turn: {angle: 90}\n  - line: 0.2\n")
    out = tmp_path / "p.json"
    assert main(["profile", str(f), "--v-max", "0.1", "--omega-max", "2", "-o", str(out)]) == 0
    lim = json.loads(out.read_text())["limits"]
    assert lim["m_x"] == PROFILE_DEFAULTS.m_x(0.1) and lim["m_theta"] == PROFILE_DEFAULTS.m_theta(2.0)
    assert lim["alpha_max"] == PROFILE_DEFAULTS.alpha_max
    capsys.readouterr()
    code = main(["profile", str(f), "--v-max", "0.1", "--omega-max", "2", "--m-theta", "0", "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "set --m-theta > 0" in err and "Traceback" not in err
    with pytest.raises(SystemExit):
        main(["profile", "--help"])
    assert PROFILE_DEFAULTS.describe() in " ".join(capsys.readouterr().out.split())


def test_scenario_profiles_take_the_same_turn_default():
    from toolkit.scenarios.schema import scenario_from_dict

    robot = {"name": "a", "path": {"start": [0, 0, 0], "segments": [{"line": 0.2}, {"turn": {"angle": 90}}]}}
    for prof in ({"constant": 0.05}, {"segments": [0.05]}, {"optimal": {}}):
        sc = scenario_from_dict({"duration": 30, "robots": [{**robot, "profile": prof}]})
        w = np.max(np.abs(sc.robots[0].profile.w))
        assert w == pytest.approx(2.0 - PROFILE_DEFAULTS.m_theta(2.0)), prof
    opt = scenario_from_dict({"duration": 30, "robots": [{**robot, "profile": {"optimal": {}}}]}).robots[0].profile
    assert opt.limits.m_x == PROFILE_DEFAULTS.m_x(0.1) and opt.v.max() < 0.1


# ---------------------------------------------------------------- the caps of profiles/limits.py, term by term
# Each cap is the largest |v| that meets its constraint, so at v = cap the constraint holds with equality, and a
# constraint that is vacuous (kappa = 0, kappa' = 0, kappa + k_y = 0) gives the cap +inf. The curvatures include
# values in (0, 1], where 1/kappa and kappa differ in the direction of the inequality.
_KAPPA = np.array([0.0, 0.25, 0.8, 1.0, 3.0, -2.0, -0.5])
_DKAPPA = np.array([0.0, 0.5, 0.9, 2.0, 0.0, -4.0, 1.0])


@pytest.mark.parametrize("k_y", [0.0, 0.5, 11.0])
@pytest.mark.parametrize("m_theta", [0.0, 0.3])
def test_every_speed_cap_meets_its_constraint_with_equality(k_y, m_theta):
    W, vw, a_lat, alpha, v_max, m_x, omega_max = 0.05, 0.09, 0.05, 1.5, 0.1, 0.01, 2.0
    lim = ProfileLimits(
        v_max=v_max, omega_max=omega_max, k_y=k_y, m_x=m_x, m_theta=m_theta, a_lat=a_lat, axle=W, v_wheel=vw,
        alpha_max=alpha,
    )  # fmt: skip
    caps = dict(zip(CAP_NAMES, lim.speed_caps(_KAPPA, _DKAPPA)))
    assert set(caps) == set(CAP_NAMES) and all(c.shape == _KAPPA.shape for c in caps.values())
    k, dk = np.abs(_KAPPA), np.abs(_DKAPPA)
    curved, bent = k > 0, dk > 0

    def binds(name, coeff, power, rhs, where):  # coeff v^power == rhs at v = cap where active, cap = inf elsewhere
        cap = caps[name]
        assert np.allclose(coeff[where] * cap[where] ** power, rhs, rtol=1e-14, atol=0), name
        assert np.all(np.isposinf(cap[~where])), name

    assert np.array_equal(caps["v_max"], np.full(k.shape, v_max - m_x))  # (18b): k_x = v_max - v >= m_x
    binds("omega_max", k, 1, omega_max, curved)  # (14): |omega_ref| = |kappa| v <= omega_max
    binds("headroom_18c", k + k_y, 1, omega_max - m_theta, (k + k_y) > 0)  # (18c): (|kappa| + k_y) v <= ...
    binds("a_lat", k, 2, a_lat, curved)  # |kappa| v^2 <= a_lat
    binds("wheel", 1 + 0.5 * W * k, 1, vw, np.ones(k.shape, bool))  # the outer wheel at v_wheel
    binds("alpha_dkappa", dk, 2, alpha / 2, bent)  # |kappa'| v^2 <= alpha_max / 2


def test_absent_limits_give_no_cap():
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, alpha_max=None)
    caps = dict(zip(CAP_NAMES, lim.speed_caps(_KAPPA, _DKAPPA)))
    for name in ("a_lat", "wheel", "alpha_dkappa"):
        assert np.all(np.isposinf(caps[name])), name
    # with alpha_max but no kappa' given, the clothoid cap is absent too
    caps = dict(zip(CAP_NAMES, ProfileLimits(v_max=0.1, omega_max=2.0).speed_caps(_KAPPA)))
    assert np.all(np.isposinf(caps["alpha_dkappa"]))
    # no k_y and no curvature: (18c) is vacuous; a tiny k_y overflows to +inf, which is right and not warned about
    import warnings

    for k_y in (0.0, 5e-324):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            c = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=k_y).speed_caps(np.zeros(2))
        assert np.all(np.isposinf(c[CAP_NAMES.index("headroom_18c")])), k_y


def test_caps_are_computed_in_double_precision_whatever_the_input_dtype():
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=0.5, a_max=0.5, a_lat=0.05, axle=0.05, v_wheel=0.09)
    # integers are curvatures like any other
    ints = [0, 1, 3]
    assert np.array_equal(lim.speed_caps(ints, ints), lim.speed_caps(np.array(ints, float), np.array(ints, float)))
    assert np.array_equal(lim.accel_caps(ints, ints), lim.accel_caps(np.array(ints, float), np.array(ints, float)))
    # a float32 input gives the caps of its (exact) float64 values, not float32 arithmetic
    k32 = np.array([0.3, 0.7, 1.9], dtype=np.float32)
    k64 = k32.astype(np.float64)
    assert np.array_equal(lim.speed_caps(k32, k32), lim.speed_caps(k64, k64))
    assert np.array_equal(lim.accel_caps(k32, k32), lim.accel_caps(k64, k64))
    alpha_only = ProfileLimits(v_max=0.1, omega_max=2.0)  # the room alpha_max - dkappa_b, not cut by a_max
    assert np.array_equal(alpha_only.accel_caps(k64, k32), alpha_only.accel_caps(k64, k64))


def test_accel_caps_leave_exactly_alpha_max_for_kappa_a():
    # |kappa' v^2 + kappa a| <= alpha_max with kappa' v^2 <= dkappa_b: a = (alpha_max - dkappa_b) / |kappa| binds.
    kappa = np.array([0.0, 0.5, 1.0, -4.0, 2.0, 0.25])
    dkb = np.array([0.7, 0.3, 0.5, 3.0, 2.5, 0.0])
    alpha = 2.0
    cap = ProfileLimits(v_max=0.1, omega_max=2.0, alpha_max=alpha).accel_caps(kappa, dkb)
    k = np.abs(kappa)
    room = dkb < alpha
    assert np.all(np.isposinf(cap[k == 0]))  # a line: no angular acceleration from a
    act = (k > 0) & room
    assert np.allclose(k[act] * cap[act] + dkb[act], alpha, rtol=1e-15, atol=0)
    assert np.all(cap[(k > 0) & ~room] == 0.0)  # kappa' v^2 alone exceeds alpha_max: no room left for a
    # lines and arcs (no dkappa_b): a <= alpha_max / |kappa|
    cap0 = ProfileLimits(v_max=0.1, omega_max=2.0, alpha_max=alpha).accel_caps(kappa)
    assert np.allclose(k[k > 0] * cap0[k > 0], alpha, rtol=1e-15, atol=0) and np.all(np.isposinf(cap0[k == 0]))
    # the tangential limit caps every interval, and is the cap where alpha_max leaves more
    capa = ProfileLimits(v_max=0.1, omega_max=2.0, alpha_max=alpha, a_max=0.6).accel_caps(kappa, dkb)
    assert np.array_equal(capa, np.minimum(cap, 0.6)) and np.all(capa <= 0.6)
    # nothing limits a: inf everywhere
    free = ProfileLimits(v_max=0.1, omega_max=2.0, alpha_max=None).accel_caps(kappa, dkb)
    assert np.all(np.isposinf(free))
    assert np.array_equal(ProfileLimits(v_max=0.1, omega_max=2.0, alpha_max=None, a_max=0.6).accel_caps(kappa),
                          np.full(k.shape, 0.6))  # fmt: skip


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(omega_max=0.0), r"^omega_max: must be > 0, got 0\.0$"),
        (dict(k_y=-1.0), r"^k_y: must be >= 0, got -1\.0$"),
        (dict(v_start=-0.5), r"^v_start: must be >= 0, got -0\.5$"),
        (dict(m_x=0.2), r"^m_x: must be < v_max = 0\.1, got 0\.2$"),
        (dict(m_x=0.1), r"^m_x: must be < v_max = 0\.1, got 0\.1$"),  # m_x = v_max leaves k_x = 0
        (dict(m_theta=2.0), r"^m_theta: must be < omega_max = 2\.0, got 2\.0$"),  # k_theta = 0 at the limit
        (dict(m_theta=2.5), r"^m_theta: must be < omega_max = 2\.0, got 2\.5$"),
        (
            dict(m_theta=0.5, omega_turn=1.75),  # above omega_max - m_theta, below omega_max + m_theta
            r"^omega_turn: must be <= omega_max - m_theta = 1\.5 \(\(18c\) at v_ref = 0\), got 1\.75$",
        ),
        (dict(v_wheel=0.09), r"^axle: the wheel-speed limit needs both axle and v_wheel, got axle=None$"),
        (dict(axle=0.05), r"^v_wheel: the wheel-speed limit needs both axle and v_wheel, got v_wheel=None$"),
    ],
)
def test_refused_limits_say_which_bound_and_by_how_much(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        ProfileLimits(**{"v_max": 0.1, "omega_max": 2.0, **kwargs})


def test_turn_rate_may_equal_its_18c_bound_and_not_exceed_it():
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, m_theta=0.5, omega_turn=1.5)  # exactly omega_max - m_theta
    assert lim.turn_rate == 1.5 and lim.omega_max - lim.turn_rate == lim.m_theta  # k_theta = m_theta at the peak
    with pytest.raises(ParameterError, match="omega_turn"):
        ProfileLimits(v_max=0.1, omega_max=2.0, m_theta=0.5, omega_turn=math.nextafter(1.5, 2.0))
    assert ProfileLimits(v_max=0.1, omega_max=2.0, m_theta=math.nextafter(2.0, 0.0)).m_theta < 2.0


def test_defaults_round_trip_and_describe_the_turn_they_give():
    import re

    from toolkit.paths.profiles.limits import ProfileDefaults

    d = ProfileDefaults(m_x_fraction=0.1, m_theta_fraction=0.4, alpha_max=3.0)
    assert d.to_dict() == {"m_x_fraction": 0.1, "m_theta_fraction": 0.4, "alpha_max": 3.0}
    assert ProfileDefaults(**PROFILE_DEFAULTS.to_dict()) == PROFILE_DEFAULTS
    for defaults in (PROFILE_DEFAULTS, d):
        text = defaults.describe()
        frac = float(re.search(r"turns on the spot at ([0-9.]+) omega_max", text).group(1))
        assert frac == pytest.approx(1 - defaults.m_theta_fraction, abs=1e-12)  # omega_turn = omega_max - m_theta
        assert float(re.search(r"m_x = ([0-9.]+) v_max", text).group(1)) == defaults.m_x_fraction
    # the global defaults describe the turn ProfileLimits actually makes
    lim = ProfileLimits(v_max=1.0, omega_max=4.0)
    frac = float(re.search(r"turns on the spot at ([0-9.]+) omega_max", PROFILE_DEFAULTS.describe()).group(1))
    assert lim.turn_rate == pytest.approx(frac * lim.omega_max, abs=1e-12)


def test_str_lists_every_given_limit_and_omits_zero_headroom_and_boundaries():
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=1.0, m_x=0.0, m_theta=0.5, a_max=0.2, alpha_max=None)
    assert str(lim) == "v_max=0.1, omega_max=2, k_y=1, m_theta=0.5, a_max=0.2"
    lim = ProfileLimits(
        v_max=0.1, omega_max=2.0, k_y=0.0, m_x=0.01, m_theta=0.0, axle=0.05, v_wheel=0.09, v_start=0.02,
        v_end=0.0, v_min=0.001,
    )  # fmt: skip
    assert (
        str(lim) == "v_max=0.1, omega_max=2, m_x=0.01, axle=0.05, v_wheel=0.09, alpha_max=2, v_start=0.02, v_min=0.001"
    )
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, m_x=0.0, m_theta=0.0, v_end=1.0, alpha_max=None)
    assert str(lim) == "v_max=0.1, omega_max=2, v_end=1"
