"""Robust tracking tubes of the sampled-data loop: ZOH at T, bounded measurement error, a latency of d samples.

The loop that runs (:mod:`toolkit.fleet.loop`): at ``t_k = k T`` the camera delivers the pose captured at sample
``k - d`` (the first capture before ``k = d``) plus an error ``|delta_p| <= eps_p`` (Euclidean) and
``|delta_theta| <= eps_theta``; the error (3) of that pose is taken against the *current* reference pose
``r(t_k)``; the law (15) at ``(e_hat_k, v_ref,k, omega_ref,k)`` is held over ``[t_k, t_k + T)``. The argument,
each step a claim of :mod:`derivations.robust`:

1. **Identity.** With the applied input ``u = u*(e, r) + (dv, dw)`` along (4),
   ``dV/dt = -W(e, r) - (k_y k_xy x_e / root) dv - theta_e dw`` with ``-W`` the right side of (20).
2. **Deviation bounds.** On ``[t_k, t_k + T)``, ``(dv, dw) = u*(e_hat_k, r_k) - u*(e(t), r(t))``; the law's
   Lipschitz bounds (:func:`deviation_bounds`) turn the measurement error ``e_hat_k - e_k`` (noise, the robot's
   motion over ``d T`` in its own frame, the rotation of ``e_xy`` by the heading change), the drift
   ``e(t) - e_k`` within the sample (from (4) with the held input) and the reference's change ``r(t) - r_k``
   into ``|dv| <= dv_bar`` and ``|dw| <= dw_bar``.
3. **The sup.** On ``{V <= c}``: ``dV/dt <= g(c) = A + B`` with
   ``A = sup_x (k_y k_xy x / root)(dv_bar - k_x sigma_x(c_x x))_+`` and
   ``B = sup_theta theta (dw_bar - k_theta sigma_theta(c_theta theta))_+`` (:func:`growth_rate`), bounded in
   closed form from the concavity of ``sigma`` on ``[0, inf)``: ``sigma(s) >= sigma(s*) s / s*`` on ``[0, s*]``.
4. **Comparison.** ``V(t) <= V_bar(t)`` with ``V_bar' = g_k(C_k)`` on each sample, ``C_k`` an upper bound of
   ``V`` on that sample (:func:`robust_tube`); the tube is ``rho(t) = tube_radius(V_bar(t))``,
   ``theta_bar(t) = sqrt(2 V_bar(t))``.

V (19) is not strict: ``W`` vanishes on ``x_e = theta_e = 0`` whatever ``y_e``, so ``g(c) > 0`` for every
``c`` once there is any noise, latency or sampling, and ``V_bar`` grows with time. The certificate is for a
finite horizon (the run's duration); a strict Lyapunov function would give a bound that does not grow.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from toolkit.errors import ParameterError

__all__ = [
    "LawBounds",
    "MeasurementBound",
    "ReferenceIntervals",
    "TubeStatus",
    "RobustTube",
    "deviation_bounds",
    "measurement_error",
    "growth_rate",
    "robust_tube",
    "rho_of",
    "sup_sector",
    "gaussian_bound",
]


def rho_of(V, k_y: float, k_xy: float):
    """``|e_xy| <= rho(V)`` on ``{V <= c}`` [m]: (19) at theta_e = 0, ``sqrt(u (2 + u)) / k_xy``, u = V k_xy / k_y."""
    u = np.asarray(V, dtype=float) * k_xy / k_y
    return np.sqrt(u * (2 + u)) / k_xy


def _sat_inverse(name: str, u):
    """``s`` with ``sigma(s) = u`` for ``0 <= u < 1`` (tanh: artanh; rational (10a): ``u / sqrt(1 - u^2)``)."""
    u = np.clip(u, 0.0, 1.0 - 1e-15)
    return np.arctanh(u) if name == "tanh" else u / np.sqrt(1.0 - u * u)


def _sat(name: str, s):
    return np.tanh(s) if name == "tanh" else s / np.sqrt(1.0 + s * s)


@dataclass(frozen=True)
class LawBounds:
    """The constants of law (15) that the robust argument needs, read from a :class:`Kostic2009`.

    Attributes
    ----------
    k_y, k_xy, c_x, c_theta : float
        Gains of (15) [rad/m, 1/m, 1/m, 1/rad].
    v_max, omega_max : float
        Input limits (14) [m/s, rad/s].
    sat_x, sat_theta : str
        Saturation families (``"tanh"`` (10b) or ``"rational"`` (10a)); both have ``0 <= sigma' <= 1`` and are
        concave on ``[0, inf)``.
    k_x_const, k_theta_const : float or None
        A constant gain, or None for the complement of the references (32) minus ``k_x_margin``/``k_theta_margin``.
    """

    k_y: float
    k_xy: float
    c_x: float
    c_theta: float
    v_max: float
    omega_max: float
    sat_x: str = "tanh"
    sat_theta: str = "tanh"
    k_x_const: float | None = None
    k_theta_const: float | None = None
    k_x_margin: float = 0.0
    k_theta_margin: float = 0.0

    def __post_init__(self):
        for f in ("k_y", "k_xy", "c_x", "c_theta", "v_max", "omega_max"):
            v = float(getattr(self, f))
            if not (np.isfinite(v) and v > 0):
                raise ParameterError(f"{f}: must be a positive number, got {v!r}")
        for f in ("sat_x", "sat_theta"):
            if getattr(self, f) not in ("tanh", "rational"):
                raise ParameterError(f"{f}: must be 'tanh' or 'rational', got {getattr(self, f)!r}")

    @classmethod
    def from_controller(cls, ctrl) -> LawBounds:
        """The bounds of a :class:`~toolkit.controllers.kostic2009.Kostic2009` (ParameterError for another law)."""
        from toolkit.controllers.base import ConstantGain
        from toolkit.controllers.kostic2009 import Kostic2009

        if not isinstance(ctrl, Kostic2009):
            raise ParameterError(f"controller: the robust certificate covers law (15) only, got {type(ctrl).__name__}")
        kx, kt = ctrl.k_x, ctrl.k_theta
        return cls(
            *(float(getattr(ctrl, f)) for f in ("k_y", "k_xy", "c_x", "c_theta", "v_max", "omega_max")),
            sat_x=ctrl.saturation_x.name,
            sat_theta=ctrl.saturation_theta.name,
            k_x_const=float(kx.value) if isinstance(kx, ConstantGain) else None,
            k_theta_const=float(kt.value) if isinstance(kt, ConstantGain) else None,
            k_x_margin=0.0 if isinstance(kx, ConstantGain) else float(kx.margin),
            k_theta_margin=0.0 if isinstance(kt, ConstantGain) else float(kt.margin),
        )

    def gains(self, v_ref, omega_ref):
        """``(k_x, k_theta)`` at the references (arrays), as the law schedules them."""
        v, w = np.abs(v_ref), np.abs(omega_ref)
        k_x = self.k_x_const + 0 * v if self.k_x_const is not None else self.v_max - v - self.k_x_margin
        if self.k_theta_const is not None:
            k_t = self.k_theta_const + 0 * v
        else:
            k_t = self.omega_max - w - self.k_y * v - self.k_theta_margin
        return k_x, k_t

    def gain_changes(self, dv_ref, dw_ref):
        """Bounds of ``|k_x(r) - k_x(r')|``, ``|k_theta(r) - k_theta(r')|`` when ``|v_ref - v_ref'| <= dv_ref`` etc."""
        dkx = 0 * dv_ref if self.k_x_const is not None else dv_ref
        dkt = 0 * dv_ref if self.k_theta_const is not None else dw_ref + self.k_y * dv_ref
        return dkx, dkt

    def input_bounds(self, v_ref, omega_ref):
        """``|v| <= |v_ref| + k_x``, ``|omega| <= |omega_ref| + k_y |v_ref| + k_theta`` for every error (law (15))."""
        k_x, k_t = self.gains(v_ref, omega_ref)
        return np.abs(v_ref) + k_x, np.abs(omega_ref) + self.k_y * np.abs(v_ref) + k_t


