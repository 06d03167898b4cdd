"""toolkit.yamlio and the canonical path reader: the same values as the YAML loader, clear file errors."""

import math
import re

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from toolkit.errors import FileFormatError
from toolkit.paths.chain import Path, _read_canonical, load_path
from toolkit.yamlio import Loader, loads, read_text


@pytest.mark.parametrize(
    "text, value",
    [
        ("5e-1", 0.5),
        ("1e-3", 1e-3),
        ("1E3", 1000.0),
        ("-2e+2", -200.0),
        ("1.5e3", 1500.0),
        ("1.e-3", 1e-3),
        (".5", 0.5),
        ("3", 3),
        ("0x10", 16),
        ("010", 8),
        ("1_000", 1000),
        ("e5", "e5"),
        ("1e", "1e"),
        ("'5e-1'", "5e-1"),
        (".inf", math.inf),
        ("yes", True),
        ("~", None),
    ],
)
def test_numbers_as_a_person_writes_them(text, value):
    got = loads(f"x: {text}\n")["x"]
    assert got == value and type(got) is type(value)


def test_the_event_reader_agrees_with_pyyaml_node_construction():
    doc = (
        "a: &A {b: [1, 2.5, 5e-1, null, true, 'q', \"w\"]}\nc: *A\nd: 2001-12-14\ne: !!str 12\n"
        "f: [1:30, -.5, +1, .NaN]\n<<: {g: 1}\n"
    )
    fast, full = loads(doc), yaml.load(doc, Loader=Loader)
    assert repr(fast) == repr(full)


def test_file_errors_are_one_line(tmp_path):
    (tmp_path / "bin.yaml").write_bytes(b"\x00\x01\x02")
    (tmp_path / "l1.yaml").write_bytes("a: caf\xe9\n".encode("latin-1"))
    for name, msg in (
        ("bin.yaml", "is a binary file"),
        ("l1.yaml", "not UTF-8 text (byte 0xe9 at line 1)"),
        (".", "is a directory"),
        ("nope.yaml", "no such file"),
    ):
        with pytest.raises(FileFormatError, match=re.escape(msg)):
            read_text(tmp_path / name)


_num = st.one_of(
    st.integers(1, 10**6).map(str),
    st.floats(1e-6, 1e6).map(repr),
    st.floats(1e-6, 1e6).map(lambda x: f"{x:e}"),
    st.floats(1e-3, 1e3).map(lambda x: f"{x:.3g}"),
    st.sampled_from(["5e-1", ".5", "1.", "+2", "010", "0.0", "-1", "1_0", "1e400"]),
)
_seg = st.one_of(
    _num.map(lambda n: f"  - line: {n}"),
    st.tuples(_num, _num, st.booleans()).map(
        lambda t: f"  - arc: {{radius: {t[0]}, angle: {'-' if t[2] else ''}{t[1]}}}"
    ),
)


@given(st.lists(_seg, min_size=1, max_size=8), st.tuples(_num, _num, _num))
def test_the_canonical_reader_gives_the_yaml_readers_path(segs, start):
    text = f"start: [{start[0]}, {start[1]}, {start[2]}]\nsegments:\n" + "\n".join(segs) + "\n"
    fast = _read_canonical(text)
    try:
        slow = Path.from_dict(loads(text), where="")
    except Exception:
        slow = None
    if fast is None:
        return  # the YAML reader decides (and words any error)
    assert slow is not None
    assert fast.segments == slow.segments and fast.start == slow.start
    for a, b in (
        (fast.knots, slow.knots),
        (fast.table.x0, slow.table.x0),
        (fast.table.y0, slow.table.y0),
        (fast.table.th0, slow.table.th0),
    ):
        assert np.array_equal(a, b)
    assert fast.end_pose == slow.end_pose


def test_octal_and_other_forms_fall_back_to_yaml(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("start: [0, 0, 0]\nsegments:\n  - line: 010\n")
    assert _read_canonical(f.read_text()) is None
    assert load_path(f).length == 8.0  # YAML 1.1: 010 is octal


def test_a_large_path_file_loads_through_the_canonical_reader(tmp_path):
    f = tmp_path / "big.yaml"
    f.write_text("start: [0, 0, 0]\nsegments:\n" + "  - line: 0.25\n  - arc: {radius: 0.5, angle: 30}\n" * 20000)
    p = load_path(f)
    assert len(p.segments) == 40000
    # 20000 x (0.25 + 0.5 pi/6); heading 20000 x 30 deg
    assert math.isclose(p.length, 20000 * (0.25 + 0.5 * math.pi / 6), rel_tol=1e-12)
    assert math.isclose(p.end_pose[2], math.radians(30) * 20000, rel_tol=1e-12)
