"""Claims of the proof of Theorem 1 about a controller: (19), (20), (25), (27) and the limit facts.

Every expression comes from the controller's own code evaluated with the
SymPy backend: ``controller(...)`` for the law, ``controller.lyapunov`` for V,
``controller.dissipation`` for the claimed right-hand side of dV/dt. The
derivations work for any object with that protocol (the baselines too).
"""

from __future__ import annotations

import dataclasses

import sympy as sp

from toolkit.controllers.base import ConstantGain
from toolkit.ops import SYMPY
from toolkit.unicycle import error_dynamics

from .claims import (CONDITIONAL, FAILS, HOLDS, SKIPPED, SYM, Claim, Stopwatch, canonical, exact, exact_controller,
                     is_identically_zero, prove_nonnegative, prove_positive)

__all__ = ["claim_lyapunov_candidate", "claim_dissipation", "claim_dissipation_sign", "claim_theta_equation",
           "claim_x_equation", "claim_limit_facts", "closed_loop_rates"]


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
    """True when f(0) = 0 and f > 0 on ``interval`` minus 0.

    Route A: f' > 0 right of 0 and f' < 0 left of 0 (decided with a positive
    symbol u standing for |var|). Route B: the only zero in ``interval`` is 0
    (solveset) and f is positive at one probe on each side (continuity).
    """
    f = sp.sympify(f)
    if sp.simplify(f.subs(var, 0)) != 0:
        return False
    u = sp.Symbol("u_", positive=True)
    d = sp.diff(f, var)
    right = prove_positive(d.subs(var, u))
    left = interval.inf >= 0 or prove_positive(-d.subs(var, -u))
    if right and left:
        return True
    try:
        zeros = sp.solveset(sp.Eq(f, 0), var, interval)
    except Exception:
        return False
    if zeros != sp.FiniteSet(0):
        return False
    for p in probes:
        val = f.subs(var, p)
        if not (prove_positive(val) or (not val.free_symbols and bool(val.evalf() > 0))):
            return False
    return True


def claim_lyapunov_candidate(controller, subject: str) -> Claim:
    """(19): V(0) = 0, V > 0 elsewhere, V proper (radially unbounded in e_xy)."""
    controller = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        V = exact(controller.lyapunov(x, y, th, ops=SYMPY))
        at0 = sp.simplify(V.subs({x: 0, y: 0, th: 0}))
        xy_terms, th_terms, consts = [], [], []
        mixed = False
        for term in sp.Add.make_args(sp.expand(V, deep=False)):
            fs = term.free_symbols & {x, y, th}
            if th in fs and fs & {x, y}:
                mixed = True
            (consts if not fs else th_terms if th in fs else xy_terms).append(term)
        # A constant belongs to the part it cancels at the origin, e.g. 1/K_y in (1 - cos theta)/K_y.
        c = sp.Add(*consts)
        if sp.simplify(sp.Add(*th_terms).subs(th, 0) + c) == 0 and consts:
            th_terms += consts
        else:
            xy_terms += consts
        rho = sp.Symbol("rho", nonnegative=True)
        V_xy = _rho_part(sp.Add(*xy_terms), rho) if not mixed else None
        V_th = sp.Add(*th_terms)
        checks = {"V(0) = 0": at0 == 0, "V separates into a part in |e_xy|^2 and a part in theta_e": V_xy is not None}
        if V_xy is not None:
            checks["V_xy(rho) > 0 for rho > 0, = 0 at 0"] = _single_zero_at_origin(
                V_xy, rho, sp.Interval(0, sp.oo), [sp.Integer(1)])
            checks["V_xy -> oo as |e_xy| -> oo (proper)"] = sp.limit(V_xy, rho, sp.oo) == sp.oo
            checks["V_theta > 0 on (-pi, pi] minus 0, = 0 at 0"] = _single_zero_at_origin(
                V_th, th, sp.Interval.Lopen(-sp.pi, sp.pi), [sp.Integer(-1), sp.Integer(1)])
        proper_theta = sp.limit(V_th, th, sp.oo) == sp.oo
        ok = all(checks.values())
    failed = [k for k, v in checks.items() if not v]
    return Claim(
        id=f"{subject}/eq19", equation="(19)", subject=subject,
        title="The Lyapunov candidate V is zero at the origin, positive elsewhere and proper",
        statement=r"V(0) = 0,\quad V > 0 \text{ for } (e_{xy}, \theta_e) \ne 0,\quad V \to \infty \text{ as } |e_{xy}| \to \infty",
        hypotheses=(r"\theta_e \in (-\pi, \pi]",),
        verdict=HOLDS if ok else FAILS, formula=sp.Eq(sp.Symbol("V"), V),
        counterexample=None if ok else {"failed": failed},
        note=("V splits as V_xy(|e_xy|^2) + V_theta(theta_e); each has a single zero at 0 (solveset) and is "
              "positive at a probe, hence positive away from 0 by continuity. "
              + ("V_theta is also unbounded in theta_e, so V is proper on R^3."
                 if proper_theta else "V_theta is bounded, so V is proper only on the wrapped domain theta_e in (-pi, pi].")),
        seconds=w.seconds,
    )


