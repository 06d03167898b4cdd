"""``cftc profile``: the fastest v_des(s) along a path, written as JSON, CSV, a figure and a sampled reference."""

from __future__ import annotations

import json
from pathlib import Path as FsPath

from toolkit.cli.claims import _load_controller
from toolkit.cli.common import EXIT_OK, _integer, _number, _out, dumps, finite_json
from toolkit.cli.staging import Staging
from toolkit.errors import ParameterError
from toolkit.paths.profiles.limits import PROFILE_DEFAULTS

__all__ = ["cmd_profile", "add_command"]


def _profile_k_y(args) -> float:
    """The (18c) headroom gain: ``--k-y`` when given (0 opts out), else the ``--controller``'s k_y."""
    if args.k_y is not None:
        return args.k_y
    if args.controller in (None, "paper-32"):
        from toolkit.controllers import Kostic2009

        return float(Kostic2009.paper_experiment().k_y)
    ctrl = _load_controller(args.controller)
    k_y = getattr(ctrl, "k_y", None)
    try:
        k_y = float(k_y)
    except (TypeError, ValueError):
        raise ParameterError(
            f"--controller: {args.controller!r} has no numeric gain k_y for the (18c) headroom "
            f"(got {k_y!r}); give --k-y"
        ) from None
    return k_y


_FLAGS = {"m_theta": "--m-theta", "m_x": "--m-x", "alpha_max": "--alpha-max"}


def _with_flags(exc):
    """The same error, its field names (``m_theta``) replaced by the command line's flags (``--m-theta``)."""
    import re

    msg = re.sub(r"(?<![\w-])(m_theta|m_x|alpha_max)(?![\w])", lambda m: _FLAGS[m.group(1)], str(exc))
    out = type(exc).__new__(type(exc))
    out.__dict__.update(exc.__dict__)
    out.args = (msg,)
    return out


def _limits_from_args(args):
    from toolkit.paths.profiles import ProfileLimits

    return ProfileLimits(
        v_max=args.v_max,
        omega_max=args.omega_max,
        k_y=_profile_k_y(args),
        m_x=args.m_x,
        m_theta=args.m_theta,
        a_max=args.a_max,
        a_lat=args.a_lat,
        axle=args.axle,
        v_wheel=args.v_wheel,
        alpha_max=args.alpha_max,
        jerk_max=args.jerk_max,
        v_start=args.v_start,
        v_end=args.v_end,
        v_min=args.v_min,
    )


def _json_document(data: dict) -> str:
    """JSON with one top-level key a line and each value compact.

    ``json.dumps(indent=2)`` runs the pure-Python encoder: 38 s for the 800 000-point profile of a
    10 MB path file. Each value through the C encoder takes about 1 s and reads the same to a parser.
    """
    data = finite_json(data)  # no Infinity/NaN: JSON has none
    items = [f"  {json.dumps(str(k))}: {json.dumps(v, allow_nan=False)}" for k, v in data.items()]
    return "{\n" + ",\n".join(items) + "\n}\n"


