"""Shared helpers of the ``cftc`` commands: exit codes, output, argument types, output directories.

Imports no command module: every command imports it.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path as FsPath

from toolkit.errors import FileFormatError, ToolkitError

__all__ = [
    "dumps",
    "finite_json",
    "EXIT_OK",
    "EXIT_CHECK",
    "EXIT_INPUT",
    "EXIT_INTERNAL",
    "check_out_dir",
    "OutputDir",
    "output_dir",
]

EXIT_OK, EXIT_CHECK, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


class _UsageError(ToolkitError):
    """Bad command-line input (reported like any ToolkitError)."""


class OutputError(ToolkitError):
    """Standard output cannot be written (``> /dev/full``, a closed descriptor): reported like bad input."""


def _out(msg=""):
    try:
        print(msg, flush=True)
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise OutputError(f"standard output: cannot write ({exc.strerror or exc})") from None


#: Why a quantity is not a number, by its key (``min_distance`` of one robot: no pair to measure).
_WHY_NOT_FINITE = {
    "min_distance": "no pair of robots to measure (a single robot): the distance to collision is +inf",
}


def finite_json(obj):
    """A copy that JSON can carry: a non-finite float becomes ``null``, with ``<key>_reason`` beside it.

    JSON has no Infinity or NaN (``json.dumps`` writes them by default, and strict readers then fail).
    In a mapping, ``{"min_distance": inf}`` becomes ``{"min_distance": null, "min_distance_reason":
    "..."}``; in a list a non-finite number becomes ``null`` alone.
    """
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            if isinstance(v, float) and not math.isfinite(v):
                out[k] = None
                why = _WHY_NOT_FINITE.get(str(k)) if v == math.inf else None
                out[f"{k}_reason"] = (
                    why or f"not a finite number ({'nan' if v != v else ('+inf' if v > 0 else '-inf')})"
                )
            else:
                out[k] = finite_json(v)
        return out
    if isinstance(obj, (list, tuple)):
        return [None if isinstance(v, float) and not math.isfinite(v) else finite_json(v) for v in obj]
    return obj


def dumps(obj, **kw) -> str:
    """``json.dumps`` of :func:`finite_json` with ``allow_nan=False``: the one JSON writer of the CLI."""
    import json

    return json.dumps(finite_json(obj), allow_nan=False, **kw)


def check_out_dir(path, flag="--out"):
    """Refuse an output directory that is an existing file, before any work is done."""
    p = FsPath(path)
    if p.exists() and not p.is_dir():
        raise FileFormatError(f"{flag}: {str(path)!r} exists and is not a directory")
    return p


#: Marks the temporary files of :mod:`toolkit.cli.staging` (``.NAME.cftc.XXXXXXXX``), which ``--overwrite`` removes.
TEMP_MARK = ".cftc."


class OutputDir:
    """An output directory that passed :func:`output_dir`; :meth:`clear` removes what the command wrote there."""

    def __init__(self, path, owned, overwrite, keep=False, flag="-o", command="?"):
        self.path, self.owned, self.overwrite = FsPath(path), tuple(owned), overwrite
        self.keep, self.flag, self.command = keep, flag, command

    def stale(self) -> list:
        """The files in the directory that the command writes (its ``owned`` patterns, and their temporary
        ``.NAME.cftc.*`` files that a killed process left behind)."""
        if not self.path.is_dir():
            return []
        pats = [*self.owned, *(f".{pat}{TEMP_MARK}*" for pat in self.owned)]
        return sorted({f for pat in pats for f in self.path.glob(pat) if f.is_file() or f.is_symlink()})

    def lock(self):
        """Hold an exclusive lock on the directory until the process ends or :meth:`unlock` (``flock``).

        Two commands writing one directory at once would lose a run or mix the files of two: the second
        is refused (exit 2) while the first holds the lock. The directory is created for the lock (and
        removed again by :meth:`unlock` when it is still empty); after the lock is taken the emptiness
        check of :func:`output_dir` is made again, since another process may have written in between.
        """
        import fcntl
        import os

        created = not self.path.exists()
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError:  # cannot be created (read-only, /proc): the write at the end says so with its file name
            self._created, self._fd = False, None
            return self
        self._created = created
        fd = os.open(self.path, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0) | getattr(os, "O_CLOEXEC", 0))
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise FileFormatError(
                f"{self.flag}: {str(self.path)!r} is being written by another cftc process (wait for it, or choose "
                "another directory)"
            ) from None
        self._fd = fd
        if not self.overwrite and not self.keep and any(self.path.iterdir()):
            self.unlock()
            raise FileFormatError(_not_empty(self.flag, self.path, self.command))
        return self

    def unlock(self):
        """Release the lock; a directory that :meth:`lock` created and nothing was written to is removed."""
        import os

        fd, self._fd = getattr(self, "_fd", None), None
        if fd is not None:
            os.close(fd)
        if getattr(self, "_created", False) and self.path.is_dir() and not any(self.path.iterdir()):
            self.path.rmdir()

    def __enter__(self):
        return self.lock()

    def __exit__(self, *exc):
        self.unlock()
        return False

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
        raise FileFormatError(_not_empty(flag, path, command))
    return OutputDir(p, owned, overwrite, keep=keep, flag=flag, command=command)


def _not_empty(flag, path, command) -> str:
    return (
        f"{flag}: {str(path)!r} is not empty (--overwrite replaces what `cftc {command}` writes there; "
        "or choose another directory)"
    )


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
#: ``phase`` is the label of the running phase and ``written`` the files committed so far (for Ctrl-C's message).
PROGRESS = {"quiet": False, "verbose": 0, "phase": None, "written": 0}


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
