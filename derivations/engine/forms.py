"""Canonical forms: how the identities are decided quickly and exactly, and the signs SymPy can prove.

Canonicalisation: every ``sqrt(A)`` becomes a positive symbol named after the expanded ``A``,
and ``sinc(t)`` becomes ``sin(t)/t`` (the point ``t = 0`` is checked apart, by
substitution, where ``sinc(0) = 1``). The difference is then a rational
function of those symbols and ``expand`` reaches 0 when the identity holds.
A naive ``simplify`` of the difference in (20) took 45 s here and did not.
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from toolkit.controllers.hypotheses import FLOAT_LAW, float_law

__all__ = [
    "exact",
    "exact_number",
    "exact_controller",
    "settle",
    "SYM",
    "canonical",
    "normalise_base",
    "ROOT_BASES",
    "is_identically_zero",
    "prove_positive",
    "prove_nonnegative",
    "prove_negative",
]


class _Symbols:
    """The error coordinates and references, with the assumptions the proof uses.

    Attributes
    ----------
    x_e, y_e, theta_e : sympy.Symbol
        The error coordinates (3), real (theta_e in R, not wrapped).
    v_ref, omega_ref : sympy.Symbol
        The reference velocities, real.
    errors : tuple of sympy.Symbol
        ``(x_e, y_e, theta_e)``.
    refs : tuple of sympy.Symbol
        ``(v_ref, omega_ref)``.
    """

    def __init__(self):
        self.x_e, self.y_e = sp.symbols("x_e y_e", real=True)
        self.theta_e = sp.Symbol("theta_e", real=True)
        self.v_ref = sp.Symbol("v_ref", real=True)
        self.omega_ref = sp.Symbol("omega_ref", real=True)
        self.errors = (self.x_e, self.y_e, self.theta_e)
        self.refs = (self.v_ref, self.omega_ref)


SYM = _Symbols()


def _sqrt_symbol(base) -> sp.Symbol:
    key = sp.srepr(sp.expand(base))
    sym = _ROOTS.get(key)
    if sym is None:
        # sqrt(A) > 0 only where SymPy proves A > 0 (the A = 1 + ... of the laws); else only sqrt(A) >= 0, so a root
        # that vanishes somewhere (sqrt(x^4 + y^2) at 0, |z - 1| as sqrt((z - 1)^2)) is never "proved" positive.
        sym = (
            sp.Symbol(f"R_{len(_ROOTS)}", positive=True)
            if sp.expand(base).is_positive
            else sp.Symbol(f"R_{len(_ROOTS)}", nonnegative=True)
        )
        _ROOTS[key] = sym
        ROOT_BASES[sym] = sp.expand(base)
    return sym


def normalise_base(base, states=None):
    """``A = c * A1`` with ``c > 0`` free of the states and ``A1`` monic: the constant term of ``A1`` is 1
    (or, without one, the coefficient of its first monomial in SymPy's canonical order).

    ``sqrt(1/k^2 + x^2)`` and ``sqrt(1 + k^2 x^2) / k`` then share ``A1 = 1 + k^2 x^2``.
    Returns ``(c, A1)``; ``c = 1`` when no positive factor can be proved.
    """
    states = set(SYM.errors) if states is None else set(states)
    A = sp.expand(base)
    const = sp.Add(*[t for t in sp.Add.make_args(A) if not (t.free_symbols & states)])
    if const != 0:
        c = const
    else:
        terms = sorted(sp.Add.make_args(A), key=sp.default_sort_key)
        c = terms[0].as_independent(*states, as_Add=False)[0]
    if c == 1 or c.is_positive is not True:
        return sp.Integer(1), A
    return c, sp.expand(A / c)


_ROOTS: dict[str, sp.Symbol] = {}
#: ``{R: A}`` for every root symbol of :func:`canonical` (``R = sqrt(A)``, ``A`` expanded).
ROOT_BASES: dict = {}


def exact(expr):
    """Replace every Float by the exact binary value it holds (0.5 -> 1/2, 0.1 -> 3602879701896397/2**55).

    A float in a law means the double it is: no claim is then decided on a value the code does not hold (the
    15-digit reading of earlier versions made 0.7615941559557649, the double just below tanh(1), equal to a
    decimal above it). A Float of higher precision keeps all its bits.

    Parameters
    ----------
    expr : sympy expression or number

    Returns
    -------
    sympy expression
        ``expr`` with every Float replaced by a Rational.
    """
    expr = sp.sympify(expr)
    floats = expr.atoms(sp.Float)
    return expr.xreplace({f: exact_number(f) for f in floats}) if floats else expr


def exact_number(f):
    """The exact rational value of a float or SymPy Float (its binary value, every bit)."""
    if isinstance(f, float):
        return sp.Rational(f) if f == f and abs(f) != float("inf") else sp.sympify(f)
    return sp.Rational(f) if f.is_finite else f


def canonical(expr):
    """Canonical form: ``sinc(t) -> sin(t)/t``, each ``sqrt(A)`` -> a positive symbol of ``expand(A)``.

    Valid wherever ``t != 0`` (the caller checks ``t = 0`` apart); the symbol of ``sqrt(A)`` is positive
    where SymPy proves ``A > 0`` (the ``A = 1 + ...`` of the laws) and only nonnegative elsewhere.

    Parameters
    ----------
    expr : sympy expression

    Returns
    -------
    sympy expression
        The canonical form (floats exact, ``sinc`` rewritten, roots as symbols; see :data:`ROOT_BASES`).
    """
    expr = exact(expr).replace(sp.sinc, lambda a: sp.sin(a) / a)

    def is_half_power(e):
        # a number's root (sqrt(3) of a constant rotation) stays exact: SymPy squares it itself
        return e.is_Pow and e.exp.is_Rational and e.exp.q == 2 and not e.base.is_number

    def to_symbol(e):
        c, A1 = normalise_base(e.base)
        return sp.sqrt(c) ** (2 * e.exp) * _sqrt_symbol(A1) ** (2 * e.exp)

    return expr.replace(is_half_power, to_symbol)


def is_identically_zero(expr, at_zero=()) -> tuple[bool, Any]:
    """Decide ``expr == 0`` identically; returns ``(verdict, canonical residual)``.

    Parameters
    ----------
    expr : sympy expression
        The difference that must vanish.
    at_zero : iterable of symbols
        Symbols ``t`` whose value ``t = 0`` is excluded by the ``sinc`` rewrite;
        the expression is also checked with each set to 0 (``sinc(0) = 1``).

    Returns
    -------
    ok : bool
        True when the canonical residual (and each value at ``t = 0``) reduces to 0.
    residual : sympy expression
        The canonical residual (0 when ``ok``; else the generic residual, or the one at ``t = 0``).
    """
    residual = sp.expand(canonical(expr))
    if residual != 0:
        residual = sp.expand(sp.cancel(sp.together(residual)))
    ok = residual == 0
    for t in at_zero:
        r0 = sp.expand(canonical(exact(expr).subs(t, 0)))
        if r0 != 0:
            r0 = sp.expand(sp.cancel(sp.together(r0)))
        ok = ok and r0 == 0
        if r0 != 0 and residual == 0:
            residual = r0
    return bool(ok), residual


def prove_positive(expr) -> bool:
    """True when SymPy's assumptions decide ``expr > 0`` (after rewrites that keep the value).

    Parameters
    ----------
    expr : sympy expression
        The expression whose sign is asked (floats are read as the rationals they denote).

    Returns
    -------
    bool
        True only when decided; False when refuted or undecided.
    """
    return _decide(expr, "is_positive")


def prove_nonnegative(expr) -> bool:
    """True when SymPy's assumptions decide ``expr >= 0``.

    Parameters
    ----------
    expr : sympy expression
        The expression whose sign is asked (floats are read as the rationals they denote).

    Returns
    -------
    bool
        True only when decided; False when refuted or undecided.
    """
    return _decide(expr, "is_nonnegative")


def prove_negative(expr) -> bool:
    """True when SymPy's assumptions decide ``expr < 0``.

    Parameters
    ----------
    expr : sympy expression
        The expression whose sign is asked (floats are read as the rationals they denote).

    Returns
    -------
    bool
        True only when decided; False when refuted or undecided.
    """
    return _decide(expr, "is_negative")


def _decide(expr, attr) -> bool:
    expr = exact(expr)
    for form in (
        lambda e: e,
        canonical,
        sp.simplify,
        lambda e: sp.simplify(e.rewrite(sp.exp)),
        lambda e: sp.factor(sp.simplify(canonical(e))),
    ):
        try:
            val = getattr(form(expr), attr)
        except Exception:  # a rewrite that SymPy cannot do: try the next
            continue
        if val is True:
            return True
        if val is False:
            return False
    return False


def exact_controller(controller):
    """The law with every float meaning its exact binary value, in its fields and in the literals of its code.

    The fields (gains, limits, schedules' margins) are replaced by their exact values, and the SymPy evaluations
    of the law, ``gains``, ``lyapunov`` and ``dissipation`` (and each term's ``phi``) are built unevaluated
    (``sympy.evaluate(False)``), their Floats made exact, and only then evaluated: ``tanh(tanh z)/0.76159...``
    is divided by that double exactly, not multiplied by a rounded reciprocal. NumPy and CasADi calls are the
    law's own, unchanged.

    Attributes set on the instance outside the dataclass fields (hypotheses a user attached to one law) are
    carried over to the copy: ``dataclasses.replace`` alone would drop them. When a copy cannot be made, the
    law is used as it is (its floats are then made exact where they enter the expressions, :func:`exact`).

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.

    Returns
    -------
    controller
        The exact view (an instance of a subclass of the law's class), or ``controller`` itself.
    """
    import copy as _copy
    import dataclasses

    if getattr(controller, "__exact_view__", False):
        return controller
    changes = {}
    if dataclasses.is_dataclass(controller):
        for f in dataclasses.fields(controller):
            val = getattr(controller, f.name)
            if isinstance(val, float):
                changes[f.name] = exact_number(val)
            elif dataclasses.is_dataclass(val) and not isinstance(val, type):
                inner = {
                    g.name: exact_number(getattr(val, g.name))
                    for g in dataclasses.fields(val)
                    if isinstance(getattr(val, g.name), float)
                }
                if inner:
                    try:
                        changes[f.name] = dataclasses.replace(val, **inner)
                    except Exception:  # a schedule that refuses exact numbers: keep it, exact() still helps
                        pass
    try:
        view = dataclasses.replace(controller, **changes) if changes else _copy.copy(controller)
        names = {f.name for f in dataclasses.fields(controller)} if dataclasses.is_dataclass(controller) else set()
        for k, v in getattr(controller, "__dict__", {}).items():
            if k not in names:  # the instance's own attributes (dataclasses.replace drops them)
                object.__setattr__(view, k, v)
        object.__setattr__(view, "__class__", _exact_class(type(controller)))
        # NumPy and CasADi calls run on the law itself (its float fields): the exact fields are for SymPy only
        try:
            object.__setattr__(view, FLOAT_LAW, controller)
        except (AttributeError, TypeError):  # a law with __slots__: its exact fields serve NumPy as well
            pass
        for name in ("saturation_x", "saturation_theta"):
            sat = getattr(view, name, None)
            if sat is not None and dataclasses.is_dataclass(sat) and hasattr(sat, "sigma"):
                object.__setattr__(view, name, dataclasses.replace(sat, sigma=_exact_sigma(sat.sigma)))
    except Exception:  # a law that cannot be copied or retyped: used as it is, exact() still helps
        return controller
    return view


_EXACT_CLASSES: dict = {}


def _exact_class(cls):
    sub = _EXACT_CLASSES.get(cls)
    if sub is None:
        ns = {"__exact_view__": True, "__module__": cls.__module__, "__qualname__": cls.__qualname__}
        for name in ("__call__", "lyapunov", "dissipation", "gains"):
            fn = getattr(cls, name, None)
            if fn is not None:
                ns[name] = _exact_method(fn)
        sub = _EXACT_CLASSES[cls] = type(cls.__name__, (cls,), ns)
    return sub


def _is_sympy_ops(ops) -> bool:
    return getattr(ops, "name", None) == "sympy"


def _exact_method(fn):
    import functools

    @functools.wraps(fn)
    def wrapper(self, *args, **kw):
        ops = kw.get("ops", args[-1] if args and hasattr(args[-1], "where") else None)
        if not _is_sympy_ops(ops):
            return fn(float_law(self), *args, **kw)
        try:
            with sp.evaluate(False):
                out = fn(self, *args, **kw)
            return settle(out)
        except Exception:  # code that needs evaluated arithmetic: evaluated, then made exact
            return settle(fn(self, *args, **kw))

    return wrapper


def _exact_sigma(sigma):
    """A unit shape ``sigma(z, ops)`` whose SymPy value is built unevaluated, made exact, then evaluated."""

    def wrapped(z, ops):
        if not _is_sympy_ops(ops):
            return sigma(z, ops)
        try:
            with sp.evaluate(False):
                out = sigma(z, ops)
            return settle(out)
        except Exception:  # needs evaluated arithmetic
            return settle(sigma(z, ops))

    wrapped.__name__ = getattr(sigma, "__name__", "sigma")
    return wrapped


def _exact_phi(phi):
    def wrapped(z):
        try:
            with sp.evaluate(False):
                out = phi(z)
            return settle(out)
        except Exception:  # needs evaluated arithmetic
            return settle(phi(z))

    return wrapped


def _settle_hypothesis(h):
    """A declared hypothesis (relation, vocabulary string or tuple of them) with exact floats, then evaluated."""
    if isinstance(h, tuple):
        return tuple(_settle_hypothesis(x) for x in h)
    if isinstance(h, sp.Basic):
        return settle(h)
    return h


def settle(out):
    """An unevaluated SymPy result (or a tuple of them, or DissipationTerms) with exact floats, then evaluated."""
    import dataclasses

    if isinstance(out, tuple):
        return tuple(settle(o) for o in out)
    if isinstance(out, list):
        return [settle(o) for o in out]
    if isinstance(out, float):
        return exact_number(out)
    if isinstance(out, sp.Basic):
        # evaluated even when called inside an unevaluated build (a user's sigma settled inside the law's
        # __call__): SymPy's doit under evaluate(False) drops numeric factors (2 t -> 1*t)
        with sp.evaluate(True):
            e = exact(out)
            try:
                return e.doit()
            except Exception:  # doit cannot: the exact form as it is
                return e
    if dataclasses.is_dataclass(out) and hasattr(out, "phi") and hasattr(out, "weight"):
        try:
            return dataclasses.replace(
                out,
                weight=settle(out.weight),
                z=settle(out.z),
                scale=settle(out.scale) if out.scale is not None else None,
                phi=_exact_phi(out.phi),
                hypothesis=_settle_hypothesis(getattr(out, "hypothesis", "")),
            )
        except Exception:  # a term type that refuses: as it is
            return out
    return out
