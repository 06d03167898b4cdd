"""The documentation builds with warnings as errors, and its generated pages say what the code does.

The file-format pages are generated from the text that ``cftc schema`` prints (``docs/_ext/cftc_docs.py``),
and the API pages from every public module of every stage package; a broken cross-reference, a
docstring that reStructuredText cannot read, or a module left out fails here.
"""

import html
import importlib
import os
import pathlib
import pkgutil
import re
import subprocess
import sys

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
sys.path.insert(0, str(DOCS / "_ext"))

import cftc_docs  # noqa: E402


def _run(*args, cwd=ROOT):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=900, env=env)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("html")
    r = _run("-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", "-d", str(out / ".doctrees"), "docs", str(out))
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.slow
def test_the_docs_build_with_warnings_as_errors(built):
    for page in ("index", "getting-started", "tutorial", "howto-own-law", "ci", "measured", "findings", "architecture"):
        assert (built / f"{page}.html").exists(), page


@pytest.mark.slow
@pytest.mark.parametrize("fmt", ["scenario", "path", "campaign"])
def test_each_format_page_lists_every_top_level_key_that_cftc_schema_prints(built, fmt):
    r = _run("-m", "toolkit", "schema", fmt)
    assert r.returncode == 0, r.stderr
    keys = list(yaml.safe_load(r.stdout))
    assert keys, fmt
    raw = (built / "formats" / f"{fmt}.html").read_text()
    table = raw[raw.index("<table") : raw.index("</table>")]
    first_cells = r'<tr[^>]*>\s*<td><p><code class="docutils literal notranslate"><span class="pre">([^<]+)</span>'
    assert re.findall(first_cells, table) == keys  # every key, in the order `cftc schema` prints them, no other
    plain = html.unescape(re.sub(r"<[^>]+>", "", raw))
    for line in r.stdout.splitlines():  # and the annotated example itself, line for line
        assert line in plain, line


@pytest.mark.slow
def test_every_public_module_of_every_stage_package_has_its_api_section(built):
    import toolkit

    stages = [p.name for p in pathlib.Path(toolkit.__file__).parent.iterdir() if (p / "__init__.py").exists()]
    assert len(stages) >= 10
    for stage in stages:
        page = (built / "api" / f"{stage}.html").read_text()
        pkg = importlib.import_module(f"toolkit.{stage}")
        modules = [pkg.__name__] + [
            m.name
            for m in pkgutil.walk_packages(pkg.__path__, prefix=pkg.__name__ + ".")
            if not any(part.startswith("_") for part in m.name.split("."))
        ]
        for mod in modules:
            assert f'id="module-{mod}"' in page, mod


def test_the_key_table_reads_block_and_flow_mappings_and_the_comments():
    text = "a: 1            # first [m]\nb: {x: 1, y: 2}\nc:\n  - {p: 1}\n  - q: 2\n"
    assert cftc_docs.top_level_keys(text) == [("a", "first [m]", []), ("b", "", ["x", "y"]), ("c", "", ["p", "q"])]


def test_absolute_values_are_escaped_outside_literals_only():
    lines = ["|v_ref| <= v_max and ``|x|``", ":math:`|x|`", "a::", "", "    |x|", ">>> abs(-1) | 0", "", "|y|"]
    assert cftc_docs.escape_bars(lines) == [
        r"\|v_ref\| <= v_max and ``|x|``",
        ":math:`|x|`",
        "a::",
        "",
        "    |x|",
        ">>> abs(-1) | 0",
        "",
        r"\|y\|",
    ]
