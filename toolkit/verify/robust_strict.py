"""A strict Lyapunov function while the reference moves, and the bounded robust tube it gives.

V (19) is not strict: its decrease ``W`` vanishes on ``x_e = theta_e = 0`` whatever ``y_e``, so under any
deviation of the input the comparison on V alone grows linearly (:mod:`toolkit.verify.robust`). While the
reference moves forward (``v_ref >= v_lo > 0``) the cross term of

    ``U = V + mu y_e theta_e``    (mu > 0)

makes it strict. Along (4) with the law (15) and the applied input ``u*(e, r) + (dv, dw)``
(claim ``robust-strict-identity``):

    ``dU/dt = -(k_y k_xy / root) x_e phi_x - theta_e phi_theta
    + mu [v_ref theta_e sin theta_e - k_y k_xy v_ref y_e^2 sinc(theta_e) / root - y_e phi_theta - omega x_e theta_e]
    - (k_y k_xy x_e / root) dv - (theta_e + mu y_e) dw``

with ``omega`` the applied angular velocity (``|omega| <= omega_bar``, the law's bound). On the box
``B = {|e_xy| <= r, |theta_e| <= theta_m}`` (``theta_m < pi``) and the references' ranges on the moving samples
(``v_ref in [v_lo, v_hi]``, the gains in ``[k_x,lo, .]`` and ``[k_theta,lo, k_theta,hi]``), each term is bounded by
an elementary inequality (claims ``robust-strict-terms``): ``1 <= root <= R = sqrt(1 + k_xy^2 r^2)``,
``sigma(z) / z >= sigma(z_m) / z_m`` on ``[0, z_m]`` (concavity), ``|sigma(z)| <= |z|``,
``0 <= theta sin theta <= theta^2``, ``sinc theta >= sinc theta_m``. With ``z = (|x_e|, |y_e|, |theta_e|)``:

    ``dU/dt <= -z' M z + b' z``,  ``b = (k_y k_xy dv_bar, mu dw_bar, dw_bar)``.

U lies between two quadratic forms on B: ``V <= p_hi |e_xy|^2 + theta_e^2 / 2`` (``p_hi = k_y k_xy / 2``) and
``V >= p_lo |e_xy|^2 + theta_e^2 / 2`` (``p_lo = k_y k_xy / (R + 1)``), ``|y_e theta_e| <= V / sqrt(2 p_lo)``,
so ``(1 - kappa) V <= U <= (1 + kappa) V`` with ``kappa = mu / sqrt(2 p_lo) < 1``, and ``U <= z' P_hi z``.
If ``N = M - lambda P_hi`` is positive definite (decided exactly, in rational arithmetic, by Sylvester's
criterion on ``[[N, I], [I, Q]]``, which also shows ``Q >= N^-1``):

    ``dU/dt <= -lambda U - z' N z + b' z <= -lambda U + gamma``,  ``gamma = b' Q b / 4``,

a bounded tube ``U(t) <= U_k e^{-lambda (t - t_k)} + (gamma_k / lambda)(1 - e^{-lambda (t - t_k)})`` that forgets
the initial error exponentially (claim ``robust-strict-comparison``).

At rest or slow (``v_ref < v_lo``: before the start, at hold points and turns on the spot, after the end) the
y_e gain is ``∝ v_ref`` and U is not strict: there the growth bound ``g_k`` of V on B
(:func:`toolkit.verify.robust.growth_rate`) is used, ``V_bar_{k+1} = V_bar_k + T g_k``, and the bounds switch
with ``V <= U / (1 - kappa)`` and ``U <= (1 + kappa) V``. Every inequality holds while ``e`` stays in B; the
tube is checked to stay strictly inside B (first exit), and the tube is refused otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from fractions import Fraction

import numpy as np

from toolkit.verify.robust import (
    LawBounds,
    ReferenceIntervals,
    _sat,
    growth_rate,
    rho_of,
)

__all__ = [
    "StrictStatus",
    "StrictRegion",
    "StrictTube",
    "moving_ranges",
    "strict_matrices",
    "positive_definite",
    "strict_rate",
    "strict_tube",
    "best_strict_tube",
]

#: Outward rounding of the float matrix entries before the exact decision (relative).
OUTWARD = 1e-12


class StrictStatus(str, Enum):
    """Whether the strict tube of a robot is a bound on the horizon; the values are the user's messages."""

    BOUNDED = "bounded on the horizon (strict U while the reference moves, V at rest)"
    LEAVES_REGION = "not covered: the tube leaves the region B on which its inequalities were proved"
    NOT_STRICT = "not covered: M - lambda P_hi is not positive definite (no strict decrease of U on B)"
    WRAPS = "not covered: the heading tube (with the measurement error) reaches pi, where theta_e wraps"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class StrictRegion:
    """The region B and the cross-term weight of U, one robot.

    Attributes
    ----------
    r : float
        ``|e_xy| <= r`` on B [m].
    theta_m : float
        ``|theta_e| <= theta_m < pi`` on B [rad].
    mu : float
        The weight of ``y_e theta_e`` in U [1/m].
    v_lo : float
        The moving samples are those with ``v_ref >= v_lo`` over the whole sample [m/s].
    frac : float
        ``lambda = frac lambda_max`` (the rest of M is kept for the perturbation).
    """

    r: float
    theta_m: float
    mu: float
    v_lo: float
    frac: float = 0.5


