"""Paths of lines and circular arcs, parameterised by arc length ``s``.

A path starts at a pose and chains segments with a continuous heading; the
curvature is piecewise constant and jumps at the knots between segments
(which is why ``omega_ref = kappa(s) v_ref`` is discontinuous there, the
situation the paper's advantage (iv) covers).

YAML format (heading and arc angles in degrees, lengths in metres)::

    start: [0.0, 0.0, 0.0]            # x [m], y [m], heading [deg]
    segments:
      - line: 0.5                     # length [m]
      - arc: {radius: 0.2, angle: 90} # angle [deg], positive turns left
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .errors import PathError, fmt
from .ops import NUMPY

__all__ = ["Line", "Arc", "Path", "load_path"]


@dataclass(frozen=True)
class Line:
    """A straight segment of length ``length`` [m]."""

    length: float

    @property
    def curvature(self) -> float:
        return 0.0

    def to_dict(self) -> dict:
        return {"line": self.length}


@dataclass(frozen=True)
class Arc:
    """A circular arc of radius ``radius`` [m] turning by ``angle`` [rad] (positive: left)."""

    radius: float
    angle: float

    @property
    def length(self) -> float:
        return self.radius * abs(self.angle)

    @property
    def curvature(self) -> float:
        return math.copysign(1.0 / self.radius, self.angle)

    def to_dict(self) -> dict:
        return {"arc": {"radius": self.radius, "angle": math.degrees(self.angle)}}


class Path:
    """A chain of :class:`Line` and :class:`Arc` segments from a start pose.

    Parameters
    ----------
    start : sequence of 3 floats
        ``(x, y, theta)`` [m, m, rad].
    segments : sequence of Line or Arc
        At least one segment, each of positive length.

    Attributes
    ----------
    length : float
        Total arc length [m].
    knots : ndarray, shape (m + 1,)
        Arc lengths of the segment boundaries, from 0 to ``length``.
    """

    def __init__(self, start: Sequence[float], segments: Sequence[Line | Arc]):
        if len(start) != 3:
            raise PathError(f"start: must be [x, y, heading], got {fmt(list(start))}")
        start = tuple(float(v) for v in start)
        if not all(math.isfinite(v) for v in start):
            raise PathError(f"start: must be finite, got {fmt(list(start))}")
        if len(segments) == 0:
            raise PathError("segments: must hold at least one segment, got []")
        for i, seg in enumerate(segments):
            _validate_segment(f"segments[{i}]", seg)
        self._build(start, segments)

    def _build(self, start, segments, lengths=None, kappa=None):
        self.start = start
        self.segments = tuple(segments)
        if lengths is None:
            lengths = np.array([seg.length for seg in self.segments], dtype=float)
            kappa = np.array([seg.curvature for seg in self.segments], dtype=float)
        self._kappa = kappa
        self.knots = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self.knots[-1])
        # Start pose of every segment, accumulated with the exact chord formula. np.cumsum adds in
        # order, so this is the same sum as a loop over the segments, at NumPy speed (700 k segments
        # of a 10 MB path file took 6.5 s in a Python loop).
        self._x0, self._y0, self._th0, self._end = _accumulate(start, self._kappa, lengths)

    # -------------------------------------------------------------- geometry
    @property
    def curvatures(self) -> np.ndarray:
        """Curvature of each segment [1/m], shape (m,)."""
        return self._kappa.copy()

    def segment_index(self, s) -> np.ndarray:
        """Index of the segment holding ``s`` (right-continuous; the end is in the last)."""
        s = np.asarray(s, dtype=float)
        i = np.searchsorted(self.knots, s, side="right") - 1
        return np.clip(i, 0, len(self.segments) - 1)

    def pose(self, s):
        """Pose on the path at arc length ``s``.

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
        ds = s - self.knots[i]
        kappa = self._kappa[i]
        half = 0.5 * kappa * ds
        chord = ds * NUMPY.sinc(half)
        th0 = self._th0[i]
        return (
            self._x0[i] + chord * np.cos(th0 + half),
            self._y0[i] + chord * np.sin(th0 + half),
            th0 + kappa * ds,
        )

    def curvature(self, s, side: str = "right"):
        """Curvature ``kappa(s)`` [1/m]; at a knot ``side`` picks the segment after or before."""
        s = np.asarray(s, dtype=float)
        if side == "right":
            return self._kappa[self.segment_index(s)]
        if side == "left":
            i = np.searchsorted(self.knots, s, side="left") - 1
            return self._kappa[np.clip(i, 0, len(self.segments) - 1)]
        if side == "max":
            return np.maximum(np.abs(self.curvature(s, "left")), np.abs(self.curvature(s, "right")))
        raise PathError(f"side: must be 'left', 'right' or 'max', got {side!r}")

    @property
    def end_pose(self) -> tuple[float, float, float]:
        """Pose at the end of the path."""
        return self._end

    def sample(self, n: int = 400):
        """``(s, x, y, theta)`` at ``n`` points including every knot (for plots)."""
        s = np.union1d(np.linspace(0.0, self.length, n), self.knots)
        return (s, *self.pose(s))

    # -------------------------------------------------------------- data
    def to_dict(self) -> dict:
        """The YAML form (degrees)."""
        x, y, th = self.start
        return {"start": [x, y, math.degrees(th)], "segments": [seg.to_dict() for seg in self.segments]}

    @classmethod
    def from_dict(cls, data, where: str = "path") -> "Path":
        """Build a path from its YAML form; errors name the field path below ``where`` (``""``: the top)."""
        if not isinstance(data, dict):
            raise PathError(f"{where or 'path'}: must be a mapping with 'start' and 'segments', got {fmt(data)}")
        unknown = set(data) - {"start", "segments"}
        if unknown:
            raise PathError(f"{_at(where, sorted(map(str, unknown))[0])}: unknown key (expected 'start', 'segments')")
        if "start" not in data:
            raise PathError(f"{_at(where, 'start')}: missing (expected [x, y, heading_deg])")
        if "segments" not in data:
            raise PathError(f"{_at(where, 'segments')}: missing (expected a list of line/arc entries)")
        start = data["start"]
        if not isinstance(start, (list, tuple)) or len(start) != 3:
            raise PathError(f"{_at(where, 'start')}: must be [x, y, heading_deg], got {fmt(start)}")
        vals = []
        for j, v in enumerate(start):
            vals.append(_finite_number(f"{_at(where, 'start')}[{j}]", v))
        segs_in = data["segments"]
        if not isinstance(segs_in, list) or not segs_in:
            raise PathError(f"{_at(where, 'segments')}: must be a non-empty list, got {fmt(segs_in)}")
        segs = _segments_from_list(_at(where, "segments"), segs_in)
        path = cls.__new__(cls)  # the segments were validated while they were read
        path._build((vals[0], vals[1], math.radians(vals[2])), segs)
        return path

    def __repr__(self) -> str:
        return f"Path(length={self.length:.4g} m, segments={len(self.segments)})"


