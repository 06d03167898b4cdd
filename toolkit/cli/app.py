"""The ``cftc`` command line: parser, dispatch, exit codes and ``--debug``.

Exit codes: 0 success; 1 a check failed (a claim, Theorem 1's assumptions, a
collision where none was allowed); 2 bad input (one line on stderr naming the
field and the value, no traceback, no partial output); 3 an internal error (one
line; ``--debug`` shows the traceback). The commands live in one module each;
only :mod:`toolkit.cli` imports this module.
"""

from __future__ import annotations

import argparse
import errno
import os
import sys
from pathlib import Path as FsPath

from toolkit.cli import bench, campaign, compare, derive, fleet, profile, reproduce, ros2, schema
from toolkit.cli.claims import _check_proof_data, _load_controller
from toolkit.cli.common import (
    EXIT_CHECK,
    EXIT_INPUT,
    EXIT_INTERNAL,
    EXIT_OK,
    PROGRESS,
    OutputError,
    _number,
    _one_line,
    _out,
    _UsageError,
    dumps,
)
from toolkit.errors import ParameterError, ToolkitError
from toolkit.startup import interrupt_raised

__all__ = ["build_parser", "main"]


class _HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Shows each option's default (unless it is None or False, or the help states it already)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if (
            "%(default)" not in text
            and "default" not in text
            and action.default not in (None, False)
            and action.default is not argparse.SUPPRESS
            and action.option_strings
        ):
            text += " (default: %(default)s)"
        return text


class _Parser(argparse.ArgumentParser):
    def __init__(self, *a, **kw):
        kw.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*a, **kw)

    def error(self, message):  # one line, exit 2, as for every other bad input
        raise _UsageError(f"{self.prog}: {message}")


def _version() -> str:
    """The installed distribution's version (the package's own ``toolkit.__version__``)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("cftc")
    except PackageNotFoundError:  # run from a source tree that is not installed
        return "unknown (not installed)"


class _Version(argparse._VersionAction):
    """``--version``: the distribution's version, read when asked (importlib.metadata costs 0.1 s to import)."""

    def __call__(self, parser, namespace, values, option_string=None):
        self.version = f"cftc {_version()}"
        super().__call__(parser, namespace, values, option_string)


def _sizes(text: str) -> tuple:
    """``--sizes 100,1000``: robot counts, each a positive integer."""
    try:
        out = tuple(int(t) for t in text.split(","))
    except ValueError:
        out = ()
    if not out or min(out) < 1:
        raise argparse.ArgumentTypeError(f"expected positive integers separated by commas, got {text!r}")
    return out


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="cftc",
        description=(
            "Collision-free tracking control of unicycle robots (Kostic et al., CDC 2009): symbolic proofs of "
            "Theorem 1 from the code, velocity profiles v_des(s), and a coordinated-fleet simulator."
        ),
        epilog="Exit codes: 0 all holds, 1 a check failed, 2 bad input (one line on stderr, nothing written), "
        "3 internal error. File formats: `cftc schema scenario|path|campaign` and docs/formats/. "
        "Start with `cftc reproduce`.",
    )
    p.add_argument("--version", action=_Version)
    p.add_argument("--debug", action="store_true", help="show the Python traceback of an internal error")
    p.add_argument(
        "-q", "--quiet", action="store_true", help="no progress bars (they are shown on a terminal only anyway)"
    )
    p.add_argument(
        "-v", "--verbose", action="count", default=0, help="log each phase of the work and its duration on stderr"
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    d = sub.add_parser(
        "derive",
        help="check every claim of Theorem 1's proof against the code (exit 1 on a failure)",
        description="Run the symbolic claims: (4), (5), (10a,b), (12), (16), (17), (19), (20), (25), "
        "(27), (18) => (14) and the worst-case search. One line per claim.",
    )
    d.add_argument(
        "--controller",
        metavar="FILE.py:NAME",
        help="check your own controller instead: a controller object or zero-argument factory with the "
        "call and proof data of toolkit.controllers.Kostic2009 (or package.module:NAME)",
    )
    d.add_argument("--name", help="subject name used in the claim ids (default 'user')")
    d.add_argument(
        "--baselines",
        action="store_true",
        help="also check the baseline laws' own Lyapunov claims (Kanayama 1990, Jiang-Nijmeijer 1997, "
        "JLN 2001 reconstructed)",
    )
    d.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object (verdicts, failed claims, residuals, counterexamples) instead of lines; "
        "schema: toolkit/schemas/derive.json",
    )
    d.epilog = (
        "Example: cftc derive --controller my_law.py:my_controller --name mine. The controller interface is "
        "described in docs/howto-own-law.md. Exit 0 when every claim holds, 1 when one fails."
    )
    d.set_defaults(func=derive.cmd_derive)

    r = sub.add_parser(
        "report",
        help="regenerate reports/theorem1.{md,html,json}",
        description="Write the Theorem 1 report as Markdown (GitHub LaTeX), self-contained HTML "
        "(MathML) and JSON. Deterministic: the committed reports are checked by a test.",
    )
    r.add_argument("--out", default="reports", help="output directory (default: reports)")
    r.add_argument("--controller", metavar="FILE.py:NAME", help="report on your own controller")
    r.add_argument("--name", help="subject name for --controller")
    r.epilog = "Example: cftc report --out /tmp/reports"
    r.set_defaults(func=derive.cmd_report)

    profile.add_command(sub)

    _add_fleet_commands(sub)
    from toolkit.cli import falsify as _falsify  # cftc falsify, cftc risk (issue 31)

    _falsify.add_commands(sub)
    schema.add_command(sub, _out)
    return p


