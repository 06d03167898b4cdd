"""`cftc schema`: every key a validator accepts is in the annotated example and in the JSON Schema.

The validators are probed, not read: a mapping given an unknown key answers with the keys it
accepts ("unknown key (expected one of ...)"), and those sets must be the schema's, at the same place.
"""

import copy
import json
import math
import re
from importlib import resources

import pytest
import yaml

from toolkit.cli import main
from toolkit.cli.schema import schema_json, schema_text
from toolkit.errors import ToolkitError
from toolkit.scenarios.formats import json_schema

_PROBE = "zz_not_a_key"

FULL_SCENARIO = {
    "robot": {"diameter": 0.07, "v_max": 0.1, "omega_max": 2.0, "axle": 0.05, "wheel_radius": 0.01},
    "controller": {"law": "kostic2009", "k_y": 11, "k_x": "complement"},
    "sample_time": 0.04,
    "duration": 30,
    "coordination": {"enabled": True, "gamma": 0.1, "priorities": "rules", "method": "feedback", "tie_break": ["a"]},
    "check": {"a_ref_max": 1.0},
    "sensing": {"position_noise": 0.001, "seed": 1},
    "actuation": {"lag": 0.1, "deadband": 0.001, "wheel_speed_max": 20.0},
    "robots": [
        {
            "name": "a",
            "path": {"start": [0, 0, 0], "segments": [{"line": 0.5}, {"turn": {"angle": 90}}, {"line": 0.3}]},
            "profile": {"constant": 0.05, "a_max": 0.05, "m_theta": 0.05, "alpha_max": 2.0},
            "sensing": {"heading_noise": 0.01},
            "actuation": {"lag": 0.2},
            "faults": [{"at": 5.0, "slow": 0.5, "for": 2.0}],
        },
        {"name": "b", "trajectory": {"t": [0, 1, 2], "v": [0.05, 0.05, 0.05], "omega": [0, 0, 0], "start": [1, 1, 0]}},
        {
            "name": "c",
            "path": {"start": [0, 1, 0], "segments": [{"line": 0.5}]},
            "profile": {"optimal": {"a_max": 0.05}},
        },
        {"name": "d", "path": {"start": [1, 0, 0], "segments": [{"line": 0.5}]}, "profile": {"segments": [0.05]}},
    ],
}
# (where in the document, where in the JSON Schema)
SCENARIO_PLACES = [
    ((), ()),
    (("robot",), ("robot",)),
    (("controller",), ("controller",)),
    (("coordination",), ("coordination",)),
    (("check",), ("check",)),
    (("sensing",), ("sensing",)),
    (("actuation",), ("actuation",)),
    (("robots", 0), ("robots", "*")),
    (("robots", 0, "sensing"), ("robots", "*", "sensing")),
    (("robots", 0, "actuation"), ("robots", "*", "actuation")),
    (("robots", 0, "faults", 0), ("robots", "*", "faults", "*")),
    (("robots", 1, "trajectory"), ("robots", "*", "trajectory")),
    (("robots", 2, "profile", "optimal"), ("robots", "*", "profile", "optimal")),
]


def _at(doc, where):
    for w in where:
        doc = doc[w]
    return doc


def _schema_at(schema, where):
    for w in where:
        schema = schema["items"] if w == "*" else schema["properties"][w]
    return schema


def _accepted(error: str) -> set:
    m = re.search(r"unknown (?:key|segment kind) \(expected (?:one of )?([^)]*)\)", error)
    assert m, error
    return {k.strip().strip("'") for k in m.group(1).split(",")}


def _probe(load, doc, where) -> set:
    bad = copy.deepcopy(doc)
    _at(bad, where)[_PROBE] = 1
    with pytest.raises(ToolkitError) as e:
        load(bad)
    return _accepted(str(e.value))


def _in_text(text, key) -> bool:
    return re.search(rf"(?<![\w.\[]){re.escape(key)}:", text) is not None


def _scenario(doc):
    from toolkit.scenarios.schema import scenario_from_dict

    return scenario_from_dict(doc, source="probe")


def test_the_full_probe_document_is_valid():
    sc = _scenario(FULL_SCENARIO)
    assert sc.names == ("a", "b", "c", "d") and sc.axle == 0.05


@pytest.mark.parametrize("where,js", SCENARIO_PLACES)
def test_every_scenario_key_the_validator_accepts_is_in_the_text_and_the_json_schema(where, js):
    keys = _probe(_scenario, FULL_SCENARIO, where)
    props = set(_schema_at(json_schema("scenario"), js)["properties"])
    assert keys == props, (keys ^ props, where)
    text = schema_text("scenario")
    assert [k for k in sorted(keys) if not _in_text(text, k)] == []


def test_the_profile_kinds_and_their_keys():
    text, js = schema_text("scenario"), _schema_at(json_schema("scenario"), ("robots", "*", "profile"))
    for kind, where in (("constant", 0), ("segments", 3)):
        keys = _probe(_scenario, FULL_SCENARIO, ("robots", where, "profile"))
        assert kind in keys and keys <= set(js["properties"]), keys
    assert _probe(_scenario, FULL_SCENARIO, ("robots", 2, "profile")) == {"optimal"}
    assert {tuple(o["required"]) for o in js["oneOf"]} == {("constant",), ("segments",), ("optimal",)}
    for k in ("constant", "segments", "optimal", "m_theta", "alpha_max", "a_max"):
        assert _in_text(text, k), k


