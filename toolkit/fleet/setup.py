"""What a fleet run needs: :class:`FleetSetup`, built from a scenario by :mod:`toolkit.scenarios`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from toolkit.fleet.references import FleetReferences

__all__ = ["FleetSetup"]


@dataclass(frozen=True)
class FleetSetup:
    """What a fleet run needs (built from a scenario by :mod:`toolkit.scenarios`).

    Parameters
    ----------
    references : FleetReferences
    controller : Kostic2009-like
    diameter : float
        Robot diameter D [m].
    sample_time : float
        T [s].
    duration : float
        [s].
    initial_pose : tuple of 3 ndarrays, shape (n,)
    coordination : bool
    gamma : float
        Penalty threshold [m].
    ranks : ndarray of int, shape (n,), or None
        Explicit priorities (0 is highest); ``None`` with coordination means the paper's rules.
    stop_on_collision : bool
    a_ref_max : float
        Acceleration above which a step of v_ref counts as a jump (assumption check).
    record_pairs : bool or None
        Store every pair's distance at every sample (default: when n <= 32).
    completion_tolerance : float
        A robot has completed when its reference reached the end and it is this close [m].
    record : {"full", "summary"}
        ``full`` keeps every time series; ``summary`` keeps only the metrics and
        checks Theorem 1's hypotheses online (for very large fleets, where
        writing the series costs more than computing them).
    sensor : Sensor or None
        The measure stage (:mod:`toolkit.fleet.stages.sensing`); None: the true pose.
    actuator : Actuator or None
        The actuate stage (:mod:`toolkit.fleet.stages.actuation`); None: the commanded rates.
    faults : FaultSchedule or None
        Robot faults (:mod:`toolkit.fleet.stages.faults`).
    clock_rates : ndarray, shape (K, n), or None
        Planned coordination: the clock rate of robot i during sample k, in [0, 1], instead of the
        feedback penalty (31) (:mod:`toolkit.fleet.planning`). None: the paper's feedback coordination.
    tie_break : tuple of str or None
        The paper's rules: the order that breaks a tie they cannot (first wins); None: file order.
    held_for_good : tuple of int
        Planned coordination: the robots the plan holds at a hold point for ever
        (:attr:`toolkit.fleet.planning.planned.Plan.held_for_good`); a run in which one of them has not completed
        ended in a deadlock, any other unfinished run is incomplete.
    """

    references: FleetReferences
    controller: object
    diameter: float
    sample_time: float
    duration: float
    initial_pose: tuple
    coordination: bool = True
    gamma: float = 0.05
    ranks: np.ndarray | None = None
    stop_on_collision: bool = False
    a_ref_max: float = 1.0
    record_pairs: bool | None = None
    completion_tolerance: float = 0.01
    record: str = "full"
    sensor: object = None
    actuator: object = None
    faults: object = None
    clock_rates: np.ndarray | None = None
    tie_break: tuple | None = None
    held_for_good: tuple = ()
