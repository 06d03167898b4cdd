"""The cost of a run from its sizes alone: memory and time estimates and the limits they are held to.

Checked before anything is allocated: by :func:`toolkit.scenarios.schema.scenario_from_dict` as soon as a
scenario's robot count, duration and sample time are known (before a profile is planned), and by the
commands of :mod:`toolkit.cli` for their overrides (``--duration``, ``--grid``, ``--sample-time``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from toolkit.errors import ParameterError

__all__ = [
    "RunEstimate",
    "estimate_run",
    "estimate_scenario",
    "check_budget",
    "memory_limit_bytes",
    "TIME_LIMIT_S",
    "MAX_MAGNITUDE",
]

#: Largest magnitude of any number of a scenario (lengths [m], times [s], gains): beyond it products of two
#: such numbers in the loop and the checks overflow float64's 1.8e308 or keep no significant digit.
MAX_MAGNITUDE = 1e9
#: Longest run a command accepts [s] of estimated wall time.
TIME_LIMIT_S = 6 * 3600.0
# Bytes per robot and sample: 9 recorded float64 series, the desired-reference check's 6 arrays, and the
# timeseries CSV text (about 150 characters a row, as Python strings before they are joined and encoded).
_BYTES_PER_ROBOT_SAMPLE = 9 * 8 + 6 * 8 + 2 * 150
_BYTES_PER_PAIR_SAMPLE = 8 + 2 * 12
# Robot-samples per second of the loop with full recording and CSV output, measured on a 2-core machine at
# small n (the slowest regime, about 1e5/s): the estimate errs towards refusing.
_ROBOT_SAMPLES_PER_S = 1.0e5


def memory_limit_bytes() -> int:
    """Memory a single command may plan to use: ``CFTC_MEMORY_LIMIT_GIB`` or half the physical memory."""
    env = os.environ.get("CFTC_MEMORY_LIMIT_GIB")
    if env:
        try:
            return int(float(env) * 2**30)
        except ValueError:
            raise ParameterError(f"CFTC_MEMORY_LIMIT_GIB: must be a number, got {env!r}") from None
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2)
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 8 * 2**30


def _gib(b: float) -> str:
    return f"{b / 2**30:.3g} GiB" if b >= 2**28 else f"{b / 2**20:.3g} MiB"


def _duration(s: float) -> str:
    if s >= 86400:
        return f"{s / 86400:.3g} days"
    return f"{s / 3600:.3g} h" if s >= 3600 else f"{s:.3g} s"


# Profiles planned per second when a scenario is loaded (measured: 100 000 robots in about 150 s).
_PROFILES_PER_S = 600.0


@dataclass(frozen=True)
class RunEstimate:
    """What a run will cost, from its sizes alone (before anything is allocated)."""

    what: str
    samples: float
    robots: int
    bytes: float
    seconds: float

    def describe(self) -> str:
        return (
            f"{self.what} needs about {_gib(self.bytes)} of memory and {_duration(self.seconds)} "
            f"({self.samples:.3g} samples x {self.robots} robots)"
        )


def estimate_run(n: int, duration: float, sample_time: float, what: str = "the run", pairs: bool | None = None):
    """Memory and time of a fleet run of ``n`` robots over ``duration`` [s] sampled every ``sample_time`` [s]."""
    K = duration / sample_time + 1.0
    pairs = n <= 32 if pairs is None else pairs
    per = n * _BYTES_PER_ROBOT_SAMPLE + (n * (n - 1) / 2 * _BYTES_PER_PAIR_SAMPLE if pairs else 0.0)
    return RunEstimate(what, K, n, K * per, K * n / _ROBOT_SAMPLES_PER_S)


def estimate_scenario(n: int, duration: float, sample_time: float, what: str) -> RunEstimate:
    """:func:`estimate_run` of a scenario's run plus the planning of its ``n`` profiles when it is loaded."""
    from dataclasses import replace

    est = estimate_run(n, duration, sample_time, what=what)
    return replace(est, seconds=est.seconds + n / _PROFILES_PER_S)


def check_budget(est: RunEstimate, flag: str, limit_bytes: int | None = None, limit_s: float = TIME_LIMIT_S):
    """Raise naming ``flag`` when the estimate exceeds the memory or the time limit."""
    limit_bytes = memory_limit_bytes() if limit_bytes is None else limit_bytes
    if not math.isfinite(est.bytes) or est.bytes > limit_bytes:
        raise ParameterError(
            f"{flag}: {est.describe()}, more than the memory limit of {_gib(limit_bytes)} "
            "(set CFTC_MEMORY_LIMIT_GIB to change it)"
        )
    if est.seconds > limit_s:
        raise ParameterError(f"{flag}: {est.describe()}, longer than the limit of {_duration(limit_s)}")