def _path(doc):
    from toolkit.paths.chain import Path

    return Path.from_dict(doc, where="")


FULL_PATH = {
    "start": [0, 0, 0],
    "segments": [
        {"line": 0.5},
        {"arc": {"radius": 0.2, "angle": 90}},
        {"clothoid": {"length": 0.2, "curvature": [5.0, 0.0]}},
        {"turn": {"angle": -45}},
        {"line": 0.5},
    ],
    "smooth": 0.05,
}


def test_every_path_key_and_segment_kind_is_in_the_text_and_the_json_schema():
    text, js = schema_text("path"), json_schema("path")
    _path(FULL_PATH)
    top = _probe(_path, FULL_PATH, ())
    assert top == set(js["properties"]) == {"start", "segments", "smooth"}
    bad = copy.deepcopy(FULL_PATH)
    bad["segments"].append({_PROBE: 1})
    with pytest.raises(ToolkitError) as e:
        _path(bad)
    kinds = _accepted(str(e.value))
    seg = js["properties"]["segments"]["items"]
    assert kinds == set(seg["properties"]) == {"line", "arc", "clothoid", "turn"}
    for i, kind in ((1, "arc"), (2, "clothoid"), (3, "turn")):
        keys = _probe(_path, FULL_PATH, ("segments", i, kind))
        assert keys == set(seg["properties"][kind]["properties"]), (kind, keys)
        assert all(re.search(rf"\b{k}\b", text) for k in keys), keys
    for k in top | kinds:
        assert _in_text(text, k), k


def _campaign(doc):
    from toolkit.campaign import campaign_from_dict

    return campaign_from_dict(doc, source="probe")


def test_every_campaign_key_is_in_the_text_and_the_json_schema():
    text, js = schema_text("campaign"), json_schema("campaign")
    base = {"scenario": "paper-exp1", "metrics": ["collisions"], "perturb": {"initial_pose": [0.0, 0.0, 0.0]}}
    _campaign(base)
    keys = _probe(_campaign, base, ())
    assert keys == set(js["properties"]), keys ^ set(js["properties"])
    fleet = {"random_fleet": {"robots": [2, 3], "count": 2, "seed": 1, "side": 2.0}, "metrics": ["collisions"]}
    _campaign(fleet)
    fk = _probe(_campaign, fleet, ("random_fleet",))
    assert fk == set(js["properties"]["random_fleet"]["properties"]), fk
    assert set(js["properties"]["perturb"]["properties"]) == {"initial_pose"}
    for k in keys | fk | {"initial_pose"}:
        assert _in_text(text, k), k
    with pytest.raises(ToolkitError) as e:
        _campaign({**base, "metrics": [_PROBE]})
    metrics = set(str(e.value).split("expected one of ")[1].rstrip(")").split(", "))
    assert metrics == set(js["properties"]["metrics"]["items"]["enum"]) and "theorem1" in metrics
    assert all(m in text for m in metrics)


@pytest.mark.parametrize("kind", ["path", "scenario", "campaign"])
def test_the_annotated_format_loads(kind, tmp_path, capsys):
    assert main(["schema", kind]) == 0
    text = capsys.readouterr().out
    f = tmp_path / f"x.{kind}.yaml"
    f.write_text(text)
    if kind == "path":
        from toolkit.paths.chain import load_path

        p = load_path(f)
        assert len(p.segments) == 3 and abs(p.knots[-1] - (0.5 + 0.2 * math.pi / 2 + 0.5)) < 1e-15
    elif kind == "scenario":
        from toolkit.scenarios.schema import load_scenario

        sc = load_scenario(str(f))
        assert sc.sample_time == 0.04 and sc.controller.k_y == 11 and sc.names == ("1",)
    else:
        from toolkit.campaign import load_campaign

        spec = load_campaign(str(f))
        assert spec.n_runs == 4 and "theorem1" in spec.metrics


@pytest.mark.parametrize("kind", ["path", "scenario", "campaign"])
def test_the_committed_json_schemas_are_the_generated_ones(kind, capsys):
    committed = resources.files("toolkit") / "schemas" / f"{kind}.json"
    assert committed.read_text() == schema_json(kind), f"toolkit/schemas/{kind}.json is stale"
    assert main(["schema", kind, "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(schema_json(kind))


def test_the_json_schemas_accept_every_shipped_file_and_the_examples():
    jsonschema = pytest.importorskip("jsonschema")
    sc = jsonschema.Draft202012Validator(json_schema("scenario"))
    for f in (resources.files("toolkit.scenarios") / "builtin").iterdir():
        if f.name.endswith(".yaml"):
            sc.validate(yaml.safe_load(f.read_text()))
    sc.validate(yaml.safe_load(schema_text("scenario")))
    sc.validate(FULL_SCENARIO)
    cp = jsonschema.Draft202012Validator(json_schema("campaign"))
    for f in (resources.files("toolkit.scenarios") / "campaigns").iterdir():
        if f.name.endswith(".yaml"):
            cp.validate(yaml.safe_load(f.read_text()))
    cp.validate(yaml.safe_load(schema_text("campaign")))
    jsonschema.Draft202012Validator(json_schema("path")).validate(FULL_PATH)
    bad = copy.deepcopy(FULL_SCENARIO)
    bad["robots"][0]["profile"]["optimal"] = {}
    assert not sc.is_valid(bad)  # two profile kinds
    bad = copy.deepcopy(FULL_SCENARIO)
    bad["coordination"]["method"] = "central"
    assert not sc.is_valid(bad)
