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
If ``delta_k in B_k`` and ``delta_j in B_j``, the mean-value theorem in integral form (each row of ``g_k`` is
smooth on the convex box ``X_k``: the law's heading error stays inside ``(-pi, pi)``, checked, so the wrap of (3) is
a constant shift) gives ``delta_{k+1} = Jbar xi_k + phi_k`` with ``xi_k = (delta_k, delta_j, w_k)`` and
``Jbar = int_0^1 J(x* + s xi) ds``; on ``s in [(i-1)/m, i/m]`` the point lies in ``x* + (i/m) X_k``, so ``Jbar``
lies in the mean of the enclosures over the :data:`PIECES` scaled boxes, ``[J_k]`` (:func:`_averaged`: its radius
is about ``(m + 1) / 2m`` of the one-box enclosure's, the second-order term's 1/2 as m grows), hence

    delta_{k+1} in J_c,k xi_k + [-E_k, E_k],   E_k = R_k |xi|_max + |phi_k|,

a linear map of the previous set plus a box. :func:`propagate` carries the set of ``(delta_k, ..., delta_k-d)`` as a
zonotope (:class:`toolkit.verify.zonotope.Zonotope`: exact linear images; the noise as the octagon circumscribing the
disc; the oldest generators replaced now and then by a box in their principal axes that contains them), with the
rounding of its float products added to the box. If every hull satisfies ``Z_k subset B_k`` (k = 1..K), induction on
k proves ``delta_k in Z_k subset B_k``
for every k and every admissible error sequence: ``delta_0 in Z_0``; if it holds up to k, the step above holds with
the guessed boxes, so ``delta_{k+1} in Z_{k+1} subset B_{k+1}``. Otherwise the guess is enlarged
(``max(B, 1.25 hull)``) and tried again, at most :data:`PASSES` times, and given up earlier when the largest ratio
hull / guess stops decreasing or stays above 1.5 (diverging); if it never closes, no funnel (the first sample and
robot that broke). The declared bound's funnel is proven causally instead (:mod:`toolkit.verify.funnel_causal`:
step ``k`` reads the boxes of samples ``<= k`` only, so no global guess is needed); this global induction proves the
margins' funnels (warm-started) and checks the causal boxes independently (the tests).

