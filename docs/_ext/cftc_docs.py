"""Pages of the cftc documentation that are generated from the code at build time.

Two kinds, so that the documentation cannot drift from what the code does:

- **File formats.** A line ``% cftc:schema NAME`` in a Markdown page is replaced (``source-read``) by a
  table of the top-level keys of the format and the full annotated example, both taken from
  :data:`toolkit.cli.schema.FORMATS`, the text that ``cftc schema NAME`` prints.
- **Absolute values in docstrings.** The docstrings write ``|v_ref|`` for an absolute value, as the paper
  does; reStructuredText would read it as a substitution. ``autodoc-process-docstring`` escapes every
  ``|`` outside literals, roles, literal blocks and doctests (:func:`escape_bars`).
- **API reference.** ``docs/api/`` is written (``builder-inited``) with one page per stage package of
  ``toolkit`` (and one for ``derivations``), each holding the package docstring and an ``automodule``
  of every public module found by walking the package, so a new module appears without an edit here.
  The directory is generated only; ``docs/.gitignore`` keeps it out of git.
"""

from __future__ import annotations

import importlib
import inspect
import pathlib
import pkgutil
import re

# The stages bottom to top, as in tests/test_architecture.py; a package not listed here is appended.
STAGES = [
    "model",
    "controllers",
    "paths",
    "fleet",
    "verify",
    "analysis",
    "scenarios",
    "campaign",
    "falsification",
    "report",
    "bench",
    "cli",
    "testing",
]
FOUNDATION = ["toolkit", "toolkit.errors", "toolkit.yamlio"]

_MARKER = re.compile(r"^% cftc:schema (\w+)[ \t]*$", re.M)
_TOP_KEY = re.compile(r"^([A-Za-z_]\w*):(.*)$")


def top_level_keys(text: str) -> list[tuple[str, str, list[str]]]:
    """``[(key, comment, nested keys)]`` for the top-level keys of an annotated YAML example, in order.

    The comment is the text after ``#`` on the key's line (``""`` if none); the nested keys are those of
    the key's mapping, or of the items of its list of mappings (block or flow style alike), as the
    example writes them.
    """
    import yaml

    data = yaml.safe_load(text)
    comments = {}
    for line in text.splitlines():
        if (m := _TOP_KEY.match(line)) and "#" in m.group(2):
            comments[m.group(1)] = " ".join(m.group(2).split("#", 1)[1].split())
    out = []
    for key, value in data.items():
        items = value if isinstance(value, list) else [value]
        nested = list(dict.fromkeys(k for item in items if isinstance(item, dict) for k in item))
        out.append((key, comments.get(key, ""), nested))
    return out


_LITERAL = re.compile(r"(``.+?``|:[\w:.+-]+:`[^`]*`|`[^`]*`_{0,2})")
_BAR = re.compile(r"(?<!\\)\|")


def escape_bars(lines: list[str]) -> list[str]:
    """The docstring ``lines`` with each ``|`` outside literal text escaped (an absolute value, not RST).

    Left as they are: inline literals, roles (``:math:`...```), interpreted text, the indented block
    after a line ending in ``::`` (literal blocks, ``.. math::``) and doctest blocks (``>>>`` up to
    a blank line).
    """
    out, literal_indent, doctest = [], None, False
    for line in lines:
        stripped = line.lstrip()
        indent = len(line) - len(stripped)
        if literal_indent is not None:
            if not stripped or indent > literal_indent:
                out.append(line)
                continue
            literal_indent = None
        if doctest or stripped.startswith(">>>"):
            doctest = bool(stripped)
            out.append(line)
            continue
        parts = _LITERAL.split(line)
        out.append("".join(p if i % 2 else _BAR.sub(r"\\|", p) for i, p in enumerate(parts)))
        if stripped.endswith("::"):
            literal_indent = indent
    return out


def _escape_docstring(app, what, name, obj, options, lines):
    lines[:] = escape_bars(lines)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def schema_markdown(name: str) -> str:
    """The generated part of a file-format page: the key table and the annotated example (MyST)."""
    from toolkit.cli.schema import FORMATS

    text = FORMATS[name]
    rows = ["| key | meaning (unit, default) | keys inside it, as in the example |", "|---|---|---|"]
    for key, comment, sub in top_level_keys(text):
        nested = ", ".join(f"`{s}`" for s in sub)
        rows.append(f"| `{key}` | {_cell(comment)} | {nested} |")
    return "\n".join(
        [
            f"The top-level keys of a {name} file (generated from the text that `cftc schema {name}` prints):",
            "",
            *rows,
            "",
            f"The annotated example, exactly as `cftc schema {name}` prints it (itself a valid file):",
            "",
            "```yaml",
            text.rstrip("\n"),
            "```",
            "",
        ]
    )


def _fill_schema(app, docname, source):
    source[0] = _MARKER.sub(lambda m: schema_markdown(m.group(1)), source[0])


def _public_modules(package: str) -> list[str]:
    """``package`` and every module below it whose dotted name has no component starting with ``_``."""
    pkg = importlib.import_module(package)
    names = [package]
    if hasattr(pkg, "__path__"):
        for info in pkgutil.walk_packages(pkg.__path__, prefix=package + "."):
            if not any(part.startswith("_") for part in info.name.split(".")):
                names.append(info.name)
    return sorted(names, key=lambda n: (n != package, n))


