"""Claims of the proof of Theorem 1 about a controller: (19), (20), (25), (27) and the limit facts.

Every expression comes from the controller's own code evaluated with the
SymPy backend: ``controller(...)`` for the law, ``controller.lyapunov`` for V,
``controller.dissipation`` for the claimed right-hand side of dV/dt. The
derivations work for any object with that protocol (the baselines too).
"""

from __future__ import annotations

import itertools

import sympy as sp

from toolkit.controllers.base import ConstantGain
from toolkit.model.ops import SYMPY
from toolkit.model.unicycle import error_dynamics

from .claims import (
    ASSUMED,
    CONDITIONAL,
    FAILS,
    HOLDS,
    NUMERIC,
    SYM,
    Claim,
    Stopwatch,
    canonical,
    exact,
    exact_controller,
    is_identically_zero,
    not_applicable,
    not_form15,
    prove_negative,
    prove_nonnegative,
    prove_positive,
)
from .identities import decide_zero

__all__ = [
    "claim_lyapunov_candidate",
    "claim_dissipation",
    "claim_dissipation_sign",
    "claim_theta_equation",
    "claim_x_equation",
    "claim_limit_facts",
    "closed_loop_rates",
]


_IDENTITY = {"proved": HOLDS, "refuted": FAILS, "numeric": NUMERIC}


def _identity_note(status, what, wrong):
    """The note of an identity claim: how it was decided (see :mod:`derivations.identities`)."""
    if status == "proved":
        return (
            f"Exact: the residual {what} reduces to 0 in a canonical form (roots as symbols modulo R^2 = A, "
            "sinc(t) = sin(t)/t with t = 0 apart, one angle per variable, branches of where apart)."
        )
    if status == "refuted":
        return f"The residual {what} is nonzero at the counterexample point (50 digits): {wrong}."
    return (
        f"SymPy could not reduce the residual {what} to 0, and it vanishes (50 digits) at every sampled point: "
        "checked numerically, not proved."
    )


