"""Many runs at once under their first name: :func:`simulate_many` and :func:`track_summary`.

The code lives in :mod:`toolkit.fleet.kernel.batched` (fleets of one configuration on the compiled kernel)
and :mod:`toolkit.fleet.tracking.summary` (single robots in NumPy); this module re-exports them so that code
and documentation that imported ``toolkit.fleet.batched`` keep working. New code imports from
:mod:`toolkit.fleet`.
"""

from __future__ import annotations

from toolkit.fleet.kernel.batched import RunSummary, kernel_batch_reason, simulate_many
from toolkit.fleet.tracking.summary import BatchSummary, track_summary

__all__ = ["BatchSummary", "track_summary", "RunSummary", "simulate_many", "kernel_batch_reason"]
