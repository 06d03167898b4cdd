"""Atomic output of ``cftc``: files are staged in memory and moved into place only when all succeeded.

A failure part-way leaves no file, no temporary file and no empty directory behind. An existing target
that is not a regular file (a device, a FIFO) is written in place or refused, never replaced.
"""

from __future__ import annotations

import contextlib
import errno
import io
import os
import stat
import tempfile
from pathlib import Path as FsPath

from toolkit.cli.common import PROGRESS, TEMP_MARK
from toolkit.errors import FileFormatError

__all__ = ["Staging", "TEMP_MARK"]

_UMASK = os.umask(0)
os.umask(_UMASK)


class Staging:
    """Collect output files and move them into place only when everything succeeded."""

    def __init__(self):
        self.files: dict[FsPath, bytes] = {}

    def add(self, path, data):
        self.files[FsPath(path)] = data.encode() if isinstance(data, str) else data

    def add_figure(self, path, fig, run_id=None):
        buf = io.BytesIO()
        fmt = FsPath(path).suffix.lstrip(".") or "png"
        meta = (
            {"Software": None}
            if fmt == "png"
            else ({"Creator": None, "Producer": None, "CreationDate": None} if fmt == "pdf" else None)
        )
        if run_id is not None and fmt in ("png", "pdf"):
            meta["Subject" if fmt == "pdf" else "run_id"] = f"cftc run {run_id}" if fmt == "pdf" else run_id
        import matplotlib.pyplot as plt

        try:
            with deferred_sigint():  # rendered whole; a Ctrl-C during it is raised after, as itself
                fig.savefig(buf, format=fmt, metadata=meta)
        finally:
            plt.close(fig)
        self.add(path, buf.getvalue())

    def commit(self):
        """Write every staged file, or none of them.

        A regular file (or a new name) is written to a hidden temporary file ``.NAME.cftc.XXXX`` beside it
        and renamed over it at the end, so a reader sees the old or the new file, never half of one. A target
        that exists and is not a regular file is never replaced: a character device (``/dev/null``,
        ``/dev/stdout`` on a terminal) or a FIFO with a reader is written directly, first (a failure there
        leaves nothing else behind); a FIFO without a reader, a socket or a directory is refused. Any failure
        (a full disk, a permission) removes every temporary file and every directory this call created.
        """
        temps, made, done, direct = [], [], [], []
        path = None
        try:
            for path, data in self.files.items():
                kind = _kind(path)
                if kind is not None:
                    direct.append((path, data, kind))
                    continue
                missing = [d for d in (path.parent, *path.parent.parents) if not d.exists()]
                for d in reversed(missing):  # remember what we create, to remove it if a later write fails
                    d.mkdir()
                    made.append(d)
                fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}{TEMP_MARK}")
                temps.append(tmp)  # before the first byte: a write that fails (ENOSPC) must not leave it
                with os.fdopen(fd, "wb") as fh:
                    fh.write(data)
                os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; outputs are ordinary files
                done.append((tmp, path))
            for path, data, kind in direct:
                _write_direct(path, data, kind)
            for tmp, path in done:
                os.replace(tmp, path)
            PROGRESS["written"] += len(self.files)
        except (OSError, FileFormatError) as exc:
            for tmp in temps:
                if os.path.exists(tmp):
                    os.unlink(tmp)
            for d in reversed(made):  # no empty directories left behind
                try:
                    d.rmdir()
                except OSError:
                    pass
            if isinstance(exc, FileFormatError):
                raise
            raise FileFormatError(f"{path or exc.filename or 'output'}: cannot write ({exc.strerror})") from None


def _kind(path):
    """None for a regular file or a new name; else what the existing target is (``"fifo"``, ``"device"``)."""
    try:
        st = os.stat(path)  # follows a symbolic link: its target is what would be written
    except FileNotFoundError:
        return None
    except OSError:
        return None  # the write reports it
    if stat.S_ISREG(st.st_mode):
        return None
    if stat.S_ISDIR(st.st_mode):
        raise FileFormatError(f"{path}: is a directory, expected a file")
    if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode):
        return "device"
    if stat.S_ISFIFO(st.st_mode):
        return "fifo"
    raise FileFormatError(f"{path}: exists and is not a regular file (a socket?): not replaced")


def _write_direct(path, data: bytes, kind: str):
    """Write into an existing device or FIFO in place (never replace it); a FIFO needs a reader now."""
    import fcntl

    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        if exc.errno == errno.ENXIO:  # a FIFO nobody reads: writing would block for good
            raise FileFormatError(f"{path}: a FIFO with no reader: not written") from None
        raise
    try:
        fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) & ~os.O_NONBLOCK)
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
    finally:
        os.close(fd)


@contextlib.contextmanager
def deferred_sigint():
    """Ctrl-C waits until the block is done, then raises KeyboardInterrupt: the block runs whole or not at all.

    Yields the list of the signals caught so far (empty while none): a long block may look at it between its
    steps and raise KeyboardInterrupt itself, in Python, where nothing turns it into another error.

    Used where an interrupt inside would leave half a thing (a row, a directory) or be turned into another error by
    C code that calls back into Python (matplotlib's renderer reports a KeyboardInterrupt raised in its converters as
    ``ValueError: Invalid bounding box``: an internal error, exit 3, for a Ctrl-C).
    """
    import signal

    caught = []
    try:
        old = signal.signal(signal.SIGINT, lambda *a: caught.append(a))
    except ValueError:  # not the main thread: no signals to defer
        yield caught
        return
    try:
        yield caught
    finally:
        signal.signal(signal.SIGINT, old)
    if caught:
        raise KeyboardInterrupt


def _commit_uninterrupted(stage):
    """Move the staged files into place with Ctrl-C deferred, so a directory is never half-written."""
    with deferred_sigint():
        stage.commit()
