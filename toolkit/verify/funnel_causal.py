"""The funnel's induction proven sample by sample (causal): no global guess of the boxes.

The one-sample step of :mod:`toolkit.verify.funnel` (``delta_{k+1} in J_c,k xi_k + [-E_k, E_k]``,
``xi_k = (delta_k, delta_j(k), w_k)``, ``j(k) = max(k - d, 0) <= k``) needs the boxes of ``delta_k`` and
``delta_j(k)`` only: boxes of samples ``<= k``. So the induction is causal. If ``delta_i in Z_i`` is proven for every
``i <= k`` (``Z_i`` the hull of the zonotope of the propagation), the enclosure of step ``k`` over ``Z_k`` and
``Z_j(k)`` and one more step of the zonotope prove ``delta_{k+1} in Z_{k+1}``: the least boxes this enclosure can
prove, with no slack on the remainder ``E = R(B) xi(B)`` (quadratic in the box, so the global induction's guess
``1.25 x`` the hull inflated it about 1.56 times, and had no fixed point at the paper's camera).

Sample by sample is exact but slow (one interval evaluation per sample), so :func:`causal_funnel` proceeds by
windows of :data:`WINDOW` samples, evaluated at once: from the proven prefix ``0..k0`` (and the zonotope's state at
``k0``, kept so the propagation resumes) guess the boxes ``B_k`` of the window's samples ``k0 < k < k1`` (the proven
``Z_k0`` carried along the linear propagation, times :data:`SLACK`), enclose the window's steps over the proven boxes
where ``k <= k0`` and the guesses elsewhere, propagate. If the window's hulls satisfy ``H_k subset B_k`` for
``k0 < k < m``, every step ``k0 .. m - 1`` was enclosed over boxes that contain the proven sets, so ``H_k0+1 ..
H_m`` are proven (``H_m`` too, even if it exceeds ``B_m``: step ``m - 1`` used ``B_m-1`` and ``B_j(m-1)``). The
prefix grows by at least one sample per evaluation (step ``k0`` uses proven boxes only), so the induction never
stalls; a guess that failed is enlarged (``max(B, SLACK H)``) at most :data:`TRIES` times, then the proven prefix is
taken and the next window starts there. It ends with the whole run proven, or with no funnel when a deviation
bound leaves :data:`LIMIT` (or is not finite, or the heading error's box reaches +-pi): the robot, time and
coordinate are named.

The robots are independent in the funnel (planned mode: each one's deviation depends on its own measurements
only), so a robot whose funnel blew up is dropped and the others go on; the robots that blew up are then proven
again with :data:`FINE` pieces of the mean Jacobian (:func:`toolkit.verify.funnel._averaged`: the upper Riemann sum
of the enclosures over the scaled boxes, whose radius tends to the slope's as the pieces grow; the remainder's
interval dependency grows faster than linearly with the box, so the finer sum gains more than the (m + 1) / 2m
factor suggests). Either is sound; the finer one is kept.
"""

from __future__ import annotations

import numpy as np

from toolkit.verify.funnel import (
    PIECES,
    FunnelTube,
    _base,
    _noise_generators,
    propagate,
    step_jacobian,
)
from toolkit.verify.zonotope import Zonotope

__all__ = ["WINDOW", "SLACK", "TRIES", "FINE", "LIMIT", "window_enclosure", "causal_funnel"]

#: Samples enclosed at once.
WINDOW = 100
#: The guess of a window's boxes: this times the hull carried along the linear propagation (or the failed hull).
SLACK = 1.03
#: Guesses of one window before its proven prefix is taken.
TRIES = 3
#: Pieces of the mean Jacobian for a robot whose funnel blew up with :data:`~toolkit.verify.funnel.PIECES`.
FINE = 16
#: A position deviation bound beyond this [m] (or a heading bound beyond 1 rad): the funnel has blown up.
LIMIT = 0.5


def _split(enc):
    lo, hi = enc["J_lo"], enc["J_hi"]
    mid = 0.5 * (lo + hi)
    return mid, np.maximum(hi - mid, mid - lo) * (1.0 + 1e-12)


