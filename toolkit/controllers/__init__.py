"""Tracking controllers, one law per file, and Theorem 1's hypotheses that a law declares.

Every law has the call ``controller(x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY) -> (v, omega)``
and the proof data ``lyapunov(...)`` and ``dissipation(...)`` (the protocols in
:mod:`~toolkit.controllers.base`); :mod:`~toolkit.controllers.hypotheses` turns a law into its
hypotheses on the references, read by the proof, the pre-run check and the online check;
:mod:`~toolkit.fleet.loop.fused` is the fleet loop's bit-identical fast path of (15).
"""

from toolkit.faces import lazy_exports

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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "ComplementGain": "toolkit.controllers.base",
        "ConstantGain": "toolkit.controllers.base",
        "DissipationTerm": "toolkit.controllers.base",
        "ScheduledGain": "toolkit.controllers.base",
        "Jiang1997": "toolkit.controllers.jiang1997",
        "JLN2001": "toolkit.controllers.jln2001",
        "Kanayama1990": "toolkit.controllers.kanayama1990",
        "Kostic2009": "toolkit.controllers.kostic2009",
        "Clipped": "toolkit.controllers.saturated",
        "Scaled": "toolkit.controllers.saturated",
    },
)
