"""The overall verdict on a law for Theorem 1, from its claims.

- **established**: every hypothesis of Theorem 1 is proved (``holds``), or proved under listed
  assumptions on the references (``holds under assumptions``);
- **refuted**: some claim fails with a counterexample or a residual (a verified violation);
- **not established**: nothing is refuted, but some hypothesis is not proved: a claim is only
  "checked numerically" (evidence, never a proof), or it does not apply and no form-free version
  replaces it;
- **not established on R**: everything is proved, but on a part of R only (a schedule that meets (18) only
  where ``omega_ref >= 0``, say): the user asked about R, so half of it is gone; the part is stated in terms
  of the references (:attr:`LawVerdict.part_of_R`).

The hypotheses of Theorem 1 and the claims that decide them, for every law whatever its form:
the law that runs is the law that is proved (``backends``), the references' hypotheses are a set of
positive measure in R (``hypotheses``), each unit shape is in S (``S/...``, through ``eq20-sign``), (14)
(``eq14`` for any law, ``eq18-14`` for (15)), V positive definite and proper on R^3 (``eq19``), the
identity (20) (``eq20``) and its sign (``eq20-sign``), the zero-set argument (``zero-set`` for any law;
for (15) also ``eq22-24``, ``eq25``, ``eq27``). ``worst-case`` is numerical evidence only: it can refute
(a verified excess) but never establish.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction

from ..engine.claim import ASSUMED, FAILS, HOLDS, NUMERIC, SKIPPED

__all__ = ["LawVerdict", "overall", "ESTABLISHED", "NOT_ESTABLISHED", "NOT_ON_R", "REFUTED", "REQUIRED"]

ESTABLISHED = "established"
NOT_ESTABLISHED = "not established"
NOT_ON_R = "not established on R"
REFUTED = "refuted"

#: claim suffix -> the hypothesis of Theorem 1 it decides (None: evidence only)
REQUIRED = {
    "backends": "the simulated, proved and optimised laws agree",
    "domain": "the law is defined and finite on R x R^3 as NumPy and CasADi evaluate it",
    "hypotheses": "the hypotheses on the references are a set of positive measure in R",
    "eq14": "(14) |v| <= v_max, |omega| <= omega_max",
    "eq18-14": "(18) => (14)",
    "eq19": "(19) V positive definite and proper on R^3",
    "eq20": "(20) dV/dt equals the claimed dissipation",
    "eq20-sign": "(20) each claimed term is <= 0 (the shapes in S)",
    "zero-set": "(22)-(24) the largest invariant set in {dV/dt = 0} is the origin",
    "eq22-24": "(22)-(24) zero sets of (15)",
    "eq25": "(25) the theta_e equation of (15)",
    "eq27": "(27) the x_e equation of (15)",
    "worst-case": None,
}

# Form-specific claims that a form-free claim replaces when they do not apply.
_REPLACED_BY = {"eq18-14": "eq14", "eq22-24": "zero-set", "eq25": "zero-set", "eq27": "zero-set"}


@dataclass(frozen=True)
class LawVerdict:
    """The verdict on one law.

    Attributes
    ----------
    subject : str
    verdict : str
        ``"established"``, ``"not established"``, ``"not established on R"`` or ``"refuted"``.
    failed : tuple of str
        Ids of the failing claims (refuted).
    missing : tuple of str
        ``"<claim id>: <hypothesis> (<why>)"`` for each hypothesis not proved.
    assumptions : tuple of str
        The assumptions on the references an "established" rests on.
    part_of_R : tuple of str
        For "not established on R": the part of R, in the references, on which everything is proved.
    """

    subject: str
    verdict: str
    failed: tuple = ()
    missing: tuple = ()
    assumptions: tuple = ()
    part_of_R: tuple = ()

    @property
    def exit_code(self) -> int:
        return 0 if self.verdict == ESTABLISHED else 1

    def to_dict(self) -> dict:
        return {
            "subject": self.subject,
            "verdict": self.verdict,
            "failed": list(self.failed),
            "missing": list(self.missing),
            "assumptions": list(self.assumptions),
            "part_of_R": list(self.part_of_R),
        }

    def line(self) -> str:
        """One line for the CLI (a constant that is a double is shown as the double's shortest decimal)."""
        return _as_doubles(self._line())

    def _line(self) -> str:
        out = f"{self.subject}: Theorem 1 {self.verdict.upper()}"
        if self.failed:
            out += " (failed: " + ", ".join(self.failed) + ")"
        elif self.missing:
            out += " (not proved: " + "; ".join(self.missing) + ")"
        elif self.part_of_R:
            out += " (proved only on the part of R where " + " and ".join(self.part_of_R) + ")"
        elif self.assumptions:
            from toolkit.report.mathml import tex_to_text  # the assumptions are LaTeX for the reports

            out += " under assumptions on the references: " + "; ".join(tex_to_text(a) for a in self.assumptions)
        return out


_FRACTION = re.compile(r"(?<![\w.])(\d+)/(\d+)(?![\w.])")


def _as_doubles(text: str) -> str:
    """``p/q`` with ``q >= 2^10`` a power of 2 and ``p/q`` a double, as the double's shortest decimal (``repr``).

    The claims keep a float's exact binary value (``v_max = 0.1`` is 3602879701896397/2^55); the human line
    prints it as the double it is (``0.1``), which reads back to the same value. Other fractions stay as they are.
    """

    def one(m):
        p, q = int(m.group(1)), int(m.group(2))
        if q < 1024 or q & (q - 1) or q.bit_length() > 1100:  # 1/2, 3/4 stay fractions
            return m.group(0)
        f = Fraction(p, q)
        try:
            d = float(f)
        except OverflowError:
            return m.group(0)
        return repr(d) if Fraction(d) == f else m.group(0)

    return _FRACTION.sub(one, text)


def overall(claims, subject: str, shape_ids=()) -> LawVerdict:
    """The verdict on ``subject`` from its claims (and the S-membership claims ``shape_ids`` it uses).

    Parameters
    ----------
    claims : iterable of Claim
        Every claim (those of other subjects are ignored).
    subject : str
    shape_ids : iterable of str
        Ids of the S-membership claims the subject's dissipation terms use.

    Returns
    -------
    LawVerdict
        ``established``, ``not established`` (with what is missing) or ``refuted`` (with the failed claims).
    """
    own = {c.id.split("/", 1)[1]: c for c in claims if c.subject == subject and "/" in c.id}
    shapes = [c for c in claims if c.id in set(shape_ids)]
    failed = [c.id for c in shapes if c.verdict == FAILS]
    failed += [c.id for k, c in own.items() if c.verdict == FAILS]
    missing, assumptions, parts = [], [], []
    for c in shapes:
        if c.verdict == NUMERIC:
            missing.append(f"{c.id}: the shape is in S ({c.verdict.value})")
    for key, c in own.items():
        for p in c.numbers.get("part_of_R", []) if c.verdict != FAILS else ():
            if p not in parts:
                parts.append(p)
        what = REQUIRED.get(key, key)
        if what is None or c.verdict == FAILS:
            continue
        if c.verdict == SKIPPED:
            repl = _REPLACED_BY.get(key)
            if key in ("backends", "domain") or (repl and repl in own and own[repl].verdict != SKIPPED):
                continue  # symbolic gains (the numeric instances run the same code), or replaced form-free
            missing.append(f"{c.id}: {what} (not applicable: {c.note[:120]})")
        elif c.verdict == NUMERIC:
            missing.append(f"{c.id}: {what} (checked numerically, not proved)")
        elif c.verdict == ASSUMED:
            for h in c.numbers.get("assumptions", []) or c.hypotheses:
                if h not in assumptions:
                    assumptions.append(str(h))
    for req in ("eq19", "eq20", "eq20-sign"):
        if req not in own:
            missing.append(f"{subject}/{req}: {REQUIRED[req]} (no claim)")
    if not ({"eq14", "eq18-14"} & set(own)):
        missing.append(f"{subject}/eq14: {REQUIRED['eq14']} (no claim)")
    if failed:
        verdict = REFUTED
    elif missing:
        verdict = NOT_ESTABLISHED
    elif parts:
        verdict = NOT_ON_R
    else:
        verdict = ESTABLISHED
    return LawVerdict(subject, verdict, tuple(failed), tuple(missing), tuple(assumptions), tuple(parts))


def holds_or_assumed(verdict) -> bool:
    """True for ``holds`` and ``holds under assumptions``."""
    return verdict in (HOLDS, ASSUMED)
