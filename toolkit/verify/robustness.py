"""Measurements of a fleet under sensing disturbances and failed robots (for ``cftc bench faults``).

:func:`sensing_sweep` runs a setup under camera noise and latency and reports collisions, the minimum
distance, completion and the RMS tracking error (true poses). :func:`stop_in_each_lane` stops each
robot dead halfway along its path, in turn, and reports who deadlocks, what the run reports, whether
anyone collides, and what :func:`~toolkit.fleet.stages.faults.fault_consequences` predicted before the run.
:func:`robust_tube_attack` runs a certified fleet's loop under measurement errors on the boundary of its declared
bound (constant biases in the body frame, with the latency at its maximum) and uniform in it, and compares V (19)
of each robot's true error with its robust tube V_bar (:mod:`toolkit.verify.robust_check`) at every sample.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from toolkit.fleet import simulate
from toolkit.fleet.stages.faults import Fault, FaultSchedule, fault_consequences
from toolkit.fleet.stages.sensing import CameraSensor

__all__ = ["sensing_sweep", "stop_in_each_lane", "robust_tube_attack", "BiasSensor", "SENSING_GRID"]

# (position noise std [m], heading noise std [rad]) x latency [samples]
SENSING_GRID = tuple(
    (p, h, d) for p, h in ((0.0, 0.0), (0.001, 0.01), (0.003, 0.03), (0.01, 0.1)) for d in (0, 1, 2, 3)
)


def sensing_sweep(setup, grid=SENSING_GRID, seed: int = 2009):
    """Rows ``{position_noise, heading_noise, latency, status, collisions, min_distance, completed, rms_mm}``.

    ``rms_mm`` is the RMS over samples of the true position error, the largest over the robots [mm];
    ``rms_mean_mm`` its mean over the robots.
    """
    rows = []
    for p, h, d in grid:
        sensor = None if (p == 0 and h == 0 and d == 0) else CameraSensor(p, h, d, seed)
        res = simulate(dataclasses.replace(setup, sensor=sensor))
        rms = np.array(list(res.rms_position_error().values()))
        rows.append(
            {
                "position_noise": p,
                "heading_noise": h,
                "latency": d,
                "status": res.status.value,
                "collisions": len(res.collisions),
                "min_distance": float(res.min_distance),
                "completed": int(sum(res.completed.values())),
                "robots": res.n,
                "rms_mm": float(rms.max() * 1e3),
                "rms_mean_mm": float(rms.mean() * 1e3),
                "reason": res.reason,
                "end_time": float(res.t[-1]),
            }
        )
    return rows


def _crossing_time(refs, r):
    """When robot r's desired reference first reaches a crossing with another robot's path [s].

    A crossing: a point of r's path within 1 mm of another path whose heading there differs by more
    than 30 degrees (a shared lane, where the headings agree, is not one). None if r crosses nobody.
    """
    me = refs.robots[r]
    s = np.linspace(0.0, me.path.length, 600)
    x, y, th = me.path.pose(s)
    first = np.inf
    for j, other in enumerate(refs.robots):
        if j == r:
            continue
        ox, oy, oth = other.path.pose(np.linspace(0.0, other.path.length, 600))
        d = np.hypot(x[:, None] - ox[None, :], y[:, None] - oy[None, :])
        m = np.argmin(d, axis=1)
        turn = np.abs(np.angle(np.exp(1j * (th - oth[m]))))
        hit = (d[np.arange(len(s)), m] < 5e-3) & (turn > np.radians(30))
        if hit.any():
            first = min(first, float(s[np.argmax(hit)]))
    if not np.isfinite(first):
        return None
    t = np.linspace(0.0, me.profile.traversal_time, 4000)
    s_t = me.profile.at_time(t)[0]
    return float(me.start_time + t[int(np.argmax(s_t >= first))])


def stop_in_each_lane(scenario, fraction: float | None = 0.5):
    """Each robot of ``scenario`` in turn stops dead, halfway along its path (``fraction``) or, with
    ``fraction=None``, at the first crossing of its path with another robot's (robots crossing nobody skipped).

    Returns
    -------
    list of dict
        ``{robot, at, status, deadlocked, completed, collisions, predicted}``: the robots held by the
        penalty at the end (deadlocked), the robots that completed, the collisions, and the predictions of
        :func:`~toolkit.fleet.stages.faults.fault_consequences` (robot -> kind).
    """
    base = scenario.setup()
    refs = base.references
    rows = []
    for r, ref in enumerate(refs.robots):
        at = ref.start_time + fraction * ref.profile.traversal_time if fraction is not None else _crossing_time(refs, r)
        if at is None:
            continue
        at = round(at, 2)
        sched = FaultSchedule(refs.n, (Fault(r, "stop", at=at),))
        res = simulate(dataclasses.replace(base, faults=sched))
        held = [n for n in res.names if not res.completed[n] and n != ref.name and res.longest_stop[n] >= 5.0]
        pred = {
            c.robot: c.kind
            for c in fault_consequences(refs, sched, base.diameter, base.gamma, ranks=base.ranks)
            if c.robot != ref.name
        }
        rows.append(
            {
                "robot": ref.name,
                "at": at,
                "status": res.status.value,
                "deadlocked": held,
                "completed": [n for n in res.names if res.completed[n]],
                "collisions": [f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions],
                "min_distance": float(res.min_distance),
                "predicted": pred,
            }
        )
    return rows


@dataclasses.dataclass(frozen=True)
class BiasSensor:
    """A measure stage with a constant error in each robot's body frame, and a latency (an attack, not a camera).

    ``(dx, dy)`` [m] along and across the true heading, ``dtheta`` [rad]; the capture of sample
    ``max(k - latency, 0)`` is used at sample k.
    """

    dx: float
    dy: float
    dtheta: float
    latency: int = 0

    exact = False

    def start(self, n, pose0):
        return ()

    def measure(self, memory, k, x, y, theta):
        c, s = np.cos(theta), np.sin(theta)
        cap = (x + c * self.dx - s * self.dy, y + s * self.dx + c * self.dy, theta + self.dtheta)
        d = int(self.latency)
        ring = (memory + (cap,))[-(d + 1) :] if memory else (cap,) * (d + 1)
        return ring, ring[0]


def robust_tube_attack(setup, report, n_dirs: int = 8, seeds=(0, 1)):
    """The fleet's loop under errors on and in its declared bound, against its robust tubes.

    Parameters
    ----------
    setup : FleetSetup
        A planned fleet whose analysis ``report`` (:func:`toolkit.verify.safety.analyse`) ran the robust step.
    n_dirs : int
        Directions of the constant position bias on the circle ``|delta_p| = eps_p`` (each with
        ``delta_theta = +-eps_theta``).
    seeds : sequence of int
        Seeds of the uniform errors in the bound (:class:`~toolkit.fleet.stages.sensing.BoundedSensor`).

    Returns
    -------
    dict
        ``attacks`` (runs), ``worst_ratio`` (the largest ``V / V_bar`` over robots and samples where
        ``V_bar > 0``), ``breaches`` (samples above the tube), ``collisions``, ``worst`` (its attack, in words).
    """
    from toolkit.fleet.stages.sensing import BoundedSensor
    from toolkit.model.unicycle import tracking_error
    from toolkit.verify.dryrun import tracking_tubes
    from toolkit.verify.robust import LawBounds, robust_tube
    from toolkit.verify.robust_fleet import fleet_intervals

    b = report.robust.sensing.bound
    V0, _, _ = tracking_tubes(setup.controller, setup.references, setup.initial_pose)
    tube = robust_tube(LawBounds.from_controller(setup.controller), b, fleet_intervals(setup, report.dry), V0)
    runs = [
        (
            f"bias {np.degrees(a):.0f} deg, {sg:+g} eps_theta",
            BiasSensor(b.eps_p * np.cos(a), b.eps_p * np.sin(a), sg * b.eps_theta, b.delay),
        )
        for a in np.linspace(0, 2 * np.pi, n_dirs, endpoint=False)
        for sg in (-1.0, 1.0)
    ]
    runs += [(f"uniform, seed {s}", BoundedSensor(b.eps_p, b.eps_theta, latency=int(b.delay), seed=s)) for s in seeds]
    plan = dataclasses.replace(setup, clock_rates=report.plan.clock_rates)
    worst, breaches, collisions, name = 0.0, 0, 0, ""
    for label, sensor in runs:
        res = simulate(dataclasses.replace(plan, sensor=sensor))
        K = len(res.v)
        e = tracking_error(res.x[:K], res.y[:K], res.theta[:K], res.x_ref, res.y_ref, res.theta_ref)
        V = np.asarray(setup.controller.lyapunov(*e), dtype=float)
        Vb = tube.V_bar[:K]
        breaches += int(np.sum(V > Vb * (1 + 1e-12)))
        collisions += len(res.collisions)
        ratio = float(np.max(np.where(Vb > 0, V / np.where(Vb > 0, Vb, 1.0), 0.0)))
        if ratio > worst:
            worst, name = ratio, label
    return {"attacks": len(runs), "worst_ratio": worst, "breaches": breaches, "collisions": collisions, "worst": name}
