"""The design check of a scenario, from a loaded scenario to one typed report: what ``cftc check`` prints.

The pipeline is the same for every front end (the CLI, :mod:`toolkit.testing.assertions`, the pytest plugin and
a Python user's script), so a check gives the same verdict wherever it runs:

1. Theorem 1's hypotheses on every robot's *desired* reference (:func:`desired_check`), sampled and at the
   profiles' exact extremes;
2. the overlap of the robots' discs at t = 0 (:func:`initial_overlaps`): a fleet that starts in a collision is
   not analysed further;
3. the pre-run safety analysis of the coordination (:func:`safety_analysis`, :mod:`toolkit.verify.safety`); in
   planned mode, after the continuous-time certificate, the robust certificate for the sampled-data loop at T with
   the declared sensing (:mod:`toolkit.verify.robust_check`): ``certified`` only when it holds;
4. the guarantees that the scenario's sensing, actuation and faults void (:func:`fault_consequences`).

Nothing here prints or writes: :meth:`CheckReport.lines` and :meth:`CheckReport.to_dict` are what the CLI shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "CheckReport",
    "check",
    "desired_check",
    "fault_consequences",
    "fault_lines",
    "initial_overlaps",
    "safety_analysis",
    "theorem1_lines",
]


def desired_check(scenario, references=None):
    """Theorem 1's hypotheses on a scenario's desired (uncoordinated) references.

    Parameters
    ----------
    scenario : toolkit.scenarios.schema.Scenario
        A loaded scenario.
    references : toolkit.fleet.references.FleetReferences, optional
        Its references, when already built (``scenario.setup().references``).

    Returns
    -------
    toolkit.fleet.assumptions.AssumptionReport
        One entry per robot: the extremes of v_ref (m/s), omega_ref (rad/s), the gains' minima and every
        violation with its time (s).
    """
    from toolkit.fleet.assumptions import check_desired_references

    refs = scenario.references() if references is None else references
    return check_desired_references(
        refs, scenario.controller, scenario.sample_time, scenario.duration, scenario.a_ref_max
    )


def safety_analysis(scenario, desired=None, setup=None):
    """The pre-run safety analysis of the scenario's coordination (:func:`toolkit.verify.safety.analyse`).

    Parameters
    ----------
    scenario : toolkit.scenarios.schema.Scenario
        A loaded scenario; its coordination method (feedback or planned) is the one analysed.
    desired : toolkit.fleet.assumptions.AssumptionReport, optional
        Its :func:`desired_check`, when already made (not made twice).
    setup : toolkit.fleet.setup.FleetSetup, optional
        Its ``scenario.setup()``, when already built.

    Returns
    -------
    toolkit.verify.safety.SafetyAnalysis
        The dry run, the tubes from (19), the hazards, the robust step (planned) and the verdict certified /
        no hazard predicted (not a proof) / fails.
    """
    from toolkit.verify.safety import analyse

    return analyse(scenario.setup() if setup is None else setup, scenario.method, desired=desired)


def fault_consequences(scenario, safety=None) -> list:
    """The guarantees that the scenario's sensing, actuation and faults void, predicted from the references.

    Parameters
    ----------
    scenario : toolkit.scenarios.schema.Scenario
        A loaded scenario.
    safety : toolkit.verify.safety.SafetyAnalysis, optional
        Its safety analysis; a planned analysis predicts on the planned timing, anything else on the desired one.

    Returns
    -------
    list of toolkit.fleet.stages.faults.Consequence
        One entry per voided guarantee (empty when nothing is voided).
    """
    from dataclasses import replace

    from toolkit.fleet.stages.faults import scenario_consequences

    planned = safety is not None and safety.plan is not None
    out = list(scenario_consequences(scenario, safety.dry if planned else None))
    robust = None if safety is None else getattr(safety, "robust", None)
    if robust is not None and robust.certified:  # the robust certificate proves what the consequence says is not
        which = "the funnels around the nominal run" if robust.by == "funnel" else "the robust tubes"
        out = [
            replace(c, reason=c.reason.replace("and not proved here", f"and bounded by {which} (certified)"))
            for c in out
        ]
    return out


def initial_overlaps(names, x, y, diameter: float) -> list:
    """Pairs of robots whose discs (diameter D) overlap at t = 0.

    Two discs of diameter D overlap when their centres are closer than D: the distance to collision (29) is
    already negative before the first sample.

    Parameters
    ----------
    names : sequence of str, shape (n,)
        The robots' names.
    x, y : array_like, shape (n,)
        The initial positions (m).
    diameter : float
        The robots' diameter D (m).

    Returns
    -------
    list of (str, str, float)
        ``(a, b, centre distance in m)`` for each overlapping pair, in the order of ``numpy.triu_indices``.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(names)
    if n < 2:
        return []
    i, j = np.triu_indices(n, k=1)
    d = np.hypot(x[i] - x[j], y[i] - y[j])
    hit = np.flatnonzero(d < diameter)
    return [(str(names[i[k]]), str(names[j[k]]), float(d[k])) for k in hit]


def fault_lines(consequences) -> list:
    """The human lines of the voided guarantees: a header and one line each, or nothing when none is voided.

    Parameters
    ----------
    consequences : sequence of toolkit.fleet.stages.faults.Consequence
        The result of :func:`fault_consequences`.

    Returns
    -------
    list of str
        The lines (empty for an empty sequence).
    """
    if not consequences:
        return []
    head = "Guarantees voided by the scenario's sensing, actuation and faults (predicted from the references):"
    return [head] + [f"  {c.describe()}" for c in consequences]


