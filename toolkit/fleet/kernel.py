"""The compiled fleet kernel: which configurations it runs, when it pays, and the driver around it.

The NumPy loop (:func:`toolkit.fleet.loop.step`) is the reference and the oracle. The kernel
(:mod:`toolkit.fleet.kernel_step`, numba ``@njit(cache=True)``, no fastmath) runs the same stages with
the same floating-point operations, its own inlined ``sin``, ``cos`` and ``tanh`` aside
(:mod:`toolkit.fleet.kernel_trig`, about an ulp from NumPy's), for the configurations :func:`eligibility`
accepts: the built-in
law (15) (:class:`~toolkit.controllers.Kostic2009` with tanh or rational saturations, constant or
complement gains), perfect or camera sensing (noise and latency), ideal or motor actuation (wheel
limits, exact lag, deadband), explicit priorities, the paper's latched rules, a planned clock table or
no coordination, lines, arcs and turns on the spot from the packed tables, stop, blind and slow
faults, full or summary recording. Anything else (a user's own stage, clothoids) runs on the NumPy
loop, and the result says which backend ran and why.

:func:`select` picks the backend: ``numpy``, ``kernel`` (compile if needed) or ``auto`` (the kernel
when it is eligible and either already loaded, cached on disk and the run is long enough to repay
loading numba, or the run is long enough to repay a cold compile). ``$CFTC_BACKEND`` sets the default.
"""

from __future__ import annotations

import glob
import importlib.util
import os
import sys
import time

import numpy as np

__all__ = ["eligibility", "select", "run", "warm", "compiled_state", "campaign_backend", "BACKENDS"]

BACKENDS = ("auto", "numpy", "kernel")
# Costs used by ``auto`` [s]: the NumPy loop per sample and per robot-sample, loading numba and the cached
# kernel, and a cold compile (measured on a loaded 2-core machine; see the closing note of issue 19).
NUMPY_STEP_S, NUMPY_ROBOT_STEP_S = 1.6e-4, 6.0e-7
LOAD_S, COMPILE_S = 2.0, 60.0

_STATE = {"loaded": False, "load_s": None, "cold": None}


def _ensure_cache_dir():
    """numba caches next to the source; where the package is not writable, in the user's cache (``NUMBA_CACHE_DIR``).

    Must run before numba is imported (numba reads the variable once).
    """
    here = os.path.dirname(os.path.abspath(__file__))
    if "NUMBA_CACHE_DIR" in os.environ or "numba" in sys.modules:
        return
    probe = os.path.join(here, "__pycache__")
    if not (os.access(probe, os.W_OK) or (not os.path.exists(probe) and os.access(here, os.W_OK))):
        from toolkit.fleet.compiled import cache_dir

        os.environ["NUMBA_CACHE_DIR"] = str(cache_dir() / "numba")


def _kernel_index_files():
    """numba's cache index files of :func:`kernel_step.advance` (next to the source, or the user-wide cache)."""
    _ensure_cache_dir()
    here = os.path.dirname(os.path.abspath(__file__))
    cache = os.environ.get("NUMBA_CACHE_DIR")
    if cache:  # numba then caches there only
        pats = [os.path.join(cache, "**", "kernel_step.advance-*.nbi")]
    else:
        pats = [
            os.path.join(here, "__pycache__", "kernel_step.advance-*.nbi"),
            os.path.join(os.path.expanduser("~"), ".cache", "numba", "**", "kernel_step.advance-*.nbi"),
        ]
    src = os.path.join(here, "kernel_step.py")
    stamp = os.path.getmtime(src)
    return [f for p in pats for f in glob.glob(p, recursive=True) if os.path.getmtime(f) >= stamp]


def compiled_state() -> dict:
    """``{"loaded": bool, "cached": bool, "load_s": seconds or None, "cold": bool or None}``."""
    return {**_STATE, "cached": bool(_kernel_index_files())}


