"""Figures draw the result objects' own data."""

import numpy as np
import pytest

from toolkit.fleet import simulate
from toolkit.report import plotting
from toolkit.scenarios.schema import load_scenario


@pytest.fixture(scope="module")
def exp():
    sc = load_scenario("paper-exp1")
    return sc, simulate(sc.setup(duration=30.0))


def test_distances_figure_has_one_line_per_pair_with_the_data(exp):
    sc, res = exp
    fig = plotting.distances_figure(res, "t")
    lines = [l for l in fig.axes[0].get_lines() if l.get_label().startswith("Delta_")]
    assert len(lines) == 6
    assert np.array_equal(lines[0].get_ydata(), res.pair_distance[:, 0])
    assert any("collision 1-2" in t.get_text() for t in fig.axes[0].texts)


def test_paths_figure_marks_initial_and_final_positions(exp):
    sc, res = exp
    fig = plotting.paths_figure(res, [r.path for r in sc.robots], sc.diameter, "t")
    ax = fig.axes[0]
    assert len(ax.patches) == 4  # a circle of diameter D per robot at its final position
    assert all(abs(p.get_radius() - sc.diameter / 2) < 1e-15 for p in ax.patches)


def test_velocity_figures_have_a_panel_per_robot(exp):
    sc, res = exp
    assert len(plotting.linear_velocities_figure(res, 0.1, "t").axes) == 4
    assert len(plotting.angular_velocities_figure(res, 2.0, "t").axes) == 4


def test_profile_figure_draws_the_caps(line_arc_line_path, paper_limits):
    from toolkit import plan_profile

    prof = plan_profile(line_arc_line_path, paper_limits)
    fig = plotting.profile_figure(prof, line_arc_line_path)
    labels = [l.get_label() for l in fig.axes[0].get_lines()]
    assert any(lab.startswith("cap: (18c)") for lab in labels) and any(lab.startswith("v_des") for lab in labels)


def test_distances_figure_marks_the_closest_approach_of_the_result(exp):
    sc, res = exp
    ax = plotting.distances_figure(res, "t").axes[0]
    (dot,) = [ln for ln in ax.get_lines() if ln.get_marker() == "o"]
    assert dot.get_xdata()[0] == res.min_distance_time and dot.get_ydata()[0] == res.min_distance
    assert res.min_distance < 0 and res.min_distance <= np.min(res.pair_distance) + 1e-12  # exp1's 1-2 overlap
    (note,) = [t for t in ax.texts if t.get_text().startswith("closest approach")]
    a, b = res.min_distance_pair
    assert note.get_text() == (
        f"closest approach {a}-{b}: {res.min_distance:.4f} m at {res.min_distance_time:.2f} s (discs overlap)"
    )
    assert note.xy == (res.min_distance_time, res.min_distance)
    assert ax.get_ylim()[0] < res.min_distance  # the point is inside the axes


def _campaign(vary, seeds=2):
    import toolkit.campaign as C

    d = {
        "name": "c",
        "scenario": "paper-exp2",
        "vary": {**vary, "duration": [32]},
        "seeds": seeds,
        "seed": 1,
        "metrics": ["collisions", "completed"],
    }
    return C.run(C.campaign_from_dict(d))


def test_a_categorical_rate_is_bars_with_wilson_error_bars_and_a_numeric_one_a_line():
    from matplotlib.patches import Rectangle

    from toolkit.campaign.summary import aggregate
    from toolkit.report.campaign_figures import campaign_rate_figure

    res = _campaign({"coordination.enabled": [False, True], "coordination.gamma": [0.1]})
    ax = campaign_rate_figure(res, "collisions").axes[0]
    bars = [p for p in ax.patches if isinstance(p, Rectangle)]
    agg = aggregate(res.spec, res.rows)
    rates = [agg[c]["rates"]["collisions"] for c in range(2)]  # (_, k, n, lo, hi) per combination
    assert [b.get_height() for b in bars] == [k / n for _, k, n, _, _ in rates] == [1.0, 0.0]  # exp1 collides
    assert [t.get_text() for t in ax.get_xticklabels()] == ["False", "True"]  # the key with 2 values, not duration
    joined = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 1 and ln.get_linestyle() != "None"]
    assert not joined  # no line joins the categories (the error bars' caps are markers only)
    (caps,) = [c for c in ax.collections if len(c.get_segments()) == 2]  # the Wilson intervals as error bars
    assert [tuple(s[:, 1]) for s in caps.get_segments()] == [pytest.approx((lo, hi)) for _, _, _, lo, hi in rates]
    assert [t.get_text() for t in ax.texts] == ["2/2", "0/2"]

    num = campaign_rate_figure(_campaign({"coordination.gamma": [0.05, 0.2]}, seeds=1), "collisions").axes[0]
    assert not [p for p in num.patches if isinstance(p, Rectangle) and p.get_height() > 0]
    joined = [
        list(ln.get_xdata()) for ln in num.get_lines() if len(ln.get_xdata()) > 1 and ln.get_linestyle() != "None"
    ]
    assert joined == [[0.05, 0.2]]
