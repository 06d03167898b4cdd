"""The ZOH linearisation by duals (NumPy) against CasADi's AD of the same code (toolkit.verify.linearisation).

The sample-time search runs the dual path; CasADi is the reference: the Jacobians agree to 1e-12 relative and the
search decides the same at every point, on random operating points, on the built-in scenarios and on tiled fleets.
"""

import numpy as np
import pytest

from toolkit.controllers.base import ConstantGain
from toolkit.controllers.jiang1997 import Jiang1997
from toolkit.controllers.jln2001 import JLN2001
from toolkit.controllers.kanayama1990 import Kanayama1990
from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.controllers.saturated import Clipped, Scaled
from toolkit.model.ops import NUMPY
from toolkit.verify import linearisation as L
from toolkit.verify.sampling import _evaluate, _gains_positive, sample_time_bound
from toolkit.verify.sampling_fleet import fleet_sample_time

PAPER = Kostic2009.paper_experiment()
LAWS = [
    PAPER,
    PAPER.with_gains(saturation_x="rational", saturation_theta="rational"),
    PAPER.with_gains(k_x=ConstantGain(0.03), k_theta=ConstantGain(0.4)),
    Kanayama1990(1.0, 220.0, 14.5),
    Jiang1997(0.725, 1.0, 220.0),
    JLN2001(22.0, 0.05, 20.0, 1.45, 0.5),
    Clipped(Kanayama1990(1.0, 220.0, 14.5)),
    Scaled(Jiang1997(0.725, 1.0, 220.0)),
]


def _points(rng, m):
    """Cruising, reversing, near rest, at rest, turning on the spot; T from 1 ms to 5 s."""
    q = m // 6
    v = np.concatenate(
        [rng.random(2 * q) * 0.095, -rng.random(q) * 0.05, rng.random(q) * 1e-5, np.zeros(q), np.zeros(m - 5 * q)]
    )
    w = np.concatenate(
        [
            rng.random(2 * q) * 1.6 - 0.8,
            rng.random(q) * 0.6 - 0.3,
            rng.random(q) * 1e-4,
            np.zeros(q),
            rng.random(m - 5 * q) - 0.5,
        ]
    )
    T = np.exp(rng.uniform(np.log(1e-3), np.log(5.0), m))
    return v, w, T


def _casadi_only(monkeypatch):
    """Every law to CasADi from now on: the reference path of the search."""

    def refuse(*a, **k):
        raise L.DualUnsupported("the test asks for CasADi")

    monkeypatch.setattr(L, "_law_duals", refuse)
    monkeypatch.setattr(L, "_DUAL_UNSUPPORTED", {})


@pytest.mark.parametrize("law", LAWS, ids=lambda c: getattr(c, "name", type(c).__name__))
def test_dual_jacobians_equal_casadi_to_1e_12(law, rng):
    v, w, T = _points(rng, 3000)
    got = L.dual_jacobians(law, v, w, T)
    want = L.casadi_jacobians(law, v, w, T)
    scale = np.abs(want).max(axis=(1, 2), keepdims=True)
    assert np.all(np.isfinite(got)) and got.shape == (3000, 3, 3)
    assert np.max(np.abs(got - want) / scale) < 1e-12
    # through the search's own path (dedup, blocks) as well, with repeats
    idx = rng.integers(0, 3000, 5000)
    lin = L.Linearisation(law, v[idx], w[idx])
    keys, times, inverse, _ = lin.distinct(np.arange(5000), T[idx])
    assert lin.dual
    C = lin.matrices(keys, times)[:, :, inverse].transpose(2, 0, 1)
    assert np.max(np.abs(C - want[idx]) / scale[idx]) < 1e-12


def test_at_rest_the_lateral_column_is_exactly_the_unit_vector():
    T = np.array([1e-3, 0.04, 0.5, 1.0, 2.0])
    A = L.dual_jacobians(PAPER, np.zeros(5), np.zeros(5), T)
    assert np.array_equal(A[:, :, 1], np.tile([0.0, 1.0, 0.0], (5, 1)))


def test_decisions_equal_casadi_on_random_points_near_their_crossings(rng, monkeypatch):
    """radius >= 1 decided the same at 20 000 (point, T), a quarter of them within 1e-6 of the point's own T*."""
    v, w, _ = _points(rng, 4000)
    keep = _gains_positive(PAPER, v, w)
    v, w = v[keep], w[keep]
    Ts = np.geomspace(1e-3, 4.0, 4)
    V, W = np.tile(v, 4), np.tile(w, 4)
    T = np.repeat(Ts, len(v))
    # the crossings of a few points: T just below and above their own T*
    near_v, near_w, near_T = [], [], []
    for k in rng.choice(len(v), 40, replace=False):
        b = sample_time_bound(PAPER, abs(v[k]) + 1e-9, abs(w[k]) + 1e-9, v_ref_min=min(v[k], 0.0), grid=(2, 2))
        if np.isfinite(b.t_star) and b.t_star > 0:
            for f in (1 - 1e-6, 1 - 1e-9, 1.0, 1 + 1e-9, 1 + 1e-6):
                near_v.append(b.v_ref)
                near_w.append(b.omega_ref)
                near_T.append(b.t_star * f)
    V, W, T = np.concatenate([V, near_v]), np.concatenate([W, near_w]), np.concatenate([T, near_T])
    ok = _gains_positive(PAPER, V, W)
    dual = _evaluate(PAPER, V, W, T, ok)
    dual_decide = _evaluate(PAPER, V, W, T, ok, decide=True)
    _casadi_only(monkeypatch)
    ref = _evaluate(PAPER, V, W, T, ok)
    assert len(near_T) > 50
    assert np.array_equal(dual >= 1.0, ref >= 1.0)
    assert np.array_equal(dual_decide >= 1.0, ref >= 1.0)
    assert np.max(np.abs(dual - ref)) < 1e-12


