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
