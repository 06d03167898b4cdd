"""The fleet loop's data: an explicit :class:`FleetState`, the :class:`Sample` recorders keep, the :class:`Loop`.

The :class:`Loop` holds the constants of a run and its stages, each an object with a ``typing.Protocol``
that a user may replace: the reference source (:class:`ReferenceSource`, here), the sensor, the
coordinator, the actuator and the collision detector (:mod:`toolkit.fleet.stages`). How a state is
advanced by one sample is :func:`toolkit.fleet.loop.sampled.step`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from typing import NamedTuple, Protocol

import numpy as np

from toolkit.fleet.loop.fused import fused_law
from toolkit.fleet.stages.actuation import Actuator, IdealActuator
from toolkit.fleet.stages.collisions import CollisionDetector
from toolkit.fleet.stages.sensing import PerfectSensor, Sensor
from toolkit.model.unicycle import zoh_step

__all__ = [
    "Status",
    "FleetState",
    "Sample",
    "Loop",
    "ReferenceSource",
    "ClockReferences",
    "TableReferences",
]


class Status(str, Enum):
    """How a run ended (the values are the messages)."""

    COMPLETED = "completed"
    DEADLOCK = "deadlock"
    INCOMPLETE = "incomplete"
    COLLIDED = "collided"
    ABORTED = "aborted"

    def __str__(self) -> str:
        return self.value


# ---------------------------------------------------------------- the references stage
class ReferenceSource(Protocol):
    """The references stage: ``reference(k, tau) -> (s, x_ref, y_ref, theta_ref, v_des, omega_des)``, shape (n,)."""

    def reference(self, k: int, tau: np.ndarray) -> tuple: ...


class ClockReferences:
    """References on paths at each robot's clock ``tau`` (the penalty slows it): :meth:`FleetReferences.state_at`."""

    def __init__(self, refs):
        self.refs = refs

    def reference(self, k, tau):
        return self.refs.state_at(tau)


class TableReferences:
    """Precomputed references at the samples, arrays of shape (K, n); the clocks are ignored."""

    def __init__(self, x_ref, y_ref, theta_ref, v_ref, omega_ref):
        self.rows = (x_ref, y_ref, theta_ref, v_ref, omega_ref)
        self.zero = np.zeros(v_ref.shape[1])

    def reference(self, k, tau):
        x, y, th, v, w = (a[k] for a in self.rows)
        return self.zero, x, y, th, v, w


# ---------------------------------------------------------------- state
class FleetState(NamedTuple):
    """Everything that changes from one sample to the next (arrays of shape (n,)); immutable (a named tuple).

    Parameters
    ----------
    k : int
        Sample index; the state is at time ``k T``.
    x, y, th : ndarray
        True poses [m, m, rad] (theta not wrapped).
    tau : ndarray
        Reference clocks [s].
    sensing, actuation, coordination, contact : object
        The memories of the measure, actuate, coordinate and collision stages.
    held_pose : tuple or None
        The last delivered measurement, for blind faults.
    wait_now, wait_max : ndarray
        Current and longest time held by the penalty below 5 % of the desired speed [s].
    finish : ndarray
        Time each reference reached its end (NaN before) [s].
    """

    k: int
    x: np.ndarray
    y: np.ndarray
    th: np.ndarray
    tau: np.ndarray
    sensing: object
    actuation: object
    coordination: object
    contact: tuple
    held_pose: object
    wait_now: np.ndarray
    wait_max: np.ndarray
    finish: np.ndarray


