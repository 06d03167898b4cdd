"""The ``cftc`` command line. The only module that prints or writes files.

Exit codes: 0 success; 1 a check failed (a claim, Theorem 1's assumptions, a
collision where none was allowed); 2 bad input (one line on stderr naming the
field and the value, no traceback, no partial output); 3 an internal error (one
line; ``--debug`` shows the traceback).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import io
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path as FsPath

from .errors import FileFormatError, ParameterError, ToolkitError

__all__ = ["main"]

EXIT_OK, EXIT_CHECK, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
_UMASK = os.umask(0)
os.umask(_UMASK)


class _UsageError(ToolkitError):
    """Bad command-line input (reported like any ToolkitError)."""


class _HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Shows each option's default (unless it is None or False, or the help states it already)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if ("%(default)" not in text and "default" not in text and action.default not in (None, False)
                and action.default is not argparse.SUPPRESS and action.option_strings):
            text += " (default: %(default)s)"
        return text


class _Parser(argparse.ArgumentParser):
    def __init__(self, *a, **kw):
        kw.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*a, **kw)

    def error(self, message):  # one line, exit 2, as for every other bad input
        raise _UsageError(f"{self.prog}: {message}")


# ---------------------------------------------------------------- atomic output
class Staging:
    """Collect output files and move them into place only when everything succeeded."""

    def __init__(self):
        self.files: dict[FsPath, bytes] = {}

    def add(self, path, data):
        self.files[FsPath(path)] = data.encode() if isinstance(data, str) else data

    def add_figure(self, path, fig):
        buf = io.BytesIO()
        fmt = FsPath(path).suffix.lstrip(".") or "png"
        meta = {"Software": None} if fmt == "png" else ({"Creator": None, "Producer": None, "CreationDate": None}
                                                         if fmt == "pdf" else None)
        fig.savefig(buf, format=fmt, metadata=meta)
        import matplotlib.pyplot as plt

        plt.close(fig)
        self.add(path, buf.getvalue())

    def commit(self):
        done, made = [], []
        path = None
        try:
            for path, data in self.files.items():
                missing = [d for d in (path.parent, *path.parent.parents) if not d.exists()]
                for d in reversed(missing):  # remember what we create, to remove it if a later write fails
                    d.mkdir()
                    made.append(d)
                fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
                with os.fdopen(fd, "wb") as fh:
                    fh.write(data)
                os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; outputs are ordinary files
                done.append((tmp, path))
            for tmp, path in done:
                os.replace(tmp, path)
        except OSError as exc:
            for tmp, _ in done:
                if os.path.exists(tmp):
                    os.unlink(tmp)
            for d in reversed(made):  # no empty directories left behind
                try:
                    d.rmdir()
                except OSError:
                    pass
            raise FileFormatError(f"{path or exc.filename or 'output'}: cannot write ({exc.strerror})") from None


def _out(msg=""):
    print(msg, flush=True)


def check_out_dir(path, flag="--out"):
    """Refuse an output directory that is an existing file, before any work is done."""
    p = FsPath(path)
    if p.exists() and not p.is_dir():
        raise FileFormatError(f"{flag}: {str(path)!r} exists and is not a directory")
    return p


# ---------------------------------------------------------------- derive / report
def _load_controller(spec: str):
    """``FILE.py:NAME`` or ``package.module:NAME`` -> a controller (object or zero-argument factory)."""
    if ":" not in spec:
        raise ParameterError(f"--controller: expected FILE.py:NAME or module:NAME, got {spec!r}")
    where, name = spec.rsplit(":", 1)
    if not where.endswith(".py") and ("/" in where or os.sep in where or FsPath(where).is_file()):
        raise ParameterError(f"--controller: expected a .py file or a dotted module name, got {where!r}")
    try:
        if where.endswith(".py"):
            p = FsPath(where)
            if not p.is_file():
                raise FileFormatError(f"--controller: no such file {where!r}")
            modname = f"_cftc_user_{p.stem}"
            mspec = importlib.util.spec_from_file_location(modname, p)
            mod = importlib.util.module_from_spec(mspec)
            # registered before it runs: dataclasses under `from __future__ import annotations` look it up
            sys.modules[modname] = mod
            try:
                mspec.loader.exec_module(mod)
            except BaseException:
                sys.modules.pop(modname, None)
                raise
        else:
            mod = importlib.import_module(where)
    except ToolkitError:
        raise
    except Exception as exc:  # the user's module failed to import: say so in one line
        raise ParameterError(f"--controller: cannot import {where!r}: {type(exc).__name__}: {exc}") from None
    if not hasattr(mod, name):
        raise ParameterError(f"--controller: {where!r} has no attribute {name!r}")
    obj = getattr(mod, name)

    from .controllers.base import TrackingLaw

    def is_controller(o):
        return isinstance(o, TrackingLaw) and not isinstance(o, type)

    if not is_controller(obj) and callable(obj):
        try:
            obj = obj()
        except ToolkitError:
            raise
        except Exception as exc:
            raise ParameterError(f"--controller: {name}() failed: {type(exc).__name__}: {exc}") from None
    if not is_controller(obj):
        raise ParameterError(f"--controller: {name!r} is not a controller (the protocol toolkit.controllers.base.TrackingLaw needs __call__, lyapunov, dissipation, v_max, omega_max), "
                             f"got {type(obj).__name__}")
    return obj


def _check_proof_data(c, spec):
    """The law and its proof data must evaluate with the SymPy backend: else one line, exit 2."""
    import sympy as sp

    from .hypotheses import OMEGA_REF, V_REF
    from .ops import SYMPY

    x, y, th = sp.symbols("x_e y_e theta_e", real=True)
    what = "the law"
    try:
        for e in c(x, y, th, V_REF, OMEGA_REF, ops=SYMPY):
            sp.sympify(e, strict=True)  # a string or an opaque object is not an expression
        what = "lyapunov"
        sp.sympify(c.lyapunov(x, y, th, ops=SYMPY), strict=True)
        what = "dissipation"
        for t in c.dissipation(x, y, th, V_REF, OMEGA_REF, ops=SYMPY):
            sp.sympify(t.weight, strict=True), sp.sympify(t.phi(sp.Symbol("z", real=True)), strict=True)
    except ToolkitError:
        raise
    except Exception as exc:
        msg = " ".join(str(exc).split())[:160]
        raise ParameterError(f"--controller: {spec}: SymPy cannot read {what}: {type(exc).__name__}: {msg}") from None


def _subjects(args):
    if getattr(args, "baselines", False):
        from .cli_fleet import baseline_subjects

        base, desc = _subjects(type("A", (), {"controller": args.controller, "name": args.name})())
        extra, edesc = baseline_subjects()
        return base + extra, {**desc, **edesc}
    if args.controller:
        c = _load_controller(args.controller)
        _check_proof_data(c, args.controller)
        return [(args.name or "user", c)], {args.name or "user": f"user controller {args.controller}"}
    import derivations

    desc = {
        "paper-32": "controller (32) of the experiments: k_y = 11, k_xy = c_x = 20, c_theta = 0.5, tanh, "
                    "k_x = v_max - |v_ref|, k_theta = omega_max - |omega_ref| - 11 |v_ref| (the paper prints 11 v_ref), "
                    "v_max = 0.1, omega_max = 2",
        "general-15-tanh": "controller (15) with every gain a positive symbol, constant k_x, k_theta, tanh (10b)",
        "general-15-rational": "controller (15) with every gain a positive symbol, constant k_x, k_theta, rational (10a)",
        "general-15-scheduled": "controller (15) with every gain a positive symbol and the schedules of (32) with "
                                "symbolic margins: k_x = v_max - |v_ref| - m_x, k_theta = omega_max - |omega_ref| "
                                "- k_y |v_ref| - m_theta, tanh (10b)",
    }
    return derivations.default_subjects(), desc


def _run_claims(args, quiet=False):
    import derivations

    subjects, desc = _subjects(args)
    t0 = time.perf_counter()

    def line(c):
        if not quiet:
            _out(f"{c.verdict.value.upper() if c.verdict == 'fails' else c.verdict.value:<24} {c.id:<34} "
                 f"{c.equation:<18} {c.seconds:6.3f} s")
            if c.verdict == "fails" and c.residual is not None:
                import sympy as sp

                _out(f"    residual: {sp.sstr(c.residual)[:400]}")
            if c.verdict == "fails" and c.counterexample:
                _out(f"    counterexample: {json.dumps(c.counterexample, sort_keys=True)[:400]}")
            if c.verdict == "not applicable" and c.note:
                _out(f"    why: {c.note[:200]}")
            if c.verdict == "holds under assumptions" and c.numbers.get("assumptions"):
                _out(f"    assumes: {'; '.join(c.numbers['assumptions'])[:300]}")

    claims = derivations.run_claims(subjects, progress=line)
    return claims, desc, time.perf_counter() - t0


def cmd_derive(args) -> int:
    claims, _, total = _run_claims(args)
    failed = [c for c in claims if c.verdict == "fails"]
    _out(f"{len(claims)} claims, {len(failed)} failed, {total:.2f} s")
    if failed:
        _out("failed: " + ", ".join(c.id for c in failed))
    return EXIT_CHECK if failed else EXIT_OK


def _stage_theorem1(stage, out_dir, claims, desc):
    from . import report

    out_dir = FsPath(out_dir)
    stage.add(out_dir / "theorem1.md", report.theorem1_markdown(claims, desc))
    stage.add(out_dir / "theorem1.html", report.theorem1_html(claims, desc))
    stage.add(out_dir / "theorem1.json", report.theorem1_json(claims, desc))


def cmd_report(args) -> int:
    check_out_dir(args.out)
    claims, desc, total = _run_claims(args, quiet=True)
    stage = Staging()
    _stage_theorem1(stage, args.out, claims, desc)
    stage.commit()
    failed = [c for c in claims if c.verdict == "fails"]
    _out(f"wrote {', '.join(str(p) for p in stage.files)} ({len(claims)} claims, {len(failed)} failed, {total:.2f} s)")
    return EXIT_CHECK if failed else EXIT_OK


# ---------------------------------------------------------------- profile
def _profile_k_y(args) -> float:
    """The (18c) headroom gain: ``--k-y`` when given (0 opts out), else the ``--controller``'s k_y."""
    if args.k_y is not None:
        return args.k_y
    if args.controller in (None, "paper-32"):
        from .controllers import Kostic2009

        return float(Kostic2009.paper_experiment().k_y)
    ctrl = _load_controller(args.controller)
    k_y = getattr(ctrl, "k_y", None)
    try:
        k_y = float(k_y)
    except (TypeError, ValueError):
        raise ParameterError(f"--controller: {args.controller!r} has no numeric gain k_y for the (18c) headroom "
                             f"(got {k_y!r}); give --k-y") from None
    return k_y


