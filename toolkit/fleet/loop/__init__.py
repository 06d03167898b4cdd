"""The one sampled-data loop of the fleet: its state, its step, its assembly from a setup, its recorders.

A :class:`~toolkit.fleet.loop.state.FleetState` is advanced one sample by
:func:`~toolkit.fleet.loop.sampled.step` through the stages a :class:`~toolkit.fleet.loop.state.Loop` holds;
:func:`~toolkit.fleet.loop.sampled.run` does K steps and feeds each :class:`~toolkit.fleet.loop.state.Sample`
to the recorders (:mod:`~toolkit.fleet.loop.recorders`); :func:`~toolkit.fleet.loop.build.build_loop`
assembles the loop of a :class:`~toolkit.fleet.setup.FleetSetup`. The NumPy loop is the reference the
compiled kernel is tested against; :func:`~toolkit.fleet.loop.fused.fused_law` is its law (15) without
the controller's Python layers, bit for bit.
"""

from toolkit.faces import lazy_exports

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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "build_loop": "toolkit.fleet.loop.build",
        "fused_law": "toolkit.fleet.loop.fused",
        "FullRecorder": "toolkit.fleet.loop.recorders",
        "Recorder": "toolkit.fleet.loop.recorders",
        "SummaryRecorder": "toolkit.fleet.loop.recorders",
        "run": "toolkit.fleet.loop.sampled",
        "step": "toolkit.fleet.loop.sampled",
        "with_stages": "toolkit.fleet.loop.sampled",
        "FleetState": "toolkit.fleet.loop.state",
        "Loop": "toolkit.fleet.loop.state",
        "Sample": "toolkit.fleet.loop.state",
        "Status": "toolkit.fleet.loop.state",
    },
)
