"""ROS 2 (MCAP) out and in: a run's run.mcap reads back with the mcap readers, and `cftc conform` checks it.

The recording is read with mcap's own reader and mcap-ros2-support's decoder (not with the toolkit's reader), so the
messages are what any ROS 2 tool decodes; conform passes on the run's own recording and fails, naming the robot and
the time, on a copy with one pose moved by 10 cm.
"""

import collections
import io
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("mcap_ros2")
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from toolkit.report.ros2 import msgdef, robot_topic, run_table_from_csv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENV = {**os.environ, "PYTHONPATH": ROOT, "MPLBACKEND": "Agg"}


def cftc(*args, cwd):
    return subprocess.run([sys.executable, "-m", "toolkit", *args], cwd=cwd, capture_output=True, text=True, env=ENV)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("ros2")
    r = cftc("simulate", "paper-exp2", "--duration", "30", "--mcap", "-o", "run", cwd=d)
    assert r.returncode == 0, r.stderr
    return d


def messages(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        return [
            (s.name, c.topic, m.log_time, dec) for s, c, m, dec in reader.iter_decoded_messages(log_time_order=False)
        ]


@pytest.mark.slow
def test_every_topic_has_one_message_per_robot_and_sample_at_the_sample_times(run):
    table = run_table_from_csv((run / "run" / "timeseries.csv").read_text())
    K = len(table.t)
    msgs = messages(run / "run" / "run.mcap")
    by_topic = collections.defaultdict(list)
    for schema, topic, log, dec in msgs:
        by_topic[topic].append((schema, log, dec))
    robots = ["robot_1", "robot_2", "robot_3", "robot_4"]  # robots "1".."4": a topic name part starts with a letter
    expected = {f"/{r}/{x}" for r in robots for x in ("pose", "reference", "cmd_vel", "path")} | {
        "/tubes",
        "/collisions",
    }
    assert set(by_topic) == expected
    ns = np.rint(table.t * 1e9).astype(np.int64)
    for r, name in enumerate(robots):
        for leaf, schema in (("pose", "PoseStamped"), ("reference", "PoseStamped"), ("cmd_vel", "Twist")):
            got = by_topic[f"/{name}/{leaf}"]
            assert len(got) == K and {s for s, _, _ in got} == {f"geometry_msgs/msg/{schema}"}
            logs = np.array([lg for _, lg, _ in got])
            assert np.all(np.diff(logs) > 0) and np.array_equal(logs, ns)
        pose = [d for _, _, d in by_topic[f"/{name}/pose"]]
        stamps = np.array([p.header.stamp.sec * 10**9 + p.header.stamp.nanosec for p in pose])
        assert np.array_equal(stamps, ns) and {p.header.frame_id for p in pose} == {"map"}
        x = np.array([p.pose.position.x for p in pose])
        q = np.array([[p.pose.orientation.z, p.pose.orientation.w] for p in pose])
        assert np.allclose(x, table.x[:, r], atol=0, rtol=1e-15)
        assert np.allclose(np.hypot(q[:, 0], q[:, 1]), 1.0)  # unit quaternions about z
        dth = np.angle(np.exp(1j * (2 * np.arctan2(q[:, 0], q[:, 1]) - table.theta[:, r])))
        assert np.max(np.abs(dth)) < 1e-12
        cmd = [d for _, _, d in by_topic[f"/{name}/cmd_vel"]]
        assert np.allclose([c.linear.x for c in cmd], table.v_cmd[:, r], rtol=1e-15, atol=0)
        assert np.allclose([c.angular.z for c in cmd], table.omega_cmd[:, r], rtol=1e-15, atol=0)
        (path,) = by_topic[f"/{name}/path"]
        assert path[0] == "nav_msgs/msg/Path" and len(path[2].poses) >= 2
    tubes = by_topic["/tubes"]
    assert len(tubes) == K and all(len(d.markers) == 4 for _, _, d in tubes)
    assert all(m.type == 3 and m.scale.x > 0 for m in tubes[0][2].markers)  # CYLINDER, diameter 2 rho


def test_export_of_the_run_directory_gives_the_same_file(run):
    r = cftc("export", "run", "--mcap", "again.mcap", "--scenario", "paper-exp2", cwd=run)
    assert r.returncode == 0, r.stderr
    assert (run / "again.mcap").read_bytes() == (run / "run" / "run.mcap").read_bytes()


@pytest.mark.slow
def test_conform_passes_on_the_run_and_fails_on_a_pose_moved_by_10_cm(run):
    ok = cftc("conform", "run/run.mcap", "paper-exp2", "--json", cwd=run)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    doc = json.loads(ok.stdout)
    assert doc["status"] == "conforms" and doc["violations"] == []
    moved = run / "moved"
    shutil.copytree(run / "run", moved)
    lines = (moved / "timeseries.csv").read_text().splitlines()
    k_row = 1 + 300 * 4 + 1  # sample 300 (t = 12 s), robot 2
    cells = lines[k_row].split(",")
    assert cells[:2] == ["12", "2"]
    cells[2] = repr(float(cells[2]) + 0.10)
    lines[k_row] = ",".join(cells)
    (moved / "timeseries.csv").write_text("\n".join(lines) + "\n")
    assert cftc("export", "moved", "--mcap", "moved.mcap", cwd=run).returncode == 0
    bad = cftc("conform", "moved.mcap", "paper-exp2", "--json", cwd=run)
    assert bad.returncode == 1, bad.stderr
    (v,) = json.loads(bad.stdout)["violations"]
    rho, err = doc["rho"]["2"], doc["max_error"]["2"]
    assert v["kind"] == "tube" and v["robots"] == ["2"] and v["time"] == 12.0
    assert 0.10 - err - rho <= v["amount"] <= 0.10 + err - rho  # |e + 10 cm| - rho
    human = cftc("conform", "moved.mcap", "paper-exp2", cwd=run)
    assert human.returncode == 1 and "VIOLATION tube: robot 2 at t = 12.00 s" in human.stdout


def test_conform_reads_odometry_on_topics_named_by_flags(run, tmp_path):
    from mcap_ros2.writer import Writer

    table = run_table_from_csv((run / "run" / "timeseries.csv").read_text())
    buf = io.BytesIO()
    w = Writer(buf)
    odom = w.register_msgdef("nav_msgs/msg/Odometry", msgdef("nav_msgs/msg/Odometry"))
    t0 = 1_700_000_000 * 10**9  # a robot's clock: epoch time; conform aligns t = 0 with the first stamp
    for k, t in enumerate(table.t):
        ns = t0 + round(t * 1e9)
        for r, name in enumerate(table.names):
            th = table.theta[k, r]
            pose = {"position": {"x": table.x[k, r], "y": table.y[k, r], "z": 0.0}}
            pose["orientation"] = {"x": 0.0, "y": 0.0, "z": math.sin(th / 2), "w": math.cos(th / 2)}
            msg = {
                "header": {"stamp": {"sec": ns // 10**9, "nanosec": ns % 10**9}, "frame_id": "odom"},
                "child_frame_id": "base_link",
                "pose": {"pose": pose, "covariance": [0.0] * 36},
                "twist": {"twist": {"linear": {"x": 0, "y": 0, "z": 0}, "angular": {"x": 0, "y": 0, "z": 0}}},
            }
            msg["twist"]["covariance"] = [0.0] * 36
            w.write_message(f"/epuck{name}/odom", odom, msg, ns, ns)
    w.finish()
    (tmp_path / "odom.mcap").write_bytes(buf.getvalue())
    flags = [a for name in table.names for a in ("--topic", f"{name}=/epuck{name}/odom")]
    r = cftc("conform", "odom.mcap", "paper-exp2", *flags, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    missing = cftc("conform", "odom.mcap", "paper-exp2", cwd=tmp_path)
    assert missing.returncode == 2 and "no topic '/robot_1/pose' for robot 1" in missing.stderr
    assert len(missing.stderr.strip().splitlines()) == 1


def test_without_the_extra_the_commands_answer_one_line_and_exit_2(tmp_path):
    code = "import sys; sys.modules['mcap_ros2'] = None; from toolkit.cli import main; sys.exit(main(sys.argv[1:]))"
    r = subprocess.run(
        [sys.executable, "-c", code, "simulate", "paper-exp2", "--mcap", "-o", "out"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=ENV,
    )
    assert r.returncode == 2 and "pip install 'cftc[ros2]'" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_robot_names_become_legal_topic_names_and_msgdefs_carry_their_dependencies():
    assert [robot_topic(n) for n in ("1", "A", "robot-2", "3b")] == ["/robot_1", "/A", "/robot_2", "/robot_3b"]
    text = msgdef("geometry_msgs/msg/PoseStamped")
    deps = [ln for ln in text.splitlines() if ln.startswith("MSG: ")]
    assert deps == [
        "MSG: std_msgs/Header",
        "MSG: builtin_interfaces/Time",
        "MSG: geometry_msgs/Pose",
        "MSG: geometry_msgs/Point",
        "MSG: geometry_msgs/Quaternion",
    ]
