"""A compiled form of the loop's errors, control and ZOH stages for precomputed references (CasADi).

For a few robots the NumPy loop costs its per-call overhead at every sample, not arithmetic. Here the
same three stages, written once with the toolkit's own functions on the CasADi backend (the error
transform (3), the controller's ``ops`` form, the exact ZOH arc), become one symbolic step that CasADi
accumulates over the K samples (``mapaccum``) and evaluates in its virtual machine: one call per
trajectory. Built once per (controller, K, T) and cached in memory; no files, no compiler needed.

:func:`compiled_tracker` returns None when it cannot apply (a controller without a CasADi form, or
CasADi missing): the caller then runs the NumPy loop, which is the reference implementation.
"""

from __future__ import annotations

import time

import numpy as np

from .ops import CASADI
from .unicycle import tracking_error, zoh_step

__all__ = ["CompiledLoop", "compiled_tracker"]

_CACHE: dict = {}
_CACHE_MAX = 32


class CompiledLoop:
    """One robot's sampled-data closed loop over K samples as a CasADi ``mapaccum``.

    Parameters
    ----------
    controller : controller with a CasADi-capable call ``controller(..., ops=CASADI)``
    K : int
        Samples.
    T : float
        Sample time [s].
    """

    def __init__(self, controller, K: int, T: float):
        import casadi as ca

        t0 = time.perf_counter()
        z = ca.SX.sym("z", 3)
        r = ca.SX.sym("r", 5)
        e = tracking_error(z[0], z[1], z[2], r[0], r[1], r[2], ops=CASADI)
        v, w = controller(*e, r[3], r[4], ops=CASADI)
        nxt = zoh_step(z[0], z[1], z[2], v, w, T, ops=CASADI)
        step = ca.Function("step", [z, r], [ca.vertcat(*nxt), ca.vertcat(v, w)])
        self.loop = step.mapaccum("loop", K)
        self.K = K
        self.build_time = time.perf_counter() - t0

    def __call__(self, pose0, refs):
        """``refs`` of shape (5, K) rows ``x_ref, y_ref, theta_ref, v_ref, omega_ref``.

        Returns
        -------
        poses : ndarray, shape (3, K)
            After each step (the pose at t_{k+1} in column k).
        inputs : ndarray, shape (2, K)
            ``(v, omega)`` at each sample.
        """
        x, u = self.loop(np.asarray(pose0, dtype=float), refs)
        return np.asarray(x), np.asarray(u)


def compiled_tracker(controller, K: int, T: float):
    """The cached :class:`CompiledLoop` of ``(controller, K, T)``, or None when it cannot be built."""
    try:
        key = (controller, int(K), float(T))
        hash(key)
    except TypeError:
        return None
    if key in _CACHE:
        return _CACHE[key]
    try:
        loop = CompiledLoop(controller, K, T)
    except Exception:  # noqa: BLE001 - no CasADi form of this controller: the NumPy loop runs instead (remembered)
        loop = None
    if len(_CACHE) >= _CACHE_MAX:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = loop
    return loop
