"""Checks shared by the frozen parameter objects; errors name the field and value.

Gains may be SymPy symbols (the derivations run the law with symbolic gains):
a symbol is accepted where it is *declared* positive (``is_positive``), so the
same validation guards numbers and symbols.
"""

from __future__ import annotations

import math

from toolkit.errors import ParameterError, fmt

__all__ = ["positive", "nonnegative", "finite", "is_symbolic"]


def is_symbolic(value) -> bool:
    """True for a SymPy expression (duck-typed, so SymPy need not be imported)."""
    return hasattr(value, "free_symbols") and hasattr(value, "is_positive")


def _number(field: str, value, error=ParameterError) -> float:
    if isinstance(value, (bool, str)):
        raise error(f"{field}: must be a number, got {fmt(value)}")
    try:
        x = float(value)
    except OverflowError:  # an integer beyond 1.8e308
        raise error(f"{field}: must be finite, got {fmt(value)}") from None
    except (TypeError, ValueError):
        raise error(f"{field}: must be a number, got {fmt(value)}") from None
    if not math.isfinite(x):
        raise error(f"{field}: must be finite, got {fmt(value)}")
    return x


def finite(field: str, value, error=ParameterError):
    """Return ``value`` as a float when finite; raise naming ``field`` otherwise."""
    if is_symbolic(value):
        if value.is_real is False:
            raise error(f"{field}: must be real, got {value}")
        return value
    return _number(field, value, error)


def positive(field: str, value, error=ParameterError):
    """Return ``value`` when strictly positive (a float, or a positive SymPy symbol)."""
    if is_symbolic(value):
        if value.is_positive is not True:
            raise error(f"{field}: must be > 0 (declare the symbol positive), got {value}")
        return value
    x = _number(field, value, error)
    if not x > 0:
        raise error(f"{field}: must be > 0, got {fmt(value)}")
    return x


def nonnegative(field: str, value, error=ParameterError):
    """Return ``value`` when >= 0 (a float, or a nonnegative SymPy symbol)."""
    if is_symbolic(value):
        if value.is_nonnegative is not True:
            raise error(f"{field}: must be >= 0 (declare the symbol nonnegative), got {value}")
        return value
    x = _number(field, value, error)
    if not x >= 0:
        raise error(f"{field}: must be >= 0, got {fmt(value)}")
    return x
