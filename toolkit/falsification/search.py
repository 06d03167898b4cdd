"""Search for the worst case: minimise a robustness value over the uncertain inputs until it goes negative.

The search runs in the unit cube of :mod:`toolkit.falsification.inputs`. ``method="cma"`` is CMA-ES (the ``cma``
package) started at the centre of the box (the scenario as written) with step ``sigma0``, restarted with a
doubled population from a uniform random point whenever it stalls (IPOP: its own stopping rules, or
``STALL`` generations without a 1 % improvement of its best robustness); ``"ce"`` is the cross-entropy
method (a Gaussian refitted to the best tenth of each generation); ``"uniform"`` is uniform random sampling,
the baseline. Each generation is one batched call of the simulator (:func:`toolkit.falsification.simulator.evaluate`).

The search stops at the first generation holding a violation; the violation with the smallest index in that
generation is the first violation, and ``simulations`` counts every run up to and including it. It is replayed
the way ``cftc simulate`` runs its scenario file, and kept only if the replay violates too.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from toolkit.errors import ParameterError, fmt
from toolkit.falsification.inputs import InputSpace, input_space_from_dict
from toolkit.falsification.objectives import Objective
from toolkit.falsification.simulator import Problem, Replay, evaluate_on, make_problem, replay, seeds_of

__all__ = ["FalsifyStatus", "FalsifyResult", "falsify", "problem_of", "METHODS"]

METHODS = ("cma", "ce", "uniform")
#: CMA-ES restarts after this many generations without a 1 % improvement of the run's best robustness.
STALL = 15


class FalsifyStatus(str, Enum):
    """How the search ended; the value is the user's message."""

    FALSIFIED = "violation found"
    NOT_FOUND = "no violation found within the budget (not a proof)"
    INTERRUPTED = "interrupted before a violation was found (not a proof)"


@dataclass(frozen=True)
class FalsifyResult:
    """The outcome of :func:`falsify`.

    Attributes
    ----------
    status : FalsifyStatus
    property : str
        The property searched ("no collision", ...).
    simulations : int
        Runs up to and including the first violation (all runs when none was found).
    best_robustness : float
        The smallest robustness seen [m] (or [s] for "finishes by t"); < 0 when falsified.
    best_values : dict
        ``{input name: value}`` of the point with the smallest robustness (the counterexample when falsified).
    best_point : ndarray, shape (d,)
        That point in the unit cube.
    best_seed : int or None
        Its noise seed.
    history : tuple of (int, float)
        ``(simulations so far, best robustness so far)`` after each generation.
    counterexample : Replay or None
        The first violation run as ``cftc simulate`` runs its file (scenario mapping, collision pair and time).
    generations, restarts : int
    budget, seed : int
    method : str
    seconds : float
    unreproduced : int
        Violations of the batched search that the replay did not confirm (searched on).
    """

    status: FalsifyStatus
    property: str
    simulations: int
    best_robustness: float
    best_values: dict
    best_point: np.ndarray
    best_seed: int | None
    history: tuple
    counterexample: Replay | None
    generations: int
    restarts: int
    budget: int
    seed: int
    method: str
    seconds: float = 0.0
    unreproduced: int = 0
    stats: dict = field(default_factory=dict)

    @property
    def falsified(self) -> bool:
        return self.status is FalsifyStatus.FALSIFIED

    def message(self) -> str:
        """One line for the user."""
        if self.falsified:
            c = self.counterexample
            where = f": {'-'.join(c.robots)} collide at t = {c.time:g} s" if c and c.collided else ""
            return (
                f"{self.property}: violation found after {self.simulations} simulations "
                f"(robustness {self.best_robustness:.6g}){where}"
            )
        if self.status is FalsifyStatus.INTERRUPTED:
            return f"{self.property}: interrupted after {self.simulations} simulations, none found (not a proof)"
        return f"{self.property}: no violation found in {self.simulations} simulations (not a proof)"

    def __repr__(self) -> str:
        return f"FalsifyResult({self.message()})"


def problem_of(scenario, inputs=None, objective="collision", *, initial_pose=None, deadline=None, threads=1) -> Problem:
    """The :class:`~toolkit.falsification.simulator.Problem` of a scenario, an input spec and a property.

    ``inputs`` is an :class:`~toolkit.falsification.inputs.InputSpace`, a spec mapping, or None with
    ``initial_pose=(dx, dy, dtheta_deg)`` (every robot's offset within that box).
    """
    if isinstance(inputs, dict):
        inputs = input_space_from_dict(inputs)
    if inputs is None:
        if initial_pose is None:
            raise ParameterError("inputs: give an input spec or initial_pose=(dx, dy, dtheta_deg)")
        inputs = InputSpace(initial_pose=tuple(float(v) for v in initial_pose))
    elif initial_pose is not None:
        raise ParameterError("initial_pose: give it inside the input spec, not beside one")
    if not isinstance(objective, Objective):
        objective = Objective.parse(objective, deadline)
    return make_problem(scenario, inputs, objective, threads)


def _cma(d, rng, seed, popsize, sigma0, start):
    import cma

    opts = {"bounds": [0.0, 1.0], "seed": int(seed), "verbose": -9, "tolfun": 1e-12, "tolflatfitness": 3}
    if popsize:
        opts["popsize"] = int(popsize)
    return cma.CMAEvolutionStrategy(list(start), sigma0, opts)


