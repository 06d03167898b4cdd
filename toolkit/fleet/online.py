"""Theorem 1's hypotheses checked online, during a run that keeps no series: :class:`OnlineCheck`.

The same hypotheses as the check before and after a run (:func:`toolkit.fleet.assumptions.check_references`,
from :func:`toolkit.controllers.hypotheses.theorem1_hypotheses`), accumulated block by block while the run
goes (``record="summary"``): the extremes of the references and gains, the rate bound of ``v_ref``, and the
first violation of each hypothesis per robot. The verdict is an
:class:`~toolkit.fleet.assumptions.AssumptionReport` without case intervals (they need the whole record).
"""

from __future__ import annotations

import numpy as np

from toolkit.fleet.assumptions import AssumptionReport, RobotVerdict, Violation, _levels, _online_evaluators

__all__ = ["OnlineCheck"]


class OnlineCheck:
    """Theorem 1's hypotheses accumulated during a run (``record="summary"``): extremes and first violations.

    The same hypotheses as the pre-run check (:func:`toolkit.controllers.hypotheses.theorem1_hypotheses`), plus the
    uniform continuity of ``v_ref`` (a rate bound between samples). Samples are buffered and checked in
    blocks, so the per-sample cost is a row copy.

    Parameters
    ----------
    ctrl : controller
    n : int
        Number of robots.
    T : float
        Sample time [s].
    a_ref_max : float
        Largest accepted |dv_ref/dt| [m/s^2].
    """

    BLOCK = 64

    def __init__(self, ctrl, n, T, a_ref_max):
        self.ctrl, self.T, self.a_ref_max = ctrl, T, a_ref_max

        # identities (the complement schedule meets (18b), (18c) with equality) need no evaluation per block
        self.hypotheses, self._holds, self._monotone = _online_evaluators(ctrl)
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
        """Record one sample: references and inputs, arrays of shape (n,)."""
        b, k = self._buf, self._k
        b[0, k], b[1, k], b[2, k], b[3, k] = v_ref, w_ref, v, w
        self._t[k] = t
        self._k = k + 1
        if self._k == self.BLOCK:
            self._flush()

    def update_block(self, t, v_ref, w_ref, v, w):
        """Record ``m`` samples at once (arrays of shape (m,) and (m, n)): the same as ``m`` calls of :meth:`update`."""
        a, rows = 0, len(t)
        if self._k == 0 and rows >= self.BLOCK:
            # A whole block at once: extremes, first violations and rates do not depend on how samples are grouped.
            self._buf, self._t, self._k = np.stack([v_ref, w_ref, v, w]), np.asarray(t), rows
            try:
                self._flush()
            finally:
                self._buf, self._t, self._k = np.empty((4, self.BLOCK, v_ref.shape[1])), np.empty(self.BLOCK), 0
            return
        while a < rows:
            k = self._k
            take = min(rows - a, self.BLOCK - k)
            b = self._buf
            b[0, k : k + take], b[1, k : k + take] = v_ref[a : a + take], w_ref[a : a + take]
            b[2, k : k + take], b[3, k : k + take] = v[a : a + take], w[a : a + take]
            self._t[k : k + take] = t[a : a + take]
            self._k = k + take
            a += take
            if self._k == self.BLOCK:
                self._flush()

    RATE = "v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)"

    def _flag(self, name, mask, t, cols=None):
        any_ = mask.any(axis=0)
        if any_.any():
            f = self.first.setdefault(name, np.full(self.max_abs_v.shape[0], np.nan))
            first_t = t[np.argmax(mask, axis=0)]
            if cols is None:
                new = any_ & np.isnan(f)
                f[new] = first_t[new]
            else:  # mask holds the columns ``cols`` only
                new = any_ & np.isnan(f[cols])
                f[cols[new]] = first_t[new]

    def _flush(self):
        m = self._k
        if m == 0:
            return
        vr, wr, v, w = (self._buf[q, :m] for q in range(4))
        t = self._t[:m]
        av, aw = np.abs(vr), np.abs(wr)
        top_v, top_w = av.max(axis=0), aw.max(axis=0)  # NaN where a column holds NaN (then checked in full)
        np.maximum(self.max_abs_v_ref, top_v, out=self.max_abs_v_ref)
        np.maximum(self.max_abs_w_ref, top_w, out=self.max_abs_w_ref)
        np.maximum(self.max_abs_v, np.abs(v).max(axis=0), out=self.max_abs_v)
        np.maximum(self.max_abs_w, np.abs(w).max(axis=0), out=self.max_abs_w)
        kx, kth = _levels(self.ctrl, vr, wr)
        np.fmin(self.min_kx, kx.min(axis=0), out=self.min_kx)
        np.fmin(self.min_kth, kth.min(axis=0), out=self.min_kth)
        seq = vr if self.prev is None else np.vstack([self.prev[None, :], vr])
        t_rate = t[:-1] if self.prev is None else t - self.T
        if len(seq) > 1:
            rate = np.abs(np.diff(seq, axis=0)) / self.T
            np.maximum(self.max_rate, rate.max(axis=0), out=self.max_rate)
            self._flag(self.RATE, rate > self.a_ref_max, t_rate)
        self.prev = vr[-1].copy()
        for h, f, mono in zip(self.hypotheses, self._holds, self._monotone):
            if not mono:
                self._flag(h.name, ~f(vr, wr), t)
                continue
            cols = np.flatnonzero(~np.asarray(f(top_v, top_w), bool))
            if len(cols):
                self._flag(h.name, ~f(vr[:, cols], wr[:, cols]), t, cols)
        self.samples += m
        self._k = 0

    def report(self, names) -> AssumptionReport:
        """The accumulated verdict (no case intervals: they need the whole record)."""
        self._flush()
        robots = []
        for r, name in enumerate(names):
            viol = tuple(
                Violation(name, hyp, float(f[r]), float("nan"), float("nan"))
                for hyp, f in self.first.items()
                if not np.isnan(f[r])
            )
            robots.append(
                RobotVerdict(
                    name,
                    float(self.max_abs_v_ref[r]),
                    float(self.max_abs_w_ref[r]),
                    float(self.min_kx[r]),
                    float(self.min_kth[r]),
                    float(self.max_rate[r]),
                    (),
                    tuple(sorted(viol, key=lambda v: v.time)),
                )
            )
        return AssumptionReport(
            tuple(robots),
            label="coordinated references (online, no intervals)",
            settings={"a_ref_max": self.a_ref_max, "samples": int(self.samples)},
        )
