"""A recorded run checked against the design check: the certificate of ``cftc check``, on real poses.

``cftc check`` certifies, before the run, that each robot stays inside its tracking tube from (19) around its
reference, ``|p_i(t) - p_ref,i(t)| <= rho_i`` (by (20), V_i(t) <= V_i(0)), that the tubes keep the robots at least
D apart, and that Theorem 1's hypotheses hold on the references. :func:`conform` checks the same three statements on
recorded poses:

1. **Alignment.** t = 0 is the first recorded stamp over all robots; every robot's poses are interpolated
   linearly (the heading unwrapped) at the scenario's sample times ``k T`` inside the recording.
2. **References.** Planned coordination: the references are fixed before the run (the plan's dry run), so they are
   the dry run's. Feedback coordination: the references depend on the poses the robots measured, so they are
   recomputed from the recording, by the dry run's recurrence with the penalties (29)-(31) evaluated at the
   *recorded* poses (what the loop computes with exact sensing). Uncoordinated: the desired references.
3. **Checks.** Each robot inside its tube: ``|e_xy(t_k)| <= rho_i + tolerance`` (rho_i from the recorded initial
   error and the law's (19), as the safety analysis computes it); the smallest centre distance over all pairs
   ``>= D`` at the aligned samples; Theorem 1's hypotheses on the references of step 2.

The tolerance (default 2 mm) is the allowance for what the certificate does not cover: Theorem 1 is a
continuous-time statement and a 25 Hz loop leaves the tube by a little (``metrics.json``'s ``tube_excursion``),
and a recording adds its sensor's noise. The robust tube of the sampled-data loop will replace it.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from toolkit.fleet.assumptions import check_references
from toolkit.fleet.stages.coordination import NeighbourList, RulePriorities, coordination_penalty, rule_lower
from toolkit.model.unicycle import tracking_error
from toolkit.verify.dryrun import _clock_loop, dry_run_planned, plan_for, tube_radius

__all__ = ["ConformStatus", "ConformViolation", "ConformReport", "conform", "TUBE_TOLERANCE"]

TUBE_TOLERANCE = 0.002  # [m]


class ConformStatus(str, enum.Enum):
    """The verdict on a recording."""

    CONFORMS = "conforms"
    VIOLATED = "violated"


@dataclass(frozen=True)
class ConformViolation:
    """The first violation of one kind by one robot (or pair).

    Attributes
    ----------
    kind : str
        ``tube``, ``distance`` or a hypothesis of Theorem 1.
    robots : tuple of str
    time : float
        The first sample at which it is violated [s].
    amount : float
        By how much, at that time: ``|e_xy| - rho`` [m], ``D - distance`` [m], or the hypothesis' value minus its
        limit.
    worst : float
        The largest amount over the recording.
    detail : str
    """

    kind: str
    robots: tuple
    time: float
    amount: float
    worst: float
    detail: str

    def describe(self) -> str:
        """One line: the kind, the robot(s), the time and the amount."""
        who = "-".join(self.robots)
        return f"VIOLATION {self.kind}: robot {who} at t = {self.time:.2f} s by {self.amount:.4g} ({self.detail})"

    def to_dict(self) -> dict:
        """The JSON entry."""
        return {
            "kind": self.kind,
            "robots": list(self.robots),
            "time": round(self.time, 6),
            "amount": round(self.amount, 9),
            "worst": round(self.worst, 9),
            "detail": self.detail,
        }


@dataclass(frozen=True)
class ConformReport:
    """What ``cftc conform`` prints.

    Attributes
    ----------
    status : ConformStatus
    method : str
        How the references were obtained (``planned``, ``feedback`` or ``uncoordinated``).
    samples : int
        The aligned samples checked.
    rho : dict
        ``{robot: rho_i}`` [m].
    tolerance : float
        [m].
    min_distance : dict
        ``{"distance": m, "robots": [a, b], "time": s}`` of the closest approach.
    max_error : dict
        ``{robot: max_k |e_xy|}`` [m].
    violations : tuple of ConformViolation
    """

    status: ConformStatus
    method: str
    samples: int
    rho: dict
    tolerance: float
    min_distance: dict
    max_error: dict
    violations: tuple

    @property
    def ok(self) -> bool:
        """True when the recording conforms."""
        return self.status is ConformStatus.CONFORMS

    def lines(self) -> list:
        """The human report."""
        md = self.min_distance
        out = [
            f"recording {self.status.value}: {self.samples} samples aligned with the {self.method} references",
            *(
                f"  robot {nm}: max |e_xy| {self.max_error[nm]:.4f} m, tube rho = {r:.4f} m (+ {self.tolerance:g} m)"
                for nm, r in self.rho.items()
            ),
            f"  closest approach {md['distance']:.4f} m (robots {'-'.join(md['robots'])} at {md['time']:.2f} s)",
        ]
        return out + [f"  {v.describe()}" for v in self.violations]

    def to_dict(self) -> dict:
        """The ``cftc conform --json`` document."""
        return {
            "status": self.status.value,
            "method": self.method,
            "samples": self.samples,
            "rho": {k: round(v, 9) for k, v in self.rho.items()},
            "tolerance": self.tolerance,
            "max_error": {k: round(v, 9) for k, v in self.max_error.items()},
            "min_distance": self.min_distance,
            "violations": [v.to_dict() for v in self.violations],
        }


def _aligned(poses, names, T, K):
    """The recorded poses at the sample times ``k T`` inside every robot's recording: ``(t, x, y, theta)``."""
    t0 = min(float(poses[nm].t[0]) for nm in names)
    end = min(float(poses[nm].t[-1]) for nm in names) - t0
    k_end = min(K, int(np.floor(end / T + 1e-9)))
    t = np.arange(k_end + 1) * T
    cols = []
    for nm in names:
        p = poses[nm]
        tr = p.t - t0
        cols.append((np.interp(t, tr, p.x), np.interp(t, tr, p.y), np.interp(t, tr, np.unwrap(p.theta))))
    x, y, th = (np.column_stack([c[i] for c in cols]) for i in range(3))
    return t, x, y, th


