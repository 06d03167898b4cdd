"""Figures of result objects. matplotlib is imported here only (and by the animation and the campaign figures,
:mod:`toolkit.report.campaign_figures`), and lazily.

Every function takes result objects and returns a ``matplotlib.figure.Figure``;
the CLI saves it. The Agg backend is used, so no display is needed.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "profile_figure",
    "distances_figure",
    "paths_figure",
    "linear_velocities_figure",
    "angular_velocities_figure",
    "comparison_lateral_figure",
    "comparison_low_speed_figure",
    "comparison_blend_figure",
    "comparison_tuning_figure",
    "coordination_figure",
    "segment_paths_figure",
    "omega_cases_figure",
    "falsification_figure",
]


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    plt.rcParams.update(
        {
            "figure.dpi": 110,
            "axes.grid": True,
            "grid.alpha": 0.3,
            "font.size": 9,
            "svg.hashsalt": "cftc",
            "path.simplify": False,
        }
    )
    return plt


_CAP_STYLE = {
    "v_max": ("v_max - m_x", "tab:red"),
    "omega_max": ("omega_max / |kappa|", "tab:orange"),
    "headroom_18c": ("(18c): (omega_max - m_theta) / (|kappa| + k_y)", "tab:purple"),
    "a_lat": ("sqrt(a_lat / |kappa|)", "tab:brown"),
    "wheel": ("v_wheel / (1 + W|kappa|/2)", "tab:gray"),
}


def profile_figure(profile, path, title: str = ""):
    """v_des(s) with every speed cap, and the turn-rate budget of (18c).

    Parameters
    ----------
    profile : Profile
    path : Path
        The path the profile is for (its curvature draws the caps).
    title : str
        Figure title.
    """
    from toolkit.paths.profiles.limits import CAP_NAMES

    plt = _plt()
    lim = profile.limits
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 6.0), sharex=True, constrained_layout=True)
    s_d, v_d, _ = profile.dense(8)
    eps = 1e-9 * max(path.length, 1.0)
    s_c = np.sort(np.concatenate([np.linspace(0, path.length, 2000), path.knots[1:-1] - eps, path.knots[1:-1] + eps]))
    caps = lim.speed_caps(path.curvature(s_c))
    for i, name in enumerate(CAP_NAMES):
        c = caps[i]
        if not np.any(np.isfinite(c)):
            continue
        label, color = _CAP_STYLE[name]
        cc = np.where(np.isfinite(c), c, np.nan)
        ax1.plot(s_c, cc, "--", color=color, lw=1.2, label=f"cap: {label}")
    ax1.plot(
        s_d, v_d, color="tab:blue", lw=2.0, label=f"v_des(s), {profile.solver}: T = {profile.traversal_time:.3f} s"
    )
    for k in path.knots[1:-1]:
        ax1.axvline(k, color="k", lw=0.6, alpha=0.4)
        ax2.axvline(k, color="k", lw=0.6, alpha=0.4)
    top = min(lim.v_max * 1.35, np.nanmax(np.where(np.isfinite(caps), caps, np.nan)) * 1.05)
    ax1.set_ylim(0, max(top, float(np.max(v_d)) * 1.1))
    ax1.set_ylabel("speed [m/s]")
    ax1.legend(loc="lower center", fontsize=7, ncol=2)
    ax1.set_title(title or "Velocity profile v_des(s) and its caps (knots: thin vertical lines)")

    kap = np.abs(path.curvature(s_d))
    omega = kap * v_d
    ax2.plot(s_d, omega, color="tab:green", lw=1.5, label="|omega_ref| = |kappa| v")
    if lim.k_y > 0:
        ax2.plot(s_d, omega + lim.k_y * v_d, color="tab:purple", lw=1.5, label="|omega_ref| + k_y v  (18c)")
    ax2.axhline(lim.omega_max, color="tab:red", ls="--", lw=1.2, label="omega_max")
    if lim.m_theta > 0:
        ax2.axhline(lim.omega_max - lim.m_theta, color="tab:purple", ls=":", lw=1.2, label="omega_max - m_theta")
    ax2.set_ylabel("turn rate [rad/s]")
    ax2.set_xlabel("arc length s [m]")
    ax2.set_ylim(0, lim.omega_max * 1.15)
    ax2.legend(loc="lower center", fontsize=7, ncol=2)
    return fig


_ROBOT_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:gray")


def distances_figure(result, title: str):
    """Distances to collision (29) of every pair over time (the paper's Figs. 2 and 4).

    The run's closest approach (:attr:`FleetResult.min_distance`, with its pair and time) is marked
    with a dot and labelled; collisions with a dotted vertical line each.
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.0, 4.2), constrained_layout=True)
    if result.pair_distance is None:
        raise ValueError("the result has no pair distances (record_pairs was off)")
    for k, (a, b) in enumerate(result.pairs):
        ax.plot(result.t, result.pair_distance[:, k], lw=1.3, label=f"Delta_{a},{b}")
    ax.axhline(0.0, color="k", lw=1.0)
    for c in result.collisions:
        ax.axvline(c.time, color="tab:red", ls=":", lw=1.0)
        ax.annotate(
            f"collision {c.robots[0]}-{c.robots[1]} at {c.time:.2f} s",
            (c.time, 0.0),
            xytext=(6, 12),
            textcoords="offset points",
            color="tab:red",
            fontsize=8,
        )
    lo = min(float(np.min(result.pair_distance)), float(result.min_distance)) if result.pair_distance.size else 0.0
    ax.set_ylim(min(-0.1, lo * 1.1), 1.0)
    if np.isfinite(result.min_distance):  # the closest approach of the run (FleetResult.min_distance, its pair, time)
        a, b = result.min_distance_pair
        ax.plot([result.min_distance_time], [result.min_distance], "o", color="k", ms=5, zorder=5)
        ax.annotate(
            f"closest approach {a}-{b}: {result.min_distance:.4f} m at {result.min_distance_time:.2f} s"
            + (" (discs overlap)" if result.min_distance < 0 else ""),
            (result.min_distance_time, result.min_distance),
            xytext=(40, 4) if result.collisions else (12, 14),
            va="center" if result.collisions else "baseline",
            textcoords="offset points",
            fontsize=8,
            arrowprops={"arrowstyle": "-", "color": "k", "lw": 0.6},
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "0.6", "alpha": 0.9},
        )
    ax.set_xlabel("time [s]")
    ax.set_ylabel("distance to collision [m]")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return fig


