"""The fleet harness: a scenario's setup in, a run's result out, through the one loop of :mod:`toolkit.fleet.loop`.

Every sample: measure poses -> distances to collision (29) -> priority penalties (31) (or planned
clock rates) -> reference speeds ``v_ref = v_des * penalty`` -> reference poses on the paths ->
errors (3) -> controller -> actuators -> exact zero-order-hold motion of every robot (arrays of
shape (n,), no loop over robots or pairs). Collisions are detected between samples, on the true
poses: for every pair that can meet within a sample, the distance along both exact arcs is minimised.

:func:`simulate` runs a :class:`~toolkit.fleet.setup.FleetSetup` on the loop that
:func:`toolkit.fleet.backends.select` picks (the NumPy loop or the compiled kernel) and returns a
:class:`~toolkit.fleet.result.FleetResult`.
"""

from __future__ import annotations

import time

import numpy as np

from toolkit.fleet.assumptions import check_references
from toolkit.fleet.backends import select
from toolkit.fleet.loop.build import build_loop
from toolkit.fleet.loop.recorders import FullRecorder, PairRecorder, SummaryRecorder
from toolkit.fleet.loop.state import Status
from toolkit.fleet.result import FleetResult
from toolkit.fleet.setup import FleetSetup
from toolkit.model.unicycle import wrap_angle

__all__ = ["simulate"]


def simulate(setup: FleetSetup, progress=None, backend: str | None = None) -> FleetResult:
    """Run the coordinated fleet.

    Parameters
    ----------
    setup : FleetSetup
    progress : callable, optional
        Called as ``progress(k, K)`` every 250 samples.
    backend : {"auto", "numpy", "kernel"} or None
        The loop that runs (:func:`toolkit.fleet.backends.select`; None: ``$CFTC_BACKEND`` or auto).

    Returns
    -------
    FleetResult
        Its ``status`` is ``aborted`` (with the ``reason``) when a stage raised or the run was
        interrupted; it then holds what was computed up to the last completed sample.
    """
    lp, K, st0 = build_loop(setup)
    refs, ctrl, n, T, D = setup.references, setup.controller, lp.n, lp.T, lp.D
    full = setup.record == "full"
    rec = FullRecorder(keep_tau=refs.has_turns) if full else SummaryRecorder(ctrl, T, setup.a_ref_max, refs.names)
    record_pairs = (n <= 32) if setup.record_pairs is None else setup.record_pairs
    recorders = [rec]
    if record_pairs:
        pairs = PairRecorder(D)
        recorders.append(pairs)
    # The backend is chosen here, per run, from the assembled loop: the NumPy loop (the reference) or the compiled
    # kernel where it runs this loop exactly as the NumPy loop would (toolkit.fleet.backends).
    runner, backend, backend_reason = select(lp, K, recorders, backend)
    t_run, c_run = time.perf_counter(), time.process_time()
    st, status, reason = runner(lp, st0, K, recorders, progress, stop_on_collision=setup.stop_on_collision)
    elapsed, cpu = time.perf_counter() - t_run, time.process_time() - c_run
    K = st.k
    ser = rec.series(K, st)
    names = refs.names
    x, y = st.x, st.y
    tau = st.tau
    s_end = refs.profile_at(tau)[0]
    if full:
        ser.s[K] = s_end
    else:
        ser.s = np.vstack([np.zeros(n), s_end])
    ser.theta = wrap_angle(ser.theta)
    xr_end, yr_end, _ = refs.pose(s_end)
    err_end = np.hypot(x - xr_end, y - yr_end)
    completed = {
        nm: bool(tau[r] >= refs.duration[r] and err_end[r] <= setup.completion_tolerance) for r, nm in enumerate(names)
    }
    # A finish time is when the reference reached its end, for a robot that completed: a robot stopped by a fault,
    # held for good or still away from its end has none (null), and the reason says why.
    stopped_end = setup.faults.stopped(K * T) if setup.faults is not None else np.zeros(n, dtype=bool)
    finish_time, unfinished = {}, {}
    for r, nm in enumerate(names):
        done = completed[nm] and not np.isnan(st.finish[r])
        finish_time[nm] = round(float(st.finish[r]), 6) if done else None
        if done:
            continue
        if stopped_end[r]:
            unfinished[nm] = "stopped for good by a declared fault"
        elif tau[r] >= refs.duration[r]:
            unfinished[nm] = (
                f"its reference reached the end, the robot did not: {float(err_end[r]):.4f} m from it at the end "
                f"(completion tolerance {float(setup.completion_tolerance):g} m)"
            )
        else:
            unfinished[nm] = f"its reference is at {float(s_end[r]):.3f} of {float(refs.length[r]):.3f} m at the end"
    t_chk = time.perf_counter()
    t_all = np.arange(K + 1) * T
    if full:
        coordinated = (
            check_references(
                t_all[:K],
                ser.v_ref,
                ser.omega_ref,
                ctrl,
                names,
                label="coordinated references",
                a_ref_max=setup.a_ref_max,
            )
            if K
            else None
        )
    else:
        coordinated = ser.online
    check_seconds = time.perf_counter() - t_chk
    deadlocked = _deadlocked(setup, st, completed, names, K * T)
    for nm in deadlocked:
        unfinished[nm] = "waits for good (a deadlock): " + unfinished.get(nm, "")
    if status is None:
        status = Status.COMPLETED
        if not all(completed.values()):
            # Waiting for good (a wait-for cycle, or for a robot that cannot move) is a deadlock; a run that
            # merely ended while robots were still waiting for moving ones is incomplete.
            status = Status.DEADLOCK if deadlocked else Status.INCOMPLETE
    best, collisions, _ = st.contact
    all_i, all_j = np.triu_indices(n, k=1) if record_pairs else (np.zeros(0, np.intp), np.zeros(0, np.intp))
    PD = pairs.finish(K, x, y) if record_pairs else None
    rules = getattr(lp.coordinator, "rules", None)
    nbrs = lp.neighbour_list
    return FleetResult(
        names=names,
        t=t_all if full else t_all[[0, K]],
        x=ser.x,
        y=ser.y,
        theta=ser.theta,
        s=ser.s,
        references=refs,
        v_des=ser.v_des,
        v_ref=ser.v_ref,
        omega_ref=ser.omega_ref,
        v=ser.v,
        omega=ser.omega,
        pairs=tuple((names[a], names[b]) for a, b in zip(all_i, all_j)),
        pair_distance=PD,
        min_distance=best[0],
        min_distance_pair=best[1],
        min_distance_time=best[2],
        collisions=tuple(collisions),
        completed=completed,
        finish_time=finish_time,
        longest_stop={nm: round(float(st.wait_max[r]), 6) for r, nm in enumerate(names)},
        coordinated=coordinated,
        status=status,
        stats={
            "steps": K,
            "robots": n,
            "seconds": round(elapsed, 4),
            "cpu_seconds": round(cpu, 6),  # the process's CPU time in the loop (benchmarks on a shared machine)
            "record": setup.record,
            "check_seconds": round(check_seconds, 4),
            "robot_steps_per_s": round(K * n / elapsed, 1) if elapsed > 0 else None,
            "neighbour_rebuilds": nbrs.rebuilds,
        },
        decisions=tuple(rules.decisions) if rules is not None else (),
        reason=reason,
        series=ser,
        backend=backend,
        backend_reason=backend_reason,
        deadlocked=deadlocked,
        unfinished=unfinished,
    )


