"""Safety analysis of a fleet before any run: dry run, tracking tubes, hazards, verdict.

*Dry run.* Every robot's reference clock is advanced with the coordination
penalties computed on the references themselves (perfect tracking): the paper's
feedback penalties (29)-(31) evaluated at the reference poses, or the planned
rate table (:mod:`toolkit.planned`). No controller is needed; the recurrence is
the fleet loop's own (``tau_{k+1} = tau_k + P_k run_k``).

*Tracking tube.* By (20), ``dV/dt <= 0`` along the continuous-time closed loop
(4), (15) whenever (18) holds, whatever ``v_ref`` and ``omega_ref`` do (cases 1 and
2 of Theorem 1 are only needed for convergence, not for the bound). With ``V``
from (19), ``V(t) <= V(0)`` gives
``k_y/k_xy (sqrt(1 + k_xy^2 |e_xy|^2) - 1) <= V(0)``, i.e.
``|e_xy(t)| <= rho = sqrt((1 + V(0) k_xy / k_y)^2 - 1) / k_xy`` and
``|theta_e(t)| <= sqrt(2 V(0))``. ``V(0)`` is the controller's own ``lyapunov`` at
the initial error. Hence: if the coordinated references keep
``|p_ref,i(t) - p_ref,j(t)| >= D + rho_i + rho_j`` for all t, the robots never
touch (continuous time). Between samples the references move at most
``v_i + v_j`` relative to each other, so on ``[t_k, t_k+1]`` the distance is at least
``(d_k + d_k+1 - (v_i + v_j) T) / 2``; the margin reported uses that bound.
The sampled-data loop (ZOH at T) is not covered by Theorem 1: its excursion
``max_k V(t_k) - V(0)`` is measured after a run.

*Verdicts.* ``certified``: planned mode, every margin positive, Theorem 1's
hypotheses hold on the desired and the coordinated references, every robot
finishes; that is a proof for the continuous-time loop. ``holds``: hypotheses
hold and no hazard is predicted, but no proof (feedback coordination acts on
measured poses, so the coordinated references depend on the tracking errors).
``fails``: a hazard or a violated hypothesis.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from .assumptions import check_desired_references, check_references
from .coordination import NeighbourList, RulePriorities, coordination_penalty, rule_lower
from .unicycle import tracking_error

__all__ = [
    "Verdict",
    "HazardKind",
    "Hazard",
    "DryRun",
    "SafetyReport",
    "tube_radius",
    "tracking_tubes",
    "dry_run_feedback",
    "dry_run_planned",
    "plan_for",
    "analyse",
    "tie_ranks",
    "HELD",
    "sample_time_validity",
]

# A robot whose clock runs below this rate is "held" (the penalty creeps toward 0, never reaches it).
HELD = 0.05


class Verdict(str, Enum):
    """Verdict of the safety analysis (INTERFACES item 1)."""

    CERTIFIED = "certified"
    HOLDS = "holds"
    FAILS = "fails"


class HazardKind(str, Enum):
    """What the dry run predicts; the values are the user's words."""

    COLLISION = "references collide"
    CONTACT = "tubes overlap (contact possible)"
    DEADLOCK = "deadlock"
    INCOMPLETE = "does not finish"
    HYPOTHESIS = "Theorem 1 hypothesis broken"
    CONFLICT = "unplannable conflict"
    TIE = "tie"
    SAMPLE_TIME = "sample time too long for the sampled loop"


@dataclass(frozen=True)
class Hazard:
    """One predicted hazard: what, which robots, when, where, and what would remove it."""

    kind: HazardKind
    robots: tuple
    time: float | None
    where: tuple | None
    detail: str
    remedy: str
    blocking: bool = True
    hypothesis: str = ""  # the hypothesis of a HYPOTHESIS hazard, to match it with the run's own check

    def describe(self) -> str:
        when = "" if self.time is None else f" at t = {self.time:.2f} s"
        at = "" if self.where is None else f" near ({self.where[0]:.3f}, {self.where[1]:.3f})"
        who = "robots " + ", ".join(self.robots) if len(self.robots) > 1 else f"robot {self.robots[0]}"
        return f"{self.kind.value}: {who}{when}{at}: {self.detail}; remedy: {self.remedy}"

    def to_dict(self) -> dict:
        return {
            "kind": self.kind.name.lower(),
            "what": self.kind.value,
            "robots": list(self.robots),
            "time": None if self.time is None else round(self.time, 6),
            "where": None if self.where is None else [round(float(v), 6) for v in self.where],
            "detail": self.detail,
            "remedy": self.remedy,
            "blocking": self.blocking,
            "line": self.describe(),
        }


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


