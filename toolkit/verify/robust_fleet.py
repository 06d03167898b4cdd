"""The robust certificate of a planned fleet: robust tubes (:mod:`toolkit.verify.robust`) on the plan, and margins.

Planned mode fixes every reference before the run, so the robust tube of each robot is a function of its own
reference only. The certificate: every pair keeps ``|p_ref,i - p_ref,j| >= D + rho_i(t) + rho_j(t)`` on every
sample interval (the distance at both ends and the between-samples bound ``(d_k + d_k+1 - (v_i + v_j) T) / 2``
of :func:`toolkit.verify.dryrun.between_samples`), with ``rho_i`` the robust tube at the interval's end.

The pairs are those whose paths come within reach with the *largest* robust tube of the horizon (the plan's zones
are built with the nominal tubes; a pair outside the robust reach cannot meet). The plan itself is the nominal one:
its clearances are not rebuilt with the robust tubes (a bound over the whole horizon would do it, not done here),
so the certificate checks the plan, it does not shape it. Horizon: the run's duration.

Margins (bisection, the plan fixed): the largest ``eps_p`` at the declared ``eps_theta`` and delay, the largest
``eps_theta`` at the declared ``eps_p`` and delay, the largest delay at the declared noise. The largest T needs a
new plan per T and is not computed.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from toolkit.verify.robust import LawBounds, MeasurementBound, ReferenceIntervals, rho_of, robust_tube
from toolkit.verify.robust_strict import best_strict_tube

__all__ = ["RobustStatus", "RobustCertificate", "fleet_intervals", "robust_certificate"]


class RobustStatus(str, Enum):
    """The robust verdict; the values are the user's messages."""

    CERTIFIED = "certified for the sampled-data loop with bounded measurement error and latency"
    NOT_CERTIFIED = "not certified for the sampled-data loop"
    NOT_COVERED = "not covered by the robust certificate"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class RobustCertificate:
    """The robust certificate of a planned fleet.

    Attributes
    ----------
    status : RobustStatus
    reason : str
        What broke (the pair and time, a robot whose tube is unbounded) or what is not covered.
    bound : MeasurementBound
        The measurement bound certified against.
    V_bar_max, rho_max, theta_bar_max : dict
        Per robot: the robust tube's largest V (19), position radius [m] and heading bound [rad].
    smallest_margin : float or None
        ``min (distance - D - rho_i - rho_j)`` over the pairs and intervals [m].
    margins : dict
        ``eps_p`` [m], ``eps_theta`` [rad], ``delay`` [samples]: the largest values still certified (None: not
        certified even at 0; the bisection's lower end otherwise).
    horizon : float
        The run's duration [s].
    """

    status: RobustStatus
    reason: str
    bound: MeasurementBound
    V_bar_max: dict
    rho_max: dict
    theta_bar_max: dict
    smallest_margin: float | None
    margins: dict
    horizon: float

    def to_dict(self) -> dict:
        """JSON-ready form."""

        def r(d):
            return {k: (None if not np.isfinite(v) else round(float(v), 9)) for k, v in d.items()}

        return {
            "status": self.status.name.lower(),
            "message": self.status.value,
            "reason": self.reason,
            "bound": {"eps_p": self.bound.eps_p, "eps_theta": self.bound.eps_theta, "delay": int(self.bound.delay)},
            "horizon": self.horizon,
            "tubes": {
                "V_bar_max": r(self.V_bar_max),
                "rho_max": r(self.rho_max),
                "theta_bar_max": r(self.theta_bar_max),
            },
            "smallest_margin": self.smallest_margin,
            "margins": self.margins,
        }


