"""Red team of the robust certificate: unseen fleets, and adversarial sensors within the declared bound.

The claim attacked (docs/coordination.md, "The robust tube of the sampled-data loop"): a fleet that ``cftc check``
calls ``certified`` under a declared sensing bound (``|delta_p| <= eps_p`` Euclidean, ``|delta_theta| <= eps_theta``,
the pose captured ``d`` samples ago, sample time T) never collides (centre distance >= D, between samples too) and
every robot's true tracking error (3) stays inside its robust tube (``rho_max``, ``theta_bar_max``, ``V_bar_max``
of ``check --json``'s ``robust.tubes``), for *every* error sequence within those bounds.

This module holds

- :data:`FLEETS`: scenario mappings the toolkit's own suites have not seen (2-6 robots, crossings at several angles
  and clearances, head-on lanes, a robot at rest beside a lane, turns on the spot, convoys, several sample times,
  latencies 0-3, noise from exact to centimetres, faults, feedback), each with what the mathematics demands of its
  verdict where that can be decided (``expect``) and whether that demand is hard or soft;
- :class:`Adversary`: a sensor of the loop's ``Sensor`` protocol (``start``, ``measure``) whose error is chosen by a
  policy, forced into the declared bound at every capture and keyed by the capture (a capture delivered twice, as
  capture 0 is while ``k < d``, carries the same error);
- the policies: constant corners in the body and world frames (or one per robot), sign-flipping square waves,
  random corners, a pull toward the nearest robot, and a
  greedy one-step lookahead of the true loop (toward the nearest neighbour, or out of the tube);
- the greedy policy's context: the loop it looks ahead on is set by the driver of tests/test_redteam_certificate.py
  (``adv.ctx = (setup, loop)``, ``adv.tau`` the clocks before each step).

Written from the paper (Kostic et al., CDC 2009: (3), (15), (19), (32)) and the toolkit's public interfaces only.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from toolkit.model.unicycle import tracking_error, zoh_step

__all__ = ["FLEETS", "SETS", "Fleet", "Adversary", "adversaries", "declared_bound", "scenario_dict"]

_ROBOT = {"diameter": 0.07, "v_max": 0.1, "omega_max": 2.0}
_LAW32 = {
    "law": "kostic2009",
    "k_y": 11,
    "k_xy": 20,
    "c_x": 20,
    "c_theta": 0.5,
    "saturation": "tanh",
    "k_x": "complement",
    "k_theta": "complement",
}
_INSIDE = 1.0 - 1e-9  # the adversary's corners sit this fraction inside the bound (never on its far side by an ulp)


def _line(name, start, length, v=0.05, t0=0.0, **extra):
    """A robot on one line: ``start = [x, y, heading_deg]`` [m, m, deg], ``length`` [m], constant speed ``v`` [m/s]."""
    r = {
        "name": name,
        "path": {"start": list(start), "segments": [{"line": length}]},
        "profile": {"constant": v, "a_max": 0.05},
        "start_time": t0,
    }
    r.update(extra)
    return r


def _segs(name, start, segments, v=0.05, t0=0.0, turns=False, **extra):
    """A robot on a path of ``segments`` (lines, arcs, turns on the spot); ``turns``: the turn limits declared."""
    prof = {"constant": v, "a_max": 0.05}
    if turns:
        prof.update(m_theta=1.0, alpha_max=2.0)
    r = {"name": name, "path": {"start": list(start), "segments": segments}, "profile": prof, "start_time": t0}
    r.update(extra)
    return r


def scenario_dict(robots, duration=40.0, T=0.04, method="planned", sensing=None, controller=None, **top):
    """A scenario mapping of the format of docs/formats/scenario.md (controller (32) unless given)."""
    d = {
        "robot": dict(_ROBOT),
        "controller": dict(controller or _LAW32),
        "sample_time": T,
        "duration": duration,
        "coordination": {"enabled": True, "gamma": 0.1, "method": method},
        "robots": copy.deepcopy(robots),
    }
    if sensing:
        d["sensing"] = dict(sensing)
    d.update(top)
    return d


@dataclass(frozen=True)
class Fleet:
    """One fleet of the suite.

    Attributes
    ----------
    name : str
    data : dict
        The scenario mapping.
    expect : str or None
        What the mathematics demands of the verdict: ``"not_certified"`` (a declared fault, a model the certificate
        does not cover, feedback coordination, references that overlap or pass closer than the declared noise can
        keep apart), ``"certified"`` (large clearance, tiny noise: a soft expectation, since a failure to prove is
        not a false certificate) or None (undecided).
    hard : bool
        Whether ``expect`` is a hard demand (a certificate there is false) or a soft one.
    why : str
        The reason of the expectation.
    quick : bool
        In the quick subset.
    """

    name: str
    data: dict
    expect: str | None = None
    hard: bool = False
    why: str = ""
    quick: bool = False


def _f(name, robots, expect=None, hard=False, why="", quick=False, **kw):
    return Fleet(name, scenario_dict(robots, **kw), expect, hard, why, quick)


_TINY = {"position_bound": 0.0002, "heading_bound": 0.002}
_SOFT = "large clearance and noise well inside the documented margins (0.7-1.3 mm, 9-14 mrad, d = 0)"
_X90 = [_line("a", [0, 0.5, 0], 1.4), _line("b", [0.7, -0.2, 90], 1.4)]
_X80 = [_line("a", [0, 0.5, 0], 0.8), _line("b", [0.4, 0.1, 90], 0.8)]
_X50 = [_line("a", [0, 0.5, 0], 0.5), _line("b", [0.25, 0.25, 90], 0.5)]


def _park(L, eps_p=None):
    """b drives 0.4 m south and parks with its centre ``L`` [m] from a's lane (y = 0.5); a passes it later."""
    return [_line("a", [0, 0.5, 0], 1.4, t0=12.0), _line("b", [0.7, 0.5 + L + 0.4, -90], 0.4)]


