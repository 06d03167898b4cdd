"""The stages of the fleet loop: the objects it calls once per sample, each behind a ``typing.Protocol``.

Measure (:mod:`~toolkit.fleet.stages.sensing`: the true pose, or a camera with noise and latency), actuate
(:mod:`~toolkit.fleet.stages.actuation`: the command, or motors with wheel limits, lag and deadband),
faults (:mod:`~toolkit.fleet.stages.faults`: stop, blind, slow), collisions between samples on the exact arcs
(:mod:`~toolkit.fleet.stages.collisions`), coordination (:mod:`~toolkit.fleet.stages.coordination`:
distances (29), priorities, the penalties (30)-(31) and the coordinators that apply them) and the
disturbance parameters of a real robot (:mod:`~toolkit.fleet.stages.disturbances`). A user may replace any
of them with an object of the same protocol.
"""

from toolkit.faces import lazy_exports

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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "Actuator": "toolkit.fleet.stages.actuation",
        "IdealActuator": "toolkit.fleet.stages.actuation",
        "MotorActuator": "toolkit.fleet.stages.actuation",
        "deadband": "toolkit.fleet.stages.actuation",
        "ArcCollisions": "toolkit.fleet.stages.collisions",
        "Collision": "toolkit.fleet.stages.collisions",
        "CollisionDetector": "toolkit.fleet.stages.collisions",
        "min_distance_between_samples": "toolkit.fleet.stages.collisions",
        "Coordinator": "toolkit.fleet.stages.coordination",
        "FeedbackCoordinator": "toolkit.fleet.stages.coordination",
        "NeighbourList": "toolkit.fleet.stages.coordination",
        "PlannedCoordinator": "toolkit.fleet.stages.coordination",
        "RulePriorities": "toolkit.fleet.stages.coordination",
        "Uncoordinated": "toolkit.fleet.stages.coordination",
        "distances_to_collision": "toolkit.fleet.stages.coordination",
        "Disturbances": "toolkit.fleet.stages.disturbances",
        "Fault": "toolkit.fleet.stages.faults",
        "FaultSchedule": "toolkit.fleet.stages.faults",
        "fault_consequences": "toolkit.fleet.stages.faults",
        "CameraSensor": "toolkit.fleet.stages.sensing",
        "PerfectSensor": "toolkit.fleet.stages.sensing",
        "Sensor": "toolkit.fleet.stages.sensing",
    },
)
