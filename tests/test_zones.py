"""Conflict zones and the moving hold point (toolkit/fleet/planning/zones.py), checked against the geometry itself."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from toolkit.fleet.planning import planned
from toolkit.fleet.planning.zones import conflict_zones, moving_hold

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


# ---------------------------------------------------------------- the zones against their definition, exactly


def _fleet(paths):
    """The three attributes conflict_zones reads of a FleetReferences (n, length, robots[r].path)."""
    from types import SimpleNamespace

    return SimpleNamespace(
        n=len(paths),
        length=np.array([p.length for p in paths]),
        robots=[SimpleNamespace(path=p) for p in paths],
    )


def _hairpin(x0, y0, leg, radius):
    """Up ``leg`` metres, a right half turn of ``radius``, down ``leg`` metres: two legs 2 radius apart."""
    from toolkit import Arc, Line, Path

    return Path((x0, y0, math.pi / 2), [Line(leg), Arc(radius, -math.pi), Line(leg)])


def _mixed_fleet():
    """Five paths: a long line; a wide hairpin crossing it twice (two zones of one pair); a narrow hairpin whose
    two legs one crossing of the line meets (one zone, two runs on the hairpin); a line through both hairpins; a
    path shorter than one sampling step."""
    from toolkit import Line, Path

    return _fleet(
        [
            Path((-1.0, 0.0, 0.0), [Line(2.0)]),
            _hairpin(-0.4, -0.4, 0.8, 0.2),
            _hairpin(0.6, -0.3, 0.6, 0.06),
            Path((-0.9, 0.25, -0.1), [Line(1.9)]),
            Path((-0.2, 0.06, math.pi / 2), [Line(0.004)]),
        ]
    )


def _zones_by_definition(refs, diameter, rho, clearance, h):
    """The zones of the module docstring, built independently: every pair's full distance matrix between uniform
    samples, 'close' meaning closer than R_ij; zones are the connected components of the graph whose edges are
    the close pairs and the consecutive close samples of one path."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n_steps = [max(math.ceil(L / h), 1) for L in refs.length]
    steps = [L / N for L, N in zip(refs.length, n_steps)]
    pts = []
    for r in range(refs.n):
        x, y, _ = refs.robots[r].path.pose(np.arange(n_steps[r] + 1) * steps[r])
        pts.append((x, y))
    hh = max(steps)
    far = 2**62
    out = []
    for i in range(refs.n):
        for j in range(i + 1, refs.n):
            R = diameter + 2 * hh + clearance + rho[i] + rho[j]
            d = np.hypot(pts[i][0][:, None] - pts[j][0][None, :], pts[i][1][:, None] - pts[j][1][None, :])
            close = d < R
            if not close.any():
                continue
            ni, nj = close.shape
            ci, cj = np.nonzero(close)
            ki, kj = close.any(axis=1), close.any(axis=0)
            ri = np.flatnonzero(ki[:-1] & ki[1:])
            rj = np.flatnonzero(kj[:-1] & kj[1:])
            src = np.concatenate([ci, ri, ni + rj])
            dst = np.concatenate([ni + cj, ri + 1, ni + rj + 1])
            g = coo_matrix((np.ones(len(src)), (src, dst)), shape=(ni + nj, ni + nj))
            _, label = connected_components(g, directed=False)
            for comp in np.unique(label[ci]):
                sel = label[ci] == comp
                zi, zj = ci[sel], cj[sel]
                lo_i, hi_i, lo_j, hi_j = zi.min(), zi.max(), zj.min(), zj.max()
                near_i = [min([b for a, b in zip(zi, zj) if a == u], default=far) for u in range(lo_i, hi_i + 1)]
                near_j = [min([a for a, b in zip(zi, zj) if b == u], default=far) for u in range(lo_j, hi_j + 1)]
                out.append(
                    dict(
                        i=i, j=j, reach=R, k_i=lo_i, k_j=lo_j, h_i=steps[i], h_j=steps[j],
                        a_i=(lo_i - 1) * steps[i], b_i=min((hi_i + 1) * steps[i], refs.length[i]),
                        a_j=(lo_j - 1) * steps[j], b_j=min((hi_j + 1) * steps[j], refs.length[j]),
                        near_i=near_i, near_j=near_j,
                    )
                )  # fmt: skip
    return sorted(out, key=lambda z: (z["i"], z["j"], z["a_i"]))


def test_conflict_zones_are_the_components_of_the_close_sample_pairs():
    refs = _mixed_fleet()
    rho = np.array([0.02, 0.035, 0.01, 0.025, 0.015])
    got = conflict_zones(refs, D, rho, clearance=0.006, h=H)
    want = _zones_by_definition(refs, D, rho, 0.006, H)
    assert [(z.i, z.j) for z in got] == [(w["i"], w["j"]) for w in want]
    # the fleet exercises what it is built for: a pair with two zones, a zone with two runs, the short path
    assert sum((z.i, z.j) == (0, 1) for z in got) == 2
    assert any(z.i == 0 and z.j == 2 and np.any(np.asarray(z.near_j) == 2**62) for z in got)
    assert any(z.j == 4 for z in got)
    for z, w in zip(got, want):
        for key in ("reach", "a_i", "b_i", "a_j", "b_j", "h_i", "h_j"):
            assert getattr(z, key) == pytest.approx(w[key], abs=1e-12), key
        assert (z.k_i, z.k_j) == (w["k_i"], w["k_j"])
        assert np.asarray(z.near_i).tolist() == w["near_i"]
        assert np.asarray(z.near_j).tolist() == w["near_j"]


