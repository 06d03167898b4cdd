"""A campaign's runs: one row each, in combination-major order, with the seeds derived from the campaign seed.

:func:`iter_runs` streams them (nothing is listed ahead), :func:`expand` lists them, :func:`columns` is the header
of ``runs.csv``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from toolkit.campaign.spec import CampaignSpec

__all__ = ["Run", "iter_runs", "expand", "columns"]


@dataclass(frozen=True)
class Run:
    """One run: its index (the row order), combination, replicate, varied values, seed, and fleet seed.

    ``fleet_seed`` is the :func:`toolkit.scenarios.fleetgen.random_fleet` seed of the run's fleet (None without
    ``random_fleet``).

    Attributes
    ----------
    index : int
        The run's row: ``combination * seeds + replicate``.
    combination : int
        Index into :attr:`CampaignSpec.combinations`.
    replicate : int
        0 to ``seeds - 1``.
    values : tuple
        The varied keys' values, in the order of :attr:`CampaignSpec.vary`.
    seed : int
        The run's seed in [0, 2^32), derived from the campaign seed and the replicate (the same in every
        combination): the initial-pose noise's and, with sensing, ``sensing.seed``.
    fleet_seed : int or None
        The seed of the run's random fleet, or None.
    """

    index: int
    combination: int
    replicate: int
    values: tuple
    seed: int
    fleet_seed: int | None = None


def _replicate_seed(campaign_seed: int, replicate: int) -> int:
    return int(np.random.SeedSequence([campaign_seed, replicate]).generate_state(1, dtype=np.uint32)[0])


def iter_runs(spec: CampaignSpec):
    """Every run of the campaign, in row order (combination-major), one at a time: nothing is listed ahead.

    Parameters
    ----------
    spec : CampaignSpec
        The validated campaign.

    Yields
    ------
    Run
        Run ``index`` 0 to ``spec.n_runs - 1``, in order.
    """
    rf = spec.random_fleet

    def derive(k):
        return _replicate_seed(spec.seed, k), None if rf is None else rf.fleet_seed(spec.seed, k)

    memo = [derive(k) for k in range(spec.seeds)] if spec.seeds <= 10**5 else None  # shared by every combination
    for c, values in enumerate(itertools.product(*(vals for _, vals in spec.vary))):
        for k in range(spec.seeds):
            yield Run(c * spec.seeds + k, c, k, values, *(memo[k] if memo is not None else derive(k)))


def expand(spec: CampaignSpec) -> list[Run]:
    """Every run of the campaign as a list (:func:`iter_runs` streams them).

    Parameters
    ----------
    spec : CampaignSpec
        The validated campaign.

    Returns
    -------
    list of Run
        ``spec.n_runs`` runs, in row order.
    """
    return list(iter_runs(spec))


def columns(spec: CampaignSpec) -> list[str]:
    """The header of ``runs.csv`` (with random fleets also each fleet's generator seed and size).

    Parameters
    ----------
    spec : CampaignSpec
        The validated campaign.

    Returns
    -------
    list of str
        ``run, combination, replicate, seed``, with random fleets ``fleet_seed, robots``, then the varied keys,
        the metrics, ``status`` and ``error``.
    """
    fleet = ["fleet_seed", "robots"] if spec.random_fleet is not None else []
    return [
        "run",
        "combination",
        "replicate",
        "seed",
        *fleet,
        *[k for k, _ in spec.vary],
        *spec.metrics,
        "status",
        "error",
    ]
