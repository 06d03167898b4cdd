"""Uncoordinated tracking and the single-robot fast paths: precomputed references, no coordination, no pairs.

:func:`~toolkit.fleet.tracking.precomputed.track` runs n robots on the one loop without coordination (and
:func:`~toolkit.fleet.tracking.precomputed.track_disturbed` with a real robot's disturbances);
:func:`~toolkit.fleet.tracking.summary.track_summary` keeps only per-run summaries of many single-robot
loops; :class:`~toolkit.fleet.tracking.compiled.CompiledLoop` is one robot's loop compiled to C by CasADi
(with a fallback to CasADi's virtual machine).
"""

from toolkit.faces import lazy_exports

__all__ = ["track", "track_disturbed", "track_summary", "BatchSummary", "CompiledLoop"]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CompiledLoop": "toolkit.fleet.tracking.compiled",
        "track": "toolkit.fleet.tracking.precomputed",
        "track_disturbed": "toolkit.fleet.tracking.precomputed",
        "BatchSummary": "toolkit.fleet.tracking.summary",
        "track_summary": "toolkit.fleet.tracking.summary",
    },
)