def test_hold_point_and_exit_are_the_samples_just_outside_the_zone():
    """a is the last sample not within R of the other path and a + h is within R of it; b the same from the other
    side (unless it is the path's end)."""
    refs = _mixed_fleet()
    rho = np.array([0.02, 0.035, 0.01, 0.025, 0.015])
    zs = conflict_zones(refs, D, rho, clearance=0.006, h=H)

    def gap(r, s, o):  # distance of robot r's point at s to the samples of robot o's path
        n_o = max(math.ceil(refs.length[o] / H), 1)
        return float(np.min(_dist(refs, r, s, o, np.arange(n_o + 1) * (refs.length[o] / n_o))))

    starts = 0
    for z in zs:
        for r, o, a, b, h in ((z.i, z.j, z.a_i, z.b_i, z.h_i), (z.j, z.i, z.a_j, z.b_j, z.h_j)):
            assert gap(r, a + h, o) < z.reach
            if a >= 0:
                assert gap(r, a, o) >= z.reach
            else:
                assert a == pytest.approx(-h, abs=1e-15)  # starts inside: one step before the start
                starts += 1
            if b < refs.length[r] - 1e-12:
                assert gap(r, b, o) >= z.reach and gap(r, b - h, o) < z.reach
    assert starts >= 1  # the short path starts (and ends) inside its zone


def test_close_means_strictly_closer_than_the_reach():
    """Two parallel lines exactly R apart (all numbers dyadic, so exact) make no zone; an ulp closer, one zone.

    The second line reaches 0.5 m past both ends of the first, so that no depot is within reach of the other's
    depot (that would cap the reach: tests/test_zones.py::test_depots_closer_than_the_reach_cap_it)."""
    from toolkit import Line, Path

    d, h, c, rho = 0.0625, 0.015625, 0.0078125, np.array([0.03125, 0.015625])
    reach = d + 2 * h + c + rho.sum()
    for offset, count in ((reach, 0), (np.nextafter(reach, 0.0), 1)):
        refs = _fleet([Path((0.0, 0.0, 0.0), [Line(1.0)]), Path((-0.5, offset, 0.0), [Line(2.0)])])
        zs = conflict_zones(refs, d, rho, clearance=c, h=h)
        assert len(zs) == count
        if count:
            assert zs[0].reach == reach and zs[0].a_i == -h and zs[0].b_i == 1.0


def test_depots_closer_than_the_reach_cap_it():
    """Starts (or ends) closer than R cap the pair's reach at their distance - h - 1 mm, down to D + h + c."""
    from toolkit import Line, Path
    from toolkit.fleet.planning.zones import depot_caps

    D, h, c, rho = 0.07, 0.01, 0.006, np.array([0.008, 0.008])
    reach = D + 2 * h + c + rho.sum()  # 0.112
    # Side by side, 0.1 m apart, both ways parallel: capped at 0.089 < 0.1, so the pair has no zone at all.
    refs = _fleet([Path((0.0, 0.0, 0.0), [Line(1.0)]), Path((0.0, 0.1, 0.0), [Line(1.0)])])
    caps = depot_caps(refs, D, rho, c, h)
    assert caps == {1: pytest.approx(0.1 - h - 0.001, abs=1e-12)}
    assert conflict_zones(refs, D, rho, clearance=c, h=h) == ()
    # A convoy: B 0.1 m behind A on A's lane, both 1 m long. Capped at 0.089: A starts inside (B drives
    # through A's start), B ends inside (A drives through B's end), neither starts nor ends inside the other.
    refs = _fleet([Path((0.0, 0.0, 0.0), [Line(1.0)]), Path((-0.1, 0.0, 0.0), [Line(1.0)])])
    (z,) = conflict_zones(refs, D, rho, clearance=c, h=h)
    assert z.reach == pytest.approx(0.089, abs=1e-12) and 0.089 < reach
    assert z.a_i < 0 and z.b_i < 1.0 and z.a_j >= 0 and z.b_j == 1.0
    # Depots closer than D + h + c (= 0.086) keep the full reach: both robots start inside (a conflict).
    refs = _fleet([Path((0.0, 0.0, 0.0), [Line(1.0)]), Path((-0.09, 0.0, 0.0), [Line(1.0)])])
    assert depot_caps(refs, D, rho, c, h) == {}
    (z,) = conflict_zones(refs, D, rho, clearance=c, h=h)
    assert z.reach == pytest.approx(reach) and z.a_i < 0 and z.a_j < 0


def test_runs_are_the_maximal_runs_of_consecutive_integers():
    from toolkit.fleet.planning.zones import _runs

    starts, ends = _runs(np.array([1, 2, 4, 5, 6, 9, 11]))
    assert starts.tolist() == [1, 4, 9, 11] and ends.tolist() == [2, 6, 9, 11]


def test_reach_clearance_and_hold_point_closed_forms():
    from toolkit.fleet.planning.zones import hold_point, zone_clearance, zone_reach

    # c = max v T + 2 mm: the fastest reference's advance over one sample, plus 2 mm
    assert zone_clearance(np.array([0.05, 0.12, 0.08]), 0.04) == pytest.approx(0.12 * 0.04 + 0.002, abs=1e-15)
    assert zone_clearance(np.array([0.1]), 0.0) == pytest.approx(0.002, abs=1e-15)
    assert zone_reach(0.07, 0.01, 0.006) == pytest.approx(0.07 + 0.02 + 0.006, abs=1e-15)
    assert hold_point(0, 0.01) == pytest.approx(-0.01, abs=1e-15)
    assert hold_point(7, 0.01) == pytest.approx(0.06, abs=1e-15)
