"""The built-in subjects of the claims: the paper's controller (32) and the general (15) with symbolic gains."""

from __future__ import annotations

import sympy as sp

from toolkit.controllers import ComplementGain, ConstantGain, Kostic2009
from toolkit.model.shaping import RATIONAL, TANH

__all__ = ["general_controller", "general_complement_controller", "default_subjects"]


def _symbolic_15(family, k_x, k_theta) -> Kostic2009:
    """Controller (15) with k_y, k_xy, c_x, c_theta, v_max, omega_max positive symbols and the given schedules."""
    k_y, k_xy, c_x, c_th, v_max, w_max = sp.symbols("k_y k_xy c_x c_theta v_max omega_max", positive=True)
    return Kostic2009(
        k_y=k_y,
        k_xy=k_xy,
        c_x=c_x,
        c_theta=c_th,
        v_max=v_max,
        omega_max=w_max,
        saturation_x=family,
        saturation_theta=family,
        k_x=k_x,
        k_theta=k_theta,
    )


def general_controller(family=TANH) -> Kostic2009:
    """Controller (15) with every gain a positive symbol and constant k_x, k_theta.

    Parameters
    ----------
    family : Saturation
        The saturation of both channels (default :data:`toolkit.model.shaping.TANH`).

    Returns
    -------
    Kostic2009
        k_y, k_xy, c_x, c_theta, v_max, omega_max, k_x, k_theta positive SymPy symbols.
    """
    k_x, k_th = sp.symbols("k_x k_theta", positive=True)
    return _symbolic_15(family, ConstantGain(k_x), ConstantGain(k_th))


def general_complement_controller(family=TANH) -> Kostic2009:
    """Controller (15) with symbolic gains and the complement schedules of (32) with symbolic margins.

    Parameters
    ----------
    family : Saturation
        The saturation of both channels (default :data:`toolkit.model.shaping.TANH`).

    Returns
    -------
    Kostic2009
        As :func:`general_controller`, with ``k_x(t) = v_max - |v_ref| - m_x`` and
        ``k_theta(t) = omega_max - |omega_ref| - k_y |v_ref| - m_theta`` (margins ``m_x, m_theta >= 0`` symbols).
    """
    m_x, m_th = sp.symbols("m_x m_theta", nonnegative=True)
    return _symbolic_15(family, ComplementGain(m_x), ComplementGain(m_th))


def default_subjects():
    """``(name, controller)`` pairs: (32), the general (15) for both families, and (15) with scheduled gains.

    Returns
    -------
    list of (str, controller)
        ``paper-32``, ``general-15-tanh``, ``general-15-rational`` and ``general-15-scheduled``.
    """
    return [
        ("paper-32", Kostic2009.paper_experiment()),
        ("general-15-tanh", general_controller(TANH)),
        ("general-15-rational", general_controller(RATIONAL)),
        ("general-15-scheduled", general_complement_controller(TANH)),
    ]
