"""Guards of the command line: checks made before any work, and the ``--json`` documents.

Everything here runs before a command allocates or writes anything, so that a
bad input is one line on stderr and exit code 2 with no output left behind:
output names (too long, a parent that is a file, the same file given twice,
an input overwritten, an unsupported figure format), numbers that are not
finite, runs whose memory or time estimate exceeds the machine, and robots
that overlap at t = 0 (a failed check, exit 1). The module computes and
returns strings; :mod:`toolkit.cli` prints them.
"""

from __future__ import annotations

import math
import os
from pathlib import Path as FsPath

from toolkit.errors import FileFormatError, fmt
from toolkit.scenarios.budget import (  # noqa: F401 - re-exported: the guards of every command
    TIME_LIMIT_S,
    RunEstimate,
    check_budget,
    estimate_run,
    memory_limit_bytes,
)
from toolkit.verify.check import initial_overlaps  # the check's own; re-exported for the CLI's guards

__all__ = [
    "check_outputs",
    "FIGURE_FORMATS",
    "RunEstimate",
    "estimate_run",
    "check_budget",
    "initial_overlaps",
    "memory_limit_bytes",
    "TIME_LIMIT_S",
    "claims_json",
    "profile_json",
    "simulate_json",
    "SCHEMA_VERSION",
]

SCHEMA_VERSION = 2  # 2: check says theorem1/safety, simulate outcome, derive laws/theorem1
FIGURE_FORMATS = (".png", ".svg", ".pdf")


# ---------------------------------------------------------------- outputs
def _name_max(parent: FsPath) -> int:
    try:
        return os.pathconf(parent if parent.exists() else ".", "PC_NAME_MAX")
    except (OSError, ValueError):  # pragma: no cover
        return 255


def check_outputs(outputs, inputs=(), directories=()):
    """Refuse output names before any work is done.

    Parameters
    ----------
    outputs : list of (flag, path or None)
        Files a command will write, with the option that names each.
    inputs : list of (flag, path or None)
        Files it reads (an output may not overwrite one of them).
    directories : list of (flag, path or None)
        Output directories.

    Raises
    ------
    FileFormatError
        Naming the option and the value.
    """
    seen = {}
    ins = {}
    for flag, p in inputs:
        if p:
            try:
                ins[os.path.realpath(p)] = flag
            except (OSError, ValueError):
                pass
    for flag, p in list(outputs) + list(directories):
        if p is None or p == "":
            if p == "":
                raise FileFormatError(f"{flag}: must be a file name, got ''")
            continue
        text = str(p)
        if "\x00" in text:
            raise FileFormatError(f"{flag}: a file name cannot hold a NUL character, got {text!r}")
        path = FsPath(text)
        for part in path.parts:
            if len(os.fsencode(part)) > _name_max(path.parent):
                raise FileFormatError(
                    f"{flag}: file name too long ({len(os.fsencode(part))} bytes, the limit is "
                    f"{_name_max(path.parent)}), got {text[:40]!r}..."
                )
        for anc in [path, *path.parents]:
            if anc.exists() or anc.is_symlink():
                if anc != path and not anc.is_dir():
                    raise FileFormatError(f"{flag}: {str(anc)!r} is a file, so {text!r} cannot be created")
                break
        real = os.path.realpath(text)
        if real in seen:
            raise FileFormatError(f"{flag}: the same file as {seen[real]} ({text!r}); give each output its own name")
        if real in ins:
            raise FileFormatError(f"{flag}: would overwrite the input {ins[real]} ({text!r})")
        seen[real] = flag
    for flag, p in outputs:
        if p and FsPath(p).is_dir():
            raise FileFormatError(f"{flag}: {str(p)!r} is a directory, expected a file")
    for flag, p in directories:
        if p and FsPath(p).exists() and not FsPath(p).is_dir():
            raise FileFormatError(f"{flag}: {str(p)!r} exists and is not a directory")


def check_figure_name(flag: str, p):
    """A figure's format comes from its suffix: refuse one matplotlib would not write as asked."""
    if p and FsPath(p).suffix.lower() not in FIGURE_FORMATS:
        raise FileFormatError(
            f"{flag}: unsupported figure format {FsPath(p).suffix or '(no suffix)'!r} in "
            f"{str(p)!r} (expected {', '.join(FIGURE_FORMATS)})"
        )


