"""The one sampled-data loop of the fleet: its state, its step, its assembly from a setup, its recorders.

A :class:`~toolkit.fleet.loop.state.FleetState` is advanced one sample by
:func:`~toolkit.fleet.loop.sampled.step` through the stages a :class:`~toolkit.fleet.loop.state.Loop` holds;
:func:`~toolkit.fleet.loop.sampled.run` does K steps and feeds each :class:`~toolkit.fleet.loop.state.Sample`
to the recorders (:mod:`~toolkit.fleet.loop.recorders`); :func:`~toolkit.fleet.loop.build.build_loop`
assembles the loop of a :class:`~toolkit.fleet.setup.FleetSetup`. The NumPy loop is the reference the
compiled kernel is tested against; :func:`~toolkit.fleet.loop.fused.fused_law` is its law (15) without
the controller's Python layers, bit for bit.
"""

from toolkit.fleet.loop.build import build_loop
from toolkit.fleet.loop.fused import fused_law
from toolkit.fleet.loop.recorders import FullRecorder, Recorder, SummaryRecorder
from toolkit.fleet.loop.sampled import run, step, with_stages
from toolkit.fleet.loop.state import FleetState, Loop, Sample, Status

__all__ = [
    "FleetState",
    "Sample",
    "Loop",
    "Status",
    "step",
    "run",
    "with_stages",
    "build_loop",
    "Recorder",
    "FullRecorder",
    "SummaryRecorder",
    "fused_law",
]
