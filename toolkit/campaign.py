"""Campaigns: Monte Carlo runs and parameter sweeps of fleet scenarios, in-process or on Dask.

A campaign file (strict YAML; every error names the file, the field path and the value)::

    name: gamma-noise
    scenario: paper-exp2            # a built-in name, a file (relative to the campaign file) or a mapping
    vary:                           # cartesian product of dotted keys of the RAW scenario dict
      coordination.gamma: [0.05, 0.1, 0.15]
      robots[*].profile.constant: [0.03, 0.05]     # [i] one list item, [*] every item
    seeds: 20                       # replicates per combination
    seed: 2009                      # campaign seed; replicate k uses the same derived seed in every
                                    # combination (common random numbers: combinations differ only
                                    # in the varied values). When the scenario senses (a `sensing`
                                    # block, or a varied sensing key), that seed is the run's
                                    # `sensing.seed`, so the noise differs per replicate.
    random_fleet: {robots: [4, 10], count: 100, seed: 1}   # instead of `scenario` and `seeds`: replicate
                                    # k runs fleet k of toolkit.fleetgen.random_fleet, seeded from the
                                    # campaign seed, the generator seed and k (the same fleet in every
                                    # combination); optional `side` [m] of the floor
    perturb: {initial_pose: [0.01, 0.01, 5.0]}      # per replicate: normal noise on the initial pose
                                                    # [m, m, deg] (std), drawn from the run's seed
    metrics: [collisions, min_distance, completed, makespan, rms_error, settle_time, verdict]
    engine: auto                    # auto | fleet | compiled (single robot: the compiled C loop)
    task_seconds: 1.0               # target length of one task (runs are batched to about this)

Every combination is applied to a deep copy of the scenario mapping and re-validated through
:func:`toolkit.scenarios.schema.scenario_from_dict` before anything runs, so a key the schema does
not know is an error, and keys that the schema gains later work without a change here. The rows
are a pure function of the campaign file: a run's row depends on its index only, never on which
worker ran it or in which batch, so sorted rows are identical for any number of workers.

This module computes; :mod:`toolkit.cli.campaign` writes ``runs.csv`` and ``summary.md``.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import io
import itertools
import json
import math
import re
import time
from dataclasses import dataclass, field, replace
from enum import Enum
from functools import cached_property
from importlib import resources
from pathlib import Path as FsPath

import numpy as np

from .errors import FileFormatError, ScenarioError, ToolkitError, fmt

__all__ = [
    "CampaignSpec",
    "CampaignResult",
    "CampaignStatus",
    "RandomFleets",
    "Run",
    "load_campaign",
    "campaign_from_dict",
    "builtin_campaigns",
    "expand",
    "run",
    "run_batch",
    "run_scenario_dict",
    "columns",
    "format_rows",
    "parse_rows",
    "summary_markdown",
    "wilson_interval",
    "aggregate",
    "breakdown",
    "predicted_sample_time_bound",
]

METRICS = (
    "collisions",
    "min_distance",
    "completed",
    "makespan",
    "rms_error",
    "settle_time",
    "final_error",
    "max_abs_v",
    "max_abs_omega",
    "verdict",
    "outcome",
)
_TOP = {
    "name",
    "description",
    "scenario",
    "vary",
    "seeds",
    "seed",
    "random_fleet",
    "metrics",
    "perturb",
    "engine",
    "task_seconds",
    "settle_tolerance",
}
_KEY = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+|\*)\])?$")
_FLEET_KEYS = {"robots", "count", "seed", "side"}
_FLEET_STREAM = 0x666C6565  # spawn key of the fleet seeds ("flee"), apart from the run seeds


class CampaignError(ScenarioError):
    """A campaign file or specification is malformed; the message names the field path."""


@dataclass(frozen=True)
class RandomFleets:
    """The ``random_fleet`` block: fleets of :func:`toolkit.fleetgen.random_fleet`, one per replicate.

    Attributes
    ----------
    robots : (int, int)
        Inclusive range of the number of robots of a fleet.
    count : int
        Number of fleets (the replicates of every combination).
    seed : int
        Generator seed S; fleet k is seeded by ``SeedSequence([campaign seed, S, k], spawn_key=(_FLEET_STREAM,))``.
    side : float
        Side of the square floor [m].
    """

    robots: tuple
    count: int
    seed: int
    side: float = 2.0

    def fleet_seed(self, campaign_seed: int, k: int) -> int:
        """The ``random_fleet`` seed of fleet ``k`` (a 32-bit integer, independent of the run's seed).

        SeedSequence reads its entropy list as one integer, so ``[c, S, 0]`` is ``[c, S]``, the entropy of
        the run seed of replicate S: the spawn key puts the fleets in their own stream family.
        """
        ss = np.random.SeedSequence([campaign_seed, self.seed, k], spawn_key=(_FLEET_STREAM,))
        return int(ss.generate_state(1, dtype=np.uint32)[0])

    def scenario(self, campaign_seed: int, k: int) -> dict:
        """The raw scenario mapping of fleet ``k``."""
        from .fleetgen import random_fleet

        return random_fleet(self.fleet_seed(campaign_seed, k), robots=self.robots, side=self.side)


@dataclass(frozen=True)
class CampaignSpec:
    """A validated campaign.

    Attributes
    ----------
    name, description, source : str
    scenario : dict
        The raw scenario mapping every run starts from (empty with ``random_fleet``).
    scenario_base : str or None
        Directory that relative path files of the scenario are resolved against.
    vary : tuple of (str, tuple)
        Dotted keys and their values, in file order.
    seeds : int
        Replicates per combination.
    seed : int
        Campaign seed.
    perturb_pose : tuple of 3 float or None
        Standard deviations of the initial-pose noise [m, m, deg].
    metrics : tuple of str
    engine : {"auto", "fleet", "compiled"}
    task_seconds : float
        Target duration of one task [s].
    settle_tolerance : float
        Position error below which a robot counts as settled [m].
    random_fleet : RandomFleets or None
        Generated fleets instead of ``scenario``: replicate k runs fleet k (``seeds`` is the count).
    """

    name: str
    description: str
    source: str
    scenario: dict
    scenario_base: str | None
    vary: tuple
    seeds: int
    seed: int
    perturb_pose: tuple | None
    metrics: tuple
    engine: str = "auto"
    task_seconds: float = 1.0
    settle_tolerance: float = 0.005
    random_fleet: RandomFleets | None = None

    @property
    def combinations(self) -> list:
        """Every combination of the varied values, as tuples in the order of ``vary``."""
        return list(itertools.product(*(vals for _, vals in self.vary)))

    @property
    def n_runs(self) -> int:
        return len(self.combinations) * self.seeds

    @cached_property
    def digest(self) -> str:
        """A hash of everything that determines the rows (to refuse resuming a different campaign)."""
        data = {
            "scenario": self.scenario,
            "vary": [[k, list(v)] for k, v in self.vary],
            "seeds": self.seeds,
            "seed": self.seed,
            "perturb": self.perturb_pose,
            "metrics": list(self.metrics),
            "engine": self.engine,
            "settle": self.settle_tolerance,
        }
        # Keys added only when used, so the digests (and --resume) of campaigns without them are unchanged;
        # a sensing campaign written before the noise was seeded per run must not be resumed.
        if self.random_fleet is not None:
            rf = self.random_fleet
            data["random_fleet"] = [list(rf.robots), rf.count, rf.seed, rf.side]
        if _senses(self):
            data["sensing_seed"] = "per run"
        payload = json.dumps(data, sort_keys=True, default=str)
        return hashlib.sha256(payload.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Run:
    """One run: its index (the row order), combination, replicate, varied values, seed, and fleet seed.

    ``fleet_seed`` is the :func:`toolkit.fleetgen.random_fleet` seed of the run's fleet (None without
    ``random_fleet``).
    """

    index: int
    combination: int
    replicate: int
    values: tuple
    seed: int
    fleet_seed: int | None = None


# ------------------------------------------------------------------ loading
def builtin_campaigns() -> list[str]:
    """Names of the campaign files shipped with the toolkit."""
    folder = resources.files("toolkit.scenarios") / "campaigns"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_campaign(ref: str) -> CampaignSpec:
    """Load a campaign from a file or by built-in name (``sample-time``, ``gamma-noise``, ``gains``)."""
    import yaml

    p = FsPath(ref)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.is_file():
            raise FileFormatError(f"{ref}: no such campaign file (built-ins: {', '.join(builtin_campaigns())})")
        text, source, base = p.read_text(), str(p), p.parent
    else:
        f = resources.files("toolkit.scenarios") / "campaigns" / f"{ref}.yaml"
        if not f.is_file():
            raise FileFormatError(
                f"{ref}: no such campaign file or built-in (built-ins: {', '.join(builtin_campaigns())})"
            )
        text, source, base = f.read_text(), f"builtin-campaign:{ref}", None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise FileFormatError(f"{source}: not valid YAML" + (f" (line {mark.line + 1})" if mark else "")) from None
    return campaign_from_dict(data, source=source, base=base)


def _err(source, fieldpath, msg):
    return CampaignError(f"{source}: {fieldpath}: {msg}")


def _int(source, value, fieldpath, lo):
    if isinstance(value, bool) or not isinstance(value, int) or value < lo:
        raise _err(source, fieldpath, f"must be an integer >= {lo}, got {fmt(value)}")
    return int(value)


def _pos(source, value, fieldpath, nonneg=False):
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or not (value >= 0 if nonneg else value > 0)
    ):
        raise _err(source, fieldpath, f"must be a number {'>= 0' if nonneg else '> 0'}, got {fmt(value)}")
    return float(value)


def campaign_from_dict(data, source: str = "campaign", base=None) -> CampaignSpec:
    """Validate a campaign mapping; every combination is re-validated by the scenario schema.

    Raises
    ------
    CampaignError
        Unknown key, bad value, a varied key the scenario schema rejects, or an empty product.
    """
    if not isinstance(data, dict):
        raise _err(source, "(top level)", f"must be a mapping, got {fmt(data)}")
    for k in data:
        if k not in _TOP:
            raise _err(source, k, f"unknown key (expected one of {', '.join(sorted(_TOP))})")
    rf = data.get("random_fleet")
    fleets = None
    if rf is not None:
        fleets = _random_fleets(source, rf)
        for k in ("scenario", "seeds"):
            if k in data:
                raise _err(
                    source,
                    k,
                    "not allowed with random_fleet (the fleets are the scenarios and "
                    f"random_fleet.count the replicates), got {fmt(data[k])}",
                )
        if data.get("engine", "auto") == "compiled":
            raise _err(source, "engine", "compiled runs one fixed single-robot scenario, not random fleets")
    elif "scenario" not in data:
        raise _err(source, "scenario", "missing")
    sc_ref = data.get("scenario")
    scen_base = None
    if fleets is not None:
        raw, scen_base = {}, None if base is None else str(base)
    elif isinstance(sc_ref, dict):
        raw, sc_source = copy.deepcopy(sc_ref), f"{source}: scenario"
        scen_base = None if base is None else str(base)
    elif isinstance(sc_ref, str):
        raw, sc_source, scen_base = _raw_scenario(sc_ref, source, base)
    else:
        raise _err(source, "scenario", f"must be a built-in name, a file or a mapping, got {fmt(sc_ref)}")
    vary_in = data.get("vary") or {}
    if not isinstance(vary_in, dict):
        raise _err(source, "vary", f"must be a mapping of dotted keys to lists, got {fmt(vary_in)}")
    vary = []
    for key, vals in vary_in.items():
        if not isinstance(key, str) or not all(_KEY.match(part) for part in key.split(".")):
            raise _err(source, f"vary.{key}", "must be a dotted key such as coordination.gamma or robots[0].offset")
        if not isinstance(vals, list):
            raise _err(source, f"vary.{key}", f"must be a list of values, got {fmt(vals)}")
        if not vals:
            raise _err(source, f"vary.{key}", "empty list: the product of the varied values is empty")
        vary.append((key, tuple(vals)))
    seeds = fleets.count if fleets is not None else _int(source, data.get("seeds", 1), "seeds", 1)
    seed = _int(source, data.get("seed", 0), "seed", 0)
    pert = data.get("perturb")
    perturb = None
    if pert is not None:
        if not isinstance(pert, dict) or set(pert) - {"initial_pose"}:
            raise _err(source, "perturb", f"must be {{initial_pose: [sx, sy, sdeg]}}, got {fmt(pert)}")
        ip = pert.get("initial_pose")
        if not isinstance(ip, list) or len(ip) != 3:
            raise _err(source, "perturb.initial_pose", f"must be [sx, sy, sdeg] (std, m, m, deg), got {fmt(ip)}")
        perturb = tuple(_pos(source, v, f"perturb.initial_pose[{i}]", nonneg=True) for i, v in enumerate(ip))
    mets = data.get("metrics", list(METRICS))
    if not isinstance(mets, list) or not mets:
        raise _err(source, "metrics", f"must be a non-empty list, got {fmt(mets)}")
    for i, m in enumerate(mets):
        if m not in METRICS:
            raise _err(source, f"metrics[{i}]", f"unknown metric {fmt(m)} (expected one of {', '.join(METRICS)})")
    engine = data.get("engine", "auto")
    if engine not in ("auto", "fleet", "compiled"):
        raise _err(source, "engine", f"must be auto, fleet or compiled, got {fmt(engine)}")
    spec = CampaignSpec(
        name=str(data.get("name", FsPath(source).stem)),
        description=str(data.get("description", "")).strip(),
        source=source,
        scenario=raw,
        scenario_base=scen_base,
        vary=tuple(vary),
        seeds=seeds,
        seed=seed,
        perturb_pose=perturb,
        metrics=tuple(dict.fromkeys(mets)),
        engine=engine,
        task_seconds=_pos(source, data.get("task_seconds", 1.0), "task_seconds"),
        settle_tolerance=_pos(source, data.get("settle_tolerance", 0.005), "settle_tolerance"),
        random_fleet=fleets,
    )
    # Every combination through the schema, before anything runs (with random fleets: on fleet 0; the
    # generator's fleets are valid scenarios by construction, and one that is not becomes an error row).
    robots = None
    for values in spec.combinations:
        sc = _scenario(spec, values)
        if robots is not None and len(sc.robots) != robots and spec.engine == "compiled":
            raise _err(source, "engine", "compiled needs the same single robot in every combination")
        robots = len(sc.robots)
        if spec.engine == "compiled" and not _ideal(sc):
            # The compiled loop is the paper's ideal loop: it would silently drop the noise or the motors.
            raise _err(
                source,
                "engine",
                "compiled runs the ideal loop only: the scenario has sensing, actuation or faults (use engine: fleet)",
            )
    if spec.engine == "compiled" and robots != 1:
        raise _err(source, "engine", f"compiled runs single-robot scenarios only, got {robots} robots")
    return spec


def _ideal(sc) -> bool:
    """No sensor, actuator or fault model: what the compiled single-robot loop simulates."""
    return sc.sensor() is None and sc.actuator() is None and sc.fault_schedule() is None


def _random_fleets(source, rf) -> RandomFleets:
    if not isinstance(rf, dict):
        raise _err(source, "random_fleet", f"must be a mapping {{robots: [lo, hi], count: N, seed: S}}, got {fmt(rf)}")
    for k in rf:
        if k not in _FLEET_KEYS:
            raise _err(source, f"random_fleet.{k}", f"unknown key (expected one of {', '.join(sorted(_FLEET_KEYS))})")
    for k in ("robots", "count"):
        if k not in rf:
            raise _err(source, f"random_fleet.{k}", "missing")
    rb = rf["robots"]
    if isinstance(rb, list) and len(rb) == 2:
        lo = _int(source, rb[0], "random_fleet.robots[0]", 1)
        hi = _int(source, rb[1], "random_fleet.robots[1]", lo)
    elif isinstance(rb, int) and not isinstance(rb, bool):
        lo = hi = _int(source, rb, "random_fleet.robots", 1)
    else:
        raise _err(source, "random_fleet.robots", f"must be a count or a range [lo, hi], got {fmt(rb)}")
    return RandomFleets(
        robots=(lo, hi),
        count=_int(source, rf["count"], "random_fleet.count", 1),
        seed=_int(source, rf.get("seed", 0), "random_fleet.seed", 0),
        side=_pos(source, rf.get("side", 2.0), "random_fleet.side"),
    )


def _raw_scenario(ref, source, base):
    import yaml

    from .scenarios.schema import builtin_names

    p = FsPath(ref) if base is None or FsPath(ref).is_absolute() else FsPath(base) / ref
    if p.suffix in (".yaml", ".yml"):
        if not p.is_file():
            raise _err(source, "scenario", f"no such scenario file {str(p)!r}")
        text, src, sbase = p.read_text(), str(p), str(p.parent)
    else:
        f = resources.files("toolkit.scenarios") / "builtin" / f"{ref}.yaml"
        if not f.is_file():
            raise _err(source, "scenario", f"no such built-in {ref!r} (built-ins: {', '.join(builtin_names())})")
        text, src, sbase = f.read_text(), f"builtin:{ref}", None
    try:
        return yaml.safe_load(text), src, sbase
    except yaml.YAMLError:
        raise _err(source, "scenario", f"{src} is not valid YAML") from None


def _set_key(raw: dict, key: str, value, source: str):
    """Set a dotted key (``a.b[2].c``, ``robots[*].x``) in a raw mapping, creating missing mappings."""
    targets = [raw]
    parts = key.split(".")
    for depth, part in enumerate(parts):
        name, idx = _KEY.match(part).groups()
        last = depth == len(parts) - 1
        nxt = []
        for t in targets:
            if not isinstance(t, dict):
                raise _err(source, f"vary.{key}", f"{'.'.join(parts[:depth])} is not a mapping in the scenario")
            if idx is None:
                if last:
                    t[name] = copy.deepcopy(value)
                else:
                    nxt.append(t.setdefault(name, {}))
                continue
            lst = t.get(name)
            if not isinstance(lst, list):
                raise _err(source, f"vary.{key}", f"{name} is not a list in the scenario")
            items = range(len(lst)) if idx == "*" else [int(idx)]
            for i in items:
                if i >= len(lst):
                    raise _err(source, f"vary.{key}", f"{name}[{i}] does not exist (the list has {len(lst)} items)")
                if last:
                    lst[i] = copy.deepcopy(value)
                else:
                    nxt.append(lst[i])
        targets = nxt


def _combination_dict(spec: CampaignSpec, values, replicate: int = 0) -> dict:
    """The raw scenario of a combination (with random fleets: on the replicate's fleet), before any seed."""
    if spec.random_fleet is None:
        raw = copy.deepcopy(spec.scenario)
    else:
        raw = spec.random_fleet.scenario(spec.seed, replicate)
    for (key, _), val in zip(spec.vary, values):
        _set_key(raw, key, val, spec.source)
    return raw


def _senses(spec: CampaignSpec) -> bool:
    """Whether the base scenario or a varied key has a sensing block (the noise seed is then per run)."""
    base = spec.scenario if isinstance(spec.scenario, dict) else {}
    robots = base.get("robots") if isinstance(base.get("robots"), list) else []
    return (
        bool(base.get("sensing"))
        or any(isinstance(r, dict) and r.get("sensing") for r in robots)
        or any("sensing" in re.split(r"[.\[]", k) for k, _ in spec.vary)
    )


def _sets_sensing_seed(spec: CampaignSpec) -> bool:
    """Whether the file chooses the noise seed itself (a varied ``sensing.seed``): then it is not replaced."""
    return any(k == "sensing.seed" for k, _ in spec.vary)


def run_scenario_dict(spec: CampaignSpec, r: Run) -> dict:
    """The raw scenario mapping that run ``r`` simulates (what :func:`scenario_from_dict` validates).

    The combination's values applied to the base scenario (or to the run's random fleet), and, when
    that scenario has a measure stage (a non-empty ``sensing``), ``sensing.seed`` set to the run's
    seed, so every replicate draws its own noise and the same seed gives the same noise. A varied
    ``sensing.seed`` is kept as given. Runs without sensing get no seed key, so their rows are what
    they were before noise seeds existed. The initial-pose perturbation is not part of the mapping.
    """
    raw = _combination_dict(spec, r.values, r.replicate)
    if not _sets_sensing_seed(spec) and _prepared(spec, r)["setup"].sensor is not None:
        sensing = raw.get("sensing")
        raw["sensing"] = {**(sensing if isinstance(sensing, dict) else {}), "seed": int(r.seed)}
    return raw


def _scenario(spec: CampaignSpec, values, replicate: int = 0):
    from .scenarios.schema import scenario_from_dict

    raw = _combination_dict(spec, values, replicate)
    try:
        return scenario_from_dict(
            raw,
            source=f"{spec.source}: scenario",
            base=None if spec.scenario_base is None else FsPath(spec.scenario_base),
        )
    except ToolkitError as exc:
        what = ", ".join(f"{k} = {fmt(v)}" for (k, _), v in zip(spec.vary, values))
        raise CampaignError(f"{exc} (with {what})" if what else str(exc)) from None


# ------------------------------------------------------------------ runs
def _replicate_seed(campaign_seed: int, replicate: int) -> int:
    return int(np.random.SeedSequence([campaign_seed, replicate]).generate_state(1, dtype=np.uint32)[0])


def expand(spec: CampaignSpec) -> list[Run]:
    """Every run of the campaign, in row order (combination-major)."""
    seeds = [_replicate_seed(spec.seed, k) for k in range(spec.seeds)]
    rf = spec.random_fleet
    fleets = [None if rf is None else rf.fleet_seed(spec.seed, k) for k in range(spec.seeds)]
    return [
        Run(c * spec.seeds + k, c, k, values, seeds[k], fleets[k])
        for c, values in enumerate(spec.combinations)
        for k in range(spec.seeds)
    ]


def columns(spec: CampaignSpec) -> list[str]:
    """The header of ``runs.csv`` (with random fleets also each fleet's generator seed and size)."""
    fleet = ["fleet_seed", "robots"] if spec.random_fleet is not None else []
    return [
        "run",
        "combination",
        "replicate",
        "seed",
        *fleet,
        *[k for k, _ in spec.vary],
        *spec.metrics,
        "status",
        "error",
    ]


_CACHE: dict = {}


def _prepared(spec: CampaignSpec, r: Run):
    """Per-process cache of a run's combination (and fleet): scenario, setup, compiled references and loop.

    The noise seed is not part of it: :func:`_run_one` sets it on the cached setup's sensor, which is
    what validating :func:`run_scenario_dict` would give (``sensing.seed`` only reaches the sensor).
    """
    key = (spec.digest, json.dumps(list(r.values), default=str), r.replicate if spec.random_fleet else None)
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) > 64:
            _CACHE.clear()
        sc = _scenario(spec, r.values, r.replicate)
        engine = spec.engine
        if engine == "auto":
            engine = "compiled" if len(sc.robots) == 1 and _ideal(sc) else "fleet"
        hit = {"scenario": sc, "engine": engine, "setup": sc.setup()}
        if engine == "compiled":
            hit.update(_compiled_prep(sc))
        _CACHE[key] = hit
    return hit


