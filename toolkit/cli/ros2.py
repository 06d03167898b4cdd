"""``cftc export`` and ``cftc conform``, and ``simulate --mcap``: runs to ROS 2 (MCAP) and recordings back.

``export RUN_DIR --mcap FILE`` converts a run directory (``timeseries.csv``, ``metrics.json``) into the topics of
:mod:`toolkit.report.ros2`; ``simulate --mcap`` writes the same file as ``RUN_DIR/run.mcap``. ``conform RECORDING
SCENARIO`` reads the robots' poses from a recording and checks them against what ``cftc check`` certified
(:mod:`toolkit.verify.conform`). Each needs the optional extra ``ros2``; without it, one line and exit 2.
"""

from __future__ import annotations

import json
from pathlib import Path as FsPath

from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _out
from toolkit.cli.staging import Staging, _commit_uninterrupted
from toolkit.errors import FileFormatError, ParameterError

__all__ = ["add_parsers", "cmd_conform", "cmd_export", "run_mcap_bytes"]


def add_parsers(sub) -> None:
    """The ``export`` and ``conform`` subcommands.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The parser's subcommands.
    """
    e = sub.add_parser(
        "export",
        help="convert a run directory (cftc simulate -o DIR) into an MCAP file of ROS 2 messages",
        description="Read DIR/timeseries.csv and DIR/metrics.json and write per robot /<robot>/pose and "
        "/<robot>/reference (geometry_msgs/msg/PoseStamped), /<robot>/cmd_vel (geometry_msgs/msg/Twist), "
        "/<robot>/path (nav_msgs/msg/Path, once), and /tubes, /collisions (visualization_msgs/msg/MarkerArray). "
        "Needs the extra ros2: pip install 'cftc[ros2]'.",
        epilog="Example: cftc export out/exp2 --mcap exp2.mcap --scenario paper-exp2. Open it in Foxglove with "
        "docs/foxglove/cftc-layout.json (docs/ros2.md).",
    )
    e.add_argument("run_dir", metavar="RUN_DIR", help="a directory written by cftc simulate")
    e.add_argument("--mcap", metavar="FILE", required=True, help="the MCAP file to write")
    e.add_argument(
        "--scenario",
        help="the scenario of the run (file or built-in name): its tracking tubes from (19) become /tubes "
        "(without it, /tubes is not written)",
    )
    e.set_defaults(func=cmd_export)

    c = sub.add_parser(
        "conform",
        help="check a recorded run (MCAP) against what cftc check certified: tubes, distances, Theorem 1",
        description="Read each robot's poses from a recording (geometry_msgs/msg/PoseStamped or "
        "nav_msgs/msg/Odometry; topic /<robot>/pose by default), align them in time with the scenario's "
        "references (its dry run under its coordination), and check each robot inside its tracking tube from "
        "(19), the smallest centre distance >= D, and Theorem 1's hypotheses on the references. Needs the extra "
        "ros2.",
        epilog="Example: cftc conform run.mcap paper-exp2 --topic 1=/epuck1/odom. Exit 0 when the recording "
        "conforms, 1 with the robot, the time and the amount of the first violation of each kind, 2 bad input.",
    )
    c.add_argument("recording", metavar="RECORDING.mcap", help="the recording")
    c.add_argument("scenario", help="scenario YAML file or built-in name")
    c.add_argument(
        "--topic",
        action="append",
        default=[],
        metavar="ROBOT=TOPIC",
        help="the topic of a robot's poses (repeatable; default /<robot>/pose, robot_1 for a robot named 1)",
    )
    c.add_argument("--json", action="store_true", help="print one JSON object (toolkit/schemas/conform.json)")
    c.set_defaults(func=cmd_conform)


def run_mcap_bytes(timeseries: str, metrics: dict, tubes: dict | None, source: str = "timeseries.csv") -> bytes:
    """The MCAP file of a run from its ``timeseries.csv`` text and ``metrics.json`` document.

    Parameters
    ----------
    timeseries : str
        The text of ``timeseries.csv``.
    metrics : dict
        The ``metrics.json`` document (its collisions and the diameter in ``limits``).
    tubes : dict or None
        ``{robot: rho}`` [m], or None.
    source : str
        The file's name, for messages.

    Returns
    -------
    bytes
    """
    from toolkit.report.ros2 import run_mcap, run_table_from_csv

    table = run_table_from_csv(timeseries, source)
    diameter = (metrics.get("limits") or {}).get("diameter")
    return run_mcap(table, tubes=tubes, collisions=metrics.get("collisions") or (), diameter=diameter)


def _tubes(saf) -> dict:
    return {nm: float(r) for nm, r in zip(saf.names, saf.rho)}


def cmd_export(args) -> int:
    from toolkit.report.ros2 import require_ros2

    require_ros2("cftc export")
    run = FsPath(args.run_dir)
    ts, mf = run / "timeseries.csv", run / "metrics.json"
    for f in (ts, mf):
        if not f.is_file():
            raise FileFormatError(f"RUN_DIR: {str(f)!r} does not exist (a directory written by cftc simulate -o)")
    if not str(args.mcap).endswith(".mcap"):
        raise ParameterError(f"--mcap: must name a .mcap file, got {args.mcap!r}")
    try:
        metrics = json.loads(mf.read_text())
    except json.JSONDecodeError as exc:
        raise FileFormatError(f"{mf}: not JSON ({exc.msg} at line {exc.lineno})") from None
    tubes = None
    if args.scenario:
        from toolkit.scenarios.schema import load_scenario
        from toolkit.verify.check import safety_analysis

        tubes = _tubes(safety_analysis(load_scenario(args.scenario)))
    data = run_mcap_bytes(ts.read_text(), metrics, tubes, str(ts))
    stage = Staging()
    stage.add(FsPath(args.mcap), data)
    _commit_uninterrupted(stage)
    note = "" if tubes is not None else " (no /tubes: give --scenario for them)"
    _out(f"wrote {args.mcap}: {len(metrics.get('robots') or [])} robots, {len(data)} bytes{note}")
    return EXIT_OK


def cmd_conform(args) -> int:
    from toolkit.report.recording import read_poses
    from toolkit.report.ros2 import require_ros2, robot_topic
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.conform import conform

    require_ros2("cftc conform")
    rec = FsPath(args.recording)
    if not rec.is_file():
        raise FileFormatError(f"RECORDING: {str(rec)!r} does not exist")
    sc = load_scenario(args.scenario)
    topics = {nm: f"{robot_topic(nm)}/pose" for nm in sc.names}
    for item in args.topic:
        robot, sep, topic = item.partition("=")
        if not sep or not topic.strip():
            raise ParameterError(f"--topic: expected ROBOT=TOPIC, got {item!r}")
        if robot not in topics:
            raise ParameterError(f"--topic: no robot {robot!r} in {sc.name} (robots: {', '.join(sc.names)})")
        topics[robot] = topic.strip()
    poses = read_poses(rec.read_bytes(), topics, str(rec))
    report = conform(sc.setup(), sc.method, poses)
    if args.json:
        _out(json.dumps(report.to_dict(), indent=2, sort_keys=True))
    else:
        for line in report.lines():
            _out(line)
    return EXIT_OK if report.ok else EXIT_CHECK
