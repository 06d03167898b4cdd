"""The fleet harness: a scenario's setup in, a run's result out, through the one loop of :mod:`toolkit.fleet.loop`.

Every sample: measure poses -> distances to collision (29) -> priority penalties (31) (or planned
clock rates) -> reference speeds ``v_ref = v_des * penalty`` -> reference poses on the paths ->
errors (3) -> controller -> actuators -> exact zero-order-hold motion of every robot (arrays of
shape (n,), no loop over robots or pairs). Collisions are detected between samples, on the true
poses: for every pair that can meet within a sample, the distance along both exact arcs is minimised.

:func:`simulate` runs a :class:`FleetSetup`; :func:`track` is the same loop configured for
precomputed references without coordination or pairs (batched tracking, the comparisons).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.spatial import cKDTree

from toolkit.errors import ParameterError
from toolkit.fleet import loop as _loop
from toolkit.fleet.actuation import IdealActuator
from toolkit.fleet.assumptions import AssumptionReport, check_references
from toolkit.fleet.collisions import ArcCollisions, Collision, min_distance_between_samples
from toolkit.fleet.coordination import NeighbourList, RulePriorities, distances_to_collision
from toolkit.fleet.loop import Status
from toolkit.fleet.recorders import FullRecorder, SummaryRecorder
from toolkit.fleet.references import FleetReferences
from toolkit.fleet.sensing import CameraSensor, PerfectSensor
from toolkit.model.unicycle import wrap_angle

__all__ = [
    "FleetSetup",
    "FleetResult",
    "simulate",
    "Collision",
    "min_distance_between_samples",
    "track",
    "Status",
    "build_loop",
]


@dataclass(frozen=True)
class FleetSetup:
    """What a fleet run needs (built from a scenario by :mod:`toolkit.scenarios`).

    Attributes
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
        The measure stage (:mod:`toolkit.fleet.sensing`); None: the true pose.
    actuator : Actuator or None
        The actuate stage (:mod:`toolkit.fleet.actuation`); None: the commanded rates.
    faults : FaultSchedule or None
        Robot faults (:mod:`toolkit.fleet.faults`).
    clock_rates : ndarray, shape (K, n), or None
        Planned coordination: the clock rate of robot i during sample k, in [0, 1], instead of the
        feedback penalty (INTERFACES item 3). None: the paper's feedback coordination.
    held_for_good : tuple of int
        Planned coordination: the robots the plan holds at a hold point for ever
        (:attr:`toolkit.fleet.planned.Plan.held_for_good`); a run in which one of them has not completed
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


