"""The subjects of the symbolic claims: a user's controller (loaded and checked), the built-in and baseline laws.

Shared by ``derive``, ``report``, ``reproduce`` and ``compare``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path as FsPath

import toolkit.report as report
from toolkit.cli.common import _out
from toolkit.controllers.loading import load_law as _load_controller
from toolkit.errors import ParameterError, ToolkitError

__all__ = ["baseline_claims", "baseline_subjects"]


def _check_proof_data(c, spec):
    """The law and its proof data must evaluate with the SymPy backend: else one line, exit 2."""
    import sympy as sp

    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF
    from toolkit.model.ops import SYMPY

    x, y, th = sp.symbols("x_e y_e theta_e", real=True)
    what = "the law"
    try:
        for e in c(x, y, th, V_REF, OMEGA_REF, ops=SYMPY):
            sp.sympify(e, strict=True)  # a string or an opaque object is not an expression
        what = "lyapunov"
        sp.sympify(c.lyapunov(x, y, th, ops=SYMPY), strict=True)
        what = "dissipation"
        for t in c.dissipation(x, y, th, V_REF, OMEGA_REF, ops=SYMPY):
            sp.sympify(t.weight, strict=True), sp.sympify(t.phi(sp.Symbol("z", real=True)), strict=True)
    except ToolkitError:
        raise
    except Exception as exc:
        msg = " ".join(str(exc).split())[:160]
        raise ParameterError(f"--controller: {spec}: SymPy cannot read {what}: {type(exc).__name__}: {msg}") from None


def _subjects(args):
    if getattr(args, "baselines", False):
        base, desc = _subjects(type("A", (), {"controller": args.controller, "name": args.name})())
        extra, edesc = baseline_subjects()
        return base + extra, {**desc, **edesc}
    if args.controller:
        c = _load_controller(args.controller)
        _check_proof_data(c, args.controller)
        return [(args.name or "user", c)], {args.name or "user": report.user_subject_description(args.controller)}
    import derivations

    return derivations.default_subjects(), report.subject_descriptions()


def _run_claims(args, quiet=False):
    claims, _, desc, total = _run_theorem1(args, quiet)
    return claims, desc, total


def _run_theorem1(args, quiet=False):
    """``(claims, {subject: LawVerdict}, descriptions, seconds)``; prints a line per claim unless quiet."""
    import derivations

    subjects, desc = _subjects(args)
    t0 = time.perf_counter()

    def line(c):
        if not quiet:
            _out(
                f"{c.verdict.value.upper() if c.verdict == 'fails' else c.verdict.value:<24} {c.id:<34} "
                f"{c.equation:<18} {c.seconds:6.3f} s"
            )
            if c.verdict == "fails" and c.residual is not None:
                import sympy as sp

                _out(f"    residual: {sp.sstr(c.residual)[:400]}")
            if c.verdict == "fails" and c.counterexample:
                _out(f"    counterexample: {json.dumps(c.counterexample, sort_keys=True)[:400]}")
            if c.verdict in ("not applicable", "checked numerically") and c.note:
                _out(f"    why: {c.note[:300]}")
            if c.verdict == "holds under assumptions" and c.numbers.get("assumptions"):
                _out(f"    assumes: {'; '.join(c.numbers['assumptions'])[:300]}")

    claims, verdicts = derivations.run_theorem1(subjects, progress=line)
    return claims, verdicts, desc, time.perf_counter() - t0


def _stage_theorem1(stage, out_dir, claims, desc, verdicts=None):
    import derivations
    import toolkit.report as report

    if verdicts is None:  # the shapes of all subjects: for the built-ins (none fails) the same verdicts
        shapes = [c.id for c in claims if c.id.startswith(("S/", "eq10"))]
        subjects = list(dict.fromkeys(c.subject for c in claims if c.subject))
        verdicts = {s: derivations.overall(claims, s, shapes) for s in subjects}
    laws = [v.to_dict() for v in verdicts.values()]
    out_dir = FsPath(out_dir)
    stage.add(out_dir / "theorem1.md", report.theorem1_markdown(claims, desc, laws))
    stage.add(out_dir / "theorem1.html", report.theorem1_html(claims, desc, laws))
    stage.add(out_dir / "theorem1.json", report.theorem1_json(claims, desc, laws))


def _baseline_laws():
    from toolkit.controllers import JLN2001, Jiang1997, Kanayama1990

    return [
        ("kanayama1990", Kanayama1990(1.0, 220.0, 14.5)),
        ("jiang1997", Jiang1997(0.725, 1.0, 220.0)),
        ("jln2001-reconstructed", JLN2001(22.0, 0.05, 20.0, 1.45, 0.5)),
    ]


def baseline_subjects():
    """``(subjects, descriptions)`` of the baseline laws for ``cftc derive --baselines``."""
    return _baseline_laws(), report.baseline_descriptions()


def baseline_claims():
    """The Lyapunov claims (19), (20) and the sign of (20) for each baseline law, on its own terms.

    The baselines' papers state their V on the wrapped heading error theta_e in (-pi, pi] (Kanayama's
    ``1 - cos theta_e`` is positive definite and proper only there), so (19) is checked on that domain
    here; on theta_e in R, as Theorem 1 needs, ``cftc derive --baselines`` refutes it.
    """
    import derivations
    from derivations.theorem1 import claim_dissipation, claim_dissipation_sign, claim_lyapunov_candidate, functions

    laws = _baseline_laws()
    from toolkit.model.shaping import TANH

    proved = {"tanh": functions.claim_saturation_in_S(TANH).verdict == derivations.HOLDS}
    out = []
    for name, law in laws:
        out += [
            claim_lyapunov_candidate(law, name, theta_domain="circle"),
            claim_dissipation(law, name),
            claim_dissipation_sign(law, name, proved),
        ]
    return out