def _first_line(module: str) -> str:
    doc = importlib.import_module(module).__doc__ or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def _assigns(module: str, name: str) -> bool:
    """Whether ``module``'s source assigns ``name`` at top level (it defines the value, not imports it)."""
    source = inspect.getsource(importlib.import_module(module))
    target = rf"^(?:\w+\s*,\s*)*{re.escape(name)}\s*(?:,\s*\w+\s*)*(?::[^=\n]*)?="  # NAME = / A, NAME = / NAME: T =
    return re.search(target, source, re.M) is not None


def _exports_table(package: str) -> list[str]:
    """An autosummary of the classes and functions a package re-exports (its ``__all__``), and its values.

    The summary links to the one place each object is documented (the module that defines it) and
    repeats its first docstring line. A value (a constant, an instance) has no docstring of its own:
    it is named with the module it comes from.
    """
    pkg = importlib.import_module(package)
    names, values = [], []
    for name in getattr(pkg, "__all__", []):
        obj = getattr(pkg, name)
        home = getattr(obj, "__module__", None)
        if home == package:
            continue  # defined (and documented) in the package itself
        if (inspect.isclass(obj) or inspect.isfunction(obj)) and home:
            names.append(f"{home}.{obj.__qualname__}".removeprefix(package + "."))  # relative to the package
        else:
            source = next((m for m in _public_modules(package)[1:] if _assigns(m, name)), package)
            values.append(f"`{name}` (from {{py:mod}}`{source}`)")
    lines = []
    if names:
        lines += [f"Re-exported by `{package}`:", "", "```{eval-rst}", ".. autosummary::", ""]
        lines += [*(f"   {n}" for n in names), "```", ""]
    if values:
        lines += ["Values re-exported: " + ", ".join(values) + ".", ""]
    return lines


def _defined_in_package(package: str) -> list[str]:
    """The public classes and functions that a package's ``__init__`` defines itself (not re-exports)."""
    pkg = importlib.import_module(package)
    return [
        name
        for name, obj in vars(pkg).items()
        if not name.startswith("_")
        and (inspect.isclass(obj) or inspect.isfunction(obj))
        and getattr(obj, "__module__", None) == package
    ]


def _api_page(title_module: str, modules: list[str]) -> str:
    """One API page: a package's docstring and re-exports, then every module it holds with its members.

    A package is documented by its docstring, the functions and classes its ``__init__`` defines, and
    a table of its re-exports: every object is documented once, in the module that defines it.
    """
    lines = [f"# `{title_module}`", ""]
    for i, mod in enumerate(modules):
        is_package = hasattr(importlib.import_module(mod), "__path__")
        if i or mod != title_module:
            lines += [f"## `{mod}`", ""]
        lines += ["```{eval-rst}", f".. automodule:: {mod}"]
        if not is_package:
            lines.append("   :members:")
        elif own := _defined_in_package(mod):
            lines.append("   :members: " + ", ".join(own))
        lines += ["```", ""]
        if is_package:
            lines += _exports_table(mod)
    return "\n".join(lines)


def _write_if_changed(path: pathlib.Path, text: str) -> None:
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def api_pages() -> dict[str, str]:
    """``{file name: MyST text}`` of the API reference: an index and one page per stage package."""
    import toolkit

    root = pathlib.Path(toolkit.__file__).parent
    found = sorted(p.name for p in root.iterdir() if (p / "__init__.py").exists() and not p.name.startswith("_"))
    stages = [s for s in STAGES if s in found] + [s for s in found if s not in STAGES]
    pages = {"foundation.md": _api_page("toolkit", FOUNDATION)}
    for stage in stages:
        pages[f"{stage}.md"] = _api_page(f"toolkit.{stage}", _public_modules(f"toolkit.{stage}"))
    pages["derivations.md"] = _api_page("derivations", _public_modules("derivations"))
    rows = ["| page | what it holds |", "|---|---|"]
    rows.append("| [`toolkit`](foundation.md) | the public API re-exported by `toolkit`, the errors, the YAML loader |")
    for stage in stages:
        rows.append(f"| [`toolkit.{stage}`]({stage}.md) | {_cell(_first_line('toolkit.' + stage))} |")
    rows.append(f"| [`derivations`](derivations.md) | {_cell(_first_line('derivations'))} |")
    toctree = ["```{toctree}", ":hidden:", ":maxdepth: 2", "", "foundation", *stages, "derivations", "```"]
    pages["index.md"] = "\n".join(
        [
            "# API reference",
            "",
            "Generated from the docstrings at build time: one page per stage package of `toolkit`, bottom",
            "(the model) to top (the command line and the CI front ends), and the symbolic `derivations`.",
            "A module may import its own package and the packages listed before it, never one listed after it",
            "(`tests/test_architecture.py`).",
            "",
            *rows,
            "",
            *toctree,
            "",
        ]
    )
    return pages


def _write_api(app):
    out = pathlib.Path(app.srcdir) / "api"
    out.mkdir(exist_ok=True)
    for name, text in api_pages().items():
        _write_if_changed(out / name, text)


def setup(app):
    app.connect("builder-inited", _write_api)
    app.connect("source-read", _fill_schema)
    app.connect("autodoc-process-docstring", _escape_docstring, priority=400)  # before numpydoc (500)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