def paths_figure(result, paths, diameter: float, title: str):
    """Reference (solid) and actual (dotted) paths; initial reference/actual positions as
    diamonds/crosses and final actual positions as circles of the robot's diameter (Fig. 3)."""
    from matplotlib.patches import Circle

    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.6, 6.0), constrained_layout=True)
    for r, name in enumerate(result.names):
        col = _ROBOT_COLORS[r % len(_ROBOT_COLORS)]
        _, px, py, _ = paths[r].sample(400)
        ax.plot(px, py, "-", color=col, lw=1.4, label=f"robot {name}: reference")
        ax.plot(result.x[:, r], result.y[:, r], ":", color=col, lw=1.8, label=f"robot {name}: actual")
        ax.plot(px[0], py[0], "D", color=col, mfc="none", ms=7)
        ax.plot(result.x[0, r], result.y[0, r], "x", color=col, ms=8, mew=1.8)
        ax.add_patch(Circle((result.x[-1, r], result.y[-1, r]), diameter / 2, fill=False, color=col, lw=1.5))
    names = list(result.names)
    t = np.asarray(result.t)[: len(result.x)]
    for c in result.collisions:
        k = min(int(np.searchsorted(t, c.time)), len(t) - 1)
        i, j = names.index(c.robots[0]), names.index(c.robots[1])
        cx, cy = (result.x[k, i] + result.x[k, j]) / 2, (result.y[k, i] + result.y[k, j]) / 2
        ax.plot(cx, cy, "X", color="tab:red", ms=13, mec="k", mew=0.8, zorder=5)
        ax.annotate(
            f"collision {c.robots[0]}-{c.robots[1]}\nat {c.time:.2f} s",
            (cx, cy),
            xytext=(8, 8),
            textcoords="offset points",
            color="tab:red",
            fontsize=8,
        )
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    if result.collisions:
        ax.plot([], [], "X", color="tab:red", mec="k", mew=0.8, ms=9, ls="none", label="collision")
    ax.plot([], [], "kD", mfc="none", label="initial reference position")
    ax.plot([], [], "kx", mew=1.8, label="initial actual position")
    ax.plot([], [], "ko", mfc="none", ms=9, label="final actual position (diameter D)")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return fig