@dataclass(frozen=True)
class MeasurementBound:
    """What the certificate assumes of the measured pose.

    Attributes
    ----------
    eps_p : float
        ``|p_measured - p_captured| <= eps_p`` [m] (Euclidean).
    eps_theta : float
        ``|theta_measured - theta_captured| <= eps_theta`` [rad].
    delay : int
        The measurement used at sample k was captured at sample ``max(k - delay, 0)`` [samples].
    """

    eps_p: float = 0.0
    eps_theta: float = 0.0
    delay: int = 0

    def __post_init__(self):
        for f in ("eps_p", "eps_theta"):
            v = getattr(self, f)
            if not (np.isfinite(v) and v >= 0):
                raise ParameterError(f"{f}: must be a non-negative number, got {v!r}")
        if isinstance(self.delay, bool) or int(self.delay) != self.delay or self.delay < 0:
            raise ParameterError(f"delay: must be a non-negative whole number of samples, got {self.delay!r}")


@dataclass(frozen=True)
class ReferenceIntervals:
    """The references of n robots over K sample intervals, as the robust argument needs them.

    Attributes
    ----------
    T : float
        Sample time [s].
    v_ref, omega_ref : ndarray, shape (K, n)
        The references the law uses on ``[t_k, t_k + T)`` (their values at ``t_k``) [m/s, rad/s].
    dv_ref, domega_ref : ndarray, shape (K, n)
        Bounds of ``|v_ref(t) - v_ref,k|``, ``|omega_ref(t) - omega_ref,k|`` on ``[t_k, t_k + T)`` (0 for a
        reference held over the sample) [m/s, rad/s].
    """

    T: float
    v_ref: np.ndarray
    omega_ref: np.ndarray
    dv_ref: np.ndarray
    domega_ref: np.ndarray

    def __post_init__(self):
        if not (np.isfinite(self.T) and self.T > 0):
            raise ParameterError(f"sample_time: must be a positive number, got {self.T!r}")
        shapes = {np.shape(getattr(self, f)) for f in ("v_ref", "omega_ref", "dv_ref", "domega_ref")}
        if len(shapes) != 1 or len(next(iter(shapes))) != 2:
            raise ParameterError(f"references: v_ref, omega_ref, dv_ref, domega_ref: one shape (K, n), got {shapes}")

    @classmethod
    def held(cls, T, v_ref, omega_ref) -> ReferenceIntervals:
        """References held constant over each sample (a ZOH reference): ``dv_ref = domega_ref = 0``."""
        v = np.atleast_2d(np.asarray(v_ref, dtype=float))
        w = np.atleast_2d(np.asarray(omega_ref, dtype=float))
        if v.shape[0] == 1 and np.ndim(v_ref) == 1:
            v, w = v.T, w.T
        return cls(float(T), v, w, np.zeros_like(v), np.zeros_like(v))


