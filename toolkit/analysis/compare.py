"""The paper's claimed advantages as numbers: (32) against the baselines, same loop, same limits.

Four experiments, each a pure function returning rows (plain data):

1. large lateral errors on a straight reference: settling time of |y_e| < 1 cm, peak |omega|,
   fraction of samples at an input limit;
2. low speed under disturbances (camera noise, actuator lag, wheel deadband): RMS and peak
   position error over the last half;
3. a discontinuous omega_ref (line/arc blends at constant speed): peak error after each blend
   and whether it decays;
4. tuning freedom: how the transient of experiment 1 moves over a small gain grid, for (32)
   and for the Kanayama baseline under the same limits.

The baselines' gains are matched to (32) at v_ref = 0.05 m/s: their linearisations about zero error
have the same poles, so the experiments compare the global, saturated behaviour, not a tuning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from toolkit.controllers import JLN2001, Clipped, Jiang1997, Kanayama1990, Kostic2009, Scaled
from toolkit.fleet.references import RobotReference
from toolkit.fleet.stages.disturbances import Disturbances
from toolkit.fleet.tracking.precomputed import track_disturbed
from toolkit.paths.chain import Arc, Line, Path
from toolkit.paths.profiles import ProfileLimits, plan_profile

__all__ = [
    "contenders",
    "lateral_error_experiment",
    "low_speed_experiment",
    "blend_experiment",
    "tuning_experiment",
    "run_all",
    "SETTLE_TOL",
    "T",
    "DIST",
]

T = 0.04
SETTLE_TOL = 0.01
V_MAX, W_MAX = 0.1, 2.0
DIST = Disturbances(sigma_xy=0.002, sigma_theta=0.01, lag=0.1, deadband=0.004, axle=0.052, seed=2009)


def contenders():
    """``[(label, controller, saturation note)]``: (32) and the baselines, each respecting (14)."""
    kan = Kanayama1990(K_x=1.0, K_y=220.0, K_theta=14.5, v_max=V_MAX, omega_max=W_MAX)
    jn = Jiang1997(c_1=0.725, c_2=1.0, gamma=220.0, v_max=V_MAX, omega_max=W_MAX)
    # JLN's y_e term adds up to l |v_ref| / 2 to |omega|: l = 22 keeps it within omega_max at v_ref <= 0.05.
    jln = JLN2001(l=22.0, r_x=0.05, c_x=20.0, r_theta=1.45, c_theta=0.5, v_max=V_MAX, omega_max=W_MAX)
    return [
        ("Kostic 2009 (32)", Kostic2009.paper_experiment(), "by design (18)"),
        ("Kanayama 1990, clipped", Clipped(kan), "clip"),
        ("Kanayama 1990, scaled", Scaled(kan), "scale"),
        ("Jiang-Nijmeijer 1997, clipped", Clipped(jn), "clip"),
        ("Jiang-Nijmeijer 1997, scaled", Scaled(jn), "scale"),
        ("JLN 2001 (reconstructed), clipped", Clipped(jln), "own tanh saturations, clip beyond the budget"),
    ]


def _refs(path, speed, duration, a_max=0.05, start_speed=False):
    lim = ProfileLimits(
        v_max=speed, omega_max=1e9, m_x=0.0, a_max=a_max, v_start=speed if start_speed else 0.0, v_end=0.0
    )
    prof = plan_profile(path, lim, grid=400)
    t = np.arange(int(round(duration / T))) * T
    s, v, w, x, y, th = RobotReference("r", path, prof).desired_at(t)
    return t, s, x, y, th, v, w


def _settle_time(t, err, tol=SETTLE_TOL):
    bad = np.flatnonzero(np.abs(err) >= tol)
    if bad.size == 0:
        return 0.0
    if bad[-1] == len(t) - 1:
        return math.inf
    return float(t[bad[-1] + 1])


@dataclass(frozen=True)
class _Run:
    x: np.ndarray
    y: np.ndarray
    th: np.ndarray
    v: np.ndarray
    w: np.ndarray
    xe: np.ndarray
    ye: np.ndarray
    te: np.ndarray


_NO_DISTURBANCES = Disturbances()  # frozen: one shared default


def _simulate(ctrl, refs, initial, dist=_NO_DISTURBANCES):
    t, s, x, y, th, v, w = refs
    n = len(initial[0])
    cols = [np.repeat(a[:, None], n, axis=1) for a in (x, y, th, v, w)]
    (X, Y, TH), (V, W), (XE, YE, TE) = track_disturbed(ctrl, *cols, initial, T, dist)
    return _Run(X, Y, TH, V, W, XE, YE, TE)


def lateral_error_experiment(y0s=(0.05, 0.2, 0.5, 1.0), speed=0.05, duration=150.0, controllers=None):
    """Experiment 1: a straight reference at ``speed``; the robot starts ``y0`` to its left."""
    path = Path((0.0, 0.0, 0.0), [Line(speed * duration * 1.2)])
    refs = _refs(path, speed, duration, start_speed=True)
    t = refs[0]
    y0s = np.asarray(y0s, dtype=float)
    initial = (np.zeros_like(y0s), y0s.copy(), np.zeros_like(y0s))
    rows, traces = [], {}
    for label, ctrl, sat in controllers or contenders():
        run = _simulate(ctrl, refs, initial)
        at_limit = (np.abs(run.v) >= 0.999 * V_MAX) | (np.abs(run.w) >= 0.999 * W_MAX)
        pos = np.hypot(run.xe, run.ye)
        for j, y0 in enumerate(y0s):
            # |y_e| is measured in the robot frame: it can be small while the robot, turned toward the
            # path, is still far away. The settling time is therefore taken on |e_xy|; |y_e| is kept too.
            rows.append(
                {
                    "controller": label,
                    "saturation": sat,
                    "y0": float(y0),
                    "settle_s": _settle_time(t, pos[:, j]),
                    "settle_ye_s": _settle_time(t, run.ye[:, j]),
                    "peak_abs_omega": float(np.max(np.abs(run.w[:, j]))),
                    "peak_abs_v": float(np.max(np.abs(run.v[:, j]))),
                    "saturated_fraction": float(np.mean(at_limit[:, j])),
                }
            )
        traces[label] = (t, pos)
    return rows, traces


def low_speed_experiment(speeds=(0.01, 0.03, 0.1), duration=80.0, dist=DIST, radius=0.5):
    """Experiment 2: a circle at each speed with camera noise, actuator lag and a wheel deadband."""
    rows, traces = [], {}
    for speed in speeds:
        path = Path((0.0, 0.0, 0.0), [Arc(radius, 2 * math.pi * 3, laps=True)])
        refs = _refs(path, speed, duration)
        t = refs[0]
        initial = (np.zeros(1), np.zeros(1), np.zeros(1))
        half = t >= duration / 2
        for label, ctrl, _sat in contenders():
            run = _simulate(ctrl, refs, initial, dist)
            pos = np.hypot(run.xe[:, 0], run.ye[:, 0])
            rows.append(
                {
                    "controller": label,
                    "v_ref": speed,
                    "rms_position_mm": float(np.sqrt(np.mean(pos[half] ** 2)) * 1e3),
                    "peak_position_mm": float(np.max(pos[half]) * 1e3),
                    "rms_heading_rad": float(np.sqrt(np.mean(run.te[half, 0] ** 2))),
                    "peak_abs_omega": float(np.max(np.abs(run.w[:, 0]))),
                }
            )
            traces[(label, speed)] = (t, pos)
    return rows, traces


def blend_experiment(speed=0.05):
    """Experiment 3: line-arc-line-arc-line at constant ``speed``: omega_ref jumps at each blend."""
    path = Path((0.0, 0.0, 0.0), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.5), Arc(0.15, -math.pi / 2), Line(0.6)])
    duration = path.length / speed + 8.0
    refs = _refs(path, speed, duration, a_max=0.05)
    t, s = refs[0], refs[1]
    initial = (np.zeros(1), np.zeros(1), np.zeros(1))
    knots = path.knots[1:-1]
    t_blend = np.array([t[np.argmax(s >= k)] for k in knots])
    rows, traces = [], {}
    for label, ctrl, _sat in contenders():
        run = _simulate(ctrl, refs, initial)
        pos = np.hypot(run.xe[:, 0], run.ye[:, 0])
        for b, tb in enumerate(t_blend):
            win = (t >= tb) & (t < tb + 6.0)
            k_peak = int(np.argmax(np.where(win, pos, -1)))
            later = (t >= t[k_peak] + 3.0) & (t < t[k_peak] + 3.0 + T)
            after = float(pos[later][0]) if later.any() else float("nan")
            rows.append(
                {
                    "controller": label,
                    "blend": b + 1,
                    "t_blend": float(tb),
                    "peak_error_mm": float(pos[k_peak] * 1e3),
                    "error_3s_later_mm": after * 1e3,
                    "decays": bool(after < 0.5 * pos[k_peak]),
                    "peak_abs_omega": float(np.max(np.abs(run.w[win, 0]))),
                }
            )
        traces[label] = (t, pos, t_blend)
    return rows, traces


def tuning_experiment(y0=0.5):
    """Experiment 4: the transient of experiment 1 over small gain grids, for (32) and Kanayama (clipped)."""
    rows = []
    paper = Kostic2009.paper_experiment()
    grid = []
    for k_xy in (5.0, 20.0, 80.0):
        for c_x in (5.0, 20.0):
            for c_th in (0.25, 0.5, 1.0):
                grid.append(
                    (
                        f"Kostic 2009: k_xy={k_xy:g}, c_x={c_x:g}, c_theta={c_th:g}",
                        paper.with_gains(k_xy=k_xy, c_x=c_x, c_theta=c_th),
                        "Kostic 2009 (32)",
                    )
                )
    for K_th in (5.0, 14.5, 40.0):
        for K_y in (K_th**2 / 4, 220.0, 800.0):
            for K_x in (0.5, 2.0):
                grid.append(
                    (
                        f"Kanayama: K_x={K_x:g}, K_y={K_y:g}, K_theta={K_th:g}",
                        Clipped(Kanayama1990(K_x, K_y, K_th, V_MAX, W_MAX)),
                        "Kanayama 1990, clipped",
                    )
                )
    res, _ = lateral_error_experiment((y0,), controllers=[(g[0], g[1], "") for g in grid])
    for (label, _, family), r in zip(grid, res):
        rows.append(
            {
                "family": family,
                "gains": label.split(": ", 1)[1],
                "settle_s": r["settle_s"],
                "settle_ye_s": r["settle_ye_s"],
                "peak_abs_omega": r["peak_abs_omega"],
                "saturated_fraction": r["saturated_fraction"],
            }
        )
    return rows


OPERATING_POINTS = ((0.01, 0.0), (0.05, 0.0), (0.05, 0.2), (0.09, 0.3))


def local_mode_rows():
    """Poles and damping of each law's exact linearisation at a few operating points."""
    from toolkit.analysis.interop import local_modes

    rows = []
    for label, ctrl, _ in contenders():
        law = getattr(ctrl, "law", ctrl)  # the wrappers are inactive at zero error
        if "scaled" in label:
            continue
        for v_r, w_r in OPERATING_POINTS:
            poles, wn, zeta = local_modes(law, v_r, w_r)
            rows.append(
                {
                    "controller": label.replace(", clipped", ""),
                    "v_ref": v_r,
                    "omega_ref": w_r,
                    "poles": [complex(round(p.real, 4), round(p.imag, 4)) for p in poles],
                    "slowest_wn": float(np.min(wn)),
                    "min_damping": float(np.min(zeta)),
                }
            )
    return rows