def warm():
    """Import, load or compile the kernel (a tiny fleet through :func:`advance`); returns the seconds it took."""
    t0 = time.perf_counter()
    _ensure_cache_dir()
    cached = bool(_kernel_index_files())
    from toolkit.fleet.harness import build_loop
    from toolkit.fleet.kernel_pack import pack
    from toolkit.fleet.kernel_step import advance

    setup = _tiny_setup()
    lp, K, st0 = build_loop(setup)
    pk = pack(lp, st0, K)
    pk.pairs = np.array(np.triu_indices(lp.n, k=1), np.int64)
    pk.S[5][10] = pk.pairs.shape[1]
    advance(pk.ip, pk.fp, pk.P, _consts(pk), pk.S, pk.E, (pk.full, pk.flags), pk.O, 0, 1)
    from toolkit.fleet.kernel_summary import STATS_ROWS, chunk_stats

    z = np.zeros((1, lp.n))
    chunk_stats(
        z, z, z, z, z, z, 1, 0, z[0], False, 0.04, 1.0, _gain_table(lp.controller), 64, np.empty((STATS_ROWS, lp.n))
    )
    dt = time.perf_counter() - t0
    if not _STATE["loaded"]:
        _STATE.update(loaded=True, load_s=dt, cold=not cached)
    return dt


def _tiny_setup():
    from toolkit.controllers import Kostic2009
    from toolkit.fleet.harness import FleetSetup
    from toolkit.fleet.references import FleetReferences, RobotReference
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


def eligibility(lp, recorders=()) -> tuple[bool, str]:
    """Whether the kernel runs this loop exactly as the NumPy loop would: ``(ok, reason)``."""
    from toolkit.controllers.fused import fused_law
    from toolkit.controllers.kostic2009 import Kostic2009
    from toolkit.fleet.actuation import IdealActuator, MotorActuator
    from toolkit.fleet.collisions import ArcCollisions
    from toolkit.fleet.coordination import NeighbourList, RulePriorities
    from toolkit.fleet.faults import FaultSchedule
    from toolkit.fleet.loop import ClockReferences, FeedbackCoordinator, PlannedCoordinator, Uncoordinated
    from toolkit.fleet.recorders import FullRecorder, SummaryRecorder
    from toolkit.fleet.references import FleetReferences
    from toolkit.fleet.sensing import CameraSensor, PerfectSensor
    from toolkit.model.unicycle import zoh_step

    ctrl = lp.controller
    if type(ctrl) is not Kostic2009 or fused_law(ctrl) is ctrl:
        return False, f"controller {type(ctrl).__name__} has no compiled form (only the built-in law (15))"
    if type(lp.references) is not ClockReferences or type(lp.references.refs) is not FleetReferences:
        return False, "references are not the packed path tables"
    if lp.references.refs._clothoids:
        return False, "clothoid segments are evaluated by the NumPy loop only"
    c = lp.coordinator
    if type(c) not in (FeedbackCoordinator, PlannedCoordinator, Uncoordinated):
        return False, f"coordinator {type(c).__name__} is a user stage"
    if type(c) is FeedbackCoordinator and c.ranks is None and type(c.rules) is not RulePriorities:
        return False, "rule priorities replaced by a user object"
    if type(lp.sensor) not in (PerfectSensor, CameraSensor):
        return False, f"sensor {type(lp.sensor).__name__} is a user stage"
    if type(lp.actuator) not in (IdealActuator, MotorActuator):
        return False, f"actuator {type(lp.actuator).__name__} is a user stage"
    if lp.faults is not None and type(lp.faults) is not FaultSchedule:
        return False, "faults are a user object"
    if type(lp.collisions) is not ArcCollisions or lp.motion is not zoh_step:
        return False, "collision or motion stage replaced"
    nb = lp.neighbour_list
    if type(nb) is not NeighbourList or getattr(lp.neighbours, "__self__", None) is not nb:
        return False, "neighbour list replaced"
    for r in recorders:
        if type(r) not in (FullRecorder, SummaryRecorder) and type(r).__name__ != "_PairRecorder":
            return False, f"recorder {type(r).__name__} is a user stage"
    return True, "eligible"


