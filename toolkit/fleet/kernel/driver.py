"""The driver of the compiled fleet kernel: load or compile it, and run a loop on it as the NumPy loop would.

:func:`run` has :func:`toolkit.fleet.loop.sampled.run`'s arguments and returns: it packs the loop
(:mod:`toolkit.fleet.kernel.pack`), calls :func:`toolkit.fleet.kernel.step.advance` in blocks, does
in Python what the kernel hands back (neighbour list rebuilds, the measured list, growing the event
buffers, camera noise blocks, summary reductions) and rebuilds the loop's memories from the kernel's
arrays. :func:`warm` loads or compiles the kernel on a tiny fleet; :func:`compiled_state` says whether
it is loaded and whether a compiled kernel is cached.
"""

from __future__ import annotations

import time

import numpy as np

from toolkit.fleet.kernel.cache import ensure_cache_dir, kernel_index_files

__all__ = ["run", "warm", "compiled_state", "noise_block", "STATE"]

#: Whether the kernel is loaded in this process, how long that took [s] and whether it was compiled cold.
STATE = {"loaded": False, "load_s": None, "cold": None}


def compiled_state() -> dict:
    """Whether the kernel is loaded in this process and whether a compiled kernel is cached on disk.

    Returns
    -------
    dict
        ``{"loaded": bool, "cached": bool, "load_s": seconds or None, "cold": bool or None}``: ``load_s`` is
        how long loading took [s] and ``cold`` whether it compiled (both None before the kernel is loaded).
    """
    return {**STATE, "cached": bool(kernel_index_files())}


def warm():
    """Import, load or compile the kernel (a tiny fleet through :func:`~toolkit.fleet.kernel.step.advance`).

    Returns
    -------
    float
        The seconds it took (wall clock).
    """
    t0 = time.perf_counter()
    ensure_cache_dir()
    cached = bool(kernel_index_files())
    from toolkit.fleet.kernel.pack import pack
    from toolkit.fleet.kernel.step import advance
    from toolkit.fleet.loop.build import build_loop

    setup = _tiny_setup()
    lp, K, st0 = build_loop(setup)
    pk = pack(lp, st0, K)
    pk.pairs = np.array(np.triu_indices(lp.n, k=1), np.int64)
    pk.S[5][10] = pk.pairs.shape[1]
    advance(pk.ip, pk.fp, pk.P, _consts(pk), pk.S, pk.E, (pk.full, pk.flags), pk.O, 0, 1)
    from toolkit.fleet.kernel.summary import STATS_ROWS, chunk_stats

    z = np.zeros((1, lp.n))
    chunk_stats(
        z, z, z, z, z, z, 1, 0, z[0], False, 0.04, 1.0, _gain_table(lp.controller), 64, np.empty((STATS_ROWS, lp.n))
    )
    dt = time.perf_counter() - t0
    if not STATE["loaded"]:
        STATE.update(loaded=True, load_s=dt, cold=not cached)
    return dt


def _tiny_setup():
    from toolkit.controllers import Kostic2009
    from toolkit.fleet.references import FleetReferences, RobotReference
    from toolkit.fleet.setup import FleetSetup
    from toolkit.paths.chain import Line, Path
    from toolkit.paths.profiles import ProfileLimits, plan_profile

    lim = ProfileLimits(v_max=0.05, omega_max=1e9, a_max=0.05)
    robots = [
        RobotReference(str(i), Path((0.0, 0.3 * i, 0.0), [Line(0.2)]), plan_profile(Path((0, 0, 0), [Line(0.2)]), lim))
        for i in range(2)
    ]
    return FleetSetup(
        references=FleetReferences(robots),
        controller=Kostic2009.paper_experiment(),
        diameter=0.07,
        sample_time=0.04,
        duration=0.08,
        initial_pose=(np.zeros(2), np.array([0.0, 0.3]), np.zeros(2)),
        ranks=np.arange(2),
        record_pairs=False,
    )


def _consts(pk):
    return pk.C_head + pk.C_tail + (pk.pairs, pk.mpairs)


def noise_block(seed, b, block, n):
    from toolkit.fleet.stages.sensing import noise_generator

    return noise_generator(seed, b).standard_normal((block, 3, n))


def _gain_table(ctrl):
    """``chunk_stats``'s gain constants of a Kostic2009 (``Kostic2009.gains``' operands)."""
    from toolkit.controllers.base import ConstantGain

    kx_c, kth_c = isinstance(ctrl.k_x, ConstantGain), isinstance(ctrl.k_theta, ConstantGain)
    kx = float(ctrl.k_x.value) if kx_c else float(ctrl.k_x.margin)
    kth = float(ctrl.k_theta.value) if kth_c else float(ctrl.k_theta.margin)
    vals = (float(kx_c), kx, float(kth_c), kth, float(ctrl.v_max), float(ctrl.omega_max), float(ctrl.k_y))
    return np.array(vals)