@dataclass(frozen=True)
class SafetyReport:
    """The safety analysis of a scenario."""

    method: str
    verdict: Verdict
    hazards: tuple
    rho: np.ndarray
    theta_bound: np.ndarray
    V0: np.ndarray
    names: tuple
    smallest_margin: dict
    reasons: tuple
    desired: object
    coordinated: object
    dry: DryRun
    plan: object = None
    waits: dict = field(default_factory=dict)
    finish_time: dict = field(default_factory=dict)
    seconds: float = 0.0
    sample_time: object = None  # toolkit.sampling.SampleTimeBound.to_dict() of the desired references

    @property
    def blocking(self) -> list:
        return [h for h in self.hazards if h.blocking]

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "verdict": self.verdict.value,
            "hazards": [h.to_dict() for h in self.hazards],
            "tubes": {
                n: {
                    "V0": round(float(self.V0[r]), 12),
                    "rho": round(float(self.rho[r]), 9),
                    "theta_e_bound": round(float(self.theta_bound[r]), 9),
                }
                for r, n in enumerate(self.names)
            },
            "smallest_margin": self.smallest_margin,
            "reasons": list(self.reasons),
            "theorem1_desired": self.desired.to_dict(),
            "theorem1_coordinated": self.coordinated.to_dict(),
            "waits": self.waits,
            "finish_time": self.finish_time,
            "zones": None if self.plan is None else len(self.plan.zones),
            "decisions": (
                [[self.names[d.hi], self.names[d.lo], d.rule] for d in self.plan.decisions]
                if self.plan is not None
                else [list(d) for d in self.dry.decisions]
            ),
            "sample_time": self.sample_time,
        }

    def lines(self) -> list:
        """Readable summary, one line per hazard."""
        out = [
            f"safety analysis ({self.method} coordination, dry run under perfect tracking): "
            f"{self.verdict.value.upper()}"
        ]
        for r, n in enumerate(self.names):
            out.append(
                f"  tube of robot {n}: V(0) = {self.V0[r]:.3g}, |e_xy| <= rho = {self.rho[r]:.4f} m, "
                f"|theta_e| <= {np.degrees(self.theta_bound[r]):.1f} deg"
            )
        m = self.smallest_margin
        if m.get("robots"):
            out.append(
                f"  smallest margin |p_ref,i - p_ref,j| - (D + rho_i + rho_j) = {m['margin']:.4f} m "
                f"(robots {'-'.join(m['robots'])} at t = {m['time']:.2f} s near ({m['where'][0]:.3f}, "
                f"{m['where'][1]:.3f}), between samples included)"
            )
        st = self.sample_time
        if st is not None:
            out.append(
                f"  sample time: T* = {st['t_star']:.4g} s (worst at v_ref = {st['worst_v_ref']:g} m/s, omega_ref = "
                f"{st['worst_omega_ref']:g} rad/s{', rest' if st['worst_at_rest'] else ''}); checked numerically: "
                "spectral radius of the exact ZOH linearisation < 1 below T*"
            )
        for h in self.hazards:
            out.append(("  HAZARD " if h.blocking else "  note: ") + h.describe())
        for why in self.reasons:
            out.append(f"  {why}")
        return out


def tube_radius(V0, k_y: float, k_xy: float):
    """Position tube from (19): ``rho = sqrt((1 + V0 k_xy / k_y)^2 - 1) / k_xy`` [m].

    The inverse of (19) at theta_e = 0.
    """
    V0 = np.asarray(V0, dtype=float)
    return np.sqrt((1 + V0 * k_xy / k_y) ** 2 - 1) / k_xy


def tracking_tubes(controller, references, initial_pose):
    """``(V0, rho, theta_bound)`` of every robot, shape (n,) each, from the controller's own ``lyapunov`` (19)."""
    xr, yr, thr = references.start_poses()
    x0, y0, th0 = (np.asarray(a, dtype=float) for a in initial_pose)
    e = tracking_error(x0, y0, th0, xr, yr, thr)
    V0 = np.asarray(controller.lyapunov(*e), dtype=float)
    return V0, tube_radius(V0, float(controller.k_y), float(controller.k_xy)), np.sqrt(2 * V0)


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
    """The :class:`~toolkit.planned.Plan` of a FleetSetup (tubes from its initial poses)."""
    from .planned import plan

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
    )


