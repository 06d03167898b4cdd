"""Controller (15): the paper's (32), backend agreement, (18) => (14), validation."""

import casadi as ca
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit import CASADI, RATIONAL, SYMPY, TANH, ComplementGain, ConstantGain, Kostic2009, ParameterError


def law_32(x_e, y_e, th_e, v_ref, w_ref, v_max=0.1, w_max=2.0):
    """Equation (32a)-(32b), typed from the paper (only this test types it)."""
    sinc = np.where(th_e == 0, 1.0, np.sin(th_e) / np.where(th_e == 0, 1.0, th_e))
    v = v_ref * np.cos(th_e) + (v_max - abs(v_ref)) * np.tanh(20 * x_e)
    w = (
        w_ref
        + 11 * v_ref * 20 * y_e / np.sqrt(1 + (20 * x_e) ** 2 + (20 * y_e) ** 2) * sinc
        + (w_max - abs(w_ref) - 11 * v_ref) * np.tanh(0.5 * th_e)
    )
    return v, w


def states(rng, n):
    x_e = rng.normal(scale=0.3, size=n)
    y_e = rng.normal(scale=0.3, size=n)
    th = rng.uniform(-np.pi, np.pi, size=n)
    th[:5] = [0.0, np.pi, -np.pi + 1e-12, np.pi - 1e-9, 1e-300]
    v_ref = rng.uniform(0.0, 0.1, size=n)
    w_ref = rng.uniform(-0.9, 0.9, size=n)
    return x_e, y_e, th, v_ref, w_ref


def test_paper_experiment_is_equation_32(paper_controller, rng):
    args = states(rng, 2000)
    v, w = paper_controller(*args)
    v32, w32 = law_32(*args)
    assert np.max(np.abs(v - v32)) <= 1e-16
    assert np.max(np.abs(w - w32)) <= 8 * np.finfo(float).eps  # a few ulp of |omega| <= 2


def test_paper_experiment_at_theta_e_zero_exactly(paper_controller):
    v, w = paper_controller(0.01, 0.02, 0.0, 0.05, 0.3)
    v32, w32 = law_32(0.01, 0.02, 0.0, 0.05, 0.3)
    assert np.isfinite(w) and abs(v - v32) == 0.0 and abs(w - w32) <= 1e-16


@pytest.mark.parametrize("family", [TANH, RATIONAL], ids=["tanh", "rational"])
def test_three_backends_agree(family, rng):
    ctrl = Kostic2009(
        k_y=7.0, k_xy=3.0, c_x=5.0, c_theta=0.8, v_max=0.5, omega_max=3.0, saturation_x=family, saturation_theta=family
    )
    args = states(rng, 400)
    v_np, w_np = ctrl(*args)
    sx = sp.symbols("x_e y_e theta_e v_ref omega_ref", real=True)
    v_s, w_s = ctrl(*sx, ops=SYMPY)
    f_sym = sp.lambdify(sx, [v_s, w_s], "numpy")
    v_l, w_l = f_sym(*args)
    cx = [ca.SX.sym(str(s)) for s in sx]
    f_ca = ca.Function("ctrl", cx, list(ctrl(*cx, ops=CASADI)))
    v_c, w_c = (np.asarray(o).ravel() for o in f_ca(*args))
    for a, b in [(v_np, v_l), (v_np, v_c), (w_np, w_l), (w_np, w_c)]:
        assert np.max(np.abs(a - b)) <= 1e-12


def test_output_shape_follows_robots(paper_controller):
    n = 7
    v, w = paper_controller(np.zeros(n), np.zeros(n), np.zeros(n), np.full(n, 0.05), np.zeros(n))
    assert v.shape == (n,) and w.shape == (n,)


finite = dict(allow_nan=False, allow_infinity=False)


@settings(max_examples=300, deadline=None)
@given(
    x_e=st.floats(-1e3, 1e3, **finite),
    y_e=st.floats(-1e3, 1e3, **finite),
    th=st.floats(-np.pi, np.pi, **finite),
    u=st.floats(-0.999, 0.999),
    w=st.floats(-1.0, 1.0),
    fx=st.floats(0.0, 1.0),
    ft=st.floats(0.0, 1.0),
    family=st.sampled_from([TANH, RATIONAL]),
)
def test_bounds_18_imply_limits_14(x_e, y_e, th, u, w, fx, ft, family):
    """For any state, and any constant gains within (18b)-(18c), the inputs satisfy (14)."""
    v_max, w_max, k_y = 0.1, 2.0, 11.0
    v_ref = u * v_max
    room = w_max - k_y * abs(v_ref)
    omega_ref = w * 0.999 * room
    k_x = fx * (v_max - abs(v_ref))
    k_th = ft * (w_max - abs(omega_ref) - k_y * abs(v_ref))
    if k_x <= 0 or k_th <= 0:
        return
    ctrl = Kostic2009(
        k_y=k_y,
        k_xy=20.0,
        c_x=20.0,
        c_theta=0.5,
        v_max=v_max,
        omega_max=w_max,
        saturation_x=family,
        saturation_theta=family,
        k_x=ConstantGain(k_x),
        k_theta=ConstantGain(k_th),
    )
    v, om = ctrl(x_e, y_e, th, v_ref, omega_ref)
    assert abs(v) <= v_max * (1 + 1e-12)
    assert abs(om) <= w_max * (1 + 1e-12)