@dataclass(frozen=True)
class FleetResult:
    """A fleet run. Arrays have one row per sample time ``t`` (shape (K+1, n) or (K, n) for inputs)."""

    names: tuple
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    s: np.ndarray
    references: FleetReferences
    v_des: np.ndarray
    v_ref: np.ndarray
    omega_ref: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    pairs: tuple
    pair_distance: np.ndarray | None
    min_distance: float
    min_distance_pair: tuple
    min_distance_time: float
    collisions: tuple
    completed: dict
    finish_time: dict
    longest_stop: dict
    coordinated: AssumptionReport | None
    status: Status
    stats: dict = field(default_factory=dict)
    decisions: tuple = ()
    reason: str = ""
    series: object = None
    backend: str = "numpy"  # which loop ran: "numpy" (the reference) or "kernel" (toolkit.fleet.kernel)
    backend_reason: str = ""
    deadlocked: tuple = ()  # names of the robots waiting for good at the end (a deadlock)

    def __repr__(self) -> str:
        coll = ", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in self.collisions[:3]) or "none"
        return (
            f"FleetResult({self.status}: {len(self.names)} robots, {len(self.t)} samples to t = "
            f"{float(self.t[-1]):.4g} s, collisions: {coll}, min distance {self.min_distance:.4g} m)"
        )

    def _repr_markdown_(self) -> str:
        done = sum(bool(v) for v in self.completed.values())
        coll = ", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in self.collisions) or "none"
        return (
            f"**Fleet run: {self.status}**, {len(self.names)} robots, {float(self.t[-1]):.4g} s\n\n"
            f"| collisions | min distance to collision [m] | paths completed |\n|---|---:|---:|\n"
            f"| {coll} | {self.min_distance:.4g} ({'-'.join(self.min_distance_pair)}) | {done}/{len(self.names)} |"
        )

    @property
    def n(self) -> int:
        return len(self.names)

    @cached_property
    def _ref_pose(self):
        # Recomputed on first use: exact, and no memory in the hot loop. Where a path turns on the spot the
        # heading depends on the clock, not on s alone, so the clocks were recorded.
        tau = getattr(self.series, "tau", None)
        if tau is not None:
            _, x, y, th, _, _ = self.references.state_at(tau)
            return x, y, th
        return self.references.pose(self.s[: len(self.v)])

    @property
    def x_ref(self) -> np.ndarray:
        """Reference x at the samples, shape (K, n) [m]."""
        return self._ref_pose[0]

    @property
    def y_ref(self) -> np.ndarray:
        """Reference y at the samples, shape (K, n) [m]."""
        return self._ref_pose[1]

    @property
    def theta_ref(self) -> np.ndarray:
        """Reference heading at the samples, shape (K, n) [rad]."""
        return self._ref_pose[2]

    def rms_position_error(self) -> dict:
        """RMS over the samples of each robot's true position error |p - p_ref| [m]."""
        if self.series is not None and self.series.rms_position_error is not None:
            rms = self.series.rms_position_error
        else:
            K = len(self.v)
            rms = np.sqrt(np.mean((self.x[:K] - self.x_ref) ** 2 + (self.y[:K] - self.y_ref) ** 2, axis=0))
        return {n: float(rms[i]) for i, n in enumerate(self.names)}

    def metrics(self) -> dict:
        """The summary that ``cftc simulate`` writes as metrics.json."""
        m = self._metrics()
        m["backend"], m["backend_reason"] = self.backend, self.backend_reason
        if self.reason:
            m["reason"] = self.reason
        return m

    def _metrics(self) -> dict:
        if len(self.v) == 0:  # aborted before the first sample
            zero = {n: 0.0 for n in self.names}
            return {
                "status": self.status.value,
                "robots": list(self.names),
                "collisions": [],
                "min_distance": None,
                "min_distance_pair": [],
                "min_distance_time": None,
                "max_abs_v": 0.0,
                "max_abs_omega": 0.0,
                "max_abs_v_per_robot": zero,
                "max_abs_omega_per_robot": zero,
                "completed": self.completed,
                "finish_time": self.finish_time,
                "longest_stop_by_penalty_s": self.longest_stop,
                "final_position_error": None,
                "theorem1": None,
                "priority_decisions": [],
                "stats": self.stats,
            }
        return {
            "status": self.status.value,
            "robots": list(self.names),
            "collisions": [c.to_dict() for c in self.collisions],
            "min_distance": round(float(self.min_distance), 9),
            "min_distance_pair": list(self.min_distance_pair),
            "min_distance_time": round(float(self.min_distance_time), 6),
            "max_abs_v": round(float(np.max(np.abs(self.v))), 12),
            "max_abs_omega": round(float(np.max(np.abs(self.omega))), 12),
            "max_abs_v_per_robot": {
                n: round(float(np.max(np.abs(self.v[:, i]))), 12) for i, n in enumerate(self.names)
            },
            "max_abs_omega_per_robot": {
                n: round(float(np.max(np.abs(self.omega[:, i]))), 12) for i, n in enumerate(self.names)
            },
            "completed": self.completed,
            "finish_time": self.finish_time,
            "longest_stop_by_penalty_s": self.longest_stop,
            "final_position_error": {
                n: round(float(np.hypot(self.x[-1, i] - self.x_ref[-1, i], self.y[-1, i] - self.y_ref[-1, i])), 9)
                for i, n in enumerate(self.names)
            },
            "theorem1": None if self.coordinated is None else self.coordinated.to_dict(),
            "priority_decisions": [list(d) for d in self.decisions],
            "deadlocked": list(self.deadlocked),
            "stats": self.stats,
        }


