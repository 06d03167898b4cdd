"""Hostile and broken input (issue 33): each class of input answered with one line and exit 2 (or its
documented behaviour), quickly, with nothing changed outside the output directory.
"""

import copy
import json
import math
import os
import stat
import threading
import time
from importlib import resources

import pytest
import yaml

from toolkit import yamlio
from toolkit.cli import main
from toolkit.cli.common import OutputDir, dumps, finite_json, output_dir
from toolkit.cli.staging import Staging
from toolkit.errors import ECHO_CHARS, FileFormatError, ToolkitError, fmt
from toolkit.scenarios.schema import scenario_from_dict

ONE = {
    "duration": 2,
    "robots": [{"name": "a", "path": {"start": [0, 0, 0], "segments": [{"line": 0.3}]}, "profile": {"constant": 0.05}}],
}
LANE = "start: [0, 0, 0]\nsegments: [{line: 1.0}]\n"


def _bomb(levels=12, width=9):
    a = ["x"]
    for _ in range(levels):
        a = [a] * width  # 9**12 = 2.8e11 leaves, a few hundred objects
    return a


def _recursive():
    r = []
    r.append(r)
    return r


def _one_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


# ---------------------------------------------------------------- echoed values are cut before they are built
HOSTILE = {
    "alias bomb": _bomb(),
    "recursive list": _recursive(),
    "1 MB string": "y" * 1_000_000,
    "5000-digit integer": 10**5000,
    "1e308": 1e308,
    "1e-300": 1e-300,
}


