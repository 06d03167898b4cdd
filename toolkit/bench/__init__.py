"""Benchmarks that print ratios measured side by side in one run (``cftc bench``).

:mod:`~toolkit.bench.suite` holds the profile, loop, fleet and campaign benchmarks, each against its
neighbour in the ecosystem (toppra, python-control, pyrvo); :mod:`~toolkit.bench.coordination` runs
both coordination modes on generated fleets; :mod:`~toolkit.bench.check` times ``cftc check`` and
``cftc simulate`` against the compiled loop alone on the same tiled fleets.
"""

from toolkit.faces import lazy_exports

__all__ = [
    "profile_benchmark",
    "fleet_benchmark",
    "closed_loop_comparison",
    "campaign_benchmark",
    "coordination_benchmark",
    "analysis_timing",
    "tiled_fleet",
    "loop_seconds",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "campaign_benchmark": "toolkit.bench.campaign",
        "loop_seconds": "toolkit.bench.check",
        "tiled_fleet": "toolkit.bench.check",
        "analysis_timing": "toolkit.bench.coordination",
        "coordination_benchmark": "toolkit.bench.coordination",
        "closed_loop_comparison": "toolkit.bench.suite",
        "fleet_benchmark": "toolkit.bench.suite",
        "profile_benchmark": "toolkit.bench.suite",
    },
)
