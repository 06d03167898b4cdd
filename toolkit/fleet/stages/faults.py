"""Robot faults in the loop, and the guarantees they void (before any run).

Three faults, each taking effect at the first sample at or after its time ``at``:

- ``stop``: the robot's actuators deliver nothing, for good. It stays on the floor as an obstacle
  (the coordinator still sees it, collisions with it still count).
- ``blind``: for ``duration`` seconds the robot's pose measurement freezes at its last value (the
  controller and the coordinator both use the frozen pose).
- ``slow``: for ``duration`` seconds (default: to the end) the actuators deliver ``fraction`` of the
  commanded rates.

:func:`fault_consequences` says, from the references alone, which guarantees the faults void: Theorem 1
assumes the commanded input is applied to the measured robot, so every fault voids it for that robot
during the fault; and a stopped robot on another robot's remaining path is a predicted deadlock (the
other robot yields to it and waits for ever) or a predicted collision (it does not yield), then the
same for the robots held behind that one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from toolkit._validate import nonnegative, positive
from toolkit.errors import ParameterError

__all__ = ["Fault", "FaultSchedule", "Consequence", "fault_consequences", "scenario_consequences"]

_EPS_T = 1e-9  # a fault "at t" applies at sample t_k when t_k >= t - _EPS_T (sample times are k T in floats)


@dataclass(frozen=True)
class Fault:
    """One fault of one robot.

    Parameters
    ----------
    robot : int
        Index of the robot in the fleet.
    kind : {"stop", "blind", "slow"}
    at : float
        Start [s].
    duration : float
        [s]; ``inf`` for a stop and for a slow-down without an end.
    fraction : float
        For ``slow``: the fraction of the commanded rates delivered, in [0, 1].
    """

    robot: int
    kind: str
    at: float
    duration: float = math.inf
    fraction: float = 1.0

    def __post_init__(self):
        if self.kind not in ("stop", "blind", "slow"):
            raise ParameterError(f"kind: must be stop, blind or slow, got {self.kind!r}")
        nonnegative("at", self.at)
        if not self.duration == math.inf:
            positive("duration", self.duration)
        if not 0.0 <= self.fraction <= 1.0:
            raise ParameterError(f"fraction: must be in [0, 1], got {self.fraction!r}")

    @property
    def end(self) -> float:
        return self.at + self.duration


@dataclass(frozen=True)
class FaultSchedule:
    """The faults of a fleet of ``n`` robots, evaluated for all robots at once.

    Parameters
    ----------
    n : int
        Number of robots.
    faults : tuple of Fault
        The faults (robot indices below ``n``).
    """

    n: int
    faults: tuple = ()

    def __post_init__(self):
        for f in self.faults:
            if not 0 <= f.robot < self.n:
                raise ParameterError(f"faults: robot index must be in [0, {self.n}), got {f.robot}")
        stop = np.full(self.n, np.inf)
        for f in self.faults:
            if f.kind == "stop":
                stop[f.robot] = min(stop[f.robot], f.at)
        object.__setattr__(self, "_stop", stop)
        object.__setattr__(self, "_blind", [f for f in self.faults if f.kind == "blind"])
        object.__setattr__(self, "_slow", [f for f in self.faults if f.kind == "slow"])

    @property
    def any_blind(self) -> bool:
        return bool(self._blind)

    def blind(self, t: float):
        """Mask of shape (n,): whose measurement is frozen at sample time ``t`` [s]; None when nobody's is."""
        if not self._blind:
            return None
        mask = np.zeros(self.n, dtype=bool)
        for f in self._blind:
            if f.at - _EPS_T <= t < f.end - _EPS_T:
                mask[f.robot] = True
        return mask if mask.any() else None

    def delivered(self, t: float):
        """Factor of shape (n,) on the delivered rates at sample time ``t``: 0 stopped, the fraction when slowed."""
        factor = np.where(t >= self._stop - _EPS_T, 0.0, 1.0)
        for f in self._slow:
            if f.at - _EPS_T <= t < f.end - _EPS_T:
                factor[f.robot] *= f.fraction
        return factor

    def stopped(self, t: float) -> np.ndarray:
        """Mask of shape (n,): who has stopped for good by time ``t``."""
        return t >= self._stop - _EPS_T


@dataclass(frozen=True)
class Consequence:
    """A guarantee voided by a fault, or a predicted outcome (from the references, before any run)."""

    robot: str
    kind: str  # "theorem 1 void", "predicted deadlock", "predicted collision", "predicted deadlock or collision"
    reason: str
    time: float = float("nan")

    def describe(self) -> str:
        when = "" if math.isnan(self.time) else f" from t = {self.time:.2f} s"
        return f"robot {self.robot}: {self.kind}{when}: {self.reason}"

    def to_dict(self) -> dict:
        return {
            "robot": self.robot,
            "kind": self.kind,
            "reason": self.reason,
            "time": None if math.isnan(self.time) else round(self.time, 6),
        }


def _desired_pose(ref, t):
    s, v, w, x, y, th = ref.desired_at(np.array([t]))
    return float(s[0]), float(x[0]), float(y[0]), float(th[0])


def _first_contact(ref, s_from, px, py, radius, grid=2000):
    """First arc length >= s_from where ref's path comes within ``radius`` of (px, py), or None."""
    L = ref.path.length
    if s_from >= L:
        return None
    s = np.linspace(s_from, L, grid)
    x, y, _ = ref.path.pose(s)
    close = np.hypot(x - px, y - py) < radius
    return float(s[np.argmax(close)]) if close.any() else None


