"""Red-team adversary for robust tracking tubes of the sampled-data loop (issue 35): tests/data/redteam_robust.py.

Written from the paper (Kostic et al., CDC 2009) alone, independently of ``toolkit/``: the unicycle (1), its
exact zero-order hold over one sample, the error transform (3), the Lyapunov function (19) and the law (15)
with the experiment's schedules (32).  Only :meth:`Gains.from_toolkit` reads the public fields of a toolkit
controller (``k_y, k_xy, c_x, c_theta, v_max, omega_max``).

The loop that is attacked (sample time T, samples k = 0 .. N-1, t_k = k T):

* true pose p_k = (x, y, theta); the input u_k = (v_k, omega_k) is held over [t_k, t_k + T) (ZOH) and
  p_{k+1} is the exact solution of (1) (an arc for omega != 0, a line for omega = 0);
* camera frame j measures m_j = p_j + delta with |delta_p| <= eps_p (Euclidean, m) and
  |delta_theta| <= eps_theta (rad); frames j < 0 see the robot at rest at p_0 (it sat there before t = 0);
* with a latency of d samples the command u_k is computed from frame j = k - d. Two delay models:

  - ``"current"`` (default, the worst realistic one): error (3) of m_{k-d} against the reference pose at
    sample k, feed-forward (v_ref, omega_ref) and schedules k_x, k_theta of sample k;
  - ``"consistent"``: a pure input delay, the whole command of frame k - d (its reference pose and
    feed-forward, index clamped at 0) is applied at sample k;

* the noise sequence ``noise[k] = (dx, dy, dtheta)`` (world frame, shape (N, 3)) is the error of the frame
  used at step k, so each frame is used once and every sequence of admissible values is admissible;
* the tube is a sublevel set {V <= c} of (19) evaluated on the TRUE error (3) of p against the reference;
  V is checked at every sample and at ``substeps - 1`` points inside every sample interval (the reference
  pose there is the exact ZOH of (v_ref, omega_ref) too).

Strategies (each gives an admissible, replayable world-frame noise sequence):

``greedy``            bang-bang, one step: at each sample the delta on the boundary (|delta_p| = eps_p at
                      ``n_angles`` angles, delta_theta in {-eps_theta, 0, eps_theta}) maximising V at the
                      next sample;
``receding2/3``       the same, with the best sequence over 2 (3) steps on a coarse boundary set (8 angles,
                      delta_theta = +-eps_theta), first element applied;
``random_boundary``   i.i.d. uniform on the boundary (angle uniform, delta_theta = +-eps_theta);
``random_ball``       i.i.d. uniform in the ball (uniform in the disc, delta_theta uniform);
``constant``          constant biases at the corners (n_angles angles x {-eps_theta, 0, eps_theta}), in the
                      world frame and in the robot's body frame;
``delay_flip``        square waves in the body frame (direction and heading sign) flipping every P samples,
                      every phase, with the latency at its maximum;
``rest_zigzag``       state feedback: hold the measured x_e and theta_e at 0 while the true ones sit at
                      (s eps_p, s eps_theta), flipping s when they arrive: at rest (omega_ref = v_ref = 0, no y_e
                      feedback in (15b)) each flip walks y_e by about 2 eps_p eps_theta, without bound in time
                      (up to about eps_p / sin(eps_theta));
``coordinate_ascent`` coordinate ascent on the whole sequence inside a window before the worst peak found so
                      far (objective: the peak of V over the run), on the fine boundary set.

This is an adversary, not a proof: "not broken" means only that none of these sequences left the tube.
"""

from __future__ import annotations

import enum
import itertools
import math
from dataclasses import dataclass, field

import numpy as np

DELAY_MODELS = ("current", "consistent")
STRATEGIES = (
    "greedy",
    "receding2",
    "random_boundary",
    "random_ball",
    "constant",
    "delay_flip",
    "rest_zigzag",
    "coordinate_ascent",
)
ALL_STRATEGIES = STRATEGIES + ("receding3",)


