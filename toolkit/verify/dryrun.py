"""The dry run of a fleet's coordination under perfect tracking, and the tracking tubes from (19).

Every robot's reference clock is advanced with the coordination penalties computed on the
references themselves: the paper's feedback penalties (29)-(31) at the reference poses, or the
planned rate table (:mod:`toolkit.fleet.planning.planned`). No controller is needed; the recurrence is the
fleet loop's own (``tau_{k+1} = tau_k + P_k run_k``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from toolkit.fleet.stages.coordination import NeighbourList, RulePriorities, coordination_penalty, rule_lower
from toolkit.model.unicycle import tracking_error

__all__ = [
    "between_samples",
    "DryRun",
    "tube_radius",
    "tracking_tubes",
    "theta_tube",
    "dry_run_feedback",
    "dry_run_planned",
    "plan_for",
    "tie_ranks",
    "HELD",
]


# A robot whose clock runs below this rate is "held" (the penalty creeps toward 0, never reaches it).
HELD = 0.05


@dataclass(frozen=True)
class DryRun:
    """Reference clocks under perfect tracking.

    Attributes
    ----------
    t : ndarray, shape (K + 1,)
    s, tau : ndarray, shape (K + 1, n)
        Arc length and clock of every reference [m, s].
    rates : ndarray, shape (K, n)
        Clock rate (penalty product) during each sample.
    decisions : tuple
        Priority decisions ``(time, lower, higher, rule)``.
    wait_for : tuple of (int, int)
        At the end: ``(i, j)`` when robot i is held by robot j.
    """

    t: np.ndarray
    s: np.ndarray
    tau: np.ndarray
    rates: np.ndarray
    decisions: tuple = ()
    wait_for: tuple = ()


def between_samples(v_i, v_j, T: float):
    """``(v_i + v_j) T`` [m]: how much closer two references can come within one sample than at its ends (x2).

    On ``[t_k, t_k+1]`` the distance is at least ``(d_k + d_k+1 - (v_i + v_j) T) / 2``: each reference moves at
    most its speed times T. The safety analysis and the robust certificate both use this one term.

    Parameters
    ----------
    v_i, v_j : array_like
        The two references' speeds over the sample [m/s].
    T : float
        The sample time [s].

    Returns
    -------
    ndarray
        ``(v_i + v_j) T`` [m], broadcast over the inputs.
    """
    return (np.asarray(v_i) + np.asarray(v_j)) * T


def tube_radius(V0, k_y: float, k_xy: float):
    """Position tube from (19): ``rho = sqrt((1 + V0 k_xy / k_y)^2 - 1) / k_xy`` [m].

    The inverse of (19) at theta_e = 0, written ``sqrt(u (2 + u)) / k_xy`` with ``u = V0 k_xy / k_y`` so that
    a small ``V0`` keeps its digits (the oracle of tests/test_certificate_oracle.py found the loss).

    Parameters
    ----------
    V0 : array_like
        Level of the Lyapunov function (19), ``>= 0`` (dimensionless: ``k_y / k_xy`` [rad] times a number,
        plus ``theta_e^2 / 2`` [rad^2]).
    k_y : float
        Gain of (15) [rad/m], > 0.
    k_xy : float
        Gain of (15) [1/m], > 0.

    Returns
    -------
    ndarray, shape like ``V0``
        Largest ``|e_xy|`` [m] on the level set ``V <= V0``.
    """
    V0 = np.asarray(V0, dtype=float)
    u = V0 * k_xy / k_y
    return np.sqrt(u * (2 + u)) / k_xy  # (1 + u)^2 - 1 without the cancellation at small V0


def tracking_tubes(controller, references, initial_pose):
    """``(V0, rho, theta_bound)`` of every robot, shape (n,) each, from the controller's own ``lyapunov`` (19).

    Parameters
    ----------
    controller : Kostic2009-like
        A law with ``lyapunov(x_e, y_e, theta_e)`` and the gains ``k_y`` [rad/m], ``k_xy`` [1/m].
    references : toolkit.fleet.references.FleetReferences
        The robots' references; their start poses are used.
    initial_pose : tuple of 3 array_like, shape (n,) each
        The robots' poses ``(x, y, theta)`` at t = 0 [m, m, rad].

    Returns
    -------
    V0 : ndarray, shape (n,)
        The Lyapunov function (19) at the initial tracking error.
    rho : ndarray, shape (n,)
        Position tube radius :func:`tube_radius` [m]: ``|e_xy(t)| <= rho`` while ``V`` does not grow.
    theta_bound : ndarray, shape (n,)
        Heading tube :func:`theta_tube` [rad].
    """
    xr, yr, thr = references.start_poses()
    x0, y0, th0 = (np.asarray(a, dtype=float) for a in initial_pose)
    e = tracking_error(x0, y0, th0, xr, yr, thr)
    V0 = np.asarray(controller.lyapunov(*e), dtype=float)
    return V0, tube_radius(V0, float(controller.k_y), float(controller.k_xy)), theta_tube(V0)


def theta_tube(V0):
    """``|theta_e| <= sqrt(2 V0)`` [rad]: (19) at ``e_xy = 0`` with ``V <= V0``."""
    return np.sqrt(2 * np.asarray(V0, dtype=float))


def tie_ranks(names, tie_break):
    """Tie-break position of every robot (``tie_break`` names first, then file order)."""
    order = list(names) if tie_break is None else [str(n) for n in tie_break]
    pos = {n: k for k, n in enumerate(order)}
    return np.array([pos.get(n, len(order) + k) for k, n in enumerate(names)])


def _a_brake(references, fallback: float):
    """Largest |a| of each desired profile [m/s^2] (the acceleration its reference may use), else ``fallback``."""
    out = []
    for r in references.robots:
        a = float(np.max(np.abs(r.profile.a))) if len(r.profile.a) else 0.0
        out.append(a if a > 0 else fallback)
    return np.array(out)


def plan_for(setup):
    """The :class:`~toolkit.fleet.planning.planned.Plan` of a FleetSetup (tubes from its initial poses)."""
    from toolkit.fleet.planning.planned import plan

    _, rho, _ = tracking_tubes(setup.controller, setup.references, setup.initial_pose)
    return plan(
        setup.references,
        float(setup.diameter),
        rho,
        float(setup.sample_time),
        float(setup.duration),
        float(setup.gamma),
        _a_brake(setup.references, float(setup.a_ref_max)),
        tie_ranks(setup.references.names, setup.tie_break),
        ranks=None if setup.ranks is None else np.asarray(setup.ranks),
        faults=setup.faults,
    )


def _steps(k0, k1, T, start):
    """``clip(k T + T - start, 0, T)`` for the samples ``k0 <= k < k1``: how far each clock runs at rate 1 [s]."""
    ks = np.arange(k0, k1, dtype=float)[:, None]
    return np.clip(ks * T + T - start, 0.0, T)


def _clock_loop(refs, T, K, rate_of, free=None):
    """The clock recurrence ``tau_{k+1} = tau_k + P_k clip(t_k + T - start, 0, T)`` of every robot, from 0.

    ``rate_of(k, t, s) -> P_k`` gives the rates of one sample. ``free(k, tau) -> m``, when given, is the number
    of samples from ``k`` on whose rates ``rate_of`` would give as exactly 1 (no pair engaged): those advance
    in one step of arrays (the same sums in the same order: the values are those of the sample-by-sample loop).
    """
    n = refs.n
    S, TAU, R = np.empty((K + 1, n)), np.empty((K + 1, n)), np.empty((K, n))
    tau = np.zeros(n)
    start = refs.start_time
    k = 0
    while k < K:
        m = free(k, tau) if free is not None else 0
        if m:
            TAU[k] = tau
            TAU[k + 1 : k + m + 1] = _steps(k, k + m, T, start)
            np.cumsum(TAU[k : k + m + 1], axis=0, out=TAU[k : k + m + 1])  # sequential: tau + step, in order
            S[k : k + m] = refs.profile_at(TAU[k : k + m])[0]
            R[k : k + m] = 1.0
            tau = TAU[k + m].copy()
            k += m
            continue
        s, _, _ = refs.profile_at(tau)
        S[k], TAU[k] = s, tau
        f = rate_of(k, k * T, s)
        R[k] = f
        tau = tau + f * np.clip(k * T + T - start, 0.0, T)
        k += 1
    S[K], TAU[K] = refs.profile_at(tau)[0], tau
    return S, TAU, R


# Samples advanced at once when no pair is engaged (bounded so that a block's arrays stay small).
_BLOCK = 256
_BLOCK_ELEMENTS = 1 << 20
# Distance [m] by which a pair must clear the penalty's threshold gamma to count as free in a block: the block
# evaluates the poses on arrays of samples, which may round differently from the sample-by-sample loop.
_FREE_TOL = 1e-10


def _free_samples(refs, T, K, D, gamma, nbrs, rules, last):
    """``free(k, tau)`` of :func:`_clock_loop` for the feedback dry run: the samples from k with no engaged pair.

    A sample is free when no encounter is latched and every candidate pair has ``Delta_ij >= gamma + tol`` (29):
    every penalty is then 1, no rule is consulted (the latch stays empty) and the rate of every robot is exactly
    1. The neighbour list is updated as the loop updates it (rebuilt at the same samples, from the same poses);
    the last candidate pairs are left as the loop leaves them (penalties 1: nobody held).
    """
    n, start = refs.n, refs.start_time
    size = [4]  # the next block's length: doubled after a free block, back to 4 at an engaged sample

    def free(k, tau):
        if rules is not None and len(rules._keys):
            return 0  # an encounter is latched: the next sample decides with hysteresis
        B = int(min(size[0], K - k, max(1, _BLOCK_ELEMENTS // max(n, len(nbrs.i), 1))))
        taus = np.empty((B, n))
        taus[0] = tau
        taus[1:] = _steps(k, k + B - 1, T, start)
        np.cumsum(taus, axis=0, out=taus)
        s = refs.profile_at(taus)[0]
        x, y, _, _ = refs.pose_and_curvature(s)
        b, listed = 0, False
        while b < B:
            i, j, upto = _listed_pairs(refs, nbrs, x, y, s, b, B)
            if len(i):
                d = np.hypot(x[b:upto, i] - x[b:upto, j], y[b:upto, i] - y[b:upto, j]) - D
                busy = np.flatnonzero((d < gamma + _FREE_TOL).any(axis=1))
                if len(busy):
                    upto = b + int(busy[0])
                    listed = listed or upto > b
                    b = upto
                    break
                listed = True
            b = upto
        if listed:
            last.clear()  # the loop's last candidate pairs have penalties 1: nobody is held
        size[0] = min(2 * size[0], _BLOCK) if b == B else 4
        return b

    return free


def _listed_pairs(refs, nbrs, x, y, s, b, B):
    """The neighbour list's pairs at sample ``b`` of a block and the sample before which they stay the same.

    The list is updated as :meth:`~toolkit.fleet.stages.coordination.NeighbourList.update` would be at each
    sample: where some robot may have moved half the skin from the list's anchor, the update runs on the poses
    of the sample-by-sample loop (and rebuilds exactly when it would).
    """
    if refs.n < nbrs.brute:  # every pair, always
        i, j = nbrs.update(x[b], y[b])
        return i, j, B
    if nbrs._anchor is not None:
        ax, ay = nbrs._anchor
        d2 = (x[b:] - ax) ** 2 + (y[b:] - ay) ** 2
        moved = np.flatnonzero(d2.max(axis=1) >= (0.5 * nbrs.skin) ** 2 * (1 - 1e-9))
        if not len(moved) or moved[0] > 0:
            return nbrs.i, nbrs.j, (b + int(moved[0])) if len(moved) else B
    xe, ye, _, _ = refs.pose_and_curvature(s[b])  # the loop's own poses: the update decides as it would
    i, j = nbrs.update(xe, ye)
    return i, j, b + 1


def dry_run_feedback(setup) -> DryRun:
    """The paper's feedback coordination evaluated on the reference poses (perfect tracking)."""
    refs, D, gamma, T = setup.references, float(setup.diameter), float(setup.gamma), float(setup.sample_time)
    K = int(round(setup.duration / T))
    n = refs.n
    v_max = float(setup.controller.v_max)
    nbrs = NeighbourList(D + max(gamma, 2 * v_max * T) + 1e-9, skin=max(20 * v_max * T, 0.05 * D))
    rules = RulePriorities(refs.names, lane_width=D, tie_break=setup.tie_break) if setup.ranks is None else None
    ranks = None if setup.ranks is None else np.asarray(setup.ranks)
    last = {}

    def rate_of(k, t, s):
        if not setup.coordination:
            return np.ones(n)
        x, y, th, _ = refs.pose_and_curvature(s)
        i, j = nbrs.update(x, y)
        if not len(i):
            return np.ones(n)
        lower = (
            np.where(ranks[i] > ranks[j], i, j)
            if ranks is not None
            else rule_lower(rules, i, j, x, y, th, refs.length - s, t, D, gamma)
        )
        f, delta = coordination_penalty(x, y, D, gamma, i, j, lower, n)
        last.update(i=i, j=j, lower=lower, delta=delta)
        return f

    if setup.coordination:
        free = _free_samples(refs, T, K, D, gamma, nbrs, rules, last)
    else:
        free = lambda k, tau: K - k  # noqa: E731 - every rate is 1
    S, TAU, R = _clock_loop(refs, T, K, rate_of, free)
    wait = []
    if last:
        from toolkit.model.shaping import penalty

        held = penalty(last["delta"], gamma) < HELD
        for a, b, lo in zip(last["i"][held], last["j"][held], last["lower"][held]):
            wait.append((int(lo), int(b if lo == a else a)))
    return DryRun(np.arange(K + 1) * T, S, TAU, R, tuple(rules.decisions) if rules is not None else (), tuple(wait))


