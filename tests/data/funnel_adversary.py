"""Attacks in the real loop on the funnel around the nominal run (toolkit.verify.funnel).

Each attack is a measure stage (the loop's own ``Sensor`` protocol: ``start``, ``measure``) that injects chosen
errors within the bound, ``|w_p| <= eps_p`` (Euclidean) and ``|w_theta| <= eps_theta``, with the latency ``d`` (the
capture of sample ``max(k - d, 0)`` is used at sample k), into the fleet's real loop (``build_loop`` and ``step``,
collisions detected on the true poses). The attacks:

- ``constant``: constant biases in the robot's body frame at the corners of the bound (the position error at 45,
  135, 225, 315 degrees on the circle ``|w_p| = eps_p``, the heading error ``+-eps_theta``);
- ``square``: the same corners with both signs flipping every ``P`` captures, ``P`` in ``(1, d + 1, 2 (d + 1))``;
- ``greedy``: state feedback on the true pose at each capture ``c``: with ``delta_c`` the true error's deviation from
  the nominal ``e*_c`` (the funnel's coordinates) and ``J_w`` the nominal Jacobian of the sample ``k = c + d`` that
  uses this capture w.r.t. the measurement error (the funnel's ``step_jacobian`` at the nominal), the corner
  ``w = argmax <v, J_w w>`` over the bound, ``v = delta_c / B_c^2`` the gradient of ``sum (delta / B)^2`` with ``B``
  the funnel's boxes (the direction in which the deviation is relatively largest); before any deviation, ``v`` is
  the dominant left singular vector of ``J_w / B``.

Not a proof: a lower bound of the worst deviation, to compare with the funnel (its looseness).
"""

from __future__ import annotations

import dataclasses

import numpy as np


class ErrorSensor:
    """A measure stage whose error at each capture is ``choose(c, x, y, theta) -> (w_b (2, n), w_theta (n,))``.

    ``w_b`` is in each robot's body frame at the capture (rotated to the world frame here); latency ``delay``.
    """

    exact = False

    def __init__(self, choose, delay: int):
        self.choose, self.delay = choose, int(delay)

    def start(self, n, pose0):
        return ()

    def measure(self, memory, k, x, y, theta):
        wb, wt = self.choose(k, x, y, theta)
        c, s = np.cos(theta), np.sin(theta)
        cap = (x + c * wb[0] - s * wb[1], y + s * wb[0] + c * wb[1], theta + wt)
        d = self.delay
        ring = (memory + (cap,))[-(d + 1) :] if memory else (cap,) * (d + 1)
        return ring, ring[0]


def _corners(eps_p, eps_theta):
    a = np.pi / 4 + np.pi / 2 * np.arange(4)
    return [(eps_p * np.cos(t), eps_p * np.sin(t), s * eps_theta) for t in a for s in (1, -1)]


def constant_sensors(eps_p, eps_theta, delay, n):
    """``[(name, sensor)]``: the constant corner biases."""
    out = []
    for bx, by, bt in _corners(eps_p, eps_theta):
        wb, wt = np.tile([[bx], [by]], (1, n)), np.full(n, bt)
        sensor = ErrorSensor(lambda k, x, y, th, wb=wb, wt=wt: (wb, wt), delay)
        out.append((f"constant({bx:+.2g}, {by:+.2g}, {bt:+.2g})", sensor))
    return out