def _compiled_prep(sc):
    """References of a single uncoordinated robot exactly as the fleet loop computes them (factor 1)."""
    from .assumptions import check_references
    from .compiled import CompiledLoop

    refs = sc.references()
    T, K = float(sc.sample_time), int(round(sc.duration / sc.sample_time))
    start = refs.start_time
    tau = np.zeros(refs.n)
    S = np.empty((K + 1, refs.n))
    VR = np.empty((K, refs.n))
    fin = np.full(refs.n, np.nan)
    for k in range(K):  # the loop's own clock arithmetic (not a closed form), so the references are identical
        t = k * T
        s, v_prof, _ = refs.profile_at(tau)
        S[k] = s
        VR[k] = np.where(t >= start, v_prof, 0.0)
        tau = tau + 1.0 * np.clip(t + T - start, 0.0, T)
        newly = np.isnan(fin) & (tau >= refs.duration)
        fin[newly] = t + T
    S[K] = refs.profile_at(tau)[0]
    xr, yr, thr, kappa = refs.pose_and_curvature(S[:K])
    WR = kappa * VR
    R = np.vstack([xr[:, 0], yr[:, 0], thr[:, 0], VR[:, 0], WR[:, 0]])
    t_all = np.arange(K + 1) * T
    chk = check_references(
        t_all[:K], VR, WR, sc.controller, sc.names, label="coordinated references", a_ref_max=sc.a_ref_max
    )
    end_pose = refs.pose(S[K])
    return {
        "R": R,
        "loop": CompiledLoop(sc.controller, K, T),
        "K": K,
        "T": T,
        "t": t_all,
        "tau_done": bool(tau[0] >= refs.duration[0]),
        "finish": fin[0],
        "end_pose": (end_pose[0][0], end_pose[1][0]),
        "verdict_holds": chk.holds,
    }