def closed_loop_rates(controller):
    """``(v, omega)`` and the error rates (4) under ``controller``, symbolically."""
    x, y, th = SYM.errors
    v_r, w_r = SYM.refs
    v, w = controller(x, y, th, v_r, w_r, ops=SYMPY)
    return (v, w), error_dynamics(x, y, th, v, w, v_r, w_r, ops=SYMPY)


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
    from .identities import evaluate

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
    theta_domain : {"real", "circle"}
        ``"real"`` (Theorem 1: the error dynamics (4) evolve in R^3, theta_e is not wrapped): V must be
        positive definite and proper in (x_e, y_e, theta_e) in R^3, so ``1 - cos(theta_e)`` (a second zero
        at theta_e = 2 pi) and ``theta^2/(1 + theta^2)`` (bounded) fail. ``"circle"``: theta_e in (-pi, pi]
        (the classical local statement of the baselines), properness in e_xy only.

    A failure carries its reason and, where one exists, a state with V <= 0 (50 digits) or the finite limit;
    what SymPy cannot decide and the probes do not refute is "checked numerically".
    """
    from .claims import NUMERIC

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


def _undefined_when_aligned(law, exact_law):
    """A state on the plane theta_e = 0 where the law that runs is undefined, or None.

    The sinc rewrite excludes theta_e = 0; a law written ``sin(theta_e)/theta_e`` is 0/0 there, so the closed
    loop, dV/dt and (25) do not exist for an aligned robot (the paper's sinc(0) = 1 is a side condition of
    (20)). Refuted only when both the exact law (SymPy: NaN or a pole at theta_e = 0) and the NumPy law (a
    non-finite output at the point) say so.
    """
    import numpy as np

    from toolkit.model.ops import NUMPY

    x, y, th = SYM.errors
    v_r, w_r = SYM.refs
    point = {
        x: sp.Rational(1, 10),
        y: sp.Rational(1, 10),
        th: sp.Integer(0),
        v_r: sp.Rational(1, 20),
        w_r: sp.Rational(1, 10),
    }
    try:
        exact_out = exact_law(x, y, th, v_r, w_r, ops=SYMPY)
        bad = [
            k for k, e in zip(("v", "omega"), exact_out) if sp.sympify(e).subs(point).has(sp.nan, sp.zoo, sp.oo, -sp.oo)
        ]
    except Exception:  # the exact law cannot be evaluated there: nothing shown
        return None
    if not bad:
        return None
    with np.errstate(all="ignore"):
        try:
            out = law(*(np.float64(float(point[s])) for s in (x, y, th, v_r, w_r)), ops=NUMPY)
        except (ZeroDivisionError, FloatingPointError):
            out = (np.nan, np.nan)
    if all(np.isfinite(np.asarray(o, dtype=float)).all() for o in out):
        return None
    return {**{str(s): float(v) for s, v in point.items()}, "undefined": bad}


def _decide_law_identity(expr, law, exact_law):
    """:func:`decide_zero` with theta_e = 0 checked, then, where that stays numeric, the law itself on the plane
    theta_e = 0: ``(status, residual, point, undefined)``. A law undefined there refutes, ``point`` its state."""
    status, residual, point = decide_zero(expr, at_zero=(SYM.theta_e,))
    undefined = _undefined_when_aligned(law, exact_law) if status == "numeric" else None
    if undefined is not None:
        status, point = "refuted", undefined
    return status, residual, point, undefined


def _law_identity_note(status, undefined, claim, what, wrong):
    """The note of (20) or (25): the law undefined at theta_e = 0, or how the identity was decided."""
    if undefined is None:
        return _identity_note(status, what, wrong)
    return (
        f"The law is undefined at theta_e = 0: {' and '.join(undefined['undefined'])} is 0/0 (NaN) at (x_e, y_e, "
        f"theta_e) = ({undefined['x_e']:g}, {undefined['y_e']:g}, 0), in the exact law and in the NumPy law that "
        f"runs, so {claim} fails for every aligned robot. Write sinc(theta_e) (value 1 at 0, (15b)), not "
        "sin(theta_e)/theta_e."
    )


def claim_dissipation(controller, subject: str) -> Claim:
    """(20): dV/dt along (4) + the controller equals the claimed sum of sector terms, exactly."""
    law, controller = controller, exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        V = controller.lyapunov(x, y, th, ops=SYMPY)
        _, rates = closed_loop_rates(controller)
        dV = sum(sp.diff(V, e) * r for e, r in zip(SYM.errors, rates))
        terms = controller.dissipation(x, y, th, v_r, w_r, ops=SYMPY)
        claimed = sp.Add(*[t.value() for t in terms])
        status, residual, point, undefined = _decide_law_identity(dV - claimed, law, controller)
        ok = status == "proved"
    return Claim(
        id=f"{subject}/eq20",
        equation="(20)",
        subject=subject,
        title="dV/dt along the closed loop equals the claimed dissipation, exactly",
        statement=(
            r"\dot V = \nabla V \cdot f_{(4)}(e, v^*, \omega^*) = -\frac{k_y k_{xy} x_e \phi_{k_x,c_x}(c_x x_e)}"
            r"{\sqrt{1 + (k_{xy}x_e)^2 + (k_{xy}y_e)^2}} - \theta_e \phi_{k_\theta,c_\theta}(c_\theta\theta_e)"
        ),
        hypotheses=(r"\text{property (5)}", r"\frac{\sin\theta_e}{\theta_e}\big|_{\theta_e=0} = 1"),
        verdict=_IDENTITY[status],
        formula=sp.Eq(sp.Symbol("dV/dt"), claimed),
        residual=None if ok else residual,
        counterexample=point,
        note=_law_identity_note(status, undefined, "(20)", "dV/dt - claim", "the control law and the proof disagree"),
        seconds=w.seconds,
    )


def claim_dissipation_sign(controller, subject: str, proved_families=None, members=None) -> Claim:
    """(20), last step: each claimed term ``-w z phi(z)`` is <= 0.

    ``w >= 0``: proved by SymPy's assumptions, or under the term's declared hypothesis (a SymPy
    relation or a vocabulary string of :mod:`toolkit.controllers.hypotheses`), which must be consistent with the
    domain R and is either proved from it or listed as an assumption. A weight SymPy finds negative
    fails whatever the hypothesis says. ``z phi(z) >= 0``: ``phi = r sigma`` with ``sigma`` in S,
    decided for the expression of ``sigma`` (``proved_families`` is ignored: names prove nothing),
    and ``r > 0`` proved on R or stated as the hypothesis on the references.
    """
    from toolkit.controllers.hypotheses import as_relation, tex
    from toolkit.errors import ParameterError

    from .bounds import Region, _fast_sign
    from .claims import combine, prove_negative

    if members is None:
        from .functions import membership as members
    controller = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        terms = controller.dissipation(x, y, th, v_r, w_r, ops=SYMPY)
        region = Region(controller.v_max, controller.omega_max)
        rows, hyps, failed, verdicts = [], [], [], []
        for t in terms:
            weight = exact(t.weight)
            why = ""
            if prove_nonnegative(weight):
                weight_ok = True
            elif _fast_sign(weight, "is_negative") is True or prove_negative(weight):
                weight_ok, why = False, "weight < 0 (SymPy's sign analysis), whatever the hypothesis"
            else:
                weight_ok, why = _weight_under_hypothesis(weight, t, region, hyps, as_relation, ParameterError)
            sector_ok = True
            w_ = sp.Dummy("w", real=True)
            val = sp.sympify(t.phi(w_))
            if sp.expand(val - w_) != 0:
                from .bounds import unit_shape

                scale = exact(t.scale) if t.scale is not None else sp.Integer(1)
                sigma = unit_shape(val, scale, w_)
                m = members(sigma, w_, name=str(getattr(t, "sector", "sigma")))
                verdicts.append(m.verdict)
                if m.verdict == FAILS:
                    shape = sp.sstr(sigma.subs(w_, sp.Symbol("z")))
                    sector_ok, why = False, why or f"its unit shape {shape} is not in S"
                status, _, _ = region.decide(scale, strict=True)
                if status != "proved":
                    if region.numeric and region.somewhere(scale) is False:
                        sector_ok, why = False, why or "its saturation level r is <= 0 for every reference in R"
                    else:
                        hyps.append(tex(sp.StrictGreaterThan(scale, 0)))
            rows.append((t.label, weight_ok, sector_ok, why))
            if not (weight_ok and sector_ok):
                failed.append(f"{t.label}: {why}")
        ok = not failed
        verdict = FAILS if not ok else combine(ASSUMED if hyps else HOLDS, *verdicts)
    return Claim(
        id=f"{subject}/eq20-sign",
        equation="(20), (9)",
        subject=subject,
        title="Each term of dV/dt is <= 0: a nonnegative weight times z phi(z) of a function in S",
        statement=r"-w\, z\, \phi(z) \le 0 \text{ for } w \ge 0,\ \phi = r\sigma,\ \sigma \in \mathcal{S},\ r > 0",
        hypotheses=tuple(dict.fromkeys(hyps)),
        verdict=verdict,
        formula=sp.Tuple(*[exact(t.weight) for t in terms]),
        counterexample=None if ok else {"failed": failed},
        note="Weights decided by SymPy's assumptions (a declared hypothesis must be a relation, consistent with "
        "R, and is proved from R or listed); sector terms by the S-membership of each unit shape's expression; "
        "the saturation levels k_x, k_theta positive on R or, where a schedule is positive only on part of R, "
        "by the hypothesis on the references that the pre-run and online checks enforce.",
        seconds=w.seconds,
    )


def _weight_under_hypothesis(weight, term, region, hyps, as_relation, ParameterError):
    """``(ok, why)``: is ``weight >= 0`` under the term's declared hypothesis? Appends it to ``hyps`` if assumed."""
    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF, tex

    h = getattr(term, "hypothesis", "")
    if h is None or (isinstance(h, str) and not h):
        return False, "weight not proved >= 0 and no hypothesis declared"
    try:
        rels = [as_relation(one, f"{term.label}.hypothesis") for one in (h if isinstance(h, (tuple, list)) else (h,))]
    except ParameterError as exc:
        return False, f"refused: {exc}"
    sub = {}
    for rel in rels:
        if rel is sp.false:
            return False, "the hypothesis is false"
        if rel is sp.true:
            continue
        if {s_.name for s_ in rel.free_symbols} & {"x_e", "y_e", "theta_e"}:
            return False, f"refused: {sp.sstr(rel)} restricts the state; Theorem 1 is global (references only)"
        gap = rel.gts - rel.lts
        status, _, _ = region.decide(-gap, strict=True)  # -gap > 0 on all of R: the hypothesis never holds
        # never true on R (proved), or nowhere true with room on a grid of R: it contradicts the domain
        if status == "proved" or (region.numeric and region.somewhere(gap) is False):
            return False, f"the hypothesis {sp.sstr(rel)} contradicts the domain R"
        syms = [s_ for s_ in (V_REF, OMEGA_REF) if rel.has(s_)]
        if len(syms) != 1:
            return False, f"the hypothesis {sp.sstr(rel)} is not a bound on one reference"
        s_ = syms[0]
        sol = sp.solve(sp.Eq(gap, 0), s_)
        if len(sol) != 1 or sp.diff(gap, s_).is_number is False or sp.diff(gap, s_) == 0:
            return False, f"the hypothesis {sp.sstr(rel)} is not affine in {s_}"
        d = sp.diff(gap, s_)
        t_ = sp.Symbol("t_", nonnegative=True)
        sub[s_] = sol[0] + (t_ if d.is_positive else -t_)
        status, _, _ = region.decide(gap)
        if status != "proved":
            hyps.append(tex(rel))
    if prove_nonnegative(weight.xreplace(sub)):
        return True, ""
    return False, "weight not proved >= 0 under the declared hypothesis"


