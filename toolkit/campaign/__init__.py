"""Campaigns: Monte Carlo runs and parameter sweeps of fleet scenarios, in-process or on Dask.

A campaign file (strict YAML; every error names the file, the field path and the value)::

    name: gamma-noise
    scenario: paper-exp2            # a built-in name, a file (relative to the campaign file) or a mapping
    vary:                           # cartesian product of dotted keys of the RAW scenario dict
      coordination.gamma: [0.05, 0.1, 0.15]
      robots[*].profile.constant: [0.03, 0.05]     # [i] one list item, [*] every item
    seeds: 20                       # replicates per combination
    seed: 2009                      # campaign seed; replicate k uses the same derived seed in every
                                    # combination (common random numbers: combinations differ only
                                    # in the varied values). When the scenario senses (a `sensing`
                                    # block, or a varied sensing key), that seed is the run's
                                    # `sensing.seed`, so the noise differs per replicate.
    random_fleet: {robots: [4, 10], count: 100, seed: 1}   # instead of `scenario` and `seeds`: replicate
                                    # k runs fleet k of toolkit.scenarios.fleetgen.random_fleet, seeded from the
                                    # campaign seed, the generator seed and k (the same fleet in every
                                    # combination); optional `side` [m] of the floor
    perturb: {initial_pose: [0.01, 0.01, 5.0]}      # per replicate: normal noise on the initial pose
                                                    # [m, m, deg] (std), drawn from the run's seed
    metrics: [collisions, min_distance, completed, makespan, rms_error, settle_time, theorem1]
    engine: auto                    # auto | fleet | compiled (single robot: the compiled C loop)
    task_seconds: 1.0               # target length of one task (runs are batched to about this)

Every combination is applied to a deep copy of the scenario mapping and re-validated through
:func:`toolkit.scenarios.schema.scenario_from_dict` before anything runs, so a key the schema does
not know is an error, and keys that the schema gains later work without a change here. The rows
are a pure function of the campaign file: a run's row depends on its index only, never on which
worker ran it or in which batch, so sorted rows are identical for any number of workers.

The package computes (:mod:`~toolkit.campaign.spec` reads and expands a campaign file,
:mod:`~toolkit.campaign.execution` runs it in process or on Dask, :mod:`~toolkit.campaign.rows` holds the
rows and the result below both, :mod:`~toolkit.campaign.summary` turns rows into statistics);
:mod:`toolkit.cli.campaign` writes ``runs.csv`` and ``summary.md``.
"""

from toolkit.faces import lazy_exports

__all__ = [
    "CampaignSpec",
    "CampaignResult",
    "CampaignStatus",
    "CampaignTable",
    "RandomFleets",
    "Run",
    "load_campaign",
    "campaign_from_dict",
    "builtin_campaigns",
    "expand",
    "iter_runs",
    "run",
    "run_batch",
    "run_scenario_dict",
    "columns",
    "format_rows",
    "parse_rows",
    "summary_markdown",
    "wilson_interval",
    "aggregate",
    "breakdown",
    "predicted_sample_time_bound",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CampaignResult": "toolkit.campaign.execution",
        "CampaignStatus": "toolkit.campaign.execution",
        "format_rows": "toolkit.campaign.execution",
        "parse_rows": "toolkit.campaign.execution",
        "run": "toolkit.campaign.execution",
        "run_batch": "toolkit.campaign.execution",
        "run_scenario_dict": "toolkit.campaign.execution",
        "Run": "toolkit.campaign.runs",
        "columns": "toolkit.campaign.runs",
        "expand": "toolkit.campaign.runs",
        "iter_runs": "toolkit.campaign.runs",
        "CampaignSpec": "toolkit.campaign.spec",
        "RandomFleets": "toolkit.campaign.spec",
        "builtin_campaigns": "toolkit.campaign.spec",
        "campaign_from_dict": "toolkit.campaign.spec",
        "load_campaign": "toolkit.campaign.spec",
        "CampaignTable": "toolkit.campaign.summary",
        "aggregate": "toolkit.campaign.summary",
        "breakdown": "toolkit.campaign.summary",
        "predicted_sample_time_bound": "toolkit.campaign.summary",
        "summary_markdown": "toolkit.campaign.summary",
        "wilson_interval": "toolkit.campaign.summary",
    },
)
