"""Conflict zones and the moving hold point (toolkit/fleet/zones.py), checked against the geometry itself."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from toolkit.fleet import planned
from toolkit.fleet.zones import conflict_zones, moving_hold

D, H = 0.07, 0.01


def _two_lanes(angle_deg, shift=0.0):
    """Two straight lanes of 1.6 m crossing at the origin (plus ``shift`` along x for the second)."""
    from toolkit.scenarios.schema import scenario_from_dict

    a = math.radians(angle_deg)
    robots = [
        {"name": "A", "path": {"start": [-0.8, 0.0, 0.0], "segments": [{"line": 1.6}]}, "profile": {"constant": 0.08}},
        {
            "name": "B",
            "path": {"start": [-0.8 * math.cos(a) + shift, -0.8 * math.sin(a), angle_deg], "segments": [{"line": 1.6}]},
            "profile": {"constant": 0.08},
        },
    ]
    d = {
        "name": "lanes",
        "robot": {"diameter": D, "v_max": 0.1, "omega_max": 2.0},
        "sample_time": 0.04,
        "duration": 40.0,
        "coordination": {"enabled": True, "method": "planned"},
        "robots": robots,
    }
    return scenario_from_dict(d, source="lanes").setup().references


@pytest.fixture(params=[90.0, 60.0, 30.0, 150.0])
def crossing_zone(request):
    refs = _two_lanes(request.param)
    rho = np.array([0.02, 0.03])
    zs = conflict_zones(refs, D, rho, clearance=0.006, h=H)
    assert len(zs) == 1
    return refs, zs[0]


def _dist(refs, r, s, o, so):
    x, y, _ = refs.robots[r].path.pose(np.atleast_1d(s))
    xo, yo, _ = refs.robots[o].path.pose(np.atleast_1d(so))
    return np.hypot(x[:, None] - xo[None, :], y[:, None] - yo[None, :])


@pytest.mark.parametrize("slope", [1.0, 0.4])
def test_moving_hold_is_a_nondecreasing_minorant_with_the_slope(crossing_zone, slope):
    refs, z = crossing_zone
    for hi in (z.i, z.j):
        s0, step, nodes = moving_hold(z, hi, slope)
        a_lo = z.a_j if hi == z.i else z.a_i
        assert nodes[0] == a_lo and nodes[1] == a_lo  # before and at the start of hi's stretch: the fixed hold point
        assert np.all(np.diff(nodes) >= 0)
        assert np.all(np.diff(nodes) <= slope * step + 1e-12)


def test_a_robot_behind_the_moving_hold_keeps_the_reach_from_every_later_position_of_hi(crossing_zone):
    """The hold point's promise, by brute force: lo anywhere up to H(s_hi) is >= R - h from hi at s_hi or later."""
    refs, z = crossing_zone
    for hi in (z.i, z.j):
        lo = z.j if hi == z.i else z.i
        s0, step, nodes = moving_hold(z, hi, 1.0)
        s_hi = np.linspace(max(s0 - 0.05, 0.0), min(s0 + step * (len(nodes) + 2), refs.length[hi]), 157)
        Hs = np.interp(s_hi, s0 + step * np.arange(len(nodes)), nodes)
        later = np.linspace(0.0, float(refs.length[hi]), 1601)
        for sh, hv in zip(s_hi, Hs):
            if hv < 0:
                continue
            s_lo = np.linspace(max(hv - 0.3, 0.0), hv, 31)
            fut = later[later >= sh]
            assert float(np.min(_dist(refs, lo, s_lo, hi, fut))) >= z.reach - H - 1e-9


@pytest.mark.parametrize("angle, gain", [(90.0, 0.05), (60.0, 0.1), (30.0, 0.2)])
def test_the_moving_hold_advances_behind_a_robot_that_leaves(angle, gain):
    """Behind a hi that leaves a crossing at <= 90 degrees, lo's hold point advances by hi's exit (else nothing was
    gained over the fixed hold point); the shallower the crossing, the further (lo follows hi out of it)."""
    refs = _two_lanes(angle)
    (z,) = conflict_zones(refs, D, np.array([0.02, 0.03]), clearance=0.006, h=H)
    s0, step, nodes = moving_hold(z, z.i, 1.0)
    assert nodes[-1] > z.a_j + gain


def test_penalty_brake_bounds_the_braking_of_the_penalty():
    """max_x gamma delta_gamma(x) delta_gamma'(x) of (12), by an independent optimiser, is below PENALTY_BRAKE."""

    def neg(u):  # gamma = 1
        return -(u - math.sin(2 * math.pi * u) / (2 * math.pi)) * (1 - math.cos(2 * math.pi * u))

    r = minimize_scalar(neg, bounds=(0.0, 1.0), method="bounded", options={"xatol": 1e-12})
    assert -r.fun <= planned.PENALTY_BRAKE < -r.fun + 1e-4
    assert abs(r.x - 0.6166) < 1e-3
