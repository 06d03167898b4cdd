"""The law's signature: which of ``t``, ``v_ref_dot``, ``omega_ref_dot`` it takes, and the call that passes them.

A law of the extended protocol (:class:`toolkit.controllers.base.TrackingLaw`) may take the time ``t`` [s] and
the reference accelerations ``v_ref_dot`` [m/s^2], ``omega_ref_dot`` [rad/s^2] as keyword arguments; they are
detected from the signature (:func:`toolkit.controllers.base.law_arguments`), never by name lookups on the
object. The claims then quantify over them: ``t >= 0`` and every acceleration (symbols of
:mod:`toolkit.controllers.hypotheses`), unless a declared hypothesis bounds them.
"""

from __future__ import annotations

from toolkit.controllers.base import law_arguments
from toolkit.controllers.hypotheses import EXTRA_SYMBOLS

__all__ = ["extra_symbols", "law_call"]


def extra_symbols(controller) -> dict:
    """``{name: sympy.Symbol}`` for the extra arguments the law's ``__call__`` takes (in a fixed order)."""
    names = law_arguments(controller)
    return {n: EXTRA_SYMBOLS[n] for n in EXTRA_SYMBOLS if n in names}


def law_call(controller, *args, ops, **extra):
    """``controller(*args, ops=ops, **extra)`` with only the extra arguments its signature takes."""
    names = law_arguments(controller)
    kw = {k: v for k, v in extra.items() if k in names}
    return controller(*args, ops=ops, **kw)
