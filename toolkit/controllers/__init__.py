"""Tracking controllers, one law per file, all with the call
``controller(x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY) -> (v, omega)``
and the proof data ``lyapunov(...)`` and ``dissipation(...)``."""

from .base import ComplementGain, ConstantGain, DissipationTerm, ScheduledGain
from .jiang1997 import Jiang1997
from .jln2001 import JLN2001
from .kanayama1990 import Kanayama1990
from .kostic2009 import Kostic2009
from .saturated import Clipped, Scaled

__all__ = [
    "Kostic2009",
    "Kanayama1990",
    "Jiang1997",
    "JLN2001",
    "Clipped",
    "Scaled",
    "ConstantGain",
    "ComplementGain",
    "ScheduledGain",
    "DissipationTerm",
]