def cmd_profile(args) -> int:
    from toolkit.cli import guard as cli_guard
    from toolkit.errors import InfeasibleError
    from toolkit.paths.chain import load_path
    from toolkit.paths.profiles import plan_profile

    path = load_path(args.path)
    limits = _limits_from_args(args)
    cli_guard.check_budget(
        cli_guard.RunEstimate(
            "the grid", args.grid + len(path.segments), 1, (args.grid + len(path.segments)) * 400.0, 0.0
        ),
        "--grid",
    )
    try:
        prof = plan_profile(path, limits, solver=args.solver, grid=args.grid, smooth=args.smooth)
    except InfeasibleError as exc:  # its remedy names the limits' fields: name the flags instead
        raise _with_flags(exc) from None
    stage = Staging()
    reference = None
    if args.sample_time is not None:
        from toolkit.paths.profiles.series import reference_csv, sampled_reference

        rows = prof.traversal_time / args.sample_time + 2
        cli_guard.check_budget(cli_guard.RunEstimate("the reference CSV", rows, 1, rows * 400.0, 0.0), "--sample-time")
        ref = sampled_reference(path, prof, args.sample_time)
        stage.add(args.reference, reference_csv(ref))
        reference = {
            "file": str(args.reference),
            "sample_time": args.sample_time,
            "rows": int(len(ref["t"])),
            "end_pose": [float(ref[c][-1]) for c in ("x_ref", "y_ref", "theta_ref")],
        }
    data = prof.to_dict()
    data["path"] = {"file": str(args.path), **path.to_dict(), "length": path.length, "knots": path.knots.tolist()}
    if args.output:
        stage.add(args.output, _json_document(data))
    if args.csv:
        lines = ["s,v,t,a_next,active"]
        a_next = prof.a.tolist() + [0.0]
        # zip over Python floats: indexing NumPy arrays per element cost 4 s on an 800 000-point grid
        lines += [
            f"{s_:.9g},{v_:.9g},{t_:.9g},{a_:.9g},{act}"
            for s_, v_, t_, a_, act in zip(prof.s.tolist(), prof.v.tolist(), prof.t.tolist(), a_next, prof.active)
        ]
        stage.add(args.csv, "\n".join(lines) + "\n")
    if args.plot:
        from toolkit.report.plotting import profile_figure

        stage.add_figure(args.plot, profile_figure(prof, path, title=f"{FsPath(args.path).name}: v_des(s), {limits}"))
    stage.commit()
    if args.json:
        from toolkit.cli.guard import profile_json

        _out(dumps(profile_json(prof, path, str(args.path), list(stage.files), reference), indent=2))
        return EXIT_OK
    counts = {}
    for a in prof.active:
        counts[a] = counts.get(a, 0) + 1
    _out(
        f"{args.path}: {path.length:.4g} m, {len(path.segments)} segments, grid {len(prof.s)} points, solver "
        f"{prof.solver}"
    )
    _out(
        f"traversal time {prof.traversal_time:.6g} s, peak speed {prof.v.max():.4g} m/s, "
        f"active: {', '.join(f'{k} {v}' for k, v in sorted(counts.items()))}"
    )
    _out("wrote " + ", ".join(str(p) for p in stage.files) if stage.files else "wrote nothing (no -o, --csv, --plot)")
    return EXIT_OK


