"""``--json`` documents of derive, check, profile and simulate, validated against the shipped JSON Schemas."""

import json
import pathlib
from importlib import resources

import jsonschema
import numpy as np
import pytest
import yaml

from toolkit.cli import main

DATA = pathlib.Path(__file__).parent / "data"
PATH_YAML = "start: [0, 0, 0]\nsegments:\n  - line: 0.5\n  - arc: {radius: 0.2, angle: 90}\n  - line: 5e-1\n"


def schema(name):
    doc = json.loads((resources.files("toolkit") / "schemas" / f"{name}.json").read_text())
    jsonschema.Draft202012Validator.check_schema(doc)
    return jsonschema.Draft202012Validator(doc)


def run_json(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, json.loads(out.out), out.err


@pytest.mark.slow
def test_derive_json_for_a_failing_controller(capsys):
    code, doc, err = run_json(
        ["derive", "--json", "--controller", f"{DATA / 'mutants.py'}:flipped_sign", "--name", "flipped"], capsys
    )
    schema("derive").validate(doc)
    assert code == 1 and doc["exit_code"] == 1 and doc["verdict"] == "fails" and err == ""
    assert "flipped/eq20" in doc["failed"]
    bad = next(c for c in doc["claims"] if c["id"] == "flipped/eq20")
    assert bad["verdict"] == "fails" and bad["residual"] not in (None, "0")
    assert sum(doc["counts"].values()) == len(doc["claims"])


@pytest.fixture
def violating(tmp_path):
    d = yaml.safe_load((resources.files("toolkit.scenarios") / "builtin" / "paper-exp2.yaml").read_text())
    d["robots"][2]["profile"] = {"constant": 0.1, "a_max": 0.05}
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


@pytest.mark.slow
def test_check_json_holds_and_fails(violating, capsys):
    v = schema("check")
    code, doc, _ = run_json(["check", "warehouse-turns", "--json"], capsys)
    v.validate(doc)
    assert code == 0 and doc["theorem1"] == "holds" and doc["violations"] == [] and doc["safety"] == "unproven"
    assert doc["safety_message"] == "no hazard predicted (not a proof)" and doc["robust"] is None  # feedback mode
    # paper-exp2: the hypotheses hold, but the references pass closer than the tracking tubes allow
    code, doc, _ = run_json(["check", "paper-exp2", "--json"], capsys)
    v.validate(doc)
    assert code == 1 and doc["theorem1"] == "holds" and doc["safety"] == "fails"
    assert any(h["kind"] == "contact" for h in doc["hazards"])
    code, doc, _ = run_json(["check", str(violating), "--json"], capsys)
    v.validate(doc)
    assert code == 1 and doc["theorem1"] == "fails" and any("robot 3" in s for s in doc["violations"])


def test_check_json_schema_admits_the_safety_keys():
    v = schema("check")
    v.validate(
        {
            "theorem1": "holds",
            "violations": [],
            "robots": [],
            "safety": "certified",
            "hazards": [],
            "tubes": {},
            "scenario": "x",
            "sample_time": {"bound": 0.9},
        }
    )
    for old in ("maybe", "holds"):  # "holds" was the verdict that read as safe: it is "unproven" now
        with pytest.raises(jsonschema.ValidationError):
            v.validate({"theorem1": "holds", "violations": [], "robots": [], "safety": old})
    # one word for one thing: the Theorem 1 hypotheses and the safety verdict have their own keys
    with pytest.raises(jsonschema.ValidationError):
        v.validate({"theorem1": True, "violations": [], "robots": [], "safety": "fails", "hazards": [], "tubes": {}})


def test_profile_json_with_the_sampled_reference(tmp_path, capsys):
    p = tmp_path / "p.yaml"
    p.write_text(PATH_YAML)
    code, doc, _ = run_json(
        [
            "profile",
            str(p),
            "--v-max",
            "0.1",
            "--omega-max",
            "2",
            "--a-max",
            "0.5",
            "--json",
            "-o",
            str(tmp_path / "o.json"),
            "--sample-time",
            "0.04",
        ],
        capsys,
    )
    schema("profile").validate(doc)
    assert code == 0 and doc["limits"]["k_y"] == 11.0  # the default controller (32) supplies the (18c) headroom
    ref = (tmp_path / "o_reference.csv").read_text().splitlines()
    assert ref[0] == "t,x_ref,y_ref,theta_ref,v_ref,omega_ref"
    last = [float(x) for x in ref[-1].split(",")]
    assert last[0] == doc["traversal_time"] and last[4] == 0.0  # shortest exact digits: the floats round-trip
    assert "0.040000000000000001" not in "\n".join(ref) and ref[2].startswith("0.04,")  # no 17-digit noise
    assert last[1:4] == doc["reference"]["end_pose"]
    # the end pose is the path's, (0.7, 0.7, pi/2) up to the rounding of the chord sums
    assert abs(last[1] - 0.7) < 1e-12 and abs(last[2] - 0.7) < 1e-12 and abs(last[3] - 1.5707963267948966) < 1e-15


@pytest.mark.slow
def test_simulate_json_run_and_refusal(violating, tmp_path, capsys):
    v = schema("simulate")
    code, doc, _ = run_json(
        ["simulate", "paper-exp2", "-o", str(tmp_path / "run"), "--duration", "2", "--json"], capsys
    )
    v.validate(doc)
    assert code == 0 and doc["outcome"] == "no collision" and doc["theorem1_desired"]["holds"] is True
    assert str(tmp_path / "run" / "metrics.json") in doc["outputs"]
    code, doc, _ = run_json(["simulate", str(violating), "-o", str(tmp_path / "r2"), "--json"], capsys)
    v.validate(doc)
    assert code == 1 and doc["outcome"] == "refused" and not (tmp_path / "r2").exists()


def test_profile_takes_the_18c_headroom_from_the_controller_and_k_y_0_opts_out(tmp_path, capsys):
    p = tmp_path / "tight.yaml"
    p.write_text("start: [0, 0, 0]\nsegments:\n  - line: 0.5\n  - arc: {radius: 0.1, angle: 180}\n  - line: 0.5\n")
    peaks = {}
    for extra in ([], ["--k-y", "0"]):
        out = tmp_path / f"o{len(extra)}.json"
        assert (
            main(
                [
                    "profile",
                    str(p),
                    "--v-max",
                    "0.1",
                    "--omega-max",
                    "2",
                    "-o",
                    str(out),
                    "--m-x",
                    "0",
                    "--m-theta",
                    "0",
                    *extra,
                ]
            )
            == 0
        )
        capsys.readouterr()
        d = json.loads(out.read_text())
        on_arc = [v for s, v in zip(d["s"], d["v"]) if 0.5 + 0.01 < s < 0.5 + 0.1 * 3.14159 - 0.01]
        peaks[d["limits"]["k_y"]] = max(on_arc)
    # (18c) with k_y = 11 on a 0.1 m arc: (10 + 11) v <= 2 -> v <= 2/21; without headroom v_max = 0.1 binds
    assert abs(peaks[11.0] - 2 / 21) < 1e-12 and peaks[0.0] == 0.1


def test_the_sampled_reference_is_the_profile_on_the_path():
    import math

    from toolkit import Arc, Line, Path, ProfileLimits, plan_profile
    from toolkit.paths.profiles.series import sampled_reference

    path = Path((0.3, -0.2, 0.4), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.3), Arc(0.3, -1.0)])
    prof = plan_profile(path, ProfileLimits(v_max=0.1, omega_max=2, k_y=11, a_max=0.5))
    T = 0.04
    ref = sampled_reference(path, prof, T)
    t = ref["t"]
    assert t[0] == 0 and t[-1] == prof.traversal_time and (abs(t[:-1] - T * np.arange(len(t) - 1)) < 1e-12).all()
    assert (ref["x_ref"][-1], ref["y_ref"][-1], ref["theta_ref"][-1]) == path.end_pose
    # unicycle kinematics (1) along the reference: finite differences match v cos(theta), v sin(theta), omega
    dt = t[1:-1] - t[:-2]
    for key, rate in (
        ("x_ref", ref["v_ref"] * np.cos(ref["theta_ref"])),
        ("y_ref", ref["v_ref"] * np.sin(ref["theta_ref"])),
    ):
        fd = (ref[key][1:-1] - ref[key][:-2]) / dt
        assert abs(fd - 0.5 * (rate[1:-1] + rate[:-2])).max() < 2e-3  # O(T) for a midpoint rule
    assert abs(ref["omega_ref"] - path.curvature(prof.at_time(t)[0]) * ref["v_ref"]).max() < 1e-15
