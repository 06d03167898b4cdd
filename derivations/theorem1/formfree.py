"""Form-free claims of Theorem 1: (14) and the zero-set argument (22)-(24) for a law of any form.

Theorem 1 needs, for every law, whatever its form:

- (14) ``|v| <= v_max``, ``|omega| <= omega_max`` for every state and every admissible reference
  (:func:`claim_input_bounds_free`). A bound is walked over the law's SymPy expression (triangle
  inequality, ``|sin|, |cos|, |sinc|, |tanh|, |erf| <= 1``, ``|atan| <= pi/2``, the proved unit shapes of
  the dissipation terms, ``|s|/sqrt(c + q s^2) <= 1/sqrt(q)``, piecewise branches bounded on their own
  sets) and compared with v_max, omega_max (the limits, not the law's own gains) on the admissible set D
  (R and the law's hypotheses). Where no bound follows, the NumPy law is searched over a grid of states
  (theta_e in R, not wrapped) and of D; a candidate is accepted as a counterexample only when the SymPy law
  at that exact rational point exceeds the limit with 50 significant digits. No counterexample gives
  "checked numerically", never "holds".
- the zero-set argument (:func:`claim_zero_set`): on ``{dV/dt = 0}`` (every claimed term vanishes) the
  largest invariant set of the closed loop, for frozen references with ``v_ref != 0`` (case 1, any
  omega_ref, also 0) or ``v_ref = 0, omega_ref != 0`` (case 2), is the origin. Decided algebraically:
  each term fixes its argument ``z = 0`` (weight > 0, ``z phi(z) > 0`` off 0), the rates of the fixed
  coordinates must vanish (invariance), which fixes more, until every coordinate is fixed. An equilibrium
  other than the origin at an admissible reference (checked at 50 digits) refutes it.
"""

from __future__ import annotations

import dataclasses

import sympy as sp

from toolkit.controllers.hypotheses import OMEGA_REF, V_REF
from toolkit.model.ops import SYMPY
from toolkit.model.unicycle import error_dynamics

from ..engine.claim import ASSUMED, FAILS, HOLDS, NUMERIC, Claim, Stopwatch
from ..engine.forms import SYM, canonical, exact, exact_controller
from ..engine.identities import _expand_zero, evaluate
from ..engine.regions import Region, fast_sign, positive_on_D, rational, search_excess
from .bounds import abs_bound, unit_shapes
from .functions import membership

__all__ = ["claim_input_bounds_free", "claim_zero_set", "claim_hypothesis_set"]


def _resolve_abs(B, region, positives):
    """Replace ``Abs(g)`` (g free of the states) by ``g`` or ``-g`` where the sign of g is decided on D."""
    B = positive_on_D(B, positives)
    states = set(SYM.errors)

    def is_ref_abs(e):
        return isinstance(e, sp.Abs) and not (e.args[0].free_symbols & states) and e.args[0].has(V_REF, OMEGA_REF)

    for a in sorted(B.atoms(sp.Abs), key=sp.default_sort_key):
        if not is_ref_abs(a) or a.args[0] in (V_REF, OMEGA_REF):
            continue
        g = a.args[0]
        if region.decide(g)[0] == "proved":
            B = B.xreplace({a: g})
        elif region.decide(-g)[0] == "proved":
            B = B.xreplace({a: -g})
    return B