def load_path(file) -> Path:
    """Read a path YAML file; errors read ``file: field.path: message``."""
    from .yamlio import loads, read_text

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
_BLANK_RE = re.compile(rf" *(?:#.*)?$")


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
    segs = [Arc(r, th) if arc else Line(r) for arc, r, th in zip(is_arc.tolist(), a.tolist(), angle.tolist())]
    path = Path.__new__(Path)
    path._build((start[0], start[1], math.radians(start[2])), segs, lengths, kappa)
    return path


def _at(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def _accumulate(start, kappa, lengths):
    """Start pose of each segment and the end pose, by the chord formula, summed in segment order."""
    half = 0.5 * kappa * lengths
    chord = lengths * NUMPY.sinc(half)
    th = np.cumsum(np.concatenate([[start[2]], kappa * lengths]))
    x = np.cumsum(np.concatenate([[start[0]], chord * np.cos(th[:-1] + half)]))
    y = np.cumsum(np.concatenate([[start[1]], chord * np.sin(th[:-1] + half)]))
    return x[:-1].copy(), y[:-1].copy(), th[:-1].copy(), (float(x[-1]), float(y[-1]), float(th[-1]))


def _segments_from_list(field, items) -> list:
    """Segments from their YAML form; the common shapes are read without per-item function calls."""
    out = []
    append = out.append
    fin = math.isfinite
    for i, item in enumerate(items):
        if type(item) is dict and len(item) == 1:
            val = item.get("line")
            if type(val) in (float, int) and fin(val) and val > 0:
                append(Line(float(val)))
                continue
            val = item.get("arc")
            if type(val) is dict and len(val) == 2:
                r, a = val.get("radius"), val.get("angle")
                if type(r) in (float, int) and type(a) in (float, int) and fin(r) and fin(a) and r > 0 and a != 0:
                    append(Arc(float(r), math.radians(a)))
                    continue
        append(_segment_from_dict(f"{field}[{i}]", item))  # the slow path words the error, or builds it
    return out


# ------------------------------------------------------------------ helpers
def _finite_number(field, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise PathError(f"{field}: must be a number, got {fmt(v)}")
    if not math.isfinite(v):
        raise PathError(f"{field}: must be finite, got {fmt(v)}")
    return float(v)


def _validate_segment(field, seg):
    if isinstance(seg, Line):
        if not (isinstance(seg.length, (int, float)) and math.isfinite(seg.length) and seg.length > 0):
            raise PathError(f"{field}.line: length must be > 0, got {fmt(seg.length)}")
    elif isinstance(seg, Arc):
        if not (math.isfinite(seg.radius) and seg.radius > 0):
            raise PathError(f"{field}.arc.radius: must be > 0, got {fmt(seg.radius)}")
        if not (math.isfinite(seg.angle) and seg.angle != 0):
            raise PathError(f"{field}.arc.angle: must be nonzero, got {fmt(math.degrees(seg.angle))}")
    else:
        raise PathError(f"{field}: must be a Line or an Arc, got {fmt(seg)}")


def _segment_from_dict(field, item) -> Line | Arc:
    if not isinstance(item, dict) or len(item) != 1:
        raise PathError(f"{field}: must be one of {{line: L}} or {{arc: {{radius: R, angle: A}}}}, got {fmt(item)}")
    ((kind, val),) = item.items()
    if kind == "line":
        length = _finite_number(f"{field}.line", val)
        seg = Line(length)
    elif kind == "arc":
        if not isinstance(val, dict):
            raise PathError(f"{field}.arc: must be {{radius: R, angle: A}}, got {fmt(val)}")
        unknown = set(val) - {"radius", "angle"}
        if unknown:
            raise PathError(f"{field}.arc.{sorted(unknown)[0]}: unknown key (expected radius, angle)")
        for key in ("radius", "angle"):
            if key not in val:
                raise PathError(f"{field}.arc.{key}: missing")
        seg = Arc(_finite_number(f"{field}.arc.radius", val["radius"]),
                  math.radians(_finite_number(f"{field}.arc.angle", val["angle"])))
    else:
        raise PathError(f"{field}.{kind}: unknown segment kind (expected 'line' or 'arc')")
    _validate_segment(field, seg)
    return seg
