"""The sampled-data fleet loop, once: an explicit :class:`FleetState` and a :func:`step`.

One step takes the state at sample time ``t_k = k T`` to the state at ``t_{k+1}`` through explicit
stages, each an object with a ``typing.Protocol`` that the :class:`Loop` holds and a user may replace:

1. **measure** (:class:`~toolkit.fleet.sensing.Sensor`): true poses -> measured poses; blind faults freeze them;
2. **coordinate** (:class:`Coordinator`): measured poses -> the clock rate ``P_i`` of each robot, the
   penalty product (31) on the distances (29) (feedback, the paper), or a planned table
   ``clock_rates[k]`` (INTERFACES item 3);
3. **references** (:class:`ReferenceSource`): the reference pose and desired rates at the clocks ``tau``,
   ``v_ref = v_des P``, ``omega_ref = omega_des P``; then **advance the reference clocks** by ``P T``;
4. **errors** (3) of the measured pose,
5. **control** (the controller, e.g. (32)),
6. **actuate** (:class:`~toolkit.fleet.actuation.Actuator`; stop and slow faults scale what is delivered),
7. **move** by the exact ZOH arc (:func:`~toolkit.model.unicycle.zoh_step`),
8. **collisions** between samples on the true poses (:class:`~toolkit.fleet.collisions.CollisionDetector`).

The coordinator sees measured poses; the collision detector and the metrics see true poses.
:func:`step` returns a new state and a :class:`Sample` (what recorders keep); it does not modify the
arrays of the state it is given. Two helpers carried in the state are updated in place for speed: the
neighbour lists (a cache; any superset of the pairs in reach gives the same step) and the latch of
rule priorities. A state is therefore advanced, not forked.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from enum import Enum
from typing import NamedTuple, Protocol

import numpy as np

from toolkit.controllers.fused import fused_law
from toolkit.fleet.actuation import Actuator, IdealActuator
from toolkit.fleet.collisions import CollisionDetector
from toolkit.fleet.coordination import distances_to_collision, rule_lower
from toolkit.fleet.sensing import PerfectSensor, Sensor
from toolkit.model.shaping import penalty
from toolkit.model.unicycle import tracking_error, zoh_step

_count = np.count_nonzero  # a C call, several times cheaper than ndarray.any() on small arrays

__all__ = [
    "Status",
    "FleetState",
    "Sample",
    "Loop",
    "step",
    "run",
    "Coordinator",
    "ReferenceSource",
    "FeedbackCoordinator",
    "PlannedCoordinator",
    "Uncoordinated",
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


# ---------------------------------------------------------------- stage protocols
class ReferenceSource(Protocol):
    """The references stage: ``reference(k, tau) -> (s, x_ref, y_ref, theta_ref, v_des, omega_des)``, shape (n,)."""

    def reference(self, k: int, tau: np.ndarray) -> tuple: ...


class Coordinator(Protocol):
    """The coordinate stage: measured poses -> clock rates ``P`` of shape (n,) in [0, 1].

    ``coordinate(memory, k, t, xm, ym, thm, s, i, j, delta) -> (memory', P)`` with the candidate pairs
    ``(i, j)`` and their *measured* distances to collision ``delta`` (29).
    """

    def start(self) -> object: ...

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta) -> tuple: ...


class ClockReferences:
    """References on paths, at the robots' clocks: :meth:`FleetReferences.state_at` (INTERFACES item 4)."""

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


class Uncoordinated:
    """Every clock runs at rate 1 (no penalties)."""

    def __init__(self, n):
        self.ones = np.ones(n)

    def start(self):
        return None

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta):
        return None, self.ones


