"""Symbolic claims of the paper, regenerated from the toolkit's own code.

``run_claims()`` evaluates every claim: those about the model and the shaping
functions once, those about a controller for each subject (by default the
paper's controller (32) and the general (15) with symbolic gains, for both
saturation families). Each claim is a :class:`~derivations.claims.Claim`.
"""

from __future__ import annotations

import sympy as sp

from toolkit.controllers import ConstantGain, Kostic2009
from toolkit.model.ops import SYMPY
from toolkit.model.shaping import RATIONAL, TANH

from . import backends, bounds, formfree, functions, kinematics, lyapunov, worstcase
from . import claims as claims_mod
from . import verdict as verdict_mod
from .claims import ASSUMED, CONDITIONAL, FAILS, HOLDS, NUMERIC, SKIPPED, SYM, Claim, Verdict, exact_controller

__all__ = [
    "Claim",
    "run_claims",
    "default_subjects",
    "general_controller",
    "general_complement_controller",
    "HOLDS",
    "FAILS",
    "CONDITIONAL",
    "ASSUMED",
    "NUMERIC",
    "SKIPPED",
    "Verdict",
    "controller_claims",
    "shape_claims",
    "run_theorem1",
    "overall",
    "LawVerdict",
]

overall = verdict_mod.overall
LawVerdict = verdict_mod.LawVerdict


def _symbolic_15(family, k_x, k_theta) -> Kostic2009:
    """Controller (15) with k_y, k_xy, c_x, c_theta, v_max, omega_max positive symbols and the given schedules."""
    k_y, k_xy, c_x, c_th, v_max, w_max = sp.symbols("k_y k_xy c_x c_theta v_max omega_max", positive=True)
    return Kostic2009(
        k_y=k_y,
        k_xy=k_xy,
        c_x=c_x,
        c_theta=c_th,
        v_max=v_max,
        omega_max=w_max,
        saturation_x=family,
        saturation_theta=family,
        k_x=k_x,
        k_theta=k_theta,
    )


def general_controller(family=TANH) -> Kostic2009:
    """Controller (15) with every gain a positive symbol and constant k_x, k_theta."""
    k_x, k_th = sp.symbols("k_x k_theta", positive=True)
    return _symbolic_15(family, ConstantGain(k_x), ConstantGain(k_th))


def general_complement_controller(family=TANH) -> Kostic2009:
    """Controller (15) with symbolic gains and the complement schedules of (32) with symbolic margins."""
    from toolkit.controllers import ComplementGain

    m_x, m_th = sp.symbols("m_x m_theta", nonnegative=True)
    return _symbolic_15(family, ComplementGain(m_x), ComplementGain(m_th))


def default_subjects():
    """``(name, controller)`` pairs: (32), the general (15) for both families, and (15) with scheduled gains."""
    return [
        ("paper-32", Kostic2009.paper_experiment()),
        ("general-15-tanh", general_controller(TANH)),
        ("general-15-rational", general_controller(RATIONAL)),
        ("general-15-scheduled", general_complement_controller(TANH)),
    ]


def shape_claims(subjects, seen=None, used=None) -> list[Claim]:
    """S-membership of every unit shape the subjects' dissipation terms use, decided per expression (cached).

    The built-in families keep their equation ids (``eq10a``, ``eq10b``); any other shape gets
    ``S/<label>`` (with a number when two different expressions share a label).
    """
    from toolkit.model.shaping import RATIONAL as _R
    from toolkit.model.shaping import TANH as _T

    seen = {} if seen is None else seen
    out = []
    for fam in (_R, _T):
        key = functions.sigma_key(fam.sigma(functions._Z, SYMPY), functions._Z)
        if key not in seen:
            seen[key] = functions.claim_saturation_in_S(fam)
            out.append(seen[key])
    labels = {c.id for c in seen.values()}
    for _, ctrl in subjects:
        try:
            shapes = bounds.unit_shapes(exact_controller(ctrl))
            terms = ctrl.dissipation(*SYM.errors, *SYM.refs, ops=SYMPY)
        except Exception:  # the law's proof data cannot be read: the subject's claims say so
            continue
        labs = [str(getattr(t, "sector", "sigma")) for t in terms]
        for (sigma, w, _z, _s), lab in zip(shapes, labs):
            key = functions.sigma_key(sigma, w)
            if key in seen:
                if used is not None:
                    used.setdefault(_, []).append(seen[key].id)
                continue
            cid, k = f"S/{lab}", 2
            while cid in labels:
                cid, k = f"S/{lab}-{k}", k + 1
            labels.add(cid)
            seen[key] = functions.membership(sigma, w, name=lab, claim_id=cid)
            out.append(seen[key])
            if used is not None:
                used.setdefault(_, []).append(cid)
    return out