def _initial_pose(sc, setup_pose, spec: CampaignSpec, seed: int):
    if spec.perturb_pose is None:
        return setup_pose
    rng = np.random.default_rng(seed)
    sx, sy, sdeg = spec.perturb_pose
    n = len(sc.robots)
    noise = rng.normal(0.0, 1.0, (3, n)) * np.array([sx, sy, math.radians(sdeg)])[:, None]
    return tuple(np.asarray(p, dtype=float) + noise[i] for i, p in enumerate(setup_pose))


def _settle(t, err, tol):
    """Time after which every robot's position error stays below ``tol`` (NaN if it ends above)."""
    above = err > tol  # (K, n)
    if above[-1].any():
        return math.nan
    if not above.any():
        return 0.0
    last = np.max(np.where(above.any(axis=1))[0])
    return float(t[last + 1])


def _run_one(spec: CampaignSpec, r: Run) -> dict:
    prep = _prepared(spec, r)
    sc, setup = prep["scenario"], prep["setup"]
    if setup.sensor is not None and not _sets_sensing_seed(spec):
        setup = replace(setup, sensor=replace(setup.sensor, seed=int(r.seed)))  # sensing.seed = the run's seed
    pose0 = _initial_pose(sc, setup.initial_pose, spec, r.seed)
    if prep["engine"] == "compiled":
        X, U = prep["loop"](np.array([p[0] for p in pose0]), prep["R"])
        R, t = prep["R"], prep["t"]
        K = prep["K"]
        x = np.concatenate([[pose0[0][0]], X[0]])
        y = np.concatenate([[pose0[1][0]], X[1]])
        err = np.hypot(x[:K] - R[0], y[:K] - R[1])[:, None]
        ex, ey = prep["end_pose"]
        done = prep["tau_done"] and float(np.hypot(x[K] - ex, y[K] - ey)) <= setup.completion_tolerance
        # As FleetResult.metrics(): the final pose against the reference of the last sample.
        final = float(np.hypot(x[K] - R[0, K - 1], y[K] - R[1, K - 1]))
        m = {
            "collisions": 0,
            "min_distance": math.inf,
            "completed": done,
            "makespan": prep["finish"] if done else math.nan,
            "final_error": final,
            "max_abs_v": float(np.max(np.abs(U[0]))),
            "max_abs_omega": float(np.max(np.abs(U[1]))),
            "verdict": "holds" if prep["verdict_holds"] else "fails",
            "outcome": "completed" if done else "incomplete",
        }
    else:
        from . import fleet

        res = fleet.simulate(replace(setup, initial_pose=pose0))
        mt = res.metrics()
        K = len(res.v)
        err = np.hypot(res.x[:K] - res.x_ref, res.y[:K] - res.y_ref)
        t = res.t
        fin = list(mt["finish_time"].values())
        done = all(mt["completed"].values())
        m = {
            "collisions": len(mt["collisions"]),
            "min_distance": float(mt["min_distance"]),
            "completed": done,
            "makespan": max(fin) if done and all(f is not None for f in fin) else math.nan,
            "final_error": max(mt["final_position_error"].values()),
            "max_abs_v": mt["max_abs_v"],
            "max_abs_omega": mt["max_abs_omega"],
            "verdict": "holds" if (mt.get("theorem1") or {}).get("holds") else "fails",
            "outcome": mt["status"],
        }
    m["robots"] = len(sc.robots)
    m["rms_error"] = float(np.sqrt(np.mean(err**2)))
    m["settle_time"] = _settle(t, err, spec.settle_tolerance)
    return m


