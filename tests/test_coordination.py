"""Coordination (Section IV): distances (29), the penalty (31) on the lower priority, the rules."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit.fleet.coordination import (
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


@settings(max_examples=30, deadline=None)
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


@settings(max_examples=15, deadline=None)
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
    from toolkit.fleet.coordination import RulePriorities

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
    nb = NeighbourList(reach, skin, brute_force_below=0)  # always the tree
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


def test_sorted_membership_is_isin():
    """The binary-search membership the rules use every step equals np.isin on random sorted key sets."""
    from toolkit.fleet.coordination import _member

    rng = np.random.default_rng(7)
    for size in (0, 1, 5, 40):
        table = np.unique(rng.integers(0, 60, size)).astype(np.int64)
        keys = rng.integers(-3, 65, 50).astype(np.int64)
        assert np.array_equal(_member(keys, table), np.isin(keys, table))
