"""Three math namespaces with one vocabulary: NumPy, SymPy and CasADi.

Every law of the paper (the controller (15), the saturations (10a,b), the
penalty (12), the error dynamics (4)) is written once against an :class:`Ops`
namespace. The simulator calls it with :data:`NUMPY`, the derivations with
:data:`SYMPY`, the profile and worst-case solvers with :data:`CASADI`. So the
proof in ``derivations/`` is a proof about the function the simulator runs.

``sinc(x) = sin(x)/x`` is the trap: each backend has its own exact form at
``x = 0`` (NumPy ``np.sinc(x/pi)``; SymPy's ``sinc``, which is ``sin(x)/x``
with the removable singularity filled; CasADi a guarded Taylor branch whose
unused branch never divides by zero).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Ops", "NUMPY", "SYMPY", "CASADI", "backend"]


@dataclass(frozen=True)
class Ops:
    """A math namespace.

    Attributes
    ----------
    name : str
        ``"numpy"``, ``"sympy"`` or ``"casadi"``.
    sin, cos, tanh, sqrt, abs, atan2, exp, sinc : callable
        Elementwise functions; ``sinc(x) = sin(x)/x`` with ``sinc(0) = 1``.
    where : callable
        ``where(cond, a, b)``: ``a`` where ``cond`` holds, else ``b``.
    pi : object
        The constant pi in the backend's own type (exact in SymPy).
    """

    name: str
    sin: Callable[[Any], Any]
    cos: Callable[[Any], Any]
    tanh: Callable[[Any], Any]
    sqrt: Callable[[Any], Any]
    abs: Callable[[Any], Any]
    atan2: Callable[[Any, Any], Any]
    exp: Callable[[Any], Any]
    sinc: Callable[[Any], Any]
    where: Callable[[Any, Any, Any], Any]
    pi: Any

    def __repr__(self) -> str:
        return f"Ops({self.name!r})"


def _np_sinc(x):
    # sin(x)/x where x != 0 and exactly 1 at 0 (for |x| < 1e-8, sin(x)/x rounds to 1 anyway).
    # np.ones(shape) rather than ones_like and no asarray for an array already float64: the same values,
    # fewer Python-level calls (this runs three times per loop step).
    if type(x) is not np.ndarray or x.dtype != np.float64:
        x = np.asarray(x, dtype=float)
    ones = _ONES.get(x.shape)
    if ones is None:
        if len(_ONES) > 256:  # many shapes (collision candidates vary): keep the table small
            _ONES.clear()
        ones = _ONES[x.shape] = np.ones(x.shape)
        ones.flags.writeable = False
    return np.divide(np.sin(x), x, out=ones.copy(), where=x != 0)


_ONES: dict = {}  # np.ones(shape) templates: a copy is a C call, np.ones two Python-level ones


NUMPY = Ops(
    name="numpy",
    sin=np.sin,
    cos=np.cos,
    tanh=np.tanh,
    sqrt=np.sqrt,
    abs=np.abs,
    atan2=np.arctan2,
    exp=np.exp,
    sinc=_np_sinc,
    where=np.where,
    pi=np.pi,
)


def _make_sympy() -> Ops:
    import sympy as sp

    def where(cond, a, b):
        return sp.Piecewise((a, cond), (b, True))

    return Ops(
        name="sympy",
        sin=sp.sin,
        cos=sp.cos,
        tanh=sp.tanh,
        sqrt=sp.sqrt,
        abs=sp.Abs,
        atan2=sp.atan2,
        exp=sp.exp,
        sinc=sp.sinc,
        where=where,
        pi=sp.pi,
    )


# Below this |x| the CasADi sinc uses its Taylor polynomial; the truncation
# error there is below x**8/9! < 3e-22, far under float64 resolution.
_CASADI_SINC_SWITCH = 1e-2


def _make_casadi() -> Ops:
    import casadi as ca

    def sinc(x):
        small = ca.fabs(x) < _CASADI_SINC_SWITCH
        # The guarded argument keeps the unused branch finite, so neither the
        # value nor any derivative of it can produce 0/0.
        xs = ca.if_else(small, 1.0, x)
        x2 = x * x
        taylor = 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0))
        return ca.if_else(small, taylor, ca.sin(xs) / xs)

    return Ops(
        name="casadi",
        sin=ca.sin,
        cos=ca.cos,
        tanh=ca.tanh,
        sqrt=ca.sqrt,
        abs=ca.fabs,
        atan2=ca.atan2,
        exp=ca.exp,
        sinc=sinc,
        where=ca.if_else,
        pi=np.pi,
    )


class _Lazy:
    """Build a backend on first attribute access (SymPy and CasADi import slowly)."""

    def __init__(self, factory):
        self._factory = factory
        self._ops = None

    def _get(self) -> Ops:
        if self._ops is None:
            self._ops = self._factory()
        return self._ops

    def __getattr__(self, item):
        return getattr(self._get(), item)

    def __repr__(self) -> str:
        return repr(self._get())


SYMPY: Ops = _Lazy(_make_sympy)  # type: ignore[assignment]
CASADI: Ops = _Lazy(_make_casadi)  # type: ignore[assignment]


def backend(name: str) -> Ops:
    """Return the namespace called ``name`` (``numpy``, ``sympy`` or ``casadi``).

    Parameters
    ----------
    name : str
        ``"numpy"``, ``"sympy"`` or ``"casadi"``.

    Returns
    -------
    Ops
        The math namespace; SymPy and CasADi are imported on first use.

    Raises
    ------
    ParameterError
        When ``name`` is none of the three.
    """
    table = {"numpy": NUMPY, "sympy": SYMPY, "casadi": CASADI}
    try:
        return table[name]
    except KeyError:
        from toolkit.errors import ParameterError, fmt

        raise ParameterError(f"backend: must be one of numpy, sympy, casadi, got {fmt(name)}") from None