def run_batch(spec: CampaignSpec, runs: list) -> list[dict]:
    """Run a batch (on a worker or in-process); a run that raises becomes a row with its error.

    Returns
    -------
    list of dict
        One row per run (the columns of :func:`columns`), values already formatted as strings.
    """
    rows = []
    for r in runs:
        row = {
            "run": r.index,
            "combination": r.combination,
            "replicate": r.replicate,
            "seed": r.seed,
            "fleet_seed": r.fleet_seed,
            "robots": "",
        }
        row.update({k: v for (k, _), v in zip(spec.vary, r.values)})
        try:
            m = _run_one(spec, r)
            row.update({k: m[k] for k in spec.metrics})
            row["robots"] = m["robots"]
            row["status"], row["error"] = "ok", ""
        except Exception as exc:  # recorded, not fatal: a campaign must survive one bad run
            row.update({k: "" for k in spec.metrics})
            msg = " ".join(str(exc).split())[:300]
            row["status"], row["error"] = "error", f"{type(exc).__name__}: {msg}"
        rows.append({c: _cell(row[c]) for c in columns(spec)})
    return rows


def _cell(v) -> str:
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return ""
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        # 12 significant digits: identical on every worker, and robust to last-bit libm differences across machines.
        return format(v, ".12g")
    if isinstance(v, (list, dict)):
        return json.dumps(v, sort_keys=True)
    return str(v)


