"""Single robots in NumPy, many at once: :func:`track_summary` keeps per run only what campaign metrics need.

The loop is the harness's own: error transform (3), controller (15), exact ZOH step, called on
arrays of shape (n,) with n runs side by side. What it does not do is store every sample of every
run: writing tens of megabytes of fresh memory per thousand runs costs as much as the arithmetic.
It keeps, per run, what campaign metrics need: the final pose, the sum of squared position
errors, the time after which the error stays below a tolerance, and the peak |v| and |omega|.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from toolkit.model.unicycle import tracking_error, zoh_step

__all__ = ["BatchSummary", "track_summary"]


@dataclass(frozen=True)
class BatchSummary:
    """Per-run summaries of :func:`track_summary`, arrays of shape (n,).

    Parameters
    ----------
    x, y, theta : ndarray
        Final pose after K samples [m, m, rad] (theta not wrapped).
    rms_error : ndarray
        RMS position error over the K samples [m].
    settle_time : ndarray
        Time after which the position error stays at or below ``tol`` [s] (NaN if the last sample is above).
    max_abs_v, max_abs_omega : ndarray
        Peak |v| [m/s] and |omega| [rad/s] of the held inputs.
    """

    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    rms_error: np.ndarray
    settle_time: np.ndarray
    max_abs_v: np.ndarray
    max_abs_omega: np.ndarray


def track_summary(controller, refs, initial_pose, T: float, tol: float = 0.005) -> BatchSummary:
    """Run n single-robot loops side by side over K samples.

    Parameters
    ----------
    controller : Kostic2009-like
    refs : ndarray, shape (5, K) or (5, K, n)
        ``(x_ref, y_ref, theta_ref, v_ref, omega_ref)`` at the samples, shared by every run or per run.
    initial_pose : tuple of 3 ndarrays, shape (n,)
    T : float
        Sample time [s].
    tol : float
        Settling tolerance on the position error [m].

    Returns
    -------
    BatchSummary
    """
    refs = np.asarray(refs, dtype=float)
    K = refs.shape[1]
    x, y, th = (np.array(a, dtype=float) for a in initial_pose)
    n = x.shape[0]
    sq = np.zeros(n)
    last_above = np.full(n, -1)
    vmax, wmax = np.zeros(n), np.zeros(n)
    tol2 = tol * tol
    for k in range(K):
        xr, yr, thr, vr, wr = refs[:, k]
        dx, dy = x - xr, y - yr
        e2 = dx * dx + dy * dy  # squared: no hypot, no square root in the loop
        sq += e2
        last_above[e2 > tol2] = k
        v, w = controller(*tracking_error(x, y, th, xr, yr, thr), vr, wr)
        np.maximum(vmax, np.abs(v), out=vmax)
        np.maximum(wmax, np.abs(w), out=wmax)
        x, y, th = zoh_step(x, y, th, v, w, T)
    settle = np.where(last_above == K - 1, np.nan, (last_above + 1) * T)
    return BatchSummary(x, y, th, np.sqrt(sq / K), settle, vmax, wmax)
