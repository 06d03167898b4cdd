"""The fleet commands: check, simulate, reproduce; exit codes and no partial output."""

import json
import pathlib

import pytest
import yaml

from toolkit.cli import main

REPO = pathlib.Path(__file__).resolve().parents[1]


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_scenarios_lists_the_builtins(capsys):
    code, out, _ = run(["scenarios"], capsys)
    assert code == 0 and "paper-exp1" in out and "paper-exp2" in out


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper-exp1", "paper-exp2"])
def test_check_passes_the_paper_scenarios_hypotheses(name, capsys):
    code, out, _ = run(["check", name], capsys)
    assert "Theorem 1 hypotheses on the desired references: HOLD" in out and "case 1" in out
    # The safety analysis: exp1 (no coordination) predicts the 1-2 collision; exp2's references come closer
    # than the tracking tubes allow, so nothing certifies it: both fail with one line per hazard.
    assert code == 1 and "safety analysis" in out and "FAILS" in out
    if name == "paper-exp1":
        assert "references collide: robots 1, 2 at t = 26.8" in out
    else:
        assert "tubes overlap (contact possible): robots 1, 2" in out


@pytest.mark.slow
def test_check_on_the_planned_crossroad_is_certified_by_the_funnel_and_not_with_centimetres(tmp_path, capsys):
    from importlib import resources

    d = yaml.safe_load((resources.files("toolkit.scenarios") / "builtin" / "crossroad6.yaml").read_text())
    d["coordination"]["method"] = "planned"
    f = tmp_path / "planned.yaml"
    f.write_text(yaml.safe_dump(d))
    code, out, _ = run(["check", str(f), "--require", "certified"], capsys)  # a proof: exit 0 even so
    # the robust tubes around the references have no bound on 90 s (V (19) is not strict); with the exact pose the
    # sampled-data run is one sequence and the funnel around it closes: certified, by the second tier, said so
    assert code == 0 and "robust certificate (sampled-data loop at T = 0.04 s): CERTIFIED" in out
    assert "robust tube of robot E1: no bound on the horizon" in out
    assert "funnel around the nominal run (second tier): CERTIFIED" in out and "tube of robot S5" in out
    code, out, _ = run(["check", str(f), "--json"], capsys)
    j = json.loads(out)
    assert code == 0 and j["safety"] == "certified" and j["theorem1"] == "holds" and j["hazards"] == []
    assert j["continuous_time_certified"] and j["robust"]["certified"] and j["robust"]["certified_by"] == "funnel"
    # (32) at rest breaks at 2 / (k_x c_x) = 1 s; at speed the bound can only be lower; 25 Hz is far inside it
    assert 0.04 < j["sample_time"]["t_star"] <= 1.0 + 1e-9
    assert set(j["tubes"]) == {"E1", "W2", "E3", "N4", "S5", "N6"} and j["smallest_margin"]["margin"] > 0
    out_dir = tmp_path / "run"
    code, out, _ = run(["simulate", str(f), "-o", str(out_dir)], capsys)
    m = json.loads((out_dir / "metrics.json").read_text())
    assert code == 0 and m["safety"] == "certified" and m["collisions"] == [] and m["hazards_predicted"] == []
    assert m["coordination_method"] == "planned" and m["tube_excursion"]["max_over_fleet"] <= 1e-9
    # 3 cm of measurement error: neither tier proves it; no proof, exit 1 under --require certified, and why
    d["sensing"] = {"position_bound": 0.03}
    f.write_text(yaml.safe_dump(d))
    code, out, _ = run(["check", str(f), "--require", "certified"], capsys)
    assert code == 1 and "NO HAZARD PREDICTED (NOT A PROOF)" in out and "no proof covers" in out
    assert "funnel around the nominal run (second tier): NOT CERTIFIED: robot " in out


CROSS2 = """name: cross2
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh, k_x: complement,
             k_theta: complement}
sample_time: 0.04
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
%s
robots:
  - name: a
    path: {start: [-1.0, 0.0, 0.0], segments: [{line: 2.0}]}
    profile: {constant: 0.05, a_max: 0.05}
  - name: b
    path: {start: [0.0, -1.0, 90.0], segments: [{line: 2.0}]}
    profile: {constant: 0.05, a_max: 0.05}
%s"""


def _cross2(tmp_path, sensing="", faults=""):
    f = tmp_path / "cross2.yaml"
    f.write_text(CROSS2 % (sensing, faults))
    return str(f)