def _replayed_feedback(setup, x_rec, y_rec, th_rec, K):
    """The feedback references recomputed with the penalties (29)-(31) at the recorded poses."""
    refs, D, gamma = setup.references, float(setup.diameter), float(setup.gamma)
    T, n = float(setup.sample_time), setup.references.n
    v_max = float(setup.controller.v_max)
    nbrs = NeighbourList(D + max(gamma, 2 * v_max * T) + 1e-9, skin=max(20 * v_max * T, 0.05 * D))
    rules = RulePriorities(refs.names, lane_width=D, tie_break=setup.tie_break) if setup.ranks is None else None
    ranks = None if setup.ranks is None else np.asarray(setup.ranks)

    def rate_of(k, t, s):
        x, y, th = x_rec[k], y_rec[k], th_rec[k]
        i, j = nbrs.update(x, y)
        if not len(i):
            return np.ones(n)
        lower = (
            np.where(ranks[i] > ranks[j], i, j)
            if ranks is not None
            else rule_lower(rules, i, j, x, y, th, refs.length - s, t, D, gamma)
        )
        return coordination_penalty(x, y, D, gamma, i, j, lower, n)[0]

    return _clock_loop(refs, T, K, rate_of)


def _first(mask, amount, t):
    k = int(np.argmax(mask))
    return float(t[k]), float(amount[k]), float(np.max(amount[mask]))