class TubeStatus(str, Enum):
    """Whether the robust tube of a robot is a bound on the horizon; the values are the user's messages."""

    BOUNDED = "bounded on the horizon"
    UNBOUNDED = "no bound: the comparison V_bar' = g(V_bar) has no bounded solution on the horizon"
    WRAPS = "not covered: the heading tube (with the measurement error) reaches pi, where theta_e wraps"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class RobustTube:
    """``V(t) <= V_bar(t)`` for every admissible measurement sequence, each robot.

    Attributes
    ----------
    t : ndarray, shape (K + 1,)
        Sample instants [s].
    V_bar : ndarray, shape (K + 1, n)
        The bound at the samples; linear in between, so ``V_bar[k + 1]`` bounds V on ``[t_k, t_k+1]``.
    rho, theta_bar : ndarray, shape (K + 1, n)
        ``|e_xy| <= rho(V_bar)`` [m], ``|theta_e| <= sqrt(2 V_bar)`` [rad].
    growth : ndarray, shape (K, n)
        ``g_k`` [1/s]: the bound of dV/dt used on each sample.
    status : tuple of TubeStatus
        One per robot.
    """

    t: np.ndarray
    V_bar: np.ndarray
    rho: np.ndarray
    theta_bar: np.ndarray
    growth: np.ndarray
    status: tuple

    @property
    def bounded(self) -> bool:
        """True when every robot's tube is a bound on the whole horizon."""
        return all(s is TubeStatus.BOUNDED for s in self.status)

    @property
    def rho_interval(self):
        """``rho`` on each sample interval, shape (K, n): at its end (V_bar is non-decreasing)."""
        return self.rho[1:]


def _clip01(x):
    return np.minimum(1.0, x)