def moving_ranges(law: LawBounds, refs: ReferenceIntervals, col: int, v_lo: float, omega_held=None, mask=None):
    """The moving samples of robot ``col`` and the ranges of the references and gains over them.

    Parameters
    ----------
    law, refs, col, v_lo
        The law, the references, the robot and the lowest speed of a moving sample [m/s].
    omega_held : ndarray, shape (K,), optional
        A bound of the applied ``|omega_k|`` on each sample while the error is in B (``omega_held`` of
        :func:`toolkit.verify.robust.deviation_bounds` on B) [rad/s]; the law's bound (14) without it.
    mask : ndarray of bool, shape (K,), optional
        Restrict the ranges to these moving samples (a speed band).

    Returns
    -------
    tuple
        ``(mask (K,), ranges dict)``; ranges: ``v_lo, v_hi`` [m/s], ``kx_lo`` [m/s], ``kt_lo, kt_hi`` [rad/s],
        ``omega_bar`` [rad/s] (the applied |omega|); None when no sample moves.
    """
    v, w = refs.v_ref[:, col], refs.omega_ref[:, col]
    dv, dw = refs.dv_ref[:, col], refs.domega_ref[:, col]
    moving = v - dv >= v_lo
    m = moving if mask is None else moving & mask
    if not m.any():
        return moving, None
    k_x, k_t = law.gains(v, w)
    dkx, dkt = law.gain_changes(dv, dw)
    _, w_bar = law.input_bounds(v, w)
    if omega_held is not None:
        w_bar = np.minimum(w_bar, omega_held)
    return moving, {
        "v_lo": float(np.min(v[m] - dv[m])),
        "v_hi": float(np.max(v[m] + dv[m])),
        "kx_lo": float(np.min(k_x[m] - dkx[m])),
        "kt_lo": float(np.min(k_t[m] - dkt[m])),
        "kt_hi": float(np.max(k_t[m] + dkt[m])),
        "omega_bar": float(np.max(w_bar[m])),
    }


def _slope(name: str, zm: float) -> float:
    """``sigma(z_m) / z_m`` (1 at 0): the chord slope, a lower bound of ``sigma(z) / z`` on ``[0, z_m]``."""
    return 1.0 if zm <= 0 else float(_sat(name, zm)) / zm


