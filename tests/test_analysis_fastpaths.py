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


def _labels_point_by_point(cap, which, acap, v, a, rtol=1e-6):
    """label_active's definition, one grid point at a time (the loop it replaced)."""
    from toolkit.paths.profiles.limits import CAP_NAMES

    out, n = [], len(v)
    for i in range(n):
        if np.isfinite(cap[i]) and v[i] >= cap[i] * (1 - rtol) and v[i] > 0:
            out.append(CAP_NAMES[which[i]])
        elif i == 0:
            out.append("start")
        elif i == n - 1:
            out.append("end")
        elif np.isfinite(acap[i - 1]) and a[i - 1] >= acap[i - 1] * (1 - rtol):
            out.append("accel")
        elif np.isfinite(acap[i]) and a[i] <= -acap[i] * (1 - rtol):
            out.append("brake")
        else:
            out.append("free")
    return tuple(out)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(1, 60))
def test_active_labels_are_the_point_by_point_labels(seed, n):
    """label_active, vectorised, names the same constraint at every point: ties at the caps, infinite caps, NaN."""
    import sys

    import toolkit.paths.profiles.sweep  # noqa: F401 - the module, not the function of the same name

    sw = sys.modules["toolkit.paths.profiles.sweep"]
    from toolkit.paths.profiles.limits import CAP_NAMES

    rng = np.random.default_rng(seed)
    cap = rng.choice([0.05, 0.1, np.inf], n) * rng.choice([1.0, 1.0 - 1e-7, 1.0 - 1e-5], n)
    which = rng.integers(0, len(CAP_NAMES), n)
    acap = rng.choice([0.5, 1.0, np.inf], max(n - 1, 0))
    v = np.where(rng.random(n) < 0.5, np.minimum(cap, 0.2), rng.random(n) * 0.1) * (rng.random(n) < 0.9)
    a = rng.choice([-1.0, 1.0], max(n - 1, 0)) * np.where(rng.random(max(n - 1, 0)) < 0.5, acap, 0.3)
    a = np.where(rng.random(max(n - 1, 0)) < 0.05, np.nan, a)
    got = sw.label_active(None, None, v, a, caps=(cap, which, acap))
    assert got == _labels_point_by_point(cap, which, acap, v, a)


@pytest.mark.parametrize("name", ["paper-exp2", "crossroad6", "warehouse-turns", "tiled"])
def test_the_profiles_of_scenarios_are_labelled_point_by_point(name, monkeypatch):
    """The sweep's labels equal the point-by-point labels of caps_on_grid recomputed, on every robot's profile."""
    import sys

    import toolkit.paths.profiles.sweep  # noqa: F401 - the module, not the function of the same name

    sw = sys.modules["toolkit.paths.profiles.sweep"]

    def load():
        sc = scenario_from_dict(tiled_fleet(20, seed=4)) if name == "tiled" else load_scenario(name)
        return [r.profile.active for r in sc.setup().references.robots]

    fast = load()

    def by_points(grid, limits, v, a, rtol=1e-6, extra_cap=None, coupled=False, caps=None):
        return _labels_point_by_point(*sw.caps_on_grid(grid, limits, extra_cap, coupled=coupled), v, a, rtol)

    monkeypatch.setattr(sw, "label_active", by_points)
    assert fast == load()
