"""Every ``python`` block of the README and of the documentation pages runs, doctest-style, in a fresh directory.

A page is read top to bottom in a temporary working directory of its own: a fenced block right after a line
``<!-- file: NAME -->`` is written to ``NAME`` (so a later block finds the files the page asked the reader to save),
and every other ``python`` block runs there as a script and must exit 0 (its own ``assert`` lines are the checks).
The ``console`` transcripts are not run here (``tests/test_readme.py`` runs them, marked slow), so this is the quick
check that the Python a reader copies still works.

A block whose first line is a comment ``# not run: REASON`` (visible on the rendered page, so the reader knows) is
skipped; the skipped blocks are counted, and each must say why.
"""

import os
import re
import subprocess
import sys

import pytest
from test_readme import PAGES, ROOT, blocks

NOT_RUN = re.compile(r"^# not run: (?P<reason>\S.*)$")


def python_blocks(page):
    """``[(kind, name, body)]`` of a page: its saved files and its Python blocks, in page order."""
    return [b for b in blocks(page.read_text()) if b[0] in ("file", "python")]


def skipped(body):
    """The reason a block is marked not runnable, or None."""
    first = body.splitlines()[0] if body.strip() else ""
    m = NOT_RUN.match(first)
    return m.group("reason") if m else None


def _with_python(page):
    return any(kind == "python" for kind, _, _ in python_blocks(page))


PY_PAGES = [p for p in PAGES if _with_python(p)]


@pytest.mark.parametrize("page", PY_PAGES, ids=[p.relative_to(ROOT).as_posix() for p in PY_PAGES])
@pytest.mark.slow
def test_every_python_block_of_a_page_runs(page, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    ran = 0
    for i, (kind, name, body) in enumerate(python_blocks(page)):
        if kind == "file":
            (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / name).write_text(body)
            continue
        if skipped(body):
            continue
        script = tmp_path / f"_block{i}.py"
        script.write_text(body)
        r = subprocess.run([sys.executable, script.name], cwd=tmp_path, capture_output=True, text=True, env=env)
        assert r.returncode == 0, f"{page.name}, python block {i}:\n{body}\n{r.stderr}"
        ran += 1
    assert ran + sum(1 for k, _, b in python_blocks(page) if k == "python" and skipped(b)) > 0


def test_the_skipped_blocks_are_counted_and_say_why():
    runnable, skipped_blocks = 0, []
    for page in PAGES:
        for kind, _, body in python_blocks(page):
            if kind != "python":
                continue
            if (reason := skipped(body)) is None:
                runnable += 1
            else:
                skipped_blocks.append((page.name, reason))
    # The pages teach by running code: at most one block in five (skipped <= runnable / 4) is only shown.
    assert runnable >= 5, runnable
    assert len(skipped_blocks) <= runnable // 4, skipped_blocks
    assert all(len(reason.split()) >= 3 for _, reason in skipped_blocks), skipped_blocks


def test_the_marker_is_recognised_only_on_the_first_line():
    assert skipped("# not run: needs a ROS 2 robot\nimport rclpy\n") == "needs a ROS 2 robot"
    assert skipped("import toolkit\n# not run: too late\n") is None
    assert skipped("#not run:\n") is None
