"""The ``cftc`` command line. The only module that prints or writes files.

Exit codes: 0 success; 1 a check failed (a claim, Theorem 1's assumptions, a
collision where none was allowed); 2 bad input (one line on stderr naming the
field and the value, no traceback, no partial output).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import io
import json
import os
import sys
import tempfile
import time
from pathlib import Path as FsPath

from .errors import FileFormatError, ParameterError, ToolkitError

__all__ = ["main"]

EXIT_OK, EXIT_CHECK, EXIT_INPUT = 0, 1, 2
_UMASK = os.umask(0)
os.umask(_UMASK)


class _UsageError(ToolkitError):
    """Bad command-line input (reported like any ToolkitError)."""


class _Parser(argparse.ArgumentParser):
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
        done = []
        try:
            for path, data in self.files.items():
                path.parent.mkdir(parents=True, exist_ok=True)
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
            raise FileFormatError(f"{exc.filename or 'output'}: cannot write ({exc.strerror})") from None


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
        c(x, y, th, V_REF, OMEGA_REF, ops=SYMPY)
        what = "lyapunov"
        c.lyapunov(x, y, th, ops=SYMPY)
        what = "dissipation"
        for t in c.dissipation(x, y, th, V_REF, OMEGA_REF, ops=SYMPY):
            sp.sympify(t.weight), sp.sympify(t.phi(sp.Symbol("z", real=True)))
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
def _limits_from_args(args):
    from .profiles import ProfileLimits

    return ProfileLimits(
        v_max=args.v_max, omega_max=args.omega_max, k_y=args.k_y, m_x=args.m_x, m_theta=args.m_theta,
        a_max=args.a_max, a_lat=args.a_lat, axle=args.axle, v_wheel=args.v_wheel, alpha_max=args.alpha_max,
        jerk_max=args.jerk_max, v_start=args.v_start, v_end=args.v_end, v_min=args.v_min)


def cmd_profile(args) -> int:
    from .paths import load_path
    from .profiles import plan_profile

    for flag in ("output", "csv", "plot"):
        val = getattr(args, flag)
        if val and FsPath(val).is_dir():
            raise FileFormatError(f"--{'o' if flag == 'output' else flag}: {val!r} is a directory, expected a file")
    path = load_path(args.path)
    limits = _limits_from_args(args)
    prof = plan_profile(path, limits, solver=args.solver, grid=args.grid, smooth=args.smooth)
    stage = Staging()
    data = prof.to_dict()
    data["path"] = {"file": str(args.path), **path.to_dict(), "length": path.length, "knots": path.knots.tolist()}
    stage.add(args.output, json.dumps(data, indent=2) + "\n")
    if args.csv:
        lines = ["s,v,t,a_next,active"]
        a_next = list(prof.a) + [0.0]
        for i in range(len(prof.s)):
            lines.append(f"{prof.s[i]:.9g},{prof.v[i]:.9g},{prof.t[i]:.9g},{a_next[i]:.9g},{prof.active[i]}")
        stage.add(args.csv, "\n".join(lines) + "\n")
    if args.plot:
        from .plotting import profile_figure

        stage.add_figure(args.plot, profile_figure(prof, path, title=f"{FsPath(args.path).name}: v_des(s), {limits}"))
    stage.commit()
    counts = {}
    for a in prof.active:
        counts[a] = counts.get(a, 0) + 1
    _out(f"{args.path}: {path.length:.4g} m, {len(path.segments)} segments, grid {len(prof.s)} points, solver {prof.solver}")
    _out(f"traversal time {prof.traversal_time:.6g} s, peak speed {prof.v.max():.4g} m/s, "
         f"active: {', '.join(f'{k} {v}' for k, v in sorted(counts.items()))}")
    _out("wrote " + ", ".join(str(p) for p in stage.files))
    return EXIT_OK


# ---------------------------------------------------------------- parser
def _number(name):
    def conv(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name}: must be a number, got {text!r}") from None
        return x

    return conv


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="cftc", description=(
        "Collision-free tracking control of unicycle robots (Kostic et al., CDC 2009): symbolic proofs of "
        "Theorem 1 from the code, velocity profiles v_des(s), and a coordinated-fleet simulator."),
        epilog="Exit codes: 0 ok, 1 a check failed, 2 bad input. Start with `cftc reproduce`.")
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
    d.set_defaults(func=cmd_derive)

    r = sub.add_parser("report", help="regenerate reports/theorem1.{md,html,json}",
                       description="Write the Theorem 1 report as Markdown (GitHub LaTeX), self-contained HTML "
                                   "(MathML) and JSON. Deterministic: the committed reports are checked by a test.")
    r.add_argument("--out", default="reports", help="output directory (default: reports)")
    r.add_argument("--controller", metavar="FILE.py:NAME", help="report on your own controller")
    r.add_argument("--name", help="subject name for --controller")
    r.set_defaults(func=cmd_report)

    f = sub.add_parser("profile", help="the fastest v_des(s) along a path within v_max, omega_max and (18c)",
                       description="Generate a velocity profile v_des(s) for a path YAML file. Caps: v <= v_max - m_x, "
                                   "|kappa| v <= omega_max, (|kappa| + k_y) v <= omega_max - m_theta (Theorem 1's "
                                   "headroom for the controller gain k_y), optional lateral/wheel limits; "
                                   "|a| <= a_max; jerk with --solver casadi.",
                       epilog="Example: cftc profile path.yaml --v-max 0.1 --omega-max 2 --k-y 11 --a-max 0.5 "
                              "-o profile.json --plot profile.png")
    f.add_argument("path", help="path YAML file (start: [x, y, heading_deg], segments: [line: L | arc: {radius, angle}])")
    f.add_argument("-o", "--output", required=True, help="profile JSON to write")
    f.add_argument("--csv", help="also write the grid as CSV")
    f.add_argument("--plot", help="also write a figure (PNG, SVG or PDF) of v_des(s) with its caps")
    num = _number
    f.add_argument("--v-max", type=num("--v-max"), required=True, help="speed limit [m/s]")
    f.add_argument("--omega-max", type=num("--omega-max"), required=True, help="turn-rate limit [rad/s]")
    f.add_argument("--k-y", type=num("--k-y"), default=0.0, help="controller gain k_y for the (18c) headroom (default 0)")
    f.add_argument("--m-x", type=num("--m-x"), default=0.0, help="headroom left for k_x, (18b) [m/s]")
    f.add_argument("--m-theta", type=num("--m-theta"), default=0.0, help="headroom left for k_theta, (18c) [rad/s]")
    f.add_argument("--a-max", type=num("--a-max"), help="tangential acceleration limit [m/s^2]")
    f.add_argument("--a-lat", type=num("--a-lat"), help="lateral acceleration limit [m/s^2]")
    f.add_argument("--axle", type=num("--axle"), help="axle width W [m] (with --v-wheel)")
    f.add_argument("--v-wheel", type=num("--v-wheel"), help="wheel rim speed limit [m/s] (with --axle)")
    f.add_argument("--alpha-max", type=num("--alpha-max"), help="angular acceleration limit inside segments [rad/s^2]")
    f.add_argument("--jerk-max", type=num("--jerk-max"), help="jerk limit [m/s^3] (CasADi solver)")
    f.add_argument("--v-start", type=num("--v-start"), default=0.0, help="start speed [m/s] (default 0)")
    f.add_argument("--v-end", type=num("--v-end"), default=0.0, help="end speed [m/s] (default 0)")
    f.add_argument("--v-min", type=num("--v-min"), default=0.0, help="smallest acceptable cap [m/s] (default 0)")
    f.add_argument("--solver", choices=("auto", "sweep", "casadi"), default="auto",
                   help="exact sweep (default when no jerk) or the CasADi path-domain NLP")
    f.add_argument("--grid", type=int, default=500, help="number of grid points (a point on every knot is added)")
    f.add_argument("--smooth", type=num("--smooth"), default=0.0, help="weight of the smoothness term (CasADi)")
    f.set_defaults(func=cmd_profile)

    _add_fleet_commands(sub)
    return p


def _add_fleet_commands(sub):
    """Commands of the fleet harness (defined in toolkit.cli_fleet to keep this module readable)."""
    try:
        from . import cli_fleet
    except ImportError:  # pragma: no cover - during bootstrap only
        return
    cli_fleet.add_commands(sub, Staging, _out)


def main(argv=None) -> int:
    """Entry point of ``cftc``; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if not getattr(args, "command", None):
            parser.print_help()
            return EXIT_INPUT
        return args.func(args)
    except ToolkitError as exc:
        msg = str(exc)
        print(msg if msg.startswith("cftc") else f"cftc: error: {msg}", file=sys.stderr, flush=True)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("cftc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