def claim_dissipation(controller, subject: str) -> Claim:
    """(20): dV/dt along (4) + the controller equals the claimed sum of sector terms, exactly."""
    controller = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        V = controller.lyapunov(x, y, th, ops=SYMPY)
        _, rates = closed_loop_rates(controller)
        dV = sum(sp.diff(V, e) * r for e, r in zip(SYM.errors, rates))
        terms = controller.dissipation(x, y, th, v_r, w_r, ops=SYMPY)
        claimed = sp.Add(*[t.value() for t in terms])
        ok, residual = is_identically_zero(dV - claimed, at_zero=(th,))
    return Claim(
        id=f"{subject}/eq20", equation="(20)", subject=subject,
        title="dV/dt along the closed loop equals the claimed dissipation, exactly",
        statement=(r"\dot V = \nabla V \cdot f_{(4)}(e, v^*, \omega^*) = -\frac{k_y k_{xy} x_e \phi_{k_x,c_x}(c_x x_e)}"
                   r"{\sqrt{1 + (k_{xy}x_e)^2 + (k_{xy}y_e)^2}} - \theta_e \phi_{k_\theta,c_\theta}(c_\theta\theta_e)"),
        hypotheses=(r"\text{property (5)}", r"\frac{\sin\theta_e}{\theta_e}\big|_{\theta_e=0} = 1"),
        verdict=HOLDS if ok else FAILS, formula=sp.Eq(sp.Symbol("dV/dt"), claimed),
        residual=None if ok else residual,
        note="Canonical form: each sqrt(A) a positive symbol of expand(A), sinc(t) = sin(t)/t with t = 0 "
             "checked apart; the residual dV/dt - claim expands to 0." if ok else
             "The residual dV/dt - claim does not vanish: the control law and the proof disagree.",
        seconds=w.seconds,
    )


def claim_dissipation_sign(controller, subject: str, proved_families: dict) -> Claim:
    """(20), last step: each claimed term is <= 0 (weight >= 0, sector function, positive scale)."""
    controller = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        terms = controller.dissipation(x, y, th, v_r, w_r, ops=SYMPY)
        rows, hyps, ok = [], [], True
        for t in terms:
            weight_ok = prove_nonnegative(t.weight)
            hyp = getattr(t, "hypothesis", "")
            if not weight_ok and hyp:  # nonnegative exactly under the stated hypothesis
                weight_ok = True
                hyps.append(hyp)
            if t.sector == "square":
                sector_ok = prove_nonnegative(sp.expand(t.z * t.phi(t.z)))
            else:
                sector_ok = proved_families.get(t.sector, False)
            scale = getattr(t, "scale", None)
            if scale is not None and not prove_positive(scale):
                # Not positive for every reference: it is the hypothesis (18b)/(18c), strict.
                hyps.append(sp.latex(sp.StrictGreaterThan(scale, 0)))
            rows.append((t.label, weight_ok, sector_ok))
            ok = ok and weight_ok and sector_ok
        verdict = (CONDITIONAL if hyps else HOLDS) if ok else FAILS
    failed = [label for label, a, b in rows if not (a and b)]
    return Claim(
        id=f"{subject}/eq20-sign", equation="(20), (9)", subject=subject,
        title="Each term of dV/dt is <= 0: a nonnegative weight times z phi(z) of a sector function",
        statement=r"-w\, z\, \phi(z) \le 0 \text{ for } w \ge 0,\ \phi \in \mathcal{S}_{r,k},\ r > 0",
        hypotheses=tuple(dict.fromkeys(hyps)),
        verdict=verdict, formula=sp.Tuple(*[t.weight for t in terms]),
        counterexample=None if ok else {"failed": failed},
        note="Weights decided by SymPy's assumptions; sector terms by the family's S-membership claim; "
             "the saturation scales k_x, k_theta are positive exactly under (18b), (18c) with strict inequality.",
        seconds=w.seconds,
    )


