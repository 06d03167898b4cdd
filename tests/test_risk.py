"""cftc risk: subset simulation on rare events of known probability, crude MC, and the fleet against crude MC."""

import json
import math
from importlib import resources

import jsonschema
import numpy as np
import pytest
from scipy.special import ndtr
from scipy.stats import norm

import toolkit
from toolkit.cli import main
from toolkit.errors import ParameterError
from toolkit.falsification.risk import RiskStatus, crude_monte_carlo, subset_simulation


def gaussian_tail(beta):
    """``g(U) = beta - sum(U) / sqrt(d)``: P(g <= 0) = Phi(-beta) in any dimension."""
    return lambda U: beta - U.sum(axis=1) / math.sqrt(U.shape[1])


def test_subset_simulation_on_a_gaussian_tail_of_1e_3():
    p = norm.sf(3.09)
    res = [subset_simulation(gaussian_tail(3.09), 4, seed=s) for s in range(1, 11)]
    covered = sum(r.ci95[0] <= p <= r.ci95[1] for r in res)
    est = np.array([r.probability for r in res])
    assert covered >= 8, [r.ci95 for r in res]  # a 95 % interval: 8 of 10 or more
    assert abs(est.mean() / p - 1) < 0.2
    assert all(r.status is RiskStatus.ESTIMATED and r.simulations <= 10_000 for r in res)


def test_subset_simulation_reaches_1e_5_within_10_4_runs_with_a_cov_of_30_percent():
    p = norm.sf(4.265)  # 1.0e-5
    res = [subset_simulation(gaussian_tail(4.265), 6, seed=s) for s in range(1, 31)]
    est = np.array([r.probability for r in res])
    assert max(r.simulations for r in res) <= 10_000
    assert est.std(ddof=1) / est.mean() <= 0.3  # the c.o.v. over repeated seeds
    assert abs(est.mean() / p - 1) < 0.25


def test_subset_simulation_on_a_uniform_corner():
    """Three uniform inputs (z = Phi(u)) summing above 2.9: P = 0.1^3 / 6 exactly."""
    p = 0.1**3 / 6

    def g(U):
        return 2.9 - ndtr(U).sum(axis=1)

    res = [subset_simulation(g, 3, seed=s) for s in range(1, 11)]
    assert sum(r.ci95[0] <= p <= r.ci95[1] for r in res) >= 8
    assert abs(np.mean([r.probability for r in res]) / p - 1) < 0.25


def test_crude_monte_carlo_and_its_wilson_interval():
    r = crude_monte_carlo(gaussian_tail(norm.isf(0.01)), 2, 20_000, seed=3)
    assert r.ci95[0] <= 0.01 <= r.ci95[1] and r.simulations == 20_000
    none = crude_monte_carlo(gaussian_tail(10.0), 2, 1000, seed=1)
    assert none.status is RiskStatus.NONE_SEEN and none.probability == 0 and none.ci95[1] > 0


def test_levels_must_divide_the_samples():
    with pytest.raises(ParameterError, match="p0"):
        subset_simulation(gaussian_tail(3.0), 2, n=1000, p0=0.3)
    with pytest.raises(ParameterError, match="n:"):
        subset_simulation(gaussian_tail(3.0), 2, n=1001, p0=0.2)


@pytest.mark.slow
def test_risk_json_on_a_fleet(capsys):
    code = main(["risk", "crossroad6", "--initial-pose", "0.03", "0.03", "15", "--n", "200", "--json"])
    doc = json.loads(capsys.readouterr().out)
    sch = json.loads((resources.files("toolkit") / "schemas" / "risk.json").read_text())
    jsonschema.Draft202012Validator(sch).validate(doc)
    assert code == 0 and 0 < doc["probability"] < 0.2 and doc["ci95"][0] < doc["probability"] < doc["ci95"][1]
    assert doc["simulations"] == 200 + 160 * (len(doc["levels"]) - 1)  # N, then N (1 - p0) per further level


def test_risk_bad_input_is_one_line(capsys):
    code = main(["risk", "crossroad6", "--initial-pose", "0.03", "0.03", "15", "--p0", "0.3"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "p0" in err and len(err.splitlines()) == 1


@pytest.mark.slow
def test_fleet_subset_simulation_against_crude_mc():
    """crossroad6 in a +-2.85 cm, +-14.25 deg box: p around 2e-3; 3 x 10^4 crude MC runs (about 70
    collisions, a 95 % interval of about +-25 %) and subset simulation agree."""
    box = (0.0285, 0.0285, 14.25)
    mc = toolkit.risk("crossroad6", initial_pose=box, method="mc", n=30_000, seed=7)
    ss = toolkit.risk("crossroad6", initial_pose=box, seed=7)
    assert mc.probability > 5e-4 and ss.simulations <= 10_000
    assert ss.ci95[0] <= mc.ci95[1] and mc.ci95[0] <= ss.ci95[1]  # the intervals overlap
