"""Theorem 1 of the paper, claim by claim, checked against the toolkit's own code.

- the model: :mod:`~derivations.theorem1.kinematics` (the error dynamics (4), property (5));
- the shaping functions: :mod:`~derivations.theorem1.functions` (membership in S per expression, P_gamma);
- the closed loop: :mod:`~derivations.theorem1.closed_loop` (the rates under a law, identities about them);
- the proof: :mod:`~derivations.theorem1.candidate` (19), :mod:`~derivations.theorem1.dissipation` (20), (25),
  :mod:`~derivations.theorem1.convergence` (27), (22)-(24), :mod:`~derivations.theorem1.bounds` (18) => (14);
- laws of any form: :mod:`~derivations.theorem1.formfree` ((14), the zero set, the hypotheses as a set);
- evidence: :mod:`~derivations.theorem1.worstcase` (the worst case of (14) searched),
  :mod:`~derivations.theorem1.backends` (NumPy, SymPy and CasADi agree);
- the assembly: :mod:`~derivations.theorem1.subjects` (the built-in laws), :mod:`~derivations.theorem1.run`
  (every claim in order) and :mod:`~derivations.theorem1.verdict` (the verdict per law).
"""

from .backends import claim_backends
from .bounds import abs_bound, claim_input_bounds, unit_shapes
from .candidate import claim_lyapunov_candidate
from .closed_loop import closed_loop_rates
from .convergence import claim_limit_facts, claim_x_equation
from .dissipation import claim_dissipation, claim_dissipation_sign, claim_theta_equation
from .formfree import claim_hypothesis_set, claim_input_bounds_free, claim_zero_set
from .functions import claim_penalty_in_P, claim_saturation_in_S, claim_sinc_integral, claim_sinc_limit, membership
from .kinematics import claim_error_dynamics, claim_skew_property
from .run import controller_claims, run_claims, run_theorem1, shape_claims
from .subjects import default_subjects, general_complement_controller, general_controller
from .verdict import LawVerdict, overall
from .worstcase import claim_worst_case

__all__ = [
    "run_theorem1",
    "run_claims",
    "controller_claims",
    "shape_claims",
    "default_subjects",
    "general_controller",
    "general_complement_controller",
    "overall",
    "LawVerdict",
    "claim_error_dynamics",
    "claim_skew_property",
    "claim_sinc_integral",
    "claim_sinc_limit",
    "claim_penalty_in_P",
    "claim_saturation_in_S",
    "membership",
    "closed_loop_rates",
    "claim_lyapunov_candidate",
    "claim_dissipation",
    "claim_dissipation_sign",
    "claim_theta_equation",
    "claim_x_equation",
    "claim_limit_facts",
    "claim_input_bounds",
    "abs_bound",
    "unit_shapes",
    "claim_hypothesis_set",
    "claim_input_bounds_free",
    "claim_zero_set",
    "claim_worst_case",
    "claim_backends",
]