class FeedbackCoordinator:
    """The paper's feedback coordination: the penalty product (31) over the robots of higher priority.

    Parameters
    ----------
    D, gamma : float
        Diameter and penalty threshold [m].
    n : int
    ranks : ndarray of int, shape (n,), or None
        Explicit priorities (0 highest).
    rules : RulePriorities or None
        The paper's rules (used when ``ranks`` is None), latched per encounter.
    remaining : callable
        ``remaining(s) -> path length left`` [m], for the rules.
    """

    def __init__(self, D, gamma, n, ranks=None, rules=None, remaining=None):
        self.D, self.gamma, self.n = float(D), float(gamma), n
        self.ranks, self.rules, self.remaining = ranks, rules, remaining
        self._pairs, self._lower = (None, None), None
        self._ones = np.ones(n)

    def start(self):
        return self.rules

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta):
        factor = self._ones.copy()
        if not len(i):
            return memory, factor
        near = delta < self.gamma
        if self.ranks is not None:
            # The neighbour list hands back the same pair arrays until it is rebuilt: decide once per list.
            if i is not self._pairs[0] or j is not self._pairs[1]:
                self._pairs, self._lower = (i, j), np.where(self.ranks[i] > self.ranks[j], i, j)
            lower = self._lower
        else:
            # Rule decisions latched per encounter, with hysteresis; ties broken deterministically.
            lower = rule_lower(memory, i, j, xm, ym, thm, self.remaining(s), t, self.D, self.gamma)
        if _count(near):
            np.multiply.at(factor, lower[near], penalty(delta[near], self.gamma))
        return memory, factor


class PlannedCoordinator:
    """Planned coordination: the clock rates ``clock_rates[k]`` of a table of shape (K, n) (INTERFACES item 3)."""

    def __init__(self, clock_rates):
        self.rates = np.asarray(clock_rates, dtype=float)

    def start(self):
        return None

    def coordinate(self, memory, k, t, xm, ym, thm, s, i, j, delta):
        return None, self.rates[k]


