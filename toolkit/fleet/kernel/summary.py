"""The summary recorder's reductions over a kernel chunk, compiled (numba ``@njit(cache=True)``, no fastmath).

In summary mode the kernel writes each sample's ``v_ref, omega_ref, v, omega`` and the true position
error into row buffers (:mod:`toolkit.fleet.kernel.step`); :class:`~toolkit.fleet.online.OnlineCheck`
and :class:`~toolkit.fleet.loop.recorders.SummaryRecorder` reduce them. Reducing a (rows, n) buffer along
its rows with NumPy costs tens of microseconds per call at n = 10 (a strided reduction over few
columns), which was a third of a 60 s run. :func:`chunk_stats` makes every reduction in one pass:
per robot the largest ``|v_ref|``, ``|omega_ref|``, ``|v|``, ``|omega|`` and ``|dv_ref/dt|``, the
smallest saturation levels ``k_x``, ``k_theta`` of law (15) (the operations of
:meth:`toolkit.controllers.kostic2009.Kostic2009.gains`), the first sample where the rate bound breaks
(stamped as the NumPy loop's 64-sample blocks stamp it), and the sum of squared position errors.
Maxima and minima do not depend on the order of evaluation, so the online report is the NumPy
loop's to the bit; the error sum differs from the loop's blocked ``einsum`` by rounding only.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["chunk_stats", "merge_chunk", "STATS_ROWS", "reference_stats", "batch_references_hold"]

# Rows of the ``out`` array of :func:`chunk_stats`.
STATS_ROWS = 9  # top |v_ref|, top |omega_ref|, top |v|, top |omega|, min k_x, min k_theta, max rate, e2, rate t


@njit(cache=True)
def chunk_stats(vr, wr, v, w, ex, ey, rows, k0, prev, has_prev, T, a_ref_max, g, block, out):  # noqa: C901
    """Per-robot reductions of ``rows`` samples starting at the global sample ``k0``; False on any NaN.

    Parameters
    ----------
    vr, wr, v, w : ndarray (>= rows, n)
        ``v_ref`` [m/s], ``omega_ref`` [rad/s], ``v`` [m/s], ``omega`` [rad/s] at the samples.
    ex, ey : ndarray (>= rows, n)
        The true position error ``p_ref - p`` [m].
    rows, k0 : int
        Samples in the chunk, and the global index of its first.
    prev : ndarray (n,)
        ``v_ref`` at sample ``k0 - 1`` (used when ``has_prev``).
    T, a_ref_max : float
        Sample time [s] and the rate bound [m/s^2].
    g : ndarray (7,)
        ``kx_const, kx_value_or_margin, kth_const, kth_value_or_margin, v_max, omega_max, k_y``.
    block : int
        The NumPy loop's block length (64): rates up to sample ``block - 1`` are stamped ``t_(j)``, later ones
        ``t_(j+1) - T`` (the loop prepends the previous block's last row).
    out : ndarray (9, n)
        Receives the rows named by :data:`STATS_ROWS` (rate t: the first violation's stamp [s], NaN if none).

    Returns
    -------
    bool
        True when no reference, input or saturation level is NaN (else ``out`` is incomplete: reduce in NumPy).
    """
    n = vr.shape[1]
    kx_const, kx_val, kth_const, kth_val = g[0] != 0.0, g[1], g[2] != 0.0, g[3]
    v_max, w_max, k_y = g[4], g[5], g[6]
    # Fresh accumulators (no aliasing with the inputs), copied into ``out`` at the end; robots inner: the
    # buffers are read along their rows. NaN (or inf * 0 of a constant gain) is detected by a running sum of
    # ``value * 0``, branch free; the reduction is then left to NumPy.
    tv, tw, ta, tb = np.full(n, -math.inf), np.full(n, -math.inf), np.full(n, -math.inf), np.full(n, -math.inf)
    mx, mth, mr = np.full(n, math.inf), np.full(n, math.inf), np.full(n, -math.inf)
    sx, sy, rt = np.zeros(n), np.zeros(n), np.full(n, math.nan)
    nan = 0.0
    for j in range(rows):
        for r in range(n):
            a = vr[j, r]
            b = wr[j, r]
            av = abs(a)
            aw = abs(b)
            if kx_const:
                kx = kx_val + 0.0 * a
            else:
                kx = v_max - av
                kx -= kx_val
            if kth_const:
                kth = kth_val + 0.0 * b
            else:
                kth = w_max - aw
                kth -= k_y * av
                kth -= kth_val
            c = abs(v[j, r])
            d = abs(w[j, r])
            nan += (av + aw + c + d + kx + kth) * 0.0
            tv[r] = av if av > tv[r] else tv[r]
            tw[r] = aw if aw > tw[r] else tw[r]
            ta[r] = c if c > ta[r] else ta[r]
            tb[r] = d if d > tb[r] else tb[r]
            mx[r] = kx if kx < mx[r] else mx[r]
            mth[r] = kth if kth < mth[r] else mth[r]
            q = ex[j, r]
            sx[r] += q * q
            q = ey[j, r]
            sy[r] += q * q
        if j > 0 or has_prev:
            gk = k0 + j  # the rates of the pairs (gk - 1, gk), stamped as the loop's blocks stamp them
            for r in range(n):
                p = vr[j - 1, r] if j > 0 else prev[r]
                rate = abs(vr[j, r] - p) / T
                mr[r] = rate if rate > mr[r] else mr[r]
                if rate > a_ref_max and rt[r] != rt[r]:
                    rt[r] = (gk - 1) * T if gk < block else gk * T - T
    if nan != 0.0:
        return False
    for r in range(n):
        out[0, r], out[1, r], out[2, r], out[3, r] = tv[r], tw[r], ta[r], tb[r]
        out[4, r], out[5, r], out[6, r] = mx[r], mth[r], mr[r]
        out[7, r], out[8, r] = sx[r] + sy[r], rt[r]
    return True


def merge_chunk(on, t, v_ref, w_ref, stats, k0):
    """Record ``m`` samples of :func:`chunk_stats` into an :class:`~toolkit.fleet.online.OnlineCheck` ``on``.

    The same as ``m`` calls of ``on.update`` from sample ``k0`` on (after its last block is flushed): the
    extremes from ``stats``, the hypotheses evaluated at each robot's maxima (downward-closed relations) and
    sample by sample only for the robots failing there, and the first violations entered into ``on.first`` in
    the order the loop's 64-sample blocks would enter them.

    Parameters
    ----------
    on : OnlineCheck
    t : ndarray (m,)
        Sample times [s].
    v_ref, w_ref : ndarray (m, n)
        The references [m/s, rad/s].
    stats : ndarray (9, n)
        :func:`chunk_stats` of the samples (no NaN among them).
    k0 : int
        Global index of the first sample.
    """
    on._flush()
    m, n = len(t), on.max_abs_v.shape[0]
    top_v, top_w = stats[0], stats[1]
    np.maximum(on.max_abs_v_ref, top_v, out=on.max_abs_v_ref)
    np.maximum(on.max_abs_w_ref, top_w, out=on.max_abs_w_ref)
    np.maximum(on.max_abs_v, stats[2], out=on.max_abs_v)
    np.maximum(on.max_abs_w, stats[3], out=on.max_abs_w)
    np.fmin(on.min_kx, stats[4], out=on.min_kx)
    np.fmin(on.min_kth, stats[5], out=on.min_kth)
    np.maximum(on.max_rate, stats[6], out=on.max_rate)
    found = []  # (block of the first violation, order within a block, name, first times)
    rate_t = stats[8]
    if not np.isnan(rate_t).all():
        # a rate stamped t_(j) (first block) or t_(j+1) - T is flagged by the block holding sample j + 1
        found.append((np.nanmin(np.floor(rate_t / on.T + 1.5)) // on.BLOCK, 0, on.RATE, rate_t))
    for q, (h, f, mono) in enumerate(zip(on.hypotheses, on._holds, on._monotone)):
        cols = slice(None)
        if mono:
            cols = np.flatnonzero(~np.asarray(f(top_v, top_w), bool))
            if not len(cols):
                continue
        mask = ~f(v_ref[:, cols], w_ref[:, cols])
        any_ = mask.any(axis=0)
        if not any_.any():
            continue
        first = np.argmax(mask, axis=0)
        ft = np.full(n, np.nan)
        ft[cols] = np.where(any_, t[first], np.nan)
        found.append(((k0 + int(first[any_].min())) // on.BLOCK, q + 1, h.name, ft))
    for _, _, name, ft in sorted(found, key=lambda e: (e[0], e[1])):
        f = on.first.setdefault(name, np.full(n, np.nan))
        new = ~np.isnan(ft) & np.isnan(f)
        f[new] = ft[new]
    on.prev = v_ref[m - 1].copy()
    on.samples += m


@njit(cache=True)
def reference_stats(t, VR, WR, runs, K, a_ref_max, alpha_ref_max, v_eps, w_eps, out):
    """Per run and robot: the largest ``|v_ref|``, ``|omega_ref|`` and whether a rate bound of Theorem 1 breaks.

    The operations of :func:`toolkit.fleet.assumptions.references_hold` on the columns of ``VR[f, :K]``:
    ``|v_(k+1) - v_k| / (t_(k+1) - t_k) > a_ref_max``, and on case 2 (``|v_ref| < v_eps``, ``|omega_ref| >=
    omega_eps`` at either end) ``|omega_(k+1) - omega_k| / (t_(k+1) - t_k) > alpha_ref_max``. A NaN makes the
    maximum NaN (as NumPy's ``max``).

    Parameters
    ----------
    t : ndarray (>= K,)
        Sample times [s].
    VR, WR : ndarray (F, >= K, n)
        ``v_ref`` [m/s], ``omega_ref`` [rad/s] of every run.
    runs : ndarray of int64
        The runs to check.
    K : int
        Samples.
    a_ref_max, alpha_ref_max, v_eps, w_eps : float
        [m/s^2], [rad/s^2], [m/s], [rad/s].
    out : ndarray (len(runs), 3, n)
        Receives ``top |v_ref|``, ``top |omega_ref|`` and 1.0 where a rate bound breaks (else 0.0).
    """
    n = VR.shape[2]
    for q in range(runs.shape[0]):
        f = runs[q]
        for r in range(n):
            top_v = top_w = -math.inf
            bad = 0.0
            prev_v = prev_w = 0.0
            prev_c2 = False
            for k in range(K):
                v = VR[f, k, r]
                w = WR[f, k, r]
                av = abs(v)
                aw = abs(w)
                if top_v == top_v and (av > top_v or av != av):  # a NaN stays
                    top_v = av
                if top_w == top_w and (aw > top_w or aw != aw):
                    top_w = aw
                c2 = not (av >= v_eps) and aw >= w_eps
                if k > 0:
                    dt = t[k] - t[k - 1]
                    if abs(v - prev_v) / dt > a_ref_max:
                        bad = 1.0
                    if (prev_c2 or c2) and abs(w - prev_w) / dt > alpha_ref_max:
                        bad = 1.0
                prev_v, prev_w, prev_c2 = v, w, c2
            out[q, 0, r], out[q, 1, r], out[q, 2, r] = top_v, top_w, bad


def batch_references_hold(t, VR, WR, runs, K, controller, a_ref_max):
    """:func:`toolkit.fleet.assumptions.references_hold` of each run in ``runs``, all robots: a bool per run.

    Theorem 1's downward-closed hypotheses (all those of law (15)) are evaluated at each robot's largest
    ``|v_ref|``, ``|omega_ref|`` first, and sample by sample only for the robots failing there; another
    hypothesis on the whole series. The same verdicts as the NumPy check, without its (K, F n) temporaries.
    """
    from toolkit.fleet.assumptions import _online_evaluators

    runs = np.asarray(runs, np.int64)
    n = VR.shape[2]
    v_max, w_max = float(controller.v_max), float(controller.omega_max)
    out = np.empty((len(runs), 3, n))
    reference_stats(t, VR, WR, runs, K, a_ref_max, a_ref_max * w_max / v_max, 1e-3 * v_max, 1e-3 * w_max, out)
    bad = out[:, 2] != 0.0  # (runs, n)
    for _h, f, mono in zip(*_online_evaluators(controller)):
        top_ok = np.asarray(f(out[:, 0], out[:, 1]), bool) if mono else np.zeros(bad.shape, bool)
        for q, r in zip(*np.nonzero(~top_ok & ~bad)):  # robots to check sample by sample
            bad[q, r] = bool((~np.asarray(f(VR[runs[q], :K, r], WR[runs[q], :K, r]), bool)).any())
    return ~bad.any(axis=1)