def _clock_loop(refs, T, K, rate_of):
    n = refs.n
    S, TAU, R = np.empty((K + 1, n)), np.empty((K + 1, n)), np.empty((K, n))
    tau = np.zeros(n)
    start = refs.start_time
    for k in range(K):
        s, _, _ = refs.profile_at(tau)
        S[k], TAU[k] = s, tau
        f = rate_of(k, k * T, s)
        R[k] = f
        tau = tau + f * np.clip(k * T + T - start, 0.0, T)
    S[K], TAU[K] = refs.profile_at(tau)[0], tau
    return S, TAU, R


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

    S, TAU, R = _clock_loop(refs, T, K, rate_of)
    wait = []
    if last:
        from .shaping import penalty

        held = penalty(last["delta"], gamma) < HELD
        for a, b, lo in zip(last["i"][held], last["j"][held], last["lower"][held]):
            wait.append((int(lo), int(b if lo == a else a)))
    return DryRun(np.arange(K + 1) * T, S, TAU, R, tuple(rules.decisions) if rules is not None else (), tuple(wait))


def dry_run_planned(setup, the_plan) -> DryRun:
    """The planned rate table applied to the reference clocks (exactly the loop's references)."""
    refs, T = setup.references, float(setup.sample_time)
    K = the_plan.clock_rates.shape[0]
    S, TAU, R = _clock_loop(refs, T, K, lambda k, t, s: the_plan.clock_rates[k])
    wait = [
        (d.lo, d.hi)
        for d in the_plan.decisions
        if R[-1, d.lo] < HELD
        and TAU[-1, d.lo] < refs.duration[d.lo]
        and S[-1, d.hi] <= (d.zone.b_i if d.hi == d.zone.i else d.zone.b_j)
    ]
    return DryRun(np.arange(K + 1) * T, S, TAU, R, (), tuple(wait))


def _candidate_pairs(refs, D, rho, clearance, zones=None):
    from .planned import conflict_zones

    if zones is None:
        zones = conflict_zones(refs, D, rho, clearance, 0.01 if float(np.sum(refs.length)) < 500 else 0.025)
    return sorted({(z.i, z.j) for z in zones})


def _cycles(edges):
    """The strongly connected sets (more than one robot) of the wait-for graph: each holds a cycle."""
    if not edges:
        return []
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    nodes = sorted({u for e in edges for u in e})
    idx = {u: k for k, u in enumerate(nodes)}
    a = np.array([idx[u] for u, _ in edges])
    b = np.array([idx[w] for _, w in edges])
    g = coo_matrix((np.ones(len(a)), (a, b)), shape=(len(nodes), len(nodes)))
    _, label = connected_components(g, directed=True, connection="strong")
    groups = {}
    for k, lab in enumerate(label):
        groups.setdefault(int(lab), []).append(nodes[k])
    return [sorted(m) for m in groups.values() if len(m) > 1]


