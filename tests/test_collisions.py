"""The collision stage (toolkit/fleet/stages/collisions.py) against closed forms on straight lines.

Two robots on straight lines at constant speeds have ``|p_i(t) - p_j(t)|^2 = a t^2 + 2 b t + c``
exactly, so the entry time into contact solves ``a t^2 + 2 b t + c = D^2`` and the smallest distance
over a sample is the minimum of that parabola. The stage is driven as the fleet loop drives it: at
each sample the true poses, the held rates, the pairs and their distances to collision.
"""

import math

import numpy as np
import pytest

from toolkit.fleet.stages.collisions import ArcCollisions, min_distance_between_samples
from toolkit.model.unicycle import zoh_step

D, T = 0.07, 0.04


def drive(x0, y0, th0, speeds, K, rates=None, names=("a", "b")):
    """Run the stage for K samples from the given poses; ``rates(k) -> v`` overrides the speeds per sample."""
    det = ArcCollisions(names, D, T)
    mem = det.start()
    x, y, th = (np.array(a, dtype=float) for a in (x0, y0, th0))
    i, j = np.array([0]), np.array([1])
    for k in range(K):
        v = np.array(speeds if rates is None else rates(k), dtype=float)
        w = np.zeros(2)
        delta = np.hypot(x[i] - x[j], y[i] - y[j]) - D
        mem = det.detect(mem, k * T, x, y, th, v, w, i, j, delta)
        x, y, th = zoh_step(x, y, th, v, w, T)
    return mem


def entry_time(p, u):
    """First t >= 0 with |p + u t| = D for relative position p and relative velocity u (closed form)."""
    a, b, c = u @ u, p @ u, p @ p - D * D
    return (-b - math.sqrt(b * b - a * c)) / a


def crossing(va, vb, angle, offset=0.0):
    """Robot a along +x from (-0.5, 0), robot b along the direction ``angle`` towards the origin (plus an offset)."""
    ax, ay = -0.5, 0.0
    bx, by = -0.5 * math.cos(angle) * (vb / va), -0.5 * math.sin(angle) * (vb / va) + offset
    return (ax, bx), (ay, by), (0.0, angle), (va, vb)


@pytest.mark.parametrize(
    "va, vb, angle", [(0.1, 0.05, math.pi / 2), (0.03, 0.09, 2.0), (0.08, 0.02, 1.0), (0.06, 0.06, 2.8)]
)
def test_entry_time_of_two_lines_crossing_matches_the_closed_form(va, vb, angle):
    x, y, th, v = crossing(va, vb, angle)
    (best, cols, _) = drive(x, y, th, v, K=int(6.0 / (va * T)))
    assert len(cols) == 1 and cols[0].robots == ("a", "b")
    p = np.array([x[0] - x[1], y[0] - y[1]])
    u = np.array([va - vb * math.cos(angle), -vb * math.sin(angle)])
    assert cols[0].time == pytest.approx(entry_time(p, u), abs=1e-9)


def test_depth_is_positive_and_the_overlap_over_the_first_sample_in_contact():
    va, vb, angle = 0.1, 0.05, math.pi / 2
    x, y, th, v = crossing(va, vb, angle)
    (_, cols, _) = drive(x, y, th, v, K=200)
    p = np.array([x[0] - x[1], y[0] - y[1]])
    u = np.array([va - vb * math.cos(angle), -vb * math.sin(angle)])
    t_in = entry_time(p, u)
    k = math.floor(t_in / T)  # the sample in which contact begins
    # Smallest distance over [k T, (k + 1) T]: the parabola |p + u t|^2 at its vertex, clipped to the sample.
    t_star = min(max(-(p @ u) / (u @ u), k * T), (k + 1) * T)
    d_min = float(np.linalg.norm(p + u * t_star))
    assert cols[0].depth > 0 and cols[0].depth == pytest.approx(D - d_min, abs=1e-12)
    assert cols[0].to_dict()["depth"] > 0


def test_min_distance_between_samples_is_exact_on_lines_inside_the_sample():
    # |p + u t|^2 is a parabola in t, so the refinement through three sub-samples is exact at its vertex.
    x, y, th = np.array([0.0, 0.04]), np.array([0.0, -0.05]), np.array([0.0, math.pi / 2])
    v, w = np.array([0.09, 0.07]), np.zeros(2)
    d, when = min_distance_between_samples(x, y, th, v, w, np.array([0]), np.array([1]), 1.0)
    p, u = np.array([-0.04, 0.05]), np.array([0.09, -0.07])
    t_star = -(p @ u) / (u @ u)
    assert 0 < t_star < 1.0
    assert when[0] == pytest.approx(t_star, abs=1e-12)
    assert d[0] == pytest.approx(np.linalg.norm(p + u * t_star), abs=1e-13)


