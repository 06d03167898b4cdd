"""Deciding ``expr == 0`` identically: exact canonical forms first, then 50-digit evaluation.

:func:`decide_zero` returns one of three statuses:

- ``"proved"``: a canonical form of the residual expands to 0. The forms tried, in order: the fast one of
  :func:`derivations.engine.forms.is_identically_zero` (roots as positive symbols, ``sinc(t) = sin(t)/t``);
  the same with each root symbol ``R`` reduced modulo ``R^2 = A`` (rationalised roots); trigonometric
  arguments ``q t`` brought to one angle ``t/d`` and expanded (``sin(2u) = 2 sin u cos u``), with
  ``cos^2 = 1 - sin^2`` (half angles, products, rotated norms); hyperbolic functions as powers of one
  exponential per variable (``tanh`` half-angle formulas); and piecewise expressions (``where``,
  ``sign(v) |v|``) split into their branches, each decided on its own set (a point is substituted, a
  half-line is parametrised by a positive symbol so that ``|v|`` resolves).
- ``"refuted"``: SymPy could not reduce the residual, and at a random rational point it is nonzero when
  evaluated with 50 significant digits (the point is returned).
- ``"numeric"``: SymPy could not reduce it and it is zero (to 1e-40 relative) at every sampled point:
  evidence, never a proof ("checked numerically").
"""

from __future__ import annotations

import random

import mpmath
import sympy as sp

from .forms import ROOT_BASES, SYM, canonical, exact, is_identically_zero

__all__ = ["decide_zero", "trig_canonical", "exp_canonical", "reduce_roots", "evaluate", "sample_point"]

_DPS = 50
_TOL = sp.Float("1e-40", _DPS)


def _root_relations():
    """``{R: A1}`` for the root symbols of :func:`derivations.engine.forms.canonical` (``R = sqrt(A1)``)."""
    return ROOT_BASES


