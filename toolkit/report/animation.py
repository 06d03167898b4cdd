"""An animation of a fleet run (matplotlib's FuncAnimation, imported lazily); the CLI writes the GIF."""

from __future__ import annotations

import numpy as np

from toolkit.report.plotting import _ROBOT_COLORS, _plt

__all__ = ["fleet_animation"]


def fleet_animation(res, paths, diameter, every=None, fps=10, trail_s=8.0, title="fleet"):
    """An animation of a fleet run: discs of diameter D with headings, reference markers, trails.

    Robots held by the penalty (v_ref below v_des) get a gold halo; a collision is marked with a
    red cross where it happened, from its time on.

    Parameters
    ----------
    res : FleetResult
        With full recording.
    paths : sequence of Path
        The robots' paths (drawn thin).
    diameter : float
        D [m].
    every : int, optional
        Samples per frame (default: 0.4 s of simulated time per frame).
    fps : int
        Frames per second of the animation.
    trail_s : float
        Length of the trails [s].

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Save it with ``anim.save(file, writer=matplotlib.animation.PillowWriter(fps=fps))``.
    """
    plt = _plt()
    from matplotlib.animation import FuncAnimation
    from matplotlib.patches import Circle

    K = len(res.v)
    T = float(res.t[1] - res.t[0])
    every = max(1, int(round(0.4 / T))) if every is None else int(every)
    frames = list(range(0, K + 1, every)) + ([K] if K % every else [])
    trail = max(1, int(round(trail_s / T)))
    fig, ax = plt.subplots(figsize=(6.4, 5.6), dpi=90, constrained_layout=True)
    xs, ys = [res.x], [res.y]
    for p in paths:
        s = np.linspace(0.0, p.length, 200)
        px, py, _ = p.pose(s)
        ax.plot(px, py, color="0.75", lw=0.8, zorder=1)
        xs.append(px[:, None])
        ys.append(py[:, None])
    pad = diameter
    ax.set_xlim(min(float(np.min(a)) for a in xs) - pad, max(float(np.max(a)) for a in xs) + pad)
    ax.set_ylim(min(float(np.min(a)) for a in ys) - pad, max(float(np.max(a)) for a in ys) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    colors = [_ROBOT_COLORS[r % len(_ROBOT_COLORS)] for r in range(res.n)]
    discs, heads, trails, refs, labels, halos = [], [], [], [], [], []
    for r in range(res.n):
        h = Circle(
            (res.x[0, r], res.y[0, r]),
            0.85 * diameter,
            facecolor="gold",
            alpha=0.7,
            edgecolor="none",
            zorder=2.5,
            visible=False,
        )
        ax.add_patch(h)
        halos.append(h)
        d = Circle(
            (res.x[0, r], res.y[0, r]), diameter / 2, facecolor=colors[r], alpha=0.55, edgecolor="k", lw=0.8, zorder=3
        )
        ax.add_patch(d)
        discs.append(d)
        heads.append(ax.plot([], [], color="k", lw=1.2, zorder=4)[0])
        trails.append(ax.plot([], [], color=colors[r], lw=1.0, alpha=0.8, zorder=2)[0])
        refs.append(ax.plot([], [], marker="+", color=colors[r], ms=8, mew=1.5, ls="none", zorder=5)[0])
        labels.append(
            ax.text(
                res.x[0, r], res.y[0, r] + 0.9 * diameter, res.names[r], fontsize=8, ha="center", va="bottom", zorder=6
            )
        )
    hits = [ax.plot([], [], marker="x", color="red", ms=12, mew=2.5, ls="none", zorder=7)[0] for _ in res.collisions]
    clock = ax.set_title("")
    penalised = res.v_ref < res.v_des - 1e-9 if K else np.zeros((0, res.n), dtype=bool)

    def draw(k):
        kk = min(k, K - 1)
        for r in range(res.n):
            x, y, th = res.x[k, r], res.y[k, r], res.theta[k, r]
            discs[r].center = (x, y)
            halos[r].center = (x, y)
            halos[r].set_visible(K > 0 and bool(penalised[kk, r]))
            heads[r].set_data([x, x + 0.5 * diameter * np.cos(th)], [y, y + 0.5 * diameter * np.sin(th)])
            lo = max(0, k - trail)
            trails[r].set_data(res.x[lo : k + 1, r], res.y[lo : k + 1, r])
            if K:
                refs[r].set_data([res.x_ref[kk, r]], [res.y_ref[kk, r]])
            labels[r].set_position((x, y + 0.9 * diameter))
        t = float(res.t[k])
        for c, h in zip(res.collisions, hits):
            if c.time <= t:
                a, b = res.names.index(c.robots[0]), res.names.index(c.robots[1])
                kc = min(int(round(c.time / T)), K)
                h.set_data([0.5 * (res.x[kc, a] + res.x[kc, b])], [0.5 * (res.y[kc, a] + res.y[kc, b])])
        n_held = int(penalised[kk].sum()) if K else 0
        clock.set_text(
            f"{title}: t = {t:5.1f} s, {n_held} penalised\n"
            "+ reference, gold halo: penalised (v_ref < v_des), x: collision"
        )
        return discs + heads + trails + refs + hits + labels + halos

    return FuncAnimation(fig, draw, frames=frames, interval=1000 / fps, blit=False)