# ---------------------------------------------------------------- t = 0
def overlap_message(source: str, overlaps, diameter: float) -> str:
    """One line naming the overlapping robots."""
    pairs = ", ".join(f"{a} and {b} ({d:.4g} m apart)" for a, b, d in overlaps[:5])
    more = f" and {len(overlaps) - 5} more pairs" if len(overlaps) > 5 else ""
    return (
        f"{source}: robots overlap at t = 0: {pairs}{more}; centres must be at least the diameter "
        f"D = {fmt(diameter)} m apart (a collision at 0.00 s)"
    )


# ---------------------------------------------------------------- JSON documents
def claims_json(claims, exit_code: int, seconds: float) -> dict:
    """The ``cftc derive --json`` document (schema ``toolkit/schemas/derive.json``)."""
    import sympy as sp

    items = []
    for c in claims:
        items.append(
            {
                "id": c.id,
                "equation": c.equation,
                "title": c.title,
                "subject": c.subject,
                "verdict": str(getattr(c.verdict, "value", c.verdict)),
                "residual": None if c.residual is None else sp.sstr(c.residual),
                "counterexample": _plain(c.counterexample),
                "numbers": _plain(c.numbers or {}),
            }
        )
    failed = [c["id"] for c in items if c["verdict"] == "fails"]
    counts: dict = {}
    for c in items:
        counts[c["verdict"]] = counts.get(c["verdict"], 0) + 1
    return {
        "command": "derive",
        "schema_version": SCHEMA_VERSION,
        "exit_code": exit_code,
        "verdict": "fails" if failed else "holds",
        "failed": failed,
        "counts": counts,
        "seconds": round(seconds, 3),
        "claims": items,
    }


def profile_json(prof, path, source: str, outputs, reference=None) -> dict:
    """The ``cftc profile --json`` document (schema ``toolkit/schemas/profile.json``)."""
    import numpy as np

    counts: dict = {}
    for a in prof.active:
        counts[a] = counts.get(a, 0) + 1
    doc = {
        "command": "profile",
        "schema_version": SCHEMA_VERSION,
        "exit_code": 0,
        "verdict": "feasible",
        "path": {"file": source, "length": float(path.length), "segments": len(path.segments)},
        "solver": prof.solver,
        "status": prof.status,
        "traversal_time": float(prof.traversal_time),
        "grid_points": int(len(prof.s)),
        "peak_speed": float(np.max(prof.v)),
        "active": counts,
        "limits": _plain(prof.limits.to_dict()),
        "outputs": [str(p) for p in outputs],
    }
    if reference is not None:
        doc["reference"] = reference
    return doc


def simulate_json(
    metrics: dict | None, exit_code: int, outputs, refused: str | None = None, desired: dict | None = None
) -> dict:
    """The ``cftc simulate --json`` document (schema ``toolkit/schemas/simulate.json``)."""
    from toolkit.fleet.outcome import Outcome, run_outcome

    doc = {
        "command": "simulate",
        "schema_version": SCHEMA_VERSION,
        "exit_code": exit_code,
        "outputs": [str(p) for p in outputs],
    }
    if refused:
        doc.update(outcome=Outcome.REFUSED.value, reason=refused, theorem1_desired=desired)
        return doc
    m = metrics or {}
    doc.update(
        outcome=m.get("outcome") or run_outcome(len(m.get("collisions") or []), m.get("status")).value,
        scenario=m.get("scenario"),
        status=m.get("status"),
        collisions=m.get("collisions", []),
        min_distance=m.get("min_distance"),
        max_abs_v=m.get("max_abs_v"),
        max_abs_omega=m.get("max_abs_omega"),
        completed=m.get("completed"),
        theorem1_desired=m.get("theorem1_desired"),
        theorem1_coordinated=m.get("theorem1"),
        metrics=m,
    )
    if m.get("min_distance_reason"):  # metrics.json carries no Infinity: null and the reason
        doc["min_distance_reason"] = m["min_distance_reason"]
    return doc


def _plain(obj):
    """JSON-ready copy: NumPy and SymPy numbers become floats or strings, non-finite floats strings."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if obj is None or isinstance(obj, (bool, str, int)):
        return obj
    try:
        x = float(obj)
    except (TypeError, ValueError):
        return str(obj)
    return x if math.isfinite(x) else repr(x)
