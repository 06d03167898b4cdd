"""The order search of a plan (toolkit/fleet/planning/ordering.py)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest

from toolkit.fleet.planning.ordering import improve_order


@dataclass(frozen=True)
class _D:
    hi: int
    lo: int
    rule: str = "rule"
    hold: tuple = ()


def _finish_of(delays):
    """A closed-form fleet: robot r finishes at 10 + the sum of delays[q] over the zones where r is lo."""

    def evaluate(ds):
        f = np.full(4, 10.0)
        for q, d in enumerate(ds):
            f[d.lo] += delays[q]
        return f

    return evaluate


def test_the_search_moves_delay_off_the_robot_that_finishes_last():
    ds = (_D(0, 1), _D(2, 1), _D(3, 1))  # robot 1 waits in three zones
    out, rep = improve_order(ds, [True] * 3, _finish_of([3.0, 2.0, 1.0]), lambda ds: True)
    f = _finish_of([3.0, 2.0, 1.0])(out)
    assert rep.makespan_rules == 16.0 and rep.makespan == float(np.max(f)) < 16.0
    assert rep.evaluations <= 12 and rep.flips >= 1
    for a, b in zip(ds, out):
        assert {a.hi, a.lo} == {b.hi, b.lo}


def test_forced_and_cyclic_flips_are_never_taken():
    ds = (_D(0, 1), _D(2, 1), _D(3, 1))
    out, _ = improve_order(ds, [False, True, True], _finish_of([3.0, 2.0, 1.0]), lambda t: t[1].hi == 2)
    assert out[0] == ds[0]  # not flippable
    assert out[1].hi == 2  # "acyclic" forbids that flip


def test_the_search_is_bounded_and_deterministic():
    rng = np.random.default_rng(3)
    ds = tuple(_D(*rng.choice(4, 2, replace=False)) for _ in range(12))
    delays = rng.uniform(0.5, 3.0, 12)
    runs = [improve_order(ds, [True] * 12, _finish_of(delays), lambda t: True, max_evals=5) for _ in range(2)]
    assert runs[0][0] == runs[1][0] and runs[0][1] == runs[1][1]
    assert runs[0][1].evaluations <= 5


@pytest.mark.slow
def test_the_searched_plan_of_the_crossroad_is_acyclic_and_not_slower():
    """On the six-robot crossroad: the searched order's precedence graph has a topological order (checked by
    Kahn's algorithm on the plan's own edges) and its planned makespan is at most the rules' one."""
    from toolkit.fleet.planning.planned import plan
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.dryrun import _a_brake, tie_ranks, tracking_tubes

    setup = replace(load_scenario("crossroad6"), method="planned").setup()
    _, rho, _ = tracking_tubes(setup.controller, setup.references, setup.initial_pose)
    args = (setup.references, float(setup.diameter), rho, float(setup.sample_time), float(setup.duration))
    kw = dict(
        gamma=float(setup.gamma),
        a_brake=_a_brake(setup.references, float(setup.a_ref_max)),
        tie_rank=tie_ranks(setup.references.names, setup.tie_break),
    )
    rules, searched = plan(*args, search=False, **kw), plan(*args, **kw)
    assert np.nanmax(searched.finish_time) <= np.nanmax(rules.finish_time) + 1e-9
    edges = searched.precedence
    nodes = {u for e in edges for u in e}
    indeg = {u: 0 for u in nodes}
    for _, v in edges:
        indeg[v] += 1
    ready = [u for u in nodes if indeg[u] == 0]
    seen = 0
    succ = {}
    for u, v in edges:
        succ.setdefault(u, []).append(v)
    while ready:
        u = ready.pop()
        seen += 1
        for v in succ.get(u, ()):
            indeg[v] -= 1
            if indeg[v] == 0:
                ready.append(v)
    assert seen == len(nodes)


def test_the_search_stops_at_the_bound():
    """Once the makespan reaches a bound no order can beat, no further table is evaluated."""
    ds = (_D(0, 1), _D(2, 1), _D(3, 1))
    calls = []

    def evaluate(d):
        calls.append(1)
        return _finish_of([3.0, 2.0, 1.0])(d)

    _, rep = improve_order(ds, [True] * 3, evaluate, lambda t: True, bound=16.0)
    assert rep.evaluations == 1 and len(calls) == 1 and rep.makespan == 16.0


# ---------------------------------------------------------------- issue 22: every term of the search
def test_the_score_counts_only_robots_that_finish():
    from toolkit.fleet.planning.ordering import _score

    assert _score(np.array([3.0, np.inf, 5.0, 1.0])) == (5.0, 9.0, 1)
    assert _score(np.array([np.inf, np.inf])) == (0.0, 0.0, 2)  # nobody finishes: the same in every order
    s = _score(np.array([2.5]))
    assert s == (2.5, 2.5, 0) and type(s[0]) is float and type(s[1]) is float and type(s[2]) is int