def _positions(node, path=()):
    yield path
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _positions(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _positions(v, (*path, i))


def _put(raw, path, value):
    raw = copy.deepcopy(raw)
    if not path:
        return value
    node = raw
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    return raw


def test_fmt_cuts_any_value_while_formatting_it():
    for value in HOSTILE.values():
        t0 = time.perf_counter()
        text = fmt(value)
        assert time.perf_counter() - t0 < 0.1 and len(text) <= 2 * ECHO_CHARS
    assert fmt(0.1 + 0.2) == "0.30000000000000004" and fmt("a") == "'a'" and fmt([1, 2]) == "[1, 2]"


@pytest.mark.parametrize("name", ["paper-exp2", "warehouse-turns"])
def test_every_field_of_a_scenario_answers_a_hostile_value_with_a_short_error(name):
    raw = yamlio.loads((resources.files("toolkit.scenarios") / "builtin" / f"{name}.yaml").read_text())
    positions = [p for p in _positions(raw) if p[:1] != ("robots",) or p[1:2] == (0,)]  # robot 0 stands for all
    slow = []
    for path in positions:
        for label, value in HOSTILE.items():
            t0 = time.perf_counter()
            try:
                scenario_from_dict(_put(raw, path, value), source=name)
            except ToolkitError as exc:
                assert len(str(exc)) <= 600, (path, label, str(exc)[:200])
            seconds = time.perf_counter() - t0
            if seconds > 2.0:
                slow.append((path, label, seconds))
    assert slow == []


def test_a_path_file_that_is_not_yaml_is_not_echoed_whole(tmp_path, capsys):
    secret = tmp_path / "passwd"
    secret.write_text("".join(f"user{i}:x:{i}:{i}:User {i}:/home/u{i}:/bin/sh\n" for i in range(2000)))
    sc = tmp_path / "s.yaml"
    sc.write_text(yaml.safe_dump({**ONE, "robots": [{**ONE["robots"][0], "path": str(secret)}]}))
    for argv in (
        ["check", str(sc)],
        ["check", str(sc), "--json"],
        ["profile", str(secret), "--v-max", "1", "--omega-max", "1", "--json"],
    ):
        assert main(argv) == 2
        line = _one_line(capsys)
        assert len(line) < 600 and "user10:" not in line


# ---------------------------------------------------------------- the YAML loader
def _bomb_text(levels=10, width=9):
    lines = ["a0: &a0 [x]"] + [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * width) + "]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("tag", ["", "t: !!str 1\n"])  # the event reader and PyYAML's node graph
def test_aliases_that_expand_past_the_limit_are_refused_at_once(tag):
    t0 = time.perf_counter()
    with pytest.raises(FileFormatError, match="alias bomb"):
        yamlio.loads(tag + _bomb_text())
    assert time.perf_counter() - t0 < 1.0
    small = yamlio.loads(tag + "a: &a [1, 2]\nb: [*a, *a]\n")  # ordinary aliases stay
    assert small["b"] == [[1, 2], [1, 2]]


@pytest.mark.parametrize("tag", ["", "t: !!str 1\n"])
@pytest.mark.parametrize(
    "doc", ["duration: 5\nduration: 500\n", "robot: {v_max: 1, v_max: 2}\n", "r:\n  - {a: 1}\n  - {b: 1, b: 2}\n"]
)
def test_a_key_given_twice_is_an_error_naming_its_line(doc, tag):
    with pytest.raises(FileFormatError, match=r"line \d+, column \d+\): the key '\w+' is given twice"):
        yamlio.loads(tag + doc)
    assert yamlio.loads(tag + "<<: {a: 1}\na: 2\n")["a"] == 2  # a merge key may be overridden: that is its purpose


@pytest.mark.parametrize("tag", ["", "t: !!str 1\n"])
def test_a_recursive_alias_is_refused(tag):
    with pytest.raises(FileFormatError, match="refers to its own enclosing node"):
        yamlio.loads(tag + "a: &x [1, *x]\n")


@pytest.mark.parametrize("kind", ["scenario", "campaign", "path"])
def test_every_file_kind_refuses_a_bomb_and_a_duplicate_key(tmp_path, capsys, kind):
    f = tmp_path / "f.yaml"
    argv = {"scenario": ["check"], "campaign": ["campaign"], "path": ["profile"]}[kind]
    extra = {"campaign": ["-o", str(tmp_path / "o")], "path": ["--v-max", "1", "--omega-max", "1", "--json"]}
    for text in (_bomb_text(), "name: x\nname: y\n"):
        f.write_text(text)
        t0 = time.perf_counter()
        assert main([*argv, str(f), *extra.get(kind, [])]) == 2
        assert time.perf_counter() - t0 < 5.0
        assert "not valid YAML" in _one_line(capsys)
    assert not (tmp_path / "o").exists()


# ---------------------------------------------------------------- input files that are not regular files
def _fifo(tmp_path):
    p = tmp_path / "fifo.yaml"
    os.mkfifo(p)
    return p


@pytest.mark.parametrize("kind", ["fifo", "char device", "directory", "oversize"])
def test_every_reader_refuses_a_non_regular_or_oversize_file_before_reading(tmp_path, monkeypatch, kind):
    from toolkit.campaign import load_campaign
    from toolkit.paths.chain import load_path
    from toolkit.paths.trajectory import load_trajectory_csv
    from toolkit.scenarios.schema import load_scenario
    from toolkit.testing.plugin import _robot_names

    if kind == "fifo":
        target = _fifo(tmp_path)
    elif kind == "char device":
        target = tmp_path / "zero.yaml"
        target.symlink_to("/dev/zero")  # a symbolic link is followed to what it names
    elif kind == "directory":
        target = tmp_path / "dir.yaml"
        target.mkdir()
    else:
        target = tmp_path / "big.yaml"
        target.write_text("a: 1\n" * 1000)
        monkeypatch.setattr(yamlio, "MAX_FILE_BYTES", 1000)
    for reader in (load_scenario, load_path, load_campaign, load_trajectory_csv):
        t0 = time.perf_counter()
        with pytest.raises(ToolkitError) as info:
            reader(str(target))
        assert time.perf_counter() - t0 < 1.0 and len(str(info.value).splitlines()) == 1
    assert _robot_names(target) is None  # the pytest plugin's collection goes on


# ---------------------------------------------------------------- output targets that are not regular files
def test_an_existing_device_is_written_in_place_never_replaced(tmp_path, capsys):
    (tmp_path / "lane.yaml").write_text(LANE)
    before = os.stat("/dev/null")
    args = ["profile", str(tmp_path / "lane.yaml"), "--v-max", "0.1", "--omega-max", "2", "-o", "/dev/null"]
    assert main(args) == 0
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev and after.st_ino == before.st_ino


def test_a_fifo_is_written_when_read_and_refused_without_a_reader(tmp_path):
    fifo = tmp_path / "out.json"
    os.mkfifo(fifo)
    st = Staging()
    st.add(fifo, b"x" * 200_000)  # more than a pipe holds: the write must block, not fail with EAGAIN
    st.add(tmp_path / "other.txt", "other")
    with pytest.raises(FileFormatError, match="a FIFO with no reader"):
        st.commit()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]  # nothing else written, no temp file
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, "rb").read()))
    reader.start()
    time.sleep(0.2)
    st.commit()
    reader.join(10)
    assert got == [b"x" * 200_000] and stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert (tmp_path / "other.txt").read_text() == "other"


