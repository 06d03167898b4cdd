"""The profile planner: :func:`plan_profile` picks the solver, cuts a path at its turns on the spot and joins the
pieces in time.

The exact sweep runs when only speed caps and acceleration limits are active, the CasADi path-domain NLP when a
coupled constraint (jerk) or a smoothness term is asked for. Each moving stretch is profiled from rest to rest (the
ends of the path keep ``v_start``/``v_end``), each turn is timed by :func:`~toolkit.paths.profiles.turns.turn_profile`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from toolkit.errors import InfeasibleError, ParameterError, fmt
from toolkit.paths.chain import Path
from toolkit.paths.profiles.grid import knot_grid
from toolkit.paths.profiles.limits import ProfileLimits
from toolkit.paths.profiles.nlp import solve_nlp
from toolkit.paths.profiles.result import Profile
from toolkit.paths.profiles.sweep import sweep
from toolkit.paths.profiles.turns import turn_profile

__all__ = ["plan_profile"]


def plan_profile(
    path: Path, limits: ProfileLimits, solver: str = "auto", grid: int = 500, smooth: float = 0.0, speeds=None
) -> Profile:
    """The fastest profile along ``path`` within ``limits``.

    Parameters
    ----------
    path : Path
        The path (turns on the spot included).
    limits : ProfileLimits
        Limits of the profile; turns take ``turn_rate`` and ``turn_accel`` from it.
    solver : {"auto", "sweep", "casadi"}
        ``auto`` takes the sweep unless a jerk limit or smoothing needs the NLP, or the sweep's
        conservative bound of the clothoid coupling ``kappa' v^2 + kappa a`` binds (then the NLP,
        the reference there, is solved from the sweep's profile).
    grid : int
        Target number of grid points (a point on every knot is added).
    smooth : float
        Weight of the smoothness term (NLP only).
    speeds : sequence of float, optional
        A speed cap per moving segment (lines, arcs, clothoids; turns excluded) [m/s],
        at a knot the lower of the two (sweep only).

    Returns
    -------
    Profile
    """
    moving = [seg for seg in path.segments if seg.length > 0]
    if speeds is not None and len(speeds) != len(moving):
        raise ParameterError(
            f"speeds: must give one speed per line/arc/clothoid ({len(moving)}), got {fmt(list(speeds))}"
        )
    if not path.has_turns:
        return _plan_moving(path, limits, solver, grid, smooth, speeds)
    items = path.stretches()
    if limits.v_start > 0 and items[0][0] == "turn":
        raise InfeasibleError(
            f"v_start = {limits.v_start:g} m/s: the path starts with a turn on the spot (needs 0)", s=0.0
        )
    if limits.v_end > 0 and items[-1][0] == "turn":
        raise InfeasibleError(
            f"v_end = {limits.v_end:g} m/s: the path ends with a turn on the spot (needs 0)", s=path.length
        )
    pieces, used, solvers, statuses = [], 0, [], []
    for k, (kind, s0, what) in enumerate(items):
        if kind == "move":
            sub = replace(
                limits, v_start=limits.v_start if k == 0 else 0.0, v_end=limits.v_end if k == len(items) - 1 else 0.0
            )
            m = len(what.segments)
            sp = None if speeds is None else list(speeds)[used : used + m]
            used += m
            n_k = max(3, int(round(grid * what.length / path.length)))
            prof = _plan_moving(what, sub, solver, n_k, smooth, sp)
            pieces.append((s0 + prof.s, prof.v, prof.a, prof.t, None, prof.active))
            solvers.append(prof.solver)
            statuses.append(prof.status)
        else:
            # The heading of the path at s0 is past every turn there: count the later ones of a run of turns.
            later = 0.0
            for kind2, _, ang in items[k + 1 :]:
                if kind2 != "turn":
                    break
                later += ang
            t, psi, w, alpha = turn_profile(what, limits.turn_rate, limits.turn_accel, limits.omega_max)
            P = len(t)
            pieces.append((np.full(P, s0), np.zeros(P), np.zeros(P - 1), t, (psi - later, w, alpha), ("turn",) * P))
    # The turns are time-optimal in closed form: the whole is as good as its moving stretches.
    status = next((st for st in statuses if st != "optimal"), "optimal")
    return _join(pieces, limits, "+".join(sorted(set(solvers))) + "+turns", status)


def _plan_moving(path, limits, solver, grid, smooth, speeds):
    g = knot_grid(path, grid)
    needs_nlp = limits.jerk_max is not None or smooth > 0
    auto = solver == "auto"
    if auto:
        solver = "casadi" if needs_nlp else "sweep"
    if speeds is not None:
        if solver != "sweep" or needs_nlp:
            raise ParameterError(f"solver: per-segment speeds need the sweep, got {fmt(solver)}")
        seg = path.segment_index(g.s)
        sp = np.asarray(speeds, dtype=float)
        cap = sp[seg]
        at_knot = np.isin(g.s, path.knots[1:-1])
        cap = np.where(at_knot, np.minimum(cap, sp[np.clip(seg - 1, 0, None)]), cap)
        return sweep(g, limits, extra_cap=cap)
    if solver == "sweep":
        if needs_nlp:
            what = "jerk_max" if limits.jerk_max is not None else "smooth"
            raise ParameterError(f"solver: 'sweep' cannot honour {what}; use --solver casadi")
        prof = sweep(g, limits)
        if auto and prof.status != "optimal":  # the conservative clothoid bound binds: the NLP is the reference
            return solve_nlp(g, limits)
        return prof
    if solver == "casadi":
        return solve_nlp(g, limits, smooth=smooth)
    raise ParameterError(f"solver: must be 'auto', 'sweep' or 'casadi', got {fmt(solver)}")


def _join(pieces, limits, solver, status):
    """Concatenate pieces in time; at a junction the later piece's first point is kept (same s, v = 0)."""
    S, V, A, T, PSI, W, AL, ACT = [], [], [], [], [], [], [], []
    t_off = 0.0
    for j, (s, v, a, t, spin, act) in enumerate(pieces):
        n = len(s)
        psi, w, al = spin if spin is not None else (np.zeros(n), np.zeros(n), np.zeros(n - 1))
        if j > 0:  # drop the previous piece's last point
            for arr in (S, V, T, PSI, W, ACT):
                arr[-1] = arr[-1][:-1]
        S.append(s), V.append(v), A.append(a), T.append(t + t_off), PSI.append(psi), W.append(w), AL.append(al)
        ACT.append(tuple(act))
        t_off += float(t[-1])
    cat = np.concatenate
    return Profile(
        s=cat(S),
        v=cat(V),
        a=cat(A),
        t=cat(T),
        active=tuple(x for a in ACT for x in a),
        limits=limits,
        solver=solver,
        status=status,
        stats={"pieces": len(pieces)},
        psi=cat(PSI),
        w=cat(W),
        alpha=cat(AL),
    )