# ---------------------------------------------------------------- state and step
class FleetState(NamedTuple):
    """Everything that changes from one sample to the next (arrays of shape (n,)); immutable (a named tuple).

    Attributes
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

    True pose ``x, y, th`` at the sample, measured ``xm, ym, thm``, arc length ``s``, reference position,
    ``v_des``, ``v_ref``, ``w_ref``, the errors ``x_e, y_e`` of the measured pose, the commands ``v, w``,
    the delivered rates ``va, wa`` and the clock rates ``factor``.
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

    Attributes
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


def step(st: FleetState, lp: Loop):
    """One sample of the loop: ``(state at t_k, loop) -> (state at t_{k+1}, Sample)``.

    Parameters
    ----------
    st : FleetState
    lp : Loop

    Returns
    -------
    FleetState, Sample
    """
    k, T = st.k, lp.T
    t = k * T
    x, y, th, tau = st.x, st.y, st.th, st.tau
    # 1. measure
    sensing, (xm, ym, thm) = lp.sensor.measure(st.sensing, k, x, y, th)
    held = st.held_pose
    if lp.any_blind:
        blind = lp.faults.blind(t)
        if blind is not None and held is not None:
            xm, ym, thm = (np.where(blind, h, m) for h, m in zip(held, (xm, ym, thm)))
        held = (xm, ym, thm)
    # 3a. references at the clocks (before the penalty)
    s, xr, yr, thr, v_des, w_des = lp.references.reference(k, tau)
    # 2. coordinate on the measured poses
    if lp.neighbours is None:
        i = j = lp.no_pairs
        delta = delta_true = lp.no_delta
    elif lp.exact_sensing:
        i, j = lp.neighbours(x, y)
        delta = delta_true = distances_to_collision(x, y, lp.D, i, j) if len(i) else lp.no_delta
    else:
        # One list of the true positions serves both while every measurement is within pair_margin / 2.
        i, j = i_true, j_true = lp.neighbours(x, y)
        err2 = np.max((xm - x) ** 2 + (ym - y) ** 2)
        if not err2 <= (0.5 * lp.pair_margin) ** 2:
            i, j = lp.measured_neighbours(xm, ym)
        delta = distances_to_collision(xm, ym, lp.D, i, j) if len(i) else np.zeros(0)
        delta_true = distances_to_collision(x, y, lp.D, i_true, j_true) if len(i_true) else np.zeros(0)
    coord, factor = lp.coordinator.coordinate(st.coordination, k, t, xm, ym, thm, s, i, j, delta)
    # 3b. the references with the penalty; 3c. advance the clocks over the sample
    if lp.any_start:
        started = t >= lp.start_time
        v_ref = np.where(started, v_des * factor, 0.0)
        w_ref = np.where(started, w_des * factor, 0.0)
        run_ = np.clip(t + T - lp.start_time, 0.0, T)
    else:
        v_ref, w_ref = v_des * factor, w_des * factor
        run_ = T
    holding = factor < 0.05
    if _count(holding):
        holding &= tau < lp.duration
        if lp.any_start:
            holding &= run_ > 0
        wait_now = np.where(holding, st.wait_now + T, 0.0)
        wait_max = np.maximum(st.wait_max, wait_now)
    else:  # nobody held: wait_now = 0 and max(wait_max, 0) = wait_max (wait_max >= +0)
        wait_now, wait_max = lp.zeros, st.wait_max
    tau_next = tau + factor * run_
    reached = tau_next >= lp.duration
    finish = st.finish
    if _count(reached):
        newly = np.isnan(finish) & reached
        if _count(newly):
            finish = np.where(newly, t + T, finish)
    # 4. errors of the measured pose (3), 5. control
    x_e, y_e, th_e = tracking_error(xm, ym, thm, xr, yr, thr)
    v, w = lp.law(x_e, y_e, th_e, v_ref, w_ref)
    # 6. actuate
    actuation, (va, wa) = lp.actuator.apply(st.actuation, k, v, w, T)
    if lp.faults is not None:
        f = lp.faults.delivered(t)
        va, wa = va * f, wa * f
    # 8. collisions between samples, on the true poses and the delivered rates
    contact = st.contact
    if lp.collisions is not None:
        if not lp.exact_sensing and lp.neighbours is not None:
            i, j = i_true, j_true
        contact = lp.collisions.detect(contact, t, x, y, th, va, wa, i, j, delta_true)
    # 7. move by the exact ZOH arc
    x1, y1, th1 = lp.motion(x, y, th, va, wa, T)
    # Positional construction of the named tuples: the same fields, a fraction of the keyword cost per sample.
    nxt = FleetState(k + 1, x1, y1, th1, tau_next, sensing, actuation, coord, contact, held, wait_now, wait_max, finish)
    return nxt, Sample(k, t, x, y, th, xm, ym, thm, s, xr, yr, v_des, v_ref, w_ref, x_e, y_e, v, w, va, wa, factor, tau)


def run(
    lp: Loop,
    state: FleetState,
    K: int,
    recorders=(),
    progress=None,
    stop_on_collision: bool = False,
    catch: bool = True,
):
    """Advance ``state`` by up to ``K`` steps, feeding every sample to the recorders.

    An exception raised inside a stage (a user's sensor model, say) or an interrupt (Ctrl-C) ends the
    run with what it has: the state of the last completed sample and the reason.

    Returns
    -------
    state : FleetState
        After the last completed step.
    status : Status or None
        ``COLLIDED`` when stopped at a collision, ``ABORTED`` on an exception, else None.
    reason : str

    With ``catch=False`` exceptions propagate (library use without a result to save).
    """
    for r in recorders:
        r.start(K, lp.n, state)
    status, reason = None, ""
    try:
        for _ in range(K):
            state, sample = step(state, lp)
            for r in recorders:
                r.record(sample)
            if stop_on_collision and state.contact is not None and state.contact[1]:
                status = Status.COLLIDED
                break
            if progress is not None and sample.k % 250 == 0:
                progress(sample.k, K)
    except KeyboardInterrupt:
        if not catch:
            raise
        status, reason = Status.ABORTED, f"interrupted at t = {state.k * lp.T:.2f} s (KeyboardInterrupt)"
    except Exception as exc:  # noqa: BLE001 - a failing stage ends the run with what it has, reported
        if not catch:
            raise
        status, reason = Status.ABORTED, (f"{type(exc).__name__} in the loop at t = {state.k * lp.T:.2f} s: {exc}")
    return state, status, reason


def with_stages(lp: Loop, **stages) -> Loop:
    """A copy of ``lp`` with some stages replaced (``sensor=..., actuator=...``)."""
    return replace(lp, **stages)
