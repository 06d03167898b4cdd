"""Campaign statistics: Wilson intervals, aggregates per combination, the Markdown summary, and the
sample-time study's observed breakdown against the predicted bound.
"""

from __future__ import annotations

import math

import numpy as np

from toolkit.campaign.rows import CampaignResult, CampaignTable
from toolkit.campaign.spec import CampaignSpec, _scenario, _senses

__all__ = [
    "CampaignTable",
    "summary_markdown",
    "wilson_interval",
    "aggregate",
    "breakdown",
    "predicted_sample_time_bound",
]


# ------------------------------------------------------------------ statistics
def wilson_interval(successes: int, n: int, z: float = 1.959963984540054):
    """Wilson score interval of a binomial rate (95 % by default); ``(nan, nan)`` for n = 0.

    Parameters
    ----------
    successes : int
        Number of successes k, 0 <= k <= n.
    n : int
        Number of trials.
    z : float
        Standard-normal quantile of the confidence level (1.96: 95 %).

    Returns
    -------
    tuple of 2 float
        ``(lo, hi)`` in [0, 1], with ``lo <= k/n <= hi``.
    """
    if n == 0:
        return math.nan, math.nan
    p = successes / n
    den = 1 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    # At p = 0 or 1 the exact bound equals p; round-off must not put it on the wrong side.
    return max(0.0, min(mid - half, p)), min(1.0, max(mid + half, p))


_RATES = {
    "collisions": ("collision rate", lambda v: float(v) > 0),
    "completed": ("completion rate", lambda v: v == "1"),
    "theorem1": ("Theorem 1's hypotheses hold", lambda v: v == "holds"),
}


def aggregate(spec: CampaignSpec, rows) -> list[dict]:
    """Per combination: runs, errors, rates with Wilson intervals, and mean/quantiles of numeric metrics.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    rows : iterable of dict
        ``runs.csv`` rows (cells as str); only rows with status ``ok`` enter the rates and statistics.

    Returns
    -------
    list of dict
        One per combination, in order: ``combination``, ``values``, ``runs``, ``errors``; ``rates[m] = (label,
        k, n, lo, hi)`` for the rate metrics (collisions, completed, theorem1) with the 95 % Wilson interval;
        ``stats[m] = (mean, q05, q50, q95, count)`` over the finite values of each numeric metric, in the
        metric's unit (distances and errors [m], times [s]); NaN and count 0 when there is none.
    """
    out = []
    by = {}
    for r in rows:
        by.setdefault(int(r["combination"]), []).append(r)
    for c, values in enumerate(spec.combinations):
        rs = by.get(c, [])
        ok = [r for r in rs if r["status"] == "ok"]
        agg = {
            "combination": c,
            "values": values,
            "runs": len(rs),
            "errors": len(rs) - len(ok),
            "rates": {},
            "stats": {},
        }
        for m in spec.metrics:
            if m in _RATES:
                label, pred = _RATES[m]
                k = sum(bool(pred(r[m])) for r in ok)
                agg["rates"][m] = (label, k, len(ok), *wilson_interval(k, len(ok)))
            if m in ("theorem1", "outcome", "run_status", "completed"):
                continue
            vals = np.array([float(r[m]) for r in ok if r[m] not in ("",)], dtype=float)
            vals = vals[np.isfinite(vals)]
            if len(vals):
                q = np.quantile(vals, [0.05, 0.5, 0.95])
                agg["stats"][m] = (float(vals.mean()), *map(float, q), len(vals))
            else:
                agg["stats"][m] = (math.nan,) * 4 + (0,)
        out.append(agg)
    return out


def _g(x, digits=4):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, f".{digits}g")


