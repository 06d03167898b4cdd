"""Verdicts on a fleet before it runs: the sample-time bound, the safety analysis, robustness sweeps.

:mod:`~toolkit.verify.sampling` bounds the sample time by the exact ZOH linearisation;
:mod:`~toolkit.verify.safety` dry-runs the coordination under perfect tracking, draws the tracking
tubes from (19) and gives the verdict certified / holds / fails; :mod:`~toolkit.verify.robustness`
sweeps noise, latency and stopped robots on the fleet loop.
"""

from toolkit.faces import lazy_exports
from toolkit.verify.check import check

__all__ = [
    "check",
    "CheckReport",
    "desired_check",
    "safety_analysis",
    "initial_overlaps",
    "analyse",
    "Verdict",
    "HazardKind",
    "Hazard",
    "SafetyReport",
    "tube_radius",
    "tracking_tubes",
    "sample_time_bound",
    "SampleTimeBound",
    "fleet_sample_time",
    "FleetSampleTime",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CheckReport": "toolkit.verify.check",
        "desired_check": "toolkit.verify.check",
        "initial_overlaps": "toolkit.verify.check",
        "safety_analysis": "toolkit.verify.check",
        "Hazard": "toolkit.verify.hazards",
        "HazardKind": "toolkit.verify.hazards",
        "SafetyReport": "toolkit.verify.hazards",
        "Verdict": "toolkit.verify.hazards",
        "analyse": "toolkit.verify.safety",
        "tracking_tubes": "toolkit.verify.safety",
        "tube_radius": "toolkit.verify.safety",
        "SampleTimeBound": "toolkit.verify.sampling",
        "sample_time_bound": "toolkit.verify.sampling",
        "FleetSampleTime": "toolkit.verify.sampling_fleet",
        "fleet_sample_time": "toolkit.verify.sampling_fleet",
    },
)
