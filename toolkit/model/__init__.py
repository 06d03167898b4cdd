"""The model: the math namespaces, the unicycle, the saturation and penalty functions.

The bottom of the pipeline. :mod:`~toolkit.model.ops` gives the three math namespaces (NumPy, SymPy,
CasADi) that every law is written against; :mod:`~toolkit.model.unicycle` the kinematics (1), the
exact zero-order-hold step, the error transform (3) and the error dynamics (4);
:mod:`~toolkit.model.shaping` the saturation families (10a,b), the penalty (12) and the membership
checks for S (9) and P_gamma (11). Nothing here imports another stage.
"""

from toolkit.faces import lazy_exports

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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CASADI": "toolkit.model.ops",
        "NUMPY": "toolkit.model.ops",
        "SYMPY": "toolkit.model.ops",
        "Ops": "toolkit.model.ops",
        "backend": "toolkit.model.ops",
        "RATIONAL": "toolkit.model.shaping",
        "TANH": "toolkit.model.shaping",
        "Condition": "toolkit.model.shaping",
        "Membership": "toolkit.model.shaping",
        "Saturation": "toolkit.model.shaping",
        "check_penalty": "toolkit.model.shaping",
        "check_saturation": "toolkit.model.shaping",
        "penalty": "toolkit.model.shaping",
        "saturation_family": "toolkit.model.shaping",
        "error_dynamics": "toolkit.model.unicycle",
        "tracking_error": "toolkit.model.unicycle",
        "vector_field": "toolkit.model.unicycle",
        "wrap_angle": "toolkit.model.unicycle",
        "zoh_inputs": "toolkit.model.unicycle",
        "zoh_step": "toolkit.model.unicycle",
    },
)
