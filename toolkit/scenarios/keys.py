"""The keys of the file formats, once: what the validators accept, and what ``cftc schema`` prints.

Each format (a path, a scenario, a campaign) is a tree of :class:`Key`. The validators take their
sets of allowed keys from these trees (:func:`allowed`); the annotated examples of ``cftc schema``
and the JSON Schemas in ``toolkit/schemas/{path,scenario,campaign}.json`` are generated from them
(:mod:`toolkit.scenarios.formats`); ``tests/test_schema_command.py`` checks that every key a
validator accepts appears in both. A key the validator gains without an entry here is an error there.
"""

from __future__ import annotations

from dataclasses import dataclass

from toolkit.paths.profiles.limits import PROFILE_DEFAULTS

__all__ = ["Key", "PATH", "SCENARIO", "CAMPAIGN", "FORMATS", "METRICS", "NO_DEFAULT", "allowed"]

_NONE = NO_DEFAULT = object()


@dataclass(frozen=True)
class Key:
    """One key of a file format.

    Attributes
    ----------
    name : str
        The key (``""`` for the document or a list's items).
    type : str
        ``number``, ``integer``, ``boolean``, ``string``, ``mapping``, ``list`` or ``any`` (see ``schema``).
    doc : str
        What it means, in words, with the paper's names.
    unit : str
        Its unit (``m``, ``m/s``, ``deg``), or ``""``.
    default : object
        The default when left out (``_NONE``: no default; required keys say so).
    required : bool
    minimum : float or None
        Lower bound; ``exclusive`` makes it strict (``> 0``).
    enum : tuple
        The allowed values of a string.
    keys : tuple of Key
        A mapping's keys.
    items : Key or None
        A list's items.
    schema : dict or None
        A JSON Schema given directly (for the values that are one of several types).
    one_of : tuple of str
        Of these keys, exactly one must be given.
    alternatives : tuple of tuple of str
        Exactly one of these groups of keys must be given (a robot: path and profile, or trajectory).
    """

    name: str
    type: str
    doc: str = ""
    unit: str = ""
    default: object = _NONE
    required: bool = False
    minimum: float | None = None
    exclusive: bool = False
    maximum: float | None = None
    enum: tuple = ()
    keys: tuple = ()
    items: Key | None = None
    schema: dict | None = None
    one_of: tuple = ()
    alternatives: tuple = ()

    def __getitem__(self, name) -> Key:
        for k in self.keys:
            if k.name == name:
                return k
        raise KeyError(name)

    @property
    def names(self) -> set:
        return {k.name for k in self.keys}


def _pos(name, doc, unit="", default=_NONE, **kw):
    return Key(name, "number", doc, unit, default, minimum=0.0, exclusive=True, **kw)


def _nonneg(name, doc, unit="", default=_NONE, **kw):
    return Key(name, "number", doc, unit, default, minimum=0.0, **kw)


def _count(name, doc, unit="", default=_NONE, lo=0, required=False):
    return Key(name, "integer", doc, unit, default, required=required, minimum=lo)


_POSE = {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}
_NUMBERS = {"type": "array", "items": {"type": "number"}}
_NAMES = {"type": "array", "items": {"type": ["string", "integer"]}}

# ------------------------------------------------------------------ path
_SEGMENT = Key(
    "",
    "mapping",
    "one segment: exactly one of line, arc, clothoid, turn",
    one_of=("line", "arc", "clothoid", "turn"),
    keys=(
        _pos("line", "a straight segment: its length", "m"),
        Key(
            "arc",
            "mapping",
            "a circular arc; positive angle turns left",
            keys=(
                _pos("radius", "radius", "m", required=True),
                Key("angle", "number", "angle turned, != 0 (any number of laps)", "deg", required=True),
            ),
        ),
        Key(
            "clothoid",
            "mapping",
            "an Euler spiral: curvature linear in s from the first to the second value",
            keys=(
                _pos("length", "length", "m", required=True),
                Key(
                    "curvature",
                    "list",
                    "[kappa_start, kappa_end]",
                    "1/m",
                    required=True,
                    schema={**_NUMBERS, "minItems": 2, "maxItems": 2},
                ),
            ),
        ),
        Key(
            "turn",
            "mapping",
            "a turn on the spot (v_ref = 0, Theorem 1's case 2); omega_ref(t) from the profile's limits",
            keys=(Key("angle", "number", "angle turned, != 0; positive turns left", "deg", required=True),),
        ),
    ),
)
_PATH_KEYS = (
    Key("start", "list", "start pose: x [m], y [m], heading [deg]", "m, m, deg", required=True, schema=_POSE),
    Key("segments", "list", "at least one segment, in order; the heading is continuous", required=True, items=_SEGMENT),
    _pos("smooth", "a clothoid of this length at every junction where the curvature jumps", "m", default=None),
)
PATH = Key("", "mapping", "a path: a start pose and a chain of segments", keys=_PATH_KEYS)

