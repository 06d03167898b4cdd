"""Velocity profiles ``v_des(s)`` that respect the input limits and Theorem 1's headroom.

:func:`plan_profile` picks the exact sweep when only speed caps and
acceleration limits are active and the CasADi path-domain NLP when a coupled
constraint (jerk) or a smoothness term is asked for. A path with turns on the
spot is cut into moving stretches, each profiled from rest to rest (the ends
of the path keep ``v_start``/``v_end``), and turns, each timed by
:func:`~toolkit.paths.profiles.turns.turn_profile`; the pieces are joined in time.
"""

from toolkit.faces import lazy_exports
from toolkit.paths.profiles.sweep import sweep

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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "Grid": "toolkit.paths.profiles.grid",
        "grid_on": "toolkit.paths.profiles.grid",
        "knot_grid": "toolkit.paths.profiles.grid",
        "CAP_NAMES": "toolkit.paths.profiles.limits",
        "PROFILE_DEFAULTS": "toolkit.paths.profiles.limits",
        "ProfileDefaults": "toolkit.paths.profiles.limits",
        "ProfileLimits": "toolkit.paths.profiles.limits",
        "PathDomainNLP": "toolkit.paths.profiles.nlp",
        "solve_nlp": "toolkit.paths.profiles.nlp",
        "plan_profile": "toolkit.paths.profiles.plan",
        "Profile": "toolkit.paths.profiles.result",
        "turn_profile": "toolkit.paths.profiles.turns",
    },
)
