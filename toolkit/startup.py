"""A Ctrl-C that lands while the toolkit's modules are being imported: held, then raised once they are.

CPython runs callbacks of its import locks while modules load; a ``KeyboardInterrupt`` raised inside one is
"ignored" (a traceback on stderr, then the interrupt is lost and the command goes on as if nothing happened).
:func:`sigint_deferred` holds a SIGINT for the duration of the toolkit's own import and raises it after, in
ordinary code, so an interrupt during start-up always stops the command. It changes nothing when SIGINT is not
Python's default handler (an embedding application, a notebook, a thread other than the main one).
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading

__all__ = ["interrupt_raised", "sigint_deferred", "sigint_outside_imports"]

#: KeyboardInterrupts the handler of :func:`sigint_outside_imports` has raised in its current block.
_RAISED = [0]


def interrupt_raised() -> bool:
    """Whether a Ctrl-C raised ``KeyboardInterrupt`` inside the current :func:`sigint_outside_imports` block.

    C extensions that call back into Python may report a ``KeyboardInterrupt`` raised inside them as another
    error (matplotlib's pybind11 converters: ``TypeError: affine_transform(): incompatible function arguments``,
    ``ValueError: Invalid bounding box``). A command that ends in an error after a Ctrl-C was interrupted, not
    broken: its entry point asks this before it calls the error internal.
    """
    return _RAISED[0] > 0


def _default_handler():
    """Python's default SIGINT handler when it is the one installed and this is the main thread, else None."""
    if threading.current_thread() is not threading.main_thread():
        return None
    previous = signal.getsignal(signal.SIGINT)
    return previous if previous is signal.default_int_handler else None


@contextlib.contextmanager
def sigint_deferred():
    """Hold SIGINT inside the ``with`` block and raise ``KeyboardInterrupt`` at its end if one came.

    Yields
    ------
    None

    Raises
    ------
    KeyboardInterrupt
        At the end of the block, when a SIGINT arrived inside it.
    """
    previous = _default_handler()
    if previous is None:
        yield
        return
    held = []
    signal.signal(signal.SIGINT, lambda signum, frame: held.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if held:
        raise KeyboardInterrupt


def _in_import(frame) -> bool:
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


@contextlib.contextmanager
def sigint_outside_imports(retry_s: float = 0.05):
    """Inside the block, a SIGINT that lands in the import machinery is sent again ``retry_s`` later.

    A command imports modules lazily (CasADi, SciPy, Matplotlib on first use); a ``KeyboardInterrupt`` raised in
    an import lock's callback would be lost (see the module's docstring). Elsewhere the handler raises
    ``KeyboardInterrupt`` as Python's default one does. Nothing changes when SIGINT is not the default handler or
    the thread is not the main one.

    Parameters
    ----------
    retry_s : float
        Delay before the signal is sent again [s].

    Yields
    ------
    None
    """
    previous = _default_handler()
    if previous is None:
        yield
        return

    def handler(signum, frame):
        if _in_import(frame):
            timer = threading.Timer(retry_s, os.kill, (os.getpid(), signal.SIGINT))
            timer.daemon = True
            timer.start()
            return
        _RAISED[0] += 1
        raise KeyboardInterrupt

    _RAISED[0] = 0
    signal.signal(signal.SIGINT, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _RAISED[0] = 0  # outside the block (a library call after cftc's main) no interrupt is counted
