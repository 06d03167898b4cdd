"""The sampled-data fleet harness, vectorised over robots.

Every sample: measure poses -> distances to collision (29) -> priority
penalties (31) -> reference speeds ``v_ref = v_des * penalty`` -> reference
poses on the paths -> errors (3) -> controller -> exact zero-order-hold
motion of every robot (arrays of shape (n,), no loop over robots or pairs).
Collisions are detected between samples too: for every pair that can meet
within a sample, the distance along both exact arcs is minimised.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .assumptions import AssumptionReport, check_references
from .coordination import NeighbourList, RulePriorities, coordination_penalty, distances_to_collision, rule_lower
from .errors import ParameterError
from .references import FleetReferences
from .unicycle import tracking_error, wrap_angle, zoh_step

__all__ = ["FleetSetup", "FleetResult", "simulate", "Collision", "min_distance_between_samples", "track"]

_SUBSTEPS = 8


@dataclass(frozen=True)
class Collision:
    """Two robots closer than their diameter: ``Delta_ij < 0`` first at ``time``."""

    robots: tuple
    time: float
    depth: float

    def to_dict(self) -> dict:
        return {"robots": list(self.robots), "time": round(self.time, 6), "depth": round(self.depth, 9)}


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
    clock_rates : ndarray, shape (K, n), or None
        Planned coordination (:mod:`toolkit.planned`): the penalty product applied to robot i's
        reference clock during sample k, fixed before the run; ``None`` is the paper's feedback
        coordination on measured poses.
    tie_break : tuple of str or None
        Order that breaks ties the paper's rules leave (first wins); ``None`` is file order.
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
    clock_rates: np.ndarray | None = None
    tie_break: tuple | None = None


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
    status: str
    stats: dict = field(default_factory=dict)
    decisions: tuple = ()

    @property
    def n(self) -> int:
        return len(self.names)

    @cached_property
    def _ref_pose(self):
        # Recomputed from the recorded arc lengths on first use: exact, and no memory in the hot loop.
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

    def metrics(self) -> dict:
        """The summary that ``cftc simulate`` writes as metrics.json."""
        return {
            "status": self.status,
            "robots": list(self.names),
            "collisions": [c.to_dict() for c in self.collisions],
            "min_distance": round(float(self.min_distance), 9),
            "min_distance_pair": list(self.min_distance_pair),
            "min_distance_time": round(float(self.min_distance_time), 6),
            "max_abs_v": round(float(np.max(np.abs(self.v))), 12),
            "max_abs_omega": round(float(np.max(np.abs(self.omega))), 12),
            "max_abs_v_per_robot": {n: round(float(np.max(np.abs(self.v[:, i]))), 12) for i, n in enumerate(self.names)},
            "max_abs_omega_per_robot": {n: round(float(np.max(np.abs(self.omega[:, i]))), 12)
                                        for i, n in enumerate(self.names)},
            "completed": self.completed,
            "finish_time": self.finish_time,
            "longest_stop_by_penalty_s": self.longest_stop,
            "final_position_error": {n: round(float(np.hypot(self.x[-1, i] - self.x_ref[-1, i],
                                                             self.y[-1, i] - self.y_ref[-1, i])), 9)
                                     for i, n in enumerate(self.names)},
            "theorem1": None if self.coordinated is None else self.coordinated.to_dict(),
            "priority_decisions": [list(d) for d in self.decisions],
            "stats": self.stats,
        }


def min_distance_between_samples(x, y, th, v, w, i, j, T, substeps: int = _SUBSTEPS, h=None):
    """Minimum centre distance of pairs over one sample, both robots on their exact arcs.

    Parameters
    ----------
    x, y, th, v, w : ndarray, shape (n,)
        Poses at the start of the sample and the held inputs.
    i, j : ndarray of int, shape (m,)
        Pairs.
    T : float
        Sample length [s].
    h : ndarray, shape (substeps + 1, 1), optional
        The sub-sample times (precomputed by the harness).

    Returns
    -------
    dist : ndarray, shape (m,)
        Minimum centre distance over ``[0, T]`` [m].
    when : ndarray, shape (m,)
        Time within the sample where it is attained [s].
    """
    if h is None:
        h = np.linspace(0.0, T, substeps + 1)[:, None]
    xi, yi, _ = zoh_step(x[i], y[i], th[i], v[i], w[i], h)
    xj, yj, _ = zoh_step(x[j], y[j], th[j], v[j], w[j], h)
    d2 = (xi - xj) ** 2 + (yi - yj) ** 2
    k = np.argmin(d2, axis=0)
    cols = np.arange(len(i))
    # Parabola through the neighbours of the best sub-sample (distance^2 is smooth in time).
    km, kp = np.clip(k - 1, 0, substeps), np.clip(k + 1, 0, substeps)
    f0, fm, fp = d2[k, cols], d2[km, cols], d2[kp, cols]
    interior = (k > 0) & (k < substeps)
    curv = fm - 2 * f0 + fp
    fit = interior & (curv > 0)
    off = np.clip(np.where(fit, 0.5 * (fm - fp) / np.where(fit, curv, 1.0), 0.0), -1.0, 1.0)
    best = np.where(fit, f0 - 0.25 * (fm - fp) * off, f0)
    dt = T / substeps
    return np.sqrt(np.maximum(np.minimum(best, f0), 0.0)), (k + off) * dt


def simulate(setup: FleetSetup, progress=None) -> FleetResult:
    """Run the coordinated fleet.

    Parameters
    ----------
    setup : FleetSetup
    progress : callable, optional
        Called as ``progress(k, K)`` every few hundred samples.

    Returns
    -------
    FleetResult
    """
    refs, ctrl = setup.references, setup.controller
    n, T, D, gamma = refs.n, float(setup.sample_time), float(setup.diameter), float(setup.gamma)
    if not (T > 0):
        raise ParameterError(f"sample_time: must be > 0, got {T}")
    K = int(round(setup.duration / T))
    if K < 1:
        raise ParameterError(f"duration: must hold at least one sample of {T} s, got {setup.duration}")
    t_all = np.arange(K + 1) * T
    if setup.clock_rates is not None and np.shape(setup.clock_rates) != (K, n):
        raise ParameterError(f"clock_rates: must have shape ({K}, {n}), got {np.shape(setup.clock_rates)}")
    record_pairs = (n <= 32) if setup.record_pairs is None else setup.record_pairs
    v_max = float(ctrl.v_max)
    reach = D + max(gamma, 2 * v_max * T) + 1e-9
    nbrs = NeighbourList(reach, skin=max(20 * v_max * T, 0.05 * reach))
    rules = (RulePriorities(refs.names, lane_width=D, tie_break=setup.tie_break)
             if setup.coordination and setup.ranks is None else None)
    ranks = None if setup.ranks is None else np.asarray(setup.ranks)

    if setup.record not in ("full", "summary"):
        raise ParameterError(f"record: must be 'full' or 'summary', got {setup.record!r}")
    full = setup.record == "full"
    rows_k = K if full else 1  # summary mode: one scratch row, overwritten every sample
    X, Y, TH = (np.empty((rows_k + 1, n)) for _ in range(3))
    S = np.empty((rows_k + 1, n))
    VD, VR, WR, V, W = (np.empty((rows_k, n)) for _ in range(5))
    online = None if full else _OnlineCheck(ctrl, n, T, setup.a_ref_max)
    h_sub = np.linspace(0.0, T, _SUBSTEPS + 1)[:, None]
    # Every pair only when recorded (small fleets): E = n(n-1)/2 grows too fast otherwise.
    all_i, all_j = np.triu_indices(n, k=1) if record_pairs else (np.zeros(0, np.intp), np.zeros(0, np.intp))
    PD = np.empty((K + 1, len(all_i))) if record_pairs else None

    x, y, th = (np.array(a, dtype=float) for a in setup.initial_pose)
    tau = np.zeros(n)
    start = refs.start_time
    best = (np.inf, (), 0.0)
    collisions = []
    in_contact: set = set()
    finish = np.full(n, np.nan)
    # Time held by the penalty below 5 % of the desired speed (delta creeps toward 0, never reaches it).
    wait_now, wait_max = np.zeros(n), np.zeros(n)
    status = "completed"
    t_run = time.perf_counter()
    k_done = K
    for k in range(K):
        t = k * T
        s, v_prof, _ = refs.profile_at(tau)
        if full:
            X[k], Y[k], TH[k], S[k] = x, y, th, s
        # Coordination on the measured positions (feedback), as in the paper.
        i, j = nbrs.update(x, y)
        if setup.clock_rates is not None:  # planned: penalties fixed on the references before the run
            factor = setup.clock_rates[k]
            delta = distances_to_collision(x, y, D, i, j) if len(i) else np.zeros(0)
        elif setup.coordination and len(i):
            if ranks is not None:
                lower = np.where(ranks[i] > ranks[j], i, j)
            else:
                lower = rule_lower(rules, i, j, x, y, th, refs.length - s, t, D, gamma)
            factor, delta = coordination_penalty(x, y, D, gamma, i, j, lower, n)
        else:
            factor = np.ones(n)
            delta = distances_to_collision(x, y, D, i, j) if len(i) else np.zeros(0)
        if record_pairs:
            PD[k] = distances_to_collision(x, y, D, all_i, all_j)
        started = t >= start
        v_ref = np.where(started, v_prof * factor, 0.0)
        xr, yr, thr, kappa = refs.pose_and_curvature(s)
        w_ref = kappa * v_ref
        x_e, y_e, th_e = tracking_error(x, y, th, xr, yr, thr)
        v, w = ctrl(x_e, y_e, th_e, v_ref, w_ref)
        if full:
            VD[k], VR[k], WR[k], V[k], W[k] = v_prof, v_ref, w_ref, v, w  # poses: recomputed from S when asked
        else:
            online.update(t, v_ref, w_ref, v, w)
        # Collisions between samples, for the pairs that can meet within this one.
        if len(i):
            # They can meet within the sample only if their gap is below the distance both can cover.
            speed = np.abs(v)
            cand = delta < (speed[i] + speed[j]) * T + 1e-12
            if cand.any():
                ci, cj = i[cand], j[cand]
                dmin, when = min_distance_between_samples(x, y, th, v, w, ci, cj, T, h=h_sub)
                gap = dmin - D
                m = int(np.argmin(gap))
                if gap[m] < best[0]:
                    best = (float(gap[m]), (refs.names[ci[m]], refs.names[cj[m]]), t + float(when[m]))
                hit = np.flatnonzero(gap < 0)
                now = set()
                for h in hit:  # only colliding pairs: rare, not the hot path
                    key = (int(ci[h]), int(cj[h]))
                    now.add(key)
                    if key not in in_contact:
                        t_in = _entry_time(x, y, th, v, w, key[0], key[1], T, D, float(when[h]))
                        collisions.append(Collision((refs.names[key[0]], refs.names[key[1]]), t + t_in,
                                                    float(-gap[h])))
                in_contact = now
            else:
                in_contact = set()
            dm = float(delta.min())
            if dm < best[0]:
                m = int(np.argmin(delta))
                best = (dm, (refs.names[i[m]], refs.names[j[m]]), t)
        if collisions and setup.stop_on_collision:
            status, k_done = "stopped at collision", k + 1
            x, y, th = zoh_step(x, y, th, v, w, T)
            break
        # Motion and reference clocks over the sample.
        x, y, th = zoh_step(x, y, th, v, w, T)  # theta is wrapped once, after the run
        run = np.clip(t + T - start, 0.0, T)
        held = (run > 0) & (factor < 0.05) & (tau < refs.duration)
        wait_now = np.where(held, wait_now + T, 0.0)
        np.maximum(wait_max, wait_now, out=wait_max)
        tau = tau + factor * run
        newly = np.isnan(finish) & (tau >= refs.duration)
        if newly.any():
            finish[newly] = t + T
        if progress is not None and k % 250 == 0:
            progress(k, K)
    K = k_done
    R = K if full else 1
    if not full:  # summary: the first and the last pose only
        X[0], Y[0], TH[0] = setup.initial_pose
        S[0] = 0.0
        VD[0] = 0.0
    X[R], Y[R], TH[R] = x, y, th
    TH[: R + 1] = wrap_angle(TH[: R + 1])
    S[R] = refs.profile_at(tau)[0]
    if record_pairs:
        PD[K] = distances_to_collision(x, y, D, all_i, all_j)
    elapsed = time.perf_counter() - t_run
    sl = slice(0, R)
    names = refs.names
    xr_end, yr_end, _ = refs.pose(S[R])
    err_end = np.hypot(x - xr_end, y - yr_end)
    completed = {nm: bool(tau[r] >= refs.duration[r] and err_end[r] <= setup.completion_tolerance)
                 for r, nm in enumerate(names)}
    finish_time = {nm: (None if np.isnan(finish[r]) else round(float(finish[r]), 6)) for r, nm in enumerate(names)}
    t_chk = time.perf_counter()
    if full:
        coordinated = check_references(t_all[:K], VR[sl], WR[sl], ctrl, names, label="coordinated references",
                                       a_ref_max=setup.a_ref_max)
    else:
        coordinated = online.report(names)
    check_seconds = time.perf_counter() - t_chk
    if status == "completed" and not all(completed.values()):
        # A robot still held by the penalty at the end is waiting for ever: a deadlock of priorities.
        status = "deadlock" if bool(np.any(wait_now > 0)) else "incomplete"
    if not full:
        VR[0], WR[0], V[0], W[0] = online.max_abs_v_ref, online.max_abs_w_ref, online.max_abs_v, online.max_abs_w
    t_out = t_all[:K + 1] if full else t_all[[0, K]]
    return FleetResult(
        names=names, t=t_out, x=X[:R + 1], y=Y[:R + 1], theta=TH[:R + 1], s=S[:R + 1],
        references=refs, v_des=VD[sl], v_ref=VR[sl], omega_ref=WR[sl],
        v=V[sl], omega=W[sl], pairs=tuple((names[a], names[b]) for a, b in zip(all_i, all_j)),
        pair_distance=None if PD is None else PD[:K + 1], min_distance=best[0], min_distance_pair=best[1],
        min_distance_time=best[2], collisions=tuple(collisions), completed=completed, finish_time=finish_time,
        longest_stop={nm: round(float(wait_max[r]), 6) for r, nm in enumerate(names)},
        coordinated=coordinated, status=status,
        stats={"steps": K, "robots": n, "seconds": round(elapsed, 4), "record": setup.record, "check_seconds": round(check_seconds, 4),
               "robot_steps_per_s": round(K * n / elapsed, 1) if elapsed > 0 else None,
               "neighbour_rebuilds": nbrs.rebuilds},
        decisions=tuple(rules.decisions) if rules is not None else (),
    )


def _entry_time(x, y, th, v, w, a, b, T, D, t_min, fine: int = 256):
    """First time within the sample when the centre distance drops below D (linear between fine sub-samples)."""
    h = np.linspace(0.0, max(t_min, T / fine), fine + 1)
    xa, ya, _ = zoh_step(x[a], y[a], th[a], v[a], w[a], h)
    xb, yb, _ = zoh_step(x[b], y[b], th[b], v[b], w[b], h)
    g = np.hypot(xa - xb, ya - yb) - D
    k = int(np.argmax(g < 0)) if (g < 0).any() else fine
    if k == 0:
        return 0.0
    return float(h[k - 1] + (h[k] - h[k - 1]) * g[k - 1] / (g[k - 1] - g[k]))


class _OnlineCheck:
    """Theorem 1's hypotheses accumulated during a run (``record="summary"``): extremes and first violations.

    Samples are buffered and checked in blocks, so the per-sample cost is a row copy, not a dozen
    NumPy calls.
    """

    BLOCK = 64

    def __init__(self, ctrl, n, T, a_ref_max):
        self.ctrl, self.T, self.a_ref_max = ctrl, T, a_ref_max
        inf = np.full(n, np.inf)
        self.max_abs_v_ref, self.max_abs_w_ref = np.zeros(n), np.zeros(n)
        self.max_abs_v, self.max_abs_w = np.zeros(n), np.zeros(n)
        self.min_kx, self.min_kth, self.max_rate = inf.copy(), inf.copy(), np.zeros(n)
        self.prev = None
        self.first = {}
        self.samples = 0
        self._buf = np.empty((4, self.BLOCK, n))
        self._t = np.empty(self.BLOCK)
        self._k = 0

    def update(self, t, v_ref, w_ref, v, w):
        b, k = self._buf, self._k
        b[0, k], b[1, k], b[2, k], b[3, k] = v_ref, w_ref, v, w
        self._t[k] = t
        self._k = k + 1
        if self._k == self.BLOCK:
            self._flush()

    def _flag(self, name, mask, t):
        any_ = mask.any(axis=0)
        if any_.any():
            f = self.first.setdefault(name, np.full(mask.shape[1], np.nan))
            first_t = t[np.argmax(mask, axis=0)]
            new = any_ & np.isnan(f)
            f[new] = first_t[new]

    def _flush(self):
        m = self._k
        if m == 0:
            return
        c = self.ctrl
        vr, wr, v, w = (self._buf[q, :m] for q in range(4))
        t = self._t[:m]
        av, aw = np.abs(vr), np.abs(wr)
        np.maximum(self.max_abs_v_ref, av.max(axis=0), out=self.max_abs_v_ref)
        np.maximum(self.max_abs_w_ref, aw.max(axis=0), out=self.max_abs_w_ref)
        np.maximum(self.max_abs_v, np.abs(v).max(axis=0), out=self.max_abs_v)
        np.maximum(self.max_abs_w, np.abs(w).max(axis=0), out=self.max_abs_w)
        kx, kth = c.gains(vr, wr)
        kx, kth = np.broadcast_to(kx, vr.shape), np.broadcast_to(kth, vr.shape)
        np.minimum(self.min_kx, kx.min(axis=0), out=self.min_kx)
        np.minimum(self.min_kth, kth.min(axis=0), out=self.min_kth)
        seq = vr if self.prev is None else np.vstack([self.prev[None, :], vr])
        t_rate = t[:-1] if self.prev is None else t - self.T
        if len(seq) > 1:
            rate = np.abs(np.diff(seq, axis=0)) / self.T
            np.maximum(self.max_rate, rate.max(axis=0), out=self.max_rate)
            self._flag("v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)", rate > self.a_ref_max, t_rate)
        self.prev = vr[-1].copy()
        vm, wm = float(c.v_max), float(c.omega_max)
        self._flag("|v_ref| < v_max", av >= vm, t)
        self._flag("|omega_ref| < omega_max", aw >= wm, t)
        self._flag("k_x(t) > 0 (18b)", kx <= 0, t)
        self._flag("k_theta(t) > 0 (18c)", kth <= 0, t)
        self.samples += m
        self._k = 0

    def report(self, names) -> AssumptionReport:
        from .assumptions import RobotVerdict, Violation

        self._flush()
        robots = []
        for r, name in enumerate(names):
            viol = tuple(Violation(name, hyp, float(f[r]), float("nan"), float("nan"))
                         for hyp, f in self.first.items() if not np.isnan(f[r]))
            robots.append(RobotVerdict(name, float(self.max_abs_v_ref[r]), float(self.max_abs_w_ref[r]),
                                       float(self.min_kx[r]), float(self.min_kth[r]), float(self.max_rate[r]),
                                       (), tuple(sorted(viol, key=lambda v: v.time))))
        return AssumptionReport(tuple(robots), label="coordinated references (online, no intervals)",
                                settings={"a_ref_max": self.a_ref_max, "samples": self.samples})


def track(controller, x_ref, y_ref, theta_ref, v_ref, omega_ref, initial_pose, T):
    """Batched uncoordinated tracking with precomputed references (no coordination, no pairs).

    Parameters
    ----------
    controller : Kostic2009-like
    x_ref, y_ref, theta_ref, v_ref, omega_ref : ndarray, shape (K, n)
        References at the samples.
    initial_pose : tuple of 3 arrays, shape (n,)
    T : float
        Sample time [s].

    Returns
    -------
    tuple
        ``(x, y, theta)`` of shape (K + 1, n) and ``(v, omega)`` of shape (K, n).
    """
    K, n = v_ref.shape
    X, Y, TH = (np.empty((K + 1, n)) for _ in range(3))
    V, W = np.empty((K, n)), np.empty((K, n))
    x, y, th = (np.array(a, dtype=float) for a in initial_pose)
    for k in range(K):
        X[k], Y[k], TH[k] = x, y, th
        e = tracking_error(x, y, th, x_ref[k], y_ref[k], theta_ref[k])
        v, w = controller(*e, v_ref[k], omega_ref[k])
        V[k], W[k] = v, w
        x, y, th = zoh_step(x, y, th, v, w, T)
    X[K], Y[K], TH[K] = x, y, th
    return (X, Y, TH), (V, W)
