"""The command line: exit codes, one-line errors, no partial output."""

import json
import pathlib
import subprocess
import sys

import pytest

from toolkit.cli import main

DATA = pathlib.Path(__file__).parent / "data"
PATH_YAML = """start: [0.0, 0.0, 0.0]
segments:
  - line: 0.5
  - arc: {radius: 0.2, angle: 90}
  - line: 0.5
"""


@pytest.fixture
def path_file(tmp_path):
    f = tmp_path / "lal.yaml"
    f.write_text(PATH_YAML)
    return f


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_help_lists_the_subcommands(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for cmd in ("derive", "report", "profile", "simulate", "check", "reproduce", "bench", "compare", "scenarios"):
        assert cmd in out


def test_python_dash_m_toolkit_is_cftc(tree_env):
    r = subprocess.run([sys.executable, "-m", "toolkit", "--help"], capture_output=True, text=True, env=tree_env)
    assert r.returncode == 0 and "derive" in r.stdout


@pytest.mark.slow
def test_derive_passes_for_the_paper(capsys):
    code, out, _ = run(["derive"], capsys)
    assert code == 0
    assert "0 failed" in out and "paper-32/eq20" in out


@pytest.mark.slow
@pytest.mark.parametrize("name", ["dropped_y_term", "flipped_sign", "extra_term", "no_cosine", "cos_instead_of_sinc"])
def test_derive_rejects_mutants_with_exit_1_naming_the_claim(name, capsys):
    code, out, _ = run(["derive", "--controller", f"{DATA / 'mutants.py'}:{name}", "--name", name], capsys)
    assert code == 1
    assert f"FAILS                    {name}/eq20" in out
    assert "residual:" in out
    assert f"failed: {name}/eq20" in out or f"{name}/eq20," in out


@pytest.mark.slow
def test_derive_with_baselines_checks_their_lyapunov_claims(capsys):
    code, out, _ = run(["derive", "--baselines"], capsys)
    assert code == 0
    for name in ("kanayama1990/eq20", "jiang1997/eq20", "jln2001-reconstructed/eq20"):
        assert name in out


def test_outputs_refuse_an_existing_file_before_any_work(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("x")
    for cmd in (["report", "--out", str(f)], ["reproduce", "--out", str(f)], ["compare", "--out", str(f)]):
        code, out, err = run(cmd, capsys)
        assert code == 2 and "exists and is not a directory" in err and out == ""
    assert f.read_text() == "x"


@pytest.mark.slow  # a whole claim suite (10 s): the quick subset keeps the derive tests that do not run one
def test_derive_accepts_the_unmutated_controller_object(capsys):
    code, out, _ = run(["derive", "--controller", f"{DATA / 'mutants.py'}:paper"], capsys)
    assert code == 0, out


@pytest.mark.parametrize(
    "spec, message",
    [
        ("nofile.py:x", "--controller: no such file 'nofile.py'"),
        ("justaname", "--controller: expected FILE.py:NAME"),
        (f"{DATA / 'mutants.py'}:nothing", "has no attribute 'nothing'"),
        (f"{DATA / 'mutants.py'}:MUTANTS", "is not a controller"),
        ("os.path:join", "join() failed"),
        ("{tmp}/notes.txt:x", "expected a .py file or a dotted module name"),
    ],
)
def test_derive_bad_controller_specs_exit_2(spec, message, capsys, tmp_path):
    (tmp_path / "notes.txt").write_text("not python")
    code, out, err = run(["derive", "--controller", spec.format(tmp=tmp_path)], capsys)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_profile_writes_json_csv_and_figure(path_file, tmp_path, capsys):
    out_json, out_csv, out_png = tmp_path / "p.json", tmp_path / "p.csv", tmp_path / "p.png"
    code, out, _ = run(
        [
            "profile",
            str(path_file),
            "--v-max",
            "0.1",
            "--omega-max",
            "2",
            "--k-y",
            "11",
            "--a-max",
            "0.5",
            "-o",
            str(out_json),
            "--csv",
            str(out_csv),
            "--plot",
            str(out_png),
        ],
        capsys,
    )
    assert code == 0, out
    data = json.loads(out_json.read_text())
    for key in ("s", "v", "t", "a", "traversal_time", "active", "limits"):
        assert key in data
    assert data["limits"]["k_y"] == 11.0
    assert max(data["v"]) <= 0.1 + 1e-15
    assert out_csv.read_text().splitlines()[0] == "s,v,t,a_next,active"
    assert out_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--v-max", "-0.1", "--omega-max", "2"], "v_max: must be > 0, got -0.1"),
        (["--v-max", "0.1", "--omega-max", "2", "--v-start", "0.3"], "v_start = 0.3 m/s exceeds the cap"),
        (["--v-max", "0.1", "--omega-max", "2", "--a-max", "0"], "a_max: must be > 0, got 0.0"),
        (["--v-max", "zero", "--omega-max", "2"], "--v-max: must be a number, got 'zero'"),
        (["--v-max", "0.1", "--omega-max", "2", "--jerk-max", "1", "--solver", "sweep"], "cannot honour jerk_max"),
    ],
)
def test_profile_bad_input_one_line_exit_2_no_output(path_file, tmp_path, extra, message, capsys):
    outs = [tmp_path / "o.json", tmp_path / "o.csv", tmp_path / "o.png"]
    code, _, err = run(
        ["profile", str(path_file), *extra, "-o", str(outs[0]), "--csv", str(outs[1]), "--plot", str(outs[2])], capsys
    )
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1
    assert not any(p.exists() for p in outs)
    assert [p.name for p in tmp_path.iterdir()] == ["lal.yaml"]


def test_profile_bad_path_file(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("start: [0, 0, 0]\nsegments:\n  - arc: {radius: -1, angle: 90}\n")
    code, _, err = run(
        ["profile", str(bad), "--v-max", "0.1", "--omega-max", "2", "-o", str(tmp_path / "x.json")], capsys
    )
    assert code == 2 and "segments[0].arc.radius: must be > 0, got -1.0" in err
    assert not (tmp_path / "x.json").exists()


def test_profile_with_a_jerk_limit_uses_the_nlp(path_file, tmp_path, capsys):
    out = tmp_path / "j.json"
    code, text, _ = run(
        [
            "profile",
            str(path_file),
            "--v-max",
            "0.1",
            "--omega-max",
            "2",
            "--k-y",
            "11",
            "--a-max",
            "0.5",
            "--jerk-max",
            "0.5",
            "--grid",
            "150",
            "-o",
            str(out),
        ],
        capsys,
    )
    assert code == 0 and "solver casadi" in text
    data = json.loads(out.read_text())
    assert data["solver"] == "casadi" and "jerk" in data["active"] and data["limits"]["jerk_max"] == 0.5


def test_bench_profiles_without_toppra_names_the_install_and_exits_2(monkeypatch, capsys):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "toppra" else real(name, *a))
    assert main(["bench", "profiles", "--quick"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "pip install 'cftc[bench]'" in err[0] and "Traceback" not in err[0]
