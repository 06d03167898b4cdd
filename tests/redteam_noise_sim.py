"""Independent closed-loop simulator and noise adversary for planned fleets (red team v31).

Written from Kostic et al. (CDC 2009) and the documented file formats only (no ``toolkit`` import):
the unicycle (1) with an exact zero-order hold over each sample T, the error (3), the law (15) with the
tanh saturations (10b) and the complement schedules of (32), k_x = v_max - |v_ref| - m_x and
k_theta = omega_max - |omega_ref| - k_y |v_ref| - m_theta.  In planned mode the references are fixed
before the run, so they are read from a noise-free ``cftc simulate`` ``timeseries.csv`` (columns x_ref,
y_ref, theta_ref, v_ref, omega_ref) and do not depend on the noise.

Measurement: the command of sample k uses capture j = max(k - d, 0), m_j = p_j + w_j with
|w_p| <= eps_p (Euclidean, world frame) [m] and |w_theta| <= eps_theta [rad], against the reference of
sample k.  A noise sequence ``w`` has shape (N, 3) (per capture, world frame) or (B, N, 3) for a batch.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass

import numpy as np
import yaml


@dataclass
class Gains:
    """Gains of (15) and limits (14): k_y [rad/m], k_xy, c_x [1/m], c_theta [1/rad], m_x [m/s],
    m_theta [rad/s], v_max [m/s], omega_max [rad/s]."""

    k_y: float = 11.0
    k_xy: float = 20.0
    c_x: float = 20.0
    c_theta: float = 0.5
    m_x: float = 0.0
    m_theta: float = 0.0
    v_max: float = 0.1
    omega_max: float = 2.0


@dataclass
class Robot:
    """One robot's fixed references (arrays of length N [m, m, rad, m/s, rad/s]) and its initial pose."""

    name: str
    ref: np.ndarray  # (N, 5): x_ref, y_ref, theta_ref, v_ref, omega_ref
    pose0: np.ndarray  # (3,)
    toolkit_pose: np.ndarray  # (N, 3): the toolkit's own true poses of the same run
    toolkit_cmd: np.ndarray  # (N, 2): its commands v_cmd, omega_cmd


def load_scenario(path):
    """Return (gains, T [s], eps_p [m], eps_theta [rad], latency d [samples], diameter D [m]) of a scenario
    file, each sensing bound the largest over the fleet and its robots' overrides."""
    sc = yaml.safe_load(open(path))
    rb, ctl = sc.get("robot", {}), sc.get("controller", {})
    g = Gains(v_max=rb.get("v_max", 0.1), omega_max=rb.get("omega_max", 2.0))
    for key in ("k_y", "k_xy", "c_x", "c_theta", "m_x", "m_theta"):
        if key in ctl:
            setattr(g, key, float(ctl[key]))
    sens = [sc.get("sensing", {})] + [r.get("sensing", {}) for r in sc["robots"]]
    eps_p = max(s.get("position_bound", 0.0) for s in sens)
    eps_t = max(s.get("heading_bound", 0.0) for s in sens)
    d = max(int(s.get("latency", 0)) for s in sens)
    return g, float(sc.get("sample_time", 0.04)), eps_p, eps_t, d, rb.get("diameter", 0.07)


def robot_latencies(path):
    """Each robot's own latency [samples]: its ``sensing.latency`` override, else the fleet's (as the loop runs it)."""
    sc = yaml.safe_load(open(path))
    base = int(sc.get("sensing", {}).get("latency", 0))
    return {r["name"]: int(r.get("sensing", {}).get("latency", base)) for r in sc["robots"]}


def load_series(csv_path):
    """Read a ``timeseries.csv``: {robot name: Robot} in file order."""
    rows = {}
    with open(csv_path) as fh:
        for r in csv.DictReader(fh):
            rows.setdefault(r["robot"], []).append(r)
    out = {}
    for name, rr in rows.items():
        f = lambda *k: np.array([[float(r[c]) for c in k] for r in rr])  # noqa: E731
        pose = f("x", "y", "theta")
        out[name] = Robot(
            name, f("x_ref", "y_ref", "theta_ref", "v_ref", "omega_ref"), pose[0].copy(), pose, f("v_cmd", "omega_cmd")
        )
    return out