def test_a_directory_where_a_file_is_expected_is_refused(tmp_path):
    (tmp_path / "d").mkdir()
    st = Staging()
    st.add(tmp_path / "d", "x")
    with pytest.raises(FileFormatError, match="is a directory"):
        st.commit()


# ---------------------------------------------------------------- a write that fails part-way leaves nothing
@pytest.mark.parametrize("fail_at", [0, 1, 2])
def test_a_failing_write_leaves_no_file_no_temp_and_no_directory(tmp_path, monkeypatch, fail_at):
    import errno

    real = os.fdopen
    calls = []

    class Full:
        def __init__(self, fh):
            self.fh = fh

        def __enter__(self):
            return self

        def __exit__(self, *a):
            self.fh.close()

        def write(self, data):
            raise OSError(errno.ENOSPC, "No space left on device")

    def fdopen(fd, *a, **kw):
        calls.append(fd)
        fh = real(fd, *a, **kw)
        return Full(fh) if len(calls) == fail_at + 1 else fh

    monkeypatch.setattr(os, "fdopen", fdopen)
    out = tmp_path / "new" / "deeper"
    st = Staging()
    for name in ("metrics.json", "timeseries.csv", "distances.csv"):
        st.add(out / name, "data")
    with pytest.raises(FileFormatError, match="No space left on device"):
        st.commit()
    assert list(tmp_path.iterdir()) == []


def test_overwrite_removes_a_temporary_file_a_killed_run_left(tmp_path):
    d = tmp_path / "out"
    d.mkdir()
    (d / ".timeseries.csv.cftc.abcd1234").write_text("half")
    (d / "mine.txt").write_text("the user's")
    with pytest.raises(FileFormatError, match="not empty"):
        output_dir(d, command="simulate", owned=("timeseries.csv",))
    output_dir(d, command="simulate", owned=("timeseries.csv",), overwrite=True).clear()
    assert sorted(p.name for p in d.iterdir()) == ["mine.txt"]


# ---------------------------------------------------------------- two writers of one directory
def test_a_second_writer_of_a_locked_directory_is_refused_and_the_lock_cleans_up(tmp_path):
    d = tmp_path / "out"
    first = OutputDir(d, (), False, command="simulate")
    with first:
        assert d.is_dir()
        with pytest.raises(FileFormatError, match="being written by another cftc process"):
            OutputDir(d, (), False, command="simulate").lock()
    assert not d.exists()  # created for the lock, nothing written: removed again
    with OutputDir(d, (), False, command="simulate"):
        (d / "metrics.json").write_text("{}")
    with pytest.raises(FileFormatError, match="not empty"):  # checked again under the lock
        OutputDir(d, (), False, command="simulate").lock()


