"""The sample-time bound of a fleet, robot by robot, over the operating points its references visit.

:func:`fleet_sample_time` runs the search of :mod:`toolkit.verify.sampling` (the exact ZOH
linearisation, one group of operating points per robot) and returns, per robot, T* (the claim is
``T < T*``), the binding point ``(v_ref, omega_ref)``, the time intervals where the references are
at it, and the intervals where the loop at the scenario's own sample time loses convergence; its
:meth:`FleetSampleTime.hazards` are the safety analysis's sample-time hazards, one per robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from toolkit.errors import ParameterError
from toolkit.verify.sampling import (
    T_MIN,
    BoundStatus,
    _check_t,
    _evaluate_at,
    _gains_positive,
    _rest_closed_form,
    _search,
)

__all__ = ["RobotSampleTime", "FleetSampleTime", "fleet_sample_time"]


def _intervals(times: np.ndarray, mask: np.ndarray, step: float) -> tuple:
    """Maximal runs ``[t0, t1]`` of consecutive sample instants where ``mask`` holds [s]."""
    t = np.unique(times[mask])
    if len(t) == 0:
        return ()
    cut = np.flatnonzero(np.diff(t) > 1.5 * step)
    starts = np.concatenate([[0], cut + 1])
    ends = np.concatenate([cut, [len(t) - 1]])
    return tuple((float(t[a]), float(t[b])) for a, b in zip(starts, ends))


@dataclass(frozen=True)
class RobotSampleTime:
    """The sample-time bound over the operating points one robot's references visit.

    Attributes
    ----------
    robot : str
    status : BoundStatus
    t_star : float
        T* [s] (claim: the loop converges for ``T < T*``; ``inf`` when NOT_FOUND, 0 when NO_CONVERGENCE).
    v_ref, omega_ref : float
        The operating point that binds [m/s, rad/s] (NaN when NOT_FOUND).
    k_x, k_theta : float
        The scheduled gains there [m/s, rad/s].
    binding : tuple of (float, float)
        The time intervals [s] where the references are at the points that lose convergence just above T*.
    failing : tuple of (float, float)
        The time intervals [s] where the loop at the scenario's sample time loses convergence (empty if none).
    points : int
        Distinct operating points of this robot.
    t_max : float
        Largest T searched [s].
    """

    robot: str
    status: BoundStatus
    t_star: float
    v_ref: float
    omega_ref: float
    k_x: float
    k_theta: float
    binding: tuple
    failing: tuple
    points: int
    t_max: float = 20.0

    def where(self) -> str:
        if self.status is BoundStatus.NOT_FOUND:
            return "no operating point loses convergence"
        iv = self.failing or self.binding
        when = f"[{iv[0][0]:.2f}, {iv[0][1]:.2f}] s" + (f" (and {len(iv) - 1} more)" if len(iv) > 1 else "")
        rest = " (rest)" if self.v_ref == 0 and self.omega_ref == 0 else ""
        return f"v_ref = {self.v_ref:.4g} m/s, omega_ref = {self.omega_ref:.4g} rad/s{rest} during {when}"

    def line(self) -> str:
        if self.status is BoundStatus.NOT_FOUND:
            return f"robot {self.robot}: T* > {self.t_max:g} s (no crossing; {self.points} operating points)"
        if self.status is BoundStatus.NO_CONVERGENCE:
            return f"robot {self.robot}: no T converges at {self.where()}"
        return f"robot {self.robot}: T < T* = {self.t_star:.6g} s, bound by {self.where()}"

    def to_dict(self) -> dict:
        num = lambda x: None if not math.isfinite(x) else x  # noqa: E731 - JSON has no inf or NaN
        return {
            "status": self.status.name.lower(),
            "t_star": num(self.t_star),
            "v_ref": num(self.v_ref),
            "omega_ref": num(self.omega_ref),
            "k_x": num(self.k_x),
            "k_theta": num(self.k_theta),
            "binding": [list(i) for i in self.binding],
            "failing": [list(i) for i in self.failing],
            "points": self.points,
            "line": self.line(),
        }


@dataclass(frozen=True)
class FleetSampleTime:
    """The sample-time bound of a fleet, robot by robot (:func:`fleet_sample_time`).

    Attributes
    ----------
    robots : tuple of RobotSampleTime
    sample_time : float
        The scenario's T [s].
    rest_closed_form : float
        ``2 / max(k_x c_x, k_theta c_theta)`` at rest [s].
    source : str
        Which references were sampled.
    evaluations : int
        Batched evaluations of the linearisation.
    """

    robots: tuple
    sample_time: float
    rest_closed_form: float
    source: str
    evaluations: int

    @property
    def binding(self) -> RobotSampleTime:
        """The robot with the smallest T*."""
        return min(self.robots, key=lambda r: (r.t_star, r.status is not BoundStatus.NO_CONVERGENCE))

    @property
    def t_star(self) -> float:
        return self.binding.t_star if self.robots else math.inf

    @property
    def v_ref(self) -> float:
        return self.binding.v_ref

    @property
    def omega_ref(self) -> float:
        return self.binding.omega_ref

    @property
    def at_rest(self) -> bool:
        return bool(self.binding.v_ref == 0 and self.binding.omega_ref == 0)

    def violated(self) -> tuple:
        """The robots whose T* does not exceed the sample time (the claim is ``T < T*``)."""
        return tuple(r for r in self.robots if not self.sample_time < r.t_star)

    def hazards(self) -> list:
        """One blocking hazard per robot whose bound the scenario's sample time breaks."""
        from toolkit.verify.hazards import Hazard, HazardKind

        out = []
        T = self.sample_time
        for r in self.violated():
            t0 = (r.failing or r.binding or ((None, None),))[0][0]
            if r.status is BoundStatus.NO_CONVERGENCE:
                detail = (
                    f"no sample time converges: the exact ZOH linearisation has spectral radius >= 1 down to "
                    f"T = {T_MIN:g} s at {r.where()}, where k_x = {r.k_x:.4g} m/s, k_theta = {r.k_theta:.4g} rad/s"
                )
                fixes = []
                if not r.k_theta > 0:
                    fixes.append(
                        "a lower omega_turn (a larger m_theta: --m-theta on the command line) so that k_theta = "
                        "omega_max - |omega_ref| - k_y |v_ref| > 0"
                    )
                if not r.k_x > 0:
                    fixes.append("a lower speed (a larger m_x: --m-x on the command line) so that k_x > 0")
                remedy = (
                    ", or ".join(fixes)
                    if fixes
                    else f"a sample time below {T_MIN:g} s, or smaller gains k_x c_x, k_theta c_theta"
                )
            else:
                detail = (
                    f"T = {T:g} s, not below T* = {r.t_star:.6g} s: the exact ZOH linearisation loses convergence "
                    f"(spectral radius >= 1) at {r.where()}"
                )
                if r.v_ref == 0 and r.omega_ref == 0:
                    why = "or smaller gains k_x c_x, k_theta c_theta (at rest T* = 2 / max(k_x c_x, k_theta c_theta))"
                elif r.v_ref == 0:
                    why = "or a lower omega_turn there (a larger m_theta: --m-theta on the command line)"
                else:
                    why = "or a lower speed there (a larger m_x: --m-x on the command line), or smaller gains"
                remedy = f"a sample time below {r.t_star:.4g} s, {why}"
            out.append(Hazard(HazardKind.SAMPLE_TIME, (r.robot,), t0, None, detail, remedy))
        return out

    def lines(self) -> list:
        head = (
            f"sample time: T = {self.sample_time:g} s; T* per robot over the (v_ref, omega_ref) its {self.source} "
            f"visit (checked numerically: spectral radius of the exact ZOH linearisation < 1 for T < T*; "
            f"{self.evaluations} evaluations)"
        )
        return [head] + [f"  {r.line()}" for r in self.robots]

    def to_dict(self) -> dict:
        b = self.binding if self.robots else None
        num = lambda x: None if x is None or not math.isfinite(x) else x  # noqa: E731
        return {
            "status": None if b is None else b.status.value,
            "t_star": num(None if b is None else b.t_star),
            "robot": None if b is None else b.robot,
            "worst_v_ref": None if b is None else num(b.v_ref),
            "worst_omega_ref": None if b is None else num(b.omega_ref),
            "worst_at_rest": False if b is None else self.at_rest,
            "binding": [] if b is None else [list(i) for i in b.binding],
            "rest_closed_form": self.rest_closed_form,
            "sample_time": self.sample_time,
            "per_robot": {r.robot: r.to_dict() for r in self.robots},
            "source": self.source,
            "evaluations": self.evaluations,
            "lines": self.lines(),
            "evidence": "spectral radius of the exact ZOH linearisation at the operating points each robot's "
            "references visit (checked numerically, local); the statement is T < T*",
        }


