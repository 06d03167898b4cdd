"""The one adapter between the search and the fleet simulator: a batch of input points in, robustness values out.

Every call into the fleet package goes through this module (:func:`toolkit.fleet.batched.simulate_many` for
the batches, :func:`toolkit.fleet.harness.simulate` for the replay of a counterexample), so that the search
and the estimators never see a setup. A batch whose points change only the initial poses (and the noise
seeds) is one call of the compiled kernel on one shared setup; a point that changes start times, speeds or
fault onsets (or a planned fleet, whose plan depends on the initial poses) gets its own scenario, built from
the same raw mapping the counterexample file holds.

The initial pose of a point is computed exactly as :meth:`toolkit.scenarios.schema.Scenario.setup` computes
it from that file (the reference start pose plus the offset, the offset being the file's plus the value), so
a counterexample file reproduces the very run the search saw.
"""

from __future__ import annotations

import copy
import hashlib
import json
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path as FsPath

import numpy as np

from toolkit.errors import ScenarioError
from toolkit.falsification.inputs import SEED_RANGE, InputSpace
from toolkit.falsification.objectives import Objective, Outcome, Property, robustness

__all__ = ["Problem", "make_problem", "evaluate", "evaluate_on", "replay", "scenario_dict"]

_CACHE: dict = {}