def _limits_from_args(args):
    from .profiles import ProfileLimits

    return ProfileLimits(
        v_max=args.v_max, omega_max=args.omega_max, k_y=_profile_k_y(args), m_x=args.m_x, m_theta=args.m_theta,
        a_max=args.a_max, a_lat=args.a_lat, axle=args.axle, v_wheel=args.v_wheel, alpha_max=args.alpha_max,
        jerk_max=args.jerk_max, v_start=args.v_start, v_end=args.v_end, v_min=args.v_min)


def _json_document(data: dict) -> str:
    """JSON with one top-level key a line and each value compact.

    ``json.dumps(indent=2)`` runs the pure-Python encoder: 38 s for the 800 000-point profile of a
    10 MB path file. Each value through the C encoder takes about 1 s and reads the same to a parser.
    """
    items = [f"  {json.dumps(str(k))}: {json.dumps(v)}" for k, v in data.items()]
    return "{\n" + ",\n".join(items) + "\n}\n"


def cmd_profile(args) -> int:
    from . import cli_guard
    from .paths import load_path
    from .profiles import plan_profile

    path = load_path(args.path)
    limits = _limits_from_args(args)
    cli_guard.check_budget(cli_guard.RunEstimate("the grid", args.grid + len(path.segments), 1,
                                                 (args.grid + len(path.segments)) * 400.0, 0.0), "--grid")
    prof = plan_profile(path, limits, solver=args.solver, grid=args.grid, smooth=args.smooth)
    stage = Staging()
    reference = None
    if args.sample_time is not None:
        from .profiles.series import reference_csv, sampled_reference

        rows = prof.traversal_time / args.sample_time + 2
        cli_guard.check_budget(cli_guard.RunEstimate("the reference CSV", rows, 1, rows * 400.0, 0.0),
                               "--sample-time")
        ref = sampled_reference(path, prof, args.sample_time)
        stage.add(args.reference, reference_csv(ref))
        reference = {"file": str(args.reference), "sample_time": args.sample_time, "rows": int(len(ref["t"])),
                     "end_pose": [float(ref[c][-1]) for c in ("x_ref", "y_ref", "theta_ref")]}
    data = prof.to_dict()
    data["path"] = {"file": str(args.path), **path.to_dict(), "length": path.length, "knots": path.knots.tolist()}
    if args.output:
        stage.add(args.output, _json_document(data))
    if args.csv:
        lines = ["s,v,t,a_next,active"]
        a_next = prof.a.tolist() + [0.0]
        # zip over Python floats: indexing NumPy arrays per element cost 4 s on an 800 000-point grid
        lines += [f"{s_:.9g},{v_:.9g},{t_:.9g},{a_:.9g},{act}"
                  for s_, v_, t_, a_, act in zip(prof.s.tolist(), prof.v.tolist(), prof.t.tolist(), a_next, prof.active)]
        stage.add(args.csv, "\n".join(lines) + "\n")
    if args.plot:
        from .plotting import profile_figure

        stage.add_figure(args.plot, profile_figure(prof, path, title=f"{FsPath(args.path).name}: v_des(s), {limits}"))
    stage.commit()
    if args.json:
        from .cli_guard import profile_json

        _out(json.dumps(profile_json(prof, path, str(args.path), list(stage.files), reference), indent=2))
        return EXIT_OK
    counts = {}
    for a in prof.active:
        counts[a] = counts.get(a, 0) + 1
    _out(f"{args.path}: {path.length:.4g} m, {len(path.segments)} segments, grid {len(prof.s)} points, solver {prof.solver}")
    _out(f"traversal time {prof.traversal_time:.6g} s, peak speed {prof.v.max():.4g} m/s, "
         f"active: {', '.join(f'{k} {v}' for k, v in sorted(counts.items()))}")
    _out("wrote " + ", ".join(str(p) for p in stage.files) if stage.files else "wrote nothing (no -o, --csv, --plot)")
    return EXIT_OK


