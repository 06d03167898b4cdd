"""A run as ROS 2 messages in an MCAP file: what a Foxglove or rosbag2 user opens.

The message definitions are written out here, field for field as in the ROS 2 interfaces (``common_interfaces``
and ``rcl_interfaces`` of ROS 2 Humble): ``std_msgs/Header`` with a ``builtin_interfaces/Time`` stamp,
``geometry_msgs`` Pose, Point, Quaternion, Twist, Vector3, ``nav_msgs`` Path and Odometry, ``visualization_msgs``
Marker and MarkerArray. An MCAP file carries them as ``ros2msg`` schemas, so a reader needs no ROS installation.

Per robot and sample (one message each, log time the sample time in ns, ``frame_id`` "map", the heading as the
quaternion ``(0, 0, sin(theta/2), cos(theta/2))``):

- ``/<robot>/pose`` (``geometry_msgs/msg/PoseStamped``): the true pose;
- ``/<robot>/reference`` (``geometry_msgs/msg/PoseStamped``): the reference pose;
- ``/<robot>/cmd_vel`` (``geometry_msgs/msg/Twist``): the commanded ``(v, omega)``, held over the sample;

once per robot, ``/<robot>/path`` (``nav_msgs/msg/Path``): the reference path as driven (the reference poses,
repeats dropped); per sample ``/tubes`` (``visualization_msgs/msg/MarkerArray``): a disc of radius rho_i from (19)
around each reference pose, where the tubes are known; ``/collisions``: a marker at each collision (an empty
array at the first sample when there is none). A topic name part may not start with a digit, so robot "1" is
``/robot_1/...`` (:func:`robot_topic`).

The module needs the optional extra ``ros2`` (``mcap``, ``mcap-ros2-support``), imported only when a file is
written or read. It returns bytes; the CLI writes them.
"""

from __future__ import annotations

import importlib.util
import io
import re
from dataclasses import dataclass

import numpy as np

from toolkit.errors import FileFormatError, ParameterError

__all__ = [
    "MSGDEFS",
    "RunTable",
    "msgdef",
    "robot_topic",
    "heading_quaternion",
    "ros2_available",
    "require_ros2",
    "run_table_from_csv",
    "run_mcap",
]

SEPARATOR = "=" * 80
FRAME = "map"

# The ROS 2 interfaces (Humble), as in their .msg files: constants, then fields; a type of the same package is
# written without its package, as the .msg files do.
MSGDEFS = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec\n",
    "builtin_interfaces/Duration": "int32 sec\nuint32 nanosec\n",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id\n",
    "std_msgs/ColorRGBA": "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z\n",
    "geometry_msgs/Quaternion": "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z\n",
    "geometry_msgs/Pose": "Point position\nQuaternion orientation\n",
    "geometry_msgs/PoseStamped": "std_msgs/Header header\nPose pose\n",
    "geometry_msgs/Twist": "Vector3 linear\nVector3 angular\n",
    "geometry_msgs/PoseWithCovariance": "Pose pose\nfloat64[36] covariance\n",
    "geometry_msgs/TwistWithCovariance": "Twist twist\nfloat64[36] covariance\n",
    "nav_msgs/Path": "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
    "nav_msgs/Odometry": (
        "std_msgs/Header header\nstring child_frame_id\n"
        "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n"
    ),
    "sensor_msgs/CompressedImage": "std_msgs/Header header\nstring format\nuint8[] data\n",
    "visualization_msgs/UVCoordinate": "float32 u\nfloat32 v\n",
    "visualization_msgs/MeshFile": "string filename\nuint8[] data\n",
    "visualization_msgs/Marker": (
        "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\n"
        "int32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\n"
        "int32 TRIANGLE_LIST=11\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n"
        "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\n"
        "geometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\n"
        "bool frame_locked\ngeometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\nstring texture_resource\n"
        "sensor_msgs/CompressedImage texture\nUVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\n"
        "MeshFile mesh_file\nbool mesh_use_embedded_materials\n"
    ),
    "visualization_msgs/MarkerArray": "Marker[] markers\n",
}
_PRIMITIVES = {
    "bool",
    "byte",
    "char",
    "float32",
    "float64",
    "int8",
    "uint8",
    "int16",
    "uint16",
    "int32",
    "uint32",
    "int64",
    "uint64",
    "string",
    "wstring",
}
_MARKER = {"SPHERE": 2, "CYLINDER": 3, "TEXT_VIEW_FACING": 9, "ADD": 0}


