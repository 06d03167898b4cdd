"""Benchmarks that print ratios measured side by side in one run (``cftc bench``).

:mod:`~toolkit.bench.suite` holds the profile, loop, fleet and campaign benchmarks, each against its
neighbour in the ecosystem (toppra, python-control, pyrvo); :mod:`~toolkit.bench.coordination` runs
both coordination modes on generated fleets.
"""
