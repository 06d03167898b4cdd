"""Analysis beside the pipeline: python-control interop and the comparison with other laws.

:mod:`~toolkit.analysis.interop` gives python-control systems (``nlsys``) of the tracking loop and
its exact linearisation; :mod:`~toolkit.analysis.compare` runs the paper's claimed advantages
against Kanayama 1990, Jiang-Nijmeijer 1997 and JLN 2001 (reconstructed).
"""

from toolkit.analysis.compare import run_all
from toolkit.analysis.interop import error_system, linearize_closed_loop, local_modes, tracking_system

__all__ = [
    "tracking_system",
    "error_system",
    "linearize_closed_loop",
    "local_modes",
    "run_all",
]