def analyse(setup, method: str = "feedback") -> SafetyReport:
    """Safety analysis of a fleet before the run.

    Parameters
    ----------
    setup : FleetSetup
        The scenario's setup (``clock_rates`` is ignored: the plan is rebuilt for ``method="planned"``).
    method : {"feedback", "planned"}

    Returns
    -------
    SafetyReport
    """
    t0 = time.perf_counter()
    refs, ctrl = setup.references, setup.controller
    names = refs.names
    D, T = float(setup.diameter), float(setup.sample_time)
    V0, rho, th_b = tracking_tubes(ctrl, refs, setup.initial_pose)
    planned = method == "planned" and setup.coordination
    the_plan = plan_for(setup) if planned else None
    dry = dry_run_planned(setup, the_plan) if planned else dry_run_feedback(setup)
    K = dry.rates.shape[0]
    t = dry.t
    started = t[:K, None] >= refs.start_time[None, :]
    _, v_prof, _ = refs.profile_at(dry.tau[:K])
    v_ref = np.where(started, v_prof * dry.rates, 0.0)
    x, y, _, kappa = refs.pose_and_curvature(np.clip(dry.s, 0.0, refs.length))
    w_ref = kappa[:K] * v_ref
    desired = check_desired_references(refs, ctrl, T, setup.duration, setup.a_ref_max)
    coordinated = check_references(
        t[:K], v_ref, w_ref, ctrl, names, label=f"coordinated references ({method} dry run)", a_ref_max=setup.a_ref_max
    )
    hazards = []
    for rep in (desired, coordinated):
        seen = set()
        for v in rep.violations:
            if (v.robot, v.hypothesis) in seen:
                continue
            seen.add((v.robot, v.hypothesis))
            hazards.append(
                Hazard(
                    HazardKind.HYPOTHESIS,
                    (v.robot,),
                    v.time,
                    None,
                    f"{v.hypothesis} on the {rep.label} ({v.value:.4g} vs {v.limit:.4g})",
                    "a slower or smoother desired profile, or a larger v_max/omega_max margin",
                    hypothesis=v.hypothesis,
                )
            )
    if the_plan is not None:
        for a, b, why in the_plan.conflicts:
            hazards.append(
                Hazard(
                    HazardKind.CONFLICT,
                    (names[a], names[b]),
                    None,
                    None,
                    why,
                    "move a depot (start or end pose) off the other robot's lane",
                )
            )
    # Margins of every pair whose paths come within reach (the others are separated by construction).
    v_top = np.array([float(np.max(r.profile.v)) for r in refs.robots])
    clearance = float(np.max(v_top)) * T + 0.002
    pairs = _candidate_pairs(refs, D, rho, clearance, None if the_plan is None else the_plan.zones)
    # No pair within reach: the margin is not a number worth reporting (JSON has no infinity).
    best = {"margin": None, "robots": [], "time": None, "where": None}
    held_now = (dry.rates < HELD) & started & (dry.tau[:K] < refs.duration)
    if pairs:
        pi = np.array([p[0] for p in pairs])
        pj = np.array([p[1] for p in pairs])
        d = np.hypot(x[:, pi] - x[:, pj], y[:, pi] - y[:, pj])  # (K + 1, m)
        speed = dry.rates * v_top[None, :]
        lb = 0.5 * (d[:-1] + d[1:] - (speed[:, pi] + speed[:, pj]) * T)
        need = D + rho[pi] + rho[pj]
        marg = np.minimum(np.minimum(d[:-1], d[1:]), lb) - need
        kk = np.argmin(marg, axis=0)
        col = np.arange(len(pairs))
        m_min = marg[kk, col]
        q = int(np.argmin(m_min))
        k = int(kk[q])
        best = {
            "margin": round(float(m_min[q]), 9),
            "robots": [names[pi[q]], names[pj[q]]],
            "time": round(float(t[k]), 6),
            "where": [
                round(float(0.5 * (x[k, pi[q]] + x[k, pj[q]])), 6),
                round(float(0.5 * (y[k, pi[q]] + y[k, pj[q]])), 6),
            ],
        }
        for c in np.flatnonzero(m_min < 0):
            a, b = int(pi[c]), int(pj[c])
            dc = np.minimum(d[:-1, c], lb[:, c])
            coll = np.flatnonzero(dc < D)
            kind = HazardKind.COLLISION if len(coll) else HazardKind.CONTACT
            k = int(coll[0]) if len(coll) else int(np.argmax(marg[:, c] < 0))
            where = (0.5 * (x[k, a] + x[k, b]), 0.5 * (y[k, a] + y[k, b]))
            held = [names[r] for r in (a, b) if held_now[k, r]]
            if kind is HazardKind.COLLISION:
                detail = f"centres {float(dc[k]):.4f} m apart < D = {D:g} m under perfect tracking"
            else:
                detail = (
                    f"reference gap {float(np.min(d[:, c]) - D):.4f} m < rho_{names[a]} + rho_{names[b]} = "
                    f"{float(rho[a] + rho[b]):.4f} m (smallest margin {float(m_min[c]):.4f} m)"
                )
            if held:
                other = names[b] if held[0] == names[a] else names[a]
                detail += f"; robot {held[0]} is held there by the penalty inside robot {other}'s lane"
            if not setup.coordination:
                remedy = "enable coordination (coordination.method: planned certifies it)"
            elif planned:
                remedy = "smaller initial offsets (smaller tubes) or a depot off the other lane"
            elif kind is HazardKind.COLLISION:
                remedy = (
                    f"coordination.method: planned, or a priority for robot {held[0] if held else names[a]} "
                    f"over the other, or a larger gamma"
                )
            else:
                remedy = (
                    f"a margin of {float(-m_min[c]):.4f} m more: smaller initial offsets, a larger gamma, or "
                    "coordination.method: planned"
                )
            hazards.append(Hazard(kind, (names[a], names[b]), float(t[k]), where, detail, remedy))
    # Completion, deadlocks (wait-for cycles, robots held to the end).
    finished = dry.tau[-1] >= refs.duration - 1e-9
    fin_idx = np.argmax(dry.tau >= refs.duration[None, :] - 1e-9, axis=0)
    finish_time = {nm: (round(float(t[fin_idx[r]]), 6) if finished[r] else None) for r, nm in enumerate(names)}
    waits = {}
    for r, nm in enumerate(names):
        h = held_now[:, r].astype(np.int8)
        edges = np.flatnonzero(np.diff(np.concatenate([[0], h, [0]])))
        spans = [(round(float(t[a]), 6), round(float(t[b]), 6)) for a, b in zip(edges[::2], edges[1::2])]
        if spans:
            waits[nm] = spans
    for cyc in _cycles(dry.wait_for):
        hazards.append(
            Hazard(
                HazardKind.DEADLOCK,
                tuple(names[r] for r in cyc),
                float(t[-1]),
                None,
                "each waits for the next (a cycle in the wait-for graph)",
                "explicit priorities, or coordination.method: planned (acyclic by construction)",
            )
        )
    in_cycle = {r for cyc in _cycles(dry.wait_for) for r in cyc}
    for r in np.flatnonzero(~finished):
        by = sorted({names[b] for a, b in dry.wait_for if a == r})
        if r in in_cycle:
            continue
        if held_now[-1, r]:
            hazards.append(
                Hazard(
                    HazardKind.DEADLOCK,
                    (names[r],),
                    float(t[-1]),
                    (float(x[-1, r]), float(y[-1, r])),
                    "held by the penalty to the end" + (f" (by robot {', '.join(by)})" if by else ""),
                    "explicit priorities, a depot off the lane, or coordination.method: planned",
                )
            )
        else:
            hazards.append(
                Hazard(
                    HazardKind.INCOMPLETE,
                    (names[r],),
                    float(t[-1]),
                    None,
                    f"reference at {float(dry.s[-1, r]):.3f} of {float(refs.length[r]):.3f} m at the end",
                    "a longer duration",
                )
            )
    for tt, lo, hi, rule in dry.decisions:
        if "tie" in rule:
            hazards.append(
                Hazard(
                    HazardKind.TIE,
                    (lo, hi),
                    float(tt),
                    None,
                    f"the rules cannot rank them: {rule}",
                    "explicit priorities or coordination.tie_break",
                    blocking=False,
                )
            )
    st = sample_time_validity(setup)
    if st.t_star <= float(setup.sample_time):
        hazards.append(
            Hazard(
                HazardKind.SAMPLE_TIME,
                tuple(names),
                None,
                None,
                f"T = {float(setup.sample_time):g} s >= T* = {st.t_star:.4g} s, where the exact ZOH linearisation at "
                f"v_ref = {st.v_ref:g} m/s, omega_ref = {st.omega_ref:g} rad/s"
                f"{' (rest)' if st.at_rest else ''} loses convergence (spectral radius >= 1)",
                f"a sample time below {st.t_star:.4g} s, or smaller gains k_x c_x, k_theta c_theta",
            )
        )
    blocking = [h for h in hazards if h.blocking]
    reasons = []
    if blocking:
        verdict = Verdict.FAILS
    elif planned:
        verdict = Verdict.CERTIFIED
        reasons.append(
            "certified: the planned references are fixed before the run, Theorem 1's hypotheses hold on "
            "them, and every pair keeps |p_ref,i - p_ref,j| >= D + rho_i + rho_j (between samples too); "
            "by (20) V_i(t) <= V_i(0), so the continuous-time loop is collision-free. The sampled-data "
            "loop at T is not covered by Theorem 1: measure max_t V_i(t) - V_i(0) after the run."
        )
    else:
        verdict = Verdict.HOLDS
        engaged = bool(np.any(dry.rates < 1.0))
        reasons.append(
            "holds, not certified: "
            + (
                "feedback coordination acts on measured poses, so the coordinated references depend on the tracking "
                "errors; the dry run under perfect tracking is evidence, not a proof (coordination.method: planned "
                "can be certified)"
                if engaged
                else "the dry run never engages the penalties and keeps every pair outside the tubes; the margin is "
                "positive, but the run's references are not fixed before it (use coordination.method: planned)"
            )
        )
    return SafetyReport(
        method=method if setup.coordination else "no",
        verdict=verdict,
        hazards=tuple(hazards),
        rho=rho,
        theta_bound=th_b,
        V0=V0,
        names=names,
        smallest_margin=best,
        reasons=tuple(reasons),
        desired=desired,
        coordinated=coordinated,
        dry=dry,
        plan=the_plan,
        waits=waits,
        finish_time=finish_time,
        sample_time=st.to_dict(),
        seconds=time.perf_counter() - t0,
    )