def select(lp, K: int, recorders=(), backend: str | None = None):
    """``(runner, backend, reason)``: the function that runs the loop (``loop.run``'s signature) and why."""
    from toolkit.fleet import loop as _loop

    backend = backend or os.environ.get("CFTC_BACKEND", "auto") or "auto"
    if backend not in BACKENDS:
        from toolkit.errors import ParameterError

        raise ParameterError(f"backend: must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if backend == "numpy":
        return _loop.run, "numpy", "requested"
    ok, why = eligibility(lp, recorders)
    if not ok:
        return _loop.run, "numpy", why
    if importlib.util.find_spec("numba") is None:
        return _loop.run, "numpy", "numba is not installed"
    if backend == "kernel":
        return _loaded(run, "requested")
    est = K * (NUMPY_STEP_S + NUMPY_ROBOT_STEP_S * lp.n)
    # The choice depends on the run and on whether a compiled kernel exists, never on what this process ran
    # before: a short run (the paper's experiments, `cftc reproduce`) is always the NumPy loop, bit for bit.
    if est <= LOAD_S:
        return _loop.run, "numpy", f"short run: NumPy loop estimated {est:.2f} s, the kernel would not repay loading"
    if _STATE["loaded"] or _kernel_index_files():
        return _loaded(run, f"eligible, NumPy loop estimated {est:.1f} s", fallback=True)
    if est > COMPILE_S:
        return _loaded(run, f"eligible, NumPy loop estimated {est:.0f} s: compiled the kernel (once, cached)", True)
    return (
        _loop.run,
        "numpy",
        (
            f"kernel not compiled yet: a cold compile (~{COMPILE_S:g} s) would not repay this run (NumPy loop "
            f"estimated {est:.1f} s); `cftc simulate --backend kernel` compiles it once into the cache"
        ),
    )


def _loaded(runner, reason, fallback=False):
    """``(runner, "kernel", reason)`` once the kernel is loaded; with ``fallback``, the NumPy loop if it cannot be."""
    from toolkit.fleet import loop as _loop

    if not _STATE["loaded"]:
        try:
            warm()
        except Exception as exc:  # noqa: BLE001 - auto never fails a run because the compiler did
            if not fallback:
                raise
            return _loop.run, "numpy", f"the kernel could not be loaded ({type(exc).__name__}: {exc})"[:300]
    return runner, "kernel", reason


_CAMPAIGNS: dict = {}


def campaign_backend(key, setup, runs) -> bool:
    """Whether a campaign of ``runs`` runs of ``setup`` runs on the batched kernel (cached per ``key``).

    ``runs`` is a count or a callable returning it (called once per campaign).

    ``$CFTC_BACKEND``: ``kernel`` always (when eligible), ``numpy`` never; ``auto``: when the campaign's NumPy
    loop would take longer than a cold compile (so the built-in studies of ``cftc reproduce`` keep their bytes).
    """
    backend = os.environ.get("CFTC_BACKEND", "auto") or "auto"
    key = (key, backend)
    hit = _CAMPAIGNS.get(key)
    if hit is not None:
        return hit
    if backend == "numpy":
        return False
    runs = runs() if callable(runs) else int(runs)
    T = float(setup.sample_time)
    K = int(round(setup.duration / T)) if T > 0 else 0
    est = runs * K * (NUMPY_STEP_S + NUMPY_ROBOT_STEP_S * setup.references.n)
    use = backend == "kernel" or (backend == "auto" and est > COMPILE_S)
    if len(_CAMPAIGNS) > 64:
        _CAMPAIGNS.clear()
    _CAMPAIGNS[key] = use
    return use


def _consts(pk):
    return pk.C_head + pk.C_tail + (pk.pairs, pk.mpairs)


def _noise_block(seed, b, block, n):
    from toolkit.fleet.sensing import noise_generator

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

    With ``gains`` (:func:`_gain_table`), the reductions are compiled (:func:`kernel_summary.chunk_stats`, one pass
    and a few NumPy calls per chunk, not per 64-sample block); a chunk holding a NaN is reduced by NumPy.
    """
    on = rec.online
    if gains is not None:
        from toolkit.fleet.kernel_summary import STATS_ROWS, chunk_stats, merge_chunk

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
    """:func:`toolkit.fleet.loop.run` on the compiled kernel (same arguments, same returns)."""
    from toolkit.fleet.collisions import Collision
    from toolkit.fleet.kernel_grid import grid_pairs
    from toolkit.fleet.kernel_pack import grow_events, pack
    from toolkit.fleet.kernel_step import BUFFERS, MEASURED, REBUILD, STOPPED, advance
    from toolkit.fleet.loop import FleetState, Status
    from toolkit.fleet.recorders import FullRecorder, SummaryRecorder

    if not _STATE["loaded"]:
        warm()
    for r in recorders:
        r.start(K, lp.n, st0)
    full = next((r for r in recorders if type(r) is FullRecorder), None)
    summ = next((r for r in recorders if type(r) is SummaryRecorder), None)
    pr = next((r for r in recorders if type(r).__name__ == "_PairRecorder"), None)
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
                    pk.S[7][:] = _noise_block(pk.seed, b, block, n)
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
