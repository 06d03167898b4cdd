"""Tracking controllers, one law per file, and Theorem 1's hypotheses that a law declares.

Every law has the call ``controller(x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY) -> (v, omega)``
and the proof data ``lyapunov(...)`` and ``dissipation(...)`` (the protocols in
:mod:`~toolkit.controllers.base`); :mod:`~toolkit.controllers.hypotheses` turns a law into its
hypotheses on the references, read by the proof, the pre-run check and the online check;
:mod:`~toolkit.fleet.loop.fused` is the fleet loop's bit-identical fast path of (15).
"""

from toolkit.controllers.base import ComplementGain, ConstantGain, DissipationTerm, ScheduledGain
from toolkit.controllers.jiang1997 import Jiang1997
from toolkit.controllers.jln2001 import JLN2001
from toolkit.controllers.kanayama1990 import Kanayama1990
from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.controllers.saturated import Clipped, Scaled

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