def measurement_error(meas: MeasurementBound, T: float, v_bound, w_bound, rho):
    """Bounds of ``e_hat_k - e_k`` (the measured minus the true error at sample k), each shape (K, n).

    ``e_hat - e = R(-theta_hat)(p - p_hat) + (R(theta - theta_hat) - I) e_xy`` (claim ``robust-measurement``):
    ``p - p_hat`` is the motion since the capture, ``M_k = sum_{j = max(k - d, 0)}^{k - 1} |v_j| T`` long, plus the
    noise (``<= eps_p``); its part across the measured heading is at most ``M_k min(1, eps_theta + Om_k)``,
    ``Om_k = sum |omega_j| T``; ``|theta - theta_hat| <= eps_theta + Om_k``; the rotation adds
    ``|theta - theta_hat| |e_xy|`` to each component.

    Parameters
    ----------
    meas : MeasurementBound
    T : float
        Sample time [s].
    v_bound, w_bound : ndarray, shape (K, n)
        Bounds of the applied ``|v_k|``, ``|omega_k|`` [m/s, rad/s].
    rho : ndarray, shape (K, n)
        ``|e_xy(t_k)| <= rho`` [m].

    Returns
    -------
    tuple of ndarray
        ``(meas_x, meas_y, meas_xy, meas_th)`` [m, m, m (Euclidean), rad].
    """
    d = int(meas.delay)
    if d:
        n = v_bound.shape[1]
        cs_v = np.vstack([np.zeros((1, n)), np.cumsum(v_bound * T, axis=0)])
        cs_w = np.vstack([np.zeros((1, n)), np.cumsum(w_bound * T, axis=0)])
        k = np.arange(v_bound.shape[0])
        lo = np.maximum(k - d, 0)
        M, Om = cs_v[k] - cs_v[lo], cs_w[k] - cs_w[lo]
    else:
        M = Om = np.zeros_like(v_bound)
    meas_th = meas.eps_theta + Om
    rot = meas_th * rho
    meas_x = meas.eps_p + M + rot
    meas_y = meas.eps_p + M * _clip01(meas.eps_theta + Om) + rot
    return meas_x, meas_y, meas.eps_p + M + rot, meas_th


def deviation_bounds(law: LawBounds, meas: MeasurementBound, refs: ReferenceIntervals, C, region=None):
    """``(dv_bar, dw_bar)``, shape (K, n): bounds of ``|u*(e_hat_k, r_k) - u*(e(t), r(t))|`` on each sample.

    Parameters
    ----------
    law : LawBounds
    meas : MeasurementBound
    refs : ReferenceIntervals
    C : ndarray, shape (K, n)
        An upper bound of V on each sample interval (the tube ``{V <= C_k}`` holds there); ignored with ``region``.
    region : tuple of ndarray, optional
        ``(rho, theta_bar)``, each broadcastable to (K, n): the error is in ``{|e_xy| <= rho, |theta_e| <= theta_bar}``
        on each sample (a box instead of a sublevel set of V) [m, rad].

    Returns
    -------
    dict
        ``dv_bar`` [m/s], ``dw_bar`` [rad/s] and the error bounds they come from: ``dx, dy, dxy, dth`` (total,
        [m, m, m, rad]), ``meas_x, meas_y, meas_th`` (measurement error) and ``drift_x, drift_y, drift_th``
        (within the sample), ``omega_held`` (a bound of the applied ``|omega_k|`` [rad/s]), each shape (K, n).
    """
    T = refs.T
    v, w = np.abs(refs.v_ref), np.abs(refs.omega_ref)
    dv, dw = refs.dv_ref, refs.domega_ref
    k_x, k_t = law.gains(refs.v_ref, refs.omega_ref)
    k_x, k_t = np.maximum(k_x, 0.0), np.maximum(k_t, 0.0)
    if region is None:
        rho, th = rho_of(C, law.k_y, law.k_xy), np.sqrt(2.0 * np.asarray(C, dtype=float))
    else:
        rho, th = (np.broadcast_to(np.asarray(a, dtype=float), v.shape) for a in region)
    # (a) measurement error: the robot's motion over the last min(k, d) samples, from the law's input bounds
    vb, wb = law.input_bounds(refs.v_ref, refs.omega_ref)
    meas_x, meas_y, meas_xy, meas_th = measurement_error(meas, T, vb, wb, rho)
    # (b) drift of e within the sample (4) with the held input
    G_hat = _clip01(law.k_xy * (rho + meas_y))  # |k_xy y / root| at the measured error
    sx_hat = _clip01(law.c_x * (rho + meas_x))
    st_hat = _clip01(law.c_theta * (th + meas_th))
    w_held = w + law.k_y * v * G_hat + k_t * st_hat  # |omega_k|
    drift_th = T * (dw + law.k_y * v * G_hat + k_t * st_hat)
    drift_x = T * (w_held * rho + dv + v * (meas_th + drift_th) + k_x * sx_hat)
    drift_y = T * (w_held * rho + (v + dv) * _clip01(th))
    dx, dy, dth = meas_x + drift_x, meas_y + drift_y, meas_th + drift_th
    dxy = meas_xy + np.hypot(drift_x, drift_y)
    # Lipschitz bounds of (15) (claims of derivations.robust), along e_hat -> e at r_k, then r_k -> r(t) at e
    s_x, s_t, G = _clip01(law.c_x * rho), _clip01(law.c_theta * th), _clip01(law.k_xy * rho)
    dkx, dkt = law.gain_changes(dv, dw)
    dv_bar = k_x * law.c_x * dx + v * dth + dv + dkx * s_x
    # |dG/dy_e| <= k_xy, |dG/dx_e| <= k_xy h(min(2, (k_xy R)^2)), h(q) = q / (2 (1 + q)^1.5), R = max |e_xy| on the way
    q = np.minimum(2.0, (law.k_xy * (rho + meas_xy)) ** 2)
    dG = law.k_xy * np.minimum(dxy, dy + 0.5 * q / (1.0 + q) ** 1.5 * dx)
    dw_bar = law.k_y * v * (dG + 0.5 * G * dth) + k_t * law.c_theta * dth + dw + law.k_y * dv * G + dkt * s_t
    return {
        "dv_bar": dv_bar,
        "dw_bar": dw_bar,
        "dx": dx,
        "dy": dy,
        "dxy": dxy,
        "dth": dth,
        "meas_x": meas_x,
        "meas_y": meas_y,
        "meas_th": meas_th,
        "drift_x": drift_x,
        "drift_y": drift_y,
        "drift_th": drift_th,
        "omega_held": w_held,
    }


