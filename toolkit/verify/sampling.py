"""Sample-time validity: the exact discrete-time linearisation of the sampled zero-order-hold loop.

Theorem 1 is a continuous-time result; the robots run it at a sample time T with the inputs held
(ZOH). For constant references ``(v_ref, omega_ref)`` the reference itself moves on an exact arc,
and because the error (3) is expressed in the robot's frame, one sample maps the error to the next
error independently of where the robot is::

    e_{k+1} = F_T(e_k) = tracking_error(zoh(0, u(e_k), T), zoh(ref(e_k), (v_ref, omega_ref), T))

with the robot placed at the origin, ``ref(e) = e`` (the reference pose seen from the origin is
the error) and ``u(e) = controller(e, v_ref, omega_ref)`` (15). ``A_d(T) = dF_T/de`` at ``e = 0``
is computed by forward-mode algorithmic differentiation of the toolkit's own controller, ZOH step and
error transform, vectorised in NumPy (exact to round-off; no finite differences; CasADi's AD of the same
code is the reference and the fallback, see :mod:`toolkit.verify.linearisation`).

At rest (``v_ref = omega_ref = 0``) the ``y_e`` column of ``A_d`` is exactly the unit vector: the
lateral error is not controlled there (Theorem 1 covers neither case), its eigenvalue is 1 for
every T, and the bound is taken over the remaining modes. In the linear range of the saturations
those are ``x_e+ = (1 - T k_x c_x) x_e`` and ``theta_e+ = (1 - T k_theta c_theta) theta_e``, so at
rest the loop loses convergence at ``T = 2 / max(k_x c_x, k_theta c_theta)`` (1 s for (32)). Near
rest the lateral mode is slow, ``1 - O(T v_ref^2)`` or ``1 - O(T omega_ref^2)``, and rounds to 1:
an eigenvalue within :data:`SLOW` of 1 at a point where both scheduled gains are positive is such a
mode, and does not decide T* (with a gain <= 0 it does: that point converges at no T).

*Search.* T walks up a geometric ladder ``t_min q^j`` (q = 1.5, plus the scenario's own sample time
when given) to the first T where some operating point has spectral radius >= 1; the bracket is then
bisected to ``rtol`` on the points that failed, and the answer is checked again on every point. At
most ``len(ladder) + 31`` evaluations (55 for the defaults). T* is the largest T *verified*
convergent (the bracket's lower end, rounded down by the tolerance): the claim is ``T < T*``, never
``T <= T*`` (at T = 2/(k_x c_x) exactly the rest mode sits at -1).

*Operating points.* :func:`sample_time_bound` searches a grid over reference ranges (only the points
where the gains the law schedules stay positive, i.e. (18b)-(18c) hold); :func:`fleet_sample_time`
the points ``(v_ref, omega_ref)`` each robot's references visit at the sample instants
(:mod:`toolkit.verify.sampling_fleet`), so that the bound names the robot and the interval that bind.

What is shown: the spectral radius of the exact linearisation at those operating points, at the
ladder's T and at T* (local exponential stability of the sampled loop for references held constant
at those points). It is numerical evidence for time-varying references, not a proof.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from toolkit.errors import ParameterError
from toolkit.verify.linearisation import BLOCK, Linearisation, discrete_linearisation

__all__ = [
    "BoundStatus",
    "SampleTimeBound",
    "discrete_linearisation",
    "spectral_radius",
    "sample_time_bound",
    "SLOW",
    "LADDER_RATIO",
]

SLOW = 1e-9  # |lambda - 1| below which an eigenvalue is a slow (near-rest) mode, when the gains are positive
LADDER_RATIO = 1.5  # ratio of the geometric T ladder
T_MIN = 1e-3  # smallest T searched [s]


class BoundStatus(str, Enum):
    """Outcome of the search; the value is the user's message."""

    FOUND = "spectral radius reaches 1 at T*"
    NOT_FOUND = "spectral radius stays below 1 up to the largest T searched"
    NO_CONVERGENCE = "spectral radius >= 1 already at the smallest T searched: no sample time converges"


