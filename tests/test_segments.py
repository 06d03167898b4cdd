"""The segment protocol: one closed form (the unicycle's ZOH step), Fresnel clothoids exact to 1e-12."""

import math
import pathlib

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from toolkit.errors import PathError
from toolkit.model.unicycle import zoh_inputs, zoh_step
from toolkit.paths import segments
from toolkit.paths.chain import Path
from toolkit.paths.segments import Arc, Clothoid, Line, Segment, Turn, affine_curvature_pose, segment_from_dict

REPO = pathlib.Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")


def _quad_pose(k0, k1, s):
    def f(trig):
        return quad(lambda u: trig(k0 * u + 0.5 * k1 * u * u), 0.0, s, epsabs=1e-15, epsrel=1e-14, limit=400)[0]

    return f(math.cos), f(math.sin), k0 * s + 0.5 * k1 * s * s


@given(k0=st.floats(-20, 20), k1=st.floats(-200, 200), s=st.floats(1e-3, 1.5))
def test_clothoid_pose_matches_quadrature_to_1e_12(k0, k1, s):
    x, y, th = affine_curvature_pose(0.0, 0.0, 0.0, k0, k1, s)
    qx, qy, qth = _quad_pose(k0, k1, s)
    assert abs(x - qx) < 1e-12 and abs(y - qy) < 1e-12 and abs(th - qth) < 1e-12


@pytest.mark.parametrize("k0,k1", [(5.0, 1e-7), (-8.0, 3e-5), (3.0, -1e-3), (0.0, 1e-9), (12.0, 0.02)])
def test_nearly_circular_clothoids_stay_exact(k0, k1):
    # The Fresnel form is ill conditioned when the curvature's zero is far away: the quadrature takes over.
    for s in (0.05, 0.7, 2.0):
        x, y, _ = affine_curvature_pose(0.0, 0.0, 0.0, k0, k1, s)
        qx, qy, _ = _quad_pose(k0, k1, s)
        assert abs(x - qx) < 1e-12 and abs(y - qy) < 1e-12


def test_the_fresnel_form_is_used_where_well_conditioned(monkeypatch):
    calls = []

    def refuse(*args):
        calls.append(args)
        raise AssertionError("the quadrature fallback was used")

    monkeypatch.setattr(segments, "_quadrature_local", refuse)
    affine_curvature_pose(0.0, 0.0, 0.0, np.zeros(50), np.linspace(1, 100, 50), 0.3)
    assert not calls


def test_arc_pose_is_the_unicycle_zoh_step(rng):
    # The arc/chord closed form exists once: an arc of length s and curvature kappa is the ZOH step
    # of (1) with v = 1, omega = kappa over T = s.
    x0, y0, th0 = rng.normal(size=3)
    for seg in (Arc(0.3, 1.2), Arc(0.05, -4.0), Line(0.7)):
        s = np.linspace(0, seg.length, 7)
        k0, _ = seg.curvature_coefficients
        got = seg.pose(x0, y0, th0, s)
        want = zoh_step(x0, y0, th0, 1.0, k0, s)
        for g, w in zip(got, want):
            assert np.array_equal(g, w)


def test_paths_and_references_delegate_to_the_zoh_step(monkeypatch, line_arc_line_path):
    from toolkit.fleet.references import FleetReferences, RobotReference
    from toolkit.paths.profiles import ProfileLimits, plan_profile

    calls = []
    real = segments.zoh_step
    monkeypatch.setattr(segments, "zoh_step", lambda *a, **k: calls.append(1) or real(*a, **k))
    line_arc_line_path.pose(0.3)
    assert calls
    prof = plan_profile(line_arc_line_path, ProfileLimits(v_max=0.1, omega_max=2.0, a_max=0.1))
    refs = FleetReferences([RobotReference("a", line_arc_line_path, prof)])
    calls.clear()
    refs.state_at(np.array([3.0]))
    assert calls


