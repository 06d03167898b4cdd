"""Paths of segments (lines, arcs, clothoids, turns on the spot), parameterised by arc length ``s``.

A path starts at a pose and chains segments with a continuous heading (a turn
on the spot changes it at a fixed position). The segments implement one
protocol, :class:`toolkit.paths.segments.Segment`: curvature affine in ``s`` on each
segment (constant on lines and arcs, so ``omega_ref = kappa(s) v_ref`` jumps at
their knots, the situation the paper's advantage (iv) covers; linear on
clothoids, which :func:`smooth_junctions` inserts to make it continuous).

YAML format (heading and angles in degrees, lengths in metres, curvatures in 1/m)::

    start: [0.0, 0.0, 0.0]                        # x [m], y [m], heading [deg]
    segments:
      - line: 0.5                                 # length [m]
      - arc: {radius: 0.2, angle: 90}             # angle [deg], positive turns left
      - clothoid: {length: 0.3, curvature: [0, 5]}  # curvature linear from 0 to 5 1/m
      - turn: {angle: 90}                         # rotate on the spot [deg]
    smooth: 0.1                                   # optional: clothoids of 0.1 m at every line/arc junction
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from toolkit.errors import PathError, fmt
from toolkit.model.unicycle import zoh_step
from toolkit.paths.segments import Arc, Clothoid, Line, Segment, Turn, affine_curvature_pose, segment_from_dict

__all__ = ["Line", "Arc", "Clothoid", "Turn", "Path", "SegmentTable", "load_path", "smooth_junctions"]


@dataclass(frozen=True)
class SegmentTable:
    """Per segment, what evaluating the path needs (the public form of a path's geometry).

    Attributes
    ----------
    s0 : ndarray, shape (m,)
        Arc length at the start of each segment [m].
    x0, y0, th0 : ndarray, shape (m,)
        Pose at the start of each segment, after its spin [m, m, rad].
    kappa0, kappa1 : ndarray, shape (m,)
        Curvature coefficients, ``kappa = kappa0 + kappa1 (s - s0)``.
    spin : ndarray, shape (m,)
        Heading turned on the spot at the start of each segment [rad].
    """

    s0: np.ndarray
    x0: np.ndarray
    y0: np.ndarray
    th0: np.ndarray
    kappa0: np.ndarray
    kappa1: np.ndarray
    spin: np.ndarray


class Path:
    """A chain of segments from a start pose.

    Parameters
    ----------
    start : sequence of 3 floats
        ``(x, y, theta)`` [m, m, rad].
    segments : sequence of Segment
        At least one segment of positive length (line, arc or clothoid); turns have length 0.

    Attributes
    ----------
    length : float
        Total arc length [m].
    knots : ndarray, shape (m + 1,)
        Arc lengths of the segment boundaries, from 0 to ``length`` (repeated at a turn).
    table : SegmentTable
        Start pose and curvature coefficients of every segment.
    """

    def __init__(self, start: Sequence[float], segments: Sequence[Segment]):
        if len(start) != 3:
            raise PathError(f"start: must be [x, y, heading], got {fmt(list(start))}")
        start = tuple(float(v) for v in start)
        if not all(math.isfinite(v) for v in start):
            raise PathError(f"start: must be finite, got {fmt(list(start))}")
        if len(segments) == 0:
            raise PathError("segments: must hold at least one segment, got []")
        for i, seg in enumerate(segments):
            if not isinstance(seg, Segment):
                raise PathError(f"segments[{i}]: must be a Line, Arc, Clothoid or Turn, got {fmt(seg)}")
            seg.check(f"segments[{i}]")
        self._build(start, tuple(segments))

    def _build(self, start, segments, lengths=None, kappa0=None):
        """Fill the table; ``lengths`` and ``kappa0`` given: lines and arcs already validated (fast readers)."""
        self.start = start
        self.segments = segments
        n = len(segments)
        if lengths is None:
            lengths = np.array([seg.length for seg in segments], dtype=float)
            coef = np.array([seg.curvature_coefficients for seg in segments], dtype=float).reshape(n, 2)
            kappa0, kappa1 = coef[:, 0], coef[:, 1]
            spin = np.array([seg.spin for seg in segments], dtype=float)
        else:
            kappa1, spin = np.zeros(n), np.zeros(n)
        if not np.any(lengths > 0):
            raise PathError("segments: need at least one line, arc or clothoid (turns alone have no length)")
        _check_scale(start, lengths, kappa0, kappa1, spin)
        self.knots = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self.knots[-1])
        if not kappa1.any() and not spin.any():
            # Lines and arcs: the same exact ZOH step as the loop below, for all segments at once; np.cumsum adds
            # in segment order, so the poses are the loop's to the bit (a Python loop over the 400 000 segments
            # of a 10 MB path file took seconds).
            th = np.cumsum(np.concatenate([[start[2]], kappa0 * lengths]))
            dx, dy, _ = zoh_step(0.0, 0.0, th[:-1], 1.0, kappa0, lengths)
            x = np.cumsum(np.concatenate([[start[0]], dx]))
            y = np.cumsum(np.concatenate([[start[1]], dy]))
            x0, y0, th0 = x[:-1].copy(), y[:-1].copy(), th[:-1].copy()
            self._end = (float(x[-1]), float(y[-1]), float(th[-1]))
        else:
            x0, y0, th0 = np.empty(n), np.empty(n), np.empty(n)
            x, y, t = start
            for i, seg in enumerate(segments):
                x0[i], y0[i], th0[i] = x, y, t + seg.spin
                x, y, t = seg.end_pose(x, y, t)
            self._end = (x, y, t)
        self.table = SegmentTable(
            s0=self.knots[:-1].copy(), x0=x0, y0=y0, th0=th0, kappa0=np.asarray(kappa0, float), kappa1=kappa1, spin=spin
        )

    # -------------------------------------------------------------- geometry
    @property
    def curvatures(self) -> np.ndarray:
        """Curvature at the start of each segment [1/m], shape (m,)."""
        return self.table.kappa0.copy()

    @property
    def has_turns(self) -> bool:
        """Whether the path turns on the spot somewhere."""
        return bool(np.any(self.table.spin != 0))

    def segment_index(self, s, side: str = "right") -> np.ndarray:
        """Index of the segment holding ``s`` (right-continuous, past every turn at ``s``; the end is in the last)."""
        s = np.asarray(s, dtype=float)
        i = np.searchsorted(self.knots, s, side=side) - 1
        return np.clip(i, 0, len(self.segments) - 1)

    def pose(self, s):
        """Pose on the path at arc length ``s`` (right-continuous: after any turn at ``s``).

        Parameters
        ----------
        s : array_like
            Arc length [m]; clipped to ``[0, length]``.

        Returns
        -------
        tuple of ndarray
            ``(x, y, theta)`` shaped like ``s`` [m, m, rad] (theta not wrapped).
        """
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        i = self.segment_index(s)
        tb = self.table
        return affine_curvature_pose(tb.x0[i], tb.y0[i], tb.th0[i], tb.kappa0[i], tb.kappa1[i], s - tb.s0[i])

    def curvature(self, s, side: str = "right"):
        """Curvature ``kappa(s)`` [1/m]; at a knot ``side`` picks the segment after or before, or ``max`` |both|."""
        s = np.asarray(s, dtype=float)
        if side in ("right", "left"):
            i = self.segment_index(s, side)
            return self.table.kappa0[i] + self.table.kappa1[i] * (s - self.table.s0[i])
        if side == "max":
            return np.maximum(np.abs(self.curvature(s, "left")), np.abs(self.curvature(s, "right")))
        raise PathError(f"side: must be 'left', 'right' or 'max', got {fmt(side)}")

    def dcurvature(self, s, side: str = "right"):
        """``dkappa/ds`` [1/m^2] (0 on lines and arcs); at a knot ``side`` picks the segment."""
        return self.table.kappa1[self.segment_index(s, side)]

    @property
    def end_pose(self) -> tuple[float, float, float]:
        """Pose at the end of the path (after a final turn)."""
        return self._end

    def sample(self, n: int = 400):
        """``(s, x, y, theta)`` at ``n`` points including every knot (for plots)."""
        s = np.union1d(np.linspace(0.0, self.length, n), self.knots)
        return (s, *self.pose(s))

    def stretches(self):
        """The path cut at its turns: a list of ``("move", s0, Path)`` and ``("turn", s0, angle)`` items.

        Each moving stretch is a path of its own (start pose included); ``s0`` is
        where it starts on this path [m].
        """
        out, run, run_s0 = [], [], 0.0
        tb = self.table
        for i, seg in enumerate(self.segments):
            if seg.length > 0:
                if not run:
                    run_s0 = float(self.knots[i])
                    start = (float(tb.x0[i]), float(tb.y0[i]), float(tb.th0[i]))
                run.append(seg)
                continue
            if run:
                out.append(("move", run_s0, Path(start, run)))
                run = []
            out.append(("turn", float(self.knots[i]), float(seg.spin)))
        if run:
            out.append(("move", run_s0, Path(start, run)))
        return out

    # -------------------------------------------------------------- data
    def to_dict(self) -> dict:
        """The YAML form (degrees)."""
        x, y, th = self.start
        return {"start": [x, y, math.degrees(th)], "segments": [seg.to_dict() for seg in self.segments]}

    @classmethod
    def from_dict(cls, data, where: str = "path") -> Path:
        """Build a path from its YAML form; errors name the field path below ``where`` (``""``: the top)."""
        if not isinstance(data, dict):
            raise PathError(f"{where or 'path'}: must be a mapping with 'start' and 'segments', got {fmt(data)}")
        unknown = set(data) - {"start", "segments", "smooth"}
        if unknown:
            raise PathError(
                f"{_at(where, sorted(map(str, unknown))[0])}: unknown key (expected 'start', 'segments', 'smooth')"
            )
        if "start" not in data:
            raise PathError(f"{_at(where, 'start')}: missing (expected [x, y, heading_deg])")
        if "segments" not in data:
            raise PathError(f"{_at(where, 'segments')}: missing (expected a list of line/arc/clothoid/turn entries)")
        start = data["start"]
        if not isinstance(start, (list, tuple)) or len(start) != 3:
            raise PathError(f"{_at(where, 'start')}: must be [x, y, heading_deg], got {fmt(start)}")
        vals = [_finite_number(f"{_at(where, 'start')}[{j}]", v) for j, v in enumerate(start)]
        segs_in = data["segments"]
        if not isinstance(segs_in, list) or not segs_in:
            raise PathError(f"{_at(where, 'segments')}: must be a non-empty list, got {fmt(segs_in)}")
        segs = [segment_from_dict(f"{_at(where, 'segments')}[{i}]", item) for i, item in enumerate(segs_in)]
        try:
            path = cls((vals[0], vals[1], math.radians(vals[2])), segs)
            if "smooth" in data:
                path = smooth_junctions(path, data["smooth"])
        except PathError as exc:
            raise PathError(f"{_at(where, str(exc))}") from None
        return path

    def __repr__(self) -> str:
        return f"Path(length={self.length:.4g} m, segments={len(self.segments)})"


def load_path(file) -> Path:
    """Read a path YAML file; errors read ``file: field.path: message``.

    Parameters
    ----------
    file : str or os.PathLike
        The path file: ``start: [x, y, heading_deg]`` [m, m, deg], ``segments`` and an optional
        ``smooth`` clothoid length [m].

    Returns
    -------
    Path
        The path, smoothed by :func:`smooth_junctions` when the file asks for it.

    Raises
    ------
    PathError, FileFormatError
        One line naming the file, the field and the value.
    """
    from toolkit.yamlio import loads, read_text

    text = read_text(file, what="path file")
    fast = _read_canonical(text)
    if fast is not None:
        return fast
    data = loads(text, source=str(file))
    try:
        return Path.from_dict(data, where="")
    except PathError as exc:
        raise PathError(f"{file}: {exc}") from None


# The canonical layout of a path file, one entry a line, as `cftc schema path` prints it. Numbers are the
# decimal forms that the YAML loader reads as the same float (no leading zeros: 010 is octal in YAML 1.1).
_NUM = r"[-+]?(?:(?:0|[1-9][0-9]*)(?:\.[0-9]*)?(?:[eE][-+]?[0-9]+)?|\.[0-9]+(?:[eE][-+]?[0-9]+)?)"
_END = r" *(?:#.*)?$"
_LINE_RE = re.compile(rf"( *)- +line: +({_NUM}){_END}")
_ARC_RE = re.compile(rf"( *)- +arc: +\{{ *radius: +({_NUM}) *, *angle: +({_NUM}) *\}}{_END}")
_START_RE = re.compile(rf"start: +\[ *({_NUM}) *, *({_NUM}) *, *({_NUM}) *\]{_END}")
_SEGMENTS_RE = re.compile(rf"segments:{_END}")
_BLANK_RE = re.compile(r" *(?:#.*)?$")


def _read_canonical(text: str):
    """A path in the canonical layout, read line by line with NumPy validation; None for anything else.

    A 10 MB path file holds about 400 000 segments; building YAML nodes and then one dict per segment
    took most of the 50-72 s the loader needed. This reader accepts only lines whose YAML meaning is
    certain (a ``start`` flow list, ``segments:``, ``- line: L``, ``- arc: {radius: R, angle: A}``,
    comments); any other line, or an invalid value, returns None and the YAML loader (which words the
    errors) reads the file instead, so both readers give the same path.
    """
    start = None
    seen_segments = False
    kinds, a_vals, b_vals = [], [], []
    indent = None
    line_m, arc_m = _LINE_RE.match, _ARC_RE.match
    for raw in text.splitlines():
        m = line_m(raw)
        if m is not None:
            kinds.append(0)
            a_vals.append(m.group(2))
            b_vals.append("0")
        else:
            m = arc_m(raw)
            if m is not None:
                kinds.append(1)
                a_vals.append(m.group(2))
                b_vals.append(m.group(3))
            else:
                if _BLANK_RE.match(raw):
                    continue
                ms = _START_RE.match(raw)
                if ms is not None and start is None:
                    start = tuple(float(v) for v in ms.groups())
                    continue
                if _SEGMENTS_RE.match(raw) and not seen_segments and not kinds:
                    seen_segments = True
                    continue
                return None
        if not seen_segments or (indent is not None and len(m.group(1)) != indent):
            return None
        indent = len(m.group(1))
    if start is None or not kinds or not all(math.isfinite(v) for v in start):
        return None
    kind = np.array(kinds, dtype=np.int8)
    a = np.array([float(v) for v in a_vals])
    b = np.array([float(v) for v in b_vals])
    is_arc = kind == 1
    with np.errstate(over="ignore", invalid="ignore"):
        ok = np.isfinite(a) & (a > 0) & np.isfinite(b) & (~is_arc | (b != 0))
        if not ok.all():
            return None
        angle = np.radians(b)
        lengths = np.where(is_arc, a * np.abs(angle), a)
        kappa = np.where(is_arc, np.copysign(1.0 / a, angle), 0.0)
    arcs = zip(is_arc.tolist(), a.tolist(), angle.tolist())
    segs = [Arc(r, th, laps=True) if arc else Line(r) for arc, r, th in arcs]  # a file: degrees, any laps
    path = Path.__new__(Path)
    try:
        path._build((start[0], start[1], math.radians(start[2])), tuple(segs), lengths, kappa)
    except PathError:
        return None  # out of scale: the YAML reader words the error with its field
    return path


def _at(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def smooth_junctions(path: Path, length: float) -> Path:
    """The path with a clothoid of ``length`` [m] at every junction where the curvature jumps.

    Each neighbour gives up ``length / 2`` at the junction and the clothoid runs
    linearly from one curvature to the other, so the heading turned is kept
    exactly (``length (kappa_a + kappa_b) / 2`` = what the two halves turned);
    the position shifts by ``O(length^2 |kappa_b - kappa_a|)``. Junctions next
    to a turn on the spot are left as they are: the robot is at rest there, so
    ``omega_ref = kappa v_ref = 0`` is continuous already.

    Parameters
    ----------
    path : Path
        The path to smooth.
    length : float
        Length of each inserted clothoid [m], > 0.

    Returns
    -------
    Path
        A new path from the same start pose; ``path`` is unchanged.

    Raises
    ------
    PathError
        ``length`` not positive, or a segment too short to give up its share.
    """
    if (
        isinstance(length, bool)
        or not isinstance(length, (int, float))
        or not (abs(length) < 1e300 and math.isfinite(length) and length > 0)
    ):
        raise PathError(f"smooth: clothoid length must be > 0, got {fmt(length)}")
    segs = list(path.segments)
    m = len(segs)
    cut = [[0.0, 0.0] for _ in range(m)]
    joins = []
    for i in range(m - 1):
        a, b = segs[i], segs[i + 1]
        if a.length == 0 or b.length == 0:
            continue
        ka, kb = float(a.curvature(a.length)), float(b.curvature(0.0))
        if ka != kb:
            joins.append((i, ka, kb))
            cut[i][1] += 0.5 * length
            cut[i + 1][0] += 0.5 * length
    for i, (h, t) in enumerate(cut):
        if h + t > 0 and segs[i].length <= h + t:
            raise PathError(
                f"segments[{i}]: length {segs[i].length:.4g} m is too short for clothoids of "
                f"{length:g} m at its junctions (needs > {h + t:.4g} m)"
            )
    trimmed = [seg.trimmed(*cut[i]) if cut[i] != [0.0, 0.0] else seg for i, seg in enumerate(segs)]
    left = {i for i, _, _ in joins}
    out = []
    for i, seg in enumerate(trimmed):
        out.append(seg)
        if i in left:  # from the curvature where the trimmed neighbours now end and start
            nxt = trimmed[i + 1]
            out.append(Clothoid(float(length), float(seg.curvature(seg.length)), float(nxt.curvature(0.0))))
    return Path(path.start, out)


# ------------------------------------------------------------------ helpers
#: Largest coordinate and total length of a path [m], and largest |curvature| [1/m] (smallest radius 1 um):
#: beyond them the float arithmetic of poses, profiles and the sampled loop overflows or keeps no digit of
#: the geometry (a radius of 1e-300 m turns into curvatures of 1e300, a length of 1e308 m overflows the sum).
MAX_COORDINATE = 1e6
MAX_CURVATURE = 1e6
#: Largest turn on the spot or heading [rad] (about 160 000 laps).
MAX_ANGLE = 1e6


def _check_scale(start, lengths, kappa0, kappa1, spin):
    """Refuse a path whose sizes leave the range where its arithmetic holds, naming the first offender."""
    for name, v, lim in (
        ("x", start[0], MAX_COORDINATE),
        ("y", start[1], MAX_COORDINATE),
        ("heading", start[2], MAX_ANGLE),
    ):
        if abs(v) > lim:
            raise PathError(f"start: {name} must be within +-{lim:g}, got {fmt(v)}")
    lengths = np.asarray(lengths, float)
    k0 = np.abs(np.asarray(kappa0, float))
    k1 = np.abs(np.asarray(kappa1, float)) * lengths
    total = np.cumsum(lengths)
    for what, bad, lim, unit in (
        ("the path is longer than", total > MAX_COORDINATE, MAX_COORDINATE, "m"),
        (
            "|curvature| exceeds",
            (k0 > MAX_CURVATURE) | (k0 + k1 > MAX_CURVATURE),
            MAX_CURVATURE,
            "1/m (a radius below 1e-06 m)",
        ),
        ("the turn exceeds", np.abs(np.asarray(spin, float)) > MAX_ANGLE, MAX_ANGLE, "rad"),
    ):
        if np.any(bad):
            i = int(np.argmax(bad))
            raise PathError(f"segments[{i}]: {what} {lim:g} {unit} (sizes where the float arithmetic holds)")
    if not np.all(np.isfinite(total)):  # pragma: no cover - excluded by the bounds above
        raise PathError("segments: the total length is not finite")


def _finite_number(field, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise PathError(f"{field}: must be a number, got {fmt(v)}")
    if isinstance(v, int) and abs(v) > 10**300 or not math.isfinite(v):  # float(10**400) would raise
        raise PathError(f"{field}: must be finite, got {fmt(v)}")
    return float(v)