# ---------------------------------------------------------------- parser
def _number(name, positive=False, nonneg=False):
    def conv(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
        if not math.isfinite(x):  # leave an option out for "unlimited"; inf and nan are never a limit
            raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
        if positive and not x > 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
        if nonneg and not x >= 0:
            raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
        return x

    return conv


def _integer(name, lo=None, hi=None):
    def conv(text):
        try:
            x = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
        if (lo is not None and x < lo) or (hi is not None and x > hi):
            raise argparse.ArgumentTypeError(f"must be in [{lo}, {hi}], got {text!r}")
        return x

    return conv


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="cftc", description=(
        "Collision-free tracking control of unicycle robots (Kostic et al., CDC 2009): symbolic proofs of "
        "Theorem 1 from the code, velocity profiles v_des(s), and a coordinated-fleet simulator."),
        epilog="Exit codes: 0 all holds, 1 a check failed, 2 bad input (one line on stderr, nothing written), "
               "3 internal error. File formats: `cftc schema scenario|path|campaign` and the README. "
               "Start with `cftc reproduce`.")
    p.add_argument("--debug", action="store_true", help="show the Python traceback of an internal error")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    d = sub.add_parser("derive", help="check every claim of Theorem 1's proof against the code (exit 1 on a failure)",
                       description="Run the symbolic claims: (4), (5), (10a,b), (12), (16), (17), (19), (20), (25), "
                                   "(27), (18) => (14) and the worst-case search. One line per claim.")
    d.add_argument("--controller", metavar="FILE.py:NAME",
                   help="check your own controller instead: a controller object or zero-argument factory with the "
                        "call and proof data of toolkit.controllers.Kostic2009 (or package.module:NAME)")
    d.add_argument("--name", help="subject name used in the claim ids (default 'user')")
    d.add_argument("--baselines", action="store_true",
                   help="also check the baseline laws' own Lyapunov claims (Kanayama 1990, Jiang-Nijmeijer 1997, "
                        "JLN 2001 reconstructed)")
    d.add_argument("--json", action="store_true",
                   help="print one JSON object (verdicts, failed claims, residuals, counterexamples) instead of lines; "
                        "schema: toolkit/schemas/derive.json")
    d.epilog = ("Example: cftc derive --controller my_law.py:my_controller --name mine. The controller interface is "
                "described in the README (section 'Command line'). Exit 0 when every claim holds, 1 when one fails.")
    d.set_defaults(func=cmd_derive)

    r = sub.add_parser("report", help="regenerate reports/theorem1.{md,html,json}",
                       description="Write the Theorem 1 report as Markdown (GitHub LaTeX), self-contained HTML "
                                   "(MathML) and JSON. Deterministic: the committed reports are checked by a test.")
    r.add_argument("--out", default="reports", help="output directory (default: reports)")
    r.add_argument("--controller", metavar="FILE.py:NAME", help="report on your own controller")
    r.add_argument("--name", help="subject name for --controller")
    r.epilog = "Example: cftc report --out /tmp/reports"
    r.set_defaults(func=cmd_report)

    f = sub.add_parser("profile", help="the fastest v_des(s) along a path within v_max, omega_max and (18c)",
                       description="Generate a velocity profile v_des(s) for a path YAML file. Caps: v <= v_max - m_x, "
                                   "|kappa| v <= omega_max, (|kappa| + k_y) v <= omega_max - m_theta (Theorem 1's "
                                   "headroom for the controller gain k_y), optional lateral/wheel limits; "
                                   "|a| <= a_max; jerk with --solver casadi.",
                       epilog="Example: cftc profile path.yaml --v-max 0.1 --omega-max 2 --k-y 11 --a-max 0.5 "
                              "-o profile.json --plot profile.png")
    f.epilog = ("Example: cftc profile path.yaml --v-max 0.1 --omega-max 2 --a-max 0.5 -o profile.json --plot "
                "profile.png --sample-time 0.04. Path format: `cftc schema path`. Leaving out --a-max (or another "
                "optional limit) means that limit is absent: unlimited acceleration. Outputs: JSON (s, v, t, a, "
                "active, limits; schema toolkit/schemas/profile.json for --json), CSV s,v,t,a_next,active, and with "
                "--sample-time the reference t,x_ref,y_ref,theta_ref,v_ref,omega_ref at that rate.")
    f.add_argument("path", help="path YAML file (start: [x, y, heading_deg], segments: [line: L | arc: {radius, angle}]); "
                                "format: `cftc schema path`")
    f.add_argument("-o", "--output", help="profile JSON to write (required unless --json)")
    f.add_argument("--csv", help="also write the grid as CSV: s [m], v [m/s], t [s], a_next [m/s^2], active")
    f.add_argument("--plot", help="also write a figure of v_des(s) with its caps (.png, .svg or .pdf)")
    f.add_argument("--json", action="store_true", help="print a JSON summary on stdout (toolkit/schemas/profile.json)")
    num = _number
    f.add_argument("--v-max", type=num("--v-max"), required=True, help="speed limit [m/s]")
    f.add_argument("--omega-max", type=num("--omega-max"), required=True, help="turn-rate limit [rad/s]")
    f.add_argument("--controller", metavar="paper-32|FILE.py:NAME", default="paper-32",
                   help="controller whose gain k_y sets the (18c) headroom (|kappa| + k_y) v <= omega_max - m_theta "
                        "(default: paper-32, controller (32), k_y = 11)")
    f.add_argument("--k-y", type=num("--k-y", nonneg=True), default=None,
                   help="override the controller's k_y [rad/m]; --k-y 0 opts out of the (18c) headroom "
                        "(default: the --controller's k_y)")
    f.add_argument("--m-x", type=num("--m-x", nonneg=True), default=0.0, help="headroom left for k_x, (18b) [m/s]")
    f.add_argument("--m-theta", type=num("--m-theta", nonneg=True), default=0.0,
                   help="headroom left for k_theta, (18c) [rad/s]")
    f.add_argument("--a-max", type=num("--a-max"), help="tangential acceleration limit [m/s^2] (default: unlimited)")
    f.add_argument("--a-lat", type=num("--a-lat"), help="lateral acceleration limit [m/s^2] (default: none)")
    f.add_argument("--axle", type=num("--axle"), help="axle width W [m] (with --v-wheel; default: none)")
    f.add_argument("--v-wheel", type=num("--v-wheel"), help="wheel rim speed limit [m/s] (with --axle; default: none)")
    f.add_argument("--alpha-max", type=num("--alpha-max"),
                   help="angular acceleration limit inside segments [rad/s^2] (default: none)")
    f.add_argument("--jerk-max", type=num("--jerk-max"), help="jerk limit [m/s^3] (CasADi solver; default: none)")
    f.add_argument("--v-start", type=num("--v-start", nonneg=True), default=0.0, help="start speed [m/s] (default 0)")
    f.add_argument("--v-end", type=num("--v-end", nonneg=True), default=0.0, help="end speed [m/s] (default 0)")
    f.add_argument("--v-min", type=num("--v-min", nonneg=True), default=0.0,
                   help="smallest acceptable cap [m/s] (default 0)")
    f.add_argument("--solver", choices=("auto", "sweep", "casadi"), default="auto",
                   help="exact sweep (default when no jerk) or the CasADi path-domain NLP")
    f.add_argument("--grid", type=_integer("--grid", 3, 10_000_000), default=500,
                   help="number of grid points, 3 to 10^7 (a point on every knot is added)")
    f.add_argument("--smooth", type=num("--smooth", nonneg=True), default=0.0,
                   help="weight >= 0 of the smoothness term (CasADi)")
    f.add_argument("--sample-time", type=num("--sample-time", positive=True),
                   help="also write the time-parameterised reference at this rate [s], e.g. 0.04 for 25 Hz")
    f.add_argument("--reference", help="file for the --sample-time reference CSV (default: the -o name with "
                                       "_reference.csv)")
    f.set_defaults(func=cmd_profile)

    _add_fleet_commands(sub)
    _add_ci_options(sub)
    return p


