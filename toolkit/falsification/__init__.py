"""Falsification and rare-event risk: search the uncertain inputs of a fleet for the worst case, and estimate
the probability of a violation when no certificate exists.

:mod:`~toolkit.falsification.inputs` holds the uncertain inputs (initial-pose boxes, start-time jitter, speed
factors, fault onsets, noise seeds) as a unit cube; :mod:`~toolkit.falsification.objectives` the robustness values
("no collision", "stays in its tube", "finishes by t"); :mod:`~toolkit.falsification.simulator` is the one adapter
to the fleet simulator (one batched kernel call per generation); :mod:`~toolkit.falsification.search` runs CMA-ES
(with restarts), the cross-entropy method or uniform sampling; :mod:`~toolkit.falsification.risk` estimates the
probability of a violation by subset simulation or crude Monte Carlo. :mod:`toolkit.cli.falsify` writes the
counterexample scenario file, the figure and the JSON.

The top-level ``toolkit.falsify(scenario, ...)`` is :func:`toolkit.falsification.search.falsify` and
``toolkit.risk(...)`` is :func:`toolkit.falsification.risk.risk`.
"""

from toolkit.faces import lazy_exports
from toolkit.falsification.risk import risk

__all__ = [
    "InputSpace",
    "FaultOnset",
    "input_space_from_dict",
    "Objective",
    "Property",
    "FalsifyResult",
    "FalsifyStatus",
    "falsify",
    "RiskResult",
    "RiskStatus",
    "risk",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "FaultOnset": "toolkit.falsification.inputs",
        "InputSpace": "toolkit.falsification.inputs",
        "input_space_from_dict": "toolkit.falsification.inputs",
        "Objective": "toolkit.falsification.objectives",
        "Property": "toolkit.falsification.objectives",
        "RiskResult": "toolkit.falsification.risk",
        "RiskStatus": "toolkit.falsification.risk",
        "FalsifyResult": "toolkit.falsification.search",
        "FalsifyStatus": "toolkit.falsification.search",
        "falsify": "toolkit.falsification.search",
    },
)