def _field_types(name: str) -> list:
    """The message types the fields of ``name`` use, fully qualified, in field order."""
    pkg = name.split("/")[0]
    out = []
    for line in MSGDEFS[name].splitlines():
        toks = line.split()
        if len(toks) < 2 or "=" in toks[1]:  # a blank line or a constant
            continue
        base = re.sub(r"\[.*\]$", "", toks[0])
        if base in _PRIMITIVES:
            continue
        out.append(base if "/" in base else f"{pkg}/{base}")
    return out


def msgdef(datatype: str) -> str:
    """The ``ros2msg`` schema text of a message type: its definition, then every type it uses, depth first.

    Parameters
    ----------
    datatype : str
        ``pkg/msg/Type`` or ``pkg/Type``, e.g. ``geometry_msgs/msg/PoseStamped``.

    Returns
    -------
    str
        The text an MCAP ``ros2msg`` schema holds (each dependency after a line of 80 ``=`` and ``MSG: pkg/Type``),
        as rosbag2 writes it.
    """
    root = datatype.replace("/msg/", "/")
    if root not in MSGDEFS:
        raise ParameterError(f"datatype: no definition of {datatype!r}")
    seen, order = {root}, []

    def visit(name):
        for dep in _field_types(name):
            if dep not in seen:
                seen.add(dep)
                order.append(dep)
                visit(dep)

    visit(root)
    parts = [MSGDEFS[root]] + [f"{SEPARATOR}\nMSG: {d}\n{MSGDEFS[d]}" for d in order]
    return "".join(parts)


def robot_topic(name: str) -> str:
    """The topic namespace of a robot: ``/<name>``, made a legal ROS 2 name (``/robot_1`` for robot "1").

    Parameters
    ----------
    name : str
        The robot's name in the scenario.

    Returns
    -------
    str
        ``/`` and the name with every character other than a letter, digit or ``_`` replaced by ``_``, prefixed by
        ``robot_`` when it would start with a digit (a topic name part may not).
    """
    token = re.sub(r"[^A-Za-z0-9_]", "_", str(name)) or "robot"
    if token[0].isdigit():
        token = f"robot_{token}"
    return f"/{token}"


def heading_quaternion(theta):
    """The quaternion of a heading about the z axis.

    Parameters
    ----------
    theta : float or array_like
        Heading [rad].

    Returns
    -------
    tuple of 4 floats or arrays
        ``(x, y, z, w) = (0, 0, sin(theta/2), cos(theta/2))``.
    """
    theta = np.asarray(theta, dtype=float)
    z = np.zeros_like(theta)
    return z, z, np.sin(theta / 2), np.cos(theta / 2)


def ros2_available() -> bool:
    """True when the extra ``ros2`` (``mcap``, ``mcap-ros2-support``) is installed.

    Returns
    -------
    bool
    """
    return all(importlib.util.find_spec(m) is not None for m in ("mcap", "mcap_ros2"))


def require_ros2(option: str) -> None:
    """Refuse an MCAP option when the extra is missing.

    Parameters
    ----------
    option : str
        The option or command that needs it, named in the message.

    Raises
    ------
    ParameterError
        One line: what to install.
    """
    if not ros2_available():
        raise ParameterError(
            f"{option}: needs the optional extra ros2: pip install 'cftc[ros2]' (mcap, mcap-ros2-support)"
        )


@dataclass(frozen=True)
class RunTable:
    """The samples of a run that the ROS 2 topics carry (the columns of ``timeseries.csv``).

    Attributes
    ----------
    t : ndarray, shape (K,)
        Sample times [s].
    names : tuple of str
        The robots, in the order of the columns.
    x, y, theta : ndarray, shape (K, n)
        True poses [m, m, rad].
    x_ref, y_ref, theta_ref : ndarray, shape (K, n)
        Reference poses [m, m, rad].
    v_cmd, omega_cmd : ndarray, shape (K, n)
        Commanded rates [m/s, rad/s], held over each sample.
    """

    t: np.ndarray
    names: tuple
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    x_ref: np.ndarray
    y_ref: np.ndarray
    theta_ref: np.ndarray
    v_cmd: np.ndarray
    omega_cmd: np.ndarray