def reduce_roots(expr):
    """Reduce a polynomial in the root symbols modulo ``R^2 = A`` (the remainder has degree <= 1 in each R)."""
    rel = _root_relations()
    syms = [s for s in expr.free_symbols if s in rel]
    if not syms:
        return expr
    for _ in range(4):
        changed = False
        expr = sp.expand(expr)
        for R in syms:
            A = rel[R]

            def is_pow(e, R=R):
                return e.is_Pow and e.base == R and e.exp.is_Integer and (e.exp >= 2 or e.exp <= -1)

            def rep(e, R=R, A=A):
                n = int(e.exp)
                if n >= 2:
                    return R ** (n % 2) * A ** (n // 2)
                # 1/R^m = R^(m mod 2) / A^((m + 1) // 2) ... written as R^(-m) = R^(2k - m) / A^k with 2k >= m
                m = -n
                k = (m + 1) // 2
                return R ** (2 * k - m) / A**k

            new = expr.replace(is_pow, rep)
            if new != expr:
                expr, changed = new, True
        if not changed:
            break
    return sp.expand(expr)


def _reduce_cos_squares(expr, pairs):
    """``cos(u)^n -> cos(u)^(n mod 2) (1 - sin(u)^2)^(n // 2)`` for the angles ``u`` of ``pairs``."""
    angles = set(pairs)

    def is_pow(e):
        return e.is_Pow and isinstance(e.base, sp.cos) and e.base.args[0] in angles and e.exp.is_Integer and e.exp >= 2

    def rep(e):
        n = int(e.exp)
        return e.base ** (n % 2) * (1 - sp.sin(e.base.args[0]) ** 2) ** (n // 2)

    return sp.expand(sp.expand(expr).replace(is_pow, rep))


def trig_canonical(expr):
    """Trigonometric functions of ``q t`` (``q`` rational) as polynomials in ``sin u, cos u`` of one angle
    ``u = t/d`` per variable, with ``cos^2 u = 1 - sin^2 u``; roots' bases reduced the same way.

    Returns ``(expression, angles)`` in the new angle variables (a change of variables: an identity in ``t``
    is one in ``u``), or None when there is nothing to do or a multiple is too large (``|q d| > 6``).
    """
    expr = expr.replace(sp.sinc, lambda a: sp.sin(a) / a)
    trig = [a for a in expr.atoms(sp.sin, sp.cos, sp.tan)]
    if not trig:
        return None
    denoms: dict = {}
    for f in trig:
        arg = sp.expand(f.args[0])
        for s_ in arg.free_symbols:
            q = arg.coeff(s_)
            if not q.is_Rational or q == 0:
                return None
            denoms[s_] = sp.ilcm(denoms.get(s_, 1), q.q)
    subs, angles = {}, []
    for s_, d in denoms.items():
        u = sp.Dummy(f"u_{s_}", real=True)
        subs[s_] = d * u
        angles.append(u)
    out = expr.xreplace(subs)
    for f in out.atoms(sp.sin, sp.cos, sp.tan):
        arg = sp.expand(f.args[0])
        for u in angles:
            q = arg.coeff(u)
            if q.is_Integer and abs(int(q)) > 6:
                return None
    out = sp.expand_trig(out.replace(sp.tan, lambda a: sp.sin(a) / sp.cos(a)))

    def is_root(e):
        return e.is_Pow and e.exp.is_Rational and e.exp.q == 2 and e.base.has(sp.sin, sp.cos)

    out = out.replace(is_root, lambda e: sp.Pow(_reduce_cos_squares(e.base, angles), e.exp))
    return out, angles


def exp_canonical(expr):
    """Hyperbolic functions via exponentials, and ``exp(q t)`` as ``E_t^(q/g)`` with one positive symbol
    ``E_t = exp(g t)`` per variable (``g`` the rational gcd of the coefficients)."""
    orig = expr
    expr = expr.replace(sp.tanh, lambda a: (sp.exp(2 * a) - 1) / (sp.exp(2 * a) + 1))
    expr = expr.replace(sp.sinh, lambda a: (sp.exp(a) - sp.exp(-a)) / 2)
    expr = expr.replace(sp.cosh, lambda a: (sp.exp(a) + sp.exp(-a)) / 2)
    exps = list(expr.atoms(sp.exp))
    if not exps:
        return orig
    coeffs: dict = {}
    for e in exps:
        arg = sp.expand(e.args[0])
        fs = arg.free_symbols
        if len(fs) != 1:
            return orig
        (s_,) = fs
        q = arg.coeff(s_)
        if not q.is_Rational or sp.expand(arg - q * s_) != 0:
            return orig
        coeffs.setdefault(s_, []).append(q)
    rep = {}
    for s_, qs in coeffs.items():
        g = qs[0]
        for q in qs[1:]:
            g = sp.gcd(g, q)
        E = sp.Dummy(f"E_{s_}", positive=True)
        for q in qs:
            rep[sp.exp(q * s_)] = E ** (q / g)
    return expr.xreplace(rep)


def _expand_zero(expr) -> bool:
    """Canonical roots, then numerator reduced modulo the root relations, is 0."""
    try:
        r = sp.together(canonical(expr))
        num = sp.numer(r)
        return reduce_roots(sp.expand(num)) == 0
    except Exception:  # a form SymPy cannot expand: undecided
        return False


def _symbolic_zero(expr, depth=0) -> bool:
    """True when one of the exact canonical forms of the module docstring reduces ``expr`` to 0."""
    if expr == 0:
        return True
    if expr.has(sp.Piecewise) and depth < 3:
        return _piecewise_zero(expr, depth)
    if _expand_zero(expr):
        return True
    forms = []
    t = trig_canonical(expr)
    if t is not None:
        forms.append((t[0], t[1]))
    e = exp_canonical(expr)
    if e is not expr:
        forms.append((e, []))
        t2 = trig_canonical(e)
        if t2 is not None:
            forms.append((t2[0], t2[1]))
    for form, angles in forms:
        try:
            r = sp.together(canonical(form))
            num = reduce_roots(sp.expand(sp.numer(r)))
            if angles:
                num = _reduce_cos_squares(num, angles)
                num = reduce_roots(num)
            if num == 0:
                return True
        except Exception:  # undecided in this form: try the next
            continue
    return False


def _branch_sets(pw, var):
    """``[(expr, set)]`` of a Piecewise in one variable: each branch on the part of R it applies to."""
    out, covered = [], sp.EmptySet
    for e, c in pw.args:
        try:
            s_ = sp.S.Reals if c is sp.true else c.as_set()
        except Exception:
            return None
        eff = sp.Intersection(s_, sp.S.Reals) - covered
        covered = sp.Union(covered, s_)
        if eff is not sp.EmptySet:
            out.append((e, eff))
    return out


def _on_set(expr, var, st, depth):
    """``expr == 0`` on the set ``st`` of ``var``: points substituted, half-lines parametrised."""
    if isinstance(st, sp.FiniteSet):
        return all(_symbolic_zero(sp.sympify(expr).subs(var, p), depth + 1) for p in st)
    if isinstance(st, sp.Union):
        return all(_on_set(expr, var, a, depth) for a in st.args)
    if isinstance(st, sp.Interval):
        t = sp.Dummy("t", positive=True)
        if st.sup is sp.oo and st.inf is not sp.S.NegativeInfinity:
            ok = _symbolic_zero(expr.subs(var, st.inf + t), depth + 1)
            return ok and (st.left_open or _symbolic_zero(expr.subs(var, st.inf), depth + 1))
        if st.inf is sp.S.NegativeInfinity and st.sup is not sp.oo:
            ok = _symbolic_zero(expr.subs(var, st.sup - t), depth + 1)
            return ok and (st.right_open or _symbolic_zero(expr.subs(var, st.sup), depth + 1))
        return _symbolic_zero(expr, depth + 1)  # the whole line or a bounded interval: the generic identity
    return False


def _piecewise_zero(expr, depth) -> bool:
    pws = sorted(expr.atoms(sp.Piecewise), key=sp.default_sort_key)
    p = pws[0]
    fs = set().union(*(c.free_symbols for _, c in p.args))
    if len(fs) == 1:
        (var,) = fs
        sets = _branch_sets(p, var)
        if sets is not None and all(_on_set(expr.xreplace({p: e}), var, st, depth) for e, st in sets):
            return True
    # any conditions: zero for every choice of the branch (the others of the same condition resolved alike)
    for e, c in p.args:
        sub = expr.xreplace({p: e})
        for q in sub.atoms(sp.Piecewise):
            for e2, c2 in q.args:
                if c2 == c:
                    sub = sub.xreplace({q: e2})
                    break
        if not _symbolic_zero(sub, depth + 1):
            return False
    return True


def sample_point(symbols, rng, refs=None):
    """A rational point: states in [-3, 3], theta_e in [-7, 7], references and positive gains in (0, 1]."""
    pt = {}
    for s_ in sorted(symbols, key=lambda s: s.name):
        if s_ is SYM.theta_e or s_.name == "theta_e":
            pt[s_] = sp.Rational(rng.randint(-7000, 7000), 1000)
        elif s_.is_positive or s_.is_nonnegative:
            pt[s_] = sp.Rational(rng.randint(1, 1000), 1000)
        elif refs is not None and s_ in refs:
            pt[s_] = sp.Rational(rng.randint(-999, 999), 1000) * refs[s_]
        else:
            pt[s_] = sp.Rational(rng.randint(-3000, 3000), 1000)
    return pt


def evaluate(expr, point):
    """``expr`` at ``point`` with 50 significant digits (a SymPy Float, or None where undefined).

    Parameters
    ----------
    expr : sympy expression
    point : dict
        ``{symbol: exact number}`` for every free symbol of ``expr``.

    Returns
    -------
    sympy.Float or None
        The value, None where ``expr`` is undefined or not finite at ``point``.
    """
    try:
        val = sp.sympify(expr).evalf(_DPS, subs=point)
        val = sp.N(val, _DPS)
    except Exception:
        return None
    if not val.is_number or val.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
        return None
    return val


def _zero_in_case(e, at_zero) -> bool:
    if is_identically_zero(e, at_zero)[0]:
        return True
    return _symbolic_zero(e) and all(_symbolic_zero(exact(e.subs(t, 0))) for t in at_zero)


def decide_zero(expr, at_zero=(), n_points: int = 8, seed: int = 0, refs=None, cases=(), accept=None):
    """``(status, residual, point)``: ``"proved"``, ``"refuted"`` (with the point and value) or ``"numeric"``.

    Parameters
    ----------
    expr : sympy expression
        What must vanish identically.
    at_zero : iterable of symbols
        Symbols whose value 0 is excluded by the ``sinc`` rewrite; also checked at 0.
    refs : dict, optional
        ``{symbol: scale}``: sample these in ``(-scale, scale)`` (the references in R).
    cases : iterable of dict, optional
        Substitutions covering the domain (the sign cases of D's references): proved when proved in each.
    accept : callable, optional
        ``accept(point) -> bool``: a sampled point counts only where it holds (inside R and the hypotheses).
        Far points (states and theta_e up to 300) are sampled too, so that a branch active only far away
        (``|x_e| > 5``, ``|theta_e| > 3 pi``) is reached.
    n_points : int
        Sampled points for the numerical route (0: none; the identity is then proved or left numeric).
    seed : int
        Seed of the sample.

    Returns
    -------
    status : str
        ``"proved"``, ``"refuted"`` or ``"numeric"``.
    residual : sympy expression or None
        The canonical residual (None when proved).
    point : dict or None
        Where ``"refuted"``: the point (and the value there, 50 digits).
    """
    expr = exact(expr)
    ok, residual = is_identically_zero(expr, at_zero)
    if ok:
        return "proved", None, None
    if _symbolic_zero(expr) and all(_symbolic_zero(exact(expr.subs(t, 0))) for t in at_zero):
        return "proved", None, None
    if cases and all(
        is_identically_zero(expr.xreplace(c), at_zero)[0]
        or (
            _symbolic_zero(expr.xreplace(c))
            and all(_symbolic_zero(exact(expr.xreplace(c).subs(t, 0))) for t in at_zero)
        )
        for c in cases
    ):
        return "proved", None, None
    rng = random.Random(seed)
    syms = expr.free_symbols
    scale = None
    with mpmath.workdps(_DPS):
        for k in range(n_points + (3 * n_points if accept is not None else 0)):
            pt = sample_point(syms, rng, refs)
            if k >= n_points:  # far points: a branch that is active only far away
                far = 10 ** (1 + (k - n_points) % 3)
                for s_ in pt:
                    if s_ in SYM.errors:
                        pt[s_] = pt[s_] * far / 3
            if accept is not None and not accept(pt):
                continue
            if k == 0:
                for t in at_zero:  # the point t = 0 that the sinc rewrite excludes
                    if t in pt:
                        pt[t] = sp.Integer(0)
            val = evaluate(expr, pt)
            if val is None:
                continue
            if scale is None:
                scale = max(sp.Float(1, _DPS), *(abs(evaluate(a, pt) or 0) for a in sp.Add.make_args(expr)))
            if abs(val) > _TOL * scale:
                point = {str(s_): float(v) for s_, v in pt.items()}
                point["value"] = float(val)
                return "refuted", residual, point
    return "numeric", residual, None
