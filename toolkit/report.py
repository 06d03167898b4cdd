"""Claims and results rendered as Markdown (GitHub LaTeX), self-contained HTML (MathML) and JSON.

Pure functions from objects to strings: the CLI writes them. The output is
deterministic (no timings, no dates, sorted keys), so a test can regenerate
the reports and fail when the committed ones are stale.
"""

from __future__ import annotations

import html
import json

__all__ = [
    "theorem1_markdown",
    "theorem1_html",
    "theorem1_json",
    "VERDICT_MARK",
    "experiments_summary",
    "experiments_reproduced",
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
    "not apply."
)

_INTRO = (
    "Each claim below is a statement of Kostić et al., *Collision-free tracking control of unicycle "
    "mobile robots* (CDC 2009), checked symbolically against the toolkit's own code: the expressions "
    "come from evaluating `toolkit.controllers.Kostic2009`, `toolkit.unicycle` and `toolkit.shaping` with "
    "the SymPy backend, never from retyped formulas. If the control law in the code changes, these "
    "verdicts change. Regenerate with `cftc report`; check with `cftc derive`."
)


def _case_text():
    from .assumptions import CASE_1, CASE_2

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


def theorem1_markdown(claims, subjects_desc: dict) -> str:
    """The Theorem 1 report in Markdown with LaTeX math (GitHub renders ``$$ ... $$``).

    Parameters
    ----------
    claims : list of Claim
    subjects_desc : dict
        ``{subject: description}`` of the controllers checked.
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


def theorem1_html(claims, subjects_desc: dict) -> str:
    """The Theorem 1 report as one self-contained HTML file (MathML from SymPy, no network)."""
    general, by_subject = _claims_by_subject(claims)
    body = [
        f"<h1>Theorem 1, regenerated from the code</h1><p>{_inline(_INTRO)}</p>",
        f"<p>{_inline(_VERDICTS_TEXT)}</p>",
        f"<p><b>{len(claims)} claims: {html.escape(_counts(claims))}.</b></p>",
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


def theorem1_json(claims, subjects_desc: dict) -> str:
    """Claims and verdicts as JSON (sorted keys, no timings)."""
    data = {
        "report": "theorem1",
        "subjects": subjects_desc,
        "all_hold": all(c.verdict != "fails" for c in claims),
        "claims": [c.to_dict() for c in claims],
    }
    return json.dumps(data, indent=2, sort_keys=True) + "\n"


def _fmt_s(x: float) -> str:
    return "not settled" if x == float("inf") else f"{x:.2f}"


def comparison_markdown(results: dict, verdicts, baseline_claims, disturbances: str) -> str:
    """``reports/comparison.md``: one table per experiment, the verdicts, local modes, baseline proofs."""
    lat, low, blend, tuning, modes = (
        results["lateral"][0],
        results["low_speed"][0],
        results["blend"][0],
        results["tuning"][0],
        results["modes"][0],
    )
    out = [
        "# The paper's claimed advantages, measured",
        "",
        "Generated by `cftc compare`. Every controller runs in the same sampled-data loop at 25 Hz with "
        "v_max = 0.1 m/s and omega_max = 2 rad/s. The baselines are matched to (32) at v_ref = 0.05 m/s: "
        "their linearisations about zero error have the same poles (table below), so the experiments "
        "compare global, saturated behaviour, not tunings. Unsaturated laws are wrapped to respect (14), "
        "by clipping each input or by scaling both (curvature-preserving). The law of Jiang, Lefeber & "
        "Nijmeijer 2001 (the paper's [8]) is **reconstructed** from its Lyapunov function. No text of [8] "
        "was available.",
        "",
        "## Verdicts",
        "",
        "| claim | verdict | numbers |",
        "|---|---|---|",
    ]
    for claim, verdict, text in verdicts:
        out.append(f"| {claim} | **{verdict}** | {text} |")
    out += [
        "",
        "## Experiment 1: large lateral errors",
        "",
        "Straight reference at 0.05 m/s; the robot starts y0 to the side, heading along the path. Settling: "
        "the last time the position error |e_xy| is at least 1 cm (|y_e| alone is in the robot frame and can "
        "be small while a robot turned toward the path is still far away; its settling time is listed too). "
        "At a limit means |v| >= 0.999 v_max or |omega| >= 0.999 omega_max.",
        "",
        "| controller | saturation | y0 [m] | settle abs(e_xy) [s] | settle abs(y_e) [s] | peak abs(omega) "
        "[rad/s] | at a limit |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in lat:
        out.append(
            f"| {r['controller']} | {r['saturation']} | {r['y0']:g} | {_fmt_s(r['settle_s'])} | "
            f"{_fmt_s(r['settle_ye_s'])} | {r['peak_abs_omega']:.3f} | {100 * r['saturated_fraction']:.1f} % |"
        )
    out += [
        "",
        "![experiment 1](comparison/lateral_y0_1.png)",
        "",
        "## Experiment 2: low speed under disturbances",
        "",
        f"Circle of radius 0.5 m; {disturbances}. "
        "The same noise sequence is used for every controller. Errors are over the last half of an 80 s run.",
        "",
        "| controller | v_ref [m/s] | RMS position [mm] | peak position [mm] | RMS heading [rad] | peak abs(omega) |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for r in low:
        out.append(
            f"| {r['controller']} | {r['v_ref']:g} | {r['rms_position_mm']:.2f} | {r['peak_position_mm']:.2f} | "
            f"{r['rms_heading_rad']:.4f} | {r['peak_abs_omega']:.3f} |"
        )
    out += [
        "",
        "![experiment 2](comparison/low_speed.png)",
        "",
        "## Experiment 3: discontinuous omega_ref",
        "",
        "Line-arc-line-arc-line at a constant 0.05 m/s after a ramp; omega_ref jumps at each of the four "
        "blends. The table gives the peak error in the 6 s after each blend, the error 3 s after that peak, "
        "and whether it has halved by then.",
        "",
        "| controller | blend | t [s] | peak error [mm] | 3 s later [mm] | halves |",
        "|---|---:|---:|---:|---:|---|",
    ]
    for r in blend:
        out.append(
            f"| {r['controller']} | {r['blend']} | {r['t_blend']:.2f} | {r['peak_error_mm']:.3f} | "
            f"{r['error_3s_later_mm']:.3f} | {'yes' if r['decays'] else 'no'} |"
        )
    out += [
        "",
        "![experiment 3](comparison/blend.png)",
        "",
        "## Experiment 4: tuning freedom",
        "",
        "Experiment 1 with y0 = 0.5 m over 18 gain sets per family: for (32), k_xy in {5, 20, 80}, "
        "c_x in {5, 20}, c_theta in {0.25, 0.5, 1}, with the schedules of (32); for Kanayama (clipped), "
        "K_theta in {5, 14.5, 40}, K_y in {K_theta^2/4, 220, 800}, K_x in {0.5, 2}.",
        "",
        "| family | gains | settle abs(e_xy) [s] | settle abs(y_e) [s] | peak abs(omega) | at a limit |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for r in tuning:
        out.append(
            f"| {r['family']} | {r['gains']} | {_fmt_s(r['settle_s'])} | {_fmt_s(r['settle_ye_s'])} | "
            f"{r['peak_abs_omega']:.3f} | {100 * r['saturated_fraction']:.1f} % |"
        )
    out += [
        "",
        "![experiment 4](comparison/tuning.png)",
        "",
        "## Local modes (exact linearisation, `toolkit.interop.linearize_closed_loop`)",
        "",
        "Poles of the closed-loop error dynamics about zero error, from CasADi's derivatives of each law's "
        "own code (a `control.StateSpace`; python-control's finite-difference `linearize` agrees to 1e-5).",
        "",
        "| controller | v_ref | omega_ref | poles | slowest natural frequency [rad/s] | least damping |",
        "|---|---:|---:|---|---:|---:|",
    ]
    for r in modes:
        poles = ", ".join(
            f"{p.real:.4g}{'+' if p.imag >= 0 else '-'}{abs(p.imag):.4g}j" if p.imag else f"{p.real:.4g}"
            for p in r["poles"]
        )
        out.append(
            f"| {r['controller']} | {r['v_ref']:g} | {r['omega_ref']:g} | {poles} | {r['slowest_wn']:.4f} | "
            f"{r['min_damping']:.3f} |"
        )
    out += [
        "",
        "## The baselines' own Lyapunov claims, checked symbolically",
        "",
        "The same derivation machinery as for (15) (`derivations/lyapunov.py`), applied to each baseline's code.",
        "",
        "| claim | equation | verdict | hypotheses | note |",
        "|---|---|---|---|---|",
    ]
    for c in baseline_claims:
        hyp = "; ".join(f"${h}$" for h in c.hypotheses) or "-"
        out.append(
            f"| `{c.id}` | {c.equation} | {VERDICT_MARK.get(c.verdict, c.verdict)} | {hyp} | "
            f"{c.note.split('. ')[0] if c.note else ''} |"
        )
    out.append("")
    return "\n".join(out)


# ------------------------------------------------------------------ LaTeX subset -> MathML (hypotheses)

_TEX_SYMBOLS = {
    "le": "≤",
    "ge": "≥",
    "leq": "≤",
    "geq": "≥",
    "ne": "≠",
    "neq": "≠",
    "in": "∈",
    "to": "→",
    "infty": "∞",
    "pi": "π",
    "theta": "θ",
    "omega": "ω",
    "phi": "φ",
    "sigma": "σ",
    "gamma": "γ",
    "delta": "δ",
    "cdot": "·",
    "Leftrightarrow": "⇔",
    "Rightarrow": "⇒",
    "forall": "∀",
    "times": "×",
    "mathbb{R}": "ℝ",
    "pm": "±",
}
_TEX_OPS = set("+-=<>,;|()[]/!")
_TEX_FUNCS = {"inf", "max", "min", "sup", "lim", "sin", "cos", "tanh", "sqrt"}


def tex_to_mathml(tex: str) -> str:
    """Render the LaTeX subset the claims' hypotheses use as MathML (no network, no JavaScript).

    Supports letters, digits, operators, ``\\text{}``, ``\\mathrm{}``, ``_`` and ``^`` (braced or one token),
    ``\\frac{}{}``, ``\\sqrt{}``, ``\\left|``/``\\right|``, Greek letters and relations; spacing commands are
    dropped. Anything else is shown as text, never as raw LaTeX source.
    """
    pos = 0

    def group():
        nonlocal pos
        if pos < len(tex) and tex[pos] == "{":
            depth, start = 0, pos
            while pos < len(tex):
                if tex[pos] == "{":
                    depth += 1
                elif tex[pos] == "}":
                    depth -= 1
                    if depth == 0:
                        break
                pos += 1
            inner = tex[start + 1 : pos]
            pos += 1
            return inner
        return atom_src()

    def atom_src():
        nonlocal pos
        if pos >= len(tex):
            return ""
        if tex[pos] == "\\":
            m = pos + 1
            while m < len(tex) and tex[m].isalpha():
                m += 1
            if m == pos + 1:
                m += 1
            src = tex[pos:m]
            pos = m
            return src
        pos += 1
        return tex[pos - 1]

    def parse(src):
        nonlocal tex, pos
        saved = (tex, pos)
        tex, pos = src, 0
        out = []
        while pos < len(tex):
            ch = tex[pos]
            if ch.isspace() or ch == "&":
                pos += 1
                continue
            if ch in "_^":
                pos += 1
                sub = parse(group())
                base = out.pop() if out else "<mrow/>"
                out.append(
                    f"<m{'sub' if ch == '_' else 'sup'}>{base}<mrow>{sub}</mrow></m{'sub' if ch == '_' else 'sup'}>"
                )
                continue
            if ch == "{":
                out.append(f"<mrow>{parse(group())}</mrow>")
                continue
            if ch == "\\":
                cmd = atom_src()[1:]
                if cmd in (
                    ",",
                    " ",
                    ";",
                    "!",
                    "quad",
                    "qquad",
                    "big",
                    "Big",
                    "bigl",
                    "bigr",
                    "left",
                    "right",
                    "displaystyle",
                    "limits",
                ):
                    continue
                if cmd in ("text", "mathrm", "operatorname"):
                    word = group()
                    tag = "mtext" if cmd == "text" else "mi"
                    attr = ' mathvariant="normal"' if cmd != "text" else ""
                    out.append(f"<{tag}{attr}>{html.escape(word)}</{tag}>")
                    continue
                if cmd in ("frac", "tfrac", "dfrac"):
                    a, b = parse(group()), parse(group())
                    out.append(f"<mfrac><mrow>{a}</mrow><mrow>{b}</mrow></mfrac>")
                    continue
                if cmd == "sqrt":
                    out.append(f"<msqrt>{parse(group())}</msqrt>")
                    continue
                if cmd == "dot":
                    out.append(f"<mover>{parse(group())}<mo>˙</mo></mover>")
                    continue
                if cmd == "mathbb":
                    word = group()
                    out.append(f"<mi>{_TEX_SYMBOLS.get('mathbb{' + word + '}', word)}</mi>")
                    continue
                if cmd in ("{", "}"):
                    out.append(f"<mo>{cmd}</mo>")
                    continue
                if cmd in _TEX_FUNCS:
                    out.append(f'<mi mathvariant="normal">{cmd}</mi>')
                    continue
                sym = _TEX_SYMBOLS.get(cmd)
                if sym is not None:
                    tag = "mi" if cmd in ("pi", "theta", "omega", "phi", "sigma", "gamma", "delta", "infty") else "mo"
                    out.append(f"<{tag}>{sym}</{tag}>")
                else:
                    out.append(f"<mtext>{html.escape(cmd)}</mtext>")
                continue
            pos += 1
            if ch.isdigit() or ch == ".":
                num = ch
                while pos < len(tex) and (tex[pos].isdigit() or tex[pos] == "."):
                    num += tex[pos]
                    pos += 1
                out.append(f"<mn>{num}</mn>")
            elif ch.isalpha():
                out.append(f"<mi>{ch}</mi>")
            elif ch in _TEX_OPS:
                out.append(f"<mo>{html.escape(ch)}</mo>")
            else:
                out.append(f"<mtext>{html.escape(ch)}</mtext>")
        tex, pos = saved
        return "".join(out)

    body = parse(tex)
    return f'<math xmlns="http://www.w3.org/1998/Math/MathML" display="block"><mrow>{body}</mrow></math>'


# ---------------------------------------------------------------- proof map
#: Which claims of the derivation report carry each case of Theorem 1 (ids relative to a subject).
PROOF_MAP_CLAIMS = {
    1: ("eq19", "eq20", "eq20-sign", "eq22-24", "eq25"),
    2: ("eq19", "eq20", "eq20-sign", "eq22-24", "eq27"),
    None: ("eq19", "eq20", "eq20-sign", "eq22-24"),
}
_PROOF_MAP_ARGUMENT = {
    1: "case 1: V (19) does not increase (20); Barbalat gives x_e, theta_e -> 0 (21)-(23); v_ref != 0 in (25)-(26) "
    "gives y_e -> 0",
    2: "case 2: V (19) does not increase (20); x_e, theta_e -> 0 (21)-(23); with v_ref -> 0, (27) and Lemma 1 give "
    "y_e omega_ref -> 0, and omega_ref != 0 (uniformly continuous) gives y_e -> 0",
    None: "neither case: V (19) does not increase (20) and x_e, theta_e -> 0 (21)-(23); no claim gives y_e -> 0",
}


def proof_map_markdown(entries, claims=None, subject: str = "paper-32") -> str:
    """The "proof map": which claim of Theorem 1 covers which time interval of each scenario.

    Parameters
    ----------
    entries : sequence of (str, AssumptionReport)
        Scenario name and the check of its desired references (``toolkit.assumptions``).
    claims : sequence of Claim, optional
        The derivation report's claims; their verdicts are shown next to the ids.
    subject : str
        The claims' subject (the controller of the scenarios; ``paper-32`` is law (32)).

    Returns
    -------
    str
        A Markdown section.
    """
    verdict = {c.id: c.verdict for c in (claims or ())}

    def ids(case):
        out = []
        for cid in PROOF_MAP_CLAIMS[case]:
            full = f"{subject}/{cid}"
            v = verdict.get(full)
            out.append(f"`{full}`" + (f" ({VERDICT_MARK.get(v, v)})" if v is not None else ""))
        return ", ".join(out)

    lines = [
        "## Proof map: which claim of Theorem 1 covers which interval",
        "",
        "Each interval is classified from the desired references sampled at the scenario's sample time "
        "(`toolkit.assumptions`; numerical evidence about the reference, not a proof). Theorem 1's cases are "
        "statements on [0, inf): the map says which argument of the proof the reference satisfies on each "
        "interval, the claims being those of the derivation report (`theorem1.md`). Every interval rests on the "
        "common claims of its case; the table names the one that gives y_e -> 0.",
        "",
    ]
    for case in (1, 2, None):
        lines.append(f"- {_PROOF_MAP_ARGUMENT[case]}: {ids(case)}")
    for name, rep in entries:
        lines += ["", f"### {name}", "", "| robot | interval [s] | case | y_e -> 0 by |", "|---|---|---|---|"]
        for rv in rep.robots:
            for c in rv.intervals:
                label = {1: "1", 2: "2", None: "neither"}[c.case]
                last = PROOF_MAP_CLAIMS[c.case][-1]
                by = "no claim (y_e not guaranteed)" if c.case is None else f"`{subject}/{last}`"
                lines.append(f"| {rv.robot} | [{c.start:.2f}, {c.end:.2f}] | {label} | {by} |")
        if not rep.holds:
            lines.append("")
            lines += [f"- hypothesis broken: {v}" for v in rep.violations]
    lines.append("")
    return "\n".join(lines)


def _verdict_counts(claims) -> str:
    """``"26 hold, 10 hold under assumptions, 1 checked numerically, 6 not applicable"`` (none failed)."""
    order = ("holds", "holds under assumptions", "checked numerically", "not applicable", "fails")
    names = {"holds": "hold", "holds under assumptions": "hold under assumptions", "fails": "fail"}
    counts = {v: sum(str(getattr(c.verdict, "value", c.verdict)) == v for c in claims) for v in order}
    return ", ".join(f"{counts[v]} {names.get(v, v)}" for v in order if counts[v]) + f" ({len(claims)} claims)"


def experiments_reproduced(sc1, res1, d1, sc2, res2, d2) -> bool:
    """Whether the two experiments reproduce the paper.

    Robots 1 and 2 collide without coordination; with it nobody collides, every path is completed, and
    Theorem 1's hypotheses hold on both scenarios' desired references.
    """
    c12 = [c for c in res1.collisions if set(c.robots) == {"1", "2"}]
    return bool(c12) and not res2.collisions and all(res2.completed.values()) and d1.holds and d2.holds


def experiments_summary(sc1, res1, d1, sc2, res2, d2, claims) -> str:
    """The Markdown summary of the two experiments (``reports/experiments/summary.md``)."""
    import numpy as np

    c12 = [c for c in res1.collisions if set(c.robots) == {"1", "2"}]
    ok = experiments_reproduced(sc1, res1, d1, sc2, res2, d2)
    vmax, wmax = float(sc2.controller.v_max), float(sc2.controller.omega_max)
    lines = [
        "# The paper's experiments, reproduced in simulation",
        "",
        "Generated by `cftc reproduce` from the built-in scenarios `paper-exp1` and `paper-exp2` "
        "(`toolkit/scenarios/builtin/`): the paper's controller (32), v_max = 0.1 m/s, omega_max = 2 rad/s, "
        f"25 Hz, E-puck diameter D = {sc2.diameter:g} m, penalty threshold gamma = {sc2.gamma:g} m. "
        "The paper's layout is not published; this is a warehouse-like layout with one-way lanes, a crossing, "
        "lines and arcs, different start times and speeds and initial poses off the reference.",
        "",
        f"**Reproduced: {'yes' if ok else 'NO'}.** "
        + (
            f"Without coordination robots 1 and 2 collide at {c12[0].time:.2f} s (the paper: after 27 s). "
            if c12
            else "Robots 1 and 2 do not collide without coordination. "
        )
        + (
            f"With coordination nobody collides (minimum distance to collision {res2.min_distance:.4f} m, centres "
            f"{res2.min_distance + sc2.diameter:.3f} m apart) and every path is completed."
            if not res2.collisions
            else "With coordination there are collisions."
        ),
        "",
        "| | experiment 1 (no coordination) | experiment 2 (coordination) |",
        "|---|---|---|",
    ]

    def coll(res):
        return ", ".join(f"{c.robots[0]}-{c.robots[1]} at {c.time:.2f} s" for c in res.collisions) or "none"

    lines += [
        f"| collisions | {coll(res1)} | {coll(res2)} |",
        f"| min distance to collision [m] | {res1.min_distance:.4f} ({'-'.join(res1.min_distance_pair)}) | "
        f"{res2.min_distance:.4f} ({'-'.join(res2.min_distance_pair)} at {res2.min_distance_time:.2f} s) |",
        f"| max abs(v) [m/s] (limit {vmax:g}) | {np.max(np.abs(res1.v)):.4f} | {np.max(np.abs(res2.v)):.4f} |",
        f"| max abs(omega) [rad/s] (limit {wmax:g}) | {np.max(np.abs(res1.omega)):.4f} | "
        f"{np.max(np.abs(res2.omega)):.4f} |",
        f"| paths completed | {sum(res1.completed.values())}/{len(res1.completed)} | "
        f"{sum(res2.completed.values())}/{len(res2.completed)} |",
        f"| Theorem 1, desired references | {'hold' if d1.holds else 'BROKEN'} | {'hold' if d2.holds else 'BROKEN'} |",
        f"| Theorem 1, coordinated references | {'hold' if res1.coordinated.holds else 'BROKEN'} | "
        f"{'hold' if res2.coordinated.holds else 'BROKEN'} |",
        f"| derivations (`reports/theorem1.md`) | {_verdict_counts(claims)} | |",
        "",
    ]
    lines += [
        "## Per robot (experiment 2)",
        "",
        "| robot | desired profile | start [s] | finish [s] | max abs(v) | "
        "max abs(omega) | max abs(v_ref) | max abs(omega_ref) | min k_x | min k_theta |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for i, r in enumerate(sc2.robots):
        rv = res2.coordinated.robots[i]
        fin = res2.finish_time[r.name]
        lines.append(
            f"| {r.name} | {r.profile_kind} | {r.start_time:g} | {'-' if fin is None else f'{fin:.2f}'} | "
            f"{np.max(np.abs(res2.v[:, i])):.4f} | {np.max(np.abs(res2.omega[:, i])):.4f} | "
            f"{rv.max_abs_v_ref:.4f} | {rv.max_abs_omega_ref:.4f} | {rv.min_k_x:.4f} | {rv.min_k_theta:.4f} |"
        )
    lines += ["", "## Priority decisions (experiment 2, the paper's rules)", ""]
    lines += [f"- t = {t:.2f} s: robot {lo} yields to robot {hi} ({rule})" for t, lo, hi, rule in res2.decisions] or [
        "- none"
    ]
    lines += ["", "## Theorem 1's cases along the coordinated references (experiment 2)", ""]
    for rv in res2.coordinated.robots:
        lines.append(f"- robot {rv.robot}: " + "; ".join(c.describe() for c in rv.intervals))
    lines += [
        "",
        "Before a robot starts and after it stops, v_ref = 0 and, on a path, omega_ref = kappa v_ref = 0 too: "
        "neither case of Theorem 1 covers these intervals (x_e and theta_e still converge; y_e is not "
        "guaranteed to). The paper's remark that a robot stopped by the penalty keeps asymptotic stability "
        "when omega_ref is nonzero cannot apply to path-following references, whose omega_ref vanishes "
        "with v_ref.",
        "",
        "## Figures",
        "",
        "- Fig. 2: ![distances, experiment 1](fig2_distances_exp1.png)",
        "- Fig. 3: ![paths, experiment 2](fig3_paths_exp2.png)",
        "- Fig. 4: ![distances, experiment 2](fig4_distances_exp2.png)",
        "- Fig. 5: ![linear velocities, experiment 2](fig5_linear_velocities_exp2.png)",
        "- Fig. 6: ![angular velocities, experiment 2](fig6_angular_velocities_exp2.png)",
        "- Robot 3's optimal profile: ![profile](profile_robot3.png)",
        "",
    ]
    return "\n".join(lines)


def subject_descriptions() -> dict[str, str]:
    """The built-in subjects of the claims (``derivations.default_subjects()``), by name: what each one is."""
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
    """The baseline laws of ``cftc derive --baselines`` and ``cftc compare``, by name, with their gains."""
    return {
        "kanayama1990": "Kanayama et al. 1990, K_x = 1, K_y = 220, K_theta = 14.5",
        "jiang1997": "Jiang & Nijmeijer 1997, c_1 = 0.725, c_2 = 1, gamma = 220",
        "jln2001-reconstructed": "Jiang, Lefeber & Nijmeijer 2001 (RECONSTRUCTED), l = 22, tanh saturations",
    }


def user_subject_description(spec: str) -> str:
    """The description of a user's controller given as ``FILE.py:NAME`` or ``module:NAME``."""
    return f"user controller {spec}"
