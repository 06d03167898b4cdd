"""Campaign files: the strict schema, the scenario variants they expand to, and their runs.

Every combination is applied to a deep copy of the raw scenario mapping and re-validated through
:func:`toolkit.scenarios.schema.scenario_from_dict` before anything runs, so a key the schema does
not know is an error. The file format is documented in :mod:`toolkit.campaign`.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import re
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path as FsPath

import numpy as np

from toolkit.errors import FileFormatError, ScenarioError, ToolkitError, fmt
from toolkit.scenarios.keys import METRICS, allowed

__all__ = [
    "CampaignSpec",
    "RandomFleets",
    "load_campaign",
    "campaign_from_dict",
    "builtin_campaigns",
    "MAX_RUNS",
]


_TOP = allowed("campaign")  # the keys `cftc schema campaign` prints (toolkit.scenarios.keys)
_KEY = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+|\*)\])?$")
_FLEET_KEYS = allowed("campaign", "random_fleet")
_FLEET_STREAM = 0x666C6565  # spawn key of the fleet seeds ("flee"), apart from the run seeds


class CampaignError(ScenarioError):
    """A campaign file or specification is malformed; the message names the field path."""


@dataclass(frozen=True)
class RandomFleets:
    """The ``random_fleet`` block: fleets of :func:`toolkit.scenarios.fleetgen.random_fleet`, one per replicate.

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
        from toolkit.scenarios.fleetgen import random_fleet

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
    def n_combinations(self) -> int:
        """The number of combinations, without listing them."""
        return math.prod(len(vals) for _, vals in self.vary)

    @property
    def n_runs(self) -> int:
        return self.n_combinations * self.seeds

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


# ------------------------------------------------------------------ loading
def builtin_campaigns() -> list[str]:
    """Names of the campaign files shipped with the toolkit.

    Returns
    -------
    list of str
        The built-in names (``sample-time``, ``gamma-noise``, ``gains``, ...), sorted; each is a valid
        :func:`load_campaign` argument.
    """
    folder = resources.files("toolkit.scenarios") / "campaigns"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_campaign(ref: str) -> CampaignSpec:
    """Load a campaign from a file or by built-in name (``sample-time``, ``gamma-noise``, ``gains``).

    Parameters
    ----------
    ref : str
        A YAML file path (``.yaml``/``.yml`` or any existing file), else a built-in name
        (:func:`builtin_campaigns`); a file's relative scenario file is resolved against its directory.

    Returns
    -------
    CampaignSpec
        The validated campaign.

    Raises
    ------
    FileFormatError
        No such file or built-in, or the file is not valid YAML.
    CampaignError
        A key or value the campaign schema (or the scenario schema, for a combination) refuses.
    """
    from toolkit.yamlio import loads, read_text

    p = FsPath(ref)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.exists():
            raise FileFormatError(f"{fmt(ref)}: no such campaign file (built-ins: {', '.join(builtin_campaigns())})")
        text, source, base = read_text(p, "campaign file"), str(p), p.parent
    else:
        f = resources.files("toolkit.scenarios") / "campaigns" / f"{ref}.yaml"
        if not f.is_file():
            raise FileFormatError(
                f"{fmt(ref)}: no such campaign file or built-in (built-ins: {', '.join(builtin_campaigns())})"
            )
        text, source, base = f.read_text(), f"builtin-campaign:{ref}", None
    return campaign_from_dict(loads(text, source=source), source=source, base=base)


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
        or not abs(value) < 1e300  # before isfinite: a 400-digit int does not convert
        or not math.isfinite(value)
        or not (value >= 0 if nonneg else value > 0)
    ):
        raise _err(source, fieldpath, f"must be a number {'>= 0' if nonneg else '> 0'}, got {fmt(value)}")
    return float(value)