def sup_sector(delta, k, c, sat: str, cap):
    """``sup_{0 <= z <= cap} z (delta - k sigma(c z))_+`` bounded above in closed form (arrays broadcast).

    ``sigma`` is concave on ``[0, inf)`` with ``sigma(0) = 0``, so ``sigma(c z) >= (delta / k) z / z*`` on
    ``[0, z*]`` with ``sigma(c z*) = delta / k``; the bracket is <= 0 beyond ``z*``. Hence the sup is at most
    ``delta sup_{z <= min(cap, z*)} z (1 - z / z*)``: ``delta z* / 4`` if ``cap >= z* / 2``, else
    ``delta cap (1 - cap / z*)``. When ``delta >= k`` the bracket never turns negative: ``delta cap``.
    """
    delta, k, cap = np.broadcast_arrays(np.asarray(delta, float), np.asarray(k, float), np.asarray(cap, float))
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(k > 0, delta / np.where(k > 0, k, 1.0), np.inf)
        zs = np.where(u < 1.0, _sat_inverse(sat, np.where(u < 1.0, u, 0.0)) / c, np.inf)
        inner = np.where(cap >= 0.5 * zs, 0.25 * zs, cap * (1.0 - cap / zs))
    out = np.where(u < 1.0, delta * np.where(np.isfinite(inner), inner, cap), delta * cap)
    return np.where(delta > 0, np.maximum(out, 0.0), 0.0)


def growth_rate(law: LawBounds, meas: MeasurementBound, refs: ReferenceIntervals, C, region=None):
    """``g_k(C_k)`` [1/s], shape (K, n): an upper bound of dV/dt on each sample while ``V <= C_k``.

    ``g = A + B``, ``A`` from the x_e channel (``k_y k_xy x / root <= min(k_y k_xy x, k_y)``), ``B`` from the
    theta_e channel, each by :func:`sup_sector`; the gains of W at ``r(t)`` are bounded below over the sample
    (``k_x(t) >= k_x,k - |dk_x|``). With ``region = (rho, theta_bar)`` the sup is over that box instead of
    ``{V <= C}`` (see :func:`deviation_bounds`).
    """
    dev = deviation_bounds(law, meas, refs, C, region)
    k_x, k_t = law.gains(refs.v_ref, refs.omega_ref)
    dkx, dkt = law.gain_changes(refs.dv_ref, refs.domega_ref)
    kx_lo, kt_lo = np.maximum(k_x - dkx, 0.0), np.maximum(k_t - dkt, 0.0)
    if region is None:
        rho, th = rho_of(C, law.k_y, law.k_xy), np.sqrt(2.0 * np.asarray(C, dtype=float))
    else:
        rho, th = (np.broadcast_to(np.asarray(a, dtype=float), kx_lo.shape) for a in region)
    A_lin = law.k_y * law.k_xy * sup_sector(dev["dv_bar"], kx_lo, law.c_x, law.sat_x, rho)
    A_sat = law.k_y * dev["dv_bar"]  # (k_y k_xy x / root) <= k_y and the bracket <= dv_bar
    A = np.minimum(A_lin, A_sat)
    B = sup_sector(dev["dw_bar"], kt_lo, law.c_theta, law.sat_theta, th)
    return A + B, dev


