"""Sign, bound and continuity proofs for unit shapes sigma(z): the pieces :mod:`.functions` decides S with.

Continuity on R (structural), positivity of a rational function on ``p > 0`` (Sturm), and the composition
rule: ``g(tanh z)`` is in S when ``g`` is increasing on ``[-1, 1]`` with ``g(0) = 0``, ``g(1) <= 1`` and
``g(-1) >= -1``, the end values decided at 50 digits (a double's last bit is seen), so that sin∘tanh,
tanh∘tanh scaled and asin∘tanh are proved members.
"""

from __future__ import annotations

import sympy as sp

from ..engine.forms import prove_positive

__all__ = ["continuous_on_R"]

_Z = sp.Symbol("z", real=True)

_CONTINUOUS = (sp.tanh, sp.atan, sp.erf, sp.exp, sp.sin, sp.cos, sp.Abs, sp.sinc, sp.asinh, sp.erfc)


def continuous_on_R(expr, z) -> bool:
    """Structural proof that ``expr`` is continuous on the real line.

    Sums, products and compositions of functions continuous on R are continuous; a power with a
    negative or fractional exponent is continuous where its base is proved positive for every real z.
    """
    expr = sp.sympify(expr)
    if not expr.has(z):
        return bool(expr.is_finite is not False)
    if expr == z:
        return True
    if expr.is_Add or expr.is_Mul:
        return all(continuous_on_R(a, z) for a in expr.args)
    if expr.is_Pow:
        b, e = expr.args
        if e.has(z):
            return False
        if e.is_Integer and e >= 0:
            return continuous_on_R(b, z)
        u = sp.Symbol("u_", real=True)
        return continuous_on_R(b, z) and prove_positive(b.subs(z, u))
    if isinstance(expr, _CONTINUOUS):
        return all(continuous_on_R(a, z) for a in expr.args)
    return False


def _positive_rational(expr, p) -> bool:
    """``expr(p) > 0`` for every ``p > 0``: SymPy's assumptions, else a rational function whose numerator and
    denominator have no root in (0, oo) (Sturm: ``count_roots``) and are positive at p = 1."""
    if expr.is_positive:
        return True
    try:
        num, den = sp.fraction(sp.together(sp.expand(expr)))
        for q in (num, den):
            poly = sp.Poly(sp.expand(q), p)
            if poly.free_symbols - {p}:
                return False
            if poly.count_roots(0, None) - (1 if poly.eval(0) == 0 else 0) != 0 or not poly.eval(1) > 0:
                return False
        return True
    except Exception:  # not a rational function of p: undecided
        return False


def _number_sign(c):
    """The sign of a real constant, decided at 50 digits (a gap of 1e-16, a double's last bit, is seen)."""
    c = sp.sympify(c)
    if c.is_Rational:
        return int(sp.sign(c))
    val = sp.N(c, 50)
    if not val.is_real:
        return None
    if abs(val) < sp.Float("1e-40", 50):
        return 0 if sp.simplify(c) == 0 else None
    return 1 if val > 0 else -1


def _monotone_on_unit(g, T) -> bool:
    """``g`` strictly increasing on ``(-1, 1)`` (``g' > 0`` at ``T = +-p/(1+p)``, ``p > 0``, proved), ``g(0) = 0``,
    ``g(1) <= 1`` and ``g(-1) >= -1`` (decided at 50 digits): then ``g(tanh z)`` is in S."""
    p = sp.Symbol("p", positive=True)
    try:
        if _number_sign(g.subs(T, 0)) != 0:
            return False
        d = sp.diff(g, T)
        for t_ in (p / (1 + p), -p / (1 + p)):
            dd = d.subs(T, t_)
            if not (prove_positive(dd) or _positive_rational(dd, p) or _positive_trig(dd, p)):
                return False
        hi, lo = _number_sign(1 - g.subs(T, 1)), _number_sign(1 + g.subs(T, -1))
        return hi is not None and lo is not None and hi >= 0 and lo >= 0
    except Exception:  # noqa: BLE001 - undecided
        return False


def _positive_trig(e, p) -> bool:
    """Each factor positive: ``cos(a)`` with ``|a| < 1 < pi/2`` (the derivative of sin(T) on (-1, 1)), ``cosh``,
    even powers, or what SymPy's signs decide."""
    for f in sp.Mul.make_args(sp.factor(e)):
        base, ex = f.as_base_exp()
        if prove_positive(f):
            continue
        if ex.is_integer and ex.is_even and prove_positive(base**2):
            continue
        if isinstance(base, sp.cos) and ex.is_integer:
            a = base.args[0]
            if ex.is_even or (prove_positive(1 - a) and prove_positive(1 + a)):
                continue
        if isinstance(base, sp.cosh) and ex.is_integer:
            continue
        return False
    return True


def _continuous_on_unit(g, T) -> bool:
    """``g`` continuous on [-1, 1]: structurally, with ``asin(T)``, ``acos(T)`` continuous there."""
    h = g.replace(lambda e: isinstance(e, (sp.asin, sp.acos)) and e.args[0] == T, lambda e: sp.sin(e.args[0]))
    return bool(continuous_on_R(h.subs(T, sp.tanh(_Z)), _Z))
