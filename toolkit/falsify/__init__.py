"""Falsification and rare-event risk: search the uncertain inputs of a fleet for the worst case, and estimate
the probability of a violation when no certificate exists.

:mod:`~toolkit.falsify.inputs` holds the uncertain inputs (initial-pose boxes, start-time jitter, speed
factors, fault onsets, noise seeds) as a unit cube; :mod:`~toolkit.falsify.objectives` the robustness values
("no collision", "stays in its tube", "finishes by t"); :mod:`~toolkit.falsify.simulator` is the one adapter
to the fleet simulator (one batched kernel call per generation); :mod:`~toolkit.falsify.search` runs CMA-ES
(with restarts), the cross-entropy method or uniform sampling; :mod:`~toolkit.falsify.risk` estimates the
probability of a violation by subset simulation or crude Monte Carlo. :mod:`toolkit.cli.falsify` writes the
counterexample scenario file, the figure and the JSON.

The package is callable: ``toolkit.falsify(scenario, ...)`` is :func:`toolkit.falsify.search.falsify`, and its
modules stay importable as usual (``import toolkit.falsify.search``).
"""

import sys
import types

from toolkit.falsify.inputs import FaultOnset, InputSpace, input_space_from_dict
from toolkit.falsify.objectives import Objective, Property
from toolkit.falsify.search import FalsifyResult, FalsifyStatus, falsify

__all__ = [
    "InputSpace",
    "FaultOnset",
    "input_space_from_dict",
    "Objective",
    "Property",
    "FalsifyResult",
    "FalsifyStatus",
    "falsify",
]


class _CallablePackage(types.ModuleType):
    """``toolkit.falsify(...)`` calls :func:`toolkit.falsify.search.falsify`."""

    def __call__(self, *args, **kwargs) -> FalsifyResult:
        return falsify(*args, **kwargs)


sys.modules[__name__].__class__ = _CallablePackage
