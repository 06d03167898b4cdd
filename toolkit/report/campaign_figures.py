"""Figures of a campaign (:class:`~toolkit.campaign.CampaignResult`): rates with Wilson intervals, distributions.

matplotlib is imported lazily (through :func:`toolkit.report.plotting._plt`). A rate over a numeric
sweep is a line through its points; over categorical values (words, or a mix) it is a bar per value.
"""

from __future__ import annotations

import numpy as np

from toolkit.report.plotting import _plt

__all__ = ["campaign_rate_figure", "campaign_distribution_figure"]


def _campaign_groups(result):
    """The x key (the first numeric key varied over several values, else the first such key) and one group
    per value of the others.

    Returns ``(x_key, groups, labels)``; ``groups[g]`` lists ``(x value, combination index)``.
    """
    spec = result.spec
    keys = [k for k, _ in spec.vary]

    def numeric(vals):
        return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals)

    # a key varied over one value is no axis: the x key is among the others (when there are any)
    axes = [i for i, (_, vals) in enumerate(spec.vary) if len(vals) > 1] or list(range(len(keys)))
    xi = next((i for i in axes if numeric(spec.vary[i][1])), axes[0])
    groups = {}
    for c, values in enumerate(spec.combinations):
        rest = tuple(v for i, v in enumerate(values) if i != xi)
        groups.setdefault(rest, []).append((values[xi], c))
    others = [k for i, k in enumerate(keys) if i != xi]
    # a key varied over one value tells the groups nothing: it stays out of the labels
    shown = [j for j, k in enumerate(others) if len(dict(spec.vary)[k]) > 1]
    label = {g: ", ".join(f"{others[j].split('.')[-1]} = {g[j]}" for j in shown) for g in groups}
    return keys[xi], groups, label


def _x(v, i):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else float(i)


def _numeric(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def campaign_rate_figure(result, metric: str = "collisions", mark=None):
    """A rate (collision or completion) against the first varied key, with 95 % Wilson intervals.

    A numeric sweep is drawn as points joined by lines (the rate between two values is read off the
    line); a categorical one (words, booleans, a mix) as one bar per value and group, the Wilson
    interval as its error bar and ``k/n`` above it: no line joins values that have no order.

    Parameters
    ----------
    result : CampaignResult
        The campaign's rows (its ``spec`` tells the varied keys).
    metric : {"collisions", "completed"}
        The rate: runs with at least one collision, or runs that completed.
    mark : (float, str), optional
        A vertical line at a value of a numeric sweep (e.g. the predicted sample-time bound) and its label.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from toolkit.campaign.summary import aggregate

    plt = _plt()
    agg = aggregate(result.spec, result.rows)
    xkey, groups, label = _campaign_groups(result)
    fig, ax = plt.subplots(figsize=(7.0, 4.0), constrained_layout=True)
    name = "collision rate" if metric == "collisions" else "completion rate"
    first = list(groups.values())[0]
    categorical = not all(_numeric(v) for members in groups.values() for v, _ in members)
    xs0 = sorted({_x(v, i) for i, (v, _) in enumerate(first)})
    gap = min(np.diff(xs0)) if len(xs0) > 1 else 1.0
    ng = len(groups)
    width = 0.8 / max(ng, 1)
    for gi, (g, members) in enumerate(groups.items()):
        xs, ps, lo, hi, kn = [], [], [], [], []
        if categorical:
            dodge = (gi - (ng - 1) / 2) * width  # bars of the groups side by side
        else:
            dodge = (gi - (ng - 1) / 2) * 0.12 * gap / max(ng, 1)  # overlapping groups stay visible
        for i, (v, c) in enumerate(members):
            _, k, n, a, b = agg[c]["rates"][metric]
            xs.append((float(i) if categorical else _x(v, i)) + dodge)
            ps.append(k / n if n else np.nan)
            lo.append(a)
            hi.append(b)
            kn.append(f"{k}/{n}")
        ps, lo, hi = np.array(ps), np.array(lo), np.array(hi)
        err = [np.maximum(ps - lo, 0), np.maximum(hi - ps, 0)]
        if categorical:
            color = f"C{gi % 10}"
            ax.bar(xs, np.nan_to_num(ps), width=width * 0.9, color=color, alpha=0.75, label=label[g] or None)
            ax.errorbar(xs, ps, yerr=err, fmt="none", ecolor="k", elinewidth=1.0, capsize=3)
            for x, top, text in zip(xs, hi, kn):
                ax.annotate(text, (x, top), xytext=(0, 4), textcoords="offset points", ha="center", fontsize=7)
        else:
            ax.errorbar(xs, ps, yerr=err, marker="o", capsize=3, label=label[g] or None)
    if categorical:
        ax.set_xticks(range(len(first)), [str(v) for v, _ in first])
        ax.grid(False, axis="x")
    if mark is not None:
        ax.axvline(mark[0], color="tab:red", ls="--", label=mark[1])
    ax.set_ylim(-0.05 if not categorical else 0.0, 1.12 if categorical else 1.05)
    ax.set_xlabel(xkey)
    ax.set_ylabel(f"{name} (95 % Wilson interval)")
    ax.set_title(f"{result.spec.name}: {name} over {xkey} ({result.spec.seeds} seeds per point)")
    if any(label.values()) or mark is not None:
        ax.legend(fontsize=7)
    return fig


def campaign_distribution_figure(result, metric: str):
    """Per combination, every run's value of ``metric`` (dots) and its 5/50/95 % quantiles (bars)."""
    plt = _plt()
    spec = result.spec
    xkey, groups, label = _campaign_groups(result)
    by = {}
    for r in result.rows:
        if r["status"] == "ok" and r[metric] not in ("",):
            v = float(r[metric])
            if np.isfinite(v):
                by.setdefault(int(r["combination"]), []).append(v)
    fig, ax = plt.subplots(figsize=(7.0, 4.0), constrained_layout=True)
    ng = len(groups)
    for gi, (g, members) in enumerate(groups.items()):
        color = f"C{gi % 10}"
        for i, (_v, c) in enumerate(members):
            vals = np.array(by.get(c, []))
            x = i + (gi - (ng - 1) / 2) * 0.8 / max(ng, 1)
            if len(vals):
                ax.plot(np.full(len(vals), x), vals, ".", color=color, alpha=0.5, ms=4)
                q = np.quantile(vals, [0.05, 0.5, 0.95])
                ax.plot([x, x], [q[0], q[2]], color=color, lw=2)
                ax.plot([x], [q[1]], "_", color=color, ms=12, mew=2, label=(label[g] or None) if i == 0 else None)
    first = list(groups.values())[0]
    ax.set_xticks(range(len(first)), [str(v) for v, _ in first])
    ax.set_xlabel(xkey)
    units = {"min_distance": "[m]", "settle_time": "[s]", "max_abs_omega": "[rad/s]", "final_error": "[m]"}
    ax.set_ylabel(f"{metric} {units.get(metric, '')}")
    if metric == "min_distance":  # distance to collision: below 0 the discs overlapped
        ax.axhline(0.0, color="tab:red", lw=1.0, ls="--", label="0: collision below")
    ax.set_title(f"{spec.name}: {metric} per combination\n(dots: runs; bar: 5-95 % quantiles; tick: median)")
    if any(label.values()) or metric == "min_distance":
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)  # never over the runs
    return fig
