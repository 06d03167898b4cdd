"""Every claim of Theorem 1 for a set of subjects, in the order the reports list them, and the verdict per law.

The claims about the model and the shaping functions come once; then the S-membership of every unit
shape the subjects' dissipation terms use (decided per expression, cached); then, per subject, the
hypotheses as a set and the claims of the proof (:func:`controller_claims`). A claim whose check raises
is "not established" (the hypotheses) or fails (the others), with the exception as its reason, never a pass.

A law that takes ``t``, ``v_ref_dot`` or ``omega_ref_dot`` enters every claim through
:func:`derivations.theorem1.signature.quantified` (symbols for SymPy, samples for NumPy), so each claim
quantifies over them; a claim that held after a call with the extras at fixed values (a scalar NumPy or a
CasADi call the claim did not fill itself), or a law that cannot be viewed so, is "checked numerically",
never a proof (:func:`guard_extras`).
"""

from __future__ import annotations

from toolkit.controllers.base import Form15
from toolkit.model.ops import SYMPY
from toolkit.model.shaping import RATIONAL, TANH

from ..engine.claim import FAILS, NUMERIC, Claim, not_applicable
from ..engine.forms import SYM, exact_controller
from .backends import claim_backends
from .bounds import claim_input_bounds, unit_shapes
from .candidate import claim_lyapunov_candidate
from .convergence import claim_limit_facts, claim_x_equation
from .dissipation import claim_dissipation, claim_dissipation_sign, claim_theta_equation
from .domain import claim_domain
from .formfree import claim_hypothesis_set, claim_input_bounds_free, claim_zero_set
from .functions import _Z, claim_saturation_in_S, membership, sigma_key
from .functions import CLAIMS as SHAPING_CLAIMS
from .kinematics import CLAIMS as MODEL_CLAIMS
from .signature import fixed_calls, quantified, reset_log, takes_extras
from .subjects import default_subjects
from .verdict import overall
from .worstcase import claim_worst_case

__all__ = ["shape_claims", "controller_claims", "run_theorem1", "run_claims", "guard_extras"]


def shape_claims(subjects, seen=None, used=None) -> list[Claim]:
    """S-membership of every unit shape the subjects' dissipation terms use, decided per expression (cached).

    The built-in families keep their equation ids (``eq10a``, ``eq10b``); any other shape gets
    ``S/<label>`` (with a number when two different expressions share a label).

    Parameters
    ----------
    subjects : list of (str, controller)
        The laws whose unit shapes are decided.
    seen : dict, optional
        ``{sigma key: Claim}`` already decided (updated in place); the built-in families are added first.
    used : dict, optional
        Filled with ``{subject: [claim id, ...]}``: the S-membership claims each subject's terms use.

    Returns
    -------
    list of Claim
        The claims decided by this call (not those already in ``seen``).
    """
    seen = {} if seen is None else seen
    subjects = [(name, _view(ctrl)) for name, ctrl in subjects]
    out = []
    for fam in (RATIONAL, TANH):
        key = sigma_key(fam.sigma(_Z, SYMPY), _Z)
        if key not in seen:
            seen[key] = claim_saturation_in_S(fam)
            out.append(seen[key])
    labels = {c.id for c in seen.values()}
    for _, ctrl in subjects:
        try:
            shapes = unit_shapes(exact_controller(ctrl))
            terms = ctrl.dissipation(*SYM.errors, *SYM.refs, ops=SYMPY)
        except Exception:  # the law's proof data cannot be read: the subject's claims say so
            continue
        labs = [str(getattr(t, "sector", "sigma")) for t in terms]
        for (sigma, w, _z, _s), lab in zip(shapes, labs):
            key = sigma_key(sigma, w)
            if key in seen:
                if used is not None:
                    used.setdefault(_, []).append(seen[key].id)
                continue
            cid, k = f"S/{lab}", 2
            while cid in labels:
                cid, k = f"S/{lab}-{k}", k + 1
            labels.add(cid)
            seen[key] = membership(sigma, w, name=lab, claim_id=cid)
            out.append(seen[key])
            if used is not None:
                used.setdefault(_, []).append(cid)
    return out


_CONTROLLER_CLAIMS = (
    ("eq19", "(19)", claim_lyapunov_candidate),
    ("eq20", "(20)", claim_dissipation),
    ("eq20-sign", "(20), (9)", claim_dissipation_sign),
    ("eq25", "(25)", claim_theta_equation),
    ("eq27", "(27)", claim_x_equation),
    ("eq22-24", "(22)-(24)", claim_limit_facts),
    ("eq18-14", "(18) => (14)", claim_input_bounds),
    ("worst-case", "(14)", claim_worst_case),
    ("backends", "(15)", claim_backends),
)


def _form_free_claims(domain):
    """The form-free claims (14) and (22)-(24), for laws that are not of the form (15)."""
    return (
        ("eq14", "(14)", lambda c, s: claim_input_bounds_free(c, s, domain)),
        ("zero-set", "(22)-(24)", lambda c, s: claim_zero_set(c, s, domain)),
    )