def _feed_summary(rec, O, rows, k0, gains=None):
    """Give ``rows`` kernel rows (samples ``k0 ..``) to a SummaryRecorder exactly as ``rows`` calls of ``record`` would.

    With ``gains`` (:func:`_gain_table`), the reductions are compiled
    (:func:`toolkit.fleet.kernel.summary.chunk_stats`, one pass and a few NumPy calls per chunk, not per
    64-sample block); a chunk holding a NaN is reduced by NumPy.
    """
    on = rec.online
    if gains is not None:
        from toolkit.fleet.kernel.summary import STATS_ROWS, chunk_stats, merge_chunk

        on._flush()
        n = O[1].shape[1]
        prev = on.prev if on.prev is not None else np.zeros(n)
        out = np.empty((STATS_ROWS, n))
        ok = chunk_stats(
            O[1],
            O[2],
            O[3],
            O[4],
            O[5],
            O[6],
            rows,
            k0,
            prev,
            on.prev is not None,
            on.T,
            on.a_ref_max,
            gains,
            on.BLOCK,
            out,
        )
        if ok:
            merge_chunk(on, O[0][:rows, 0], O[1][:rows], O[2][:rows], out, k0)
            rec._flush()
            rec.e2 += out[7]
            rec.count += rows
            return
    on.update_block(O[0][:rows, 0], O[1][:rows], O[2][:rows], O[3][:rows], O[4][:rows])
    a = 0
    while a < rows:
        m = rec._m
        take = min(rows - a, rec.BLOCK - m)
        rec._ex[m : m + take] = O[5][a : a + take]
        rec._ey[m : m + take] = O[6][a : a + take]
        rec._m = m + take
        a += take
        if rec._m == rec.BLOCK:
            rec._flush()


