"""Unit shapes with switches (Heaviside, sign, Abs, Min, Max, Piecewise) decided branch by branch over all of R.

A shape such as ``Max(-1, Min(1, 3 tanh(z)/2))`` or ``tanh(z) (1 - H(|z| - a)) + sgn(z) tanh(a) H(|z| - a)`` is
split at the real roots of its switch arguments (SymPy's ``solveset`` on each open interval, innermost switches
first; a root set that is not a finite set gives up). On each open interval between consecutive break points no
switch argument vanishes, so every switch is resolved by its value at one interior point, and the shape is a
switch-free branch there. Membership in S (9) then follows from:

- sector and bound on each interval, from the branch's own signs (the interval parametrised by ``p > 0``), or
  from its monotonicity (derivative sign proved; ``g'(T)`` for a branch ``g(tanh z)``) and its values at the
  interval's ends (exact, or limits at +-oo);
- at each break point: the shape's own value (``H(0)`` as the code defines it) equal to both one-sided branch
  values (exactly), and itself of the sign of ``z`` and at most 1 in modulus;
- uniform continuity: every branch continuous on R, the joins continuous, finite limits at +-oo.

Every "True" is a proof; anything not decided is None (the caller then samples).
"""

from __future__ import annotations

import sympy as sp

from ..engine.forms import prove_nonnegative, prove_positive
from .shape_signs import _number_sign, _positive_rational, continuous_on_R

__all__ = ["switch_checks"]

_SWITCHES = (sp.Heaviside, sp.sign, sp.Abs, sp.Min, sp.Max, sp.Piecewise)
_SAMPLES_PER_PIECE = 9


def _is_switch(e) -> bool:
    return isinstance(e, _SWITCHES)


def _switch_arguments(atom):
    """The expressions whose roots are the break points of one switch (its own arguments switch-free)."""
    if isinstance(atom, (sp.Heaviside, sp.sign, sp.Abs)):
        return [atom.args[0]]
    if isinstance(atom, (sp.Min, sp.Max)):
        a = atom.args
        return [a[i] - a[j] for i in range(len(a)) for j in range(i + 1, len(a))]
    out = []
    for _, c in atom.args:
        for rel in c.atoms(sp.core.relational.Relational):
            out.append(rel.lhs - rel.rhs)
    return out


def _innermost(e):
    """Switch atoms of ``e`` whose arguments hold no switch."""
    return [a for a in e.atoms(*_SWITCHES) if not any(_is_switch(s_) for s_ in sp.preorder_traversal(a) if s_ != a)]


_INVERTIBLE = {sp.tanh: sp.atanh, sp.atan: sp.tan, sp.exp: sp.log, sp.sinh: sp.asinh}
_RANGE = {sp.tanh: (-1, 1), sp.atan: (-sp.pi / 2, sp.pi / 2), sp.exp: (0, sp.oo), sp.sinh: (-sp.oo, sp.oo)}


def _real_roots(poly):
    """The distinct real roots of a polynomial with exact coefficients, or None."""
    if poly.degree() == 1:
        a, b = poly.all_coeffs()
        return [-b / a]
    try:
        return sorted(set(poly.real_roots()), key=lambda r: float(r))
    except Exception:  # noqa: BLE001 - coefficients not exact: undecided
        return None


def _roots(u, z, lo, hi):
    """The real roots of ``u`` in the open interval (lo, hi), sorted, or None.

    Complete by construction: ``u`` a polynomial in ``z`` (exact real roots), or a polynomial in one strictly
    monotone function ``f(k z + c)`` (tanh, atan, exp, sinh; ``k != 0``): the roots ``T0`` of the polynomial in
    the range of ``f``, then ``z = (f^-1(T0) - c)/k``. Anything else gives up.
    """
    u = sp.sympify(u)
    if not u.has(z):
        return [] if _number_sign(u) not in (0, None) else None
    cands = None
    try:
        poly = sp.Poly(u, z)
        if not (poly.free_symbols - {z}) and not poly.is_zero:
            cands = _real_roots(poly)
    except sp.PolynomialError:
        pass
    if cands is None:
        fs = [a for a in u.atoms(*_INVERTIBLE) if a.has(z)]
        if len(fs) != 1:
            return None
        (f,) = fs
        arg = sp.expand(f.args[0])
        k = arg.coeff(z)
        if not (k.is_number and k != 0 and sp.expand(arg - k * z).is_number):
            return None
        T = sp.Dummy("T", real=True)
        g = u.xreplace({f: T})
        if g.has(z):
            return None
        try:
            gp = sp.Poly(g, T)
        except sp.PolynomialError:
            return None
        if gp.is_zero or gp.free_symbols - {T}:
            return None
        ts = _real_roots(gp)
        if ts is None:
            return None
        a, b = _RANGE[f.func]
        inv = _INVERTIBLE[f.func]
        c = sp.expand(arg - k * z)
        cands = []
        for t in ts:  # a root of the polynomial outside the open range of f is no root in z
            sa = 1 if a is sp.S.NegativeInfinity else _number_sign(t - a)
            sb = 1 if b is sp.oo else _number_sign(b - t)
            if sa is None or sb is None:
                return None
            if sa == 1 and sb == 1:
                cands.append((inv(t) - c) / k)
    out = []
    for r in cands:
        if not sp.N(r, 30).is_real:
            return None
        sa = 1 if lo is sp.S.NegativeInfinity else _number_sign(r - lo)
        sb = 1 if hi is sp.oo else _number_sign(hi - r)
        if sa is None or sb is None:
            return None
        if sa == 1 and sb == 1:
            out.append(r)
    return sorted(set(out), key=lambda r: float(r))


