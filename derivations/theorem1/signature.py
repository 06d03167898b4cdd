"""The law's signature: which of ``t``, ``v_ref_dot``, ``omega_ref_dot`` it takes, and the claims quantify over them.

A law of the extended protocol (:class:`toolkit.controllers.base.TrackingLaw`) may take the time ``t`` [s] and
the reference accelerations ``v_ref_dot`` [m/s^2], ``omega_ref_dot`` [rad/s^2] as keyword arguments; they are
detected from the signature (:func:`toolkit.controllers.base.law_arguments`), never by name lookups on the
object. The claims then quantify over them: ``t >= 0`` and every acceleration (symbols of
:mod:`toolkit.controllers.hypotheses`).

:func:`quantified` is the one place where that happens for every claim: the law enters the claims as a view
whose ``__call__``, ``gains`` and ``dissipation`` fill each extra argument the caller did not pass (an
explicit value is kept):

- SymPy: the symbol (``t`` nonnegative, the accelerations real), so every symbolic claim sees them free and
  a claim that cannot decide with them is not proved;
- NumPy on arrays: deterministic samples of the same shape (:func:`derivations.engine.extras.sample_arrays`:
  t from 0 to 300 s, accelerations up to 1e3 of both signs);
- NumPy on scalars and CasADi: the defaults (0), and the call is logged as *fixed*: a claim that holds after
  such a call did not quantify over the extras, and :func:`derivations.theorem1.run.controller_claims` makes
  it "checked numerically" (never established on it).

Only the outermost call is filled: a law whose ``__call__`` calls its own ``gains`` passes what it passes.
"""

from __future__ import annotations

import contextvars
import functools

import numpy as np

from toolkit.controllers.base import EXTRA_ARGUMENTS, law_arguments
from toolkit.controllers.hypotheses import EXTRA_SYMBOLS

from ..engine.extras import sample_arrays

__all__ = ["extra_symbols", "law_call", "takes_extras", "quantified", "fixed_calls", "reset_log"]

_METHODS = ("__call__", "gains", "dissipation")
_DEPTH = contextvars.ContextVar("cftc_extras_depth", default=0)


def extra_symbols(controller) -> dict:
    """``{name: sympy.Symbol}`` for the extra arguments the law's ``__call__`` takes (in a fixed order)."""
    names = law_arguments(controller)
    return {n: EXTRA_SYMBOLS[n] for n in EXTRA_SYMBOLS if n in names}


def law_call(controller, *args, ops, **extra):
    """``controller(*args, ops=ops, **extra)`` with only the extra arguments its signature takes."""
    names = law_arguments(controller)
    kw = {k: v for k, v in extra.items() if k in names}
    return controller(*args, ops=ops, **kw)


def takes_extras(controller) -> frozenset:
    """The extra arguments the law's ``__call__``, ``gains`` or ``dissipation`` takes."""
    out = frozenset()
    for m in _METHODS:
        out |= law_arguments(controller, m)
    return out


def _ops_of(args, kw):
    ops = kw.get("ops")
    if ops is None and args and hasattr(args[-1], "where"):
        ops = args[-1]
    return getattr(ops, "name", "numpy")


def _fill(name, missing, args):
    """``({name: value}, kind)``: the values of the missing extras for this backend (see the module docstring)."""
    if name == "sympy":
        return {n: EXTRA_SYMBOLS[n] for n in missing}, "symbolic"
    if name == "numpy":
        arrays = [a for a in args if isinstance(a, np.ndarray) and a.dtype != object]
        shape = np.broadcast_shapes(*(a.shape for a in arrays)) if arrays else ()
        if shape:
            return sample_arrays(missing, shape), "sampled"
    return {n: 0.0 for n in missing}, "fixed"


def _quantified_method(fn, method):
    @functools.wraps(fn)
    def wrapper(self, *args, **kw):
        if _DEPTH.get() > 0:
            return fn(self, *args, **kw)
        takes = law_arguments(self, method)
        missing = [n for n in EXTRA_ARGUMENTS if n in takes and n not in kw]
        if missing:
            values, kind = _fill(_ops_of(args, kw), missing, args)
            kw.update(values)
            log = self.__dict__.get("_cftc_extras_log")
            if log is not None:
                log.append((method, kind))
        token = _DEPTH.set(_DEPTH.get() + 1)
        try:
            return fn(self, *args, **kw)
        finally:
            _DEPTH.reset(token)

    return wrapper


_CLASSES: dict = {}


def _quantified_class(cls):
    sub = _CLASSES.get(cls)
    if sub is None:
        ns = {"__cftc_quantified__": True, "__module__": cls.__module__, "__qualname__": cls.__qualname__}
        for m in _METHODS:
            fn = getattr(cls, m, None)
            if fn is not None:
                ns[m] = _quantified_method(fn, m)
        sub = _CLASSES[cls] = type(cls.__name__, (cls,), ns)
    return sub


def quantified(controller):
    """The law as the claims see it: every call without an extra argument it takes gets one filled in.

    Parameters
    ----------
    controller : controller
        The law (any object with the controller protocol).

    Returns
    -------
    controller
        ``controller`` itself when it takes no extra argument; else a copy whose class wraps ``__call__``,
        ``gains`` and ``dissipation`` (see the module docstring), with a log of the calls filled with fixed
        values (:func:`fixed_calls`). Raises ``TypeError`` when the law cannot be copied (the caller then
        cannot quantify: the guard of :func:`derivations.theorem1.run.controller_claims` applies).
    """
    import copy as _copy

    if not takes_extras(controller) or getattr(type(controller), "__cftc_quantified__", False):
        return controller
    view = _copy.copy(controller)
    object.__setattr__(view, "__class__", _quantified_class(type(controller)))
    object.__setattr__(view, "_cftc_extras_log", [])
    return view


def fixed_calls(controller) -> list:
    """The ``(method, "fixed")`` calls logged since :func:`reset_log` (the extras held at their defaults)."""
    log = getattr(controller, "__dict__", {}).get("_cftc_extras_log")
    return [e for e in (log or []) if e[1] == "fixed"]


def reset_log(controller) -> None:
    """Empty the log of :func:`quantified`'s view (no-op for a law that takes no extra argument)."""
    log = getattr(controller, "__dict__", {}).get("_cftc_extras_log")
    if log is not None:
        log.clear()
