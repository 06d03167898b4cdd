"""Sample-time validity: the exact discrete-time linearisation of the sampled zero-order-hold loop.

Theorem 1 is a continuous-time result; the robots run it at a sample time T with the inputs held
(ZOH). For constant references ``(v_ref, omega_ref)`` the reference itself moves on an exact arc,
and because the error (3) is expressed in the robot's frame, one sample maps the error to the next
error independently of where the robot is::

    e_{k+1} = F_T(e_k) = tracking_error(zoh(0, u(e_k), T), zoh(ref(e_k), (v_ref, omega_ref), T))

with the robot placed at the origin, ``ref(e) = e`` (the reference pose seen from the origin is
the error) and ``u(e) = controller(e, v_ref, omega_ref)`` (15). ``A_d(T) = dF_T/de`` at ``e = 0``
is computed by CasADi's algorithmic differentiation of the toolkit's own controller, ZOH step and
error transform (exact to round-off; no finite differences).

At rest (``v_ref = omega_ref = 0``) the ``y_e`` column of ``A_d`` is exactly the unit vector: the
lateral error is not controlled there (Theorem 1 covers neither case), its eigenvalue is 1 for
every T, and the bound is taken over the remaining modes. In the linear range of the saturations
those are ``x_e+ = (1 - T k_x c_x) x_e`` and ``theta_e+ = (1 - T k_theta c_theta) theta_e``, so at
rest the loop loses convergence at ``T = 2 / max(k_x c_x, k_theta c_theta)`` (1 s for (32)).

What is shown: the spectral radius of the exact linearisation at the operating points of a grid
over the reference ranges (local exponential stability of the sampled loop for references held
constant at those points). It is numerical evidence for time-varying references, not a proof.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from functools import lru_cache

import numpy as np

from toolkit.errors import ParameterError
from toolkit.model.ops import CASADI
from toolkit.model.unicycle import tracking_error, zoh_step

__all__ = ["BoundStatus", "SampleTimeBound", "discrete_linearisation", "spectral_radius", "sample_time_bound"]


class BoundStatus(str, Enum):
    """Outcome of the search; the value is the user's message."""

    FOUND = "spectral radius reaches 1 at T*"
    NOT_FOUND = "spectral radius stays below 1 up to the largest T searched"


@dataclass(frozen=True)
class SampleTimeBound:
    """The largest sample time keeping the linearised sampled loop convergent at every grid point.

    Attributes
    ----------
    status : BoundStatus
    t_star : float
        T* [s]: for every T in (0, T*) the spectral radius is < 1 at every operating point of the grid
        (``inf`` when NOT_FOUND).
    v_ref, omega_ref : float
        The operating point that first reaches spectral radius 1 [m/s, rad/s].
    at_rest : bool
        True when that point is rest (the y_e mode is then excluded, see the module docstring).
    rest_closed_form : float
        ``2 / max(k_x c_x, k_theta c_theta)`` at rest [s], the closed form in the linear range.
    v_ref_range, omega_ref_range : tuple of float
        The reference ranges searched [m/s, rad/s].
    grid : tuple of int
        Points per range.
    kappa_max : float or None
        Curvature bound of path-following references, when the grid was restricted to them [1/m].
    radius_at : tuple of (float, float)
        ``(T, max spectral radius)`` pairs visited by the scan and the bisection.
    """

    status: BoundStatus
    t_star: float
    v_ref: float
    omega_ref: float
    at_rest: bool
    rest_closed_form: float
    v_ref_range: tuple
    omega_ref_range: tuple
    grid: tuple
    kappa_max: float | None = None
    radius_at: tuple = ()

    def to_dict(self) -> dict:
        return {
            "status": self.status.value,
            "t_star": self.t_star,
            "worst_v_ref": self.v_ref,
            "worst_omega_ref": self.omega_ref,
            "worst_at_rest": self.at_rest,
            "rest_closed_form": self.rest_closed_form,
            "v_ref_range": list(self.v_ref_range),
            "omega_ref_range": list(self.omega_ref_range),
            "grid": list(self.grid),
            "kappa_max": self.kappa_max,
            "evidence": "spectral radius of the exact ZOH linearisation on a grid of constant references "
            "(checked numerically, local)",
        }


