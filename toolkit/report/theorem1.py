"""Theorem 1's claims rendered as Markdown (GitHub LaTeX), self-contained HTML (MathML) and JSON.

Pure functions from objects to strings: the CLI writes them. The output is deterministic (no
timings, no dates, sorted keys), so a test can regenerate the reports and fail when the committed
ones are stale.
"""

from __future__ import annotations

import html
import json

from toolkit.report.mathml import tex_to_mathml

__all__ = [
    "theorem1_markdown",
    "theorem1_html",
    "theorem1_json",
    "VERDICT_MARK",
    "subject_descriptions",
    "baseline_descriptions",
    "user_subject_description",
]


VERDICT_MARK = {
    "holds": "holds",
    "holds under assumptions": "holds under assumptions",
    "checked numerically": "checked numerically",
    "fails": "FAILS",
    "not applicable": "n/a",
}

_VERDICTS_TEXT = (
    "Verdicts: **holds** means proved symbolically from the code and the declared domain, nothing assumed; "
    "**holds under assumptions** means proved using the listed hypotheses, which are not themselves proved "
    "(hypotheses on the references are enforced by the pre-run check `cftc check` and the online check of a "
    "run); **checked numerically** means supported by numerical evidence only (a sample or an optimiser found "
    "no counterexample); **FAILS** carries a residual or a counterexample; **n/a** says why the claim does "
    "not apply. Each law then gets one overall verdict: **established** (every hypothesis of Theorem 1 is proved, "
    "or proved under the listed assumptions on the references), **refuted** (a claim fails with a verified "
    "counterexample or residual), **not established** (nothing is refuted, but a hypothesis is only checked "
    "numerically or not proved) or **not established on R** (everything is proved, but on a part of R only, "
    "named in terms of the references); `cftc derive` exits 0 only when every law is established."
)


def _laws_md(laws) -> list[str]:
    if not laws:
        return []
    out = ["## Overall verdict per law", "", "| law | Theorem 1 | failed / not proved / assumed |", "|---|---|---|"]
    for law in laws:
        why = law["failed"] or law["missing"] or law["assumptions"]
        out.append(f"| `{law['subject']}` | **{law['verdict']}** | {len(why)} item(s) |")
    return out + [""]


_INTRO = (
    "Each claim below is a statement of Kostić et al., *Collision-free tracking control of unicycle "
    "mobile robots* (CDC 2009), checked symbolically against the toolkit's own code: the expressions "
    "come from evaluating `toolkit.controllers.Kostic2009`, `toolkit.model.unicycle` and `toolkit.model.shaping` with "
    "the SymPy backend, never from retyped formulas. If the control law in the code changes, these "
    "verdicts change. Regenerate with `cftc report`; check with `cftc derive`."
)


def _case_text():
    from toolkit.fleet.assumptions import CASE_1, CASE_2

    return CASE_1, CASE_2


_HYPOTHESES = [
    (
        "Theorem 1's own conditions",
        "|v_ref(t)| < v_max and |omega_ref(t)| < omega_max for all t >= 0: the set R of "
        "admissible references over which claim eq18-14 quantifies.",
    ),
    ("(18a)", "k_y, k_xy, c_x, c_theta are positive constants."),
    (
        "(18b), (18c)",
        "k_x(t) <= v_max - |v_ref(t)| and k_theta(t) <= omega_max - |omega_ref(t)| - k_y |v_ref(t)|, "
        "with k_x(t), k_theta(t) > 0 (the saturation levels of (15) must be positive). Where a schedule is "
        "positive only "
        "on part of R (a margin, or (32)'s k_theta at large |omega_ref| + 11 |v_ref|), that sub-domain is a hypothesis "
        "on the references, checked before and during a run.",
    ),
    (
        "(23)",
        "k_x(t) and k_theta(t) uniformly positive (inf over t > 0): without it x_e phi_x -> 0 need not give "
        "x_e -> 0. Constant gains satisfy it by (18a); for schedules the pre-run check reports min k_x and min "
        "k_theta.",
    ),
    ("Case 1 (as checked)", None),
    ("Case 2 (as checked)", None),
    (
        "The paper's wording",
        'Theorem 1 says v_ref is "nonzero" in case 1 and omega_ref "nonzero" in case 2. '
        "Lemma 1 "
        "and (26) need them bounded away from 0 along the run; the check classifies each sample with the thresholds "
        "above, which is what it can verify on sampled references.",
    ),
]

