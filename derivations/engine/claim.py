"""Claims: the values the derivations produce, and their verdicts.

A :class:`Claim` is a statement of the paper (its equation number, LaTeX), the
hypotheses it uses, the expression the toolkit's own code gives for it, and
a verdict (:class:`Verdict`). Where a claim fails it carries a residual (what
should have been 0) or a counterexample point.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

import sympy as sp

__all__ = [
    "not_applicable",
    "not_form15",
    "Claim",
    "Verdict",
    "HOLDS",
    "FAILS",
    "CONDITIONAL",
    "ASSUMED",
    "NUMERIC",
    "SKIPPED",
    "Stopwatch",
    "combine",
]


class Verdict(str, Enum):
    """What a claim's check showed; the values are the messages printed and written to the reports.

    ``HOLDS``: proved symbolically from the code and the declared domain, nothing assumed.
    ``ASSUMED``: proved, but using stated assumptions that are not themselves proved; the claim
    lists them and the pre-run / online checks (``toolkit.controllers.hypotheses``) enforce them on the references.
    ``NUMERIC``: supported by numerical evidence only (a sample or an optimiser found no counterexample).
    ``FAILS``: refuted; the claim carries a residual or a counterexample.
    ``SKIPPED``: the claim does not apply to this subject; the note says why.

    Attributes
    ----------
    HOLDS : str
        ``"holds"``.
    ASSUMED : str
        ``"holds under assumptions"`` (``CONDITIONAL`` is its old name).
    NUMERIC : str
        ``"checked numerically"``.
    FAILS : str
        ``"fails"``.
    SKIPPED : str
        ``"not applicable"``.
    """

    HOLDS = "holds"
    ASSUMED = "holds under assumptions"
    NUMERIC = "checked numerically"
    FAILS = "fails"
    SKIPPED = "not applicable"

    def __str__(self) -> str:
        return self.value

    def __format__(self, spec) -> str:
        return format(self.value, spec)


HOLDS = Verdict.HOLDS
ASSUMED = Verdict.ASSUMED
CONDITIONAL = Verdict.ASSUMED  # the old name, kept for callers
NUMERIC = Verdict.NUMERIC
FAILS = Verdict.FAILS
SKIPPED = Verdict.SKIPPED

_RANK = {HOLDS: 0, ASSUMED: 1, NUMERIC: 2, FAILS: 3}


def combine(*verdicts) -> Verdict:
    """The weakest of several verdicts (fails < checked numerically < holds under assumptions < holds).

    Parameters
    ----------
    *verdicts : Verdict or str
        Verdicts or their values; ``not applicable`` ones are left out.

    Returns
    -------
    Verdict
        The weakest; ``HOLDS`` when none is left.
    """
    vs = [Verdict(v) for v in verdicts if Verdict(v) is not SKIPPED]
    return max(vs, key=_RANK.__getitem__) if vs else HOLDS


@dataclass(frozen=True)
class Claim:
    """One checked statement.

    Attributes
    ----------
    id : str
        Stable identifier, e.g. ``"eq20"`` or ``"paper-32/eq20"``.
    equation : str
        The paper's equation number(s), e.g. ``"(20)"``.
    title : str
        One line of plain text.
    statement : str
        The statement in LaTeX (for Markdown).
    hypotheses : tuple of str
        LaTeX of the hypotheses used.
    verdict : Verdict
        :data:`HOLDS`, :data:`ASSUMED`, :data:`NUMERIC`, :data:`FAILS` or :data:`SKIPPED`.
    formula : sympy object or None
        The derived expression or relation, rendered as MathML and LaTeX.
    residual : sympy object or None
        What should be 0, where the claim fails.
    counterexample : dict or None
        A point where it fails.
    note : str
        The reasoning in words (for limit arguments stated in text).
    subject : str
        The controller the claim is about, or ``""`` for a claim about the model.
    seconds : float
        Time taken (not part of the reports: they must be deterministic).
    """

    id: str
    equation: str
    title: str
    statement: str
    verdict: str
    hypotheses: tuple = ()
    formula: Any = None
    residual: Any = None
    counterexample: dict | None = None
    note: str = ""
    subject: str = ""
    seconds: float = 0.0
    numbers: dict = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "verdict", Verdict(self.verdict))

    @property
    def ok(self) -> bool:
        """True unless the verdict is :data:`FAILS`."""
        return self.verdict != FAILS

    def to_dict(self) -> dict:
        """JSON-ready form (LaTeX strings for the expressions; no timing)."""
        return {
            "id": self.id,
            "equation": self.equation,
            "title": self.title,
            "subject": self.subject,
            "statement": self.statement,
            "hypotheses": list(self.hypotheses),
            "verdict": self.verdict.value,
            "formula": None if self.formula is None else sp.latex(self.formula),
            "residual": None if self.residual is None else sp.latex(self.residual),
            "counterexample": self.counterexample,
            "numbers": self.numbers,
            "note": self.note,
        }


class Stopwatch:
    """Times a claim: ``with Stopwatch() as w: ...; w.seconds``.

    Attributes
    ----------
    seconds : float
        Wall-clock seconds from entering the block to leaving it (0.0 inside the block).
    """

    def __enter__(self):
        self._t0 = time.perf_counter()
        self.seconds = 0.0
        return self

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self._t0
        return False


def not_form15(controller) -> str:
    """Why a claim about (15) does not apply: the members of :class:`~toolkit.controllers.base.Form15` it lacks.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.

    Returns
    -------
    str
        ``"not of the form (15): the law does not provide ..."`` with the missing members.
    """
    from toolkit.controllers.base import Form15, missing_members

    return (
        "not of the form (15): the law does not provide "
        + ", ".join(missing_members(controller, Form15))
        + " (protocol toolkit.controllers.base.Form15)"
    )


def not_applicable(subject: str, cid: str, eq: str, why: str) -> Claim:
    """A claim that does not apply to ``subject``, with the reason in its note.

    Parameters
    ----------
    subject : str
        The name the claim's id starts with.
    cid : str
        The claim's id within the subject (``"eq25"``).
    eq : str
        The paper's equation number(s), e.g. ``"(25)"``.
    why : str
        The reason, kept as the claim's note.

    Returns
    -------
    Claim
        Id ``"<subject>/<cid>"``, verdict ``not applicable``.
    """
    return Claim(
        id=f"{subject}/{cid}",
        equation=eq,
        subject=subject,
        title=f"{eq} (not applicable)",
        statement="",
        verdict=SKIPPED,
        note=why,
    )
