"""Theorem 1's hypotheses, checked on references before a run (and on the penalised ones after).

For each robot: ``|v_ref| < v_max``, ``|omega_ref| < omega_max``; the gain
schedules strictly positive, i.e. the controller's bounds (18b)-(18c) hold
with room; ``v_ref`` bounded and uniformly continuous (no jumps: a Lipschitz
bound from the samples, compared with ``a_ref_max``); and per time interval,
which case of Theorem 1 applies: case 1 (``v_ref`` bounded away from 0),
case 2 (``v_ref -> 0`` with ``omega_ref`` nonzero), or neither (the robot waits
or stops with ``omega_ref = 0``: ``x_e``, ``theta_e`` still converge, ``y_e`` is
not guaranteed). For path-following references ``omega_ref = kappa v_ref``,
so case 2 cannot occur: a stopped reference has ``omega_ref = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Violation", "CaseInterval", "RobotVerdict", "AssumptionReport", "check_references"]


@dataclass(frozen=True)
class Violation:
    """A hypothesis broken by a robot's reference."""

    robot: str
    hypothesis: str
    time: float
    value: float
    limit: float

    def __str__(self) -> str:
        return f"robot {self.robot}: {self.hypothesis} at t = {self.time:.3f} s ({self.value:.6g} vs {self.limit:.6g})"


@dataclass(frozen=True)
class CaseInterval:
    """A time interval and the case of Theorem 1 that covers it (``1``, ``2`` or ``None``)."""

    start: float
    end: float
    case: int | None

    def describe(self) -> str:
        what = {1: "case 1 (v_ref bounded away from 0)", 2: "case 2 (v_ref -> 0, omega_ref != 0)",
                None: "neither case (v_ref ~ 0, omega_ref ~ 0): x_e, theta_e converge, y_e not guaranteed"}
        return f"[{self.start:.2f}, {self.end:.2f}] s: {what[self.case]}"


@dataclass(frozen=True)
class RobotVerdict:
    """The assumptions of one robot's reference."""

    robot: str
    max_abs_v_ref: float
    max_abs_omega_ref: float
    min_k_x: float
    min_k_theta: float
    lipschitz_v_ref: float
    intervals: tuple
    violations: tuple

    @property
    def holds(self) -> bool:
        return not self.violations


@dataclass(frozen=True)
class AssumptionReport:
    """Verdict of Theorem 1's hypotheses over a fleet's references."""

    robots: tuple
    label: str = "desired references"
    settings: dict = field(default_factory=dict)

    @property
    def holds(self) -> bool:
        return all(r.holds for r in self.robots)

    @property
    def violations(self) -> list:
        return [v for r in self.robots for v in r.violations]

    def to_dict(self) -> dict:
        return {
            "label": self.label,
            "holds": self.holds,
            "settings": self.settings,
            "violations": [str(v) for v in self.violations],
            "robots": [{
                "robot": r.robot, "holds": r.holds, "max_abs_v_ref": r.max_abs_v_ref,
                "max_abs_omega_ref": r.max_abs_omega_ref, "min_k_x": r.min_k_x, "min_k_theta": r.min_k_theta,
                "lipschitz_v_ref": r.lipschitz_v_ref,
                "intervals": [{"start": c.start, "end": c.end, "case": c.case} for c in r.intervals],
            } for r in self.robots],
        }


def _intervals(t, v, w, v_eps, w_eps):
    cls = np.where(np.abs(v) >= v_eps, 1, np.where(np.abs(w) >= w_eps, 2, 0))
    out = []
    start = 0
    for k in range(1, len(t) + 1):
        if k == len(t) or cls[k] != cls[start]:
            c = int(cls[start])
            out.append(CaseInterval(float(t[start]), float(t[k - 1]), None if c == 0 else c))
            start = k
    return tuple(out)


def check_references(t, v_ref, omega_ref, controller, names, label="desired references",
                     a_ref_max: float = 1.0, v_eps: float | None = None, extra_times=None) -> AssumptionReport:
    """Check Theorem 1's hypotheses on sampled references.

    Parameters
    ----------
    t : ndarray, shape (K,)
        Sample times [s].
    v_ref, omega_ref : ndarray, shape (K, n)
        Reference velocities.
    controller : Kostic2009-like
        Provides ``v_max``, ``omega_max``, ``gains`` and ``input_bounds``.
    names : sequence of str
        Robot names.
    a_ref_max : float
        Largest |dv_ref/dt| [m/s^2] accepted as continuous; a larger step between
        samples is reported as a jump (not uniformly continuous).
    v_eps : float, optional
        Speed below which ``v_ref`` counts as 0 (default ``1e-3 v_max``).
    extra_times : dict, optional
        ``{robot: [(time, hypothesis, value, limit), ...]}`` found analytically
        (e.g. a jump of ``v_ref`` at a start time), added as violations.

    Returns
    -------
    AssumptionReport
    """
    v_max, w_max = float(controller.v_max), float(controller.omega_max)
    v_eps = 1e-3 * v_max if v_eps is None else v_eps
    w_eps = 1e-3 * w_max
    k_x, k_th = controller.gains(v_ref, omega_ref)
    k_x = np.broadcast_to(k_x, v_ref.shape)
    k_th = np.broadcast_to(k_th, v_ref.shape)
    bv, bw = controller.input_bounds(v_ref, omega_ref)
    dt = np.diff(t)
    robots = []
    for r, name in enumerate(names):
        vr, wr = v_ref[:, r], omega_ref[:, r]
        viol = []

        def first(mask, hyp, values, limit):
            if mask.any():
                k = int(np.argmax(mask))
                viol.append(Violation(name, hyp, float(t[k]), float(values[k]), float(limit)))

        first(np.abs(vr) >= v_max, "|v_ref| < v_max", np.abs(vr), v_max)
        first(np.abs(wr) >= w_max, "|omega_ref| < omega_max", np.abs(wr), w_max)
        first(k_x[:, r] <= 0, "k_x(t) > 0 (18b)", k_x[:, r], 0.0)
        first(k_th[:, r] <= 0, "k_theta(t) > 0 (18c)", k_th[:, r], 0.0)
        first(bv[:, r] > v_max * (1 + 1e-12), "|v_ref| + k_x <= v_max (18b)", bv[:, r], v_max)
        first(bw[:, r] > w_max * (1 + 1e-12), "|omega_ref| + k_y |v_ref| + k_theta <= omega_max (18c)", bw[:, r], w_max)
        rate = np.abs(np.diff(vr)) / dt if len(dt) else np.zeros(0)
        lip = float(rate.max()) if rate.size else 0.0
        if rate.size:
            first(np.concatenate([rate > a_ref_max, [False]]), "v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)",
                  np.concatenate([rate, [0.0]]), a_ref_max)
        for (tt, hyp, val, lim) in (extra_times or {}).get(name, []):
            viol.append(Violation(name, hyp, float(tt), float(val), float(lim)))
        robots.append(RobotVerdict(
            robot=name, max_abs_v_ref=float(np.abs(vr).max()), max_abs_omega_ref=float(np.abs(wr).max()),
            min_k_x=float(k_x[:, r].min()), min_k_theta=float(k_th[:, r].min()), lipschitz_v_ref=lip,
            intervals=_intervals(t, vr, wr, v_eps, w_eps), violations=tuple(sorted(viol, key=lambda v: v.time))))
    return AssumptionReport(tuple(robots), label=label,
                            settings={"a_ref_max": a_ref_max, "v_eps": v_eps, "samples": int(len(t))})
