"""Benchmarks that print ratios measured side by side in one run (``cftc bench``).

:mod:`~toolkit.bench.suite` holds the profile, loop, fleet and campaign benchmarks, each against its
neighbour in the ecosystem (toppra, python-control, pyrvo); :mod:`~toolkit.bench.coordination` runs
both coordination modes on generated fleets; :mod:`~toolkit.bench.check` times ``cftc check`` and
``cftc simulate`` against the compiled loop alone on the same tiled fleets.
"""

from toolkit.bench.campaign import campaign_benchmark
from toolkit.bench.check import loop_seconds, tiled_fleet
from toolkit.bench.coordination import analysis_timing, coordination_benchmark
from toolkit.bench.suite import closed_loop_comparison, fleet_benchmark, profile_benchmark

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
