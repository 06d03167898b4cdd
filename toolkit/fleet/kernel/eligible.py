"""The compiled fleet kernel's scope: which configurations it runs exactly as the NumPy loop would.

The NumPy loop (:func:`toolkit.fleet.loop.sampled.step`) is the reference and the oracle. The kernel
(:mod:`toolkit.fleet.kernel.step`, numba ``@njit(cache=True)``, no fastmath) runs the same stages with
the same floating-point operations, its own inlined ``sin``, ``cos`` and ``tanh`` aside
(:mod:`toolkit.fleet.kernel.trig`, about an ulp from NumPy's), for the configurations :func:`eligibility`
accepts: the built-in
law (15) (:class:`~toolkit.controllers.Kostic2009` with tanh or rational saturations, constant or
complement gains), perfect or camera sensing (Gaussian noise and latency; not the bounded sensor), ideal
or motor actuation (wheel limits, exact lag, deadband), explicit priorities, the paper's latched rules,
a planned clock table or no coordination, lines, arcs and turns on the spot from the packed tables, stop, blind and slow
faults, full or summary recording. Anything else (a user's own stage, clothoids) runs on the NumPy
loop, and the result says which backend ran and why.

:func:`toolkit.fleet.backends.select` picks the backend of a run (the kernel only where :func:`eligibility`
accepts the loop).
"""

from __future__ import annotations

from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.fleet.loop.fused import fused_law
from toolkit.fleet.loop.recorders import FullRecorder, PairRecorder, SummaryRecorder
from toolkit.fleet.loop.state import ClockReferences
from toolkit.fleet.references import FleetReferences
from toolkit.fleet.stages.actuation import IdealActuator, MotorActuator
from toolkit.fleet.stages.collisions import ArcCollisions
from toolkit.fleet.stages.coordination import (
    FeedbackCoordinator,
    NeighbourList,
    PlannedCoordinator,
    RulePriorities,
    Uncoordinated,
)
from toolkit.fleet.stages.faults import FaultSchedule
from toolkit.fleet.stages.sensing import BoundedSensor, CameraSensor, PerfectSensor
from toolkit.model.unicycle import zoh_step

__all__ = ["eligibility"]


def eligibility(lp, recorders=()) -> tuple[bool, str]:
    """Whether the kernel runs this loop exactly as the NumPy loop would.

    Parameters
    ----------
    lp : Loop
        The assembled loop (its stages are compared by type with the built-in ones).
    recorders : sequence of Recorder
        The run's recorders (full, summary and pair recorders are supported).

    Returns
    -------
    ok : bool
    reason : str
        ``"eligible"``, or the first stage the kernel does not cover, in words.
    """
    ctrl = lp.controller
    if type(ctrl) is not Kostic2009 or fused_law(ctrl) is ctrl:
        return False, f"controller {type(ctrl).__name__} has no compiled form (only the built-in law (15))"
    if type(lp.references) is not ClockReferences or type(lp.references.refs) is not FleetReferences:
        return False, "references are not the packed path tables"
    if lp.references.refs._clothoids:
        return False, "clothoid segments are evaluated by the NumPy loop only"
    c = lp.coordinator
    if type(c) not in (FeedbackCoordinator, PlannedCoordinator, Uncoordinated):
        return False, f"coordinator {type(c).__name__} is a user stage"
    if type(c) is FeedbackCoordinator and c.ranks is None and type(c.rules) is not RulePriorities:
        return False, "rule priorities replaced by a user object"
    if type(lp.sensor) is BoundedSensor:
        return False, "bounded (uniform) sensing noise is drawn by the NumPy loop only"
    if type(lp.sensor) not in (PerfectSensor, CameraSensor):
        return False, f"sensor {type(lp.sensor).__name__} is a user stage"
    if type(lp.actuator) not in (IdealActuator, MotorActuator):
        return False, f"actuator {type(lp.actuator).__name__} is a user stage"
    if lp.faults is not None and type(lp.faults) is not FaultSchedule:
        return False, "faults are a user object"
    if type(lp.collisions) is not ArcCollisions or lp.motion is not zoh_step:
        return False, "collision or motion stage replaced"
    nb = lp.neighbour_list
    if type(nb) is not NeighbourList or getattr(lp.neighbours, "__self__", None) is not nb:
        return False, "neighbour list replaced"
    for r in recorders:
        if type(r) not in (FullRecorder, SummaryRecorder, PairRecorder):
            return False, f"recorder {type(r).__name__} is a user stage"
    return True, "eligible"
