"""The exact forward/backward sweep on ``b(s) = v(s)^2``.

With caps on ``b`` at the grid points and ``|db/ds| <= 2 a_max`` on each
interval, the pointwise-largest feasible ``b`` is reached by accelerating as
hard as allowed (forward pass) and braking as late as allowed (backward pass).
It is pointwise maximal, hence time-optimal for the grid, and exact between
grid points (constant acceleration per interval). On clothoids with an
``alpha_max`` the angular acceleration ``kappa' v^2 + kappa a`` couples ``a`` and
``b``; the sweep then bounds it conservatively (see :func:`caps_on_grid`) and
reports the status ``feasible``, the NLP being the reference.
"""

from __future__ import annotations

import time

import numpy as np

from toolkit.errors import InfeasibleError
from toolkit.paths.profiles.grid import Grid
from toolkit.paths.profiles.limits import CAP_NAMES, ProfileLimits
from toolkit.paths.profiles.result import Profile, interval_times

__all__ = ["sweep", "caps_on_grid", "label_active"]


def caps_on_grid(grid: Grid, limits: ProfileLimits, extra_cap=None, coupled: bool = False):
    """Speed caps at the points and acceleration caps on the intervals.

    With ``coupled=False`` (the sweep, toppra's check of it) the angular acceleration
    ``kappa' v^2 + kappa a`` of clothoid intervals is bounded conservatively: a
    cap ``|kappa'| v^2 <= alpha_max / 2`` and ``|a| <= (alpha_max - |kappa'| b) / |kappa|``
    with the largest ``b`` the interval's caps allow. With ``coupled=True`` (the NLP,
    which imposes ``|kappa' b + kappa a| <= alpha_max`` itself at both ends of each
    interval) neither is applied, and ``acap`` is the tangential limit only on clothoids.

    Returns
    -------
    cap : ndarray, shape (N,)
        The binding speed cap [m/s].
    which : ndarray of int, shape (N,)
        Index into :data:`CAP_NAMES` of the binding cap.
    acap : ndarray, shape (N - 1,)
        Acceleration cap per interval [m/s^2].
    """
    dk_point = None if coupled else grid.dkappa_point
    all_caps = limits.speed_caps(grid.kappa_point, dk_point)
    if extra_cap is not None:  # a cap of the user's (desired speeds per segment), reported as v_max
        all_caps[0] = np.minimum(all_caps[0], np.asarray(extra_cap, dtype=float))
    which = np.argmin(all_caps, axis=0)
    cap = all_caps[which, np.arange(grid.n)]
    dk = np.abs(grid.dkappa)
    if coupled:
        acap = limits.accel_caps(np.where(dk > 0, 0.0, grid.kappa_abs_interval))
    else:
        b_hi = np.maximum(cap[:-1], cap[1:]) ** 2
        with np.errstate(invalid="ignore"):
            acap = limits.accel_caps(grid.kappa_abs_interval, np.where(dk > 0, dk * b_hi, 0.0))
    return cap, which, acap


def _check_caps(grid, limits, cap, which):
    bad = np.flatnonzero(cap < max(limits.v_min, 0.0) + (0.0 if limits.v_min > 0 else 1e-300))
    if bad.size:
        i = int(bad[0])
        raise InfeasibleError(
            f"no positive speed satisfies {CAP_NAMES[which[i]]} at s = {grid.s[i]:.4g} m "
            f"(cap {cap[i]:.4g} m/s, v_min {limits.v_min:g} m/s)",
            s=float(grid.s[i]),
        )
    for name, v, i in (("v_start", limits.v_start, 0), ("v_end", limits.v_end, grid.n - 1)):
        if v > cap[i] * (1 + 1e-12):
            raise InfeasibleError(
                f"{name} = {v:g} m/s exceeds the cap {cap[i]:.4g} m/s ({CAP_NAMES[which[i]]}) at s = {grid.s[i]:.4g} m",
                s=float(grid.s[i]),
            )


