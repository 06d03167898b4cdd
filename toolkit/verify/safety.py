"""Safety analysis of a fleet before any run: dry run, tracking tubes, hazards, verdict.

*Dry run.* Every robot's reference clock is advanced with the coordination
penalties computed on the references themselves (perfect tracking): the paper's
feedback penalties (29)-(31) evaluated at the reference poses, or the planned
rate table (:mod:`toolkit.fleet.planning.planned`). No controller is needed; the recurrence is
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
The sampled-data loop (ZOH at T) is not covered by Theorem 1: the robust step
(:mod:`toolkit.verify.robust_check`) covers it, with the declared measurement
bounds and latency.

*Verdicts.* ``certified``: planned mode, every margin positive, Theorem 1's
hypotheses hold on the desired and the coordinated references, every robot
finishes (a proof for the continuous-time loop), *and* the robust certificate
holds for the sampled-data loop at T with the declared sensing and covers every
declared fault and model. ``no hazard predicted (not a proof)`` (JSON
``unproven``): no hazard is predicted, but nothing is proved (feedback
coordination acts on measured poses; or the robust certificate breaks, and the
reason names the margin; or a fault it does not cover is declared).
``fails``: a hazard or a violated hypothesis.
"""

from __future__ import annotations

import time

import numpy as np

from toolkit.fleet.assumptions import check_desired_references, check_references
from toolkit.fleet.planning.planned import zone_clearance
from toolkit.model.unicycle import tracking_error
from toolkit.verify.dryrun import (
    HELD,
    DryRun,
    _candidate_pairs,
    _cycles,
    between_samples,
    dry_run_feedback,
    dry_run_planned,
    plan_for,
    tie_ranks,
    tracking_tubes,
    tube_radius,
)
from toolkit.verify.hazards import Hazard, HazardKind, SafetyReport, Verdict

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
    "between_samples",
    "voided_hypotheses",
]


