"""Disturbances of a real robot (camera noise, actuator lag, wheel deadband) as one parameter set.

There is no loop here: :class:`Disturbances` configures the measure stage
(:class:`~toolkit.fleet.stages.sensing.CameraSensor`) and the actuate stage
(:class:`~toolkit.fleet.stages.actuation.MotorActuator`) of the one loop, and
:func:`toolkit.fleet.tracking.precomputed.track_disturbed` is :func:`~toolkit.fleet.tracking.precomputed.track`
with those stages.
"""

from __future__ import annotations

from dataclasses import dataclass

from toolkit._validate import nonnegative, positive
from toolkit.fleet.stages.actuation import MotorActuator
from toolkit.fleet.stages.sensing import CameraSensor

__all__ = ["Disturbances"]


@dataclass(frozen=True)
class Disturbances:
    """Parameters of the disturbances (all zero: the ideal robot).

    Parameters
    ----------
    sigma_xy : float
        Standard deviation of the measured position [m].
    sigma_theta : float
        Standard deviation of the measured heading [rad].
    lag : float
        Time constant of the first-order actuator lag [s] (0: none).
    deadband : float
        Wheel rim speed below which a wheel does not turn [m/s].
    axle : float
        Axle width [m] (E-puck: 0.052).
    seed : int
        Seed of the noise (the same noise for every controller compared).
    latency : int
        Measurement latency [samples].
    """

    sigma_xy: float = 0.0
    sigma_theta: float = 0.0
    lag: float = 0.0
    deadband: float = 0.0
    axle: float = 0.052
    seed: int = 0
    latency: int = 0

    def __post_init__(self):
        for f in ("sigma_xy", "sigma_theta", "lag", "deadband", "latency"):
            nonnegative(f, getattr(self, f))
        positive("axle", self.axle)

    def sensor(self):
        """The measure stage, or None when the measurement is exact."""
        if self.sigma_xy == 0 and self.sigma_theta == 0 and self.latency == 0:
            return None
        return CameraSensor(
            position_noise=self.sigma_xy, heading_noise=self.sigma_theta, latency=int(self.latency), seed=self.seed
        )

    def actuator(self):
        """The actuate stage, or None when the command is applied as it is."""
        if self.lag == 0 and self.deadband == 0:
            return None
        return MotorActuator(lag=self.lag, deadband=self.deadband, axle=self.axle)

    def describe(self) -> str:
        return (
            f"camera noise sigma_xy = {self.sigma_xy * 1e3:g} mm, sigma_theta = {self.sigma_theta:g} rad; "
            f"actuator lag tau = {self.lag:g} s; wheel deadband {self.deadband * 1e3:g} mm/s (axle {self.axle:g} m)"
            + (f"; latency {self.latency} samples" if self.latency else "")
        )
