"""The stages of the fleet loop: the objects it calls once per sample, each behind a ``typing.Protocol``.

Measure (:mod:`~toolkit.fleet.stages.sensing`: the true pose, or a camera with noise and latency), actuate
(:mod:`~toolkit.fleet.stages.actuation`: the command, or motors with wheel limits, lag and deadband),
faults (:mod:`~toolkit.fleet.stages.faults`: stop, blind, slow), collisions between samples on the exact arcs
(:mod:`~toolkit.fleet.stages.collisions`), coordination (:mod:`~toolkit.fleet.stages.coordination`:
distances (29), priorities, the penalties (30)-(31) and the coordinators that apply them) and the
disturbance parameters of a real robot (:mod:`~toolkit.fleet.stages.disturbances`). A user may replace any
of them with an object of the same protocol.
"""

from toolkit.fleet.stages.actuation import Actuator, IdealActuator, MotorActuator, deadband
from toolkit.fleet.stages.collisions import ArcCollisions, Collision, CollisionDetector, min_distance_between_samples
from toolkit.fleet.stages.coordination import (
    Coordinator,
    FeedbackCoordinator,
    NeighbourList,
    PlannedCoordinator,
    RulePriorities,
    Uncoordinated,
    distances_to_collision,
)
from toolkit.fleet.stages.disturbances import Disturbances
from toolkit.fleet.stages.faults import Fault, FaultSchedule, fault_consequences
from toolkit.fleet.stages.sensing import CameraSensor, PerfectSensor, Sensor

__all__ = [
    "Sensor",
    "PerfectSensor",
    "CameraSensor",
    "Actuator",
    "IdealActuator",
    "MotorActuator",
    "deadband",
    "Fault",
    "FaultSchedule",
    "fault_consequences",
    "Collision",
    "CollisionDetector",
    "ArcCollisions",
    "min_distance_between_samples",
    "distances_to_collision",
    "NeighbourList",
    "RulePriorities",
    "Coordinator",
    "FeedbackCoordinator",
    "PlannedCoordinator",
    "Uncoordinated",
    "Disturbances",
]
