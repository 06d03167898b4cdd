"""The numba cache guard of the compiled kernel: where numba keeps it, and whether a compiled kernel is there.

numba caches a compiled function next to its source file; where the package is not writable (a system
install), :func:`ensure_cache_dir` points numba at the user's cache before numba is first imported.
:func:`kernel_index_files` finds the cache index of :func:`toolkit.fleet.kernel.step.advance` that is
newer than its source (a compiled kernel that numba would load instead of compiling).
"""

from __future__ import annotations

import glob
import os
import sys

__all__ = ["ensure_cache_dir", "kernel_index_files"]


def ensure_cache_dir():
    """numba caches next to the source; where the package is not writable, in the user's cache (``NUMBA_CACHE_DIR``).

    Must run before numba is imported (numba reads the variable once).
    """
    here = os.path.dirname(os.path.abspath(__file__))
    if "NUMBA_CACHE_DIR" in os.environ or "numba" in sys.modules:
        return
    probe = os.path.join(here, "__pycache__")
    if not (os.access(probe, os.W_OK) or (not os.path.exists(probe) and os.access(here, os.W_OK))):
        from toolkit.fleet.tracking.compiled import cache_dir

        os.environ["NUMBA_CACHE_DIR"] = str(cache_dir() / "numba")


def kernel_index_files():
    """numba's cache index files of :func:`~toolkit.fleet.kernel.step.advance` (beside the source, or user-wide)."""
    ensure_cache_dir()
    here = os.path.dirname(os.path.abspath(__file__))
    cache = os.environ.get("NUMBA_CACHE_DIR")
    # Outside the package numba keeps a source directory's caches in ``<directory name>_<hash of its path>``.
    if cache:  # numba then caches there only
        pats = [os.path.join(cache, "**", "kernel_*", "step.advance-*.nbi")]
    else:
        pats = [
            os.path.join(here, "__pycache__", "step.advance-*.nbi"),
            os.path.join(os.path.expanduser("~"), ".cache", "numba", "**", "kernel_*", "step.advance-*.nbi"),
        ]
    src = os.path.join(here, "step.py")
    stamp = os.path.getmtime(src)
    return [f for p in pats for f in glob.glob(p, recursive=True) if os.path.getmtime(f) >= stamp]
