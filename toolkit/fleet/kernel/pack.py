"""Packing a fleet loop into the arrays of the compiled kernel (:mod:`toolkit.fleet.kernel.step`).

:func:`pack` reads a :class:`~toolkit.fleet.loop.state.Loop` built by :func:`toolkit.fleet.loop.build.build_loop`
(its packed references, coordinator, sensor, actuator and faults) and its initial state, and returns
the settings, constants, state, event buffers and recording arrays that :func:`advance` takes. Every
constant that the NumPy loop derives with a NumPy call (``exp`` of the lag, ``stop - eps`` of the
faults, the sub-sample times) is derived here with the same call, so the kernel sees the same bits.
"""

from __future__ import annotations

import numpy as np

from toolkit.fleet.stages.collisions import SUBSTEPS

__all__ = ["pack", "Packed", "SUMMARY_ROWS", "summary_rows", "grow_events"]

SUMMARY_ROWS = 64  # = SummaryRecorder.BLOCK = OnlineCheck.BLOCK: kernel calls cover whole blocks


def summary_rows(n: int) -> int:
    """Samples per summary buffer: whole 64-sample blocks, about 2^15 values per row buffer.

    Small enough that the six row buffers stay in cache between the kernel writing them and their reduction
    (2048 rows at n = 100, 10 MB, made the run 15 % slower than 320 rows; 1280 rows 20 % slower in the fleet
    benchmark, after the inlined trigonometry); at n = 10 a 60 s run still fits one buffer, so it is reduced once.
    """
    return int(min(2048, max(SUMMARY_ROWS, SUMMARY_ROWS * ((1 << 15) // (SUMMARY_ROWS * max(n, 1))))))


_F = np.float64
_I = np.int64


def _c(a, dtype=_F):
    return np.ascontiguousarray(a, dtype=dtype)


def _e2(dtype=_F):
    return np.zeros((0, 0), dtype)


class Packed:
    """The kernel's arrays for one fleet (attributes named after :func:`~toolkit.fleet.kernel.step.advance`)."""


def pack_references(refs):
    """The packed tables of a :class:`~toolkit.fleet.references.FleetReferences` (no clothoids).

    Built once per references object (kept on it: the tables are read-only for the kernel) and reused by
    every run of a setup (campaigns, benchmarks) as long as the tables it was built from are the same objects.
    """
    hit = getattr(refs, "_kernel_tables", None)
    if hit is not None and hit[0] is refs._p_tab and hit[1] is refs._k_tab:
        return hit[2]
    P = _pack_references(refs)
    try:
        refs._kernel_tables = (refs._p_tab, refs._k_tab, P)
    except AttributeError:  # a references object without a __dict__: no cache
        pass
    return P


def _pack_references(refs):
    from toolkit.fleet.kernel.trig import sincos_array

    flags = np.array([1 if refs.has_turns else 0], _I)
    th0 = refs._k_tab[3]
    # cos and sin of every segment's start heading, the kernel's own (trig): used on lines.
    sn, cn = sincos_array(np.ascontiguousarray(th0, dtype=float).ravel())
    cs = np.array([cn, sn]).reshape(2, -1)
    # The tables row-major (a row per profile piece / segment): a robot's row is one or two cache lines, not one
    # line per column (at n = 10 000 the column-major tables cost 13 L3 reads per robot and sample).
    return (
        _c(refs._p_tab.T),
        _c(refs._pt_keys),
        _c(refs._pt_shift),
        _c(refs._pt_start, _I),
        _c(refs._pt_hi, _I),
        _c(refs.duration),
        _c(refs.length),
        _c(np.vstack([refs._k_tab, cs]).T),
        _c(refs._k_keys),
        _c(refs._k_shift),
        _c(refs._k_start, _I),
        _c(refs._k_hi, _I),
        _c(refs._p_spin.T),
        flags,
    )


def _law_constants(ctrl):
    from toolkit.controllers.base import ConstantGain
    from toolkit.model.shaping import TANH

    k_y, k_xy, c_x, c_th = (float(ctrl.k_y), float(ctrl.k_xy), float(ctrl.c_x), float(ctrl.c_theta))
    kx_const = isinstance(ctrl.k_x, ConstantGain)
    kth_const = isinstance(ctrl.k_theta, ConstantGain)
    kx_val = float(ctrl.k_x.value) if kx_const else float(ctrl.k_x.margin)
    kth_val = float(ctrl.k_theta.value) if kth_const else float(ctrl.k_theta.margin)
    fl = [int(kx_const), int(kth_const), int(ctrl.saturation_x == TANH), int(ctrl.saturation_theta == TANH)]
    L = [k_y, k_xy, c_x, c_th, float(ctrl.v_max), float(ctrl.omega_max), kx_val, kth_val, k_y * k_xy]
    return L, fl


def pack(lp, st0, K, full=None, summary=False, pair_rows=None):
    """The kernel arrays of loop ``lp`` from state ``st0`` over ``K`` samples.

    Parameters
    ----------
    lp : Loop
    st0 : FleetState
    K : int
    full : FullRecorder or None
        Its preallocated arrays receive the series.
    summary : bool
        A SummaryRecorder is fed block by block.
    pair_rows : ndarray (K + 1, E) or None
        Every pair's distance at every sample (the harness's pair recorder).

    Returns
    -------
    Packed
    """
    from toolkit.fleet.kernel.trig import cos as kernel_cos
    from toolkit.fleet.stages.coordination import FeedbackCoordinator, PlannedCoordinator
    from toolkit.fleet.stages.sensing import CameraSensor

    n, T = lp.n, float(lp.T)
    refs = lp.references.refs
    pk = Packed()
    pk.n, pk.K = n, K
    coord = lp.coordinator
    mode = 0
    ranks = np.zeros(n, _I)
    tie = np.zeros(n, _I)
    rates = _e2()
    if isinstance(coord, PlannedCoordinator):
        mode, rates = 3, _c(coord.rates)
    elif isinstance(coord, FeedbackCoordinator):
        if coord.ranks is not None:
            mode, ranks = 1, _c(coord.ranks, _I)
        else:
            mode, tie = 2, _c(coord.rules._tie_rank, _I)
    pk.rules = coord.rules if mode == 2 else None
    sensor = lp.sensor
    camera = isinstance(sensor, CameraSensor)
    sig_xy = sig_th = np.zeros(n)
    lat = np.zeros(n, _I)
    d, noisy, all_d, block = 0, False, True, 1
    if camera:
        consts = sensor.start(n, (st0.x, st0.y, st0.th))[0]
        sig_xy, sig_th, lat_, d, block, _, noisy = consts
        lat = _c(lat_, _I)
        all_d = bool(np.all(lat_ == d))
        sig_xy, sig_th = _c(sig_xy), _c(sig_th)
    pk.camera, pk.noisy, pk.block, pk.seed = camera, bool(noisy), int(block), int(getattr(sensor, "seed", 0))
    act = lp.actuator
    lim = np.zeros((3, n))
    lag = np.zeros((2, n))
    dead = np.zeros((2, n))
    use_lim = use_lag = use_dead = False
    if type(act).__name__ == "MotorActuator":
        a_lim, a_tau, use_lag, a_d, use_dead, a_axle = act.start(n)[0]
        if a_lim is not None:
            use_lim = True
            lim = _c(np.vstack(a_lim))
        if use_lag:
            lagged = a_tau > 0
            a = np.where(lagged, np.exp(-T / np.where(lagged, a_tau, 1.0)), 0.0)
            m = np.where(lagged, a_tau / T * (1.0 - a), 0.0)
            lag = _c(np.vstack([a, m]))
        if use_dead:
            dead = _c(np.vstack([a_d, a_axle]))
    faults = lp.faults
    stop_m = np.full(n, np.inf)
    slow_i, slow_f = np.zeros(0, _I), np.zeros((0, 3))
    blind_i, blind_f = np.zeros(0, _I), np.zeros((0, 2))
    if faults is not None:
        from toolkit.fleet.stages.faults import _EPS_T

        stop_m = _c(faults._stop - _EPS_T)
        sl = faults._slow
        slow_i = np.array([f.robot for f in sl], _I)
        slow_f = np.array([[f.at - _EPS_T, f.end - _EPS_T, f.fraction] for f in sl], _F).reshape(-1, 3)
        bl = faults._blind
        blind_i = np.array([f.robot for f in bl], _I)
        blind_f = np.array([[f.at - _EPS_T, f.end - _EPS_T] for f in bl], _F).reshape(-1, 2)
    hsub = _c(lp.collisions.h[:, 0]) if lp.collisions is not None else np.linspace(0.0, T, SUBSTEPS + 1)
    nbrs = lp.neighbour_list
    check_anchor = n >= nbrs.brute
    rec_mode = 1 if full is not None else (2 if summary else 0)
    keep_tau = full is not None and full.TAU is not None
    ctrl = lp.controller
    L, lfl = _law_constants(ctrl)
    gamma = float(getattr(coord, "gamma", 0.0))
    lane_width = float(coord.rules.lane_width) if mode == 2 else 0.0
    cos_lane = float(kernel_cos(float(coord.rules.lane_angle))) if mode == 2 else 0.0
    ip = [n, mode, int(camera), int(bool(noisy)), int(d), int(all_d), int(use_lim), int(use_lag), int(use_dead)]
    ip += [int(lp.any_start), int(faults is not None), int(lp.any_blind), int(lp.exact_sensing), int(check_anchor)]
    ip += [rec_mode, int(pair_rows is not None), int(keep_tau), 0] + lfl + [int(not check_anchor)]
    pk.ip = np.array(ip, _I)
    fp = [T, float(lp.D), gamma, 0.5 * gamma, cos_lane, lane_width, (0.5 * nbrs.skin) ** 2]
    fp += [(0.5 * lp.pair_margin) ** 2] + L + [nbrs.reach + nbrs.skin]  # the radius of NeighbourList.update
    pk.fp = np.array(fp, _F)
    pk.P = pack_references(refs)
    pk.C_head = (ranks, tie, _c(lp.start_time), rates, sig_xy, sig_th, lat, lim, lag, dead, stop_m)
    pk.C_tail = (slow_i, _c(slow_f), blind_i, _c(blind_f), hsub)
    pk.pairs = np.zeros((2, 0), _I)
    pk.mpairs = np.zeros((2, 0), _I)
    # State
    pose = np.empty((7, n))
    pose[0], pose[1], pose[2], pose[3] = st0.x, st0.y, st0.th, st0.tau
    pose[4], pose[5], pose[6] = st0.wait_now, st0.wait_max, st0.finish
    rows = np.vstack([refs._pt_start, refs._k_start]).astype(_I)
    pk.S = (
        pose,
        rows,
        np.zeros((d + 1, 3, n)),
        np.zeros((3, n)),
        np.zeros((2, n)),
        np.array([0, 0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0], _I),
        np.zeros((2, n)),
        np.zeros((block if noisy else 1, 3, n)),
        np.zeros((27, n)),
    )
    pk.E = None
    grow_events(pk, 0)
    # Recording
    K1 = K + 1
    if full is not None:
        tau_rows = full.TAU if keep_tau else _e2()
        # A measured or delivered series exists only for a real sensor / actuator / faults (else NaN-free views).
        real_meas = camera or lp.any_blind
        real_app = use_lim or use_lag or use_dead or faults is not None
        meas = tuple(np.full((K, n), np.nan) for _ in range(3)) if real_meas else (_e2(), _e2(), _e2())
        app = tuple(np.full((K, n), np.nan) for _ in range(2)) if real_app else (_e2(), _e2())
        pd_rows = pair_rows if pair_rows is not None else _e2()
        arrays = (full.X, full.Y, full.TH, full.S, full.VD, full.VR, full.WR, full.V, full.W, tau_rows)
        pk.full = arrays + meas + app + (pd_rows,)
    else:
        pd_rows = pair_rows if pair_rows is not None else _e2()
        pk.full = tuple(_e2() for _ in range(15)) + (pd_rows,)
    pk.flags = np.zeros((2, K1), np.int8)
    rows_o = min(summary_rows(n), K) if summary else 0  # every row is written before it is read: no zeroing
    pk.O = (np.empty((rows_o, 1)),) + tuple(np.empty((rows_o, n)) for _ in range(6))
    return pk


def grow_events(pk, pairs: int):
    """(Re)allocate the event buffers for ``pairs`` candidate pairs, keeping what they hold."""
    need = max(pairs, 1) + 1
    if pk.E is not None and pk.E[0].shape[0] >= need and pk.E[3].shape[1] - pk.S[5][5] >= need:
        if pk.E[5].shape[1] - pk.S[5][6] >= need:
            return
    old = pk.E
    cap = 2 * need + 16
    if old is None:
        ncoll, ndec = 0, 0
    else:
        ncoll, ndec = int(pk.S[5][5]), int(pk.S[5][6])
    lkeys = np.zeros(max(cap, 0 if old is None else old[0].shape[0]), _I)
    llow = np.zeros_like(lkeys)
    ckeys = np.zeros_like(lkeys)
    coll_ij = np.zeros((2, ncoll + cap), _I)
    coll_f = np.zeros((2, ncoll + cap), _F)
    dec_i = np.zeros((3, ndec + cap), _I)
    dec_t = np.zeros(ndec + cap, _F)
    best_f = np.array([np.inf, 0.0])
    best_ij = np.array([-1, -1], _I)
    if old is not None:
        m = old[0].shape[0]
        lkeys[:m], llow[:m], ckeys[:m] = old[0], old[1], old[2]
        coll_ij[:, :ncoll], coll_f[:, :ncoll] = old[3][:, :ncoll], old[4][:, :ncoll]
        dec_i[:, :ndec], dec_t[:ndec] = old[5][:, :ndec], old[6][:ndec]
        best_f, best_ij = old[7], old[8]
    pk.E = (lkeys, llow, ckeys, coll_ij, coll_f, dec_i, dec_t, best_f, best_ij)