def square_sensors(eps_p, eps_theta, delay, n):
    """``[(name, sensor)]``: the corners flipping sign every P captures."""
    out = []
    for P in sorted({1, delay + 1, 2 * (delay + 1)}):
        for bx, by, bt in _corners(eps_p, eps_theta)[::2]:
            base = np.tile([[bx], [by]], (1, n))

            def choose(k, x, y, th, base=base, bt=bt, P=P):
                s = 1.0 if (k // P) % 2 == 0 else -1.0
                return s * base, np.full(n, s * bt)

            out.append((f"square(P={P}, {bx:+.2g}, {by:+.2g}, {bt:+.2g})", ErrorSensor(choose, delay)))
    return out


def greedy_sensor(ctrl, nom, tube, eps_p, eps_theta):
    """The greedy sign adversary of the module docstring against the funnel ``tube`` around ``nom``."""
    from toolkit.model.unicycle import tracking_error
    from toolkit.verify.funnel import _base, step_jacobian

    K, _, n = nom.measured.shape
    d = nom.delay
    j, es, _, _, _ = _base(ctrl, nom)
    zero = np.zeros((K, 3, n))
    enc = step_jacobian(ctrl, nom, es[:-1], zero, es[j], zero, 0.0, 0.0)
    Jw = 0.5 * (enc["J_lo"] + enc["J_hi"])[..., 6:9]  # (K, n, 3, 3): w.r.t. (w_b, w_theta)
    B = np.maximum(tube.boxes, 1e-12)  # (K + 1, 3, n)
    r = nom.reference

    def choose(c, x, y, th):
        k = min(c + d, K - 1)
        e = np.stack(tracking_error(x, y, th, r[c, 0], r[c, 1], r[c, 2], wrap=False))
        delta = e - es[c]
        wb, wt = np.zeros((2, n)), np.zeros(n)
        for i in range(n):
            J = Jw[k, i]
            v = delta[:, i] / B[c, :, i] ** 2
            if not np.any(v):
                u, _, _ = np.linalg.svd(J / B[min(k + 1, K), :, i][:, None])
                v = u[:, 0] / B[min(k + 1, K), :, i]
            g = J.T @ v  # d <v, J w> / dw
            norm = np.hypot(g[0], g[1])
            wb[:, i] = eps_p * g[:2] / norm if norm > 0 else (eps_p, 0.0)
            wt[i] = eps_theta * (1.0 if g[2] >= 0 else -1.0)
        return wb, wt

    return "greedy", ErrorSensor(choose, d)


def real_run(setup, dry, sensor):
    """The fleet's real loop with ``sensor``: ``(pose (K + 1, 3, n), collided)``."""
    from toolkit.fleet.loop.build import build_loop
    from toolkit.fleet.loop.sampled import step

    lp, K, st = build_loop(dataclasses.replace(setup, clock_rates=dry.rates, sensor=sensor))
    pose = np.empty((K + 1, 3, lp.n))
    collided = False
    for k in range(K):
        st, s = step(st, lp)
        pose[k] = s.x, s.y, s.th
        collided |= bool(st.contact is not None and st.contact[1])
    pose[K] = st.x, st.y, st.th
    return pose, collided


def attack(setup, dry, bound, kinds=("constant", "square", "greedy")):
    """Every attack of ``kinds`` on the funnel of ``setup`` at ``bound``.

    Returns
    -------
    dict
        ``tube`` (the FunnelTube), ``worst`` (largest ``|p - p*|`` seen [m]), ``worst_heading`` [rad], ``ratio``
        (the funnel's largest radius / ``worst``; inf when nothing moved), ``runs``: ``[(name, max deviation [m],
        outside samples, collided)]``.
    """
    from toolkit.verify.funnel import nominal_run
    from toolkit.verify.funnel_causal import causal_funnel

    nom = nominal_run(setup, dry.rates, int(bound.delay))
    tube = causal_funnel(setup.controller, nom, bound.eps_p, bound.eps_theta)  # the declared bound's, as certified
    assert tube.ok, tube.reason
    n = nom.pose.shape[2]
    if bound.eps_p == 0 and bound.eps_theta == 0:
        kinds = ("greedy",)  # no error to choose: every attack is the exact run
    sensors = []
    if "constant" in kinds:
        sensors += constant_sensors(bound.eps_p, bound.eps_theta, int(bound.delay), n)
    if "square" in kinds:
        sensors += square_sensors(bound.eps_p, bound.eps_theta, int(bound.delay), n)
    if "greedy" in kinds:
        sensors.append(greedy_sensor(setup.controller, nom, tube, bound.eps_p, bound.eps_theta))
    runs, worst, worst_h = [], 0.0, 0.0
    for name, sensor in sensors:
        pose, collided = real_run(setup, dry, sensor)
        dev = np.hypot(pose[:, 0] - nom.pose[:, 0], pose[:, 1] - nom.pose[:, 1])
        dth = np.abs(pose[:, 2] - nom.pose[:, 2])
        outside = int(np.count_nonzero(dev > tube.radius) + np.count_nonzero(dth > tube.heading))
        runs.append((name, float(np.max(dev)), outside, collided))
        worst, worst_h = max(worst, float(np.max(dev))), max(worst_h, float(np.max(dth)))
    ratio = float(np.max(tube.radius)) / worst if worst > 0 else np.inf
    return {"tube": tube, "worst": worst, "worst_heading": worst_h, "ratio": ratio, "runs": runs}
