"""Coordination (Section IV): distances (29), the penalty (31) on the lower priority, the rules."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit.fleet.stages.coordination import (
    NeighbourList,
    RulePriorities,
    coordination_penalty,
    distances_to_collision,
    pair_count,
    rule_lower,
)
from toolkit.model.shaping import penalty


def test_number_of_distances_is_the_binomial_coefficient_28():
    for n in (2, 3, 4, 10):
        x = np.arange(n, dtype=float)
        assert len(distances_to_collision(x, 0 * x, 0.07)) == pair_count(n) == math.comb(n, 2)


def test_distance_to_collision_subtracts_the_diameter():
    d = distances_to_collision(np.array([0.0, 0.3]), np.array([0.0, 0.4]), 0.07)
    assert abs(d[0] - 0.43) < 1e-15


def test_only_the_lower_priority_robot_is_penalised():
    x, y = np.array([0.0, 0.1, 5.0]), np.array([0.0, 0.0, 0.0])
    i, j = np.array([0]), np.array([1])
    factor, delta = coordination_penalty(x, y, 0.07, 0.1, i, j, lower=np.array([1]), n=3)
    assert factor[0] == 1.0 and factor[2] == 1.0
    assert factor[1] == pytest.approx(float(penalty(0.03, 0.1)))


def test_penalty_is_a_product_over_all_higher_robots():
    # Robot 0 has two higher-priority neighbours: its factor is the product of both deltas (31).
    x, y = np.array([0.0, 0.12, -0.13]), np.zeros(3)
    i, j = np.array([0, 0, 1]), np.array([1, 2, 2])
    lower = np.array([0, 0, 2])
    factor, delta = coordination_penalty(x, y, 0.07, 0.1, i, j, lower, 3)
    assert factor[0] == pytest.approx(float(penalty(delta[0], 0.1) * penalty(delta[1], 0.1)), rel=1e-15)
    assert factor[1] == 1.0 and factor[2] == 1.0  # the 1-2 pair is out of reach


@settings(max_examples=30, deadline=None, derandomize=True)
@given(st.integers(70, 400), st.integers(0, 10**6))
def test_neighbour_list_finds_every_pair_in_reach(n, seed):
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, 6, n), rng.uniform(0, 6, n)
    nb = NeighbourList(reach=0.3, skin=0.1)
    for step in range(5):
        i, j = nb.update(x, y)
        got = set(zip(i.tolist(), j.tolist()))
        d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
        want = {(a, b) for a, b in zip(*np.nonzero(np.triu(d < 0.3, k=1)))}
        assert want <= got
        x, y = x + rng.uniform(-0.02, 0.02, n), y + rng.uniform(-0.02, 0.02, n)


def rules(n=2):
    return RulePriorities(tuple(str(k + 1) for k in range(n)), lane_width=0.07)


def test_rule_no_overtaking_follower_yields():
    r = rules()
    x, y, th = np.array([0.0, 0.15]), np.array([0.0, 0.01]), np.array([0.0, 0.05])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([5.0, 1.0]), 0.0)
    assert lower[0] == 0  # robot 1 is behind robot 2 on the same lane
    assert r.decisions[-1][3] == "no overtaking"


def test_rule_from_the_right_goes_first():
    r = rules()
    # Robot 1 heads north at the origin; robot 2 comes from the east heading west: it is on robot 1's right.
    x, y, th = np.array([0.0, 0.12]), np.array([0.0, 0.1]), np.array([math.pi / 2, math.pi])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([1.0, 9.0]), 0.0)
    assert lower[0] == 0 and r.decisions[-1][3] == "from the right"


def test_rule_shorter_remaining_distance_breaks_head_on():
    r = rules()
    x, y, th = np.array([0.0, 0.15]), np.array([0.0, 0.02]), np.array([0.0, math.pi])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([3.0, 1.0]), 0.0)
    assert lower[0] == 0 and r.decisions[-1][3] == "shorter remaining"


def test_rule_decision_is_latched_for_the_encounter():
    r = rules()
    i, j = np.array([0]), np.array([1])
    x, y = np.array([0.0, 0.15]), np.array([0.0, 0.02])
    first = r.lower_of(i, j, x, y, np.array([0.0, math.pi]), np.array([3.0, 1.0]), 0.0)
    again = r.lower_of(i, j, x, y, np.array([0.0, math.pi]), np.array([1.0, 3.0]), 0.04)
    assert first[0] == again[0] and len(r.decisions) == 1
    r.lower_of(i[:0], j[:0], x, y, np.zeros(2), np.ones(2), 0.08)  # the pair leaves reach
    later = r.lower_of(i, j, x, y, np.array([0.0, math.pi]), np.array([1.0, 3.0]), 0.12)
    assert later[0] == 1 and len(r.decisions) == 2


def test_a_tie_is_broken_by_file_order_and_recorded():
    r = rules()
    x, y, th = np.array([0.0, 0.15]), np.array([0.0, 0.02]), np.array([0.0, math.pi])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([2.0, 2.0]), 1.0)
    assert lower[0] == 1 and r.decisions[-1] == (1.0, "2", "1", "tie broken by file order")


def test_an_explicit_tie_break_reverses_the_tie():
    r = RulePriorities(("1", "2"), lane_width=0.07, tie_break=("2", "1"))
    x, y, th = np.array([0.0, 0.15]), np.array([0.0, 0.02]), np.array([0.0, math.pi])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([2.0, 2.0]), 1.0)
    assert lower[0] == 0 and r.decisions[-1][3] == "tie broken by tie_break"


@pytest.mark.parametrize(
    "remaining, lower_expected, rule",
    [
        ((0.0, 3.0), 1, "finished robot is an obstacle"),
        ((3.0, 0.0), 0, "finished robot is an obstacle"),
    ],
)
def test_finished_robots_are_obstacles_not_competitors(remaining, lower_expected, rule):
    # Same lane, robot 2 ahead: "no overtaking" would make robot 1 yield; a finished robot overrides it.
    r = rules()
    x, y, th = np.array([0.0, 0.12]), np.array([0.0, 0.0]), np.array([0.0, 0.0])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array(remaining), 2.0)
    assert lower[0] == lower_expected and r.decisions[-1][3] == rule


@settings(max_examples=15, deadline=None, derandomize=True)
@given(st.lists(st.floats(-0.02, 0.02), min_size=20, max_size=60), st.integers(0, 10**6))
def test_noise_around_gamma_cannot_re_rank_a_pair(noise, seed):
    # A pair jitters around Delta = gamma with pose noise up to 2 cm, and the rule inputs flip every sample:
    # with hysteresis gamma / 2 the encounter never ends, so exactly one decision is made.
    rng = np.random.default_rng(seed)
    r = rules()
    D, gamma = 0.07, 0.1
    i, j = np.array([0]), np.array([1])
    after = []
    for k, e in enumerate(noise):
        gap = D + gamma + e
        x, y = np.array([0.0, gap]), np.array([0.0, 0.0])
        th = np.array([0.0, math.pi])
        remaining = np.array([1.0, 2.0]) if rng.random() < 0.5 else np.array([2.0, 1.0])
        lo = int(rule_lower(r, i, j, x, y, th, remaining, 0.04 * k, D, gamma)[0])
        if r.decisions:
            after.append(lo)
    engaged = any((D + gamma + e) - D < gamma for e in noise)  # the distance (29) as the code rounds it
    assert len(r.decisions) == (1 if engaged else 0)
    if engaged:
        decided = r.decisions[0][1]
        assert all(r.names[lo] == decided for lo in after)


def test_an_encounter_ends_beyond_the_hysteresis():
    r = rules()
    i, j = np.array([0]), np.array([1])
    th = np.array([0.0, math.pi])
    for gap, rem in ((0.15, (3.0, 1.0)), (0.2, (1.0, 3.0)), (0.3, (1.0, 3.0)), (0.15, (1.0, 3.0))):
        rule_lower(r, i, j, np.array([0.0, gap]), np.zeros(2), th, np.array(rem), 0.0, 0.07, 0.1)
    # Entered at 0.15 (Delta 0.08), kept at 0.2 (Delta 0.13 < 0.15), released at 0.3, decided again at 0.15.
    assert [d[1] for d in r.decisions] == ["1", "2"]


def test_two_finished_robots_are_not_ranked_and_do_not_raise():
    r = rules()
    x, y, th = np.array([0.0, 0.12]), np.array([0.0, 0.0]), np.array([0.0, 0.0])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([0.0, 0.0]), 2.0)
    assert lower[0] in (0, 1) and r.decisions == []


# ---------------------------------------------------------------- 22.6: lane rules and the Verlet list, pinned
def _decide(xj, yj, thj, rem_i=0.5, rem_j=1.0):
    """Robot 0 at the origin heading east, robot 1 at (xj, yj) heading thj: (lower robot, rule)."""
    from toolkit.fleet.stages.coordination import RulePriorities

    rules = RulePriorities(("a", "b"), lane_width=0.07)
    i, j = np.array([0]), np.array([1])
    x, y, th = np.array([0.0, xj]), np.array([0.0, yj]), np.array([0.0, thj])
    lower = rules.lower_of(i, j, x, y, th, np.array([rem_i, rem_j]), 0.0)
    return int(lower[0]), rules.decisions[-1][3]


def test_a_follower_on_the_same_lane_yields_to_the_robot_ahead():
    # b is 5 cm ahead on a's lane: a (behind) yields, although a has less to go (that rule would pick b).
    assert _decide(0.05, 0.0, 0.0) == (0, "no overtaking")


def test_a_head_on_pair_is_not_one_lane():
    # Same line, opposite headings: not "the leader first" (which would make a, the one behind b's front, yield);
    # no robot comes from the right of the other, so the shorter remaining path goes first: b yields.
    assert _decide(0.05, 0.0, math.pi) == (1, "shorter remaining")


@pytest.mark.parametrize("deg, same", [(25.0, True), (29.0, True), (31.0, False), (35.0, False)])
def test_the_same_lane_angle_is_30_degrees(deg, same):
    lower, rule = _decide(0.05, 0.0, math.radians(deg))
    assert (rule == "no overtaking") is same


@pytest.mark.parametrize("lateral, same", [(0.06, True), (0.069, True), (0.071, False), (0.08, False)])
def test_the_lane_width_is_D(lateral, same):
    # Parallel headings, b ahead and to the left: the same lane (a yields) below D, else a crossing where a
    # comes from b's right, so b yields.
    lower, rule = _decide(0.05, lateral, 0.0)
    assert (lower, rule == "no overtaking") == ((0, True) if same else (1, False))


def test_planned_head_on_stretch_is_not_decided_as_one_lane():
    from pathlib import Path as FsPath

    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.safety import plan_for

    sc = load_scenario(str(FsPath(__file__).parent / "data" / "redteam_planned" / "02_headon_shared_stretch.yaml"))
    p = plan_for(sc.setup())
    assert p.decisions and all("no overtaking" not in d.rule for d in p.decisions)


def _brute_pairs(x, y, reach):
    i, j = np.triu_indices(len(x), k=1)
    keep = np.hypot(x[i] - x[j], y[i] - y[j]) < reach
    return set(zip(i[keep].tolist(), j[keep].tolist()))


def test_the_verlet_list_rebuilds_and_always_equals_the_brute_force_pairs():
    rng = np.random.default_rng(7)
    n, reach, skin = 120, 0.1, 0.04
    nb = NeighbourList(reach, skin, brute_force_below=0)  # always the pair search (never all pairs)
    x, y = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
    # Each robot moves 0.0095 per step (just below skin / 4), straight, bouncing off the walls: pairs approach
    # at up to skin / 2 per step, so a list that waits for a displacement of skin (not skin / 2) misses pairs.
    ang = rng.uniform(0, 2 * np.pi, n)
    vx, vy = 0.0095 * np.cos(ang), 0.0095 * np.sin(ang)
    for _ in range(400):
        i, j = nb.update(x, y)
        cand = set(zip(i.tolist(), j.tolist()))
        near = {(a, b) for a, b in cand if math.hypot(x[a] - x[b], y[a] - y[b]) < reach}
        assert near == _brute_pairs(x, y, reach)
        x, y = x + vx, y + vy
        vx = np.where((x < 0) | (x > 1), -vx, vx)
        vy = np.where((y < 0) | (y > 1), -vy, vy)
    assert nb.rebuilds > 50  # robots moved far: the list was rebuilt many times


def test_the_compiled_grid_and_the_tree_give_one_sorted_list():
    """``update(x, y, find_pairs)`` (the kernel's grid) and the kd-tree: the same pairs, sorted by (i, j), as intp."""
    from toolkit.fleet.kernel.grid import grid_pairs

    rng = np.random.default_rng(11)
    n, reach, skin = 150, 0.08, 0.04
    x, y = rng.uniform(0, 1, n), rng.uniform(0, 1.5, n)  # a non-square field: x and y are not interchangeable
    grid = NeighbourList(reach, skin, brute_force_below=0).update(x, y, grid_pairs)
    tree = NeighbourList(reach, skin, brute_force_below=0).update(x, y)
    want = sorted(_brute_pairs(x, y, reach + skin))
    assert len(want) > 20
    for i, j in (grid, tree):
        assert i.dtype == j.dtype == np.intp
        assert list(zip(i.tolist(), j.tolist())) == want  # every pair within reach + skin, in (i, j) order


def test_robots_abreast_on_one_lane_are_a_tie_whatever_their_order():
    # a and b side by side (b 5 cm to a's left, both heading east): neither is ahead, so the tie-break decides,
    # and the same robot (b, last in the tie-break) yields whichever of the two is called i.
    from toolkit.fleet.stages.coordination import RulePriorities

    def decide(order):
        i, j = order
        r = RulePriorities((i, j), lane_width=0.07)
        p = {"a": (0.0, 0.0), "b": (0.0, 0.05)}
        x, y = np.array([p[i][0], p[j][0]]), np.array([p[i][1], p[j][1]])
        ranked = RulePriorities((i, j), lane_width=0.07, tie_break=("a", "b"))
        ranked.lower_of(np.array([0]), np.array([1]), x, y, np.zeros(2), np.array([1.0, 2.0]), 0.0)
        r.lower_of(np.array([0]), np.array([1]), x, y, np.zeros(2), np.array([1.0, 2.0]), 0.0)
        return r.decisions[-1][1:], ranked.decisions[-1][1:]

    plain, ranked = decide(("a", "b"))
    assert plain == ("b", "a", "tie broken by file order") and ranked == ("b", "a", "tie broken by tie_break")
    # swapped: the explicit tie-break still picks b; the file order (only ever asked in a tie) now picks a
    assert decide(("b", "a")) == (("a", "b", "tie broken by file order"), ("b", "a", "tie broken by tie_break"))
    # a hair ahead is no longer abreast: the one behind yields
    assert _decide(1e-12, 0.05, 0.0) == (0, "no overtaking") and _decide(-1e-12, 0.05, 0.0) == (1, "no overtaking")


def test_sorted_membership_is_isin():
    """The binary-search membership the rules use every step equals np.isin on random sorted key sets."""
    from toolkit.fleet.stages.coordination import _member

    rng = np.random.default_rng(7)
    for size in (0, 1, 5, 40):
        table = np.unique(rng.integers(0, 60, size)).astype(np.int64)
        keys = rng.integers(-3, 65, 50).astype(np.int64)
        assert np.array_equal(_member(keys, table), np.isin(keys, table))


# ---------------------------------------------------------------- the Verlet rebuild threshold, exactly at skin / 2
def test_the_list_is_rebuilt_exactly_when_a_robot_has_moved_skin_over_2():
    # skin / 2 = 5/16 and a (3/16, 4/16) step is 5/16 long: all values dyadic, so the comparison is exact.
    nb = NeighbourList(reach=1.0, skin=0.625, brute_force_below=0)
    x, y = np.array([0.0, 4.0, 8.0]), np.array([0.0, 0.0, 0.0])
    nb.update(x, y)
    assert nb.rebuilds == 1
    step = np.array([0.0, 0.1875, 0.0]), np.array([0.0, 0.25, 0.0])  # only robot 1 (not the first) moves
    below = np.nextafter(0.25, 0.0)
    nb.update(x + step[0], y + np.array([0.0, below, 0.0]))  # just under 5/16: the list is still valid
    assert nb.rebuilds == 1
    nb.update(x + step[0], y)  # 3/16 alone (the x part): no rebuild either
    assert nb.rebuilds == 1
    nb.update(x + step[0], y + step[1])  # exactly 5/16: a pair may have closed by skin, rebuild
    assert nb.rebuilds == 2
    # the anchor moved with the rebuild: the same positions again are 0 away from it
    nb.update(x + step[0], y + step[1])
    assert nb.rebuilds == 2


def test_a_robot_that_moves_far_is_listed_once_within_reach():
    # Robot 1 approaches robot 0 from beyond reach + skin in steps of skin / 4: each pair inside reach is listed
    # at every step (the invariant of the Verlet list), and the list is rebuilt every second step.
    reach, skin = 0.5, 0.2
    nb = NeighbourList(reach, skin, brute_force_below=0)
    y = np.zeros(2)
    rebuilt_at = []
    for k in range(12):
        x = np.array([0.0, 1.0 - k * skin / 4])
        before = nb.rebuilds
        i, j = nb.update(x, y)
        if nb.rebuilds > before:
            rebuilt_at.append(k)
        if abs(x[1] - x[0]) < reach:
            assert (0, 1) in set(zip(i.tolist(), j.tolist())), k
        assert i.dtype == np.intp and j.dtype == np.intp
    # displacement since the last anchor reaches skin / 2 every second step (k * skin / 4, float rounding aside)
    assert rebuilt_at[0] == 0 and len(rebuilt_at) >= 5
    assert all(b - a <= 3 for a, b in zip(rebuilt_at, rebuilt_at[1:]))


def test_positions_updated_in_place_still_trigger_the_rebuild():
    # The loop may move robots in place: the list must compare with a copy of the old positions.
    nb = NeighbourList(reach=0.3, skin=0.1, brute_force_below=0)
    x, y = np.array([0.0, 2.0]), np.array([0.0, 0.0])
    i, j = nb.update(x, y)
    assert len(i) == len(j) == 0 and nb.rebuilds == 1  # no pair within reach + skin: both lists empty
    x += np.array([1.85, 0.0])  # robot 0 ends 0.15 from robot 1
    i, j = nb.update(x, y)
    assert nb.rebuilds == 2 and list(zip(i.tolist(), j.tolist())) == [(0, 1)]


def test_below_the_brute_force_size_every_pair_is_a_candidate_without_a_tree():
    rng = np.random.default_rng(3)
    for n, brute in ((5, 6), (6, 6)):
        nb = NeighbourList(reach=0.01, skin=0.01, brute_force_below=brute)
        x, y = rng.uniform(0, 10, n), rng.uniform(0, 10, n)  # all pairs far apart
        for k in range(2):
            i, j = nb.update(x, y)
            if n < brute:  # every pair, once, and the tree is never built
                assert sorted(zip(i.tolist(), j.tolist())) == [(a, b) for a in range(n) for b in range(a + 1, n)]
                assert nb.rebuilds == 0
            else:  # n = brute: the tree, which finds no pair within 0.02, rebuilt after the 1 m move
                assert len(i) == 0 and nb.rebuilds == k + 1
            x = x + 1.0


# ---------------------------------------------------------------- rules: an independent oracle and invariances
def _oracle(p, th, rem, lane_angle, lane_width):
    """Rules (i)-(iii) of Section IV from angles and complex numbers (not the code's dot products).

    Returns (lower, rule) or None when the pair is within 1e-6 of a threshold (the rules flip there)."""
    pi_, pj = complex(*p[0]), complex(*p[1])
    hi, hj = np.exp(1j * th[0]), np.exp(1j * th[1])
    rel = (pj - pi_) / hi  # p_j in robot i's frame: real part ahead, imaginary part to the left
    rel_j = (pi_ - pj) / hj  # p_i in robot j's frame
    dth = abs((th[1] - th[0] + math.pi) % (2 * math.pi) - math.pi)  # heading difference in [0, pi]
    # a lane's direction: the mean heading (the bisector), so that neither robot's frame is preferred
    lane = np.exp(1j * (th[0] + ((th[1] - th[0] + math.pi) % (2 * math.pi) - math.pi) / 2))
    rel_l = (pj - pi_) / lane
    near = (
        abs(dth - lane_angle) < 1e-6
        or abs(abs(rel_l.imag) - lane_width) < 1e-6
        or abs(rel_l.real) < 1e-6
        or abs(rel.imag) < 1e-6
        or abs(rel_j.imag) < 1e-6
        or abs(rem[0] - rem[1]) < 1e-6
    )
    if near:
        return None
    if dth < lane_angle and abs(rel_l.imag) < lane_width:
        return (0 if rel_l.real > 0 else 1), "no overtaking"  # (ii): the one behind yields
    j_right, i_right = rel.imag < 0, rel_j.imag < 0
    if j_right != i_right:  # (iii): the robot coming from the right goes first
        return (0 if j_right else 1), "from the right"
    return (1 if rem[0] < rem[1] else 0), "shorter remaining"


pose = st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-math.pi, math.pi))


