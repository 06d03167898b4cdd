"""Errors of the toolkit: one root, a few subclasses, messages that name the field.

Every error raised for bad input derives from :class:`ToolkitError`. The CLI
turns any of them into one line on stderr and exit code 2, never a traceback.
Messages follow one shape, ``<field>: <what is wrong>, got <value>``, so that
a user can find the offending entry in a file or a call.
"""

from __future__ import annotations

__all__ = [
    "ToolkitError",
    "ParameterError",
    "PathError",
    "ScenarioError",
    "InfeasibleError",
    "FileFormatError",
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


def fmt(value) -> str:
    """Format a value for an error message: short, unambiguous, no numpy noise."""
    try:
        import numpy as np

        if isinstance(value, np.generic):
            value = value.item()
    except ImportError:  # pragma: no cover
        pass
    if isinstance(value, float):
        return repr(value)
    return repr(value) if isinstance(value, str) else str(value)