_COLUMNS = ("x", "y", "theta", "x_ref", "y_ref", "theta_ref", "v_cmd", "omega_cmd")


def run_table_from_csv(text: str, source: str = "timeseries.csv") -> RunTable:
    """Read the samples of a run from its ``timeseries.csv`` (one row per sample and robot).

    Parameters
    ----------
    text : str
        The file's text: a header ``t,robot,...`` with at least the columns of :class:`RunTable`.
    source : str
        Its name, for messages.

    Returns
    -------
    RunTable
    """
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        raise FileFormatError(f"{source}: empty")
    head = lines[0].split(",")
    missing = [c for c in ("t", "robot", *_COLUMNS) if c not in head]
    if missing:
        raise FileFormatError(f"{source}: no column {missing[0]!r} (header {lines[0][:80]!r})")
    rows = [ln.split(",") for ln in lines[1:]]
    robots = list(dict.fromkeys(r[head.index("robot")] for r in rows))
    n = len(robots)
    if not rows or len(rows) % n:
        raise FileFormatError(f"{source}: {len(rows)} rows for {n} robots, not one row per robot and sample")
    try:
        data = np.array([[float(r[head.index(c)]) for c in ("t", *_COLUMNS)] for r in rows])
    except (ValueError, IndexError) as exc:
        raise FileFormatError(f"{source}: a row is not numeric ({exc})") from None
    K = len(rows) // n
    data = data.reshape(K, n, -1)
    if any(rows[k * n + r][head.index("robot")] != robots[r] for k in range(K) for r in range(n)):
        raise FileFormatError(f"{source}: the robots are not in the same order at every sample")
    cols = {c: data[:, :, i + 1] for i, c in enumerate(_COLUMNS)}
    return RunTable(t=data[:, 0, 0], names=tuple(robots), **cols)


