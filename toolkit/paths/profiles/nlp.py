"""A CasADi path-domain NLP for profiles with coupled constraints (jerk, smoothness).

Decision variables are ``b_i = v_i^2`` at the interior grid points; the
boundary values are parameters (``sqrt(b)`` has infinite slope at rest, so a
rest endpoint is data, never a variable). The acceleration on each interval,
``a_i = (b_{i+1} - b_i) / (2 ds_i)``, is linear in ``b``; the time is
``sum 2 ds_i / (sqrt(b_i) + sqrt(b_{i+1}))``. Jerk is measured between the
constant accelerations of neighbouring intervals over the time between their
midpoints. The angular acceleration along the path, ``kappa' b + kappa a``, is
affine in ``s`` on each interval (``b`` linear, ``kappa`` affine, ``a`` constant),
so ``|kappa' b + kappa a| <= alpha_max`` at both ends of every interval is exact;
on clothoids it is the coupled constraint the sweep can only bound
conservatively, so there the NLP is the reference. The problem is built once per grid size and re-solved with new
parameters and bounds, so a second path of the same size costs only the solve.
"""

from __future__ import annotations

import time

import numpy as np

from toolkit.errors import InfeasibleError
from toolkit.paths.profiles.grid import Grid
from toolkit.paths.profiles.limits import ProfileLimits
from toolkit.paths.profiles.result import Profile, interval_times
from toolkit.paths.profiles.sweep import caps_on_grid, label_active, sweep

__all__ = ["PathDomainNLP", "solve_nlp"]

# Interior speeds stay above this [m/s] so that sqrt(b) is smooth at the solution.
_B_FLOOR = 1e-10


class PathDomainNLP:
    """A compiled path-domain NLP for one grid size.

    Parameters
    ----------
    n : int
        Number of grid points.
    jerk : bool
        Whether the jerk constraints are part of the problem.
    warm : bool
        Tune Ipopt for a start near the solution (the sweep's profile): a small
        initial barrier and bound pushes, which cut the iterations from ~15 to ~5.
    coupled : bool
        Tune Ipopt for a binding clothoid coupling ``kappa' b + kappa a`` (the sweep's start is
        then conservative, not near the solution): Mehrotra's predictor-corrector, constant
        constraint Jacobian (the constraints are linear in ``b``); ~10 iterations instead of ~40.
    """

    def __init__(self, n: int, jerk: bool, warm: bool = True, coupled: bool = False):
        import casadi as ca

        t0 = time.perf_counter()
        self.n, self.jerk, self.warm = n, jerk, warm
        m = n - 1
        x = ca.SX.sym("b", n - 2)
        ds = ca.SX.sym("ds", m)
        b0, bn, jmax, w = ca.SX.sym("b0"), ca.SX.sym("bn"), ca.SX.sym("jmax"), ca.SX.sym("w")
        ks, ke, dk = ca.SX.sym("ks", m), ca.SX.sym("ke", m), ca.SX.sym("dk", m)
        b = ca.vertcat(b0, x, bn)
        r = ca.sqrt(b)
        dt = 2 * ds / (r[:-1] + r[1:])
        a = (b[1:] - b[:-1]) / (2 * ds)
        da = a[1:] - a[:-1]
        f = ca.sum1(dt) + w * ca.sumsqr(da)
        g = [a, ks * a + dk * b[:-1], ke * a + dk * b[1:]]
        if jerk:
            half = 0.5 * (dt[:-1] + dt[1:])
            g += [da - jmax * half, -da - jmax * half]
        p = ca.vertcat(ds, b0, bn, jmax, w, ks, ke, dk)
        opts = {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.sb": "yes",
            "ipopt.tol": 1e-10,
            "calc_lam_p": False,
            "ipopt.constr_viol_tol": 1e-12,
            "ipopt.bound_relax_factor": 0.0,
            "ipopt.acceptable_tol": 1e-8,
            "ipopt.max_iter": 3000,
        }
        if coupled:
            opts.update(
                {"ipopt.mehrotra_algorithm": "yes", "ipopt.jac_c_constant": "yes", "ipopt.jac_d_constant": "yes"}
            )
        elif warm:
            opts.update(
                {
                    "ipopt.warm_start_init_point": "yes",
                    "ipopt.mu_init": 1e-6,
                    "ipopt.warm_start_bound_push": 1e-9,
                    "ipopt.warm_start_mult_bound_push": 1e-9,
                    "ipopt.warm_start_slack_bound_push": 1e-9,
                }
            )
        self.solver = ca.nlpsol("profile_nlp", "ipopt", {"x": x, "p": p, "f": f, "g": ca.vertcat(*g)}, opts)
        self.build_time = time.perf_counter() - t0

    def solve(self, grid: Grid, limits: ProfileLimits, smooth: float = 0.0, warm: np.ndarray | None = None):
        """Solve for ``b`` on ``grid``; returns ``(b, status, solve_time)``."""
        cap, _, acap = caps_on_grid(grid, limits, coupled=True)
        ds = np.diff(grid.s)
        b0, bn = limits.v_start**2, limits.v_end**2
        jmax = limits.jerk_max if limits.jerk_max is not None else 0.0
        m = self.n - 1
        big = 1e20
        ubx = np.minimum(cap[1:-1] ** 2, big)
        lbx = np.full(self.n - 2, _B_FLOOR)
        ac = np.where(np.isfinite(acap), acap, big)
        al = np.full(m, big if limits.alpha_max is None else limits.alpha_max)
        lbg = [-ac, -al, -al]
        ubg = [ac, al, al]
        if self.jerk:
            lbg += [np.full(m - 1, -big)] * 2
            ubg += [np.zeros(m - 1)] * 2
        x0 = np.clip(warm if warm is not None else 0.5 * ubx, lbx, ubx)
        t0 = time.perf_counter()
        sol = self.solver(
            x0=x0,
            p=np.concatenate([ds, [b0, bn, jmax, smooth], grid.kappa_start, grid.kappa_end, grid.dkappa]),
            lbx=lbx,
            ubx=ubx,
            lbg=np.concatenate(lbg),
            ubg=np.concatenate(ubg),
        )
        dt = time.perf_counter() - t0
        status = self.solver.stats()["return_status"]
        self.iterations = int(self.solver.stats().get("iter_count", -1))
        b = np.concatenate([[b0], np.asarray(sol["x"]).ravel(), [bn]])
        return b, status, dt


