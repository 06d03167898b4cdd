"""The safety analysis's results: hazards, their kinds, the verdict and the report."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from toolkit.verify.dryrun import DryRun

__all__ = ["Verdict", "HazardKind", "Hazard", "SafetyReport"]


class Verdict(str, Enum):
    """Verdict of the safety analysis; the values are the user's messages, :attr:`code` the JSON word.

    ``certified`` (code ``certified``): a proof, under the stated assumptions, for the sampled-data loop at T with
    the declared measurement bounds and latency (:mod:`toolkit.verify.robust_check`); ``no hazard predicted (not a
    proof)`` (code ``unproven``): the dry run predicts no hazard, but nothing is proved; ``fails`` (code
    ``fails``): a hazard is predicted.
    """

    CERTIFIED = "certified"
    UNPROVEN = "no hazard predicted (not a proof)"
    FAILS = "fails"

    @property
    def code(self) -> str:
        """The JSON code word: ``certified``, ``unproven`` or ``fails``."""
        return self.name.lower()

    def __str__(self) -> str:
        return self.value


class HazardKind(str, Enum):
    """What the dry run predicts; the values are the user's words."""

    COLLISION = "references collide"
    CONTACT = "tubes overlap (contact possible)"
    DEADLOCK = "deadlock"
    INCOMPLETE = "does not finish"
    HYPOTHESIS = "Theorem 1 hypothesis broken"
    CONFLICT = "unplannable conflict"
    TIE = "tie"
    SAMPLE_TIME = "sample time too long for the sampled loop"


@dataclass(frozen=True)
class Hazard:
    """One predicted hazard: what, which robots, when, where, and what would remove it.

    Attributes
    ----------
    kind : HazardKind
        What is predicted.
    robots : tuple of str
        The robots concerned (one, a pair, or a deadlock's cycle).
    time : float or None
        When, on the run's clock [s]; None for a hazard of the layout (a conflict).
    where : tuple of 2 floats or None
        Near which point [m, m] (the middle of a pair, a held robot's position), when known.
    detail : str
        The measured values behind it, in words with units.
    remedy : str
        What would remove it.
    blocking : bool
        Whether it makes the verdict ``fails``; a non-blocking one (a tie, a late finish) is a note.
    hypothesis : str
        The broken hypothesis of a ``HYPOTHESIS`` hazard, to match it with the run's own check; else empty.
    """

    kind: HazardKind
    robots: tuple
    time: float | None
    where: tuple | None
    detail: str
    remedy: str
    blocking: bool = True
    hypothesis: str = ""  # the hypothesis of a HYPOTHESIS hazard, to match it with the run's own check

    def describe(self) -> str:
        when = "" if self.time is None else f" at t = {self.time:.2f} s"
        at = "" if self.where is None else f" near ({self.where[0]:.3f}, {self.where[1]:.3f})"
        who = "robots " + ", ".join(self.robots) if len(self.robots) > 1 else f"robot {self.robots[0]}"
        return f"{self.kind.value}: {who}{when}{at}: {self.detail}; remedy: {self.remedy}"

    def to_dict(self) -> dict:
        return {
            "kind": self.kind.name.lower(),
            "what": self.kind.value,
            "robots": list(self.robots),
            "time": None if self.time is None else round(self.time, 6),
            "where": None if self.where is None else [round(float(v), 6) for v in self.where],
            "detail": self.detail,
            "remedy": self.remedy,
            "blocking": self.blocking,
            "line": self.describe(),
        }


