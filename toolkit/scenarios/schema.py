"""Scenario files: a fleet's robots, controller, coordination and timing, strictly validated.

Unknown keys are errors (a typo must not silently become a default); every
error names the file, the field path and the value. Format::

    name: paper-exp2
    description: ...
    robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
    controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
                 k_x: complement, k_theta: complement, m_x: 0.0, m_theta: 0.0}   # default: (32)
    sample_time: 0.04
    duration: 70
    coordination: {enabled: true, gamma: 0.1, priorities: rules}   # or a list of names, highest first
    check: {a_ref_max: 1.0}
    robots:
      - name: "1"
        path: {start: [x, y, heading_deg], segments: [...]}        # or a path file, relative to this one
        profile: {constant: 0.05, a_max: 0.05}                     # or {segments: [...], a_max},
                                                                   # or {optimal: {a_max: .., v_max: ..}}
        start_time: 0.0
        offset: [dx, dy, dheading_deg]                             # initial pose minus reference start
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path as FsPath

import numpy as np

from ..controllers import ComplementGain, ConstantGain, Kostic2009
from ..errors import FileFormatError, ParameterError, PathError, ScenarioError, ToolkitError, fmt
from ..fleet import FleetSetup
from ..paths import Path, load_path
from ..profiles import Profile, ProfileLimits, knot_grid, plan_profile
from ..profiles.sweep import sweep
from ..references import FleetReferences, RobotReference

__all__ = ["Scenario", "RobotSpec", "load_scenario", "builtin_names", "scenario_from_dict"]

_TOP = {"name", "description", "robot", "controller", "sample_time", "duration", "coordination", "check", "robots"}


@dataclass(frozen=True)
class RobotSpec:
    """One robot of a scenario."""

    name: str
    path: Path
    profile: Profile
    profile_kind: str
    start_time: float
    offset: tuple


@dataclass(frozen=True)
class Scenario:
    """A validated scenario."""

    name: str
    description: str
    source: str
    diameter: float
    controller: Kostic2009
    sample_time: float
    duration: float
    coordination: bool
    gamma: float
    priorities: object  # tuple of names (highest first) or "rules"
    a_ref_max: float
    robots: tuple = field(default_factory=tuple)

    @property
    def names(self) -> tuple:
        return tuple(r.name for r in self.robots)

    def references(self) -> FleetReferences:
        return FleetReferences([RobotReference(r.name, r.path, r.profile, r.start_time) for r in self.robots])

    def setup(self, coordination: bool | None = None, **overrides) -> FleetSetup:
        """The :class:`~toolkit.fleet.FleetSetup` of this scenario (coordination may be switched)."""
        refs = self.references()
        x0, y0, th0 = refs.start_poses()
        off = np.array([r.offset for r in self.robots], dtype=float).reshape(-1, 3)
        coord = self.coordination if coordination is None else coordination
        ranks = None
        if coord and self.priorities != "rules":
            order = {name: k for k, name in enumerate(self.priorities)}
            ranks = np.array([order[n] for n in self.names])
        args = dict(references=refs, controller=self.controller, diameter=self.diameter,
                    sample_time=self.sample_time, duration=self.duration,
                    initial_pose=(x0 + off[:, 0], y0 + off[:, 1], th0 + np.radians(off[:, 2])),
                    coordination=coord, gamma=self.gamma, ranks=ranks, a_ref_max=self.a_ref_max)
        args.update(overrides)
        return FleetSetup(**args)


# ------------------------------------------------------------------ loading
def builtin_names() -> list[str]:
    """Names of the scenarios shipped with the toolkit."""
    folder = resources.files("toolkit.scenarios") / "builtin"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_scenario(ref: str) -> Scenario:
    """Load a scenario from a file or by built-in name (``paper-exp1``)."""
    from ..yamlio import loads, read_text

    p = FsPath(ref)
    if p.suffix in (".yaml", ".yml") or _exists(p) or "/" in str(ref) or len(str(ref)) > 200:
        if not _exists(p) and len(str(ref)) <= 200:
            raise FileFormatError(f"{ref}: no such scenario file (built-ins: {', '.join(builtin_names())})")
        text, source, base = read_text(p, "scenario file"), str(p), p.parent
    else:
        f = resources.files("toolkit.scenarios") / "builtin" / f"{ref}.yaml"
        if not f.is_file():
            raise FileFormatError(f"{ref}: no such scenario file or built-in (built-ins: {', '.join(builtin_names())})")
        text, source, base = f.read_text(), f"builtin:{ref}", None
    data = loads(text, source=source)
    return scenario_from_dict(data, source=source, base=base)


def _exists(p) -> bool:
    try:
        return p.exists() or p.is_symlink()
    except OSError:  # a name the OS refuses (too long): let the reader report it
        return True


class _Ctx:
    def __init__(self, source):
        self.source = source

    def err(self, fieldpath, msg):
        return ScenarioError(f"{self.source}: {fieldpath}: {msg}")

    def mapping(self, value, fieldpath, allowed, required=()):
        if not isinstance(value, dict):
            raise self.err(fieldpath, f"must be a mapping, got {fmt(value)}")
        for k in value:
            if k not in allowed:
                raise self.err(f"{fieldpath}.{k}" if fieldpath else k,
                               f"unknown key (expected one of {', '.join(sorted(allowed))})")
        for k in required:
            if k not in value:
                raise self.err(f"{fieldpath}.{k}" if fieldpath else k, "missing")
        return value

    def number(self, value, fieldpath, positive=False, nonneg=False):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.err(fieldpath, f"must be a number, got {fmt(value)}")
        x = float(value)
        if not math.isfinite(x):
            raise self.err(fieldpath, f"must be finite, got {fmt(value)}")
        if positive and not x > 0:
            raise self.err(fieldpath, f"must be > 0, got {fmt(value)}")
        if nonneg and not x >= 0:
            raise self.err(fieldpath, f"must be >= 0, got {fmt(value)}")
        return x


def scenario_from_dict(data, source: str = "scenario", base=None) -> Scenario:
    """Validate a scenario mapping and build its paths and profiles."""
    c = _Ctx(source)
    data = c.mapping(data, "", _TOP, required=("robots",))
    robot = c.mapping(data.get("robot", {}), "robot", {"diameter", "v_max", "omega_max"})
    D = c.number(robot.get("diameter", 0.07), "robot.diameter", positive=True)
    v_max = c.number(robot.get("v_max", 0.1), "robot.v_max", positive=True)
    w_max = c.number(robot.get("omega_max", 2.0), "robot.omega_max", positive=True)
    ctrl = _controller(c, data.get("controller", {}), v_max, w_max)
    T = c.number(data.get("sample_time", 0.04), "sample_time", positive=True)
    duration = c.number(data.get("duration", 60.0), "duration", positive=True)
    if duration < T:
        raise c.err("duration", f"must be at least one sample_time ({T:g} s), got {duration:g}")
    co = c.mapping(data.get("coordination", {}), "coordination", {"enabled", "gamma", "priorities"})
    enabled = co.get("enabled", True)
    if not isinstance(enabled, bool):
        raise c.err("coordination.enabled", f"must be true or false, got {fmt(enabled)}")
    gamma = c.number(co.get("gamma", 0.1), "coordination.gamma", positive=True)
    chk = c.mapping(data.get("check", {}), "check", {"a_ref_max"})
    a_ref_max = c.number(chk.get("a_ref_max", 1.0), "check.a_ref_max", positive=True)
    robots_in = data["robots"]
    if not isinstance(robots_in, list) or not robots_in:
        raise c.err("robots", f"must be a non-empty list, got {fmt(robots_in)}")
    robots = [_robot(c, f"robots[{k}]", item, ctrl, base) for k, item in enumerate(robots_in)]
    names = [r.name for r in robots]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise c.err("robots", f"robot names must be unique, got {dup[0]!r} twice")
    pri = co.get("priorities", "rules")
    if pri != "rules":
        if not isinstance(pri, list) or sorted(str(p) for p in pri) != sorted(names):
            raise c.err("coordination.priorities",
                        f"must be 'rules' or a list of every robot name once, highest first; got {fmt(pri)}")
        pri = tuple(str(p) for p in pri)
    name = data.get("name", FsPath(source).stem)
    return Scenario(name=str(name), description=str(data.get("description", "")), source=source, diameter=D,
                    controller=ctrl, sample_time=T, duration=duration, coordination=enabled, gamma=gamma,
                    priorities=pri, a_ref_max=a_ref_max, robots=tuple(robots))


_CTRL = {"law", "k_y", "k_xy", "c_x", "c_theta", "saturation", "k_x", "k_theta", "m_x", "m_theta"}


def _controller(c, spec, v_max, w_max) -> Kostic2009:
    spec = c.mapping(spec, "controller", _CTRL)
    law = spec.get("law", "kostic2009")
    if law != "kostic2009":
        raise c.err("controller.law", f"must be 'kostic2009', got {fmt(law)}")
    paper = Kostic2009.paper_experiment()

    def gain(key):
        return c.number(spec.get(key, getattr(paper, key)), f"controller.{key}", positive=True)

    def schedule(key, margin_key):
        val = spec.get(key, "complement")
        margin = c.number(spec.get(margin_key, 0.0), f"controller.{margin_key}", nonneg=True)
        if val == "complement":
            return ComplementGain(margin)
        return ConstantGain(c.number(val, f"controller.{key}", positive=True))

    sat = spec.get("saturation", "tanh")
    try:
        return Kostic2009(k_y=gain("k_y"), k_xy=gain("k_xy"), c_x=gain("c_x"), c_theta=gain("c_theta"),
                          v_max=v_max, omega_max=w_max, saturation_x=sat, saturation_theta=sat,
                          k_x=schedule("k_x", "m_x"), k_theta=schedule("k_theta", "m_theta"))
    except ParameterError as exc:
        raise c.err("controller", str(exc)) from None


_ROBOT = {"name", "path", "profile", "start_time", "offset"}


def _robot(c, fp, item, ctrl, base) -> RobotSpec:
    item = c.mapping(item, fp, _ROBOT, required=("name", "path", "profile"))
    name = item["name"]
    if not isinstance(name, (str, int)) or isinstance(name, bool):
        raise c.err(f"{fp}.name", f"must be a string, got {fmt(name)}")
    name = str(name)
    p = item["path"]
    try:
        if isinstance(p, str):
            if base is None:
                raise c.err(f"{fp}.path", "a path file needs a scenario file (not a built-in)")
            path = load_path(base / p)
        else:
            path = Path.from_dict(p, where=f"{fp}.path")
    except (PathError, FileFormatError) as exc:
        where = f"{fp}.path: " if isinstance(p, str) else ""  # a path file's error already names that file
        raise ScenarioError(f"{c.source}: {where}{exc}") from None
    profile, kind = _profile(c, f"{fp}.profile", item["profile"], path, ctrl)
    start = c.number(item.get("start_time", 0.0), f"{fp}.start_time", nonneg=True)
    off = item.get("offset", [0.0, 0.0, 0.0])
    if not isinstance(off, list) or len(off) != 3:
        raise c.err(f"{fp}.offset", f"must be [dx, dy, dheading_deg], got {fmt(off)}")
    off = tuple(c.number(v, f"{fp}.offset[{k}]") for k, v in enumerate(off))
    return RobotSpec(name, path, profile, kind, start, off)


def _profile(c, fp, spec, path, ctrl):
    if not isinstance(spec, dict) or len(set(spec) & {"constant", "segments", "optimal"}) != 1:
        raise c.err(fp, f"must hold exactly one of constant, segments, optimal; got {fmt(spec)}")
    try:
        if "constant" in spec:
            c.mapping(spec, fp, {"constant", "a_max"})
            speed = c.number(spec["constant"], f"{fp}.constant", positive=True)
            a = c.number(spec.get("a_max", 0.05), f"{fp}.a_max", positive=True)
            # Only the speed and the ramps: Theorem 1's caps are *checked*, not imposed.
            lim = ProfileLimits(v_max=speed, omega_max=1e9, a_max=a)
            return plan_profile(path, lim, solver="sweep"), f"constant {speed:g} m/s"
        if "segments" in spec:
            c.mapping(spec, fp, {"segments", "a_max"})
            sp = spec["segments"]
            if not isinstance(sp, list) or len(sp) != len(path.segments):
                raise c.err(f"{fp}.segments", f"must list one speed per path segment ({len(path.segments)}), got {fmt(sp)}")
            speeds = [c.number(v, f"{fp}.segments[{k}]", positive=True) for k, v in enumerate(sp)]
            a = c.number(spec.get("a_max", 0.05), f"{fp}.a_max", positive=True)
            grid = knot_grid(path, 500)
            seg = path.segment_index(grid.s)
            cap = np.asarray(speeds)[seg]
            at_knot = np.isin(grid.s, path.knots[1:-1])
            prev = np.asarray(speeds)[np.clip(seg - 1, 0, None)]
            cap = np.where(at_knot, np.minimum(cap, prev), cap)
            lim = ProfileLimits(v_max=max(speeds), omega_max=1e9, a_max=a)
            return sweep(grid, lim, extra_cap=cap), "per segment " + ", ".join(f"{v:g}" for v in speeds)
        opt = c.mapping(spec["optimal"] if spec["optimal"] is not None else {}, f"{fp}.optimal",
                        {"v_max", "a_max", "m_x", "m_theta", "a_lat", "jerk_max", "grid"})
        v_cap = c.number(opt.get("v_max", ctrl.v_max), f"{fp}.optimal.v_max", positive=True)
        if v_cap > ctrl.v_max:
            raise c.err(f"{fp}.optimal.v_max", f"must be <= robot.v_max = {ctrl.v_max:g}, got {v_cap:g}")
        m_x = c.number(opt.get("m_x", 0.005), f"{fp}.optimal.m_x", nonneg=True)
        # A lower speed cap is headroom left for k_x: v <= v_max - m_x keeps (18b) strict.
        lim = ProfileLimits(v_max=ctrl.v_max, omega_max=ctrl.omega_max, k_y=float(ctrl.k_y),
                            m_x=max(m_x, ctrl.v_max - v_cap),
                            m_theta=c.number(opt.get("m_theta", 0.05), f"{fp}.optimal.m_theta", nonneg=True),
                            a_max=c.number(opt.get("a_max", 0.05), f"{fp}.optimal.a_max", positive=True),
                            a_lat=opt.get("a_lat"), jerk_max=opt.get("jerk_max"))
        grid = opt.get("grid", 500)
        if isinstance(grid, bool) or not isinstance(grid, int) or grid < 2:
            raise c.err(f"{fp}.optimal.grid", f"must be a whole number >= 2, got {fmt(grid)}")
        return plan_profile(path, lim, grid=grid), "optimal"
    except ToolkitError as exc:
        if isinstance(exc, ScenarioError):
            raise
        raise c.err(fp, str(exc)) from None
