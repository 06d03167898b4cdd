"""Benchmark of the falsifier and the risk estimator: the toolkit beside psy-taliro and crude Monte Carlo.

Every method searches the same unit cube of the same problem with the same cost (the robustness of "no
collision", :func:`toolkit.falsification.simulator.evaluate`), so the only difference is how points are chosen:
the toolkit's CMA-ES (a generation per batched call), uniform sampling (the baseline that sizes a problem),
and psy-taliro's UniformRandom and DualAnnealing (one point per call, ``min_cost=0``: they stop at the first
negative cost). Counted: simulations up to and including the first violation, per seed; a seed that finds
none within the budget counts as "more than the budget" in the median.
"""

from __future__ import annotations

import math
import time

import numpy as np

__all__ = ["PROBLEMS", "problem", "first_violation", "psy_taliro_first", "falsify_benchmark", "risk_benchmark"]

#: ``{name: (description, scenario modifier, box (dx [m], dy [m], dtheta [deg]))}``.
PROBLEMS = {
    "crossroad6": ("crossroad6, every initial pose +-3 cm, +-3 cm, +-15 deg (18 dims)", None, (0.03, 0.03, 15.0)),
    "crossroad6-small": ("crossroad6, a smaller box +-2.5 cm, +-2.5 cm, +-12 deg", None, (0.025, 0.025, 12.0)),
    "crossroad6-latency": (
        "crossroad6 with a 2-sample sensing latency, +-2 cm, +-2 cm, +-10 deg",
        {"sensing": {"latency": 2}},
        (0.02, 0.02, 10.0),
    ),
}


def problem(name: str):
    """The :class:`~toolkit.falsification.simulator.Problem` of a benchmark problem."""
    from toolkit.falsification.search import problem_of
    from toolkit.falsification.simulator import scenario_dict

    _, mod, box = PROBLEMS[name]
    raw, _, _ = scenario_dict("crossroad6")
    raw.update(mod or {})
    raw["name"] = name
    return problem_of(raw, initial_pose=box)


def first_violation(pr, method: str, seed: int, budget: int):
    """Simulations to the first violation of the toolkit's ``method`` (None if none within ``budget``)."""
    from toolkit.falsification.search import falsify

    res = falsify(pr, budget=budget, seed=seed, method=method)
    return (res.simulations if res.falsified else None), res


def psy_taliro_first(pr, optimizer: str, seed: int, budget: int):
    """Simulations to the first negative cost of psy-taliro's ``UniformRandom`` or ``DualAnnealing``."""
    from staliro import TestOptions, costfunc, staliro
    from staliro.optimizers import DualAnnealing, UniformRandom

    from toolkit.falsification.simulator import evaluate

    names = [f"z{k}" for k in range(pr.d)]

    @costfunc
    def cost(sample):
        z = np.array([sample.static[n] for n in names], dtype=float)
        return float(evaluate(pr, z[None, :])[0])

    opt = UniformRandom(min_cost=0) if optimizer == "UniformRandom" else DualAnnealing(min_cost=0)
    opts = TestOptions(static_inputs={n: (0.0, 1.0) for n in names}, iterations=budget, runs=1, seed=int(seed))
    runs = staliro(cost, opt, opts)
    costs = [e.cost for e in runs[0].evaluations]
    hit = next((k for k, c in enumerate(costs) if c < 0), None)
    return (None if hit is None else hit + 1), len(costs)


def _median(counts, budget):
    """Median with "not found" as more than the budget; ``(value, censored)``."""
    vals = sorted(math.inf if c is None else c for c in counts)
    m = float(np.median(vals))
    return (budget, True) if math.isinf(m) else (m, False)


def falsify_benchmark(
    seeds=(1, 2, 3, 4, 5), budget: int = 3000, uniform_budget: int = 20000, problems=None, progress=None
) -> list:
    """Rows ``{problem, method, counts, median, censored, found, seeds, budget, seconds, results}`` per problem
    and method; ``results`` holds the toolkit's :class:`~toolkit.falsification.FalsifyResult` per seed (CMA-ES only).
    Uniform sampling (batched, the problem's yardstick) gets ``uniform_budget``, the others ``budget``."""
    import importlib.util

    have_psy = importlib.util.find_spec("staliro") is not None
    rows = []
    for name in problems or PROBLEMS:
        pr = problem(name)
        methods = ["cftc falsify (CMA-ES)", "uniform (batched)"]
        methods += ["psy-taliro UniformRandom", "psy-taliro DualAnnealing"] if have_psy else []
        for meth in methods:
            t0 = time.perf_counter()
            counts, results = [], []
            cap = uniform_budget if meth.startswith("uniform") else budget
            for s in seeds:
                if meth.startswith("cftc"):
                    c, res = first_violation(pr, "cma", s, cap)
                    results.append(res)
                elif meth.startswith("uniform"):
                    c, _ = first_violation(pr, "uniform", s, cap)
                else:
                    c, _ = psy_taliro_first(pr, meth.split()[-1], s, cap)
                counts.append(c)
                if progress:
                    progress(name, meth, s, c)
            med, cens = _median(counts, cap)
            rows.append(
                {
                    "problem": name,
                    "method": meth,
                    "counts": counts,
                    "median": med,
                    "censored": cens,
                    "found": sum(c is not None for c in counts),
                    "seeds": len(seeds),
                    "budget": cap,
                    "seconds": time.perf_counter() - t0,
                    "results": results,
                }
            )
    return rows


def risk_benchmark(mc_runs: int = 100_000, seeds=(1, 2, 3, 4, 5), mc_box=(0.0285, 0.0285, 14.25), rare_box=None):
    """Crude MC against subset simulation on one event, and subset simulation's spread on a rarer one.

    Returns ``{"mc": RiskResult, "subset": [RiskResult per seed] (same event), "rare": [RiskResult per seed]}``.
    """
    from toolkit.falsification.risk import risk
    from toolkit.falsification.search import problem_of

    pr = problem_of("crossroad6", initial_pose=mc_box)
    out = {"box": mc_box, "mc": risk(pr, method="mc", n=mc_runs, seed=1)}
    out["subset"] = [risk(pr, seed=s) for s in seeds]
    if rare_box is not None:
        pr2 = problem_of("crossroad6", initial_pose=rare_box)
        out["rare_box"] = rare_box
        out["rare"] = [risk(pr2, seed=s) for s in seeds]
    return out
