"""Packed fleet references agree with each robot's own path and profile."""

import math

import numpy as np
import pytest

from toolkit import Arc, Line, Path, ProfileLimits, plan_profile
from toolkit.references import FleetReferences, RobotReference


@pytest.fixture
def three_robots(line_arc_line_path, paper_limits):
    p2 = Path((1.0, 2.0, 1.0), [Arc(0.3, -math.pi), Line(0.2)])
    p3 = Path((-1.0, 0.5, -2.0), [Line(2.0)])
    robots = []
    for k, p in enumerate((line_arc_line_path, p2, p3)):
        lim = ProfileLimits(v_max=0.1 - 0.02 * k, omega_max=2.0, k_y=11.0, a_max=0.2 + 0.1 * k)
        robots.append(RobotReference(str(k + 1), p, plan_profile(p, lim, grid=200 + 50 * k), start_time=3.0 * k))
    return robots


def test_profile_lookup_matches_each_profile(three_robots, rng):
    refs = FleetReferences(three_robots)
    for _ in range(50):
        tau = rng.uniform(-1.0, 40.0, 3)
        s, v, a = refs.profile_at(np.maximum(tau, 0.0))
        for r, rob in enumerate(three_robots):
            s1, v1, _ = rob.profile.at_time(max(tau[r], 0.0))
            assert abs(s[r] - s1) < 1e-12 and abs(v[r] - v1) < 1e-12


def test_pose_lookup_matches_each_path(three_robots, rng):
    refs = FleetReferences(three_robots)
    for _ in range(50):
        s = rng.uniform(0.0, 1.0, 3) * refs.length
        x, y, th, kappa = refs.pose_and_curvature(s)
        for r, rob in enumerate(three_robots):
            px, py, pth = rob.path.pose(s[r])
            assert max(abs(x[r] - px), abs(y[r] - py), abs(th[r] - pth)) < 1e-13
            assert kappa[r] == rob.path.curvature(s[r])


def test_pose_of_a_time_by_robot_array(three_robots):
    refs = FleetReferences(three_robots)
    S = np.linspace(0, 1, 7)[:, None] * refs.length[None, :]
    x, y, _ = refs.pose(S)
    assert x.shape == (7, 3)
    assert np.allclose(x[-1], [r.path.end_pose[0] for r in three_robots], atol=1e-13)


def test_desired_reference_waits_for_its_start(three_robots):
    rob = three_robots[2]
    s, v, w, x, y, th = rob.desired_at(np.array([0.0, 5.9, 6.0 + 1e-9, 7.0]))
    assert v[0] == 0.0 and v[1] == 0.0 and s[0] == 0.0
    assert v[3] > 0.0
    assert np.all(w == 0.0)  # a straight path: omega_ref = kappa v_ref = 0