def controller_claims(controller, subject: str, proved_families=None) -> list[Claim]:
    """The claims of Theorem 1's proof for one controller (every claim that applies; the others say why not).

    First the hypotheses as a set (:func:`derivations.theorem1.formfree.claim_hypothesis_set`); then the claims
    of the proof; a law that is not of the form (15) gets the form-free (14) and zero-set claims in place of
    (18) => (14), (22)-(24), (25), (27) and the worst-case search. A claim whose check raises (a law that
    SymPy, NumPy or CasADi cannot evaluate as the claim needs) is "not established" with the exception as
    its reason, never a pass.

    Parameters
    ----------
    controller : controller
        Any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``, ``v_max``,
        ``omega_max``); a :class:`~toolkit.controllers.base.Form15` gets the claims about (15) too.
    subject : str
        The name the claims' ids start with (``"<subject>/eq20"``).
    proved_families : optional
        Ignored (the S-membership is decided per expression, not per family name); kept for callers.

    Returns
    -------
    list of Claim
        The hypotheses claim first, then the claims of the proof in the reports' order.
    """
    out = []
    law, controller = controller, _view(controller)
    reset_log(controller)
    try:
        hyp, domain = claim_hypothesis_set(controller, subject)
    except Exception as exc:  # noqa: BLE001 - reported, not swallowed
        hyp, domain = _raised(subject, "hypotheses", "Theorem 1", exc), ()
    hyp = guard_extras(hyp, law, controller)
    out.append(hyp)
    reset_log(controller)
    try:
        out.append(guard_extras(claim_domain(controller, subject, domain), law, controller))
    except Exception as exc:  # noqa: BLE001 - reported, not swallowed
        out.append(_raised(subject, "domain", "(13)", exc))
    table = list(_CONTROLLER_CLAIMS)
    if not isinstance(controller, Form15):
        table = table[:-1] + list(_form_free_claims(domain)) + table[-1:]
    for cid, eq, fn in table:
        if hyp.verdict == FAILS and cid in ("eq18-14", "worst-case", "eq14", "zero-set"):
            out.append(not_applicable(subject, cid, eq, f"the hypotheses are refused: {hyp.note}"))
            continue
        reset_log(controller)
        try:
            out.append(guard_extras(fn(controller, subject), law, controller))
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


def _view(controller):
    """The law as the claims see it (:func:`~derivations.theorem1.signature.quantified`), or the law itself."""
    try:
        return quantified(controller)
    except Exception:  # noqa: BLE001 - not copyable: the guard makes every claim "checked numerically"
        return controller


def guard_extras(claim, law, view):
    """``claim``, or the same claim "checked numerically" when it did not quantify over the law's extras.

    A law that takes ``t``, ``v_ref_dot`` or ``omega_ref_dot`` is established only on claims that quantified
    over them: a claim that holds (or holds under assumptions) is kept only when the law entered it through
    the view of :func:`~derivations.theorem1.signature.quantified` and no call held the extras at fixed
    values (:func:`~derivations.theorem1.signature.fixed_calls`). Failures and other verdicts are kept.

    Parameters
    ----------
    claim : Claim
        The claim as decided.
    law : controller
        The law as given.
    view : controller
        The law the claim was run on.

    Returns
    -------
    Claim
    """
    import dataclasses

    from ..engine.claim import ASSUMED, HOLDS

    if claim.verdict not in (HOLDS, ASSUMED) or not takes_extras(law):
        return claim
    if view is law:
        why = "the law could not be viewed with its extra arguments quantified"
    elif fixed_calls(view):
        why = "a call held them at their defaults (" + ", ".join(sorted({m for m, _ in fixed_calls(view)})) + ")"
    else:
        return claim
    return dataclasses.replace(
        claim,
        verdict=NUMERIC,
        note=claim.note + f" Not proved for every t >= 0 and every reference acceleration: {why}.",
    )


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
    """Every claim, and the overall verdict per subject.

    Parameters
    ----------
    subjects : list of (str, controller), optional
        Controllers to check; default :func:`~derivations.theorem1.subjects.default_subjects`.
    progress : callable, optional
        Called with each finished claim (the CLI prints a line per claim).
    model : bool
        Include the claims about the model and the shaping functions (default True).

    Returns
    -------
    (list of Claim, dict of str to LawVerdict)
        The claims in the reports' order, and ``{subject: LawVerdict}``.
    """
    subjects = default_subjects() if subjects is None else subjects
    used: dict = {}
    out = []

    def emit(c):
        out.append(c)
        if progress is not None:
            progress(c)

    if model:
        for f in MODEL_CLAIMS + SHAPING_CLAIMS:
            emit(f())
    for c in shape_claims(subjects, used=used):
        emit(c)
    verdicts = {}
    for name, ctrl in subjects:
        for c in controller_claims(ctrl, name):
            emit(c)
        verdicts[name] = overall(out, name, used.get(name, []))
    return out, verdicts


def run_claims(subjects=None, progress=None, model=True) -> list[Claim]:
    """Evaluate every claim.

    Parameters
    ----------
    subjects : list of (str, controller), optional
        Controllers to check; default :func:`~derivations.theorem1.subjects.default_subjects`.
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
        for f in MODEL_CLAIMS + SHAPING_CLAIMS:
            emit(f())
    for c in shape_claims(subjects):
        emit(c)
    for name, ctrl in subjects:
        for c in controller_claims(ctrl, name):
            emit(c)
    return out