@dataclass(frozen=True)
class Problem:
    """A scenario (raw mapping), its uncertain inputs and the property: picklable, sent to Dask workers.

    Attributes
    ----------
    raw : dict
        The scenario mapping (built-in or file), before validation.
    source : str
        Where it came from (``builtin:NAME`` or the file), for messages.
    base : str or None
        The directory relative paths of the scenario are resolved against.
    space : InputSpace
    objective : Objective
    dims : tuple of Dimension
    threads : int
        numba threads per batch (the results do not depend on it).
    """

    raw: dict
    source: str
    base: str | None
    space: InputSpace
    objective: Objective
    dims: tuple
    threads: int = 1

    @property
    def d(self) -> int:
        """Number of coordinates of the cube."""
        return len(self.dims)

    @property
    def digest(self) -> str:
        text = json.dumps([self.raw, repr(self.space), repr(self.objective)], sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def scenario_dict(scenario) -> tuple:
    """``(raw mapping, source, base directory)`` of a built-in name, a scenario file or a mapping."""
    from toolkit.scenarios.schema import builtin_names

    if isinstance(scenario, dict):
        return copy.deepcopy(scenario), "scenario", None
    from toolkit.yamlio import load_file, loads

    p = FsPath(str(scenario))
    if p.suffix in (".yaml", ".yml") or p.is_file():
        return load_file(p, "scenario file"), str(p), str(p.parent.resolve())
    f = resources.files("toolkit.scenarios") / "builtin" / f"{scenario}.yaml"
    if not f.is_file():
        known = ", ".join(builtin_names())
        raise ScenarioError(f"scenario: no such file or built-in {str(scenario)!r} (built-ins: {known})")
    return loads(f.read_text(), f"builtin:{scenario}"), f"builtin:{scenario}", None


def make_problem(scenario, space: InputSpace, objective: Objective, threads: int = 1) -> Problem:
    """Validate the scenario and the inputs against it (errors name the field) and build the problem."""
    raw, source, base = scenario_dict(scenario)
    sc = _validate(raw, source, base)
    dims = space.dimensions(sc.names)
    if space.noise_seed and sc.sensor() is None:
        raise ScenarioError(f"{source}: noise_seed: the scenario has no `sensing` block (no noise to seed)")
    if objective.prop is Property.FINISH and objective.deadline > sc.duration:
        raise ScenarioError(
            f"deadline: must be at most the scenario's duration {sc.duration:g} s, got {objective.deadline:g}"
        )
    if not dims and not space.noise_seed:
        raise ScenarioError("uncertain: no coordinate left (every half-width is 0)")
    return Problem(raw, source, base, space, objective, dims, int(threads))


def _validate(raw, source, base):
    from toolkit.scenarios.schema import scenario_from_dict

    return scenario_from_dict(copy.deepcopy(raw), source, base=base)


def _prepared(problem: Problem) -> dict:
    """Per process: the nominal scenario, its setup for the search, the reference start poses and the tubes."""
    key = problem.digest
    hit = _CACHE.get(key)
    if hit is None:
        from toolkit.fleet.batched import kernel_batch_reason

        if len(_CACHE) > 8:
            _CACHE.clear()
        sc = _validate(problem.raw, problem.source, problem.base)
        setup = _search_setup(sc, problem.objective)
        refs = setup.references
        why = kernel_batch_reason(setup)  # not empty: every point runs alone on the NumPy loop (slower, same values)
        per_point = problem.space.changes_setup or (sc.coordination and sc.method == "planned")
        hit = {"scenario": sc, "setup": setup, "start": refs.start_poses(), "per_point": per_point, "numpy": why}
        _CACHE[key] = hit
    return hit


def _search_setup(sc, objective):
    setup = sc.setup()
    # A collision ends the run (the robustness is then <= 0 already): the rest of it changes nothing.
    return replace(setup, stop_on_collision=objective.prop is Property.NO_COLLISION)


def _offsets(raw, dims, values):
    """The offsets (n, 3) [m, m, deg] of a point, as the counterexample file states them."""
    off = [[float(a) for a in r.get("offset", [0.0, 0.0, 0.0])] for r in raw["robots"]]
    for d, v in zip(dims, values):
        if d.kind in ("dx", "dy", "dtheta"):
            off[d.robot][("dx", "dy", "dtheta").index(d.kind)] += float(v)
    return np.array(off, dtype=float).reshape(-1, 3)


def _pose(start, off):
    """As :meth:`Scenario.setup`: the reference start pose plus the offset (heading in degrees)."""
    x0, y0, th0 = start
    return (x0 + off[:, 0], y0 + off[:, 1], th0 + np.radians(off[:, 2]))


def seeds_of(problem: Problem, rng, m: int):
    """``m`` noise seeds drawn from ``rng`` (None when the seeds are not uncertain)."""
    return [int(s) for s in rng.integers(0, SEED_RANGE, m)] if problem.space.noise_seed else None


def evaluate(problem: Problem, Z, seeds=None) -> np.ndarray:
    """Robustness of every point of a batch, shape (m, d) in the unit cube -> (m,).

    One call of the compiled kernel for the whole batch when the points share a setup; otherwise one
    scenario (and one kernel call) per point. A scenario the batched kernel does not run (see
    :func:`toolkit.fleet.batched.kernel_batch_reason`) runs point by point through the harness.
    """
    Z = np.atleast_2d(np.asarray(Z, dtype=float))
    m = Z.shape[0]
    if m == 0:
        return np.zeros(0)
    from toolkit.fleet.batched import kernel_batch_reason, simulate_many

    prep = _prepared(problem)
    V = InputSpace.values(problem.dims, Z) if problem.d else np.zeros((m, 0))
    names = prep["scenario"].names
    if not prep["per_point"] and not prep["numpy"]:
        setup = prep["setup"]
        poses = [_pose(prep["start"], _offsets(problem.raw, problem.dims, v)) for v in V]
        runs = simulate_many(setup, poses, seeds=seeds, threads=problem.threads)
        outs = [_summary_outcome(r, names) for r in runs]
        rho = [_tube(problem, setup, p) for p in poses]
    else:
        outs, rho = [], []
        for q, v in enumerate(V):
            if prep["per_point"]:
                raw = InputSpace.apply(problem.raw, problem.dims, v)
                setup = _search_setup(_validate(raw, problem.source, problem.base), problem.objective)
            else:
                pose = _pose(prep["start"], _offsets(problem.raw, problem.dims, v))
                setup = replace(prep["setup"], initial_pose=pose)
            seed = None if seeds is None else [seeds[q]]
            if prep["numpy"] or kernel_batch_reason(setup):
                from toolkit.fleet.harness import simulate

                if seed is not None:
                    setup = replace(setup, sensor=replace(setup.sensor, seed=seed[0]))
                outs.append(_result_outcome(simulate(setup)))
            else:
                run = simulate_many(setup, [setup.initial_pose], seeds=seed, threads=1)[0]
                outs.append(_summary_outcome(run, names))
            rho.append(_tube(problem, setup, setup.initial_pose))
    return np.array([robustness(problem.objective, o, r) for o, r in zip(outs, rho)], dtype=float)


def _summary_outcome(r, names) -> Outcome:
    """The :class:`Outcome` of a batched run (:class:`toolkit.fleet.batched.RunSummary`)."""
    fin = np.array([np.nan if r.finish_time[n] is None else r.finish_time[n] for n in names], dtype=float)
    return Outcome(float(r.min_distance), int(r.collisions), r.err, fin)


def _result_outcome(res) -> Outcome:
    """The :class:`Outcome` of a harness run (:class:`toolkit.fleet.harness.FleetResult`)."""
    K = len(res.v)
    err = np.hypot(res.x[:K] - res.x_ref, res.y[:K] - res.y_ref)
    fin = np.array([np.nan if res.finish_time[n] is None else res.finish_time[n] for n in res.names], dtype=float)
    return Outcome(float(res.min_distance), len(res.collisions), err, fin)


def _tube(problem, setup, pose):
    """Tube radii rho (19) of the run's own initial pose [m], shape (n,) ("stays in its tube" only, else None)."""
    if problem.objective.prop is not Property.TUBE:
        return None
    from toolkit.verify.dryrun import tracking_tubes

    return tracking_tubes(setup.controller, setup.references, pose)[1]


def _evaluate_chunk(problem, Z, seeds):
    """A Dask task: :func:`evaluate` on one chunk (importable, so worker processes can run it)."""
    return evaluate(problem, Z, seeds)


def evaluate_on(client, problem: Problem, Z, seeds=None) -> np.ndarray:
    """:func:`evaluate` with the batch split over the workers of a Dask ``client`` (None: in this process)."""
    Z = np.atleast_2d(np.asarray(Z, dtype=float))
    if client is None or Z.shape[0] < 2:
        return evaluate(problem, Z, seeds)
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    parts = np.array_split(np.arange(Z.shape[0]), min(workers, Z.shape[0]))
    futs = client.map(
        _evaluate_chunk,
        [problem] * len(parts),
        [Z[p] for p in parts],
        [None if seeds is None else [seeds[i] for i in p] for p in parts],
        pure=False,
    )
    try:
        return np.concatenate(client.gather(futs))
    except BaseException:
        client.cancel(futs)
        raise


@dataclass(frozen=True)
class Replay:
    """A point run as ``cftc simulate`` runs its scenario file.

    Attributes
    ----------
    scenario : dict
        The raw scenario mapping of the point (the counterexample file's content).
    collided : bool
    robots : tuple of str
        The first collision's pair (empty when none).
    time : float or None
        The first collision's time [s].
    min_distance : float
        [m].
    robustness : float
        Of the objective on this run.
    """

    scenario: dict
    collided: bool
    robots: tuple
    time: float | None
    min_distance: float
    robustness: float


def replay(problem: Problem, z, seed=None) -> Replay:
    """Run one point through :func:`toolkit.fleet.harness.simulate` on the scenario of its file."""
    from toolkit.fleet.harness import simulate

    v = InputSpace.values(problem.dims, np.atleast_2d(z))[0] if problem.d else np.zeros(0)
    raw = InputSpace.apply(problem.raw, problem.dims, v, seed=seed)
    name = raw.get("name", "scenario")
    raw["name"] = f"{name}-counterexample"
    sc = _validate(raw, problem.source, problem.base)
    setup = sc.setup()
    res = simulate(setup)
    first = min(res.collisions, key=lambda c: c.time) if res.collisions else None
    outcome = _result_outcome(res)
    return Replay(
        scenario=raw,
        collided=first is not None,
        robots=tuple(first.robots) if first else (),
        time=float(first.time) if first else None,
        min_distance=float(res.min_distance),
        robustness=robustness(problem.objective, outcome, _tube(problem, setup, setup.initial_pose)),
    )