@pytest.mark.slow
def test_check_certifies_a_planned_crossing_on_its_references_and_states_its_margins(tmp_path, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads((REPO / "toolkit" / "schemas" / "check.json").read_text())
    f = _cross2(tmp_path)
    code, out, _ = run(["check", f, "--require", "certified"], capsys)
    assert code == 0 and "): CERTIFIED" in out and "margins (largest still certified" in out
    code, out, _ = run(["check", f, "--json"], capsys)
    j = json.loads(out)
    jsonschema.validate(j, schema)
    r = j["robust"]
    assert j["safety"] == "certified" and r["certified"] and r["sensing"]["eps_p"] == 0 and r["sample_time"] == 0.04
    # no noise declared: still the margins, and each robot's robust tube (the sampled-data loop's, > 0)
    assert 0 < r["margins"]["eps_p"] < 0.01 and 0 < r["margins"]["eps_theta"] < 0.1 and r["margins"]["delay"] == 0
    assert set(r["tubes"]["rho_max"]) == {"a", "b"} and all(0 < v < 0.01 for v in r["tubes"]["rho_max"].values())
    # a bound inside the margins: certified; Gaussian std at 6 sigma on the same bound: certified, conditional
    eps_p, eps_th = r["margins"]["eps_p"], r["margins"]["eps_theta"]
    half = f"sensing: {{position_bound: {0.5 * eps_p}, heading_bound: {0.5 * eps_th}}}"
    code, out, _ = run(["check", _cross2(tmp_path, half), "--json", "--require", "certified"], capsys)
    assert code == 0 and json.loads(out)["robust"]["sensing"]["conditional"] is False
    gauss = f"sensing: {{position_noise: {0.5 * eps_p / 6}, heading_noise: {0.5 * eps_th / 6}, seed: 3}}"
    code, out, _ = run(["check", _cross2(tmp_path, gauss), "--json", "--require", "certified"], capsys)
    s = json.loads(out)["robust"]["sensing"]
    assert code == 0 and s["conditional"] and s["k_sigma"] == 6 and 0.9999 < s["probability"] < 1
    assert s["eps_p"] == pytest.approx(0.5 * eps_p) and s["eps_theta"] == pytest.approx(0.5 * eps_th)


@pytest.mark.slow
def test_check_with_centimetres_of_noise_or_a_fault_is_not_certified_and_says_which_margin_or_fault(tmp_path, capsys):
    f = _cross2(tmp_path, "sensing: {position_bound: 0.03}")
    code, out, _ = run(["check", f], capsys)
    assert code == 0 and "NO HAZARD PREDICTED (NOT A PROOF)" in out and "(--require certified makes it exit 1)" in out
    assert "the robust tubes at eps_p = 30 mm, eps_theta = 0 mrad, latency 0 samples break: robot a: no bound" in out
    assert run(["check", f, "--require", "certified"], capsys)[0] == 1
    for fault, words in (
        ("{at: 5.0, slow: 0.5, for: 5.0}", "robot b: actuators deliver 0.5 of the input from t = 5 s (a slow fault"),
        ("{at: 5.0, blind: 1.0}", "robot b: pose measurement frozen from t = 5 s for 1 s (a blind fault"),
        ("{at: 45.0, stop: true}", "robot b: stops for good from t = 45 s (a stop fault"),
    ):
        f = _cross2(tmp_path, faults=f"    faults: [{fault}]\n")
        code, out, _ = run(["check", f, "--json"], capsys)
        j = json.loads(out)
        assert j["safety"] != "certified" and any(words in w for w in j["robust"]["not_covered"]), (fault, j["reasons"])
        assert words in j["reasons"][0] and run(["check", f, "--require", "certified"], capsys)[0] == 1


@pytest.mark.slow
def test_simulate_exits_1_after_a_coordinated_collision_and_writes_everything(tmp_path, capsys):
    from toolkit.scenarios.fleetgen import random_fleet

    f = tmp_path / "fleet.yaml"
    f.write_text(yaml.safe_dump(random_fleet(2)))  # a fleet where the paper's feedback coordination collides
    out_dir = tmp_path / "run"
    code, out, _ = run(["simulate", str(f), "-o", str(out_dir)], capsys)
    m = json.loads((out_dir / "metrics.json").read_text())
    assert code == 1 and "coordinated run collided" in out and m["collisions"]
    assert (out_dir / "timeseries.csv").exists() and m["safety"] == "fails"
    came = {frozenset(h["robots"]) for h in m["hazards_predicted"] if h["came_true"]}
    assert {frozenset(c["robots"]) for c in m["collisions"]} <= came


@pytest.fixture
def violating(tmp_path):
    from importlib import resources

    d = yaml.safe_load((resources.files("toolkit.scenarios") / "builtin" / "paper-exp2.yaml").read_text())
    d["robots"][2]["profile"] = {"constant": 0.1, "a_max": 0.05}  # |v_ref| = v_max: k_x = 0 breaks (18b)
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


@pytest.mark.slow
def test_check_reports_violations_with_exit_1(violating, capsys):
    code, out, _ = run(["check", str(violating)], capsys)
    assert code == 1
    assert "VIOLATION robot 3: |v_ref| < v_max" in out


@pytest.mark.slow
def test_simulate_refuses_a_violating_scenario_unless_forced(violating, tmp_path, capsys):
    out_dir = tmp_path / "run"
    code, out, _ = run(["simulate", str(violating), "-o", str(out_dir)], capsys)
    assert code == 1 and "refusing to run" in out and not out_dir.exists()
    code, out, _ = run(["simulate", str(violating), "-o", str(out_dir), "--force", "--duration", "5"], capsys)
    assert code == 0 and (out_dir / "metrics.json").exists()


@pytest.mark.slow
def test_simulate_writes_metrics_series_and_figures(tmp_path, capsys):
    out_dir = tmp_path / "exp1"
    code, out, _ = run(["simulate", "paper-exp2", "--no-coordination", "-o", str(out_dir), "--plot"], capsys)
    assert code == 0
    m = json.loads((out_dir / "metrics.json").read_text())
    for key in ("collisions", "min_distance", "max_abs_v", "max_abs_omega", "completed", "theorem1"):
        assert key in m
    assert m["coordination"] is False
    assert [c["robots"] for c in m["collisions"]] == [["1", "2"]]
    assert 25 < m["collisions"][0]["time"] < 29
    head = (out_dir / "timeseries.csv").read_text().splitlines()[0]
    assert head.startswith("t,robot,x,y,theta,x_ref")
    assert (out_dir / "distances.csv").exists()
    for fig in ("distances.png", "paths.png", "linear_velocities.png", "angular_velocities.png"):
        assert (out_dir / fig).read_bytes()[:4] == b"\x89PNG"
    # One policy for output directories: a non-empty DIR is refused (exit 2, one line, nothing written) ...
    (out_dir / "notes.txt").write_text("mine")
    before = {p.name: p.stat().st_mtime_ns for p in out_dir.iterdir()}
    code, out, err = run(["simulate", "paper-exp2", "--duration", "2", "-o", str(out_dir)], capsys)
    assert code == 2 and "is not empty" in err and "--overwrite" in err and len(err.strip().splitlines()) == 1
    assert {p.name: p.stat().st_mtime_ns for p in out_dir.iterdir()} == before
    # ... and --overwrite removes what simulate wrote before (no stale figure of the earlier --plot), not the rest
    code, out, _ = run(["simulate", "paper-exp2", "--duration", "2", "-o", str(out_dir), "--overwrite"], capsys)
    assert code == 0 and not (out_dir / "paths.png").exists() and (out_dir / "notes.txt").read_text() == "mine"
    assert json.loads((out_dir / "metrics.json").read_text())["stats"]["steps"] == 50  # the new 2 s run at 25 Hz


@pytest.mark.parametrize(
    "argv, message",
    [
        (["simulate", "nope.yaml", "-o", "X"], "nope.yaml: no such scenario file"),
        (["simulate", "paper-exp2", "-o", "X", "--duration", "-3"], "--duration: must be > 0, got -3.0"),
        (["check", "paper-exp7"], "no such scenario file or built-in"),
        (["simulate", "paper-exp2"], "the following arguments are required: -o/--output"),
    ],
)
def test_fleet_bad_input_exit_2_one_line_no_output(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(argv, capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_bad_scenario_field_exit_2(tmp_path, capsys):
    f = tmp_path / "s.yaml"
    f.write_text(
        "robots:\n  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n    profile: {constant: 0.05}\n"
        "    start_tme: 3\n"
    )
    code, _, err = run(["check", str(f)], capsys)
    assert code == 2 and "robots[0].start_tme: unknown key" in err


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep")
    assert main(["reproduce", "--out", str(out)]) == 0
    return out


@pytest.mark.slow
def test_reproduce_writes_the_papers_figures_and_summary(reproduced):
    exp = reproduced / "experiments"
    for f in (
        "fig2_distances_exp1.png",
        "fig3_paths_exp2.png",
        "fig4_distances_exp2.png",
        "fig5_linear_velocities_exp2.png",
        "fig6_angular_velocities_exp2.png",
        "summary.md",
        "exp1_metrics.json",
        "exp2_metrics.json",
        "profile_robot3.png",
    ):
        assert (exp / f).exists(), f
    text = (exp / "summary.md").read_text()
    assert "**Reproduced: yes.**" in text and "robots 1 and 2 collide at" in text


@pytest.mark.parametrize(
    "name",
    [
        "experiments/summary.md",
        "experiments/exp1_metrics.json",
        "experiments/exp2_metrics.json",
        "theorem1.md",
        "theorem1.json",
        "experiments/warehouse_metrics.json",
        "proof_map.md",
    ],
)
@pytest.mark.slow
def test_committed_experiment_reports_are_not_stale(reproduced, name):
    committed = REPO / "reports" / name
    assert committed.exists(), f"{committed} missing: run `cftc reproduce`"
    assert committed.read_text() == (reproduced / name).read_text(), f"{name} is stale: run `cftc reproduce`"


def test_committed_figures_exist():
    for f in (
        "fig2_distances_exp1.png",
        "fig3_paths_exp2.png",
        "fig4_distances_exp2.png",
        "fig5_linear_velocities_exp2.png",
        "fig6_angular_velocities_exp2.png",
    ):
        assert (REPO / "reports" / "experiments" / f).stat().st_size > 10_000