def _stamp(ns: int) -> dict:
    return {"sec": int(ns // 1_000_000_000), "nanosec": int(ns % 1_000_000_000)}


def _pose(x, y, th) -> dict:
    qx, qy, qz, qw = (float(q) for q in heading_quaternion(th))
    return {"position": {"x": float(x), "y": float(y), "z": 0.0}, "orientation": {"x": qx, "y": qy, "z": qz, "w": qw}}


def _pose_stamped(ns, x, y, th) -> dict:
    return {"header": {"stamp": _stamp(ns), "frame_id": FRAME}, "pose": _pose(x, y, th)}


def _marker(ns, kind, ident, x, y, scale, rgba, text="", namespace="cftc") -> dict:
    return {
        "header": {"stamp": _stamp(ns), "frame_id": FRAME},
        "ns": namespace,
        "id": int(ident),
        "type": _MARKER[kind],
        "action": _MARKER["ADD"],
        "pose": _pose(x, y, 0.0),
        "scale": {"x": float(scale[0]), "y": float(scale[1]), "z": float(scale[2])},
        "color": dict(zip("rgba", (float(c) for c in rgba))),
        "lifetime": {"sec": 0, "nanosec": 0},
        "frame_locked": False,
        "points": [],
        "colors": [],
        "texture_resource": "",
        "texture": {"header": {"stamp": _stamp(ns), "frame_id": FRAME}, "format": "", "data": b""},
        "uv_coordinates": [],
        "text": text,
        "mesh_resource": "",
        "mesh_file": {"filename": "", "data": b""},
        "mesh_use_embedded_materials": False,
    }


def run_mcap(table: RunTable, tubes: dict | None = None, collisions=(), diameter: float | None = None) -> bytes:
    """A run as an MCAP file of ROS 2 messages (the topics in the module's docstring).

    Parameters
    ----------
    table : RunTable
        The samples (:func:`run_table_from_csv`).
    tubes : dict, optional
        ``{robot: rho}``, the radius [m] of each robot's tracking tube from (19) (the pre-run safety analysis);
        None: ``/tubes`` is not written.
    collisions : iterable of dict
        ``{"robots": [a, b], "time": t}`` as in ``metrics.json``: one marker each, at the sample nearest ``t``.
    diameter : float, optional
        The robots' diameter D [m], the size of a collision marker (default 0.07).

    Returns
    -------
    bytes
        The MCAP file (zstd-compressed chunks, profile ``ros2``).
    """
    require_ros2("--mcap")
    from mcap_ros2.writer import Writer

    names, t = table.names, table.t
    topics = [robot_topic(nm) for nm in names]
    if len(set(topics)) != len(topics):
        dup = next(nm for nm, tp in zip(names, topics) if topics.count(tp) > 1)
        raise ParameterError(f"robots: {dup!r} and another robot share the ROS 2 topic {robot_topic(dup)!r}")
    log = np.rint(np.asarray(t) * 1e9).astype(np.int64)
    buf = io.BytesIO()
    w = Writer(buf)
    sch = {d: w.register_msgdef(d, msgdef(d)) for d in ("geometry_msgs/msg/PoseStamped", "geometry_msgs/msg/Twist")}
    sch["path"] = w.register_msgdef("nav_msgs/msg/Path", msgdef("nav_msgs/msg/Path"))
    sch["markers"] = w.register_msgdef(
        "visualization_msgs/msg/MarkerArray", msgdef("visualization_msgs/msg/MarkerArray")
    )
    ps, tw = sch["geometry_msgs/msg/PoseStamped"], sch["geometry_msgs/msg/Twist"]
    for r, top in enumerate(topics):  # the reference path once, at the first sample
        keep = np.ones(len(t), bool)
        keep[1:] = (np.diff(table.x_ref[:, r]) != 0) | (np.diff(table.y_ref[:, r]) != 0)
        poses = [
            _pose_stamped(log[k], table.x_ref[k, r], table.y_ref[k, r], table.theta_ref[k, r])
            for k in np.where(keep)[0]
        ]
        msg = {"header": {"stamp": _stamp(log[0]), "frame_id": FRAME}, "poses": poses}
        w.write_message(f"{top}/path", sch["path"], msg, log_time=int(log[0]), publish_time=int(log[0]))
    rho = None if tubes is None else np.array([float(tubes[nm]) for nm in names])
    for k, ns in enumerate(log):
        ns = int(ns)
        for r, top in enumerate(topics):
            w.write_message(
                f"{top}/pose", ps, _pose_stamped(ns, table.x[k, r], table.y[k, r], table.theta[k, r]), ns, ns
            )
            ref = _pose_stamped(ns, table.x_ref[k, r], table.y_ref[k, r], table.theta_ref[k, r])
            w.write_message(f"{top}/reference", ps, ref, ns, ns)
            cmd = {"linear": {"x": float(table.v_cmd[k, r]), "y": 0.0, "z": 0.0}}
            cmd["angular"] = {"x": 0.0, "y": 0.0, "z": float(table.omega_cmd[k, r])}
            w.write_message(f"{top}/cmd_vel", tw, cmd, ns, ns)
        if rho is not None:
            marks = [
                _marker(
                    ns,
                    "CYLINDER",
                    r,
                    table.x_ref[k, r],
                    table.y_ref[k, r],
                    (2 * rho[r], 2 * rho[r], 0.002),
                    (0.2, 0.5, 1.0, 0.25),
                    namespace="tube",
                )
                for r in range(len(names))
            ]
            w.write_message("/tubes", sch["markers"], {"markers": marks}, ns, ns)
    D = 0.07 if diameter is None else float(diameter)
    collisions = list(collisions)
    if not collisions:
        w.write_message("/collisions", sch["markers"], {"markers": []}, int(log[0]), int(log[0]))
    for i, c in enumerate(collisions):
        a, b = (names.index(str(nm)) for nm in c["robots"])
        k = int(np.argmin(np.abs(t - float(c["time"]))))
        mx, my = (table.x[k, a] + table.x[k, b]) / 2, (table.y[k, a] + table.y[k, b]) / 2
        label = f"{c['robots'][0]}-{c['robots'][1]} collide at {float(c['time']):.2f} s"
        marks = [
            _marker(log[k], "SPHERE", 2 * i, mx, my, (D, D, D), (1.0, 0.1, 0.1, 0.8), namespace="collision"),
            _marker(log[k], "TEXT_VIEW_FACING", 2 * i + 1, mx, my, (0, 0, 0.03), (1, 1, 1, 1), label, "collision"),
        ]
        w.write_message("/collisions", sch["markers"], {"markers": marks}, int(log[k]), int(log[k]))
    w.finish()
    return buf.getvalue()