def _is_kostic_like(controller) -> bool:
    from toolkit.controllers.base import Form15

    return isinstance(controller, Form15)


def claim_theta_equation(controller, subject: str) -> Claim:
    """(25): the closed-loop theta_e equation, and whether it depends on omega_ref."""
    law, controller = controller, exact_controller(controller)
    if not _is_kostic_like(controller):
        return not_applicable(subject, "eq25", "(25)", not_form15(controller))
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        _, rates = closed_loop_rates(controller)
        c = controller
        _, k_th = c.gains(v_r, w_r, ops=SYMPY)
        root = sp.sqrt(1 + (c.k_xy * x) ** 2 + (c.k_xy * y) ** 2)
        paper = -c.saturation_theta(k_th, c.c_theta * th, SYMPY) - c.k_y * c.k_xy * y * v_r / root * sp.sinc(th)
        status, residual, point, undefined = _decide_law_identity(rates[2] - paper, law, controller)
        ok = status == "proved"
        depends = sp.diff(canonical(rates[2]), w_r) != 0
        constant_k_theta = isinstance(getattr(c, "k_theta", None), ConstantGain)
    verdict = _IDENTITY[status] if not ok else (CONDITIONAL if depends else HOLDS)
    first = _law_identity_note(
        status, undefined, "(25)", "the theta_e rate - (25)", "the code's theta_e equation is not (25)"
    )
    note = (first + " ") + (
        "It depends on omega_ref through the scheduled k_theta(t) = omega_max - |omega_ref| - k_y|v_ref|: "
        "the paper's remark that (25) does not depend on omega_ref holds for a constant k_theta only. With "
        "this schedule a jump of omega_ref (a line/arc knot) makes k_theta(t), hence phi_theta, jump, so the "
        "uniform continuity used by Lemma 1 and Barbalat's lemma holds piecewise, between the knots."
        if depends
        else "It does not depend on omega_ref, so case 1 needs no uniform continuity of omega_ref."
    )
    return Claim(
        id=f"{subject}/eq25",
        equation="(25)",
        subject=subject,
        title="The closed-loop theta_e equation (25), derived from the code",
        statement=(
            r"\dot\theta_e = -\phi_{k_\theta,c_\theta}(c_\theta\theta_e) - \frac{k_y k_{xy} y_e v_{\mathrm{ref}}}"
            r"{\sqrt{1+(k_{xy}x_e)^2+(k_{xy}y_e)^2}}\frac{\sin\theta_e}{\theta_e}"
        ),
        hypotheses=()
        if not depends
        else (r"k_\theta \text{ constant, or } \omega_{\mathrm{ref}} \text{ uniformly continuous}",),
        verdict=verdict,
        formula=sp.Eq(sp.Symbol("dtheta_e/dt"), rates[2]),
        residual=None if ok else residual,
        counterexample=point,
        note=note,
        seconds=w.seconds,
        numbers={"depends_on_omega_ref": bool(depends), "constant_k_theta": constant_k_theta},
    )


