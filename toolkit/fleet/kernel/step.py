"""The compiled fleet step: K samples of :func:`toolkit.fleet.loop.sampled` for the common configuration.

:func:`advance` runs samples ``k0 .. k1 - 1`` of one fleet on packed arrays (built by
:mod:`toolkit.fleet.kernel.pack`), in the stage order and with the floating-point operations of the
NumPy loop: measure (perfect, or camera noise supplied per block with a latency ring, blind faults),
references on the packed tables, distances (29), penalties (31) with explicit ranks, latched rules
or a planned table, clocks, errors (3), the fused law (15), actuation (ideal, or wheel limits, exact
lag and deadband; stop and slow faults), collisions between samples on the exact arcs, recording,
and the exact ZOH move. It returns early, before touching the state of the sample it stops at, when
Python must act: the neighbour list needs a rebuild (code 1), the measured neighbour list is needed
(code 2), an event buffer could overflow (code 3). Code 4: stopped at a collision; 0: reached ``k1``.

:func:`toolkit.fleet.kernel.many.advance_many` runs :func:`advance` for many fleets at once.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from toolkit.fleet.kernel.formulas import law, penalty, ref_states, wrap, zoh
from toolkit.fleet.kernel.grid import grid_pairs
from toolkit.fleet.kernel.pairs import decide, entry_time, pair_min_distance
from toolkit.fleet.kernel.trig import sincos

__all__ = ["advance", "DONE", "REBUILD", "MEASURED", "BUFFERS", "STOPPED"]

DONE, REBUILD, MEASURED, BUFFERS, STOPPED = 0, 1, 2, 3, 4

# numba's cache of ``advance`` is keyed by this file's bytes only, not by its callees: their sources' digests are
# written here (``tests/test_kernel.py`` checks them), so that a callee's change changes this file. The kernel's
# revisions so far:
# 2: ``wrap`` skips fmod for |z| < 2 pi; 3: references and the law without arrays per robot (numba reference-counted
# them: a quarter of the time); 4: the latch search inlined; 5: the summary rows from the counter si[9]; 6: the law's
# sin and cos of theta_e side by side; 7: pairs beyond the two fastest robots' reach skipped first; 8: the heading of
# the error transform loaded once; 9: NumPy's error model; 10: the same-lane rule on the bisector of the headings;
# 11: abreast on one lane is a tie; 12: the ZOH chord's sinc polynomial; 13: the inlined sincos and tanh of trig.py
# in place of libm's, the neighbour list rebuilt in the kernel (grid.grid_pairs), record mode 3 reduced to
# what batched summaries read.
CALLEES = {
    "grid.py": "7bdd690f2c4b1a4d",
    "formulas.py": "57db4657a82df083",
    "pairs.py": "a30c3dcd20472cbb",
    "trig.py": "e18ca4f0e141c8bc",
}

# Integer settings (``ip``) and float settings (``fp``): indices.
# ip: 0 n, 1 coordination (0 none, 1 ranks, 2 rules, 3 planned), 2 camera, 3 noisy, 4 d, 5 all latencies d,
#     6 wheel limit, 7 lag, 8 deadband, 9 any start, 10 faults, 11 any blind, 12 exact sensing,
#     13 check neighbour anchor, 14 record (1 full, 2 summary, 3 batched: v_ref, omega_ref, |p - p_ref|, peaks),
#     15 record pairs, 16 keep tau,
#     17 stop on collision, 18 kx_const, 19 kth_const, 20 tanh_x, 21 tanh_theta,
#     22 the measured list is always ``mpairs`` (fewer robots than the brute-force bound: every pair)
# fp: 0 T, 1 D, 2 gamma, 3 hysteresis, 4 cos(lane angle), 5 lane width, 6 anchor threshold,
#     7 sensing margin threshold, 8..16 law constants (formulas.law), 17 the list's radius reach + skin


@njit(cache=True, inline="always")  # inlined: no reference count of ``keys`` per pair and sample
def _bsearch(keys, m, key):
    lo, hi = 0, m
    while lo < hi:
        mid = (lo + hi) // 2
        if keys[mid] < key:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, error_model="numpy")  # division as NumPy divides (inf, NaN), no zero checks: the loop's semantics
def advance(ip, fp, P, C, S, E, B, O, k0, k1):  # noqa: C901 - one sample of the loop, stage by stage
    """Advance one fleet from sample ``k0`` towards ``k1``; returns ``(code, k)`` (``k``: next sample to run).

    The arguments are tuples of arrays packed by :mod:`toolkit.fleet.kernel.pack`.

    Parameters
    ----------
    ip, fp : ndarray
        The int64 and float64 settings.
    P : tuple
        The packed references.
    C : tuple
        Constants: ranks, tie_rank, start_time, rates, sig_xy, sig_th, lat, lim (3, n), lag (2, n),
        dead (2, n), stop_m, slow (robot, lo, hi, fraction), blind (robot, lo, hi), hsub, pairs, mpairs.
    S : tuple
        State: pose (7, n) (x, y, th, tau, wait_now, wait_max, finish), rows (2, n), ring (d+1, 3, n),
        held (3, n), lagst (2, n), the int64 counters (si[9]: the sample of summary row 0; si[10]: the true pairs in
        ``pairs``; si[11]: the rebuilds made here), anchor (2, n),
        noise (block, 3, n), scratch (27, n): rows 24-26 the batched peaks |v|, |omega| and the last clock.
    E : tuple
        Events: latch keys, latch lower, contact keys, collisions (ci, cj) and (t, depth), decisions
        (lo, hi, rule) and their times, the best gap (gap, t) and its pair.
    B : tuple
        Recording: the full series (X, Y, TH, S, VD, VR, WR, V, W, TAU, XM, YM, THM, VA, WA, PD by rows)
        and flags (2, K).
    O : tuple
        The summary block: t (64,), VR, WR, V, W, EX, EY (64, n).
    k0, k1 : int
        The first sample to run and the sample to stop before.
    """
    n = ip[0]
    T, D, gamma, hyst = fp[0], fp[1], fp[2], fp[3]
    (
        ranks,
        tie_rank,
        start_time,
        rates,
        sig_xy,
        sig_th,
        lat,
        lim,
        lag,
        dead,
        stop_m,
        slow_i,
        slow_f,
        blind_i,
        blind_f,
        hsub,
        pairs,
        mpairs,
    ) = C  # noqa: E501
    pose, rows, ring, held, lagst, si, anchor, noise, W = S
    lkeys, llow, ckeys, coll_ij, coll_f, dec_i, dec_t, best_f, best_ij = E
    full, flags = B
    # The recording arrays unpacked once (a tuple element read per robot and sample is reference-counted there).
    fX, fY, fTH, fS, fVD, fVR, fWR, fV, fW, fTAU, fXM, fYM, fTHM, fVA, fWA, fPD = full
    oT, oVR, oWR, oV, oW, oEX, oEY = O
    # The packed references, unpacked once: a tuple element read inside the sample loop is reference-counted there.
    ptab, pkeys, pshift, pstart, phi, duration, length, ktab, kkeys, kshift, kstart, khi, spin, rflags = P
    turns = rflags[0]
    k_y, k_xy, c_x, c_th, v_max, w_max = fp[8], fp[9], fp[10], fp[11], fp[12], fp[13]
    kx_v, kth_v, k_yxy = fp[14], fp[15], fp[16]
    lf0, lf1, lf2, lf3 = ip[18], ip[19], ip[20], ip[21]
    x, y, th, tau, wait_now, wait_max, finish = pose[0], pose[1], pose[2], pose[3], pose[4], pose[5], pose[6]
    xm, ym, thm, s, xr, yr, thr, vd, wd = W[0], W[1], W[2], W[3], W[4], W[5], W[6], W[7], W[8]
    factor, vref, wref, runv, xe, ye, the, v, w, va, wa = (
        W[9],
        W[10],
        W[11],
        W[12],
        W[13],
        W[14],
        W[15],
        W[16],
        W[17],
        W[18],
        W[19],
    )
    x1, y1, fdel = W[20], W[21], W[23]
    npairs = si[10]  # the true list: the first si[10] columns of the ``pairs`` buffer
    cap = max(npairs, mpairs.shape[1])
    room = max(pairs.shape[1], mpairs.shape[1])  # scratch for a full buffer: a rebuild here never reallocates
    delta = np.empty(room)
    delta_t = np.empty(pairs.shape[1])
    lower = np.empty(room, np.int64)
    eng = np.zeros(room, np.bool_)
    newk = np.empty(room, np.int64)
    newl = np.empty(room, np.int64)
    d = ip[4]
    coord = ip[1]
    d2s = np.empty(hsub.shape[0])
    d2t = np.empty(pairs.shape[1])
    hk = np.zeros(pairs.shape[1], np.bool_)
    thr_c = gamma + hyst if coord == 2 else (gamma if coord == 1 else -1.0)
    lim_c = ((D + thr_c) * (1.0 + 1e-9)) ** 2 if thr_c >= 0.0 else -1.0
    for k in range(k0, k1):
        t = k * T
        # --- the true neighbour list still valid? (NeighbourList.update: a robot moved skin / 2)
        if ip[13]:
            mx = 0.0
            for r in range(n):
                dx = x[r] - anchor[0, r]
                dy = y[r] - anchor[1, r]
                d2 = dx * dx + dy * dy
                if d2 > mx or r == 0:
                    mx = d2
            if not mx < fp[6]:  # rebuilt here on the grid (the kd-tree's pairs); by Python if it cannot be
                got = _rebuild(n, x, y, fp[17], pairs, anchor)
                if got < 0:
                    return REBUILD, k
                npairs = got
                si[10] = npairs
                si[11] += 1
                cap = max(npairs, mpairs.shape[1])
        if coll_ij.shape[1] - si[5] < npairs + 1 or dec_i.shape[1] - si[6] < cap + 1 or lkeys.shape[0] < cap + 1:
            return BUFFERS, k
        # --- 1. measure
        meas_is_x = True
        if ip[2]:
            slot = k % (d + 1)
            for r in range(n):
                if ip[3]:
                    ring[slot, 0, r] = x[r] + sig_xy[r] * noise[k - si[7], 0, r]
                    ring[slot, 1, r] = y[r] + sig_xy[r] * noise[k - si[7], 1, r]
                    ring[slot, 2, r] = th[r] + sig_th[r] * noise[k - si[7], 2, r]
                else:
                    ring[slot, 0, r], ring[slot, 1, r], ring[slot, 2, r] = x[r], y[r], th[r]
            for r in range(n):
                c = k - lat[r]
                if c < 0:
                    c = 0
                cs = c % (d + 1)
                xm[r], ym[r], thm[r] = ring[cs, 0, r], ring[cs, 1, r], ring[cs, 2, r]
            if ip[3] or (d > 0 and not (ip[5] and k == 0)):
                meas_is_x = False
        else:
            for r in range(n):
                xm[r], ym[r], thm[r] = x[r], y[r], th[r]
        if ip[11]:
            nb = blind_i.shape[0]
            anyb = False
            for q in range(nb):
                if blind_f[q, 0] <= t < blind_f[q, 1]:
                    anyb = True
            if anyb and si[1]:
                meas_is_x = False
                for q in range(nb):
                    if blind_f[q, 0] <= t < blind_f[q, 1]:
                        r = blind_i[q]
                        xm[r], ym[r], thm[r] = held[0, r], held[1, r], held[2, r]
        # --- 3a. references at the clocks
        ref_states(
            n,
            tau,
            ptab,
            pkeys,
            pshift,
            pstart,
            phi,
            duration,
            length,
            ktab,
            kkeys,
            kshift,
            kstart,
            khi,
            spin,
            turns,
            rows,
            s,
            xr,
            yr,
            thr,
            vd,
            wd,
        )
        # --- 2. coordinate on the measured poses
        cp = pairs
        m = npairs
        if not ip[12]:
            err2 = 0.0
            for r in range(n):
                ex_ = xm[r] - x[r]
                ey_ = ym[r] - y[r]
                e2 = ex_ * ex_ + ey_ * ey_
                if e2 > err2 or r == 0:
                    err2 = e2
            if not err2 <= fp[7]:
                if si[8] != k and not ip[22]:
                    return MEASURED, k
                cp = mpairs
                m = mpairs.shape[1]
        # Distances (29) are evaluated (hypot, as the loop does) only where a test can hold: a pair whose squared
        # distance is beyond the test's threshold by a relative 1e-9 fails it for sure (hypot is within an ulp).
        for p in range(m):
            a, b = cp[0, p], cp[1, p]
            ddx, ddy = xm[a] - xm[b], ym[a] - ym[b]
            dd = ddx * ddx + ddy * ddy
            delta[p] = math.hypot(ddx, ddy) - D if dd <= lim_c else math.inf  # inf: not below gamma (+ hysteresis)
            if ip[12] and p < npairs:
                d2t[p] = dd
                hk[p] = dd <= lim_c
                delta_t[p] = delta[p]
        if not ip[12]:
            for p in range(npairs):
                a, b = pairs[0, p], pairs[1, p]
                ddx, ddy = x[a] - x[b], y[a] - y[b]
                d2t[p] = ddx * ddx + ddy * ddy
                hk[p] = False
        for r in range(n):
            factor[r] = 1.0
        if coord == 3:
            for r in range(n):
                factor[r] = rates[k, r]
        elif coord == 1 and m:
            for p in range(m):
                if delta[p] < gamma:
                    a, b = cp[0, p], cp[1, p]
                    lo = a if ranks[a] > ranks[b] else b
                    factor[lo] = factor[lo] * penalty(delta[p], gamma)
        elif coord == 2 and m:
            nl = si[3]
            nn = 0
            for p in range(m):
                a, b = cp[0, p], cp[1, p]
                key = a * n + b
                q = _bsearch(lkeys, nl, key)
                latched = q < nl and lkeys[q] == key
                eng[p] = (delta[p] < gamma) or (latched and delta[p] < gamma + hyst)
                lower[p] = min(a, b)
                if eng[p]:
                    if latched:
                        lower[p] = llow[q]
                    else:
                        ra = length[a] - s[a]
                        rb = length[b] - s[b]
                        lo, rule, moot = decide(a, b, xm, ym, thm, ra, rb, tie_rank, fp[4], fp[5])
                        lower[p] = lo
                        if not moot:
                            nd = si[6]
                            dec_i[0, nd], dec_i[1, nd], dec_i[2, nd] = lo, b if lo == a else a, rule
                            dec_t[nd] = t
                            si[6] = nd + 1
                    newk[nn], newl[nn] = key, lower[p]
                    nn += 1
            for q in range(nn):  # the new latch, sorted by key (insertion sort: a handful of pairs, no allocation)
                key, lo = newk[q], newl[q]
                z = q
                while z > 0 and lkeys[z - 1] > key:
                    lkeys[z], llow[z] = lkeys[z - 1], llow[z - 1]
                    z -= 1
                lkeys[z], llow[z] = key, lo
            si[3] = nn
            for p in range(m):
                if delta[p] < gamma:
                    lo = lower[p]
                    factor[lo] = factor[lo] * penalty(delta[p], gamma)
        # --- 3b. references with the penalty; 3c. the clocks
        for r in range(n):
            if ip[9]:
                started = t >= start_time[r]
                vref[r] = vd[r] * factor[r] if started else 0.0
                wref[r] = wd[r] * factor[r] if started else 0.0
                ru = t + T - start_time[r]
                if ru < 0.0:
                    ru = 0.0
                if ru > T:
                    ru = T
                runv[r] = ru
            else:
                vref[r] = vd[r] * factor[r]
                wref[r] = wd[r] * factor[r]
                runv[r] = T
        # --- 4. errors (3), 5. control, 6. actuate
        for r in range(n):
            dx = xr[r] - xm[r]
            dy = yr[r] - ym[r]
            sn, c = sincos(thm[r])
            e1 = c * dx
            e1 += sn * dy
            e2 = c * dy
            e2 -= sn * dx
            xe[r], ye[r] = e1, e2
            the[r] = wrap(thr[r] - thm[r])
            v[r], w[r] = law(
                e1,
                e2,
                the[r],
                vref[r],
                wref[r],
                k_y,
                k_xy,
                c_x,
                c_th,
                v_max,
                w_max,
                kx_v,
                kth_v,
                k_yxy,
                lf0,
                lf1,
                lf2,
                lf3,
            )
            vv, ww = v[r], w[r]
            if ip[6]:
                bb, rr, top = lim[0, r], lim[1, r], lim[2, r]
                f1 = abs(vv - 0.5 * bb * ww)
                f2 = abs(vv + 0.5 * bb * ww)
                fastest = (f1 if f1 >= f2 else f2) / rr
                scale = top / fastest if fastest > top else 1.0
                vv, ww = vv * scale, ww * scale
            if ip[7]:
                pv = lagst[0, r] if si[2] else 0.0
                pw = lagst[1, r] if si[2] else 0.0
                la, lm = lag[0, r], lag[1, r]
                x1[r] = vv + (pv - vv) * la  # the lag state after the sample (committed below)
                y1[r] = ww + (pw - ww) * la
                vv, ww = vv + (pv - vv) * lm, ww + (pw - ww) * lm
            if ip[8]:
                dd, ax = dead[0, r], dead[1, r]
                left = vv - 0.5 * ax * ww
                right = vv + 0.5 * ax * ww
                ml = abs(left) - dd
                mr = abs(right) - dd
                left = _sign(left) * (ml if ml > 0.0 else 0.0)
                right = _sign(right) * (mr if mr > 0.0 else 0.0)
                vv, ww = 0.5 * (left + right), (right - left) / ax
            va[r], wa[r] = vv, ww
        if ip[10]:
            for r in range(n):
                fdel[r] = 0.0 if t >= stop_m[r] else 1.0
            for q in range(slow_i.shape[0]):
                if slow_f[q, 0] <= t < slow_f[q, 1]:
                    fdel[slow_i[q]] *= slow_f[q, 2]
            for r in range(n):
                va[r], wa[r] = va[r] * fdel[r], wa[r] * fdel[r]
        # --- 8. collisions between samples (true poses, delivered rates, the true list)
        if npairs:
            nc = 0
            gmin, gw = math.inf, 0.0
            ga, gb = 0, 0
            ncont = si[4]
            newc = 0
            anyc = False
            # A pair beyond the reach of the two fastest robots is beyond its own (each operation below is
            # monotone, so the bound holds in floats too): skipped before its own reach is computed.
            vtop = 0.0
            for r in range(n):
                av_ = abs(va[r])
                if av_ > vtop or av_ != av_:
                    vtop = av_ if av_ == av_ else math.inf
            far_all = (D + (vtop + vtop) * T + 1e-12) * (1.0 + 1e-9)
            far_all *= far_all
            for p in range(npairs):
                if not hk[p] and d2t[p] > far_all:
                    continue
                a, b = pairs[0, p], pairs[1, p]
                reach = (abs(va[a]) + abs(va[b])) * T + 1e-12
                if not hk[p]:
                    far = (D + reach) * (1.0 + 1e-9)
                    if d2t[p] > far * far:
                        continue
                    delta_t[p] = math.hypot(x[a] - x[b], y[a] - y[b]) - D
                    hk[p] = True
                if delta_t[p] < reach:
                    anyc = True
                    dmin, when = pair_min_distance(a, b, x, y, th, va, wa, hsub, T, d2s)
                    gap = dmin - D
                    if nc == 0 or gap < gmin:
                        gmin, ga, gb, gw = gap, a, b, when
                    nc += 1
                    if gap < 0:
                        key = a * n + b
                        known = False
                        for q in range(ncont):
                            if ckeys[q] == key:
                                known = True
                        if not known:
                            t_in = entry_time(a, b, x, y, th, va, wa, T, D, when)
                            ic = si[5]
                            coll_ij[0, ic], coll_ij[1, ic] = a, b
                            coll_f[0, ic], coll_f[1, ic] = t + t_in, -gap
                            si[5] = ic + 1
                        newk[newc] = key
                        newc += 1
            if anyc:
                if gmin < best_f[0]:
                    best_f[0], best_f[1] = gmin, t + gw
                    best_ij[0], best_ij[1] = ga, gb
                for q in range(newc):
                    ckeys[q] = newk[q]
                si[4] = newc
            else:
                si[4] = 0
            # The smallest distance (29): exact among the pairs within a relative 4e-9 of the smallest square, and
            # only when that square can beat the best gap so far (hypot is within an ulp of the square's root).
            d2min = d2t[0]
            for p in range(1, npairs):
                if d2t[p] < d2min:
                    d2min = d2t[p]
            bar = (best_f[0] + D) * (1.0 + 1e-9)
            if not (best_f[0] + D > 0.0 and d2min > bar * bar):
                cut = d2min * (1.0 + 4e-9)
                pm = -1
                for p in range(npairs):
                    if d2t[p] <= cut:
                        if not hk[p]:
                            a, b = pairs[0, p], pairs[1, p]
                            delta_t[p] = math.hypot(x[a] - x[b], y[a] - y[b]) - D
                            hk[p] = True
                        if pm < 0 or delta_t[p] < delta_t[pm]:
                            pm = p
                if delta_t[pm] < best_f[0]:
                    best_f[0], best_f[1] = delta_t[pm], t
                    best_ij[0], best_ij[1] = pairs[0, pm], pairs[1, pm]
        # --- recording
        if ip[14] == 1:
            for r in range(n):
                fX[k, r], fY[k, r], fTH[k, r], fS[k, r] = x[r], y[r], th[r], s[r]
                fVD[k, r], fVR[k, r], fWR[k, r] = vd[r], vref[r], wref[r]
                fV[k, r], fW[k, r] = v[r], w[r]
            if ip[16]:
                for r in range(n):
                    fTAU[k, r] = tau[r]
            if not meas_is_x:
                for r in range(n):
                    fXM[k, r], fYM[k, r], fTHM[k, r] = xm[r], ym[r], thm[r]
                flags[0, k] = 1
            if ip[6] or ip[7] or ip[8] or ip[10]:
                for r in range(n):
                    fVA[k, r], fWA[k, r] = va[r], wa[r]
                flags[1, k] = 1
        elif ip[14] == 3:  # batched runs: only what their summaries read (toolkit.fleet.kernel.batched)
            for r in range(n):
                fVR[k, r], fWR[k, r] = vref[r], wref[r]
                ex_ = x[r] - xr[r]
                ey_ = y[r] - yr[r]
                fVD[k, r] = math.sqrt(ex_ * ex_ + ey_ * ey_)  # |p - p_ref|: hypot's to an ulp, 1/5 the cost
                av, aw = abs(v[r]), abs(w[r])  # the peaks as NumPy's max: NaN once any is NaN
                if av > W[24, r] or av != av:
                    if W[24, r] == W[24, r]:
                        W[24, r] = av
                if aw > W[25, r] or aw != aw:
                    if W[25, r] == W[25, r]:
                        W[25, r] = aw
                W[26, r] = tau[r]  # the clock of the last sample run (s is W[3])
        elif ip[14] == 2:
            row = k - si[9]  # the summary buffer holds the samples from si[9] on (across calls)
            oT[row, 0] = t
            for r in range(n):
                oVR[row, r], oWR[row, r], oV[row, r], oW[row, r] = vref[r], wref[r], v[r], w[r]
                if meas_is_x:
                    oEX[row, r], oEY[row, r] = xe[r], ye[r]
                else:
                    oEX[row, r], oEY[row, r] = xr[r] - x[r], yr[r] - y[r]
        if ip[15]:
            q = 0
            for a in range(n):
                for b in range(a + 1, n):
                    fPD[k, q] = math.hypot(x[a] - x[b], y[a] - y[b]) - D
                    q += 1
        # --- commit: clocks, waits, finish, held measurement, lag state; 7. move by the exact ZOH arc
        for r in range(n):
            holding = factor[r] < 0.05 and tau[r] < duration[r]
            if ip[9] and not runv[r] > 0:
                holding = False
            wn = wait_now[r] + T if holding else 0.0
            wait_now[r] = wn
            if wn > wait_max[r]:
                wait_max[r] = wn
            tn = tau[r] + factor[r] * runv[r]
            if tn >= duration[r] and finish[r] != finish[r]:
                finish[r] = t + T
            tau[r] = tn
            held[0, r], held[1, r], held[2, r] = xm[r], ym[r], thm[r]
            if ip[7]:
                lagst[0, r], lagst[1, r] = x1[r], y1[r]
            x[r], y[r], th[r] = zoh(x[r], y[r], th[r], va[r], wa[r], T)
        si[1] = 1
        si[2] = 1
        si[0] = k + 1
        if ip[17] and si[5] > 0:
            return STOPPED, k + 1
    return DONE, k1


@njit(cache=True)
def _rebuild(n, x, y, radius, pairs, anchor):
    """``NeighbourList.update``'s rebuild into the buffer ``pairs`` (2, capacity) on the grid: the pair count, or -1
    (a position not finite, or more pairs than the buffer holds: Python rebuilds)."""
    for r in range(n):
        if not (math.isfinite(x[r]) and math.isfinite(y[r])):
            return -1
    gi, gj = grid_pairs(x, y, radius)
    m = gi.shape[0]
    if m > pairs.shape[1]:
        return -1
    for q in range(m):
        pairs[0, q], pairs[1, q] = gi[q], gj[q]
    for r in range(n):
        anchor[0, r], anchor[1, r] = x[r], y[r]
    return m


@njit(cache=True)
def _sign(u):
    if u > 0.0:
        return 1.0
    if u < 0.0:
        return -1.0
    if u == 0.0:
        return 0.0
    return u
