"""``cftc schema [scenario|path|campaign] [--json]``: the file formats, every key with its unit and default.

Both forms are generated from :mod:`toolkit.scenarios.keys`, the trees the validators take their
allowed keys from: the annotated YAML example (a valid file; the keys left out and the alternatives
are commented lines) and, with ``--json``, the JSON Schema (also committed as
``toolkit/schemas/{scenario,path,campaign}.json``). ``tests/test_schema_command.py`` checks that every
key a validator accepts appears in both.
"""

from __future__ import annotations

import json

from toolkit.scenarios import formats, keys

__all__ = ["FORMATS", "add_command", "schema_text", "schema_json", "cmd_scenarios", "first_sentence"]

#: ``{name: annotated example}``, what ``cftc schema NAME`` prints (the docs' format pages are made from it).
FORMATS = {name: formats.annotated(name) for name in keys.FORMATS}


def schema_text(fmt: str) -> str:
    """The annotated example of a format (what ``cftc schema FORMAT`` prints)."""
    return formats.annotated(fmt)


def schema_json(fmt: str) -> str:
    """The JSON Schema of a format as text (what ``cftc schema FORMAT --json`` prints)."""
    return json.dumps(formats.json_schema(fmt), indent=2) + "\n"


def add_command(sub, out):
    """Register ``cftc schema`` on the CLI's subparsers; ``out`` prints a line."""

    def cmd_schema(args) -> int:
        out((schema_json if args.json else schema_text)(args.format).rstrip("\n"))
        return 0

    s = sub.add_parser(
        "schema",
        help="print a file format: every key, its unit and its default (or its JSON Schema)",
        description="Print the annotated YAML format of a scenario, a path or a campaign file. The "
        "output is itself a valid example (comments included): the keys it leaves out and the "
        "alternatives (profile kinds, segment kinds: line, arc, clothoid, turn; smooth) are commented "
        "lines with their defaults. --json prints the JSON Schema instead (toolkit/schemas/FORMAT.json).",
        epilog="Example: cftc schema path > my_path.yaml; cftc schema scenario --json > scenario.schema.json",
    )
    s.add_argument(
        "format", nargs="?", choices=tuple(FORMATS), default="scenario", help="which format (default: scenario)"
    )
    s.add_argument("--json", action="store_true", help="print the JSON Schema (draft 2020-12) instead")
    s.set_defaults(func=cmd_schema)


def first_sentence(text: str, width: int = 90) -> str:
    """The first sentence of ``text``, cut at a word (never inside ``0.25`` or ``e.g.``) with an ellipsis."""
    import re

    words = " ".join(text.split())
    m = re.search(r"(?<=[a-z0-9)\]])\.(?=\s+[A-Z(]|$)", words)
    sentence = words[: m.start() + 1] if m else words
    if len(sentence) <= width:
        return sentence
    cut = sentence[: width - 1]
    cut = cut[: cut.rfind(" ")] if " " in cut else cut
    return cut.rstrip(",;:") + "..."


def cmd_scenarios(args) -> int:
    """``cftc scenarios``: the built-ins in aligned columns, each with the first sentence of its description."""
    from toolkit.cli.common import EXIT_OK, _out
    from toolkit.scenarios.schema import builtin_names, load_scenario

    rows = []
    for name in builtin_names():
        sc = load_scenario(name)
        rows.append(
            (
                name,
                f"{len(sc.robots)} robots",
                f"{sc.duration:g} s",
                f"coordination {'off' if not sc.coordination else ('on' if sc.method == 'feedback' else sc.method)}",
                first_sentence(sc.description),
            )
        )
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    for r in rows:
        _out(f"{r[0]:<{widths[0]}}  {r[1]:>{widths[1]}}  {r[2]:>{widths[2]}}  {r[3]:<{widths[3]}}  {r[4]}".rstrip())
    return EXIT_OK