def _add_fleet_commands(sub):
    """Register the fleet subcommands on the CLI's subparsers."""

    s = sub.add_parser(
        "scenarios",
        help="list the built-in scenarios",
        description="List the built-in scenarios.",
        epilog="Example: cftc scenarios",
    )
    s.set_defaults(func=schema.cmd_scenarios)

    c = sub.add_parser(
        "check",
        help="Theorem 1's hypotheses and the safety analysis of a scenario, before any run "
        "(exit 1 if a hypothesis breaks or the verdict is 'fails')",
        description="Before any run: |v_ref| < v_max, |omega_ref| < omega_max, k_x(t), k_theta(t) > 0 "
        "with (18b)-(18c), v_ref uniformly continuous (no jumps), and per time interval "
        "which case of Theorem 1 applies. Then the safety analysis: a dry run of the "
        "coordination under perfect tracking, the tracking tubes from (19), one line per "
        "predicted hazard; in planned mode the robust certificate of the sampled-data loop at T with the declared "
        "sensing bounds and latency, its tubes and margins; and the verdict certified / no hazard predicted (not a "
        "proof) / fails (JSON: certified / unproven / fails).",
        epilog="Example: cftc check paper-exp2 --json. Scenario format: `cftc schema scenario`; "
        "JSON schema: toolkit/schemas/check.json. Exit codes: 0 when Theorem 1's hypotheses hold and the "
        "safety verdict is certified or 'no hazard predicted (not a proof)' (with --require certified: only "
        "certified); 1 when a hypothesis breaks, when the safety verdict is 'fails', or when robots overlap at "
        "t = 0; 2 bad input.",
    )
    c.add_argument("scenario", help="scenario YAML file or built-in name (see `cftc scenarios`)")
    c.add_argument(
        "--require",
        choices=["certified"],
        default=None,
        help="exit 1 unless the verdict is certified (for CI: 'no hazard predicted (not a proof)' then fails)",
    )
    c.add_argument(
        "--json",
        action="store_true",
        help="print the safety analysis as one JSON object (verdict, hazards, tubes, smallest margin, sample_time)",
    )
    c.set_defaults(func=fleet.cmd_check)

    m = sub.add_parser(
        "simulate",
        help="run a fleet scenario at its sampling rate and write metrics, series, figures",
        description="Check the desired references, run the sampled-data fleet (coordination as in the "
        "scenario unless overridden), check the coordinated references, and write "
        "DIR/metrics.json, DIR/timeseries.csv, DIR/distances.csv and, with --plot, figures.",
        epilog="Example: cftc simulate paper-exp2 -o out/exp2 --plot. Scenario format: `cftc schema "
        "scenario`. Robots that overlap at t = 0 are a failed check (exit 1).",
    )
    m.add_argument("scenario", help="scenario YAML file or built-in name")
    m.add_argument("-o", "--output", required=True, help="output directory")
    g = m.add_mutually_exclusive_group()
    g.add_argument("--no-coordination", action="store_true", help="switch the priority penalties off")
    g.add_argument("--coordination", action="store_true", help="switch the priority penalties on")
    m.add_argument("--plot", action="store_true", help="also write the figures (PNG)")
    m.add_argument(
        "--ignore-hypotheses",
        "--force",
        dest="force",
        action="store_true",
        help="run even if the desired references break Theorem 1's hypotheses, or the planned coordination has an "
        "unplannable conflict (its robots are then held at their hold points: a reported deadlock); --force is the "
        "old spelling",
    )
    m.add_argument("--stop-on-collision", action="store_true", help="end the run at the first collision")
    m.add_argument(
        "--overwrite",
        action="store_true",
        help="write into a non-empty DIR: first remove what simulate writes there (metrics, series, figures), "
        "keep other files; without it a non-empty DIR is refused",
    )
    m.add_argument("--duration", type=_number("--duration"), help="override the scenario's duration [s]")
    m.add_argument(
        "--animate",
        metavar="RUN.gif|RUN.mp4",
        help="also write an animation of the fleet: GIF (Pillow) or MP4 (needs ffmpeg on the PATH); a bar per frame "
        "on a terminal",
    )
    m.add_argument("--json", action="store_true", help="print a JSON summary on stdout (toolkit/schemas/simulate.json)")
    m.add_argument("--backend", choices=("auto", "numpy", "kernel"), help=fleet.BACKEND_HELP)
    m.add_argument(
        "--mcap",
        action="store_true",
        help="also write DIR/run.mcap: the run as ROS 2 messages (docs/ros2.md; needs the extra ros2)",
    )
    m.set_defaults(func=fleet.cmd_simulate)
    ros2.add_parsers(sub)

    r = sub.add_parser(
        "reproduce",
        help="the main job: derivations, profiles, checks, the paper's two experiments, reports",
        description="Run every claim of Theorem 1, build the profiles, check both paper scenarios, run "
        "exp1 (no coordination) and exp2 (coordination) and write reports/theorem1.* and "
        "reports/experiments/ (the equivalents of the paper's Figs. 2-6 and a summary).",
        epilog="Example: cftc reproduce --out reports",
    )
    r.add_argument("--out", default="reports", help="report directory (default: reports)")
    r.set_defaults(func=reproduce.cmd_reproduce)

    k = sub.add_parser(
        "compare",
        help="measure the paper's claimed advantages against baseline laws; write reports/comparison.md",
        description="Four experiments (large lateral errors, low speed under disturbances, a "
        "discontinuous omega_ref, tuning freedom), the same loop and limits for every "
        "controller, verdicts on the paper's claims, local modes, and the baselines' "
        "symbolic Lyapunov checks.",
        epilog="Example: cftc compare --out reports",
    )
    k.add_argument("--out", default="reports", help="report directory (default: reports)")
    k.set_defaults(func=compare.cmd_compare)

    campaign.add_command(sub)

    b = sub.add_parser(
        "bench",
        help="benchmarks with ratios measured side by side in one run",
        description="all (default): every benchmark below but campaign. profiles: the exact sweep vs the "
        "CasADi NLP vs toppra (toppra comes with `pip install cftc[test]`). loop: one robot's closed loop vs "
        "python-control. fleet: robot-steps/s of coordinated random fleets and peak memory (pyrvo's ORCA "
        "beside it with `pip install cftc[bench]`). coordination: feedback vs planned coordination on random "
        "fleets and the six-robot crossroad (--figure draws it). faults: sensing noise and latency, and a robot "
        "stopping in each lane: collisions, min distance, completion, tracking error. campaign: 10^5 runs of a "
        "noisy paper-exp2 campaign through `cftc campaign --workers 2` (and the same runs.csv bytes on 0, 1 and 2 "
        "workers), then runs/s of campaigns serially, in process and on a local Dask cluster (10-20 min). falsify: "
        "cftc falsify beside uniform sampling and psy-taliro (UniformRandom, DualAnnealing; `pip install cftc[bench]`) "
        "on crossroad6 problems, and cftc risk beside crude Monte Carlo (not in all; 15-30 min). "
        "check: "
        "`cftc check`, the compiled loop alone and `cftc simulate` end to end on the same tiled fleets (n = 10 to "
        "10^4; not in all): seconds, ratios to the loop and peak memory.",
        epilog="Example: cftc bench profiles --quick",
    )
    b.add_argument(
        "which",
        nargs="?",
        choices=("all", "profiles", "loop", "fleet", "coordination", "faults", "campaign", "falsify", "check"),
        default="all",
    )
    b.add_argument("--quick", action="store_true", help="smaller sizes (a smoke run)")
    b.add_argument(
        "--sizes",
        type=_sizes,
        help="with 'check': the fleet sizes, comma-separated (e.g. 100,1000; default 10,100,1000,10000)",
    )
    b.add_argument(
        "--figure",
        help="with 'coordination': also write the six-robot crossroad in both modes "
        "(tubes, conflict zones) to this PNG",
    )
    b.set_defaults(func=bench.cmd_bench)


