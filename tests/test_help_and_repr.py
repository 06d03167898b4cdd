"""Help that teaches (defaults, units, an example, where formats are documented) and short reprs."""

import math

import pytest

from toolkit.cli import build_parser


def _subparsers():
    p = build_parser()
    sub = next(a for a in p._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices


@pytest.mark.parametrize(
    "name",
    [
        "derive",
        "report",
        "profile",
        "check",
        "simulate",
        "reproduce",
        "compare",
        "bench",
        "scenarios",
        "schema",
        "falsify",
        "risk",
    ],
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
    from toolkit.fleet import simulate
    from toolkit.scenarios.schema import load_scenario
    from toolkit.verify.check import desired_check as _check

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


def _help(name):
    return " ".join(_subparsers()[name].format_help().split())


def test_check_help_says_a_fails_verdict_exits_1():
    text = _help("check")
    assert "1 when a hypothesis breaks, when the safety verdict is 'fails'" in text


def test_bench_help_describes_every_subcommand():
    sub = _subparsers()["bench"]
    which = next(a for a in sub._actions if a.dest == "which")
    text = _help("bench")
    for name in which.choices:
        assert f"{name}:" in text or f"{name} (default):" in text, name
    assert "pip install cftc[test]" in text  # where toppra comes from


def test_profile_help_names_every_segment_kind():
    from toolkit.paths.segments import KINDS

    text = _help("profile")
    for kind in (*KINDS, "smooth"):
        assert f"{kind}:" in text, kind
    assert "--m-theta" in text.split("optional")[0] or "turn on the spot needs --m-theta" in text


def test_version(capsys):
    from toolkit import __version__
    from toolkit.cli import main

    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == f"cftc {__version__}"


def test_arc_says_its_unit_and_refuses_degrees_given_as_radians():
    from toolkit import Arc, Turn
    from toolkit.errors import PathError

    assert repr(Arc(0.2, math.pi / 2)) == "Arc(radius=0.2 m, angle=1.5708 rad = 90 deg)"
    assert "rad" in repr(Turn(1.0)) and "deg" in repr(Turn(1.0))
    for bad in (90, -180.0, 2 * math.pi + 1e-6):
        with pytest.raises(PathError, match=r"radians.*math\.radians"):
            Arc(0.2, bad)
    assert Arc(0.2, 2 * math.pi).length == pytest.approx(0.4 * math.pi)  # one lap is fine
    assert Arc(0.5, 6 * math.pi, laps=True).length == pytest.approx(3 * math.pi)
    from toolkit.paths.chain import Path

    p = Path.from_dict({"start": [0, 0, 0], "segments": [{"arc": {"radius": 0.5, "angle": 720}}]})  # files: degrees
    assert p.length == pytest.approx(2 * math.pi)


def test_controller_repr_has_no_function_address_and_says_units():
    from toolkit.controllers import Kostic2009

    text = repr(Kostic2009.paper_experiment())
    assert " at 0x" not in text and "<function" not in text
    assert "saturation_x='tanh' (10b)" in text and "k_y=11 rad/m" in text and "v_max=0.1 m/s" in text


def test_scenarios_lists_aligned_columns_and_whole_words(capsys):
    import re

    from toolkit.cli import main
    from toolkit.cli.schema import first_sentence

    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) >= 4
    for col in (" robots", " s  coordination"):
        assert len({ln.index(col) for ln in lines}) == 1, col  # one column, one position
    for ln in lines:
        text = ln.split("  ")[-1]
        assert text.endswith((".", "...")) and not re.search(r"\d\.$", text.rstrip(".")), ln
    assert first_sentence("Lanes at y = -0.25, 0.25 m. Then more.") == "Lanes at y = -0.25, 0.25 m."
    assert first_sentence("E.g. this, i.e. that. Next.") == "E.g. this, i.e. that."
    cut = first_sentence("word " * 40, width=30)
    assert cut.endswith("word...") and len(cut) <= 33