def theorem1_lines(report) -> list:
    """The human lines of a Theorem 1 assumption report: a verdict line, one line per robot, its violations.

    Parameters
    ----------
    report : toolkit.fleet.assumptions.AssumptionReport
        The report of :func:`desired_check` (or of the coordinated references after a run).

    Returns
    -------
    list of str
        The lines, without trailing newlines.
    """
    out = [f"Theorem 1 hypotheses on the {report.label}: {'HOLD' if report.holds else 'BROKEN'}"]
    for r in report.robots:
        out.append(
            f"  robot {r.robot}: max|v_ref| {r.max_abs_v_ref:.4g} m/s, max|omega_ref| {r.max_abs_omega_ref:.4g} rad/s, "
            f"min k_x {r.min_k_x:.4g}, min k_theta {r.min_k_theta:.4g}, Lipschitz(v_ref) {r.lipschitz_v_ref:.3g} m/s^2"
        )
        out += [f"      {c.describe()}" for c in r.intervals]
        out += [f"    VIOLATION {v}" for v in r.violations]
    return out


@dataclass(frozen=True, repr=False)
class CheckReport:
    """The design check of one scenario (what ``cftc check`` prints and ``--json`` writes).

    Attributes
    ----------
    scenario : str
        The scenario's name.
    robots : int
        The number of robots.
    sample_time, duration : float
        The sample time T (s) and the run's duration (s).
    theorem1 : toolkit.fleet.assumptions.AssumptionReport
        Theorem 1's hypotheses on the desired references.
    safety : toolkit.verify.safety.SafetyAnalysis
        The pre-run safety analysis of the coordination.
    faults_void : tuple of toolkit.fleet.stages.faults.Consequence
        The guarantees the scenario's sensing, actuation and faults void.
    """

    scenario: str
    robots: int
    sample_time: float
    duration: float
    theorem1: object
    safety: object
    faults_void: tuple = ()

    @property
    def ok(self) -> bool:
        """True when Theorem 1's hypotheses hold on the desired references and the safety verdict is not fails.

        A fault predicted to deadlock or collide a robot is a hazard of the analysis (feedback: from the faults'
        consequences; planned: from the plan's dry run, which includes the declared faults): the verdict says it.
        """
        return bool(self.theorem1.holds) and self.safety.verdict.code != "fails"

    @property
    def certified(self) -> bool:
        """True when the hypotheses hold and the safety verdict is ``certified`` (what ``--require certified`` asks)."""
        return bool(self.theorem1.holds) and self.safety.verdict.code == "certified"

    def __repr__(self) -> str:
        hyp = "hold" if self.theorem1.holds else "fail"
        return (
            f"CheckReport({self.scenario!r}: {self.robots} robots, Theorem 1's hypotheses {hyp}, "
            f"safety {self.safety.verdict.value}, ok={self.ok})"
        )

    def to_dict(self) -> dict:
        """The ``cftc check --json`` document (schema ``toolkit/schemas/check.json``)."""
        d = self.theorem1.to_dict()  # Theorem 1 on the desired references: violations, robots
        d["theorem1"] = "holds" if d.pop("holds") else "fails"  # one word for one thing: not "holds" beside "safety"
        d.update(self.safety.to_dict())  # the safety analysis: safety, hazards, tubes, sample_time
        d["scenario"] = self.scenario
        d["analysis_seconds"] = round(self.safety.seconds, 4)
        if self.faults_void:
            d["faults_void"] = [c.to_dict() for c in self.faults_void]
        return d

    def lines(self) -> list:
        """The human report: the scenario line, Theorem 1 per robot, the safety analysis, the voided guarantees."""
        out = [f"{self.scenario}: {self.robots} robots, T = {self.sample_time:g} s, duration {self.duration:g} s"]
        out += theorem1_lines(self.theorem1)
        out += list(self.safety.lines())
        if self.faults_void:
            out.append(
                "Guarantees voided by the scenario's sensing, actuation and faults (predicted from the references):"
            )
            out += [f"  {c.describe()}" for c in self.faults_void]
        return out


def check(scenario) -> CheckReport:
    """Check a loaded scenario before it runs: Theorem 1 on its references, its safety analysis and its faults.

    Parameters
    ----------
    scenario : toolkit.scenarios.schema.Scenario
        A loaded scenario (:func:`toolkit.scenarios.schema.load_scenario`). Robots that overlap at t = 0 are
        refused earlier, by the loader's callers (:func:`initial_overlaps`).

    Returns
    -------
    CheckReport
        The report; ``report.ok`` is what ``cftc check`` turns into exit code 0 (else 1).
    """
    setup = scenario.setup()  # one set of references: the desired instants are sampled once (references.desired)
    rep = desired_check(scenario, setup.references)
    saf = safety_analysis(scenario, desired=rep, setup=setup)
    return CheckReport(
        scenario=scenario.name,
        robots=len(scenario.robots),
        sample_time=scenario.sample_time,
        duration=scenario.duration,
        theorem1=rep,
        safety=saf,
        faults_void=tuple(fault_consequences(scenario, saf)),
    )