_ARGUMENT = [
    (
        "Boundedness",
        "By (19) and (20), V is positive definite, proper and nonincreasing along the closed loop, "
        "so the errors are uniformly bounded.",
    ),
    (
        "(21)-(22), Barbalat",
        "V is bounded below and nonincreasing, so the integral of -dV/dt over [0, oo) is finite: "
        "x_e phi_x and theta_e phi_theta are in L1. Where k_x(t), k_theta(t) are constant or scheduled on uniformly "
        "continuous references they are uniformly continuous, since the errors solve (4) driven by bounded inputs; "
        "with (32)'s k_theta(t) scheduled on omega_ref, a jump of omega_ref at a line/arc knot makes them jump, so "
        "the argument holds piecewise, between the knots (claim eq25). Barbalat's lemma gives their limit 0, and "
        "the zero sets of x_e phi_x(c_x x_e) and theta_e phi_theta(c_theta theta_e) (claim eq22-24), with k_x, "
        "k_theta uniformly positive, give (23): x_e -> 0 and theta_e -> 0.",
    ),
    (
        "(24), case 1",
        "With v_ref bounded away from 0, Lemma 1 applied to (25) (claim eq25) shows the y_e term of (26) "
        "tends to 0; with (17), (23) and v_ref bounded away from 0 its zero set, taken from the code's omega at "
        "x_e = theta_e = 0 (claim eq22-24), gives y_e -> 0.",
    ),
    (
        "(24), case 2",
        "With v_ref -> 0 and omega_ref bounded away from 0 and uniformly continuous, Lemma 1 applied "
        "to (27) (claim eq27) gives y_e omega_ref -> 0, hence y_e -> 0.",
    ),
    (
        "(14)",
        "The input limits follow from (18) for every admissible reference and state by claim eq18-14; the "
        "worst-case search is numerical evidence only.",
    ),
    (
        "(32b)",
        "The paper prints (32b) as k_theta(t) = omega_max - |omega_ref| - 11 v_ref; the code (and (18c)) "
        "use 11 |v_ref|. They agree for v_ref >= 0, the paper's experiments; for v_ref < 0 the printed form would "
        "break (18c).",
    ),
]


def _hypotheses_rows():
    c1, c2 = _case_text()
    out = []
    for head, text in _HYPOTHESES:
        if text is None:
            text = c1 if head.startswith("Case 1") else c2
        out.append((head, text))
    return out


def _claims_by_subject(claims):
    general = [c for c in claims if not c.subject]
    subjects = []
    for c in claims:
        if c.subject and c.subject not in subjects:
            subjects.append(c.subject)
    return general, {s: [c for c in claims if c.subject == s] for s in subjects}


def _latex(expr) -> str:
    import sympy as sp

    return sp.latex(expr)


