"""Symbolic claims of the paper, regenerated from the toolkit's own code.

``run_claims()`` evaluates every claim: those about the model and the shaping
functions once, those about a controller for each subject (by default the
paper's controller (32) and the general (15) with symbolic gains, for both
saturation families). Each claim is a :class:`~derivations.engine.claim.Claim`.

Two rooms: :mod:`derivations.engine` (claims, verdicts, canonical forms, identities, the regions R and D)
and :mod:`derivations.theorem1` (the claims of Theorem 1 and their assembly into a verdict per law).
"""

from .engine.claim import ASSUMED, CONDITIONAL, FAILS, HOLDS, NUMERIC, SKIPPED, Claim, Verdict
from .engine.forms import SYM, exact_controller
from .theorem1.run import controller_claims, run_claims, run_theorem1, shape_claims
from .theorem1.subjects import default_subjects, general_complement_controller, general_controller
from .theorem1.verdict import LawVerdict, overall

__all__ = [
    "Claim",
    "run_claims",
    "default_subjects",
    "general_controller",
    "general_complement_controller",
    "HOLDS",
    "FAILS",
    "CONDITIONAL",
    "ASSUMED",
    "NUMERIC",
    "SKIPPED",
    "Verdict",
    "controller_claims",
    "shape_claims",
    "run_theorem1",
    "overall",
    "LawVerdict",
    "SYM",
    "exact_controller",
]