def format_rows(spec: CampaignSpec, rows, header: bool = True) -> str:
    """Rows as CSV text (``\\n`` line ends), in the given order."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns(spec), lineterminator="\n")
    if header:
        w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def parse_rows(spec: CampaignSpec, text: str) -> list[dict]:
    """Rows of a (possibly cut-off) ``runs.csv``; raises if its header is not this campaign's."""
    if not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]  # a line cut by a killed writer is not a row
    lines = list(csv.reader(io.StringIO(text)))
    if not lines:
        return []
    cols = columns(spec)
    if lines[0] != cols:
        raise CampaignError(f"runs.csv: header {','.join(lines[0])!r} is not this campaign's")
    return [dict(zip(cols, ln)) for ln in lines[1:] if len(ln) == len(cols)]


# ------------------------------------------------------------------ running
class CampaignStatus(str, Enum):
    """Whether every run finished; the value is the user's message."""

    COMPLETE = "every run finished"
    PARTIAL = "interrupted: some runs are missing (run again with --resume)"


@dataclass(frozen=True)
class CampaignResult:
    """The rows of a campaign (sorted by run index) and how it ran."""

    spec: CampaignSpec
    rows: tuple
    status: CampaignStatus
    stats: dict = field(default_factory=dict)

    @property
    def table(self):
        """A pandas DataFrame when pandas is installed, else the list of row dicts (strings)."""
        try:
            import pandas as pd
        except ImportError:
            return [dict(r) for r in self.rows]
        df = pd.DataFrame(list(self.rows), columns=columns(self.spec))
        for c in df.columns:
            conv = pd.to_numeric(df[c], errors="coerce")
            if conv.notna().sum() == (df[c] != "").sum():
                df[c] = conv
        return df

    @property
    def errors(self) -> int:
        return sum(r["status"] == "error" for r in self.rows)

    def csv(self) -> str:
        return format_rows(self.spec, self.rows)


