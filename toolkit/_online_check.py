"""Theorem 1's hypotheses checked online during a run (summary recording): a LOCAL COPY.

Branch i9 moves this class to ``toolkit.assumptions.OnlineCheck`` (same constructor, ``update``,
``report`` and attributes; INTERFACES item 2). Until that merge, the loop uses this copy through one
import line in :mod:`toolkit.recorders`; the integrator switches that line and deletes this module.
"""

from __future__ import annotations

import numpy as np

from .assumptions import AssumptionReport

__all__ = ["OnlineCheck"]


class OnlineCheck:
    """Theorem 1's hypotheses accumulated during a run (``record="summary"``): extremes and first violations.

    Samples are buffered and checked in blocks, so the per-sample cost is a row copy, not a dozen
    NumPy calls.
    """

    BLOCK = 64

    def __init__(self, ctrl, n, T, a_ref_max):
        self.ctrl, self.T, self.a_ref_max = ctrl, T, a_ref_max
        inf = np.full(n, np.inf)
        self.max_abs_v_ref, self.max_abs_w_ref = np.zeros(n), np.zeros(n)
        self.max_abs_v, self.max_abs_w = np.zeros(n), np.zeros(n)
        self.min_kx, self.min_kth, self.max_rate = inf.copy(), inf.copy(), np.zeros(n)
        self.prev = None
        self.first = {}
        self.samples = 0
        self._buf = np.empty((4, self.BLOCK, n))
        self._t = np.empty(self.BLOCK)
        self._k = 0

    def update(self, t, v_ref, w_ref, v, w):
        b, k = self._buf, self._k
        b[0, k], b[1, k], b[2, k], b[3, k] = v_ref, w_ref, v, w
        self._t[k] = t
        self._k = k + 1
        if self._k == self.BLOCK:
            self._flush()

    def _flag(self, name, mask, t):
        any_ = mask.any(axis=0)
        if any_.any():
            f = self.first.setdefault(name, np.full(mask.shape[1], np.nan))
            first_t = t[np.argmax(mask, axis=0)]
            new = any_ & np.isnan(f)
            f[new] = first_t[new]

    def _flush(self):
        m = self._k
        if m == 0:
            return
        c = self.ctrl
        vr, wr, v, w = (self._buf[q, :m] for q in range(4))
        t = self._t[:m]
        av, aw = np.abs(vr), np.abs(wr)
        np.maximum(self.max_abs_v_ref, av.max(axis=0), out=self.max_abs_v_ref)
        np.maximum(self.max_abs_w_ref, aw.max(axis=0), out=self.max_abs_w_ref)
        np.maximum(self.max_abs_v, np.abs(v).max(axis=0), out=self.max_abs_v)
        np.maximum(self.max_abs_w, np.abs(w).max(axis=0), out=self.max_abs_w)
        kx, kth = c.gains(vr, wr)
        kx, kth = np.broadcast_to(kx, vr.shape), np.broadcast_to(kth, vr.shape)
        np.minimum(self.min_kx, kx.min(axis=0), out=self.min_kx)
        np.minimum(self.min_kth, kth.min(axis=0), out=self.min_kth)
        seq = vr if self.prev is None else np.vstack([self.prev[None, :], vr])
        t_rate = t[:-1] if self.prev is None else t - self.T
        if len(seq) > 1:
            rate = np.abs(np.diff(seq, axis=0)) / self.T
            np.maximum(self.max_rate, rate.max(axis=0), out=self.max_rate)
            self._flag("v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)", rate > self.a_ref_max, t_rate)
        self.prev = vr[-1].copy()
        vm, wm = float(c.v_max), float(c.omega_max)
        self._flag("|v_ref| < v_max", av >= vm, t)
        self._flag("|omega_ref| < omega_max", aw >= wm, t)
        self._flag("k_x(t) > 0 (18b)", kx <= 0, t)
        self._flag("k_theta(t) > 0 (18c)", kth <= 0, t)
        self.samples += m
        self._k = 0

    def report(self, names) -> AssumptionReport:
        from .assumptions import RobotVerdict, Violation

        self._flush()
        robots = []
        for r, name in enumerate(names):
            viol = tuple(Violation(name, hyp, float(f[r]), float("nan"), float("nan"))
                         for hyp, f in self.first.items() if not np.isnan(f[r]))
            robots.append(RobotVerdict(name, float(self.max_abs_v_ref[r]), float(self.max_abs_w_ref[r]),
                                       float(self.min_kx[r]), float(self.min_kth[r]), float(self.max_rate[r]),
                                       (), tuple(sorted(viol, key=lambda v: v.time))))
        return AssumptionReport(tuple(robots), label="coordinated references (online, no intervals)",
                                settings={"a_ref_max": self.a_ref_max, "samples": self.samples})
