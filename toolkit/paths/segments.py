"""Path segments behind one protocol: lines, circular arcs, clothoids and turns on the spot.

Every segment has a curvature affine in its arc length ``s``,
``kappa(s) = kappa0 + kappa1 s`` (line: 0, arc: +-1/R, clothoid: linear), and a
``spin``: the heading it turns on the spot (a turn; 0 for the others). Its pose
follows from one function, :func:`affine_curvature_pose`:

- ``kappa1 = 0`` (lines, arcs): the exact zero-order-hold step of the unicycle,
  :func:`toolkit.model.unicycle.zoh_step` with ``v = 1`` and ``omega = kappa`` over
  the "time" ``s`` -- the one chord closed form of the toolkit;
- ``kappa1 != 0`` (clothoids): Fresnel integrals (``scipy.special.fresnel``),
  with a composite Gauss-Legendre rule where the Fresnel form is ill
  conditioned (the curvature's zero far outside the segment).

A turn has length 0; its pose (at its only ``s = 0``) is the pose after the
rotation, so a path's pose is right-continuous in ``s`` across a turn, as its
curvature is across a knot. The rotation itself is timed by the profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from toolkit.errors import PathError, fmt
from toolkit.model.unicycle import zoh_step

__all__ = ["Segment", "Line", "Arc", "Clothoid", "Turn", "affine_curvature_pose", "segment_from_dict", "KINDS"]


@runtime_checkable
class Segment(Protocol):
    """What a path needs of a segment (all lengths in metres, angles in radians)."""

    @property
    def length(self) -> float:
        """Arc length [m] (0 for a turn on the spot)."""

    @property
    def spin(self) -> float:
        """Heading turned on the spot at the start of the segment [rad] (0 unless a turn)."""

    @property
    def curvature_coefficients(self) -> tuple[float, float]:
        """``(kappa0, kappa1)`` of ``kappa(s) = kappa0 + kappa1 s`` [1/m, 1/m^2]."""

    def pose(self, x0, y0, th0, s):
        """Pose at arc length ``s`` from the start pose ``(x0, y0, th0)`` (after the spin)."""

    def curvature(self, s):
        """``kappa(s)`` [1/m]."""

    def dcurvature(self, s):
        """``dkappa/ds`` [1/m^2]."""

    def end_pose(self, x0, y0, th0) -> tuple[float, float, float]:
        """Pose at the end of the segment."""

    def trimmed(self, head: float, tail: float) -> Segment:
        """The same segment without its first ``head`` and last ``tail`` metres."""

    def check(self, field: str) -> None:
        """Raise :class:`PathError` naming ``field`` if the parameters are not admissible."""

    def to_dict(self) -> dict:
        """The YAML form (degrees)."""


# ------------------------------------------------------------------ the closed form
_EPS = np.finfo(float).eps
# Nodes of the Gauss-Legendre rule used where the Fresnel form loses precision (16 points per panel:
# with at most 0.5 rad of phase per panel its error is far below 1e-16 relative).
_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)


def _fresnel_local(k0, k1, s):
    """Displacement ``(X, Y)`` of ``int_0^s exp(i (k0 u + k1 u^2 / 2)) du`` for ``k1 != 0`` (Fresnel form)."""
    from scipy.special import fresnel

    sg = np.sign(k1)
    k = np.abs(k1)
    c0 = sg * k0  # mirror so that the curvature grows: kappa -> -kappa flips Y
    a = np.sqrt(k / np.pi)
    s0 = c0 / k
    S0, C0 = fresnel(a * s0)
    S1, C1 = fresnel(a * (s + s0))
    phi0 = 0.5 * c0 * s0  # theta(u) = (pi/2) z^2 - phi0 with z = a (u + s0)
    dC, dS = C1 - C0, S1 - S0
    cp, sp = np.cos(phi0), np.sin(phi0)
    return (cp * dC + sp * dS) / a, sg * (cp * dS - sp * dC) / a


def _fresnel_error(k0, k1, s):
    """Round-off estimate of the Fresnel form [m]: the phases reach ``(pi/2) z^2`` and are scaled by ``1/a``."""
    k = np.abs(k1)
    a = np.sqrt(k / np.pi)
    s0 = np.sign(k1) * k0 / k
    z = np.maximum(np.abs(a * s0), np.abs(a * (s + s0)))
    return 8 * _EPS * (1.0 + 0.5 * np.pi * z * z) / a


def _quadrature_local(k0, k1, s):
    """The same displacement by composite Gauss-Legendre (one row at a time)."""
    X, Y = np.empty_like(s), np.empty_like(s)
    for j in range(s.size):
        sj, a0, a1 = float(s.flat[j]), float(k0.flat[j]), float(k1.flat[j])
        turn = abs(a0) * abs(sj) + 0.5 * abs(a1) * sj * sj
        m = int(min(4096, math.ceil(turn / 0.5) + 1))
        edges = np.linspace(0.0, sj, m + 1)
        mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
        u = (mid[:, None] + half[:, None] * _GL_X[None, :]).ravel()
        wts = (half[:, None] * _GL_W[None, :]).ravel()
        ph = a0 * u + 0.5 * a1 * u * u
        X.flat[j], Y.flat[j] = float(np.dot(wts, np.cos(ph))), float(np.dot(wts, np.sin(ph)))
    return X, Y


def affine_curvature_pose(x0, y0, th0, kappa0, kappa1, s):
    """Pose after arc length ``s`` along a curve of curvature ``kappa0 + kappa1 u``, from ``(x0, y0, th0)``.

    Parameters
    ----------
    x0, y0, th0 : array_like
        Start pose [m, m, rad], broadcast together with the rest.
    kappa0, kappa1 : array_like
        Curvature at the start [1/m] and its derivative [1/m^2].
    s : array_like
        Arc length from the start [m].

    Returns
    -------
    tuple of ndarray
        ``(x, y, theta)`` (theta not wrapped). Rows with ``kappa1 = 0`` use the exact ZOH
        step of the unicycle (:func:`toolkit.model.unicycle.zoh_step`, ``v = 1``, ``omega = kappa0``,
        ``T = s``); the others Fresnel integrals, or Gauss-Legendre where those are ill conditioned.
    """
    k1 = np.asarray(kappa1, dtype=float)
    x, y, th = zoh_step(x0, y0, th0, 1.0, kappa0, s)
    if not k1.any():  # lines and arcs only: the hot path of the fleet loop
        return x, y, th
    x0, y0, th0, k0, k1, s = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x0, y0, th0, kappa0, k1, s)))
    x, y, th = (np.array(np.broadcast_to(v, s.shape), dtype=float) for v in (x, y, th))
    cl = np.flatnonzero(k1 != 0)
    if cl.size:
        a0, a1, sc = k0.flat[cl], k1.flat[cl], s.flat[cl]
        with np.errstate(all="ignore"):
            X, Y = _fresnel_local(a0, a1, sc)
            bad = ~(_fresnel_error(a0, a1, sc) <= 1e-14 * np.maximum(1.0, np.abs(sc)))
        if bad.any():
            X[bad], Y[bad] = _quadrature_local(a0[bad], a1[bad], sc[bad])
        t0 = th0.flat[cl]
        c, sn = np.cos(t0), np.sin(t0)
        x.flat[cl] = x0.flat[cl] + c * X - sn * Y
        y.flat[cl] = y0.flat[cl] + sn * X + c * Y
        th.flat[cl] = t0 + a0 * sc + 0.5 * a1 * sc * sc
    return x, y, th


# ------------------------------------------------------------------ the segments
class _Affine:
    """Pose, curvature and end pose of a segment from its curvature coefficients."""

    @property
    def spin(self) -> float:
        return 0.0

    def pose(self, x0, y0, th0, s):
        k0, k1 = self.curvature_coefficients
        return affine_curvature_pose(x0, y0, np.asarray(th0, dtype=float) + self.spin, k0, k1, s)

    def curvature(self, s):
        k0, k1 = self.curvature_coefficients
        return k0 + k1 * np.asarray(s, dtype=float)

    def dcurvature(self, s):
        return np.full_like(np.asarray(s, dtype=float), self.curvature_coefficients[1])

    def end_pose(self, x0, y0, th0):
        x, y, th = self.pose(x0, y0, th0, self.length)
        return float(x), float(y), float(th)


def _positive(field, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (abs(v) < 1e300 and math.isfinite(v) and v > 0):
        raise PathError(f"{field}: must be > 0, got {fmt(v)}")


def _finite(field, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise PathError(f"{field}: must be a number, got {fmt(v)}")
    if isinstance(v, int) and abs(v) > 10**300 or not math.isfinite(v):  # float(10**400) would raise
        raise PathError(f"{field}: must be finite, got {fmt(v)}")
    return float(v)


def _mapping(field, val, keys):
    if not isinstance(val, dict):
        raise PathError(f"{field}: must be a mapping with {', '.join(keys)}, got {fmt(val)}")
    unknown = set(val) - set(keys)
    if unknown:
        raise PathError(f"{field}.{sorted(unknown)[0]}: unknown key (expected {', '.join(keys)})")
    for key in keys:
        if key not in val:
            raise PathError(f"{field}.{key}: missing")
    return val


@dataclass(frozen=True)
class Line(_Affine):
    """A straight segment of length ``length`` [m].

    Parameters
    ----------
    length : float
        Length [m], > 0 (checked by :meth:`check`).
    """

    length: float

    @property
    def curvature_coefficients(self):
        return 0.0, 0.0

    def trimmed(self, head, tail):
        return Line(self.length - head - tail)

    def check(self, field):
        if not (isinstance(self.length, (int, float)) and math.isfinite(self.length) and self.length > 0):
            raise PathError(f"{field}.line: length must be > 0, got {fmt(self.length)}")

    def to_dict(self):
        return {"line": self.length}

    @classmethod
    def from_spec(cls, field, val):
        return cls(_finite(f"{field}.line", val))


@dataclass(frozen=True)
class Arc(_Affine):
    """A circular arc of radius ``radius`` [m] turning by ``angle`` [rad] (positive: left).

    The angle is in radians (a path file gives it in degrees): ``Arc(0.2, math.radians(90))``.
    ``|angle| > 2 pi`` is refused, since it is almost always degrees given as radians; an arc of
    several laps says so with ``laps=True``.

    Parameters
    ----------
    radius : float
        Radius [m], > 0 (checked by :meth:`check`).
    angle : float
        Heading turned [rad], nonzero; positive turns left. Its length is ``radius |angle|`` [m].
    laps : bool, keyword-only
        Accept ``|angle| > 2 pi`` (several laps); without it such an angle raises :class:`PathError`.
    """

    radius: float
    angle: float
    laps: bool = field(default=False, kw_only=True, repr=False, compare=False)

    def __post_init__(self):
        a = self.angle
        if (
            not self.laps
            and isinstance(a, (int, float))
            and not isinstance(a, bool)
            and abs(a) > 2 * math.pi * (1 + 1e-12)
        ):
            raise PathError(
                f"Arc: angle is in radians, |angle| <= 2 pi; got {fmt(a)} "
                f"(degrees? use math.radians({fmt(a)}) = {math.radians(a):.6g}; several laps: laps=True)"
            )

    def __repr__(self) -> str:
        return f"Arc(radius={self.radius:g} m, angle={self.angle:.6g} rad = {math.degrees(self.angle):.6g} deg)"

    @property
    def length(self) -> float:
        return self.radius * abs(self.angle)

    @property
    def curvature_coefficients(self):
        return math.copysign(1.0 / self.radius, self.angle), 0.0

    def trimmed(self, head, tail):
        return Arc(self.radius, math.copysign((self.length - head - tail) / self.radius, self.angle), laps=self.laps)

    def check(self, field):
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise PathError(f"{field}.arc.radius: must be > 0, got {fmt(self.radius)}")
        if not (math.isfinite(self.angle) and self.angle != 0):
            raise PathError(f"{field}.arc.angle: must be nonzero, got {fmt(math.degrees(self.angle))}")

    def to_dict(self):
        return {"arc": {"radius": self.radius, "angle": math.degrees(self.angle)}}

    @classmethod
    def from_spec(cls, field, val):
        val = _mapping(f"{field}.arc", val, ("radius", "angle"))
        angle = math.radians(_finite(f"{field}.arc.angle", val["angle"]))  # degrees in a file, any number of laps
        return cls(_finite(f"{field}.arc.radius", val["radius"]), angle, laps=True)


@dataclass(frozen=True)
class Clothoid(_Affine):
    """A clothoid (Euler spiral) of length ``length`` [m].

    Its curvature runs linearly from ``kappa_start`` to ``kappa_end`` [1/m].

    Parameters
    ----------
    length : float
        Arc length [m], > 0 (checked by :meth:`check`).
    kappa_start : float
        Curvature at the start [1/m] (positive: turning left).
    kappa_end : float
        Curvature at the end [1/m]; the slope is ``(kappa_end - kappa_start) / length`` [1/m^2].
    """

    length: float
    kappa_start: float
    kappa_end: float

    @property
    def curvature_coefficients(self):
        return self.kappa_start, (self.kappa_end - self.kappa_start) / self.length

    def trimmed(self, head, tail):
        return Clothoid(
            self.length - head - tail, float(self.curvature(head)), float(self.curvature(self.length - tail))
        )

    def check(self, field):
        if not (math.isfinite(self.length) and self.length > 0):
            raise PathError(f"{field}.clothoid.length: must be > 0, got {fmt(self.length)}")
        for j, k in enumerate((self.kappa_start, self.kappa_end)):
            if not math.isfinite(k):
                raise PathError(f"{field}.clothoid.curvature[{j}]: must be finite, got {fmt(k)}")

    def to_dict(self):
        return {"clothoid": {"length": self.length, "curvature": [self.kappa_start, self.kappa_end]}}

    @classmethod
    def from_spec(cls, field, val):
        val = _mapping(f"{field}.clothoid", val, ("length", "curvature"))
        k = val["curvature"]
        if not isinstance(k, (list, tuple)) or len(k) != 2:
            raise PathError(f"{field}.clothoid.curvature: must be [kappa_start, kappa_end] in 1/m, got {fmt(k)}")
        return cls(
            _finite(f"{field}.clothoid.length", val["length"]),
            *(_finite(f"{field}.clothoid.curvature[{j}]", v) for j, v in enumerate(k)),
        )


@dataclass(frozen=True)
class Turn(_Affine):
    """A rotation on the spot by ``angle`` [rad] (positive: left); no translation, length 0.

    Its pose is the pose after the rotation (right-continuous); the profile
    times the rotation with an ``omega_ref(t)`` ramp at ``v_ref = 0``.

    Parameters
    ----------
    angle : float
        Heading turned on the spot [rad], nonzero (checked by :meth:`check`); positive turns left.
    """

    angle: float

    @property
    def length(self) -> float:
        return 0.0

    @property
    def spin(self) -> float:
        return self.angle

    @property
    def curvature_coefficients(self):
        return 0.0, 0.0

    def trimmed(self, head, tail):
        return self

    def check(self, field):
        if not (math.isfinite(self.angle) and self.angle != 0):
            raise PathError(f"{field}.turn.angle: must be nonzero, got {fmt(math.degrees(self.angle))}")

    def __repr__(self) -> str:
        return f"Turn(angle={self.angle:.6g} rad = {math.degrees(self.angle):.6g} deg)"

    def to_dict(self):
        return {"turn": {"angle": math.degrees(self.angle)}}

    @classmethod
    def from_spec(cls, field, val):
        val = _mapping(f"{field}.turn", val, ("angle",))
        return cls(math.radians(_finite(f"{field}.turn.angle", val["angle"])))


#: YAML keys of the segment kinds.
KINDS = {"line": Line, "arc": Arc, "clothoid": Clothoid, "turn": Turn}


def segment_from_dict(field: str, item) -> Segment:
    """One segment from its YAML form; errors name ``field``.

    Parameters
    ----------
    field : str
        Where the entry sits in its file (e.g. ``"segments[3]"``), for the error messages.
    item : dict
        A one-key mapping: ``{line: L}``, ``{arc: {radius: R, angle: A}}``,
        ``{clothoid: {length: L, curvature: [k0, k1]}}`` or ``{turn: {angle: A}}``; lengths in
        metres, curvatures in 1/m, angles in degrees.

    Returns
    -------
    Segment
        A checked :class:`Line`, :class:`Arc`, :class:`Clothoid` or :class:`Turn` (angles in radians).

    Raises
    ------
    PathError
        Naming ``field`` and the offending key or value.
    """
    if not isinstance(item, dict) or len(item) != 1:
        raise PathError(
            f"{field}: must be one of {{line: L}}, {{arc: {{radius: R, angle: A}}}}, "
            f"{{clothoid: {{length: L, curvature: [k0, k1]}}}}, {{turn: {{angle: A}}}}; got {fmt(item)}"
        )
    ((kind, val),) = item.items()
    if kind not in KINDS:
        raise PathError(f"{field}.{kind}: unknown segment kind (expected one of {', '.join(KINDS)})")
    seg = KINDS[kind].from_spec(field, val)
    seg.check(field)
    return seg