def _fleet_reports(controller, seed):
    rng = np.random.default_rng(seed)
    K, n = 600, 5
    t = np.arange(K) * 0.04
    v = np.clip(np.cumsum(rng.normal(0, 0.002, (K, n)), axis=0), 0.0, 0.065)
    w = np.clip(np.cumsum(rng.normal(0, 0.05, (K, n)), axis=0), -1.4, 1.4) * (rng.random((K, n)) < 0.8)
    names = [f"r{k}" for k in range(n)]
    return [fleet_sample_time(controller, names, t, v, w, T).to_dict() for T in (0.04, 0.5, 0.9)]


@pytest.mark.slow
def test_fleet_bounds_equal_casadi_on_random_fleets(monkeypatch):
    laws = [PAPER, LAWS[1], LAWS[2]]
    dual = [_fleet_reports(c, s) for c in laws for s in range(3)]
    _casadi_only(monkeypatch)
    assert dual == [_fleet_reports(c, s) for c in laws for s in range(3)]


def _scenario_bounds(names):
    from toolkit.bench.check import tiled_fleet
    from toolkit.scenarios.schema import load_scenario, scenario_from_dict
    from toolkit.verify.dryrun import dry_run_feedback
    from toolkit.verify.safety import sample_time_validity

    out = []
    for name in names:
        sc = scenario_from_dict(tiled_fleet(int(name[6:]), seed=2), source=name) if name.startswith("tiled") else None
        sc = sc or load_scenario(name)
        setup = sc.setup()
        out.append(sample_time_validity(setup, dry_run_feedback(setup)).to_dict())
    return out


@pytest.mark.slow
def test_the_built_in_scenarios_and_a_tiled_fleet_get_the_same_bounds_as_with_casadi(monkeypatch):
    names = ["crossroad6", "paper-exp1", "paper-exp2", "warehouse-turns", "tiled-30"]
    dual = _scenario_bounds(names)
    _casadi_only(monkeypatch)
    assert dual == _scenario_bounds(names)


def test_grid_bounds_equal_casadi(monkeypatch):
    def bounds():
        out = [sample_time_bound(c, 0.08, 0.9).to_dict() for c in (PAPER, LAWS[1], LAWS[2])]
        return out + [sample_time_bound(PAPER, 0.09, 1.0, kappa_max=5.0, grid=(15, 9)).to_dict()]

    dual = bounds()
    _casadi_only(monkeypatch)
    assert dual == bounds()


class _DualPower(Kostic2009):
    """The paper's law with ``v`` times ``(1 + x_e^2)^(1 + 0 theta_e)`` (1 at e = 0, slope 0): a power with a
    variable exponent, which CasADi differentiates and the dual namespace refuses."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return v * (1 + x_e * x_e) ** (1 + 0 * theta_e), w


def test_a_law_the_duals_cannot_run_is_left_to_casadi(rng):
    law = _DualPower(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    v, w, T = _points(rng, 300)
    with pytest.raises(L.DualUnsupported, match="TypeError"):
        L.dual_jacobians(law, v, w, T)
    lin = L.Linearisation(law, v, w)
    assert not lin.dual and law in L._DUAL_UNSUPPORTED
    got = L.jacobians(law, v, w, T)
    assert np.array_equal(got, L.casadi_jacobians(law, v, w, T))
    assert np.max(np.abs(got - L.jacobians(PAPER, v, w, T))) < 1e-12


class _Branching(Kostic2009):
    """A law whose CasADi/NumPy form differs from what it computes on other namespaces: the dual values then
    differ from the NumPy values, and the CasADi path is taken."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        if ops.name not in ("numpy", "casadi"):
            v = v + 1.0
        return v, w


def test_a_law_that_branches_on_its_namespace_is_left_to_casadi(rng):
    law = _Branching(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    v, w, T = _points(rng, 300)
    with pytest.raises(L.DualUnsupported, match="differ from its NumPy values"):
        L.dual_jacobians(law, v, w, T)
    lin = L.Linearisation(law, v, w)
    assert not lin.dual and "NumPy values" in lin.reason
    assert np.array_equal(L.jacobians(law, v, w, T), L.casadi_jacobians(law, v, w, T))
    assert np.max(np.abs(L.jacobians(law, v, w, T) - L.jacobians(PAPER, v, w, T))) < 1e-12


def test_discrete_linearisation_is_the_dual_path():
    A = L.discrete_linearisation(PAPER, 0.05, 0.3, 0.2)
    B = L.casadi_jacobians(PAPER, [0.05], [0.3], [0.2])[0]
    assert A.shape == (3, 3) and np.max(np.abs(A - B)) < 1e-12 * np.abs(B).max()
