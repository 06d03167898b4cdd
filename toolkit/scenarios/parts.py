"""A scenario's robots: their paths, profiles, trajectories, offsets, sensing, actuation and faults, validated.

The robot-level half of :mod:`~toolkit.scenarios.schema` (which validates the fleet-wide keys and builds
the :class:`~toolkit.scenarios.schema.Scenario`): each function takes the validation context ``c``, the
field path ``fp`` of the block it reads and the block, and returns the validated values or raises a
:class:`~toolkit.errors.ScenarioError` naming the file, the field path and the value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from toolkit.errors import FileFormatError, PathError, ScenarioError, ToolkitError, fmt
from toolkit.paths.chain import Path, load_path
from toolkit.paths.profiles import Profile, ProfileLimits, plan_profile
from toolkit.paths.profiles.limits import ALPHA_MAX_DEFAULT, PROFILE_DEFAULTS
from toolkit.paths.trajectory import load_trajectory_csv, trajectory_from_poses, trajectory_from_velocities
from toolkit.scenarios.budget import MAX_MAGNITUDE
from toolkit.scenarios.keys import allowed

__all__ = ["RobotSpec"]


@dataclass(frozen=True)
class RobotSpec:
    """One robot of a scenario, validated: its reference, its start and its own stages.

    Attributes
    ----------
    name : str
        The robot's name, unique in the scenario.
    path : Path
        The reference path (:class:`~toolkit.paths.chain.Path`); lengths [m], headings [rad].
    profile : Profile
        The desired speed along the path, v_des(s) [m/s], and its timing t(s) [s].
    profile_kind : str
        How the profile was given, for reports: ``"constant 0.05 m/s"``, ``"per segment ..."``,
        ``"optimal"`` or ``"trajectory"``.
    start_time : float
        Time at which the robot's reference starts moving [s], >= 0.
    offset : tuple of 3 float
        Initial pose minus the reference's start pose: (dx [m], dy [m], dheading [deg]).
    sensing : dict
        The robot's own ``sensing`` keys (override the fleet's): ``position_noise`` [m], ``heading_noise``
        [rad] (standard deviations), ``position_bound`` [m], ``heading_bound`` [rad], ``latency`` [samples].
    actuation : dict
        The robot's own ``actuation`` keys: ``lag`` [s], ``deadband`` [m/s], ``wheel_speed_max`` [rad/s].
    faults : tuple of dict
        The robot's faults, each ``{"kind": "stop", "at"}``, ``{"kind": "blind", "at", "duration"}`` or
        ``{"kind": "slow", "at", "fraction", "duration"}``; times [s], ``fraction`` in [0, 1],
        ``duration`` ``inf`` for the rest of the run.
    """

    name: str
    path: Path
    profile: Profile
    profile_kind: str
    start_time: float
    offset: tuple
    sensing: dict = field(default_factory=dict)
    actuation: dict = field(default_factory=dict)
    faults: tuple = ()


class _Ctx:
    def __init__(self, source):
        self.source = source

    def err(self, fieldpath, msg):
        where = f"{self.source}: {fieldpath}" if fieldpath else self.source  # "" is the document itself
        return ScenarioError(f"{where}: {msg}")

    def mapping(self, value, fieldpath, allowed, required=()):
        if not isinstance(value, dict):
            raise self.err(fieldpath, f"must be a mapping, got {fmt(value)}")
        for k in value:
            if k not in allowed:
                raise self.err(
                    f"{fieldpath}.{k}" if fieldpath else k,
                    f"unknown key (expected one of {', '.join(sorted(allowed))})",
                )
        for k in required:
            if k not in value:
                raise self.err(f"{fieldpath}.{k}" if fieldpath else k, "missing")
        return value

    def number(self, value, fieldpath, positive=False, nonneg=False):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.err(fieldpath, f"must be a number, got {fmt(value)}")
        x = math.inf if isinstance(value, int) and abs(value) > 10**300 else float(value)  # float(10**400) raises
        if not math.isfinite(x):
            raise self.err(fieldpath, f"must be finite, got {fmt(value)}")
        if abs(x) > MAX_MAGNITUDE:
            raise self.err(
                fieldpath,
                f"must be within +-{MAX_MAGNITUDE:g} (beyond, the arithmetic of the run overflows), got {fmt(value)}",
            )
        if positive and not x > 0:
            raise self.err(fieldpath, f"must be > 0, got {fmt(value)}")
        if nonneg and not x >= 0:
            raise self.err(fieldpath, f"must be >= 0, got {fmt(value)}")
        return x


_ROBOT = allowed("scenario", "robots")
_SENSING = allowed("scenario", "sensing")  # a robot's own: the same without the fleet-wide seed
_ACTUATION = allowed("scenario", "actuation")
_FAULT = allowed("scenario", "robots", "faults")
_PROFILE = allowed("scenario", "robots", "profile")
_KINDS = ("constant", "segments", "optimal")


def _count(c, value, fieldpath):
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise c.err(fieldpath, f"must be a whole number >= 0, got {fmt(value)}")
    return int(value)


def _sensing(c, fp, spec, fleet):
    """``sensing``: noise std [m], [rad], noise bounds [m], [rad], latency [samples], seed (fleet-wide only)."""
    keys = _SENSING if fleet else allowed("scenario", "robots", "sensing")
    if not fleet and isinstance(spec, dict) and "seed" in spec:
        raise c.err(f"{fp}.seed", "unknown key (the seed is fleet-wide: give it in the top-level sensing)")
    spec = c.mapping(spec, fp, keys)
    out = {}
    for key in ("position_noise", "heading_noise", "position_bound", "heading_bound"):
        if key in spec:
            out[key] = c.number(spec[key], f"{fp}.{key}", nonneg=True)
    for key in ("latency", "seed"):
        if key in spec:
            out[key] = _count(c, spec[key], f"{fp}.{key}")
    return out


def _actuation(c, fp, spec, axle, wheel_radius):
    """``actuation``: lag [s], deadband [m/s] (needs robot.axle), wheel_speed_max [rad/s] (needs axle and radius)."""
    spec = c.mapping(spec, fp, _ACTUATION)
    out = {}
    for key in ("lag", "deadband"):
        if key in spec:
            out[key] = c.number(spec[key], f"{fp}.{key}", nonneg=True)
    if out.get("deadband", 0.0) > 0 and axle is None:
        raise c.err(
            f"{fp}.deadband", f"needs robot.axle (the rim speeds depend on it), got deadband {out['deadband']:g}"
        )
    if "wheel_speed_max" in spec:
        out["wheel_speed_max"] = c.number(spec["wheel_speed_max"], f"{fp}.wheel_speed_max", positive=True)
        if axle is None or wheel_radius is None:
            raise c.err(
                f"{fp}.wheel_speed_max",
                f"needs robot.axle and robot.wheel_radius, got axle {fmt(axle)}, wheel_radius {fmt(wheel_radius)}",
            )
    return out


def _faults(c, fp, spec):
    if not isinstance(spec, list):
        raise c.err(fp, f"must be a list of faults, got {fmt(spec)}")
    out = []
    for k, f in enumerate(spec):
        q = f"{fp}[{k}]"
        f = c.mapping(f, q, _FAULT, required=("at",))
        kinds = [key for key in ("stop", "blind", "slow") if key in f]
        if len(kinds) != 1:
            raise c.err(q, f"must hold exactly one of stop, blind, slow; got {fmt(f)}")
        at = c.number(f["at"], f"{q}.at", nonneg=True)
        kind = kinds[0]
        if "for" in f and kind != "slow":
            raise c.err(f"{q}.for", f"only a slow fault has a duration ({kind} has its own), got {fmt(f['for'])}")
        if kind == "stop":
            if f["stop"] is not True:
                raise c.err(f"{q}.stop", f"must be true, got {fmt(f['stop'])}")
            out.append({"kind": "stop", "at": at})
        elif kind == "blind":
            out.append({"kind": "blind", "at": at, "duration": c.number(f["blind"], f"{q}.blind", positive=True)})
        else:
            frac = c.number(f["slow"], f"{q}.slow", nonneg=True)
            if frac > 1:
                raise c.err(f"{q}.slow", f"must be a fraction in [0, 1], got {fmt(f['slow'])}")
            dur = c.number(f["for"], f"{q}.for", positive=True) if "for" in f else math.inf
            out.append({"kind": "slow", "at": at, "fraction": frac, "duration": dur})
    return tuple(out)


_TRAJ = allowed("scenario", "robots", "trajectory")


def _trajectory(c, fp, spec, ctrl, base):
    """A trajectory robot's path and profile, and its first time stamp."""
    spec = c.mapping(spec, fp, _TRAJ)
    start = spec.get("start")
    if start is not None:
        if not isinstance(start, list) or len(start) != 3:
            raise c.err(f"{fp}.start", f"must be [x, y, heading_deg], got {fmt(start)}")
        start = [c.number(v, f"{fp}.start[{k}]") for k, v in enumerate(start)]
        start = (start[0], start[1], math.radians(start[2]))
    tol = c.number(spec.get("tol", 1e-6), f"{fp}.tol", positive=True)
    lim = dict(v_max=ctrl.v_max, omega_max=ctrl.omega_max)
    try:
        if "file" in spec:
            if set(spec) & {"t", "x", "y", "theta", "v", "omega"}:
                raise c.err(fp, "give either file or inline samples, not both")
            if base is None:
                raise c.err(f"{fp}.file", "a trajectory file needs a scenario file (not a built-in)")
            tr = load_trajectory_csv(base / str(spec["file"]), start=start, tol=tol, **lim)
        else:
            cols = {k: spec[k] for k in ("t", "x", "y", "theta", "v", "omega") if k in spec}
            for k, v in cols.items():
                if not isinstance(v, list):
                    raise c.err(f"{fp}.{k}", f"must be a list of numbers, got {fmt(v)}")
                cols[k] = [c.number(a, f"{fp}.{k}[{j}]") for j, a in enumerate(v)]
            if set(cols) == {"t", "x", "y", "theta"}:
                tr = trajectory_from_poses(cols["t"], cols["x"], cols["y"], cols["theta"], tol=tol, **lim)
            elif set(cols) == {"t", "v", "omega"}:
                if start is None:
                    raise c.err(f"{fp}.start", "missing (a t, v, omega trajectory needs [x, y, heading_deg])")
                tr = trajectory_from_velocities(cols["t"], cols["v"], cols["omega"], start, **lim)
            else:
                raise c.err(fp, f"needs file, or lists t, x, y, theta, or t, v, omega; got {', '.join(sorted(cols))}")
    except (PathError, FileFormatError) as exc:
        raise ScenarioError(f"{c.source}: {fp}: {exc}") from None
    path = tr.path()
    return path, tr.profile(path), float(tr.t[0])