@pytest.mark.parametrize("mover", [0, 1])
def test_the_candidate_filter_uses_both_speeds(mover):
    # One robot stands still, the other passes it fast, grazing: the overlap (chord about 2.4 mm at 1 m/s)
    # lasts a fraction of one sample. A filter on the standing robot's speed alone never looks at the pair.
    graze, y0 = D - 1e-5, 0.37  # off the axes: every coordinate of both robots counts
    if mover == 0:
        x, y, th, v = (-0.3, 0.0), (y0 + graze, y0), (0.0, 0.0), (1.0, 0.0)
    else:
        x, y, th, v = (0.0, -0.3), (y0, y0 + graze), (0.0, 0.0), (0.0, 1.0)
    (_, cols, _) = drive(x, y, th, v, K=20)
    assert len(cols) == 1
    t_in = 0.3 - math.sqrt(D * D - graze * graze)
    assert cols[0].time == pytest.approx(t_in, abs=1e-9) and 0 < cols[0].depth < 1.1e-5


def test_unequal_speeds_both_moving_head_on():
    # Head-on on one line at 0.09 and 0.01 m/s: the gap closes at 0.1 m/s, contact at (0.5 - D) / 0.1 s.
    (_, cols, _) = drive((0.0, 0.5), (0.0, 0.0), (0.0, math.pi), (0.09, 0.01), K=150)
    assert len(cols) == 1 and cols[0].time == pytest.approx((0.5 - D) / 0.1, abs=1e-9)


def test_a_pair_that_separates_and_touches_again_is_reported_twice():
    # a drives into b, backs off until the pair is apart, and drives in again: two contacts, two entry times.
    def rates(k):
        return (0.05, 0.0) if k < 40 else (-0.05, 0.0) if k < 60 else (0.05, 0.0)

    start = -(D + 0.05)  # gap 0.05 m: contact after 1 s at 0.05 m/s
    (_, cols, _) = drive((start, 0.0), (0.0, 0.0), (0.0, 0.0), None, K=100, rates=rates)
    assert [c.robots for c in cols] == [("a", "b"), ("a", "b")]
    # First contact at t = 1 s; at t = 1.6 s a is 0.03 m in, backs to 0.01 m out at 2.4 s; in again at 2.6 s.
    assert cols[0].time == pytest.approx(1.0, abs=1e-9)
    assert cols[1].time == pytest.approx(2.4 + 0.01 / 0.05, abs=1e-9)


def test_a_contact_that_lasts_is_reported_once():
    (_, cols, _) = drive((-(D + 0.01), 0.0), (0.0, 0.0), (0.0, 0.0), (0.02, 0.0), K=80)
    assert len(cols) == 1 and cols[0].time == pytest.approx(0.5, abs=1e-9)


def test_the_smallest_gap_is_tracked_with_its_pair_and_time():
    # Parallel lanes 3 mm wider than D: never in contact (the gap is within a sample's travel, 4 mm, so the pair
    # is a candidate), the smallest gap is 3 mm at the moment of passing, 4.013 s: between two samples, so the
    # gap and its time come from the refined minimum within the sample.
    (best, cols, _) = drive((-0.2, 0.2013), (0.0, D + 0.003), (0.0, math.pi), (0.05, 0.05), K=200)
    assert cols == () and best[0] == pytest.approx(0.003, abs=1e-12) and best[1] == ("a", "b")
    assert best[2] == pytest.approx(0.4013 / 0.1, abs=1e-9)


def drive_fleet(x, y, th, v, K, names):
    """As :func:`drive`, every pair of ``len(names)`` robots a candidate of the stage."""
    det = ArcCollisions(names, D, T)
    mem = det.start()
    x, y, th, v = (np.array(a, dtype=float) for a in (x, y, th, v))
    i, j = np.triu_indices(len(names), k=1)
    for k in range(K):
        delta = np.hypot(x[i] - x[j], y[i] - y[j]) - D
        mem = det.detect(mem, k * T, x, y, th, v, np.zeros(len(x)), i, j, delta)
        x, y, th = zoh_step(x, y, th, v, np.zeros(len(x)), T)
    return mem