def _add_fleet_commands(sub):
    """Commands of the fleet harness (defined in toolkit.cli_fleet to keep this module readable)."""
    try:
        from . import cli_fleet
    except ImportError:  # pragma: no cover - during bootstrap only
        return
    cli_fleet.add_commands(sub, Staging, _out)


def _add_ci_options(sub):
    """Options and help shared by the commands: ``--json`` on simulate, examples, where formats are documented."""
    from . import cli_schema

    cli_schema.add_command(sub, _out)
    if "simulate" in sub.choices:
        m = sub.choices["simulate"]
        if not any("--json" in a.option_strings for a in m._actions):
            m.add_argument("--json", action="store_true",
                           help="print a JSON summary on stdout (toolkit/schemas/simulate.json)")
        for a in m._actions:
            if "--duration" in a.option_strings:
                a.type = _number("--duration")
    if "check" in sub.choices:
        c = sub.choices["check"]
        c.epilog = c.epilog or ("Example: cftc check paper-exp2 --json. Scenario format: `cftc schema scenario`; "
                                "JSON schema: toolkit/schemas/check.json. Exit 0 when the hypotheses hold, 1 when not "
                                "(or when robots overlap at t = 0).")
    if "simulate" in sub.choices:
        sub.choices["simulate"].epilog = (sub.choices["simulate"].epilog or "") + (". Scenario format: `cftc schema scenario`. Robots that overlap at t = 0 "
                                           "are a failed check (exit 1).")
    for name, ex in (("reproduce", "cftc reproduce --out reports"), ("compare", "cftc compare --out reports"),
                     ("bench", "cftc bench profiles --quick"), ("scenarios", "cftc scenarios")):
        if name in sub.choices and not sub.choices[name].epilog:
            sub.choices[name].epilog = f"Example: {ex}"


