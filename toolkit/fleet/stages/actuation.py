"""The actuate stage of the loop: commanded ``(v, omega)`` -> what the wheels deliver over the sample.

An actuator model is any object with the :class:`Actuator` protocol: ``start(n)`` returns its
initial memory, ``apply(memory, k, v, omega, T)`` returns the next memory and the rates
``(v_a, omega_a)`` the robot moves with during sample k (held by the ZOH motion stage).

:class:`MotorActuator` chains, per robot:

1. wheel speed limits: the wheel speeds ``(v -+ omega b / 2) / r`` are scaled down together to
   ``wheel_speed_max`` (the ratio is kept, so the commanded arc is kept);
2. a first-order lag ``tau du_a/dt = u - u_a`` with the command held over the sample, solved exactly:
   ``u_a(t_k + h) = u + (u_a(t_k) - u) exp(-h / tau)``. The rates moved with are the *means* of that
   response over the sample, ``u + (u_a(t_k) - u) (tau / T)(1 - exp(-T / tau))``, so the arc length
   and the heading change over the sample are exact (the arc shape uses the mean curvature);
3. a wheel deadband on the rim speeds (Coulomb-like): ``sign(u) max(|u| - d, 0)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from toolkit._validate import nonnegative, positive
from toolkit.errors import ParameterError

__all__ = ["Actuator", "IdealActuator", "MotorActuator", "deadband"]


@runtime_checkable
class Actuator(Protocol):
    """The actuate stage: commanded rates -> delivered rates over one sample (arrays of shape (n,))."""

    def start(self, n: int) -> object:
        """The actuator's memory before the first sample."""
        ...

    def apply(self, memory: object, k: int, v: np.ndarray, omega: np.ndarray, T: float) -> tuple:
        """``(memory', (v_a, omega_a))``: the rates [m/s, rad/s] held during sample ``k`` of length ``T`` [s]."""
        ...


class IdealActuator:
    """The paper's assumption: the robot moves with the commanded rates."""

    exact = True

    def start(self, n):
        return None

    def apply(self, memory, k, v, omega, T):
        return None, (v, omega)


def deadband(v, omega, d, axle):
    """Wheel deadband on the rim speeds ``v -+ omega axle / 2``: ``sign(u) max(|u| - d, 0)``.

    Parameters
    ----------
    v, omega : ndarray, shape (n,)
        Rates [m/s, rad/s].
    d : float or ndarray, shape (n,)
        Deadband of the rim speed [m/s].
    axle : float or ndarray, shape (n,)
        Distance between the wheels [m].

    Returns
    -------
    v, omega : ndarray, shape (n,)
        The rates the wheels deliver [m/s, rad/s].
    """
    left, right = v - 0.5 * axle * omega, v + 0.5 * axle * omega
    left = np.sign(left) * np.maximum(np.abs(left) - d, 0.0)
    right = np.sign(right) * np.maximum(np.abs(right) - d, 0.0)
    return 0.5 * (left + right), (right - left) / axle


def _arr(name, value, n, check):
    a = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
    for x in a:
        check(name, float(x))
    return a


@dataclass(frozen=True)
class MotorActuator:
    """Wheel speed limits, first-order lag (exact), wheel deadband; scalars or per-robot arrays of shape (n,).

    Parameters
    ----------
    lag : float or ndarray
        Time constant tau of the first-order lag [s] (0: none).
    deadband : float or ndarray
        Rim speed below which a wheel does not turn [m/s] (needs ``axle``).
    wheel_speed_max : float or ndarray or None
        Top wheel speed [rad/s] (needs ``axle`` and ``wheel_radius``); None: no limit.
    axle : float or ndarray or None
        Distance between the wheels [m].
    wheel_radius : float or ndarray or None
        [m].
    """

    lag: object = 0.0
    deadband: object = 0.0
    wheel_speed_max: object = None
    axle: object = None
    wheel_radius: object = None

    exact = False

    def __post_init__(self):
        for v in np.atleast_1d(np.asarray(self.lag, dtype=float)):
            nonnegative("lag", float(v))
        for v in np.atleast_1d(np.asarray(self.deadband, dtype=float)):
            nonnegative("deadband", float(v))
        if np.any(np.asarray(self.deadband, dtype=float) > 0) and self.axle is None:
            raise ParameterError("deadband: needs the axle width (robot.axle), got axle None")
        if self.wheel_speed_max is not None:
            for v in np.atleast_1d(np.asarray(self.wheel_speed_max, dtype=float)):
                positive("wheel_speed_max", float(v))
            if self.axle is None or self.wheel_radius is None:
                raise ParameterError(
                    "wheel_speed_max: needs robot.axle and robot.wheel_radius, got "
                    f"axle {self.axle}, wheel_radius {self.wheel_radius}"
                )
        for f in ("axle", "wheel_radius"):
            if getattr(self, f) is not None:
                for v in np.atleast_1d(np.asarray(getattr(self, f), dtype=float)):
                    positive(f, float(v))

    def start(self, n):
        lim = None
        if self.wheel_speed_max is not None:
            lim = (
                _arr("axle", self.axle, n, positive),
                _arr("wheel_radius", self.wheel_radius, n, positive),
                _arr("wheel_speed_max", self.wheel_speed_max, n, positive),
            )
        tau = _arr("lag", self.lag, n, nonnegative)
        d = _arr("deadband", self.deadband, n, nonnegative)
        axle = None if self.axle is None else _arr("axle", self.axle, n, positive)
        consts = (lim, tau, bool(np.any(tau > 0)), d, bool(np.any(d > 0)), axle)
        return consts, None  # no lag state yet: the wheels are at rest at t = 0

    def apply(self, memory, k, v, omega, T):
        consts, state = memory
        lim, tau, lagged_any, d, dead_any, axle = consts
        if lim is not None:
            b, r, top = lim
            fastest = np.maximum(np.abs(v - 0.5 * b * omega), np.abs(v + 0.5 * b * omega)) / r
            # Only wheels above the limit are scaled (no division by a tiny speed).
            scale = np.where(fastest > top, top / np.where(fastest > top, fastest, 1.0), 1.0)
            v, omega = v * scale, omega * scale
        if lagged_any:
            va, wa = (np.zeros_like(v), np.zeros_like(v)) if state is None else state
            lagged = tau > 0
            a = np.where(lagged, np.exp(-T / np.where(lagged, tau, 1.0)), 0.0)
            # Mean of the exact response over the sample: (1/T) int_0^T exp(-h/tau) dh = (tau/T)(1 - a).
            m = np.where(lagged, tau / T * (1.0 - a), 0.0)
            state = (v + (va - v) * a, omega + (wa - omega) * a)
            v, omega = v + (va - v) * m, omega + (wa - omega) * m
        if dead_any:
            v, omega = deadband(v, omega, d, axle)
        return (consts, state), (v, omega)


def lag_mean_factor(tau: float, T: float) -> float:
    """``(tau / T)(1 - exp(-T / tau))``: the weight of the previous lag state in the sample's mean rate."""
    return tau / T * (1.0 - math.exp(-T / tau)) if tau > 0 else 0.0
