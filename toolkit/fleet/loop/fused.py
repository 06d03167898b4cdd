"""A fused NumPy evaluation of the saturated tracking law (15) for the fleet loop's hot path.

:class:`~toolkit.controllers.kostic2009.Kostic2009` evaluates (15a)-(15b) through its gain schedule,
its saturation families and the :class:`~toolkit.model.ops.Ops` namespace: general (SymPy and CasADi use
the same code), but about a dozen Python calls per sample on top of the NumPy work. :func:`fused_law`
returns a callable with the same signature that performs *the same floating-point operations in the
same order* (so the loop's results stay bit-for-bit identical) with the Python layers removed:
``|v_ref|`` is computed once instead of twice, a zero margin is not subtracted (``a - 0.0 == a``
exactly), and ``sin(theta_e)/theta_e`` takes the exact path of :func:`toolkit.model.ops._np_sinc`.

Any other controller (or a Kostic2009 with a gain or saturation this module does not know) is
returned unchanged.
"""

from __future__ import annotations

import numpy as np

from toolkit.controllers.base import ComplementGain, ConstantGain
from toolkit.model.shaping import RATIONAL, TANH

__all__ = ["fused_law"]


def fused_law(ctrl):
    """The fast evaluator of ``ctrl`` for NumPy arrays of shape (n,), or ``ctrl`` itself.

    Parameters
    ----------
    ctrl : callable
        ``ctrl(x_e, y_e, theta_e, v_ref, omega_ref) -> (v, omega)``.

    Returns
    -------
    callable
        Same signature and, for a :class:`Kostic2009` with tanh or rational saturations and
        constant or complement gains, bit-identical results to ``ctrl`` (15a)-(15b).
    """
    from toolkit.controllers.kostic2009 import Kostic2009

    if type(ctrl) is not Kostic2009:
        return ctrl
    if ctrl.saturation_x not in (TANH, RATIONAL) or ctrl.saturation_theta not in (TANH, RATIONAL):
        return ctrl
    if not all(isinstance(g, (ConstantGain, ComplementGain)) for g in (ctrl.k_x, ctrl.k_theta)):
        return ctrl
    try:
        k_y, k_xy, c_x, c_th = (float(ctrl.k_y), float(ctrl.k_xy), float(ctrl.c_x), float(ctrl.c_theta))
        v_max, w_max = float(ctrl.v_max), float(ctrl.omega_max)
    except TypeError:  # symbolic gains: not for the NumPy loop
        return ctrl
    k_yxy = k_y * k_xy  # the law's left-to-right product ``k_y * k_xy * y_e * ...`` starts with it
    kx_const = isinstance(ctrl.k_x, ConstantGain)
    kth_const = isinstance(ctrl.k_theta, ConstantGain)
    kx_val = float(ctrl.k_x.value) if kx_const else float(ctrl.k_x.margin)
    kth_val = float(ctrl.k_theta.value) if kth_const else float(ctrl.k_theta.margin)
    # By equality, as the eligibility test above: a copied or unpickled controller holds equal, not identical, ones
    tanh_x, tanh_th = ctrl.saturation_x == TANH, ctrl.saturation_theta == TANH
    sqrt, tanh, cos, sin, divide, multiply, add, subtract = (
        np.sqrt,
        np.tanh,
        np.cos,
        np.sin,
        np.divide,
        np.multiply,
        np.add,
        np.subtract,
    )

    def sigma(z, is_tanh):
        # (10b) tanh(z) or (10a) z / sqrt(1 + z z), in the families' own operation order.
        if is_tanh:
            return tanh(z, out=z)
        return z / sqrt(1 + z * z)

    def law(x_e, y_e, theta_e, v_ref, omega_ref):
        av = None
        # Scheduled gains (Kostic2009.gains): k_x = v_max - |v_ref| - margin, or a constant.
        if kx_const:
            k_x = kx_val + 0 * v_ref
        else:
            av = np.abs(v_ref)
            k_x = subtract(v_max, av)
            if kx_val != 0.0:
                k_x -= kx_val
        if kth_const:
            k_th = kth_val + 0 * omega_ref
        else:
            if av is None:
                av = np.abs(v_ref)
            k_th = subtract(w_max, np.abs(omega_ref))
            k_th -= multiply(k_y, av)
            if kth_val != 0.0:
                k_th -= kth_val
        # (15a) v = v_ref cos(theta_e) + k_x sigma(c_x x_e)
        v = multiply(v_ref, cos(theta_e))
        v += multiply(k_x, sigma(multiply(c_x, x_e), tanh_x), out=k_x)
        # (15b) omega = omega_ref + k_y k_xy y_e v_ref / root * sinc(theta_e) + k_theta sigma(c_theta theta_e)
        a = multiply(k_xy, x_e)
        multiply(a, a, out=a)
        a += 1
        b = multiply(k_xy, y_e)
        multiply(b, b, out=b)
        a += b
        root = sqrt(a, out=a)
        g = multiply(k_yxy, y_e)
        g *= v_ref
        divide(g, root, out=g)
        sn = divide(sin(theta_e), theta_e, out=np.ones(theta_e.shape), where=theta_e != 0)
        g *= sn
        w = add(omega_ref, g, out=g)
        w += multiply(k_th, sigma(multiply(c_th, theta_e), tanh_th), out=k_th)
        return v, w

    return law
