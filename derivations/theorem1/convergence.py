"""The convergence steps of Theorem 1's proof for (15): the x_e equation (27) and the facts behind (22)-(24).

The limit steps themselves (Barbalat's lemma, Lemma 1) are analysis, stated in the claims' notes; what is
decided here from the code is algebra: (27) as an identity, the zero sets of the dissipation terms and of
the y_e term of (26), and whether (23)'s levels k_x(t), k_theta(t) are constants.
"""

from __future__ import annotations

import sympy as sp

from toolkit.model.ops import SYMPY

from ..engine.claim import ASSUMED, FAILS, HOLDS, NUMERIC, Claim, Stopwatch, not_applicable, not_form15
from ..engine.forms import SYM, exact, exact_controller
from ..engine.identities import decide_zero
from .closed_loop import IDENTITY, closed_loop_rates, is_kostic_like

__all__ = ["claim_x_equation", "claim_limit_facts"]


def claim_x_equation(controller, subject: str) -> Claim:
    """(27): with v_ref = 0 the x_e equation is -phi_x + y_e (omega_ref + phi_theta).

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
        Id ``"<subject>/eq27"``; verdict ``not applicable`` for a law that is not of the form (15); else ``holds``,
        ``checked numerically`` or ``fails``.
    """
    controller = exact_controller(controller)
    if not is_kostic_like(controller):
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
        verdict=IDENTITY[status],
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
        Id ``"<subject>/eq22-24"``; verdict ``not applicable`` for a law that is not of the form (15); else ``holds``,
        ``holds under assumptions`` (scheduled gains) or ``fails`` (with the zero sets).
    """
    controller = exact_controller(controller)
    if not is_kostic_like(controller):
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
            if not isinstance(zero[str(var)], (sp.FiniteSet, sp.Interval, sp.Union)) or zero[str(var)] is None:
                # solveset leaves it open: the sector condition of a proved member of S gives {0}
                from .bounds import unit_shape
                from .functions import membership

                wv = sp.Dummy("w", real=True)
                try:
                    m = membership(unit_shape(sat(r_, wv, SYMPY), r_, wv), wv)
                    if m.verdict == HOLDS:
                        zero[str(var)] = sp.FiniteSet(0)
                except Exception:  # noqa: BLE001 - undecided
                    pass
        _, om = c(x, y, th, V_REF, OMEGA_REF, ops=SYMPY)
        term26 = exact(sp.sympify(om).subs({x: 0, th: 0}) - OMEGA_REF).subs(V_REF, v_pos)
        try:
            zero["y_e (26)"] = sp.solveset(sp.Eq(term26, 0), y, sp.S.Reals)
        except Exception:
            zero["y_e (26)"] = None
        k_x, k_th = c.gains(V_REF, OMEGA_REF, ops=SYMPY)
        constant = not (sp.sympify(k_x).has(V_REF, OMEGA_REF) or sp.sympify(k_th).has(V_REF, OMEGA_REF))
        ok = all(z == sp.FiniteSet(0) for z in zero.values())
        # a zero set SymPy leaves as a ConditionSet (or cannot solve) is undecided, not a counterexample
        undecided = not ok and all(
            z == sp.FiniteSet(0) or z is None or isinstance(z, sp.ConditionSet) for z in zero.values()
        )
    hyps = [r"v_{\mathrm{ref}} \ne 0 \text{ (case 1, for (26))}"]
    if not constant:
        hyps.append(r"\inf_t k_x(t) > 0,\ \inf_t k_\theta(t) > 0 \text{ (for (23))}")
    verdict = (NUMERIC if undecided else FAILS) if not ok else (ASSUMED if not constant else HOLDS)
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
        counterexample=None if ok or undecided else {k: str(v) for k, v in zero.items()},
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
