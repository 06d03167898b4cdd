"""Numerical evidence for (14): the worst case of |v|, |omega| over the states, searched with Ipopt.

A search, never a proof (the proofs are ``eq18-14`` and ``eq14``): it can only add evidence, or a
counterexample, to the verdict. A law that takes ``t``, ``v_ref_dot`` or ``omega_ref_dot`` is searched at
their defaults and at two sampled values of them (parameters of the NLP), each reported with its row.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from toolkit.controllers.base import Form15, law_arguments
from toolkit.controllers.hypotheses import EXTRA_SYMBOLS, OMEGA_REF, V_REF, theorem1_hypotheses
from toolkit.model.ops import CASADI

from ..engine.claim import FAILS, NUMERIC, SKIPPED, Claim, Stopwatch, not_applicable, not_form15
from ..engine.extras import sample_tuples
from .bounds import _has_symbols

__all__ = ["claim_worst_case"]


def claim_worst_case(controller, subject: str, points=None) -> Claim:
    """Numerical evidence for (14): maximise |v|, |omega| over the states with Ipopt at admissible references.

    Parameters
    ----------
    controller : Form15
        The law; a law that is not of the form (15) (:class:`~toolkit.controllers.base.Form15`) gets a
        ``not applicable`` claim.
    subject : str
        The name the claim's id starts with.
    points : list of (float, float), optional
        References ``(v_ref, omega_ref)`` to search at (default: five points of R); those outside D are dropped.

    Returns
    -------
    Claim
        Id ``"<subject>/worst-case"``; verdict ``checked numerically`` (no excess found; evidence, never proof),
        ``fails`` or ``not applicable`` (symbolic gains).
    """
    cid = f"{subject}/worst-case"
    if not isinstance(controller, Form15):
        return not_applicable(
            subject, "worst-case", "(14)", not_form15(controller) + ": no admissible set of references is defined"
        )
    numeric = all(isinstance(getattr(controller, a, None), (float, int)) for a in ("k_y", "v_max", "omega_max"))
    if not numeric or _has_symbols(controller):
        return Claim(
            id=cid,
            equation="(14)",
            subject=subject,
            title="Worst case of (14)",
            statement="",
            verdict=SKIPPED,
            note="symbolic gains: a numerical search needs numbers",
        )
    import casadi as ca

    with Stopwatch() as w:
        vm, wm, ky = float(controller.v_max), float(controller.omega_max), float(controller.k_y)
        hyps = theorem1_hypotheses(controller, invalid="skip")
        if points is None:
            points = [
                (0.5 * vm, 0.0),
                (0.5 * vm, 0.5 * (wm - ky * 0.5 * vm)),
                (0.9 * vm, 0.5 * (wm - ky * 0.9 * vm)),
                (0.1 * vm, 0.9 * (wm - ky * 0.1 * vm)),
                (0.0, 0.5 * wm),
            ]
        # the extras (t, accelerations) the law takes: the defaults and two samples, as parameters of the search
        names = [n for n in ("t", "v_ref_dot", "omega_ref_dot") if n in law_arguments(controller)]
        tuples = sample_tuples([EXTRA_SYMBOLS[n] for n in names])
        tuples = list(dict.fromkeys([tuples[0], *tuples[4:5], *tuples[-3:-2]]))
        # only admissible references: R and the sub-domain on which the schedules are positive (at those extras)
        points = [(a, b, *x) for a, b in points for x in tuples if _admissible(hyps, a, b, names, x)]
        e = ca.SX.sym("e", 3)
        p = ca.SX.sym("p", 2 + len(names))
        v, om = controller(e[0], e[1], e[2], p[0], p[1], ops=CASADI, **{n: p[2 + i] for i, n in enumerate(names)})
        box = 50.0
        lbx, ubx = [-box, -box, -math.pi], [box, box, math.pi]
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": 200}
        solvers = {
            name: ca.nlpsol(f"wc_{name}", "ipopt", {"x": e, "p": p, "f": -(expr**2)}, opts)
            for name, expr in (("v", v), ("omega", om))
        }
        fv = ca.Function("f", [e, p], [v, om])
        starts = [np.array([a, b, c]) for a in (-1.0, 0.3) for b in (-0.7, 2.0) for c in (-2.5, 0.4)]
        rows = []
        worst_ratio = 0.0
        for v_r, w_r, *xs in points:
            best = {}
            for name, sol in solvers.items():
                vals = []
                for x0 in starts:
                    r = sol(x0=x0, p=[v_r, w_r, *xs], lbx=lbx, ubx=ubx)
                    out = fv(np.asarray(r["x"]).ravel(), [v_r, w_r, *xs])
                    vals.append(abs(float(out[0 if name == "v" else 1])))
                best[name] = max(vals)
            ratio_v, ratio_w = best["v"] / vm, best["omega"] / wm
            worst_ratio = max(worst_ratio, ratio_v, ratio_w)
            rows.append(
                {
                    "v_ref": round(v_r, 6),
                    "omega_ref": round(w_r, 6),
                    **{n: x for n, x in zip(names, xs)},
                    "sup_v": round(best["v"], 6),
                    "bound_v": round(vm, 6),
                    "ratio_v": round(ratio_v, 4),
                    "sup_omega": round(best["omega"], 6),
                    "bound_omega": round(wm, 6),
                    "ratio_omega": round(ratio_w, 4),
                }
            )
        ok = worst_ratio <= 1.0 + 1e-9
    c_th = float(controller.c_theta)
    return Claim(
        id=cid,
        equation="(14)",
        subject=subject,
        title="Worst case over the states (numerical evidence): |v| and |omega| against v_max and omega_max",
        statement=r"\sup_{e}|v| \big/ v_{\max},\quad \sup_{e}|\omega| \big/ \omega_{\max}",
        hypotheses=(rf"|x_e|, |y_e| \le {box:g},\ \theta_e \in [-\pi, \pi]",),
        verdict=NUMERIC if ok else FAILS,
        numbers={"points": rows, "worst_ratio": round(worst_ratio, 4)},
        counterexample=None if ok else {"worst_ratio": round(worst_ratio, 6), "at": _worst_row(rows)},
        note=(
            f"Ipopt from {len(starts)} starts per admissible reference on the CasADi form of the law; a search, "
            "not a proof (the proof is claim eq18-14). "
            + ("No point exceeds v_max or omega_max." if ok else "A point exceeds a limit of (14).")
            + f" With c_theta = {c_th:g} the theta_e term is at most tanh({c_th:g} pi) = "
            f"{math.tanh(c_th * math.pi):.4f} of k_theta on theta_e in (-pi, pi] (for tanh), so omega stays "
            "below its bound."
        ),
        seconds=w.seconds,
    )


def _admissible(hyps, v_r, w_r, names, values) -> bool:
    """Every hypothesis holds at the reference and the values of the extras (exactly, by substitution)."""
    sub = {V_REF: sp.Rational(v_r), OMEGA_REF: sp.Rational(w_r)}
    sub.update({EXTRA_SYMBOLS[n]: sp.Rational(x) for n, x in zip(names, values)})
    for h in hyps:
        try:
            if not bool(h.relation.xreplace(sub)):
                return False
        except TypeError:  # undecidable at the point: not admissible
            return False
    return True


def _worst_row(rows):
    """The row (reference, extras, sup and ratio) of the largest ratio."""
    return max(rows, key=lambda r: max(r["ratio_v"], r["ratio_omega"])) if rows else None