def _is_kostic_like(controller) -> bool:
    return all(hasattr(controller, a) for a in ("k_y", "k_xy", "c_x", "c_theta", "saturation_x",
                                                 "saturation_theta", "gains"))


def claim_theta_equation(controller, subject: str) -> Claim:
    """(25): the closed-loop theta_e equation, and whether it depends on omega_ref."""
    controller = exact_controller(controller)
    if not _is_kostic_like(controller):
        return _skipped(subject, "eq25", "(25)", "the controller is not of the form (15)")
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        _, rates = closed_loop_rates(controller)
        c = controller
        _, k_th = c.gains(v_r, w_r, ops=SYMPY)
        root = sp.sqrt(1 + (c.k_xy * x) ** 2 + (c.k_xy * y) ** 2)
        paper = -c.saturation_theta(k_th, c.c_theta * th, SYMPY) - c.k_y * c.k_xy * y * v_r / root * sp.sinc(th)
        ok, residual = is_identically_zero(rates[2] - paper, at_zero=(th,))
        depends = sp.diff(canonical(rates[2]), w_r) != 0
        constant_k_theta = isinstance(getattr(c, "k_theta", None), ConstantGain)
    verdict = FAILS if not ok else (CONDITIONAL if depends else HOLDS)
    note = ("(25) holds exactly. " + (
        "It depends on omega_ref through the scheduled k_theta(t) = omega_max - |omega_ref| - k_y|v_ref|: "
        "the paper's remark that (25) does not depend on omega_ref holds for a constant k_theta only. With "
        "this schedule a jump of omega_ref (a line/arc knot) makes k_theta(t), hence phi_theta, jump, so the "
        "uniform continuity used by Lemma 1 and Barbalat's lemma holds piecewise, between the knots."
        if depends else "It does not depend on omega_ref, so case 1 needs no uniform continuity of omega_ref."))
    return Claim(
        id=f"{subject}/eq25", equation="(25)", subject=subject,
        title="The closed-loop theta_e equation (25), derived from the code",
        statement=(r"\dot\theta_e = -\phi_{k_\theta,c_\theta}(c_\theta\theta_e) - \frac{k_y k_{xy} y_e v_{\mathrm{ref}}}"
                   r"{\sqrt{1+(k_{xy}x_e)^2+(k_{xy}y_e)^2}}\frac{\sin\theta_e}{\theta_e}"),
        hypotheses=() if not depends else (r"k_\theta \text{ constant, or } \omega_{\mathrm{ref}} \text{ uniformly continuous}",),
        verdict=verdict, formula=sp.Eq(sp.Symbol("dtheta_e/dt"), rates[2]),
        residual=None if ok else residual, note=note, seconds=w.seconds,
        numbers={"depends_on_omega_ref": bool(depends), "constant_k_theta": constant_k_theta},
    )


