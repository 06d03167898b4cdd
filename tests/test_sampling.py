"""Sample-time bound: closed forms at rest, agreement with finite differences and with the continuous loop."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit import Kostic2009
from toolkit.analysis.interop import linearize_closed_loop
from toolkit.model.unicycle import tracking_error, zoh_step
from toolkit.verify.sampling import BoundStatus, discrete_linearisation, sample_time_bound, spectral_radius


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
