"""The Lyapunov candidate (19): V(0) = 0, V > 0 elsewhere, V proper, on the real state space (theta_e in R).

V is the controller's own ``lyapunov`` evaluated with the SymPy backend; the claim splits it into its
(x_e, y_e) part (a function of rho = x_e^2 + y_e^2) and its theta_e part and decides each one's single
zero at the origin and its growth, with a counterexample state (50 digits) where it fails.
"""

from __future__ import annotations

import itertools

import sympy as sp

from toolkit.model.ops import SYMPY

from ..engine.claim import FAILS, HOLDS, NUMERIC, Claim, Stopwatch
from ..engine.forms import SYM, exact, exact_controller, is_identically_zero, prove_negative, prove_positive
from ..engine.identities import evaluate

__all__ = ["claim_lyapunov_candidate"]


def _rho_part(expr, rho):
    """Write a function of x_e, y_e as a function of rho = x_e^2 + y_e^2, or return None."""
    x, y = SYM.x_e, SYM.y_e
    r = sp.Symbol("r_", positive=True)
    cand = expr.subs({x: r, y: 0}).subs(r, sp.sqrt(rho))
    back = cand.subs(rho, x**2 + y**2)
    ok, _ = is_identically_zero(expr - back)
    return sp.simplify(cand) if ok else None


def _single_zero_at_origin(f, var, interval, probes):
    """Decide "f(0) = 0 and f > 0 on ``interval`` minus 0": ``(True, None)``, ``(False, z)`` or ``(None, None)``.

    Route A: f' > 0 right of 0 and f' < 0 left of 0 (decided with a positive
    symbol u standing for |var|). Route B: the only zero in ``interval`` is 0
    (solveset) and f is positive at one probe on each side (continuity).
    A refutation ``(False, z)`` carries a point z != 0 of ``interval`` where f(z) <= 0 was decided exactly:
    a second zero (from solveset, then f(z) = 0 simplified) or a probe where f < 0. A nonzero f(0) proves
    nothing here (the caller splits V, and decides V(0) = 0 on the whole): undecided.
    """
    f = sp.sympify(f)
    if sp.simplify(f.subs(var, 0)) != 0:
        return None, None
    u = sp.Symbol("u_", positive=True)
    d = sp.diff(f, var)
    right = prove_positive(d.subs(var, u))
    left = interval.inf >= 0 or prove_positive(-d.subs(var, -u))
    if right and left:
        return True, None
    try:
        zeros = sp.solveset(sp.Eq(f, 0), var, interval)
    except Exception:
        zeros = None
    for z in _some_points(zeros):
        if z != 0 and interval.contains(z) is sp.true and sp.simplify(f.subs(var, z)) == 0:
            return False, z
    for p in probes:
        if prove_negative(f.subs(var, p)):
            return False, p
    if zeros != sp.FiniteSet(0):
        return None, None
    for p in probes:
        val = f.subs(var, p)
        if not (prove_positive(val) or (not val.free_symbols and bool(val.evalf() > 0))):
            return None, None
    return True, None


def _part_witness(f, var, interval, probes, parameters):
    """:func:`_single_zero_at_origin`, then, if undecided and f has parameters, the same for admissible values
    of them: ``(status, z, values)`` (``values`` is None unless a parameter value is part of the witness)."""
    ok, z = _single_zero_at_origin(f, var, interval, probes)
    if ok is None and parameters & f.free_symbols:
        for inst in _admissible_instances(parameters & f.free_symbols):
            ok_i, z_i = _single_zero_at_origin(f.subs(inst), var, interval, probes)
            if ok_i is False:
                return False, z_i, inst
    return ok, z, None