def strict_matrices(law: LawBounds, region: StrictRegion, ranges: dict):
    """``M`` (``dU/dt <= -z' M z + b' z``), ``P_hi`` (``U <= z' P_hi z``), ``kappa`` and ``p_lo`` on B.

    Returns
    -------
    dict
        ``M``, ``P_hi`` (3 x 3 ndarrays, z = (|x_e|, |y_e|, |theta_e|)), ``kappa``, ``p_lo``, ``p_hi``, ``R`` and
        the terms ``a_x, a_y, a_theta, c_yt, c_xt`` (diagonal gains and cross coefficients).
    """
    ky, kxy, mu, r, tm = law.k_y, law.k_xy, region.mu, region.r, region.theta_m
    R = float(np.sqrt(1.0 + (kxy * r) ** 2))
    lo, hi = 1.0 - OUTWARD, 1.0 + OUTWARD
    a_x = ky * kxy * max(ranges["kx_lo"], 0.0) * law.c_x * _slope(law.sat_x, law.c_x * r) / R * lo
    a_th = max(ranges["kt_lo"], 0.0) * law.c_theta * _slope(law.sat_theta, law.c_theta * tm) * lo
    a_y = ky * kxy * ranges["v_lo"] * float(np.sin(tm) / tm) / R * lo
    c_yt = mu * ranges["kt_hi"] * law.c_theta * hi  # |y_e phi_theta| <= k_theta,hi c_theta |y_e||theta_e|
    c_xt = mu * ranges["omega_bar"] * hi  # |omega x_e theta_e|
    M = np.array(
        [
            [a_x, 0.0, -0.5 * c_xt],
            [0.0, mu * a_y, -0.5 * c_yt],
            [-0.5 * c_xt, -0.5 * c_yt, a_th - mu * ranges["v_hi"] * hi],
        ]
    )
    p_hi = 0.5 * ky * kxy * hi
    P_hi = np.array([[p_hi, 0.0, 0.0], [0.0, p_hi, 0.5 * mu * hi], [0.0, 0.5 * mu * hi, 0.5 * hi]])
    p_lo = ky * kxy / (R + 1.0) * lo
    kappa = mu / np.sqrt(2.0 * p_lo) * hi
    return {
        "M": M,
        "P_hi": P_hi,
        "kappa": float(kappa),
        "p_lo": p_lo,
        "p_hi": p_hi,
        "R": R,
        "a_x": a_x,
        "a_y": mu * a_y,
        "a_theta": a_th - mu * ranges["v_hi"],
        "c_yt": c_yt,
        "c_xt": c_xt,
    }


def positive_definite(A) -> bool:
    """Sylvester's criterion, exactly: every leading principal minor of the symmetric ``A`` is > 0.

    The float entries are converted to the rationals they are (no rounding), and the minors are computed by
    fraction-exact Gaussian elimination: the pivots' products are the leading minors.
    """
    A = np.asarray(A, dtype=float)
    if not np.all(np.isfinite(A)) or not np.array_equal(A, A.T):
        return False
    n = A.shape[0]
    F = [[Fraction(float(A[i, j])) for j in range(n)] for i in range(n)]
    for k in range(n):
        if F[k][k] <= 0:
            return False  # the k-th leading minor is the product of the pivots: one pivot <= 0 breaks it
        for i in range(k + 1, n):
            f = F[i][k] / F[k][k]
            if f:
                for j in range(k, n):
                    F[i][j] -= f * F[k][j]
    return True


def strict_rate(mats: dict, frac: float, exact: bool = True):
    """``lambda = frac lambda_max`` with ``N = M - lambda P_hi`` and ``Q >= N^-1``, both decided exactly.

    Returns
    -------
    tuple
        ``(lambda [1/s], Q (3 x 3))`` or ``(0.0, None)`` when M is not strict on B.
    """
    M, P = mats["M"], mats["P_hi"]
    L = np.linalg.cholesky(P)
    Li = np.linalg.inv(L)
    lam_max = float(np.min(np.linalg.eigvalsh(Li @ M @ Li.T)))
    if not lam_max > 0:
        return 0.0, None
    lam = frac * lam_max
    N = M - lam * P
    N = 0.5 * (N + N.T)
    try:
        Q = np.linalg.inv(N) * (1.0 + 1e-6)
    except np.linalg.LinAlgError:
        return 0.0, None
    Q = 0.5 * (Q + Q.T)
    if exact:
        # [[N, I], [I, Q]] > 0  <=>  N > 0 and Q - N^-1 > 0 (Schur complement): Q bounds N^-1 from above
        big = np.block([[N, np.eye(3)], [np.eye(3), Q]])
        if not positive_definite(big):
            return 0.0, None
    return lam, Q


