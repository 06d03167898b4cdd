"""``cftc profile``: the fastest v_des(s) along a path, written as JSON, CSV, a figure and a sampled reference."""

from __future__ import annotations

import json
from pathlib import Path as FsPath

from toolkit.cli.claims import _load_controller
from toolkit.cli.common import EXIT_OK, _out, dumps, finite_json
from toolkit.cli.staging import Staging
from toolkit.errors import ParameterError

__all__ = ["cmd_profile"]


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
