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


_SUP = {sp.tanh: 1, sp.sin: 1, sp.cos: 1, sp.erf: 1, sp.atan: sp.pi / 2}
_INCREASING = (sp.tanh, sp.atan, sp.erf)  # odd, increasing, positive for a positive argument
_LIPSCHITZ = (sp.tanh, sp.sin, sp.cos, sp.atan, sp.erf)  # bounded derivative on R


def _linear_terms(sigma, z):
    """``[(c, f, k)]`` with ``sigma = sum c f(k z)``, ``c``, ``k`` real numbers, ``f`` in the bounded atoms; or None."""
    out = []
    for t in sp.Add.make_args(sp.expand(sigma)):
        c, rest = t.as_independent(z, as_Add=False)
        if not (c.is_number and c.is_real) or not isinstance(rest, tuple(_SUP)):
            return None
        k = sp.expand(rest.args[0] / z)
        if not (k.is_number and k.is_real and k != 0):
            return None
        out.append((c, rest.func, k))
    return out


def _triangle_bound(sigma, z) -> bool:
    """``|sigma| <= sum |c_i| sup |f_i| <= 1`` for ``sigma = sum c_i f_i(k_i z)`` (the sum decided exactly)."""
    terms = _linear_terms(sigma, z)
    if not terms:
        return False
    total = sp.Add(*[abs(c) * _SUP[f] for c, f, _ in terms])
    return _number_sign(1 - total) in (0, 1)


def _dominant_sector(sigma, z) -> bool:
    """``z sigma(z) > 0`` for ``z != 0``, ``sigma`` odd, ``sigma = M(z) + sum_j c_j sin(k_j z)``.

    ``M = sum c_i f_i(k_i z)`` with ``f_i`` odd and increasing (tanh, atan, erf) and ``c_i k_i > 0``: M is
    increasing and positive on ``z > 0``; each ``c_j sin(k_j z)`` with ``c_j k_j > 0`` is positive on
    ``0 < z < Z = min_j pi/|k_j|``. So sigma > 0 on (0, Z), and on [Z, oo) sigma >= M(Z) - sum_j |c_j| > 0 when
    that number is positive (decided at 50 digits). Oddness gives z < 0.
    """
    terms = _linear_terms(sigma, z)
    if not terms or sp.expand(sigma.subs(z, -z) + sigma) != 0:
        return False
    mono = [(c, f, k) for c, f, k in terms if f in _INCREASING]
    waves = [(c, f, k) for c, f, k in terms if f is sp.sin]
    if not mono or not waves or len(mono) + len(waves) != len(terms):
        return False
    if not all(_number_sign(c * k) == 1 for c, _, k in terms):
        return False
    Z = sp.Min(*[sp.pi / abs(k) for _, _, k in waves])
    margin = sp.Add(*[c * f(k * Z) for c, f, k in mono]) - sp.Add(*[abs(c) for c, _, _ in waves])
    return _number_sign(margin) == 1


def _lipschitz(sigma, z) -> bool:
    """Structurally Lipschitz on R (hence uniformly continuous): sums and constant multiples of tanh, sin, cos,
    atan, erf of an affine argument, and constants."""
    sigma = sp.sympify(sigma)
    if not sigma.has(z):
        return bool(sigma.is_finite)
    if sigma.is_Add:
        return all(_lipschitz(a, z) for a in sigma.args)
    if sigma.is_Mul:
        c, rest = sigma.as_independent(z, as_Add=False)
        return bool(c.is_finite) and rest != sigma and _lipschitz(rest, z)
    if sigma == z:
        return True
    if isinstance(sigma, _LIPSCHITZ):
        a = sp.expand(sigma.args[0])
        k = a.coeff(z)
        return bool(k.is_number and sp.expand(a - k * z).is_number)
    return False
