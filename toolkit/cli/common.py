"""Shared helpers of the ``cftc`` commands: exit codes, output, argument types, output directories.

Imports no command module: every command imports it.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path as FsPath

from toolkit.errors import FileFormatError, ToolkitError

__all__ = ["EXIT_OK", "EXIT_CHECK", "EXIT_INPUT", "EXIT_INTERNAL", "check_out_dir"]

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


def _progress(label):
    if not sys.stderr.isatty():
        return None

    def show(k, K):
        frac = k / max(K, 1)
        bar = "#" * int(30 * frac)
        print(f"\r{label} [{bar:<30}] {100 * frac:5.1f}%", end="", file=sys.stderr, flush=True)
        if k + 250 >= K:
            print(file=sys.stderr)

    return show
