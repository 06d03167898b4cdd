"""``cftc schema [scenario|path|campaign]``: the annotated file formats, every key with its unit and default.

The text is the reference a user copies from; a test loads each annotated
example with the toolkit's own loaders, so the documentation cannot drift
from what the validators accept.
"""

from __future__ import annotations

__all__ = ["FORMATS", "add_command"]

PATH = """\
# A path: a start pose and a chain of segments with continuous heading (toolkit/paths.py).
# Lengths in metres, angles in degrees. Every key is required; unknown keys are errors.
start: [0.0, 0.0, 0.0]              # x [m], y [m], heading [deg]                    (required)
segments:                           # at least one, in order                           (required)
  - line: 0.5                       # a straight segment: length [m], > 0
  - arc: {radius: 0.2, angle: 90}   # a circular arc: radius [m] > 0, angle [deg] != 0 (positive turns left)
  - line: 5e-1                      # numbers may be written 0.5, 5e-1, 1_000; .inf and .nan are refused
"""

SCENARIO = """\
# A fleet scenario (toolkit/scenarios/schema.py). Unknown keys are errors; every error names
# the file, the field path and the value. Defaults are shown; only `robots` is required.
name: my-scenario                    # default: the file name without .yaml
description: ""                      # free text
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}   # D [m], v_max [m/s], omega_max [rad/s] (14); all > 0
controller:                          # default: the paper's controller (32)
  law: kostic2009                    # the only law of scenarios
  k_y: 11                            # gains of (15), > 0: k_y [rad/m], k_xy [1/m], c_x [1/m], c_theta [1/rad]
  k_xy: 20
  c_x: 20
  c_theta: 0.5
  saturation: tanh                   # tanh (10b) or rational (10a)
  k_x: complement                    # complement: k_x = v_max - |v_ref| - m_x (32); or a constant [m/s] > 0
  k_theta: complement                # complement: k_theta = omega_max - |omega_ref| - k_y |v_ref| - m_theta; or [rad/s]
  m_x: 0.0                           # margins of the schedules [m/s], [rad/s], >= 0
  m_theta: 0.0
sample_time: 0.04                    # T [s] of the sampled-data loop (25 Hz), > 0
duration: 60.0                       # [s], at least one sample_time
coordination:
  enabled: true                      # the priority penalties (29)-(31)
  gamma: 0.1                         # penalty threshold [m], > 0
  priorities: rules                  # the paper's rules, or a list of every robot name, highest first
check: {a_ref_max: 1.0}              # [m/s^2]: a faster change of v_ref counts as a jump (uniform continuity)
robots:                              # non-empty list; names unique                    (required)
  - name: "1"                        # (required)
    path:                            # (required) a path mapping as in `cftc schema path`, or a path file
      start: [0.0, 0.0, 0.0]         # name relative to this scenario file
      segments: [{line: 1.0}, {arc: {radius: 0.3, angle: 90}}]
    profile: {constant: 0.05, a_max: 0.05}   # (required) exactly one of:
                                     #   {constant: v [m/s], a_max: [m/s^2] (default 0.05)}
                                     #   {segments: [v1, v2, ...] one speed per path segment [m/s], a_max}
                                     #   {optimal: {v_max, a_max: 0.05, m_x, m_theta, alpha_max, a_lat, jerk_max,
                                     #              grid: 500}}  (v_max default robot.v_max; a_lat, jerk_max none)
                                     # every kind takes m_theta and alpha_max for its turns on the spot
                                     # (omega_turn = omega_max - m_theta). Profile defaults (one set, as in
                                     # `cftc profile --help` and the API's ProfileLimits):
                                     #   {defaults}
    start_time: 0.0                  # when the reference starts [s], >= 0
    offset: [0.0, 0.0, 0.0]          # initial pose minus the reference start: dx [m], dy [m], dheading [deg]
"""

CAMPAIGN = """\
# A campaign: Monte Carlo runs and sweeps of a scenario (toolkit/campaign.py, `cftc campaign`).
# Unknown keys are errors. Defaults are shown; `scenario` is required.
name: my-campaign                    # default: the file name
description: ""
scenario: paper-exp2                 # a built-in name, a file relative to this one, or a scenario mapping (required)
vary:                                # cartesian product of dotted keys of the raw scenario mapping; default {}
  coordination.gamma: [0.05, 0.1]    # each value is re-validated by the scenario schema
  robots[*].profile.constant: [0.03, 0.05]   # [i] one list item, [*] every item
seeds: 1                             # replicates per combination, >= 1
seed: 0                              # campaign seed, >= 0 (replicate k uses the same derived seed everywhere)
perturb: {initial_pose: [0.01, 0.01, 5.0]}   # normal noise std on the initial pose [m, m, deg]; default none
metrics: [collisions, min_distance, completed, makespan, rms_error, settle_time, verdict]
engine: auto                         # auto | fleet | compiled (single robot)
task_seconds: 1.0                    # target length of one task [s], > 0
settle_tolerance: 0.005              # position error below which a robot counts as settled [m], > 0
"""


def _with_profile_defaults(text: str) -> str:
    from toolkit.paths.profiles.limits import PROFILE_DEFAULTS

    return text.replace("{defaults}", PROFILE_DEFAULTS.describe())


SCENARIO = _with_profile_defaults(SCENARIO)
FORMATS = {"scenario": SCENARIO, "path": PATH, "campaign": CAMPAIGN}


def add_command(sub, out):
    """Register ``cftc schema`` on the CLI's subparsers; ``out`` prints a line."""

    def cmd_schema(args) -> int:
        out(FORMATS[args.format].rstrip("\n"))
        return 0

    s = sub.add_parser(
        "schema",
        help="print an annotated file format: every key, its unit and its default",
        description="Print the annotated YAML format of a scenario, a path or a campaign file. The "
        "output is itself a valid example (comments included).",
        epilog="Example: cftc schema path > my_path.yaml",
    )
    s.add_argument(
        "format", nargs="?", choices=tuple(FORMATS), default="scenario", help="which format (default: scenario)"
    )
    s.set_defaults(func=cmd_schema)