def conform(setup, method: str, poses: dict, tolerance: float = TUBE_TOLERANCE) -> ConformReport:
    """Check recorded poses against the scenario's certificate (the steps in the module's docstring).

    Parameters
    ----------
    setup : toolkit.fleet.setup.FleetSetup
        The scenario's setup (``scenario.setup()``).
    method : {"feedback", "planned"}
        The scenario's coordination method.
    poses : dict
        ``{robot: RecordedPoses}`` (:func:`toolkit.report.recording.read_poses`), every robot of the setup.
    tolerance : float
        Allowance on the tube [m], >= 0.

    Returns
    -------
    ConformReport
    """
    refs, ctrl = setup.references, setup.controller
    names, n = list(refs.names), refs.n
    T, D = float(setup.sample_time), float(setup.diameter)
    K = int(round(setup.duration / T))
    t, x, y, th = _aligned(poses, names, T, K)
    k_end = len(t) - 1
    if not setup.coordination:
        kind = "uncoordinated"
        TAU = np.clip(t[:, None] - refs.start_time[None, :], 0.0, None)
        S, rates = refs.profile_at(TAU)[0], np.ones((k_end, n))
    elif method == "planned":
        kind = "planned"
        dry = dry_run_planned(setup, plan_for(setup))
        S, TAU, rates = dry.s[: k_end + 1], dry.tau[: k_end + 1], dry.rates[:k_end]
    else:
        kind = "feedback (recomputed from the recorded poses)"
        S, TAU, rates = _replayed_feedback(setup, x, y, th, k_end)
    xr, yr, thr, kappa = refs.pose_and_curvature(np.clip(S, 0.0, refs.length))
    # The tube: rho_i from the law's (19) at the recorded initial error, as the safety analysis does at t = 0.
    e0 = tracking_error(x[0], y[0], th[0], xr[0], yr[0], thr[0])
    rho = np.asarray(tube_radius(np.asarray(ctrl.lyapunov(*e0), float), float(ctrl.k_y), float(ctrl.k_xy)))
    err = np.hypot(x - xr, y - yr)
    viol = []
    for r, nm in enumerate(names):
        over = err[:, r] - rho[r]
        bad = over > tolerance
        if bad.any():
            tk, amt, worst = _first(bad, over, t)
            viol.append(ConformViolation("tube", (nm,), tk, amt, worst, f"|e_xy| - rho_{nm}, rho = {rho[r]:.4f} m"))
    best = (np.inf, ("", ""), 0.0)
    for a in range(n):
        for b in range(a + 1, n):
            d = np.hypot(x[:, a] - x[:, b], y[:, a] - y[:, b])
            k = int(np.argmin(d))
            if d[k] < best[0]:
                best = (float(d[k]), (names[a], names[b]), float(t[k]))
            short = D - d
            if (short > 0).any():
                tk, amt, worst = _first(short > 0, short, t)
                viol.append(ConformViolation("distance", (names[a], names[b]), tk, amt, worst, f"D = {D:g} m"))
    if k_end > 0:
        started = t[:k_end, None] >= refs.start_time[None, :]
        v_ref = np.where(started, refs.profile_at(TAU[:k_end])[1] * rates, 0.0)
        hyp = check_references(
            t[:k_end], v_ref, kappa[:k_end] * v_ref, ctrl, names, label=f"{kind} references", a_ref_max=setup.a_ref_max
        )
        seen = set()
        for v in hyp.violations:
            if (v.robot, v.hypothesis) not in seen:
                seen.add((v.robot, v.hypothesis))
                amt = float(v.value - v.limit)
                detail = f"Theorem 1's hypothesis on the references: {v.value:.4g} vs {v.limit:.4g}"
                viol.append(ConformViolation(v.hypothesis, (v.robot,), float(v.time), amt, amt, detail))
    return ConformReport(
        status=ConformStatus.VIOLATED if viol else ConformStatus.CONFORMS,
        method=kind,
        samples=len(t),
        rho={nm: float(rho[r]) for r, nm in enumerate(names)},
        tolerance=float(tolerance),
        min_distance={"distance": round(best[0], 9), "robots": list(best[1]), "time": round(best[2], 6)},
        max_error={nm: float(np.max(err[:, r])) for r, nm in enumerate(names)},
        violations=tuple(sorted(viol, key=lambda v: v.time)),
    )