def window_enclosure(ctrl, nom, es, j, Bx, ks, eps_p: float, eps_theta: float, pieces: int, robots=None):
    """``(J_c, R, enclosure over the whole box)`` of the steps ``ks``: the mean Jacobian over ``pieces`` scaled boxes.

    As :func:`toolkit.verify.funnel._averaged` on the rows ``ks`` only. ``es`` and ``Bx`` (K + 1, 3, n'): the nominal
    error and the boxes of the robots ``robots`` (default all), rows ``ks`` and ``j[ks]`` read.
    """
    W = len(ks)
    f = (np.arange(1, pieces + 1) / pieces)[:, None, None, None]  # the pieces, stacked on the rows: one evaluation
    kk = np.tile(ks, pieces)
    b_now, b_cap = (f * Bx[ks][None]).reshape(-1, *Bx.shape[1:]), (f * Bx[j[ks]][None]).reshape(-1, *Bx.shape[1:])
    e_now, e_cap = np.tile(es[ks], (pieces, 1, 1)), np.tile(es[j[ks]], (pieces, 1, 1))
    fe = np.repeat(f[:, 0, 0, 0], W)[:, None]
    enc = step_jacobian(ctrl, nom, e_now, b_now, e_cap, b_cap, fe * eps_p, fe * eps_theta, ks=kk, robots=robots)
    c, r = _split(enc)
    Jc = c.reshape(pieces, W, *c.shape[1:]).sum(axis=0) / pieces
    R = r.reshape(pieces, W, *r.shape[1:]).sum(axis=0) * ((1.0 + 1e-12) / pieces)
    last = {key: enc[key][-W:] for key in ("speed", "wraps")}  # the whole box (the last piece)
    return Jc, R, last


def _induction(ctrl, nom, eps_p, eps_theta, cols, pieces, window, remainder, on_fail=None):
    """The causal induction for the robots ``cols``: ``(Z, rad, speed, failed, evals)``.

    ``Z`` (K + 1, 3, n') the proven hulls, ``rad`` (K + 1, n') the position part's bound, ``speed`` (K, n');
    ``failed`` {column: (sample, text)} for the robots whose funnel blew up (their columns are then meaningless; the
    others go on: the robots are independent in the funnel). ``on_fail(column, sample, text)``: called at each
    blow-up; False ends the induction there.
    """
    K = nom.measured.shape[0]
    d = nom.delay
    j, es, phi, _, start = _base(ctrl, nom)
    es, phi, start = es[..., cols], phi[:, cols], start[cols]
    n = len(cols)
    noise = _noise_generators(eps_p, eps_theta)
    Wv = np.array([eps_p, eps_p, eps_theta])
    key = ("linear", id(ctrl), float(eps_p), float(eps_theta))
    if key not in nom.cache:  # the linear propagation at the nominal: only a guide for the guesses
        pt = nom.cache["point", id(ctrl)]
        lin = propagate(pt[..., :3], pt[..., 3:6], pt[..., 6:] @ noise, _base(ctrl, nom)[2], _base(ctrl, nom)[4], d)[0]
        nom.cache[key] = np.transpose(lin, (0, 2, 1)) + 1e-12
    lin = nom.cache[key][..., cols]
    Z = np.zeros((K + 1, 3, n))  # the proven hulls (rows <= k0)
    Z[0] = start.T
    rad = np.zeros((K + 1, n))
    rad[0] = np.max(start[:, :2], axis=1) * np.sqrt(2.0)
    speed = np.zeros((K, n))
    Bx = Z.copy()
    zs = Zonotope(start, d, noise.shape[1] + 3)
    active = np.ones(n, dtype=bool)
    failed, k0, evals = {}, 0, 0
    robots = None if n == nom.measured.shape[2] else np.asarray(cols)

    def attempt(ks):
        # a box that has blown up overflows to inf / NaN: a hull that is not finite is never accepted (over, big)
        with np.errstate(invalid="ignore", over="ignore"):
            Jc, R, enc = window_enclosure(ctrl, nom, es, j, Bx, ks, eps_p, eps_theta, pieces, robots)
            xi = np.concatenate([np.transpose(Bx[ks], (0, 2, 1)), np.transpose(Bx[j[ks]], (0, 2, 1))], axis=2)
            xi = np.concatenate([xi, np.broadcast_to(Wv, (len(ks), n, 3))], axis=2)
            # the remainder, the nominal's floating point, the rounding of the float products (as funnel_tube)
            E = np.einsum("knij,knj->kni", R + 1e-14 * np.abs(Jc), xi) * (1.0 + 1e-12)
            E = (E if remainder else 0.0 * E) + phi[ks]
        trial = zs.copy()
        with np.errstate(invalid="ignore", over="ignore"):
            H, r = trial.advance(Jc[..., :3], Jc[..., 3:6], Jc[..., 6:] @ noise, E)
            HT = np.transpose(H, (0, 2, 1))  # samples ks + 1
            over = ~(HT[:-1] <= Bx[ks[1:]])  # NaN counts as over
        bad = over[..., active].any(axis=(1, 2))
        m = len(ks) if not bad.any() else int(np.argmax(bad)) + 1  # steps accepted: ks[0] .. ks[m - 1]
        return m, (Jc, E, HT, r, enc), trial

    while k0 < K and active.any():
        k1 = min(k0 + window, K)
        ks = np.arange(k0, k1)
        Bx[: k0 + 1] = Z[: k0 + 1]
        Bx[k0 + 1 : k1] = SLACK * lin[k0 + 1 : k1] * (Z[k0] / lin[k0])[None]
        Bx[:, :, ~active] = 0.0  # a robot that blew up: its nominal only (its columns are not read)
        for attempt_no in range(TRIES):
            evals += 1
            m, parts, trial = attempt(ks)
            if m == len(ks) or attempt_no == TRIES - 1:
                break
            Bx[k0 + 1 : k1] = np.maximum(Bx[k0 + 1 : k1], SLACK * np.nan_to_num(parts[2][:-1], nan=0.0))
        Jc, E, HT, r, enc = parts
        if m < len(ks):  # only the prefix: the state re-advanced from k0 on the accepted steps
            with np.errstate(invalid="ignore", over="ignore"):
                zs.advance(Jc[:m, ..., :3], Jc[:m, ..., 3:6], Jc[:m, ..., 6:] @ noise, E[:m])
        else:
            zs = trial
        acc = slice(k0 + 1, k0 + m + 1)
        Z[acc], rad[acc], speed[k0 : k0 + m] = HT[:m], r[:m], np.fmin(enc["speed"][:m], ctrl.v_max)
        wr = enc["wraps"][:m]
        # (m, n); NaN: big, in the hull or in the radius the pairs read (a NaN radius would pass their tests)
        big = ~((Z[acc][:, :2] <= LIMIT).all(axis=1) & (Z[acc][:, 2] <= 1.0) & (rad[acc] <= LIMIT))
        for c in np.flatnonzero(active & (wr.any(axis=0) | big.any(axis=0))):
            kw = int(np.argmax(wr[:, c])) if wr[:, c].any() else m
            kb = int(np.argmax(big[:, c])) + 1 if big[:, c].any() else m + 1
            if kw < kb:
                failed[c] = (k0 + kw, f"the heading error's box reaches +-pi at t = {(k0 + kw) * nom.T:.2f} s")
            else:
                z = Z[k0 + kb][:, c]
                q = int(np.argmax(np.where(np.isfinite(z), z / np.array([LIMIT, LIMIT, 1.0]), np.inf)))
                failed[c] = (
                    k0 + kb,
                    f"the funnel blows up: at t = {(k0 + kb) * nom.T:.2f} s the {('x_e', 'y_e', 'theta_e')[q]} "
                    f"deviation bound is {float(z[q]):.3g} (the linear propagation's: {float(lin[k0 + kb, q, c]):.3g})",
                )
            active[c] = False
            zs.G[c] = 0.0  # its set is not used again (kept finite)
            if on_fail is not None and not on_fail(c, *failed[c]):
                return Z, rad, speed, failed, evals
        k0 += m
    return Z, rad, speed, failed, evals