def run(lp, st0, K, recorders=(), progress=None, stop_on_collision=False, catch=True):
    """:func:`toolkit.fleet.loop.sampled.run` on the compiled kernel (same arguments, same returns).

    Parameters
    ----------
    lp : Loop
        A loop :func:`~toolkit.fleet.kernel.eligible.eligibility` accepts.
    st0 : FleetState
        The state to advance.
    K : int
        Number of samples to run.
    recorders : sequence of Recorder
        Full, summary and pair recorders (fed from the kernel's arrays).
    progress : callable, optional
        Called as ``progress(k, K)`` every 250 samples.
    stop_on_collision : bool
        End the run at the first collision.
    catch : bool
        End the run on an interrupt with status ``ABORTED`` (False: let it propagate).

    Returns
    -------
    state : FleetState
        After the last completed step.
    status : Status or None
        ``COLLIDED`` when stopped at a collision, ``ABORTED`` on an interrupt, else None.
    reason : str
    """
    from toolkit.fleet.kernel.grid import grid_pairs
    from toolkit.fleet.kernel.pack import grow_events, pack
    from toolkit.fleet.kernel.step import BUFFERS, MEASURED, REBUILD, STOPPED, advance
    from toolkit.fleet.loop.recorders import FullRecorder, PairRecorder, SummaryRecorder
    from toolkit.fleet.loop.state import FleetState, Status
    from toolkit.fleet.stages.collisions import Collision

    if not STATE["loaded"]:
        warm()
    for r in recorders:
        r.start(K, lp.n, st0)
    full = next((r for r in recorders if type(r) is FullRecorder), None)
    summ = next((r for r in recorders if type(r) is SummaryRecorder), None)
    pr = next((r for r in recorders if type(r) is PairRecorder), None)
    gains = _gain_table(lp.controller) if summ is not None else None
    pk = pack(lp, st0, K, full=full, summary=summ is not None, pair_rows=None if pr is None else pr.PD)
    pk.ip[17] = int(bool(stop_on_collision))
    n = lp.n
    names = lp.names
    nbrs = lp.neighbour_list
    pose = pk.S[0]
    si = pk.S[5]

    def set_pairs(i, j):  # into the buffer ``pk.pairs`` (grown with room: the kernel rebuilds into it too)
        m = len(i)
        if pk.pairs.shape[1] < m:
            pk.pairs = np.zeros((2, 2 * m + 64), np.int64)
        pk.pairs[0, :m], pk.pairs[1, :m] = i, j
        si[10] = m
        pk.S[6][0], pk.S[6][1] = pose[0], pose[1]
        grow_events(pk, max(m, pk.mpairs.shape[1]))

    def sync():  # the list's memory after the kernel's own rebuilds (its pairs, anchor and count)
        m = int(si[10])
        nbrs.i, nbrs.j = pk.pairs[0, :m].astype(np.intp), pk.pairs[1, :m].astype(np.intp)
        if nbrs._anchor is not None and nbrs._anchor is not True:
            nbrs._anchor = (pk.S[6][0].copy(), pk.S[6][1].copy())
        nbrs.rebuilds += int(si[11])
        si[11] = 0

    def rebuild():  # the true list: the compiled grid (the kd-tree's pairs in the same order) on finite positions
        sync()
        x, y = pose[0].copy(), pose[1].copy()
        finite = bool(np.isfinite(x).all() and np.isfinite(y).all())
        set_pairs(*nbrs.update(x, y, grid_pairs if finite else None))

    rebuild()
    if pk.ip[22]:  # every pair is a candidate: the measured list is the true one (NeighbourList below brute)
        pk.mpairs = np.ascontiguousarray(pk.pairs[:, : int(si[10])])
    status, reason = None, ""
    k = 0
    block, noise_b = pk.block, -1
    next_progress = 250
    try:
        while k < K:
            end = K
            if pk.noisy:
                b = k // block
                if b != noise_b:
                    pk.S[7][:] = noise_block(pk.seed, b, block, n)
                    si[7], noise_b = b * block, b
                end = min(end, (b + 1) * block)
            if summ is not None:  # the summary buffer fills across calls (rebuilds): reduced once it is full
                end = min(end, int(si[9]) + pk.O[1].shape[0])
            if progress is not None:
                end = min(end, next_progress + 1)
            code, kk = advance(pk.ip, pk.fp, pk.P, _consts(pk), pk.S, pk.E, (pk.full, pk.flags), pk.O, k, end)
            k = kk
            if summ is not None and k - si[9] == pk.O[1].shape[0]:
                _feed_summary(summ, pk.O, k - int(si[9]), int(si[9]), gains)
                si[9] = k
            if progress is not None and k > next_progress:
                progress(next_progress, K)
                next_progress += 250
            if code == REBUILD:
                rebuild()
            elif code == MEASURED:
                W = pk.S[8]
                i, j = lp.measured_neighbours(W[0].copy(), W[1].copy())
                pk.mpairs = np.ascontiguousarray(np.vstack([i, j]).astype(np.int64))
                si[8] = k
                grow_events(pk, max(int(si[10]), pk.mpairs.shape[1]))
            elif code == BUFFERS:
                grow_events(pk, 2 * max(int(si[10]), pk.mpairs.shape[1]) + 64)
            elif code == STOPPED:
                status = Status.COLLIDED
                break
    except KeyboardInterrupt:
        if not catch:
            raise
        status, reason = Status.ABORTED, f"interrupted at t = {k * lp.T:.2f} s (KeyboardInterrupt)"
    sync()
    if summ is not None and k > si[9]:  # the last rows (and those of a stopped or interrupted run)
        _feed_summary(summ, pk.O, k - int(si[9]), int(si[9]), gains)
        si[9] = k
    # The loop's memories, rebuilt from the kernel's arrays.
    lkeys, llow, ckeys, coll_ij, coll_f, dec_i, dec_t, best_f, best_ij = pk.E
    best = (np.inf, (), 0.0)
    if best_ij[0] >= 0:
        best = (float(best_f[0]), (names[best_ij[0]], names[best_ij[1]]), float(best_f[1]))
    colls = tuple(
        Collision((names[coll_ij[0, q]], names[coll_ij[1, q]]), float(coll_f[0, q]), float(coll_f[1, q]))
        for q in range(int(si[5]))
    )
    contact = frozenset((int(c) // n, int(c) % n) for c in ckeys[: int(si[4])])
    rules = pk.rules
    if rules is not None:
        tie_rule = "tie broken by file order" if rules.tie_break is None else "tie broken by tie_break"
        words = ("no overtaking", "from the right", "shorter remaining", tie_rule, "", "finished robot is an obstacle")
        for q in range(int(si[6])):
            lo, hi, rule = (int(v) for v in dec_i[:, q])
            rules.decisions.append((round(float(dec_t[q]), 6), names[lo], names[hi], words[rule]))
        m = int(si[3])
        rules._keys, rules._lower = lkeys[:m].copy(), llow[:m].astype(np.intp)
    if full is not None:
        flags = pk.flags
        if flags[0, :k].any():
            full.meas = pk.full[10:13]
        if flags[1, :k].any():
            full.applied = pk.full[13:15]
    x, y, th, tau, wn, wm, fin = (pose[q].copy() for q in range(7))
    st = FleetState(k, x, y, th, tau, None, None, st0.coordination, (best, colls, contact), None, wn, wm, fin)
    return st, status, reason
