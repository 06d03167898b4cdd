"""The planned clock table: the penalties of :mod:`toolkit.fleet.planning.planned` run on the reference clocks.

The recurrence is the fleet loop's own, ``tau_{k+1} = tau_k + rate_k run_k`` with
``run_k = clip(t_k + T - start, 0, T)``, so the loop's references are exactly these. Declared faults
enter the table: a robot that stops for good stops its clock with it (its reference stays where the
robot stands, an obstacle in every zone it occupies), a slowed robot's clock runs at the delivered
fraction. A robot held by a zone whose other robot is stopped *before* that zone is released (the
stopped reference is outside its stretch, hence at least ``R - h`` from the held robot's path).

The table is continued past the run's duration until every robot that can finish has finished: the
robots still held when nobody can move any more are *held for good* (a deadlock, predicted before
the run); the others merely needed a longer run (their finish times suggest the duration).
"""

from __future__ import annotations

import numpy as np

from toolkit.model.shaping import penalty

__all__ = ["FaultClock", "fault_multipliers", "planned_clock_rates", "held_for_good", "HELD"]

HELD = 0.05  # a clock running below this rate is held (the penalty creeps toward 0, never reaches it)


class FaultClock:
    """The declared faults as seen by the reference clocks, at sample ``k`` (time ``k T``).

    ``multiplier(k)``: 0 for a stopped robot, the delivered fraction for a slowed one, else 1.
    ``stopped(k)``: who has stopped for good.
    """

    def __init__(self, schedule, n: int, T: float):
        self.schedule, self.n, self.T = schedule, n, float(T)
        self.ones = np.ones(n)
        self.any = schedule is not None and bool(schedule.faults)
        kinds = {f.kind for f in schedule.faults} if self.any else set()
        self.any_stop = "stop" in kinds
        self.any_scale = bool(kinds & {"stop", "slow"})
        self.never = np.zeros(n, dtype=bool)

    def multiplier(self, k: int) -> np.ndarray:
        return self.schedule.delivered(k * self.T) if self.any_scale else self.ones

    def stopped(self, k: int) -> np.ndarray:
        return self.schedule.stopped(k * self.T) if self.any_stop else self.never


def fault_multipliers(schedule, n: int, T: float) -> FaultClock:
    """The :class:`FaultClock` of a :class:`~toolkit.fleet.stages.faults.FaultSchedule` (None: no faults)."""
    return FaultClock(schedule, n, T)


def _entries(decisions, gamma_z, ramp):
    """Hold entries ``(lo, hi, H, b_hi, a_hi, gamma_Z, l_Z, no_release, top)``: one per decision, one per held robot.

    ``H`` is the hold point table: ``(s0, step, nodes, off, count)`` with every entry's nodes flattened
    (:func:`toolkit.fleet.planning.planned.moving_hold`; a single node, the fixed hold point ``a_lo``, where the
    decision has no moving hold or holds its robot for good).
    """
    rows, tables = [], []
    for q, d in enumerate(decisions):
        z = d.zone
        a = {z.i: z.a_i, z.j: z.a_j}
        b = {z.i: z.b_i, z.j: z.b_j}
        if d.hold:
            for r in d.hold:
                o = z.j if r == z.i else z.i
                rows.append((r, o, b[o], a[o], gamma_z[q], ramp[q], True))
                tables.append((0.0, 1.0, np.array([a[r]])))
        else:
            rows.append((d.lo, d.hi, b[d.hi], a[d.hi], gamma_z[q], ramp[q], False))
            tables.append(d.advance if d.advance is not None else (0.0, 1.0, np.array([a[d.lo]])))
    if not rows:
        return None
    cols = list(zip(*rows))
    lo, hi = (np.array(c, dtype=np.intp) for c in cols[:2])
    b_hi, a_hi, gz, rp = (np.array(c, dtype=float) for c in cols[2:6])
    norel = np.array(cols[6], dtype=bool)
    s0 = np.array([tb[0] for tb in tables])
    step = np.array([tb[1] for tb in tables])
    count = np.array([len(tb[2]) for tb in tables], dtype=np.intp)
    # Each table padded with a copy of its last node, so that node u + 1 exists for every u < count.
    flat = np.concatenate([np.append(tb[2], tb[2][-1]) for tb in tables]).astype(float)
    off = np.concatenate([[0], np.cumsum(count + 1)[:-1]]).astype(np.intp)
    H = (s0, step, flat, off, count)
    # The release ramp is gz * min(max((s_hi - b_hi) / l, 0), 1); a robot held for good has no release (top 0).
    return lo, hi, H, b_hi, a_hi, gz, rp, norel, np.where(norel, 0.0, gz)


def _hold_point(H, s_hi):
    """The hold points of all entries at hi's arc lengths ``s_hi`` (linear between the nodes) [m]."""
    s0, step, flat, off, count = H
    u = np.clip((s_hi - s0) / step, 0.0, count - 1.0)
    i0 = np.minimum(np.floor(u).astype(np.intp), count - 1)
    lo_node = flat[off + i0]
    return lo_node + (u - i0) * (flat[off + i0 + 1] - lo_node)


