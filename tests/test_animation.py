"""The fleet animation: discs of diameter D where the robots are, collisions marked, penalised robots highlighted."""

import os

import numpy as np
import pytest
from matplotlib.patches import Circle

from toolkit.fleet import simulate
from toolkit.report.animation import fleet_animation
from toolkit.scenarios.schema import load_scenario


@pytest.fixture(scope="module")
def exp1():
    sc = load_scenario("paper-exp1")
    return sc, simulate(sc.setup(duration=30.0))


def test_discs_sit_on_the_robots_and_the_collision_is_marked(exp1):
    sc, res = exp1
    anim = fleet_animation(res, [r.path for r in sc.robots], sc.diameter, every=50)
    anim._init_draw()
    K = len(res.v)
    anim._func(K)
    ax = anim._fig.axes[0]
    discs = [p for p in ax.patches if isinstance(p, Circle) and p.radius == pytest.approx(sc.diameter / 2)]
    centres = sorted(tuple(np.round(d.center, 12)) for d in discs)
    assert centres == sorted(tuple(np.round(p, 12)) for p in zip(res.x[K], res.y[K]))
    (c,) = res.collisions
    marks = [ln for ln in ax.lines if ln.get_marker() == "x" and len(ln.get_xdata())]
    assert len(marks) == 1
    a, b = res.names.index("1"), res.names.index("2")
    kc = int(round(c.time / 0.04))
    assert marks[0].get_xdata()[0] == pytest.approx(0.5 * (res.x[kc, a] + res.x[kc, b]))
    anim._func(0)
    assert [ln for ln in ax.lines if ln.get_marker() == "x" and len(ln.get_xdata())] == marks  # set once, kept
    import matplotlib.pyplot as plt

    plt.close(anim._fig)


@pytest.mark.slow
def test_penalised_robots_get_a_halo_and_the_gif_is_written(tmp_path):
    from matplotlib.animation import PillowWriter
    from PIL import Image

    sc = load_scenario("paper-exp2")
    res = simulate(sc.setup(duration=32.0))
    held = np.flatnonzero(res.v_ref[:, 0] < res.v_des[:, 0] - 1e-9)
    assert held.size  # robot 1 yields to robot 2 at the crossing
    anim = fleet_animation(res, [r.path for r in sc.robots], sc.diameter, every=400)
    anim._func(int(held[0]))
    halos = [p for p in anim._fig.axes[0].patches if isinstance(p, Circle) and p.radius > sc.diameter / 2]
    assert [h.get_visible() for h in halos] == [
        bool(res.v_ref[held[0], r] < res.v_des[held[0], r] - 1e-9) for r in range(4)
    ]
    anim.save(tmp_path / "run.gif", writer=PillowWriter(fps=5))
    assert Image.open(tmp_path / "run.gif").n_frames == 1 + len(res.v) // 400 + (len(res.v) % 400 > 0)


def test_write_animation_writes_one_gif_frame_per_index_and_reports_each(exp1, tmp_path):
    from PIL import Image

    from toolkit.report.animation import frame_indices, write_animation

    sc, res = exp1
    calls = []
    n = write_animation(
        res, [r.path for r in sc.robots], sc.diameter, tmp_path / "a.gif", every=75, progress=calls.append
    )
    frames = frame_indices(res, 75)
    K = len(res.v)
    assert frames[0] == 0 and frames[-1] == K and len(frames) == 1 + K // 75 + (K % 75 > 0)
    assert n == len(frames) and calls == [1] * n
    im = Image.open(tmp_path / "a.gif")
    assert im.n_frames == n
    first = np.asarray(im.convert("RGB"))
    im.seek(n - 1)
    assert np.any(np.asarray(im.convert("RGB")) != first)  # the robots moved: the frames are not the background


def test_blitted_frame_is_the_full_redraw(exp1):
    """A blitted frame (background drawn once, moving artists on it) has the pixels of a full draw."""
    from toolkit.report.animation import _scene

    sc, res = exp1
    k = len(res.v) // 2
    fig, moving, draw = _scene(res, [r.path for r in sc.robots], sc.diameter, 8.0, "t")
    fig.canvas.draw()
    fig.set_layout_engine("none")
    bg = fig.canvas.copy_from_bbox(fig.bbox)
    draw(len(res.v))  # another frame first: the background must not keep it
    fig.canvas.restore_region(bg)
    for a in draw(k):
        fig.draw_artist(a)
    blitted = np.asarray(fig.canvas.buffer_rgba()).copy()
    for a in moving:
        a.set_animated(False)
    fig.canvas.draw()
    full = np.asarray(fig.canvas.buffer_rgba())
    assert np.mean(np.any(blitted != full, axis=-1)) < 1e-3  # antialiasing at a few edges at most
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_mp4_goes_to_ffmpeg_as_raw_frames(exp1, tmp_path, monkeypatch):
    """With an ``ffmpeg`` on the PATH (here a stand-in that stores its stdin), an .mp4 gets every frame."""
    from toolkit.report.animation import write_animation

    fake = tmp_path / "bin" / "ffmpeg"
    fake.parent.mkdir()
    fake.write_text('#!/bin/sh\nfor last; do :; done\ncat > "$last"\n')
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{fake.parent}:{os.environ['PATH']}")
    sc, res = exp1
    n = write_animation(res, [r.path for r in sc.robots], sc.diameter, tmp_path / "a.mp4", every=150, dpi=50)
    w, h = round(6.4 * 50), round(5.6 * 50)
    assert (tmp_path / "a.mp4").stat().st_size == n * w * h * 4
    monkeypatch.setenv("PATH", str(tmp_path / "nowhere"))
    with pytest.raises(ValueError, match="ffmpeg"):
        write_animation(res, [r.path for r in sc.robots], sc.diameter, tmp_path / "b.mp4", every=150)
    fake.write_text("#!/bin/sh\necho 'no encoder' >&2\nexit 3\n")  # an ffmpeg that fails says why
    monkeypatch.setenv("PATH", f"{fake.parent}:{os.environ['PATH']}")
    with pytest.raises(RuntimeError, match="ffmpeg failed .3.: no encoder"):
        write_animation(res, [r.path for r in sc.robots], sc.diameter, tmp_path / "c.mp4", every=150, dpi=50)
    with pytest.raises(ValueError, match=r"\.gif or an \.mp4"):
        write_animation(res, [r.path for r in sc.robots], sc.diameter, tmp_path / "b.avi", every=150)


def test_simulate_animate_writes_the_gif_and_logs_its_frames(tmp_path, capsys, monkeypatch):
    from PIL import Image

    from toolkit.cli import main

    gif = tmp_path / "run.gif"
    assert (
        main(["-v", "simulate", "paper-exp1", "-o", str(tmp_path / "o"), "--duration", "10", "--animate", str(gif)])
        == 0
    )
    n = 1 + round(10.0 / 0.4)  # FRAME_SECONDS of simulated time per frame, and t = 0
    assert Image.open(gif).n_frames == n
    err = capsys.readouterr().err
    assert f"cftc: animation ({n} frames): " in err
    assert main(["simulate", "paper-exp1", "-o", str(tmp_path / "p"), "--animate", str(tmp_path / "run.avi")]) == 2
    monkeypatch.setenv("PATH", str(tmp_path / "nowhere"))
    assert main(["simulate", "paper-exp1", "-o", str(tmp_path / "q"), "--animate", str(tmp_path / "run.mp4")]) == 2
    assert "ffmpeg" in capsys.readouterr().err
    assert not (tmp_path / "p").exists() and not (tmp_path / "q").exists()