def test_better_is_lexicographic_with_the_tolerance_on_both_sides():
    from toolkit.fleet.planning.ordering import _better

    tol = 1e-3
    # Fewer robots that never finish wins whatever the times.
    assert _better((100.0, 100.0, 0), (1.0, 1.0, 1), tol) and not _better((1.0, 1.0, 1), (100.0, 100.0, 0), tol)
    # A makespan shorter by more than tol wins; by exactly tol it is a tie, decided by the sum.
    assert _better((9.0, 50.0, 0), (10.0, 1.0, 0), tol)
    assert _better((10.0 - 2 * tol, 50.0, 0), (10.0, 1.0, 0), tol)
    assert not _better((10.0 - tol / 2, 50.0, 0), (10.0, 1.0, 0), tol)
    assert not _better((10.0, 1.0, 0), (10.0 - 2 * tol, 50.0, 0), tol)
    # Equal makespans (within tol, either side): a smaller sum by more than tol wins.
    assert _better((10.0, 5.0, 0), (10.0, 6.0, 0), tol)
    assert _better((10.0 + tol / 2, 5.0, 0), (10.0, 6.0, 0), tol)
    assert _better((10.0 - tol / 2, 5.0, 0), (10.0, 6.0, 0), tol)
    assert not _better((10.0, 6.0 - tol / 2, 0), (10.0, 6.0, 0), tol)
    assert not _better((10.0, 6.0, 0), (10.0, 6.0, 0), tol)
    assert not _better((10.0 + 2 * tol, 5.0, 0), (10.0, 6.0, 0), tol)
    # The default tolerance is 1e-9 s.
    assert _better((10.0 - 2e-9, 6.0, 0), (10.0, 6.0, 0)) and not _better((10.0 - 5e-10, 6.0, 0), (10.0, 6.0, 0))
    assert _better((10.0, 6.0 - 2e-9, 0), (10.0, 6.0, 0)) and not _better((10.0, 6.0 - 5e-10, 0), (10.0, 6.0, 0))
    assert _better((10.0 + 5e-10, 5.0, 0), (10.0, 6.0, 0)) and not _better((10.0 + 2e-9, 5.0, 0), (10.0, 6.0, 0))


def _trace(delays, n=4):
    """The closed-form fleet of _finish_of, recording the decisions of every evaluation."""
    seen = []

    def evaluate(ds):
        seen.append(tuple((d.hi, d.lo) for d in ds))
        f = np.full(n, 10.0)
        for q, d in enumerate(ds):
            f[d.lo] += delays[q]
        return f

    return evaluate, seen


def test_the_last_robot_first_goes_through_all_its_zones_in_one_move_and_the_report_counts_it():
    # Robot 1 waits in three zones (10 + 6 = 16 s); the others finish at 10 s. The first move reverses all three
    # at once: 1 finishes at 10 s, 0, 2 and 3 at 13, 12, 11 s: makespan 13 s, one flip. The next moves (robot 0
    # is last now, its zone first) would each put robot 1 back behind: no improvement, and the budget ends.
    ds = (_D(0, 1), _D(2, 1), _D(3, 1))
    evaluate, seen = _trace([3.0, 2.0, 1.0])
    out, rep = improve_order(ds, [True] * 3, evaluate, lambda t: True, max_evals=8)
    assert seen[0] == ((0, 1), (2, 1), (3, 1)) and seen[1] == ((1, 0), (1, 2), (1, 3))
    assert [(d.hi, d.lo) for d in out] == [(1, 0), (1, 2), (1, 3)]
    assert all(d.rule == "rule; reversed for a shorter makespan" for d in out)
    # Then single flips, the zone where the last robot (0, at 13 s) waits first, then the others in order.
    assert seen[2:] == [((0, 1), (1, 2), (1, 3)), ((1, 0), (2, 1), (1, 3)), ((1, 0), (1, 2), (3, 1))]
    assert rep == type(rep)(evaluations=5, flips=1, makespan_rules=16.0, makespan=13.0)


def test_single_flips_start_with_the_zones_where_the_last_robot_waits():
    # Robot 2 finishes last (10 + 5) and waits in zone 1 only (a single zone: no combined move); zone 0 is robot 3's.
    ds = (_D(0, 3), _D(0, 2), _D(1, 0))
    evaluate, seen = _trace([1.0, 5.0, 0.5])
    out, rep = improve_order(ds, [True] * 3, evaluate, lambda t: True, max_evals=2)
    assert seen == [((0, 3), (0, 2), (1, 0)), ((0, 3), (2, 0), (1, 0))]
    # That flip makes robot 0 wait 5 + 0.5 s (15.5 s > 15 s): not kept.
    assert rep.evaluations == 2 and rep.flips == 0 and rep.makespan_rules == rep.makespan == 15.0 and out == ds
    # With the default budget: zone 1, then 0 and 2 (each keeps the makespan and the sum of finishes): three trials,
    # each move once, no improvement, the search ends.
    evaluate, seen = _trace([1.0, 5.0, 0.5])
    out, rep = improve_order(ds, [True] * 3, evaluate, lambda t: True)
    assert seen[1:] == [((0, 3), (2, 0), (1, 0)), ((3, 0), (0, 2), (1, 0)), ((0, 3), (0, 2), (0, 1))]
    assert rep.evaluations == 4 and rep.flips == 0 and out == ds