def test_the_chord_closed_form_appears_only_in_unicycle():
    # sinc(...) outside the controllers (where it is (16)'s sin(theta_e)/theta_e) and the math namespaces.
    import ast

    offenders = []
    for f in (REPO / "toolkit").rglob("*.py"):
        rel = f.relative_to(REPO / "toolkit").as_posix()
        if rel.startswith("controllers/") or rel in (
            "model/ops.py",
            "model/interval.py",
            "model/dual.py",
            "model/unicycle.py",
        ):
            continue
        text = f.read_text()
        prose = set()  # the lines of docstrings: formulas written in words, not code
        for node in ast.walk(ast.parse(text)):
            if (
                isinstance(node, ast.Expr)
                and isinstance(node.value, ast.Constant)
                and isinstance(node.value.value, str)
            ):
                prose |= set(range(node.lineno, node.end_lineno + 1))
        for i, line in enumerate(text.splitlines(), 1):
            code = line.split("#")[0]
            if (
                i not in prose
                and "sinc(" in code
                and not code.strip().startswith(("``", '"', "'"))
                and "``" not in code
            ):
                offenders.append(f"{rel}: {line.strip()}")
    assert not offenders, offenders


def test_zoh_inputs_invert_the_step(rng):
    x, y, th = rng.normal(size=(3, 20))
    v, w, T = rng.uniform(0, 0.2, 20), rng.uniform(-3, 3, 20), rng.uniform(0.01, 1.0, 20)
    x1, y1, th1 = zoh_step(x, y, th, v, w, T)
    v2, w2, _, lateral = zoh_inputs(x, y, th, x1, y1, th1 - th, T)
    assert np.allclose(v2, v, atol=1e-13) and np.allclose(w2, w, atol=1e-13) and np.max(np.abs(lateral)) < 1e-15


SEGS = [Line(0.4), Arc(0.25, -2.0), Clothoid(0.3, 0.0, 5.0), Clothoid(0.5, 4.0, -6.0), Turn(1.3)]


@pytest.mark.parametrize("seg", SEGS, ids=lambda s: type(s).__name__)
def test_protocol_identities(seg):
    assert isinstance(seg, Segment)
    x0, y0, th0 = 0.3, -0.2, 0.7
    assert seg.end_pose(x0, y0, th0) == tuple(float(v) for v in seg.pose(x0, y0, th0, seg.length))
    if seg.length == 0:
        x, y, th = seg.pose(x0, y0, th0, 0.0)
        assert (x, y) == (x0, y0) and th == th0 + seg.spin
        return
    # Heading derivative is the curvature; curvature derivative is dcurvature (central differences, O(h^2)).
    s = np.linspace(0.05, 0.95, 9) * seg.length
    h = 1e-5
    th_p, th_m = seg.pose(x0, y0, th0, s + h)[2], seg.pose(x0, y0, th0, s - h)[2]
    assert np.allclose((th_p - th_m) / (2 * h), seg.curvature(s), atol=1e-8)
    assert np.allclose((seg.curvature(s + h) - seg.curvature(s - h)) / (2 * h), seg.dcurvature(s), atol=1e-6)
    # Unit speed: |d(x, y)/ds| = 1 and along the heading.
    xp, yp, _ = seg.pose(x0, y0, th0, s + h)
    xm, ym, _ = seg.pose(x0, y0, th0, s - h)
    _, _, th = seg.pose(x0, y0, th0, s)
    assert np.allclose((xp - xm) / (2 * h), np.cos(th), atol=1e-8)
    assert np.allclose((yp - ym) / (2 * h), np.sin(th), atol=1e-8)
    # Trimming composes: the rest of the segment from the pose at `head`.
    head = 0.3 * seg.length
    rest = seg.trimmed(head, 0.0)
    xa, ya, tha = seg.pose(x0, y0, th0, head)
    assert np.allclose(rest.end_pose(float(xa), float(ya), float(tha)), seg.end_pose(x0, y0, th0), atol=1e-13)


@pytest.mark.parametrize(
    "item,msg",
    [
        ({"clothoid": {"length": 0.3}}, r"p\.clothoid\.curvature: missing"),
        ({"clothoid": {"length": -1, "curvature": [0, 5]}}, r"p\.clothoid\.length: must be > 0, got -1"),
        ({"clothoid": {"length": 0.3, "curvature": [0]}}, r"p\.clothoid\.curvature: must be \[kappa_start"),
        ({"turn": {"angle": 0}}, r"p\.turn\.angle: must be nonzero, got 0"),
        ({"turn": 90}, r"p\.turn: must be a mapping with angle, got 90"),
        ({"spin": 90}, r"p\.spin: unknown segment kind"),
    ],
)
def test_bad_segments_are_named(item, msg):
    with pytest.raises(PathError, match=msg):
        segment_from_dict("p", item)


def test_a_path_of_turns_alone_is_refused():
    with pytest.raises(PathError, match="at least one line, arc or clothoid"):
        Path((0, 0, 0), [Turn(1.0)])
