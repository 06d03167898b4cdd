"""The README's library example runs as a script and prints what the README says it prints."""

import pathlib
import re
import subprocess
import sys

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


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
    assert len(lines) == 2 and lines[1].startswith("Profile(traversal_time=13.34")


def test_the_readme_has_the_ci_section_and_the_exit_code_table():
    text = README.read_text()
    assert "## Use in CI" in text
    for code in ("| 0 |", "| 1 |", "| 2 |", "| 3 |"):
        assert code in text
