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

__all__ = ["Violation", "CaseInterval", "RobotVerdict", "AssumptionReport", "check_references", "check_desired_references"]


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

    def __repr__(self) -> str:
        v = self.violations
        return (f"AssumptionReport({self.label}: {'hold' if self.holds else 'BROKEN'}, {len(self.robots)} robots, "
                f"{len(v)} violations{': ' + str(v[0]) if v else ''})")

    def _repr_markdown_(self) -> str:
        rows = [f"**Theorem 1's hypotheses on the {self.label}: {'hold' if self.holds else 'BROKEN'}**", "",
                "| robot | max abs(v_ref) | max abs(omega_ref) | min k_x | min k_theta | violations |",
                "|---|---:|---:|---:|---:|---|"]
        for r in self.robots:
            rows.append(f"| {r.robot} | {r.max_abs_v_ref:.4g} | {r.max_abs_omega_ref:.4g} | {r.min_k_x:.4g} | "
                        f"{r.min_k_theta:.4g} | {'; '.join(str(x) for x in r.violations) or 'none'} |")
        return "\n".join(rows)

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


def _intervals(t, cls):
    """Maximal runs of equal class (0: neither, 1: case 1, 2: case 2) as CaseIntervals."""
    cut = np.flatnonzero(np.diff(cls)) + 1
    starts = np.concatenate([[0], cut])
    ends = np.concatenate([cut - 1, [len(cls) - 1]])
    return tuple(CaseInterval(float(t[a]), float(t[b]), None if cls[a] == 0 else int(cls[a]))
                 for a, b in zip(starts, ends))


def _first(mask, t, values, limit, names, hyp, out):
    """For each robot (column) whose mask holds somewhere, a Violation at the first sample."""
    any_ = mask.any(axis=0)
    if any_.any():
        k = np.argmax(mask, axis=0)
        for r in np.flatnonzero(any_):
            out[r].append(Violation(names[r], hyp, float(t[k[r]]), float(values[k[r], r]), float(limit)))


_CHUNK = 1024