def claim_x_equation(controller, subject: str) -> Claim:
    """(27): with v_ref = 0 the x_e equation is -phi_x + y_e (omega_ref + phi_theta)."""
    controller = exact_controller(controller)
    if not _is_kostic_like(controller):
        return not_applicable(subject, "eq27", "(27)", not_form15(controller))
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        _, rates = closed_loop_rates(controller)
        c = controller
        k_x, k_th = c.gains(0, w_r, ops=SYMPY)
        paper = -c.saturation_x(k_x, c.c_x * x, SYMPY) + y * (w_r + c.saturation_theta(k_th, c.c_theta * th, SYMPY))
        status, residual, point = decide_zero(rates[0].subs(v_r, 0) - paper, at_zero=(th,))
        ok = status == "proved"
    return Claim(
        id=f"{subject}/eq27",
        equation="(27)",
        subject=subject,
        title="With v_ref -> 0 the x_e equation is (27), derived from the code",
        statement=r"\dot x_e\big|_{v_{\mathrm{ref}}=0} = -\phi_{k_x,c_x}(c_x x_e) + "
        r"y_e\big(\omega_{\mathrm{ref}} + \phi_{k_\theta,c_\theta}(c_\theta\theta_e)\big)",
        verdict=_IDENTITY[status],
        formula=sp.Eq(sp.Symbol("dx_e/dt"), rates[0].subs(v_r, 0)),
        residual=None if ok else residual,
        counterexample=point,
        note="Lemma 1 applied to (27) with (23) gives y_e omega_ref -> 0; this needs omega_ref uniformly "
        "continuous and bounded away from 0 (case 2, as the pre-run check classifies it).",
        seconds=w.seconds,
    )


