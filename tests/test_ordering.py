"""The order search of a plan (toolkit/fleet/ordering.py)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest

from toolkit.fleet.ordering import improve_order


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
    from toolkit.fleet.planned import plan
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