def _robot_stages(c, fp, item, axle, wheel_radius):
    """A robot's own sensing, actuation and faults (overriding the fleet's)."""
    return (
        _sensing(c, f"{fp}.sensing", item.get("sensing", {}), fleet=False),
        _actuation(c, f"{fp}.actuation", item.get("actuation", {}), axle, wheel_radius),
        _faults(c, f"{fp}.faults", item.get("faults", [])),
    )


def _robot(c, fp, item, ctrl, base, axle=None, wheel_radius=None) -> RobotSpec:
    item = c.mapping(item, fp, _ROBOT, required=("name",))
    name = item["name"]
    if not isinstance(name, (str, int)) or isinstance(name, bool) or (isinstance(name, int) and abs(name) > 10**18):
        raise c.err(f"{fp}.name", f"must be a string, got {fmt(name)}")
    name = str(name)
    if "trajectory" in item:
        extra = sorted(set(item) & {"path", "profile"})
        if extra:
            raise c.err(f"{fp}.{extra[0]}", "a trajectory robot takes its path and timing from the trajectory")
        path, profile, t0 = _trajectory(c, f"{fp}.trajectory", item["trajectory"], ctrl, base)
        start = c.number(item.get("start_time", t0), f"{fp}.start_time", nonneg=True)
        off = _offset(c, fp, item)
        return RobotSpec(name, path, profile, "trajectory", start, off, *_robot_stages(c, fp, item, axle, wheel_radius))
    for key in ("path", "profile"):
        if key not in item:
            raise c.err(f"{fp}.{key}", "missing")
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
    return RobotSpec(
        name, path, profile, kind, start, _offset(c, fp, item), *_robot_stages(c, fp, item, axle, wheel_radius)
    )


