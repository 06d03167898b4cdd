"""Batched uncoordinated tracking of precomputed references: the one loop, without coordination or pairs.

:func:`track` runs n single-robot loops side by side on the NumPy loop of :mod:`toolkit.fleet.loop` (or,
for a few robots with ideal stages, the compiled loop of :mod:`toolkit.fleet.tracking.compiled`);
:func:`track_disturbed` is :func:`track` with the measure and actuate stages of a
:class:`~toolkit.fleet.stages.disturbances.Disturbances`.
"""

from __future__ import annotations

import numpy as np

from toolkit.errors import ParameterError
from toolkit.fleet.loop.recorders import FullRecorder
from toolkit.fleet.loop.sampled import run
from toolkit.fleet.loop.state import Loop, TableReferences
from toolkit.fleet.stages.actuation import IdealActuator
from toolkit.fleet.stages.coordination import Uncoordinated
from toolkit.fleet.stages.disturbances import Disturbances
from toolkit.fleet.stages.sensing import PerfectSensor

__all__ = ["track", "track_disturbed"]


def track(
    controller,
    x_ref,
    y_ref,
    theta_ref,
    v_ref,
    omega_ref,
    initial_pose,
    T,
    sensor=None,
    actuator=None,
    errors=False,
    compiled=None,
):
    """Batched uncoordinated tracking of precomputed references: the one loop, without coordination or pairs.

    Parameters
    ----------
    controller : Kostic2009-like
    x_ref, y_ref, theta_ref, v_ref, omega_ref : ndarray, shape (K, n)
        References at the samples.
    initial_pose : tuple of 3 arrays, shape (n,)
    T : float
        Sample time [s].
    sensor, actuator : optional
        The measure and actuate stages (default: exact).
    errors : bool
        Also return the errors (3) of the *true* pose, shape (K, n) each.
    compiled : bool or None
        Run the errors, control and ZOH stages compiled (:mod:`toolkit.fleet.tracking.compiled`, CasADi) instead of the
        NumPy loop. None: when it pays, i.e. for at most 4 robots with ideal sensing and actuation and a
        controller that has a CasADi form (the NumPy loop otherwise). The two agree to round-off.

    Returns
    -------
    tuple
        ``(x, y, theta)`` true poses of shape (K + 1, n) and ``(v, omega)`` commands of shape (K, n);
        with ``errors``, a third item ``(x_e, y_e, theta_e)``.
    """
    K, n = v_ref.shape
    ideal = sensor is None and actuator is None
    if compiled or (compiled is None and ideal and n <= 4):
        out = _track_compiled(
            controller, (x_ref, y_ref, theta_ref, v_ref, omega_ref), initial_pose, T, K, n, strict=bool(compiled)
        )
        if out is not None:
            if errors:
                from toolkit.model.unicycle import tracking_error

                (X, Y, TH), _ = out
                out = out + (tracking_error(X[:K], Y[:K], TH[:K], x_ref, y_ref, theta_ref),)
            return out
    refs = TableReferences(x_ref, y_ref, theta_ref, v_ref, omega_ref)
    lp = Loop(
        references=refs,
        controller=controller,
        T=float(T),
        n=n,
        names=tuple(map(str, range(n))),
        start_time=np.zeros(n),
        duration=np.full(n, np.inf),
        coordinator=Uncoordinated(n),
        sensor=PerfectSensor() if sensor is None else sensor,
        actuator=IdealActuator() if actuator is None else actuator,
    )
    rec = FullRecorder()
    st, _, _ = run(lp, lp.initial_state(initial_pose), K, [rec], catch=False)
    ser = rec.series(st.k, st)
    out = ((ser.x, ser.y, ser.theta), (ser.v, ser.omega))
    if errors:
        from toolkit.model.unicycle import tracking_error

        out = out + (tracking_error(ser.x[:K], ser.y[:K], ser.theta[:K], x_ref, y_ref, theta_ref),)
    return out


def _track_compiled(controller, rows, initial_pose, T, K, n, strict):
    from toolkit.fleet.tracking.compiled import compiled_tracker

    loop = compiled_tracker(controller, K, T)
    if loop is None:
        if strict:
            raise ParameterError(f"compiled: this controller has no CasADi form, got {type(controller).__name__}")
        return None
    X, Y, TH = (np.empty((K + 1, n)) for _ in range(3))
    V, W = np.empty((K, n)), np.empty((K, n))
    p0 = [np.asarray(a, dtype=float) for a in initial_pose]
    for r in range(n):
        poses, u = loop([p0[0][r], p0[1][r], p0[2][r]], np.vstack([a[:, r] for a in rows]))
        X[0, r], Y[0, r], TH[0, r] = p0[0][r], p0[1][r], p0[2][r]
        X[1:, r], Y[1:, r], TH[1:, r] = poses
        V[:, r], W[:, r] = u
    return (X, Y, TH), (V, W)


def track_disturbed(controller, x_ref, y_ref, theta_ref, v_ref, omega_ref, initial_pose, T, dist: Disturbances):
    """:func:`track` with the measure and actuate stages of ``dist``.

    Parameters
    ----------
    controller : Kostic2009-like
    x_ref, y_ref, theta_ref, v_ref, omega_ref : ndarray, shape (K, n)
        References at the samples [m, m, rad, m/s, rad/s].
    initial_pose : tuple of 3 arrays, shape (n,)
    T : float
        Sample time [s].
    dist : Disturbances
        Camera noise, latency, actuator lag and deadband.

    Returns
    -------
    tuple
        ``(x, y, theta)`` of shape (K + 1, n) (true poses), ``(v, omega)`` commands (K, n), and the
        errors ``(x_e, y_e, theta_e)`` of the true pose (K, n).
    """
    return track(
        controller,
        x_ref,
        y_ref,
        theta_ref,
        v_ref,
        omega_ref,
        initial_pose,
        T,
        sensor=dist.sensor(),
        actuator=dist.actuator(),
        errors=True,
    )