@dataclass(frozen=True)
class SafetyReport:
    """The safety analysis of a scenario.

    Attributes
    ----------
    method : str
        ``"feedback"``, ``"planned"`` or ``"no"`` (coordination off).
    verdict : Verdict
        ``certified``, ``no hazard predicted (not a proof)`` or ``fails`` (a blocking hazard).
    hazards : tuple of Hazard
        Every predicted hazard, blocking or not.
    rho, theta_bound, V0 : ndarray, shape (n,)
        Tracking tubes of the robots (:func:`~toolkit.verify.dryrun.tracking_tubes`): ``|e_xy| <= rho`` [m],
        ``|theta_e| <= theta_bound`` [rad], from the Lyapunov function (19) at t = 0, ``V0``.
    names : tuple of str
        The robots, in the order of the arrays.
    smallest_margin : dict
        ``margin`` = ``min |p_ref,i - p_ref,j| - (D + rho_i + rho_j)`` [m] (between samples included),
        ``robots``, ``time`` [s] and ``where`` [m, m]; ``margin`` None when no pair comes within reach.
    reasons : tuple of str
        Why the verdict is what it is, in words.
    desired, coordinated : toolkit.fleet.assumptions.AssumptionReport
        Theorem 1's hypotheses on the desired references and on the dry run's coordinated ones.
    dry : DryRun
        The dry run under perfect tracking.
    plan : toolkit.fleet.planning.planned.Plan or None
        The coordination plan (``method="planned"``), else None.
    waits : dict
        ``{robot: [(start, end), ...]}``: when each robot is held by the penalty [s].
    finish_time : dict
        ``{robot: time [s] or None}``: when its reference ends, None when not within the duration.
    seconds : float
        Wall time of the analysis [s].
    sample_time : dict or None
        ``FleetSampleTime.to_dict()`` of :mod:`toolkit.verify.sampling_fleet`: per robot the bound ``T*`` [s]
        below which the exact ZOH linearisation converges, checked numerically.
    voided : tuple of (str, str)
        ``(hypothesis, why)``: the certificate's hypotheses voided by declared faults and models.
    suggested_duration : float or None
        A duration [s] that lets every robot that is not held for good finish.
    robust : toolkit.verify.robust_check.RobustStep or None
        The robust certificate for the sampled-data loop with the declared sensing (planned mode, when the
        continuous-time certificate holds), else None.
    """

    method: str
    verdict: Verdict
    hazards: tuple
    rho: np.ndarray
    theta_bound: np.ndarray
    V0: np.ndarray
    names: tuple
    smallest_margin: dict
    reasons: tuple
    desired: object
    coordinated: object
    dry: DryRun
    plan: object = None
    waits: dict = field(default_factory=dict)
    finish_time: dict = field(default_factory=dict)
    seconds: float = 0.0
    sample_time: object = None  # toolkit.verify.sampling_fleet.FleetSampleTime.to_dict(): T* per robot
    voided: tuple = ()  # (hypothesis, why): hypotheses of the certificate voided by declared faults and models
    suggested_duration: float | None = None  # a duration that lets every robot that is not held for good finish
    robust: object = None  # toolkit.verify.robust_check.RobustStep: the sampled-data certificate (planned mode)

    @property
    def blocking(self) -> list:
        return [h for h in self.hazards if h.blocking]

    @property
    def continuous_time_certified(self) -> bool:
        """The continuous-time certificate (20) with the exact pose holds (planned, no blocking hazard).

        Not the verdict: ``certified`` also needs the robust certificate of the sampled-data loop (:attr:`robust`).
        """
        return self.robust is not None

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "safety": self.verdict.code,
            "safety_message": self.verdict.value,
            "continuous_time_certified": self.continuous_time_certified,
            "hazards": [h.to_dict() for h in self.hazards],
            "tubes": {
                n: {
                    "V0": round(float(self.V0[r]), 12),
                    "rho": round(float(self.rho[r]), 9),
                    "theta_e_bound": round(float(self.theta_bound[r]), 9),
                }
                for r, n in enumerate(self.names)
            },
            "smallest_margin": self.smallest_margin,
            "reasons": list(self.reasons),
            "theorem1_desired": self.desired.to_dict(),
            "theorem1_coordinated": self.coordinated.to_dict(),
            "waits": self.waits,
            "finish_time": self.finish_time,
            "zones": None if self.plan is None else len(self.plan.zones),
            "decisions": (
                [[self.names[d.hi], self.names[d.lo], d.rule] for d in self.plan.decisions]
                if self.plan is not None
                else [list(d) for d in self.dry.decisions]
            ),
            "sample_time": self.sample_time,
            "voided_hypotheses": [{"hypothesis": h, "why": w} for h, w in self.voided],
            "suggested_duration": self.suggested_duration,
            "robust": None if self.robust is None else self.robust.to_dict(),
        }

    def lines(self) -> list:
        """Readable summary, one line per hazard."""
        out = [
            f"safety analysis ({self.method} coordination, dry run under perfect tracking): "
            f"{self.verdict.value.upper()}"
        ]
        for r, n in enumerate(self.names):
            out.append(
                f"  tube of robot {n}: V(0) = {self.V0[r]:.3g}, |e_xy| <= rho = {self.rho[r]:.4f} m, "
                f"|theta_e| <= {np.degrees(self.theta_bound[r]):.1f} deg"
            )
        m = self.smallest_margin
        if m.get("robots"):
            out.append(
                f"  smallest margin |p_ref,i - p_ref,j| - (D + rho_i + rho_j) = {m['margin']:.4f} m "
                f"(robots {'-'.join(m['robots'])} at t = {m['time']:.2f} s near ({m['where'][0]:.3f}, "
                f"{m['where'][1]:.3f}), between samples included)"
            )
        st = self.sample_time
        if st is not None:
            out += [f"  {line}" for line in st.get("lines", ())]  # toolkit.verify.sampling_fleet.FleetSampleTime
        if self.robust is not None:
            out += [f"  {line}" for line in self.robust.lines()]
        for h in self.hazards:
            out.append(("  HAZARD " if h.blocking else "  note: ") + h.describe())
        for why in self.reasons:
            out.append(f"  {why}")
        return out