def build_loop(setup: FleetSetup) -> tuple:
    """The :class:`~toolkit.fleet.loop.Loop` of a setup, its number of samples K and its initial state."""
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
        coordinator = _loop.PlannedCoordinator(rates)
    elif setup.coordination:
        ranks = None if setup.ranks is None else np.asarray(setup.ranks)
        rules = RulePriorities(refs.names, lane_width=D, tie_break=setup.tie_break) if ranks is None else None
        length = refs.length
        coordinator = _loop.FeedbackCoordinator(D, gamma, n, ranks=ranks, rules=rules, remaining=lambda s: length - s)
    else:
        coordinator = _loop.Uncoordinated(n)
    actuator = IdealActuator() if setup.actuator is None else setup.actuator
    meas_nbrs = None if exact else NeighbourList(reach, skin=skin)
    lp = _loop.Loop(
        references=_loop.ClockReferences(refs),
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


def simulate(setup: FleetSetup, progress=None, backend: str | None = None) -> FleetResult:
    """Run the coordinated fleet.

    Parameters
    ----------
    setup : FleetSetup
    progress : callable, optional
        Called as ``progress(k, K)`` every 250 samples.
    backend : {"auto", "numpy", "kernel"} or None
        The loop that runs (:func:`toolkit.fleet.kernel.select`; None: ``$CFTC_BACKEND`` or auto).

    Returns
    -------
    FleetResult
        Its ``status`` is ``aborted`` (with the ``reason``) when a stage raised or the run was
        interrupted; it then holds what was computed up to the last completed sample.
    """
    lp, K, st0 = build_loop(setup)
    refs, ctrl, n, T, D = setup.references, setup.controller, lp.n, lp.T, lp.D
    full = setup.record == "full"
    rec = FullRecorder(keep_tau=refs.has_turns) if full else SummaryRecorder(ctrl, T, setup.a_ref_max, refs.names)
    record_pairs = (n <= 32) if setup.record_pairs is None else setup.record_pairs
    recorders = [rec]
    if record_pairs:
        pairs = _PairRecorder(D)
        recorders.append(pairs)
    from toolkit.fleet import kernel as _kernel  # backend selection (issue 19): the NumPy loop or the kernel

    runner, backend, backend_reason = _kernel.select(lp, K, recorders, backend)
    t_run, c_run = time.perf_counter(), time.process_time()
    st, status, reason = runner(lp, st0, K, recorders, progress, stop_on_collision=setup.stop_on_collision)
    elapsed, cpu = time.perf_counter() - t_run, time.process_time() - c_run
    K = st.k
    ser = rec.series(K, st)
    names = refs.names
    x, y = st.x, st.y
    tau = st.tau
    s_end = refs.profile_at(tau)[0]
    if full:
        ser.s[K] = s_end
    else:
        ser.s = np.vstack([np.zeros(n), s_end])
    ser.theta = wrap_angle(ser.theta)
    xr_end, yr_end, _ = refs.pose(s_end)
    err_end = np.hypot(x - xr_end, y - yr_end)
    completed = {
        nm: bool(tau[r] >= refs.duration[r] and err_end[r] <= setup.completion_tolerance) for r, nm in enumerate(names)
    }
    finish_time = {
        nm: (None if np.isnan(st.finish[r]) else round(float(st.finish[r]), 6)) for r, nm in enumerate(names)
    }
    t_chk = time.perf_counter()
    t_all = np.arange(K + 1) * T
    if full:
        coordinated = (
            check_references(
                t_all[:K],
                ser.v_ref,
                ser.omega_ref,
                ctrl,
                names,
                label="coordinated references",
                a_ref_max=setup.a_ref_max,
            )
            if K
            else None
        )
    else:
        coordinated = ser.online
    check_seconds = time.perf_counter() - t_chk
    deadlocked = _deadlocked(setup, st, completed, names, K * T)
    if status is None:
        status = Status.COMPLETED
        if not all(completed.values()):
            # Waiting for good (a wait-for cycle, or for a robot that cannot move) is a deadlock; a run that
            # merely ended while robots were still waiting for moving ones is incomplete.
            status = Status.DEADLOCK if deadlocked else Status.INCOMPLETE
    best, collisions, _ = st.contact
    all_i, all_j = np.triu_indices(n, k=1) if record_pairs else (np.zeros(0, np.intp), np.zeros(0, np.intp))
    PD = pairs.finish(K, x, y) if record_pairs else None
    rules = getattr(lp.coordinator, "rules", None)
    nbrs = lp.neighbour_list
    return FleetResult(
        names=names,
        t=t_all if full else t_all[[0, K]],
        x=ser.x,
        y=ser.y,
        theta=ser.theta,
        s=ser.s,
        references=refs,
        v_des=ser.v_des,
        v_ref=ser.v_ref,
        omega_ref=ser.omega_ref,
        v=ser.v,
        omega=ser.omega,
        pairs=tuple((names[a], names[b]) for a, b in zip(all_i, all_j)),
        pair_distance=PD,
        min_distance=best[0],
        min_distance_pair=best[1],
        min_distance_time=best[2],
        collisions=tuple(collisions),
        completed=completed,
        finish_time=finish_time,
        longest_stop={nm: round(float(st.wait_max[r]), 6) for r, nm in enumerate(names)},
        coordinated=coordinated,
        status=status,
        stats={
            "steps": K,
            "robots": n,
            "seconds": round(elapsed, 4),
            "cpu_seconds": round(cpu, 6),  # the process's CPU time in the loop (benchmarks on a shared machine)
            "record": setup.record,
            "check_seconds": round(check_seconds, 4),
            "robot_steps_per_s": round(K * n / elapsed, 1) if elapsed > 0 else None,
            "neighbour_rebuilds": nbrs.rebuilds,
        },
        decisions=tuple(rules.decisions) if rules is not None else (),
        reason=reason,
        series=ser,
        backend=backend,
        backend_reason=backend_reason,
        deadlocked=deadlocked,
    )


def _deadlocked(setup, st, completed, names, t_end):
    """Names of the robots waiting for good at the end of a run.

    Planned: the robots the plan holds for ever (``setup.held_for_good``) that did not complete. Feedback:
    a robot held by the penalty (``wait_now > 0``) waits for good when every robot within the penalty's
    reach of it cannot move either: it has finished, stopped for good (a fault) or is itself held.
    """
    if setup.clock_rates is not None:
        return tuple(names[r] for r in setup.held_for_good if not completed[names[r]])
    held = (st.wait_now > 0) & ~np.array([completed[nm] for nm in names])
    if not held.any():
        return ()
    n = len(names)
    stopped = setup.faults.stopped(t_end) if setup.faults is not None else np.zeros(n, dtype=bool)
    done = st.tau >= setup.references.duration
    immobile = held | stopped | done
    reach = float(setup.diameter) + float(setup.gamma) + 2 * float(setup.controller.v_max) * float(setup.sample_time)
    return tuple(names[r] for r in _waiting_for_good(st.x, st.y, held, immobile, reach))


def _waiting_for_good(x, y, held, immobile, reach):
    """Held robots ``r`` with a robot nearer than ``reach`` (``hypot < reach``) and only immobile ones there."""
    n = len(x)
    if n <= 512 or not (np.isfinite(x).all() and np.isfinite(y).all()):
        d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
        near = (d < reach) & ~np.eye(n, dtype=bool)
        return [r for r in np.flatnonzero(held) if near[r].any() and np.all(immobile[near[r]])]
    # Large fleets: candidates from a tree (a radius widened past any rounding), then the same hypot test per row.
    hr = np.flatnonzero(held)
    cands = cKDTree(np.column_stack([x, y])).query_ball_point(np.column_stack([x[hr], y[hr]]), reach * (1 + 1e-9))
    out = []
    for r, c in zip(hr, cands):
        c = np.asarray(c, dtype=np.intp)
        c = c[c != r]
        nb = c[np.hypot(x[r] - x[c], y[r] - y[c]) < reach]
        if len(nb) and np.all(immobile[nb]):
            out.append(r)
    return out


class _PairRecorder:
    """Every pair's true distance to collision (29) at every sample (small fleets)."""

    def __init__(self, D):
        self.D = D

    def start(self, K, n, state):
        self.i, self.j = np.triu_indices(n, k=1)
        self.PD = np.empty((K + 1, len(self.i)))

    def record(self, p):
        self.PD[p.k] = distances_to_collision(p.x, p.y, self.D, self.i, self.j)

    def finish(self, K, x, y):
        self.PD[K] = distances_to_collision(x, y, self.D, self.i, self.j)
        return self.PD[: K + 1]


def track(
    controller,
    x_ref,
    y_ref,
    theta_ref,
    v_ref,
    omega_ref,
    initial_pose,
    T,
    sensor=None,
    actuator=None,
    errors=False,
    compiled=None,
):
    """Batched uncoordinated tracking of precomputed references: the one loop, without coordination or pairs.

    Parameters
    ----------
    controller : Kostic2009-like
    x_ref, y_ref, theta_ref, v_ref, omega_ref : ndarray, shape (K, n)
        References at the samples.
    initial_pose : tuple of 3 arrays, shape (n,)
    T : float
        Sample time [s].
    sensor, actuator : optional
        The measure and actuate stages (default: exact).
    errors : bool
        Also return the errors (3) of the *true* pose, shape (K, n) each.
    compiled : bool or None
        Run the errors, control and ZOH stages compiled (:mod:`toolkit.fleet.compiled`, CasADi) instead of the
        NumPy loop. None: when it pays, i.e. for at most 4 robots with ideal sensing and actuation and a
        controller that has a CasADi form (the NumPy loop otherwise). The two agree to round-off.

    Returns
    -------
    tuple
        ``(x, y, theta)`` true poses of shape (K + 1, n) and ``(v, omega)`` commands of shape (K, n);
        with ``errors``, a third item ``(x_e, y_e, theta_e)``.
    """
    K, n = v_ref.shape
    ideal = sensor is None and actuator is None
    if compiled or (compiled is None and ideal and n <= 4):
        out = _track_compiled(
            controller, (x_ref, y_ref, theta_ref, v_ref, omega_ref), initial_pose, T, K, n, strict=bool(compiled)
        )
        if out is not None:
            if errors:
                from toolkit.model.unicycle import tracking_error

                (X, Y, TH), _ = out
                out = out + (tracking_error(X[:K], Y[:K], TH[:K], x_ref, y_ref, theta_ref),)
            return out
    refs = _loop.TableReferences(x_ref, y_ref, theta_ref, v_ref, omega_ref)
    lp = _loop.Loop(
        references=refs,
        controller=controller,
        T=float(T),
        n=n,
        names=tuple(map(str, range(n))),
        start_time=np.zeros(n),
        duration=np.full(n, np.inf),
        coordinator=_loop.Uncoordinated(n),
        sensor=PerfectSensor() if sensor is None else sensor,
        actuator=IdealActuator() if actuator is None else actuator,
    )
    rec = FullRecorder()
    st, _, _ = _loop.run(lp, lp.initial_state(initial_pose), K, [rec], catch=False)
    ser = rec.series(st.k, st)
    out = ((ser.x, ser.y, ser.theta), (ser.v, ser.omega))
    if errors:
        from toolkit.model.unicycle import tracking_error

        out = out + (tracking_error(ser.x[:K], ser.y[:K], ser.theta[:K], x_ref, y_ref, theta_ref),)
    return out


def _track_compiled(controller, rows, initial_pose, T, K, n, strict):
    from toolkit.fleet.compiled import compiled_tracker

    loop = compiled_tracker(controller, K, T)
    if loop is None:
        if strict:
            raise ParameterError(f"compiled: this controller has no CasADi form, got {type(controller).__name__}")
        return None
    X, Y, TH = (np.empty((K + 1, n)) for _ in range(3))
    V, W = np.empty((K, n)), np.empty((K, n))
    p0 = [np.asarray(a, dtype=float) for a in initial_pose]
    for r in range(n):
        poses, u = loop([p0[0][r], p0[1][r], p0[2][r]], np.vstack([a[:, r] for a in rows]))
        X[0, r], Y[0, r], TH[0, r] = p0[0][r], p0[1][r], p0[2][r]
        X[1:, r], Y[1:, r], TH[1:, r] = poses
        V[:, r], W[:, r] = u
    return (X, Y, TH), (V, W)