class Sample(NamedTuple):
    """What one step produced, for the recorders: sample index and time [s], then arrays of shape (n,).

    Parameters
    ----------
    k : int
        Sample index.
    t : float
        Sample time ``k T`` [s].
    x, y, th : ndarray
        True pose at the sample [m, m, rad].
    xm, ym, thm : ndarray
        Measured pose [m, m, rad].
    s : ndarray
        Arc length of the reference [m].
    x_ref, y_ref : ndarray
        Reference position [m].
    v_des, v_ref, w_ref : ndarray
        Desired speed, reference speed and reference turn rate [m/s, m/s, rad/s].
    x_e, y_e : ndarray
        The errors (3) of the measured pose [m].
    v, w : ndarray
        The commands [m/s, rad/s].
    va, wa : ndarray
        The delivered rates [m/s, rad/s].
    factor : ndarray
        The clock rates (penalty products or planned rates), in [0, 1].
    tau : ndarray
        Reference clocks at the sample [s].
    """

    k: int
    t: float
    x: np.ndarray
    y: np.ndarray
    th: np.ndarray
    xm: np.ndarray
    ym: np.ndarray
    thm: np.ndarray
    s: np.ndarray
    x_ref: np.ndarray
    y_ref: np.ndarray
    v_des: np.ndarray
    v_ref: np.ndarray
    w_ref: np.ndarray
    x_e: np.ndarray
    y_e: np.ndarray
    v: np.ndarray
    w: np.ndarray
    va: np.ndarray
    wa: np.ndarray
    factor: np.ndarray
    tau: np.ndarray  # reference clocks at the sample [s] (a turn on the spot moves the heading, not s)


@dataclass
class Loop:
    """The stages and constants of a run.

    Parameters
    ----------
    references : ReferenceSource
    controller : callable
        ``controller(x_e, y_e, theta_e, v_ref, omega_ref) -> (v, omega)``.
    T : float
        Sample time [s].
    n : int
    names : tuple of str
    start_time, duration : ndarray, shape (n,)
        When each reference starts [s] and how long its profile lasts [s] (clock units).
    coordinator : Coordinator
    sensor : Sensor
    actuator : Actuator
    faults : FaultSchedule or None
    collisions : CollisionDetector or None
        None: no collision stage (and no pairs).
    neighbours : callable or None
        ``neighbours(x, y) -> (i, j)`` candidate pairs (a Verlet list) of the *true* positions; None: no pairs.
    measured_neighbours : callable or None
        The same on the measured positions, used only in a sample where some measurement is off by
        more than ``pair_margin / 2`` (the true list's reach is widened by ``pair_margin``).
    pair_margin : float
        [m]; a pair whose measured distance is within reach is within reach + 2 err of the true one.
    neighbour_list : NeighbourList or None
        The list behind ``neighbours`` (for its statistics and the kernel).
    D : float
        Diameter [m].
    motion : callable
        The move stage, ``motion(x, y, theta, v, omega, T)`` (exact ZOH by default).
    """

    references: object
    controller: Callable
    T: float
    n: int
    names: tuple
    start_time: np.ndarray
    duration: np.ndarray
    coordinator: object
    sensor: Sensor = PerfectSensor()
    actuator: Actuator = IdealActuator()
    faults: object = None
    collisions: CollisionDetector | None = None
    neighbours: object = None
    measured_neighbours: object = None
    pair_margin: float = 0.0
    neighbour_list: object = None  # the NeighbourList behind ``neighbours`` (for its statistics)
    D: float = 0.0
    motion: Callable = zoh_step

    def __post_init__(self):
        self.exact_sensing = bool(getattr(self.sensor, "exact", False)) and (
            self.faults is None or not self.faults.any_blind
        )
        self.ideal_actuation = bool(getattr(self.actuator, "exact", False)) and self.faults is None
        self.no_pairs = np.zeros(0, np.intp)
        self.any_start = bool(np.any(self.start_time > 0))
        self.any_blind = self.faults is not None and self.faults.any_blind
        # The hot path's helpers: the law evaluated without its Python layers (bit-identical, controllers.fused),
        # and shared constant arrays (the state's arrays are never written in place, so sharing is safe).
        self.law = fused_law(self.controller)
        self.zeros = np.zeros(self.n)
        self.zeros.flags.writeable = False
        self.no_delta = np.zeros(0)

    def initial_state(self, pose0) -> FleetState:
        n = self.n
        x, y, th = (np.array(a, dtype=float) for a in pose0)
        return FleetState(
            k=0,
            x=x,
            y=y,
            th=th,
            tau=np.zeros(n),
            sensing=self.sensor.start(n, (x, y, th)),
            actuation=self.actuator.start(n),
            coordination=self.coordinator.start(),
            contact=self.collisions.start() if self.collisions is not None else None,
            held_pose=None,
            wait_now=np.zeros(n),
            wait_max=np.zeros(n),
            finish=np.full(n, np.nan),
        )