def _guard(args):
    """Checks before a command does any work; an exit code to stop with, or None to go on."""
    from toolkit.cli import guard as g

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
        g.check_outputs(
            [("-o", args.output), ("--csv", args.csv), ("--plot", args.plot), ("--reference", args.reference)],
            inputs=[("PATH", args.path)],
        )
    elif cmd in ("report", "reproduce", "compare"):
        g.check_outputs([], directories=[("--out", args.out)])
    elif cmd in ("check", "simulate"):
        if cmd == "simulate":
            g.check_outputs([], directories=[("-o", args.output)])
        from toolkit.cli.progress import phase
        from toolkit.scenarios.schema import load_scenario

        with phase("reading the scenario"):
            sc = args.loaded_scenario = load_scenario(args.scenario)  # the command reads it from here
        over = getattr(args, "duration", None)
        if over is not None and over > 0 and over < sc.sample_time:  # <= 0 is refused by the command itself
            raise ParameterError(
                f"--duration: must be at least one sample_time ({sc.sample_time:g} s) of {sc.name}, got {over:g}"
            )
        duration = over or sc.duration
        est = g.estimate_run(len(sc.robots), duration, sc.sample_time, what=f"{sc.name}: the {cmd}")
        g.check_budget(est, "--duration" if getattr(args, "duration", None) else "duration/sample_time")
        setup = sc.setup(coordination=False)  # the initial poses only: no plan needed
        x0, y0, _ = setup.initial_pose
        hits = g.initial_overlaps(sc.names, x0, y0, sc.diameter)
        if hits:
            msg = g.overlap_message(sc.name, hits, sc.diameter)
            if getattr(args, "json", False):
                _out(
                    dumps(
                        {
                            "command": cmd,
                            "schema_version": g.SCHEMA_VERSION,
                            "exit_code": EXIT_CHECK,
                            "safety": "fails",
                            "theorem1": "fails",
                            "label": "initial poses",
                            "violations": [msg],
                            "robots": [],
                            "overlaps": [{"robots": [a, b], "distance": d} for a, b, d in hits],
                        },
                        indent=2,
                        sort_keys=True,
                    )
                )
            else:
                _out(msg)
            return EXIT_CHECK
    return None


