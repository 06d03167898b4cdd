"""Path geometry: closed-form end poses, curvature jumps at the knots, YAML errors."""

import math

import numpy as np
import pytest
import yaml

from toolkit import Arc, Path, PathError, load_path
from toolkit.errors import FileFormatError


def test_line_arc_line_end_pose_closed_form(line_arc_line_path):
    x, y, th = line_arc_line_path.end_pose
    # 0.5 along x, a quarter circle of radius 0.2 to (0.7, 0.2) heading +y, then 0.5 up.
    assert abs(x - 0.7) < 1e-15 and abs(y - 0.7) < 1e-15 and abs(th - math.pi / 2) < 1e-15
    assert line_arc_line_path.length == pytest.approx(1.0 + 0.1 * math.pi, abs=1e-15)


def test_full_circle_returns_to_start():
    p = Path((1.0, -2.0, 0.3), [Arc(0.5, 2 * math.pi)])
    x, y, th = p.end_pose
    assert abs(x - 1.0) < 1e-14 and abs(y + 2.0) < 1e-14 and abs(th - 0.3 - 2 * math.pi) < 1e-14


def test_pose_on_arc_is_on_the_circle(line_arc_line_path):
    s = np.linspace(0.5, 0.5 + 0.1 * math.pi, 101)
    x, y, th = line_arc_line_path.pose(s)
    assert np.max(np.abs(np.hypot(x - 0.5, y - 0.2) - 0.2)) < 1e-15
    assert np.max(np.abs(th - (s - 0.5) / 0.2)) < 1e-14


def test_pose_derivative_is_the_heading(line_arc_line_path):
    s = np.linspace(0.01, line_arc_line_path.length - 0.01, 333)
    h = 1e-6
    xp, yp, _ = line_arc_line_path.pose(s + h)
    xm, ym, _ = line_arc_line_path.pose(s - h)
    _, _, th = line_arc_line_path.pose(s)
    near_knot = np.min(np.abs(s[:, None] - line_arc_line_path.knots[None, :]), axis=1) < 2 * h
    err = np.hypot((xp - xm) / (2 * h) - np.cos(th), (yp - ym) / (2 * h) - np.sin(th))
    assert np.max(err[~near_knot]) < 1e-8


def test_curvature_jumps_exactly_at_the_knots(line_arc_line_path):
    k1, k2 = line_arc_line_path.knots[1], line_arc_line_path.knots[2]
    c = line_arc_line_path.curvature
    assert c(np.nextafter(k1, 0)) == 0.0 and c(k1) == 5.0
    assert c(np.nextafter(k2, 0)) == 5.0 and c(k2) == 0.0
    assert c(k1, side="left") == 0.0 and c(k2, side="left") == 5.0
    assert c(k1, side="max") == 5.0 and c(k2, side="max") == 5.0


def test_right_turn_has_negative_curvature():
    p = Path((0, 0, 0), [Arc(1.0, -math.pi / 2)])
    assert p.curvature(0.1) == -1.0
    x, y, th = p.end_pose
    assert abs(x - 1) < 1e-15 and abs(y + 1) < 1e-15 and abs(th + math.pi / 2) < 1e-15


def test_yaml_round_trip(tmp_path, line_arc_line_path):
    f = tmp_path / "p.yaml"
    f.write_text(yaml.safe_dump(line_arc_line_path.to_dict()))
    p = load_path(f)
    assert np.allclose(p.knots, line_arc_line_path.knots, atol=1e-15)
    assert np.allclose(p.end_pose, line_arc_line_path.end_pose, atol=1e-14)


@pytest.mark.parametrize(
    "data, message",
    [
        ({"start": [0, 0], "segments": [{"line": 1}]}, r"path.start: must be \[x, y, heading_deg\]"),
        ({"start": [0, 0, 0], "segments": []}, "path.segments: must be a non-empty list"),
        ({"start": [0, 0, 0], "segments": [{"line": -1}]}, r"path.segments\[0\].line: length must be > 0, got -1"),
        (
            {"start": [0, 0, 0], "segments": [{"line": 1}, {"arc": {"radius": -0.2, "angle": 90}}]},
            r"path.segments\[1\].arc.radius: must be > 0, got -0.2",
        ),
        ({"start": [0, 0, 0], "segments": [{"arc": {"radius": 0.2}}]}, r"path.segments\[0\].arc.angle: missing"),
        ({"start": [0, 0, 0], "segments": [{"spline": 1}]}, r"path.segments\[0\].spline: unknown segment kind"),
        ({"start": [0, 0, 0], "segment": [{"line": 1}]}, "path.segment: unknown key"),
        ({"start": [0, 0, "a"], "segments": [{"line": 1}]}, r"path.start\[2\]: must be a number, got 'a'"),
    ],
)
def test_bad_path_data_names_the_field(data, message):
    with pytest.raises(PathError, match=message):
        Path.from_dict(data)


