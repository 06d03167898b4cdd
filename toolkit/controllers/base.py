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

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

__all__ = [
    "DissipationTerm",
    "ScheduledGain",
    "ConstantGain",
    "ComplementGain",
    "TrackingLaw",
    "Form15",
    "missing_members",
    "law_arguments",
    "EXTRA_ARGUMENTS",
]

#: The optional keyword arguments a law may take beyond the state and the references (issue 30): the time
#: ``t`` [s] and the reference accelerations ``v_ref_dot`` [m/s^2], ``omega_ref_dot`` [rad/s^2].
EXTRA_ARGUMENTS = ("t", "v_ref_dot", "omega_ref_dot")


@runtime_checkable
class TrackingLaw(Protocol):
    """What a user supplies for ``cftc derive --controller FILE.py:NAME`` (and for a fleet).

    ``__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops, *, t, v_ref_dot, omega_ref_dot) -> (v, omega)``: the
    law, written against the math namespace ``ops`` (NumPy, SymPy and CasADi must give the same values: claim
    ``backends``). The keyword arguments ``t`` [s], ``v_ref_dot`` [m/s^2] and ``omega_ref_dot`` [rad/s^2] are
    optional: a law that does not name them in its signature is called without them (:func:`law_arguments`);
    one that does is checked for every ``t >= 0`` and every reference acceleration (the same keywords on
    ``gains`` and ``dissipation``).
    ``lyapunov(x_e, y_e, theta_e, ops) -> V``: the Lyapunov function (19).
    ``dissipation(x_e, y_e, theta_e, v_ref, omega_ref, ops) -> tuple of DissipationTerm``: the claimed
    right-hand side of (20). ``v_max``, ``omega_max``: the limits (14).
    """

    v_max: Any
    omega_max: Any

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=..., *, t=..., v_ref_dot=..., omega_ref_dot=...): ...

    def lyapunov(self, x_e, y_e, theta_e, ops=...): ...

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=...): ...


@runtime_checkable
class Form15(TrackingLaw, Protocol):
    """A law of the form (15): also declares the constants of (18a) and the schedules of (18b)-(18c).

    ``gains(v_ref, omega_ref, ops) -> (k_x, k_theta)`` are the saturation levels of (15a), (15b);
    ``saturation_x(r, z, ops)``, ``saturation_theta(r, z, ops)`` evaluate ``r sigma(z)``. With these the
    claims (18) => (14), (22)-(24), (23), (25) and (27) apply.
    """

    k_y: Any
    k_xy: Any
    c_x: Any
    c_theta: Any
    saturation_x: Any
    saturation_theta: Any

    def gains(self, v_ref, omega_ref, ops=...): ...


def law_arguments(obj, method: str = "__call__") -> frozenset:
    """The optional arguments of :data:`EXTRA_ARGUMENTS` that ``obj.<method>`` takes, read from its signature.

    A ``**kwargs`` catch-all takes all of them. A signature that cannot be read (a builtin) takes none.

    Parameters
    ----------
    obj : object
        The law.
    method : str
        ``"__call__"``, ``"gains"`` or ``"dissipation"``.

    Returns
    -------
    frozenset of str
    """
    fn = getattr(type(obj), method, None)
    if fn is None:
        return frozenset()
    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return frozenset()
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return frozenset(EXTRA_ARGUMENTS)
    return frozenset(
        n for n in EXTRA_ARGUMENTS if n in params and params[n].kind is not inspect.Parameter.POSITIONAL_ONLY
    )


def missing_members(obj, proto) -> list[str]:
    """The members of ``proto`` that ``obj`` lacks (for a not-applicable claim's reason)."""
    names = ("v_max", "omega_max", "lyapunov", "dissipation")
    if proto is Form15:
        names += ("k_y", "k_xy", "c_x", "c_theta", "saturation_x", "saturation_theta", "gains")
    return sorted(n for n in names if not hasattr(obj, n))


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
        A label for reports (``"square"`` or the family's name). It proves
        nothing: the derivations decide ``sigma = phi / scale`` in S from its
        expression, whatever it is called.
    scale : expression or None
        The bound ``r`` of the saturation, which must be > 0 (``k_x``, ``k_theta``);
        ``phi(z) = scale * sigma(z)``.
    hypothesis : sympy relation, vocabulary string, or tuple of them
        The hypothesis on the references that makes ``weight >= 0`` when SymPy
        cannot decide it alone (e.g. ``sympy.Ge(V_REF, 0)`` or ``"v_ref >= 0"``
        for Kanayama's law): see :mod:`toolkit.controllers.hypotheses`. It is either proved
        from the domain or listed as an assumption; free text is refused, and
        no hypothesis excuses a weight SymPy finds negative.
    """

    weight: Any
    z: Any
    phi: Callable[[Any], Any]
    label: str
    sector: str
    scale: Any = None
    hypothesis: Any = ""

    def value(self):
        """The term ``-weight * z * phi(z)``."""
        return -self.weight * self.z * self.phi(self.z)


@dataclass(frozen=True)
class ScheduledGain:
    """Base of the gain schedules ``k_x(t)``, ``k_theta(t)`` of (15)."""


@dataclass(frozen=True)
class ConstantGain(ScheduledGain):
    """A constant gain ``k``; must be positive, and (18b)/(18c) must hold for the references.

    Parameters
    ----------
    value : float or sympy expression
        The gain: ``k_x`` [m/s] or ``k_theta`` [rad/s], > 0 (checked by the controller that holds it).
    """

    value: Any

    def describe(self) -> str:
        return f"constant {self.value}"


@dataclass(frozen=True)
class ComplementGain(ScheduledGain):
    """The complement of the references, the paper's choice in (32).

    ``k_x = v_max - |v_ref| - margin`` or
    ``k_theta = omega_max - |omega_ref| - k_y |v_ref| - margin``: (18b)/(18c)
    with equality minus a margin ``>= 0``.

    Parameters
    ----------
    margin : float or sympy expression
        Headroom left under the limit, ``>= 0`` and below it: [m/s] for ``k_x``, [rad/s] for
        ``k_theta`` (checked by the controller that holds it).
    """

    margin: Any = 0.0

    def describe(self) -> str:
        return "complement of the references" + (f" minus margin {self.margin}" if self.margin else "")
