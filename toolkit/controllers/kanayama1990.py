"""Kanayama, Kimura, Miyazaki and Noguchi (ICRA 1990): the classic kinematic tracking law.

``v = v_ref cos theta_e + K_x x_e``,
``omega = omega_ref + v_ref (K_y y_e + K_theta sin theta_e)``,
with ``V = (x_e^2 + y_e^2)/2 + (1 - cos theta_e)/K_y`` and
``dV/dt = -K_x x_e^2 - v_ref K_theta sin^2(theta_e) / K_y`` (needs ``v_ref >= 0``).
Critical damping of the linearisation: ``K_y = K_theta^2 / 4``. Unsaturated:
wrap it in :class:`~toolkit.controllers.saturated.Clipped` or
:class:`~toolkit.controllers.saturated.Scaled` to respect (14).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from toolkit._validate import positive
from toolkit.controllers.base import DissipationTerm
from toolkit.model.ops import NUMPY, Ops

__all__ = ["Kanayama1990"]


@dataclass(frozen=True)
class Kanayama1990:
    """Kanayama et al. 1990 tracking law (unsaturated).

    Parameters
    ----------
    K_x, K_y, K_theta : float
        Positive gains [1/s, 1/m^2, 1/m].
    v_max, omega_max : float
        Limits (used by the saturation wrappers and the checks, not by the law).
    """

    K_x: Any
    K_y: Any
    K_theta: Any
    v_max: Any = 0.1
    omega_max: Any = 2.0

    name = "kanayama1990"
    title = "Kanayama et al. 1990"

    def __post_init__(self):
        for f in ("K_x", "K_y", "K_theta", "v_max", "omega_max"):
            object.__setattr__(self, f, positive(f, getattr(self, f)))

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        v = v_ref * ops.cos(theta_e) + self.K_x * x_e
        omega = omega_ref + v_ref * (self.K_y * y_e + self.K_theta * ops.sin(theta_e))
        return v, omega

    def lyapunov(self, x_e, y_e, theta_e, ops: Ops = NUMPY):
        return (x_e**2 + y_e**2) / 2 + (1 - ops.cos(theta_e)) / self.K_y

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        return (
            DissipationTerm(self.K_x, x_e, lambda z: z, "x_e term", "square"),
            DissipationTerm(
                v_ref * self.K_theta / self.K_y,
                ops.sin(theta_e),
                lambda z: z,
                "theta_e term",
                "square",
                hypothesis=r"v_{\mathrm{ref}} \ge 0",
            ),
        )

    def describe(self) -> dict:
        return {"controller": self.name, "K_x": float(self.K_x), "K_y": float(self.K_y), "K_theta": float(self.K_theta)}
