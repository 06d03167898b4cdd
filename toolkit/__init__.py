"""cftc: collision-free tracking control of unicycle robots (Kostic et al., CDC 2009).

The public API, re-exported explicitly. Each law is written once against a
math namespace (:mod:`toolkit.model.ops`) and runs with NumPy, SymPy and CasADi.

A script needs only these names: :func:`load_scenario` (a built-in name or a YAML file),
:func:`check` (what ``cftc check`` prints, as a :class:`CheckReport`) and :func:`simulate`
(a :class:`FleetSetup`, from ``scenario.setup()``, run into a :class:`FleetResult`);
:func:`simulate_many` runs many fleets for their summaries. :func:`falsify` searches the uncertain inputs of a
fleet for a violation and :func:`risk` estimates its probability.
"""

from toolkit.startup import sigint_deferred

# A Ctrl-C during the imports below is held and raised after them (toolkit.startup: CPython loses one that lands
# in an import lock's callback).
with sigint_deferred():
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
    from toolkit.falsification import falsify, risk
    from toolkit.fleet import FleetResult, FleetSetup, RunSummary, simulate, simulate_many
    from toolkit.fleet.stages.disturbances import Disturbances
    from toolkit.model.ops import CASADI, NUMPY, SYMPY, Ops
    from toolkit.model.shaping import RATIONAL, TANH, Saturation, check_penalty, check_saturation, penalty
    from toolkit.model.unicycle import error_dynamics, tracking_error, vector_field, wrap_angle, zoh_step
    from toolkit.paths.chain import Arc, Clothoid, Line, Path, Turn, load_path, smooth_junctions
    from toolkit.paths.profiles import Profile, ProfileLimits, knot_grid, plan_profile
    from toolkit.scenarios.schema import Scenario, load_scenario
    from toolkit.verify.check import CheckReport, check

__version__ = "0.1.0"

__all__ = [
    "load_scenario",
    "Scenario",
    "check",
    "CheckReport",
    "simulate",
    "FleetSetup",
    "FleetResult",
    "simulate_many",
    "RunSummary",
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