@dataclass(frozen=True)
class StrictTube:
    """The robust tube of one robot from U (moving) and V (every sample), on the horizon.

    Attributes
    ----------
    status : StrictStatus
    region : StrictRegion
    moving : ndarray of bool, shape (K,)
        The samples where U is used (a band whose matrix condition failed is slow).
    bound : ndarray, shape (K + 1,)
        At each sample: the bound of U where a moving sample starts, of V elsewhere (``U_bar``, ``V_bar``).
    V_eq : ndarray, shape (K,)
        A bound of V (19) on each sample interval, between samples too [1].
    rho, theta_bar : ndarray, shape (K,)
        ``|e_xy| <= rho`` [m] and ``|theta_e| <= theta_bar`` [rad] on each interval.
    lam, kappa : float
        The smallest rate of U over the bands [1/s] and the U-V conversion constant.
    gamma : ndarray, shape (K,)
        ``gamma_k`` on the moving samples, ``g_k`` (the V growth [1/s]) on the slow ones.
    U_bar, V_bar : ndarray, shape (K + 1,)
        The two bounds at the samples (U: inf where no U bound is carried).
    lams : tuple of float
        The rate of each speed band [1/s] (0: not strict there).
    """

    status: StrictStatus
    region: StrictRegion
    moving: np.ndarray
    bound: np.ndarray
    V_eq: np.ndarray
    rho: np.ndarray
    theta_bar: np.ndarray
    lam: float
    kappa: float
    gamma: np.ndarray
    U_bar: np.ndarray | None = None
    V_bar: np.ndarray | None = None
    lams: tuple = ()

    @property
    def bounded(self) -> bool:
        """True when the tube is a bound on the whole horizon."""
        return self.status is StrictStatus.BOUNDED


def _integrate(V0, moving, lam, gamma, g, kappa, T):
    """Both comparisons, sample by sample, each feeding the other (module docstring, step 4).

    V: ``V_{k+1} <= V_k + T g_k`` on every sample (g_k >= 0 bounds dV/dt on the box). U on a moving sample:
    ``U_{k+1} <= a_k U_k + (1 - a_k) gamma_k / lambda_k``, ``a_k = exp(-lambda_k T)``, monotone in between.
    On B, ``U <= (1 + kappa) V`` and ``V <= U / (1 - kappa)`` at every instant, so each bound is the smaller of
    its own and the other's converted.
    """
    K = len(moving)
    Ub, Vb, Veq = np.full(K + 1, np.inf), np.empty(K + 1), np.empty(K)
    Vb[0] = V0
    Ub[0] = (1.0 + kappa) * V0
    for k in range(K):
        v_next = Vb[k] + T * g[k]  # V_bar non-decreasing over the sample: bounds V on all of it
        if moving[k]:
            a = float(np.exp(-lam[k] * T))
            u_next = a * Ub[k] + (1.0 - a) * gamma[k] / lam[k]
            Veq[k] = min(v_next, max(Ub[k], u_next) / (1.0 - kappa))
            Vb[k + 1] = min(v_next, u_next / (1.0 - kappa))
            Ub[k + 1] = min(u_next, (1.0 + kappa) * Vb[k + 1])
        else:
            Veq[k] = v_next
            Vb[k + 1] = v_next
            Ub[k + 1] = (1.0 + kappa) * v_next
    return Ub, Vb, Veq


def _column(refs: ReferenceIntervals, col: int) -> ReferenceIntervals:
    """The references of one robot (every bound of the argument is per robot)."""
    sl = slice(col, col + 1)
    v, w, dv, dw = (a[:, sl] for a in (refs.v_ref, refs.omega_ref, refs.dv_ref, refs.domega_ref))
    return ReferenceIntervals(refs.T, v, w, dv, dw)