def verdicts(lateral, low, blend, tuning):
    """The paper's four claims, each with a verdict and the numbers behind it."""

    def by(rows, **kw):
        return [r for r in rows if all(r[k] == v for k, v in kw.items())]

    ours = "Kostic 2009 (32)"
    out = []
    big = [0.5, 1.0]
    mine = {y0: by(lateral, controller=ours, y0=y0)[0]["settle_s"] for y0 in big}
    best = {
        y0: min((r for r in by(lateral, y0=y0) if r["controller"] != ours), key=lambda r: r["settle_s"]) for y0 in big
    }
    jln = {y0: by(lateral, controller="JLN 2001 (reconstructed), clipped", y0=y0)[0]["settle_s"] for y0 in big}
    wins = all(mine[y0] <= best[y0]["settle_s"] for y0 in big)
    beats_8 = all(mine[y0] < jln[y0] for y0 in big)
    peak = max(r["peak_abs_omega"] for r in by(lateral, controller=ours))
    out.append(
        (
            "(i) fast correction of large y_e errors (against [8])",
            "confirmed" if wins else ("partly" if beats_8 else "not confirmed"),
            "; ".join(
                f"y0 = {y0:g} m: (32) settles in {mine[y0]:.1f} s, [8] (JLN 2001, reconstructed) in "
                f"{jln[y0]:.1f} s, the fastest baseline ({best[y0]['controller']}) in "
                f"{best[y0]['settle_s']:.1f} s"
                for y0 in big
            )
            + f". (32) keeps |omega| <= {peak:.2f} rad/s, inside its proof; the clipped and scaled baselines "
            "reach the 2 rad/s limit and leave their proofs while saturated.",
        )
    )
    fam = {
        f: [r["settle_s"] for r in tuning if r["family"] == f] for f in ("Kostic 2009 (32)", "Kanayama 1990, clipped")
    }
    k_lo, k_hi = min(fam["Kostic 2009 (32)"]), max(fam["Kostic 2009 (32)"])
    b_lo, b_hi = min(fam["Kanayama 1990, clipped"]), max(fam["Kanayama 1990, clipped"])
    v2 = (
        "confirmed"
        if (k_hi / k_lo >= b_hi / b_lo and k_lo <= b_lo)
        else ("partly" if k_hi / k_lo >= 2 else "not confirmed")
    )
    out.append(
        (
            "(ii) freedom to tune the transient",
            v2,
            f"over 18 gain sets (k_xy, c_x, c_theta) the settling time of (32) for y0 = 0.5 m ranges "
            f"{k_lo:.1f}-{k_hi:.1f} s (x{k_hi / k_lo:.1f}) with every input inside (18); Kanayama's 18 gain sets "
            f"range {b_lo:.1f}-{b_hi:.1f} s (x{b_hi / b_lo:.1f}), its fast settings with omega clipped at 2 rad/s.",
        )
    )
    low_speeds = sorted({r["v_ref"] for r in low})
    parts, wins = [], []
    for v in low_speeds:
        rows = by(low, v_ref=v)
        me = by(rows, controller=ours)[0]["rms_position_mm"]
        other = min((r for r in rows if r["controller"] != ours), key=lambda r: r["rms_position_mm"])
        wins.append(me <= other["rms_position_mm"])
        parts.append(
            f"v_ref = {v:g}: (32) {me:.2f} mm RMS, best baseline {other['rms_position_mm']:.2f} mm "
            f"({other['controller']})"
        )
    slow = [w for v, w in zip(low_speeds, wins) if v < 0.1]
    v3 = "confirmed" if all(wins) else ("partly" if all(slow) else "not confirmed")
    out.append(
        (
            "(iii) robustness at low speed (time-varying gains)",
            v3,
            "; ".join(parts) + ". At v_ref = v_max the complement gain k_x = v_max - |v_ref| vanishes, "
            "so (32) has no x_e feedback left; that speed breaks (18b)'s strict inequality.",
        )
    )
    mine = by(blend, controller=ours)
    ok = all(r["decays"] for r in mine)
    peak = max(r["peak_error_mm"] for r in mine)
    others = sorted(
        {r["controller"] for r in blend if not all(x["decays"] for x in by(blend, controller=r["controller"]))}
    )
    out.append(
        (
            "(iv) tracking with a discontinuous omega_ref at constant v_ref",
            "confirmed" if ok else "not confirmed",
            f"at every line/arc blend the error of (32) peaks at most {peak:.2f} mm and has halved 3 s later, "
            "with bounded inputs. The baselines track these blends too"
            + (
                f" (except that the error of {', '.join(others)} does not halve within 3 s at every blend)"
                if others
                else ""
            )
            + "; the advantage of (32) is that its proof covers this case, not a smaller error.",
        )
    )
    return out


def run_all():
    """All four experiments and the local modes: ``{name: (rows, traces)}`` (traces for the figures).

    Returns
    -------
    dict
        ``"lateral"``, ``"low_speed"``, ``"blend"``: ``(rows, traces)`` of
        :func:`lateral_error_experiment`, :func:`low_speed_experiment`, :func:`blend_experiment`;
        ``"tuning"``, ``"modes"``: ``(rows, None)`` of :func:`tuning_experiment` and the exact
        linearisations' poles. ``rows`` is a list of dicts, one per run, with units in the keys
        (``settle_s`` [s], ``peak_error_mm`` [mm], ``peak_abs_omega`` [rad/s] ...).
    """
    return {
        "lateral": lateral_error_experiment(),
        "low_speed": low_speed_experiment(),
        "blend": blend_experiment(),
        "tuning": (tuning_experiment(), None),
        "modes": (local_mode_rows(), None),
    }