def fleet_sample_time(
    controller,
    names,
    t,
    v_ref,
    omega_ref,
    sample_time: float,
    source: str = "references",
    t_max: float = 20.0,
    rtol: float = 1e-9,
    t_min: float = T_MIN,
) -> FleetSampleTime:
    """T* robot by robot, over the operating points ``(v_ref, omega_ref)`` each robot's references visit.

    Parameters
    ----------
    controller : Kostic2009-like
    names : sequence of str
        Robot names, one per column.
    t : array_like, shape (K,)
        Sample instants [s] (rows may repeat an instant, e.g. desired and coordinated references).
    v_ref, omega_ref : array_like, shape (K, n)
        The references at those instants [m/s, rad/s].
    sample_time : float
        The scenario's T [s]; added to the ladder, so a window of non-convergence at T is never stepped over.
    source : str
        Words for the lines: which references were sampled.
    t_max, rtol, t_min : float
        As in :func:`sample_time_bound`.

    Returns
    -------
    FleetSampleTime
    """
    _check_t("sample_time", sample_time)
    t = np.asarray(t, dtype=float)
    v_ref = np.asarray(v_ref, dtype=float).reshape(len(t), -1)
    omega_ref = np.asarray(omega_ref, dtype=float).reshape(len(t), -1)
    names = tuple(str(n) for n in names)
    if v_ref.shape != omega_ref.shape or v_ref.shape[1] != len(names):
        raise ParameterError(f"v_ref, omega_ref: must have shape (K, {len(names)}), got {v_ref.shape}")
    if not (np.all(np.isfinite(v_ref)) and np.all(np.isfinite(omega_ref))):
        raise ParameterError("v_ref, omega_ref: must be finite")
    # Round-off of zero (a profile's end, a clock rate of 1e-17) is zero: rest, not a point near it.
    v_ref = np.where(np.abs(v_ref) <= 1e-12 * float(controller.v_max), 0.0, v_ref)
    omega_ref = np.where(np.abs(omega_ref) <= 1e-12 * float(controller.omega_max), 0.0, omega_ref)
    V, W, G, offset, inverse = _distinct_points(v_ref, omega_ref)
    s = _search(
        controller, V, W, G, len(names), float(t_min), float(t_max), float(rtol), (float(sample_time),), decide=True
    )
    T = float(sample_time)
    late = [r for r in range(len(names)) if s.status[r] is not BoundStatus.NOT_FOUND and not T < s.lo[r]]
    fail_at_T = np.zeros(len(V), dtype=bool)
    evals = len(s.radius_at)
    if late:
        idx = np.concatenate([np.arange(offset[r], offset[r + 1]) for r in late])
        rr = _evaluate_at(s.lin, idx, np.full(len(idx), T), _gains_positive(controller, V[idx], W[idx]), decide=True)
        fail_at_T[idx[rr >= 1.0]] = True
        evals += 1
    out = []
    step = float(np.min(np.diff(np.unique(t)))) if len(np.unique(t)) > 1 else T
    for r, name in enumerate(names):
        k = int(s.worst[r])
        local = inverse[r]
        bind = np.zeros(offset[r + 1] - offset[r], dtype=bool)
        bind[s.failing[r] - offset[r]] = True
        fails = fail_at_T[offset[r] : offset[r + 1]]
        if k >= 0:
            kx, kth = (float(np.asarray(g)) for g in controller.gains(V[k], W[k]))
        else:
            kx = kth = math.nan
        out.append(
            RobotSampleTime(
                name,
                s.status[r],
                float(s.lo[r]) if s.status[r] is not BoundStatus.NOT_FOUND else math.inf,
                float(V[k]) if k >= 0 else math.nan,
                float(W[k]) if k >= 0 else math.nan,
                kx,
                kth,
                _intervals(t, bind[local], step),
                _intervals(t, fails[local], step),
                int(offset[r + 1] - offset[r]),
                float(t_max),
            )
        )
    return FleetSampleTime(tuple(out), T, _rest_closed_form(controller), source, evals)


