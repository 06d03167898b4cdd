"""Tracking controllers, one law per file, all with the call
``controller(x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY) -> (v, omega)``."""

from .base import ComplementGain, ConstantGain, DissipationTerm, ScheduledGain
from .kostic2009 import Kostic2009

__all__ = ["Kostic2009", "ConstantGain", "ComplementGain", "ScheduledGain", "DissipationTerm"]