def campaign_from_dict(data, source: str = "campaign", base=None) -> CampaignSpec:
    """Validate a campaign mapping; every combination is re-validated by the scenario schema.

    Parameters
    ----------
    data : dict
        The campaign mapping as read from YAML (format: ``cftc schema campaign``).
    source : str
        Name of the mapping's origin, which starts every error message.
    base : pathlib.Path or None
        Directory that a relative scenario file is resolved against; None: the working directory.

    Returns
    -------
    CampaignSpec
        The validated campaign.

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
        if not isinstance(pert, dict) or set(pert) - allowed("campaign", "perturb"):
            raise _err(source, "perturb", f"must be {{initial_pose: [sx, sy, sdeg]}}, got {fmt(pert)}")
        ip = pert.get("initial_pose")
        if not isinstance(ip, list) or len(ip) != 3:
            raise _err(source, "perturb.initial_pose", f"must be [sx, sy, sdeg] (std, m, m, deg), got {fmt(ip)}")
        perturb = tuple(_pos(source, v, f"perturb.initial_pose[{i}]", nonneg=True) for i, v in enumerate(ip))
    mets = data.get("metrics", list(METRICS))
    if not isinstance(mets, list) or not mets:
        raise _err(source, "metrics", f"must be a non-empty list, got {fmt(mets)}")
    # `verdict`, the old name of the theorem1 column (it meant Theorem 1's hypotheses, never what a run did).
    mets = ["theorem1" if m == "verdict" else m for m in mets]
    for i, m in enumerate(mets):
        if m not in METRICS:
            raise _err(source, f"metrics[{i}]", f"unknown metric {fmt(m)} (expected one of {', '.join(METRICS)})")
    engine = data.get("engine", "auto")
    if engine not in ("auto", "fleet", "compiled"):
        raise _err(source, "engine", f"must be auto, fleet or compiled, got {fmt(engine)}")
    for k in ("name", "description"):
        if k in data and not isinstance(data[k], str):
            raise _err(source, k, f"must be a string, got {fmt(data[k])}")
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
    _check_size(spec)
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


#: Most runs a campaign may hold (runs.csv of about 1 GB) and most combinations (each is validated first).
MAX_RUNS = 10**7
MAX_COMBINATIONS = 10**5


def _check_size(spec: CampaignSpec):
    """Refuse an absurd campaign from its counts alone, before a combination is listed or validated."""
    n_c, n = spec.n_combinations, spec.n_runs
    if n_c > MAX_COMBINATIONS:
        raise _err(
            spec.source,
            "vary",
            f"{n_c:.3g} combinations, more than the limit of {MAX_COMBINATIONS:.0e} (each is validated before a run)",
        )
    if n > MAX_RUNS:
        days = n * 0.01 / 86400  # at 100 runs/s, about the fastest a 2-core machine runs a small scenario
        raise _err(
            spec.source,
            "seeds" if spec.random_fleet is None else "random_fleet.count",
            f"{n_c} combinations x {spec.seeds} seeds = {n:.3g} runs, more than the limit of {MAX_RUNS:.0e} "
            f"(a runs.csv of about {n * 100 / 2**30:.3g} GiB and {days:.3g} days at 100 runs/s)",
        )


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
    from toolkit.scenarios.schema import builtin_names
    from toolkit.yamlio import loads, read_text

    p = FsPath(ref) if base is None or FsPath(ref).is_absolute() else FsPath(base) / ref
    if p.suffix in (".yaml", ".yml"):
        if not p.exists():
            raise _err(source, "scenario", f"no such scenario file {fmt(str(p))}")
        try:
            text = read_text(p, "scenario file")
        except FileFormatError as exc:
            raise _err(source, "scenario", str(exc)) from None
        src, sbase = str(p), str(p.parent)
    else:
        f = resources.files("toolkit.scenarios") / "builtin" / f"{ref}.yaml"
        if not f.is_file():
            raise _err(source, "scenario", f"no such built-in {fmt(ref)} (built-ins: {', '.join(builtin_names())})")
        text, src, sbase = f.read_text(), f"builtin:{ref}", None
    try:
        return loads(text, source=src), src, sbase
    except FileFormatError as exc:
        raise _err(source, "scenario", str(exc)) from None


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


def _scenario(spec: CampaignSpec, values, replicate: int = 0):
    from toolkit.scenarios.schema import scenario_from_dict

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


_CACHE: dict = {}
