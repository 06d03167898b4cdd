"""The engine of the derivations: claims and verdicts, canonical forms, identities, and the regions R and D.

Nothing here is about Theorem 1's particular equations; :mod:`derivations.theorem1` builds its claims on it.

- :mod:`~derivations.engine.claim`: :class:`Claim`, :class:`Verdict` and the statuses, :func:`combine`;
- :mod:`~derivations.engine.forms`: exact numbers, the canonical form of roots and ``sinc``, the sign proofs;
- :mod:`~derivations.engine.identities`: ``expr == 0`` decided exactly, or refuted at a point with 50 digits;
- :mod:`~derivations.engine.regions`: the admissible references R and a sub-domain D, the signs on them and
  the verified search for a counterexample to (14).
"""

from .claim import (
    ASSUMED,
    CONDITIONAL,
    FAILS,
    HOLDS,
    NUMERIC,
    SKIPPED,
    Claim,
    Stopwatch,
    Verdict,
    combine,
    not_applicable,
    not_form15,
)
from .forms import (
    SYM,
    canonical,
    exact,
    exact_controller,
    is_identically_zero,
    prove_negative,
    prove_nonnegative,
    prove_positive,
)
from .identities import decide_zero, evaluate
from .regions import Region, fast_sign, positive_on_D, search_excess

__all__ = [
    "Claim",
    "Verdict",
    "HOLDS",
    "ASSUMED",
    "CONDITIONAL",
    "NUMERIC",
    "FAILS",
    "SKIPPED",
    "combine",
    "Stopwatch",
    "not_applicable",
    "not_form15",
    "SYM",
    "exact",
    "exact_controller",
    "canonical",
    "is_identically_zero",
    "prove_positive",
    "prove_nonnegative",
    "prove_negative",
    "decide_zero",
    "evaluate",
    "Region",
    "fast_sign",
    "positive_on_D",
    "search_excess",
]