@settings(max_examples=200, deadline=None, derandomize=True)
@given(pose, pose, st.floats(0.1, 5.0), st.floats(0.1, 5.0), st.floats(-math.pi, math.pi), st.floats(-2, 2))
def test_rule_decisions_agree_with_an_oracle_and_are_invariant(a, b, rem_a, rem_b, rot, shift):
    lane_angle, lane_width = math.radians(30.0), 0.07
    p = [(a[0], a[1]), (b[0], b[1])]
    th = [a[2], b[2]]
    want = _oracle(p, th, (rem_a, rem_b), lane_angle, lane_width)
    if want is None or math.hypot(a[0] - b[0], a[1] - b[1]) < 1e-3:
        return

    def decide(p, th, rem):
        r = RulePriorities(("a", "b"), lane_angle=lane_angle, lane_width=lane_width)
        x, y = np.array([q[0] for q in p]), np.array([q[1] for q in p])
        lo = r.lower_of(np.array([0]), np.array([1]), x, y, np.array(th), np.array(rem), 0.0)
        return int(lo[0]), r.decisions[-1][3]

    assert decide(p, th, (rem_a, rem_b)) == want
    # a rigid motion of the whole scene changes nothing
    c, s = math.cos(rot), math.sin(rot)
    moved = [(c * q[0] - s * q[1] + shift, s * q[0] + c * q[1] - shift) for q in p]
    assert decide(moved, [t + rot for t in th], (rem_a, rem_b)) == want
    # swapping the labels swaps the index of the robot that yields, and the rule stays
    lo, rule = decide(p[::-1], th[::-1], (rem_b, rem_a))
    assert (1 - lo, rule) == want