def claim_limit_facts(controller, subject: str) -> Claim:
    """The algebraic facts behind (22)-(24), from the code: zero sets, and (23)'s uniform positivity.

    - ``x_e phi_x(c_x x_e) = 0`` only at ``x_e = 0`` and ``theta_e phi_theta(c_theta theta_e) = 0`` only at
      ``theta_e = 0`` (the dissipation terms of the code, with the saturation level a positive symbol);
    - the y_e term of (26), taken from the code's omega at ``x_e = theta_e = 0`` minus ``omega_ref``, vanishes
      only at ``y_e = 0`` when ``v_ref != 0``;
    - (23) needs ``k_x(t)`` and ``k_theta(t)`` uniformly positive (``inf_t > 0``): for constant gains this is
      (18a); for schedules it is a hypothesis on the references, checked before and during a run.
    """
    controller = exact_controller(controller)
    if not _is_kostic_like(controller):
        return not_applicable(subject, "eq22-24", "(22)-(24)", not_form15(controller))
    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF

    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_pos = sp.Symbol("v_ref", positive=True)
        c = controller
        r_ = sp.Symbol("r", positive=True)
        zero = {}
        for var, sat, cc in ((x, c.saturation_x, c.c_x), (th, c.saturation_theta, c.c_theta)):
            prod = exact(var * sat(r_, cc * var, SYMPY))
            try:
                zero[str(var)] = sp.solveset(sp.Eq(prod, 0), var, sp.S.Reals)
            except Exception:  # solveset cannot: undecided, not proved
                zero[str(var)] = None
        _, om = c(x, y, th, V_REF, OMEGA_REF, ops=SYMPY)
        term26 = exact(sp.sympify(om).subs({x: 0, th: 0}) - OMEGA_REF).subs(V_REF, v_pos)
        try:
            zero["y_e (26)"] = sp.solveset(sp.Eq(term26, 0), y, sp.S.Reals)
        except Exception:
            zero["y_e (26)"] = None
        k_x, k_th = c.gains(V_REF, OMEGA_REF, ops=SYMPY)
        constant = not (sp.sympify(k_x).has(V_REF, OMEGA_REF) or sp.sympify(k_th).has(V_REF, OMEGA_REF))
        ok = all(z == sp.FiniteSet(0) for z in zero.values())
    hyps = [r"v_{\mathrm{ref}} \ne 0 \text{ (case 1, for (26))}"]
    if not constant:
        hyps.append(r"\inf_t k_x(t) > 0,\ \inf_t k_\theta(t) > 0 \text{ (for (23))}")
    verdict = FAILS if not ok else (ASSUMED if not constant else HOLDS)
    return Claim(
        id=f"{subject}/eq22-24",
        equation="(22)-(24)",
        subject=subject,
        title="The zero sets used by the limit arguments (from the code), and (23)'s uniformly positive levels",
        statement=(
            r"x_e\phi_{k_x,c_x}(c_x x_e) = 0 \Leftrightarrow x_e = 0;\quad \theta_e\phi_{k_\theta,c_\theta}"
            r"(c_\theta\theta_e) = 0 \Leftrightarrow \theta_e = 0;\quad \omega^*|_{x_e=\theta_e=0} - "
            r"\omega_{\mathrm{ref}} = 0,\ v_{\mathrm{ref}} \ne 0 \Leftrightarrow y_e = 0"
        ),
        hypotheses=tuple(hyps),
        verdict=verdict,
        formula=sp.Eq(sp.Symbol("omega*(0, y_e, 0) - omega_ref"), term26),
        counterexample=None if ok else {k: str(v) for k, v in zero.items()},
        numbers={"zero_sets": {k: str(v) for k, v in zero.items()}, "constant_gains": constant},
        note=(
            "The limit steps themselves are analysis, stated here in words. (21): V is nonincreasing and "
            "bounded below, so the integral of -dV/dt is finite and x_e phi_x, theta_e phi_theta are in L1. "
            "Barbalat's lemma gives (22) where they are uniformly continuous (between the knots of the references "
            "if k_theta(t) is scheduled on omega_ref). (23) follows from the x_e and theta_e zero sets only if the "
            "levels k_x(t), k_theta(t) stay above a positive constant: "
            + (
                "they are constants (18a)."
                if constant
                else "with these schedules that is a hypothesis on the references (|v_ref| and |omega_ref| + "
                "k_y|v_ref| "
                "bounded away from their limits), checked by the pre-run check as min k_x, min k_theta > 0."
            )
            + " In case 1, Lemma 1 on (25) gives (26); with (17), (23) and v_ref != 0 the y_e zero set gives (24). "
            "In case 2, Lemma 1 on (27) gives y_e omega_ref -> 0, and omega_ref bounded away from 0 gives (24)."
        ),
        seconds=w.seconds,
    )