def fleet_intervals(setup, dry) -> ReferenceIntervals:
    """The planned references on each sample interval, with bounds of their change within it.

    ``v_ref(t) = P_k v_des(tau(t))`` with ``d tau / dt = P_k``, so ``|v_ref(t) - v_ref,k| <= P_k^2 a_max T``
    (``a_max`` the largest |a| of the profile pieces the interval spans; all of them when it spans more than two).
    ``omega_ref = kappa(s) v_ref``: within one path segment kappa is affine in s, so
    ``|kappa(s) - kappa_k| <= |kappa_k+1 - kappa_k|``; across a knot the path's curvature range (lines, arcs and
    clothoids: kappa is affine per segment, so its extremes are at the knots); where a turn on the spot runs,
    ``|omega_ref(t) - omega_ref,k| <= |omega_ref,k| + omega_max`` (Theorem 1's hypothesis |omega_ref| < omega_max).
    """
    refs, T = setup.references, float(setup.sample_time)
    K = dry.rates.shape[0]
    P = dry.rates
    started = dry.t[:K, None] >= refs.start_time[None, :]
    s0, x, y, th, vd, wd = refs.state_at(dry.tau[:K])
    v = np.where(started, vd * P, 0.0)
    w = np.where(started, wd * P, 0.0)
    # |dv_des/dtau| on [tau_k, tau_k+1]: the profile's |a| of the pieces it spans (two at most: both ends' |a|)
    a_end = np.zeros_like(v)
    for r, rob in enumerate(refs.robots):
        pt, pa = rob.profile.t, np.abs(np.append(rob.profile.a, 0.0))
        i0 = np.clip(np.searchsorted(pt, dry.tau[:K, r], side="right") - 1, 0, len(pa) - 1)
        i1 = np.clip(np.searchsorted(pt, dry.tau[1 : K + 1, r], side="right") - 1, 0, len(pa) - 1)
        whole = float(pa.max()) if len(pa) else 0.0
        a_end[:, r] = np.where(i1 - i0 <= 1, np.maximum(pa[i0], pa[i1]), whole)
    dv = P**2 * a_end * T
    s_end = np.clip(dry.s[1 : K + 1], 0.0, refs.length)
    s_beg = np.clip(dry.s[:K], 0.0, refs.length)
    k0, k1 = refs.curvature(s_beg), refs.curvature(s_end)
    kap = np.maximum(np.abs(k0), np.abs(k1))
    dw = kap * dv + np.abs(k1 - k0) * (np.abs(v) + dv)
    crosses = np.zeros_like(v, dtype=bool)
    spins = np.zeros_like(v, dtype=bool)
    k_range, k_top = np.zeros(refs.n), np.zeros(refs.n)
    for r, rob in enumerate(refs.robots):
        kn = rob.path.knots
        crosses[:, r] = np.searchsorted(kn, s_beg[:, r], side="right") != np.searchsorted(kn, s_end[:, r], side="left")
        ks = np.concatenate([rob.path.curvature(kn, side="right"), rob.path.curvature(kn, side="left")])
        k_range[r], k_top[r] = float(np.ptp(ks)), float(np.max(np.abs(ks)))
        if rob.profile.has_turns:
            _, spin0 = rob.profile.turn_at(dry.tau[:K, r])
            _, spin1 = rob.profile.turn_at(dry.tau[1 : K + 1, r])
            spins[:, r] = (spin0 != 0) | (spin1 != 0)
    # across a knot: |kappa(s) v(s) - kappa_k v_k| <= (max - min kappa of the path) v_k + max |kappa| dv
    dw = np.where(crosses, k_range[None, :] * np.abs(v) + k_top[None, :] * dv, dw)
    w_max = float(setup.controller.omega_max)
    dw = np.where(spins & started, np.abs(w) + w_max, dw)
    return ReferenceIntervals(T, v, w, np.where(started, dv, 0.0), dw)


def _pair_data(setup, dry, rho_cap):
    """Pairs within reach at the tube ``rho_cap`` (n,), their distances (K + 1, m) and between-samples drop (K, m)."""
    from toolkit.fleet.planning.planned import zone_clearance
    from toolkit.verify.dryrun import _candidate_pairs, between_samples

    refs, D, T = setup.references, float(setup.diameter), float(setup.sample_time)
    v_top = np.array([float(np.max(r.profile.v)) for r in refs.robots])
    pairs = _candidate_pairs(refs, D, rho_cap, zone_clearance(v_top, T), None)
    if not pairs:
        return [], None, None
    pi, pj = np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
    x, y, _, _ = refs.pose_and_curvature(np.clip(dry.s, 0.0, refs.length))
    d = np.hypot(x[:, pi] - x[:, pj], y[:, pi] - y[:, pj])
    speed = dry.rates * v_top[None, :]
    lb = 0.5 * (d[:-1] + d[1:] - between_samples(speed[:, pi], speed[:, pj], T))
    return pairs, np.minimum(np.minimum(d[:-1], d[1:]), lb), (pi, pj)


