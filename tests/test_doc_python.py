"""The ``python`` blocks of the pages that are only shown, not run: counted, and each says why.

Every other ``python`` block runs, doctest-style, in tests/test_readme.py (``test_the_runnable_blocks_of_a_page_run_as
_written``): a page is read top to bottom in a temporary directory of its own, a block after ``<!-- file: NAME -->``
is saved as ``NAME``, each Python block runs as a script and must exit 0 (its own ``assert`` lines are the checks),
and the ``console`` transcripts run there too. (This module ran the Python blocks a second time; one run is enough.)

A block whose first line is a comment ``# not run: REASON`` (visible on the rendered page, so the reader knows) is
skipped; the skipped blocks are counted here, and each must say why.
"""

import re

from test_readme import PAGES, blocks

NOT_RUN = re.compile(r"^# not run: (?P<reason>\S.*)$")


def python_blocks(page):
    """``[(kind, name, body)]`` of a page: its saved files and its Python blocks, in page order."""
    return [b for b in blocks(page.read_text()) if b[0] in ("file", "python")]


def skipped(body):
    """The reason a block is marked not runnable, or None."""
    first = body.splitlines()[0] if body.strip() else ""
    m = NOT_RUN.match(first)
    return m.group("reason") if m else None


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