def test_every_file_of_a_run_carries_the_same_deterministic_run_id(tmp_path):
    f = tmp_path / "two.yaml"
    two = copy.deepcopy(ONE)
    two["robots"].append({**ONE["robots"][0], "name": "b", "path": {"start": [0, 1, 0], "segments": [{"line": 0.3}]}})
    f.write_text(yaml.safe_dump(two))
    ids = []
    for out in ("a", "b"):
        assert main(["simulate", str(f), "-o", str(tmp_path / out)]) == 0
        m = json.loads((tmp_path / out / "metrics.json").read_text())
        for csv in ("timeseries.csv", "distances.csv"):
            lines = (tmp_path / out / csv).read_text().splitlines()
            assert lines[0].endswith(",run_id") and {ln.rsplit(",", 1)[1] for ln in lines[1:]} == {m["run_id"]}
        ids.append(m["run_id"])
    assert ids[0] == ids[1]  # the same inputs: the same id (reports/ stay byte-identical)
    assert main(["simulate", str(f), "-o", str(tmp_path / "c"), "--duration", "1"]) == 0
    assert json.loads((tmp_path / "c" / "metrics.json").read_text())["run_id"] != ids[0]


# ---------------------------------------------------------------- JSON without Infinity or NaN
def _strict(text):
    def bad(name):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=bad)


def test_json_carries_null_and_a_reason_for_every_non_finite_number():
    doc = finite_json({"min_distance": math.inf, "x": [1.0, math.nan], "y": {"z": -math.inf}})
    assert doc["min_distance"] is None and "single robot" in doc["min_distance_reason"]
    assert doc["x"] == [1.0, None] and doc["y"] == {"z": None, "z_reason": "not a finite number (-inf)"}
    _strict(dumps({"a": math.nan}))


def test_the_json_of_a_one_robot_run_is_strict_json(tmp_path, capsys):
    from jsonschema import Draft202012Validator

    f = tmp_path / "one.yaml"
    f.write_text(yaml.safe_dump(ONE))
    assert main(["simulate", str(f), "-o", str(tmp_path / "o"), "--json"]) == 0
    doc = _strict(capsys.readouterr().out)
    assert doc["min_distance"] is None and doc["min_distance_reason"]
    schema = json.loads((resources.files("toolkit") / "schemas" / "simulate.json").read_text())
    Draft202012Validator(schema).validate(doc)
    _strict((tmp_path / "o" / "metrics.json").read_text())
    assert main(["check", str(f), "--json"]) == 1  # 2 s is too short to finish: a hazard, still strict JSON
    _strict(capsys.readouterr().out)


# ---------------------------------------------------------------- sizes: guarded before the work
def test_a_hundred_thousand_robots_are_refused_before_a_profile_is_planned(tmp_path, capsys):
    robot = ONE["robots"][0]
    big = {"duration": 75, "robots": [{**robot, "name": str(i)} for i in range(100_000)]}
    t0 = time.perf_counter()
    with pytest.raises(ToolkitError, match=r"a run of 100000 robots needs about [\d.]+ GiB of memory"):
        scenario_from_dict(big, source="big")
    assert time.perf_counter() - t0 < 1.0