def _offset(c, fp, item):
    off = item.get("offset", [0.0, 0.0, 0.0])
    if not isinstance(off, list) or len(off) != 3:
        raise c.err(f"{fp}.offset", f"must be [dx, dy, dheading_deg], got {fmt(off)}")
    return tuple(c.number(v, f"{fp}.offset[{k}]") for k, v in enumerate(off))


def _turn_limits(c, fp, spec, ctrl):
    """``m_theta`` and ``alpha_max`` of a profile (what a turn on the spot's ramp needs)."""
    m_theta = c.number(spec.get("m_theta", PROFILE_DEFAULTS.m_theta(ctrl.omega_max)), f"{fp}.m_theta", nonneg=True)
    if m_theta >= ctrl.omega_max:
        raise c.err(f"{fp}.m_theta", f"must be < robot.omega_max = {ctrl.omega_max:g}, got {m_theta:g}")
    alpha = c.number(spec.get("alpha_max", ALPHA_MAX_DEFAULT), f"{fp}.alpha_max", positive=True)
    return m_theta, alpha


def _profile(c, fp, spec, path, ctrl):
    if not isinstance(spec, dict) or len(set(spec) & set(_KINDS)) != 1:
        raise c.err(fp, f"must hold exactly one of constant, segments, optimal; got {fmt(spec)}")
    try:
        if "constant" in spec:
            c.mapping(spec, fp, _PROFILE - {"segments", "optimal"})
            speed = c.number(spec["constant"], f"{fp}.constant", positive=True)
            a = c.number(spec.get("a_max", 0.05), f"{fp}.a_max", positive=True)
            m_theta, alpha = _turn_limits(c, fp, spec, ctrl)
            # Only the speed and the ramps: Theorem 1's caps are *checked*, not imposed. Turns on the spot
            # take their rate from the robot, (18c) at v_ref = 0: |omega_ref| <= omega_max - m_theta.
            lim = ProfileLimits(
                v_max=speed,
                omega_max=1e9,
                m_x=0.0,  # the speed asked for, not a limit: (18b) is checked on it
                m_theta=0.0,
                a_max=a,
                alpha_max=alpha,
                omega_turn=ctrl.omega_max - m_theta,
            )
            return plan_profile(path, lim, solver="sweep"), f"constant {speed:g} m/s"
        if "segments" in spec:
            c.mapping(spec, fp, _PROFILE - {"constant", "optimal"})
            sp = spec["segments"]
            moving = [seg for seg in path.segments if seg.length > 0]
            if not isinstance(sp, list) or len(sp) != len(moving):
                raise c.err(
                    f"{fp}.segments",
                    f"must list one speed per path segment ({len(moving)}) "
                    f"(lines, arcs, clothoids; turns take theirs from the limits), "
                    f"got {fmt(sp)}",
                )
            speeds = [c.number(v, f"{fp}.segments[{k}]", positive=True) for k, v in enumerate(sp)]
            a = c.number(spec.get("a_max", 0.05), f"{fp}.a_max", positive=True)
            m_theta, alpha = _turn_limits(c, fp, spec, ctrl)
            lim = ProfileLimits(
                v_max=max(speeds),
                omega_max=1e9,
                m_x=0.0,
                m_theta=0.0,
                a_max=a,
                alpha_max=alpha,
                omega_turn=ctrl.omega_max - m_theta,
            )
            prof = plan_profile(path, lim, solver="sweep", speeds=speeds)
            return prof, "per segment " + ", ".join(f"{v:g}" for v in speeds)
        c.mapping(spec, fp, {"optimal"})  # its limits are inside: {optimal: {a_max: ...}}
        opt = c.mapping(
            spec["optimal"] if spec["optimal"] is not None else {},
            f"{fp}.optimal",
            allowed("scenario", "robots", "profile", "optimal"),
        )
        v_cap = c.number(opt.get("v_max", ctrl.v_max), f"{fp}.optimal.v_max", positive=True)
        if v_cap > ctrl.v_max:
            raise c.err(f"{fp}.optimal.v_max", f"must be <= robot.v_max = {ctrl.v_max:g}, got {v_cap:g}")
        m_x = c.number(opt.get("m_x", PROFILE_DEFAULTS.m_x(ctrl.v_max)), f"{fp}.optimal.m_x", nonneg=True)
        # A lower speed cap is headroom left for k_x: v <= v_max - m_x keeps (18b) strict.
        lim = ProfileLimits(
            v_max=ctrl.v_max,
            omega_max=ctrl.omega_max,
            k_y=float(ctrl.k_y),
            m_x=max(m_x, ctrl.v_max - v_cap),
            m_theta=c.number(
                opt.get("m_theta", PROFILE_DEFAULTS.m_theta(ctrl.omega_max)), f"{fp}.optimal.m_theta", nonneg=True
            ),
            a_max=c.number(opt.get("a_max", 0.05), f"{fp}.optimal.a_max", positive=True),
            a_lat=opt.get("a_lat"),
            jerk_max=opt.get("jerk_max"),
            alpha_max=c.number(opt.get("alpha_max", ALPHA_MAX_DEFAULT), f"{fp}.optimal.alpha_max", positive=True),
        )
        grid = opt.get("grid", 500)
        if isinstance(grid, bool) or not isinstance(grid, int) or grid < 2:
            raise c.err(f"{fp}.optimal.grid", f"must be a whole number >= 2, got {fmt(grid)}")
        return plan_profile(path, lim, grid=grid), "optimal"
    except ToolkitError as exc:
        if isinstance(exc, ScenarioError):
            raise
        raise c.err(fp, str(exc)) from None
