"""Coordination (Section IV): distances (29), the penalty (31) on the lower priority, the rules."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from toolkit.coordination import (NeighbourList, RulePriorities, coordination_penalty, distances_to_collision,
                                  pair_count)
from toolkit.errors import ScenarioError
from toolkit.shaping import penalty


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


def test_an_unbreakable_tie_names_the_robots():
    r = rules()
    x, y, th = np.array([0.0, 0.15]), np.array([0.0, 0.02]), np.array([0.0, math.pi])
    with pytest.raises(ScenarioError, match="cannot rank robots '1' and '2'"):
        r.lower_of(np.array([0]), np.array([1]), x, y, th, np.array([2.0, 2.0]), 1.0)