# ------------------------------------------------------------------ scenario
_SENSING = (
    _nonneg("position_noise", "std of the measured position (camera noise)", "m", 0.0),
    _nonneg("heading_noise", "std of the measured heading", "rad", 0.0),
    _count("latency", "measurement delay", "samples", 0),
    # bounded noise (issue 35): what the robust certificate (toolkit.verify.robust_check) is computed for
    _nonneg("position_bound", "bound of the measured position's error: uniform in the disc of this radius", "m", 0.0),
    _nonneg("heading_bound", "bound of the measured heading's error: uniform in [-bound, bound]", "rad", 0.0),
)
_ACTUATION = (
    _nonneg("lag", "first-order motor lag", "s", 0.0),
    _nonneg("deadband", "wheel rim speed deadband (needs robot.axle)", "m/s", 0.0),
    _pos("wheel_speed_max", "wheel speed limit (needs robot.axle and robot.wheel_radius)", "rad/s", None),
)
_TURN_LIMITS = (
    _nonneg(
        "m_theta",
        "headroom below omega_max of a turn on the spot's rate, < robot.omega_max; default "
        f"{PROFILE_DEFAULTS.m_theta_fraction:g} robot.omega_max (shown for the default robot)",
        "rad/s",
        PROFILE_DEFAULTS.m_theta(2.0),
    ),
    _pos(
        "alpha_max",
        "angular acceleration of a turn on the spot's omega_ref ramp",
        "rad/s^2",
        PROFILE_DEFAULTS.alpha_max,
    ),
)
_PROFILE = Key(
    "profile",
    "mapping",
    "v_des(s) along the path (required with path): exactly one of constant, segments, optimal",
    one_of=("constant", "segments", "optimal"),
    keys=(
        _pos("constant", "one speed everywhere", "m/s"),
        Key(
            "segments",
            "list",
            "one speed per line, arc or clothoid (turns take theirs from the limits)",
            "m/s",
            schema={"type": "array", "items": {"type": "number", "exclusiveMinimum": 0}},
        ),
        Key(
            "optimal",
            "mapping",
            "the fastest profile within Theorem 1's caps (18b), (18c) and the limits",
            keys=(
                _pos("v_max", "speed cap, <= robot.v_max (default robot.v_max)", "m/s", None),
                _pos("a_max", "tangential acceleration limit", "m/s^2", 0.05),
                _nonneg(
                    "m_x",
                    f"headroom left for k_x, (18b); default {PROFILE_DEFAULTS.m_x_fraction:g} robot.v_max",
                    "m/s",
                    PROFILE_DEFAULTS.m_x(0.1),
                ),
                _nonneg(
                    "m_theta",
                    f"headroom left for k_theta, (18c); default {PROFILE_DEFAULTS.m_theta_fraction:g} robot.omega_max",
                    "rad/s",
                    PROFILE_DEFAULTS.m_theta(2.0),
                ),
                _pos("a_lat", "lateral acceleration limit", "m/s^2", None),
                _pos("jerk_max", "jerk limit (CasADi solver)", "m/s^3", None),
                _count("grid", "grid points", "", 500, lo=2),
                _pos("alpha_max", "angular acceleration limit", "rad/s^2", PROFILE_DEFAULTS.alpha_max),
            ),
        ),
        _pos("a_max", "acceleration of the ramps (constant, segments)", "m/s^2", 0.05),
        *_TURN_LIMITS,
    ),
)
_FAULT = Key(
    "",
    "mapping",
    "a fault from the first sample >= at: exactly one of stop, blind, slow",
    one_of=("stop", "blind", "slow"),
    keys=(
        _nonneg("at", "when it starts", "s", required=True),
        Key("stop", "boolean", "true: halts for good and stays an obstacle", schema={"const": True}),
        _pos("blind", "the pose measurement is frozen this long", "s"),
        _nonneg("slow", "fraction the actuators deliver, in [0, 1]", "", maximum=1.0),
        _pos("for", "duration of a slow fault (default: to the end)", "s", None),
    ),
)
_TRAJECTORY = Key(
    "trajectory",
    "mapping",
    "a time-stamped trajectory instead of path and profile: a CSV file, or inline t, x, y, theta or t, v, omega",
    keys=(
        Key("file", "string", "CSV file relative to the scenario file (columns t,x,y,theta or t,v,omega)"),
        Key("start", "list", "start pose for t, v, omega: x [m], y [m], heading [deg]", "m, m, deg", schema=_POSE),
        Key("t", "list", "time stamps", "s", schema=_NUMBERS),
        Key("x", "list", "positions", "m", schema=_NUMBERS),
        Key("y", "list", "positions", "m", schema=_NUMBERS),
        Key("theta", "list", "headings", "rad", schema=_NUMBERS),
        Key("v", "list", "linear velocities", "m/s", schema=_NUMBERS),
        Key("omega", "list", "angular velocities", "rad/s", schema=_NUMBERS),
        _pos("tol", "largest sideways step between samples", "m", 1e-6),
    ),
)
_ROBOT = Key(
    "",
    "mapping",
    "one robot: a path and a profile, or a trajectory",
    alternatives=(("path", "profile"), ("trajectory",)),
    keys=(
        Key("name", "string", "unique name", required=True, schema={"type": ["string", "integer"]}),
        Key(
            "path",
            "any",
            "a path mapping as in `cftc schema path`, or a path file relative to this scenario file",
            schema={"anyOf": [{"type": "string"}, {"$ref": "#/$defs/path"}]},
        ),
        _PROFILE,
        _nonneg("start_time", "when the reference starts (trajectory: its first time stamp)", "s", 0.0),
        Key(
            "offset",
            "list",
            "initial pose minus the reference start: dx [m], dy [m], dheading [deg]",
            "m, m, deg",
            [0.0, 0.0, 0.0],
            schema=_POSE,
        ),
        Key("sensing", "mapping", "this robot's sensing, overriding the fleet's (no seed)", keys=_SENSING),
        Key("actuation", "mapping", "this robot's actuation, overriding the fleet's", keys=_ACTUATION),
        Key("faults", "list", "faults of this robot", default=[], items=_FAULT),
        _TRAJECTORY,
    ),
)
_GAIN_OR_COMPLEMENT = {"anyOf": [{"const": "complement"}, {"type": "number", "exclusiveMinimum": 0}]}
_SCENARIO_KEYS = (
    Key("name", "string", "the scenario's name (default: the file name without .yaml)"),
    Key("description", "string", "free text", default=""),
    Key(
        "robot",
        "mapping",
        "the robots' size and limits (14)",
        keys=(
            _pos("diameter", "D, the discs' diameter", "m", 0.07),
            _pos("v_max", "speed limit (14)", "m/s", 0.1),
            _pos("omega_max", "turn-rate limit (14)", "rad/s", 2.0),
            _pos("axle", "axle width W (wheel speeds; actuation.deadband needs it)", "m", None),
            _pos("wheel_radius", "wheel radius (actuation.wheel_speed_max needs it)", "m", None),
        ),
    ),
    Key(
        "controller",
        "mapping",
        "controller (15); the default is the paper's (32)",
        keys=(
            Key(
                "law",
                "string",
                "kostic2009 (the law (15) with the gains below), or an own law: FILE.py:NAME (relative to this "
                "file), module:NAME, or an installed law's name (entry points cftc.laws); an own law has its own gains",
                default="kostic2009",
            ),
            _pos("k_y", "gain of (15)", "rad/m", 11.0),
            _pos("k_xy", "gain of (15)", "1/m", 20.0),
            _pos("c_x", "gain of (15)", "1/m", 20.0),
            _pos("c_theta", "gain of (15)", "1/rad", 0.5),
            Key("saturation", "string", "tanh (10b) or rational (10a)", default="tanh", enum=("tanh", "rational")),
            Key(
                "k_x",
                "any",
                "complement: k_x = v_max - |v_ref| - m_x (32); or a constant > 0",
                "m/s",
                "complement",
                schema=_GAIN_OR_COMPLEMENT,
            ),
            Key(
                "k_theta",
                "any",
                "complement: k_theta = omega_max - |omega_ref| - k_y |v_ref| - m_theta; or a constant > 0",
                "rad/s",
                "complement",
                schema=_GAIN_OR_COMPLEMENT,
            ),
            _nonneg("m_x", "margin of the k_x schedule", "m/s", 0.0),
            _nonneg("m_theta", "margin of the k_theta schedule", "rad/s", 0.0),
        ),
    ),
    _pos("sample_time", "T of the sampled-data loop (0.04: 25 Hz)", "s", 0.04),
    _pos("duration", "length of the run, at least one sample_time", "s", 60.0),
    Key(
        "coordination",
        "mapping",
        "the priority penalties (29)-(31)",
        keys=(
            Key("enabled", "boolean", "coordination on", default=True),
            _pos("gamma", "penalty threshold", "m", 0.1),
            Key(
                "priorities",
                "any",
                "rules (the paper's), or a list of every robot name, highest first",
                default="rules",
                schema={"anyOf": [{"const": "rules"}, _NAMES]},
            ),
            Key(
                "method",
                "string",
                "feedback (the paper's penalties) or planned (toolkit.fleet.planning: a schedule from the dry run)",
                default="feedback",
                enum=("feedback", "planned"),
            ),
            Key(
                "tie_break",
                "list",
                "distinct robot names breaking the ties the rules leave (default: file order)",
                default=None,
                schema=_NAMES,
            ),
        ),
    ),
    Key(
        "check",
        "mapping",
        "the pre-run check",
        keys=(_pos("a_ref_max", "a faster change of v_ref counts as a jump (uniform continuity)", "m/s^2", 1.0),),
    ),
    Key(
        "sensing",
        "mapping",
        "the measure stage, fleet-wide (robots may override)",
        keys=(*_SENSING, _count("seed", "noise seed (fleet-wide only)", "", 0)),
    ),
    Key("actuation", "mapping", "the actuate stage, fleet-wide (robots may override)", keys=_ACTUATION),
    Key("robots", "list", "non-empty; names unique", required=True, items=_ROBOT),
)
SCENARIO = Key("", "mapping", "a fleet scenario", keys=_SCENARIO_KEYS)