@pytest.mark.parametrize("deg", [30.0, -30.0])
def test_the_same_lane_angle_is_strict(deg):
    # exactly 30 degrees apart is a crossing, not a lane (cos_rel > cos 30 deg fails at equality)
    lower, rule = _decide(0.05, 0.0, math.radians(deg))
    assert rule != "no overtaking"


@pytest.mark.parametrize("deg", [-25.0, -29.0])
def test_the_same_lane_angle_holds_on_both_sides(deg):
    assert _decide(0.05, 0.0, math.radians(deg)) == (0, "no overtaking")


def test_a_follower_ahead_of_the_other_makes_the_other_yield():
    # b is behind a on a's lane: b yields, although b has more to go
    assert _decide(-0.05, 0.01, 0.0, rem_i=2.0, rem_j=0.5) == (1, "no overtaking")


def test_the_lane_width_holds_on_the_right_too():
    # b 8 cm to the right of a's lane (beyond D): a crossing where b comes from a's right, so a yields
    assert _decide(0.05, -0.08, 0.0) == (0, "from the right")
    assert _decide(0.05, -0.06, 0.0) == (0, "no overtaking")


def test_a_partial_tie_break_ranks_listed_robots_first_then_file_order():
    r = RulePriorities(("a", "b", "c"), lane_width=0.07, tie_break=("c",))
    # ranks: c (listed) first, then a, b in file order. Each pair head-on with equal remaining paths: a tie.
    got = []
    for i, j in ((0, 1), (0, 2), (1, 2)):
        x, y, th = np.zeros(3), np.zeros(3), np.zeros(3)
        x[j], th[j] = 0.15, math.pi
        got.append(int(r.lower_of(np.array([i]), np.array([j]), x, y, th, np.full(3, 2.0), 0.0)[0]))
    assert got == [1, 0, 1]  # a-b: b yields; a-c: a yields; b-c: b yields
    assert [d[3] for d in r.decisions] == ["tie broken by tie_break"] * 3


