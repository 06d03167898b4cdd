"""The funnel around the nominal run: a robust certificate of the sampled-data loop of one planned fleet.

In planned mode every reference is fixed before the run and the initial poses are declared, so the noise-free
sampled run is one deterministic sequence ``x*_k`` (:func:`nominal_run`: the loop's own ``step`` with an exact
sensor of the declared latency). The real run differs from it only through the measurement error. The state is the
tracking error (3) of the true pose, ``e_k = (x_e, y_e, theta_e)`` (theta_e unwrapped), a bijection of the pose at
the fixed reference ``r(t_k)``; in these coordinates the frame rotation does not multiply the deviations (the world
frame's ``delta theta x delta p`` terms are what made a world-frame funnel loose). Per robot, with
``delta_k = e_k - e*_k`` and ``g_k`` the exact one-sample map (:func:`step_jacobian`: the measured error of the
capture ``j(k) = max(k - d, 0)`` against ``r(t_k)``, law (15) at it, the exact ZOH arc)::

    delta_{k+1} = g_k(e*_k + delta_k, e*_j + delta_j, w_k) - g_k(e*_k, e*_j, 0) + phi_k

``w_k`` the measurement error (the position part in the robot's frame: the same disc ``|w_p| <= eps_p``;
``|w_theta| <= eps_theta``; before ``k = d`` the first capture's error is reused, here taken as a fresh one: a
superset), ``phi_k = g_k(e*_k, e*_j, 0) - e*_{k+1}`` the floating-point error of the nominal step, enclosed by
evaluating ``g_k`` at the float nominal in interval arithmetic, plus an allowance :data:`FP_ALLOWANCE` (1e-9 m and
rad per sample) on top of the verified bound (the same for ``delta_0``).

**The induction.** Guess half-widths ``B_k`` (boxes around ``e*_k``; :func:`funnel_tube` starts from the linear
propagation times 1.25). On ``X_k = [e*_k +- B_k] x [e*_j +- B_j] x W`` enclose the Jacobian of ``g_k`` in interval
arithmetic (:mod:`toolkit.model.interval`, outward rounding), all k at once: ``[J_k] = J_c,k + [-R_k, R_k]``.
If ``delta_k in B_k`` and ``delta_j in B_j``, the mean-value theorem (each row of ``g_k`` is smooth on the convex
box ``X_k``: the law's heading error stays inside ``(-pi, pi)``, checked, so the wrap of (3) is a constant shift)
gives ``delta_{k+1} = Jbar xi_k + phi_k`` with ``xi_k = (delta_k, delta_j, w_k)`` and ``Jbar in [J_k]``, hence

    delta_{k+1} in J_c,k xi_k + [-E_k, E_k],   E_k = R_k |xi|_max + |phi_k|,

a linear map of the previous set plus a box. :func:`propagate` carries the set of ``(delta_k, ..., delta_k-d)`` as a
zonotope (exact linear images; the noise as the octagon circumscribing the disc; every :data:`_KEEP` / 2 samples
the oldest generators are boxed, which keeps the interval hull), with the rounding of its float products added to
the box. If every hull satisfies ``Z_k subset B_k`` (k = 1..K), induction on k proves ``delta_k in Z_k subset B_k``
for every k and every admissible error sequence: ``delta_0 in Z_0``; if it holds up to k, the step above holds with
the guessed boxes, so ``delta_{k+1} in Z_{k+1} subset B_{k+1}``. Otherwise the guess is enlarged
(``max(B, 1.25 hull)``) and tried again, :data:`PASSES` times; if it never closes, no funnel (the first sample and
robot that broke).

The result per robot: ``|p_k - p*_k| <= |delta e_xy| + |delta theta_e| |e*_xy| <= r_k`` (``p = p_r - R(theta) e_xy``;
the zonotope's support function in 4 directions divided by ``cos(pi / 8)``), ``|theta_k - theta*_k| <= th_k``, and
a bound of the applied speed on each sample (the enclosure of v over ``X_k``, at most ``v_max`` by (14)) for the
distance between samples.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from toolkit.model.interval import INTERVAL, interval_of_two_pi, seed
from toolkit.model.unicycle import tracking_error, wrap_angle

__all__ = ["FP_ALLOWANCE", "PASSES", "NominalRun", "FunnelTube", "nominal_run", "step_jacobian", "propagate"]
__all__ += ["funnel_tube"]

#: Floating-point allowance for the nominal run, per sample and coordinate [m, m, rad], added to the verified bound.
FP_ALLOWANCE = 1e-9
#: Passes of the induction's guess before it gives up.
PASSES = 6
_GROW = 1.25
_KEEP = 160  # samples whose zonotope generators are kept exactly (older ones are boxed, see propagate)
_OCT = 4  # the noise disc as a zonotope of _OCT segments (a regular 2 _OCT-gon circumscribing it)


@dataclass(frozen=True)
class NominalRun:
    """The noise-free sampled run of a planned fleet, as the loop computes it.

    Attributes
    ----------
    T : float
        Sample time [s].
    delay : int
        Latency of the measurement [samples].
    pose : ndarray, shape (K + 1, 3, n)
        ``x*_k``: ``(x, y, theta)`` at the samples [m, m, rad].
    measured : ndarray, shape (K, 3, n)
        ``m*_k = x*_{max(k - d, 0)}``: the pose the law sees [m, m, rad].
    reference : ndarray, shape (K + 1, 3, n)
        ``r(t_k)``: the reference pose [m, m, rad].
    v_ref, omega_ref : ndarray, shape (K, n)
        The references the law uses on each sample [m/s, rad/s].
    """

    T: float
    delay: int
    pose: np.ndarray
    measured: np.ndarray
    reference: np.ndarray
    v_ref: np.ndarray
    omega_ref: np.ndarray


def nominal_run(setup, rates, delay: int) -> NominalRun:
    """The noise-free run of ``setup`` with the planned clock ``rates`` and a measurement latency of ``delay``.

    Parameters
    ----------
    setup : FleetSetup
        A planned fleet (law (15), ideal actuators, no faults: the funnel's scope).
    rates : ndarray, shape (K, n)
        The plan's clock rates (the dry run's).
    delay : int
        Latency [samples]: the sensor is exact and delivers the capture of sample ``max(k - delay, 0)``.

    Returns
    -------
    NominalRun
    """
    from toolkit.fleet.loop.build import build_loop
    from toolkit.fleet.loop.sampled import step, with_stages
    from toolkit.fleet.stages.sensing import CameraSensor

    sensor = CameraSensor(0.0, 0.0, latency=int(delay)) if delay else None
    lp, K, st = build_loop(replace(setup, clock_rates=np.asarray(rates, dtype=float), sensor=sensor))
    lp = with_stages(lp, collisions=None, neighbours=None)  # neither moves a robot (planned: the clock is a table)
    n = lp.n
    pose, meas, ref = np.empty((K + 1, 3, n)), np.empty((K, 3, n)), np.empty((K + 1, 3, n))
    vw = np.empty((K, 2, n))
    for k in range(K):
        _, xr, yr, thr, _, _ = lp.references.reference(k, st.tau)
        st, s = step(st, lp)
        pose[k] = s.x, s.y, s.th
        meas[k] = s.xm, s.ym, s.thm
        ref[k] = xr, yr, thr
        vw[k] = s.v_ref, s.w_ref
    pose[K] = st.x, st.y, st.th
    ref[K] = lp.references.reference(K, st.tau)[1:4]
    return NominalRun(float(setup.sample_time), int(delay), pose, meas, ref, vw[:, 0], vw[:, 1])


def error_of(nom: NominalRun):
    """The nominal tracking error (3) at the samples, theta_e unwrapped (``theta_ref - theta``): shape (K + 1, 3, n)."""
    x, r = nom.pose, nom.reference
    e = np.stack(tracking_error(x[:, 0], x[:, 1], x[:, 2], r[:, 0], r[:, 1], r[:, 2], wrap=False), axis=1)
    return e


def _rot(c, s, a, b):
    """``R(phi) (a, b)`` with ``c = cos phi``, ``s = sin phi``."""
    return c * a - s * b, s * a + c * b


def step_jacobian(ctrl, nom: NominalRun, e_now, B_now, e_cap, B_cap, eps_p: float, eps_theta: float):
    """Enclosures of the one-sample map in error coordinates and of its Jacobian over the boxes, all k at once.

    The map (module docstring): ``e_{k+1} = g_k(e_k, u(e_hat_k))`` with the measured error
    ``e_hat_k = (R(-w_theta) (R(e_theta,j) D_jk + e_xy,j - w_b), e_theta,j + theta_r,k - theta_r,j - w_theta)``
    (``j = j(k)``, ``D_jk = R(-theta_r,j) (p_r,k - p_r,j)``, ``w_b = R(-theta_j) w_p`` the position error in the
    robot's frame: the same disc) and ``g_k(e, v, omega) = (R(-omega T) (R(e_theta) D_k,k+1 + e_xy - c (cos h,
    sin h)), e_theta + theta_r,k+1 - theta_r,k - omega T)``, ``c = v T sinc(h)``, ``h = omega T / 2``.

    Parameters
    ----------
    ctrl : Kostic2009
        The law (called with :data:`~toolkit.model.interval.INTERVAL`).
    nom : NominalRun
    e_now, e_cap : ndarray, shape (K, 3, n)
        Centres: the error at sample k and at the capture ``j(k)``.
    B_now, B_cap : ndarray, shape (K, 3, n)
        Half-widths of their boxes [m, m, rad].
    eps_p, eps_theta : float
        The measurement bound (the position error's box ``[-eps_p, eps_p]^2`` in the robot frame) [m, rad].

    Returns
    -------
    dict
        ``J_lo, J_hi`` (K, n, 3, 9): w.r.t. ``(e_k, e_j, w_b, w_theta)``; ``F_lo, F_hi`` (K, 3, n); ``speed``
        (K, n) ``sup |v|`` [m/s]; ``wraps`` (K, n): the law's heading error may reach +-pi on the box.
    """
    from toolkit.model.interval import constant

    K = e_now.shape[0]
    r = nom.reference
    j = np.maximum(np.arange(K) - nom.delay, 0)
    E = [seed(e_now[:, i] - B_now[:, i], e_now[:, i] + B_now[:, i], i, 9) for i in range(3)]
    C = [seed(e_cap[:, i] - B_cap[:, i], e_cap[:, i] + B_cap[:, i], 3 + i, 9) for i in range(3)]
    z = np.zeros_like(e_now[:, 0])
    wx, wy = seed(z - eps_p, z + eps_p, 6, 9), seed(z - eps_p, z + eps_p, 7, 9)
    wt = seed(z - eps_theta, z + eps_theta, 8, 9)

    def frame_shift(a, b):  # R(-theta_r,a) (p_r,b - p_r,a) and theta_r,b - theta_r,a, enclosed (the float refs exact)
        ca, sa = INTERVAL.cos(constant(r[a, 2])), INTERVAL.sin(constant(r[a, 2]))
        dx, dy = constant(r[b, 0]) - r[a, 0], constant(r[b, 1]) - r[a, 1]
        return ca * dx + sa * dy, ca * dy - sa * dx, constant(r[b, 2]) - r[a, 2]

    kk = np.arange(K)
    Dx, Dy, Dth = frame_shift(j, kk)
    cw, sw = INTERVAL.cos(wt), INTERVAL.sin(wt)
    c, s = INTERVAL.cos(C[2]), INTERVAL.sin(C[2])
    ax, ay = _rot(c, s, Dx, Dy)
    hx, hy = _rot(cw, -sw, ax + C[0] - wx, ay + C[1] - wy)
    th_raw = C[2] + Dth - wt
    mid = 0.5 * (th_raw.lo + th_raw.hi)
    turns = np.round((mid - wrap_angle(mid)) / (2.0 * np.pi))
    th_hat = th_raw - interval_of_two_pi(turns)
    wraps = ~((th_hat.lo > -np.pi) & (th_hat.hi < np.pi))
    v, w = ctrl(hx, hy, th_hat, nom.v_ref, nom.omega_ref, ops=INTERVAL)
    T = nom.T
    half = 0.5 * w * T
    chord = v * T * INTERVAL.sinc(half)
    Nx, Ny, Nth = frame_shift(kk, kk + 1)
    c0, s0 = INTERVAL.cos(E[2]), INTERVAL.sin(E[2])
    bx, by = _rot(c0, s0, Nx, Ny)
    qx = bx + E[0] - chord * INTERVAL.cos(half)
    qy = by + E[1] - chord * INTERVAL.sin(half)
    turn = w * T
    out = (*_rot(INTERVAL.cos(turn), -INTERVAL.sin(turn), qx, qy), E[2] + Nth - turn)
    J_lo = np.stack([o.glo for o in out], axis=0)  # (3, 9, K, n)
    J_hi = np.stack([o.ghi for o in out], axis=0)
    return {
        "J_lo": np.transpose(J_lo, (2, 3, 0, 1)),
        "J_hi": np.transpose(J_hi, (2, 3, 0, 1)),
        "F_lo": np.stack([o.lo for o in out], axis=1),
        "F_hi": np.stack([o.hi for o in out], axis=1),
        "speed": np.maximum(np.abs(v.lo), np.abs(v.hi)),
        "wraps": wraps,
    }


def _noise_generators(eps_p: float, eps_theta: float):
    """The measurement error as zonotope generators, shape (3, _OCT + 1): a 2 _OCT-gon around the disc, a segment."""
    a = np.pi * np.arange(_OCT) / _OCT
    half = eps_p * np.tan(np.pi / (2 * _OCT)) * (1.0 + 1e-12)  # side of the circumscribed regular polygon / 2
    G = np.zeros((3, _OCT + 1))
    G[0, :_OCT], G[1, :_OCT], G[2, _OCT] = half * np.cos(a), half * np.sin(a), eps_theta
    return G


def propagate(A, Bd, NG, E, start, d: int):
    """Zonotope of ``(delta_k, ..., delta_k-d)`` of every robot: ``delta_{k+1} = A delta_k + B (delta_j(k) + w) + box``.

    The generators of the last :data:`_KEEP` samples are kept exactly; every :data:`_KEEP` / 2 samples the older half
    and the accumulated box are replaced by their interval hull (N axis generators: the hull is unchanged). Boxing
    only generators that the closed loop has contracted for many samples keeps the wrapping effect small.

    Parameters
    ----------
    A, Bd : ndarray, shape (K, n, 3, 3)
        The Jacobians' midpoints w.r.t. ``delta_k`` and ``delta_j(k)``.
    NG : ndarray, shape (K, n, 3, q)
        The measurement error's generators mapped by the Jacobian's midpoint.
    E : ndarray, shape (K, n, 3)
        Half-widths of the box added at each step (remainder and floating point) [m, m, rad].
    start : ndarray, shape (n, 3)
        Half-widths of the box of ``delta_0`` (every delayed copy is ``delta_0`` too).
    d : int
        Latency [samples].

    Returns
    -------
    hull : ndarray, shape (K + 1, n, 3)
        Half-widths of the interval hull of ``delta_k`` [m, m, rad] (rounded up).
    radius : ndarray, shape (K + 1, n)
        An upper bound of the Euclidean norm of the position part [m]: the support function in the directions
        0, 45, 90, 135 degrees divided by ``cos(pi / 8)``.
    """
    K, n = A.shape[:2]
    N = 3 * (d + 1)
    # noise and box generators of every step at once: (K, n, 3, q + 3)
    step_gens = np.concatenate([NG, E[..., None] * np.eye(3)], axis=3)
    per = step_gens.shape[3]
    cap = N + per * _KEEP
    G = np.zeros((n, N, cap))
    for b in range(d + 1):
        G[:, 3 * b : 3 * b + 3, :3] = start[:, :, None] * np.eye(3)
    g = N  # columns [0, N): the accumulated box; then the kept generators, oldest first
    hull, diag = np.zeros((K + 1, n, 3)), np.zeros((K + 1, n))
    hull[0] = start
    c = 1.0 / np.sqrt(2.0)
    for k in range(K):
        if g + per > cap:  # box the accumulated box and the older half of the kept generators
            cut = N + per * (_KEEP // 2)
            box = np.abs(G[:, :, :cut]).sum(axis=2)
            rest = G[:, :, cut:g].copy()
            G[:, :, :N] = box[:, :, None] * np.eye(N)
            G[:, :, N : N + rest.shape[2]] = rest
            g = N + rest.shape[2]
        act = G[:, :, :g]
        top = A[k] @ act[:, :3] + Bd[k] @ act[:, 3 * d : 3 * d + 3]
        if d:
            act[:, 3:] = act[:, : 3 * d].copy()
        act[:, :3] = top
        G[:, :3, g : g + per] = step_gens[k]
        G[:, 3:, g : g + per] = 0.0
        g += per
        a = np.abs(G[:, :, :g])
        h = a.sum(axis=2) * (1.0 + 1e-12)
        hull[k + 1] = h[:, :3]
        diag[k + 1] = np.maximum(np.abs(G[:, 0, :g] + G[:, 1, :g]), np.abs(G[:, 0, :g] - G[:, 1, :g])).sum(axis=1) * c
    radius = np.maximum(np.maximum(hull[:, :, 0], hull[:, :, 1]), diag) * ((1.0 + 1e-12) / np.cos(np.pi / 8))
    return hull, radius


@dataclass(frozen=True)
class FunnelTube:
    """The funnel of every robot around its nominal run (module docstring), or why there is none.

    Attributes
    ----------
    ok : bool
        The induction closed: every bound below holds for every admissible measurement sequence.
    reason : str
        Why not (the robot, the sample, what broke); empty when ``ok``.
    radius : ndarray, shape (K + 1, n)
        ``|p_k - p*_k| <= radius`` [m].
    heading : ndarray, shape (K + 1, n)
        ``|theta_k - theta*_k| <= heading`` [rad].
    speed : ndarray, shape (K, n)
        ``|v_k| <=`` this on sample k [m/s] (at most v_max).
    fp_step : float
        The largest verified floating-point error of one nominal step [m or rad] (before the allowance).
    passes : int
        Passes the induction took.
    """

    ok: bool
    reason: str
    radius: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    fp_step: float
    passes: int


def _start_box(nom: NominalRun, e0):
    """Half-widths (n, 3) enclosing ``e(x_0; r_0) - e*_0``: the float error of the nominal initial error, verified."""
    from toolkit.model.interval import constant

    x, r = nom.pose[0], nom.reference[0]
    ex = tracking_error(*(constant(a) for a in x), *(constant(a) for a in r), ops=INTERVAL, wrap=False)
    return np.stack([np.maximum(o.hi - c, c - o.lo) for o, c in zip(ex, e0)], axis=1) + FP_ALLOWANCE


def funnel_tube(ctrl, nom: NominalRun, eps_p: float, eps_theta: float, names=None, guess=None) -> FunnelTube:
    """The funnel around ``nom`` for measurement errors ``|w_p| <= eps_p``, ``|w_theta| <= eps_theta`` (docstring).

    Parameters
    ----------
    ctrl : Kostic2009
        The law.
    nom : NominalRun
        The nominal run (its ``delay`` is the latency certified).
    eps_p, eps_theta : float
        The measurement bound [m, rad].
    names : sequence of str, optional
        Robot names for the reason.
    guess : ndarray, shape (K + 1, 3, n), optional
        A first guess of the boxes of the error's deviation (e.g. the funnel of a nearby bound); the linear
        propagation otherwise.

    Returns
    -------
    FunnelTube
    """
    K, _, n = nom.measured.shape
    d = nom.delay
    names = list(names) if names is not None else [str(r) for r in range(n)]
    j = np.maximum(np.arange(K) - d, 0)
    es = error_of(nom)
    W = np.array([eps_p, eps_p, eps_theta])[None, None, :]
    noise = _noise_generators(eps_p, eps_theta)
    zero = np.zeros((K, 3, n))
    point = step_jacobian(ctrl, nom, es[:-1], zero, es[j], zero, 0.0, 0.0)
    x1 = es[1:]
    phi = np.maximum(x1 - point["F_lo"], point["F_hi"] - x1)  # verified |g_k(e*_k, ...) - e*_{k+1}|
    fp = float(np.max(phi)) if phi.size else 0.0
    phi = np.transpose(phi, (0, 2, 1)) * (1.0 + 1e-12) + FP_ALLOWANCE  # (K, n, 3)
    start = _start_box(nom, es[0])

    def split(enc):
        lo, hi = enc["J_lo"], enc["J_hi"]
        mid = 0.5 * (lo + hi)
        return mid, np.maximum(hi - mid, mid - lo) * (1.0 + 1e-12)

    def run(Jc, E):
        return propagate(Jc[..., :3], Jc[..., 3:6], Jc[..., 6:] @ noise, E, start, d)

    if guess is None:
        lin = step_jacobian(ctrl, nom, es[:-1], zero, es[j], zero, eps_p, eps_theta)
        hull, _ = run(split(lin)[0], phi)
        Bx = _GROW * np.transpose(hull, (0, 2, 1)) + 1e-9
    else:
        Bx = np.array(guess, dtype=float)
    why = ""
    for it in range(1, PASSES + 1):
        enc = step_jacobian(ctrl, nom, es[:-1], Bx[:-1], es[j], Bx[j], eps_p, eps_theta)
        Jc, R = split(enc)
        if enc["wraps"].any():
            k, r = np.argwhere(enc["wraps"])[0]
            why = f"robot {names[r]} at t = {k * nom.T:.2f} s: the heading error's box reaches +-pi, where (3) wraps"
            break
        if not (np.isfinite(Jc).all() and np.isfinite(R).all()):
            why = "the Jacobian's enclosure is unbounded (the box is too large)"
            break
        xi = np.concatenate(
            [np.transpose(Bx[:-1], (0, 2, 1)), np.transpose(Bx[j], (0, 2, 1)), np.broadcast_to(W, (K, n, 3))], axis=2
        )
        # the remainder, the nominal's floating point, and the rounding of propagate's float products
        # (|fl(J G) - J G| <= 6 u |J| |G| per entry; |G| summed is the hull, inside the guess while the induction holds)
        E = np.einsum("knij,knj->kni", R + 1e-14 * np.abs(Jc), xi) * (1.0 + 1e-12) + phi
        hull, radius = run(Jc, E)
        hullT = np.transpose(hull, (0, 2, 1))
        over = hullT[1:] > Bx[1:]
        if not over.any():
            # |p - p*| <= |delta e_xy| + |delta theta| |e*_xy| (p = p_r - R(theta) e_xy)
            rad = radius + hull[:, :, 2] * np.hypot(es[:, 0], es[:, 1]) * (1.0 + 1e-12)
            return FunnelTube(True, "", rad, hull[:, :, 2], np.minimum(enc["speed"], ctrl.v_max), fp, it)
        k, c, r = np.argwhere(over)[0]
        coord = ("x_e", "y_e", "theta_e")[c]
        why = (
            f"robot {names[r]}: the funnel's induction does not close (at t = {(k + 1) * nom.T:.2f} s the {coord} "
            f"deviation bound {float(hullT[k + 1, c, r]):.3g} exceeds the guess {float(Bx[k + 1, c, r]):.3g} after "
            f"{it} passes)"
        )
        if not np.isfinite(hull).all() or np.max(hull[:, :, :2]) > 1.0:
            break
        Bx = np.maximum(Bx, _GROW * hullT)
    inf = np.full((K + 1, n), np.inf)
    return FunnelTube(False, why, inf, inf, np.full((K, n), float(ctrl.v_max)), fp, PASSES)