def dry_run_planned(setup, the_plan) -> DryRun:
    """The planned rate table applied to the reference clocks (exactly the loop's references)."""
    refs, T = setup.references, float(setup.sample_time)
    rates = the_plan.clock_rates
    K = rates.shape[0]
    # The rates are known before the run: the recurrence is one cumulative sum (the loop's sums, in its order).
    TAU = np.empty((K + 1, refs.n))
    TAU[0] = 0.0
    TAU[1:] = rates * _steps(0, K, T, refs.start_time)
    np.cumsum(TAU, axis=0, out=TAU)
    S = refs.profile_at(TAU)[0]
    R = np.array(rates, dtype=float)
    # Who waits for whom for good (the plan's table continued until nobody can move any more).
    wait = [(r, b) for r, by in the_plan.blocked_by.items() for b in by]
    return DryRun(np.arange(K + 1) * T, S, TAU, R, (), tuple(wait))


def _candidate_pairs(refs, D, rho, clearance, zones=None):
    """The pairs whose margins the analysis checks: every pair with a conflict zone, and every pair whose reach
    was capped at its depots' distance (:func:`toolkit.fleet.planning.zones.depot_caps`: not separated by
    construction)."""
    from toolkit.fleet.planning.planned import conflict_zones, sampling_step
    from toolkit.fleet.planning.zones import depot_caps

    h = sampling_step(float(np.sum(refs.length)))
    if zones is None:
        zones = conflict_zones(refs, D, rho, clearance, h)
    n = refs.n
    capped = {(k // n, k % n) for k in depot_caps(refs, D, rho, clearance, h)}
    return sorted({(z.i, z.j) for z in zones} | capped)


def _cycles(edges):
    """The strongly connected sets (more than one robot) of the wait-for graph: each holds a cycle.

    Tarjan's algorithm on the (few) edges, iterative; the sets are sorted, and listed by their smallest robot.
    """
    if not edges:
        return []
    succ = {}
    for u, w in edges:
        succ.setdefault(u, []).append(w)
        succ.setdefault(w, [])
    index, low, on, stack, out = {}, {}, set(), [], []
    for root in sorted(succ):
        if root in index:
            continue
        work = [(root, iter(succ[root]))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(succ[w])))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    u = stack.pop()
                    on.discard(u)
                    comp.append(u)
                    if u == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return sorted(out, key=lambda c: c[0])