def test_latched_decisions_map_to_their_own_pairs_whatever_the_order():
    # Four robots; pairs (0, 3) and (1, 2) would share a key under i + j: each keeps its own decision.
    r = RulePriorities(("a", "b", "c", "d"), lane_width=0.07)
    x, y = np.array([0.0, 1.0, 1.15, 0.15]), np.array([0.0, 0.0, 0.0, 0.0])
    th = np.array([0.0, 0.0, math.pi, math.pi])  # both pairs head-on
    first = r.lower_of(np.array([0]), np.array([3]), x, y, th, np.array([1.0, 1.0, 2.0, 3.0]), 0.0)
    assert first.tolist() == [3]  # a has less to go: d yields
    # now both pairs, given in the reverse key order, with the remaining distances of (0, 3) flipped
    lower = r.lower_of(np.array([1, 0]), np.array([2, 3]), x, y, th, np.array([3.0, 1.0, 2.0, 1.0]), 0.04)
    assert lower.tolist() == [2, 3]  # (1, 2) decided now (b has less to go: c yields); (0, 3) latched
    assert [(d[1], d[2]) for d in r.decisions] == [("d", "a"), ("c", "b")]
    again = r.lower_of(np.array([0, 1]), np.array([3, 2]), x, y, th, np.array([9.0, 9.0, 1.0, 1.0]), 0.08)
    assert again.tolist() == [3, 2] and len(r.decisions) == 2


