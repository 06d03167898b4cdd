"""The robots' poses read back from a recording (MCAP with ROS 2 messages), for ``cftc conform``.

A robot's topic carries ``geometry_msgs/msg/PoseStamped`` or ``nav_msgs/msg/Odometry``; each message gives a time
(its header stamp) and a planar pose: ``x, y`` of the position and the heading
``theta = atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))`` of the orientation (the yaw of any unit quaternion). Needs the
optional extra ``ros2``; the bytes come from the CLI, which reads the file.
"""

from __future__ import annotations

import io
import struct
from dataclasses import dataclass

import numpy as np

from toolkit.errors import FileFormatError

__all__ = ["RecordedPoses", "read_poses", "yaw"]

POSE_TYPES = ("geometry_msgs/msg/PoseStamped", "nav_msgs/msg/Odometry")


@dataclass(frozen=True)
class RecordedPoses:
    """One robot's recorded poses, in the order of their stamps.

    Attributes
    ----------
    topic : str
        Where they were read.
    t : ndarray, shape (m,)
        Header stamps [s] (as recorded; the caller aligns them).
    x, y, theta : ndarray, shape (m,)
        Position [m] and heading [rad].
    """

    topic: str
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray


def yaw(qx, qy, qz, qw):
    """The heading of a unit quaternion: its rotation about z [rad].

    Parameters
    ----------
    qx, qy, qz, qw : float or ndarray
        The quaternion.

    Returns
    -------
    float or ndarray
        ``atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))``, in (-pi, pi].
    """
    return np.arctan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))


def read_poses(data: bytes, topics: dict, source: str = "recording") -> dict:
    """Read each robot's poses from an MCAP recording.

    Parameters
    ----------
    data : bytes
        The MCAP file.
    topics : dict
        ``{robot: topic}``.
    source : str
        The file's name, for messages.

    Returns
    -------
    dict
        ``{robot: RecordedPoses}``.

    Raises
    ------
    FileFormatError
        Not an MCAP file, a robot's topic absent (the message lists the pose topics there are), a topic of
        another type, or a topic with no message.
    """
    from mcap.exceptions import McapError
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    by_topic = {tp: rb for rb, tp in topics.items()}
    rows = {tp: [] for tp in by_topic}
    try:
        reader = make_reader(io.BytesIO(data), decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        channels = (
            {}
            if summary is None
            else {ch.topic: summary.schemas[ch.schema_id].name for ch in summary.channels.values()}
        )
        for robot, tp in topics.items():
            if tp not in channels:
                there = sorted(t for t, s in channels.items() if s in POSE_TYPES) or sorted(channels)
                raise FileFormatError(
                    f"{source}: no topic {tp!r} for robot {robot} (topics: {', '.join(there[:8]) or 'none'}; "
                    "name it with --topic ROBOT=TOPIC)"
                )
            if channels[tp] not in POSE_TYPES:
                raise FileFormatError(
                    f"{source}: topic {tp!r} is {channels[tp]}, not "
                    "geometry_msgs/msg/PoseStamped or nav_msgs/msg/Odometry"
                )
        for _schema, channel, _message, msg in reader.iter_decoded_messages(topics=list(by_topic)):
            pose = msg.pose.pose if hasattr(msg, "child_frame_id") else msg.pose  # Odometry: a PoseWithCovariance
            st = msg.header.stamp
            q = pose.orientation
            rows[channel.topic].append(
                (st.sec + st.nanosec * 1e-9, pose.position.x, pose.position.y, q.x, q.y, q.z, q.w)
            )
    except (McapError, EOFError, ValueError, KeyError, struct.error) as exc:
        raise FileFormatError(f"{source}: not a readable MCAP file ({exc})") from None
    out = {}
    for tp, robot in by_topic.items():
        if not rows[tp]:
            raise FileFormatError(f"{source}: topic {tp!r} of robot {robot} has no message")
        a = np.array(sorted(rows[tp]))
        out[robot] = RecordedPoses(tp, a[:, 0], a[:, 1], a[:, 2], yaw(a[:, 3], a[:, 4], a[:, 5], a[:, 6]))
    return out