def add_command(sub):
    """Register ``cftc profile`` on the CLI's subparsers."""

    f = sub.add_parser(
        "profile",
        help="the fastest v_des(s) along a path within v_max, omega_max and (18c)",
        description="Generate a velocity profile v_des(s) for a path YAML file. Caps: v <= v_max - m_x, "
        "|kappa| v <= omega_max, (|kappa| + k_y) v <= omega_max - m_theta (Theorem 1's "
        "headroom for the controller gain k_y), optional lateral/wheel limits; "
        "|a| <= a_max; jerk with --solver casadi. Defaults (the API's and scenarios' too): "
        + PROFILE_DEFAULTS.describe()
        + ".",
        epilog="Example: cftc profile path.yaml --v-max 0.1 --omega-max 2 --k-y 11 --a-max 0.5 "
        "-o profile.json --plot profile.png",
    )
    f.epilog = (
        "Example: cftc profile path.yaml --v-max 0.1 --omega-max 2 --a-max 0.5 -o profile.json --plot "
        "profile.png --sample-time 0.04. Path format: `cftc schema path`. Leaving out --a-max (or another "
        "optional limit) means that limit is absent: unlimited acceleration. Outputs: JSON (s, v, t, a, "
        "active, limits; schema toolkit/schemas/profile.json for --json), CSV s,v,t,a_next,active, and with "
        "--sample-time the reference t,x_ref,y_ref,theta_ref,v_ref,omega_ref at that rate."
    )
    f.add_argument(
        "path",
        help="path YAML file (start: [x, y, heading_deg], segments: [line: L | arc: {radius, angle} | "
        "clothoid: {length, curvature: [k0, k1]} | turn: {angle}], optional smooth: L); angles in degrees; "
        "a turn on the spot needs --m-theta > 0 (its rate omega_max - m_theta leaves k_theta headroom, (18c)); "
        "format: `cftc schema path`",
    )
    f.add_argument("-o", "--output", help="profile JSON to write (required unless --json)")
    f.add_argument("--csv", help="also write the grid as CSV: s [m], v [m/s], t [s], a_next [m/s^2], active")
    f.add_argument("--plot", help="also write a figure of v_des(s) with its caps (.png, .svg or .pdf)")
    f.add_argument("--json", action="store_true", help="print a JSON summary on stdout (toolkit/schemas/profile.json)")
    num = _number
    f.add_argument("--v-max", type=num("--v-max"), required=True, help="speed limit [m/s]")
    f.add_argument("--omega-max", type=num("--omega-max"), required=True, help="turn-rate limit [rad/s]")
    f.add_argument(
        "--controller",
        metavar="paper-32|FILE.py:NAME",
        default="paper-32",
        help="controller whose gain k_y sets the (18c) headroom (|kappa| + k_y) v <= omega_max - m_theta "
        "(default: paper-32, controller (32), k_y = 11)",
    )
    f.add_argument(
        "--k-y",
        type=num("--k-y", nonneg=True),
        default=None,
        help="override the controller's k_y [rad/m]; --k-y 0 opts out of the (18c) headroom "
        "(default: the --controller's k_y)",
    )
    f.add_argument(
        "--m-x",
        type=num("--m-x", nonneg=True),
        default=None,
        help=f"headroom left for k_x, (18b): v <= v_max - m_x [m/s] (default: {PROFILE_DEFAULTS.m_x_fraction:g} v_max, "
        "so v_ref < v_max and k_x > 0; 0 reaches v_max, where k_x = 0)",
    )
    f.add_argument(
        "--m-theta",
        type=num("--m-theta", nonneg=True),
        default=None,
        help=f"headroom left for k_theta, (18c) [rad/s]; turns on the spot peak at omega_max - m_theta (default: "
        f"{PROFILE_DEFAULTS.m_theta_fraction:g} omega_max)",
    )
    f.add_argument("--a-max", type=num("--a-max"), help="tangential acceleration limit [m/s^2] (default: unlimited)")
    f.add_argument("--a-lat", type=num("--a-lat"), help="lateral acceleration limit [m/s^2] (default: none)")
    f.add_argument("--axle", type=num("--axle"), help="axle width W [m] (with --v-wheel; default: none)")
    f.add_argument("--v-wheel", type=num("--v-wheel"), help="wheel rim speed limit [m/s] (with --axle; default: none)")
    f.add_argument(
        "--alpha-max",
        type=num("--alpha-max"),
        default=PROFILE_DEFAULTS.alpha_max,
        help="angular acceleration limit inside segments and on the ramps of turns on the spot [rad/s^2] "
        f"(default: {PROFILE_DEFAULTS.alpha_max:g})",
    )
    f.add_argument("--jerk-max", type=num("--jerk-max"), help="jerk limit [m/s^3] (CasADi solver; default: none)")
    f.add_argument("--v-start", type=num("--v-start", nonneg=True), default=0.0, help="start speed [m/s] (default 0)")
    f.add_argument("--v-end", type=num("--v-end", nonneg=True), default=0.0, help="end speed [m/s] (default 0)")
    f.add_argument(
        "--v-min", type=num("--v-min", nonneg=True), default=0.0, help="smallest acceptable cap [m/s] (default 0)"
    )
    f.add_argument(
        "--solver",
        choices=("auto", "sweep", "casadi"),
        default="auto",
        help="exact sweep (default when no jerk) or the CasADi path-domain NLP",
    )
    f.add_argument(
        "--grid",
        type=_integer("--grid", 3, 10_000_000),
        default=500,
        help="number of grid points, 3 to 10^7 (a point on every knot is added)",
    )
    f.add_argument(
        "--smooth", type=num("--smooth", nonneg=True), default=0.0, help="weight >= 0 of the smoothness term (CasADi)"
    )
    f.add_argument(
        "--sample-time",
        type=num("--sample-time", positive=True),
        help="also write the time-parameterised reference at this rate [s], e.g. 0.04 for 25 Hz",
    )
    f.add_argument(
        "--reference", help="file for the --sample-time reference CSV (default: the -o name with _reference.csv)"
    )
    f.set_defaults(func=cmd_profile)