def claim_input_bounds_free(controller, subject: str, domain, members=None) -> Claim:
    """(14) for a law of any form, on the admissible set D (R and ``domain``, the law's hypotheses).

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    subject : str
        The name the claim's id starts with.
    domain : tuple of Hypothesis
        The law's hypotheses on the references (reduced by :mod:`toolkit.controllers.hypotheses`).

    Returns
    -------
    Claim
        Id ``"<subject>/eq14"``; verdict ``holds``, ``holds under assumptions`` (the law's hypotheses), ``checked
        numerically`` or ``fails`` (with a verified excess).
    """
    if members is None:
        members = membership
    ctrl = exact_controller(controller)
    cid = f"{subject}/eq14"
    with Stopwatch() as w:
        v_max, w_max = exact(ctrl.v_max), exact(ctrl.omega_max)
        region = Region(v_max, w_max, domain)
        x, y, th = SYM.errors
        v, om = (exact(e) for e in ctrl(x, y, th, V_REF, OMEGA_REF, ops=SYMPY))
        bounded, subs = [], {}
        for sigma, wv, z, _scale in unit_shapes(ctrl):
            if members(sigma, wv).verdict == HOLDS:
                s_ = sp.Symbol(f"sigma_{len(bounded)}", real=True)
                bounded.append(s_)
                subs[sp.expand(sigma.subs(wv, z))] = s_
        vs, oms = v, om
        for pat, s_ in subs.items():
            vs, oms = vs.subs(pat, s_), oms.subs(pat, s_)
        positives = [
            exact(h.relation.gts - h.relation.lts)
            for h in domain
            if isinstance(h.relation, sp.core.relational.Relational)
        ]
        rows, proved, bounds_txt = [], True, {}
        for name, e, lim in (("|v| <= v_max", vs, v_max), ("|omega| <= omega_max", oms, w_max)):
            B = abs_bound(e, bounded=bounded)
            if B.free_symbols & (set(SYM.errors) | set(bounded)):
                rows.append((name, "no state-free bound from the expression"))
                proved = False
                continue
            B = _resolve_abs(B, region, positives)
            bounds_txt[name] = sp.sstr(B)
            status, _, _ = region.decide(lim - B)
            for g in positives if status != "proved" else ():
                # slack >= lambda gap >= 0 on D (lambda >= 0): the bound follows from a hypothesis of the law
                ratio = sp.cancel(sp.expand(lim - B) / sp.expand(g))
                if (ratio.is_number and ratio.is_nonnegative) or region.decide(lim - B - g)[0] == "proved":
                    status = "proved"
                    break
            rows.append((name, f"bound {sp.sstr(B)}: " + ("proved <= limit on D" if status == "proved" else status)))
            proved = proved and status == "proved"
        cex = None
        if not proved and region.numeric:
            cex = search_excess(controller, (v, om), (v_max, w_max), region)
    assumptions = [h.name for h in domain]
    if cex is not None:
        verdict = FAILS
    elif proved:
        verdict = ASSUMED if assumptions else HOLDS
    else:
        verdict = NUMERIC
    return Claim(
        id=cid,
        equation="(14)",
        subject=subject,
        title="For every state and admissible reference: |v| <= v_max and |omega| <= omega_max (any form of law)",
        statement=r"\forall e \in \mathbb{R}^3,\ \forall (v_{\mathrm{ref}}, \omega_{\mathrm{ref}}) \in D \subseteq R:"
        r"\ |v| \le v_{\max},\ |\omega| \le \omega_{\max}",
        hypotheses=tuple(h.latex() for h in domain),
        verdict=verdict,
        counterexample=cex,
        numbers={"steps": [f"{a}: {b}" for a, b in rows], "bounds": bounds_txt, "assumptions": assumptions},
        note=(
            "; ".join(f"{a}: {b}" for a, b in rows)
            + ". "
            + (
                "A verified counterexample (the SymPy law exceeds the limit at 50 digits)."
                if cex
                else "Proved from the bound."
                if proved
                else "No bound follows from the expression and the search over states (theta_e in R) and "
                "references found no verified counterexample: checked numerically, not proved."
            )
        ),
        seconds=w.seconds,
    )


# ------------------------------------------------------------------ the zero-set argument (22)-(24)


def _nonzero_factor(f, assume):
    """Cheap: SymPy's assumptions (the root symbols are positive, the frozen references nonzero)."""
    f = f.xreplace(assume)
    return f.is_nonzero is True or fast_sign(f, "is_positive") is True or fast_sign(f, "is_negative") is True


def _solve_zero(expr, free, assume):
    """Solve ``expr = 0`` for one free state: ``("fixed", s, values)``, ``("none",)``, ``("empty",)``, ``("open",)``."""
    e = sp.together(canonical(exact(expr)))
    num = sp.numer(e)
    if num == 0:
        return ("none",)
    try:
        facs = [f for f, _ in sp.factor_list(sp.expand(num))[1]]
    except Exception:  # factor cannot: undecided
        return ("open",)
    facs = [f for f in facs if not _nonzero_factor(f, assume)]
    if not facs:
        return ("empty",)
    if len(facs) == 1:
        f = facs[0]
        fs = f.free_symbols & set(free)
        if len(fs) == 1 and not (f.free_symbols - fs - set(assume.values()) - set(assume)):
            (s_,) = fs
            try:
                sol = sp.solveset(sp.Eq(f, 0), s_, sp.S.Reals)
            except Exception:
                return ("open",)
            if isinstance(sol, sp.FiniteSet):
                return ("fixed", s_, list(sol))
            return ("open",)
    return ("open",)