def _rate(references, ent, s, k, faults):
    n = references.n
    f = np.ones(n)
    delta = None
    if ent is not None:
        lo, hi, H, b_hi, a_hi, gz, rp, norel, top = ent
        s_hi = s[hi]
        release = top * np.minimum(np.maximum((s_hi - b_hi) / rp, 0.0), 1.0)
        if faults.any_stop:
            stopped = faults.stopped(k)
            gone = stopped[hi] & (s_hi <= a_hi) & ~norel  # the other stopped before its stretch: it never comes
            release = np.where(gone, gz, release)
        delta = np.maximum(_hold_point(H, s_hi) - s[lo], 0.0) + release
        act = delta < gz  # elsewhere delta_gamma = 1: skip the sines
        if act.any():
            np.multiply.at(f, lo[act], penalty(delta[act], gz[act]))
    if faults.any_scale:
        f = f * faults.multiplier(k)
    np.minimum(f, 1.0, out=f)  # (12) can round to 1 + 1 ulp near x = gamma
    np.maximum(f, 0.0, out=f)
    return f, delta


def planned_clock_rates(references, decisions, gamma_z, ramp, T: float, K: int, faults=None, extend: bool = False):
    """Dry run of the planned penalties on the reference clocks: the rate table and the clocks.

    Parameters
    ----------
    references : FleetReferences
    decisions : sequence of ZoneDecision
    gamma_z, ramp : ndarray, shape (m,)
        Stopping length and release ramp of every decision [m].
    T : float
        Sample time [s].
    K : int
        Samples of the run.
    faults : FaultClock, optional
    extend : bool
        Also continue the recurrence past ``K`` (see :func:`held_for_good`).

    Returns
    -------
    rates : ndarray, shape (K, n)
    tau, s : ndarray, shape (K + 1, n)
    extra : dict
        With ``extend``: ``finish`` (n,) finish times [s] (NaN: never), ``held`` (n,) bool held for good at
        the end, ``blocked_by`` {robot: robots it waits for}; else an empty dict.
    """
    n = references.n
    faults = FaultClock(None, n, T) if faults is None else faults
    ent = _entries(decisions, gamma_z, ramp)
    start, dur = references.start_time, references.duration
    rates = np.empty((K, n))
    tau = np.empty((K + 1, n))
    S = np.empty((K + 1, n))
    tk = np.zeros(n)
    finish = np.full(n, np.nan)
    runs = np.minimum(np.maximum(np.arange(K)[:, None] * T + T - start[None, :], 0.0), T)
    for k in range(K):
        s, _, _ = references.profile_at(tk)
        tau[k], S[k] = tk, s
        f, _ = _rate(references, ent, s, k, faults)
        rates[k] = f
        tk = tk + f * runs[k]
        newly = np.isnan(finish) & (tk >= dur)
        finish[newly] = (k + 1) * T
    tau[K], S[K] = tk, references.profile_at(tk)[0]
    if not extend:
        return rates, tau, S, {}
    # Continue past the duration: until everybody who can has finished, or nobody can move any more.
    chunk = max(int(round(5.0 / T)), 1)
    cap = K + int(round((float(np.max(start)) + float(np.sum(dur)) + 60.0) / T))
    k, quiet = K, 0
    s, delta = S[K], None
    while k < cap:
        stopped = faults.stopped(k)
        waiting = np.isnan(finish) & ~stopped
        if not waiting.any():
            break
        f, delta = _rate(references, ent, s, k, faults)
        started = k * T >= start
        moving = waiting & (f >= HELD) & started
        quiet = 0 if (moving.any() or not started.all()) else quiet + 1
        if quiet >= chunk:
            break
        tk = tk + f * np.clip(k * T + T - start, 0.0, T)
        k += 1
        newly = np.isnan(finish) & (tk >= dur)
        finish[newly] = k * T
        s = references.profile_at(tk)[0]
    held = np.isnan(finish) & ~faults.stopped(k)
    blocked_by = {}
    if held.any() and ent is not None:
        if delta is None:
            _, delta = _rate(references, ent, s, k, faults)
        lo, hi, gz = ent[0], ent[1], ent[5]
        for r in np.flatnonzero(held):
            m = (lo == r) & (delta < gz)
            blocked_by[int(r)] = tuple(sorted({int(h) for h in hi[m]}))
    return rates, tau, S, {"finish": finish, "held": held, "blocked_by": blocked_by}


def held_for_good(references, decisions, extra, T: float, faults=None):
    """``(held, finish, blocked_by)`` of a plan from the continued table of :func:`planned_clock_rates`.

    ``held``: the robots (indices) still held when nobody else can move; ``finish``: finish times [s],
    NaN for the held and the stopped; ``blocked_by``: for each held robot, the robots it waits for.
    """
    held = tuple(int(r) for r in np.flatnonzero(extra["held"]))
    return held, extra["finish"], dict(extra["blocked_by"])
