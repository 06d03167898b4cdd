"""The runnable blocks of the README and of the documentation pages run as written, and print what they show.

A page is read top to bottom in a fresh working directory of its own:

- a fenced block right after a line ``<!-- file: NAME -->`` is a file the reader saves: it is written to ``NAME``;
- a ``python`` block (not a file) runs as a script, and must exit 0;
- a ``console`` block is a transcript: each ``$ COMMAND`` line runs (``cftc`` is ``python -m toolkit``), must
  exit with the code its trailing comment ``# exit N`` names (0 without one), and the lines shown under it
  must appear in its output in that order (runs of spaces count as one; ``...`` stands for any text);
- a ``python`` block whose first line is ``# not run: REASON`` is shown, not run;
- ``bash`` blocks (installation, a cluster) are shown, not run.

The pages whose transcripts run simulations are marked slow.
"""

import os
import pathlib
import re
import shlex
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = ROOT / "docs"
PAGES = [README] + sorted(p for p in DOCS.rglob("*.md") if "api" not in p.relative_to(DOCS).parts)

FENCE = re.compile(
    r"^(?P<marker><!-- file: (?P<file>[^ ]+) -->\n(?:\n)*)?```(?P<lang>[^\n`]*)\n(?P<body>.*?)^```$", re.M | re.S
)


def blocks(text):
    """``[(kind, name, body)]`` in page order: kind is ``file``, ``python`` or ``console``."""
    out = []
    for m in FENCE.finditer(text):
        lang = m.group("lang").strip()
        if m.group("file"):
            out.append(("file", m.group("file"), m.group("body")))
        elif lang in ("python", "console"):
            out.append((lang, None, m.group("body")))
    return out


def transcript(body):
    """``[(command, expected exit code, expected output lines)]`` of a console block."""
    steps = []
    for line in body.splitlines():
        if line.startswith("$ "):
            command = line[2:]
            code = re.search(r"#\s*exit (\d+)\s*$", command)
            steps.append((command, int(code.group(1)) if code else 0, []))
        elif steps and line.strip():
            steps[-1][2].append(line)
    return steps


def _norm(line):
    return " ".join(line.split())


def lines_appear_in_order(expected, actual):
    """The first expected line that is not found (in order) in ``actual``, or None when all are."""
    actual = [_norm(a) for a in actual]
    i = 0
    for want in expected:
        if want.strip() == "...":
            continue
        pattern = re.compile(".*".join(re.escape(p) for p in _norm(want).split("...")) + "$")
        while i < len(actual) and not pattern.match(actual[i]):
            i += 1
        if i == len(actual):
            return want
        i += 1
    return None


def run_command(command, cwd):
    argv = shlex.split(command, comments=True)
    if argv[0] == "cftc":
        argv = [sys.executable, "-m", "toolkit", *argv[1:]]
    elif argv[0] == "python":
        argv = [sys.executable, *argv[1:]]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    return subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=600, env=env)


def run_page(page, workdir):
    for i, (kind, name, body) in enumerate(blocks(page.read_text())):
        if kind == "file":
            target = workdir / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(body)
        elif kind == "python":
            if body.startswith("# not run: "):  # shown, not run (tests/test_doc_python.py counts these)
                continue
            script = workdir / f"_block{i}.py"
            script.write_text(body)
            r = run_command(f"python {script.name}", workdir)
            assert r.returncode == 0, f"{page.name}, python block {i}:\n{body}\n{r.stderr}"
        else:
            for command, code, expected in transcript(body):
                r = run_command(command, workdir)
                out = (r.stdout + r.stderr).splitlines()
                assert r.returncode == code, f"{page.name}: `{command}` exited {r.returncode}, not {code}\n{r.stderr}"
                missing = lines_appear_in_order(expected, out)
                assert missing is None, f"{page.name}: `{command}` did not print {missing!r}:\n" + "\n".join(out)


def _id(page):
    return page.relative_to(ROOT).as_posix()


def _has_transcript(page):
    return any(kind == "console" for kind, _, _ in blocks(page.read_text()))


@pytest.mark.parametrize(
    "page",
    [
        pytest.param(p, marks=pytest.mark.slow, id=_id(p)) if _has_transcript(p) else pytest.param(p, id=_id(p))
        for p in PAGES
    ],
)
def test_the_runnable_blocks_of_a_page_run_as_written(page, tmp_path):
    run_page(page, tmp_path)


def test_the_transcript_matcher_is_ordered_and_honours_the_ellipsis():
    actual = ["holds   eq4   (1), (3) => (4)   0.901 s", "16 claims, 0 failed, 4.64 s"]
    assert lines_appear_in_order(["holds eq4 (1), (3) => (4) ...", "16 claims, 0 failed, ..."], actual) is None
    assert lines_appear_in_order(["16 claims, 0 failed, ...", "holds eq4 ..."], actual) == "holds eq4 ..."
    assert lines_appear_in_order(["17 claims, ..."], actual) == "17 claims, ..."
    assert transcript("$ cftc check x.yaml  # exit 1\nline\n") == [("cftc check x.yaml  # exit 1", 1, ["line"])]


def test_the_pages_that_teach_commands_carry_runnable_blocks():
    """The pages that teach commands carry transcripts, so that a changed command fails this suite."""
    for name in ("getting-started.md", "tutorial.md", "howto-own-law.md", "ci.md"):
        assert blocks((DOCS / name).read_text()), name
    assert _has_transcript(DOCS / "tutorial.md")


def test_the_library_example_prints_what_it_claims(tmp_path, tree_env):
    text = README.read_text()
    section = text[text.index("### As a library") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    claimed = re.search(r"It prints `([^`]*)`", section).group(1)
    script = tmp_path / "example.py"
    script.write_text(code)
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120, env=tree_env)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == claimed
    assert len(lines) == 2 and lines[1].startswith("Profile(traversal_time=14.06")


def test_the_readme_has_the_two_commands_and_links_to_every_docs_page():
    text = README.read_text()
    first_screen = "\n".join(text.splitlines()[:25])
    assert "python3 -m venv .venv && . .venv/bin/activate && pip install -e . && cftc reproduce" in first_screen
    assert 'pip install -e ".[test]" && python -m pytest' in first_screen
    assert len(text.splitlines()) <= 250
    for page in ("getting-started", "tutorial", "howto-own-law", "ci", "measured", "findings", "architecture"):
        assert f"(docs/{page}.md" in text, page
    for target in re.findall(r"\]\(((?:docs|reports)/[^)#]+)", text):
        assert (ROOT / target).exists(), target


def test_the_ci_page_has_the_exit_code_table():
    text = (DOCS / "ci.md").read_text()
    for code in ("| 0 |", "| 1 |", "| 2 |", "| 3 |"):
        assert code in text