def _per_robot(result, title, ylabel):
    plt = _plt()
    n = result.n
    fig, axes = plt.subplots(n, 1, figsize=(8.0, 1.8 * n + 0.6), sharex=True, constrained_layout=True)
    axes = np.atleast_1d(axes)
    fig.suptitle(title)
    axes[-1].set_xlabel("time [s]")
    for ax in axes:
        ax.set_ylabel(ylabel)
    return fig, axes


def linear_velocities_figure(result, v_max: float, title: str):
    """Desired, reference and actual linear velocities per robot (Fig. 5)."""
    fig, axes = _per_robot(result, title, "v [m/s]")
    t = result.t[: len(result.v)]
    for r, ax in enumerate(axes):
        ax.plot(t, result.v_des[:, r], "--", color="tab:gray", lw=1.3, label="desired v_des(s)")
        ax.plot(t, result.v_ref[:, r], "-", color="tab:blue", lw=1.4, label="reference v_ref")
        ax.plot(t, result.v[:, r], ":", color="tab:red", lw=1.4, label="actual v (control)")
        ax.axhline(v_max, color="k", lw=0.8, ls="-.", label=f"v_max = {v_max:g} m/s")
        ax.set_title(f"robot {result.names[r]}", fontsize=8, loc="left")
        ax.set_ylim(-0.03, v_max * 1.12)
    axes[0].legend(fontsize=7, ncol=4, loc="lower right")
    return fig


def angular_velocities_figure(result, omega_max: float, title: str):
    """Reference and actual angular velocities per robot (Fig. 6)."""
    fig, axes = _per_robot(result, title, "omega [rad/s]")
    t = result.t[: len(result.omega)]
    for r, ax in enumerate(axes):
        ax.plot(t, result.omega_ref[:, r], "-", color="tab:blue", lw=1.4, label="reference omega_ref")
        ax.plot(t, result.omega[:, r], ":", color="tab:red", lw=1.4, label="actual omega (control)")
        lim = max(float(np.max(np.abs(result.omega[:, r]))), float(np.max(np.abs(result.omega_ref[:, r])))) * 1.2 + 0.05
        ax.set_ylim(-lim, lim)
        if lim > omega_max:  # the limits are inside the axis: draw them
            ax.axhline(omega_max, color="k", lw=0.8, ls="-.", label=f"+-omega_max = {omega_max:g} rad/s")
            ax.axhline(-omega_max, color="k", lw=0.8, ls="-.")
            ax.set_title(f"robot {result.names[r]}", fontsize=8, loc="left")
        else:
            ax.set_title(f"robot {result.names[r]}   (limits +-{omega_max:g} rad/s, off scale)", fontsize=8, loc="left")
    axes[0].legend(fontsize=7, ncol=3, loc="upper right")
    return fig