def _bands(refs1: ReferenceIntervals, moving, bands: int):
    """Speed bands of the moving samples (by the lowest speed within the sample), index per sample (-1: slow)."""
    vlow = refs1.v_ref[:, 0] - refs1.dv_ref[:, 0]
    idx = np.full(len(moving), -1)
    if not moving.any():
        return idx, 0
    lo, hi = float(np.min(vlow[moving])), float(np.max(vlow[moving]))
    edges = np.geomspace(lo, hi, bands + 1) if hi > lo * (1 + 1e-9) else np.array([lo])
    if len(edges) < 2:
        idx[moving] = 0
        return idx, 1
    idx[moving] = np.clip(np.searchsorted(edges, vlow[moving], side="right") - 1, 0, len(edges) - 2)
    return idx, len(edges) - 1


def strict_tube(law, meas, refs, col, V0, region: StrictRegion, exact: bool = True, bands: int = 3, passes: int = 3):
    """The robust tube of robot ``col`` with U on its moving samples and V on every sample (module docstring).

    Parameters
    ----------
    law : LawBounds
    meas : MeasurementBound
    refs : ReferenceIntervals
        The fleet's references (only column ``col`` is used).
    col : int
        The robot.
    V0 : float
        V (19) of the initial error.
    region : StrictRegion
    exact : bool
        Decide the matrix condition exactly (False only inside a search; the chosen tube is decided again).
    bands : int
        Speed bands of the moving samples, each with its own ``M``, ``lambda`` and ``Q`` (one U).
    passes : int
        Refinements: after the first pass on B, the deviation bounds of sample k are taken on the box of the
        previous pass's tube at k (a bound already shown), so the drift within a sample shrinks with the tube.

    Returns
    -------
    StrictTube
    """
    refs1 = _column(refs, col)
    K = refs1.v_ref.shape[0]
    T = refs1.T
    box = (region.r, region.theta_m)
    with np.errstate(over="ignore", invalid="ignore"):
        g, dev = growth_rate(law, meas, refs1, None, box)
    moving, _ = moving_ranges(law, refs1, 0, region.v_lo)
    band, nb = _bands(refs1, moving, bands)
    lam_k, Q_k = np.zeros(K), np.zeros((K, 3, 3))
    kappa, lams = 0.0, []
    status = StrictStatus.BOUNDED
    for b in range(nb):
        sel = band == b
        _, ranges = moving_ranges(law, refs1, 0, region.v_lo, dev["omega_held"][:, 0], sel)
        mats = strict_matrices(law, region, ranges)
        kappa = mats["kappa"]
        lam, Q = strict_rate(mats, region.frac, exact) if kappa < 1.0 else (0.0, None)
        lams.append(lam)
        if Q is None:
            moving = moving & ~sel
        else:
            lam_k[sel], Q_k[sel] = lam, Q
    if nb and not moving.any():
        status = StrictStatus.NOT_STRICT
    if not moving.any():
        kappa = 0.0
    Veq_best, rho, th = np.full(K, np.inf), np.full(K, np.inf), np.full(K, np.inf)
    for p in range(max(1, passes)):
        if p:
            rho_p, th_p = np.minimum(region.r, rho)[:, None], np.minimum(region.theta_m, th)[:, None]
            with np.errstate(over="ignore", invalid="ignore"):
                g, dev = growth_rate(law, meas, refs1, None, (rho_p, th_p))
        g1, dvb, dwb = g[:, 0], dev["dv_bar"][:, 0], dev["dw_bar"][:, 0]
        bvec = np.stack([law.k_y * law.k_xy * dvb, region.mu * dwb, dwb], axis=1)
        gamma = np.where(moving, 0.25 * np.einsum("ki,kij,kj->k", bvec, Q_k, bvec) * (1.0 + 1e-12), 0.0)
        Ub, Vb, Veq = _integrate(float(V0), moving, lam_k, gamma, g1, kappa, T)
        Veq_best = np.minimum(Veq_best, np.where(np.isfinite(Veq), Veq, np.inf))  # each pass is a bound
        with np.errstate(over="ignore", invalid="ignore"):
            fin = np.isfinite(Veq_best)
            rho = np.where(fin, rho_of(np.where(fin, Veq_best, 0.0), law.k_y, law.k_xy), np.inf)
            th = np.sqrt(2.0 * Veq_best)
    mth = dev["meas_th"][:, 0]
    if status is StrictStatus.BOUNDED:
        V0_in = rho_of(V0, law.k_y, law.k_xy) < region.r and np.sqrt(2 * V0) < region.theta_m
        if not (V0_in and np.all(rho < region.r) and np.all(th < region.theta_m)):
            status = StrictStatus.LEAVES_REGION
        elif np.any(th + mth >= np.pi) or region.theta_m >= np.pi:
            status = StrictStatus.WRAPS
    bound = np.where(np.append(moving, False), Ub, Vb)
    lam_min = float(min((x for x in lams if x > 0), default=0.0))
    return StrictTube(
        status,
        region,
        moving,
        bound,
        Veq_best,
        rho,
        th,
        lam_min,
        kappa,
        np.where(moving, gamma, g1),
        Ub,
        Vb,
        tuple(lams),
    )