def _invariant_set(terms, rates, assume):
    """Largest invariant set in {every argument = 0}: ``("origin", [])``, ``("other", pts)`` or ``("open", why)``."""
    x, y, th = SYM.errors
    states = [x, y, th]
    branches = [dict()]
    for t in terms:
        wgt = canonical(exact(t.weight).xreplace(assume))
        if fast_sign(wgt, "is_positive") is not True:
            continue  # a weight that may vanish gives no constraint
        new = []
        for fixed in branches:
            z = exact(t.z).xreplace(fixed)
            r = _solve_zero(z, [s for s in states if s not in fixed], assume)
            if r[0] == "fixed":
                new += [{**fixed, r[1]: val} for val in r[2]]
            elif r[0] in ("none",):
                new.append(fixed)
            elif r[0] == "empty":
                continue
            else:
                return ("open", f"the zero set of the term {t.label} is not decided")
        branches = new
    others, opened = [], []
    for fixed in branches:
        for _ in range(4):
            progress, opened_now = False, []
            for s_ in list(fixed):
                rate = rates[states.index(s_)].xreplace(fixed).xreplace(assume)
                r = _solve_zero(rate, [s for s in states if s not in fixed], assume)
                if r[0] == "empty":
                    fixed = None
                    break
                if r[0] == "fixed":
                    if len(r[2]) != 1:
                        opened_now.append(f"rate of {s_} on the set: several solutions")
                        continue
                    fixed = {**fixed, r[1]: r[2][0]}
                    progress = True
                elif r[0] == "open":
                    opened_now.append(f"d{s_}/dt = {sp.sstr(rate)[:80]} on the set")
            if fixed is None or not progress or len(fixed) == 3:
                break
        if fixed is None:
            continue
        if len(fixed) < 3:
            opened += opened_now
        if len(fixed) == 3:
            if any(v != 0 for v in fixed.values()):
                others.append({str(k): v for k, v in fixed.items()})
            continue
        free = [s for s in states if s not in fixed]
        rest = [rates[states.index(s)].xreplace(fixed).xreplace(assume) for s in states]
        if all(_expand_zero(r) for r in rest):
            others.append({**{str(k): v for k, v in fixed.items()}, **{str(s): "any" for s in free}})
        else:
            opened.append(
                "the invariant set in " + ", ".join(f"{k} = {v}" for k, v in fixed.items()) + " is not decided"
            )
    if others:
        return ("other", others)
    if opened:
        return ("open", "; ".join(opened))
    return ("origin", [])


def _equilibrium_probe(ctrl, rates_num, region):
    """A verified equilibrium other than the origin at an admissible reference (50 digits), or None."""
    x, y, th = SYM.errors
    refs = []
    vm, wm = float(region.v_max), float(region.omega_max)
    for a, b in ((0.5, 0.0), (0.25, 0.1), (0.0, 0.3), (-0.5, 0.0), (0.05, 0.0), (0.0, -0.2)):
        v_r, w_r = a * vm, b * wm
        if all(bool(h.holds_at(v_r, w_r)) for h in region.domain):
            refs.append((v_r, w_r))
    import mpmath

    pts = [(0, 0, sp.pi), (0, 0, -sp.pi), (0, 0, 2 * sp.pi), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)]
    try:
        f = sp.lambdify([x, y, th, V_REF, OMEGA_REF], list(rates_num), "mpmath")
    except Exception:  # not printable for mpmath: exact evaluation point by point
        f = None
    tol = sp.Float("1e-40", 50)
    with mpmath.workdps(50):
        for v_r, w_r in refs:
            for p in pts:
                if f is not None:
                    try:
                        args = [mpmath.mpf(sp.N(q, 60)) for q in (*p, rational(v_r), rational(w_r))]
                        vals = [mpmath.mpf(r) for r in f(*args)]
                    except Exception:
                        continue
                    if not all(abs(val) < 1e-40 for val in vals):
                        continue
                pt = {x: p[0], y: p[1], th: p[2], V_REF: rational(v_r), OMEGA_REF: rational(w_r)}
                vals = [evaluate(r, pt) for r in rates_num]  # confirmed exactly, with adaptive precision
                if all(val is not None and abs(val) < tol for val in vals):
                    return {
                        "x_e": float(p[0]),
                        "y_e": float(p[1]),
                        "theta_e": float(p[2]),
                        "v_ref": v_r,
                        "omega_ref": w_r,
                        "rates (50 digits)": [0.0, 0.0, 0.0],
                    }
    return None


