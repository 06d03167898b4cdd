"""An animation of a fleet run: one scene of matplotlib artists, drawn frame by frame (matplotlib imported lazily).

:func:`write_animation` is the fast writer the CLI uses: the static part of the figure (axes, ticks, paths)
is drawn once and every frame only redraws the moving artists on a copy of it (blitting), then goes to
Pillow (GIF) or to an ``ffmpeg`` process (MP4). :func:`fleet_animation` gives the same scene as a
``matplotlib.animation.FuncAnimation`` for interactive use.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np

from toolkit.report.plotting import _ROBOT_COLORS, _plt

__all__ = ["fleet_animation", "frame_indices", "write_animation", "FRAME_SECONDS", "ANIMATION_FORMATS"]

FRAME_SECONDS = 0.4  # simulated time per frame by default [s]
ANIMATION_FORMATS = (".gif", ".mp4")  # .mp4 needs ffmpeg on the PATH


def frame_indices(res, every=None) -> list[int]:
    """The sample indices shown, one per frame: every ``every``-th sample and the last one.

    Parameters
    ----------
    res : FleetResult
        With full recording.
    every : int, optional
        Samples per frame (default: :data:`FRAME_SECONDS` of simulated time per frame).

    Returns
    -------
    list of int
        Indices into ``res.t`` (0 to K, K the number of samples).
    """
    K = len(res.v)
    T = float(res.t[1] - res.t[0])
    every = max(1, int(round(FRAME_SECONDS / T))) if every is None else int(every)
    return list(range(0, K + 1, every)) + ([K] if K % every else [])


def _scene(res, paths, diameter, trail_s, title, dpi=90):
    """The figure, its moving artists (``animated``: left out of the static background) and ``draw(k)``."""
    plt = _plt()
    from matplotlib.patches import Circle

    K = len(res.v)
    T = float(res.t[1] - res.t[0])
    trail = max(1, int(round(trail_s / T)))
    fig, ax = plt.subplots(figsize=(6.4, 5.6), dpi=dpi, constrained_layout=True)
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
    x0, y0 = res.x[0], res.y[0]
    for r in range(res.n):
        h = Circle((x0[r], y0[r]), 0.85 * diameter, facecolor="gold", alpha=0.7, edgecolor="none", zorder=2.5)
        h.set_visible(False)
        halos.append(ax.add_patch(h))
        d = Circle((x0[r], y0[r]), diameter / 2, facecolor=colors[r], alpha=0.55, edgecolor="k", lw=0.8, zorder=3)
        discs.append(ax.add_patch(d))
        heads.append(ax.plot([], [], color="k", lw=1.2, zorder=4)[0])
        trails.append(ax.plot([], [], color=colors[r], lw=1.0, alpha=0.8, zorder=2)[0])
        refs.append(ax.plot([], [], marker="+", color=colors[r], ms=8, mew=1.5, ls="none", zorder=5)[0])
        labels.append(
            ax.text(x0[r], y0[r] + 0.9 * diameter, res.names[r], fontsize=8, ha="center", va="bottom", zorder=6)
        )
    hits = [ax.plot([], [], marker="x", color="red", ms=12, mew=2.5, ls="none", zorder=7)[0] for _ in res.collisions]
    # the title's two lines are set now so that the layout leaves room for them; draw(k) only changes the clock
    clock = ax.set_title(f"{title}: t = {0.0:5.1f} s, 0 penalised\n+ reference, gold halo: penalised, x: collision")
    moving = trails + halos + discs + heads + refs + labels + hits + [clock]
    for a in moving:
        a.set_animated(True)
    penalised = res.v_ref < res.v_des - 1e-9 if K else np.zeros((0, res.n), dtype=bool)
    legend = "+ reference, gold halo: penalised (v_ref < v_des), x: collision"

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
        clock.set_text(f"{title}: t = {t:5.1f} s, {n_held} penalised\n{legend}")
        return moving

    return fig, moving, draw


def fleet_animation(res, paths, diameter, every=None, fps=10, trail_s=8.0, title="fleet"):
    """An animation of a fleet run: discs of diameter D with headings, reference markers, trails.

    Robots held by the penalty (v_ref below v_des) get a gold halo; a collision is marked with a
    red cross where it happened, from its time on. To write a file, :func:`write_animation` is
    much faster (it redraws only what moves).

    Parameters
    ----------
    res : FleetResult
        With full recording.
    paths : sequence of Path
        The robots' paths (drawn thin).
    diameter : float
        D [m].
    every : int, optional
        Samples per frame (default: :data:`FRAME_SECONDS` of simulated time per frame).
    fps : int
        Frames per second of the animation.
    trail_s : float
        Length of the trails [s].
    title : str
        Name shown before the clock.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Save it with ``anim.save(file, writer=matplotlib.animation.PillowWriter(fps=fps))``.
    """
    from matplotlib.animation import FuncAnimation

    fig, moving, draw = _scene(res, paths, diameter, trail_s, title)
    for a in moving:
        a.set_animated(False)  # FuncAnimation without blit draws the whole figure each frame
    return FuncAnimation(fig, draw, frames=frame_indices(res, every), interval=1000 / fps, blit=False)


def write_animation(
    res, paths, diameter, file, every=None, fps=10, trail_s=8.0, title="fleet", dpi=90, progress=None
) -> int:
    """Write the animation of :func:`fleet_animation` to a GIF (Pillow) or an MP4 (``ffmpeg``) file.

    The axes, ticks and paths are drawn once; each frame restores that background and draws the
    moving artists on it (blitting), so a frame costs a few milliseconds instead of a full redraw
    with layout.

    Parameters
    ----------
    res : FleetResult
        With full recording.
    paths : sequence of Path
        The robots' paths.
    diameter : float
        D [m].
    file : str or pathlib.Path
        ``.gif`` or ``.mp4`` (the latter needs ``ffmpeg`` on the PATH).
    every : int, optional
        Samples per frame (default: :data:`FRAME_SECONDS` of simulated time per frame).
    fps : int
        Frames per second of the file.
    trail_s : float
        Length of the trails [s].
    title : str
        Name shown before the clock.
    dpi : int
        Resolution [dots per inch] of the 6.4 x 5.6 inch figure.
    progress : callable, optional
        Called as ``progress(1)`` after each frame (e.g. a progress bar's ``update``).

    Returns
    -------
    int
        The number of frames written.
    """
    file = Path(file)
    suffix = file.suffix.lower()
    if suffix not in ANIMATION_FORMATS:
        raise ValueError(f"an animation is a .gif or an .mp4 file, got {file.name!r}")
    ffmpeg = shutil.which("ffmpeg") if suffix == ".mp4" else None
    if suffix == ".mp4" and ffmpeg is None:
        raise ValueError("an .mp4 animation needs ffmpeg on the PATH (a .gif needs only Pillow)")
    fig, moving, draw = _scene(res, paths, diameter, trail_s, title, dpi=dpi)
    canvas = fig.canvas
    canvas.draw()  # the static part, laid out once
    fig.set_layout_engine("none")
    background = canvas.copy_from_bbox(fig.bbox)
    width, height = canvas.get_width_height()
    frames = frame_indices(res, every)

    def render(k):
        canvas.restore_region(background)
        for a in draw(k):
            fig.draw_artist(a)
        return np.asarray(canvas.buffer_rgba())

    try:
        if suffix == ".gif":
            # one palette for every frame (so that Pillow stores only what changed), from a strip of
            # frames spread over the run: the halos and crosses of the middle and the end are in it
            strip = np.concatenate(
                [render(frames[i])[..., :3].copy() for i in np.linspace(0, len(frames) - 1, 6, dtype=int)]
            )
            _write_gif(file, (render(k) for k in frames), fps, progress, strip)
        else:
            _write_mp4(ffmpeg, file, (render(k) for k in frames), fps, (width, height), progress)
    finally:
        _plt().close(fig)
    return len(frames)


def _write_gif(file, images, fps, progress, strip):
    """Frames (RGBA arrays) to a looping GIF with the palette of ``strip`` (RGB rows of sample frames)."""
    from PIL import Image

    palette = Image.fromarray(strip).quantize(colors=256, method=Image.Quantize.MEDIANCUT)
    out = []
    for rgba in images:
        im = Image.fromarray(np.ascontiguousarray(rgba[..., :3]))
        out.append(im.quantize(palette=palette, dither=Image.Dither.NONE))
        if progress is not None:
            progress(1)
    out[0].save(file, save_all=True, append_images=out[1:], duration=round(1000 / fps), loop=0, optimize=False)


def _write_mp4(ffmpeg, file, images, fps, size, progress):
    """Frames (RGBA arrays) piped to ``ffmpeg`` (H.264, yuv420p: plays in browsers)."""
    w, h = size
    cmd = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{w}x{h}"]
    cmd += ["-r", str(fps), "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", str(file)]
    with subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE) as proc:
        try:
            for rgba in images:
                proc.stdin.write(np.ascontiguousarray(rgba).tobytes())
                if progress is not None:
                    progress(1)
        except BrokenPipeError:
            pass  # ffmpeg stopped: its exit code and message tell why
        finally:
            try:
                proc.stdin.close()
            except BrokenPipeError:
                pass
        err = proc.stderr.read().decode(errors="replace")
    if proc.returncode:
        raise RuntimeError(f"ffmpeg failed ({proc.returncode}): {err.strip()}")