def comparison_lateral_figure(traces, y0_index: int, y0: float):
    """Experiment 1: position error |e_xy|(t) of every controller for one initial lateral offset."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.0, 4.2), constrained_layout=True)
    for k, (label, (t, pos)) in enumerate(traces.items()):
        ax.semilogy(t, np.maximum(pos[:, y0_index], 1e-5), lw=1.4, ls="-" if k % 2 == 0 else "--", label=label)
    ax.axhline(0.01, color="k", lw=0.8, ls=":")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position error |e_xy| [m]")
    ax.set_title(f"Experiment 1: straight reference at 0.05 m/s, start {y0:g} m to the side (dotted: 1 cm)")
    ax.set_ylim(1e-4, 2.0)
    ax.legend(fontsize=7)
    return fig


def comparison_low_speed_figure(rows):
    """Experiment 2: RMS position error over the last half, per controller and speed (bars)."""
    plt = _plt()
    speeds = sorted({r["v_ref"] for r in rows})
    labels = list(dict.fromkeys(r["controller"] for r in rows))
    fig, axes = plt.subplots(1, len(speeds), figsize=(10.0, 4.0), constrained_layout=True)
    for ax, v in zip(np.atleast_1d(axes), speeds):
        vals = [
            next(r["rms_position_mm"] for r in rows if r["controller"] == lab and r["v_ref"] == v) for lab in labels
        ]
        ax.bar(range(len(labels)), vals, color=_ROBOT_COLORS[: len(labels)])
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels(
            [lab.replace(" (reconstructed)", "*").replace(", ", "\n") for lab in labels],
            fontsize=6,
            rotation=60,
            ha="right",
        )
        ax.set_title(f"v_ref = {v:g} m/s", fontsize=9)
        ax.set_ylabel("RMS position error, last half [mm]")
    fig.suptitle("Experiment 2: circle of radius 0.5 m with camera noise, actuator lag and a wheel deadband")
    return fig


def comparison_blend_figure(traces):
    """Experiment 3: position error along a path whose omega_ref jumps at every blend."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.0, 4.0), constrained_layout=True)
    for k, (label, (t, pos, _tb)) in enumerate(traces.items()):
        if "scaled" in label:
            continue
        ax.plot(t, pos * 1e3, lw=1.3, ls="-" if k % 2 == 0 else "--", label=label)
    for x in next(iter(traces.values()))[2]:
        ax.axvline(x, color="k", lw=0.6, alpha=0.5)
    ax.set_xlabel("time [s]  (vertical lines: line/arc blends, where omega_ref jumps)")
    ax.set_ylabel("position error [mm]")
    ax.set_title("Experiment 3: constant v_ref = 0.05 m/s on line-arc-line-arc-line")
    ax.legend(fontsize=7)
    return fig