def test_gains_violating_18_give_a_counterexample_to_14():
    """k_theta above (18c) by 0.1 rad/s: a search over the states finds |omega| > omega_max.

    With c_theta = 0.5, tanh(c_theta theta_e) <= tanh(pi/2) = 0.92 on (-pi, pi], so the
    bound of (18c) is not reached there; c_theta = 5 makes the saturation bite.
    """
    v_ref, w_ref = 0.08, 0.5
    k_th = 2.0 - 0.5 - 11 * 0.08 + 0.1
    ctrl = Kostic2009(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=5.0, v_max=0.1, omega_max=2.0, k_theta=ConstantGain(k_th))
    y = np.linspace(-5, 5, 2001)
    th = np.linspace(-np.pi, np.pi, 2001)
    Y, TH = np.meshgrid(y, th)
    _, om = ctrl(np.zeros_like(Y), Y, TH, v_ref, w_ref)
    worst = np.unravel_index(np.argmax(np.abs(om)), om.shape)
    assert np.abs(om[worst]) > 2.0, "the search must find a violation of (14)"
    kx = ConstantGain(0.1 - 0.08 + 0.01)
    v, _ = Kostic2009(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0, k_x=kx)(
        np.array([50.0]), 0.0, 0.0, v_ref, w_ref
    )
    assert v[0] > 0.1


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("k_y", -1.0, "k_y: must be > 0, got -1.0"),
        ("c_theta", 0.0, "c_theta: must be > 0, got 0.0"),
        ("v_max", float("nan"), "v_max: must be finite"),
        ("k_xy", "20", "k_xy: must be a number"),
    ],
)
def test_invalid_gains_name_field_and_value(paper_controller, field, value, message):
    with pytest.raises(ParameterError, match=message.replace("(", r"\(")):
        paper_controller.with_gains(**{field: value})


def test_invalid_schedules_and_families():
    base = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    with pytest.raises(ParameterError, match="k_x.margin: must be >= 0, got -0.01"):
        Kostic2009(**base, k_x=ComplementGain(-0.01))
    with pytest.raises(ParameterError, match="k_x.margin: must be < the limit 0.1, got 0.2"):
        Kostic2009(**base, k_x=ComplementGain(0.2))
    with pytest.raises(ParameterError, match="k_theta.value: must be > 0"):
        Kostic2009(**base, k_theta=ConstantGain(0.0))
    with pytest.raises(ParameterError, match="saturation_x: must be one of rational, tanh, got 'atan'"):
        Kostic2009(**base, saturation_x="atan")


def test_symbolic_gains_are_accepted_only_when_declared_positive():
    k = sp.Symbol("k_y", positive=True)
    Kostic2009(k_y=k, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    with pytest.raises(ParameterError, match="declare the symbol positive"):
        Kostic2009(k_y=sp.Symbol("k_y"), k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)


def test_complement_schedule_is_18_with_equality(paper_controller):
    k_x, k_th = paper_controller.gains(np.array([0.03, -0.05]), np.array([0.4, -0.2]))
    assert np.allclose(k_x, [0.07, 0.05], rtol=0, atol=1e-16)
    assert np.allclose(k_th, [2 - 0.4 - 0.33, 2 - 0.2 - 0.55], rtol=0, atol=1e-15)


def test_the_controllers_follow_the_documented_protocols():
    from toolkit.controllers import JLN2001, Clipped, Jiang1997, Kanayama1990
    from toolkit.controllers.base import Form15, TrackingLaw, missing_members

    paper = Kostic2009.paper_experiment()
    assert isinstance(paper, Form15) and isinstance(paper, TrackingLaw)
    for law in (Kanayama1990(1.0, 220.0, 14.5), Jiang1997(0.725, 1.0, 220.0), JLN2001(22.0, 0.05, 20.0, 1.45, 0.5)):
        assert isinstance(law, TrackingLaw) and not isinstance(law, Form15)
        assert "gains" in missing_members(law, Form15)
    assert not isinstance(object(), TrackingLaw)
    assert isinstance(Clipped(Kanayama1990(1.0, 220.0, 14.5)), TrackingLaw)


def test_theorem1_hypotheses_of_32_are_relations_on_the_references():
    import sympy as sp

    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF, theorem1_hypotheses

    hyps = {h.name: h.relation for h in theorem1_hypotheses(Kostic2009.paper_experiment())}
    # v_max = 0.1 is the double it holds (3602879701896397 / 2^55), not the decimal 1/10
    assert hyps["|v_ref| < v_max"] == sp.Lt(sp.Abs(V_REF), sp.Rational(0.1))
    assert hyps["k_theta(t) > 0 (18c)"] == sp.Gt(2 - sp.Abs(OMEGA_REF) - 11 * sp.Abs(V_REF), 0)
    assert hyps["|v_ref| + k_x <= v_max (18b)"] is sp.true  # the complement schedule meets (18b) with equality
    h = next(h for h in theorem1_hypotheses(Kostic2009.paper_experiment()) if h.name == "k_theta(t) > 0 (18c)")
    ok = h.holds_at(np.array([0.1, 0.1, 0.05]), np.array([0.85, 0.95, 1.0]))
    assert ok.tolist() == [True, False, True]  # |omega_ref| < 0.9 at full speed
