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

__all__ = [
    "exact",
    "exact_controller",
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
    """Replace every Float by the rational its shortest repr denotes (0.55 -> 11/20).

    Gains typed as decimals (0.1, 0.5, 11.0) then enter the identities exactly; a decimal is read to 15
    significant digits, so products of decimals computed in floating point keep their intended value.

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
    # 15 significant digits: 0.8 * 0.1 computed in floating point (0.08000000000000002) is the 0.08 meant
    return expr.xreplace({f: sp.Rational(f"{float(f):.15g}") for f in floats}) if floats else expr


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
    """A copy of a dataclass controller with float fields (and gain schedules) as exact rationals.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.

    Returns
    -------
    controller
        A copy (``dataclasses.replace``) with exact fields, or ``controller`` itself when it is not a dataclass
        or refuses them.
    """
    import dataclasses

    if not dataclasses.is_dataclass(controller):
        return controller
    changes = {}
    for f in dataclasses.fields(controller):
        val = getattr(controller, f.name)
        if isinstance(val, float):
            changes[f.name] = sp.Rational(repr(val))
        elif dataclasses.is_dataclass(val) and not isinstance(val, type):
            inner = {
                g.name: sp.Rational(repr(getattr(val, g.name)))
                for g in dataclasses.fields(val)
                if isinstance(getattr(val, g.name), float)
            }
            if inner:
                changes[f.name] = dataclasses.replace(val, **inner)
    try:
        return dataclasses.replace(controller, **changes) if changes else controller
    except Exception:  # a user dataclass that refuses exact numbers: keep it, exact() still helps
        return controller
