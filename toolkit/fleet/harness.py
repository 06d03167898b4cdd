"""The fleet harness under its first name: :func:`simulate`, :func:`track` and the setup and result types.

The code lives in the modules of the fleet's rooms (:mod:`toolkit.fleet.setup`, :mod:`toolkit.fleet.result`,
:mod:`toolkit.fleet.simulation`, :mod:`toolkit.fleet.loop.build`, :mod:`toolkit.fleet.tracking.precomputed`); this
module re-exports what user code and the documentation imported from ``toolkit.fleet.harness``, so that such
code keeps working. New code imports from :mod:`toolkit.fleet`.
"""

from __future__ import annotations

from toolkit.fleet.loop.build import build_loop
from toolkit.fleet.loop.state import Status
from toolkit.fleet.result import FleetResult
from toolkit.fleet.setup import FleetSetup
from toolkit.fleet.simulation import simulate
from toolkit.fleet.stages.collisions import Collision, min_distance_between_samples
from toolkit.fleet.tracking.precomputed import track

__all__ = [
    "FleetSetup",
    "FleetResult",
    "simulate",
    "Collision",
    "min_distance_between_samples",
    "track",
    "Status",
    "build_loop",
]