def check_references(t, v_ref, omega_ref, controller, names, label="desired references",
                     a_ref_max: float = 1.0, v_eps: float | None = None, extra_times=None) -> AssumptionReport:
    """Check Theorem 1's hypotheses on sampled references (vectorised over robots).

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
    n = v_ref.shape[1]
    if n > _CHUNK:  # bound the temporaries of big fleets: check in blocks of robots
        parts = [check_references(t, v_ref[:, a:a + _CHUNK], omega_ref[:, a:a + _CHUNK], controller,
                                  names[a:a + _CHUNK], label, a_ref_max, v_eps, extra_times)
                 for a in range(0, n, _CHUNK)]
        return AssumptionReport(tuple(r for p in parts for r in p.robots), label=label, settings=parts[0].settings)
    v_max, w_max = float(controller.v_max), float(controller.omega_max)
    v_eps = 1e-3 * v_max if v_eps is None else v_eps
    w_eps = 1e-3 * w_max
    av, aw = np.abs(v_ref), np.abs(omega_ref)
    k_x, k_th = controller.gains(v_ref, omega_ref)
    k_x = np.broadcast_to(k_x, v_ref.shape)
    k_th = np.broadcast_to(k_th, v_ref.shape)
    bv, bw = controller.input_bounds(v_ref, omega_ref)
    viol = [[] for _ in range(n)]
    _first(av >= v_max, t, av, v_max, names, "|v_ref| < v_max", viol)
    _first(aw >= w_max, t, aw, w_max, names, "|omega_ref| < omega_max", viol)
    _first(k_x <= 0, t, k_x, 0.0, names, "k_x(t) > 0 (18b)", viol)
    _first(k_th <= 0, t, k_th, 0.0, names, "k_theta(t) > 0 (18c)", viol)
    _first(bv > v_max * (1 + 1e-12), t, bv, v_max, names, "|v_ref| + k_x <= v_max (18b)", viol)
    _first(bw > w_max * (1 + 1e-12), t, bw, w_max, names, "|omega_ref| + k_y |v_ref| + k_theta <= omega_max (18c)", viol)
    if len(t) > 1:
        rate = np.abs(np.diff(v_ref, axis=0)) / np.diff(t)[:, None]
        lip = rate.max(axis=0)
        _first(rate > a_ref_max, t, rate, a_ref_max, names, "v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)", viol)
    else:
        lip = np.zeros(n)
    for r, name in enumerate(names):
        for (tt, hyp, val, lim) in (extra_times or {}).get(name, []):
            viol[r].append(Violation(name, hyp, float(tt), float(val), float(lim)))
    cls = np.where(av >= v_eps, 1, np.where(aw >= w_eps, 2, 0))
    vmax_r, wmax_r, kx_min, kth_min = av.max(axis=0), aw.max(axis=0), k_x.min(axis=0), k_th.min(axis=0)
    robots = tuple(RobotVerdict(
        robot=name, max_abs_v_ref=float(vmax_r[r]), max_abs_omega_ref=float(wmax_r[r]), min_k_x=float(kx_min[r]),
        min_k_theta=float(kth_min[r]), lipschitz_v_ref=float(lip[r]), intervals=_intervals(t, cls[:, r]),
        violations=tuple(sorted(viol[r], key=lambda v: v.time))) for r, name in enumerate(names))
    return AssumptionReport(robots, label=label, settings={"a_ref_max": a_ref_max, "v_eps": v_eps, "samples": int(len(t))})


def check_desired_references(references, controller, sample_time: float, duration: float,
                             a_ref_max: float = 1.0) -> AssumptionReport:
    """Theorem 1's hypotheses on a fleet's desired (uncoordinated) references, before any run.

    The desired reference of each robot is an exact function of time (its
    profile's timing), sampled at ``sample_time`` over ``duration``; the exact
    maxima over each profile's grid (both sides of every knot) are checked too,
    so a violation between samples is not missed, and a start from rest with a
    nonzero desired speed is reported as a jump of ``v_ref``.
    """
    t = np.arange(int(round(duration / sample_time)) + 1) * sample_time
    _, v, w, _, _, _ = references.desired(t)
    extra = {}
    v_max, w_max = float(controller.v_max), float(controller.omega_max)
    for r in references.robots:
        rows = []
        p = r.profile
        if p.v[0] > 0 and r.start_time > 0:
            rows.append((r.start_time, "v_ref uniformly continuous (jump from rest at the start time)", p.v[0], 0.0))
        for side in ("left", "right"):  # exact maxima: v is monotone between grid points, kappa constant
            kap = np.abs(r.path.curvature(p.s, side=side))
            bv, bw = controller.input_bounds(p.v, kap * p.v)
            k_x, k_th = controller.gains(p.v, kap * p.v)
            i = int(np.argmax(p.v))
            if p.v[i] >= v_max:
                rows.append((r.start_time + p.t[i], "|v_ref| < v_max", p.v[i], v_max))
            i = int(np.argmax(kap * p.v))
            if kap[i] * p.v[i] >= w_max:
                rows.append((r.start_time + p.t[i], "|omega_ref| < omega_max", kap[i] * p.v[i], w_max))
            k_th = np.broadcast_to(k_th, p.v.shape)
            i = int(np.argmin(k_th))
            if k_th[i] <= 0:
                rows.append((r.start_time + p.t[i], "k_theta(t) > 0 (18c)", k_th[i], 0.0))
            bw = np.broadcast_to(bw, p.v.shape)
            i = int(np.argmax(bw))
            if bw[i] > w_max * (1 + 1e-12):
                rows.append((r.start_time + p.t[i], "|omega_ref| + k_y |v_ref| + k_theta <= omega_max (18c)", bw[i], w_max))
        if rows:
            extra[r.name] = rows
    rep = check_references(t, v, w, controller, references.names, a_ref_max=a_ref_max, extra_times=extra)
    # Drop duplicates that the samples also found (same hypothesis): keep the earliest of each.
    robots = []
    for rv in rep.robots:
        seen, keep = set(), []
        for vi in rv.violations:
            if vi.hypothesis not in seen:
                seen.add(vi.hypothesis)
                keep.append(vi)
        robots.append(RobotVerdict(rv.robot, rv.max_abs_v_ref, rv.max_abs_omega_ref, rv.min_k_x, rv.min_k_theta,
                                   rv.lipschitz_v_ref, rv.intervals, tuple(keep)))
    return AssumptionReport(tuple(robots), label="desired references", settings=rep.settings)