def _interior(lo, hi):
    """An exact point of the open interval (lo, hi)."""
    if lo is sp.S.NegativeInfinity and hi is sp.oo:
        return sp.Integer(0)
    if lo is sp.S.NegativeInfinity:
        return hi - 1
    if hi is sp.oo:
        return lo + 1
    return (lo + hi) / 2


def _sign_at(u, z, m):
    return _number_sign(sp.sympify(u).subs(z, m))


def _resolve(atom, z, m):
    """The switch ``atom`` on an open interval where none of its arguments vanishes, from the point ``m``."""
    if isinstance(atom, sp.Heaviside):
        s_ = _sign_at(atom.args[0], z, m)
        return None if s_ in (0, None) else sp.Integer(1 if s_ > 0 else 0)
    if isinstance(atom, sp.sign):
        s_ = _sign_at(atom.args[0], z, m)
        return None if s_ in (0, None) else sp.Integer(s_)
    if isinstance(atom, sp.Abs):
        s_ = _sign_at(atom.args[0], z, m)
        return None if s_ in (0, None) else s_ * atom.args[0]
    if isinstance(atom, (sp.Min, sp.Max)):
        best = atom.args[0]
        for a in atom.args[1:]:
            s_ = _sign_at(a - best, z, m)
            if s_ in (0, None):
                return None
            if (s_ < 0) == isinstance(atom, sp.Min):
                best = a
        return best
    for e, c in atom.args:  # Piecewise: the first condition true at m
        val = c.subs(z, m)
        if val not in (sp.true, sp.false):
            return None
        if val is sp.true:
            return e
    return None


def _no_sign_change(us, z, lo, hi) -> bool:
    """Defensive: no switch argument changes sign at sample points of (lo, hi) (the root sets are complete)."""
    import mpmath

    a = -40 if lo is sp.S.NegativeInfinity else float(lo)
    b = 40 if hi is sp.oo else float(hi)
    if lo is sp.S.NegativeInfinity:
        a = min(a, b - 40)
    if hi is sp.oo:
        b = max(b, a + 40)
    pts = [a + (b - a) * (k + 1) / (_SAMPLES_PER_PIECE + 1) for k in range(_SAMPLES_PER_PIECE)]
    with mpmath.workdps(30):
        for u in us:
            signs = set()
            for x in pts:
                try:
                    val = sp.N(sp.sympify(u).subs(z, sp.Rational(repr(x))), 30)
                except Exception:  # noqa: BLE001 - not evaluable: undecided
                    return False
                if not val.is_real:
                    return False
                if abs(val) > 1e-25:
                    signs.add(val > 0)
            if len(signs) > 1:
                return False
    return True


def branches(sigma, z, lo=sp.S.NegativeInfinity, hi=sp.oo, depth=0):
    """``(pieces, points)``: switch-free branches ``(f, lo, hi)`` on open intervals and the break points between
    them covering (lo, hi); None when a root set or a switch cannot be decided."""
    if depth > 6:
        return None
    atoms = _innermost(sigma)
    if not atoms:
        return [(sigma, lo, hi)], []
    us = [u for a in atoms for u in _switch_arguments(a)]
    pts = set()
    for u in us:
        r = _roots(u, z, lo, hi)
        if r is None:
            return None
        pts |= set(r)
    if depth == 0:
        pts.add(sp.Integer(0))
    pts = sorted(pts, key=lambda r: float(r))
    ends = [lo, *pts, hi]
    pieces, points = [], list(pts)
    for a, b in zip(ends[:-1], ends[1:]):
        if not _no_sign_change(us, z, a, b):
            return None
        m = _interior(a, b)
        rep = {}
        for atom in atoms:
            val = _resolve(atom, z, m)
            if val is None:
                return None
            rep[atom] = val
        sub = branches(sigma.xreplace(rep), z, a, b, depth + 1)
        if sub is None:
            return None
        pieces += sub[0]
        points += sub[1]
    return pieces, sorted(set(points), key=lambda r: float(r))