def test_missing_and_broken_files(tmp_path):
    with pytest.raises(FileFormatError, match="no such file"):
        load_path(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("start: [0, 0\nsegments: ]")
    with pytest.raises(FileFormatError, match="not valid YAML"):
        load_path(bad)


# ------------------------------------------------------------------ turns, clothoids, smoothing
from toolkit.paths.chain import Clothoid, Line, Turn, smooth_junctions  # noqa: E402


def test_turn_changes_heading_only_and_pose_is_right_continuous():
    p = Path((0.2, -0.1, 0.3), [Line(0.5), Turn(math.pi / 2), Line(0.4)])
    x_before, y_before, th_before = p.pose(0.5 - 1e-12)
    x, y, th = p.pose(0.5)
    assert abs(x - x_before) < 1e-11 and abs(y - y_before) < 1e-11
    assert abs(th - (th_before + math.pi / 2)) < 1e-11
    assert np.allclose(
        p.end_pose,
        (
            0.2 + 0.5 * math.cos(0.3) - 0.4 * math.sin(0.3),
            -0.1 + 0.5 * math.sin(0.3) + 0.4 * math.cos(0.3),
            0.3 + math.pi / 2,
        ),
        atol=1e-14,
    )
    kinds = [(k, s0) for k, s0, _ in p.stretches()]
    assert kinds == [("move", 0.0), ("turn", 0.5), ("move", 0.5)]


def test_final_turn_is_in_the_end_pose():
    p = Path((0, 0, 0), [Line(1.0), Turn(-1.0)])
    assert np.allclose(p.pose(1.0), (1.0, 0.0, -1.0)) and np.allclose(p.end_pose, (1.0, 0.0, -1.0))


@pytest.mark.parametrize("L", [0.02, 0.1, 0.2])
def test_smoothing_makes_curvature_continuous_and_keeps_the_heading(line_arc_line_path, L):
    p = smooth_junctions(line_arc_line_path, L)
    inner = p.knots[1:-1]
    assert np.allclose(p.curvature(inner, "left"), p.curvature(inner, "right"), atol=1e-12)
    assert abs(p.end_pose[2] - line_arc_line_path.end_pose[2]) < 1e-14
    assert abs(p.length - line_arc_line_path.length) < 1e-14  # each clothoid replaces L/2 + L/2
    # The position shifts by O(L^2 dkappa): halving L quarters the shift.
    shift = math.dist(p.end_pose[:2], line_arc_line_path.end_pose[:2])
    half = math.dist(smooth_junctions(line_arc_line_path, L / 2).end_pose[:2], line_arc_line_path.end_pose[:2])
    assert 3.5 < shift / half < 4.5


def test_smoothing_leaves_junctions_at_turns_and_refuses_short_segments():
    p = Path((0, 0, 0), [Line(0.3), Turn(1.0), Arc(0.2, 1.0), Line(0.3)])
    q = smooth_junctions(p, 0.1)
    assert [type(s).__name__ for s in q.segments] == ["Line", "Turn", "Arc", "Clothoid", "Line"]
    with pytest.raises(PathError, match=r"segments\[0\]: length 0.04 m is too short"):
        smooth_junctions(Path((0, 0, 0), [Line(0.04), Arc(0.2, 1.0)]), 0.1)


def test_new_segments_round_trip_through_yaml():
    data = {
        "start": [0, 0, 30],
        "segments": [
            {"line": 0.2},
            {"clothoid": {"length": 0.3, "curvature": [0, 5]}},
            {"turn": {"angle": -45}},
            {"arc": {"radius": 0.2, "angle": 60}},
        ],
    }
    p = Path.from_dict(data)
    q = Path.from_dict(p.to_dict())
    assert np.allclose(p.end_pose, q.end_pose, atol=1e-14)
    s = Path.from_dict(
        {"start": [0, 0, 0], "segments": [{"line": 0.2}, {"arc": {"radius": 0.2, "angle": 60}}], "smooth": 0.05}
    )
    assert [(type(g).__name__, g.kappa_start, g.kappa_end) for g in s.segments if isinstance(g, Clothoid)] == [
        ("Clothoid", 0.0, 5.0)
    ]
    with pytest.raises(PathError, match=r"path.smooth: clothoid length must be > 0, got -1"):
        Path.from_dict({**data, "smooth": -1})


from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_seg = st.one_of(
    st.floats(0.05, 1.0).map(Line),
    st.tuples(st.floats(0.05, 1.0), st.floats(-3.0, 3.0).filter(lambda a: abs(a) > 0.05)).map(lambda p: Arc(*p)),
    st.tuples(st.floats(0.05, 0.5), st.floats(-8, 8), st.floats(-8, 8)).map(lambda p: Clothoid(*p)),
    st.floats(-4.0, 4.0).filter(lambda a: abs(a) > 0.05).map(Turn),
)


@given(
    st.lists(_seg, min_size=1, max_size=8).filter(lambda segs: any(s.length > 0 for s in segs)),
    st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-3, 3)),
)
def test_random_chains_are_continuous_and_turn_only_at_turns(segs, start):
    p = Path(start, segs)
    k = p.knots
    eps = 1e-9
    for j, seg in enumerate(segs):
        s = k[j]
        if 0 < s < p.length:
            xl, yl, thl = p.pose(s - eps)
            xr, yr, thr = p.pose(s + eps)
            assert math.hypot(xr - xl, yr - yl) < 3 * eps
            # The heading jumps at s by the spins of every turn located there, and by nothing else.
            spins = sum(g.spin for g, kk in zip(segs, k[:-1]) if kk == s and g.length == 0)
            assert abs((thr - thl) - spins) < 1e-6
    x, y, th = p.pose(p.length)
    assert np.allclose((x, y, th), p.end_pose, atol=1e-12)
    # The end pose is the segments' end poses chained by their own protocol.
    pose = start
    for seg in segs:
        pose = seg.end_pose(*pose)
    assert np.allclose(pose, p.end_pose, atol=1e-12)
