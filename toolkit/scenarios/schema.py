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
    coordination: {enabled: true, gamma: 0.1, priorities: rules,   # or a list of names, highest first
                   method: feedback,        # the paper's (default) | planned (toolkit.fleet.planning.planned)
                   tie_break: [names]}      # breaks ties the rules leave (default: file order)
    check: {a_ref_max: 1.0}
    robots:
      - name: "1"
        path: {start: [x, y, heading_deg], segments: [...]}        # or a path file, relative to this one
        profile: {constant: 0.05, a_max: 0.05}                     # or {segments: [...], a_max},
                                                                   # or {optimal: {a_max: .., v_max: ..}}
        start_time: 0.0
        offset: [dx, dy, dheading_deg]                             # initial pose minus reference start
        sensing: {position_noise: 0.005}                           # per robot: overrides the fleet's value
        actuation: {lag: 0.2}
        faults:                                                    # each takes effect at the first sample >= at
          - {at: 20.0, stop: true}                                 # halts for good, stays an obstacle
          - {at: 12.0, blind: 3.0}                                 # pose measurement frozen for 3 s
          - {at: 30.0, slow: 0.5, for: 10.0}                       # actuators deliver half (for 10 s; default: end)
    sensing: {position_noise: 0.002, heading_noise: 0.01, latency: 2, seed: 7}  # std [m], [rad]; latency [samples]
    # or bounded noise, uniform in |dp| <= position_bound [m], |dtheta| <= heading_bound [rad] (adds to any std)
    actuation: {lag: 0.1, deadband: 0.005, wheel_speed_max: 6.28}               # [s], [m/s] rim speed, [rad/s]
    # deadband needs robot.axle; wheel_speed_max needs robot.axle and robot.wheel_radius [m]
      - name: "2"                                                  # a time-stamped trajectory instead
        trajectory: {file: traj.csv, start: [x, y, heading_deg]}   # or inline lists t, x, y, theta / t, v, omega

Paths may hold ``turn`` and ``clothoid`` segments in every profile kind; a turn's
``omega_ref(t)`` comes from the limits (``omega_max - m_theta`` and ``alpha_max``,
keys of every kind), since a speed along the path means nothing there. The
``segments`` kind lists one speed per line, arc or clothoid (turns excluded).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path as FsPath

import numpy as np

from toolkit.controllers import ComplementGain, ConstantGain, Kostic2009
from toolkit.errors import FileFormatError, ParameterError, fmt
from toolkit.fleet import FleetSetup
from toolkit.fleet.references import FleetReferences, RobotReference
from toolkit.scenarios.budget import check_budget, estimate_scenario
from toolkit.scenarios.keys import allowed
from toolkit.scenarios.parts import RobotSpec, _actuation, _Ctx, _robot, _sensing

__all__ = ["Scenario", "RobotSpec", "load_scenario", "builtin_names", "scenario_from_dict"]

