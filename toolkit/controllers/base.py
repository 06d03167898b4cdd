"""What every tracking controller offers: the call, its limits, and its proof data.

A controller is a frozen object called as
``controller(x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY) -> (v, omega)``,
vectorised with NumPy (arrays of shape ``(n,)``) and symbolic with SymPy or
CasADi. For the derivations it also declares its Lyapunov function and its
claimed dissipation: ``dV/dt = -sum(weight * z * phi(z))``, each term
nonpositive because ``weight >= 0`` under the stated hypotheses and ``phi`` is
a sector function (``z phi(z) >= 0``). ``derivations/`` checks the claim
against the derivative of ``V`` along the closed loop built from the call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

__all__ = ["DissipationTerm", "ScheduledGain", "ConstantGain", "ComplementGain"]


@dataclass(frozen=True)
class DissipationTerm:
    """One term ``-weight * z * phi(z)`` of a claimed Lyapunov derivative.

    Attributes
    ----------
    weight : expression
        Must be >= 0 under the controller's hypotheses.
    z : expression
        The argument.
    phi : callable
        ``phi(z)``; must satisfy ``z phi(z) >= 0`` (a sector function).
    label : str
        What the term is, for reports.
    sector : str
        Why ``z phi(z) >= 0``: ``"square"`` (phi is the identity) or the name
        of a saturation family whose S-membership is proved in the derivations.
    scale : expression or None
        The bound ``r`` of the saturation, which must be > 0 (``k_x``, ``k_theta``).
    hypothesis : str
        LaTeX of the hypothesis that makes ``weight >= 0`` when SymPy cannot
        decide it alone (e.g. ``v_ref >= 0`` for Kanayama's law).
    """

    weight: Any
    z: Any
    phi: Callable[[Any], Any]
    label: str
    sector: str
    scale: Any = None
    hypothesis: str = ""

    def value(self):
        """The term ``-weight * z * phi(z)``."""
        return -self.weight * self.z * self.phi(self.z)


@dataclass(frozen=True)
class ScheduledGain:
    """Base of the gain schedules ``k_x(t)``, ``k_theta(t)`` of (15)."""


@dataclass(frozen=True)
class ConstantGain(ScheduledGain):
    """A constant gain ``k``; must be positive, and (18b)/(18c) must hold for the references."""

    value: Any

    def describe(self) -> str:
        return f"constant {self.value}"


@dataclass(frozen=True)
class ComplementGain(ScheduledGain):
    """The complement of the references, the paper's choice in (32).

    ``k_x = v_max - |v_ref| - margin`` or
    ``k_theta = omega_max - |omega_ref| - k_y |v_ref| - margin``: (18b)/(18c)
    with equality minus a margin ``>= 0``.
    """

    margin: Any = 0.0

    def describe(self) -> str:
        return "complement of the references" + (f" minus margin {self.margin}" if self.margin else "")