def comparison_tuning_figure(rows):
    """Experiment 4: settling time against peak |omega| over the gain grids."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.0, 4.5), constrained_layout=True)
    for fam, mk, col in (("Kostic 2009 (32)", "o", "tab:blue"), ("Kanayama 1990, clipped", "s", "tab:orange")):
        pts = [(r["peak_abs_omega"], r["settle_s"]) for r in rows if r["family"] == fam and np.isfinite(r["settle_s"])]
        if pts:
            a = np.array(pts)
            ax.scatter(a[:, 0], a[:, 1], marker=mk, color=col, label=f"{fam} ({len(pts)} gain sets)", alpha=0.8)
    ax.axvline(2.0, color="k", lw=0.8, ls=":")
    ax.set_xlabel("peak |omega| [rad/s]  (dotted: omega_max)")
    ax.set_ylabel("settling time of |e_xy| < 1 cm [s]")
    ax.set_title("Experiment 4: tuning freedom, y0 = 0.5 m")
    ax.legend(fontsize=8)
    return fig


def coordination_figure(panels, diameter: float, title: str):
    """One crossroad in several coordination modes: lanes, tracking tubes, conflict zones, closest approach.

    Parameters
    ----------
    panels : sequence of dict
        Each with ``title``, ``result`` (FleetResult), ``paths`` (one Path per robot), ``rho`` (tube
        radii, shape (n,)) and ``zones`` (``(robot, a, b)`` arc-length intervals to mark, may be empty).
    diameter : float
        D [m].
    title : str

    Notes
    -----
    The shaded band around each lane is the region the robot's disc can sweep while it stays in
    its tube (half-width ``D/2 + rho``); at the run's closest approach the robots are drawn as
    discs of diameter D at their actual positions and as dashed circles of radius ``D/2 + rho``
    around their reference positions.
    """
    from matplotlib.patches import Circle, Polygon

    plt = _plt()
    fig, axes = plt.subplots(1, len(panels), figsize=(6.2 * len(panels), 6.4), constrained_layout=True, squeeze=False)
    for ax, pan in zip(axes[0], panels):
        res, rho = pan["result"], np.asarray(pan["rho"])
        for r, name in enumerate(res.names):
            col = _ROBOT_COLORS[r % len(_ROBOT_COLORS)]
            s, px, py, th = pan["paths"][r].sample(300)
            w = diameter / 2 + rho[r]
            nx, ny = -np.sin(th), np.cos(th)
            band = np.concatenate(
                [np.column_stack([px + w * nx, py + w * ny]), np.column_stack([px - w * nx, py - w * ny])[::-1]]
            )
            ax.add_patch(Polygon(band, closed=True, color=col, alpha=0.12, lw=0))
            ax.plot(px, py, "-", color=col, lw=1.0, label=f"{name}")
            ax.plot(res.x[:, r], res.y[:, r], ":", color=col, lw=1.4)
            ax.annotate(
                "", xy=(px[12], py[12]), xytext=(px[0], py[0]), arrowprops={"arrowstyle": "->", "color": col, "lw": 1.2}
            )
        for r, a, b in pan["zones"]:
            s = np.linspace(max(a, 0.0), b, 40)
            x, y, _ = pan["paths"][r].pose(s)
            ax.plot(x, y, "-", color="k", lw=3.2, alpha=0.45, solid_capstyle="butt")
        k = int(np.argmin(np.abs(res.t - res.min_distance_time)))
        k = min(k, len(res.v) - 1)
        for r in range(res.n):
            col = _ROBOT_COLORS[r % len(_ROBOT_COLORS)]
            ax.add_patch(Circle((res.x[k, r], res.y[k, r]), diameter / 2, color=col, alpha=0.8))
            ax.add_patch(
                Circle(
                    (res.x_ref[k, r], res.y_ref[k, r]), diameter / 2 + rho[r], fill=False, color=col, ls="--", lw=1.0
                )
            )
        ax.set_aspect("equal")
        ax.set_xlim(-1.05, 1.05)
        ax.set_ylim(-1.05, 1.05)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(
            f"{pan['title']}\nsnapshot at t = {res.t[k]:.2f} s (closest approach, gap {res.min_distance:.4f} m)",
            fontsize=9,
        )
        ax.plot([], [], "-", color="k", lw=3.2, alpha=0.45, label="conflict zone")
        ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(title)
    return fig


# ---------------------------------------------------------------- turns on the spot, clothoids, Theorem 1's cases
_CASE_STYLE = {
    1: ("case 1: v_ref != 0", "tab:green", 0.10),
    2: ("case 2: v_ref -> 0, omega_ref != 0", "tab:orange", 0.28),
    None: ("neither: v_ref ~ 0, omega_ref ~ 0", "tab:gray", 0.12),
}


def segment_paths_figure(paths, diameter: float, title: str, names=None):
    """Reference paths drawn by segment kind: lines and arcs solid, clothoids thick, turns on the spot as rings.

    Parameters
    ----------
    paths : sequence of Path
    diameter : float
        Robot diameter [m]: a turn's station is drawn as the disc the robot occupies.
    title : str
    names : sequence of str, optional
    """
    from matplotlib.patches import Circle

    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.6, 6.0), constrained_layout=True)
    for r, path in enumerate(paths):
        col = _ROBOT_COLORS[r % len(_ROBOT_COLORS)]
        tb = path.table
        ends = np.append(tb.s0[1:], path.length)
        for i in range(len(tb.s0)):
            if ends[i] > tb.s0[i]:
                s = np.linspace(tb.s0[i], ends[i], 60)
                x, y, _ = path.pose(np.clip(s, tb.s0[i], ends[i] - 1e-12 * max(1.0, ends[i])))
                clothoid = tb.kappa1[i] != 0
                ax.plot(x, y, "-", color=col, lw=3.2 if clothoid else 1.3, alpha=0.55 if clothoid else 1.0)
            if tb.spin[i] != 0:
                x, y, th = path.pose(tb.s0[i])
                ax.add_patch(Circle((float(x), float(y)), diameter / 2, fill=False, color=col, lw=1.2, ls="--"))
                ax.annotate(
                    f"turn {np.degrees(tb.spin[i]):+.0f} deg",
                    (float(x), float(y)),
                    fontsize=7,
                    color=col,
                    xytext=(6, -12),
                    textcoords="offset points",
                )
        x0, y0, _ = path.pose(0.0)
        label = f"robot {names[r]}" if names is not None else f"path {r}"
        ax.plot(float(x0), float(y0), "D", color=col, mfc="none", ms=7, label=label)
    ax.plot([], [], "k-", lw=1.3, label="line / arc")
    ax.plot([], [], "k-", lw=3.2, alpha=0.55, label="clothoid")
    ax.plot([], [], "ko", mfc="none", ls="none", ms=9, label="turn on the spot (robot disc)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return fig


def omega_cases_figure(result, report, title: str):
    """``omega_ref(t)`` and ``v_ref(t)`` per robot with Theorem 1's case intervals shaded on the time axis.

    Parameters
    ----------
    result : FleetRun
        A run recorded in full (``t``, ``v_ref``, ``omega_ref``).
    report : AssumptionReport
        Its robots' ``intervals`` (case 1, case 2, neither) are shaded.
    title : str
    """
    fig, axes = _per_robot(result, title, "omega_ref [rad/s]")
    t = result.t[: len(result.omega_ref)]
    for r, ax in enumerate(axes):
        for c in report.robots[r].intervals:
            _, col, alpha = _CASE_STYLE[c.case]
            ax.axvspan(c.start, max(c.end, c.start + float(t[1] - t[0])), color=col, alpha=alpha, lw=0)
        ax.plot(t, result.omega_ref[:, r], "-", color="tab:blue", lw=1.4, label="omega_ref")
        tw = ax.twinx()
        tw.plot(t, result.v_ref[:, r], "--", color="tab:red", lw=1.1, label="v_ref")
        tw.set_ylabel("v_ref [m/s]", color="tab:red", fontsize=8)
        tw.grid(False)
        ax.set_title(f"robot {result.names[r]}", fontsize=8, loc="left")
    for label, col, alpha in _CASE_STYLE.values():
        axes[0].fill_between([], [], color=col, alpha=max(alpha, 0.25), label=label)
    axes[0].plot([], [], "--", color="tab:red", label="v_ref (right axis)")
    axes[0].legend(fontsize=7, ncol=3, loc="lower left", bbox_to_anchor=(0.0, 1.12), borderaxespad=0.0)
    return fig


def falsification_figure(result, title: str = ""):
    """Best robustness so far against the number of simulations (:class:`~toolkit.falsification.FalsifyResult`)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 3.2))
    h = np.array(result.history, dtype=float).reshape(-1, 2)
    y = np.where(np.isfinite(h[:, 1]), h[:, 1], np.nan)
    ax.step(h[:, 0], y, where="post", color="tab:blue", label="best robustness so far")
    ax.axhline(0.0, color="tab:red", lw=0.8, label="violation below 0")
    ax.set_xlabel("simulations")
    ax.set_ylabel(f"robustness of '{result.property}'")
    ax.set_title(title or f"{result.method}: {result.status.value}")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig
