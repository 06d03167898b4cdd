"""Verdicts on a fleet before it runs: the sample-time bound, the safety analysis, robustness sweeps.

:mod:`~toolkit.verify.sampling` bounds the sample time by the exact ZOH linearisation;
:mod:`~toolkit.verify.safety` dry-runs the coordination under perfect tracking, draws the tracking
tubes from (19) and gives the verdict certified / holds / fails; :mod:`~toolkit.verify.robustness`
sweeps noise, latency and stopped robots on the fleet loop.
"""
