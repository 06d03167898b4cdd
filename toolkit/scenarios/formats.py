"""``cftc schema``'s two forms of a file format, generated from :mod:`toolkit.scenarios.keys`.

:func:`annotated` is the annotated YAML example (a valid file; the keys it leaves out and the
alternatives are commented lines with their defaults); :func:`json_schema` the JSON Schema
(draft 2020-12) committed as ``toolkit/schemas/{path,scenario,campaign}.json``.
"""

from __future__ import annotations

import json
import math

from toolkit.scenarios.keys import FORMATS, PATH, Key
from toolkit.scenarios.keys import NO_DEFAULT as _NONE

__all__ = ["EXAMPLES", "annotated", "json_schema"]


# ------------------------------------------------------------------ the annotated examples
_EX_PATH = {
    "start": [0.0, 0.0, 0.0],
    "segments": [
        {"line": 0.5},
        {"arc": {"radius": 0.2, "angle": 90}},
        {"line": 5e-1},
    ],
}
_EX_SCENARIO = {
    "name": "my-scenario",
    "description": "",
    "robot": {"diameter": 0.07, "v_max": 0.1, "omega_max": 2.0},
    "controller": {
        "law": "kostic2009",
        "k_y": 11,
        "k_xy": 20,
        "c_x": 20,
        "c_theta": 0.5,
        "saturation": "tanh",
        "k_x": "complement",
        "k_theta": "complement",
        "m_x": 0.0,
        "m_theta": 0.0,
    },
    "sample_time": 0.04,
    "duration": 60.0,
    "coordination": {"enabled": True, "gamma": 0.1, "priorities": "rules", "method": "feedback"},
    "check": {"a_ref_max": 1.0},
    "robots": [
        {
            "name": "1",
            "path": {
                "start": [0.0, 0.0, 0.0],
                "segments": [{"line": 1.0}, {"arc": {"radius": 0.3, "angle": 90}}, {"turn": {"angle": -90}}],
            },
            "profile": {"constant": 0.05, "a_max": 0.05, "m_theta": 0.05, "alpha_max": 2.0},
            "start_time": 0.0,
            "offset": [0.0, 0.0, 0.0],
        },
    ],
}
_EX_CAMPAIGN = {
    "name": "my-campaign",
    "description": "",
    "scenario": "paper-exp2",
    "vary": {"coordination.gamma": [0.05, 0.1], "robots[*].start_time": [0.0, 1.0]},
    "seeds": 1,
    "seed": 0,
    "perturb": {"initial_pose": [0.01, 0.01, 5.0]},
    "metrics": ["collisions", "min_distance", "completed", "makespan", "rms_error", "settle_time", "theorem1"],
    "engine": "auto",
    "task_seconds": 1.0,
    "settle_tolerance": 0.005,
}
EXAMPLES = {"scenario": _EX_SCENARIO, "path": _EX_PATH, "campaign": _EX_CAMPAIGN}
_HEADERS = {
    "path": "# A path (toolkit/paths/chain.py): a start pose and a chain of segments with continuous heading.\n"
    "# Lengths in metres, angles in degrees. Unknown keys are errors; numbers may be written 0.5, 5e-1, 1_000\n"
    "# (.inf and .nan are refused). Commented lines are the other keys, with their defaults.\n",
    "scenario": "# A fleet scenario (toolkit/scenarios/schema.py). Unknown keys are errors; every error names\n"
    "# the file, the field path and the value. Defaults are shown; only `robots` is required.\n"
    "# Commented lines are the other keys and the alternatives, with their defaults.\n",
    "campaign": "# A campaign: Monte Carlo runs and sweeps of a scenario (toolkit/campaign, `cftc campaign`).\n"
    "# Unknown keys are errors. Defaults are shown; `scenario` (or `random_fleet`) is required.\n",
}
_COL = 44


def _scalar(v) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v) if (not v or v[0] in "[]{}#&*!|>'\"%@`-" or ":" in v or v.isdigit()) else v
    if isinstance(v, list):
        return "[" + ", ".join(_scalar(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_scalar(x)}" for k, x in v.items()) + "}"
    return str(v)


def _comment(key: Key) -> str:
    parts = [key.doc] if key.doc else []
    if key.unit:
        parts.append(f"[{key.unit}]")
    bound = ""
    if key.minimum is not None:
        bound = f"{'>' if key.exclusive else '>='} {key.minimum:g}"
        if key.maximum is not None:
            bound = f"in [{key.minimum:g}, {key.maximum:g}]"
    elif key.enum:
        bound = " | ".join(key.enum)
    if bound:
        parts.append(bound)
    if key.required:
        parts.append("(required)")
    elif key.default is not _NONE and key.type != "mapping":
        parts.append(f"default {_scalar(key.default) if key.default is not None else 'none'}")
    return "; ".join(p for p in parts if p)


def _line(indent: str, text: str, key: Key) -> str:
    note = _comment(key)
    pad = max(_COL - len(indent) - len(text), 1)
    return f"{indent}{text}{' ' * pad}# {note}" if note else f"{indent}{text}"


