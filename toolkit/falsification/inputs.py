"""The uncertain inputs of a scenario: a box of offsets, timings, speeds and fault onsets, and a noise seed.

Every uncertain input is one coordinate of the unit cube ``z in [0, 1]^d``; :meth:`InputSpace.values` maps a
point of the cube to the physical values (an affine map per coordinate, so a uniform ``z`` is a uniform
input), and :meth:`InputSpace.apply` writes those values into a raw scenario mapping (what
:func:`toolkit.scenarios.schema.scenario_from_dict` validates), which is also the counterexample file.

A spec (YAML, or the mapping under ``uncertain:`` of a falsification file)::

    initial_pose: [0.03, 0.03, 15.0]    # half-widths of the box around each robot's offset [m, m, deg]
    robots: [E1, N4]                    # which robots are uncertain (default: every robot)
    start_time: 0.5                     # +- [s] on each robot's start_time (clipped at 0)
    speed_factor: [0.9, 1.1]            # factor on each robot's desired speeds (profile: constant or segments)
    fault_onset: [{robot: E1, fault: 0, range: [10.0, 20.0]}]   # the `at` of a declared fault [s]
    noise_seed: true                    # sensing noise: a fresh seed per simulation (needs `sensing`)
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from toolkit.errors import ParameterError, fmt

__all__ = ["Dimension", "FaultOnset", "InputSpace", "input_space_from_dict", "SEED_RANGE"]

#: Noise seeds are drawn from [0, SEED_RANGE).
SEED_RANGE = 2**31 - 1
_KEYS = ("initial_pose", "robots", "start_time", "speed_factor", "fault_onset", "noise_seed")


@dataclass(frozen=True)
class Dimension:
    """One uncertain input: ``value = lo + z (hi - lo)`` for ``z in [0, 1]``.

    Attributes
    ----------
    name : str
        ``E1.dx`` [m], ``E1.dy`` [m], ``E1.dtheta`` [deg], ``E1.start_time`` [s], ``E1.speed_factor`` [-],
        ``E1.fault0.at`` [s].
    robot : int
        Index of the robot in the scenario.
    kind : str
        ``dx``, ``dy``, ``dtheta``, ``start_time``, ``speed_factor`` or ``fault_at``.
    lo, hi : float
        The interval [unit of the kind]; for offsets and start times the change from the scenario's value.
    fault : int
        Index of the fault in the robot's ``faults`` list (``fault_at`` only).
    """

    name: str
    robot: int
    kind: str
    lo: float
    hi: float
    fault: int = -1


@dataclass(frozen=True)
class FaultOnset:
    """The onset ``at`` of fault ``fault`` of robot ``robot`` is uncertain within ``[lo, hi]`` [s].

    Attributes
    ----------
    robot : str
        The robot's name in the scenario.
    fault : int
        Index of the fault in that robot's ``faults`` list (0: the first).
    lo, hi : float
        The range of the onset time [s], ``0 <= lo < hi``, both finite.

    Raises
    ------
    ParameterError
        ``lo``, ``hi`` not finite or not ``0 <= lo < hi``.
    """

    robot: str
    fault: int
    lo: float
    hi: float

    def __post_init__(self):
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and 0 <= self.lo < self.hi):
            got = fmt([self.lo, self.hi])
            raise ParameterError(f"fault_onset.range: must be [lo, hi] with 0 <= lo < hi, got {got}")


@dataclass(frozen=True)
class InputSpace:
    """The uncertain inputs (all optional; at least one must be set).

    Attributes
    ----------
    initial_pose : tuple of 3 floats or None
        Half-widths ``(dx, dy, dtheta_deg)`` [m, m, deg] of the box around every uncertain robot's offset.
    robots : tuple of str or None
        The uncertain robots (None: every robot).
    start_time : float or None
        Half-width of the start-time jitter [s].
    speed_factor : tuple of 2 floats or None
        ``(lo, hi)`` of the factor on the desired speeds [-].
    fault_onset : tuple of FaultOnset
    noise_seed : bool
        Draw the sensing noise seed per simulation (not a coordinate of the cube).
    """

    initial_pose: tuple | None = None
    robots: tuple | None = None
    start_time: float | None = None
    speed_factor: tuple | None = None
    fault_onset: tuple = ()
    noise_seed: bool = False

    def __post_init__(self):
        if self.initial_pose is not None:
            if len(self.initial_pose) != 3:
                raise ParameterError(f"initial_pose: must be [dx, dy, dtheta_deg], got {fmt(self.initial_pose)}")
            for k, (lbl, v) in enumerate(zip(("dx", "dy", "dtheta_deg"), self.initial_pose)):
                if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                    raise ParameterError(f"initial_pose[{k}] ({lbl}): must be a number >= 0, got {fmt(v)}")
            if not any(self.initial_pose):
                raise ParameterError(f"initial_pose: at least one half-width must be > 0, got {fmt(self.initial_pose)}")
        if self.start_time is not None and not (math.isfinite(self.start_time) and self.start_time > 0):
            raise ParameterError(f"start_time: must be a jitter > 0 [s], got {fmt(self.start_time)}")
        if self.speed_factor is not None:
            sf = self.speed_factor
            if len(sf) != 2 or not (0 < sf[0] < sf[1] and math.isfinite(sf[1])):
                raise ParameterError(f"speed_factor: must be [lo, hi] with 0 < lo < hi, got {fmt(sf)}")
        if not (self.initial_pose or self.start_time or self.speed_factor or self.fault_onset or self.noise_seed):
            raise ParameterError("uncertain: no uncertain input given (initial_pose, start_time, speed_factor, ...)")

    @property
    def changes_setup(self) -> bool:
        """Whether a sample changes more than the initial pose and the noise seed (a setup per sample)."""
        return bool(self.start_time or self.speed_factor or self.fault_onset)

    def dimensions(self, names) -> tuple:
        """The coordinates of the cube for a scenario whose robots are ``names`` (in file order)."""
        names = tuple(names)
        chosen = names if self.robots is None else self.robots
        for r in chosen:
            if r not in names:
                raise ParameterError(f"robots: no robot {r!r} in the scenario (robots: {', '.join(names)})")
        idx = [names.index(r) for r in chosen]
        dims = []
        if self.initial_pose is not None:
            for i in idx:
                for kind, h in zip(("dx", "dy", "dtheta"), self.initial_pose):
                    if h > 0:
                        dims.append(Dimension(f"{names[i]}.{kind}", i, kind, -float(h), float(h)))
        if self.start_time:
            h = float(self.start_time)
            dims += [Dimension(f"{names[i]}.start_time", i, "start_time", -h, h) for i in idx]
        if self.speed_factor:
            lo, hi = (float(v) for v in self.speed_factor)
            dims += [Dimension(f"{names[i]}.speed_factor", i, "speed_factor", lo, hi) for i in idx]
        for f in self.fault_onset:
            if f.robot not in names:
                raise ParameterError(f"fault_onset.robot: no robot {f.robot!r} in the scenario")
            i = names.index(f.robot)
            dims.append(Dimension(f"{f.robot}.fault{f.fault}.at", i, "fault_at", f.lo, f.hi, f.fault))
        return tuple(dims)

    @staticmethod
    def values(dims, z) -> np.ndarray:
        """Physical values of the points ``z`` of the unit cube, shape (m, d) -> (m, d)."""
        z = np.clip(np.asarray(z, dtype=float), 0.0, 1.0)
        lo = np.array([d.lo for d in dims])
        hi = np.array([d.hi for d in dims])
        return lo + z * (hi - lo)

    @staticmethod
    def apply(raw: dict, dims, values, seed: int | None = None) -> dict:
        """A copy of the raw scenario mapping with the inputs set to ``values`` (shape (d,)).

        The offsets and start times are the scenario's plus the values; speeds are scaled; a fault's ``at`` is
        replaced. With ``seed``, ``sensing.seed`` is set. The floats are Python floats (exact in YAML).
        """
        out = copy.deepcopy(raw)
        robots = out["robots"]
        for d, v in zip(dims, values):
            item, v = robots[d.robot], float(v)
            if d.kind in ("dx", "dy", "dtheta"):
                off = [float(a) for a in item.get("offset", [0.0, 0.0, 0.0])]
                off[("dx", "dy", "dtheta").index(d.kind)] += v
                item["offset"] = off
            elif d.kind == "start_time":
                item["start_time"] = max(0.0, float(item.get("start_time", 0.0)) + v)
            elif d.kind == "speed_factor":
                item["profile"] = _scaled_profile(item.get("profile"), v, d.name)
            elif d.kind == "fault_at":
                faults = item.get("faults") or []
                if not 0 <= d.fault < len(faults):
                    raise ParameterError(f"fault_onset.fault: {d.name} has no fault {d.fault} (it has {len(faults)})")
                faults[d.fault]["at"] = v
        if seed is not None:
            sensing = out.get("sensing") if isinstance(out.get("sensing"), dict) else {}
            out["sensing"] = {**sensing, "seed": int(seed)}
        return out


def _scaled_profile(profile, factor, name):
    if not isinstance(profile, dict) or not ({"constant", "segments"} & set(profile)):
        raise ParameterError(f"speed_factor: {name} needs a `constant` or `segments` profile, got {fmt(profile)}")
    p = dict(profile)
    if "constant" in p:
        p["constant"] = float(p["constant"]) * factor
    else:
        p["segments"] = [float(v) * factor for v in p["segments"]]
    return p


def _pair(value, field):
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ParameterError(f"{field}: must be [lo, hi], got {fmt(value)}")
    return tuple(_num(v, f"{field}[{k}]") for k, v in enumerate(value))


def _num(value, field):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"{field}: must be a finite number, got {fmt(value)}")
    return float(value)


def input_space_from_dict(data, where: str = "uncertain") -> InputSpace:
    """Validate a spec mapping (see the module docstring); errors name ``where.field`` and the value.

    Parameters
    ----------
    data : dict
        The spec: ``initial_pose`` half-widths [m, m, deg], ``robots``, ``start_time`` jitter [s],
        ``speed_factor`` [lo, hi] [-], ``fault_onset`` (each ``{robot, fault, range: [lo, hi]}`` [s]),
        ``noise_seed`` (bool).
    where : str
        The field path of the mapping in its file, which starts every error message.

    Returns
    -------
    InputSpace
        The validated input space.

    Raises
    ------
    ParameterError
        Not a mapping, an unknown key, a bad value, or no uncertain input at all.
    """
    if not isinstance(data, dict):
        raise ParameterError(f"{where}: must be a mapping of uncertain inputs, got {fmt(data)}")
    for k in data:
        if k not in _KEYS:
            raise ParameterError(f"{where}.{k}: unknown key (allowed: {', '.join(_KEYS)})")
    kw = {}
    if "initial_pose" in data:
        ip = data["initial_pose"]
        if not isinstance(ip, (list, tuple)) or len(ip) != 3:
            raise ParameterError(f"{where}.initial_pose: must be [dx, dy, dtheta_deg], got {fmt(ip)}")
        kw["initial_pose"] = tuple(_num(v, f"{where}.initial_pose[{k}]") for k, v in enumerate(ip))
    if "robots" in data:
        rb = data["robots"]
        if not isinstance(rb, list) or not rb:
            raise ParameterError(f"{where}.robots: must be a non-empty list of robot names, got {fmt(rb)}")
        kw["robots"] = tuple(str(r) for r in rb)
    if "start_time" in data:
        kw["start_time"] = _num(data["start_time"], f"{where}.start_time")
    if "speed_factor" in data:
        kw["speed_factor"] = _pair(data["speed_factor"], f"{where}.speed_factor")
    if "fault_onset" in data:
        fo = data["fault_onset"]
        if not isinstance(fo, list):
            raise ParameterError(f"{where}.fault_onset: must be a list of {{robot, fault, range}}, got {fmt(fo)}")
        items = []
        for k, f in enumerate(fo):
            fp = f"{where}.fault_onset[{k}]"
            if not isinstance(f, dict) or set(f) - {"robot", "fault", "range"} or "robot" not in f or "range" not in f:
                raise ParameterError(f"{fp}: must be {{robot, fault, range: [lo, hi]}}, got {fmt(f)}")
            fault = f.get("fault", 0)
            if isinstance(fault, bool) or not isinstance(fault, int) or fault < 0:
                raise ParameterError(f"{fp}.fault: must be an index >= 0, got {fmt(fault)}")
            items.append(FaultOnset(str(f["robot"]), fault, *_pair(f["range"], f"{fp}.range")))
        kw["fault_onset"] = tuple(items)
    if "noise_seed" in data:
        if not isinstance(data["noise_seed"], bool):
            raise ParameterError(f"{where}.noise_seed: must be true or false, got {fmt(data['noise_seed'])}")
        kw["noise_seed"] = data["noise_seed"]
    try:
        return InputSpace(**kw)
    except ParameterError as exc:
        msg = str(exc)
        raise ParameterError(msg if msg.startswith(where) else f"{where}.{msg}") from None
