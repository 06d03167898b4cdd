"""Atomic output of ``cftc``: files are staged in memory and moved into place only when all succeeded.

A failure part-way leaves no file and no empty directory behind.
"""

from __future__ import annotations

import io
import os
import tempfile
from pathlib import Path as FsPath

from toolkit.errors import FileFormatError

__all__ = ["Staging"]

_UMASK = os.umask(0)
os.umask(_UMASK)


class Staging:
    """Collect output files and move them into place only when everything succeeded."""

    def __init__(self):
        self.files: dict[FsPath, bytes] = {}

    def add(self, path, data):
        self.files[FsPath(path)] = data.encode() if isinstance(data, str) else data

    def add_figure(self, path, fig):
        buf = io.BytesIO()
        fmt = FsPath(path).suffix.lstrip(".") or "png"
        meta = (
            {"Software": None}
            if fmt == "png"
            else ({"Creator": None, "Producer": None, "CreationDate": None} if fmt == "pdf" else None)
        )
        fig.savefig(buf, format=fmt, metadata=meta)
        import matplotlib.pyplot as plt

        plt.close(fig)
        self.add(path, buf.getvalue())

    def commit(self):
        done, made = [], []
        path = None
        try:
            for path, data in self.files.items():
                missing = [d for d in (path.parent, *path.parent.parents) if not d.exists()]
                for d in reversed(missing):  # remember what we create, to remove it if a later write fails
                    d.mkdir()
                    made.append(d)
                fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
                with os.fdopen(fd, "wb") as fh:
                    fh.write(data)
                os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; outputs are ordinary files
                done.append((tmp, path))
            for tmp, path in done:
                os.replace(tmp, path)
        except OSError as exc:
            for tmp, _ in done:
                if os.path.exists(tmp):
                    os.unlink(tmp)
            for d in reversed(made):  # no empty directories left behind
                try:
                    d.rmdir()
                except OSError:
                    pass
            raise FileFormatError(f"{path or exc.filename or 'output'}: cannot write ({exc.strerror})") from None


def _commit_uninterrupted(stage):
    """Move the staged files into place with Ctrl-C deferred, so a directory is never half-written."""
    import signal

    caught = []
    try:
        old = signal.signal(signal.SIGINT, lambda *a: caught.append(a))
    except ValueError:  # not the main thread: no signals to defer
        stage.commit()
        return
    try:
        stage.commit()
    finally:
        signal.signal(signal.SIGINT, old)
    if caught:
        raise KeyboardInterrupt