@dataclass(frozen=True)
class SampleTimeBound:
    """The largest sample time keeping the linearised sampled loop convergent at every grid point.

    Attributes
    ----------
    status : BoundStatus
    t_star : float
        T* [s]: at every T of the ladder below T* and at T* itself the spectral radius is < 1 at every
        operating point; the statement is ``T < T*`` (``inf`` when NOT_FOUND, 0 when NO_CONVERGENCE).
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
        ``(T, max spectral radius)`` of every evaluation (its length is the number of evaluations).
    excluded : int
        Grid points left out because a gain the law schedules is <= 0 there ((18b)-(18c) fail).
    t_bracket : (float, float)
        The final bracket: convergent at the first, not at the second [s].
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
    excluded: int = 0
    t_bracket: tuple = (math.nan, math.nan)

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
            "excluded": self.excluded,
            "evaluations": len(self.radius_at),
            "evidence": "spectral radius of the exact ZOH linearisation on a grid of constant references "
            "(checked numerically, local); the statement is T < T*",
        }


def _gains_positive(controller, V, W) -> np.ndarray:
    """True where every gain the law schedules is > 0 (all True for a law that schedules none)."""
    gains = getattr(controller, "sector_gains", None)
    if gains is None:
        return np.ones(len(V), dtype=bool)
    ok = np.ones(len(V), dtype=bool)
    for g in gains(V, W):
        ok &= np.broadcast_to(np.asarray(g, dtype=float), ok.shape) > 0
    return ok


def _radii(A: np.ndarray, slow_ok: np.ndarray) -> np.ndarray:
    """Spectral radii of stacked (N, 3, 3) matrices, slow modes excluded where ``slow_ok``."""
    ev = np.linalg.eigvals(A)
    mag = np.abs(ev)
    mag = np.where((np.abs(ev - 1.0) <= SLOW) & slow_ok[:, None], 0.0, mag)
    return mag.max(axis=1)


# Margin of the certificate of :func:`_inside`: every eigenvalue of modulus below 1 - _INSIDE.
_INSIDE = 1e-7
_EPS = float(np.finfo(float).eps)


def _det3(m):
    """Determinants of stacked 3 x 3 matrices ``m[i, j]`` (shape (3, 3, N), Leibniz's six products) and the sum of
    the products' moduli."""
    t = (
        m[0, 0] * m[1, 1] * m[2, 2],
        m[0, 1] * m[1, 2] * m[2, 0],
        m[0, 2] * m[1, 0] * m[2, 1],
        -m[0, 2] * m[1, 1] * m[2, 0],
        -m[0, 0] * m[1, 2] * m[2, 1],
        -m[0, 1] * m[1, 0] * m[2, 2],
    )
    return t[0] + t[1] + t[2] + t[3] + t[4] + t[5], sum(np.abs(x) for x in t)


def _inside(A) -> np.ndarray:
    """Where every eigenvalue of ``A`` (N, 3, 3) certainly has modulus below ``1 - _INSIDE``: :func:`_inside_cm`."""
    return _inside_cm(np.asarray(A).transpose(1, 2, 0))


def _inside_cm(C) -> np.ndarray:
    """Where every eigenvalue of the matrices ``C[:, :, k]`` (shape (3, 3, N)) certainly has modulus below
    ``1 - _INSIDE``.

    Jury's conditions on the characteristic polynomial ``P(z) = det(z I - B)`` of ``B = A / (1 - _INSIDE)``:
    ``P(1) = det(I - B) > 0``, ``-P(-1) = det(I + B) > 0``, ``|P(0)| = |det B| < 1`` and ``|b_0| > |b_2|``
    (``b_0 = a_0^2 - 1``, ``b_2 = a_0 a_2 - a_1``), each by more than a bound of its rounding error. Such a
    matrix has spectral radius below 1 by at least 1e-7, far beyond the error of LAPACK's eigenvalues, and no
    eigenvalue within :data:`SLOW` of 1: :func:`_radii` says "< 1" for it too. False where in doubt.
    """
    B = C / (1.0 - _INSIDE)
    eye = np.eye(3)[:, :, None]
    d1, s1 = _det3(eye - B)
    d2, s2 = _det3(eye + B)
    d0, s0 = _det3(B)
    a2 = -(B[0, 0] + B[1, 1] + B[2, 2])
    m = (
        (B[0, 0] * B[1, 1], -B[0, 1] * B[1, 0]),
        (B[0, 0] * B[2, 2], -B[0, 2] * B[2, 0]),
        (B[1, 1] * B[2, 2], -B[1, 2] * B[2, 1]),
    )
    a1 = sum(x + y for x, y in m)
    s_1 = sum(np.abs(x) + np.abs(y) for x, y in m)
    s_2 = np.abs(B[0, 0]) + np.abs(B[1, 1]) + np.abs(B[2, 2])
    a0 = -d0
    b0, b2 = a0 * a0 - 1.0, a0 * a2 - a1
    tol = 64 * _EPS
    err4 = tol * ((a0 * a0 + 1) + (np.abs(a0 * a2) + np.abs(a1)) + (2 * np.abs(a0) + np.abs(a2)) * s0 + s_1 + s_2)
    with np.errstate(invalid="ignore"):
        ok = (d1 > tol * s1) & (d2 > tol * s2) & (np.abs(d0) < 1.0 - tol * (s0 + 1.0))
        ok &= np.abs(b0) - np.abs(b2) > err4
    return ok & np.isfinite(B).all(axis=(0, 1))


def _evaluate(controller, V, W, T, slow_ok, decide: bool = False) -> np.ndarray:
    """Spectral radius at every ``(V[k], W[k])`` and sample time ``T[k]`` (arrays of one length): :func:`_evaluate_at`
    on a :class:`~toolkit.verify.linearisation.Linearisation` of these points."""
    V = np.asarray(V, dtype=float)
    return _evaluate_at(Linearisation(controller, V, W), np.arange(len(V)), T, slow_ok, decide)


def _evaluate_at(lin, idx, T, slow_ok, decide: bool = False) -> np.ndarray:
    """Spectral radius at the operating points ``idx`` of ``lin`` and sample times ``T[k]`` (arrays of one length).

    Each distinct ``(v_ref, omega_ref, T)`` is evaluated once: a fleet's robots visit the same operating
    points (cruise speeds, rest, the same ramps), about 20 times fewer distinct ones than samples on a
    100-robot fleet. The evaluation is pointwise, so the radii are the same bits either way.
    With ``decide``, only ``radius >= 1`` is asked: a point whose matrix :func:`_inside` certifies gets the bound
    ``1 - 1e-7`` in place of its radius (the same answer to that question); the others LAPACK's radius.
    ``slow_ok`` is aligned with ``idx``.
    """
    n = len(idx)
    if n == 0:
        return np.zeros(0)
    keys, times, inverse, first = lin.distinct(idx, T)
    C = lin.matrices(keys, times)
    ok = np.asarray(slow_ok)[first]
    if decide:
        radii = np.full(len(keys), 1.0 - _INSIDE)
        doubt = np.concatenate([~_inside_cm(C[:, :, a : a + BLOCK]) for a in range(0, len(keys), BLOCK)])
        radii[doubt] = _radii(C[:, :, doubt].transpose(2, 0, 1), ok[doubt])
    else:
        radii = _radii(C.transpose(2, 0, 1), ok)
    return radii[inverse]


def spectral_radius(controller, v_ref: float, omega_ref: float, T: float) -> float:
    """Spectral radius of :func:`discrete_linearisation` (slow near-rest modes excluded, see the module)."""
    ok = _gains_positive(controller, np.array([float(v_ref)]), np.array([float(omega_ref)]))
    return float(_radii(discrete_linearisation(controller, v_ref, omega_ref, T)[None], ok)[0])


def _ladder(t_min: float, t_max: float, extra=()) -> np.ndarray:
    n = int(math.ceil(math.log(t_max / t_min) / math.log(LADDER_RATIO)))
    steps = t_min * LADDER_RATIO ** np.arange(n)
    extra = [float(t) for t in extra if t_min < t < t_max]
    return np.unique(np.concatenate([steps[steps < t_max], extra, [t_max]]))


@dataclass(frozen=True)
class _Search:
    """Per group: status, T* (verified), bracket, the failing points at the bracket's top, evaluations."""

    status: list
    lo: np.ndarray
    hi: np.ndarray
    failing: list  # indices of the group's points that fail at hi
    worst: np.ndarray  # one failing point per group (-1 when none)
    radius_at: tuple
    lin: Linearisation  # the linearisation at the points, for further evaluations


def _search(controller, V, W, groups, n_groups, t_min, t_max, rtol, extra_T=(), decide: bool = False) -> _Search:
    """First crossing of spectral radius 1 per group of operating points (see the module docstring).

    ``decide``: the radii are only compared with 1 (:func:`_evaluate`); ``radius_at`` then holds bounds.
    """
    slow_ok = _gains_positive(controller, V, W)
    lin = Linearisation(controller, V, W)
    ladder = _ladder(t_min, t_max, extra_T)
    groups = np.asarray(groups)
    by_group = np.argsort(groups, kind="stable")  # each group's points in increasing index, groups in order
    cuts = np.searchsorted(groups[by_group], np.arange(n_groups + 1))
    members = [by_group[cuts[g] : cuts[g + 1]] for g in range(n_groups)]
    status = [BoundStatus.NOT_FOUND] * n_groups
    lo = np.zeros(n_groups)
    hi = np.full(n_groups, math.inf)
    failing = [np.zeros(0, dtype=int)] * n_groups
    open_ = [g for g in range(n_groups) if len(members[g])]
    visited = []
    prev = 0.0
    for T in ladder:  # 1. the ladder, until every group has crossed
        if not open_:
            break
        idx = np.concatenate([members[g] for g in open_])
        r = _evaluate_at(lin, idx, np.full(len(idx), T), slow_ok[idx], decide)
        visited.append((float(T), float(r.max())))
        bad = idx[r >= 1.0]
        # idx lists the open groups in increasing order, each group's points together: so does bad
        gb = groups[bad]
        first, last = np.searchsorted(gb, open_, side="left"), np.searchsorted(gb, open_, side="right")
        still = []
        for g, a, b in zip(open_, first.tolist(), last.tolist()):
            if b > a:
                lo[g], hi[g], failing[g] = prev, T, bad[a:b]
                status[g] = BoundStatus.FOUND if prev > 0 else BoundStatus.NO_CONVERGENCE
            else:
                lo[g] = T
                still.append(g)
        open_ = still
        prev = T
    again = False
    for _ in range(3):  # 2. bisection on the failing points; 3. check T* on every point, again if needed
        todo = [g for g in range(n_groups) if status[g] is BoundStatus.FOUND]
        while True:
            todo = [g for g in todo if hi[g] - lo[g] > rtol * hi[g]]
            if not todo:
                break
            mids = {g: 0.5 * (lo[g] + hi[g]) for g in todo}
            idx = np.concatenate([failing[g] for g in todo])
            Ts = np.concatenate([np.full(len(failing[g]), mids[g]) for g in todo])
            r = _evaluate_at(lin, idx, Ts, slow_ok[idx], decide)
            visited.append((float(np.min(Ts)), float(r.max())))
            ends = np.cumsum([len(failing[g]) for g in todo]).tolist()  # group g's points: one slice of idx
            for g, a, b in zip(todo, [0] + ends[:-1], ends):
                if np.all(r[a:b] < 1.0):
                    lo[g] = mids[g]
                else:
                    hi[g], failing[g] = mids[g], idx[a:b][r[a:b] >= 1.0]
        found = [g for g in range(n_groups) if status[g] is BoundStatus.FOUND]
        if not found:
            break
        idx = np.concatenate([members[g] for g in found])
        Ts = np.concatenate([np.full(len(members[g]), lo[g]) for g in found])
        r = _evaluate_at(lin, idx, Ts, slow_ok[idx], decide)
        visited.append((float(np.min(Ts)), float(r.max())))
        again = False
        ends = np.cumsum([len(members[g]) for g in found]).tolist()
        for g, a, b in zip(found, [0] + ends[:-1], ends):  # a point failing at the bracket's bottom: a window
            if np.any(r[a:b] >= 1.0):  # the ladder stepped over
                hi[g], failing[g] = lo[g], idx[a:b][r[a:b] >= 1.0]
                lo[g] = max([t for t in ladder if t < hi[g]], default=0.0)
                again = True
                if lo[g] == 0.0:
                    status[g] = BoundStatus.NO_CONVERGENCE
        if not again:
            break
    if again:  # still a window after three rounds: fall back to the last ladder T verified on every point
        for g in range(n_groups):
            if status[g] is BoundStatus.FOUND:
                lo[g] = max([t for t in ladder if t < hi[g]], default=0.0)
    for g in range(n_groups):
        if status[g] is BoundStatus.NO_CONVERGENCE:
            lo[g] = 0.0
    worst = np.array([int(failing[g][0]) if len(failing[g]) else -1 for g in range(n_groups)])
    return _Search(status, lo, hi, failing, worst, tuple(visited), lin)


def _rest_closed_form(controller) -> float:
    kx0, kth0 = controller.gains(0.0, 0.0)
    return 2.0 / max(float(kx0) * float(controller.c_x), float(kth0) * float(controller.c_theta))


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


def _check_t(name, val, low=0.0):
    if isinstance(val, bool) or not (isinstance(val, (int, float)) and math.isfinite(val) and val > low):
        raise ParameterError(f"{name}: must be a finite number > {low:g}, got {val!r}")


def sample_time_bound(
    controller,
    v_ref_max: float,
    omega_ref_max: float,
    v_ref_min: float = 0.0,
    grid: tuple = (21, 21),
    t_max: float = 20.0,
    rtol: float = 1e-9,
    kappa_max: float | None = None,
    t_min: float = T_MIN,
) -> SampleTimeBound:
    """The largest T* such that the linearised sampled loop converges at every operating point for T < T*.

    Operating points: a grid over ``v_ref in [v_ref_min, v_ref_max]`` and ``omega_ref in
    [-omega_ref_max, omega_ref_max]``, always including rest ``(0, 0)``; with ``kappa_max`` only the
    path-following points ``omega_ref = kappa v_ref`` with ``|kappa| <= kappa_max`` (a path reference
    that stops has ``omega_ref = 0``, so turns on the spot are then excluded). Grid points where a gain
    the law schedules is <= 0 (e.g. ``k_theta = omega_max - |omega_ref| - k_y |v_ref|``, (18c)) are
    left out and counted: no reference that satisfies Theorem 1's hypotheses visits them.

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
    t_min : float
        Smallest T searched [s].

    Returns
    -------
    SampleTimeBound
    """
    for name, val in (("v_ref_max", v_ref_max), ("omega_ref_max", omega_ref_max), ("t_max", t_max)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val >= 0):
            raise ParameterError(f"{name}: must be a finite number >= 0, got {val!r}")
    _check_t("t_min", t_min)
    if not t_min < t_max:
        raise ParameterError(f"t_max: must be > t_min = {t_min:g} s, got {t_max!r}")
    _check_t("rtol", rtol)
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
    keep = _gains_positive(controller, V, W)
    V, W = V[keep], W[keep]
    s = _search(controller, V, W, np.zeros(len(V), dtype=int), 1, float(t_min), float(t_max), float(rtol))
    common = dict(
        rest_closed_form=_rest_closed_form(controller),
        v_ref_range=(float(v_ref_min), float(v_ref_max)),
        omega_ref_range=(-float(omega_ref_max), float(omega_ref_max)),
        grid=tuple(int(g) for g in grid),
        kappa_max=kappa_max,
        radius_at=s.radius_at,
        excluded=int(np.count_nonzero(~keep)),
        t_bracket=(float(s.lo[0]), float(s.hi[0])),
    )
    if s.status[0] is BoundStatus.NOT_FOUND:
        return SampleTimeBound(BoundStatus.NOT_FOUND, math.inf, math.nan, math.nan, False, **common)
    k = int(s.worst[0])
    return SampleTimeBound(
        s.status[0], float(s.lo[0]), float(V[k]), float(W[k]), bool(V[k] == 0 and W[k] == 0), **common
    )