def falsify(
    scenario,
    inputs=None,
    objective="collision",
    *,
    initial_pose=None,
    deadline=None,
    budget: int = 1000,
    seed: int = 1,
    method: str = "cma",
    population: int | None = None,
    sigma0: float = 0.3,
    client=None,
    progress=None,
    threads: int = 1,
) -> FalsifyResult:
    """Search the uncertain inputs of a scenario for a violation of a property.

    Parameters
    ----------
    scenario : str, path or dict
        A built-in name, a scenario file or a raw scenario mapping (or a ready :class:`Problem`).
    inputs : InputSpace, dict or None
        The uncertain inputs (see :mod:`toolkit.falsification.inputs`); or ``initial_pose``.
    objective : {"collision", "tube", "finish"} or Objective
        The property; "finish" needs ``deadline`` [s].
    budget : int
        At most this many simulations.
    seed : int
        Seed of the search (the same seed gives the same search).
    method : {"cma", "ce", "uniform"}
    population : int, optional
        Points per generation (default: CMA-ES's 4 + 3 ln d; 50 for "ce" and "uniform").
    sigma0 : float
        Initial CMA-ES step in the unit cube.
    client : distributed.Client, optional
        Generations are split over its workers.
    progress : callable, optional
        ``progress(simulations, budget, best_robustness)`` after each generation.

    Returns
    -------
    FalsifyResult
        Status INTERRUPTED (with everything found so far) after a KeyboardInterrupt.
    """
    if method not in METHODS:
        raise ParameterError(f"method: must be one of {', '.join(METHODS)}, got {fmt(method)}")
    if isinstance(budget, bool) or not isinstance(budget, (int, np.integer)) or budget < 1:
        raise ParameterError(f"budget: must be a whole number >= 1, got {fmt(budget)}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 1:
        raise ParameterError(f"seed: must be a whole number >= 1, got {fmt(seed)}")
    if population is not None and (not isinstance(population, (int, np.integer)) or population < 2):
        raise ParameterError(f"population: must be a whole number >= 2, got {fmt(population)}")
    if not (isinstance(sigma0, (int, float)) and 0 < sigma0 <= 1):
        raise ParameterError(f"sigma0: must be in (0, 1], got {fmt(sigma0)}")
    if isinstance(scenario, Problem):
        problem = scenario
    else:
        problem = problem_of(scenario, inputs, objective, initial_pose=initial_pose, deadline=deadline, threads=threads)
    return _search(problem, int(budget), int(seed), method, population, float(sigma0), client, progress)


def _search(problem, budget, seed, method, population, sigma0, client, progress):
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    d = problem.d
    dd = max(d, 2)  # CMA-ES needs two coordinates: a spare one is searched and ignored
    if d == 0:
        method = "uniform"
    sims, gens, restarts, unrepro = 0, 0, 0, 0
    best = (math.inf, np.full(d, 0.5), None)
    history = []
    found = None
    status = FalsifyStatus.NOT_FOUND
    es = _cma(dd, rng, seed, population, sigma0, np.full(dd, 0.5)) if method == "cma" else None
    pop = population or (es.popsize if es is not None else 50)
    mu, sd = np.full(dd, 0.5), np.full(dd, 0.3)  # the cross-entropy method's Gaussian
    run_best, stalled = math.inf, 0  # the current CMA-ES run's best, and generations since it improved by 1 %
    try:
        while sims < budget and found is None:
            if method == "cma":
                if es.stop() or stalled >= STALL:
                    restarts += 1
                    es = _cma(dd, rng, seed + restarts, 2 * es.popsize, sigma0, rng.uniform(0, 1, dd))
                    run_best, stalled = math.inf, 0
                Xs = es.ask()
                X = np.clip(np.array(Xs), 0.0, 1.0)
            elif method == "ce":
                X = np.clip(rng.normal(mu, sd, (pop, dd)), 0.0, 1.0)
            else:
                X = rng.uniform(0.0, 1.0, (pop, dd))
            m = min(len(X), budget - sims)
            seeds = seeds_of(problem, rng, m)
            f = evaluate_on(client, problem, X[:m, :d], seeds)
            gens += 1
            bad = np.flatnonzero(f < 0)
            for q in bad:  # the first violation that its scenario file reproduces
                rep = replay(problem, X[q, :d], None if seeds is None else seeds[q])
                if rep.robustness < 0:
                    found = (int(q), rep)
                    break
                unrepro += 1
                f[q] = max(f[q], 0.0)
            q_best = int(np.argmin(f)) if found is None else found[0]
            if f[q_best] < best[0]:
                best = (float(f[q_best]), X[q_best, :d].copy(), None if seeds is None else seeds[q_best])
            if found is not None:
                sims += found[0] + 1
                status = FalsifyStatus.FALSIFIED
            else:
                sims += m
                if method == "cma" and m == len(X):
                    es.tell(Xs, [float(v) if math.isfinite(v) else -1e300 for v in f])
                    low = float(np.min(f))
                    improved = low < run_best - 0.01 * abs(run_best) if math.isfinite(run_best) else True
                    run_best, stalled = min(run_best, low), (0 if improved else stalled + 1)
                elif method == "ce":
                    elite = X[np.argsort(f)[: max(2, m // 10)]]
                    mu, sd = elite.mean(axis=0), np.maximum(elite.std(axis=0), 1e-3)
            history.append((sims, best[0]))
            if progress is not None:
                progress(sims, budget, best[0])
    except KeyboardInterrupt:
        status = FalsifyStatus.INTERRUPTED
    values = {dm.name: float(v) for dm, v in zip(problem.dims, InputSpace.values(problem.dims, [best[1]])[0])}
    return FalsifyResult(
        status=status,
        property=problem.objective.describe(),
        simulations=sims,
        best_robustness=best[0],
        best_values=values,
        best_point=best[1],
        best_seed=best[2],
        history=tuple(history),
        counterexample=None if found is None else found[1],
        generations=gens,
        restarts=restarts,
        budget=budget,
        seed=seed,
        method=method,
        seconds=time.perf_counter() - t0,
        unreproduced=unrepro,
    )
