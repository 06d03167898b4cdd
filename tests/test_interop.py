"""python-control interop: the tracking system, and the exact linearisation against control.linearize."""

import math

import control as ct
import numpy as np
import pytest

from toolkit import Arc, Kostic2009, Line, Path, ProfileLimits, plan_profile
from toolkit.analysis.interop import error_system, linearize_closed_loop, local_modes, tracking_system
from toolkit.controllers import Jiang1997, Kanayama1990
from toolkit.fleet import track
from toolkit.fleet.references import RobotReference


def reference(dt, duration=12.0):
    path = Path((0.0, 0.0, 0.0), [Line(0.3), Arc(0.3, math.pi / 2), Line(0.5)])
    prof = plan_profile(path, ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05))
    t = np.arange(int(round(duration / dt)) + 1) * dt
    s, v, w, x, y, th = RobotReference("r", path, prof).desired_at(t)
    return t, np.vstack([x, y, th, v, w])


def test_tracking_system_runs_in_python_control_and_matches_the_harness_at_first_order():
    ctrl = Kostic2009.paper_experiment()
    x0 = np.array([0.02, -0.03, 0.2])
    t_f, U = reference(0.001)
    sys = tracking_system(ctrl)
    resp = ct.input_output_response(sys, t_f, U, x0, solve_ivp_kwargs={"rtol": 1e-10, "atol": 1e-12})
    truth = np.asarray(resp.states)
    errs = []
    steps = [0.04, 0.02, 0.01, 0.005]
    for T in steps:
        t, R = reference(T)
        (X, Y, TH), _ = track(
            ctrl, *(R[i][:, None] for i in range(5)), (np.array([x0[0]]), np.array([x0[1]]), np.array([x0[2]])), T
        )
        k = np.searchsorted(t_f, t[:-1] + 1e-12)  # common times
        errs.append(np.max(np.hypot(X[:-1, 0][: len(k)] - truth[0, k], Y[:-1, 0][: len(k)] - truth[1, k])))
    slope = np.polyfit(np.log(steps), np.log(errs), 1)[0]
    assert 0.8 < slope < 1.3, f"ZOH converges to continuous time at order {slope:.2f}"
    assert errs[-1] < 2e-4


def test_tracking_system_composes_with_interconnect():
    ctrl = Kostic2009.paper_experiment()
    sys = tracking_system(ctrl, name="robot")
    ref = ct.nlsys(
        None,
        lambda t, x, u, p: np.array([0.05 * t, 0.0, 0.0, 0.05, 0.0]),
        inputs=0,
        outputs=["x_ref", "y_ref", "theta_ref", "v_ref", "omega_ref"],
        name="ref",
    )
    loop = ct.interconnect([ref, sys], inplist=[], outlist=["robot.x", "robot.y", "robot.theta"])
    resp = ct.input_output_response(loop, np.linspace(0, 20, 201), 0, [0.0, 0.05, 0.0])
    assert abs(resp.outputs[1, -1]) < 1e-3  # the lateral error of 5 cm has decayed


@pytest.mark.parametrize(
    "law",
    [Kostic2009.paper_experiment(), Kanayama1990(1.0, 220.0, 14.5), Jiang1997(0.725, 1.0, 220.0)],
    ids=lambda c: c.name,
)
@pytest.mark.parametrize("op", [(0.05, 0.0), (0.05, 0.2), (0.02, -0.3)])
def test_exact_linearisation_agrees_with_python_control_finite_differences(law, op):
    exact = linearize_closed_loop(law, *op)
    fd = ct.linearize(error_system(law, *op), np.zeros(3), np.zeros(2))
    assert np.max(np.abs(exact.A - fd.A)) < 1e-4
    assert np.max(np.abs(exact.B - fd.B)) < 1e-6


def test_linearisation_closed_form_for_the_paper_controller():
    # About zero error: dx = -k_x c_x x + w_ref y, dy = -w_ref x + v_ref th,
    # dth = -k_y k_xy v_ref y - k_theta c_theta th.
    v, w = 0.05, 0.2
    A = linearize_closed_loop(Kostic2009.paper_experiment(), v, w).A
    kx, kth = 0.1 - v, 2.0 - w - 11 * v
    want = np.array([[-kx * 20, w, 0.0], [-w, 0.0, v], [0.0, -11 * 20 * v, -kth * 0.5]])
    assert np.max(np.abs(A - want)) < 1e-14


def test_matched_baselines_have_the_same_local_poles_as_32():
    p32 = local_modes(Kostic2009.paper_experiment(), 0.05, 0.0)[0]
    for law in (Kanayama1990(1.0, 220.0, 14.5), Jiang1997(0.725, 1.0, 220.0)):
        assert np.max(np.abs(np.sort_complex(local_modes(law, 0.05, 0.0)[0]) - np.sort_complex(p32))) < 1e-12


def test_compiled_stages_agree_with_the_numpy_loop():
    ctrl = Kostic2009.paper_experiment()
    t, R = reference(0.04, duration=30.0)
    rows = [R[i][:, None].repeat(3, axis=1) for i in range(5)]
    p0 = (np.array([0.0, 0.02, -0.05]), np.array([0.0, -0.03, 0.04]), np.array([0.0, 0.2, -0.4]))
    (Xn, Yn, THn), (Vn, Wn) = track(ctrl, *rows, p0, 0.04, compiled=False)
    (Xc, Yc, THc), (Vc, Wc) = track(ctrl, *rows, p0, 0.04, compiled=True)
    assert np.max(np.abs(Xc - Xn)) < 1e-13 and np.max(np.abs(THc - THn)) < 1e-12 and np.max(np.abs(Wc - Wn)) < 1e-12

    def no_casadi(x_e, y_e, theta_e, v_ref, omega_ref):  # a plain NumPy law: the loop falls back to NumPy
        return 0.05 + 0.0 * x_e, 0.0 * x_e

    (X1, _, _), _ = track(no_casadi, *rows, p0, 0.04)
    (X2, _, _), _ = track(no_casadi, *rows, p0, 0.04, compiled=False)
    assert np.array_equal(X1, X2)