def _distinct_points(v_ref, omega_ref):
    """Each robot's distinct ``(v_ref, omega_ref)``, robot by robot, each robot's sorted by ``(v_ref, omega_ref)``.

    What ``np.unique(column_stack([v, w]) + 0.0, axis=0, return_inverse=True)`` gives column by column (the same
    rows in the same order, -0.0 counted as 0.0), in one sort of all robots' samples.

    Returns
    -------
    V, W : ndarray, shape (m,)
        The points [m/s, rad/s].
    G : ndarray of int, shape (m,)
        The robot of each point.
    offset : ndarray of int, shape (n + 1,)
        Robot r's points are ``offset[r]:offset[r + 1]``.
    inverse : list of ndarray of int, shape (K,) each
        Per robot, the index (within its points) of each sample's point.
    """
    K, n = v_ref.shape
    Vs, Ws, Gs, inverse, sizes = [], [], [], [], []
    for a in range(0, n, _BLOCK):  # robots in blocks: the temporaries stay a few tens of MB
        b = min(a + _BLOCK, n)
        v, w = (v_ref[:, a:b] + 0.0).T.ravel(), (omega_ref[:, a:b] + 0.0).T.ravel()  # robot by robot
        rob = np.repeat(np.arange(a, b), K)
        order = np.lexsort((w, v, rob))
        vs, ws, rs = v[order], w[order], rob[order]
        new = np.ones(len(order), dtype=bool)
        new[1:] = (rs[1:] != rs[:-1]) | (vs[1:] != vs[:-1]) | (ws[1:] != ws[:-1])
        rank = np.cumsum(new) - 1  # the block's index of each sorted sample's point
        Vs.append(vs[new])
        Ws.append(ws[new])
        Gs.append(rs[new])
        first = np.searchsorted(Gs[-1], np.arange(a, b + 1))
        glob = np.empty(len(order), dtype=np.intp)
        glob[order] = rank
        glob = glob.reshape(b - a, K)
        inverse += [glob[r - a] - first[r - a] for r in range(a, b)]
        sizes += np.diff(first).tolist()
    V, W, G = np.concatenate(Vs), np.concatenate(Ws), np.concatenate(Gs)
    offset = np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp)
    return V, W, G, offset, inverse


_BLOCK = 64  # robots per block of _distinct_points