def robust_tube(law: LawBounds, meas: MeasurementBound, refs: ReferenceIntervals, V0, passes: int = 3) -> RobustTube:
    """The robust tube ``V_bar`` of every robot on the horizon ``K T`` (comparison lemma, step 4).

    First a level ``C`` with ``V0 + T sum_k g_k(C) < C`` (doubling): then V never reaches C on the horizon
    (at a first time it did, ``V <= V0 + int g < C``). Then ``passes`` refinements: with ``C_k`` the previous
    bound at the end of sample k (V_bar is non-decreasing, so it bounds V on the whole sample),
    ``V_bar_{k+1} = V_bar_k + T g_k(C_k)``; each pass is a bound and never larger than the previous one.

    Parameters
    ----------
    law, meas, refs
        See :class:`LawBounds`, :class:`MeasurementBound`, :class:`ReferenceIntervals`.
    V0 : ndarray, shape (n,)
        V (19) of the initial errors.
    passes : int
        Refinement passes.

    Returns
    -------
    RobustTube
    """
    V0 = np.asarray(V0, dtype=float)
    K, n = refs.v_ref.shape
    T = refs.T
    ones = np.ones((K, 1))

    def integrate(Ck):
        with np.errstate(over="ignore", invalid="ignore"):  # a level that overflows is no bound: inf, refused below
            g, dev = growth_rate(law, meas, refs, Ck)
        return np.vstack([V0[None, :], V0[None, :] + T * np.cumsum(g, axis=0)]), g, dev

    C = np.maximum(V0, 1e-9) * 1.05 + 1e-9
    ok = np.zeros(n, dtype=bool)
    Cfix = C.copy()
    for _ in range(40):
        Vb, _, _ = integrate(ones * C[None, :])
        good = (Vb[-1] < C) & ~ok
        Cfix = np.where(good, C, Cfix)
        ok |= good
        if ok.all():
            break
        C = np.where(ok, C, np.maximum(2.0 * C, Vb[-1] * 1.5))
    Ck = ones * np.where(ok, Cfix, np.inf)[None, :]
    Vb = None
    for _ in range(max(1, passes)):
        Vb, g, dev = integrate(np.where(np.isfinite(Ck), Ck, 1e6))
        Vb = np.minimum(Vb, np.vstack([Vb[:1], Ck]))  # both are bounds; keep the smaller
        Ck = Vb[1:]
    Vb = np.where(ok[None, :], Vb, np.inf)
    rho = rho_of(np.where(np.isfinite(Vb), Vb, 1e6), law.k_y, law.k_xy)
    th = np.sqrt(2.0 * np.where(np.isfinite(Vb), Vb, 1e6))
    wraps = np.any(th[1:] + dev["meas_th"] >= np.pi, axis=0)
    status = tuple(
        TubeStatus.UNBOUNDED if not ok[r] else (TubeStatus.WRAPS if wraps[r] else TubeStatus.BOUNDED) for r in range(n)
    )
    return RobustTube(np.arange(K + 1) * T, Vb, np.where(ok, rho, np.inf), np.where(ok, th, np.inf), g, status)


def gaussian_bound(std_p: float, std_theta: float, k_sigma: float, samples: int):
    """A Gaussian camera covered at ``k_sigma`` standard deviations, and the probability that the bound holds.

    ``eps_p = k_sigma std_p`` for the Euclidean error of an isotropic 2-D Gaussian (each coordinate ``std_p``):
    ``P(|delta_p| > r) = exp(-r^2 / (2 std_p^2))`` exactly (Rayleigh). ``eps_theta = k_sigma std_theta``:
    ``P(|delta_theta| > r) = erfc(r / (sqrt(2) std_theta))``. Over ``samples`` captures (robots x samples) the union
    bound gives ``P(some capture out of bounds) <= samples (p_pos + p_head)``.

    Returns
    -------
    tuple
        ``(eps_p [m], eps_theta [rad], probability that every capture is within the bound)``.
    """
    from math import erfc, exp, sqrt

    p_pos = exp(-0.5 * k_sigma**2) if std_p > 0 else 0.0
    p_head = erfc(k_sigma / sqrt(2.0)) if std_theta > 0 else 0.0
    return k_sigma * std_p, k_sigma * std_theta, max(0.0, 1.0 - samples * (p_pos + p_head))
