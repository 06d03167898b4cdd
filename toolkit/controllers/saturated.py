"""Saturation wrappers that make an unsaturated law respect (14).

``Clipped``: ``v, omega`` clipped separately to ``[-v_max, v_max]``, ``[-omega_max, omega_max]``
(changes the path curvature ``omega / v`` when one input clips).
``Scaled``: ``(v, omega) / max(1, |v|/v_max, |omega|/omega_max)`` (keeps the curvature).

The Lyapunov claim of the wrapped law holds where no input saturates; the
wrapper itself is outside the proof, and its ``dissipation`` says so by
delegating to the unsaturated law.
"""

from __future__ import annotations

from dataclasses import dataclass

from toolkit.model.ops import NUMPY, Ops

__all__ = ["Clipped", "Scaled"]


def _clip(u, lim, ops):
    return ops.where(u > lim, lim + 0 * u, ops.where(u < -lim, -lim + 0 * u, u))


@dataclass(frozen=True)
class Clipped:
    """``law`` with each input clipped to its limit.

    Parameters
    ----------
    law : controller
        The unsaturated law ``law(x_e, y_e, theta_e, v_ref, omega_ref, ops) -> (v, omega)``, with
        ``v_max`` [m/s] and ``omega_max`` [rad/s]; its ``lyapunov`` and ``dissipation`` are delegated to.
    """

    law: object

    @property
    def name(self):
        return f"{self.law.name}+clip"

    @property
    def title(self):
        return f"{self.law.title}, clipped"

    @property
    def v_max(self):
        return self.law.v_max

    @property
    def omega_max(self):
        return self.law.omega_max

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        v, w = self.law(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return _clip(v, self.law.v_max, ops), _clip(w, self.law.omega_max, ops)

    def lyapunov(self, *a, **k):
        return self.law.lyapunov(*a, **k)

    def dissipation(self, *a, **k):
        return self.law.dissipation(*a, **k)

    def input_bounds(self, v_ref, omega_ref, ops: Ops = NUMPY):
        return self.law.v_max + 0 * v_ref, self.law.omega_max + 0 * omega_ref

    def describe(self) -> dict:
        return {**self.law.describe(), "saturation": "clip"}


@dataclass(frozen=True)
class Scaled(Clipped):
    """``law`` with both inputs scaled by the same factor (curvature-preserving).

    Parameters
    ----------
    law : controller
        The unsaturated law, as for :class:`Clipped`; ``(v, omega)`` is divided by
        ``max(1, |v| / v_max, |omega| / omega_max)``.
    """

    @property
    def name(self):
        return f"{self.law.name}+scale"

    @property
    def title(self):
        return f"{self.law.title}, scaled"

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        v, w = self.law(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        rv, rw = ops.abs(v) / self.law.v_max, ops.abs(w) / self.law.omega_max
        m = ops.where(rv > rw, rv, rw)
        s = ops.where(m > 1, m, 1 + 0 * m)
        return v / s, w / s

    def describe(self) -> dict:
        return {**self.law.describe(), "saturation": "scale"}
