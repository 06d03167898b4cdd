"""The fleet animation: discs of diameter D where the robots are, collisions marked, penalised robots highlighted."""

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
