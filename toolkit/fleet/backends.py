"""The backend of a fleet run: the NumPy loop (the reference) or the compiled kernel, and when each pays.

:func:`select` picks the function that runs an assembled loop, with ``loop.run``'s signature:
``numpy`` (:func:`toolkit.fleet.loop.sampled.run`), ``kernel`` (:func:`toolkit.fleet.kernel.driver.run`,
compiled if needed) or ``auto`` (the kernel when it is eligible and either already loaded, cached on disk
and the run is long enough to repay loading numba, or the run is long enough to repay a cold compile).
``$CFTC_BACKEND`` sets the default. :func:`campaign_backend` makes the same choice for a campaign of
runs of one setup. The harness receives the runner as an object and calls it: the loop's data and its
assembly sit below both the harness and the kernel, so neither imports the other.
"""

from __future__ import annotations

import importlib.util
import os

from toolkit.errors import ParameterError
from toolkit.fleet.kernel.cache import kernel_index_files
from toolkit.fleet.kernel.driver import STATE, warm
from toolkit.fleet.kernel.driver import run as kernel_run
from toolkit.fleet.kernel.eligible import eligibility
from toolkit.fleet.loop.sampled import run as numpy_run

__all__ = ["select", "campaign_backend", "BACKENDS"]

BACKENDS = ("auto", "numpy", "kernel")
# Costs used by ``auto`` [s]: the NumPy loop per sample and per robot-sample, loading numba and the cached
# kernel, and a cold compile (measured with `cftc bench fleet` on a loaded 2-core machine).
NUMPY_STEP_S, NUMPY_ROBOT_STEP_S = 1.6e-4, 6.0e-7
LOAD_S, COMPILE_S = 2.0, 60.0


def select(lp, K: int, recorders=(), backend: str | None = None):
    """``(runner, backend, reason)``: the function that runs the loop (``loop.run``'s signature) and why."""
    backend = backend or os.environ.get("CFTC_BACKEND", "auto") or "auto"
    if backend not in BACKENDS:
        raise ParameterError(f"backend: must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if backend == "numpy":
        return numpy_run, "numpy", "requested"
    ok, why = eligibility(lp, recorders)
    if not ok:
        return numpy_run, "numpy", why
    if importlib.util.find_spec("numba") is None:
        return numpy_run, "numpy", "numba is not installed"
    if backend == "kernel":
        return _loaded(kernel_run, "requested")
    est = K * (NUMPY_STEP_S + NUMPY_ROBOT_STEP_S * lp.n)
    # The choice depends on the run and on whether a compiled kernel exists, never on what this process ran
    # before: a short run (the paper's experiments, `cftc reproduce`) is always the NumPy loop, bit for bit.
    if est <= LOAD_S:
        return numpy_run, "numpy", f"short run: NumPy loop estimated {est:.2f} s, the kernel would not repay loading"
    if STATE["loaded"] or kernel_index_files():
        return _loaded(kernel_run, f"eligible, NumPy loop estimated {est:.1f} s", fallback=True)
    if est > COMPILE_S:
        return _loaded(
            kernel_run, f"eligible, NumPy loop estimated {est:.0f} s: compiled the kernel (once, cached)", True
        )
    return (
        numpy_run,
        "numpy",
        (
            f"kernel not compiled yet: a cold compile (~{COMPILE_S:g} s) would not repay this run (NumPy loop "
            f"estimated {est:.1f} s); `cftc simulate --backend kernel` compiles it once into the cache"
        ),
    )


def _loaded(runner, reason, fallback=False):
    """``(runner, "kernel", reason)`` once the kernel is loaded; with ``fallback``, the NumPy loop if it cannot be."""
    if not STATE["loaded"]:
        try:
            warm()
        except Exception as exc:  # noqa: BLE001 - auto never fails a run because the compiler did
            if not fallback:
                raise
            return numpy_run, "numpy", f"the kernel could not be loaded ({type(exc).__name__}: {exc})"[:300]
    return runner, "kernel", reason


_CAMPAIGNS: dict = {}


def campaign_backend(key, setup, runs) -> bool:
    """Whether a campaign of ``runs`` runs of ``setup`` runs on the batched kernel (cached per ``key``).

    ``runs`` is a count or a callable returning it (called once per campaign).

    ``$CFTC_BACKEND``: ``kernel`` always (when eligible), ``numpy`` never; ``auto``: when the campaign's NumPy
    loop would take longer than a cold compile (so the built-in studies of ``cftc reproduce`` keep their bytes).
    """
    backend = os.environ.get("CFTC_BACKEND", "auto") or "auto"
    key = (key, backend)
    hit = _CAMPAIGNS.get(key)
    if hit is not None:
        return hit
    if backend == "numpy":
        return False
    runs = runs() if callable(runs) else int(runs)
    T = float(setup.sample_time)
    K = int(round(setup.duration / T)) if T > 0 else 0
    est = runs * K * (NUMPY_STEP_S + NUMPY_ROBOT_STEP_S * setup.references.n)
    use = backend == "kernel" or (backend == "auto" and est > COMPILE_S)
    if len(_CAMPAIGNS) > 64:
        _CAMPAIGNS.clear()
    _CAMPAIGNS[key] = use
    return use
