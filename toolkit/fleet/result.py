"""A fleet run's outcome: :class:`FleetResult`, its series, its verdicts and the metrics ``cftc simulate`` writes."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from toolkit.fleet.assumptions import AssumptionReport
from toolkit.fleet.loop.state import Status
from toolkit.fleet.references import FleetReferences

__all__ = ["FleetResult"]


@dataclass(frozen=True)
class FleetResult:
    """A fleet run. Arrays have one row per sample time ``t`` (shape (K+1, n) or (K, n) for inputs).

    Built by :func:`~toolkit.fleet.simulation.simulate`; with ``record="summary"`` the series hold the first
    and last rows only (poses) or the peaks (inputs).

    Parameters
    ----------
    names : tuple of str
        Robot names, the column order of every array.
    t : ndarray, shape (K + 1,)
        Sample times [s].
    x, y, theta : ndarray, shape (K + 1, n)
        True poses [m, m, rad] (theta wrapped to (-pi, pi]).
    s : ndarray, shape (K + 1, n)
        Arc length of each reference [m].
    references : FleetReferences
    v_des, v_ref, omega_ref : ndarray, shape (K, n)
        Desired speed and the coordinated reference rates [m/s, m/s, rad/s].
    v, omega : ndarray, shape (K, n)
        Commanded rates [m/s, rad/s].
    pairs : tuple of (str, str)
        The pairs of ``pair_distance``'s columns.
    pair_distance : ndarray, shape (K + 1, m), or None
        Every pair's distance to collision (29) at every sample [m] (small fleets, ``record_pairs``).
    min_distance : float
        Smallest distance to collision over the run [m].
    min_distance_pair : tuple of str
    min_distance_time : float
        [s].
    collisions : tuple of Collision
    completed : dict
        ``{name: bool}``: the reference reached its end and the robot is within the completion tolerance.
    finish_time : dict
        ``{name: seconds or None}``: when each reference reached its end, for the robots that completed; None for a
        robot that did not (stopped by a fault, held for good, away from its end, or cut short by the run's end).
    longest_stop : dict
        ``{name: seconds}``: the longest time held by the penalty below 5 % of the desired speed.
    coordinated : AssumptionReport or None
        Theorem 1's hypotheses on the coordinated references.
    status : Status
    stats : dict
        Steps, robots, wall and CPU seconds of the loop, neighbour list rebuilds.
    decisions : tuple
        The rule decisions ``(time, lower, higher, rule)`` of the paper's priorities.
    reason : str
        Why an aborted run ended.
    series : object
        The recorder's series (measured poses, delivered rates, clocks where recorded).
    backend : str
        Which loop ran: ``numpy`` (the reference) or ``kernel``.
    backend_reason : str
        Why that backend ran.
    deadlocked : tuple of str
        The robots waiting for good at the end (a deadlock).
    unfinished : dict
        ``{name: reason}`` for every robot without a finish time (in metrics.json when not empty).
    """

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
    unfinished: dict = field(default_factory=dict)  # {name: why it has no finish time} for robots that did not finish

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

    def to_timeresponse(self):
        """The run as python-control's :class:`control.TimeResponseData` (states, inputs and outputs per robot).

        Returns
        -------
        control.TimeResponseData
            ``time`` the sample times (K,) [s]; ``states`` and ``outputs`` the true poses ``x[r], y[r], theta[r]``
            of every robot r (3n, K) [m, m, rad]; ``inputs`` the commanded ``v[r], omega[r]`` (2n, K) [m/s, rad/s],
            held over each sample (the zero-order hold), so that ``control.input_output_response`` of a model of
            one robot can be compared sample for sample. Only the samples with a command (K = len(v)) are kept.
        """
        import control

        K = len(self.v)
        states = np.vstack([np.vstack([self.x[:K, r], self.y[:K, r], self.theta[:K, r]]) for r in range(self.n)])
        inputs = np.vstack([np.vstack([self.v[:, r], self.omega[:, r]]) for r in range(self.n)])
        labels = [f"{q}[{nm}]" for nm in self.names for q in ("x", "y", "theta")]
        return control.TimeResponseData(
            np.asarray(self.t[:K], float),
            states,
            states,
            inputs,
            output_labels=labels,
            state_labels=labels,
            input_labels=[f"{q}[{nm}]" for nm in self.names for q in ("v", "omega")],
            title=f"fleet run: {self.n} robots",
            sysname="cftc fleet",
        )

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
        """The summary that ``cftc simulate`` writes as metrics.json (``outcome``: :mod:`toolkit.fleet.outcome`)."""
        from toolkit.fleet.outcome import run_outcome

        m = self._metrics()
        m["outcome"] = run_outcome(len(self.collisions), self.status.value).value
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
            **({"unfinished": dict(self.unfinished)} if self.unfinished else {}),
            "stats": self.stats,
        }
