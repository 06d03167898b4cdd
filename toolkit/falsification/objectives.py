"""Robustness values of a run: positive when the property holds, negative when it is violated.

Three properties, each a pure function of a run's :class:`Outcome`:

- "no collision": ``min over t, i < j of |p_i(t) - p_j(t)| - D`` *between* samples (the loop minimises the
  distance along both exact arcs of every pair that can meet within a sample; the outcome carries that value,
  it is not recomputed here). A collided run has a value <= 0.
- "stays in its tube": ``min over i, k of rho_i - |p_i(t_k) - p_ref,i(t_k)|`` at the samples, with rho_i the
  tracking tube (19) of the run's own initial pose (the tube ``cftc check`` would use for it): Theorem 1 keeps
  the error inside it in continuous time, so a violation is an effect of sampling, delays or faults.
- "finishes by t": ``t - max_i finish_time_i`` [s]; a robot that has not finished gives ``-inf``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from toolkit.errors import ParameterError, fmt

__all__ = ["Objective", "Property", "Outcome", "robustness"]


class Property(str, Enum):
    """The property whose violation is searched for; the value is its name in messages."""

    NO_COLLISION = "no collision"
    TUBE = "stays in its tube"
    FINISH = "finishes by t"


_ALIASES = {"collision": Property.NO_COLLISION, "tube": Property.TUBE, "finish": Property.FINISH}


@dataclass(frozen=True)
class Objective:
    """A property and its parameter.

    Attributes
    ----------
    prop : Property
    deadline : float or None
        ``t`` of "finishes by t" [s] (required for it, at most the scenario's duration).
    """

    prop: Property = Property.NO_COLLISION
    deadline: float | None = None

    def __post_init__(self):
        if self.prop is Property.FINISH:
            if self.deadline is None or not (math.isfinite(self.deadline) and self.deadline > 0):
                raise ParameterError(f"deadline: 'finish' needs a deadline > 0 [s], got {fmt(self.deadline)}")

    @classmethod
    def parse(cls, name: str, deadline: float | None = None) -> Objective:
        """``collision``, ``tube`` or ``finish`` (with ``deadline``); errors name the value."""
        prop = _ALIASES.get(str(name))
        if prop is None:
            raise ParameterError(f"objective: must be one of {', '.join(_ALIASES)}, got {fmt(name)}")
        return cls(prop, deadline)

    @property
    def key(self) -> str:
        return next(k for k, v in _ALIASES.items() if v is self.prop)

    def describe(self) -> str:
        return f"finishes by {self.deadline:g} s" if self.prop is Property.FINISH else self.prop.value


@dataclass(frozen=True)
class Outcome:
    """What a robustness value needs from one run.

    Attributes
    ----------
    min_distance : float
        Smallest distance to collision between samples, ``|p_i - p_j| - D`` [m] (<= 0 once collided).
    collisions : int
    err : ndarray, shape (K, n)
        True position error at the samples [m].
    finish_time : ndarray, shape (n,)
        [s], NaN for a robot that has not finished.
    """

    min_distance: float
    collisions: int
    err: np.ndarray
    finish_time: np.ndarray


def robustness(objective: Objective, outcome: Outcome, rho=None) -> float:
    """The robustness of ``objective`` on one run (see the module docstring).

    Parameters
    ----------
    objective : Objective
    outcome : Outcome
    rho : ndarray, shape (n,), optional
        Tube radii [m] ("stays in its tube" only).

    Returns
    -------
    float
        [m] for the collision and tube properties, [s] for "finishes by t"; < 0 exactly when violated
        (a collision counts as a violation even if the rounded distance is 0).
    """
    p = objective.prop
    if p is Property.NO_COLLISION:
        r = float(outcome.min_distance)
        return min(r, -1e-12) if outcome.collisions > 0 else r
    if p is Property.TUBE:
        err = np.asarray(outcome.err, dtype=float)
        if err.size == 0:
            return math.inf
        return float(np.min(np.asarray(rho, dtype=float)[None, :] - err))
    fin = np.asarray(outcome.finish_time, dtype=float)
    if np.any(np.isnan(fin)):
        return -math.inf
    return float(objective.deadline - np.max(fin))
