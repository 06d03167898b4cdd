"""Velocity profiles ``v_des(s)`` that respect the input limits and Theorem 1's headroom.

:func:`plan_profile` picks the exact sweep when only speed caps and
acceleration limits are active and the CasADi path-domain NLP when a coupled
constraint (jerk) or a smoothness term is asked for.
"""

from __future__ import annotations

from ..errors import ParameterError
from ..paths import Path
from .grid import Grid, knot_grid
from .limits import CAP_NAMES, ProfileLimits
from .nlp import PathDomainNLP, solve_nlp
from .result import Profile
from .sweep import sweep

__all__ = ["Profile", "ProfileLimits", "Grid", "knot_grid", "sweep", "solve_nlp", "PathDomainNLP",
           "plan_profile", "CAP_NAMES"]


def plan_profile(path: Path, limits: ProfileLimits, solver: str = "auto", grid: int = 500,
                 smooth: float = 0.0) -> Profile:
    """The fastest profile along ``path`` within ``limits``.

    Parameters
    ----------
    path : Path
        The path.
    limits : ProfileLimits
        Limits of the profile.
    solver : {"auto", "sweep", "casadi"}
        ``auto`` takes the sweep unless a jerk limit or smoothing needs the NLP.
    grid : int
        Target number of grid points (a point on every knot is added).
    smooth : float
        Weight of the smoothness term (NLP only).

    Returns
    -------
    Profile
    """
    g = knot_grid(path, grid)
    needs_nlp = limits.jerk_max is not None or smooth > 0
    if solver == "auto":
        solver = "casadi" if needs_nlp else "sweep"
    if solver == "sweep":
        if needs_nlp:
            what = "jerk_max" if limits.jerk_max is not None else "smooth"
            raise ParameterError(f"solver: 'sweep' cannot honour {what}; use --solver casadi")
        return sweep(g, limits)
    if solver == "casadi":
        return solve_nlp(g, limits, smooth=smooth)
    raise ParameterError(f"solver: must be 'auto', 'sweep' or 'casadi', got {solver!r}")