_CACHE: dict[tuple[int, bool, bool], PathDomainNLP] = {}


def solve_nlp(grid: Grid, limits: ProfileLimits, smooth: float = 0.0) -> Profile:
    """Solve the path-domain NLP on ``grid`` (built once per grid size, then cached).

    Parameters
    ----------
    grid : Grid
        Knot-aware grid.
    limits : ProfileLimits
        Limits, including ``jerk_max`` if any.
    smooth : float
        Weight [s^5/m^2] of the sum of squared acceleration changes added to the time.

    Returns
    -------
    Profile

    Raises
    ------
    InfeasibleError
        Infeasible caps or boundary speeds (from the sweep's checks), or an Ipopt failure.
    """
    relaxed = ProfileLimits(**{**limits.to_dict(), "jerk_max": None})
    warm = sweep(grid, relaxed)  # raises the sweep's clear infeasibility messages
    jerk = limits.jerk_max is not None
    coupled = limits.alpha_max is not None and bool(np.any(grid.dkappa != 0)) and not jerk
    key = (grid.n, jerk, coupled)
    built = key not in _CACHE
    if built:
        # The sweep's profile is optimal without jerk or clothoid coupling, so Ipopt's warm-start tuning pays;
        # otherwise that start is infeasible (jerk) or conservative (clothoids) and a default start is faster.
        _CACHE[key] = PathDomainNLP(grid.n, jerk, warm=not (jerk or coupled), coupled=coupled)
    nlp = _CACHE[key]
    b, status, solve_time = nlp.solve(grid, limits, smooth=smooth, warm=warm.v[1:-1] ** 2)
    if status not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
        raise InfeasibleError(f"Ipopt failed: {status} (grid {grid.n} points, {limits})")
    cap, _, acap = caps_on_grid(grid, limits, coupled=True)
    b = np.clip(b, 0.0, cap**2)  # remove solver round-off above a cap
    v = np.sqrt(b)
    ds = np.diff(grid.s)
    a = np.diff(b) / (2.0 * ds)
    t = np.concatenate([[0.0], np.cumsum(interval_times(grid.s, v))])
    active = list(label_active(grid, limits, v, a, coupled=True))
    if jerk:
        dt = np.diff(t)
        jerk_val = np.diff(a) / (0.5 * (dt[:-1] + dt[1:]))
        for i in np.flatnonzero(np.abs(jerk_val) >= limits.jerk_max * (1 - 1e-5)) + 1:
            if active[i] == "free":
                active[i] = "jerk"
    stats = {
        "build_time_s": nlp.build_time if built else 0.0,
        "solve_time_s": solve_time,
        "grid": grid.n,
        "ipopt_status": status,
        "ipopt_iterations": nlp.iterations,
    }
    return Profile(
        s=grid.s,
        v=v,
        a=a,
        t=t,
        active=tuple(active),
        limits=limits,
        solver="casadi",
        status="optimal" if status == "Solve_Succeeded" else status,
        stats=stats,
    )
