"""python-control interop: the tracking loop as a NonlinearIOSystem, and exact linearisations.

``tracking_system(controller)`` is robot (1) closed with a controller, inputs
``(x_ref, y_ref, theta_ref, v_ref, omega_ref)``, states ``(x, y, theta)``,
usable in ``control.input_output_response`` and ``control.interconnect``.
``error_system(controller)`` is the closed-loop error dynamics (4) with
additive input disturbances ``(dv, domega)``, references as parameters.
``linearize_closed_loop`` differentiates it exactly (CasADi AD of the very
code the simulator runs, not finite differences) and returns a
``control.StateSpace``.
"""

from __future__ import annotations

import numpy as np

from toolkit.model.ops import CASADI
from toolkit.model.unicycle import error_dynamics, tracking_error, vector_field

__all__ = ["tracking_system", "error_system", "linearize_closed_loop", "local_modes"]


def tracking_system(controller, name: str = "tracking"):
    """The closed loop robot + controller in continuous time, as a ``control.NonlinearIOSystem``.

    Parameters
    ----------
    controller : callable
        ``controller(x_e, y_e, theta_e, v_ref, omega_ref) -> (v, omega)``.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``x_ref, y_ref, theta_ref, v_ref, omega_ref``; states and outputs ``x, y, theta``.
    """
    import control as ct

    def updfcn(t, z, u, params=None):
        e = tracking_error(z[0], z[1], z[2], u[0], u[1], u[2])
        v, w = controller(*e, u[3], u[4])
        return vector_field(t, z, (v, w))

    return ct.nlsys(
        updfcn,
        None,
        inputs=["x_ref", "y_ref", "theta_ref", "v_ref", "omega_ref"],
        states=["x", "y", "theta"],
        outputs=["x", "y", "theta"],
        name=name,
    )


def error_system(controller, v_ref: float, omega_ref: float, name: str = "error_dynamics"):
    """Closed-loop error dynamics (4) under ``controller``, inputs ``(dv, domega)`` added to its output.

    Parameters
    ----------
    controller : callable
        ``controller(x_e, y_e, theta_e, v_ref, omega_ref) -> (v, omega)``.
    v_ref, omega_ref : float
        The reference's constant velocities [m/s, rad/s], fixed when the system is built.
    name : str
        The system's name in python-control.

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``dv`` [m/s] and ``domega`` [rad/s]; states and outputs ``x_e, y_e, theta_e`` [m, m, rad].
    """
    import control as ct

    def updfcn(t, e, u, params=None):
        v, w = controller(e[0], e[1], e[2], v_ref, omega_ref)
        return np.array(error_dynamics(e[0], e[1], e[2], v + u[0], w + u[1], v_ref, omega_ref))

    return ct.nlsys(
        updfcn,
        None,
        inputs=["dv", "domega"],
        states=["x_e", "y_e", "theta_e"],
        outputs=["x_e", "y_e", "theta_e"],
        name=name,
    )


def linearize_closed_loop(controller, v_ref: float, omega_ref: float):
    """Exact linearisation of the closed-loop error dynamics at zero error, as a ``control.StateSpace``.

    The Jacobians are CasADi's algorithmic derivatives of the toolkit's own
    controller and error dynamics (exact to round-off, including ``sinc`` at 0).

    Parameters
    ----------
    controller : controller with a CasADi-capable call
    v_ref, omega_ref : float
        Operating point [m/s, rad/s].

    Returns
    -------
    control.StateSpace
        ``A`` (3x3), ``B`` (3x2, inputs ``dv, domega``), ``C = I``, ``D = 0``.
    """
    import casadi as ca
    import control as ct

    e = ca.SX.sym("e", 3)
    u = ca.SX.sym("u", 2)
    v, w = controller(e[0], e[1], e[2], v_ref, omega_ref, ops=CASADI)
    f = ca.vertcat(*error_dynamics(e[0], e[1], e[2], v + u[0], w + u[1], v_ref, omega_ref, ops=CASADI))
    jac = ca.Function("closed_loop_jacobians", [e, u], [ca.jacobian(f, e), ca.jacobian(f, u)])
    A, B = (np.asarray(m, dtype=float) for m in jac(np.zeros(3), np.zeros(2)))
    return ct.ss(
        A,
        B,
        np.eye(3),
        np.zeros((3, 2)),
        inputs=["dv", "domega"],
        states=["x_e", "y_e", "theta_e"],
        outputs=["x_e", "y_e", "theta_e"],
    )


def local_modes(controller, v_ref: float, omega_ref: float):
    """Poles, natural frequencies and damping ratios of the linearised closed loop, sorted by frequency.

    Parameters
    ----------
    controller : controller with a CasADi-capable call
        As for :func:`linearize_closed_loop`.
    v_ref, omega_ref : float
        Operating point [m/s, rad/s].

    Returns
    -------
    poles : ndarray of complex, shape (3,)
        Eigenvalues of ``A`` [1/s].
    wn : ndarray, shape (3,)
        Natural frequencies ``|pole|`` [rad/s], increasing (ties by the poles' imaginary parts).
    zeta : ndarray, shape (3,)
        Damping ratios ``-Re(pole) / |pole|`` (dimensionless).
    """
    import control as ct

    sys = linearize_closed_loop(controller, v_ref, omega_ref)
    wn, zeta, poles = ct.damp(sys, doprint=False)
    order = np.lexsort((np.imag(poles), wn))
    return np.asarray(poles)[order], np.asarray(wn)[order], np.asarray(zeta)[order]
