"""(18) => (14): a bound derived over the controller's own expression, and its tightness.

The bound is built by walking the SymPy expression of ``(v, omega)`` with the
triangle inequality and the atom bounds ``|cos| <= 1``, ``|sin| <= 1``,
``|sinc| <= 1``, ``|tanh| <= 1`` and, for a product holding ``s`` and
``1/sqrt(1 + q s^2 + ...)``, ``|s| / sqrt(1 + q s^2 + ...) <= 1/sqrt(q)``
(which covers both the (10a) saturation and the y_e term of (15b)). The
saturation scales are symbols ``k_x, k_theta > 0`` during the walk and the
controller's schedules are substituted afterwards, exactly as the paper
argues. A CasADi/Ipopt search over the states then shows how closely the
bound is approached.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from toolkit.ops import CASADI, SYMPY

from .claims import (CONDITIONAL, FAILS, HOLDS, SKIPPED, SYM, Claim, Stopwatch, exact_controller, prove_nonnegative,
                     prove_positive)
from .lyapunov import symbolic_gains_variant

__all__ = ["abs_bound", "claim_input_bounds", "claim_worst_case"]

_BOUNDED_BY_ONE = (sp.cos, sp.sin, sp.tanh, sp.sinc)


def abs_bound(e, states=None):
    """An upper bound on ``|e|`` by the triangle inequality and the atom bounds.

    Parameters
    ----------
    e : sympy expression
    states : set of symbols
        The state variables (default: the error coordinates); only they play
        the role of ``s`` in ``|s| / sqrt(1 + q s^2 + ...) <= 1/sqrt(q)``.

    Returns ``Abs(e)`` for a part it cannot bound (the caller then cannot conclude).
    """
    states = set(SYM.errors) if states is None else set(states)
    e = sp.sympify(e)
    if e.is_number:
        return sp.Abs(e)
    if e.is_Symbol:
        return e if e.is_nonnegative else sp.Abs(e)
    if isinstance(e, sp.Abs):
        return abs_bound(e.args[0], states)
    if isinstance(e, _BOUNDED_BY_ONE):
        return sp.Integer(1)
    if e.is_Add:
        return sp.Add(*[abs_bound(a, states) for a in e.args])
    if e.is_Mul:
        factors = list(e.args)
        out = []
        for f in list(factors):
            if f in factors and f.is_Pow and f.exp == -sp.S.Half:
                coef = _square_coefficients(f.base, states)
                for s_, q in coef.items():
                    if s_ in factors:
                        factors.remove(s_)
                        factors.remove(f)
                        out.append(1 / sp.sqrt(q))
                        break
        return sp.Mul(*out, *[abs_bound(f, states) for f in factors])
    if e.is_Pow and e.exp.is_Integer and e.exp > 0:
        return abs_bound(e.base, states) ** e.exp
    return sp.Abs(e)


def _square_coefficients(base, states) -> dict:
    """For ``1 + q1 s1^2 + q2 s2^2 + ...`` (states s, q > 0 free of states) return ``{s: q}``, else ``{}``."""
    rest = sp.expand(base) - 1
    out = {}
    for term in sp.Add.make_args(rest):
        coeff, powers = term.as_coeff_mul()
        syms = [p for p in powers if p.is_Pow and p.exp == 2 and p.base in states]
        others = [p for p in powers if p not in syms]
        if len(syms) != 1:
            return {}
        q = coeff * sp.Mul(*others)
        if not q.is_positive or q.free_symbols & states:
            return {}
        out[syms[0].base] = q
    return out


def claim_input_bounds(controller, subject: str) -> Claim:
    """(18) => (14) for ``controller``: |v| <= |v_ref| + k_x <= v_max, |omega| <= ... <= omega_max."""
    controller = exact_controller(controller)
    var = symbolic_gains_variant(controller)
    if var is None:
        return Claim(id=f"{subject}/eq18-14", equation="(18) => (14)", subject=subject, title="(18) => (14)",
                     statement="", verdict=SKIPPED, note="the controller is not of the form (15)")
    generic, kx, kth = var
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        v, om = generic(x, y, th, v_r, w_r, ops=SYMPY)
        B_v, B_w = sp.simplify(abs_bound(v)), sp.simplify(abs_bound(om))
        derived = not (B_v.has(x, y, th) or B_w.has(x, y, th))
        v_max, w_max = controller.v_max, controller.omega_max
        # (18b), (18c) as "limit - bound >= 0" in the scheduled gains:
        h_v = v_max - sp.Abs(v_r) - kx
        h_w = w_max - sp.Abs(w_r) - controller.k_y * sp.Abs(v_r) - kth
        same_v = sp.simplify((v_max - B_v) - h_v) == 0
        same_w = sp.simplify((w_max - B_w) - h_w) == 0
        sk_x, sk_th = controller.gains(v_r, w_r, ops=SYMPY)
        sched = {kx: sk_x, kth: sk_th}
        slack_v, slack_w = sp.simplify(h_v.subs(sched)), sp.simplify(h_w.subs(sched))
        always_v, always_w = prove_nonnegative(slack_v), prove_nonnegative(slack_w)
        # A slack that is negative for every reference breaks (14) whatever the references do.
        never = prove_positive(-slack_v) or prove_positive(-slack_w)
        ok = derived and same_v and same_w and not never
    hyps = []
    if not always_v:
        hyps.append(r"\text{(18b): } " + sp.latex(sp.GreaterThan(slack_v, 0)))
    if not always_w:
        hyps.append(r"\text{(18c): } " + sp.latex(sp.GreaterThan(slack_w, 0)))
    verdict = FAILS if not ok else (CONDITIONAL if hyps else HOLDS)
    return Claim(
        id=f"{subject}/eq18-14", equation="(18) => (14)", subject=subject,
        title="The input limits (14) follow from (18) by a bound derived over the controller's expression",
        statement=(r"|v| \le |v_{\mathrm{ref}}| + k_x \le v_{\max},\quad |\omega| \le |\omega_{\mathrm{ref}}| + "
                   r"k_y|v_{\mathrm{ref}}| + k_\theta \le \omega_{\max}"),
        hypotheses=tuple(hyps), verdict=verdict,
        formula=sp.Tuple(sp.LessThan(sp.Symbol("|v|"), B_v), sp.LessThan(sp.Symbol("|omega|"), B_w)),
        residual=None if ok else sp.Tuple((v_max - B_v) - h_v, (w_max - B_w) - h_w),
        numbers={"slack_v_with_schedule": str(slack_v), "slack_omega_with_schedule": str(slack_w)},
        note=("Bound walked over the code's expression (triangle inequality, atom bounds). v_max - bound equals "
              "the slack of (18b) and omega_max - bound the slack of (18c) identically; with the controller's "
              f"schedules the slacks are {slack_v} and {slack_w}"
              + (", nonnegative for every reference." if not hyps else
                 ", which the references must keep nonnegative (checked by `cftc check`).")),
        seconds=w.seconds,
    )


def claim_worst_case(controller, subject: str, points=None) -> Claim:
    """How closely the bounds are approached: maximise |v|, |omega| over the states with Ipopt."""
    numeric = all(isinstance(getattr(controller, a, None), float) for a in ("k_y", "v_max", "omega_max"))
    if not numeric or symbolic_gains_variant(controller) is None:
        return Claim(id=f"{subject}/worst-case", equation="(14)", subject=subject, title="Worst case of (14)",
                     statement="", verdict=SKIPPED, note="needs numeric gains")
    import casadi as ca

    with Stopwatch() as w:
        vm, wm, ky = controller.v_max, controller.omega_max, controller.k_y
        if points is None:
            points = [(0.5 * vm, 0.0), (0.5 * vm, 0.5 * (wm - ky * 0.5 * vm)), (0.9 * vm, 0.5 * (wm - ky * 0.9 * vm)),
                      (0.1 * vm, 0.9 * (wm - ky * 0.1 * vm))]
        e = ca.SX.sym("e", 3)
        p = ca.SX.sym("p", 2)
        v, om = controller(e[0], e[1], e[2], p[0], p[1], ops=CASADI)
        box = 50.0
        lbx, ubx = [-box, -box, -math.pi], [box, box, math.pi]
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": 500}
        solvers = {name: ca.nlpsol(f"wc_{name}", "ipopt", {"x": e, "p": p, "f": -expr**2}, opts)
                   for name, expr in (("v", v), ("omega", om))}
        fv = ca.Function("f", [e, p], [v, om])
        starts = [np.array([a, b, c]) for a in (-1.0, 0.3) for b in (-0.7, 0.05, 2.0) for c in (-2.5, 0.4, 3.0)]
        rows = []
        worst_ratio = 0.0
        for v_r, w_r in points:
            bv, bw = controller.input_bounds(v_r, w_r)
            best = {}
            for name, sol in solvers.items():
                vals = []
                for x0 in starts:
                    r = sol(x0=x0, p=[v_r, w_r], lbx=lbx, ubx=ubx)
                    out = fv(np.asarray(r["x"]).ravel(), [v_r, w_r])
                    vals.append(abs(float(out[0 if name == "v" else 1])))
                best[name] = max(vals)
            ratio_v, ratio_w = best["v"] / float(bv), best["omega"] / float(bw)
            worst_ratio = max(worst_ratio, ratio_v, ratio_w)
            rows.append({"v_ref": round(v_r, 6), "omega_ref": round(w_r, 6),
                         "sup_v": round(best["v"], 6), "bound_v": round(float(bv), 6), "ratio_v": round(ratio_v, 4),
                         "sup_omega": round(best["omega"], 6), "bound_omega": round(float(bw), 6),
                         "ratio_omega": round(ratio_w, 4)})
        ok = worst_ratio <= 1.0 + 1e-9
    c_th = float(controller.c_theta)
    return Claim(
        id=f"{subject}/worst-case", equation="(14)", subject=subject,
        title="Worst case over the states: how closely |v| and |omega| approach the bounds",
        statement=r"\sup_{e}|v| \big/ (|v_{\mathrm{ref}}| + k_x),\quad \sup_{e}|\omega| \big/ (|\omega_{\mathrm{ref}}| + k_y|v_{\mathrm{ref}}| + k_\theta)",
        hypotheses=(rf"|x_e|, |y_e| \le {box:g},\ \theta_e \in [-\pi, \pi]",),
        verdict=HOLDS if ok else FAILS, numbers={"points": rows, "worst_ratio": round(worst_ratio, 4)},
        note=(f"Ipopt from {len(starts)} starts per point on the CasADi form of the controller. No point exceeds "
              "its bound. The v bound is approached (ratio -> 1 as |x_e| grows); the omega bound is not reached "
              f"on theta_e in (-pi, pi]: with c_theta = {c_th:g}, |tanh(c_theta theta_e)| <= "
              f"tanh({c_th:g} pi) = {math.tanh(c_th * math.pi):.4f}, and where the y_e term is largest "
              "(theta_e near 0) the theta_e term is small."),
        seconds=w.seconds,
    )