def claim_x_equation(controller, subject: str) -> Claim:
    """(27): with v_ref = 0 the x_e equation is -phi_x + y_e (omega_ref + phi_theta)."""
    controller = exact_controller(controller)
    if not _is_kostic_like(controller):
        return _skipped(subject, "eq27", "(27)", "the controller is not of the form (15)")
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        _, rates = closed_loop_rates(controller)
        c = controller
        k_x, k_th = c.gains(0, w_r, ops=SYMPY)
        paper = -c.saturation_x(k_x, c.c_x * x, SYMPY) + y * (w_r + c.saturation_theta(k_th, c.c_theta * th, SYMPY))
        ok, residual = is_identically_zero(rates[0].subs(v_r, 0) - paper, at_zero=(th,))
    return Claim(
        id=f"{subject}/eq27", equation="(27)", subject=subject,
        title="With v_ref -> 0 the x_e equation is (27), derived from the code",
        statement=r"\dot x_e\big|_{v_{\mathrm{ref}}=0} = -\phi_{k_x,c_x}(c_x x_e) + y_e\big(\omega_{\mathrm{ref}} + \phi_{k_\theta,c_\theta}(c_\theta\theta_e)\big)",
        verdict=HOLDS if ok else FAILS, formula=sp.Eq(sp.Symbol("dx_e/dt"), rates[0].subs(v_r, 0)),
        residual=None if ok else residual,
        note="Lemma 1 applied to (27) with (23) gives y_e omega_ref -> 0; this needs omega_ref uniformly "
             "continuous and bounded away from 0 (case 2).",
        seconds=w.seconds,
    )


def claim_limit_facts(controller, subject: str) -> Claim:
    """The algebraic facts behind (22)-(24): the zero sets the limit arguments use."""
    controller = exact_controller(controller)
    if not _is_kostic_like(controller):
        return _skipped(subject, "eq22-24", "(22)-(24)", "the controller is not of the form (15)")
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r = sp.Symbol("v_ref", positive=True)
        c = controller
        kx = sp.Symbol("k_x", positive=True)
        sx = c.saturation_x(kx, c.c_x * x, SYMPY)
        zero_x = sp.solveset(sp.Eq(x * sx, 0), x, sp.S.Reals)
        term26 = (c.k_y * c.k_xy * y * v_r / sp.sqrt(1 + (c.k_xy * y) ** 2)).subs(th, 0)
        zero_y = sp.solveset(sp.Eq(term26, 0), y, sp.S.Reals)
        ok = zero_x == sp.FiniteSet(0) and zero_y == sp.FiniteSet(0)
    return Claim(
        id=f"{subject}/eq22-24", equation="(22)-(24)", subject=subject,
        title="The zero sets used by the limit arguments: x_e phi_x = 0 only at 0; (26) at x_e = theta_e = 0 only at y_e = 0",
        statement=(r"x_e\phi_{k_x,c_x}(c_x x_e) = 0 \Leftrightarrow x_e = 0;\quad "
                   r"\frac{k_y k_{xy} y_e v_{\mathrm{ref}}}{\sqrt{1+(k_{xy}y_e)^2}} = 0,\ v_{\mathrm{ref}} \ne 0 \Leftrightarrow y_e = 0"),
        hypotheses=(r"v_{\mathrm{ref}} \ne 0 \text{ (case 1)}", r"k_x > 0"),
        verdict=HOLDS if ok else FAILS,
        counterexample=None if ok else {"x_e zeros": str(zero_x), "y_e zeros": str(zero_y)},
        note=("The limit steps themselves are analysis, stated here in words. (21): V is nonincreasing and "
              "bounded below, so the integral of -dV/dt is finite and x_e phi_x, theta_e phi_theta are in L1. "
              "They are uniformly continuous (the errors solve (4) with bounded, uniformly continuous inputs), "
              "so Barbalat's lemma gives (22), and the zero set above gives (23). In case 1, Lemma 1 on (25) "
              "gives (26); with (17), (23) and v_ref != 0 the zero set of (26) gives (24). In case 2, Lemma 1 on "
              "(27) gives y_e omega_ref -> 0, and omega_ref != 0 gives (24)."),
        seconds=w.seconds,
    )


def _skipped(subject, cid, eq, why) -> Claim:
    return Claim(id=f"{subject}/{cid}", equation=eq, subject=subject, title=f"{eq} (not applicable)",
                 statement="", verdict=SKIPPED, note=why)


def symbolic_gains_variant(controller):
    """The controller with constant symbolic gains k_x, k_theta (for the bound derivation), or None."""
    if not dataclasses.is_dataclass(controller) or not _is_kostic_like(controller):
        return None
    kx, kth = sp.Symbol("k_x", positive=True), sp.Symbol("k_theta", positive=True)
    try:
        return dataclasses.replace(controller, k_x=ConstantGain(kx), k_theta=ConstantGain(kth)), kx, kth
    except Exception:
        return None


__all__ += ["symbolic_gains_variant"]