def test_a_pair_that_left_the_encounter_is_decided_afresh_on_its_return():
    # D = 1/16, gamma = 1/8, hysteresis gamma / 2 = 1/16: centre distances are dyadic, Delta exact.
    r = rules()
    i, j = np.array([0]), np.array([1])
    th = np.array([0.0, math.pi])
    D, gamma = 0.0625, 0.125

    def step(gap, rem):
        return int(rule_lower(r, i, j, np.array([0.0, gap]), np.zeros(2), th, np.array(rem), 0.0, D, gamma)[0])

    step(0.125, (3.0, 1.0))  # Delta = 1/16 < gamma: decided, robot 1 (less to go) first
    assert [d[1] for d in r.decisions] == ["1"]
    step(0.25 - 2**-20, (1.0, 3.0))  # Delta just under gamma + h: still the same encounter
    assert len(r.decisions) == 1
    step(0.25, (1.0, 3.0))  # Delta = gamma + h exactly: the encounter ends, the decision is forgotten
    step(0.22, (1.0, 3.0))  # back inside gamma + h but not inside gamma: not an encounter yet
    assert len(r.decisions) == 1
    step(0.125, (1.0, 3.0))  # a new encounter, decided on the new inputs
    assert [d[1] for d in r.decisions] == ["1", "2"]


