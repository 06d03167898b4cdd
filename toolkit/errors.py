"""Errors of the toolkit: one root, a few subclasses, messages that name the field.

Every error raised for bad input derives from :class:`ToolkitError`. The CLI
turns any of them into one line on stderr and exit code 2, never a traceback.
Messages follow one shape, ``<field>: <what is wrong>, got <value>``, so that
a user can find the offending entry in a file or a call.
"""

from __future__ import annotations

import reprlib

__all__ = [
    "ToolkitError",
    "ParameterError",
    "PathError",
    "ScenarioError",
    "InfeasibleError",
    "FileFormatError",
    "fmt",
    "ECHO_CHARS",
]


class ToolkitError(Exception):
    """Root of every error the toolkit raises on purpose."""


class ParameterError(ToolkitError, ValueError):
    """A gain, limit or option is outside its admissible set."""


class PathError(ToolkitError, ValueError):
    """A path description is malformed (segment, length, radius, angle)."""


class ScenarioError(ToolkitError, ValueError):
    """A scenario file or object is malformed; the message names the field path."""


class InfeasibleError(ToolkitError):
    """A request that no admissible solution satisfies.

    Parameters
    ----------
    message : str
        One line naming the cause.
    s : float, optional
        Arc length [m] where the infeasibility happens, when it has a place.
    """

    def __init__(self, message: str, s: float | None = None):
        super().__init__(message)
        self.s = s


class FileFormatError(ToolkitError, ValueError):
    """A file cannot be read or parsed (missing, not YAML/JSON, wrong top level)."""


class _Short(reprlib.Repr):
    """``reprlib`` limits for values echoed in messages: a value is cut while it is formatted, never built whole.

    A YAML alias bomb (a few hundred bytes that expand to 10^9 items), a recursive list or a whole file read
    as one string costs at most a few thousand items and :data:`ECHO_CHARS` characters here.
    """

    def __init__(self):
        super().__init__()
        self.maxlevel, self.maxlist, self.maxtuple, self.maxdict, self.maxset = 3, 8, 8, 6, 6
        self.maxfrozenset, self.maxdeque, self.maxarray = 6, 6, 6
        self.maxstring, self.maxother, self.maxlong = ECHO_CHARS, ECHO_CHARS, 40

    def repr_float(self, x, level):
        return repr(x)  # never cut a number: 0.30000000000000004 is the point of the message

    def repr_int(self, x, level):
        if x.bit_length() > 1000:  # str() of a 5000-digit int raises (sys.int_info.str_digits_check_threshold)
            return f"<an integer of {x.bit_length()} bits>"
        return super().repr_int(x, level)

    def repr_str(self, x, level):
        return repr(x) if len(x) <= self.maxstring else repr(x[: self.maxstring - 3]) + "..."

    def repr_instance(self, x, level):
        try:
            text = type(x).__repr__(x) if type(x).__repr__ is not object.__repr__ else f"<{type(x).__name__}>"
        except Exception:  # noqa: BLE001 - a value that cannot even be shown
            return f"<{type(x).__name__}>"
        return text if len(text) <= self.maxother else text[: self.maxother - 3] + "..."


#: Longest echo of one value in a message [characters] (strings and other scalars are cut to this).
ECHO_CHARS = 80
_SHORT = _Short()


def fmt(value) -> str:
    """Format a value for an error message: short, unambiguous, no numpy noise, bounded in time and size.

    Strings are quoted, numbers shown in full, containers as Python writes them, all cut ``reprlib``-style
    *while* they are formatted (at most 3 levels, 8 items a list, :data:`ECHO_CHARS` characters a string),
    so a huge or recursive value never costs more than a short message.
    """
    try:
        import numpy as np

        if isinstance(value, np.generic):
            value = value.item()
    except ImportError:  # pragma: no cover
        pass
    text = _SHORT.repr(value)  # at most 8**3 items of ECHO_CHARS: bounded before it is cut to two echoes
    return text if len(text) <= 2 * ECHO_CHARS else text[: 2 * ECHO_CHARS - 3] + "..."