def _param(lo, hi, p):
    if hi is sp.oo:
        return lo + p
    if lo is sp.S.NegativeInfinity:
        return hi - p
    return lo + (hi - lo) * p / (1 + p)


def _end_value(f, z, x, side):
    if x.is_finite:
        return sp.sympify(f).subs(z, x)
    try:
        lim = sp.limit(f, z, x)
    except Exception:  # noqa: BLE001 - no limit: undecided
        return None
    return lim if lim.is_number and lim.is_finite else None


def _signed(d, p) -> bool:
    """``d >= 0`` or ``d <= 0`` for every ``p > 0``: SymPy's assumptions, then Sturm on a rational ``d(p)``."""
    return bool(
        d.is_nonnegative
        or d.is_nonpositive
        or _positive_rational(d, p)
        or _positive_rational(-d, p)
        or sp.expand(d) == 0
    )


def _monotone(f, z, lo, hi, p) -> bool:
    """``f`` monotone on (lo, hi): ``g'(T)`` of one proved sign for ``f = g(tanh z)`` (tanh is increasing), or
    ``f'`` of one proved sign there."""
    T = sp.Dummy("T", real=True)
    g = f.xreplace({sp.tanh(z): T})
    if not g.has(z) and g.has(T):
        t_lo = sp.S.NegativeOne if lo is sp.S.NegativeInfinity else sp.tanh(lo)
        t_hi = sp.S.One if hi is sp.oo else sp.tanh(hi)
        if _signed(sp.diff(g, T).subs(T, t_lo + (t_hi - t_lo) * p / (1 + p)), p):
            return True
    d = sp.diff(f, z).subs(z, _param(lo, hi, p))
    return _signed(d, p) or prove_nonnegative(d) or prove_nonnegative(-d)


def _nonneg_on(e, f, z, lo, hi, p) -> bool:
    """``e(f) >= 0`` on (lo, hi) for ``e`` affine in the branch value (1 - f, 1 + f): directly, or from the
    values at the ends of a branch continuous and monotone there."""
    val = e(f.subs(z, _param(lo, hi, p)))
    if val.is_nonnegative or _positive_rational(val, p):
        return True
    if continuous_on_R(f, z) and _monotone(f, z, lo, hi, p):
        ends = [_end_value(f, z, lo, "+"), _end_value(f, z, hi, "-")]
        if all(v is not None and _number_sign(e(v)) in (0, 1) for v in ends):
            return True
    return prove_nonnegative(val)


def switch_checks(sigma, z):
    """(9) for a shape with switches, branch by branch over R; None when the shape has no switch or cannot be
    split (see the module docstring). Returns the checks dict of :mod:`.functions` (True or None values)."""
    sigma = sp.sympify(sigma)
    if not sigma.has(sp.Heaviside, sp.sign, sp.Min, sp.Max, sp.Piecewise):
        return None
    split = branches(sigma, z)
    if split is None:
        return None
    pieces, points = split
    p = sp.Symbol("p", positive=True)
    s0 = sigma.subs(z, 0)
    checks = {"sigma(0) = 0": True if _number_sign(s0) == 0 else None}
    sector = bound = cont = True
    for f, lo, hi in pieces:
        sgn = 1 if (lo.is_finite and lo >= 0) else -1  # 0 is a break point: each piece is on one side of it
        val = f.subs(z, _param(lo, hi, p))
        if not (prove_positive(sgn * val) or _positive_rational(sgn * val, p)):
            sector = False
        for e in (lambda s_: 1 - s_, lambda s_: 1 + s_):
            if not _nonneg_on(e, f, z, lo, hi, p):
                bound = False
        if not continuous_on_R(f, z):
            cont = False
    for x0 in points:  # the shape's own value at a break point, and both one-sided branch values
        own = sigma.subs(z, x0)
        sides = [f.subs(z, x0) for f, lo, hi in pieces if lo == x0 or hi == x0]
        if len(sides) != 2 or any(_number_sign(own - v) != 0 for v in sides):
            cont = False
        if x0 != 0:
            if _number_sign(own) != (1 if x0 > 0 else -1):
                sector = False
            if _number_sign(1 - own) not in (0, 1) or _number_sign(1 + own) not in (0, 1):
                bound = False
    lim_p = _end_value(pieces[-1][0], z, sp.oo, "-")
    lim_m = _end_value(pieces[0][0], z, sp.S.NegativeInfinity, "+")
    checks["sector: z sigma(z) > 0 for z != 0"] = True if sector else None
    checks["bounded: |sigma| <= 1"] = True if bound else None
    # continuous on R (branches continuous, joins equal) with finite limits at +-oo: uniformly continuous
    checks["uniformly continuous"] = True if (cont and lim_p is not None and lim_m is not None) else None
    return checks