# Every set of allowed keys comes from toolkit.scenarios.keys, which `cftc schema` prints.
_TOP = allowed("scenario")


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: a fleet, its controller, coordination, timing and stages.

    Built by :func:`scenario_from_dict` (or :func:`load_scenario`); :meth:`setup` turns it into the
    :class:`~toolkit.fleet.setup.FleetSetup` of a run.

    Attributes
    ----------
    name, description : str
        The scenario's name (default: the file's stem) and its description.
    source : str
        Where it came from: a file path or ``builtin:NAME``; error messages start with it.
    diameter : float
        Robot diameter D [m].
    controller : Kostic2009-like
        The tracking law with its gains and limits v_max [m/s], omega_max [rad/s].
    sample_time : float
        Sampling period T [s].
    duration : float
        Simulated time [s], >= sample_time.
    coordination : bool
        Whether the priority coordination is on.
    gamma : float
        Penalty threshold of the coordination [m].
    priorities : tuple of str or "rules"
        Explicit priorities (robot names, highest first), or ``"rules"`` for the paper's rules.
    a_ref_max : float
        Largest |dv_ref/dt| [m/s^2] the assumption check accepts as continuous.
    robots : tuple of RobotSpec
        The robots, in file order.
    method : {"feedback", "planned"}
        The coordination: the paper's feedback penalty, or planned clock rates.
    tie_break : tuple of str or None
        The order that breaks ties the rules leave (first wins); None: file order.
    sensing : dict
        Fleet-wide ``sensing``: noise standard deviations ``position_noise`` [m], ``heading_noise`` [rad],
        bounds ``position_bound`` [m], ``heading_bound`` [rad], ``latency`` [samples], ``seed``.
    actuation : dict
        Fleet-wide ``actuation``: ``lag`` [s], ``deadband`` [m/s], ``wheel_speed_max`` [rad/s].
    axle : float or None
        Axle width W [m] (needed by a deadband or a wheel-speed limit).
    wheel_radius : float or None
        Wheel radius [m] (needed by a wheel-speed limit).
    law : str
        ``controller.law`` as written: ``"kostic2009"`` or an own law's ``FILE.py:NAME`` / ``module:NAME``.
    """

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
    method: str = "feedback"
    tie_break: tuple | None = None
    sensing: dict = field(default_factory=dict)
    actuation: dict = field(default_factory=dict)
    axle: float | None = None
    wheel_radius: float | None = None
    law: str = "kostic2009"  # controller.law as written: an own law's proof is run by `cftc check`

    @property
    def names(self) -> tuple:
        return tuple(r.name for r in self.robots)

    def references(self) -> FleetReferences:
        return FleetReferences([RobotReference(r.name, r.path, r.profile, r.start_time) for r in self.robots])

    def _per_robot(self, block: str, key: str, default):
        fleet = getattr(self, block).get(key, default)
        return np.array([getattr(r, block).get(key, fleet) for r in self.robots])

    def sensor(self):
        """The measure stage of the scenario's ``sensing`` (fleet-wide, per robot overriding), or None."""
        if not (self.sensing or any(r.sensing for r in self.robots)):
            return None
        from toolkit.fleet.stages.sensing import BoundedSensor, CameraSensor

        kw = dict(
            position_noise=self._per_robot("sensing", "position_noise", 0.0),
            heading_noise=self._per_robot("sensing", "heading_noise", 0.0),
            latency=self._per_robot("sensing", "latency", 0).astype(int),
            seed=int(self.sensing.get("seed", 0)),
        )
        # bounded noise (issue 35): a declared bound > 0 draws uniform noise in it, on the NumPy loop
        p_b, h_b = self._per_robot("sensing", "position_bound", 0.0), self._per_robot("sensing", "heading_bound", 0.0)
        if np.any(p_b > 0) or np.any(h_b > 0):
            return BoundedSensor(position_bound=p_b, heading_bound=h_b, **kw)
        return CameraSensor(**kw)

    def actuator(self):
        """The actuate stage of the scenario's ``actuation``, or None."""
        if not (self.actuation or any(r.actuation for r in self.robots)):
            return None
        from toolkit.fleet.stages.actuation import MotorActuator

        top = self._per_robot("actuation", "wheel_speed_max", np.inf)
        return MotorActuator(
            lag=self._per_robot("actuation", "lag", 0.0),
            deadband=self._per_robot("actuation", "deadband", 0.0),
            wheel_speed_max=None if np.all(np.isinf(top)) else top,
            axle=self.axle,
            wheel_radius=self.wheel_radius,
        )

    def fault_schedule(self):
        """The robots' faults as a :class:`~toolkit.fleet.stages.faults.FaultSchedule`, or None."""
        from toolkit.fleet.stages.faults import Fault, FaultSchedule

        faults = tuple(Fault(k, **f) for k, r in enumerate(self.robots) for f in r.faults)
        return FaultSchedule(len(self.robots), faults) if faults else None

    def ranks(self):
        """Explicit priorities (0 highest) as an array of shape (n,), or None for the rules."""
        if self.priorities == "rules":
            return None
        order = {name: k for k, name in enumerate(self.priorities)}
        return np.array([order[n] for n in self.names])

    def setup(self, coordination: bool | None = None, **overrides) -> FleetSetup:
        """The :class:`~toolkit.fleet.setup.FleetSetup` of this scenario (coordination may be switched)."""
        refs = self.references()
        x0, y0, th0 = refs.start_poses()
        off = np.array([r.offset for r in self.robots], dtype=float).reshape(-1, 3)
        coord = self.coordination if coordination is None else coordination
        ranks = None
        if coord and self.priorities != "rules":
            order = {name: k for k, name in enumerate(self.priorities)}
            ranks = np.array([order[n] for n in self.names])
        args = dict(
            references=refs,
            controller=self.controller,
            diameter=self.diameter,
            sample_time=self.sample_time,
            duration=self.duration,
            initial_pose=(x0 + off[:, 0], y0 + off[:, 1], th0 + np.radians(off[:, 2])),
            coordination=coord,
            gamma=self.gamma,
            ranks=ranks,
            a_ref_max=self.a_ref_max,
            sensor=self.sensor(),
            actuator=self.actuator(),
            faults=self.fault_schedule(),
            tie_break=self.tie_break,
        )
        args.update(overrides)
        setup = FleetSetup(**args)
        if coord and self.method == "planned" and "clock_rates" not in overrides:
            from dataclasses import replace

            from toolkit.verify.safety import plan_for

            p = plan_for(setup)
            setup = replace(setup, clock_rates=p.clock_rates, held_for_good=p.held_for_good)
        return setup


