"""cftc: collision-free tracking control of unicycle robots (Kostic et al., CDC 2009).

The public API, re-exported explicitly. Each law is written once against a
math namespace (:mod:`toolkit.model.ops`) and runs with NumPy, SymPy and CasADi.
"""

import toolkit.falsify as falsify  # a callable package: toolkit.falsify(...) is toolkit.falsify.search.falsify(...)
from toolkit.controllers import (
    JLN2001,
    Clipped,
    ComplementGain,
    ConstantGain,
    Jiang1997,
    Kanayama1990,
    Kostic2009,
    Scaled,
)
from toolkit.errors import FileFormatError, InfeasibleError, ParameterError, PathError, ScenarioError, ToolkitError
from toolkit.falsify.risk import risk
from toolkit.fleet.disturbances import Disturbances
from toolkit.model.ops import CASADI, NUMPY, SYMPY, Ops
from toolkit.model.shaping import RATIONAL, TANH, Saturation, check_penalty, check_saturation, penalty
from toolkit.model.unicycle import error_dynamics, tracking_error, vector_field, wrap_angle, zoh_step
from toolkit.paths.chain import Arc, Clothoid, Line, Path, Turn, load_path, smooth_junctions
from toolkit.paths.profiles import Profile, ProfileLimits, knot_grid, plan_profile

__version__ = "0.1.0"

__all__ = [
    "Kostic2009",
    "ConstantGain",
    "ComplementGain",
    "Kanayama1990",
    "Jiang1997",
    "JLN2001",
    "Clipped",
    "Scaled",
    "Disturbances",
    "ToolkitError",
    "ParameterError",
    "PathError",
    "ScenarioError",
    "InfeasibleError",
    "FileFormatError",
    "Ops",
    "NUMPY",
    "SYMPY",
    "CASADI",
    "Path",
    "Line",
    "Arc",
    "Clothoid",
    "Turn",
    "load_path",
    "smooth_junctions",
    "Profile",
    "ProfileLimits",
    "plan_profile",
    "knot_grid",
    "Saturation",
    "TANH",
    "RATIONAL",
    "penalty",
    "check_saturation",
    "check_penalty",
    "vector_field",
    "zoh_step",
    "tracking_error",
    "error_dynamics",
    "wrap_angle",
    "falsify",
    "risk",
]