def causal_funnel(
    ctrl,
    nom,
    eps_p: float,
    eps_theta: float,
    names=None,
    pieces: int = PIECES,
    fine: int = FINE,
    window: int = WINDOW,
    remainder: bool = True,
) -> FunnelTube:
    """The funnel around ``nom`` for ``|w_p| <= eps_p``, ``|w_theta| <= eps_theta``, proven window by window.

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
    pieces, fine : int
        Pieces of the mean Jacobian: every robot, and a robot whose funnel blew up, again (module docstring;
        ``fine <= pieces``: not again).
    window : int
        Samples enclosed at once.
    remainder : bool
        False drops the remainder ``E`` (only the floating point is kept): **not sound**, the linear propagation;
        for the tests that must catch it.

    Returns
    -------
    FunnelTube
        ``passes`` counts the windows' evaluations.
    """
    K, _, n = nom.measured.shape
    names = list(names) if names is not None else [str(r) for r in range(n)]
    fp = _base(ctrl, nom)[3]
    again = {}  # robot: its fine induction's (Z, rad, speed), or None when that one blew up too

    def retry(c, k, text):  # a robot that blew up, again with finer pieces; False (stop) if that blows up too
        if fine <= pieces:
            return False
        Zf, rf, sf, ff, ef = _induction(ctrl, nom, eps_p, eps_theta, np.array([c]), fine, window, remainder)
        again[c] = (None, ff[0]) if ff else ((Zf, rf, sf), ef)
        return not ff

    every = np.arange(n)
    Z, rad, speed, failed, evals = _induction(ctrl, nom, eps_p, eps_theta, every, pieces, window, remainder, retry)
    for c, (res, extra) in again.items():
        if res is not None:
            Z[..., [c]], rad[:, [c]], speed[:, [c]] = res
            evals += extra
            failed.pop(c)
        else:
            failed[c] = extra
    if failed:
        c = min(failed, key=lambda r: failed[r][0])
        return FunnelTube.unproven(f"robot {names[c]}: {failed[c][1]}", K, n, ctrl.v_max, fp, evals)
    es = _base(ctrl, nom)[1]
    # |p - p*| <= |delta e_xy| + |delta theta| |e*_xy| (p = p_r - R(theta) e_xy)
    radius = rad + Z[:, 2] * np.hypot(es[:, 0], es[:, 1]) * (1.0 + 1e-12)
    return FunnelTube(True, "", radius, Z[:, 2].copy(), speed, fp, evals, Z)