# ------------------------------------------------------------------ loading
def builtin_names() -> list[str]:
    """Names of the scenarios shipped with the toolkit.

    Returns
    -------
    list of str
        The built-in names (``paper-exp1``, ``paper-exp2``, ...), sorted; each is a valid
        :func:`load_scenario` argument.
    """
    folder = resources.files("toolkit.scenarios") / "builtin"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_scenario(ref: str) -> Scenario:
    """Load a scenario from a file or by built-in name (``paper-exp1``).

    Parameters
    ----------
    ref : str
        A YAML file path (``.yaml``/``.yml``, or any existing file or a name with ``/``), else the name of a
        built-in scenario (:func:`builtin_names`). Relative path and trajectory files of a scenario file are
        resolved against its directory.

    Returns
    -------
    Scenario
        The validated scenario, its paths and profiles built.

    Raises
    ------
    FileFormatError
        No such file or built-in, or the file is not valid YAML.
    ScenarioError
        A key or value the schema refuses (the message names the file, the field path and the value).
    """
    from toolkit.yamlio import exists as _exists
    from toolkit.yamlio import loads, read_text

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


def scenario_from_dict(data, source: str = "scenario", base=None) -> Scenario:
    """Validate a scenario mapping and build its paths and profiles.

    Parameters
    ----------
    data : dict
        The scenario mapping, as read from YAML (format: the module docstring, ``cftc schema scenario``);
        lengths [m], angles in the file [deg], speeds [m/s], rates [rad/s], times [s].
    source : str
        Name of the mapping's origin, which starts every error message.
    base : pathlib.Path or None
        Directory that relative path and trajectory files are resolved against; None (a built-in or an
        inline mapping) refuses such files.

    Returns
    -------
    Scenario
        The validated scenario.

    Raises
    ------
    ScenarioError
        An unknown key, a missing or bad value, duplicate robot names, or a run beyond the budget; the
        message names the source, the field path and the value.
    """
    c = _Ctx(source)
    data = c.mapping(data, "", _TOP, required=("robots",))
    robot = c.mapping(data.get("robot", {}), "robot", allowed("scenario", "robot"))
    axle = c.number(robot["axle"], "robot.axle", positive=True) if "axle" in robot else None
    wheel_radius = (
        c.number(robot["wheel_radius"], "robot.wheel_radius", positive=True) if "wheel_radius" in robot else None
    )
    D = c.number(robot.get("diameter", 0.07), "robot.diameter", positive=True)
    v_max = c.number(robot.get("v_max", 0.1), "robot.v_max", positive=True)
    w_max = c.number(robot.get("omega_max", 2.0), "robot.omega_max", positive=True)
    ctrl = _controller(c, data.get("controller", {}), v_max, w_max, base)
    T = c.number(data.get("sample_time", 0.04), "sample_time", positive=True)
    duration = c.number(data.get("duration", 60.0), "duration", positive=True)
    if duration < T:
        raise c.err("duration", f"must be at least one sample_time ({T:g} s), got {duration:g}")
    co = c.mapping(data.get("coordination", {}), "coordination", allowed("scenario", "coordination"))
    method = co.get("method", "feedback")
    if method not in ("feedback", "planned"):
        raise c.err("coordination.method", f"must be 'feedback' or 'planned', got {fmt(method)}")
    enabled = co.get("enabled", True)
    if not isinstance(enabled, bool):
        raise c.err("coordination.enabled", f"must be true or false, got {fmt(enabled)}")
    gamma = c.number(co.get("gamma", 0.1), "coordination.gamma", positive=True)
    chk = c.mapping(data.get("check", {}), "check", allowed("scenario", "check"))
    a_ref_max = c.number(chk.get("a_ref_max", 1.0), "check.a_ref_max", positive=True)
    robots_in = data["robots"]
    if not isinstance(robots_in, list) or not robots_in:
        raise c.err("robots", f"must be a non-empty list, got {fmt(robots_in)}")
    n = len(robots_in)  # the budget before a profile is planned (100 000 robots: minutes, and far more memory)
    check_budget(estimate_scenario(n, duration, T, f"a run of {n} robots"), f"{source}: robots x duration/sample_time")
    sensing = _sensing(c, "sensing", data.get("sensing", {}), fleet=True)
    actuation = _actuation(c, "actuation", data.get("actuation", {}), axle, wheel_radius)
    robots = [_robot(c, f"robots[{k}]", item, ctrl, base, axle, wheel_radius) for k, item in enumerate(robots_in)]
    names = [r.name for r in robots]
    dup = sorted(n for n, k in Counter(names).items() if k > 1)
    if dup:
        raise c.err("robots", f"robot names must be unique, got {fmt(dup[0])} twice")
    pri = co.get("priorities", "rules")
    if pri != "rules":
        scalar = isinstance(pri, list) and all(isinstance(p, str | int) and not isinstance(p, bool) for p in pri)
        if not scalar or sorted(str(p) for p in pri) != sorted(names):  # scalars first: str() of any is short
            raise c.err(
                "coordination.priorities",
                f"must be 'rules' or a list of every robot name once, highest first; got {fmt(pri)}",
            )
        pri = tuple(str(p) for p in pri)
    tie = co.get("tie_break")
    if tie is not None:
        if (
            not isinstance(tie, list)
            or not all(isinstance(p, str | int) and not isinstance(p, bool) for p in tie)  # str() of a scalar only
            or len({str(p) for p in tie}) != len(tie)
            or not {str(p) for p in tie} <= set(names)
        ):
            raise c.err("coordination.tie_break", f"must be a list of distinct robot names, got {fmt(tie)}")
        tie = tuple(str(p) for p in tie)
    name = data.get("name", FsPath(source).stem)
    for key, val in (("name", name), ("description", data.get("description", ""))):
        if not isinstance(val, str):  # str() of a string only
            raise c.err(key, f"must be a string, got {fmt(val)}")
    return Scenario(
        law=str((data.get("controller") or {}).get("law", "kostic2009")),
        name=str(name),
        description=str(data.get("description", "")),
        source=source,
        diameter=D,
        controller=ctrl,
        sample_time=T,
        duration=duration,
        coordination=enabled,
        gamma=gamma,
        priorities=pri,
        a_ref_max=a_ref_max,
        robots=tuple(robots),
        sensing=sensing,
        actuation=actuation,
        axle=axle,
        wheel_radius=wheel_radius,
        method=method,
        tie_break=tie,
    )


_CTRL = allowed("scenario", "controller")


def _controller(c, spec, v_max, w_max, base=None) -> Kostic2009:
    spec = c.mapping(spec, "controller", _CTRL)
    law = spec.get("law", "kostic2009")
    if law != "kostic2009":
        from toolkit.controllers.loading import scenario_law

        try:  # FILE.py:NAME, module:NAME or an installed law: the gains and limits are the law's own
            return scenario_law(law, sorted(set(spec) - {"law"}), v_max, w_max, base)
        except ParameterError as exc:
            raise c.err("", str(exc)) from None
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
        return Kostic2009(
            k_y=gain("k_y"),
            k_xy=gain("k_xy"),
            c_x=gain("c_x"),
            c_theta=gain("c_theta"),
            v_max=v_max,
            omega_max=w_max,
            saturation_x=sat,
            saturation_theta=sat,
            k_x=schedule("k_x", "m_x"),
            k_theta=schedule("k_theta", "m_theta"),
        )
    except ParameterError as exc:
        raise c.err("controller", str(exc)) from None