def test_the_smallest_gap_of_several_pairs_names_the_closest_pair():
    # a and b far apart and still; c passes b 2 mm outside contact at 2.013 s: the closest pair is b-c, not the
    # first pair a-b, and its gap is the refined one between samples.
    (best, cols, _) = drive_fleet((-3.0, 0.0, -0.2013), (0.0, 0.0, D + 0.002), (0, 0, 0), (0.0, 0.0, 0.1), 60, "abc")
    assert cols == () and best[1] == ("b", "c") and best[0] == pytest.approx(0.002, abs=1e-12)
    assert best[2] == pytest.approx(2.013, abs=1e-9)
    # Two candidate pairs at once: b passes a 3 mm outside contact, c on the other side 1 mm outside, both at
    # 4.013 s; the closest is the second candidate, a-c (b-c, 2 D + 4 mm apart, is never a candidate).
    (best, cols, _) = drive_fleet(
        (-0.2, 0.2013, 0.2013), (0.0, D + 0.003, -(D + 0.001)), (0.0, math.pi, math.pi), (0.05, 0.05, 0.05), 200, "abc"
    )
    assert cols == () and best[1] == ("a", "c") and best[0] == pytest.approx(0.001, abs=1e-12)
    assert best[2] == pytest.approx(4.013, abs=1e-9)
    # Nobody moves: no pair is a candidate, the smallest distance at a sample decides (c-a here, the last pair).
    (best, _, _) = drive_fleet((0.0, 1.0, 0.0), (0.0, 0.0, 0.3), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 3, "abc")
    assert best[1] == ("a", "c") and best[0] == pytest.approx(0.3 - D, abs=1e-15) and best[2] == 0.0


def test_an_entry_just_after_a_sample_instant():
    # Head-on at a closing speed of 0.1 m/s, the contact begins 10 microseconds after t = 1 s: within the first
    # of the fine sub-samples of the entry search.
    gap = 0.1 * (1.0 + 1e-5)
    (_, cols, _) = drive((0.0, D + gap), (0.0, 0.0), (0.0, math.pi), (0.05, 0.05), K=40)
    assert len(cols) == 1 and cols[0].time == pytest.approx(1.0 + 1e-5, abs=1e-9)


def test_min_distance_of_several_pairs_is_per_pair_and_refined_next_to_the_first_sub_sample():
    # Three pairs in one call; the third has its closest approach at t = 0.16 s, inside the first of the
    # eight sub-samples of 0.125 s (the refinement needs both neighbours: k = 1 is interior).
    x = np.array([0.0, 0.04, 1.0, 1.3, 2.0, 2.0])
    y = np.array([0.0, -0.05, 1.0, 1.0, 2.0, 2.0 + 0.08])
    th = np.array([0.0, math.pi / 2, 0.0, math.pi, 0.0, -math.pi / 2])
    v = np.array([0.09, 0.07, 0.05, 0.1, 0.2, 0.1])
    i, j = np.array([0, 2, 4]), np.array([1, 3, 5])
    d, when = min_distance_between_samples(x, y, th, v, np.zeros(6), i, j, 1.0)
    for k, (a, b) in enumerate(zip(i, j)):
        p = np.array([x[a] - x[b], y[a] - y[b]])
        u = v[a] * np.array([math.cos(th[a]), math.sin(th[a])]) - v[b] * np.array([math.cos(th[b]), math.sin(th[b])])
        t_star = min(max(-(p @ u) / (u @ u), 0.0), 1.0)
        assert when[k] == pytest.approx(t_star, abs=1e-12), k
        assert d[k] == pytest.approx(np.linalg.norm(p + u * t_star), abs=1e-13), k
    assert 0.0625 < when[2] < 0.1875  # nearest sub-sample k = 1


def test_robots_in_contact_at_the_first_sample_collide_at_its_start():
    (_, cols, _) = drive((0.3, 0.3 + 0.05), (-0.2, -0.2), (0.0, 0.0), (0.01, 0.0), K=5)
    assert len(cols) == 1 and cols[0].time == 0.0 and cols[0].depth == pytest.approx(D - 0.05 + 0.01 * T, abs=1e-12)


def test_no_pairs_leave_the_memory_as_it_started():
    det = ArcCollisions(("a", "b"), D, T)
    mem = det.start()
    assert mem == ((math.inf, (), 0.0), (), frozenset())
    e = np.array([], dtype=int)
    assert det.detect(mem, 1.0, *(np.zeros(2),) * 5, e, e, np.zeros(0)) == mem


def test_a_collision_as_data():
    from toolkit.fleet.stages.collisions import Collision

    c = Collision(("a", "b"), 1.23456789, 0.0012345678912)
    assert c.to_dict() == {"robots": ["a", "b"], "time": 1.234568, "depth": 0.001234568}
