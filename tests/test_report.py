"""The committed Theorem 1 reports are what `cftc report` writes now, and they render."""

import json
import pathlib
import shutil
import subprocess

import pytest

from toolkit.cli import main

REPO = pathlib.Path(__file__).resolve().parents[1]
REPORTS = REPO / "reports"


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    """The reports as `cftc report` writes them now; a failing claim is named by the tests, not here."""
    out = tmp_path_factory.mktemp("reports")
    code = main(["report", "--out", str(out)])
    return out, code


def _failing(out):
    data = json.loads((out / "theorem1.json").read_text())
    return [c["id"] for c in data["claims"] if c["verdict"] == "fails"]


@pytest.mark.parametrize("name", ["theorem1.md", "theorem1.html", "theorem1.json"])
def test_committed_reports_are_not_stale(fresh, name):
    fresh, code = fresh
    assert code == 0, f"`cftc report` exits {code}: failing claims {_failing(fresh)}"
    committed = REPORTS / name
    assert committed.exists(), f"{committed} is missing: run `cftc report`"
    assert committed.read_text() == (fresh / name).read_text(), f"{name} is stale: run `cftc report`"


@pytest.mark.slow
def test_report_is_deterministic(fresh, tmp_path):
    fresh, _ = fresh
    assert main(["report", "--out", str(tmp_path)]) == 0
    for name in ("theorem1.md", "theorem1.html", "theorem1.json"):
        assert (tmp_path / name).read_bytes() == (fresh / name).read_bytes()


def test_json_has_every_claim_and_verdict(fresh):
    fresh, _ = fresh
    data = json.loads((fresh / "theorem1.json").read_text())
    assert data["all_hold"] is True, f"failing claims {_failing(fresh)}"
    ids = [c["id"] for c in data["claims"]]
    assert "paper-32/eq20" in ids and len(ids) == len(set(ids))
    from derivations import Verdict

    assert {c["verdict"] for c in data["claims"]} <= {v.value for v in Verdict} - {"fails"}
    # the worst-case search is evidence, never proof
    assert all(
        c["verdict"] in ("checked numerically", "not applicable")
        for c in data["claims"]
        if c["id"].endswith("/worst-case")
    )


def test_report_states_the_paper_and_the_code_the_same_way(fresh):
    fresh, _ = fresh
    from toolkit.fleet.assumptions import CASE_1, CASE_2

    md = (fresh / "theorem1.md").read_text()
    import html

    html_text = (fresh / "theorem1.html").read_text()
    for text in (md, html.unescape(html_text)):
        assert "|v_ref(t)| < v_max and |omega_ref(t)| < omega_max" in text  # Theorem 1's own conditions
        assert CASE_1 in text and CASE_2 in text  # the cases exactly as the check classifies them
        assert "11 |v_ref|" in text and "11 v_ref" in text  # (32b) as printed and as coded
        assert "uniformly positive" in text  # (23)
    assert "Hypotheses (LaTeX)" not in html_text and "<code>\\" not in html_text


def test_tex_to_mathml_renders_hypotheses_as_math():
    from toolkit.report import tex_to_mathml

    m = tex_to_mathml(r"\frac{2}{25} - \left|{v_{\mathrm{ref}}}\right| > 0")
    assert "<mfrac><mrow><mn>2</mn></mrow><mrow><mn>25</mn></mrow></mfrac>" in m
    assert '<msub><mi>v</mi><mrow><mi mathvariant="normal">ref</mi></mrow></msub>' in m
    assert "\\" not in m


def test_html_is_self_contained_mathml(fresh):
    fresh, _ = fresh
    text = (fresh / "theorem1.html").read_text()
    assert "<math" in text and "<mfrac>" in text
    assert "http://" not in text.replace('xmlns="http://www.w3.org/1998/Math/MathML"', "")
    assert "https://" not in text and "<script" not in text


def test_markdown_math_is_github_latex(fresh):
    fresh, _ = fresh
    text = (fresh / "theorem1.md").read_text()
    assert text.count("$$") % 2 == 0 and "\\frac" in text


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")


@pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium is not installed")
def test_chromium_lays_out_the_mathml(fresh, tmp_path):
    """A fraction must be drawn with its numerator above its denominator (MathML laid out, not raw text)."""
    fresh, _ = fresh
    probe = """<script>
const fr = document.querySelectorAll('mfrac'); let ok = fr.length > 0;
for (const f of fr) { const a = f.children[0].getBoundingClientRect(), b = f.children[1].getBoundingClientRect();
  if (!(a.height > 0 && a.bottom <= b.top + 1)) { ok = false; break; } }
document.title = ok ? 'MATHML-LAID-OUT ' + fr.length : 'MATHML-RAW';
</script></body>"""
    page = tmp_path / "t.html"
    page.write_text((fresh / "theorem1.html").read_text().replace("</body>", probe))
    r = subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={tmp_path / 'profile'}",
            "--dump-dom",
            page.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert "MATHML-LAID-OUT" in r.stdout, r.stdout[:300] + r.stderr[-500:]


def test_the_hypotheses_latex_reads_as_plain_text_on_a_terminal():
    from toolkit.report import tex_to_text

    assert tex_to_text(r"\frac{9}{100} - \left|{v_{\mathrm{ref}}}\right| > 0") == "9/100 - |v_ref| > 0"
    assert tex_to_text(r"v_{\mathrm{ref}} \ne 0 \text{ (case 1, for (26))}") == "v_ref != 0 (case 1, for (26))"
    assert tex_to_text(r"\inf_t k_\theta(t) > 0") == "inf_t k_theta(t) > 0"
    assert tex_to_text(r"\frac{a+b}{\sqrt{1+x^{2}}}") == "(a+b)/(sqrt(1+x^2))"
    assert tex_to_text("k_x(t) > 0 (18b)") == "k_x(t) > 0 (18b)"  # plain text is left as it is