def claim_zero_set(controller, subject: str, domain=()) -> Claim:
    """(22)-(24) for a law of any form: the largest invariant set in {dV/dt = 0} is the origin.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    subject : str
        The name the claim's id starts with.
    domain : tuple of Hypothesis
        The law's hypotheses on the references (D).

    Returns
    -------
    Claim
        Id ``"<subject>/zero-set"``; verdict ``holds under assumptions`` (the cases of frozen references), ``checked
        numerically`` or ``fails`` (with an equilibrium or invariant set).
    """
    ctrl = exact_controller(controller)
    cid = f"{subject}/zero-set"
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v, om = ctrl(x, y, th, V_REF, OMEGA_REF, ops=SYMPY)
        rates = [exact(r) for r in error_dynamics(x, y, th, v, om, V_REF, OMEGA_REF, ops=SYMPY)]
        terms = ctrl.dissipation(x, y, th, V_REF, OMEGA_REF, ops=SYMPY)
        vn = sp.Symbol("v_r", real=True, nonzero=True)
        wn = sp.Symbol("w_r", real=True, nonzero=True)
        cases = {
            "case 1 (v_ref != 0, omega_ref != 0)": {V_REF: vn, OMEGA_REF: wn},
            "case 1 (v_ref != 0, omega_ref = 0)": {V_REF: vn, OMEGA_REF: sp.Integer(0)},
            "case 2 (v_ref = 0, omega_ref != 0)": {V_REF: sp.Integer(0), OMEGA_REF: wn},
        }
        results = {}
        for name, assume in cases.items():
            try:
                results[name] = _invariant_set(terms, rates, assume)
            except Exception as exc:  # noqa: BLE001 - an undecided step, said in the claim
                results[name] = ("open", f"{type(exc).__name__}")
        probe = None
        numeric = (
            exact(ctrl.v_max).is_number
            and exact(ctrl.omega_max).is_number
            and not any(r.free_symbols - set(SYM.errors) - {V_REF, OMEGA_REF} for r in rates)
        )
        if numeric:
            region = Region(ctrl.v_max, ctrl.omega_max, domain)
            probe = _equilibrium_probe(ctrl, rates, region)
    other = [(k, r[1]) for k, r in results.items() if r[0] == "other"]
    opened = [(k, r[1]) for k, r in results.items() if r[0] == "open"]
    if probe is not None:
        verdict = FAILS
    elif other and not numeric:
        verdict = FAILS
    elif other or opened:
        verdict = NUMERIC if not other else FAILS
    else:
        verdict = ASSUMED
    cex = None
    if verdict == FAILS:
        cex = {"equilibrium": probe} if probe else {}
        if other:
            cex["invariant sets"] = {k: [{a: str(b) for a, b in p.items()} for p in pts] for k, pts in other}
    return Claim(
        id=cid,
        equation="(22)-(24)",
        subject=subject,
        title="The largest invariant set in {dV/dt = 0} is the origin (any form of law)",
        statement=r"\{e: \dot V(e) = 0\} \supseteq M \text{ invariant} \Rightarrow M = \{0\}"
        r"\quad (v_{\mathrm{ref}} \ne 0 \text{ or } \omega_{\mathrm{ref}} \ne 0)",
        hypotheses=(
            r"v_{\mathrm{ref}} \not\to 0 \text{ (case 1) or } \omega_{\mathrm{ref}} \not\to 0 \text{ (case 2)}",
        ),
        verdict=verdict,
        counterexample=cex,
        numbers={"cases": {k: (r[0] if r[0] != "open" else f"open: {r[1]}") for k, r in results.items()}},
        note=(
            "Each claimed term -w z phi(z) with w > 0 vanishes only at z = 0 (phi in S); the rates (4) of the "
            "coordinates so fixed must vanish on an invariant set, which fixes the others. "
            + "; ".join(f"{k}: {r[0] if r[0] != 'open' else 'not decided (' + r[1] + ')'}" for k, r in results.items())
            + "."
            + (
                f" Equilibrium other than the origin (50 digits): {probe}."
                if probe
                else (" Other invariant sets: " + "; ".join(f"{k}: {p}" for k, p in other) + "." if other else "")
            )
        ),
        seconds=w.seconds,
    )


# ------------------------------------------------------------------ the hypotheses as a set


