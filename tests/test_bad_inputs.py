"""Bad input, every command: exit code 2 (or 1 for a failed check), one stderr line, no traceback, nothing written.

Classes: malformed, missing, typo'd, out-of-range, NaN/inf, huge, empty, binary, unicode, permission-denied
(as root: a parent that is a file, /proc, which refuses new files even to root), conflicting options.
"""

import os
import pathlib

import pytest

from toolkit.cli import main

DATA = pathlib.Path(__file__).parent / "data"
GOOD_PATH = "start: [0, 0, 0]\nsegments:\n  - line: 0.5\n  - arc: {radius: 0.2, angle: 90}\n"
ROBOT = "  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n    profile: {constant: 0.05}\n"
GOOD_SC = "sample_time: 0.04\nduration: 10\nrobots:\n" + ROBOT


def sc(extra_top="", robot_extra="", robots=None):
    body = robots if robots is not None else ROBOT + robot_extra
    return extra_top + "robots:\n" + body


FILES = {
    "good.yaml": GOOD_PATH,
    "empty.yaml": "",
    "comment.yaml": "# nothing\n",
    "list.yaml": "- 1\n- 2\n",
    "scalar.yaml": "42\n",
    "broken.yaml": "start: [0, 0\nsegments: ]",
    "tabs.yaml": "start:\t[0, 0, 0]\n\tsegments: []\n",
    "binary.yaml": b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR",
    "latin1.yaml": "start: [0, 0, 0]\n# caf\xe9\nsegments: [{line: 1}]\n".encode("latin-1"),
    "neg.yaml": "start: [0, 0, 0]\nsegments:\n  - line: 1\n  - line: -1\n",
    "zero-radius.yaml": "start: [0, 0, 0]\nsegments: [{arc: {radius: 0, angle: 90}}]\n",
    "zero-angle.yaml": "start: [0, 0, 0]\nsegments: [{arc: {radius: 1, angle: 0}}]\n",
    "nan.yaml": "start: [0, 0, 0]\nsegments: [{line: .nan}]\n",
    "inf.yaml": "start: [0, .inf, 0]\nsegments: [{line: 1}]\n",
    "typo-key.yaml": "start: [0, 0, 0]\nsegmnts: [{line: 1}]\n",
    "typo-kind.yaml": "start: [0, 0, 0]\nsegments: [{lien: 1}]\n",
    "arc-typo.yaml": "start: [0, 0, 0]\nsegments: [{arc: {radius: 1, angel: 90}}]\n",
    "no-start.yaml": "segments: [{line: 1}]\n",
    "no-segments.yaml": "start: [0, 0, 0]\n",
    "short-start.yaml": "start: [0, 0]\nsegments: [{line: 1}]\n",
    "str-len.yaml": "start: [0, 0, 0]\nsegments: [{line: one}]\n",
    "bool-len.yaml": "start: [0, 0, 0]\nsegments: [{line: true}]\n",
    "seg-list.yaml": "start: [0, 0, 0]\nsegments: {line: 1}\n",
    "two-kinds.yaml": "start: [0, 0, 0]\nsegments: [{line: 1, arc: {radius: 1, angle: 9}}]\n",
    "deep.yaml": "[" * 5000 + "]" * 5000,
    "two-docs.yaml": GOOD_PATH + "---\n" + GOOD_PATH,
    "unicode-é.yaml": "start: [0, 0, 0]\nsegments: [{ligne: 1}]\n",
    "bom.yaml": "\ufeffstart: [0, 0, 0]\nsegments: [{line: -2}]\n",
    "emoji.yaml": "start: [0, 0, 0]\nsegments: [{\U0001f680: 1}]\n",
    "sc-ü.yaml": "dürätion: 5\n" + sc(),
    "sc-名前.yaml": sc(robot_extra="    öffset: [0, 0, 0]\n"),
    "huge-len.yaml": "start: [0, 0, 0]\nsegments: [{line: 1e400}]\n",
    # scenarios
    "sc-good.yaml": GOOD_SC,
    "sc-typo-top.yaml": "duraton: 5\n" + sc(),
    "sc-typo-robot.yaml": sc(robot_extra="    start_tme: 3\n"),
    "sc-neg-T.yaml": sc("sample_time: -0.04\n"),
    "sc-zero-T.yaml": sc("sample_time: 0\n"),
    "sc-nan-T.yaml": sc("sample_time: .nan\n"),
    "sc-str-T.yaml": sc("sample_time: fast\n"),
    "sc-inf-dur.yaml": sc("duration: .inf\n"),
    "sc-short-dur.yaml": sc("sample_time: 1\nduration: 0.5\n"),
    "sc-huge.yaml": sc("sample_time: 1e-7\nduration: 100000\n"),
    "sc-no-robots.yaml": "duration: 5\n",
    "sc-empty-robots.yaml": "robots: []\n",
    "sc-robots-map.yaml": "robots: {a: 1}\n",
    "sc-dup.yaml": sc(robots=ROBOT + ROBOT),
    "sc-bad-law.yaml": sc("controller: {law: pid}\n"),
    "sc-neg-gain.yaml": sc("controller: {k_y: -11}\n"),
    "sc-bad-sat.yaml": sc("controller: {saturation: cubic}\n"),
    "sc-ctrl-typo.yaml": sc("controller: {kxy: 20}\n"),
    "sc-neg-D.yaml": sc("robot: {diameter: -0.07}\n"),
    "sc-robot-typo.yaml": sc("robot: {vmax: 0.1}\n"),
    "sc-coord-enabled.yaml": sc("coordination: {enabled: maybe}\n"),
    "sc-coord-gamma.yaml": sc("coordination: {gamma: 0}\n"),
    "sc-prio.yaml": sc("coordination: {priorities: [b]}\n"),
    "sc-check.yaml": sc("check: {a_ref_max: -1}\n"),
    "sc-offset.yaml": sc(robot_extra="    offset: [0, 0]\n"),
    "sc-offset-nan.yaml": sc(robot_extra="    offset: [0, .nan, 0]\n"),
    "sc-start-neg.yaml": sc(robot_extra="    start_time: -1\n"),
    "sc-profile-two.yaml": sc(
        robots="  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n"
        "    profile: {constant: 0.05, optimal: {}}\n"
    ),
    "sc-profile-neg.yaml": sc(
        robots="  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n    profile: {constant: -0.05}\n"
    ),
    "sc-profile-segs.yaml": sc(
        robots="  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n"
        "    profile: {segments: [0.05, 0.05]}\n"
    ),
    "sc-opt-vmax.yaml": sc(
        robots="  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n"
        "    profile: {optimal: {v_max: 0.5}}\n"
    ),
    "sc-opt-grid.yaml": sc(
        robots="  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n"
        "    profile: {optimal: {grid: 400.5}}\n"
    ),
    "sc-opt-typo.yaml": sc(
        robots="  - name: a\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n    profile: {optimal: {amax: 0.1}}\n"
    ),
    "sc-no-name.yaml": sc(
        robots="  - path: {start: [0, 0, 0], segments: [{line: 1}]}\n    profile: {constant: 0.05}\n"
    ),
    "sc-name-list.yaml": sc(
        robots="  - name: [a]\n    path: {start: [0, 0, 0], segments: [{line: 1}]}\n    profile: {constant: 0.05}\n"
    ),
    "sc-path-bad.yaml": sc(
        robots="  - name: a\n    path: {start: [0, 0, 0], segments: [{line: -1}]}\n    profile: {constant: 0.05}\n"
    ),
    "sc-path-file.yaml": sc(robots="  - name: a\n    path: neg.yaml\n    profile: {constant: 0.05}\n"),
    "sc-path-missing.yaml": sc(robots="  - name: a\n    path: nowhere.yaml\n    profile: {constant: 0.05}\n"),
    "sc-path-binary.yaml": sc(robots="  - name: a\n    path: binary.yaml\n    profile: {constant: 0.05}\n"),
    "sc-overlap.yaml": sc(robots=ROBOT + ROBOT.replace("name: a", "name: b").replace("[0, 0, 0]", "[0.03, 0, 90]")),
    "notes.txt": "not python\n",
    "ctrl_unreadable.py": (
        "from toolkit.controllers import Kostic2009\n"
        "class Odd(Kostic2009):\n"
        "    def lyapunov(self, *a, **k):\n"
        "        return 'x_e +* 2'\n"
        "def make():\n"
        "    return Odd.paper_experiment()\n"
    ),
    "ctrl_raises.py": "raise RuntimeError('boom at import')\n",
    "ctrl_syntax.py": "def f(:\n",
}

