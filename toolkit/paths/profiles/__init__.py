"""Velocity profiles ``v_des(s)`` that respect the input limits and Theorem 1's headroom.

:func:`plan_profile` picks the exact sweep when only speed caps and
acceleration limits are active and the CasADi path-domain NLP when a coupled
constraint (jerk) or a smoothness term is asked for. A path with turns on the
spot is cut into moving stretches, each profiled from rest to rest (the ends
of the path keep ``v_start``/``v_end``), and turns, each timed by
:func:`~toolkit.paths.profiles.turns.turn_profile`; the pieces are joined in time.
"""

from toolkit.paths.profiles.grid import Grid, grid_on, knot_grid
from toolkit.paths.profiles.limits import CAP_NAMES, PROFILE_DEFAULTS, ProfileDefaults, ProfileLimits
from toolkit.paths.profiles.nlp import PathDomainNLP, solve_nlp
from toolkit.paths.profiles.plan import plan_profile
from toolkit.paths.profiles.result import Profile
from toolkit.paths.profiles.sweep import sweep
from toolkit.paths.profiles.turns import turn_profile

__all__ = [
    "Profile",
    "ProfileLimits",
    "ProfileDefaults",
    "PROFILE_DEFAULTS",
    "Grid",
    "knot_grid",
    "sweep",
    "solve_nlp",
    "PathDomainNLP",
    "plan_profile",
    "CAP_NAMES",
    "turn_profile",
    "grid_on",
]