def _some_points(points, n: int = 8):
    """Up to ``n`` numeric elements of a SymPy set (finite, or an image set such as {2 k pi}), smallest first."""
    if isinstance(points, sp.FiniteSet):
        out = [z for z in points if not z.free_symbols and z.is_real]
        return sorted(out, key=lambda z: abs(float(z)))[:n]
    if isinstance(points, sp.Interval) and points.measure > 0:  # f = 0 on a whole interval
        lo, hi = points.inf, points.sup
        return [lo + 1 if hi is sp.oo else hi - 1 if lo is -sp.oo else (lo + hi) / 2]
    if isinstance(points, (sp.ImageSet, sp.Union)):
        out = []
        try:  # at most 4 n elements looked at: a parametric image set has no numeric one and never ends
            for z in itertools.islice(points, 4 * n):
                if not z.free_symbols and z.is_real:
                    out.append(z)
                    if len(out) == n:
                        break
        except Exception:  # a set SymPy cannot enumerate
            return []
        return sorted(out, key=lambda z: abs(float(z)))
    return []


def _assignment(inst):
    """A parameter assignment as reported: ``({name: float}, "k = 1, m = 2")``."""
    return {str(k): float(v) for k, v in inst.items()}, ", ".join(f"{k} = {sp.sstr(v)}" for k, v in inst.items())


def _admissible_instances(symbols, n: int = 8):
    """Up to ``n`` assignments of small exact values to ``symbols`` that satisfy each symbol's assumptions."""
    values = [sp.Integer(v) for v in (1, 2, 3, 0, -1, -2)] + [sp.Rational(1, 2)]
    symbols = sorted(symbols, key=str)

    def admissible(s, c):
        for key, want in s.assumptions0.items():
            have = getattr(c, f"is_{key}", None)
            if want is not None and have is not want:
                return False
        return True

    choices = [[c for c in values if admissible(s, c)] for s in symbols]
    if any(not c for c in choices):
        return []
    return [dict(zip(symbols, combo)) for combo in itertools.islice(itertools.product(*choices), n)]


def _v_counterexample(V, symbolic):
    """A state where V <= 0 away from the origin (50 digits), or None: probes on the axes and at theta = k pi."""
    if symbolic:
        return None
    x, y, th = SYM.errors
    pi = sp.pi
    probes = [(0, 0, k * pi) for k in (2, -2, 1, -1, 4)] + [(0, 0, sp.Rational(1, 2)), (sp.Rational(1, 2), 0, 0)]
    probes += [(0, sp.Rational(-1, 3), 0), (3, -2, sp.Rational(7, 3)), (0, 0, 20)]
    for p in probes:
        val = evaluate(V, dict(zip((x, y, th), p)))
        if val is not None and val <= sp.Float("1e-40", 50):
            return {"x_e": float(p[0]), "y_e": float(p[1]), "theta_e": float(p[2]), "V": float(val)}
    return None