@lru_cache(maxsize=16)
def _jacobian_function(controller):
    """CasADi Function ``(v_ref, omega_ref, T) -> A_d`` (3x3), built once per controller."""
    import casadi as ca

    e = ca.SX.sym("e", 3)
    vr, wr, T = ca.SX.sym("v_ref"), ca.SX.sym("omega_ref"), ca.SX.sym("T")
    v, w = controller(e[0], e[1], e[2], vr, wr, ops=CASADI)
    zero = ca.SX(0.0)
    x1, y1, th1 = zoh_step(zero, zero, zero, v, w, T, ops=CASADI)  # the robot, from the origin
    xr1, yr1, thr1 = zoh_step(e[0], e[1], e[2], vr, wr, T, ops=CASADI)  # the reference, from pose e
    e1 = ca.vertcat(*tracking_error(x1, y1, th1, xr1, yr1, thr1, ops=CASADI))
    jac = ca.substitute(ca.jacobian(e1, e), e, ca.DM.zeros(3))
    return ca.Function("A_d", [vr, wr, T], [jac])


def discrete_linearisation(controller, v_ref: float, omega_ref: float, T: float) -> np.ndarray:
    """``A_d = dF_T/de`` at zero error: the exact one-sample linearisation of the ZOH loop.

    Parameters
    ----------
    controller : Kostic2009-like
        Callable with ``ops=CASADI``; must be hashable (frozen dataclass).
    v_ref, omega_ref : float
        Constant references [m/s, rad/s].
    T : float
        Sample time [s].

    Returns
    -------
    ndarray, shape (3, 3)
        Rows and columns ordered ``(x_e, y_e, theta_e)``.
    """
    return np.asarray(_jacobian_function(controller)(v_ref, omega_ref, T), dtype=float)


def _radius(A: np.ndarray, rest: bool) -> float:
    if rest:
        # y_e column is e_2 exactly at rest: eig(A) = {1} U eig(A without row/column 2).
        if np.array_equal(A[:, 1], np.array([0.0, 1.0, 0.0])):
            A = A[np.ix_([0, 2], [0, 2])]
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def spectral_radius(controller, v_ref: float, omega_ref: float, T: float) -> float:
    """Spectral radius of :func:`discrete_linearisation` (the structural y_e mode excluded at rest)."""
    return _radius(discrete_linearisation(controller, v_ref, omega_ref, T), v_ref == 0 and omega_ref == 0)


def _operating_points(v_lo, v_hi, w_max, nv, nw, kappa_max=None):
    vs = np.unique(np.concatenate([np.linspace(v_lo, v_hi, nv), [0.0] if v_lo <= 0 <= v_hi else []]))
    if kappa_max is None:
        ws = np.unique(np.concatenate([np.linspace(-w_max, w_max, nw), [0.0]]))
        V, W = np.meshgrid(vs, ws, indexing="ij")
        return V.ravel(), W.ravel()
    # Path-following references: omega_ref = kappa v_ref, |kappa| <= kappa_max, capped by omega_ref_max.
    ks = np.unique(np.concatenate([np.linspace(-kappa_max, kappa_max, nw), [0.0]]))
    V, Kp = np.meshgrid(vs, ks, indexing="ij")
    W = np.clip(Kp * V, -w_max, w_max) + 0.0  # no -0.0 in reports
    return V.ravel(), W.ravel()