def _batch_size(spec, seconds_per_run, remaining, workers):
    per_task = max(1, int(spec.task_seconds / max(seconds_per_run, 1e-6)))
    # At least two tasks per worker, so a slow task does not leave a worker idle at the end.
    return max(1, min(per_task, math.ceil(remaining / max(2 * workers, 1))))


def run(spec: CampaignSpec, client=None, done=None, on_rows=None, progress=None) -> CampaignResult:
    """Run a campaign in-process (``client=None``) or on a Dask cluster.

    Parameters
    ----------
    spec : CampaignSpec or str
        A validated campaign, or a campaign file / built-in name to load.
    client : distributed.Client, optional
        Any client: a ``LocalCluster``'s, a remote scheduler's, or a notebook user's own.
    done : iterable of dict, optional
        Rows already finished (``--resume``): only the missing runs are run.
    on_rows : callable, optional
        Called with each list of finished rows as it arrives (the CLI appends them to runs.csv).
    progress : callable, optional
        ``progress(done, total, elapsed_s)`` after each batch.

    Returns
    -------
    CampaignResult
        Status PARTIAL when interrupted (KeyboardInterrupt is re-raised after ``on_rows`` got
        everything that finished; the caller decides what to keep).
    """
    if not isinstance(spec, CampaignSpec):
        spec = load_campaign(str(spec))
    runs = expand(spec)
    have = {int(r["run"]): r for r in (done or [])}
    todo = [r for r in runs if r.index not in have]
    total = len(runs)
    t0 = time.perf_counter()
    new = []

    def got(rows):
        new.extend(rows)
        if on_rows is not None:
            on_rows(rows)
        if progress is not None:
            progress(len(have) + len(new), total, time.perf_counter() - t0)

    batch = 1
    if todo:
        # A pilot run in this process: it sizes the batches (and compiles what the workers will load from the cache).
        tp = time.perf_counter()
        got(run_batch(spec, todo[:1]))
        per_run = time.perf_counter() - tp
        if len(todo) > 1:
            tp = time.perf_counter()
            got(run_batch(spec, todo[1:2]))
            per_run = time.perf_counter() - tp  # the second run has warm caches: the steady cost
        todo = todo[2:]
        workers = 1 if client is None else max(1, len(client.scheduler_info().get("workers", {})))
        batch = _batch_size(spec, per_run, len(todo), workers)
        chunks = [todo[i : i + batch] for i in range(0, len(todo), batch)]
        if client is None:
            for ch in chunks:
                got(run_batch(spec, ch))
        else:
            from distributed import as_completed

            futs = client.map(run_batch, [spec] * len(chunks), chunks, pure=False)
            try:
                for fut in as_completed(futs):
                    got(fut.result())
            except BaseException:
                client.cancel(futs)
                raise
    rows = sorted(list(have.values()) + new, key=lambda r: int(r["run"]))
    el = time.perf_counter() - t0
    status = CampaignStatus.COMPLETE if len(rows) == total else CampaignStatus.PARTIAL
    return CampaignResult(
        spec,
        tuple(rows),
        status,
        {
            "runs": total,
            "ran": len(new),
            "seconds": el,
            "batch": batch,
            "runs_per_s": len(new) / el if el > 0 else None,
        },
    )


