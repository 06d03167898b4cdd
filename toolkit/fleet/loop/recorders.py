"""Recorders: what the loop keeps of each sample. They plug into the loop; the loop has no branches for them.

A recorder has the :class:`Recorder` protocol: ``start(K, n, state)`` before the first sample,
``record(sample)`` after every step, ``series(k_done, state)`` at the end. ``full`` keeps every time
series (arrays of shape (K + 1, n) for poses, (K, n) for inputs); ``summary`` keeps only the first
and the last pose, the extremes of the inputs, the RMS of the true position error, and checks
Theorem 1's hypotheses online (for very large fleets, where writing the series costs more than
computing them).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from toolkit.fleet.online import OnlineCheck
from toolkit.fleet.stages.coordination import distances_to_collision

__all__ = ["Recorder", "FullRecorder", "SummaryRecorder", "PairRecorder", "Series"]


class Recorder(Protocol):
    """Keeps what it wants of each :class:`~toolkit.fleet.loop.state.Sample`."""

    def start(self, K: int, n: int, state) -> None: ...

    def record(self, sample) -> None: ...

    def series(self, k_done: int, state) -> Series: ...


class Series:
    """Recorded arrays: ``x, y, theta, s`` (R + 1, n); ``v_des, v_ref, omega_ref, v, omega`` (R, n); and options.

    ``x_meas, y_meas, theta_meas`` (measured poses, R rows) and ``v_applied, omega_applied`` (delivered
    rates) are the true ones' arrays when the sensor and the actuator are ideal.
    """

    def __init__(self, **arrays):
        self.__dict__.update(arrays)


class FullRecorder:
    """Every time series, preallocated for K samples.

    Parameters
    ----------
    keep_tau : bool
        Also keep the reference clocks (needed to rebuild theta_ref where the paths turn on the spot).
    """

    def __init__(self, keep_tau: bool = False):
        self.keep_tau = keep_tau

    def start(self, K, n, state):
        self.X, self.Y, self.TH, self.S = (np.empty((K + 1, n)) for _ in range(4))
        self.TAU = np.empty((K, n)) if self.keep_tau else None
        self.VD, self.VR, self.WR, self.V, self.W = (np.empty((K, n)) for _ in range(5))
        self.meas = self.applied = None
        self.E2 = None

    def record(self, p):
        k = p.k
        self.X[k], self.Y[k], self.TH[k], self.S[k] = p.x, p.y, p.th, p.s
        self.VD[k], self.VR[k], self.WR[k], self.V[k], self.W[k] = p.v_des, p.v_ref, p.w_ref, p.v, p.w
        if self.TAU is not None:
            self.TAU[k] = p.tau
        if p.xm is not p.x:  # a real sensor: keep what it measured too
            if self.meas is None:
                self.meas = tuple(np.full_like(self.V, np.nan) for _ in range(3))
            self.meas[0][k], self.meas[1][k], self.meas[2][k] = p.xm, p.ym, p.thm
        if p.va is not p.v:
            if self.applied is None:
                self.applied = (np.full_like(self.V, np.nan), np.full_like(self.V, np.nan))
            self.applied[0][k], self.applied[1][k] = p.va, p.wa

    def series(self, k_done, st):
        R = k_done
        self.X[R], self.Y[R], self.TH[R] = st.x, st.y, st.th
        sl = slice(0, R)
        meas = (self.X[sl], self.Y[sl], self.TH[sl]) if self.meas is None else tuple(m[sl] for m in self.meas)
        app = (self.V[sl], self.W[sl]) if self.applied is None else tuple(a[sl] for a in self.applied)
        return Series(
            x=self.X[: R + 1],
            y=self.Y[: R + 1],
            theta=self.TH[: R + 1],
            s=self.S[: R + 1],
            v_des=self.VD[sl],
            v_ref=self.VR[sl],
            omega_ref=self.WR[sl],
            v=self.V[sl],
            omega=self.W[sl],
            x_meas=meas[0],
            y_meas=meas[1],
            theta_meas=meas[2],
            v_applied=app[0],
            omega_applied=app[1],
            online=None,
            rms_position_error=None,
            full=True,
            tau=None if self.TAU is None else self.TAU[sl],
        )


class SummaryRecorder:
    """First and last pose, input extremes, RMS of the true position error, Theorem 1 checked online.

    Parameters
    ----------
    ctrl : controller
    names : tuple of str
    T : float
        Sample time [s].
    a_ref_max : float
        Acceleration above which a step of v_ref counts as a jump [m/s^2].
    """

    def __init__(self, ctrl, T, a_ref_max, names):
        self.ctrl, self.T, self.a_ref_max, self.names = ctrl, T, a_ref_max, tuple(names)

    def start(self, K, n, state):
        self.online = OnlineCheck(self.ctrl, n, self.T, self.a_ref_max)
        self.x0 = (state.x.copy(), state.y.copy(), state.th.copy())
        self.e2 = np.zeros(n)
        self.count = 0
        # Position errors buffered and summed in blocks: a row copy per sample, not four NumPy calls.
        self._ex, self._ey = np.empty((self.BLOCK, n)), np.empty((self.BLOCK, n))
        self._m = 0

    BLOCK = 64

    def _flush(self):
        m = self._m
        if m:
            ex, ey = self._ex[:m], self._ey[:m]
            self.e2 += np.einsum("ij,ij->j", ex, ex) + np.einsum("ij,ij->j", ey, ey)
            self.count += m
            self._m = 0

    def record(self, p):
        self.online.update(p.t, p.v_ref, p.w_ref, p.v, p.w)
        m = self._m
        if p.xm is p.x:  # exact sensing: the controller's error is the true error
            self._ex[m], self._ey[m] = p.x_e, p.y_e
        else:
            np.subtract(p.x_ref, p.x, out=self._ex[m])
            np.subtract(p.y_ref, p.y, out=self._ey[m])
        self._m = m + 1
        if self._m == self.BLOCK:
            self._flush()

    def series(self, k_done, st):
        on = self.online
        report = on.report(self.names)  # flushes the last block, so the extremes below are final
        self._flush()
        first = np.vstack  # rows: the first and the last sample
        row = lambda a: a[None, :]  # noqa: E731
        rms = np.sqrt(self.e2 / max(self.count, 1))
        zero = np.zeros((1, len(st.x)))
        return Series(
            x=first([self.x0[0], st.x]),
            y=first([self.x0[1], st.y]),
            theta=first([self.x0[2], st.th]),
            s=None,
            v_des=zero,
            v_ref=row(on.max_abs_v_ref),
            omega_ref=row(on.max_abs_w_ref),
            v=row(on.max_abs_v),
            omega=row(on.max_abs_w),
            x_meas=None,
            y_meas=None,
            theta_meas=None,
            v_applied=None,
            omega_applied=None,
            online=report,
            rms_position_error=rms,
            full=False,
        )


class PairRecorder:
    """Every pair's true distance to collision (29) at every sample (small fleets)."""

    def __init__(self, D):
        self.D = D

    def start(self, K, n, state):
        self.i, self.j = np.triu_indices(n, k=1)
        self.PD = np.empty((K + 1, len(self.i)))

    def record(self, p):
        self.PD[p.k] = distances_to_collision(p.x, p.y, self.D, self.i, self.j)

    def finish(self, K, x, y):
        self.PD[K] = distances_to_collision(x, y, self.D, self.i, self.j)
        return self.PD[: K + 1]
