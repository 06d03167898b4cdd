"""Progress of long work on stderr: a bar per phase on a terminal, each phase's duration with ``-v``.

One switchboard for every command (:func:`configure` is called once by ``cftc``'s ``main``):

- on a TTY, :func:`phase` shows a spinner or bar for work that takes a while (tqdm when installed, a
  one-line fallback otherwise); ``--quiet`` or a stderr that is not a TTY shows nothing;
- with ``-v`` each phase logs ``cftc: <label>: 12.3 s`` when it ends, TTY or not (and even with
  ``--quiet``, which silences the bars only).

Usage, in any command::

    from toolkit.cli.progress import phase

    with phase("pre-run check"):
        ...
    with phase("campaign gamma-noise", total=40) as bar:
        for rows in batches:
            bar.update(len(rows))
"""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager

from toolkit.cli.common import PROGRESS as _STATE

__all__ = ["configure", "phase", "enabled", "Phase"]


def configure(quiet: bool = False, verbose: int = 0) -> None:
    """Set the switches from the command line (``--quiet``, ``-v``)."""
    _STATE["quiet"], _STATE["verbose"] = bool(quiet), int(verbose)


def enabled(stream=None) -> bool:
    """Whether bars are shown: not ``--quiet`` and the stream (stderr) is a terminal."""
    stream = sys.stderr if stream is None else stream
    try:
        tty = stream.isatty()
    except (AttributeError, ValueError):
        tty = False
    return tty and not _STATE["quiet"]


class Phase:
    """A running phase: ``update(n)`` advances its bar, ``set_total(n)`` sizes it once known."""

    def __init__(self, label: str, total: int | None, stream):
        self.label, self.total, self.done, self._stream = label, total, 0, stream
        self.t0 = time.perf_counter()
        self._bar, self._fallback = None, False
        self._last = 0.0
        if enabled(stream):
            try:
                from tqdm import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self._bar = tqdm(total=total, desc=label, file=stream, leave=False, dynamic_ncols=True)
            else:
                self._fallback = True
                self._draw()

    def set_total(self, total: int) -> None:
        self.total = total
        if self._bar is not None:
            self._bar.total = total
            self._bar.refresh()

    def update(self, n: int = 1) -> None:
        self.done += n
        if self._fallback:
            now = time.perf_counter()
            if now - self._last >= 0.2 or (self.total and self.done >= self.total):
                self._draw()
        elif self._bar is not None:
            self._bar.update(n)

    def _draw(self) -> None:
        self._last = time.perf_counter()
        el = self._last - self.t0
        if self.total:
            frac = min(self.done / self.total, 1.0)
            text = f"\r{self.label} [{'#' * int(30 * frac):<30}] {self.done}/{self.total} {el:.0f} s "
        else:
            text = f"\r{self.label} ... {el:.0f} s "
        print(text, end="", file=self._stream, flush=True)

    def close(self) -> float:
        seconds = time.perf_counter() - self.t0
        if self._fallback:
            print("\r\033[K", end="", file=self._stream, flush=True)
        elif self._bar is not None:
            self._bar.close()
        if _STATE["verbose"]:
            print(f"cftc: {self.label}: {seconds:.2f} s", file=self._stream, flush=True)
        return seconds


@contextmanager
def phase(label: str, total: int | None = None, stream=None):
    """A phase of a command's work: a bar on a TTY (unless ``--quiet``), its duration logged with ``-v``."""
    p = Phase(label, total, sys.stderr if stream is None else stream)
    outer = _STATE.get("phase")
    _STATE["phase"] = label  # what `cftc: interrupted during ...` names on Ctrl-C
    try:
        yield p
    except KeyboardInterrupt:
        p.close()
        raise  # the phase stays named for the message
    else:
        p.close()
    _STATE["phase"] = outer