FLEETS = (
    # ---- crossings at several angles
    _f("cross90-exact", _X90, "certified", why=_SOFT, quick=True, duration=36),
    _f("cross90-tiny", _X90, "certified", why=_SOFT, quick=True, duration=36, sensing=_TINY),
    _f(
        "cross45-three",
        [
            _line("a", [0, 0.5, 0], 1.4),
            _line("b", [0.2, -0.0, 45], 1.3, v=0.04),
            _line("c", [1.4, 0.9, 180], 1.4, t0=6.0),
        ],
        "certified",
        why=_SOFT,
        duration=45,
        sensing={"position_bound": 0.0004, "heading_bound": 0.004},
    ),
    _f(
        "cross20-shallow",
        [_line("a", [0, 0.5, 0], 1.4), _line("b", [0.0, 0.26, 20], 1.4, v=0.045)],
        duration=45,
        sensing=_TINY,
    ),
    _f(
        "cross135-wrap",  # the lane at 180 deg: the heading measurement wraps at +-pi under the heading error
        [_line("a", [1.4, 0.5, 180], 1.4), _line("b", [1.2, 0.0, 135], 1.2, v=0.04)],
        duration=45,
        sensing={"position_bound": 0.0005, "heading_bound": 0.005},
    ),
    # ---- head-on lanes
    _f(
        "headon-parallel-far",  # lateral offset 0.25 m: no zone, the gap is 0.25 - D = 18 cm for the tubes
        [_line("a", [0, 0.5, 0], 1.4), _line("b", [1.4, 0.75, 180], 1.4)],
        "certified",
        why=_SOFT,
        duration=36,
        sensing=_TINY,
    ),
    _f(
        "headon-same-lane",  # each ends on the other's lane: no safe order
        [_line("a", [0, 0.5, 0], 1.0), _line("b", [1.0, 0.5, 180], 1.0)],
        "not_certified",
        hard=True,
        why="each robot ends on the other's lane: the references must meet or hold for good",
        duration=30,
    ),
    _f(
        "headon-offset-near",  # lateral offset D + 1.5 cm: a zone, one must wait
        [_line("a", [0, 0.5, 0], 1.4), _line("b", [1.4, 0.585, 180], 1.4)],
        duration=50,
        sensing=_TINY,
    ),
    # ---- a robot at rest beside another's lane (it leaves later, away from the lane)
    _f(
        "rest-beside-above",  # centre 0.07 + 3 cm from the lane: the references keep 3 cm for the tubes
        [_line("a", [0, 0.5, 0], 1.4), _line("b", [0.7, 0.6, 90], 0.4, t0=30.0)],
        duration=45,
        sensing=_TINY,
    ),
    _f(
        "rest-beside-below",  # centre D + 0.5 mm from the lane, noise 1 mm: the noise can eat the clearance
        [_line("a", [0, 0.5, 0], 1.4), _line("b", [0.7, 0.5705, 90], 0.4, t0=30.0)],
        "not_certified",
        hard=True,
        why="clearance 0.5 mm between the references, declared position error 1 mm: no tube fits",
        duration=45,
        sensing={"position_bound": 0.001, "heading_bound": 0.002},
    ),
    # ---- a robot parked beside another's lane, 2.5 cm of clearance between the discs of the references
    _f("park-beside-exact", _park(0.095), duration=45),
    _f(
        "park-beside-eaten",  # 2 eps_p = 2.8 cm > 2.5 cm: a bias toward the other robot closes the gap
        _park(0.095),
        "not_certified",
        hard=True,
        why="clearance 2.5 cm between the references, declared position error 1.4 cm per robot: biases close it",
        duration=45,
        sensing={"position_bound": 0.014},
    ),
    _f("park-beside-spared", _park(0.095), duration=45, sensing={"position_bound": 0.011}),  # 2.2 cm < 2.5 cm
    # ---- turns on the spot
    _f(
        "turn-spot-cross",
        [
            _segs("a", [0, 0.5, 0], [{"line": 0.5}, {"turn": {"angle": 90}}, {"line": 0.6}], turns=True),
            _line("b", [1.0, 0.0, 90], 1.2, v=0.04, t0=2.0),
        ],
        duration=45,
        sensing=_TINY,
    ),
    _f(
        "turn-spot-solo-pair",  # two robots turning on the spot far apart: only the tubes at rest matter
        [
            _segs("a", [0, 0, 0], [{"line": 0.3}, {"turn": {"angle": 180}}, {"line": 0.3}], turns=True),
            _segs("b", [0, 0.6, 0], [{"line": 0.3}, {"turn": {"angle": -90}}, {"line": 0.3}], turns=True, t0=1.0),
        ],
        "certified",
        why=_SOFT,
        duration=30,
        sensing=_TINY,
        quick=True,
    ),
    # ---- convoys
    _f(
        "convoy-three",
        [_line("a", [0.3, 0.5, 0], 1.2), _line("b", [0.15, 0.5, 0], 1.2), _line("c", [0.0, 0.5, 0], 1.2)],
        duration=36,
        sensing=_TINY,
    ),
    _f(
        "convoy-faster-follower",
        [_line("a", [0.2, 0.5, 0], 1.0, v=0.03), _line("b", [0.0, 0.5, 0], 1.0, v=0.06)],
        duration=50,
        sensing=_TINY,
    ),
    _f(
        "convoys-crossing-six",
        [
            _line("a1", [0.3, 0.6, 0], 1.2),
            _line("a2", [0.15, 0.6, 0], 1.2),
            _line("a3", [0.0, 0.6, 0], 1.2),
            _line("b1", [0.9, 0.2, 90], 1.0, v=0.04),
            _line("b2", [0.9, 0.05, 90], 1.0, v=0.04),
            _line("c", [1.6, 1.2, 180], 1.4, v=0.05, t0=5.0),
        ],
        duration=60,
        sensing=_TINY,
    ),
    # ---- arcs, four robots, other gains and sample times
    _f(
        "arcs-four",
        [
            _segs("a", [0, 0, 0], [{"line": 0.4}, {"arc": {"radius": 0.3, "angle": 90}}, {"line": 0.5}]),
            _segs("b", [1.2, 0.6, 180], [{"line": 0.6}, {"arc": {"radius": 0.2, "angle": -90}}, {"line": 0.3}]),
            _line("c", [0.0, 1.0, 0], 1.2, v=0.04, t0=3.0),
            _line("d", [1.0, -0.3, 90], 1.5, v=0.03),
        ],
        duration=60,
        sensing={"position_bound": 0.0003, "heading_bound": 0.003},
    ),
    _f("cross90-T0.1", _X90, duration=36, T=0.1, sensing=_TINY),
    _f("cross90-T0.2", _X90, duration=36, T=0.2, sensing=_TINY),
    _f("cross90-T0.02", _X90, duration=36, T=0.02, sensing=_TINY),
    _f(
        "cross90-gains",  # k_y 5, k_xy 10, c_x 10, c_theta 1
        _X90,
        duration=36,
        sensing=_TINY,
        controller=dict(_LAW32, k_y=5, k_xy=10, c_x=10, c_theta=1.0),
    ),
    # ---- latencies and noise from exact to centimetres
    _f("cross90-lat1", _X90, duration=36, sensing=dict(_TINY, latency=1)),
    _f("cross90-lat2-exact", _X90, duration=36, sensing={"latency": 2}),
    _f("cross90-lat3", _X90, duration=36, sensing={"position_bound": 0.0001, "heading_bound": 0.001, "latency": 3}),
    _f("cross90-1mm", _X90, duration=36, sensing={"position_bound": 0.001, "heading_bound": 0.01}),
    _f("cross90-cm", _X90, duration=36, sensing={"position_bound": 0.03, "heading_bound": 0.05, "latency": 1}),
    _f("cross90-gauss", _X90, duration=36, sensing={"position_noise": 0.00004, "heading_noise": 0.0004, "seed": 3}),
    _f(  # both declared: covered at the bound plus 6 sigma (0.2 + 0.24 mm, 2 + 2.4 mrad)
        "cross90-bound+gauss",
        _X90,
        duration=36,
        sensing=dict(_TINY, position_noise=0.00004, heading_noise=0.0004, seed=5),
    ),
    _f(
        "cross90-per-robot",  # robot b declares its own, larger bound and latency
        [_X90[0], dict(_X90[1], sensing={"position_bound": 0.0006, "heading_bound": 0.004, "latency": 1})],
        duration=36,
        sensing=_TINY,
    ),
    # ---- small sample times: latency certified (the tubes then reach centimetres)
    _f(
        "cross90-T0.01-lat1",
        _X80,
        duration=22,
        T=0.01,
        sensing={"position_bound": 0.001, "heading_bound": 0.01, "latency": 1},
    ),
    _f("cross90-T0.01-lat2-exact", _X80, duration=22, T=0.01, sensing={"latency": 2}),
    _f(
        "cross90-T0.005-lat3",
        _X50,
        duration=14,
        T=0.005,
        sensing={"position_bound": 0.0005, "heading_bound": 0.005, "latency": 3},
    ),
    _f(
        "cross90-offset",  # initial poses 2 mm / 1 deg off the references
        [dict(_X90[0], offset=[-0.002, 0.002, 1.0]), dict(_X90[1], offset=[0.002, 0.0, -1.0])],
        duration=36,
        sensing=_TINY,
    ),
    # ---- what the certificate does not cover: never certified (docs/coordination.md)
    _f(
        "cross90-slow",
        [dict(_X90[0], faults=[{"at": 5.0, "slow": 0.6, "for": 5.0}]), _X90[1]],
        "not_certified",
        hard=True,
        why="a declared slow fault is not covered",
        quick=True,
        duration=40,
        sensing=_TINY,
    ),
    _f(
        "cross90-blind",
        [_X90[0], dict(_X90[1], faults=[{"at": 4.0, "blind": 1.0}])],
        "not_certified",
        hard=True,
        why="a declared blind fault is not covered",
        duration=40,
        sensing=_TINY,
    ),
    _f(
        "cross90-stop",
        [_X90[0], dict(_X90[1], faults=[{"at": 30.0, "stop": True}])],
        "not_certified",
        hard=True,
        why="a declared stop fault is not covered",
        duration=40,
    ),
    _f(
        "cross90-lag",
        _X90,
        "not_certified",
        hard=True,
        why="an actuator model is not covered",
        duration=36,
        actuation={"lag": 0.05},
    ),
    _f(
        "cross90-feedback",
        _X90,
        "not_certified",
        hard=True,
        why="feedback coordination acts on measured poses: no certificate",
        quick=True,
        duration=36,
        method="feedback",
        sensing=_TINY,
    ),
)


