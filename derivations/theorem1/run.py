"""Every claim of Theorem 1 for a set of subjects, in the order the reports list them, and the verdict per law.

The claims about the model and the shaping functions come once; then the S-membership of every unit
shape the subjects' dissipation terms use (decided per expression, cached); then, per subject, the
hypotheses as a set and the claims of the proof (:func:`controller_claims`). A claim whose check raises
is "not established" (the hypotheses) or fails (the others), with the exception as its reason, never a pass.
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
from .subjects import default_subjects
from .verdict import overall
from .worstcase import claim_worst_case

__all__ = ["shape_claims", "controller_claims", "run_theorem1", "run_claims"]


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
    try:
        hyp, domain = claim_hypothesis_set(controller, subject)
    except Exception as exc:  # noqa: BLE001 - reported, not swallowed
        hyp, domain = _raised(subject, "hypotheses", "Theorem 1", exc), ()
    out.append(hyp)
    try:
        out.append(claim_domain(controller, subject, domain))
    except Exception as exc:  # noqa: BLE001 - reported, not swallowed
        out.append(_raised(subject, "domain", "(13)", exc))
    table = list(_CONTROLLER_CLAIMS)
    if not isinstance(controller, Form15):
        table = table[:-1] + list(_form_free_claims(domain)) + table[-1:]
    for cid, eq, fn in table:
        if hyp.verdict == FAILS and cid in ("eq18-14", "worst-case", "eq14", "zero-set"):
            out.append(not_applicable(subject, cid, eq, f"the hypotheses are refused: {hyp.note}"))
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