@pytest.mark.parametrize(
    "over",
    [{"seeds": 10**9}, {"vary": {f"robot.v_max_{i}": list(range(10)) for i in range(10)}}],  # 10**10 combinations
    ids=["seeds", "vary"],
)
def test_a_campaign_too_large_is_refused_from_its_counts(tmp_path, capsys, over):
    f = tmp_path / "c.yaml"
    f.write_text(yaml.safe_dump({"scenario": ONE, **over}))
    t0 = time.perf_counter()
    assert main(["campaign", str(f), "-o", str(tmp_path / "o"), "--workers", "0"]) == 2
    assert time.perf_counter() - t0 < 5.0
    line = _one_line(capsys)
    assert ("runs, more than the limit" in line) or ("combinations, more than the limit" in line)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    "field, value",
    [("line", 1e308), ("line", 2e6), ("radius", 1e-300), ("radius", 1e-7), ("angle", 1e308), ("start", 1e308)],
)
def test_path_sizes_beyond_the_float_arithmetic_are_bad_input(tmp_path, capsys, field, value):
    seg = {"line": value} if field == "line" else {"arc": {"radius": 0.3, "angle": 90}}
    if field in ("radius", "angle"):
        seg["arc"][field] = value
    start = [value, 0, 0] if field == "start" else [0, 0, 0]
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump({"start": start, "segments": [seg]}))
    assert main(["profile", str(f), "--v-max", "0.1", "--omega-max", "2", "--json"]) == 2
    assert "internal error" not in _one_line(capsys)


@pytest.mark.parametrize("value", [1e308, -1e308, 2e9, 10**400])
@pytest.mark.parametrize("field", ["duration", "robot.v_max", "robot.diameter", "controller.k_y"])
def test_scenario_numbers_beyond_the_float_arithmetic_are_bad_input(field, value):
    raw = copy.deepcopy(ONE)
    key, _, sub = field.partition(".")
    if sub:
        raw.setdefault(key, {})[sub] = value
    else:
        raw[key] = value
    with pytest.raises(ToolkitError):
        scenario_from_dict(raw)


@pytest.mark.parametrize("duration", ["0.001", "0.02", "0.0399"])
def test_a_duration_shorter_than_one_sample_is_bad_input(tmp_path, capsys, duration):
    f = tmp_path / "one.yaml"
    f.write_text(yaml.safe_dump(ONE))
    assert main(["simulate", str(f), "-o", str(tmp_path / "o"), "--duration", duration]) == 2
    assert "--duration: must be at least one sample_time" in _one_line(capsys)
    assert not (tmp_path / "o").exists()
    with pytest.raises(ToolkitError, match="duration: must be at least one sample_time"):
        scenario_from_dict({**ONE, "duration": float(duration)})


# ---------------------------------------------------------------- stdout and Ctrl-C
def test_a_stdout_that_cannot_be_written_is_one_line_and_exit_2(tmp_path):
    import subprocess
    import sys

    f = tmp_path / "one.yaml"
    f.write_text(yaml.safe_dump(ONE))
    env = dict(os.environ, PYTHONPATH=str(resources.files("toolkit").parent))
    for argv in (["scenarios"], ["check", str(f), "--json"], ["schema", "scenario"]):
        with open("/dev/full", "w") as full:
            p = subprocess.run(
                [sys.executable, "-m", "toolkit", *argv],
                stdout=full,
                stderr=subprocess.PIPE,
                text=True,
                env=env,
                timeout=60,
            )
        assert p.returncode == 2, p.stderr
        assert p.stderr.strip().splitlines() == ["cftc: error: standard output: cannot write (No space left on device)"]


@pytest.mark.parametrize(
    "where, label",
    [("desired_check", "Theorem 1 on the desired references"), ("safety_analysis", "pre-run safety analysis")],
)
def test_ctrl_c_before_the_loop_names_the_phase_and_writes_nothing(tmp_path, capsys, monkeypatch, where, label):
    from toolkit.cli import fleet

    def interrupted(*a, **kw):
        raise KeyboardInterrupt

    monkeypatch.setattr(fleet, where, interrupted)
    f = tmp_path / "one.yaml"
    f.write_text(yaml.safe_dump(ONE))
    assert main(["simulate", str(f), "-o", str(tmp_path / "o")]) == 130
    assert _one_line(capsys) == f"cftc: interrupted during {label}: nothing was written"
    assert not (tmp_path / "o").exists()