def sweep(grid: Grid, limits: ProfileLimits, extra_cap=None) -> Profile:
    """Time-optimal profile on ``grid`` under caps and acceleration limits (exact).

    Parameters
    ----------
    grid : Grid
        Knot-aware grid.
    limits : ProfileLimits
        Limits; ``jerk_max`` must be ``None`` (use the CasADi solver for jerk).
    extra_cap : ndarray, shape (N,), optional
        A further speed cap per grid point [m/s].

    Returns
    -------
    Profile

    Raises
    ------
    InfeasibleError
        A boundary speed above its cap, a cap below ``v_min``, or a start
        speed too high to brake for a cap ahead (or an end speed out of reach).
    """
    t0 = time.perf_counter()
    cap, which, acap = caps_on_grid(grid, limits, extra_cap)
    _check_caps(grid, limits, cap, which)
    s = grid.s
    ds = np.diff(s)
    two_a_ds = (2.0 * acap * ds).tolist()
    bcap = (cap * cap).tolist()
    n = grid.n
    b = list(bcap)
    b[0] = min(b[0], limits.v_start**2)
    b[-1] = min(b[-1], limits.v_end**2)
    for i in range(n - 1):  # accelerate as hard as allowed
        reach = b[i] + two_a_ds[i]
        if reach < b[i + 1]:
            b[i + 1] = reach
    if b[-1] < limits.v_end**2 * (1 - 1e-12):
        raise InfeasibleError(
            f"v_end = {limits.v_end:g} m/s cannot be reached at s = {s[-1]:.4g} m "
            f"(at most {np.sqrt(b[-1]):.4g} m/s with the acceleration limit)",
            s=float(s[-1]),
        )
    for i in range(n - 2, -1, -1):  # brake as late as allowed
        reach = b[i + 1] + two_a_ds[i]
        if reach < b[i]:
            b[i] = reach
    if b[0] < limits.v_start**2 * (1 - 1e-12):
        # Find the first cap the start speed cannot brake for.
        bf = limits.v_start**2 - np.concatenate([[0.0], np.cumsum(two_a_ds)])
        k = int(np.argmax(bf > np.asarray(bcap) * (1 + 1e-12)))
        raise InfeasibleError(
            f"v_start = {limits.v_start:g} m/s cannot brake for the cap {cap[k]:.4g} m/s "
            f"({CAP_NAMES[which[k]]}) at s = {s[k]:.4g} m",
            s=float(s[k]),
        )
    b = np.asarray(b)
    v = np.sqrt(b)
    a = np.diff(b) / (2.0 * ds)
    t = np.concatenate([[0.0], np.cumsum(interval_times(s, v))])
    stats = {"time_s": time.perf_counter() - t0, "grid": n}
    active = label_active(grid, limits, v, a, extra_cap=extra_cap, caps=(cap, which, acap))
    # On clothoids the coupled kappa' v^2 + kappa a is bounded conservatively: where that bound binds,
    # the profile is feasible but not proved optimal.
    status = (
        "feasible (conservative on clothoids: the NLP is the reference)"
        if conservative_binds(grid, limits, v, a, extra_cap, caps=(cap, which, acap))
        else "optimal"
    )
    return Profile(s=s, v=v, a=a, t=t, active=active, limits=limits, solver="sweep", stats=stats, status=status)


def conservative_binds(
    grid: Grid, limits: ProfileLimits, v: np.ndarray, a: np.ndarray, extra_cap=None, rtol: float = 1e-6, caps=None
) -> bool:
    """Whether the sweep's conservative clothoid bound (see :func:`caps_on_grid`) binds on the profile ``(v, a)``.

    It binds where the cap ``alpha_dkappa`` is reached, or where a clothoid interval (whose
    acceleration cap the coupling lowered) accelerates or brakes at that cap. Where it binds
    nowhere, the sweep's profile is the time-optimal one of the exact problem too.
    """
    clo = np.asarray(grid.dkappa) != 0
    if limits.alpha_max is None or not np.any(clo):
        return False
    cap, which, acap = caps_on_grid(grid, limits, extra_cap)
    k = CAP_NAMES.index("alpha_dkappa")
    at_cap = (which == k) & (v >= cap * (1 - rtol)) & np.isfinite(cap)
    at_acc = clo & np.isfinite(acap) & (np.abs(a) >= acap * (1 - rtol))
    return bool(np.any(at_cap) or np.any(at_acc))


def label_active(
    grid: Grid,
    limits: ProfileLimits,
    v: np.ndarray,
    a: np.ndarray,
    rtol: float = 1e-6,
    extra_cap=None,
    coupled: bool = False,
    caps=None,
) -> tuple:
    """Name the binding constraint at each grid point (``coupled``: the NLP's caps, see :func:`caps_on_grid`).

    A point is at its speed cap (the cap's name) if ``v >= cap (1 - rtol)`` and ``v > 0``; else ``"start"`` or
    ``"end"`` at the ends; else ``"accel"`` if the interval before it accelerates at its cap, ``"brake"`` if the
    interval after it brakes at its cap; else ``"free"``. ``caps``: :func:`caps_on_grid` of the same arguments,
    when the caller has it.
    """
    cap, which, acap = caps_on_grid(grid, limits, extra_cap, coupled=coupled) if caps is None else caps
    v, a = np.asarray(v, dtype=float), np.asarray(a, dtype=float)
    n = len(v)
    i = np.arange(n)
    acc = np.zeros(n, dtype=bool)
    brk = np.zeros(n, dtype=bool)
    with np.errstate(invalid="ignore"):
        at_cap = np.isfinite(cap) & (v >= cap * (1 - rtol)) & (v > 0)
        if n > 2:  # the inner points: the interval before (accel) and after (brake)
            acc[1:-1] = np.isfinite(acap[: n - 2]) & (a[: n - 2] >= acap[: n - 2] * (1 - rtol))
            brk[1:-1] = np.isfinite(acap[1 : n - 1]) & (a[1 : n - 1] <= -acap[1 : n - 1] * (1 - rtol))
    code = np.select([i == 0, i == n - 1, acc, brk], [0, 1, 2, 3], 4)
    code = np.where(at_cap, len(_LABELS) + np.asarray(which), code)
    table = _LABELS + tuple(CAP_NAMES)
    return tuple(table[c] for c in code.tolist())


_LABELS = ("start", "end", "accel", "brake", "free")
