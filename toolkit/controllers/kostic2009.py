"""The saturated tracking controller (15) of Kostic et al. (CDC 2009).

::

    v = v_ref cos theta_e + phi_{k_x, c_x}(c_x x_e)                         (15a)
    omega = omega_ref + k_y k_xy y_e v_ref / sqrt(1 + (k_xy x_e)^2 + (k_xy y_e)^2)
            * sin(theta_e)/theta_e + phi_{k_theta, c_theta}(c_theta theta_e)  (15b)

with ``phi_{r,c}(c z) = r sigma(c z)`` from a saturation family (10a)/(10b).
Theorem 1: with (18a) ``k_y, k_xy, c_x, c_theta > 0`` constant, (18b)
``k_x <= v_max - |v_ref|`` and (18c) ``k_theta <= omega_max - |omega_ref| - k_y |v_ref|``,
the inputs satisfy (14) and the zero tracking error is globally asymptotically
stable, with Lyapunov function (19).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from toolkit._validate import nonnegative, positive
from toolkit.controllers.base import ComplementGain, ConstantGain, DissipationTerm, ScheduledGain
from toolkit.errors import ParameterError, fmt
from toolkit.model.ops import NUMPY, Ops
from toolkit.model.shaping import TANH, Saturation, saturation_family

__all__ = ["Kostic2009"]


@dataclass(frozen=True)
class Kostic2009:
    """Saturated tracking controller (15), with gain schedules k_x(t), k_theta(t).

    Parameters
    ----------
    k_y, k_xy, c_x, c_theta : float
        Positive constant gains of (15) (condition (18a)). SymPy symbols
        declared positive are accepted, for the derivations.
    v_max, omega_max : float
        Input limits (14) [m/s, rad/s].
    saturation_x, saturation_theta : Saturation
        Families of ``phi_{k_x,c_x}`` and ``phi_{k_theta,c_theta}`` (default tanh (10b)).
    k_x, k_theta : ScheduledGain
        ``ConstantGain(k)`` or ``ComplementGain(margin)``; the default is the
        paper's complement of the references, as in (32).

    Examples
    --------
    >>> c = Kostic2009.paper_experiment()
    >>> v, omega = c(0.0, 0.0, 0.0, 0.05, 0.0)
    >>> float(v), float(omega)
    (0.05, 0.0)
    """

    k_y: Any
    k_xy: Any
    c_x: Any
    c_theta: Any
    v_max: Any
    omega_max: Any
    saturation_x: Saturation = TANH
    saturation_theta: Saturation = TANH
    k_x: ScheduledGain = field(default_factory=ComplementGain)
    k_theta: ScheduledGain = field(default_factory=ComplementGain)

    name = "kostic2009"
    title = "Kostic et al. 2009, saturated tracking (15)"
    equation = "(15)"

    def __post_init__(self):
        for name in ("k_y", "k_xy", "c_x", "c_theta", "v_max", "omega_max"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        for name in ("saturation_x", "saturation_theta"):
            val = getattr(self, name)
            if isinstance(val, str):
                object.__setattr__(self, name, saturation_family(val, name))
            elif not isinstance(val, Saturation):
                raise ParameterError(f"{name}: must be a Saturation or 'tanh'/'rational', got {fmt(val)}")
        for name in ("k_x", "k_theta"):
            g = getattr(self, name)
            if isinstance(g, ConstantGain):
                object.__setattr__(self, name, ConstantGain(positive(f"{name}.value", g.value)))
            elif isinstance(g, ComplementGain):
                object.__setattr__(self, name, ComplementGain(nonnegative(f"{name}.margin", g.margin)))
            else:
                raise ParameterError(f"{name}: must be ConstantGain or ComplementGain, got {fmt(g)}")
        _check_margin("k_x.margin", self.k_x, self.v_max)
        _check_margin("k_theta.margin", self.k_theta, self.omega_max)

    def __repr__(self) -> str:
        """The gains with their units and the saturation families by name (no function addresses)."""

        def sat(s):
            return f"{s.name!r}" + (f" {s.equation}" if getattr(s, "equation", "") else "")

        def num(x, unit):
            return f"{x:g} {unit}" if isinstance(x, (int, float)) else f"{x} {unit}"

        return (
            f"Kostic2009(k_y={num(self.k_y, 'rad/m')}, k_xy={num(self.k_xy, '1/m')}, c_x={num(self.c_x, '1/m')}, "
            f"c_theta={num(self.c_theta, '1/rad')}, v_max={num(self.v_max, 'm/s')}, "
            f"omega_max={num(self.omega_max, 'rad/s')}, saturation_x={sat(self.saturation_x)}, "
            f"saturation_theta={sat(self.saturation_theta)}, k_x={self.k_x!r}, k_theta={self.k_theta!r})"
        )

    # ------------------------------------------------------------------ factories
    @classmethod
    def paper_experiment(cls) -> Kostic2009:
        """Controller (32) of the paper's experiments.

        ``v_max = 0.1`` m/s, ``omega_max = 2`` rad/s, ``c_x = 20``, ``k_xy = 20``,
        ``k_y = 11``, ``c_theta = 0.5``, tanh saturation, ``k_x = v_max - |v_ref|``,
        ``k_theta = omega_max - |omega_ref| - 11 v_ref``.
        """
        return cls(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)

    def with_gains(self, **changes) -> Kostic2009:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    # ------------------------------------------------------------------ the law
    def gains(self, v_ref, omega_ref, ops: Ops = NUMPY):
        """The scheduled gains ``(k_x, k_theta)`` at the given references.

        Returns
        -------
        tuple
            ``k_x`` [m/s] and ``k_theta`` [rad/s], shaped like the references.
        """
        if isinstance(self.k_x, ConstantGain):
            k_x = self.k_x.value + 0 * v_ref
        else:
            k_x = self.v_max - ops.abs(v_ref) - self.k_x.margin
        if isinstance(self.k_theta, ConstantGain):
            k_theta = self.k_theta.value + 0 * omega_ref
        else:
            k_theta = self.omega_max - ops.abs(omega_ref) - self.k_y * ops.abs(v_ref) - self.k_theta.margin
        return k_x, k_theta

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        """Evaluate (15a)-(15b).

        Parameters
        ----------
        x_e, y_e, theta_e : array_like, shape (n,)
            Tracking errors (3) [m, m, rad].
        v_ref, omega_ref : array_like, shape (n,)
            Reference velocities [m/s, rad/s].
        ops : Ops
            Math namespace.

        Returns
        -------
        tuple
            ``(v, omega)`` [m/s, rad/s].
        """
        k_x, k_theta = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        omega = (
            omega_ref
            + self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)
            + self.saturation_theta(k_theta, self.c_theta * theta_e, ops)
        )
        return v, omega

    # ------------------------------------------------------------------ proof data
    def lyapunov(self, x_e, y_e, theta_e, ops: Ops = NUMPY):
        """Lyapunov function (19): ``k_y/k_xy (sqrt(1 + k_xy^2 |e_xy|^2) - 1) + theta_e^2 / 2``."""
        root = ops.sqrt(1 + self.k_xy**2 * (x_e**2 + y_e**2))
        return self.k_y / self.k_xy * root + theta_e**2 / 2 - self.k_y / self.k_xy

    def dissipation(self, x_e, y_e, theta_e, v_ref, omega_ref, ops: Ops = NUMPY):
        """The claimed right-hand side of (20), as sector terms.

        ``dV/dt = -k_y k_xy x_e phi_x(c_x x_e) / sqrt(1 + (k_xy x_e)^2 + (k_xy y_e)^2)
        - theta_e phi_theta(c_theta theta_e)``.
        """
        k_x, k_theta = self.gains(v_ref, omega_ref, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        sx, st = self.saturation_x, self.saturation_theta
        return (
            DissipationTerm(
                weight=self.k_y * self.k_xy / (self.c_x * root),
                z=self.c_x * x_e,
                phi=lambda z: sx(k_x, z, ops),
                label="x_e term of (20)",
                sector=sx.name,
                scale=k_x,
            ),
            DissipationTerm(
                weight=1 / self.c_theta,
                z=self.c_theta * theta_e,
                phi=lambda z: st(k_theta, z, ops),
                label="theta_e term of (20)",
                sector=st.name,
                scale=k_theta,
            ),
        )

    def sector_gains(self, v_ref, omega_ref, ops: Ops = NUMPY):
        """The bounds ``r`` that the sector terms need positive: ``k_x``, ``k_theta``."""
        return self.gains(v_ref, omega_ref, ops)

    def input_bounds(self, v_ref, omega_ref, ops: Ops = NUMPY):
        """Triangle-inequality bounds on ``|v|`` and ``|omega|`` (proof of (18) => (14)).

        ``|v| <= |v_ref| + k_x`` and ``|omega| <= |omega_ref| + k_y |v_ref| + k_theta``,
        using ``|cos| <= 1``, ``|sinc| <= 1``, ``|phi_{r,c}| <= r`` and
        ``|k_xy y_e| / sqrt(1 + (k_xy x_e)^2 + (k_xy y_e)^2) < 1``.
        """
        k_x, k_theta = self.gains(v_ref, omega_ref, ops)
        return ops.abs(v_ref) + k_x, ops.abs(omega_ref) + self.k_y * ops.abs(v_ref) + k_theta

    @property
    def hypotheses(self) -> tuple[str, ...]:
        """Theorem 1's hypotheses on the references, as LaTeX (one source: :mod:`toolkit.controllers.hypotheses`)."""
        from toolkit.controllers.hypotheses import theorem1_hypotheses

        return tuple(h.latex() for h in theorem1_hypotheses(self))

    def headroom_k_y(self) -> Any:
        """The gain ``k_y`` that (18c) charges against ``omega_max`` per unit ``|v_ref|``."""
        return self.k_y

    def describe(self) -> dict:
        """Plain-data description (for reports and result files)."""
        return {
            "controller": self.name,
            "k_y": _num(self.k_y),
            "k_xy": _num(self.k_xy),
            "c_x": _num(self.c_x),
            "c_theta": _num(self.c_theta),
            "v_max": _num(self.v_max),
            "omega_max": _num(self.omega_max),
            "saturation_x": self.saturation_x.name,
            "saturation_theta": self.saturation_theta.name,
            "k_x": self.k_x.describe(),
            "k_theta": self.k_theta.describe(),
        }


def _num(x):
    try:
        return float(x)
    except TypeError:
        return str(x)


def _check_margin(field_name, gain, limit):
    if isinstance(gain, ComplementGain):
        try:
            too_big = bool(gain.margin >= limit)
        except TypeError:  # symbolic: cannot decide, accept
            return
        if too_big:
            raise ParameterError(f"{field_name}: must be < the limit {fmt(limit)}, got {fmt(gain.margin)}")
