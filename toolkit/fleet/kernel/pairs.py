"""Pair stages of the compiled fleet kernel: rule decisions (Section IV) and collisions between samples.

Scalar ports, in the NumPy loop's operation order, of ``RulePriorities._decide``
(:mod:`toolkit.fleet.stages.coordination`) and of ``min_distance_between_samples`` / ``_entry_time``
(:mod:`toolkit.fleet.stages.collisions`).
"""

from __future__ import annotations

import math

from numba import njit

from toolkit.fleet.kernel.formulas import zoh
from toolkit.fleet.kernel.trig import sincos_called

__all__ = ["decide", "pair_min_distance", "entry_time", "RULES"]

# numba's cache is keyed by this file's bytes only: the digests of the callees' sources (tests/test_kernel.py).
CALLEES = {"formulas.py": "57db4657a82df083", "trig.py": "e18ca4f0e141c8bc"}

# Rule codes of the decisions, in the words of ``RulePriorities._decide``.
RULES = (
    "no overtaking",
    "from the right",
    "shorter remaining",
    "tie broken",  # + " by file order" / " by tie_break"
    "both finished",
    "finished robot is an obstacle",
)
_FINISHED = 1e-9


@njit(cache=True)
def decide(a, b, xm, ym, thm, rem_a, rem_b, tie_rank, cos_lane, lane_width):
    """``RulePriorities._decide`` for one pair ``(a, b)``: ``(lower, rule code, moot)``."""
    hy_i, hx_i = sincos_called(thm[a])  # a new encounter: rare, calls
    hy_j, hx_j = sincos_called(thm[b])
    dx, dy = xm[b] - xm[a], ym[b] - ym[a]
    cos_rel = hx_i * hx_j + hy_i * hy_j
    ux, uy = hx_i + hx_j, hy_i + hy_j  # the lane's direction: the bisector of the headings (symmetric in a, b)
    along = ux * dx + uy * dy
    ahead_j = along > 0
    same_lane = (cos_rel > cos_lane) and (abs(ux * dy - uy * dx) < lane_width * math.hypot(ux, uy))
    j_right_of_i = hx_i * dy - hy_i * dx < 0
    i_right_of_j = hx_j * (-dy) - hy_j * (-dx) < 0
    right_decides = j_right_of_i != i_right_of_j
    fin_i, fin_j = rem_a <= _FINISHED, rem_b <= _FINISHED
    one_finished = fin_i != fin_j
    tie = (same_lane and along == 0) or ((not same_lane) and (not right_decides) and (abs(rem_a - rem_b) <= 1e-9))
    tie_lower = a if tie_rank[a] > tie_rank[b] else b
    if same_lane:
        lower = a if ahead_j else b
        rule = 0
    elif right_decides:
        lower = a if j_right_of_i else b
        rule = 1
    else:
        lower = b if rem_a < rem_b else a
        rule = 2
    if tie:
        rule = 3
    both = fin_i and fin_j
    if tie or both:
        lower = tie_lower
    if both:
        rule = 4
    if one_finished:
        lower = b if fin_i else a
        rule = 5
    return lower, rule, both


@njit(cache=True)  # formulas.zoh inlined here (see CALLEES); called only for pairs within reach
def _arc_point(x, y, th, v, w, h):
    """Position on the exact ZOH arc after ``h`` (``zoh_step``'s array branch: ``turn = omega h``)."""
    px, py, _ = zoh(x, y, th, v, w, h)
    return px, py


@njit(cache=True)
def pair_min_distance(a, b, x, y, th, va, wa, hsub, T, d2s):
    """``min_distance_between_samples`` for one pair: ``(distance [m], time within the sample [s])``.

    ``d2s`` is scratch of the shape of ``hsub`` (the squared distances at the sub-samples).
    """
    m = hsub.shape[0] - 1
    best_q = 0
    best = math.inf
    for q in range(m + 1):
        xa, ya = _arc_point(x[a], y[a], th[a], va[a], wa[a], hsub[q])
        xb, yb = _arc_point(x[b], y[b], th[b], va[b], wa[b], hsub[q])
        ddx, ddy = xa - xb, ya - yb
        d2 = ddx * ddx + ddy * ddy
        d2s[q] = d2
        if d2 < best:
            best, best_q = d2, q
    k = best_q
    km = k - 1 if k > 0 else 0
    kp = k + 1 if k < m else m
    f0, fm, fp = d2s[k], d2s[km], d2s[kp]
    interior = k > 0 and k < m
    curv = fm - 2 * f0 + fp
    fit = interior and curv > 0
    off = 0.0
    if fit:
        off = 0.5 * (fm - fp) / curv
    if off < -1.0:
        off = -1.0
    if off > 1.0:
        off = 1.0
    bst = f0 - 0.25 * (fm - fp) * off if fit else f0
    if f0 < bst:
        bst = f0
    if bst < 0.0:
        bst = 0.0
    dt = T / m
    return math.sqrt(bst), (k + off) * dt


@njit(cache=True)
def entry_time(a, b, x, y, th, va, wa, T, D, t_min):
    """``_entry_time``: the first of 256 fine sub-samples below ``D`` brackets the entry, 40 bisections narrow it."""
    fine = 256
    stop = max(t_min, T / fine)
    step = stop / fine
    h_prev = 0.0
    lo, hi = 0.0, 0.0
    for q in range(fine + 1):
        h = q * step + 0.0 if q < fine else stop
        # (0.5 omega) h of zoh_step's scalar branch equals 0.5 (omega h): scaling by 2 commutes with rounding.
        xa, ya = _arc_point(x[a], y[a], th[a], va[a], wa[a], h)
        xb, yb = _arc_point(x[b], y[b], th[b], va[b], wa[b], h)
        g = math.hypot(xa - xb, ya - yb) - D
        if g < 0 or q == fine:  # below D, or never (the loop's k = fine: the last two sub-samples)
            if g < 0 and q == 0:
                return 0.0
            lo, hi = h_prev, h
            break
        h_prev = h
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        xa, ya = _arc_point(x[a], y[a], th[a], va[a], wa[a], mid)
        xb, yb = _arc_point(x[b], y[b], th[b], va[b], wa[b], mid)
        if math.hypot(xa - xb, ya - yb) < D:
            hi = mid
        else:
            lo = mid
    return hi