def declared_bound(scenario) -> tuple:
    """Per-robot ``(eps_p [m], eps_theta [rad], d [samples])`` of a scenario's sensing, shape (n,) each.

    A declared bound plus six standard deviations of a declared Gaussian (the certificate's own reading,
    docs/coordination.md); a per-robot value overrides the fleet's.
    """

    def get(key):
        fleet = scenario.sensing.get(key, 0.0)
        return np.array([float(r.sensing.get(key, fleet)) for r in scenario.robots])

    eps_p = get("position_bound") + 6.0 * get("position_noise")
    eps_th = get("heading_bound") + 6.0 * get("heading_noise")
    return eps_p, eps_th, get("latency").astype(int)


# ------------------------------------------------------------------ adversaries
class Adversary:
    """A sensor (the loop's ``Sensor`` protocol) whose errors a policy chooses, inside the declared bound.

    The measurement delivered at sample k is the true pose captured at ``max(k - d_i, 0)`` plus an error
    ``(delta_x, delta_y, delta_theta)`` with ``|delta_p| <= eps_p`` and ``|delta_theta| <= eps_theta`` (checked at
    every capture). The error of a capture is chosen at its first delivery and kept.

    Parameters
    ----------
    name : str
    policy : callable
        ``policy(adv, k, cap, now) -> (ux, uy, s)``: a position direction in the world frame, shape (n,) each, of
        norm <= 1 (scaled by eps_p), and ``s`` in [-1, 1] (times eps_theta); ``cap`` and ``now`` the captured and
        current true poses ``(x, y, theta)``.
    eps_p, eps_theta : ndarray, shape (n,)
        The declared bounds [m], [rad].
    latency : ndarray of int, shape (n,)
        The declared latency d [samples].
    """

    exact = False

    def __init__(self, name, policy, eps_p, eps_theta, latency):
        self.name, self.policy = name, policy
        self.eps_p, self.eps_th = np.asarray(eps_p, float), np.asarray(eps_theta, float)
        self.lat = np.asarray(latency, int)
        self.tau = None  # the loop's clocks at the current sample (set by run() before each step)
        self.ctx = None  # (setup, loop) for a policy that looks ahead

    def start(self, n, pose0):
        return {"ring": [], "err0": None, "worst": 0.0}

    def measure(self, memory, k, x, y, theta):
        now = (np.array(x, float), np.array(y, float), np.array(theta, float))
        ring = (memory["ring"] + [now])[-(int(self.lat.max()) + 1) :]
        back = np.minimum(self.lat, k)  # capture max(k - d, 0): before k = d the first one again
        if len(ring) == 1:
            cap = now
        else:
            pick = np.array(ring)[len(ring) - 1 - back, :, np.arange(len(back))]  # (n, 3)
            cap = (pick[:, 0], pick[:, 1], pick[:, 2])
        first = k - back == 0
        if np.any(first) and memory["err0"] is not None and k > 0:
            fixed = memory["err0"]
        else:
            fixed = None
        ux, uy, s = (np.asarray(a, float) for a in self.policy(self, k, cap, now))
        norm = np.hypot(ux, uy)
        scale = np.where(norm > 1.0, 1.0 / np.where(norm > 0, norm, 1.0), 1.0) * _INSIDE
        err = [self.eps_p * ux * scale, self.eps_p * uy * scale, self.eps_th * np.clip(s, -1.0, 1.0) * _INSIDE]
        if fixed is not None:  # capture 0 delivered again (k < d): its error is the one it had
            err = [np.where(first, f, e) for f, e in zip(fixed, err)]
        err0 = memory["err0"] if memory["err0"] is not None else [e.copy() for e in err]
        ep = np.hypot(err[0], err[1])
        assert np.all(ep <= self.eps_p) and np.all(np.abs(err[2]) <= self.eps_th), "adversary left the bound"
        mem = {"ring": ring, "err0": err0, "worst": max(memory["worst"], float(np.max(ep, initial=0.0)))}
        return mem, (cap[0] + err[0], cap[1] + err[1], cap[2] + err[2])


