"""The fleet: a scenario's setup in, a run's result out, through one sampled-data loop vectorised over robots.

:class:`FleetSetup` is what a run needs and :func:`simulate` runs it into a :class:`FleetResult`, on the
NumPy loop (the reference) or the compiled kernel (:mod:`toolkit.fleet.backends` picks one). The rooms:
:mod:`~toolkit.fleet.references` (every robot's path and profile, packed) and
:mod:`~toolkit.fleet.assumptions` (Theorem 1's hypotheses checked on them); :mod:`~toolkit.fleet.stages`
(sensing, actuation, faults, collisions, coordination: the objects the loop calls); :mod:`~toolkit.fleet.loop`
(the state, the one ``step``, its assembly from a setup, the recorders); :mod:`~toolkit.fleet.planning`
(the planned mode's schedule, computed before the run); :mod:`~toolkit.fleet.kernel` (the numba kernel and
its batched runs); :mod:`~toolkit.fleet.tracking` (uncoordinated tracking of precomputed references, the
single-robot fast paths).
"""

from toolkit.faces import lazy_exports

__all__ = [
    "FleetSetup",
    "FleetResult",
    "simulate",
    "track",
    "track_disturbed",
    "simulate_many",
    "RunSummary",
    "track_summary",
    "BatchSummary",
    "FleetReferences",
    "RobotReference",
    "AssumptionReport",
    "check_references",
    "check_desired_references",
    "FleetState",
    "Sample",
    "Loop",
    "Status",
    "step",
    "build_loop",
    "Disturbances",
    "PerfectSensor",
    "CameraSensor",
    "IdealActuator",
    "MotorActuator",
    "Fault",
    "FaultSchedule",
    "Collision",
    "plan",
    "Plan",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "AssumptionReport": "toolkit.fleet.assumptions",
        "check_desired_references": "toolkit.fleet.assumptions",
        "check_references": "toolkit.fleet.assumptions",
        "RunSummary": "toolkit.fleet.kernel.batched",
        "simulate_many": "toolkit.fleet.kernel.batched",
        "build_loop": "toolkit.fleet.loop.build",
        "step": "toolkit.fleet.loop.sampled",
        "FleetState": "toolkit.fleet.loop.state",
        "Loop": "toolkit.fleet.loop.state",
        "Sample": "toolkit.fleet.loop.state",
        "Status": "toolkit.fleet.loop.state",
        "Plan": "toolkit.fleet.planning.planned",
        "plan": "toolkit.fleet.planning.planned",
        "FleetReferences": "toolkit.fleet.references",
        "RobotReference": "toolkit.fleet.references",
        "FleetResult": "toolkit.fleet.result",
        "FleetSetup": "toolkit.fleet.setup",
        "simulate": "toolkit.fleet.simulation",
        "IdealActuator": "toolkit.fleet.stages.actuation",
        "MotorActuator": "toolkit.fleet.stages.actuation",
        "Collision": "toolkit.fleet.stages.collisions",
        "Disturbances": "toolkit.fleet.stages.disturbances",
        "Fault": "toolkit.fleet.stages.faults",
        "FaultSchedule": "toolkit.fleet.stages.faults",
        "CameraSensor": "toolkit.fleet.stages.sensing",
        "PerfectSensor": "toolkit.fleet.stages.sensing",
        "track": "toolkit.fleet.tracking.precomputed",
        "track_disturbed": "toolkit.fleet.tracking.precomputed",
        "BatchSummary": "toolkit.fleet.tracking.summary",
        "track_summary": "toolkit.fleet.tracking.summary",
    },
)