def _deadlocked(setup, st, completed, names, t_end):
    """Names of the robots waiting for good at the end of a run.

    Planned: the robots the plan holds for ever (``setup.held_for_good``) that did not complete. Feedback:
    a robot held by the penalty (``wait_now > 0``) waits for good when every robot within the penalty's
    reach of it cannot move either: it has finished, stopped for good (a fault) or is itself held.
    """
    if setup.clock_rates is not None:
        return tuple(names[r] for r in setup.held_for_good if not completed[names[r]])
    held = (st.wait_now > 0) & ~np.array([completed[nm] for nm in names])
    if not held.any():
        return ()
    n = len(names)
    stopped = setup.faults.stopped(t_end) if setup.faults is not None else np.zeros(n, dtype=bool)
    done = st.tau >= setup.references.duration
    immobile = held | stopped | done
    reach = float(setup.diameter) + float(setup.gamma) + 2 * float(setup.controller.v_max) * float(setup.sample_time)
    return tuple(names[r] for r in _waiting_for_good(st.x, st.y, held, immobile, reach))


def _waiting_for_good(x, y, held, immobile, reach):
    """Held robots ``r`` with a robot nearer than ``reach`` (``hypot < reach``) and only immobile ones there."""
    n = len(x)
    if n <= 512 or not (np.isfinite(x).all() and np.isfinite(y).all()):
        d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
        near = (d < reach) & ~np.eye(n, dtype=bool)
        return [r for r in np.flatnonzero(held) if near[r].any() and np.all(immobile[near[r]])]
    # Large fleets: candidates from a tree (a radius widened past any rounding), then the same hypot test per row.
    hr = np.flatnonzero(held)
    from scipy.spatial import cKDTree  # here, not at import: scipy.spatial costs 0.5-1 s

    cands = cKDTree(np.column_stack([x, y])).query_ball_point(np.column_stack([x[hr], y[hr]]), reach * (1 + 1e-9))
    out = []
    for r, c in zip(hr, cands):
        c = np.asarray(c, dtype=np.intp)
        c = c[c != r]
        nb = c[np.hypot(x[r] - x[c], y[r] - y[c]) < reach]
        if len(nb) and np.all(immobile[nb]):
            out.append(r)
    return out
