"""``cftc compare``: the paper's claimed advantages measured against baseline laws."""

from __future__ import annotations

from toolkit.cli.claims import baseline_claims
from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _out, check_out_dir
from toolkit.cli.staging import Staging

__all__ = ["cmd_compare"]


def cmd_compare(args) -> int:
    import toolkit.report as report
    from toolkit.analysis import compare
    from toolkit.report import plotting

    out = check_out_dir(args.out)
    _out("running the four experiments (about 10 s)")
    res = compare.run_all()
    verdicts = compare.verdicts(res["lateral"][0], res["low_speed"][0], res["blend"][0], res["tuning"][0])
    claims = baseline_claims()
    stage = Staging()
    stage.add(out / "comparison.md", report.comparison_markdown(res, verdicts, claims, compare.DIST.describe()))
    fig_dir = out / "comparison"
    y0s = sorted({r["y0"] for r in res["lateral"][0]})
    stage.add_figure(
        fig_dir / "lateral_y0_1.png", plotting.comparison_lateral_figure(res["lateral"][1], y0s.index(1.0), 1.0)
    )
    stage.add_figure(fig_dir / "low_speed.png", plotting.comparison_low_speed_figure(res["low_speed"][0]))
    stage.add_figure(fig_dir / "blend.png", plotting.comparison_blend_figure(res["blend"][1]))
    stage.add_figure(fig_dir / "tuning.png", plotting.comparison_tuning_figure(res["tuning"][0]))
    stage.commit()
    for claim, verdict, _ in verdicts:
        _out(f"  {verdict:<14} {claim}")
    bad = [c.id for c in claims if c.verdict == "fails"]
    _out(
        f"  baselines' Lyapunov claims: {len(claims) - len(bad)}/{len(claims)} hold"
        + (f" (failed: {bad})" if bad else "")
    )
    _out("wrote " + ", ".join(str(p) for p in stage.files))
    return EXIT_CHECK if bad else EXIT_OK
