"""The funnel certificate of a planned fleet: funnels around the nominal run (:mod:`toolkit.verify.funnel`), pairs.

The second tier of the robust certificate (:mod:`toolkit.verify.robust_check`): when the Lyapunov tubes around the
references (:mod:`toolkit.verify.robust_fleet`) do not prove it, the funnels around the nominal closed-loop run may.
Every robot's funnel must close (the induction of :mod:`toolkit.verify.funnel`) and every pair must keep
``|p*_i - p*_j| >= D + r_i + r_j`` at the samples and between them: on ``[t_k, t_k+1]`` the true distance is at least
``(g_k + g_k+1 - (s_i + s_j) T) / 2`` with ``g = |p*_i - p*_j| - r_i - r_j`` and ``s`` the funnel's bound of the
applied speed on the sample (at most v_max by (14)): :func:`toolkit.verify.dryrun.between_samples`.

The declared bound's funnel is proven by the causal induction (:func:`toolkit.verify.funnel_causal.causal_funnel`:
window by window from the proven prefix, no global guess); the margins' funnels by the global one
(:func:`toolkit.verify.funnel.funnel_tube`, warm-started from the declared bound's boxes: cheaper; both sound).

Margins (the plan fixed): lower ends, each a value that was certified. The noise margins by one geometric search on
a common scale ``lam`` of both bounds, :data:`STEPS` funnels: from the declared ``b = (eps_p, eps_theta)`` (0.1 mm and
1 mrad where one is 0), ``lam = 2``, then on success ``4``, on failure ``sqrt(2)``, and so on. A funnel at ``lam b``
certifies every error sequence within ``(lam eps_p, eps_theta)`` and within ``(eps_p, lam eps_theta)`` (subsets of
its bound), so the largest certified ``lam`` gives both margins at once, reported as "at least". Each funnel is
warm-started from the last certified one's boxes scaled with the bound (the induction decides; a guess is only a
guess). The delay: the declared one and the next (one more nominal run and a funnel).

**Latencies per robot.** The funnel surrounds the noise-free run, and that run depends on the latency (a robot
whose pose arrives ``d`` samples late runs about ``d v T`` behind where it runs with ``d = 0``), so a larger
latency is not a superset of a smaller one here (it is for the tubes around the references). Each robot's funnel is
therefore proven around the nominal run at its own declared latency (the robots are independent in planned mode:
the run of one does not depend on the others' measurements), and the pairs are checked on those nominal runs. The
delay margin is then searched with every robot's latency one sample more, and reported per robot too.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from toolkit.verify.funnel import FunnelTube, NominalRun, funnel_tube, nominal_run, nominal_with_delay
from toolkit.verify.funnel_causal import causal_funnel

__all__ = ["STEPS", "MARGIN_PASSES", "MARGIN_PIECES", "FunnelCertificate", "funnel_certificate", "pair_margin"]
__all__ += ["latencies"]

#: Funnels of the noise margins' search (the module docstring).
STEPS = 1
#: Passes of the induction for a margin's funnel (warm-started: a bound that does not close in these is not claimed).
MARGIN_PASSES = 2
#: Pieces of the mean Jacobian's enclosure for a margin's funnel (cheaper than the declared bound's PIECES).
MARGIN_PIECES = 2


@dataclass(frozen=True)
class FunnelCertificate:
    """The funnel certificate of a planned fleet.

    Attributes
    ----------
    certified : bool
        Every funnel closed and every pair keeps its distance.
    reason : str
        What broke (the robot's induction, the pair and time), empty when certified.
    radius_max, heading_max : dict
        Per robot: the funnel's largest position radius [m] and heading bound [rad].
    smallest_margin : float or None
        ``min (distance - D - r_i - r_j)`` over the pairs and intervals [m].
    margins : dict
        ``eps_p`` [m], ``eps_theta`` [rad], ``delay`` [samples]: the largest values certified by the search (lower
        ends of the true margins: "at least"; None: not even the declared bound).
    fp_step : float
        The largest verified floating-point error of one nominal step [m or rad].
    """

    certified: bool
    reason: str
    radius_max: dict
    heading_max: dict
    smallest_margin: float | None
    margins: dict
    fp_step: float

    def to_dict(self) -> dict:
        """JSON-ready form."""

        def r(d):
            return {k: (None if not np.isfinite(v) else round(float(v), 9)) for k, v in d.items()}

        return {
            "certified": self.certified,
            "reason": self.reason,
            "radius_max": r(self.radius_max),
            "heading_max": r(self.heading_max),
            "smallest_margin": self.smallest_margin,
            "margins": self.margins,
            "fp_step": self.fp_step,
        }


def pair_margin(nom, tube, D: float, names):
    """``(smallest margin [m] or None, reason)`` of the pairs of robots around their nominal runs (module docstring)."""
    n = nom.pose.shape[2]
    if n < 2:
        return None, ""
    bad = ~(np.isfinite(tube.radius).all(axis=0) & np.isfinite(tube.speed).all(axis=0))
    if bad.any():  # a bound that is not a number proves nothing (NaN would slip through every comparison below)
        return -np.inf, f"robot {names[int(np.argmax(bad))]}: the funnel's radius or speed bound is not finite"
    x, y = nom.pose[:, 0], nom.pose[:, 1]
    pad = np.max(tube.radius, axis=0) + 0.5 * D + float(np.max(tube.speed)) * nom.T
    lo_x, hi_x, lo_y, hi_y = x.min(0) - pad, x.max(0) + pad, y.min(0) - pad, y.max(0) + pad
    from toolkit.verify.dryrun import between_samples

    best, why = np.inf, ""
    for i in range(n - 1):
        js = [j for j in range(i + 1, n) if lo_x[j] <= hi_x[i] and lo_x[i] <= hi_x[j]]
        js = np.array([j for j in js if lo_y[j] <= hi_y[i] and lo_y[i] <= hi_y[j]], dtype=int)
        if not len(js):
            continue
        g = np.hypot(x[:, [i]] - x[:, js], y[:, [i]] - y[:, js]) - tube.radius[:, [i]] - tube.radius[:, js]
        lb = 0.5 * (g[:-1] + g[1:] - between_samples(tube.speed[:, [i]], tube.speed[:, js], nom.T))
        marg = np.minimum(np.minimum(g[:-1], g[1:]), lb) - D
        m = float(np.min(marg))  # NaN (a nominal pose not a number) counts as the worst margin
        m = -np.inf if m != m else m
        if m < best:
            best = m
            if m < 0:
                k, c = np.unravel_index(int(np.argmin(marg)), marg.shape)
                j = js[c]
                why = (
                    f"robots {names[i]} and {names[j]} at t = {k * nom.T:.2f} s: nominal gap "
                    f"{float(np.hypot(x[k, i] - x[k, j], y[k, i] - y[k, j]) - D):.4f} m < r + r = "
                    f"{float(tube.radius[k, i] + tube.radius[k, j]):.4f} m (funnels around the nominal run)"
                )
    return (None if not np.isfinite(best) else best), (why if best < 0 else "")


def funnel_certificate(setup, dry, bound, margins: bool = True) -> FunnelCertificate:
    """The funnel certificate of a planned setup for ``bound`` (module docstring).

    Parameters
    ----------
    setup : FleetSetup
        A planned fleet the robust certificate covers (law (15), ideal actuators, no faults).
    dry : DryRun
        Its planned dry run (the clock table).
    bound : MeasurementBound
        The measurement bound.
    margins : bool
        Also compute the margins (each a few more funnels).

    Returns
    -------
    FunnelCertificate
    """
    names = setup.references.names
    D, ctrl = float(setup.diameter), setup.controller
    lat = latencies(setup, len(names), int(bound.delay))
    noms = {}

    def nominal(d):  # the loop's own run once; another latency on its recorded references (bit-identical, faster)
        if d not in noms:
            first = next(iter(noms.values()), None)
            noms[d] = nominal_run(setup, dry.rates, d) if first is None else nominal_with_delay(first, ctrl, d)
        return noms[d]

    def funnel(nom, eps_p, eps_theta, nm, guess, passes):
        if passes is None:  # the declared bound: the causal induction (toolkit.verify.funnel_causal)
            return causal_funnel(ctrl, nom, eps_p, eps_theta, nm)
        # a margin: the global induction warm-started from the declared bound's boxes (cheap; sound)
        return funnel_tube(ctrl, nom, eps_p, eps_theta, nm, guess=guess, passes=passes, pieces=MARGIN_PIECES)

    subs = {}

    def robots(d, cols):  # the nominal run at latency d of the robots cols (all: the run itself), kept with its cache
        if len(cols) == len(names):
            return nominal(d)
        if (d, cols) not in subs:
            subs[d, cols] = _robots(nominal(d), cols)
        return subs[d, cols]

    def evaluate(eps_p, eps_theta, lat, guess=None, passes=None):
        # each robot around the nominal run at its own latency (the module docstring): one group per latency
        parts = []
        for d in sorted(set(lat)):
            cols = tuple(r for r in range(len(lat)) if lat[r] == d)
            sub = robots(d, cols)
            g = None if guess is None else guess[..., list(cols)]
            tb = funnel(sub, eps_p, eps_theta, [names[c] for c in cols], g, passes)
            if not tb.ok:  # no funnel for the fleet
                K = sub.v_ref.shape[0]
                return FunnelTube.unproven(tb.reason, K, len(lat), ctrl.v_max, tb.fp_step, tb.passes), None, tb.reason
            parts.append((list(cols), sub, tb))
        nom, tube = (parts[0][1], parts[0][2]) if len(parts) == 1 else _stitched(nominal(lat[0]), parts)
        m, why = pair_margin(nom, tube, D, names)
        return tube, m, why

    tube, m, why = evaluate(bound.eps_p, bound.eps_theta, lat)
    ok = why == ""
    out = {"eps_p": None, "eps_theta": None, "delay": None, "sample_time": None}
    if ok and margins:
        e0 = np.array([bound.eps_p, bound.eps_theta], dtype=float)
        b = np.where(e0 > 0, e0, (1e-4, 1e-3))  # a zero bound: search from 0.1 mm / 1 mrad (lam = 1 first)
        best, boxes, lam, step = (1.0, tube.boxes, 1.0, 2.0) if np.all(e0 > 0) else (0.0, None, 1.0, 1.0)
        for _ in range(STEPS):
            trial = lam * step
            guess = None if boxes is None else boxes * (step * 1.1)
            t, _, w = evaluate(trial * b[0], trial * b[1], lat, guess, MARGIN_PASSES)
            if not w:
                best, boxes, lam, step = trial, t.boxes, trial, 2.0
            else:
                step = np.sqrt(step) if step > 1.0 else 0.5
        # best * b >= the declared bound componentwise (b replaces only zeros); best = 0: only the declared one
        m_p, m_th = (best * b) if best > 0 else e0
        out["eps_p"], out["eps_theta"] = round(float(m_p), 9), round(float(m_th), 9)
        more = tuple(d + 1 for d in lat)
        extra = 0 if evaluate(bound.eps_p, bound.eps_theta, more, tube.boxes * 1.5, MARGIN_PASSES)[2] else 1
        out["delay"] = max(lat) + extra
        if len(set(lat)) > 1:  # not one number: each robot's own
            out["delay_per_robot"] = {nm: d + extra for nm, d in zip(names, lat)}
    fin = np.isfinite(tube.radius).all(axis=0)
    return FunnelCertificate(
        ok,
        why,
        {nm: float(np.max(tube.radius[:, r])) if fin[r] else np.inf for r, nm in enumerate(names)},
        {nm: float(np.max(tube.heading[:, r])) if fin[r] else np.inf for r, nm in enumerate(names)},
        None if m is None else round(m, 9),
        out,
        tube.fp_step,
    )


def latencies(setup, n: int, d_max: int) -> tuple:
    """Each robot's declared latency [samples] (the setup's sensor; ``d_max`` for every robot when it has none).

    Parameters
    ----------
    setup : FleetSetup
    n : int
        Robots.
    d_max : int
        The bound's latency (the largest declared) [samples].

    Returns
    -------
    tuple of int, length n
    """
    lat = getattr(setup.sensor, "latency", None) if setup.sensor is not None else None
    if lat is None:
        return (int(d_max),) * n
    return tuple(int(v) for v in np.broadcast_to(np.asarray(lat, dtype=np.intp), (n,)))


def _robots(nom: NominalRun, cols) -> NominalRun:
    """The nominal run of the robots ``cols`` only (their columns; a cache of its own)."""
    c = np.asarray(cols)
    return NominalRun(
        nom.T,
        nom.delay,
        nom.pose[..., c],
        nom.measured[..., c],
        nom.reference[..., c],
        nom.v_ref[:, c],
        nom.omega_ref[:, c],
    )


def _stitched(base: NominalRun, parts):
    """One nominal run (the poses the pairs read) and one funnel from the groups' ``(cols, sub-run, tube)``."""
    pose = base.pose.copy()
    first = parts[0][2]
    radius, heading, speed = (
        np.empty(a.shape[:-1] + (pose.shape[2],)) for a in (first.radius, first.heading, first.speed)
    )
    boxes = None if first.boxes is None else np.empty(first.boxes.shape[:-1] + (pose.shape[2],))
    fp, passes = 0.0, 0
    for cols, sub, tb in parts:
        pose[..., cols] = sub.pose
        radius[:, cols], heading[:, cols], speed[:, cols] = tb.radius, tb.heading, tb.speed
        if boxes is not None:
            boxes[..., cols] = tb.boxes
        fp, passes = max(fp, tb.fp_step), passes + tb.passes
    nom = replace(base, pose=pose, cache={})
    return nom, FunnelTube(True, "", radius, heading, speed, fp, passes, boxes)
