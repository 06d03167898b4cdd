"""Jiang and Nijmeijer (Automatica 1997): the global kinematic tracking law, as commonly implemented.

``v = v_ref cos theta_e + c_2 x_e``,
``omega = omega_ref + gamma v_ref y_e sin(theta_e)/theta_e + c_1 theta_e``,
with ``V = (x_e^2 + y_e^2)/2 + theta_e^2 / (2 gamma)`` and
``dV/dt = -c_2 x_e^2 - (c_1 / gamma) theta_e^2``. Unsaturated.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from toolkit._validate import positive
from toolkit.controllers.base import DissipationTerm
from toolkit.model.ops import NUMPY, Ops

__all__ = ["Jiang1997"]


@dataclass(frozen=True)
class Jiang1997:
    """Jiang & Nijmeijer 1997 global tracking law (unsaturated).

    Parameters
    ----------
    c_1, c_2, gamma : float
        Positive gains [1/s, 1/s, 1/m^2].
    v_max, omega_max : float
        Limits (for the wrappers and checks).
    """

    c_1: Any
    c_2: Any
    gamma: Any
    v_max: Any = 0.1
    omega_max: Any = 2.0

    name = "jiang1997"
    title = "Jiang & Nijmeijer 1997"

    def __post_init__(self):
        for f in ("c_1", "c_2", "gamma", "v_max", "omega_max"):
            object.__setattr__(self, f, positive(f, getattr(self, f)))

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        v = v_ref * ops.cos(theta_e) + self.c_2 * x_e
        omega = omega_ref + self.gamma * v_ref * y_e * ops.sinc(theta_e) + self.c_1 * theta_e
        return v, omega

    def lyapunov(self, x_e, y_e, theta_e, ops: Ops = NUMPY):
        return (x_e**2 + y_e**2) / 2 + theta_e**2 / (2 * self.gamma)

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        return (
            DissipationTerm(self.c_2, x_e, lambda z: z, "x_e term", "square"),
            DissipationTerm(self.c_1 / self.gamma, theta_e, lambda z: z, "theta_e term", "square"),
        )

    def describe(self) -> dict:
        return {"controller": self.name, "c_1": float(self.c_1), "c_2": float(self.c_2), "gamma": float(self.gamma)}