def claim_lyapunov_candidate(controller, subject: str, theta_domain: str = "real") -> Claim:
    """(19): V(0) = 0, V > 0 elsewhere, V proper, on the real state space (theta_e in R).

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    subject : str
        The name the claim's id starts with.
    theta_domain : {"real", "circle"}
        ``"real"`` (Theorem 1: the error dynamics (4) evolve in R^3, theta_e is not wrapped): V must be
        positive definite and proper in (x_e, y_e, theta_e) in R^3, so ``1 - cos(theta_e)`` (a second zero
        at theta_e = 2 pi) and ``theta^2/(1 + theta^2)`` (bounded) fail. ``"circle"``: theta_e in (-pi, pi]
        (the classical local statement of the baselines), properness in e_xy only.

    A failure carries its reason and, where one exists, a state with V <= 0 (50 digits) or the finite limit;
    what SymPy cannot decide and the probes do not refute is "checked numerically".

    Returns
    -------
    Claim
        Id ``"<subject>/eq19"``; verdict ``holds``, ``fails`` or ``checked numerically``.
    """
    controller = exact_controller(controller)
    real = theta_domain == "real"
    with Stopwatch() as w:
        x, y, th = SYM.errors
        V = exact(controller.lyapunov(x, y, th, ops=SYMPY))
        parameters = V.free_symbols - set(SYM.errors)
        symbolic = bool(parameters)
        at0 = sp.simplify(V.subs({x: 0, y: 0, th: 0}))
        xy_terms, th_terms = [], []
        mixed = False
        for term in sp.Add.make_args(sp.expand(V, deep=False)):
            fs = term.free_symbols & {x, y, th}
            if th in fs and fs & {x, y}:
                mixed = True
            (th_terms if th in fs or not fs else xy_terms).append(term)
        # V = (V_xy - a) + (V_theta + a), a = V_xy(0), the constants with V_theta: both parts vanish at 0 whenever
        # V(0) = 0 (the 1/K_y of (1 - cos theta)/K_y, the -k_y/k_xy of (19)), so a second zero or a negative
        # value of one part, with the other at its zero, is one of V.
        a = sp.simplify(sp.Add(*xy_terms).subs({x: 0, y: 0}))
        if a != 0 and a.is_finite:
            xy_terms.append(-a)
            th_terms.append(a)
        rho = sp.Symbol("rho", nonnegative=True)
        V_xy = _rho_part(sp.Add(*xy_terms), rho) if not mixed else None
        V_th = sp.Add(*th_terms)
        th_set = sp.S.Reals if real else sp.Interval.Lopen(-sp.pi, sp.pi)
        where = "on R" if real else "on (-pi, pi]"
        checks = {"V(0) = 0": True if at0 == 0 else (False if at0.is_number else None)}
        reasons = []
        params = None
        if at0 != 0 and at0.is_number:
            reasons.append(f"V(0) = {sp.sstr(at0)} != 0")
        elif at0 != 0 and at0.is_zero is False:  # nonzero for every admissible value of the parameters
            checks["V(0) = 0"] = False
            reasons.append(f"V(0) = {sp.sstr(at0)} != 0 for every admissible parameter value")
        elif at0 != 0:  # nonzero for some admissible value: that value is the counterexample
            for inst in _admissible_instances(at0.free_symbols):
                val = sp.simplify(at0.subs(inst))
                if val.is_number and val != 0:
                    checks["V(0) = 0"] = False
                    params, where_ = _assignment(inst)
                    reasons.append(f"V(0) = {sp.sstr(at0)} = {sp.sstr(val)} != 0 at {where_}")
                    break
        witnesses = []  # (check, state): a verified V <= 0 away from the origin
        checks["V separates into a part in |e_xy|^2 and a part in theta_e"] = True if V_xy is not None else None
        if V_xy is not None:
            key = "V_xy(rho) > 0 for rho > 0, = 0 at 0"
            ok, z, inst = _part_witness(V_xy, rho, sp.Interval(0, sp.oo), [sp.Integer(1)], parameters)
            checks[key] = ok
            if z is not None:
                witnesses.append((key, (sp.sqrt(z), sp.Integer(0), sp.Integer(0)), inst))
            lim_xy = _safe_limit(V_xy, rho, sp.oo)
            checks["V_xy -> oo as |e_xy| -> oo (proper)"] = (
                True if lim_xy is sp.oo else (False if lim_xy is not None and lim_xy.is_finite else None)
            )
            if checks["V_xy -> oo as |e_xy| -> oo (proper)"] is False:
                # V along the x_e axis is V_xy + V_theta(0) (nonzero only when V(0) is)
                along = sp.simplify(lim_xy + V_th.subs(th, 0))
                reasons.append(f"not proper: V(x_e, 0, 0) -> {sp.sstr(along)} as |e_xy| -> oo")
            key = f"V_theta > 0 {where} minus 0, = 0 at 0"
            ok, z, inst = _part_witness(V_th, th, th_set, [sp.Integer(-1), sp.Integer(1)], parameters)
            checks[key] = ok
            if z is not None:
                witnesses.append((key, (sp.Integer(0), sp.Integer(0), z), inst))
            if real:
                lims = [_safe_limit(V_th, th, sp.oo), _safe_limit(V_th, th, -sp.oo)]
                key = "V_theta -> oo as |theta_e| -> oo (proper on R^3)"
                checks[key] = (
                    True
                    if all(lim is sp.oo for lim in lims)
                    else (False if any(lim is not None and lim.is_finite for lim in lims) else None)
                )
                if checks[key] is False:
                    lim = next(lim for lim in lims if lim is not None and lim.is_finite)
                    along = sp.simplify(lim + V_xy.subs(rho, 0))
                    reasons.append(f"not proper: V(0, 0, theta_e) -> {sp.sstr(along)} as |theta_e| -> oo")
        cex = None
        for key, point, inst in witnesses:  # verified on V itself, exactly, before it refutes
            val = sp.simplify(V.subs(inst or {}).subs(dict(zip((x, y, th), point))))
            if not (val == 0 or prove_negative(val)):
                checks[key] = None
                continue
            what = "a second zero of V" if val == 0 else f"V = {sp.sstr(val)} < 0"
            image = point[2] != 0 and (point[2] / (2 * sp.pi)).is_integer
            reasons.append(
                f"{what} at (x_e, y_e, theta_e) = ({', '.join(sp.sstr(c) for c in point)}), exactly"
                + (" (a multiple of 2 pi: the origin's image on the circle, not the origin)" if image else "")
                + (" with " + _assignment(inst)[1] if inst else "")
            )
            if cex is None:
                cex = {"x_e": float(point[0]), "y_e": float(point[1]), "theta_e": float(point[2]), "V": float(val)}
                if inst and params is None:
                    params = _assignment(inst)[0]
        probed = _v_counterexample(V, symbolic) if cex is None and real else None
        if probed is not None:
            cex = probed
            checks["V > 0 at the probes"] = False
            reasons.append(
                f"not positive definite: V = {cex['V']:.3g} at (x_e, y_e, theta_e) = "
                f"({cex['x_e']:g}, {cex['y_e']:g}, {cex['theta_e']:g})"
                + (
                    " (a second zero of V: theta_e = 2 pi is the origin's image, not the origin)"
                    if abs(abs(cex["theta_e"]) - 6.283185307179586) < 1e-9
                    else ""
                )
            )
        proved = all(v is True for v in checks.values())
        refuted = any(v is False for v in checks.values())
    verdict = HOLDS if proved else FAILS if refuted else NUMERIC
    failed = [k for k, v in checks.items() if v is False]
    open_ = [k for k, v in checks.items() if v is None]
    return Claim(
        id=f"{subject}/eq19",
        equation="(19)",
        subject=subject,
        title="The Lyapunov candidate V is zero at the origin, positive elsewhere and proper"
        + (" (theta_e in R)" if real else " (theta_e in (-pi, pi])"),
        statement=r"V(0) = 0,\quad V > 0 \text{ for } e \ne 0,\quad V \to \infty \text{ as } |e| \to \infty,"
        + (r"\quad e = (x_e, y_e, \theta_e) \in \mathbb{R}^3" if real else r"\quad \theta_e \in (-\pi, \pi]"),
        hypotheses=() if real else (r"\theta_e \in (-\pi, \pi]",),
        verdict=verdict,
        formula=sp.Eq(sp.Symbol("V"), V),
        counterexample=(
            {
                "failed": failed,
                "reasons": reasons,
                **({"state": cex} if cex else {}),
                **({"parameters": params} if params else {}),
            }
            if refuted
            else None
        ),
        numbers={"not_proved": open_, "reasons": reasons},
        note=(
            "V splits as V_xy(|e_xy|^2) + V_theta(theta_e); each must have a single zero at 0 and be positive "
            f"elsewhere ({where} for theta_e), and tend to infinity (proper). "
            + ("; ".join(reasons) + ". " if reasons else "")
            + (
                "Not decided symbolically: " + "; ".join(open_) + " (no counterexample at the probes)."
                if open_ and not refuted
                else ""
            )
        ),
        seconds=w.seconds,
    )


def _safe_limit(expr, var, where):
    try:
        lim = sp.limit(expr, var, where)
    except Exception:  # SymPy cannot take it: undecided
        return None
    return lim if (lim.is_number or lim.is_infinite) and not lim.has(sp.AccumBounds) else None