def sample_time_validity(setup):
    """:func:`toolkit.sampling.sample_time_bound` over the ranges of the desired references of ``setup``.

    ``v_ref`` in [0, max v_des] and ``|omega_ref|`` up to max |omega_des| (kept inside the limits (14)),
    sampled on each robot's reference clock. Without turns on the spot the grid is restricted to
    path-following points ``omega_ref = kappa v_ref`` (|kappa| up to the largest ratio seen); with
    turns the whole box is searched. Numerical evidence (a local, linearised statement).
    """
    from .sampling import sample_time_bound

    refs, ctrl = setup.references, setup.controller
    frac = np.linspace(0.0, 1.0, 401)
    v_hi = w_hi = kappa = 0.0
    turns = False
    for f in frac:
        _, _, _, _, v, w = refs.state_at(f * refs.duration)
        av, aw = np.abs(v), np.abs(w)
        v_hi, w_hi = max(v_hi, float(av.max())), max(w_hi, float(aw.max()))
        turns = turns or bool(np.any((av < 1e-12) & (aw > 1e-12)))
        moving = av > 1e-9
        if moving.any():
            kappa = max(kappa, float(np.max(aw[moving] / av[moving])))
    v_hi = min(v_hi, 0.999 * float(ctrl.v_max))
    w_hi = min(w_hi, 0.999 * float(ctrl.omega_max))
    return sample_time_bound(ctrl, v_hi, w_hi, kappa_max=None if turns else kappa)