P = ["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "2"]
O = ["-o", "{o}/p.json"]


def prof(*extra, path="{d}/good.yaml", out=True):
    return ["profile", path, "--v-max", "0.1", "--omega-max", "2", *extra, *(O if out else [])]


LONG = "x" * 300
CASES = [
    # ---------------------------------------------------------------- bare and global
    (["--bogus"], 2, "unrecognized arguments"),
    (["nosuchcommand"], 2, "invalid choice: 'nosuchcommand'"),
    (["deriv"], 2, "invalid choice: 'deriv'"),
    (["--debug", "nosuch"], 2, "invalid choice"),
    # ---------------------------------------------------------------- profile: files
    (prof(path="{d}/missing.yaml"), 2, "no such file"),
    (prof(path="{d}"), 2, "is a directory, expected a path file"),
    (prof(path="{d}/good.yaml/child.yaml"), 2, "a parent is not a directory"),
    (prof(path="{d}/empty.yaml"), 2, "path: must be a mapping"),
    (prof(path="{d}/comment.yaml"), 2, "path: must be a mapping"),
    (prof(path="{d}/list.yaml"), 2, "path: must be a mapping"),
    (prof(path="{d}/scalar.yaml"), 2, "path: must be a mapping"),
    (prof(path="{d}/broken.yaml"), 2, "not valid YAML (line"),
    (prof(path="{d}/tabs.yaml"), 2, "not valid YAML"),
    (prof(path="{d}/binary.yaml"), 2, "is a binary file"),
    (prof(path="{d}/latin1.yaml"), 2, "not UTF-8 text (byte 0xe9 at line 2)"),
    (prof(path="{d}/neg.yaml"), 2, "neg.yaml: segments[1].line: length must be > 0, got -1"),
    (prof(path="{d}/zero-radius.yaml"), 2, "segments[0].arc.radius: must be > 0"),
    (prof(path="{d}/zero-angle.yaml"), 2, "segments[0].arc.angle: must be nonzero"),
    (prof(path="{d}/nan.yaml"), 2, "segments[0].line: must be finite, got nan"),
    (prof(path="{d}/inf.yaml"), 2, "start[1]: must be finite, got inf"),
    (prof(path="{d}/huge-len.yaml"), 2, "segments[0].line: must be finite, got inf"),
    (prof(path="{d}/typo-key.yaml"), 2, "typo-key.yaml: segmnts: unknown key"),
    (prof(path="{d}/typo-kind.yaml"), 2, "segments[0].lien: unknown segment kind"),
    (prof(path="{d}/arc-typo.yaml"), 2, "segments[0].arc.angel: unknown key"),
    (prof(path="{d}/no-start.yaml"), 2, "start: missing"),
    (prof(path="{d}/no-segments.yaml"), 2, "segments: missing"),
    (prof(path="{d}/short-start.yaml"), 2, "start: must be [x, y, heading_deg]"),
    (prof(path="{d}/str-len.yaml"), 2, "segments[0].line: must be a number, got 'one'"),
    (prof(path="{d}/bool-len.yaml"), 2, "segments[0].line: must be a number, got True"),
    (prof(path="{d}/seg-list.yaml"), 2, "segments: must be a non-empty list"),
    (prof(path="{d}/two-kinds.yaml"), 2, "segments[0]: must be one of"),
    (prof(path="{d}/deep.yaml"), 2, "not valid YAML"),
    (prof(path="{d}/two-docs.yaml"), 2, "not valid YAML"),
    (prof(path="{d}/unicode-é.yaml"), 2, "unicode-é.yaml: segments[0].ligne: unknown segment kind"),
    (prof(path="{d}/bom.yaml"), 2, "segments[0].line: length must be > 0, got -2"),
    (prof(path="{d}/" + LONG + ".yaml"), 2, "file name too long"),
    (prof(path="/proc/self/nonexistent.yaml"), 2, "no such file"),
    (prof(path="{d}/emoji.yaml"), 2, "segments[0].\U0001f680: unknown segment kind"),
    (prof(path="/proc/self/mem"), 2, "/proc/self/mem: cannot read the path file (Input/output error)"),
    (prof(path="/proc/1/environ"), 2, "/proc/1/environ: "),  # permission denied here even to root, else binary
    (prof("--a-max", "１e999"), 2, "--a-max: must be finite"),  # full-width digits are digits to Python
    # ---------------------------------------------------------------- profile: numbers
    (prof("--a-max", "inf"), 2, "--a-max: must be finite, got 'inf'"),
    (prof("--a-max", "nan"), 2, "--a-max: must be finite, got 'nan'"),
    (prof("--a-max", "-1"), 2, "a_max: must be > 0, got -1.0"),
    (prof("--a-max", "0"), 2, "a_max: must be > 0, got 0.0"),
    (prof("--a-max", "fast"), 2, "--a-max: must be a number, got 'fast'"),
    (prof("--a-max", ""), 2, "--a-max: must be a number, got ''"),
    (prof("--a-max", "1e400"), 2, "--a-max: must be finite"),
    (prof("--a-max", "0,5"), 2, "--a-max: must be a number, got '0,5'"),
    (prof("--a-max", "½"), 2, "--a-max: must be a number"),
    (["profile", "{d}/good.yaml", "--v-max", "-0.1", "--omega-max", "2", *O], 2, "v_max: must be > 0, got -0.1"),
    (["profile", "{d}/good.yaml", "--v-max", "0", "--omega-max", "2", *O], 2, "v_max: must be > 0, got 0.0"),
    (["profile", "{d}/good.yaml", "--v-max", "inf", "--omega-max", "2", *O], 2, "--v-max: must be finite"),
    (["profile", "{d}/good.yaml", "--v-max", "nan", "--omega-max", "2", *O], 2, "--v-max: must be finite"),
    (["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "-2", *O], 2, "omega_max: must be > 0"),
    (["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max=-inf", *O], 2, "--omega-max: must be finite"),
    (["profile", "{d}/good.yaml", "--omega-max", "2", *O], 2, "the following arguments are required: --v-max"),
    (["profile", "{d}/good.yaml", "--v-max", "0.1", *O], 2, "required: --omega-max"),
    (["profile", "--v-max", "0.1", "--omega-max", "2", *O], 2, "required: path"),
    (prof("--k-y", "-11"), 2, "--k-y: must be >= 0, got '-11'"),
    (prof("--k-y", "inf"), 2, "--k-y: must be finite"),
    (prof("--k-y", "eleven"), 2, "--k-y: must be a number"),
    (prof("--m-x", "0.1"), 2, "m_x: must be < v_max = 0.1"),
    (prof("--m-x", "-0.01"), 2, "--m-x: must be >= 0"),
    (prof("--m-theta", "2"), 2, "m_theta: must be < omega_max = 2.0"),
    (prof("--m-theta", "nan"), 2, "--m-theta: must be finite"),
    (prof("--v-start", "0.3"), 2, "v_start = 0.3 m/s exceeds the cap"),
    (prof("--v-start", "-0.1"), 2, "--v-start: must be >= 0"),
    (prof("--v-end", "inf"), 2, "--v-end: must be finite"),
    (prof("--v-min", "-1"), 2, "--v-min: must be >= 0"),
    (prof("--v-min", "0.2"), 2, "v_min"),
    (prof("--a-lat", "0"), 2, "a_lat: must be > 0"),
    (prof("--axle", "0.05"), 2, "v_wheel: the wheel-speed limit needs both axle and v_wheel"),
    (prof("--v-wheel", "0.1"), 2, "axle: the wheel-speed limit needs both"),
    (prof("--alpha-max", "-1"), 2, "alpha_max: must be > 0"),
    (prof("--jerk-max", "0"), 2, "jerk_max: must be > 0"),
    (prof("--jerk-max", "1", "--solver", "sweep"), 2, "cannot honour jerk_max"),
    (prof("--smooth", "1", "--solver", "sweep"), 2, "cannot honour smooth"),
    (prof("--smooth", "inf"), 2, "--smooth: must be finite, got 'inf'"),
    (prof("--smooth", "-1"), 2, "--smooth: must be >= 0, got '-1'"),
    (prof("--smooth", "nan"), 2, "--smooth: must be finite"),
    (prof("--grid", "abc"), 2, "--grid: must be a whole number, got 'abc'"),
    (prof("--grid", "400.5"), 2, "--grid: must be a whole number, got '400.5'"),
    (prof("--grid", "2"), 2, "--grid: must be in [3, 10000000], got '2'"),
    (prof("--grid", "-5"), 2, "--grid: must be in [3, 10000000]"),
    (prof("--grid", "100000000000"), 2, "--grid: must be in [3, 10000000]"),
    (prof("--grid", "1e3"), 2, "--grid: must be a whole number"),
    (prof("--solver", "ipopt"), 2, "invalid choice: 'ipopt'"),
    (prof("--sample-time", "0"), 2, "--sample-time: must be > 0"),
    (prof("--sample-time", "-0.04"), 2, "--sample-time: must be > 0"),
    (prof("--sample-time", "inf"), 2, "--sample-time: must be finite"),
    (prof("--sample-time", "1e-12"), 2, "--sample-time: the reference CSV needs about"),
    (prof("--reference", "{o}/r.csv"), 2, "--reference needs --sample-time"),
    (prof("--controller", "nofile.py:x"), 2, "--controller: no such file 'nofile.py'"),
    (prof("--controller", "justaname"), 2, "--controller: expected FILE.py:NAME"),
    (prof("--v-maxx", "0.1"), 2, "unrecognized arguments: --v-maxx"),
    (prof("--vmax", "0.1"), 2, "unrecognized arguments"),
    # ---------------------------------------------------------------- profile: outputs
    (prof(out=False), 2, "-o/--output is required unless --json"),
    (prof("--sample-time", "0.04", "--json", out=False), 2, "--sample-time needs --reference FILE"),
    (prof("--plot", "{o}/p.xyz"), 2, "--plot: unsupported figure format '.xyz'"),
    (prof("--plot", "{o}/p"), 2, "--plot: unsupported figure format '(no suffix)'"),
    (prof("--plot", "{o}/p.jpg.exe"), 2, "unsupported figure format '.exe'"),
    (prof("--csv", "{o}/p.json"), 2, "--csv: the same file as -o"),
    (prof("--csv", "{o}/./p.json"), 2, "the same file as -o"),
    (prof("--sample-time", "0.04", "--reference", "{o}/p.json"), 2, "--reference: the same file as -o"),
    (
        ["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "2", "-o", "{d}/good.yaml"],
        2,
        "-o: would overwrite the input PATH",
    ),
    (["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "2", "-o", "{d}"], 2, "is a directory"),
    (
        ["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "2", "-o", "{d}/good.yaml/x.json"],
        2,
        "is a file, so",
    ),
    (
        ["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "2", "-o", "{o}/" + LONG + ".json"],
        2,
        "-o: file name too long (305 bytes, the limit is 255)",
    ),
    (prof("--csv", "{o}/" + LONG + ".csv"), 2, "--csv: file name too long"),
    (["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "2", "-o", ""], 2, "-o: must be a file name"),
    (
        ["profile", "{d}/good.yaml", "--v-max", "0.1", "--omega-max", "2", "-o", "/proc/cftc-test.json"],
        2,
        "/proc/cftc-test.json: cannot write",
    ),
    (
        [
            "profile",
            "{d}/good.yaml",
            "--v-max",
            "0.1",
            "--omega-max",
            "2",
            "-o",
            "{o}/new/dir/p.json",
            "--plot",
            "/proc/cftc-test.png",
        ],
        2,
        "cannot write",
    ),
    # ---------------------------------------------------------------- check
    (["check"], 2, "required: scenario"),
    (["check", "paper-exp7"], 2, "no such scenario file or built-in"),
    # a document that is not a mapping: the file, then the message, no empty field path between them
    (["check", "{d}/notes.txt"], 2, "notes.txt: must be a mapping"),
    (["check", "{d}/nope.yaml"], 2, "no such scenario file"),
    (["check", "{d}"], 2, "is a directory, expected a scenario file"),
    (["check", "{d}/binary.yaml"], 2, "is a binary file"),
    (["check", "{d}/latin1.yaml"], 2, "not UTF-8 text"),
    (["check", "{d}/broken.yaml"], 2, "not valid YAML"),
    (["check", "{d}/empty.yaml"], 2, "must be a mapping"),
    (["check", "{d}/list.yaml"], 2, "must be a mapping"),
    (["check", "{d}/" + LONG + ".yaml"], 2, "file name too long"),
    (["check", "{d}/sc-typo-top.yaml"], 2, "sc-typo-top.yaml: duraton: unknown key"),
    (["check", "{d}/sc-typo-robot.yaml"], 2, "robots[0].start_tme: unknown key"),
    (["check", "{d}/sc-neg-T.yaml"], 2, "sample_time: must be > 0, got -0.04"),
    (["check", "{d}/sc-zero-T.yaml"], 2, "sample_time: must be > 0, got 0"),
    (["check", "{d}/sc-nan-T.yaml"], 2, "sample_time: must be finite, got nan"),
    (["check", "{d}/sc-str-T.yaml"], 2, "sample_time: must be a number, got 'fast'"),
    (["check", "{d}/sc-inf-dur.yaml"], 2, "duration: must be finite, got inf"),
    (["check", "{d}/sc-short-dur.yaml"], 2, "duration: must be at least one sample_time"),
    (["check", "{d}/sc-huge.yaml"], 2, "more than the memory limit"),
    (["check", "{d}/sc-no-robots.yaml"], 2, "robots: missing"),
    (["check", "{d}/sc-empty-robots.yaml"], 2, "robots: must be a non-empty list"),
    (["check", "{d}/sc-robots-map.yaml"], 2, "robots: must be a non-empty list"),
    (["check", "{d}/sc-dup.yaml"], 2, "robot names must be unique, got 'a' twice"),
    (
        ["check", "{d}/sc-bad-law.yaml"],
        2,
        "controller.law: expected 'kostic2009', FILE.py:NAME, module:NAME or an installed law (none installed), "
        "got 'pid'",
    ),
    (["check", "{d}/sc-neg-gain.yaml"], 2, "controller.k_y: must be > 0, got -11"),
    (["check", "{d}/sc-bad-sat.yaml"], 2, "controller: "),
    (["check", "{d}/sc-ctrl-typo.yaml"], 2, "controller.kxy: unknown key"),
    (["check", "{d}/sc-neg-D.yaml"], 2, "robot.diameter: must be > 0"),
    (["check", "{d}/sc-robot-typo.yaml"], 2, "robot.vmax: unknown key"),
    (["check", "{d}/sc-coord-enabled.yaml"], 2, "coordination.enabled: must be true or false, got 'maybe'"),
    (["check", "{d}/sc-coord-gamma.yaml"], 2, "coordination.gamma: must be > 0"),
    (["check", "{d}/sc-prio.yaml"], 2, "coordination.priorities: must be 'rules' or a list"),
    (["check", "{d}/sc-check.yaml"], 2, "check.a_ref_max: must be > 0"),
    (["check", "{d}/sc-offset.yaml"], 2, "robots[0].offset: must be [dx, dy, dheading_deg]"),
    (["check", "{d}/sc-offset-nan.yaml"], 2, "robots[0].offset[1]: must be finite"),
    (["check", "{d}/sc-start-neg.yaml"], 2, "robots[0].start_time: must be >= 0"),
    (["check", "{d}/sc-profile-two.yaml"], 2, "robots[0].profile: must hold exactly one of"),
    (["check", "{d}/sc-profile-neg.yaml"], 2, "robots[0].profile.constant: must be > 0"),
    (["check", "{d}/sc-profile-segs.yaml"], 2, "robots[0].profile.segments: must list one speed per path segment"),
    (["check", "{d}/sc-opt-vmax.yaml"], 2, "robots[0].profile.optimal.v_max: must be <= robot.v_max"),
    (["check", "{d}/sc-opt-grid.yaml"], 2, "robots[0].profile.optimal.grid: must be a whole number"),
    (["check", "{d}/sc-opt-typo.yaml"], 2, "robots[0].profile.optimal.amax: unknown key"),
    (["check", "{d}/sc-no-name.yaml"], 2, "robots[0].name: missing"),
    (["check", "{d}/sc-name-list.yaml"], 2, "robots[0].name: must be a string"),
    (["check", "{d}/sc-path-bad.yaml"], 2, "sc-path-bad.yaml: robots[0].path.segments[0].line: length must be > 0"),
    (["check", "{d}/sc-path-file.yaml"], 2, "robots[0].path: "),
    (["check", "{d}/sc-path-missing.yaml"], 2, "robots[0].path: "),
    (["check", "{d}/sc-path-binary.yaml"], 2, "is a binary file"),
    (["check", "paper-exp2", "--jsn"], 2, "unrecognized arguments: --jsn"),
    (["check", "{d}/sc-ü.yaml"], 2, "sc-ü.yaml: dürätion: unknown key"),
    (["check", "{d}/sc-名前.yaml"], 2, "sc-名前.yaml: robots[0].öffset: unknown key"),
    (["check", "{d}/sćénário.yaml"], 2, "sćénário.yaml: no such scenario file"),
    (["check", "/proc/self/mem"], 2, "cannot read the scenario file (Input/output error)"),
    (["check", "{d}/good.yaml/x.yaml"], 2, "good.yaml/x.yaml: no such scenario file"),
    (["check", "paper-exp1", "paper-exp2"], 2, "unrecognized arguments: paper-exp2"),
    # ---------------------------------------------------------------- simulate
    (["simulate", "paper-exp2"], 2, "the following arguments are required: -o/--output"),
    (["simulate", "nope.yaml", "-o", "{o}/run"], 2, "nope.yaml: no such scenario file"),
    (["simulate", "paper-exp2", "-o", "{o}/run", "--duration", "-3"], 2, "--duration: must be > 0, got -3.0"),
    (["simulate", "paper-exp2", "-o", "{o}/run", "--duration", "0"], 2, "--duration: must be > 0"),
    (["simulate", "paper-exp2", "-o", "{o}/run", "--duration", "inf"], 2, "--duration: must be finite, got 'inf'"),
    (["simulate", "paper-exp2", "-o", "{o}/run", "--duration", "nan"], 2, "--duration: must be finite"),
    (
        ["simulate", "paper-exp2", "-o", "{o}/run", "--duration", "1e12"],
        2,
        "--duration: paper-exp2: the simulate needs about",
    ),
    (["simulate", "paper-exp2", "-o", "{o}/run", "--duration", "ten"], 2, "--duration: must be a number"),
    (["simulate", "{d}/sc-huge.yaml", "-o", "{o}/run"], 2, "more than the memory limit"),
    (["simulate", "paper-exp2", "-o", "{d}/good.yaml"], 2, "-o: '"),
    (["simulate", "paper-exp2", "-o", "{d}/good.yaml/run"], 2, "is a file, so"),
    (["simulate", "paper-exp2", "-o", "{o}/" + LONG], 2, "-o: file name too long"),
    (["simulate", "paper-exp2", "-o", "{o}/run", "--coordination", "--no-coordination"], 2, "not allowed with"),
    (["simulate", "{d}/sc-typo-robot.yaml", "-o", "{o}/run"], 2, "robots[0].start_tme: unknown key"),
    (["simulate", "{d}/binary.yaml", "-o", "{o}/run"], 2, "is a binary file"),
    (["simulate", "{d}", "-o", "{o}/run"], 2, "is a directory"),
    (["simulate", "paper-exp2", "-o", "{o}/run", "--plot", "png"], 2, "unrecognized arguments: png"),
    # /proc refuses new files even to root: the run happens, the write fails, nothing is left behind
    (
        ["simulate", "paper-exp2", "-o", "/proc/cftc-run", "--duration", "0.5"],
        2,
        "/proc/cftc-run/metrics.json: cannot write",
    ),
    # ---------------------------------------------------------------- derive / report
    (["derive", "--controller", "nofile.py:x"], 2, "--controller: no such file 'nofile.py'"),
    (["derive", "--controller", "justaname"], 2, "--controller: expected FILE.py:NAME"),
    (["derive", "--controller", str(DATA / "mutants.py") + ":nothing"], 2, "has no attribute 'nothing'"),
    (["derive", "--controller", str(DATA / "mutants.py") + ":MUTANTS"], 2, "is not a controller"),
    (["derive", "--controller", "os.path:join"], 2, "join() failed"),
    (["derive", "--controller", "{d}/notes.txt:x"], 2, "expected a .py file or a dotted module name"),
    (["derive", "--controller", "{d}/ctrl_raises.py:x"], 2, "cannot import"),
    (["derive", "--controller", "{d}/ctrl_syntax.py:f"], 2, "SyntaxError"),
    (["derive", "--controller", "{d}/ctrl_unreadable.py:make"], 2, "SymPy cannot read lyapunov"),
    (["derive", "--controller", "no_such_module_xyz:obj"], 2, "cannot import 'no_such_module_xyz'"),
    (["derive", "--controller", ""], 2, "--controller: expected FILE.py:NAME"),
    (["derive", "--json", "--jsn"], 2, "unrecognized arguments"),
    (["report", "--out", "{d}/good.yaml"], 2, "exists and is not a directory"),
    (["report", "--out", "{o}/" + LONG], 2, "--out: file name too long"),
    (["report", "--out", "{d}/good.yaml/sub"], 2, "is a file, so"),
    (["report", "--controller", "nofile.py:x", "--out", "{o}/rep"], 2, "no such file"),
    (["reproduce", "--out", "{d}/good.yaml"], 2, "exists and is not a directory"),
    (["reproduce", "--out", "{o}/" + LONG], 2, "file name too long"),
    (["compare", "--out", "{d}/good.yaml"], 2, "exists and is not a directory"),
    (["compare", "--out", "{d}/good.yaml/x"], 2, "is a file, so"),
    (["bench", "everything"], 2, "invalid choice: 'everything'"),
    # a figure name is refused before the benchmark runs (it used to fail after it, as an internal error)
    (["bench", "coordination", "--figure", "{o}/q.xyz"], 2, "--figure: unsupported figure format '.xyz'"),
    (["bench", "coordination", "--figure", "{o}/q"], 2, "--figure: unsupported figure format '(no suffix)'"),
    (["bench", "--quick", "--slow"], 2, "unrecognized arguments: --slow"),
    (["scenarios", "extra"], 2, "unrecognized arguments: extra"),
    (["schema", "robot"], 2, "invalid choice: 'robot'"),
    (["schema", "path", "scenario"], 2, "unrecognized arguments"),
    (["schema", "--yaml"], 2, "unrecognized arguments: --yaml"),
    # one output-directory policy: a non-empty directory is refused before any work, naming --overwrite
    (["campaign", "sample-time", "-o", "{d}", "--workers", "0"], 2, "is not empty (--overwrite replaces what"),
    (["campaign", "sample-time", "-o", "{d}", "--resume", "--overwrite"], 2, "not allowed with argument"),
    (["campaign", "sample-time", "-o", "{d}/good.yaml"], 2, "exists and is not a directory"),
]


@pytest.fixture
def ws(tmp_path):
    d = tmp_path / "in"
    d.mkdir()
    for name, content in FILES.items():
        (d / name).write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
    o = tmp_path / "out"
    o.mkdir()
    return d, o


def _tree(root):
    return sorted((str(p.relative_to(root)), p.stat().st_size) for p in root.rglob("*"))


def _ids():
    return [
        f"{k:03d}-" + "-".join(a.replace("{d}/", "").replace("{o}/", "")[:24] for a in argv[:4])
        for k, (argv, _, _) in enumerate(CASES)
    ]


def test_the_suite_is_large_enough():
    assert len(CASES) >= 150


@pytest.mark.parametrize("argv, code, message", CASES, ids=_ids())
def test_bad_input(argv, code, message, ws, capsys, monkeypatch):
    d, o = ws
    monkeypatch.chdir(o)
    before = _tree(d.parent)
    rc = main([a.format(d=d, o=o) for a in argv])
    out = capsys.readouterr()
    lines = out.err.strip().splitlines()
    assert rc == code, (rc, out.err, out.out[-500:])
    assert len(lines) == 1, out.err
    assert "Traceback" not in out.err and "Traceback" not in out.out
    assert message in lines[0], lines[0]
    assert out.out == ""
    assert _tree(d.parent) == before, "something was written"


def test_bare_cftc_prints_usage_on_stderr_and_exits_2(capsys):
    assert main([]) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.startswith("usage: cftc") and "a command is required" in out.err


@pytest.mark.parametrize("cmd", ["check", "simulate"])
def test_robots_overlapping_at_t0_are_a_failed_check(cmd, ws, capsys):
    d, o = ws
    argv = [cmd, str(d / "sc-overlap.yaml")] + (["-o", str(o / "run")] if cmd == "simulate" else [])
    before = _tree(d.parent)
    assert main(argv) == 1
    out = capsys.readouterr()
    assert "robots overlap at t = 0: a and b (0.03 m apart)" in out.out and out.err == ""
    assert _tree(d.parent) == before


def test_an_internal_error_is_one_line_exit_3_and_debug_shows_the_traceback(monkeypatch, capsys):
    import toolkit.cli.derive as cli

    def boom(args):
        raise ZeroDivisionError("division by zero in a helper")

    monkeypatch.setattr(cli, "cmd_derive", boom)
    monkeypatch.setattr(cli, "_derive_json", boom)
    assert main(["derive", "--json"]) == 3
    err = capsys.readouterr().err
    assert err.strip() == (
        "cftc: internal error: ZeroDivisionError: division by zero in a helper; rerun with --debug for the traceback"
    )
    with pytest.raises(ZeroDivisionError):
        main(["derive", "--json", "--debug"])


def test_a_write_that_fails_part_way_leaves_no_directory(tmp_path):
    from toolkit.cli import Staging
    from toolkit.errors import FileFormatError

    st = Staging()
    st.add(tmp_path / "a" / "b" / "ok.txt", "x")
    st.add(pathlib.Path("/proc/cftc-denied/f.txt"), "y")
    with pytest.raises(FileFormatError, match="cannot write"):
        st.commit()
    assert list(tmp_path.iterdir()) == []


def test_yaml_12_floats_are_numbers(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("start: [0, 0, 0]\nsegments:\n  - line: 5e-1\n  - arc: {radius: 2e-1, angle: 9e1}\n")
    out = tmp_path / "o.json"
    assert main(["profile", str(f), "--v-max", "1e-1", "--omega-max", "2", "-o", str(out)]) == 0
    import json

    assert abs(json.loads(out.read_text())["path"]["length"] - (0.5 + 0.2 * 3.141592653589793 / 2)) < 1e-15
    assert os.path.getsize(out) > 0