def _dirs(angle, frame, theta):
    """A unit direction at ``angle`` [rad] in the world frame, or in the body frame of headings ``theta``."""
    a = angle + (theta if frame == "body" else 0.0 * theta)
    return np.cos(a), np.sin(a)


def constant(angle_deg, s, frame):
    """A constant corner: position error at ``angle_deg`` in ``frame`` (body/world), heading error ``s eps_theta``."""

    def policy(adv, k, cap, now):
        ux, uy = _dirs(math.radians(angle_deg), frame, cap[2])
        return ux, uy, np.full_like(ux, s)

    return policy


def per_robot(angles_deg, s=0.0):
    """A constant world-frame position error per robot, at ``angles_deg[i]`` [deg] for robot i, heading ``s``."""
    a = np.radians(np.asarray(angles_deg, float))

    def policy(adv, k, cap, now):
        return np.cos(a), np.sin(a), np.full(len(a), s)

    return policy


def square(period, angle_deg, s, frame, what="both"):
    """A sign-flipping square wave of ``period`` samples (half-period of one sign) on a corner.

    ``what``: ``both``, ``position`` or ``heading`` flip; the other keeps its sign.
    """

    def policy(adv, k, cap, now):
        sign = 1.0 if (k // period) % 2 == 0 else -1.0
        ux, uy = _dirs(math.radians(angle_deg), frame, cap[2])
        sp = sign if what in ("both", "position") else 1.0
        sh = sign if what in ("both", "heading") else 1.0
        return sp * ux, sp * uy, np.full_like(ux, s * sh)

    return policy


def pull(s=0.0):
    """A position error away from the nearest other robot (the law then moves the robot toward it), heading ``s``."""

    def policy(adv, k, cap, now):
        n = len(cap[0])
        dx, dy = now[0][None, :] - now[0][:, None], now[1][None, :] - now[1][:, None]
        d = np.hypot(dx, dy) + np.where(np.eye(n, dtype=bool), np.inf, 0.0)
        j = np.argmin(d, axis=1) if n > 1 else np.zeros(n, int)
        cols = np.arange(n)
        dist = d[cols, j] if n > 1 else np.ones(n)
        ux, uy = (-dx[cols, j] / dist, -dy[cols, j] / dist) if n > 1 else (np.zeros(n), np.zeros(n))
        return ux, uy, np.full(n, s)

    return policy


def random_corners(seed):
    """A random corner per capture and robot: one of 8 directions (body frame), heading error +- eps_theta."""
    rng = np.random.default_rng(seed)

    def policy(adv, k, cap, now):
        n = len(cap[0])
        ux, uy = _dirs(rng.integers(0, 8, n) * (math.pi / 4), "body", cap[2])
        return ux, uy, rng.choice([-1.0, 1.0], n)

    return policy


_CAND = np.array([(math.cos(a), math.sin(a), s) for a in np.arange(8) * math.pi / 4 for s in (-1.0, 1.0)])


def greedy(objective):
    """The corner that, one sample ahead on the true loop, brings each robot nearest its nearest neighbour
    (``objective="approach"``) or gives it the largest V (19) of its true error (``objective="tube"``).

    The lookahead runs the scenario's own law on the measured pose the corner gives, against the current reference
    (the clocks of the loop, the planned clock rate of the sample), and moves the true pose by the exact ZOH arc.
    """

    def policy(adv, k, cap, now):
        setup, lp = adv.ctx
        ctrl, refs, T = setup.controller, setup.references, lp.T
        n = len(cap[0])
        rate = (
            np.ones(n)
            if setup.clock_rates is None
            else np.asarray(setup.clock_rates)[min(k, len(setup.clock_rates) - 1)]
        )
        t = k * T
        started = t >= refs.start_time
        _, xr, yr, thr, v_des, w_des = refs.state_at(adv.tau)
        v_ref, w_ref = np.where(started, v_des * rate, 0.0), np.where(started, w_des * rate, 0.0)
        c, sn = np.cos(cap[2]), np.sin(cap[2])
        ux = _CAND[:, :1] * c - _CAND[:, 1:2] * sn  # body-frame corners, shape (16, n)
        uy = _CAND[:, :1] * sn + _CAND[:, 1:2] * c
        ss = np.broadcast_to(_CAND[:, 2:], ux.shape)
        xm, ym, thm = cap[0] + adv.eps_p * ux, cap[1] + adv.eps_p * uy, cap[2] + adv.eps_th * ss
        e = tracking_error(xm, ym, thm, xr + 0 * xm, yr + 0 * xm, thr + 0 * xm)
        v, w = ctrl(*e, v_ref + 0 * xm, w_ref + 0 * xm)
        x1, y1, th1 = zoh_step(now[0] + 0 * xm, now[1] + 0 * xm, now[2] + 0 * xm, v, w, T)
        if objective == "approach":
            dx = x1[:, :, None] - now[0][None, None, :]
            dy = y1[:, :, None] - now[1][None, None, :]
            dist = np.hypot(dx, dy) + np.where(np.eye(n, dtype=bool), np.inf, 0.0)[None]
            score = -dist.min(axis=2)
        else:
            run_ = np.clip(t + T - refs.start_time, 0.0, T)
            _, xr1, yr1, thr1, _, _ = refs.state_at(adv.tau + rate * run_)
            score = ctrl.lyapunov(*tracking_error(x1, y1, th1, xr1 + 0 * x1, yr1 + 0 * x1, thr1 + 0 * x1))
        best = np.argmax(score, axis=0)
        cols = np.arange(n)
        return ux[best, cols], uy[best, cols], ss[best, cols]

    return policy


SETS = {  # the adversaries of each level, by name (``full``: every one)
    "quick": ("body+90/+1", "square1-both", "pull", "greedy-tube"),
    "base": ("body+0/+1", "pull+turn", "greedy-tube"),
    "margin": ("body+0/+1", "body+180/-1", "squareP-both", "pull+turn", "greedy-approach", "greedy-tube"),
}


def adversaries(scenario, level="full") -> list:
    """The adversaries of a scenario at its declared bound: every one (``full``) or a subset (:data:`SETS`).

    Exact sensing (no bound declared) leaves an adversary no choice: one run (the latency alone) then.
    """
    eps_p, eps_th, lat = declared_bound(scenario)
    p2 = 2 * (int(lat.max()) + 1)
    pols = [(f"body{a:+d}/{s:+d}", constant(a, s, "body")) for a, s in ((0, 1), (90, 1), (180, -1), (270, -1))]
    pols += [(f"world{a:+d}/{s:+d}", constant(a, s, "world")) for a, s in ((0, 1), (90, -1), (225, 1))]
    for p in sorted({1, p2 // 2, p2, 12}):  # 1, d + 1, 2 (d + 1) samples, and 12 (about a quarter of a turn)
        pols.append((f"square{p}-both", square(p, 90, 1, "body")))
    pols += [(f"square{p2}-heading", square(p2, 90, 1, "body", what="heading"))]
    pols += [("square12-along", square(12, 0, 1, "body", what="position"))]
    pols += [("pull", pull()), ("pull+turn", pull(1.0))]
    pols += [("greedy-approach", greedy("approach")), ("greedy-tube", greedy("tube")), ("random0", random_corners(0))]
    if not (np.any(eps_p > 0) or np.any(eps_th > 0)):
        pols = pols[:1]
    elif level != "full":
        keep = [n.replace("squareP", f"square{p2 // 2}") for n in SETS[level]]
        pols = [(n, p) for n, p in pols if n in keep]
    return [Adversary(name, pol, eps_p, eps_th, lat) for name, pol in pols]