def fault_consequences(
    references,
    schedule: FaultSchedule | None,
    diameter: float,
    gamma: float,
    ranks=None,
    sensing: bool = False,
    actuation: bool = False,
    planned_clock=None,
) -> tuple:
    """Which guarantees the faults void, and the deadlocks and collisions they predict.

    A stopped robot is placed where its uncoordinated reference is at the stop time (its tracking
    error is small by Theorem 1 until then). Every other robot whose remaining path passes within
    ``diameter`` of that point cannot complete: with explicit priorities (``ranks``, 0 highest), the lower
    one yields and waits for ever (deadlock), the higher one drives into it (collision); with the paper's
    rules a follower on the same lane yields (no overtaking), otherwise the encounter's rule decides.
    A robot predicted to wait is itself an obstacle where it waits (``diameter + gamma`` short of the
    stopped robot, along its path), for the robots behind it, and so on.

    Parameters
    ----------
    references : FleetReferences
    schedule : FaultSchedule or None
    diameter, gamma : float
        D and the penalty threshold [m].
    ranks : ndarray of int, shape (n,), optional
    sensing, actuation : bool
        Whether sensing noise or latency, or an actuator model, is configured (both void Theorem 1,
        which assumes exact measurements and inputs).
    planned_clock : (ndarray (K + 1,), ndarray (K + 1, n)), optional
        Planned coordination: the sample times [s] and the planned arc lengths [m] of every reference
        (the plan's dry run). The stopped robot is then placed where its *planned* reference is at the stop
        time, and a robot whose remaining path passes it waits at its hold point (the plan holds it): a
        predicted deadlock, never a collision.

    Returns
    -------
    tuple of Consequence
    """
    out = []
    names = references.names
    if sensing:
        out.append(
            Consequence(
                "all",
                "theorem 1 void",
                "measurement noise or latency: (18) assumes the exact pose; "
                "tracking is bounded, not asymptotic, and not proved here",
            )
        )
    if actuation:
        out.append(
            Consequence(
                "all",
                "theorem 1 void",
                "actuator lag, deadband or wheel limits: the commanded input is not the applied one",
            )
        )
    if schedule is None or not schedule.faults:
        return tuple(out)
    for f in schedule.faults:
        what = {
            "stop": "stops for good",
            "blind": f"pose measurement frozen for {f.duration:g} s",
            "slow": f"actuators deliver {f.fraction:g} of the command"
            + ("" if f.duration == math.inf else f" for {f.duration:g} s"),
        }[f.kind]
        out.append(Consequence(names[f.robot], "theorem 1 void", what, f.at))
    # Obstacles: (robot index, x, y, heading, since, cause)
    refs = references.robots

    def pose_at(r, t):
        if planned_clock is None:
            return _desired_pose(refs[r], t)
        tt, ss = planned_clock
        s = float(np.interp(t, tt, ss[:, r]))
        x, y, th = refs[r].path.pose(np.array([s]))
        return s, float(x[0]), float(y[0]), float(th[0])

    obstacles = [(f.robot, *pose_at(f.robot, f.at)[1:], f.at, "stopped") for f in schedule.faults if f.kind == "stop"]
    blocked = {o[0] for o in obstacles}
    queue = list(obstacles)
    while queue:
        r, px, py, pth, since, cause = queue.pop(0)
        for j, ref in enumerate(refs):
            if j in blocked:
                continue
            s_j = pose_at(j, since)[0]
            contact = _first_contact(ref, s_j, px, py, diameter)
            if contact is None:
                continue
            if planned_clock is not None:
                kind = "predicted deadlock"  # the plan holds it at its hold point before the stopped robot
            elif ranks is not None:
                kind = "predicted deadlock" if ranks[j] > ranks[r] else "predicted collision"
            else:
                # The rules: a robot arriving behind the obstacle on its lane (headings within the lane angle)
                # is the follower and yields (no overtaking); at a crossing the encounter's rule decides.
                th_c = float(ref.path.pose(np.array([contact]))[2][0])
                same_lane = abs(math.remainder(th_c - pth, 2 * math.pi)) < math.radians(30)
                kind = "predicted deadlock" if same_lane else "predicted deadlock or collision"
            out.append(
                Consequence(
                    names[j],
                    kind,
                    f"its path passes within D of robot {names[r]} ({cause} at "
                    f"({px:.3f}, {py:.3f}) m from t = {since:.2f} s), "
                    f"{contact - s_j:.3f} m further along its path",
                    since,
                )
            )
            blocked.add(j)
            if kind != "predicted collision":
                # It waits about gamma short of the contact: an obstacle for the robots behind it.
                s_wait = max(contact - gamma, s_j)
                wx, wy, wth = ref.path.pose(np.array([s_wait]))
                t_wait = since + max(s_wait - s_j, 0.0) / max(float(np.max(ref.profile.v)), 1e-9)
                queue.append((j, float(wx[0]), float(wy[0]), float(wth[0]), t_wait, f"waiting behind robot {names[r]}"))
    return tuple(out)


def scenario_consequences(scenario, dry=None) -> tuple:
    """:func:`fault_consequences` of a :class:`~toolkit.scenarios.schema.Scenario` (its faults, sensing, actuation).

    ``dry``: the planned dry run (:class:`~toolkit.verify.dryrun.DryRun`) of a planned scenario, for the
    planned timing.
    """
    return fault_consequences(
        scenario.references(),
        scenario.fault_schedule(),
        scenario.diameter,
        scenario.gamma,
        ranks=scenario.ranks(),
        sensing=scenario.sensor() is not None,
        actuation=scenario.actuator() is not None,
        planned_clock=None if dry is None else (dry.t, dry.s),
    )
