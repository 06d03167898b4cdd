"""The sampled-data fleet loop, once: :func:`step` advances a :class:`~toolkit.fleet.loop.state.FleetState`.

One step takes the state at sample time ``t_k = k T`` to the state at ``t_{k+1}`` through explicit
stages, each an object with a ``typing.Protocol`` that the :class:`~toolkit.fleet.loop.state.Loop` holds
and a user may replace:

1. **measure** (:class:`~toolkit.fleet.stages.sensing.Sensor`): true poses -> measured poses; blind faults
   freeze them;
2. **coordinate** (:class:`~toolkit.fleet.stages.coordination.Coordinator`): measured poses -> the clock
   rate ``P_i`` of each robot, the penalty product (31) on the distances (29) (feedback, the paper), or
   a planned table ``clock_rates[k]`` (a schedule computed before the run, which replaces the penalty);
3. **references** (:class:`~toolkit.fleet.loop.state.ReferenceSource`): the reference pose and desired
   rates at the clocks ``tau``, ``v_ref = v_des P``, ``omega_ref = omega_des P``; then **advance the
   reference clocks** by ``P T``;
4. **errors** (3) of the measured pose,
5. **control** (the controller, e.g. (32)),
6. **actuate** (:class:`~toolkit.fleet.stages.actuation.Actuator`; stop and slow faults scale what is
   delivered),
7. **move** by the exact ZOH arc (:func:`~toolkit.model.unicycle.zoh_step`),
8. **collisions** between samples on the true poses
   (:class:`~toolkit.fleet.stages.collisions.CollisionDetector`).

The coordinator sees measured poses; the collision detector and the metrics see true poses.
:func:`step` returns a new state and a :class:`~toolkit.fleet.loop.state.Sample` (what recorders keep);
it does not modify the arrays of the state it is given. Two helpers carried in the state are updated in
place for speed: the neighbour lists (a cache; any superset of the pairs in reach gives the same step) and
the latch of rule priorities. A state is therefore advanced, not forked.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from toolkit.fleet.loop.state import FleetState, Loop, Sample, Status
from toolkit.fleet.stages.coordination import distances_to_collision
from toolkit.model.unicycle import tracking_error
from toolkit.startup import interrupt_raised

_count = np.count_nonzero  # a C call, several times cheaper than ndarray.any() on small arrays

__all__ = ["step", "run", "with_stages"]


def step(st: FleetState, lp: Loop):
    """One sample of the loop: ``(state at t_k, loop) -> (state at t_{k+1}, Sample)``.

    Parameters
    ----------
    st : FleetState
    lp : Loop

    Returns
    -------
    FleetState, Sample
    """
    k, T = st.k, lp.T
    t = k * T
    x, y, th, tau = st.x, st.y, st.th, st.tau
    # 1. measure
    sensing, (xm, ym, thm) = lp.sensor.measure(st.sensing, k, x, y, th)
    held = st.held_pose
    if lp.any_blind:
        blind = lp.faults.blind(t)
        if blind is not None and held is not None:
            xm, ym, thm = (np.where(blind, h, m) for h, m in zip(held, (xm, ym, thm)))
        held = (xm, ym, thm)
    # 3a. references at the clocks (before the penalty)
    s, xr, yr, thr, v_des, w_des = lp.references.reference(k, tau)
    # 2. coordinate on the measured poses
    if lp.neighbours is None:
        i = j = lp.no_pairs
        delta = delta_true = lp.no_delta
    elif lp.exact_sensing:
        i, j = lp.neighbours(x, y)
        delta = delta_true = distances_to_collision(x, y, lp.D, i, j) if len(i) else lp.no_delta
    else:
        # One list of the true positions serves both while every measurement is within pair_margin / 2.
        i, j = i_true, j_true = lp.neighbours(x, y)
        err2 = np.max((xm - x) ** 2 + (ym - y) ** 2)
        if not err2 <= (0.5 * lp.pair_margin) ** 2:
            i, j = lp.measured_neighbours(xm, ym)
        delta = distances_to_collision(xm, ym, lp.D, i, j) if len(i) else np.zeros(0)
        delta_true = distances_to_collision(x, y, lp.D, i_true, j_true) if len(i_true) else np.zeros(0)
    coord, factor = lp.coordinator.coordinate(st.coordination, k, t, xm, ym, thm, s, i, j, delta)
    # 3b. the references with the penalty; 3c. advance the clocks over the sample
    if lp.any_start:
        started = t >= lp.start_time
        v_ref = np.where(started, v_des * factor, 0.0)
        w_ref = np.where(started, w_des * factor, 0.0)
        run_ = np.clip(t + T - lp.start_time, 0.0, T)
    else:
        v_ref, w_ref = v_des * factor, w_des * factor
        run_ = T
    holding = factor < 0.05
    if _count(holding):
        holding &= tau < lp.duration
        if lp.any_start:
            holding &= run_ > 0
        wait_now = np.where(holding, st.wait_now + T, 0.0)
        wait_max = np.maximum(st.wait_max, wait_now)
    else:  # nobody held: wait_now = 0 and max(wait_max, 0) = wait_max (wait_max >= +0)
        wait_now, wait_max = lp.zeros, st.wait_max
    tau_next = tau + factor * run_
    reached = tau_next >= lp.duration
    finish = st.finish
    if _count(reached):
        newly = np.isnan(finish) & reached
        if _count(newly):
            finish = np.where(newly, t + T, finish)
    # 4. errors of the measured pose (3), 5. control
    x_e, y_e, th_e = tracking_error(xm, ym, thm, xr, yr, thr)
    v, w = lp.law(x_e, y_e, th_e, v_ref, w_ref)
    # 6. actuate
    actuation, (va, wa) = lp.actuator.apply(st.actuation, k, v, w, T)
    if lp.faults is not None:
        f = lp.faults.delivered(t)
        va, wa = va * f, wa * f
    # 8. collisions between samples, on the true poses and the delivered rates
    contact = st.contact
    if lp.collisions is not None:
        if not lp.exact_sensing and lp.neighbours is not None:
            i, j = i_true, j_true
        contact = lp.collisions.detect(contact, t, x, y, th, va, wa, i, j, delta_true)
    # 7. move by the exact ZOH arc
    x1, y1, th1 = lp.motion(x, y, th, va, wa, T)
    # Positional construction of the named tuples: the same fields, a fraction of the keyword cost per sample.
    nxt = FleetState(k + 1, x1, y1, th1, tau_next, sensing, actuation, coord, contact, held, wait_now, wait_max, finish)
    return nxt, Sample(k, t, x, y, th, xm, ym, thm, s, xr, yr, v_des, v_ref, w_ref, x_e, y_e, v, w, va, wa, factor, tau)


def run(
    lp: Loop,
    state: FleetState,
    K: int,
    recorders=(),
    progress=None,
    stop_on_collision: bool = False,
    catch: bool = True,
):
    """Advance ``state`` by up to ``K`` steps, feeding every sample to the recorders.

    An exception raised inside a stage (a user's sensor model, say) or an interrupt (Ctrl-C) ends the
    run with what it has: the state of the last completed sample and the reason.

    Parameters
    ----------
    lp : Loop
        The stages and constants of the run.
    state : FleetState
        The state to advance (at sample ``state.k``).
    K : int
        Number of samples to run.
    recorders : sequence of Recorder
        Each gets ``start(K, n, state)`` once and ``record(sample)`` every sample.
    progress : callable, optional
        Called as ``progress(k, K)`` every 250 samples.
    stop_on_collision : bool
        End the run at the first collision (status ``COLLIDED``).
    catch : bool
        End the run on an exception or an interrupt with status ``ABORTED`` (False: let it propagate).

    Returns
    -------
    state : FleetState
        After the last completed step.
    status : Status or None
        ``COLLIDED`` when stopped at a collision, ``ABORTED`` on an exception, else None.
    reason : str

    With ``catch=False`` exceptions propagate (library use without a result to save).
    """
    for r in recorders:
        r.start(K, lp.n, state)
    status, reason = None, ""
    try:
        for _ in range(K):
            state, sample = step(state, lp)
            for r in recorders:
                r.record(sample)
            if stop_on_collision and state.contact is not None and state.contact[1]:
                status = Status.COLLIDED
                break
            if progress is not None and sample.k % 250 == 0:
                progress(sample.k, K)
    except (KeyboardInterrupt, Exception) as exc:  # noqa: BLE001 - a failing stage ends the run with what it has
        # a Ctrl-C, or one that a C extension in a stage reported as another error
        renamed = not isinstance(exc, KeyboardInterrupt) and interrupt_raised()
        interrupted = renamed or isinstance(exc, KeyboardInterrupt)
        if not catch:
            if renamed:
                raise KeyboardInterrupt from None
            raise
        status = Status.ABORTED
        reason = (
            f"interrupted at t = {state.k * lp.T:.2f} s (KeyboardInterrupt)"
            if interrupted
            else f"{type(exc).__name__} in the loop at t = {state.k * lp.T:.2f} s: {exc}"
        )
    return state, status, reason


def with_stages(lp: Loop, **stages) -> Loop:
    """A copy of ``lp`` with some stages replaced (``sensor=..., actuator=...``).

    Parameters
    ----------
    lp : Loop
        The loop to copy.
    **stages
        The stages to replace, by field name of :class:`~toolkit.fleet.loop.state.Loop`.

    Returns
    -------
    Loop
        A new loop; ``lp`` is unchanged.
    """
    return replace(lp, **stages)