def _guard(args):
    """Checks before a command does any work; an exit code to stop with, or None to go on."""
    from . import cli_guard as g

    cmd = args.command
    if cmd in ("derive", "report") and args.controller is not None:
        if not args.controller.strip():
            raise ParameterError("--controller: expected FILE.py:NAME or module:NAME, got ''")
        _check_proof_data(_load_controller(args.controller), args.controller)
    if cmd == "profile":
        if args.output is None and not args.json:
            raise _UsageError("cftc profile: -o/--output is required unless --json is given")
        if args.sample_time is not None and not args.reference:
            if not args.output:
                raise _UsageError("cftc profile: --sample-time needs --reference FILE (or -o to name it after)")
            o = FsPath(args.output)
            args.reference = str(o.with_name(o.stem + "_reference.csv"))
        if args.reference and args.sample_time is None:
            raise _UsageError("cftc profile: --reference needs --sample-time")
        g.check_figure_name("--plot", args.plot)
        g.check_outputs([("-o", args.output), ("--csv", args.csv), ("--plot", args.plot),
                         ("--reference", args.reference)], inputs=[("PATH", args.path)])
    elif cmd in ("report", "reproduce", "compare"):
        g.check_outputs([], directories=[("--out", args.out)])
    elif cmd in ("check", "simulate"):
        if cmd == "simulate":
            g.check_outputs([], directories=[("-o", args.output)])
        from .scenarios.schema import load_scenario

        sc = load_scenario(args.scenario)
        duration = getattr(args, "duration", None) or sc.duration
        est = g.estimate_run(len(sc.robots), duration, sc.sample_time, what=f"{sc.name}: the {cmd}")
        g.check_budget(est, "--duration" if getattr(args, "duration", None) else "duration/sample_time")
        setup = sc.setup()
        x0, y0, _ = setup.initial_pose
        hits = g.initial_overlaps(sc.names, x0, y0, sc.diameter)
        if hits:
            msg = g.overlap_message(sc.name, hits, sc.diameter)
            if getattr(args, "json", False):
                _out(json.dumps({"command": cmd, "schema_version": g.SCHEMA_VERSION, "exit_code": EXIT_CHECK,
                                 "verdict": "fails", "holds": False, "label": "initial poses", "violations": [msg],
                                 "robots": [], "overlaps": [{"robots": [a, b], "distance": d} for a, b, d in hits]},
                                indent=2, sort_keys=True))
            else:
                _out(msg)
            return EXIT_CHECK
    return None


