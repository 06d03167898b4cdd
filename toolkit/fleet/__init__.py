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

from toolkit.fleet.assumptions import AssumptionReport, check_desired_references, check_references
from toolkit.fleet.kernel.batched import RunSummary, simulate_many
from toolkit.fleet.loop.build import build_loop
from toolkit.fleet.loop.sampled import step
from toolkit.fleet.loop.state import FleetState, Loop, Sample, Status
from toolkit.fleet.planning.planned import Plan, plan
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.fleet.result import FleetResult
from toolkit.fleet.setup import FleetSetup
from toolkit.fleet.simulation import simulate
from toolkit.fleet.stages.actuation import IdealActuator, MotorActuator
from toolkit.fleet.stages.collisions import Collision
from toolkit.fleet.stages.disturbances import Disturbances
from toolkit.fleet.stages.faults import Fault, FaultSchedule
from toolkit.fleet.stages.sensing import CameraSensor, PerfectSensor
from toolkit.fleet.tracking.precomputed import track, track_disturbed
from toolkit.fleet.tracking.summary import BatchSummary, track_summary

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
