"""A scenario's :class:`~toolkit.fleet.setup.FleetSetup` assembled into the stages of the one loop.

:func:`build_loop` picks the stages a setup asks for (sensor, coordinator, actuator, collisions, the
neighbour lists and their reach) and returns the :class:`~toolkit.fleet.loop.state.Loop`, its number of
samples and its initial state; the NumPy loop and the compiled kernel both start from it.
"""

from __future__ import annotations

import math

import numpy as np

from toolkit.errors import ParameterError
from toolkit.fleet.loop.state import ClockReferences, Loop
from toolkit.fleet.setup import FleetSetup
from toolkit.fleet.stages.actuation import IdealActuator
from toolkit.fleet.stages.collisions import ArcCollisions
from toolkit.fleet.stages.coordination import (
    FeedbackCoordinator,
    NeighbourList,
    PlannedCoordinator,
    RulePriorities,
    Uncoordinated,
)
from toolkit.fleet.stages.sensing import CameraSensor, PerfectSensor

__all__ = ["build_loop"]


def build_loop(setup: FleetSetup) -> tuple:
    """The :class:`~toolkit.fleet.loop.state.Loop` of a setup, its number of samples K and its initial state.

    Parameters
    ----------
    setup : FleetSetup
        The run to assemble (its sample time, duration, record mode and clock table are validated here).

    Returns
    -------
    lp : Loop
        The stages and constants of the run.
    K : int
        Number of samples, ``round(duration / sample_time)``.
    state : FleetState
        The state at ``t = 0`` (the setup's initial poses).

    Raises
    ------
    ParameterError
        On a sample time, duration, record mode or clock table out of range (naming the field).
    """
    refs, ctrl = setup.references, setup.controller
    n, T, D, gamma = refs.n, float(setup.sample_time), float(setup.diameter), float(setup.gamma)
    if not (T > 0):
        raise ParameterError(f"sample_time: must be > 0, got {T}")
    K = int(round(setup.duration / T))
    if K < 1:
        raise ParameterError(f"duration: must hold at least one sample of {T} s, got {setup.duration}")
    if setup.record not in ("full", "summary"):
        raise ParameterError(f"record: must be 'full' or 'summary', got {setup.record!r}")
    v_max = float(ctrl.v_max)
    reach = D + max(gamma, 2 * v_max * T) + 1e-9
    skin = max(20 * v_max * T, 0.05 * reach)
    sensor = PerfectSensor() if setup.sensor is None else setup.sensor
    exact = getattr(sensor, "exact", False) and (setup.faults is None or not setup.faults.any_blind)
    # With a real sensor one list of the true positions serves the coordinator too, its reach widened by a
    # margin that covers the measurement error in most samples (the loop checks; otherwise a second list).
    margin = 0.0 if exact else _pair_margin(sensor, v_max, T)
    nbrs = NeighbourList(reach + margin, skin=skin)
    if setup.clock_rates is not None:
        rates = np.asarray(setup.clock_rates, dtype=float)
        if rates.shape != (K, n):
            raise ParameterError(f"clock_rates: must have shape (K, n) = ({K}, {n}), got {rates.shape}")
        if not np.all((rates >= 0) & (rates <= 1)):
            raise ParameterError(
                "clock_rates: must lie in [0, 1], got values from "
                f"{float(np.nanmin(rates)):g} to {float(np.nanmax(rates)):g}"
            )
        coordinator = PlannedCoordinator(rates)
    elif setup.coordination:
        ranks = None if setup.ranks is None else np.asarray(setup.ranks)
        rules = RulePriorities(refs.names, lane_width=D, tie_break=setup.tie_break) if ranks is None else None
        length = refs.length
        coordinator = FeedbackCoordinator(D, gamma, n, ranks=ranks, rules=rules, remaining=lambda s: length - s)
    else:
        coordinator = Uncoordinated(n)
    actuator = IdealActuator() if setup.actuator is None else setup.actuator
    meas_nbrs = None if exact else NeighbourList(reach, skin=skin)
    lp = Loop(
        references=ClockReferences(refs),
        controller=ctrl,
        T=T,
        n=n,
        names=refs.names,
        start_time=refs.start_time,
        duration=refs.duration,
        coordinator=coordinator,
        sensor=sensor,
        actuator=actuator,
        faults=setup.faults,
        collisions=ArcCollisions(refs.names, D, T),
        neighbours=nbrs.update,
        measured_neighbours=None if meas_nbrs is None else meas_nbrs.update,
        pair_margin=margin,
        neighbour_list=nbrs,
        D=D,
    )
    return lp, K, lp.initial_state(setup.initial_pose)


def _pair_margin(sensor, v_max, T):
    """Widening of the neighbour reach [m] that covers a sensor's error in most samples.

    A :class:`CameraSensor`: 6 standard deviations of the position error plus the distance travelled
    during the latency; any other sensor: 2 cm. A sample with a larger error uses a second list.
    """
    sig = np.max(np.atleast_1d(getattr(sensor, "position_noise", 0.0))) if isinstance(sensor, CameraSensor) else None
    if sig is None:
        return 0.02
    lat = float(np.max(np.atleast_1d(sensor.latency)))
    return 2.0 * (6.0 * math.sqrt(2.0) * float(sig) + lat * v_max * T) + 1e-3