# ------------------------------------------------------------------ campaign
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
    "theorem1",
    "outcome",
    "run_status",
)
_CAMPAIGN_KEYS = (
    Key("name", "string", "the campaign's name (default: the file name)"),
    Key("description", "string", "free text", default=""),
    Key(
        "scenario",
        "any",
        "a built-in name, a file relative to this one, or a scenario mapping (required unless random_fleet)",
        schema={"anyOf": [{"type": "string"}, {"type": "object"}]},
    ),
    Key(
        "vary",
        "mapping",
        "cartesian product of dotted keys of the raw scenario: [i] one list item, [*] every item; "
        "each value is re-validated by the scenario schema",
        default={},
        schema={"type": "object", "additionalProperties": {"type": "array", "minItems": 1}},
    ),
    _count("seeds", "replicates per combination", "", 1, lo=1),
    _count("seed", "campaign seed (replicate k uses the same derived seed in every combination)", "", 0),
    Key(
        "random_fleet",
        "mapping",
        "instead of scenario and seeds: replicate k runs fleet k of toolkit.scenarios.fleetgen.random_fleet",
        default=None,
        keys=(
            Key(
                "robots",
                "any",
                "robots per fleet: a count or a range [lo, hi]",
                required=True,
                schema={"anyOf": [{"type": "integer", "minimum": 1}, {"type": "array", "items": {"type": "integer"}}]},
            ),
            _count("count", "number of fleets (the replicates)", "", lo=1, required=True),
            _count("seed", "generator seed", "", 0),
            _pos("side", "side of the square floor", "m", 2.0),
        ),
    ),
    Key(
        "perturb",
        "mapping",
        "per replicate: normal noise on the initial pose, drawn from the run's seed",
        default=None,
        keys=(Key("initial_pose", "list", "std of x, y, heading", "m, m, deg", schema=_POSE),),
    ),
    Key(
        "metrics",
        "list",
        "columns of runs.csv: theorem1 is Theorem 1's hypotheses on the coordinated references "
        "(holds/fails), outcome what the run did (collision, no collision, aborted: toolkit.fleet.outcome), "
        "run_status how it ended (completed, incomplete, deadlock, collided, aborted); verdict is accepted as the "
        "old name of theorem1 and written as theorem1 (not in this schema: new files say theorem1)",
        default=list(METRICS),
        schema={"type": "array", "items": {"enum": list(METRICS)}, "minItems": 1},
    ),
    Key(
        "engine",
        "string",
        "auto, fleet, or compiled (single robot, the ideal loop)",
        default="auto",
        enum=("auto", "fleet", "compiled"),
    ),
    _pos("task_seconds", "target length of one task (runs are batched to about this)", "s", 1.0),
    _pos("settle_tolerance", "position error below which a robot counts as settled", "m", 0.005),
)
CAMPAIGN = Key("", "mapping", "a campaign: Monte Carlo runs and sweeps of a scenario", keys=_CAMPAIGN_KEYS)
FORMATS = {"scenario": SCENARIO, "path": PATH, "campaign": CAMPAIGN}


def allowed(fmt: str, *where) -> set:
    """The keys the validator of ``fmt`` accepts at ``where`` (``allowed("scenario", "robots", "profile")``)."""
    key = FORMATS[fmt]
    for name in where:
        key = key[name]
        while key.items is not None:
            key = key.items
    return key.names