def test_the_default_hysteresis_is_half_gamma():
    # the same walk with hysteresis given explicitly as gamma / 2 and as 0 (which ends the encounter at gamma)
    th = np.array([0.0, math.pi])
    i, j = np.array([0]), np.array([1])
    for h, n in ((None, 1), (0.0625, 1), (0.0, 2)):
        r = rules()
        for gap, rem in ((0.125, (3.0, 1.0)), (0.19, (1.0, 3.0)), (0.125, (1.0, 3.0))):
            rule_lower(r, i, j, np.array([0.0, gap]), np.zeros(2), th, np.array(rem), 0.0, 0.0625, 0.125, h)
        assert len(r.decisions) == n, h


def test_penalty_factor_is_one_out_of_reach_and_zero_in_contact():
    x, y = np.array([0.0, 0.05, 3.0, 3.2]), np.zeros(4)
    i, j = np.array([0, 2]), np.array([1, 3])
    factor, delta = coordination_penalty(x, y, 0.07, 0.1, i, j, np.array([1, 3]), 4)
    assert delta[0] == pytest.approx(-0.02) and factor[1] == 0.0  # overlapping: delta_gamma = 0, stop
    assert delta[1] == pytest.approx(0.13) and factor[3] == 1.0  # beyond gamma: not penalised
    assert factor[0] == factor[2] == 1.0  # the higher robots of the pairs never are