def prediction_outcomes(report: SafetyReport, result) -> list:
    """Every blocking hazard the analysis predicted, and whether the run made it come true.

    A predicted collision or contact comes true when the run has a collision of the same pair; a
    deadlock or an incomplete robot when the robot did not complete; a hypothesis when the run's own
    check of the coordinated references reports it.
    """
    pairs = {frozenset(c.robots) for c in result.collisions}
    run_viol = {(v.robot, v.hypothesis) for v in (result.coordinated.violations if result.coordinated else [])}
    out = []
    for h in report.hazards:
        if not h.blocking:
            continue
        if h.kind in (HazardKind.COLLISION, HazardKind.CONTACT):
            true = frozenset(h.robots) in pairs
        elif h.kind in (HazardKind.DEADLOCK, HazardKind.INCOMPLETE, HazardKind.CONFLICT):
            true = any(not result.completed.get(r, True) for r in h.robots)
        else:
            true = any((r, h.hypothesis) in run_viol for r in h.robots)
        d = h.to_dict()
        d["came_true"] = bool(true)
        out.append(d)
    return out


def tube_excursion(result, controller, report: SafetyReport) -> dict:
    """``max_k V_i(t_k) - V_i(0)`` per robot: how far the sampled-data loop leaves the tube of (20).

    Uses the controller's own ``lyapunov`` (19) on the recorded errors; a positive value is the
    sampled-data effect (Theorem 1 is a continuous-time result).
    """
    K = len(result.v)
    e = tracking_error(result.x[:K], result.y[:K], result.theta[:K], result.x_ref, result.y_ref, result.theta_ref)
    V = np.asarray(controller.lyapunov(*e), dtype=float)
    ex = V.max(axis=0) - report.V0
    err = np.hypot(result.x[:K] - result.x_ref, result.y[:K] - result.y_ref).max(axis=0)
    return {
        "per_robot": {n: round(float(ex[r]), 12) for r, n in enumerate(result.names)},
        "max_over_fleet": round(float(ex.max()), 12),
        "max_position_error": {n: round(float(err[r]), 9) for r, n in enumerate(result.names)},
        "rho": {n: round(float(report.rho[r]), 9) for r, n in enumerate(result.names)},
    }