# ------------------------------------------------------------------ parameters
@dataclass(frozen=True)
class Gains:
    """Gains of law (15) with the schedules of (32).

    k_x = v_max - |v_ref| and k_theta = omega_max - |omega_ref| - k_y |v_ref| (|v_ref| where (32b) writes v_ref).

    Parameters
    ----------
    v_max, omega_max : float
        Input bounds (14), m/s and rad/s.
    c_x, k_xy, k_y, c_theta : float
        Design parameters of (15), 1/m, 1/m, rad/m, 1/rad.
    saturation : {"tanh", "rational"}
        (10b) tanh(s) or (10a) s / sqrt(1 + s^2).
    """

    v_max: float = 0.1
    omega_max: float = 2.0
    c_x: float = 20.0
    k_xy: float = 20.0
    k_y: float = 11.0
    c_theta: float = 0.5
    saturation: str = "tanh"

    def __post_init__(self):
        for name in ("v_max", "omega_max", "c_x", "k_xy", "k_y", "c_theta"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive finite number, got {value!r}")
        if self.saturation not in ("tanh", "rational"):
            raise ValueError(f"saturation must be 'tanh' or 'rational', got {self.saturation!r}")

    @classmethod
    def from_toolkit(cls, controller) -> Gains:
        """The gains of a toolkit controller, read from its public fields only."""
        return cls(
            **{n: float(getattr(controller, n)) for n in ("v_max", "omega_max", "c_x", "k_xy", "k_y", "c_theta")}
        )

    def sigma(self, s):
        return np.tanh(s) if self.saturation == "tanh" else s / np.sqrt(1.0 + s * s)


PAPER = Gains()


# ------------------------------------------------------------------ the model: (1), (3), (15), (19)
def zoh_step(pose, v, omega, tau):
    """Exact solution of (1) after ``tau`` s with (v, omega) held; pose (..., 3), v and omega broadcastable.

    Uses x+ = x + v tau sinc(omega tau / 2) cos(theta + omega tau / 2) (and sin for y), which equals the arc
    (v / omega)(sin(theta + omega tau) - sin(theta)) for omega != 0 and the line v tau cos(theta) at omega = 0.
    """
    half = 0.5 * omega * tau
    chord = v * tau * np.sinc(half / np.pi)
    heading = pose[..., 2] + half
    return np.stack(
        (pose[..., 0] + chord * np.cos(heading), pose[..., 1] + chord * np.sin(heading), pose[..., 2] + 2.0 * half),
        axis=-1,
    )


def wrap(angle):
    """Angle in [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def tracking_error(pose, ref_pose):
    """Error (3) (x_e, y_e, theta_e) of ``pose`` against ``ref_pose`` (both (..., 3)); theta_e wrapped to [-pi, pi)."""
    dx = ref_pose[..., 0] - pose[..., 0]
    dy = ref_pose[..., 1] - pose[..., 1]
    c, s = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    return np.stack((c * dx + s * dy, -s * dx + c * dy, wrap(ref_pose[..., 2] - pose[..., 2])), axis=-1)


def pose_from_error(ref_pose, e):
    """The pose whose error (3) against ``ref_pose`` is ``e`` (inverse of :func:`tracking_error`)."""
    theta = ref_pose[..., 2] - e[..., 2]
    c, s = np.cos(theta), np.sin(theta)
    return np.stack(
        (ref_pose[..., 0] - (c * e[..., 0] - s * e[..., 1]), ref_pose[..., 1] - (s * e[..., 0] + c * e[..., 1]), theta),
        axis=-1,
    )


def lyapunov(e, gains: Gains = PAPER):
    """V (19) = (k_y / k_xy)(sqrt(1 + k_xy^2 |e_xy|^2) - 1) + theta_e^2 / 2, written without cancellation."""
    r2 = gains.k_xy**2 * (e[..., 0] ** 2 + e[..., 1] ** 2)
    return gains.k_y / gains.k_xy * r2 / (np.sqrt(1.0 + r2) + 1.0) + 0.5 * e[..., 2] ** 2


def tube_radius(c, gains: Gains = PAPER):
    """Position radius rho(c) and heading bound of {V <= c}: (k_y/k_xy)(sqrt(1 + k_xy^2 rho^2) - 1) = c."""
    return math.sqrt((1.0 + c * gains.k_xy / gains.k_y) ** 2 - 1.0) / gains.k_xy, math.sqrt(2.0 * c)


def control(e, v_ref, omega_ref, gains: Gains = PAPER):
    """Law (15) with the schedules (32); e (..., 3) -> (v, omega), each (...)."""
    x_e, y_e, theta_e = e[..., 0], e[..., 1], e[..., 2]
    k_x = gains.v_max - np.abs(v_ref)
    k_theta = gains.omega_max - np.abs(omega_ref) - gains.k_y * np.abs(v_ref)
    root = np.sqrt(1.0 + gains.k_xy**2 * (x_e**2 + y_e**2))
    v = v_ref * np.cos(theta_e) + k_x * gains.sigma(gains.c_x * x_e)
    omega = (
        omega_ref
        + gains.k_y * gains.k_xy * y_e * v_ref / root * np.sinc(theta_e / np.pi)
        + k_theta * gains.sigma(gains.c_theta * theta_e)
    )
    return v, omega


# ------------------------------------------------------------------ references
@dataclass(frozen=True)
class Reference:
    """A reference at the sample times, pose advanced exactly by ZOH of (v_ref, omega_ref); arrays (N + 1,).

    ``v_ref[k], omega_ref[k]`` hold over [t_k, t_{k+1}); the last entries only fill the shape.
    """

    t: np.ndarray
    x_ref: np.ndarray
    y_ref: np.ndarray
    theta_ref: np.ndarray
    v_ref: np.ndarray
    omega_ref: np.ndarray

    @property
    def pose(self):
        return np.stack((self.x_ref, self.y_ref, self.theta_ref), axis=-1)

    @property
    def n_steps(self):
        return len(self.t) - 1


def reference_from_inputs(v_ref, omega_ref, T, pose0=(0.0, 0.0, 0.0)) -> Reference:
    """Reference from per-sample (v_ref, omega_ref) (N,) held over each sample; the pose by exact ZOH."""
    v_ref, omega_ref = np.asarray(v_ref, float), np.asarray(omega_ref, float)
    poses = [np.asarray(pose0, float)]
    for v, w in zip(v_ref, omega_ref):
        poses.append(zoh_step(poses[-1], v, w, T))
    poses = np.array(poses)
    n = len(v_ref)
    return Reference(
        np.arange(n + 1) * T,
        poses[:, 0],
        poses[:, 1],
        poses[:, 2],
        np.append(v_ref, v_ref[-1]),
        np.append(omega_ref, omega_ref[-1]),
    )


def reference_from_segments(segments, T, pose0=(0.0, 0.0, 0.0)) -> Reference:
    """Piecewise-constant reference: ``segments`` is ((steps, v_ref, omega_ref), ...) with whole numbers of samples."""
    v = np.concatenate([np.full(int(n), float(vr)) for n, vr, _ in segments])
    w = np.concatenate([np.full(int(n), float(wr)) for n, _, wr in segments])
    return reference_from_inputs(v, w, T, pose0)


def line_arc_line(T=0.04, v=0.1, radius=0.2, line=0.5, turn=math.pi / 2, rest=0.0) -> Reference:
    """Line - arc - line at ``v`` m/s (the paper's experiments: 0.1 m/s, radius 0.2 m, omega_ref = v / radius).

    Each segment lasts a whole number of samples (rounded), so the arc turns by round(turn / (omega T)) omega T.
    ``rest`` s of standing still at the end.
    """
    omega = v / radius
    n_line = round(line / (v * T))
    n_arc = round(turn / (omega * T))
    segs = [(n_line, v, 0.0), (n_arc, v, omega), (n_line, v, 0.0)]
    if rest > 0:
        segs.append((round(rest / T), 0.0, 0.0))
    return reference_from_segments(segs, T)


def at_rest(T=0.04, duration=10.0, pose0=(0.0, 0.0, 0.0)) -> Reference:
    """A reference standing still at ``pose0`` for ``duration`` s."""
    return reference_from_segments([(round(duration / T), 0.0, 0.0)], T, pose0)


def as_reference(reference, T, gains: Gains = PAPER) -> Reference:
    """Validate a :class:`Reference` or a tuple (t, x_ref, y_ref, theta_ref, v_ref, omega_ref)."""
    ref = reference if isinstance(reference, Reference) else Reference(*(np.asarray(a, float) for a in reference))
    n = len(ref.t)
    if n < 2 or any(len(a) != n for a in (ref.x_ref, ref.y_ref, ref.theta_ref, ref.v_ref, ref.omega_ref)):
        raise ValueError("reference arrays must all have the same length >= 2")
    if not np.allclose(np.diff(ref.t), T, rtol=0, atol=1e-9 * max(1.0, T)):
        raise ValueError(f"reference sample times are not spaced by T = {T}")
    advanced = zoh_step(ref.pose[:-1], ref.v_ref[:-1], ref.omega_ref[:-1], T)
    gap = np.max(np.abs(advanced - ref.pose[1:]))
    if gap > 1e-9:
        raise ValueError(f"reference pose is not the exact ZOH of (v_ref, omega_ref): off by {gap:.3g}")
    k_theta = gains.omega_max - np.abs(ref.omega_ref) - gains.k_y * np.abs(ref.v_ref)
    if np.any(np.abs(ref.v_ref) > gains.v_max) or np.any(k_theta < 0):
        raise ValueError("reference violates (18b) k_x >= 0 or (18c) k_theta >= 0")
    return ref


# ------------------------------------------------------------------ the loop
@dataclass(frozen=True)
class _Loop:
    ref: Reference
    gains: Gains
    T: float
    delay: int
    model: str

    def rollout(self, past, k0, noise, frame="world"):
        """Run steps k0 .. k0 + H - 1 for a batch of noise (B, H, 3) from the shared true poses ``past`` (k0 + 1, 3).

        ``frame="body"``: noise[..., :2] is given in the body frame of the measured frame's true pose.
        Returns poses (B, H + 1, 3) (from p_{k0}), V (B, H + 1) and the world-frame noise used (B, H, 3).
        """
        B, H, _ = noise.shape
        ref_pose = self.ref.pose
        poses = np.empty((B, H + 1, 3))
        poses[:, 0] = past[k0]
        used = np.array(noise, dtype=float)
        for i in range(H):
            k = k0 + i
            j = k - self.delay
            frame_pose = past[max(j, 0)][None, :] if j <= k0 else poses[:, j - k0]
            if frame == "body":
                c, s = np.cos(frame_pose[..., 2]), np.sin(frame_pose[..., 2])
                bx, by = noise[:, i, 0], noise[:, i, 1]
                used[:, i, 0], used[:, i, 1] = c * bx - s * by, s * bx + c * by
            r = k if self.model == "current" else max(j, 0)
            e_meas = tracking_error(frame_pose + used[:, i], ref_pose[r])
            v, w = control(e_meas, self.ref.v_ref[r], self.ref.omega_ref[r], self.gains)
            poses[:, i + 1] = zoh_step(poses[:, i], v, w, self.T)
        V = lyapunov(tracking_error(poses, ref_pose[k0 : k0 + H + 1][None]), self.gains)
        return poses, V, used

    def run(self, p0, noise, frame="world"):
        poses, V, used = self.rollout(p0[None], 0, noise, frame)
        return poses, V, used


# ------------------------------------------------------------------ results
@dataclass(frozen=True)
class Trajectory:
    """A replayed run. Shapes: N steps, M = substeps."""

    t: np.ndarray  #: (N + 1,) s
    pose: np.ndarray  #: (N + 1, 3) true poses
    error: np.ndarray  #: (N + 1, 3) true error (3)
    V: np.ndarray  #: (N + 1,) V (19) of the true error at the samples
    V_between: np.ndarray  #: (N, M - 1) V inside each sample interval
    u: np.ndarray  #: (N, 2) applied (v, omega)
    measured: np.ndarray  #: (N, 3) the measured pose used at each step


@dataclass(frozen=True)
class Attack:
    """The worst sequence one strategy found; values from an exact replay."""

    strategy: str
    delay: int
    noise: np.ndarray  #: (N, 3) world-frame (dx, dy, dtheta), m, m, rad
    V: np.ndarray  #: (N + 1,)
    max_V: float
    index: int  #: sample of max V
    max_V_between: float  #: max V including the points inside sample intervals
    max_exy: float  #: max |e_xy| over samples and interior points, m
    max_theta_e: float  #: max |theta_e| over samples, rad


@dataclass(frozen=True)
class AdversaryResult:
    """The worst attack over all strategies, with everything needed to replay it."""

    reference: Reference
    gains: Gains
    T: float
    eps_p: float
    eps_theta: float
    delay: int
    delay_model: str
    e0: tuple
    substeps: int
    worst: Attack
    attacks: dict = field(default_factory=dict)  #: strategy -> Attack

    @property
    def strategy(self):
        return self.worst.strategy

    @property
    def noise(self):
        return self.worst.noise

    @property
    def V(self):
        return self.worst.V

    @property
    def max_V(self):
        return self.worst.max_V

    @property
    def max_exy(self):
        return self.worst.max_exy

    @property
    def max_theta_e(self):
        return self.worst.max_theta_e

    @property
    def V0(self):
        return float(self.worst.V[0])


class Verdict(enum.Enum):
    BROKEN = "the adversary drove V above the claimed level: the tube is broken (replayable counterexample)"
    HELD = "no sequence of the adversary left the tube (not a proof)"


@dataclass(frozen=True)
class Breach:
    verdict: Verdict
    index: int | None  #: first sample (interval) where V > c, or None
    value: float  #: max V of the run
    between: bool  #: True when the first excess is inside a sample interval

    def __bool__(self):
        return self.verdict is Verdict.BROKEN


# ------------------------------------------------------------------ replay and breaks
def replay(result: AdversaryResult, noise=None, delay=None, substeps=None) -> Trajectory:
    """Recompute the run of ``noise`` (default the worst one) from scratch; checks that the noise is admissible."""
    noise = result.noise if noise is None else np.asarray(noise, float)
    delay = result.worst.delay if delay is None else delay
    m = result.substeps if substeps is None else substeps
    ref, g, T = result.reference, result.gains, result.T
    if noise.shape != (ref.n_steps, 3):
        raise ValueError(f"noise must have shape {(ref.n_steps, 3)}, got {noise.shape}")
    tol = 1.0 + 1e-9
    if np.any(np.hypot(noise[:, 0], noise[:, 1]) > result.eps_p * tol + 1e-15) or np.any(
        np.abs(noise[:, 2]) > result.eps_theta * tol + 1e-15
    ):
        raise ValueError("noise sequence is not admissible")
    loop = _Loop(ref, g, T, delay, result.delay_model)
    p0 = pose_from_error(ref.pose[0], np.asarray(result.e0, float))
    poses, V, _ = loop.run(p0, noise[None])
    poses, V = poses[0], V[0]
    N = ref.n_steps
    u = np.empty((N, 2))
    measured = np.empty((N, 3))
    for k in range(N):
        j = k - delay
        r = k if result.delay_model == "current" else max(j, 0)
        measured[k] = poses[max(j, 0)] + noise[k]
        u[k] = control(tracking_error(measured[k], ref.pose[r]), ref.v_ref[r], ref.omega_ref[r], g)
    tau = T * np.arange(1, m) / m
    inner = zoh_step(poses[:-1, None, :], u[:, 0:1], u[:, 1:2], tau[None, :])
    ref_inner = zoh_step(ref.pose[:-1, None, :], ref.v_ref[:-1, None], ref.omega_ref[:-1, None], tau[None, :])
    e_inner = tracking_error(inner, ref_inner)
    if not np.allclose(zoh_step(poses[:-1], u[:, 0], u[:, 1], T), poses[1:], rtol=0, atol=1e-12):
        raise AssertionError("replay disagrees with the loop")
    err = tracking_error(poses, ref.pose)
    return Trajectory(ref.t, poses, err, V, lyapunov(e_inner, g).reshape(N, m - 1), u, measured)


def _attack(name, delay, noise, traj: Trajectory) -> Attack:
    exy = np.hypot(traj.error[:, 0], traj.error[:, 1])
    V_all = np.concatenate((traj.V, traj.V_between.ravel()))
    return Attack(
        name,
        delay,
        noise,
        traj.V,
        float(traj.V.max()),
        int(traj.V.argmax()),
        float(V_all.max()),
        float(exy.max()),
        float(np.abs(traj.error[:, 2]).max()),
    )


def breaks(tube_c, result: AdversaryResult, traj: Trajectory | None = None) -> Breach:
    """Is the claimed tube {V <= tube_c} broken by the worst run (samples and interior points)?

    Broken when V exceeds ``tube_c`` by more than 1e-12 relative. ``index`` is the first sample k with
    V_k > c, or the first interval [t_k, t_{k+1}) with an interior excess (then ``between`` is True).
    """
    traj = replay(result) if traj is None else traj
    limit = tube_c * (1.0 + 1e-12)
    hit_s = np.flatnonzero(traj.V > limit)
    hit_b = np.flatnonzero((traj.V_between > limit).any(axis=1))
    value = float(max(traj.V.max(), traj.V_between.max(initial=-np.inf)))
    if hit_s.size == 0 and hit_b.size == 0:
        return Breach(Verdict.HELD, None, value, False)
    ks = hit_s[0] if hit_s.size else np.inf
    kb = hit_b[0] + 1 if hit_b.size else np.inf  # an interior point of [t_k, t_k+1) comes before sample k + 1
    if kb <= ks:
        return Breach(Verdict.BROKEN, int(hit_b[0]), value, True)
    return Breach(Verdict.BROKEN, int(ks), value, False)


# ------------------------------------------------------------------ strategies
def _boundary(eps_p, eps_theta, n_angles, headings):
    a = 2.0 * np.pi * np.arange(n_angles) / n_angles
    pts = [(eps_p * math.cos(x), eps_p * math.sin(x), h * eps_theta) for x in a for h in headings]
    return np.array(pts)


def _greedy(loop, p0, cands, horizon):
    """Receding-horizon bang-bang: the sequence over ``horizon`` steps maximising the peak V, first element applied."""
    N = loop.ref.n_steps
    past = np.empty((N + 1, 3))
    past[0] = p0
    noise = np.empty((N, 3))
    seqs = {h: np.array(list(itertools.product(range(len(cands)), repeat=h))) for h in range(1, horizon + 1)}
    for k in range(N):
        h = min(horizon, N - k)
        seq = cands[seqs[h]]  # (C^h, h, 3)
        _, V, _ = loop.rollout(past, k, seq)
        best = int(np.argmax(V[:, 1:].max(axis=1)))
        noise[k] = seq[best, 0]
        poses, _, _ = loop.rollout(past, k, noise[None, k : k + 1])
        past[k + 1] = poses[0, 1]
    return noise


def _best_of(loop, p0, noise, frame="world"):
    """The batch member with the largest peak V; returns its world-frame noise."""
    _, V, used = loop.run(p0, noise, frame)
    return used[int(np.argmax(V.max(axis=1)))]


def _square_waves(N, eps_p, eps_theta, periods=(1, 2, 3, 4, 6, 8, 12, 17, 25, 50), n_dirs=8):
    rows = []
    k = np.arange(N)
    for P in periods:
        for phase in range(2 * P):
            sign = np.where(((k + phase) // P) % 2 == 0, 1.0, -1.0)
            for a in 2.0 * np.pi * np.arange(n_dirs) / n_dirs:
                for h in (-1.0, 0.0, 1.0):
                    rows.append(
                        np.stack((sign * eps_p * math.cos(a), sign * eps_p * math.sin(a), sign * h * eps_theta), -1)
                    )
    return np.array(rows)


def _zigzag(loop, p0, eps_p, eps_theta, tol=0.12):
    """The ``rest_zigzag`` policy: noise (s eps_p along the frame's heading, s eps_theta), s flipped on arrival."""
    N = loop.ref.n_steps
    past = np.empty((N + 1, 3))
    past[0] = p0
    noise = np.empty((N, 3))
    s = 1.0
    for k in range(N):
        e = tracking_error(past[k], loop.ref.pose[k])
        if abs(e[0] - s * eps_p) <= tol * eps_p and abs(e[2] - s * eps_theta) <= tol * eps_theta:
            s = -s
        th = past[max(k - loop.delay, 0), 2]
        noise[k] = (s * eps_p * math.cos(th), s * eps_p * math.sin(th), s * eps_theta)
        poses, _, _ = loop.rollout(past, k, noise[None, k : k + 1])
        past[k + 1] = poses[0, 1]
    return noise


def _coordinate_ascent(loop, p0, noise, cands, window, tail, sweeps):
    """Coordinate ascent on ``noise`` over the ``window`` steps before the peak; objective: peak V of the run."""
    N = loop.ref.n_steps
    poses, V, _ = loop.run(p0, noise[None])
    poses, V = poses[0].copy(), V[0].copy()
    peak = int(np.argmax(V))
    lo, hi = max(0, peak - window), min(N, peak + 2)
    noise = noise.copy()
    for _ in range(sweeps):
        improved = False
        for k in range(lo, hi):
            end = min(N, max(hi, k + 1) + tail)
            trial = np.repeat(noise[None, k:end], len(cands) + 1, axis=0)
            trial[1:, 0] = cands  # row 0: the current value
            P, Vt, _ = loop.rollout(poses, k, trial)
            score = np.maximum(Vt.max(axis=1), V[: k + 1].max())
            best = int(np.argmax(score))
            if best != 0 and score[best] > score[0] * (1 + 1e-12):
                noise[k] = trial[best, 0]
                poses[k : end + 1], V[k : end + 1] = P[best], Vt[best]
                improved = True
        if not improved:
            break
        poses, V, _ = loop.run(p0, noise[None])  # refresh beyond the tail
        poses, V = poses[0].copy(), V[0].copy()
    return noise


def adversary(
    reference,
    gains: Gains = PAPER,
    T: float = 0.04,
    eps_p: float = 0.005,
    eps_theta: float = 0.02,
    delay: int = 1,
    e0=(0.0, 0.0, 0.0),
    strategies=STRATEGIES,
    seed: int = 0,
    *,
    delay_model: str = "current",
    all_delays: bool = False,
    n_angles: int = 24,
    n_random: int = 16,
    substeps: int = 4,
    ca_window: int = 30,
    ca_tail: int = 25,
    ca_sweeps: int = 2,
) -> AdversaryResult:
    """Search for admissible noise sequences that drive V (19) of the sampled loop as high as possible.

    Parameters
    ----------
    reference : Reference or tuple of arrays (t, x_ref, y_ref, theta_ref, v_ref, omega_ref), each (N + 1,)
        Must be the exact ZOH of (v_ref, omega_ref) at spacing T (checked).
    gains : Gains
    T : float
        Sample time, s.
    eps_p, eps_theta : float
        Noise bounds |delta_p| <= eps_p (m), |delta_theta| <= eps_theta (rad).
    delay : int
        Latency d in samples (the maximum; ``all_delays`` also tries every d' < d).
    e0 : (3,) float
        Initial true error (x_e, y_e, theta_e) of (3), m, m, rad.
    strategies : iterable of str
        Names from :data:`ALL_STRATEGIES`; ``coordinate_ascent`` refines the best sequence found before it.
    seed : int
        Seed of the random strategies.
    """
    if delay_model not in DELAY_MODELS:
        raise ValueError(f"delay_model must be one of {DELAY_MODELS}, got {delay_model!r}")
    if not (isinstance(delay, (int, np.integer)) and delay >= 0):
        raise ValueError(f"delay must be a non-negative integer, got {delay!r}")
    if not (T > 0 and eps_p >= 0 and eps_theta >= 0):
        raise ValueError("T must be > 0 and eps_p, eps_theta >= 0")
    unknown = set(strategies) - set(ALL_STRATEGIES)
    if unknown:
        raise ValueError(f"unknown strategies {sorted(unknown)}")
    ref = as_reference(reference, T, gains)
    N = ref.n_steps
    e0 = tuple(float(x) for x in e0)
    p0 = pose_from_error(ref.pose[0], np.array(e0))
    rng = np.random.default_rng(seed)
    fine = _boundary(eps_p, eps_theta, n_angles, (-1.0, 0.0, 1.0))
    coarse = _boundary(eps_p, eps_theta, 8, (-1.0, 1.0))
    shell = dict(reference=ref, gains=gains, T=T, eps_p=eps_p, eps_theta=eps_theta, delay=delay)
    shell.update(delay_model=delay_model, e0=e0, substeps=substeps)
    attacks = {}
    for d in range(delay + 1) if all_delays else (delay,):
        loop = _Loop(ref, gains, T, d, delay_model)
        found = {}
        for name in strategies:
            if name == "greedy":
                found[name] = _greedy(loop, p0, fine, 1)
            elif name in ("receding2", "receding3"):
                found[name] = _greedy(loop, p0, coarse, int(name[-1]))
            elif name == "random_boundary":
                a = rng.uniform(0, 2 * np.pi, (n_random, N))
                h = rng.choice((-1.0, 1.0), (n_random, N))
                found[name] = _best_of(loop, p0, np.stack((eps_p * np.cos(a), eps_p * np.sin(a), eps_theta * h), -1))
            elif name == "random_ball":
                a = rng.uniform(0, 2 * np.pi, (n_random, N))
                r = eps_p * np.sqrt(rng.uniform(0, 1, (n_random, N)))
                h = rng.uniform(-eps_theta, eps_theta, (n_random, N))
                found[name] = _best_of(loop, p0, np.stack((r * np.cos(a), r * np.sin(a), h), -1))
            elif name == "constant":
                const = np.repeat(fine[:, None, :], N, axis=1)
                w, b = _best_of(loop, p0, const), _best_of(loop, p0, const, "body")
                found[name] = max((w, b), key=lambda n: loop.run(p0, n[None])[1].max())
            elif name == "rest_zigzag":
                found[name] = _zigzag(loop, p0, eps_p, eps_theta)
            elif name == "delay_flip":
                found[name] = _best_of(loop, p0, _square_waves(N, eps_p, eps_theta), "body")
        if "coordinate_ascent" in strategies:
            start = max(found.values(), key=lambda n: loop.run(p0, n[None])[1].max()) if found else np.zeros((N, 3))
            found["coordinate_ascent"] = _coordinate_ascent(loop, p0, start, fine, ca_window, ca_tail, ca_sweeps)
        for name, noise in found.items():
            probe = AdversaryResult(**shell, worst=Attack(name, d, noise, np.zeros(N + 1), 0, 0, 0, 0, 0))
            att = _attack(name, d, noise, replay(probe))
            if name not in attacks or att.max_V > attacks[name].max_V:
                attacks[name] = att
    worst = max(attacks.values(), key=lambda a: a.max_V)
    return AdversaryResult(**shell, worst=worst, attacks=attacks)


def with_worst(result: AdversaryResult, strategy: str) -> AdversaryResult:
    """The same result with ``strategy``'s attack as the worst (to replay or test one strategy)."""
    return AdversaryResult(**{**result.__dict__, "worst": result.attacks[strategy]})


# ------------------------------------------------------------------ a certificate that is wrong on purpose
def naive_tube_level(e0, eps_p, eps_theta, gains: Gains = PAPER, *, delay=0, T=0.0, v_ref_max=0.0, noise_factor=1.0):
    """A WRONG robust level, of the kind a careless certificate might state.

    Argument (wrong): "the loop drives the measured error to 0, so the true error is at most the measurement
    error plus the lag of d samples": c = max(V(e0), V(|e_xy| = f eps_p + d T v_ref_max, theta_e = f eps_theta)).
    ``delay=0`` ignores the latency; ``noise_factor=0.5`` halves the noise term; ``eps_p = eps_theta = 0`` gives
    the continuous-time tube V(e0) of (20).  It ignores the loop's own response to noise, the sampling and the
    heading lag, and the adversary breaks it.
    """
    r = noise_factor * eps_p + delay * T * v_ref_max
    v_noise = lyapunov(np.array([r, 0.0, noise_factor * eps_theta]), gains)
    return float(max(lyapunov(np.asarray(e0, float), gains), v_noise))