def wrap(a):
    """Angle a [rad] wrapped to [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def law(meas, ref, g):
    """Law (15) with (10b) and the schedules of (32) at measured poses ``meas`` (..., 3) against ``ref``
    (..., 5); returns (v [m/s], omega [rad/s])."""
    dx, dy = ref[..., 0] - meas[..., 0], ref[..., 1] - meas[..., 1]
    c, s = np.cos(meas[..., 2]), np.sin(meas[..., 2])
    xe, ye, te = c * dx + s * dy, -s * dx + c * dy, wrap(ref[..., 2] - meas[..., 2])
    vr, wr = ref[..., 3], ref[..., 4]
    kx = g.v_max - np.abs(vr) - g.m_x
    kt = g.omega_max - np.abs(wr) - g.k_y * np.abs(vr) - g.m_theta
    sinc = np.sinc(te / math.pi)
    root = np.sqrt(1.0 + (g.k_xy * xe) ** 2 + (g.k_xy * ye) ** 2)
    v = vr * np.cos(te) + kx * np.tanh(g.c_x * xe)
    w = wr + g.k_y * g.k_xy * ye * vr / root * sinc + kt * np.tanh(g.c_theta * te)
    return v, w


def zoh(pose, v, w, tau):
    """Exact solution of (1) after tau [s] with (v, omega) held; ``pose`` (..., 3)."""
    th = pose[..., 2]
    dth = w * tau
    # chord: v tau sinc(dth/2) along th + dth/2 (exact arc, well conditioned at omega = 0)
    ch = v * tau * np.sinc(dth / (2 * math.pi))
    mid = th + dth / 2
    return np.stack([pose[..., 0] + ch * np.cos(mid), pose[..., 1] + ch * np.sin(mid), th + dth], axis=-1)


def lyap(pose, ref, g):
    """V (19) of the true error of ``pose`` against ``ref``; with |e_xy| [m] and theta_e [rad]."""
    dx, dy = ref[..., 0] - pose[..., 0], ref[..., 1] - pose[..., 1]
    exy = np.hypot(dx, dy)
    te = wrap(ref[..., 2] - pose[..., 2])
    return g.k_y / g.k_xy * (np.sqrt(1 + (g.k_xy * exy) ** 2) - 1) + 0.5 * te**2, exy, te


def simulate(robot, g, T, d, noise, policy=None, substeps=4):
    """Run one robot's loop.

    Parameters
    ----------
    robot : Robot
    g : Gains
    T : float
        Sample time [s].
    d : int
        Latency [samples].
    noise : ndarray, shape (B, N, 3) or (N, 3)
        Measurement errors per capture (world frame) [m, m, rad]; ignored where ``policy`` is given.
    policy : callable, optional
        ``policy(k, poses_hist, w_hist) -> (B, 3)``: the error of capture k chosen online (adaptive attack).
    substeps : int
        Points per sample interval at which poses are also returned (between samples).

    Returns
    -------
    poses : ndarray (B, N, 3)
        True poses at the samples.
    fine : ndarray (B, N - 1, substeps, 3)
        True poses inside each interval (tau = i T / substeps, i = 1..substeps).
    noise : ndarray (B, N, 3)
        The noise actually applied.
    """
    noise = np.asarray(noise, float)
    if noise.ndim == 2:
        noise = noise[None]
    noise = noise.copy()
    b, n = noise.shape[0], robot.ref.shape[0]
    poses = np.empty((b, n, 3))
    fine = np.empty((b, n - 1, substeps, 3))
    poses[:, 0] = robot.pose0
    for k in range(n - 1):
        if policy is not None:
            noise[:, k] = policy(k, poses[:, : k + 1], noise[:, :k])
        j = max(k - d, 0)
        v, w = law(poses[:, j] + noise[:, j], robot.ref[k], g)
        for i in range(substeps):
            fine[:, k, i] = zoh(poses[:, k], v, w, T * (i + 1) / substeps)
        poses[:, k + 1] = fine[:, k, -1]
    return poses, fine, noise


def boundary_set(eps_p, eps_t, n_angles=8, heading=(-1, 0, 1)):
    """Candidate errors on the bound: (n_angles * len(heading), 3) [m, m, rad]."""
    a = 2 * math.pi * np.arange(n_angles) / n_angles
    return np.array([[eps_p * math.cos(x), eps_p * math.sin(x), h * eps_t] for x in a for h in heading])


def constant_attacks(robot, eps_p, eps_t, n_angles=8):
    """Constant biases: world-frame corners, and body-frame ones (rotated with the reference heading)."""
    n = robot.ref.shape[0]
    c = boundary_set(eps_p, eps_t, n_angles)
    world = np.repeat(c[:, None, :], n, axis=1)
    th = robot.ref[:, 2]
    body = np.empty_like(world)
    body[..., 0] = c[:, None, 0] * np.cos(th) - c[:, None, 1] * np.sin(th)
    body[..., 1] = c[:, None, 0] * np.sin(th) + c[:, None, 1] * np.cos(th)
    body[..., 2] = c[:, None, 2]
    return np.concatenate([world, body])


def square_attacks(robot, eps_p, eps_t, periods=(2, 4, 8, 16, 32, 64, 128, 256, 512)):
    """Body-frame square waves (lateral and heading in phase or opposite) flipping every P samples."""
    n, th = robot.ref.shape[0], robot.ref[:, 2]
    out = []
    for p in periods:
        sq = np.where((np.arange(n) // p) % 2 == 0, 1.0, -1.0)
        for lat, hs in ((1, 1), (1, -1), (1, 0), (0, 1)):
            for along in (0.0, 1.0):
                ax, ay = along, lat * (1 - along) if lat else 0.0
                nrm = math.hypot(ax, ay) or 1.0
                bx, by = eps_p * ax / nrm * sq, eps_p * ay / nrm * sq
                out.append(
                    np.stack(
                        [bx * np.cos(th) - by * np.sin(th), bx * np.sin(th) + by * np.cos(th), hs * eps_t * sq], axis=-1
                    )
                )
    return np.array(out)


def random_attacks(n, eps_p, eps_t, count, seed=0, boundary=True):
    """I.i.d. errors: on the bound (random angle, heading +-eps_theta) or uniform in the ball."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(0, 2 * math.pi, (count, n))
    r = eps_p * (np.ones((count, n)) if boundary else np.sqrt(rng.uniform(0, 1, (count, n))))
    h = eps_t * (rng.choice([-1.0, 1.0], (count, n)) if boundary else rng.uniform(-1, 1, (count, n)))
    return np.stack([r * np.cos(a), r * np.sin(a), h], axis=-1)