def _placeholder(key: Key):
    if key.default is not _NONE and key.default is not None:
        return key.default
    if key.type in ("number", "integer"):
        return key.minimum if key.minimum is not None and not key.exclusive else 1
    return {"list": [], "mapping": {}, "boolean": True, "string": "..."}.get(key.type, "...")


def _render(key: Key, value, indent: str, out: list, commented: bool = False) -> None:
    """The keys of mapping ``key`` with ``value``'s entries, then the keys left out, commented."""
    c = "# " if commented else ""
    value = value if isinstance(value, dict) else {}
    for k in key.keys:
        if k.name not in value:
            continue
        v = value[k.name]
        if k.type == "mapping" and k.keys and isinstance(v, dict) and v:
            out.append(_line(indent, f"{c}{k.name}:", k))
            _render(k, v, indent + "  ", out, commented)
        elif isinstance(v, dict) and v and not k.keys:  # free keys (vary): block style, one a line
            out.append(_line(indent, f"{c}{k.name}:", k))
            out.extend(f"{indent}  {c}{kk}: {_scalar(vv)}" for kk, vv in v.items())
        elif k.type == "list" and k.items is not None and isinstance(v, list) and v:
            out.append(_line(indent, f"{c}{k.name}:", k))
            _render_items(k.items, v, indent + "  ", out, commented)
        else:
            out.append(_line(indent, f"{c}{k.name}: {_scalar(v)}", k))
    for k in key.keys:
        if k.name in value:
            continue
        if k.type == "mapping" and k.keys:
            out.append(_line(indent, f"# {k.name}:", k))
            _render(k, {}, indent + "  ", out, True)
        elif k.type == "list" and k.items is not None and k.items.keys:
            out.append(_line(indent, f"# {k.name}:", k))
            out.append(_line(indent + "  ", "# - (each item)", k.items))
            _render(k.items, {}, indent + "    ", out, True)
        else:
            out.append(_line(indent, f"# {k.name}: {_scalar(_placeholder(k))}", k))


def _render_items(item: Key, values: list, indent: str, out: list, commented: bool) -> None:
    c = "# " if commented else ""
    for v in values:
        if item.one_of and isinstance(v, dict) and len(v) == 1:  # a segment: one key, its value in flow style
            ((name, val),) = v.items()
            out.append(_line(indent, f"{c}- {name}: {_scalar(val)}", item[name]))
            continue
        sub: list = []
        _render(item, v, indent + "  ", sub, commented)
        first = sub[0][len(indent) + 2 :]
        sub[0] = f"{indent}{c}- {first[len(c) :]}" if first.startswith(c) else f"{indent}- {first}"
        out.extend(sub)
    if item.one_of and item.keys:  # the kinds not shown
        shown = {next(iter(v)) for v in values if isinstance(v, dict) and len(v) == 1}
        for k in item.keys:
            if k.name not in shown:
                ex = {kk.name: _placeholder(kk) for kk in k.keys} if k.keys else _placeholder(k)
                out.append(_line(indent, f"# - {k.name}: {_scalar(ex)}", k))
                for kk in k.keys:
                    out.append(_line(indent + "    ", f"# {kk.name}", kk))


def annotated(fmt: str) -> str:
    """The annotated example of ``cftc schema FORMAT``: a valid file, every key with its unit and default."""
    out = [_HEADERS[fmt].rstrip("\n")]
    _render(FORMATS[fmt], EXAMPLES[fmt], "", out)
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------ JSON Schema
def _js(key: Key) -> dict:
    if key.schema is not None and not key.keys and key.items is None:
        out = dict(key.schema)
    elif key.type == "mapping":
        out = {
            "type": "object",
            "additionalProperties": False,
            "properties": {k.name: _js(k) for k in key.keys},
        }
        req = [k.name for k in key.keys if k.required]
        if req:
            out["required"] = req
        if key.one_of:
            out["oneOf"] = [{"required": [n]} for n in key.one_of]
        if key.alternatives:
            out["oneOf"] = [{"required": list(a)} for a in key.alternatives]
    elif key.type == "list":
        out = {"type": "array"}
        if key.items is not None:
            out["items"] = _js(key.items)
            if key.required:
                out["minItems"] = 1
    else:
        out = {"type": key.type} if key.type in ("number", "integer", "boolean", "string") else {}
        if key.minimum is not None:
            out["exclusiveMinimum" if key.exclusive else "minimum"] = key.minimum
        if key.maximum is not None:
            out["maximum"] = key.maximum
        if key.enum:
            out["enum"] = list(key.enum)
    desc = key.doc + (f" [{key.unit}]" if key.unit else "")
    if desc:
        out["description"] = desc
    if key.default is not _NONE and key.default is not None:
        out["default"] = key.default
    return out


def json_schema(fmt: str) -> dict:
    """The JSON Schema (draft 2020-12) of a file format, generated from the same keys as the validator."""
    out = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": f"cftc/{fmt}.json",
        "title": f"cftc {fmt} file",
        **_js(FORMATS[fmt]),
    }
    if fmt == "scenario":
        out["$defs"] = {"path": _js(PATH)}
    return out