def _derive_json(args) -> int:
    from .cli_guard import claims_json

    claims, _, total = _run_claims(args, quiet=True)
    code = EXIT_CHECK if any(c.verdict == "fails" for c in claims) else EXIT_OK
    _out(json.dumps(claims_json(claims, code, total), indent=2, sort_keys=True))
    return code


def _simulate_json(args) -> int:
    import contextlib

    from .cli_guard import simulate_json

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):  # the human lines are replaced by the JSON document
        code = args.func(args)
    out_dir = FsPath(args.output)
    lines = buf.getvalue().splitlines()
    written = [p for p in sorted(out_dir.iterdir())] if out_dir.is_dir() else []
    metrics_file = out_dir / "metrics.json"
    if code == EXIT_CHECK and not metrics_file.exists():
        from .cli_fleet import _check
        from .scenarios.schema import load_scenario

        doc = simulate_json(None, code, [], refused=lines[-1] if lines else "refused",
                            desired=_check(load_scenario(args.scenario)).to_dict())
    else:
        doc = simulate_json(json.loads(metrics_file.read_text()), code, written)
    _out(json.dumps(doc, indent=2, sort_keys=True))
    return code


def _dispatch(args) -> int:
    stop = _guard(args)
    if stop is not None:
        return stop
    if args.command == "derive" and getattr(args, "json", False):
        run = _derive_json
    elif args.command == "simulate" and getattr(args, "json", False):
        run = _simulate_json
    else:
        run = args.func
    if args.command == "derive" and args.controller and not args.debug:
        try:
            return run(args)
        except ToolkitError:
            raise
        except Exception as exc:  # the user's proof data: SymPy could not read or evaluate it
            raise ParameterError(f"--controller: the proof data of {args.controller!r} cannot be evaluated "
                                 f"symbolically ({type(exc).__name__}: {_one_line(exc)})") from None
    return run(args)