def _dispatch(args) -> int:
    stop = _guard(args)
    if stop is not None:
        return stop
    if args.command == "derive" and getattr(args, "json", False):
        run = derive._derive_json
    elif args.command == "simulate" and getattr(args, "json", False):
        run = fleet._simulate_json
    else:
        run = args.func
    if args.command == "derive" and args.controller and not args.debug:
        try:
            return run(args)
        except ToolkitError:
            raise
        except Exception as exc:  # the user's proof data: SymPy could not read or evaluate it
            if interrupt_raised():
                raise KeyboardInterrupt from None
            raise ParameterError(
                f"--controller: the proof data of {args.controller!r} cannot be evaluated "
                f"symbolically ({type(exc).__name__}: {_one_line(exc)})"
            ) from None
    return run(args)


def main(argv=None) -> int:
    """Entry point of ``cftc``; returns the exit code (0 holds, 1 a check failed, 2 bad input, 3 internal error)."""
    from toolkit.startup import sigint_outside_imports

    with sigint_outside_imports():  # a Ctrl-C in a lazy import is not lost (toolkit.startup)
        return _main(argv)


def _main(argv) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    quiet = any(a in ("-q", "--quiet") for a in argv)
    verbose = sum(2 if a == "-vv" else 1 for a in argv if a in ("-v", "-vv", "--verbose"))
    # accepted before or after the command
    argv = [a for a in argv if a not in ("--debug", "-q", "--quiet", "-v", "-vv", "--verbose")]
    from toolkit.cli import progress

    progress.configure(quiet=quiet, verbose=verbose)
    PROGRESS.update(phase=None, written=0)
    try:
        parser = build_parser()
        if not argv:
            parser.print_usage(sys.stderr)
            print("cftc: error: a command is required (cftc --help lists them)", file=sys.stderr, flush=True)
            return EXIT_INPUT
        args = parser.parse_args(argv)
        args.debug = debug
        if not getattr(args, "command", None):
            parser.print_usage(sys.stderr)
            return EXIT_INPUT
        code = _dispatch(args)
        sys.stdout.flush()  # a full stdout (`> /dev/full`) fails here at the latest, inside the handlers below
        return code
    except ToolkitError as exc:
        if interrupt_raised():  # e.g. a solver stopped by the Ctrl-C reports "infeasible": it was interrupted
            return _interrupted()
        if isinstance(exc, OutputError):
            _silence_stdout()
        msg = _one_line(exc, limit=_MESSAGE_CHARS)
        print(msg if msg.startswith("cftc") else f"cftc: error: {msg}", file=sys.stderr, flush=True)
        return EXIT_INPUT
    except KeyboardInterrupt:
        return _interrupted()
    except BrokenPipeError:  # `cftc ... | head`: the reader left; not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except OSError as exc:
        if exc.errno not in (errno.ENOSPC, errno.EIO, errno.EBADF, errno.EDQUOT) or not _stdout_broken():
            if debug:
                raise
            return _internal(exc)
        _silence_stdout()
        print(f"cftc: error: standard output: cannot write ({exc.strerror or exc})", file=sys.stderr, flush=True)
        return EXIT_INPUT
    except MemoryError:
        if debug:
            raise
        print("cftc: error: out of memory (the run is larger than this machine; shorten it)", file=sys.stderr)
        return EXIT_INPUT
    except Exception as exc:  # noqa: BLE001 - a bug: one line, never a bare traceback
        if interrupt_raised():  # a Ctrl-C that a C extension reported as another error: still a Ctrl-C
            return _interrupted()
        if debug:
            raise
        return _internal(exc)


#: Longest error line [characters]: every echoed value is already cut (toolkit.errors.fmt); this is the last net.
_MESSAGE_CHARS = 1000


def _interrupted() -> int:
    """The one line of an interrupted command, with where it was and what it had written; exit 130."""
    where = PROGRESS.get("phase")
    wrote = PROGRESS.get("written", 0)
    print(
        "cftc: interrupted"
        + (f" during {where}" if where else "")
        + (f" after writing {wrote} files" if wrote else ": nothing was written"),
        file=sys.stderr,
    )
    return 130


def _internal(exc) -> int:
    print(
        f"cftc: internal error: {type(exc).__name__}: {_one_line(exc)}; rerun with --debug for the traceback",
        file=sys.stderr,
        flush=True,
    )
    return EXIT_INTERNAL


def _stdout_broken() -> bool:
    """Whether standard output is what failed (a full disk behind ``>``, a closed descriptor)."""
    try:
        sys.stdout.flush()  # what failed to reach it is still buffered: the flush fails again
    except (OSError, ValueError):
        return True
    return False


def _silence_stdout():
    """Point the broken stdout at /dev/null, so the interpreter's last flush does not fail again (exit 120)."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass
