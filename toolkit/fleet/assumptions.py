"""Theorem 1's hypotheses, checked on references before a run (and on the penalised ones after).

For each robot: the hypotheses the controller declares as data
(:func:`toolkit.controllers.hypotheses.theorem1_hypotheses`: ``|v_ref| < v_max``,
``|omega_ref| < omega_max``, the gain schedules strictly positive, (18b)-(18c),
and the law's own, e.g. ``v_ref >= 0``), the same objects the derivations
prove or assume; ``v_ref`` bounded and uniformly continuous (no jumps: a Lipschitz
bound from the samples, compared with ``a_ref_max``); and per time interval,
which case of Theorem 1 applies, exactly as :data:`CASE_1` and :data:`CASE_2`
state it: case 1 ``|v_ref| >= v_eps``, case 2 ``|v_ref| < v_eps`` and
``|omega_ref| >= omega_eps`` (``v_eps = 1e-3 v_max``, ``omega_eps = 1e-3 omega_max``), or neither (the robot waits
or stops with ``omega_ref = 0``: ``x_e``, ``theta_e`` still converge, ``y_e`` is
not guaranteed). For path-following references ``omega_ref = kappa v_ref``,
so case 2 cannot occur: a stopped reference has ``omega_ref = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from toolkit.controllers.hypotheses import theorem1_hypotheses

__all__ = [
    "Violation",
    "CaseInterval",
    "RobotVerdict",
    "AssumptionReport",
    "check_references",
    "check_desired_references",
    "CASE_1",
    "CASE_2",
]

#: The case hypotheses of Theorem 1 exactly as this module checks them (and the reports state them).
CASE_1 = "case 1: |v_ref| >= v_eps (v_ref bounded away from 0; v_eps = 1e-3 v_max by default)"
CASE_2 = (
    "case 2: |v_ref| < v_eps and |omega_ref| >= omega_eps (v_ref -> 0, omega_ref bounded away from 0; "
    "omega_eps = 1e-3 omega_max)"
)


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
        what = {
            1: CASE_1,
            2: CASE_2,
            None: "neither case (|v_ref| < v_eps, |omega_ref| < omega_eps): x_e, theta_e converge, y_e not guaranteed",
        }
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
    """Verdict of Theorem 1's hypotheses over a fleet's references.

    Parameters
    ----------
    robots : tuple of RobotVerdict
        One verdict per robot, in fleet order.
    label : str
        Which references were checked (``desired references``, ``coordinated references``, ...).
    settings : dict
        The thresholds of the check (``a_ref_max`` [m/s^2], ``v_eps`` [m/s], ...), as reported.
    """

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
        return (
            f"AssumptionReport({self.label}: {'hold' if self.holds else 'BROKEN'}, {len(self.robots)} robots, "
            f"{len(v)} violations{': ' + str(v[0]) if v else ''})"
        )

    def _repr_markdown_(self) -> str:
        rows = [
            f"**Theorem 1's hypotheses on the {self.label}: {'hold' if self.holds else 'BROKEN'}**",
            "",
            "| robot | max abs(v_ref) | max abs(omega_ref) | min k_x | min k_theta | violations |",
            "|---|---:|---:|---:|---:|---|",
        ]
        for r in self.robots:
            rows.append(
                f"| {r.robot} | {r.max_abs_v_ref:.4g} | {r.max_abs_omega_ref:.4g} | {r.min_k_x:.4g} | "
                f"{r.min_k_theta:.4g} | {'; '.join(str(x) for x in r.violations) or 'none'} |"
            )
        return "\n".join(rows)

    def to_dict(self) -> dict:
        return {
            "label": self.label,
            "holds": self.holds,
            "settings": self.settings,
            "violations": [str(v) for v in self.violations],
            "robots": [
                {
                    "robot": r.robot,
                    "holds": r.holds,
                    "max_abs_v_ref": r.max_abs_v_ref,
                    "max_abs_omega_ref": r.max_abs_omega_ref,
                    "min_k_x": r.min_k_x,
                    "min_k_theta": r.min_k_theta,
                    "lipschitz_v_ref": r.lipschitz_v_ref,
                    "intervals": [{"start": c.start, "end": c.end, "case": c.case} for c in r.intervals],
                }
                for r in self.robots
            ],
        }


def _levels(controller, v_ref, omega_ref):
    """The saturation levels ``k_x(t)``, ``k_theta(t)`` of a law of the form (15), else NaN."""
    from toolkit.controllers.base import Form15

    if isinstance(controller, Form15):
        k_x, k_th = controller.gains(v_ref, omega_ref)
        return np.broadcast_to(k_x, v_ref.shape), np.broadcast_to(k_th, v_ref.shape)
    nan = np.full(v_ref.shape, np.nan)
    return nan, nan


def _intervals(t, cls):
    """Maximal runs of equal class (0: neither, 1: case 1, 2: case 2) as CaseIntervals."""
    cut = np.flatnonzero(np.diff(cls)) + 1
    starts = np.concatenate([[0], cut])
    ends = np.concatenate([cut - 1, [len(cls) - 1]])
    return tuple(
        CaseInterval(float(t[a]), float(t[b]), None if cls[a] == 0 else int(cls[a])) for a, b in zip(starts, ends)
    )


def _first(mask, t, values, limit, names, hyp, out):
    """For each robot (column) whose mask holds somewhere, a Violation at the first sample."""
    any_ = mask.any(axis=0)
    if any_.any():
        k = np.argmax(mask, axis=0)
        for r in np.flatnonzero(any_):
            out[r].append(Violation(names[r], hyp, float(t[k[r]]), float(values[k[r], r]), float(limit)))


_CHUNK = 256  # robots checked at once: a 1000-robot fleet's temporaries would otherwise take 600 MB


def check_references(
    t,
    v_ref,
    omega_ref,
    controller,
    names,
    label="desired references",
    a_ref_max: float = 1.0,
    v_eps: float | None = None,
    extra_times=None,
) -> AssumptionReport:
    """Check Theorem 1's hypotheses on sampled references (vectorised over robots).

    Parameters
    ----------
    t : ndarray, shape (K,)
        Sample times [s].
    v_ref, omega_ref : ndarray, shape (K, n)
        Reference velocities.
    controller : TrackingLaw
        Its hypotheses come from :func:`toolkit.controllers.hypotheses.theorem1_hypotheses` (R, and for a law of the
        form (15) the positivity of k_x, k_theta and (18b), (18c); plus the law's declared hypotheses).
    names : sequence of str
        Robot names.
    label : str
        What the references are, for the report.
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
        parts = [
            check_references(
                t,
                v_ref[:, a : a + _CHUNK],
                omega_ref[:, a : a + _CHUNK],
                controller,
                names[a : a + _CHUNK],
                label,
                a_ref_max,
                v_eps,
                extra_times,
            )
            for a in range(0, n, _CHUNK)
        ]
        return AssumptionReport(tuple(r for p in parts for r in p.robots), label=label, settings=parts[0].settings)
    v_max, w_max = float(controller.v_max), float(controller.omega_max)
    v_eps = 1e-3 * v_max if v_eps is None else v_eps
    w_eps = 1e-3 * w_max
    av, aw = np.abs(v_ref), np.abs(omega_ref)
    k_x, k_th = _levels(controller, v_ref, omega_ref)
    viol = [[] for _ in range(n)]
    # Theorem 1's hypotheses as the controller declares them (toolkit.controllers.hypotheses): one checker for all
    for h in theorem1_hypotheses(controller):
        bad = ~h.holds_at(v_ref, omega_ref)
        _first(bad, t, -h.margin(v_ref, omega_ref), 0.0, names, h.name, viol)
    if len(t) > 1:
        rate = np.abs(np.diff(v_ref, axis=0)) / np.diff(t)[:, None]
        lip = rate.max(axis=0)
        _first(
            rate > a_ref_max, t, rate, a_ref_max, names, "v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)", viol
        )
    else:
        lip = np.zeros(n)
    cls = np.where(av >= v_eps, 1, np.where(aw >= w_eps, 2, 0))
    if len(t) > 1:
        # Case 2 (v_ref -> 0) needs omega_ref uniformly continuous too (Lemma 1 on (27)); case 1 does not, which is
        # the paper's advantage (iv). A step between samples that touch a case 2 interval is a jump.
        alpha_ref_max = a_ref_max * w_max / v_max
        rate_w = np.abs(np.diff(omega_ref, axis=0)) / np.diff(t)[:, None]
        in_case2 = (cls[:-1] == 2) | (cls[1:] == 2)
        _first(
            in_case2 & (rate_w > alpha_ref_max),
            t,
            rate_w,
            alpha_ref_max,
            names,
            "omega_ref uniformly continuous on case 2 (|domega_ref/dt| <= a_ref_max omega_max / v_max)",
            viol,
        )
    for r, name in enumerate(names):
        for tt, hyp, val, lim in (extra_times or {}).get(name, []):
            viol[r].append(Violation(name, hyp, float(tt), float(val), float(lim)))
    vmax_r, wmax_r, kx_min, kth_min = av.max(axis=0), aw.max(axis=0), k_x.min(axis=0), k_th.min(axis=0)
    robots = tuple(
        RobotVerdict(
            robot=name,
            max_abs_v_ref=float(vmax_r[r]),
            max_abs_omega_ref=float(wmax_r[r]),
            min_k_x=float(kx_min[r]),
            min_k_theta=float(kth_min[r]),
            lipschitz_v_ref=float(lip[r]),
            intervals=_intervals(t, cls[:, r]),
            violations=tuple(sorted(viol[r], key=lambda v: v.time)),
        )
        for r, name in enumerate(names)
    )
    return AssumptionReport(
        robots, label=label, settings={"a_ref_max": a_ref_max, "v_eps": v_eps, "samples": int(len(t))}
    )


def references_hold(t, v_ref, omega_ref, controller, a_ref_max: float = 1.0) -> np.ndarray:
    """Per column (robot), whether :func:`check_references` would find no violation: ``RobotVerdict.holds``.

    The same tests on the same arrays (Theorem 1's hypotheses, the rate bound of ``v_ref``, and of
    ``omega_ref`` on case 2), without building the report: for batches of runs (one column per robot).

    Returns
    -------
    ndarray of bool, shape (n,)
    """
    v_max, w_max = float(controller.v_max), float(controller.omega_max)
    v_eps, w_eps = 1e-3 * v_max, 1e-3 * w_max
    bad = np.zeros(v_ref.shape[1], bool)
    for h in _online_hypotheses(controller):
        bad |= (~_holds_evaluator(h)(v_ref, omega_ref)).any(axis=0)
    if len(t) > 1:
        rate = np.abs(np.diff(v_ref, axis=0)) / np.diff(t)[:, None]
        bad |= (rate > a_ref_max).any(axis=0)
        av, aw = np.abs(v_ref), np.abs(omega_ref)
        cls = np.where(av >= v_eps, 1, np.where(aw >= w_eps, 2, 0))
        alpha_ref_max = a_ref_max * w_max / v_max
        rate_w = np.abs(np.diff(omega_ref, axis=0)) / np.diff(t)[:, None]
        in_case2 = (cls[:-1] == 2) | (cls[1:] == 2)
        bad |= (in_case2 & (rate_w > alpha_ref_max)).any(axis=0)
    return ~bad


def check_desired_references(
    references, controller, sample_time: float, duration: float, a_ref_max: float = 1.0
) -> AssumptionReport:
    """Theorem 1's hypotheses on a fleet's desired (uncoordinated) references, before any run.

    The desired reference of each robot is an exact function of time (its
    profile's timing), sampled at ``sample_time`` over ``duration``; the exact
    maxima over each profile's grid (both sides of every knot) are checked too,
    so a violation between samples is not missed, and a start from rest with a
    nonzero desired speed is reported as a jump of ``v_ref``.

    Parameters
    ----------
    references : FleetReferences
        The fleet's desired references.
    controller : TrackingLaw
        Whose hypotheses are checked.
    sample_time : float
        T [s].
    duration : float
        Checked interval from 0 [s].
    a_ref_max : float
        Largest |dv_ref/dt| [m/s^2] accepted as continuous.

    Returns
    -------
    AssumptionReport
    """
    t = np.arange(int(round(duration / sample_time)) + 1) * sample_time
    _, v, w, _, _, _ = references.desired(t)
    extra = {}
    for r in references.robots:
        rows = []
        p = r.profile
        if p.v[0] > 0 and r.start_time > 0:
            rows.append((r.start_time, "v_ref uniformly continuous (jump from rest at the start time)", p.v[0], 0.0))
        hyps = theorem1_hypotheses(controller)
        for side in ("left", "right"):  # exact extremes: v is monotone between grid points, kappa constant
            kap = np.abs(r.path.curvature(p.s, side=side))
            for h in hyps:
                bad = ~h.holds_at(p.v, kap * p.v)
                if bad.any():
                    i = int(np.argmax(bad))
                    rows.append((r.start_time + p.t[i], h.name, float(-h.margin(p.v[i], kap[i] * p.v[i])), 0.0))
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
        robots.append(
            RobotVerdict(
                rv.robot,
                rv.max_abs_v_ref,
                rv.max_abs_omega_ref,
                rv.min_k_x,
                rv.min_k_theta,
                rv.lipschitz_v_ref,
                rv.intervals,
                tuple(keep),
            )
        )
    return AssumptionReport(tuple(robots), label="desired references", settings=rep.settings)


_LAMBDIFIED: dict = {}  # relation -> its lambdified NumPy function (built once per process, not per flush)
_HYPOTHESES: dict = {}  # controller -> its non-trivial hypotheses (a frozen controller is a stable key)


def _online_hypotheses(ctrl):
    """``theorem1_hypotheses(ctrl)`` without the identities, cached per (hashable, frozen) controller."""
    import sympy as sp

    try:
        hit = _HYPOTHESES.get(ctrl)
    except TypeError:  # an unhashable controller: no cache
        return tuple(h for h in theorem1_hypotheses(ctrl) if h.relation is not sp.true)
    if hit is None:
        if len(_HYPOTHESES) > 64:
            _HYPOTHESES.clear()
        hit = _HYPOTHESES[ctrl] = tuple(h for h in theorem1_hypotheses(ctrl) if h.relation is not sp.true)
    return hit


_EVALUATORS: dict = {}  # controller -> (hypotheses, evaluators, monotone flags): built once per process


def _online_evaluators(ctrl):
    """The non-trivial hypotheses of ``ctrl``, their evaluators and whether each is downward closed (cached).

    Each relation is lambdified once (``Hypothesis.holds_at`` keys its cache by ``sp.srepr`` on every call, 20-30 us
    per flush at n = 10): the same NumPy comparison, the same booleans. Relations whose truth shrinks as |v_ref|
    and |omega_ref| grow (each enters once, linearly) are checked at each robot's largest |v_ref|, |omega_ref| of
    a block first; only the robots failing there are checked sample by sample (floating-point evaluation is
    monotone there too, so the first violations are the same).
    """

    def build():
        hyps = _online_hypotheses(ctrl)
        return hyps, tuple(_holds_evaluator(h) for h in hyps), tuple(_downward_closed(h.relation) for h in hyps)

    try:
        hit = _EVALUATORS.get(ctrl)
    except TypeError:  # an unhashable controller: no cache
        return build()
    if hit is None:
        if len(_EVALUATORS) > 64:
            _EVALUATORS.clear()
        hit = _EVALUATORS[ctrl] = build()
    return hit


def _downward_closed(rel) -> bool:
    """Whether ``rel`` holding at ``(|v_ref|, |omega_ref|) = (a, b)`` implies it at every smaller pair (in floats).

    True for a strict or non-strict inequality whose sides are affine in ``|v_ref|`` and ``|omega_ref|``, each of
    which occurs at most once, with signs that make the relation harder to meet as they grow (the bounds
    ``|v_ref| < v_max``, ``|omega_ref| < omega_max`` and the levels (18b), (18c) of the schedules of form (15)).
    Each elementary operation on the path from an occurrence to the comparison is monotone (rounding is), so
    the evaluated relation is monotone too. Anything else (or NaN: every comparison fails) is checked in full.
    """
    try:
        hit = _MONOTONE.get(rel)
    except TypeError:  # unhashable: no cache
        return _downward_closed_uncached(rel)
    if hit is None:
        if len(_MONOTONE) > 256:
            _MONOTONE.clear()
        hit = _MONOTONE[rel] = _downward_closed_uncached(rel)
    return hit


_MONOTONE: dict = {}  # relation -> whether it is downward closed (a SymPy analysis, once per process)


def _downward_closed_uncached(rel) -> bool:
    import sympy as sp

    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF

    if not isinstance(rel, (sp.StrictLessThan, sp.LessThan, sp.StrictGreaterThan, sp.GreaterThan)):
        return False
    atoms = (sp.Abs(V_REF), sp.Abs(OMEGA_REF))
    a, b = sp.Dummy("a"), sp.Dummy("b")
    g = rel.lhs - rel.rhs
    sub = g.subs({atoms[0]: a, atoms[1]: b})
    if sub.free_symbols - {a, b}:
        return False  # v_ref or omega_ref outside an absolute value, or another symbol
    for atom in atoms:
        if rel.lhs.count(atom) + rel.rhs.count(atom) > 1:
            return False
    for side in (rel.lhs, rel.rhs):  # each side a sum of constants and constant multiples of the atoms
        for term in sp.Add.make_args(side):
            if not (
                term.is_Number
                or term in atoms
                or (term.is_Mul and len(term.args) == 2 and term.args[0].is_Number and term.args[1] in atoms)
            ):
                return False
    grows = isinstance(rel, (sp.StrictLessThan, sp.LessThan))  # lhs - rhs must not decrease (< side) / increase
    for d in (a, b):
        c = sp.diff(sub, d)
        if not c.is_Number:
            return False
        if (c < 0) if grows else (c > 0):
            return False
    return True


def _holds_evaluator(h):
    """``h.holds_at`` with its relation lambdified once (values identical to ``holds_at``)."""
    import sympy as sp

    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF

    rel = h.relation
    if rel is sp.true or rel is True or rel is sp.false or rel is False or rel.free_symbols - {V_REF, OMEGA_REF}:
        return h.holds_at  # constants, or symbolic constants (holds_at raises the error)
    f = _LAMBDIFIED.get(rel)  # SymPy's structural equality and hash: equal relations share one function
    if f is None:
        if len(_LAMBDIFIED) > 256:
            _LAMBDIFIED.clear()
        f = _LAMBDIFIED[rel] = sp.lambdify([V_REF, OMEGA_REF], rel, ["scipy", "numpy"])

    def holds(v_ref, omega_ref):
        v_ref, omega_ref = np.asarray(v_ref, dtype=float), np.asarray(omega_ref, dtype=float)
        shape = np.broadcast_shapes(v_ref.shape, omega_ref.shape)
        return np.broadcast_to(np.asarray(f(v_ref, omega_ref), bool), shape)

    return holds