The result per robot: ``|p_k - p*_k| <= |delta e_xy| + |delta theta_e| |e*_xy| <= r_k`` (``p = p_r - R(theta) e_xy``;
the zonotope's support function in 4 directions divided by ``cos(pi / 8)``), ``|theta_k - theta*_k| <= th_k``, and
a bound of the applied speed on each sample (the enclosure of v over ``X_k``, at most ``v_max`` by (14)) for the
distance between samples.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from toolkit.model.interval import INTERVAL, IDual, interval_of_two_pi, seed
from toolkit.model.unicycle import tracking_error, wrap_angle, zoh_step
from toolkit.verify.zonotope import Zonotope, box_bounds

__all__ = ["FP_ALLOWANCE", "PASSES", "PIECES", "NominalRun", "FunnelTube", "nominal_run", "step_jacobian", "propagate"]
__all__ += ["funnel_tube", "nominal_with_delay"]

#: Floating-point allowance for the nominal run, per sample and coordinate [m, m, rad], added to the verified bound.
FP_ALLOWANCE = 1e-9
#: Passes of the induction's guess before it gives up.
PASSES = 6
#: Pieces of the segment from the nominal on which the mean Jacobian is enclosed (:func:`_averaged`).
PIECES = 4
_GROW = 1.25
_FIRST = 1.25  # the first guess: the linear propagation times this
_DIVERGES = 1.5  # from the second pass on, a hull this many times its guess: the induction is given up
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
    cache : dict
        What every funnel around this run shares (its error, the verified floating point of its steps): computed
        once, by the first :func:`funnel_tube`.
    """

    T: float
    delay: int
    pose: np.ndarray
    measured: np.ndarray
    reference: np.ndarray
    v_ref: np.ndarray
    omega_ref: np.ndarray
    cache: dict = field(default_factory=dict, compare=False, repr=False)


class _Recorded:
    """A references stage that keeps the last reference it gave (the same values: it calls the loop's own)."""

    def __init__(self, inner):
        self.inner, self.last = inner, None

    def reference(self, k, tau):
        self.last = self.inner.reference(k, tau)
        return self.last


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
    seen = _Recorded(lp.references)  # the step's own reference call, kept (not computed twice)
    lp = with_stages(lp, collisions=None, neighbours=None, references=seen)  # no robot moves by these (planned)
    n = lp.n
    pose, meas, ref = np.empty((K + 1, 3, n)), np.empty((K, 3, n)), np.empty((K + 1, 3, n))
    vw = np.empty((K, 2, n))
    for k in range(K):
        st, s = step(st, lp)
        pose[k] = s.x, s.y, s.th
        meas[k] = s.xm, s.ym, s.thm
        ref[k] = seen.last[1:4]
        vw[k] = s.v_ref, s.w_ref
    pose[K] = st.x, st.y, st.th
    ref[K] = lp.references.reference(K, st.tau)[1:4]
    return NominalRun(float(setup.sample_time), int(delay), pose, meas, ref, vw[:, 0], vw[:, 1])


def nominal_with_delay(nom: NominalRun, ctrl, delay: int) -> NominalRun:
    """The noise-free run on the same references as ``nom`` with another latency, by the one-sample map itself.

    Each sample: the tracking error (3) of the capture ``max(k - delay, 0)`` against ``r(t_k)``, law (15) at the
    references ``nom`` recorded, the exact ZOH arc (:func:`~toolkit.model.unicycle.zoh_step`), in NumPy: the map
    ``g_k`` of :func:`step_jacobian` (whose floating point is verified, so any float sequence is a sound nominal),
    at a fraction of the loop's cost (its stages are not needed once the planned references are recorded).

    Parameters
    ----------
    nom : NominalRun
        A nominal run of the plan (from :func:`nominal_run`).
    ctrl : Kostic2009
        The law.
    delay : int
        Latency [samples].

    Returns
    -------
    NominalRun
    """
    K = nom.v_ref.shape[0]
    r = nom.reference
    pose, meas = np.empty_like(nom.pose), np.empty_like(nom.measured)
    pose[0] = nom.pose[0]
    for k in range(K):
        m = pose[max(k - int(delay), 0)]
        meas[k] = m
        v, w = ctrl(*tracking_error(m[0], m[1], m[2], r[k, 0], r[k, 1], r[k, 2]), nom.v_ref[k], nom.omega_ref[k])
        pose[k + 1] = zoh_step(pose[k, 0], pose[k, 1], pose[k, 2], v, w, nom.T)
    return NominalRun(nom.T, int(delay), pose, meas, r, nom.v_ref, nom.omega_ref)


def error_of(nom: NominalRun):
    """The nominal tracking error (3) at the samples, theta_e unwrapped (``theta_ref - theta``): shape (K + 1, 3, n)."""
    x, r = nom.pose, nom.reference
    e = np.stack(tracking_error(x[:, 0], x[:, 1], x[:, 2], r[:, 0], r[:, 1], r[:, 2], wrap=False), axis=1)
    return e


def _rot(c, s, a, b):
    """``R(phi) (a, b)`` with ``c = cos phi``, ``s = sin phi``."""
    return c * a - s * b, s * a + c * b


def step_jacobian(
    ctrl, nom: NominalRun, e_now, B_now, e_cap, B_cap, eps_p: float, eps_theta: float, ks=None, robots=None
):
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
    ks : ndarray of int, shape (K,), optional
        The samples the rows are (default ``0 .. K - 1``): a window of the run.
    robots : ndarray of int, shape (n,), optional
        The robots the columns are (default all): the robots are independent in the funnel.

    Returns
    -------
    dict
        ``J_lo, J_hi`` (K, n, 3, 9): w.r.t. ``(e_k, e_j, w_b, w_theta)``; ``F_lo, F_hi`` (K, 3, n); ``speed``
        (K, n) ``sup |v|`` [m/s]; ``wraps`` (K, n): the law's heading error may reach +-pi on the box.
    """
    from toolkit.model.interval import constant

    r = nom.reference
    Kall = nom.v_ref.shape[0]
    whole = ks is None and robots is None
    ks = np.arange(Kall) if ks is None else np.asarray(ks)
    robots = slice(None) if robots is None else np.asarray(robots)
    E = [seed(e_now[:, i] - B_now[:, i], e_now[:, i] + B_now[:, i], i, 9) for i in range(3)]
    C = [seed(e_cap[:, i] - B_cap[:, i], e_cap[:, i] + B_cap[:, i], 3 + i, 9) for i in range(3)]
    z = np.zeros_like(e_now[:, 0])
    wx, wy = seed(z - eps_p, z + eps_p, 6, 9), seed(z - eps_p, z + eps_p, 7, 9)
    wt = seed(z - eps_theta, z + eps_theta, 8, 9)

    def frame_shift(a, b):  # R(-theta_r,a) (p_r,b - p_r,a) and theta_r,b - theta_r,a, enclosed (the float refs exact)
        ca, sa = INTERVAL.cos(constant(r[a, 2])), INTERVAL.sin(constant(r[a, 2]))
        dx, dy = constant(r[b, 0]) - r[a, 0], constant(r[b, 1]) - r[a, 1]
        return ca * dx + sa * dy, ca * dy - sa * dx, constant(r[b, 2]) - r[a, 2]

    if "shifts" not in nom.cache:  # constants of the references: the same for every box
        kk = np.arange(Kall)
        nom.cache["shifts"] = (frame_shift(np.maximum(kk - nom.delay, 0), kk), frame_shift(kk, kk + 1))

    def rows(a):  # the window's rows of a cached constant
        return a if whole else IDual(a.lo[ks][:, robots], a.hi[ks][:, robots])

    (Dx, Dy, Dth), (Nx, Ny, Nth) = ([rows(a) for a in sh] for sh in nom.cache["shifts"])
    cw, sw = INTERVAL.cos(wt), INTERVAL.sin(wt)
    c, s = INTERVAL.cos(C[2]), INTERVAL.sin(C[2])
    ax, ay = _rot(c, s, Dx, Dy)
    hx, hy = _rot(cw, -sw, ax + C[0] - wx, ay + C[1] - wy)
    th_raw = C[2] + Dth - wt
    mid = 0.5 * (th_raw.lo + th_raw.hi)
    turns = np.round((mid - wrap_angle(mid)) / (2.0 * np.pi))
    th_hat = th_raw - interval_of_two_pi(turns)
    wraps = ~((th_hat.lo > -np.pi) & (th_hat.hi < np.pi))
    v_ref, omega_ref = (nom.v_ref, nom.omega_ref) if whole else (nom.v_ref[ks][:, robots], nom.omega_ref[ks][:, robots])
    v, w = ctrl(hx, hy, th_hat, v_ref, omega_ref, ops=INTERVAL)
    T = nom.T
    # (1) over one held sample from the robot's own pose: the one chord formula, on intervals
    mx, my, turn = zoh_step(0.0, 0.0, 0.0, v, w, T, ops=INTERVAL)
    c0, s0 = INTERVAL.cos(E[2]), INTERVAL.sin(E[2])
    bx, by = _rot(c0, s0, Nx, Ny)
    qx = bx + E[0] - mx
    qy = by + E[1] - my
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

    One pass of :class:`Zonotope` over the whole run, with sample 0 (the box ``start``) in front: the generators
    of the last :data:`KEEP` samples are kept exactly; every :data:`KEEP` / 2 samples the older half and the
    accumulated part are replaced by ``2 N`` generators that contain them (:func:`reduce_generators`: a box in
    their principal axes plus the residual's axis box). Reducing only generators that the closed loop has
    contracted for many samples, and in their own axes, keeps the wrapping effect small (at 0.5 mm / 2 mrad on
    paper-exp2 the radius is 1.8 mm; 3.1 mm with axis boxes every 80 samples).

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
    hull, radius = Zonotope(start, d, NG.shape[3] + 3).advance(A, Bd, NG, E)
    hull0, radius0 = box_bounds(start, start[:, 0] + start[:, 1])
    return np.concatenate([hull0[None], hull]), np.concatenate([radius0[None], radius])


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
    boxes : ndarray, shape (K + 1, 3, n) or None
        The hulls of the error's deviation ``delta_k`` [m, m, rad] (None when ``not ok``): a warm start for the
        funnel of a nearby bound.
    """

    ok: bool
    reason: str
    radius: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    fp_step: float
    passes: int
    boxes: np.ndarray | None = None

    @classmethod
    def unproven(cls, reason: str, K: int, n: int, v_max: float, fp_step: float, passes: int) -> FunnelTube:
        """No funnel: every bound unknown (``inf``), the speed bound ``v_max`` by (14), and why."""
        inf = np.full((K + 1, n), np.inf)
        return cls(False, reason, inf, inf, np.full((K, n), float(v_max)), fp_step, passes)


def _start_box(nom: NominalRun, e0):
    """Half-widths (n, 3) enclosing ``e(x_0; r_0) - e*_0``: the float error of the nominal initial error, verified."""
    from toolkit.model.interval import constant

    x, r = nom.pose[0], nom.reference[0]
    ex = tracking_error(*(constant(a) for a in x), *(constant(a) for a in r), ops=INTERVAL, wrap=False)
    return np.stack([np.maximum(o.hi - c, c - o.lo) for o, c in zip(ex, e0)], axis=1) + FP_ALLOWANCE


def _base(ctrl, nom: NominalRun):
    """What every funnel around ``nom`` shares, computed once (``nom.cache``): the error, the verified fp, delta_0."""
    key = ("base", id(ctrl))
    if key not in nom.cache:
        K, _, n = nom.measured.shape
        j = np.maximum(np.arange(K) - nom.delay, 0)
        es = error_of(nom)
        zero = np.zeros((K, 3, n))
        point = step_jacobian(ctrl, nom, es[:-1], zero, es[j], zero, 0.0, 0.0)
        nom.cache["point", id(ctrl)] = 0.5 * (point["J_lo"] + point["J_hi"])  # the Jacobian at the nominal
        x1 = es[1:]
        phi = np.maximum(x1 - point["F_lo"], point["F_hi"] - x1)  # verified |g_k(e*_k, ...) - e*_{k+1}|
        fp = float(np.max(phi)) if phi.size else 0.0
        phi = np.transpose(phi, (0, 2, 1)) * (1.0 + 1e-12) + FP_ALLOWANCE  # (K, n, 3)
        nom.cache[key] = (j, es, phi, fp, _start_box(nom, es[0]))
    return nom.cache[key]


def _averaged(ctrl, nom, es, j, Bx, eps_p, eps_theta, pieces, split):
    """``(J_c, R, enclosure over the whole box)``: the segment's mean Jacobian enclosed piece by piece.

    ``g(x* + xi) - g(x*) = (int_0^1 J(x* + s xi) ds) xi``; the piece ``s in [(i - 1) / m, i / m]`` lies in the box
    ``x* + (i / m) X`` (``X`` symmetric), so the integral lies in the mean of the m enclosures over the scaled boxes:
    its radius tends to half of the one-box enclosure's as m grows (the second-order term's 1/2).
    """
    Jc = R = enc = None
    for i in range(1, pieces + 1):
        f = i / pieces
        enc = step_jacobian(ctrl, nom, es[:-1], f * Bx[:-1], es[j], f * Bx[j], f * eps_p, f * eps_theta)
        c, r = split(enc)
        Jc, R = (c, r) if Jc is None else (Jc + c, R + r)
    return Jc / pieces, R * ((1.0 + 1e-12) / pieces), enc


def funnel_tube(
    ctrl,
    nom: NominalRun,
    eps_p: float,
    eps_theta: float,
    names=None,
    guess=None,
    passes: int = PASSES,
    pieces: int = PIECES,
) -> FunnelTube:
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
        A first guess of the boxes of the error's deviation (e.g. the funnel of a nearby bound, scaled); the linear
        propagation otherwise.
    passes : int
        Passes of the induction before it gives up.
    pieces : int
        Pieces of the segment on which the mean Jacobian is enclosed (:func:`_averaged`; 1: one box, the plain
        mean-value form).

    Returns
    -------
    FunnelTube
    """
    K, _, n = nom.measured.shape
    d = nom.delay
    names = list(names) if names is not None else [str(r) for r in range(n)]
    j, es, phi, fp, start = _base(ctrl, nom)
    W = np.array([eps_p, eps_p, eps_theta])[None, None, :]
    noise = _noise_generators(eps_p, eps_theta)

    def split(enc):
        lo, hi = enc["J_lo"], enc["J_hi"]
        mid = 0.5 * (lo + hi)
        return mid, np.maximum(hi - mid, mid - lo) * (1.0 + 1e-12)

    def run(Jc, E):
        return propagate(Jc[..., :3], Jc[..., 3:6], Jc[..., 6:] @ noise, E, start, d)

    if guess is None:
        hull, _ = run(nom.cache["point", id(ctrl)], phi)  # the linear propagation at the nominal (only a guess)
        Bx = _FIRST * np.transpose(hull, (0, 2, 1)) + 1e-9
    else:
        Bx = np.array(guess, dtype=float)
        Bx[0] = np.maximum(Bx[0], start.T)  # delta_0's box is proven (the verified start), never a guess below it
    why, last = "", np.inf
    for it in range(1, passes + 1):
        Jc, R, enc = _averaged(ctrl, nom, es, j, Bx, eps_p, eps_theta, pieces, split)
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
        # (|fl(J G) - J G| <= 6 u |J| |G| per entry; |G| summed is the hull, inside the guess while the induction holds;
        # the float mean of the pieces' centres errs by <= PIECES u |J_c|: 1e-14 covers both)
        E = np.einsum("knij,knj->kni", R + 1e-14 * np.abs(Jc), xi) * (1.0 + 1e-12) + phi
        hull, radius = run(Jc, E)
        hullT = np.transpose(hull, (0, 2, 1))
        if not (np.isfinite(hull).all() and np.isfinite(radius).all()):
            why = "the propagated set is unbounded"
            break
        over = hullT[1:] > Bx[1:]
        if not over.any():
            # |p - p*| <= |delta e_xy| + |delta theta| |e*_xy| (p = p_r - R(theta) e_xy)
            rad = radius + hull[:, :, 2] * np.hypot(es[:, 0], es[:, 1]) * (1.0 + 1e-12)
            speed = np.fmin(enc["speed"], ctrl.v_max)  # |v| <= v_max by (14); fmin: a NaN bound gives v_max
            return FunnelTube(True, "", rad, hull[:, :, 2], speed, fp, it, hullT)
        k, c, r = np.argwhere(over)[0]
        coord = ("x_e", "y_e", "theta_e")[c]
        why = (
            f"robot {names[r]}: the funnel's induction does not close (at t = {(k + 1) * nom.T:.2f} s the {coord} "
            f"deviation bound {float(hullT[k + 1, c, r]):.3g} exceeds the guess {float(Bx[k + 1, c, r]):.3g} after "
            f"{it} passes)"
        )
        worst = float(np.max(hullT[1:] / Bx[1:]))
        if np.max(hull[:, :, :2]) > 1.0 or (it >= 2 and worst > _DIVERGES) or worst > 0.98 * last:
            break  # diverging (or not converging): more passes would only cost time
        last = worst
        Bx = np.maximum(Bx, _GROW * hullT)
    return FunnelTube.unproven(why, K, n, ctrl.v_max, fp, passes)
