"""Verdicts on a fleet before it runs: the sample-time bound, the safety analysis, robustness sweeps.

:mod:`~toolkit.verify.sampling` bounds the sample time by the exact ZOH linearisation;
:mod:`~toolkit.verify.safety` dry-runs the coordination under perfect tracking, draws the tracking
tubes from (19) and gives the verdict certified / holds / fails; :mod:`~toolkit.verify.robustness`
sweeps noise, latency and stopped robots on the fleet loop.
"""

from toolkit.verify.check import CheckReport, check, desired_check, initial_overlaps, safety_analysis
from toolkit.verify.hazards import Hazard, HazardKind, SafetyReport, Verdict
from toolkit.verify.safety import analyse, tracking_tubes, tube_radius
from toolkit.verify.sampling import SampleTimeBound, sample_time_bound
from toolkit.verify.sampling_fleet import FleetSampleTime, fleet_sample_time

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
