"""The model: the math namespaces, the unicycle, the saturation and penalty functions.

The bottom of the pipeline. :mod:`~toolkit.model.ops` gives the three math namespaces (NumPy, SymPy,
CasADi) that every law is written against; :mod:`~toolkit.model.unicycle` the kinematics (1), the
exact zero-order-hold step, the error transform (3) and the error dynamics (4);
:mod:`~toolkit.model.shaping` the saturation families (10a,b), the penalty (12) and the membership
checks for S (9) and P_gamma (11). Nothing here imports another stage.
"""

from toolkit.model.ops import CASADI, NUMPY, SYMPY, Ops, backend
from toolkit.model.shaping import (
    RATIONAL,
    TANH,
    Condition,
    Membership,
    Saturation,
    check_penalty,
    check_saturation,
    penalty,
    saturation_family,
)
from toolkit.model.unicycle import error_dynamics, tracking_error, vector_field, wrap_angle, zoh_inputs, zoh_step

__all__ = [
    "Ops",
    "NUMPY",
    "SYMPY",
    "CASADI",
    "backend",
    "Saturation",
    "RATIONAL",
    "TANH",
    "saturation_family",
    "penalty",
    "Condition",
    "Membership",
    "check_saturation",
    "check_penalty",
    "vector_field",
    "zoh_step",
    "zoh_inputs",
    "wrap_angle",
    "tracking_error",
    "error_dynamics",
]