def test_same_lane_does_not_depend_on_which_robot_is_i():
    # a at the origin heading 1.5 rad, b 0.25 m north heading 1.0 rad (0.5 rad < 30 deg apart): across a's heading
    # b is 1.8 cm off (a lane), across b's heading a is 13.5 cm off (not a lane). Measured across one robot's
    # heading the pair's rule would depend on the order of the pair, i.e. on the robots' file order; across the
    # bisector (heading 1.25 rad) b is 0.25 sin(1.57 - 1.25) = 7.9 cm off either way: a crossing in both orders.
    def rule(p, th):
        r = RulePriorities(("a", "b"), lane_width=0.07)
        x, y = np.array([q[0] for q in p]), np.array([q[1] for q in p])
        r.lower_of(np.array([0]), np.array([1]), x, y, np.array(th), np.array([1.0, 2.0]), 0.0)
        return r.decisions[-1][3]

    p, th = [(0.0, 0.0), (0.0, 0.25)], [1.5, 1.0]
    assert rule(p, th) == rule(p[::-1], th[::-1]) != "no overtaking"
    # 6.9 cm across the bisector (b 0.219 m north of a): a lane in both orders
    p = [(0.0, 0.0), (0.0, 0.069 / math.cos(1.25))]
    assert rule(p, th) == rule(p[::-1], th[::-1]) == "no overtaking"


def test_the_number_of_pairs_is_an_exact_integer():
    n = 10**9  # n (n - 1) / 2 = 499999999500000000 > 2^53: a float would round it
    assert pair_count(n) == 499999999500000000 and isinstance(pair_count(n), int)
    assert pair_count(0) == pair_count(1) == 0


def test_the_lane_width_is_strict():
    # exactly D to the side is not "below lane_width": a crossing (b ahead-left: a comes from b's right)
    assert _decide(0.05, 0.07, 0.0) == (1, "from the right")


def test_a_robot_heading_straight_at_the_other_from_its_right_goes_first():
    # a heads south at the origin; b at (-0.1, 0) heads east (heading 0: sin = 0 exactly), straight at a: b comes
    # from a's right, and a lies exactly on b's heading line (on neither side of b). Rule (iii): b goes first,
    # a yields, whatever the remaining paths.
    r = rules()
    x, y, th = np.array([0.0, -0.1]), np.array([0.0, 0.0]), np.array([-math.pi / 2, 0.0])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([0.5, 3.0]), 0.0)
    assert lower[0] == 0 and r.decisions[-1][3] == "from the right"


@pytest.mark.parametrize("which", [0, 1])
def test_a_robot_exactly_at_the_finished_tolerance_is_finished(which):
    from toolkit.fleet.stages.coordination import FINISHED_TOLERANCE

    r = rules()
    x, y, th = np.array([0.0, 0.12]), np.array([0.0, 0.0]), np.array([0.0, 0.0])
    rem = np.array([3.0, 3.0])
    rem[which] = FINISHED_TOLERANCE  # "<= FINISHED_TOLERANCE means finished"
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, rem, 0.0)
    assert lower[0] == 1 - which and r.decisions[-1][3] == "finished robot is an obstacle"


def test_remaining_paths_exactly_1e_9_apart_are_a_tie():
    # 1e-9 + 2 ulp and twice that: both above the finished tolerance, and their difference is exactly 1e-9
    b = np.nextafter(np.nextafter(1e-9, 1.0), 1.0)
    a = b + 1e-9
    assert a - b == 1e-9
    r = rules()
    x, y, th = np.array([0.0, 0.15]), np.array([0.0, 0.02]), np.array([0.0, math.pi])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([b, a]), 0.0)
    assert lower[0] == 1 and r.decisions[-1][3] == "tie broken by file order"


def test_a_pair_exactly_at_gamma_is_not_penalised():
    # delta_gamma(gamma) = 1 by (12); the code's inner formula at x = gamma rounds to 1 - 2^-52 for this gamma,
    # so a pair at exactly Delta = gamma must be left out of the product, not multiplied in.
    gamma = 0.010198019801980198
    assert float(penalty(np.array([gamma]), gamma)[0]) != 1.0  # the rounding the strict test avoids
    factor, delta = coordination_penalty(np.array([0.0, gamma]), np.zeros(2), 0.0, gamma, [0], [1], np.array([1]), 2)
    assert delta[0] == gamma and factor.tolist() == [1.0, 1.0]