def analyse(setup, method: str = "feedback", desired=None) -> SafetyReport:
    """Safety analysis of a fleet before the run.

    Parameters
    ----------
    setup : FleetSetup
        The scenario's setup (``clock_rates`` is ignored: the plan is rebuilt for ``method="planned"``).
    method : {"feedback", "planned"}
    desired : AssumptionReport, optional
        Theorem 1 on the setup's desired references, when the caller has it already
        (:func:`toolkit.fleet.assumptions.check_desired_references` of the same references and settings).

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
    if desired is None:
        desired = check_desired_references(refs, ctrl, T, setup.duration, setup.a_ref_max)
    coordinated = check_references(
        t[:K], v_ref, w_ref, ctrl, names, label=f"coordinated references ({method} dry run)", a_ref_max=setup.a_ref_max
    )
    hazards = []
    windows = _fault_windows(setup, T)
    for rep in (desired, coordinated):
        seen = set()
        for v in rep.violations:
            if (v.robot, v.hypothesis) in seen:
                continue
            if rep is coordinated and any(a <= v.time <= b for a, b in windows.get(v.robot, ())):
                continue  # the plan follows a declared stop or slow-down there: voided, and said so below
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
    clearance = zone_clearance(v_top, T)
    pairs = _candidate_pairs(refs, D, rho, clearance, None if the_plan is None else the_plan.zones)
    # No pair within reach: the margin is not a number worth reporting (JSON has no infinity).
    best = {"margin": None, "robots": [], "time": None, "where": None}
    held_now = (dry.rates < HELD) & started & (dry.tau[:K] < refs.duration)
    if pairs:
        pi = np.array([p[0] for p in pairs])
        pj = np.array([p[1] for p in pairs])
        d = np.hypot(x[:, pi] - x[:, pj], y[:, pi] - y[:, pj])  # (K + 1, m)
        speed = dry.rates * v_top[None, :]
        lb = 0.5 * (d[:-1] + d[1:] - between_samples(speed[:, pi], speed[:, pj], T))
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
                "move a depot or the stopped robot off the other robots' lanes, or another route"
                if planned
                else "explicit priorities, or coordination.method: planned (acyclic by construction)",
            )
        )
    in_cycle = {r for cyc in _cycles(dry.wait_for) for r in cyc}
    stopped = _stopped_robots(setup)
    suggested = None
    if planned:
        held_good = set(the_plan.held_for_good)
        late = [r for r in np.flatnonzero(~finished) if r not in held_good and r not in stopped]
        fin = the_plan.finish_time
        if late and fin is not None and np.all(np.isfinite(fin[late])):
            suggested = float(np.ceil(float(np.max(fin[late])) + 2.0))
    else:
        # A held robot waits for good when what it waits for cannot move either (finished, stopped, held).
        immobile = set(np.flatnonzero(finished)) | set(stopped) | {int(r) for r in np.flatnonzero(held_now[-1])}
        held_good = {
            int(r)
            for r in np.flatnonzero(~finished & held_now[-1])
            if all(b in immobile for a, b in dry.wait_for if a == r)
        }
    for r in np.flatnonzero(~finished):
        r = int(r)
        by = sorted({names[b] for a, b in dry.wait_for if a == r})
        if r in in_cycle:
            continue
        if r in stopped:
            hazards.append(
                Hazard(
                    HazardKind.INCOMPLETE,
                    (names[r],),
                    float(stopped[r]),
                    None,
                    "stops for good (a declared fault): its path is not completed",
                    "remove the fault",
                    blocking=False,
                )
            )
        elif r in held_good:
            why = "held at its hold point for good" if planned else "held by the penalty for good"
            hazards.append(
                Hazard(
                    HazardKind.DEADLOCK,
                    (names[r],),
                    float(t[-1]),
                    (float(x[-1, r]), float(y[-1, r])),
                    why + (f" (waits for robot {', '.join(by)})" if by else ""),
                    "explicit priorities, a depot off the lane, or coordination.method: planned"
                    if not planned
                    else "move the depot or the stopped robot off the lane, or another route",
                )
            )
        else:
            more = f"a duration of at least {suggested:g} s" if suggested is not None else "a longer duration"
            hazards.append(
                Hazard(
                    HazardKind.INCOMPLETE,
                    (names[r],),
                    float(t[-1]),
                    None,
                    f"reference at {float(dry.s[-1, r]):.3f} of {float(refs.length[r]):.3f} m at the end"
                    + (f" (still waiting for robot {', '.join(by)})" if held_now[-1, r] and by else "")
                    + ": the run is too short, not a deadlock",
                    more,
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
    st = sample_time_validity(setup, dry)
    hazards.extend(st.hazards())
    if not planned:
        hazards += _fault_hazards(setup)
    voided = voided_hypotheses(setup)
    blocking = [h for h in hazards if h.blocking]
    reasons = []
    robust = None
    if blocking:
        verdict = Verdict.FAILS
    elif planned:
        from toolkit.verify.robust_check import robust_step

        robust = robust_step(setup, dry)
        nominal = (
            "the planned references are fixed before the run, Theorem 1's hypotheses hold on them, and every pair "
            "keeps |p_ref,i - p_ref,j| >= D + rho_i + rho_j (between samples too), so by (20) the continuous-time "
            "loop with the exact pose is collision-free"
        )
        if robust.certified:
            verdict = Verdict.CERTIFIED
            if robust.by == "funnel":
                reasons.append(
                    f"certified: {nominal}; and the funnels around the nominal run of the sampled-data loop at "
                    f"T = {T:g} s with {robust.sensing.describe()} never meet (D + r_i + r_j around the nominal "
                    "positions, between samples too)"
                )
            else:
                reasons.append(
                    f"certified: {nominal}; and the robust tubes of the sampled-data loop at T = {T:g} s with "
                    f"{robust.sensing.describe()} never meet (D + rho_i(t) + rho_j(t), between samples too)"
                )
        else:
            verdict = Verdict.UNPROVEN
            reasons.append(f"no hazard predicted, not a proof: {nominal}, but {robust.reason}")
    else:
        verdict = Verdict.UNPROVEN
        engaged = bool(np.any(dry.rates < 1.0))
        reasons.append(
            "no hazard predicted, not a proof: "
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
        voided=tuple(voided),
        suggested_duration=suggested,
        robust=robust,
    )


def _fault_windows(setup, T: float) -> dict:
    """``{robot name: [(from, to)]}`` [s]: where a declared stop or slow-down shapes the planned clock."""
    out = {}
    if setup.faults is None:
        return out
    names = setup.references.names
    for f in setup.faults.faults:
        if f.kind in ("stop", "slow"):
            out.setdefault(names[f.robot], []).append((f.at - 2 * T, f.end + 2 * T))
    return out


def _stopped_robots(setup) -> dict:
    """``{robot: stop time [s]}`` of the declared stop faults."""
    f = setup.faults
    if f is None:
        return {}
    out = {}
    for x in f.faults:
        if x.kind == "stop":
            out[x.robot] = min(out.get(x.robot, np.inf), float(x.at))
    return out


def voided_hypotheses(setup) -> list:
    """``[(hypothesis, why)]``: the hypotheses of the certificate that the setup's declared models void.

    Theorem 1 and the tube (20) assume the exact pose is measured and the commanded input is applied,
    for every robot and all the time; a fault (stop, blind, slow), sensing noise or latency, or an
    actuator model breaks that for the robots it concerns.
    """
    out = []
    sensor, act, faults = setup.sensor, setup.actuator, setup.faults
    names = setup.references.names
    if sensor is not None and not getattr(sensor, "exact", False):
        out.append(("exact pose measurement (18), (20)", "sensing noise or latency of every robot"))
    if act is not None and not getattr(act, "exact", False):
        out.append(("the commanded input is the applied one (4)", "the actuator model of every robot"))
    if faults is not None:
        words = {"stop": "stops for good", "blind": "pose measurement frozen", "slow": "actuators deliver a fraction"}
        for f in faults.faults:
            hyp = "exact pose measurement (18), (20)" if f.kind == "blind" else "the commanded input is applied (4)"
            out.append((hyp, f"robot {names[f.robot]}: {words[f.kind]} from t = {f.at:g} s"))
    return out


def _fault_hazards(setup) -> list:
    """Feedback mode: the deadlocks and collisions the declared stop faults predict (:mod:`toolkit.fleet.stages`)."""
    from toolkit.fleet.stages.faults import fault_consequences

    if setup.faults is None or not setup.faults.faults:
        return []
    cons = fault_consequences(setup.references, setup.faults, float(setup.diameter), float(setup.gamma), setup.ranks)
    out = []
    for c in cons:
        if not c.kind.startswith("predicted"):
            continue
        kind = HazardKind.DEADLOCK if c.kind == "predicted deadlock" else HazardKind.COLLISION
        out.append(Hazard(kind, (c.robot,), c.time, None, f"{c.kind}: {c.reason}", "remove the fault or reroute"))
    return out


def sample_time_validity(setup, dry=None):
    """:func:`toolkit.verify.sampling_fleet.fleet_sample_time` over the operating points each robot's references visit.

    The points are ``(v_ref, omega_ref)`` at every sample instant ``k T``: the desired references
    (turns on the spot carry their ramped ``omega_ref``, before the start the robot is at rest) and,
    with a dry run ``dry``, the coordinated ones ``(P v_des, P omega_des)`` it produces. Each robot gets
    its own T*, bound at a point it visits, never a pairing of one robot's speed with another's turn
    rate. Numerical evidence (a local, linearised statement), see :mod:`toolkit.verify.sampling`.
    """
    from toolkit.verify.sampling_fleet import fleet_sample_time

    refs, ctrl, T = setup.references, setup.controller, float(setup.sample_time)
    K = int(round(float(setup.duration) / T))
    t = np.arange(K + 1) * T
    _, v, w, _, _, _ = refs.desired(t)
    source = "desired references"
    if dry is not None:
        k = dry.rates.shape[0]
        _, _, _, _, vd, wd = refs.state_at(dry.tau[:k])
        started = dry.t[:k, None] >= refs.start_time[None, :]
        t = np.concatenate([t, dry.t[:k]])
        v = np.vstack([v, np.where(started, vd * dry.rates, 0.0)])
        w = np.vstack([w, np.where(started, wd * dry.rates, 0.0)])
        source = "desired and coordinated (dry run) references"
    return fleet_sample_time(ctrl, refs.names, t, v, w, T, source=source)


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