def robust_certificate(setup, dry, bound: MeasurementBound, rho_cap: float = 0.25, steps: int = 12, strict=False):
    """The robust certificate of a planned fleet's dry run (module docstring).

    Parameters
    ----------
    setup : FleetSetup
        A planned fleet (its plan gave ``dry``).
    dry : DryRun
        The planned dry run (:func:`toolkit.verify.dryrun.dry_run_planned`).
    bound : MeasurementBound
        The measurement bound to certify against.
    rho_cap : float
        Pairs are those within reach with tubes of ``rho_cap`` [m]; a larger robust tube is not certified.
    steps : int
        Bisection steps per margin.
    strict : bool
        Also compute the strict tube of each robot (:func:`toolkit.verify.robust_strict.best_strict_tube`) and
        keep, per interval, the smaller of the two bounds (off by default: on paper-exp2 it changes no verdict
        or margin and costs 7x the time, see docs/coordination.md).

    Returns
    -------
    RobustCertificate
    """
    law = LawBounds.from_controller(setup.controller)
    refs = fleet_intervals(setup, dry)
    from toolkit.verify.dryrun import tracking_tubes

    V0, _, _ = tracking_tubes(setup.controller, setup.references, setup.initial_pose)
    names = setup.references.names
    D = float(setup.diameter)
    cap = np.full(len(names), rho_cap)
    pairs, dist, idx = _pair_data(setup, dry, cap)

    def evaluate(b: MeasurementBound):
        tube = robust_tube(law, b, refs, V0)
        rho = np.where(np.isfinite(tube.rho), tube.rho, np.inf)
        rho = np.vstack([rho[:1], rho[1:]])
        ok = np.array([s.name == "BOUNDED" for s in tube.status])
        if strict:  # the strict U tube (toolkit.verify.robust_strict): both are bounds, keep the smaller
            for r in range(len(names)):
                st = best_strict_tube(law, b, refs, r, float(V0[r]))
                if st.bounded:
                    rho[1:, r] = np.where(ok[r], np.minimum(rho[1:, r], st.rho), st.rho)
                    ok[r] = True
        if not ok.all():
            bad = [f"robot {names[r]}: {s}" for r, s in enumerate(tube.status) if not ok[r]]
            return tube, None, "; ".join(bad)
        if np.max(rho) > rho_cap:
            r = int(np.argmax(np.max(rho, axis=0)))
            return tube, None, f"robot {names[r]}: robust tube {float(np.max(rho[:, r])):.4f} m > {rho_cap:g} m"
        if not pairs:
            return tube, None, ""
        pi, pj = idx
        marg = dist - D - rho[1:, pi] - rho[1:, pj]
        m = float(np.min(marg))
        if m < 0:
            k, c = np.unravel_index(int(np.argmin(marg)), marg.shape)
            why = (
                f"robots {names[pi[c]]} and {names[pj[c]]} at t = {k * refs.T:.2f} s: reference gap "
                f"{float(dist[k, c] - D):.4f} m < rho + rho = {float(rho[k + 1, pi[c]] + rho[k + 1, pj[c]]):.4f} m"
            )
            return tube, m, why
        return tube, m, ""

    tube, m, why = evaluate(bound)
    ok = why == ""

    def largest(make, hi, integer=False):
        if evaluate(make(0))[2]:
            return None
        lo = 0
        top = hi
        while not evaluate(make(top))[2] and top < 1e3 * hi:  # not broken yet: look further
            lo, top = top, 2 * top
        for _ in range(steps if not integer else 12):
            mid = (lo + top) // 2 if integer else 0.5 * (lo + top)
            if integer and mid == lo:
                break
            if evaluate(make(mid))[2]:
                top = mid
            else:
                lo = mid
        return int(lo) if integer else round(float(lo), 9)

    margins = {
        "eps_p": largest(lambda e: MeasurementBound(e, bound.eps_theta, bound.delay), 0.01),
        "eps_theta": largest(lambda e: MeasurementBound(bound.eps_p, e, bound.delay), 0.05),
        "delay": largest(lambda d: MeasurementBound(bound.eps_p, bound.eps_theta, int(d)), 4, integer=True),
        "sample_time": None,
    }
    Vb = tube.V_bar
    fin = np.isfinite(Vb).all(axis=0)
    return RobustCertificate(
        RobustStatus.CERTIFIED if ok else RobustStatus.NOT_CERTIFIED,
        why,
        bound,
        {n: float(np.max(Vb[:, r])) if fin[r] else np.inf for r, n in enumerate(names)},
        {n: float(rho_of(np.max(Vb[:, r]), law.k_y, law.k_xy)) if fin[r] else np.inf for r, n in enumerate(names)},
        {n: float(np.sqrt(2 * np.max(Vb[:, r]))) if fin[r] else np.inf for r, n in enumerate(names)},
        None if m is None else round(m, 9),
        margins,
        float(setup.duration),
    )
