"""Shared helpers of the ``cftc`` commands: exit codes, output, argument types, output directories.

Imports no command module: every command imports it.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path as FsPath

from toolkit.errors import FileFormatError, ToolkitError

__all__ = ["EXIT_OK", "EXIT_CHECK", "EXIT_INPUT", "EXIT_INTERNAL", "check_out_dir", "OutputDir", "output_dir"]

EXIT_OK, EXIT_CHECK, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


class _UsageError(ToolkitError):
    """Bad command-line input (reported like any ToolkitError)."""


def _out(msg=""):
    print(msg, flush=True)


def check_out_dir(path, flag="--out"):
    """Refuse an output directory that is an existing file, before any work is done."""
    p = FsPath(path)
    if p.exists() and not p.is_dir():
        raise FileFormatError(f"{flag}: {str(path)!r} exists and is not a directory")
    return p


class OutputDir:
    """An output directory that passed :func:`output_dir`; :meth:`clear` removes what the command wrote there."""

    def __init__(self, path, owned, overwrite):
        self.path, self.owned, self.overwrite = FsPath(path), tuple(owned), overwrite

    def stale(self) -> list:
        """The files in the directory that the command writes (its ``owned`` patterns)."""
        if not self.path.is_dir():
            return []
        return sorted({f for pat in self.owned for f in self.path.glob(pat) if f.is_file() or f.is_symlink()})

    def clear(self) -> list:
        """With ``--overwrite``: remove the command's earlier files (not the user's others); the removed list."""
        gone = self.stale() if self.overwrite else []
        for f in gone:
            f.unlink()
        return gone


def output_dir(path, *, command: str, owned=(), overwrite=False, keep=False, flag="-o") -> OutputDir:
    """The one policy of every command that writes a directory, checked before any work.

    A path that is a file is refused; an existing non-empty directory is refused unless ``--overwrite``
    (then :meth:`OutputDir.clear`, called just before writing, removes what the command writes there:
    the ``owned`` glob patterns, so no stale figure of an earlier run is left beside the new ones) or
    ``keep`` (``campaign --resume`` continues what is there).

    Raises
    ------
    FileFormatError
        One line naming the flag, the directory and the way out (exit 2).
    """
    p = check_out_dir(path, flag)
    if p.is_dir() and not overwrite and not keep and any(p.iterdir()):
        raise FileFormatError(
            f"{flag}: {str(path)!r} is not empty (--overwrite replaces what `cftc {command}` writes there; "
            "or choose another directory)"
        )
    return OutputDir(p, owned, overwrite)


def _number(name, positive=False, nonneg=False):
    def conv(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
        if not math.isfinite(x):  # leave an option out for "unlimited"; inf and nan are never a limit
            raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
        if positive and not x > 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
        if nonneg and not x >= 0:
            raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
        return x

    return conv


def _integer(name, lo=None, hi=None):
    def conv(text):
        try:
            x = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
        if (lo is not None and x < lo) or (hi is not None and x > hi):
            raise argparse.ArgumentTypeError(f"must be in [{lo}, {hi}], got {text!r}")
        return x

    return conv


def _one_line(exc, limit=200) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


#: The progress switches of this process (``--quiet``, ``-v``), set by :func:`toolkit.cli.progress.configure`.
PROGRESS = {"quiet": False, "verbose": 0}


def _progress(label):
    if PROGRESS["quiet"] or not sys.stderr.isatty():
        return None

    def show(k, K):
        frac = k / max(K, 1)
        bar = "#" * int(30 * frac)
        print(f"\r{label} [{bar:<30}] {100 * frac:5.1f}%", end="", file=sys.stderr, flush=True)
        if k + 250 >= K:
            print(file=sys.stderr)

    return show
