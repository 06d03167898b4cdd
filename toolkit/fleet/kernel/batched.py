"""Many fleets of one configuration at once on the compiled kernel: :func:`simulate_many`.

:func:`simulate_many` advances many independent fleets of one :class:`~toolkit.fleet.setup.FleetSetup`
(different initial poses and noise seeds) through :func:`toolkit.fleet.kernel.many.advance_many`, with
threads over fleets (never a floating-point reduction across fleets: any thread count gives the same
bytes), and returns per run what a campaign row needs, computed as :func:`toolkit.fleet.simulation.simulate`
computes it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from toolkit.fleet.assumptions import references_hold
from toolkit.fleet.kernel.driver import STATE, noise_block, warm
from toolkit.fleet.kernel.eligible import eligibility
from toolkit.fleet.loop.build import build_loop
from toolkit.fleet.loop.state import Status

__all__ = ["RunSummary", "simulate_many", "kernel_batch_reason"]


@dataclass(frozen=True)
class RunSummary:
    """One run of :func:`simulate_many`: the metrics of ``FleetResult.metrics()`` a campaign row reads.

    Parameters
    ----------
    status : str
    collisions : int
    min_distance : float
        Smallest distance to collision [m] (rounded as in metrics.json).
    completed : dict
    finish_time : dict
        [s] or None.
    final_position_error : dict
        [m].
    max_abs_v, max_abs_omega : float
        [m/s], [rad/s].
    theorem1_holds : bool
        Theorem 1's hypotheses on the coordinated references.
    t : ndarray, shape (K + 1,)
        Sample times [s].
    err : ndarray, shape (K, n)
        True position error |p - p_ref| at the samples [m].
    """

    status: str
    collisions: int
    min_distance: float
    completed: dict
    finish_time: dict
    final_position_error: dict
    max_abs_v: float
    max_abs_omega: float
    theorem1_holds: bool
    t: np.ndarray
    err: np.ndarray


def kernel_batch_reason(setup) -> str:
    """Why :func:`simulate_many` cannot run ``setup`` on the kernel (the NumPy loop runs it then).

    Parameters
    ----------
    setup : FleetSetup

    Returns
    -------
    str
        Empty when the kernel runs it, else the reason in words.
    """
    if setup.record != "full":
        return "summary recording is run one fleet at a time"
    lp, _, _ = build_loop(setup)
    if lp.n >= lp.neighbour_list.brute:
        return f"{lp.n} robots: a Verlet list per fleet, run one fleet at a time"
    ok, why = eligibility(lp)
    return "" if ok else why


def simulate_many(setup, initial_poses, seeds=None, threads: int | None = None, chunk: int = 64, _series=None) -> list:
    """Run fleets of one setup from several initial poses (and noise seeds) at once on the kernel.

    Parameters
    ----------
    setup : FleetSetup
        Shared by every run (``record="full"``, fewer robots than the neighbour list's brute-force bound);
        see :func:`kernel_batch_reason`.
    initial_poses : sequence of (x, y, theta) arrays of shape (n,)
    seeds : sequence of int or None
        Noise seed of each run's :class:`~toolkit.fleet.stages.sensing.CameraSensor` (None: the setup's).
    threads : int or None
        numba threads over fleets (None: numba's default). The results do not depend on it.
    chunk : int
        Fleets advanced per call (bounded memory: their series are kept until summarised).

    Returns
    -------
    list of RunSummary
        Equal to what ``simulate(replace(setup, initial_pose=p), backend="kernel")`` gives.
    """
    import numba

    from toolkit.fleet.kernel.many import advance_many
    from toolkit.fleet.kernel.pack import grow_events, pack
    from toolkit.fleet.kernel.step import DONE, MEASURED, STOPPED, advance
    from toolkit.fleet.kernel.summary import batch_references_hold

    why = kernel_batch_reason(setup)
    if why:
        raise ValueError(f"simulate_many: {why}")
    if len(initial_poses) > chunk:
        out = []
        series: dict = {}  # the chunks' series buffers, reused: fresh (F, K, n) pages cost a page fault each
        for a in range(0, len(initial_poses), chunk):
            part = None if seeds is None else seeds[a : a + chunk]
            out += simulate_many(setup, initial_poses[a : a + chunk], part, threads, chunk, series)
        return out
    if not STATE["loaded"]:
        warm()
    F = len(initial_poses)
    if F == 0:
        return []
    lp, K, _ = build_loop(setup)
    n, T = lp.n, lp.T
    pairs = np.array(np.triu_indices(n, k=1), np.int64)
    # One packing serves every fleet: they differ only in the initial pose (and the noise seed).
    p0 = pack(lp, lp.initial_state(initial_poses[0]), K)
    p0.pairs = pairs
    p0.S[5][10] = pairs.shape[1]  # every pair (below the brute-force bound: never rebuilt)
    grow_events(p0, pairs.shape[1] + 1024)
    run_seeds = [int(setup.sensor.seed if seeds is None else seeds[f]) if p0.camera else 0 for f in range(F)]
    ip = p0.ip.copy()
    ip[14], ip[17] = 3, int(bool(setup.stop_on_collision))  # record mode 3 keeps the last clock itself
    SS = tuple(_replicate(p0.S[q], F) for q in range(9))
    for f in range(1, F):
        for q, a in enumerate(initial_poses[f]):
            SS[0][f, q] = np.array(a, dtype=float)  # as Loop.initial_state
    EE = tuple(_replicate(p0.E[q], F) for q in range(9))
    # Only the series that record mode 3 writes: |p - p_ref| (in the v_des slot), v_ref and omega_ref.
    rows = [0] * 4 + [K] * 3 + [0] * 9
    # The error series (slot 4) is handed out with the results: fresh per chunk, the others reused across chunks.
    BB = tuple(_buffer(None if q == 4 else _series, q, F, (r, n if r else 0)) for q, r in enumerate(rows))
    BB += (np.zeros((F, 0, 0)), np.zeros((F, 2, K + 1), np.int8))
    OO = tuple(np.zeros((F, 0, c)) for c in (1, n, n, n, n, n, n))
    consts = p0.C_head + p0.C_tail + (pairs, pairs)
    codes = np.zeros((F, 2), np.int64)
    block = p0.block
    old_threads = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    try:
        k = 0
        while k < K:
            end = K
            if p0.noisy:
                b = k // block
                for f in range(F):
                    SS[7][f] = noise_block(run_seeds[f], b, block, n)
                    SS[5][f, 7] = b * block
                end = min(end, (b + 1) * block)
            advance_many(ip, p0.fp, p0.P, consts, SS, EE, BB, OO, k, end, codes)
            for f in range(F):  # a fleet that stopped early (measured list, buffers) finishes the chunk alone
                while codes[f, 0] not in (DONE, STOPPED, -1) and codes[f, 1] < end:
                    _finish_alone(f, codes, ip, p0, consts, SS, EE, BB, OO, end, advance, MEASURED)
            k = end
    finally:
        numba.set_num_threads(old_threads)
    # Per run: the harness's post-processing, batched where it is a pure function of columns.
    refs = lp.references.refs
    steps = SS[5][:, 0].copy()
    t_all = np.arange(K + 1) * T
    out = []
    VR, WR = BB[5], BB[6]
    # Theorem 1 on the coordinated references of all runs at once (columns are independent robots).
    verdicts = [None] * F
    full_runs = [f for f in range(F) if steps[f] == K]
    if full_runs and K:
        ok = batch_references_hold(t_all, VR, WR, full_runs, K, setup.controller, setup.a_ref_max)
        for q, f in enumerate(full_runs):
            verdicts[f] = bool(ok[q])
    ends = _ends(refs, SS, steps)
    for f in range(F):
        Kf = int(steps[f])
        out.append(_summary(setup, refs, SS, EE, BB, f, Kf, t_all, verdicts[f], codes[f, 0] == STOPPED, ends))
    return out


def _replicate(a, F):
    """``F`` stacked copies of ``a`` (``(F,) + a.shape``, C order): one fleet's packed state for every fleet."""
    out = np.empty((F,) + a.shape, a.dtype)
    out[...] = a
    return out


def _buffer(series, q, F, shape):
    """Series buffer ``q`` of shape ``(F,) + shape``: a fresh array, or the leading ``F`` fleets of the one kept
    in ``series`` (every sample a run reads is written by the kernel first, so stale values are never read)."""
    if series is None:
        return np.empty((F,) + shape)
    buf = series.get(q)
    if buf is None or buf.shape[1:] != shape or buf.shape[0] < F:
        buf = series[q] = np.empty((F,) + shape)
    return buf[:F]


def _ends(refs, SS, steps):
    """The end-of-run quantities of every run at once (elementwise NumPy, the same values run by run).

    ``(err_end (F, n), xr (F, n), yr (F, n), peak |v| (F,), peak |omega| (F,))``: the final position error to
    the reference at the final clock, the reference position at the last sample run, and the peak inputs (NaN
    once any input is NaN, as NumPy's ``max``), from the kernel's scratch rows (record mode 3).
    """
    pose, W = SS[0], SS[8]
    x, y, tau = pose[:, 0], pose[:, 1], pose[:, 3]
    s_end = refs.profile_at(tau)[0]
    xr_end, yr_end, _ = refs.pose(s_end)
    err_end = np.hypot(x - xr_end, y - yr_end)
    if refs.has_turns:
        _, xr, yr, _, _, _ = refs.state_at(W[:, 26])
    else:
        xr, yr, _ = refs.pose(W[:, 3])
    ran = steps > 0
    vmax = np.where(ran, np.max(W[:, 24], axis=1), np.nan)
    wmax = np.where(ran, np.max(W[:, 25], axis=1), np.nan)
    return err_end, xr, yr, vmax, wmax


def _finish_alone(f, codes, ip, p0, consts, SS, EE, BB, OO, end, advance, MEASURED):
    """Advance fleet ``f`` alone to ``end`` after an early return of the batched call."""
    S = tuple(a[f] for a in SS)
    E = tuple(a[f] for a in EE)
    B = (tuple(a[f] for a in BB[:16]), BB[16][f])
    O = tuple(a[f] for a in OO)
    k = int(codes[f, 1])
    if codes[f, 0] != MEASURED:
        raise RuntimeError("simulate_many: the event buffers of a run overflowed (too many collisions or decisions)")
    S[5][8] = k  # below the brute-force bound the measured list is every pair, as the true one
    code, kk = advance(ip, p0.fp, p0.P, consts, S, E, B, O, k, end)
    codes[f, 0], codes[f, 1] = code, kk


def _summary(setup, refs, SS, EE, BB, f, K, t_all, holds, stopped, ends):
    pose = SS[0][f]
    x, y, tau, wait_now, finish = pose[0], pose[1], pose[3], pose[4], pose[6]
    names = refs.names
    n = len(names)
    err_end = ends[0][f]
    completed = {
        nm: bool(tau[r] >= refs.duration[r] and err_end[r] <= setup.completion_tolerance) for r, nm in enumerate(names)
    }
    finish_time = {nm: (None if np.isnan(finish[r]) else round(float(finish[r]), 6)) for r, nm in enumerate(names)}
    if stopped:
        status = Status.COLLIDED
    elif all(completed.values()):
        status = Status.COMPLETED
    else:
        status = Status.DEADLOCK if bool(np.any(wait_now > 0)) else Status.INCOMPLETE
    xr, yr, vmax, wmax = ends[1][f], ends[2][f], ends[3][f], ends[4][f]
    err = BB[4][f][:K]  # |p - p_ref| at the samples, from the kernel (record mode 3): this chunk's own array
    best_f = EE[7][f]
    ncoll = int(SS[5][f, 5])
    if K == 0:
        return RunSummary(str(status), ncoll, math.inf, completed, finish_time, {}, 0.0, 0.0, False, t_all[:1], err)
    e = np.hypot(x - xr, y - yr)
    fpe = {nm: round(float(e[i]), 9) for i, nm in enumerate(names)}
    return RunSummary(
        status=str(status),
        collisions=ncoll,
        min_distance=round(float(best_f[0]), 9),
        completed=completed,
        finish_time=finish_time,
        final_position_error=fpe,
        max_abs_v=round(float(vmax), 12),
        max_abs_omega=round(float(wmax), 12),
        theorem1_holds=bool(holds) if holds is not None else _holds_one(setup, t_all, BB, f, K, n),
        t=t_all[: K + 1],
        err=err,
    )


def _holds_one(setup, t_all, BB, f, K, n):
    return bool(references_hold(t_all[:K], BB[5][f][:K], BB[6][f][:K], setup.controller, setup.a_ref_max).all())
