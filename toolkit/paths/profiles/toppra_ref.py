"""The same profile problem handed to toppra, the independent reference solver.

toppra is an optional dependency (the ``test`` extra): it checks the sweep
and the NLP in the tests and stands beside them in ``cftc bench``. The path
is the identity ``q(s) = s`` of one joint, so toppra's joint velocity is the
path speed; the caps enter as a grid-varying velocity constraint and the
tangential limit as a joint acceleration constraint (collocation, as the
sweep). The angular acceleration ``kappa(s) s_dd + kappa'(s) s_d^2`` is
toppra's own canonical second-order constraint (``SecondOrderConstraint`` with
``inv_dyn(q, qd, qdd) = kappa(q) qdd + kappa'(q) qd^2``, collocation at the
start of each interval), so clothoids are checked with the exact coupling.
``ParametrizeConstAccel`` is the exact parametrizer; the default spline one
overshoots the limits.
"""

from __future__ import annotations

import time

import numpy as np

from toolkit.paths.profiles.grid import Grid
from toolkit.paths.profiles.limits import ProfileLimits
from toolkit.paths.profiles.result import interval_times
from toolkit.paths.profiles.sweep import caps_on_grid

__all__ = ["toppra_profile"]


def toppra_profile(grid: Grid, limits: ProfileLimits, coupled: bool = True):
    """Solve with toppra on ``grid``; returns ``(traversal_time, v, seconds)``.

    A constant ``a_max`` is a joint acceleration constraint; ``alpha_max`` the
    second-order constraint on ``kappa s_dd + kappa' s_d^2``. With ``coupled``
    the speed caps are the NLP's (no conservative clothoid cap), otherwise the sweep's.
    """
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    ta.setup_logging("WARNING")
    cap, _, _ = caps_on_grid(grid, limits, coupled=coupled)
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
    if limits.alpha_max is not None:
        k_at = np.append(grid.kappa_start, grid.kappa_end[-1])
        dk_at = np.append(grid.dkappa, grid.dkappa[-1])

        def inv_dyn(q, qd, qdd):  # the angular acceleration along the path, at the interval starting at q
            i = int(
                np.clip(
                    np.searchsorted(s, float(np.ravel(q)[0]) - 1e-12 * max(1.0, abs(float(np.ravel(q)[0])))),
                    0,
                    len(s) - 1,
                )
            )
            return np.array([k_at[i] * float(np.ravel(qdd)[0]) + dk_at[i] * float(np.ravel(qd)[0]) ** 2])

        F = np.array([[1.0], [-1.0]])
        g = np.array([limits.alpha_max, limits.alpha_max])
        cons.append(
            constraint.SecondOrderConstraint(
                inv_dyn,
                lambda q: F,
                lambda q: g,
                dof=1,
                discretization_scheme=constraint.DiscretizationType.Collocation,
            )
        )
    inst = algo.TOPPRA(cons, path, gridpoints=s, parametrizer="ParametrizeConstAccel")
    _, sd, _ = inst.compute_parameterization(limits.v_start, limits.v_end)
    elapsed = time.perf_counter() - t0
    if sd is None or not np.all(np.isfinite(sd)):
        return float("nan"), None, elapsed
    v = np.sqrt(np.maximum(np.asarray(sd, dtype=float) ** 2, 0.0))
    return float(np.sum(interval_times(s, v))), v, elapsed
