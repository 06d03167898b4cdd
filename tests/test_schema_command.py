"""`cftc schema`: the annotated formats are valid files that the toolkit's own loaders accept."""

import pytest

from toolkit.cli import main


@pytest.mark.parametrize("kind", ["path", "scenario"])
def test_the_annotated_format_loads(kind, tmp_path, capsys):
    assert main(["schema", kind]) == 0
    text = capsys.readouterr().out
    f = tmp_path / f"x.{kind}.yaml"
    f.write_text(text)
    if kind == "path":
        from toolkit.paths.chain import load_path

        p = load_path(f)
        assert len(p.segments) == 3 and abs(p.knots[-1] - (0.5 + 0.2 * 3.141592653589793 / 2 + 0.5)) < 1e-15
    else:
        from toolkit.scenarios.schema import load_scenario

        sc = load_scenario(str(f))
        assert sc.sample_time == 0.04 and sc.controller.k_y == 11 and sc.names == ("1",)
