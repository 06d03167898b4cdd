"""Jiang, Lefeber and Nijmeijer (Systems & Control Letters 2001), the paper's [8]: RECONSTRUCTED.

No text of [8] was available; this law is reconstructed from its Lyapunov function
``V = ln(1 + x_e^2 + y_e^2)/2 + theta_e^2 / (2 l)``:

``v = v_ref cos theta_e + s_1(x_e)``,
``omega = omega_ref + l v_ref y_e / (1 + x_e^2 + y_e^2) sin(theta_e)/theta_e + s_2(theta_e)``,

with saturations ``s_1(x) = r_x tanh(c_x x)``, ``s_2(t) = r_theta tanh(c_theta t)``, giving
``dV/dt = -x_e s_1(x_e)/(1 + x_e^2 + y_e^2) - theta_e s_2(theta_e) / l``. Its y_e term is not monotone
in y_e: it peaks at |y_e| = 1 and decays, which is what the paper's advantage (i) says it fixes.
Inputs are bounded by ``|v| <= |v_ref| + r_x`` and ``|omega| <= |omega_ref| + l |v_ref| / 2 + r_theta``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from toolkit._validate import positive
from toolkit.controllers.base import DissipationTerm
from toolkit.model.ops import NUMPY, Ops
from toolkit.model.shaping import TANH

__all__ = ["JLN2001"]


@dataclass(frozen=True)
class JLN2001:
    """Jiang-Lefeber-Nijmeijer 2001 saturated tracking law (reconstructed; see the module docstring).

    Parameters
    ----------
    l : float
        Gain of the y_e term [1/m].
    r_x, c_x, r_theta, c_theta : float
        Levels [m/s, rad/s] and slopes [1/m, 1/rad] of the tanh saturations.
    v_max, omega_max : float
        Limits.
    """

    l: Any
    r_x: Any
    c_x: Any
    r_theta: Any
    c_theta: Any
    v_max: Any = 0.1
    omega_max: Any = 2.0

    name = "jln2001"
    title = "Jiang, Lefeber & Nijmeijer 2001 (reconstructed)"

    def __post_init__(self):
        for f in ("l", "r_x", "c_x", "r_theta", "c_theta", "v_max", "omega_max"):
            object.__setattr__(self, f, positive(f, getattr(self, f)))

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        v = v_ref * ops.cos(theta_e) + TANH(self.r_x, self.c_x * x_e, ops)
        omega = (
            omega_ref
            + self.l * v_ref * y_e / (1 + x_e**2 + y_e**2) * ops.sinc(theta_e)
            + TANH(self.r_theta, self.c_theta * theta_e, ops)
        )
        return v, omega

    def lyapunov(self, x_e, y_e, theta_e, ops: Ops = NUMPY):
        from toolkit.model.ops import SYMPY

        log = __import__("sympy").log if ops is SYMPY else __import__("numpy").log
        return log(1 + x_e**2 + y_e**2) / 2 + theta_e**2 / (2 * self.l)

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        return (
            DissipationTerm(
                1 / (self.c_x * (1 + x_e**2 + y_e**2)),
                self.c_x * x_e,
                lambda z: TANH(self.r_x, z, ops),
                "x_e term",
                "tanh",
                scale=self.r_x,
            ),
            DissipationTerm(
                1 / (self.c_theta * self.l),
                self.c_theta * theta_e,
                lambda z: TANH(self.r_theta, z, ops),
                "theta_e term",
                "tanh",
                scale=self.r_theta,
            ),
        )

    def input_bounds(self, v_ref, omega_ref, ops: Ops = NUMPY):
        """``|v| <= |v_ref| + r_x``, ``|omega| <= |omega_ref| + l |v_ref| / 2 + r_theta``."""
        return ops.abs(v_ref) + self.r_x, ops.abs(omega_ref) + self.l * ops.abs(v_ref) / 2 + self.r_theta

    def describe(self) -> dict:
        return {
            "controller": self.name,
            "l": float(self.l),
            "r_x": float(self.r_x),
            "c_x": float(self.c_x),
            "r_theta": float(self.r_theta),
            "c_theta": float(self.c_theta),
            "reconstructed": True,
        }
