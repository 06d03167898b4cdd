"""The dissipation (20), the sign of its terms, and the theta_e equation (25), from the controller's code.

(20): dV/dt along (4) + the law equals the claimed sum of sector terms ``-w z phi(z)``, exactly; its last
step: each term is <= 0 (a nonnegative weight, ``phi = r sigma`` with sigma in S and r > 0); (25): the
closed-loop theta_e equation of (15), and whether it depends on omega_ref.
"""

from __future__ import annotations

import sympy as sp

from toolkit.controllers.base import ConstantGain
from toolkit.model.ops import SYMPY

from ..engine.claim import ASSUMED, CONDITIONAL, FAILS, HOLDS, Claim, Stopwatch, combine, not_applicable, not_form15
from ..engine.forms import SYM, canonical, exact, exact_controller, prove_negative, prove_nonnegative
from ..engine.regions import Region, fast_sign
from .bounds import unit_shape
from .closed_loop import IDENTITY, closed_loop_rates, decide_law_identity, is_kostic_like, law_identity_note
from .functions import membership

__all__ = ["claim_dissipation", "claim_dissipation_sign", "claim_theta_equation"]


def claim_dissipation(controller, subject: str) -> Claim:
    """(20): dV/dt along (4) + the controller equals the claimed sum of sector terms, exactly.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    subject : str
        The name the claim's id starts with.

    Returns
    -------
    Claim
        Id ``"<subject>/eq20"``; verdict ``holds``, ``fails`` (with the residual or the state where the law is
        undefined) or ``checked numerically``.
    """
    law, controller = controller, exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        V = controller.lyapunov(x, y, th, ops=SYMPY)
        _, rates = closed_loop_rates(controller)
        dV = sum(sp.diff(V, e) * r for e, r in zip(SYM.errors, rates))
        terms = controller.dissipation(x, y, th, v_r, w_r, ops=SYMPY)
        claimed = sp.Add(*[t.value() for t in terms])
        status, residual, point, undefined = decide_law_identity(dV - claimed, law, controller)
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
        verdict=IDENTITY[status],
        formula=sp.Eq(sp.Symbol("dV/dt"), claimed),
        residual=None if ok else residual,
        counterexample=point,
        note=law_identity_note(status, undefined, "(20)", "dV/dt - claim", "the control law and the proof disagree"),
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

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    subject : str
        The name the claim's id starts with.
    proved_families : optional
        Ignored (names prove nothing); kept for callers.
    members : callable, optional
        ``members(sigma, w, name=...) -> Claim``: S-membership of a unit shape; default
        :func:`~derivations.theorem1.functions.membership`.

    Returns
    -------
    Claim
        Id ``"<subject>/eq20-sign"``; verdict ``holds``, ``holds under assumptions``, ``checked numerically`` or
        ``fails`` (with the failed terms).
    """
    from toolkit.controllers.hypotheses import as_relation, tex
    from toolkit.errors import ParameterError

    if members is None:
        members = membership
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
            elif fast_sign(weight, "is_negative") is True or prove_negative(weight):
                weight_ok, why = False, "weight < 0 (SymPy's sign analysis), whatever the hypothesis"
            else:
                weight_ok, why = _weight_under_hypothesis(weight, t, region, hyps, as_relation, ParameterError)
            sector_ok = True
            w_ = sp.Dummy("w", real=True)
            val = sp.sympify(t.phi(w_))
            if sp.expand(val - w_) != 0:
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
        if not (rel.free_symbols & {V_REF, OMEGA_REF}):
            return False, f"the hypothesis {sp.sstr(rel)} is not a relation on the references"
        status, _, _ = region.decide(gap)
        if status != "proved":
            hyps.append(tex(rel))
    from toolkit.controllers.hypotheses import Hypothesis

    parts = [p for r in rels if r is not sp.true for p in (r.args if isinstance(r, sp.And) else (r,))]
    sub_region = Region(region.v_max, region.omega_max, [Hypothesis(term.label, p) for p in parts])
    if _nonnegative_on(weight, sub_region):
        return True, ""
    return False, "weight not proved >= 0 under the declared hypothesis" + _hypothesis_shape(rels)


def _hypothesis_shape(rels) -> str:
    """Why a declared hypothesis may have been too weak to decide a weight: the first that is not an affine bound
    on one reference (those are read as intervals; the others only restrict the samples of D)."""
    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF

    for rel in rels:
        if rel is sp.true:
            continue
        syms = [s_ for s_ in (V_REF, OMEGA_REF) if rel.has(s_)]
        if len(syms) != 1:
            return f" (the hypothesis {sp.sstr(rel)} is not a bound on one reference)"
        d = sp.diff(rel.gts - rel.lts, syms[0])
        if not d.is_number or d == 0:
            return f" (the hypothesis {sp.sstr(rel)} is not affine in {syms[0]})"
    return ""


def _nonnegative_on(weight, region) -> bool:
    """``weight >= 0`` on D (the region's references): the state factor by SymPy's signs, the reference factor
    on each sign case of D (an interval of each reference, parametrised) by :meth:`Region.decide`."""
    w = canonical(exact(weight))
    ref_part, state_part = sp.factor(w).as_independent(*SYM.errors, as_Add=False)
    if state_part != 1 and not (fast_sign(state_part, "is_nonnegative") is True or prove_nonnegative(state_part)):
        return False
    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF

    if not (ref_part.free_symbols - {V_REF, OMEGA_REF}) or not ref_part.free_symbols:
        return region.decide(ref_part)[0] == "proved"
    return all(prove_nonnegative(w.xreplace(c)) for c in region.d_cases)


def claim_theta_equation(controller, subject: str) -> Claim:
    """(25): the closed-loop theta_e equation, and whether it depends on omega_ref.

    Parameters
    ----------
    controller : Form15
        The law; a law that is not of the form (15) (:class:`~toolkit.controllers.base.Form15`) gets a
        ``not applicable`` claim.
    subject : str
        The name the claim's id starts with.

    Returns
    -------
    Claim
        Id ``"<subject>/eq25"``; verdict ``not applicable`` for a law that is not of the form (15); else ``holds``,
        ``holds under assumptions`` (the rate depends on omega_ref), ``checked numerically`` or ``fails``.
    """
    law, controller = controller, exact_controller(controller)
    if not is_kostic_like(controller):
        return not_applicable(subject, "eq25", "(25)", not_form15(controller))
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        _, rates = closed_loop_rates(controller)
        c = controller
        _, k_th = c.gains(v_r, w_r, ops=SYMPY)
        root = sp.sqrt(1 + (c.k_xy * x) ** 2 + (c.k_xy * y) ** 2)
        paper = -c.saturation_theta(k_th, c.c_theta * th, SYMPY) - c.k_y * c.k_xy * y * v_r / root * sp.sinc(th)
        status, residual, point, undefined = decide_law_identity(rates[2] - paper, law, controller)
        ok = status == "proved"
        depends = sp.diff(canonical(rates[2]), w_r) != 0
        constant_k_theta = isinstance(getattr(c, "k_theta", None), ConstantGain)
    verdict = IDENTITY[status] if not ok else (CONDITIONAL if depends else HOLDS)
    first = law_identity_note(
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