_CONTROLLER_CLAIMS = (
    ("eq19", "(19)", lyapunov.claim_lyapunov_candidate),
    ("eq20", "(20)", lyapunov.claim_dissipation),
    ("eq20-sign", "(20), (9)", lyapunov.claim_dissipation_sign),
    ("eq25", "(25)", lyapunov.claim_theta_equation),
    ("eq27", "(27)", lyapunov.claim_x_equation),
    ("eq22-24", "(22)-(24)", lyapunov.claim_limit_facts),
    ("eq18-14", "(18) => (14)", bounds.claim_input_bounds),
    ("worst-case", "(14)", worstcase.claim_worst_case),
    ("backends", "(15)", backends.claim_backends),
)


def _form_free_claims(domain):
    """The form-free claims (14) and (22)-(24), for laws that are not of the form (15)."""
    return (
        ("eq14", "(14)", lambda c, s: formfree.claim_input_bounds_free(c, s, domain)),
        ("zero-set", "(22)-(24)", lambda c, s: formfree.claim_zero_set(c, s, domain)),
    )


def controller_claims(controller, subject: str, proved_families=None) -> list[Claim]:
    """The claims of Theorem 1's proof for one controller (every claim that applies; the others say why not).

    First the hypotheses as a set (:func:`derivations.formfree.claim_hypothesis_set`); then the claims of
    the proof; a law that is not of the form (15) gets the form-free (14) and zero-set claims in place of
    (18) => (14), (22)-(24), (25), (27) and the worst-case search. A claim whose check raises (a law that
    SymPy, NumPy or CasADi cannot evaluate as the claim needs) is "not established" with the exception as
    its reason, never a pass.
    """
    from toolkit.controllers.base import Form15

    out = []
    try:
        hyp, domain = formfree.claim_hypothesis_set(controller, subject)
    except Exception as exc:  # noqa: BLE001 - reported, not swallowed
        hyp, domain = _raised(subject, "hypotheses", "Theorem 1", exc), ()
    out.append(hyp)
    table = list(_CONTROLLER_CLAIMS)
    if not isinstance(controller, Form15):
        table = table[:-1] + list(_form_free_claims(domain)) + table[-1:]
    for cid, eq, fn in table:
        if hyp.verdict == FAILS and cid in ("eq18-14", "worst-case", "eq14", "zero-set"):
            out.append(claims_mod.not_applicable(subject, cid, eq, f"the hypotheses are refused: {hyp.note}"))
            continue
        try:
            out.append(fn(controller, subject))
        except Exception as exc:  # noqa: BLE001 - reported as the claim's failure, not swallowed
            msg = " ".join(str(exc).split())[:200]
            out.append(
                Claim(
                    id=f"{subject}/{cid}",
                    equation=eq,
                    subject=subject,
                    title=f"{eq} could not be checked",
                    statement="",
                    verdict=FAILS,
                    counterexample={"raised": f"{type(exc).__name__}: {msg}"},
                    note="The check raised while evaluating the law or its proof data; the claim fails.",
                )
            )
    return out


def _raised(subject, cid, eq, exc):
    msg = " ".join(str(exc).split())[:200]
    return Claim(
        id=f"{subject}/{cid}",
        equation=eq,
        subject=subject,
        title=f"{eq} could not be checked",
        statement="",
        verdict=NUMERIC,
        note=f"The check raised {type(exc).__name__}: {msg}; not proved.",
    )


def run_theorem1(subjects=None, progress=None, model=True):
    """Every claim, and the overall verdict per subject: ``(claims, {subject: LawVerdict})``."""
    subjects = default_subjects() if subjects is None else subjects
    used: dict = {}
    out = []

    def emit(c):
        out.append(c)
        if progress is not None:
            progress(c)

    if model:
        for f in kinematics.CLAIMS + functions.CLAIMS:
            emit(f())
    for c in shape_claims(subjects, used=used):
        emit(c)
    verdicts = {}
    for name, ctrl in subjects:
        for c in controller_claims(ctrl, name):
            emit(c)
        verdicts[name] = verdict_mod.overall(out, name, used.get(name, []))
    return out, verdicts


def run_claims(subjects=None, progress=None, model=True) -> list[Claim]:
    """Evaluate every claim.

    Parameters
    ----------
    subjects : list of (str, controller), optional
        Controllers to check; default :func:`default_subjects`.
    progress : callable, optional
        Called with each finished claim (the CLI prints a line per claim).
    model : bool
        Include the claims about the model and the shaping functions (default True).

    Returns
    -------
    list of Claim
    """
    subjects = default_subjects() if subjects is None else subjects
    out = []

    def emit(c):
        out.append(c)
        if progress is not None:
            progress(c)
        return c

    if model:
        for f in kinematics.CLAIMS + functions.CLAIMS:
            emit(f())
    for c in shape_claims(subjects):
        emit(c)
    for name, ctrl in subjects:
        for c in controller_claims(ctrl, name):
            emit(c)
    return out
