"""Uncoordinated tracking and the single-robot fast paths: precomputed references, no coordination, no pairs.

:func:`~toolkit.fleet.tracking.precomputed.track` runs n robots on the one loop without coordination (and
:func:`~toolkit.fleet.tracking.precomputed.track_disturbed` with a real robot's disturbances);
:func:`~toolkit.fleet.tracking.summary.track_summary` keeps only per-run summaries of many single-robot
loops; :class:`~toolkit.fleet.tracking.compiled.CompiledLoop` is one robot's loop compiled to C by CasADi
(with a fallback to CasADi's virtual machine).
"""

from toolkit.fleet.tracking.compiled import CompiledLoop
from toolkit.fleet.tracking.precomputed import track, track_disturbed
from toolkit.fleet.tracking.summary import BatchSummary, track_summary

__all__ = ["track", "track_disturbed", "track_summary", "BatchSummary", "CompiledLoop"]