def test_rule_lower_ranks_only_the_candidate_pairs_it_is_given():
    # three robots, one candidate pair (1, 2) in an encounter; the far pair (0, 1) and (0, 2) are not candidates
    r = RulePriorities(("a", "b", "c"), lane_width=0.07)
    x, y = np.array([-5.0, 0.0, 0.15]), np.array([0.0, 0.0, 0.02])
    th = np.array([0.0, 0.0, math.pi])
    lower = rule_lower(r, np.array([1]), np.array([2]), x, y, th, np.array([1.0, 3.0, 1.0]), 0.1234567, 0.07, 0.1)
    # the decision is recorded at the time rounded to the microsecond
    assert lower.tolist() == [1] and r.decisions == [(0.123457, "b", "c", "shorter remaining")]


def test_a_new_list_holds_no_pair_and_decisions_are_robot_indices():
    nb = NeighbourList(reach=0.3, skin=0.1)
    assert len(nb.i) == len(nb.j) == 0 and nb.rebuilds == 0
    r = rules()
    x, y, th = np.array([0.0, 0.15]), np.array([0.0, 0.02]), np.array([0.0, math.pi])
    lower = r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([3.0, 1.0]), 0.0)
    assert lower.dtype == np.intp  # an index into the fleet, usable by the penalty product


def test_the_default_tree_threshold_is_64_robots():
    for n, tree in ((63, False), (64, True)):
        nb = NeighbourList(reach=0.01, skin=0.01)
        x = np.arange(n, dtype=float)  # 1 m apart: no pair within reach + skin
        i, _ = nb.update(x, np.zeros(n))
        assert (nb.rebuilds, len(i)) == ((1, 0) if tree else (0, n * (n - 1) // 2))


def test_a_moot_pair_does_not_hide_the_decisions_after_it():
    # pairs (0, 1): both finished (moot, not reported) and (2, 3): a head-on pair decided by remaining path
    r = RulePriorities(("a", "b", "c", "d"), lane_width=0.07)
    x, y = np.array([0.0, 0.12, 5.0, 5.15]), np.array([0.0, 0.0, 0.0, 0.02])
    th = np.array([0.0, 0.0, 0.0, math.pi])
    lower = r.lower_of(np.array([0, 2]), np.array([1, 3]), x, y, th, np.array([0.0, 0.0, 3.0, 1.0]), 0.5)
    assert lower[1] == 2 and r.decisions == [(0.5, "c", "d", "shorter remaining")]


def test_a_latched_pair_of_later_robots_keeps_its_decision_within_the_hysteresis():
    # the pair (1, 2) of three robots (its key 1 * 3 + 2 is not its index sum): entered at Delta = 1/16, kept at
    # Delta just under gamma + h with the rule inputs flipped, so one decision only
    r = RulePriorities(("a", "b", "c"), lane_width=0.07)
    i, j = np.array([1]), np.array([2])
    th = np.array([0.0, 0.0, math.pi])
    for gap, rem in ((0.125, (9.0, 1.0, 3.0)), (0.25 - 2**-20, (9.0, 3.0, 1.0))):
        x = np.array([-5.0, 0.0, gap])
        lower = rule_lower(r, i, j, x, np.zeros(3), th, np.array(rem), 0.0, 0.0625, 0.125)
        assert lower.tolist() == [2]  # c (more to go) yields, and keeps yielding (not the placeholder min(i, j))
    assert r.decisions == [(0.0, "c", "b", "shorter remaining")]


@pytest.mark.slow
def test_the_neighbour_list_searches_the_kd_trees_pairs_without_scipy(tree_env, tmp_path):
    """From brute_force_below robots the list is the kd-tree's query_pairs (sorted), found on a cell grid: a
    100-robot cftc check imports no scipy.spatial (0.5-1 s)."""
    import subprocess
    import sys

    from scipy.spatial import cKDTree

    rng = np.random.default_rng(5)
    for n, r in ((70, 0.05), (300, 0.02), (300, 0.3)):
        x, y = rng.uniform(0, 1, n), rng.uniform(0, 2, n)
        x[:10] = np.round(x[:10], 2)  # ties on the grid's cell sides
        i, j = NeighbourList(r - 0.01, 0.01, brute_force_below=0).update(x, y)
        pairs = cKDTree(np.column_stack([x, y])).query_pairs(r, output_type="ndarray")
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
        assert np.array_equal(np.column_stack([i, j]), pairs) and i.dtype == np.intp
    import yaml

    from toolkit.bench.check import tiled_fleet  # fleetgen itself uses the kd-tree: the fleet is made here

    f = tmp_path / "tiled-100.yaml"
    f.write_text(yaml.safe_dump(tiled_fleet(100), sort_keys=False))
    code = (
        "import sys, io, contextlib\n"
        "from toolkit.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    main(['check', {str(f)!r}])\n"
        "assert 'scipy.spatial' not in sys.modules, 'scipy.spatial imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], env=tree_env, check=True, timeout=300)