def _md_claim(c) -> list[str]:
    out = [f"#### `{c.id}` {c.equation}: {c.title}", "", f"**Verdict: {VERDICT_MARK.get(c.verdict, c.verdict)}.**", ""]
    if c.statement:
        out += ["$$", c.statement, "$$", ""]
    if c.hypotheses:
        out += ["Hypotheses: " + "; ".join(f"${h}$" for h in c.hypotheses) + ".", ""]
    if c.formula is not None:
        out += ["Derived from the code:", "", "$$", _latex(c.formula), "$$", ""]
    if c.residual is not None:
        out += ["Residual (should be 0):", "", "$$", _latex(c.residual), "$$", ""]
    if c.counterexample:
        out += ["Counterexample / failed conditions: `" + json.dumps(c.counterexample, sort_keys=True) + "`", ""]
    pts = c.numbers.get("points") if c.numbers else None
    if pts:
        out += [
            "| v_ref [m/s] | omega_ref [rad/s] | sup abs(v) | v_max | ratio | sup abs(omega) | omega_max | ratio |",
            "|---:|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for p in pts:
            out.append(
                f"| {p['v_ref']:.4g} | {p['omega_ref']:.4g} | {p['sup_v']:.4g} | {p['bound_v']:.4g} | "
                f"{p['ratio_v']:.4f} | {p['sup_omega']:.4g} | {p['bound_omega']:.4g} | {p['ratio_omega']:.4f} |"
            )
        out.append("")
    if c.note:
        out += [c.note, ""]
    return out


def theorem1_markdown(claims, subjects_desc: dict, laws=None) -> str:
    """The Theorem 1 report in Markdown with LaTeX math (GitHub renders ``$$...$$``).

    Parameters
    ----------
    claims : list of Claim
        The derivations' claims, in report order.
    subjects_desc : dict
        ``{subject: description}`` of the controllers checked.
    laws : list of dict, optional
        The overall verdict per law (``LawVerdict.to_dict()`` of the derivations).

    Returns
    -------
    str
        The Markdown document, deterministic (no timings, no dates).
    """
    general, by_subject = _claims_by_subject(claims)
    counts = _counts(claims)
    out = [
        "# Theorem 1, regenerated from the code",
        "",
        _INTRO,
        "",
        _VERDICTS_TEXT,
        "",
        f"**{len(claims)} claims: {counts}.**",
        "",
    ]
    out += _laws_md(laws)
    out += [
        "## Theorem 1's hypotheses, as the code checks them",
        "",
    ]
    out += [f"- **{h}.** {t}" for h, t in _hypotheses_rows()]
    out += ["", "## Summary", "", "| claim | equation | subject | verdict |", "|---|---|---|---|"]
    for c in claims:
        out.append(f"| `{c.id}` | {c.equation} | {c.subject or 'model'} | {VERDICT_MARK.get(c.verdict, c.verdict)} |")
    out += ["", "## Controllers checked", ""]
    for s, d in subjects_desc.items():
        out.append(f"- `{s}`: {d}")
    out += ["", "## Findings", ""] + [f"- {f}" for f in _findings(claims)] + [""]
    out += ["## The model and the shaping functions", ""]
    for c in general:
        out += _md_claim(c)
    for s, cs in by_subject.items():
        out += [f"## Proof of Theorem 1 for `{s}`", ""]
        for c in cs:
            out += _md_claim(c)
    out += ["## The limit arguments, in words", ""]
    for head, text in _ARGUMENT:
        out += [f"- **{head}.** {text}"]
    out.append("")
    return "\n".join(out)


def _counts(claims) -> str:
    from collections import Counter

    n = Counter(str(c.verdict) for c in claims)
    order = ["holds", "holds under assumptions", "checked numerically", "fails", "not applicable"]
    return ", ".join(f"{n[k]} {k}" for k in order if n[k])


def _findings(claims) -> list[str]:
    out = []
    for c in claims:
        if c.id.endswith("/worst-case") and c.numbers.get("points"):
            pts = c.numbers["points"]
            rv, rw = [p["ratio_v"] for p in pts], [p["ratio_omega"] for p in pts]
            out.append(
                f"`{c.subject}` (numerical evidence): over the admissible references searched, sup |v| reaches "
                f"{min(rv):.0%} to {max(rv):.0%} of v_max and sup |omega| {min(rw):.0%} to {max(rw):.0%} of "
                "omega_max (see the worst-case table)."
            )
        if c.id.endswith("/eq18-14") and c.numbers.get("assumptions"):
            out.append(
                f"`{c.subject}`: (18) => (14) is proved on the sub-domain of R where "
                + ", ".join(c.numbers["assumptions"])
                + "; that sub-domain is a hypothesis on the references."
            )
        if c.id.endswith("/eq25") and c.numbers.get("depends_on_omega_ref"):
            out.append(
                f"`{c.subject}`: (25) depends on omega_ref through the scheduled k_theta(t); the paper's "
                "remark that case 1 needs no uniform continuity of omega_ref holds for a constant k_theta."
            )
        if c.verdict == "fails":
            out.append(f"`{c.id}` FAILS: {c.title}.")
    if not out:
        out.append("Every claim holds.")
    out.append(
        "(32b): the paper prints k_theta(t) = omega_max - |omega_ref| - 11 v_ref; the code uses 11 |v_ref| "
        "as (18c) requires (the same for v_ref >= 0)."
    )
    return out


# ------------------------------------------------------------------ HTML

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;
line-height:1.45;color:#1b1b1b}
h1{font-size:1.6rem}h2{font-size:1.25rem;margin-top:2rem;border-bottom:1px solid #ddd}
h4{margin-bottom:.3rem}
.claim{border-left:4px solid #2e7d32;padding:.2rem 1rem;margin:1rem 0;background:#fafafa}
.claim.fails{border-color:#c62828}.claim.cond{border-color:#f9a825}.claim.num{border-color:#1565c0}
.claim.na{border-color:#9e9e9e}
.v{font-weight:600}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.2rem .5rem;text-align:right}
code{background:#f0f0f0;padding:0 .2rem}math[display=block]{margin:.5rem 0}
td:first-child,th:first-child{text-align:left}
"""


def _inline(text: str) -> str:
    """Escape text for HTML, turning the Markdown `code` and *emphasis* of the prose into tags."""
    import re

    out = html.escape(text)
    out = re.sub(r"`([^`]+)`", r"<code>\1</code>", out)
    out = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", out)
    return re.sub(r"\*([^*]+)\*", r"<em>\1</em>", out)


def _mathml(expr) -> str:
    from sympy.printing.mathml import mathml

    body = mathml(expr, printer="presentation")
    return f'<math xmlns="http://www.w3.org/1998/Math/MathML" display="block">{body}</math>'


def _html_claim(c) -> str:
    cls = {
        "fails": "fails",
        "holds under assumptions": "cond",
        "checked numerically": "num",
        "not applicable": "na",
    }.get(str(c.verdict), "")
    parts = [
        f'<div class="claim {cls}" id="{html.escape(c.id)}">',
        f"<h4><code>{html.escape(c.id)}</code> {html.escape(c.equation)}: {html.escape(c.title)}</h4>",
        f'<p class="v">Verdict: {html.escape(VERDICT_MARK.get(c.verdict, c.verdict))}</p>',
    ]
    if c.hypotheses:
        parts.append("<p>Hypotheses:</p>" + "".join(tex_to_mathml(h) for h in c.hypotheses))
    if c.formula is not None:
        parts.append("<p>Derived from the code:</p>" + _mathml(c.formula))
    if c.residual is not None:
        parts.append("<p>Residual (should be 0):</p>" + _mathml(c.residual))
    if c.counterexample:
        parts.append(f"<p>Counterexample: <code>{html.escape(json.dumps(c.counterexample, sort_keys=True))}</code></p>")
    pts = c.numbers.get("points") if c.numbers else None
    if pts:
        rows = "".join(
            f"<tr><td>{p['v_ref']:.4g}</td><td>{p['omega_ref']:.4g}</td><td>{p['sup_v']:.4g}</td><td>{p['bound_v']:.4g}</td>"
            f"<td>{p['ratio_v']:.4f}</td><td>{p['sup_omega']:.4g}</td><td>{p['bound_omega']:.4g}</td><td>{p['ratio_omega']:.4f}</td></tr>"
            for p in pts
        )
        parts.append(
            "<table><tr><th>v_ref</th><th>omega_ref</th><th>sup |v|</th><th>v_max</th><th>ratio</th>"
            f"<th>sup |omega|</th><th>omega_max</th><th>ratio</th></tr>{rows}</table>"
        )
    if c.note:
        parts.append(f"<p>{html.escape(c.note)}</p>")
    parts.append("</div>")
    return "\n".join(parts)


def theorem1_html(claims, subjects_desc: dict, laws=None) -> str:
    """The Theorem 1 report as one self-contained HTML file (MathML from SymPy, no network).

    Parameters
    ----------
    claims, subjects_desc, laws
        As for :func:`theorem1_markdown`.

    Returns
    -------
    str
        The HTML document, deterministic (no timings, no dates).
    """
    general, by_subject = _claims_by_subject(claims)
    body = [
        f"<h1>Theorem 1, regenerated from the code</h1><p>{_inline(_INTRO)}</p>",
        f"<p>{_inline(_VERDICTS_TEXT)}</p>",
        f"<p><b>{len(claims)} claims: {html.escape(_counts(claims))}.</b></p>",
        (
            "<h2>Overall verdict per law</h2><table><tr><th>law</th><th>Theorem 1</th></tr>"
            + "".join(
                f"<tr><td><code>{html.escape(law['subject'])}</code></td><td><b>{html.escape(law['verdict'])}</b>"
                "</td></tr>"
                for law in laws
            )
            + "</table>"
        )
        if laws
        else "",
        "<h2>Theorem 1's hypotheses, as the code checks them</h2><ul>"
        + "".join(f"<li><b>{html.escape(h)}.</b> {html.escape(t)}</li>" for h, t in _hypotheses_rows())
        + "</ul>",
        "<h2>Summary</h2><table><tr><th>claim</th><th>equation</th><th>subject</th><th>verdict</th></tr>",
    ]
    for c in claims:
        body.append(
            f'<tr><td style="text-align:left"><a href="#{html.escape(c.id)}"><code>{html.escape(c.id)}</code></a></td>'
            f"<td>{html.escape(c.equation)}</td><td>{html.escape(c.subject or 'model')}</td>"
            f"<td>{html.escape(VERDICT_MARK.get(c.verdict, c.verdict))}</td></tr>"
        )
    body.append("</table><h2>Controllers checked</h2><ul>")
    body += [f"<li><code>{html.escape(s)}</code>: {html.escape(d)}</li>" for s, d in subjects_desc.items()]
    body.append("</ul><h2>Findings</h2><ul>" + "".join(f"<li>{_inline(f)}</li>" for f in _findings(claims)) + "</ul>")
    body.append("<h2>The model and the shaping functions</h2>")
    body += [_html_claim(c) for c in general]
    for s, cs in by_subject.items():
        body.append(f"<h2>Proof of Theorem 1 for <code>{html.escape(s)}</code></h2>")
        body += [_html_claim(c) for c in cs]
    body.append("<h2>The limit arguments, in words</h2><ul>")
    body += [f"<li><b>{html.escape(h)}.</b> {html.escape(t)}</li>" for h, t in _ARGUMENT]
    body.append("</ul>")
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>Theorem 1, regenerated</title>'
        f"<style>{_CSS}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def theorem1_json(claims, subjects_desc: dict, laws=None) -> str:
    """Claims and verdicts as JSON (sorted keys, no timings); ``laws``: the overall verdict per law.

    Parameters
    ----------
    claims, subjects_desc, laws
        As for :func:`theorem1_markdown`.

    Returns
    -------
    str
        A JSON object with ``report``, ``subjects``, ``all_hold`` (no claim fails), ``laws`` and ``claims``
        (each ``Claim.to_dict()``), indented, keys sorted, ending with a newline.
    """
    data = {
        "report": "theorem1",
        "subjects": subjects_desc,
        "all_hold": all(c.verdict != "fails" for c in claims),
        "laws": list(laws or []),
        "claims": [c.to_dict() for c in claims],
    }
    return json.dumps(data, indent=2, sort_keys=True) + "\n"


def subject_descriptions() -> dict[str, str]:
    """The built-in subjects of the claims (``derivations.default_subjects()``), by name: what each one is.

    Returns
    -------
    dict of str to str
        ``{subject: description}``, gains and limits in the paper's units (m/s, rad/s).
    """
    return {
        "paper-32": "controller (32) of the experiments: k_y = 11, k_xy = c_x = 20, c_theta = 0.5, tanh, "
        "k_x = v_max - |v_ref|, k_theta = omega_max - |omega_ref| - 11 |v_ref| (the paper prints 11 v_ref), "
        "v_max = 0.1, omega_max = 2",
        "general-15-tanh": "controller (15) with every gain a positive symbol, constant k_x, k_theta, tanh (10b)",
        "general-15-rational": (
            "controller (15) with every gain a positive symbol, constant k_x, k_theta, rational (10a)"
        ),
        "general-15-scheduled": "controller (15) with every gain a positive symbol and the schedules of (32) with "
        "symbolic margins: k_x = v_max - |v_ref| - m_x, k_theta = omega_max - |omega_ref| "
        "- k_y |v_ref| - m_theta, tanh (10b)",
    }


def baseline_descriptions() -> dict[str, str]:
    """The baseline laws of ``cftc derive --baselines`` and ``cftc compare``, by name, with their gains.

    Returns
    -------
    dict of str to str
        ``{law: description}``.
    """
    return {
        "kanayama1990": "Kanayama et al. 1990, K_x = 1, K_y = 220, K_theta = 14.5",
        "jiang1997": "Jiang & Nijmeijer 1997, c_1 = 0.725, c_2 = 1, gamma = 220",
        "jln2001-reconstructed": "Jiang, Lefeber & Nijmeijer 2001 (RECONSTRUCTED), l = 22, tanh saturations",
    }


def user_subject_description(spec: str) -> str:
    """The description of a user's controller given as ``FILE.py:NAME`` or ``module:NAME``.

    Parameters
    ----------
    spec : str
        The controller's ``FILE.py:NAME`` or ``module:NAME``.

    Returns
    -------
    str
        ``"user controller <spec>"``.
    """
    return f"user controller {spec}"
