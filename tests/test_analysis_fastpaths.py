"""The pre-run analysis' fast paths (issue 32) give what the general code gives: bit for bit, or the same sets."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit.bench.check import tiled_fleet
from toolkit.controllers.base import ComplementGain, ConstantGain
from toolkit.controllers.hypotheses import theorem1_hypotheses
from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.fleet.stages.proximity import close_pairs
from toolkit.scenarios.schema import load_scenario, scenario_from_dict
from toolkit.verify import dryrun


def _sample_by_sample(monkeypatch, setup):
    """The dry run with every sample through the loop's own step (no block of free samples)."""
    with monkeypatch.context() as m:
        m.setattr(dryrun, "_free_samples", lambda *a: lambda k, tau: 0)
        return dryrun.dry_run_feedback(setup)


def _same(a, b):
    assert all(np.array_equal(getattr(a, f), getattr(b, f)) for f in ("t", "s", "tau", "rates"))
    assert a.decisions == b.decisions and a.wait_for == b.wait_for


@pytest.mark.parametrize("name", ["paper-exp2", "crossroad6", "warehouse-turns"])
def test_feedback_dry_run_in_blocks_is_the_sample_by_sample_loop(name, monkeypatch):
    setup = load_scenario(name).setup()
    _same(dryrun.dry_run_feedback(setup), _sample_by_sample(monkeypatch, setup))


def test_feedback_dry_run_of_a_tiled_fleet_is_the_sample_by_sample_loop(monkeypatch):
    setup = scenario_from_dict(tiled_fleet(10)).setup()
    _same(dryrun.dry_run_feedback(setup), _sample_by_sample(monkeypatch, setup))


@pytest.mark.slow
def test_feedback_dry_run_with_a_neighbour_list_is_the_sample_by_sample_loop(monkeypatch):
    """From 64 robots the neighbour list is a Verlet list: the blocks rebuild it at the loop's samples."""
    setup = scenario_from_dict(tiled_fleet(70)).setup()
    _same(dryrun.dry_run_feedback(setup), _sample_by_sample(monkeypatch, setup))


def test_planned_dry_run_is_the_clock_recurrence():
    setup = load_scenario("crossroad6").setup()
    p = dryrun.plan_for(setup)
    a = dryrun.dry_run_planned(setup, p)
    K, T = p.clock_rates.shape[0], float(setup.sample_time)
    b = dryrun._clock_loop(setup.references, T, K, lambda k, t, s: p.clock_rates[k])
    assert np.array_equal(a.s, b[0]) and np.array_equal(a.tau, b[1]) and np.array_equal(a.rates, b[2])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(0, 400), grid=st.booleans(), grouped=st.booleans())
def test_close_pairs_are_the_kd_trees(seed, n, grid, grouped):
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(seed)
    x, y = rng.random(n), rng.random(n)
    r = float(rng.choice([0.01, 0.05, 0.2]))
    if grid:  # many pairs exactly r apart: the test itself decides them, as the kd-tree's does
        x, y, r = np.round(x, 2), np.round(y, 2), 0.01
    g = rng.integers(0, 5, n) if grouped else None
    want = cKDTree(np.column_stack([x, y])).query_pairs(r, output_type="ndarray").reshape(-1, 2)
    if g is not None:
        want = want[g[want[:, 0]] != g[want[:, 1]]]
    want = np.sort(want, axis=1)
    want = want[np.lexsort((want[:, 1], want[:, 0]))]
    assert np.array_equal(close_pairs(x, y, r, groups=g), want)


@settings(max_examples=200, deadline=None)
@given(edges=st.lists(st.tuples(st.integers(0, 8), st.integers(0, 8)), max_size=20))
def test_wait_for_cycles_are_the_strong_components(edges):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    got = dryrun._cycles(edges)
    if not edges:
        assert got == []
        return
    nodes = sorted({u for e in edges for u in e})
    idx = {u: k for k, u in enumerate(nodes)}
    g = coo_matrix(
        (np.ones(len(edges)), ([idx[u] for u, _ in edges], [idx[w] for _, w in edges])), shape=(len(nodes),) * 2
    )
    _, label = connected_components(g, directed=True, connection="strong")
    groups = {}
    for k, lab in enumerate(label):
        groups.setdefault(int(lab), []).append(nodes[k])
    assert got == [sorted(m) for m in groups.values() if len(m) > 1]


@pytest.mark.parametrize(
    "ctrl",
    [
        Kostic2009.paper_experiment(),
        Kostic2009.paper_experiment().with_gains(k_x=ConstantGain(0.03), k_theta=ConstantGain(0.4)),
        Kostic2009.paper_experiment().with_gains(k_x=ComplementGain(0.01), k_theta=ComplementGain(0.1)),
    ],
)
def test_comparisons_evaluate_as_their_sympy_relations(ctrl):
    """Each hypothesis of Theorem 1 holds (NumPy, no SymPy) where its SymPy relation, lambdified, holds."""
    import sympy as sp

    from toolkit.controllers.hypotheses import OMEGA_REF, V_REF

    rng = np.random.default_rng(5)
    v = np.concatenate([rng.uniform(-0.12, 0.12, 4000), [0.0, -0.0, 0.1, -0.1, 0.05, 0.09]])
    w = np.concatenate([rng.uniform(-2.4, 2.4, 4000), [0.0, 2.0, -2.0, 0.0, 1.45, 1.0]])
    for h in theorem1_hypotheses(ctrl):
        rel = h.relation
        if rel is sp.true or rel is sp.false:
            want = np.full(v.shape, bool(rel))
        else:
            want = np.broadcast_to(sp.lambdify([V_REF, OMEGA_REF], rel, "numpy")(v, w), v.shape)
        assert np.array_equal(h.holds_at(v, w), want), h.name
        if isinstance(rel, sp.core.relational.Relational):
            gap = np.broadcast_to(sp.lambdify([V_REF, OMEGA_REF], rel.gts - rel.lts, "numpy")(v, w), v.shape)
            assert np.allclose(h.margin(v, w), gap, rtol=0, atol=1e-12), h.name
