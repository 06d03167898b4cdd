"""Analysis beside the pipeline: python-control interop and the comparison with other laws.

:mod:`~toolkit.analysis.interop` gives python-control systems (``nlsys``) of the tracking loop and
its exact linearisation; :mod:`~toolkit.analysis.compare` runs the paper's claimed advantages
against Kanayama 1990, Jiang-Nijmeijer 1997 and JLN 2001 (reconstructed).
"""

from toolkit.faces import lazy_exports

__all__ = [
    "tracking_system",
    "error_system",
    "linearize_closed_loop",
    "local_modes",
    "run_all",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "run_all": "toolkit.analysis.compare",
        "error_system": "toolkit.analysis.interop",
        "linearize_closed_loop": "toolkit.analysis.interop",
        "local_modes": "toolkit.analysis.interop",
        "tracking_system": "toolkit.analysis.interop",
    },
)