def test_a_rejected_cyclic_trial_costs_no_evaluation_and_no_candidates_means_one():
    ds = (_D(0, 1), _D(2, 1), _D(3, 1))
    evaluate, seen = _trace([3.0, 2.0, 1.0])
    out, rep = improve_order(ds, [True] * 3, evaluate, lambda t: False, max_evals=8)
    assert out == ds and rep.evaluations == 1 and rep.flips == 0 and len(seen) == 1
    assert rep.makespan == rep.makespan_rules == 16.0
    evaluate, seen = _trace([3.0, 2.0, 1.0])
    out, rep = improve_order(ds, [False] * 3, evaluate, lambda t: True)
    assert out == ds and rep.evaluations == 1 and len(seen) == 1


def test_a_robot_that_never_finishes_is_not_the_last_one_and_nan_means_never():
    # Robot 3 never finishes (NaN): it is not "the last robot"; robot 1 is (10 + 3 + 2), and the search helps it.
    ds = (_D(0, 1), _D(2, 1))

    def evaluate(d):
        f = np.array([10.0, 10.0, 10.0, np.nan])
        for q, z in enumerate(d):
            f[z.lo] += (3.0, 2.0)[q]
        return f

    out, rep = improve_order(ds, [True, True], evaluate, lambda t: True, max_evals=2)
    assert [(d.hi, d.lo) for d in out] == [(1, 0), (1, 2)]
    assert rep.makespan_rules == 15.0 and rep.makespan == 13.0 and rep.flips == 1


def test_the_budget_includes_the_rules_own_evaluation():
    ds = (_D(0, 1), _D(2, 1), _D(3, 1))
    for m in (1, 2, 3):
        evaluate, seen = _trace([3.0, 2.0, 1.0])
        _, rep = improve_order(ds, [True] * 3, evaluate, lambda t: True, max_evals=m)
        assert rep.evaluations == len(seen) == m
    # The default budget is 8 evaluations.
    evaluate, seen = _trace(np.linspace(0.1, 1.2, 12))
    rng = np.random.default_rng(0)
    many = tuple(_D(*rng.choice(4, 2, replace=False)) for _ in range(12))
    _, rep = improve_order(many, [True] * 12, evaluate, lambda t: True)
    assert rep.evaluations == len(seen) == 8


def test_a_cyclic_move_is_skipped_and_the_next_one_is_still_tried():
    # Zone 1 may not be reversed (it would close a cycle): the combined move is skipped, the single flip of zone 0
    # is then taken (robot 1: 16 -> 13 s); no later flip improves on 13 s.
    ds = (_D(0, 1), _D(2, 1), _D(3, 1))
    evaluate, seen = _trace([3.0, 2.0, 1.0])
    out, rep = improve_order(ds, [True] * 3, evaluate, lambda t: t[1].hi == 2)
    assert [(d.hi, d.lo) for d in out] == [(1, 0), (2, 1), (3, 1)]
    assert seen[1] == ((1, 0), (2, 1), (3, 1)) and all(z[1] == (2, 1) for z in seen)
    assert rep.flips == 1 and rep.makespan == 13.0 and rep.evaluations == len(seen)


def test_an_order_search_report_without_a_search_has_no_makespans():
    from toolkit.fleet.planning.ordering import OrderSearch

    r = OrderSearch()
    assert r.evaluations == 0 and r.flips == 0 and np.isnan(r.makespan_rules) and np.isnan(r.makespan)


def test_better_at_exactly_the_tolerance():
    # tol = 0.5 and the times are exact binary fractions: the comparisons meet their limits exactly.
    from toolkit.fleet.planning.ordering import _better

    # A makespan shorter by exactly tol is not "shorter": the sum decides (here: larger, so not better).
    assert not _better((9.5, 7.0, 0), (10.0, 6.0, 0), 0.5)
    assert _better((9.5, 5.0, 0), (10.0, 6.0, 0), 0.5)
    # A makespan longer by exactly tol still counts as equal: a smaller sum (by more than tol) wins.
    assert _better((10.5, 5.0, 0), (10.0, 6.0, 0), 0.5)
    # A sum smaller by exactly tol is not smaller.
    assert not _better((10.0, 5.5, 0), (10.0, 6.0, 0), 0.5)