def best_strict_tube(
    law, meas, refs, col, V0, v_lo=None, mus=None, fracs=(0.5, 0.8), grow=1.1, iters=6, bands=3, passes=3
):
    """The smallest bounded strict tube of robot ``col`` over a small search of ``mu``, ``frac`` and B.

    B starts at the tube of V0 and is refitted to the tube it gives (``r = grow max rho``, the same for
    theta) until the tube stays inside it; ``mu`` runs over a grid below the bound where U stops being
    between the forms (``kappa < 1``) or the theta diagonal turns negative. The search decides nothing: the
    chosen tube is computed again with the matrix condition decided exactly.

    Returns
    -------
    StrictTube
        The tube with the smallest largest ``rho``; a refused one (its status says why) when none is bounded.
    """
    refs1 = _column(refs, col)
    vmax_ref = float(np.max(refs1.v_ref)) if refs1.v_ref.size else 0.0
    v_lo = 0.3 * vmax_ref if v_lo is None else v_lo
    r0 = float(rho_of(V0, law.k_y, law.k_xy))
    t0 = float(np.sqrt(2 * V0))
    best, fallback = None, None
    _, ranges = moving_ranges(law, refs1, 0, v_lo) if v_lo > 0 else (None, None)
    if ranges is None:
        mus_try = [0.0]
    else:
        R = np.sqrt(1 + (law.k_xy * max(r0, 1e-3) * grow) ** 2)
        cap = min(np.sqrt(2 * law.k_y * law.k_xy / (R + 1)), ranges["kt_lo"] * law.c_theta / ranges["v_hi"])
        mus_try = list(cap * np.array(mus if mus is not None else (0.1, 0.2, 0.3, 0.45)))
    for mu in mus_try:
        for frac in fracs if mu > 0 else (0.5,):
            r, tm = max(r0, 1e-4) * grow, min(max(t0, 1e-3) * grow, 3.0)
            for _ in range(iters):
                reg = StrictRegion(r, tm, float(mu), v_lo if mu > 0 else np.inf, frac)
                tube = strict_tube(law, meas, refs1, 0, V0, reg, exact=False, bands=bands, passes=passes)
                fallback = fallback or tube
                r2, t2 = grow * max(np.max(tube.rho), r0), grow * max(np.max(tube.theta_bar), t0)
                if tube.status is StrictStatus.BOUNDED:
                    if best is None or np.max(tube.rho) < np.max(best.rho):
                        best = tube
                    if r2 > 0.95 * r and t2 > 0.95 * tm:
                        break  # B fits the tube: shrinking it further gains little
                elif tube.status is not StrictStatus.LEAVES_REGION:
                    break
                if not (np.isfinite(r2) and np.isfinite(t2)) or t2 >= np.pi:
                    break
                r, tm = r2, t2
    if best is None:
        return fallback
    return strict_tube(law, meas, refs1, 0, V0, best.region, exact=True, bands=bands, passes=passes)