# ------------------------------------------------------------------ statistics
def wilson_interval(successes: int, n: int, z: float = 1.959963984540054):
    """Wilson score interval of a binomial rate (95 % by default); ``(nan, nan)`` for n = 0."""
    if n == 0:
        return math.nan, math.nan
    p = successes / n
    den = 1 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    # At p = 0 or 1 the exact bound equals p; round-off must not put it on the wrong side.
    return max(0.0, min(mid - half, p)), min(1.0, max(mid + half, p))


_RATES = {
    "collisions": ("collision rate", lambda v: float(v) > 0),
    "completed": ("completion rate", lambda v: v == "1"),
    "verdict": ("Theorem 1 holds", lambda v: v == "holds"),
}


def aggregate(spec: CampaignSpec, rows) -> list[dict]:
    """Per combination: runs, errors, rates with Wilson intervals, and mean/quantiles of numeric metrics."""
    out = []
    by = {}
    for r in rows:
        by.setdefault(int(r["combination"]), []).append(r)
    for c, values in enumerate(spec.combinations):
        rs = by.get(c, [])
        ok = [r for r in rs if r["status"] == "ok"]
        agg = {
            "combination": c,
            "values": values,
            "runs": len(rs),
            "errors": len(rs) - len(ok),
            "rates": {},
            "stats": {},
        }
        for m in spec.metrics:
            if m in _RATES:
                label, pred = _RATES[m]
                k = sum(bool(pred(r[m])) for r in ok)
                agg["rates"][m] = (label, k, len(ok), *wilson_interval(k, len(ok)))
            if m in ("verdict", "outcome", "completed"):
                continue
            vals = np.array([float(r[m]) for r in ok if r[m] not in ("",)], dtype=float)
            vals = vals[np.isfinite(vals)]
            if len(vals):
                q = np.quantile(vals, [0.05, 0.5, 0.95])
                agg["stats"][m] = (float(vals.mean()), *map(float, q), len(vals))
            else:
                agg["stats"][m] = (math.nan,) * 4 + (0,)
        out.append(agg)
    return out