def _free_of_extras(hyps, controller, domain):
    """``(hypotheses, unsettled)``: each positivity hypothesis ``g > 0`` holding ``t`` or an acceleration,
    replaced by ``g0 > 0`` free of them with the same sign (:meth:`~derivations.engine.regions.Region.free_of_extras`),
    dropped when proved on R for all of them; the names of those neither (``unsettled``) are left out."""
    from toolkit.controllers.hypotheses import Hypothesis

    from ..engine.extras import extras_in

    out, unsettled = [], []
    region = None
    for h in hyps:
        rel = h.relation
        if not extras_in(rel):
            out.append(h)
            continue
        region = region or Region(controller.v_max, controller.omega_max, domain)
        g = rel.gts - rel.lts if isinstance(rel, sp.StrictGreaterThan | sp.StrictLessThan) else None
        g0 = region.free_of_extras(g) if g is not None else None
        if g0 is not None:
            out.append(Hypothesis(h.name, sp.Gt(g0, 0)))
        elif g is not None and region.decide(g, strict=True)[0] == "proved":
            continue
        else:
            unsettled.append(h.name)
    return tuple(out), unsettled


def claim_hypothesis_set(controller, subject: str):
    """The conjunction of the law's hypotheses on the references (and, for (15), k_x, k_theta > 0) with R.

    Returns ``(claim, domain)``: the claim fails when the set is empty, of measure zero in R, or restricts
    the state (Theorem 1 is global); ``domain`` is the tuple of hypotheses that define D (used by (14)).

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    subject : str
        The name the claim's id starts with.

    Returns
    -------
    claim : Claim
        Id ``"<subject>/hypotheses"``; verdict ``holds``, ``holds under assumptions``, ``checked numerically`` or
        ``fails``.
    domain : tuple of Hypothesis
        The hypotheses that define D.
    """
    from toolkit.controllers.base import Form15
    from toolkit.controllers.hypotheses import law_hypotheses, reduce_hypotheses, theorem1_hypotheses

    controller = exact_controller(controller)  # the hypotheses read with the same exact constants as the claims
    with Stopwatch() as w:
        raw = []
        for t in controller.dissipation(*SYM.errors, V_REF, OMEGA_REF, ops=SYMPY):
            h = getattr(t, "hypothesis", "")
            if h is None or (isinstance(h, str) and not h):
                continue
            raw += list(h) if isinstance(h, (tuple, list)) else [h]
        state = [
            h for h in raw if isinstance(h, sp.Basic) and {s_.name for s_ in h.free_symbols} & {"x_e", "y_e", "theta_e"}
        ]
        unsettled = []
        if state:
            hs = reduce_hypotheses(state, controller.v_max, controller.omega_max)
            domain = ()
        else:
            domain = law_hypotheses(controller, invalid="skip")
            extra = theorem1_hypotheses(controller, invalid="skip")[2:4] if isinstance(controller, Form15) else ()
            extra, unsettled = _free_of_extras(extra, controller, domain)
            hs = reduce_hypotheses(tuple(domain) + tuple(extra), controller.v_max, controller.omega_max)
    symbolic = "symbolic constants" in hs.reason and not hs.refuted and not unsettled
    if hs.refuted:
        verdict = FAILS
    elif unsettled:
        verdict = NUMERIC
        hs = dataclasses.replace(
            hs, reason=hs.reason + "; not reduced for every t and acceleration: " + ", ".join(unsettled)
        )
    elif hs.status == "undecided" and not symbolic:
        verdict = NUMERIC
    else:
        verdict = ASSUMED if domain else HOLDS
    return (
        Claim(
            id=f"{subject}/hypotheses",
            equation="Theorem 1",
            subject=subject,
            title="The hypotheses on the references are a set of positive measure in R (none on the state)",
            statement=r"D = R \cap \{\text{hypotheses}\},\quad \lambda(D) > 0",
            hypotheses=tuple(h.latex() for h in domain),
            verdict=verdict,
            counterexample={"reason": hs.reason} if hs.refuted else None,
            numbers={
                "status": hs.status,
                "reason": hs.reason,
                "witness": hs.witness,
                "assumptions": ["D has positive measure for the values of the constants"] if symbolic else [],
            },
            note="The conjunction is reduced as a set: one-reference relations as intervals, the others on "
            f"that box. {hs.reason}.",
            seconds=w.seconds,
        ),
        tuple(domain),
    )
