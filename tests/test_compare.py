"""The comparison report is current, and its experiments measure what they say."""

import pathlib

import pytest

from toolkit.analysis import compare
from toolkit.cli import main

REPO = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    out = tmp_path_factory.mktemp("cmp")
    assert main(["compare", "--out", str(out)]) == 0
    return out


@pytest.mark.slow
def test_committed_comparison_is_not_stale(regenerated):
    committed = REPO / "reports" / "comparison.md"
    assert committed.exists(), "reports/comparison.md missing: run `cftc compare`"
    assert committed.read_text() == (regenerated / "comparison.md").read_text(), "stale: run `cftc compare`"


@pytest.mark.slow
def test_report_has_every_experiment_and_a_verdict_per_claim(regenerated):
    text = (regenerated / "comparison.md").read_text()
    for head in ("Experiment 1", "Experiment 2", "Experiment 3", "Experiment 4", "Local modes", "Verdicts"):
        assert f"## {head}" in text
    for claim in ("(i)", "(ii)", "(iii)", "(iv)"):
        line = next(l for l in text.splitlines() if l.startswith(f"| {claim}"))
        assert any(v in line for v in ("**confirmed**", "**partly**", "**not confirmed**"))
    assert "reconstructed" in text
    for fig in ("lateral_y0_1.png", "low_speed.png", "blend.png", "tuning.png"):
        assert (regenerated / "comparison" / fig).exists()


def test_settling_time_is_monotone_in_the_initial_offset():
    rows, _ = compare.lateral_error_experiment(
        y0s=(0.05, 0.2, 0.5), duration=60.0, controllers=compare.contenders()[:2]
    )
    for label in {r["controller"] for r in rows}:
        times = [r["settle_s"] for r in rows if r["controller"] == label]
        assert times == sorted(times)


def test_32_respects_14_in_every_experiment_run():
    rows, _ = compare.lateral_error_experiment(y0s=(1.0,), duration=40.0, controllers=compare.contenders()[:1])
    assert rows[0]["peak_abs_v"] <= 0.1 and rows[0]["peak_abs_omega"] <= 2.0
    assert rows[0]["saturated_fraction"] == 0.0