def summary_markdown(result: CampaignResult, extra: str = "") -> str:
    """The campaign's ``summary.md``: per combination, rates with 95 % Wilson intervals and quantiles.

    Parameters
    ----------
    result : CampaignResult
        The campaign's rows and status.
    extra : str
        Markdown inserted after the introduction (empty: none).

    Returns
    -------
    str
        The Markdown text.
    """
    spec = result.spec
    agg = aggregate(spec, result.rows)
    keys = [k for k, _ in spec.vary]
    rf = spec.random_fleet
    where = (
        f"Scenario: `{spec.scenario.get('name', 'inline')}`"
        if rf is None
        else f"Scenarios: {rf.count} random fleets of {rf.robots[0]}-{rf.robots[1]} robots on a {rf.side:g} m floor "
        f"(`toolkit.fleet.fleetgen.random_fleet`, generator seed {rf.seed}; replicate k is fleet k, its seed in "
        "`fleet_seed`)"
    )
    lines = [
        f"# Campaign `{spec.name}`",
        "",
        spec.description,
        "",
        f"{where}; {len(spec.combinations)} combinations x "
        f"{spec.seeds} seeds = {spec.n_runs} runs (campaign seed {spec.seed}, the same derived seed for "
        "replicate k in every combination"
        + ("; with sensing it is the run's `sensing.seed`" if _senses(spec) else "")
        + "); "
        + (
            f"initial-pose noise (std) {spec.perturb_pose[0]:g} m, {spec.perturb_pose[1]:g} m, "
            f"{spec.perturb_pose[2]:g} deg; "
            if spec.perturb_pose
            else "no initial-pose noise; "
        )
        + f"{result.errors} runs raised. Status: {result.status.value}.",
        "",
    ]
    if extra:
        lines += [extra, ""]
    rate_cols = [m for m in spec.metrics if m in _RATES]
    stat_cols = [m for m in spec.metrics if m not in ("theorem1", "outcome", "run_status", "completed")]
    if rate_cols:
        lines += [
            "## Rates (95 % Wilson score intervals)",
            "",
            "| " + " | ".join(keys + ["runs"] + [_RATES[m][0] for m in rate_cols]) + " |",
            "|" + "---|" * len(keys) + "---:|" + "---|" * len(rate_cols),
        ]
        for a in agg:
            cells = [str(v) for v in a["values"]] + [str(a["runs"])]
            for m in rate_cols:
                _, k, n, lo, hi = a["rates"][m]
                cells.append(f"{k}/{n} = {_g(k / n if n else math.nan, 3)} [{_g(lo, 3)}, {_g(hi, 3)}]")
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    if stat_cols:
        lines += [
            "## Metrics: mean, and 5 % / 50 % / 95 % quantiles over the finite values",
            "",
            "| " + " | ".join(keys + [m for m in stat_cols]) + " |",
            "|" + "---|" * len(keys) + "---:|" * len(stat_cols),
        ]
        for a in agg:
            cells = [str(v) for v in a["values"]]
            for m in stat_cols:
                mean, q05, q50, q95, n = a["stats"][m]
                cells.append(
                    f"{_g(mean)} ({_g(q05)} / {_g(q50)} / {_g(q95)})"
                    + ("" if n == a["runs"] - a["errors"] else f" n={n}")
                )
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        "Units: distances and errors in m, times in s, angular rates in rad/s. `min_distance` is the minimum "
        "distance to collision (29) (inf for a single robot); `settle_time` is the time after which every "
        f"robot's position error stays below {spec.settle_tolerance:g} m (missing when it ends above); "
        "`makespan` is the last robot's finish time (missing when a robot did not complete).",
        "",
    ]
    return "\n".join(lines)


# ------------------------------------------------------------------ sample-time study
def breakdown(result: CampaignResult, key: str = "sample_time", metric: str = "completed"):
    """The smallest varied value of ``key`` at which not every run achieves ``metric`` (None if none).

    Parameters
    ----------
    result : CampaignResult
        A campaign that varies ``key``.
    key : str
        The varied key (e.g. ``sample_time`` [s]).
    metric : str
        A rate metric of the campaign: ``completed``, ``collisions`` (a run with a collision counts) or
        ``theorem1``.

    Returns
    -------
    float or None
        The smallest value of ``key`` whose combination has a run without ``metric`` (or no finished run),
        in the key's unit; None when every combination has it in every run.
    """
    spec = result.spec
    idx = [k for k, _ in spec.vary].index(key)
    agg = aggregate(spec, result.rows)
    for a in sorted(agg, key=lambda a: float(a["values"][idx])):
        _, k, n, _, _ = a["rates"][metric]
        if n == 0 or k < n:
            return float(a["values"][idx])
    return None


def predicted_sample_time_bound(spec: CampaignSpec):
    """:func:`toolkit.verify.sampling.sample_time_bound` over the scenario's own reference ranges (path-following).

    The ranges are taken from the base scenario (combination 0): ``v_ref`` in [0, max v_des], and
    ``omega_ref = kappa v_ref`` with ``|kappa|`` up to the largest path curvature; rest included.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign (a sample-time study: its combination 0 is the base scenario).

    Returns
    -------
    SampleTimeBound
        The predicted largest sampling period T* [s] of the linearised loop over those references, with
        ``v_ref`` up to max v_des [m/s] and ``|omega_ref|`` up to ``min(kappa_max v_max, 0.999 omega_max)``
        [rad/s].
    """
    from toolkit.verify.sampling import sample_time_bound

    sc = _scenario(spec, spec.combinations[0])
    v_max = max(float(np.max(r.profile.v)) for r in sc.robots)
    kappa = max(float(np.max(np.abs(r.path.curvature(np.linspace(0, r.path.length, 2001))))) for r in sc.robots)
    return sample_time_bound(
        sc.controller, v_max, min(kappa * v_max, 0.999 * float(sc.controller.omega_max)), kappa_max=kappa
    )