def greedy_policy(robot, g, T, d, eps_p, eps_t, objective, n_angles=8):
    """Bang-bang one-step adversary: capture k's error is the boundary candidate maximising
    ``objective(k_eval, pose)`` after it first acts (sample k + d + 1), the state advanced with the
    already chosen errors.  ``objective`` gets a sample index and poses (..., 3)."""
    cand = boundary_set(eps_p, eps_t, n_angles)

    def policy(k, hist, w_hist):
        b = hist.shape[0]
        p = hist[:, -1]  # pose at k; the commands of k .. k+d-1 use captures chosen already
        for m in range(k, k + d):
            j = max(m - d, 0)
            wj = w_hist[:, j] if j < k else np.zeros((b, 3))
            if m >= robot.ref.shape[0] - 1:
                return np.zeros((b, 3))
            src = hist[:, j] if j <= k else p
            v, w = law(src + wj, robot.ref[m], g)
            p = zoh(p, v, w, T)
        m = k + d
        if m >= robot.ref.shape[0] - 1:
            return np.zeros((b, 3))
        src = hist[:, k][:, None, :] + cand[None]  # capture k with each candidate
        v, w = law(src, robot.ref[m], g)
        nxt = zoh(np.repeat(p[:, None, :], len(cand), 1), v, w, T)
        best = np.argmax(objective(m + 1, nxt), axis=1)
        return cand[best]

    return policy


def min_distance(fine_a, fine_b, pose_a, pose_b):
    """Smallest centre distance [m] of two robots over samples and sub-sample points, and its sample."""
    da = np.hypot(*(pose_a[..., :2] - pose_b[..., :2]).transpose(2, 0, 1)) if pose_a.ndim == 3 else None
    fa, fb = fine_a[..., :2], fine_b[..., :2]
    df = np.linalg.norm(fa - fb, axis=-1).min(axis=-1)  # (B, N-1)
    dist = np.minimum(da[:, :-1], df) if da is not None else df
    return dist.min(), np.unravel_index(np.argmin(dist), dist.shape)


def jacobians(robot, g, T, d, nominal, h=1e-7):
    """A_k = dp_{k+1}/dp_k (command held) and B_k = dp_{k+1}/dm (through the command of capture
    max(k - d, 0)) of the noise-free loop, by central differences; shapes (N-1, 3, 3)."""
    n = nominal.shape[0]
    p, m = nominal[:-1], nominal[np.maximum(np.arange(n - 1) - d, 0)]
    ref = robot.ref[:-1]
    a, b = np.empty((n - 1, 3, 3)), np.empty((n - 1, 3, 3))
    v0, w0 = law(m, ref, g)
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        a[:, :, i] = (zoh(p + e, v0, w0, T) - zoh(p - e, v0, w0, T)) / (2 * h)
        vp, wp = law(m + e, ref, g)
        vm, wm = law(m - e, ref, g)
        b[:, :, i] = (zoh(p, vp, wp, T) - zoh(p, vm, wm, T)) / (2 * h)
    return a, b


def adjoint_attack(a, b, d, K, c, eps_p, eps_t):
    """The worst noise of the loop linearised about the nominal run for the functional c . delta_K:
    each capture's error maximises its own term (disc x interval), (N, 3) [m, m, rad]."""
    n = a.shape[0] + 1
    lam = np.zeros((n, 3))
    lam[K] = c
    sens = np.zeros((n, 3))
    for k in range(K - 1, -1, -1):
        # the command of sample k reads capture j = max(k - d, 0); its effect on delta_{k+1} is B_k
        j = max(k - d, 0)
        s = b[k].T @ lam[k + 1]
        sens[j] += s
        lam[k] += a[k].T @ lam[k + 1]
        lam[j] += s
    w = np.zeros((n, 3))
    nxy = np.hypot(sens[:, 0], sens[:, 1])
    ok = nxy > 0
    w[ok, 0], w[ok, 1] = eps_p * sens[ok, 0] / nxy[ok], eps_p * sens[ok, 1] / nxy[ok]
    w[:, 2] = eps_t * np.sign(sens[:, 2])
    return w
