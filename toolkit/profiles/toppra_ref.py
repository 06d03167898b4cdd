"""The same profile problem handed to toppra, the independent reference solver.

toppra is an optional dependency (the ``test`` extra): it checks the sweep
and the NLP in the tests and stands beside them in ``cftc bench``. The path
is the identity ``q(s) = s`` of one joint, so toppra's joint velocity is the
path speed; the caps enter as a grid-varying velocity constraint and the
tangential limit as a joint acceleration constraint (collocation, as the
sweep). ``ParametrizeConstAccel`` is the exact parametrizer; the default
spline one overshoots the limits.
"""

from __future__ import annotations

import time

import numpy as np

from .grid import Grid
from .limits import ProfileLimits
from .result import interval_times
from .sweep import caps_on_grid

__all__ = ["toppra_profile"]


def toppra_profile(grid: Grid, limits: ProfileLimits):
    """Solve with toppra on ``grid``; returns ``(traversal_time, v, seconds)``.

    Only a constant ``a_max`` is passed (toppra's acceleration constraint is
    constant along the path).
    """
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    ta.setup_logging("WARNING")
    cap, _, _ = caps_on_grid(grid, limits)
    s = grid.s
    t0 = time.perf_counter()
    path = ta.SplineInterpolator(s, s[:, None])  # q(s) = s exactly (a cubic through a line)
    cap_f = np.minimum(cap, 1e6)

    def vlim(x):
        i = int(np.clip(np.searchsorted(s, x - 1e-12 * max(1.0, abs(x))), 0, len(s) - 1))
        return np.array([[-cap_f[i], cap_f[i]]])

    cons = [constraint.JointVelocityConstraintVarying(vlim)]
    if limits.a_max is not None:
        acc = constraint.JointAccelerationConstraint(np.array([[-limits.a_max, limits.a_max]]))
        acc.set_discretization_type(constraint.DiscretizationType.Collocation)
        cons.append(acc)
    inst = algo.TOPPRA(cons, path, gridpoints=s, parametrizer="ParametrizeConstAccel")
    _, sd, _ = inst.compute_parameterization(limits.v_start, limits.v_end)
    elapsed = time.perf_counter() - t0
    if sd is None or not np.all(np.isfinite(sd)):
        return float("nan"), None, elapsed
    v = np.sqrt(np.maximum(np.asarray(sd, dtype=float) ** 2, 0.0))
    return float(np.sum(interval_times(s, v))), v, elapsed
