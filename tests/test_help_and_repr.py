"""Help that teaches (defaults, units, an example, where formats are documented) and short reprs."""

import math

import pytest

from toolkit.cli import build_parser


def _subparsers():
    p = build_parser()
    sub = next(a for a in p._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices


@pytest.mark.parametrize(
    "name", ["derive", "report", "profile", "check", "simulate", "reproduce", "compare", "bench", "scenarios", "schema"]
)
def test_every_command_help_has_an_example(name):
    text = _subparsers()[name].format_help()
    assert "Example: cftc " in text


def test_profile_help_states_units_defaults_and_formats():
    text = " ".join(_subparsers()["profile"].format_help().split())
    for needle in (
        "[m/s]",
        "[rad/s]",
        "[m/s^2]",
        "(default: 500)",
        "unlimited acceleration",
        "cftc schema path",
        "--k-y 0 opts out",
        "default: paper-32",
    ):
        assert needle in text, needle


def test_reprs_are_short_and_markdown_views_exist():
    from toolkit import Arc, Line, Path, ProfileLimits, plan_profile
    from toolkit.cli.scenario import _check
    from toolkit.fleet.harness import simulate
    from toolkit.scenarios.schema import load_scenario

    prof = plan_profile(
        Path((0, 0, 0), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.5)]),
        ProfileLimits(v_max=0.1, omega_max=2, k_y=11, a_max=0.5),
    )
    sc = load_scenario("paper-exp2")
    rep = _check(sc)
    res = simulate(sc.setup(duration=1.0))
    for obj, needle in ((prof, "traversal_time=14.06"), (rep, "hold, 4 robots"), (res, "4 robots, 26 samples")):
        text = repr(obj)
        assert len(text) < 300 and text.count("\n") == 0 and needle in text, text
        md = obj._repr_markdown_()
        assert md.startswith("**") and len(md) < 5000