def _one_line(exc, limit=200) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def main(argv=None) -> int:
    """Entry point of ``cftc``; returns the exit code (0 holds, 1 a check failed, 2 bad input, 3 internal error)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    argv = [a for a in argv if a != "--debug"]  # accepted before or after the command
    parser = build_parser()
    if not argv:
        parser.print_usage(sys.stderr)
        print("cftc: error: a command is required (cftc --help lists them)", file=sys.stderr, flush=True)
        return EXIT_INPUT
    try:
        args = parser.parse_args(argv)
        args.debug = debug
        if not getattr(args, "command", None):
            parser.print_usage(sys.stderr)
            return EXIT_INPUT
        return _dispatch(args)
    except ToolkitError as exc:
        msg = " ".join(str(exc).splitlines())
        print(msg if msg.startswith("cftc") else f"cftc: error: {msg}", file=sys.stderr, flush=True)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("cftc: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `cftc ... | head`: the reader left; not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except MemoryError:
        if debug:
            raise
        print("cftc: error: out of memory (the run is larger than this machine; shorten it)", file=sys.stderr)
        return EXIT_INPUT
    except Exception as exc:  # noqa: BLE001 - a bug: one line, never a bare traceback
        if debug:
            raise
        print(f"cftc: internal error: {type(exc).__name__}: {_one_line(exc)}; rerun with --debug for the traceback",
              file=sys.stderr, flush=True)
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