def _g(x, digits=4):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, f".{digits}g")


def summary_markdown(result: CampaignResult, extra: str = "") -> str:
    """The campaign's ``summary.md``: per combination, rates with 95 % Wilson intervals and quantiles."""
    spec = result.spec
    agg = aggregate(spec, result.rows)
    keys = [k for k, _ in spec.vary]
    rf = spec.random_fleet
    where = (
        f"Scenario: `{spec.scenario.get('name', 'inline')}`"
        if rf is None
        else f"Scenarios: {rf.count} random fleets of {rf.robots[0]}-{rf.robots[1]} robots on a {rf.side:g} m floor "
        f"(`toolkit.fleetgen.random_fleet`, generator seed {rf.seed}; replicate k is fleet k, its seed in "
        "`fleet_seed`)"
    )
    lines = [
        f"# Campaign `{spec.name}`",
        "",
        spec.description,
        "",
        f"{where}; {len(spec.combinations)} combinations x "
        f"{spec.seeds} seeds = {spec.n_runs} runs (campaign seed {spec.seed}, the same derived seed for "
        "replicate k in every combination"
        + ("; with sensing it is the run's `sensing.seed`" if _senses(spec) else "")
        + "); "
        + (
            f"initial-pose noise (std) {spec.perturb_pose[0]:g} m, {spec.perturb_pose[1]:g} m, "
            f"{spec.perturb_pose[2]:g} deg; "
            if spec.perturb_pose
            else "no initial-pose noise; "
        )
        + f"{result.errors} runs raised. Status: {result.status.value}.",
        "",
    ]
    if extra:
        lines += [extra, ""]
    rate_cols = [m for m in spec.metrics if m in _RATES]
    stat_cols = [m for m in spec.metrics if m not in ("verdict", "outcome", "completed")]
    if rate_cols:
        lines += [
            "## Rates (95 % Wilson score intervals)",
            "",
            "| " + " | ".join(keys + ["runs"] + [_RATES[m][0] for m in rate_cols]) + " |",
            "|" + "---|" * len(keys) + "---:|" + "---|" * len(rate_cols),
        ]
        for a in agg:
            cells = [str(v) for v in a["values"]] + [str(a["runs"])]
            for m in rate_cols:
                _, k, n, lo, hi = a["rates"][m]
                cells.append(f"{k}/{n} = {_g(k / n if n else math.nan, 3)} [{_g(lo, 3)}, {_g(hi, 3)}]")
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    if stat_cols:
        lines += [
            "## Metrics: mean, and 5 % / 50 % / 95 % quantiles over the finite values",
            "",
            "| " + " | ".join(keys + [m for m in stat_cols]) + " |",
            "|" + "---|" * len(keys) + "---:|" * len(stat_cols),
        ]
        for a in agg:
            cells = [str(v) for v in a["values"]]
            for m in stat_cols:
                mean, q05, q50, q95, n = a["stats"][m]
                cells.append(
                    f"{_g(mean)} ({_g(q05)} / {_g(q50)} / {_g(q95)})"
                    + ("" if n == a["runs"] - a["errors"] else f" n={n}")
                )
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        "Units: distances and errors in m, times in s, angular rates in rad/s. `min_distance` is the minimum "
        "distance to collision (29) (inf for a single robot); `settle_time` is the time after which every "
        f"robot's position error stays below {spec.settle_tolerance:g} m (missing when it ends above); "
        "`makespan` is the last robot's finish time (missing when a robot did not complete).",
        "",
    ]
    return "\n".join(lines)


# ------------------------------------------------------------------ sample-time study
def breakdown(result: CampaignResult, key: str = "sample_time", metric: str = "completed"):
    """The smallest varied value of ``key`` at which not every run achieves ``metric`` (None if none)."""
    spec = result.spec
    idx = [k for k, _ in spec.vary].index(key)
    agg = aggregate(spec, result.rows)
    for a in sorted(agg, key=lambda a: float(a["values"][idx])):
        _, k, n, _, _ = a["rates"][metric]
        if n == 0 or k < n:
            return float(a["values"][idx])
    return None


def predicted_sample_time_bound(spec: CampaignSpec):
    """:func:`toolkit.sampling.sample_time_bound` over the scenario's own reference ranges (path-following).

    The ranges are taken from the base scenario (combination 0): ``v_ref`` in [0, max v_des], and
    ``omega_ref = kappa v_ref`` with ``|kappa|`` up to the largest path curvature; rest included.
    """
    from .sampling import sample_time_bound

    sc = _scenario(spec, spec.combinations[0])
    v_max = max(float(np.max(r.profile.v)) for r in sc.robots)
    kappa = max(float(np.max(np.abs(r.path.curvature(np.linspace(0, r.path.length, 2001))))) for r in sc.robots)
    return sample_time_bound(
        sc.controller, v_max, min(kappa * v_max, 0.999 * float(sc.controller.omega_max)), kappa_max=kappa
    )