def sample_time_bound(
    controller,
    v_ref_max: float,
    omega_ref_max: float,
    v_ref_min: float = 0.0,
    grid: tuple = (21, 21),
    t_max: float = 20.0,
    rtol: float = 1e-9,
    kappa_max: float | None = None,
) -> SampleTimeBound:
    """The largest T* such that the linearised sampled loop converges at every operating point for T < T*.

    Operating points: a grid over ``v_ref in [v_ref_min, v_ref_max]`` and ``omega_ref in
    [-omega_ref_max, omega_ref_max]``, always including rest ``(0, 0)``; with ``kappa_max`` only the
    path-following points ``omega_ref = kappa v_ref`` with ``|kappa| <= kappa_max`` (a path reference
    that stops has ``omega_ref = 0``, so turns on the spot are then excluded). The scan walks T upward
    geometrically from a small value to the first T where the largest spectral radius is >= 1 and
    bisects between the last convergent and the first non-convergent T.

    Parameters
    ----------
    controller : Kostic2009-like
    v_ref_max, omega_ref_max : float
        Reference ranges [m/s, rad/s] (typically those of a scenario's references).
    v_ref_min : float
        Lowest v_ref [m/s] (0: forward driving only; negative for reversing).
    grid : (int, int)
        Points over v_ref and over omega_ref.
    t_max : float
        Largest T searched [s].
    rtol : float
        Relative width of the final bisection bracket.
    kappa_max : float, optional
        Largest path curvature [1/m]; restricts the grid to path-following references.

    Returns
    -------
    SampleTimeBound
    """
    for name, val in (("v_ref_max", v_ref_max), ("omega_ref_max", omega_ref_max), ("t_max", t_max)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val >= 0):
            raise ParameterError(f"{name}: must be a finite number >= 0, got {val!r}")
    if not v_ref_min <= v_ref_max:
        raise ParameterError(f"v_ref_min: must be <= v_ref_max = {v_ref_max}, got {v_ref_min}")
    if float(controller.v_max) <= max(abs(v_ref_min), v_ref_max):
        raise ParameterError(
            f"v_ref_max: must be < the controller's v_max = {float(controller.v_max)}, got {v_ref_max}"
        )
    if float(controller.omega_max) <= omega_ref_max:
        raise ParameterError(
            f"omega_ref_max: must be < the controller's omega_max = {float(controller.omega_max)}, got {omega_ref_max}"
        )
    V, W = _operating_points(
        float(v_ref_min),
        float(v_ref_max),
        float(omega_ref_max),
        int(grid[0]),
        int(grid[1]),
        None if kappa_max is None else float(kappa_max),
    )
    rest = (V == 0) & (W == 0)
    f = _jacobian_function(controller).map(len(V))
    visited = []

    def worst(T):
        A = np.asarray(f(V[None, :], W[None, :], np.full((1, len(V)), T)), dtype=float)  # (3, 3 N)
        r = np.array([_radius(A[:, 3 * k : 3 * k + 3], bool(rest[k])) for k in range(len(V))])
        k = int(np.argmax(r))
        visited.append((float(T), float(r[k])))
        return float(r[k]), k

    kx0, kth0 = controller.gains(0.0, 0.0)
    rest_cf = 2.0 / max(float(kx0) * float(controller.c_x), float(kth0) * float(controller.c_theta))
    lo, hi = 0.0, 1e-3
    r, k = worst(hi)
    while r < 1.0 and hi < t_max:
        lo, hi = hi, min(hi * 1.25, t_max)
        r, k = worst(hi)
    common = dict(
        rest_closed_form=rest_cf,
        v_ref_range=(float(v_ref_min), float(v_ref_max)),
        omega_ref_range=(-float(omega_ref_max), float(omega_ref_max)),
        grid=tuple(int(g) for g in grid),
        kappa_max=kappa_max,
    )
    if r < 1.0:
        return SampleTimeBound(
            BoundStatus.NOT_FOUND, math.inf, math.nan, math.nan, False, radius_at=tuple(visited), **common
        )
    k_bad = k
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        r, k = worst(mid)
        if r < 1.0:
            lo = mid
        else:
            hi, k_bad = mid, k
    return SampleTimeBound(
        BoundStatus.FOUND, hi, float(V[k_bad]), float(W[k_bad]), bool(rest[k_bad]), radius_at=tuple(visited), **common
    )
