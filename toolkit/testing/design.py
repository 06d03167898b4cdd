"""The result of a design check: :class:`Check` (one claim, hypothesis or hazard with its verdict) and
:class:`DesignReport` (the checks of one design), shared by the assertions and the pytest plugin."""

from __future__ import annotations

import json
from dataclasses import dataclass, field

__all__ = ["Check", "DesignReport", "plural", "raise_if_failed"]


def plural(n: int, word: str, words: str | None = None) -> str:
    """``1 hazard``, ``2 hazards``: a count with its noun in the right number."""
    return f"{n} {word if n == 1 else (words or word + 's')}"


@dataclass(frozen=True)
class Check:
    """One checked claim, hypothesis or hazard.

    Attributes
    ----------
    id : str
        Readable id, ``theorem1::robot-3::eq18b`` or ``theorem1::paper-32::eq20``.
    claim : str
        What is claimed, in words.
    verdict : str
        ``holds``, ``holds under assumptions``, ``checked numerically``, ``not applicable`` or ``fails``.
    message : str
        Why it fails, or why it does not apply (empty when it holds); never a repeat of ``claim``.
    counterexample : dict or None
        Where it fails: a point of the error space, or a robot, a time and a value.
    """

    id: str
    claim: str
    verdict: str
    message: str = ""
    counterexample: dict | None = None

    @property
    def ok(self) -> bool:
        """False only for a refuted check (``fails``)."""
        return self.verdict != "fails"

    @property
    def applies(self) -> bool:
        """False for a check that does not apply to the design (``not applicable``): never counted as a pass."""
        return self.verdict != "not applicable"

    def failure_text(self, with_id: bool = True) -> str:
        """The message an assertion shows: the claim, why it fails, the counterexample (each once)."""
        text = f"{self.id}: {self.claim}: FAILS" if with_id else f"{self.claim}: FAILS"
        if self.message and self.message != self.claim:
            text += f": {self.message}"
        if self.counterexample:
            text += f"; counterexample: {json.dumps(self.counterexample, sort_keys=True, default=str)[:400]}"
        return text


@dataclass(frozen=True)
class DesignReport:
    """The checks of one design (a controller, a scenario, a profile) and the object checked.

    Attributes
    ----------
    subject, kind : str
        The design's name and ``"controller"``, ``"scenario"`` or ``"profile"``.
    checks : tuple of Check
        Every check, in order; ``ok`` when none fails.
    result : object
        What was computed: the scenario's ``AssumptionReport``, the planned ``Profile``, or None.
    """

    subject: str
    kind: str
    checks: tuple
    result: object = field(default=None, repr=False, compare=False)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)

    @property
    def failures(self) -> list:
        return [c for c in self.checks if not c.ok]

    @property
    def skipped(self) -> list:
        """The checks that do not apply to this design (neither passed nor failed)."""
        return [c for c in self.checks if not c.applies]

    def _tally(self) -> str:
        bad, na = len(self.failures), len(self.skipped)
        if not bad and not na:
            return "all hold"
        parts = [f"{bad} FAIL"] if bad else ["all that apply hold"]
        if na:
            parts.append(f"{na} not applicable")
        return ", ".join(parts)

    def __repr__(self) -> str:
        return f"DesignReport({self.kind} {self.subject!r}: {plural(len(self.checks), 'check')}, {self._tally()})"

    def _repr_markdown_(self) -> str:
        rows = [
            f"**{self.kind} `{self.subject}`**: {plural(len(self.checks), 'check')}, {self._tally()}",
            "",
            "| check | verdict | detail |",
            "|---|---|---|",
        ]
        for c in self.checks:
            rows.append(f"| `{c.id}` | {c.verdict} | {c.message.replace('|', '/') or c.claim} |")
        return "\n".join(rows)

    def _repr_html_(self) -> str:
        import html

        body = "".join(
            f"<tr><td><code>{html.escape(c.id)}</code></td><td>{html.escape(c.verdict)}</td>"
            f"<td>{html.escape(c.message or c.claim)}</td></tr>"
            for c in self.checks
        )
        return (
            f"<p><b>{html.escape(self.kind)} <code>{html.escape(self.subject)}</code></b>: "
            f"{plural(len(self.checks), 'check')}, {html.escape(self._tally())}</p>"
            f"<table><tr><th>check</th><th>verdict</th><th>detail</th></tr>{body}</table>"
        )


def raise_if_failed(report: DesignReport) -> DesignReport:
    if not report.ok:
        lines = [c.failure_text() for c in report.failures]
        raise AssertionError(
            f"{report.kind} {report.subject!r}: {len(lines)} of {plural(len(report.checks), 'check')} "
            f"{'fails' if len(lines) == 1 else 'fail'}\n" + "\n".join(lines)
        )
    return report
