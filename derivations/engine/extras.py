"""The law's extra arguments ``t`` [s], ``v_ref_dot`` [m/s^2], ``omega_ref_dot`` [rad/s^2] inside the claims.

A law that takes them (:func:`toolkit.controllers.base.law_arguments`) is checked for every ``t >= 0`` and
every real acceleration. Its SymPy expressions then hold the symbols of
:data:`toolkit.controllers.hypotheses.EXTRA_SYMBOLS`; this module says how a sign is decided and how a
counterexample is searched with them:

- :func:`extras_in`: the extra symbols an expression holds;
- :func:`bounded_forms`: an over-approximation for sign proofs: each bounded function of the extras
  (``sin``, ``cos``, ``tanh``, ``sinc``, ``erf``, ``atan``) is replaced by a parameter ranging over an
  interval that contains its range (``[-1, 1]``, ``[-pi/2, pi/2]``), written ``lo + (hi - lo) r/(1+r)``,
  ``r >= 0``, plus the endpoint ``hi``; a sign proved on every form holds for every value of the extras
  (the functions are treated as independent: sound, never sharper than the truth);
- :data:`SAMPLES`: a deterministic list of values of the extras for the searches (``t`` from 0 to 300 s with
  the quarter periods, accelerations from 0 to 1e3 of both signs), and :func:`sample_arrays`, the same values
  cycled over an array shape.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from toolkit.controllers.hypotheses import EXTRA_SYMBOLS

__all__ = ["EXTRAS", "extras_in", "bounded_forms", "SAMPLES", "sample_arrays", "sample_tuples"]

#: The extra symbols, in the fixed order of :data:`toolkit.controllers.base.EXTRA_ARGUMENTS`.
EXTRAS = tuple(EXTRA_SYMBOLS.values())

_RANGES = {sp.sin: (-1, 1), sp.cos: (-1, 1), sp.tanh: (-1, 1), sp.sinc: (-1, 1), sp.erf: (-1, 1)}

_T = [0.0, 1e-12, 0.5, 1.0, math.pi / 2, math.pi, 1.5 * math.pi, 2 * math.pi, 3.0, 10.0, 37.5, 100.0, 299.0]
_ACC = [0.0, 0.5, -0.5, 1.0, -1.0, 3.0, -3.0, 10.0, -10.0, 1e3, -1e3, 0.1, -0.1]

#: ``{name: values}``: t >= 0 (quarter periods, far values) and accelerations of both signs, large ones too.
SAMPLES = {"t": _T, "v_ref_dot": _ACC, "omega_ref_dot": _ACC[::-1]}


def extras_in(expr) -> tuple:
    """The extra symbols (``t``, ``v_ref_dot``, ``omega_ref_dot``) that ``expr`` holds, in the fixed order."""
    fs = getattr(sp.sympify(expr), "free_symbols", set())
    return tuple(s for s in EXTRAS if s in fs)


def bounded_forms(expr):
    """Forms of ``expr`` free of every bounded function of the extras (see the module docstring), or None.

    Parameters
    ----------
    expr : sympy expression

    Returns
    -------
    list of sympy expression or None
        Every form (each parameter over ``[lo, hi)`` and at ``hi``); a sign proved on all of them holds for all
        values of the extras. ``[expr]`` when no bounded function of the extras occurs; None when more than
        four do (too many endpoint combinations).
    """
    expr = sp.sympify(expr)
    atoms = [
        a
        for a in expr.atoms(sp.Function)
        if type(a) in _RANGES or isinstance(a, sp.atan)
        if set(extras_in(a)) and not (a.free_symbols - set(EXTRAS))
    ]
    if not atoms:
        return [expr]
    if len(atoms) > 4:
        return None
    forms = [expr]
    for k, a in enumerate(sorted(atoms, key=sp.default_sort_key)):
        lo, hi = (-sp.pi / 2, sp.pi / 2) if isinstance(a, sp.atan) else _RANGES[type(a)]
        r = sp.Symbol(f"r_extra_{k}", nonnegative=True)
        inner = lo + (hi - lo) * r / (1 + r)
        forms = [f.xreplace({a: inner}) for f in forms] + [f.xreplace({a: sp.sympify(hi)}) for f in forms]
    return forms


def sample_tuples(syms) -> list:
    """``[(value, ...)]`` for the extra symbols ``syms``: the defaults (all 0) first, then the values of
    :data:`SAMPLES` side by side, then each name's far values with the others at 0."""
    names = [str(s) for s in syms]
    if not names:
        return [()]
    n = len(_T)
    out = [tuple(0.0 for _ in names)]
    out += [tuple(SAMPLES[m][i] for m in names) for i in range(n)]
    for j, m in enumerate(names):
        for val in SAMPLES[m]:
            out.append(tuple(val if k == j else 0.0 for k in range(len(names))))
    return list(dict.fromkeys(out))


def sample_arrays(names, shape) -> dict:
    """``{name: array}`` of the given shape: the values of :data:`SAMPLES` cycled (deterministic).

    Parameters
    ----------
    names : iterable of str
        Among ``"t"``, ``"v_ref_dot"``, ``"omega_ref_dot"``.
    shape : tuple of int

    Returns
    -------
    dict of str to ndarray
    """
    size = int(np.prod(shape)) if shape else 1
    out = {}
    for j, m in enumerate(names):
        vals = np.asarray(SAMPLES[m], dtype=float)
        idx = (np.arange(size) * (j + 1) + 3 * j) % vals.size
        out[m] = vals[idx].reshape(shape)
    return out


def call_law(ctrl, *args, ops, values=None, method: str = "__call__"):
    """``ctrl.<method>(*args, ops=ops, **values)`` with only the extra arguments its signature takes.

    Parameters
    ----------
    ctrl : controller
    *args
        The positional arguments (states and references, or the references for ``gains``).
    ops : Ops
        The backend.
    values : dict, optional
        ``{name: value}`` of the extras (a name the signature does not take is dropped; one it takes and
        ``values`` lacks is 0, the default, passed explicitly).
    method : str
        ``"__call__"``, ``"gains"`` or ``"dissipation"``.

    Returns
    -------
    The method's result.
    """
    from toolkit.controllers.base import law_arguments

    takes = law_arguments(ctrl, method)
    values = values or {}
    kw = {n: values.get(n, 0.0) for n in ("t", "v_ref_dot", "omega_ref_dot") if n in takes}
    fn = ctrl if method == "__call__" else getattr(ctrl, method)
    return fn(*args, ops=ops, **kw)
