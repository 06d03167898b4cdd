"""The compiled fleet kernel (numba): the loop's stages on packed arrays, for the configurations it supports.

:func:`~toolkit.fleet.kernel.eligible.eligibility` says whether the kernel runs a loop exactly as the NumPy
loop would; :func:`~toolkit.fleet.kernel.driver.run` runs it there (same arguments and returns as the NumPy
loop's ``run``), :func:`~toolkit.fleet.kernel.driver.warm` loads or compiles it once, and
:func:`~toolkit.fleet.kernel.batched.simulate_many` advances many fleets of one setup at once. The numba
functions (``step``, ``many``, ``formulas``, ``trig``, ``pairs``, ``grid``, ``summary``) are imported only
when a run needs them, after :mod:`~toolkit.fleet.kernel.cache` has chosen where numba caches them.
"""

from toolkit.faces import lazy_exports

__all__ = ["eligibility", "run", "warm", "compiled_state", "simulate_many", "RunSummary", "kernel_batch_reason"]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "RunSummary": "toolkit.fleet.kernel.batched",
        "kernel_batch_reason": "toolkit.fleet.kernel.batched",
        "simulate_many": "toolkit.fleet.kernel.batched",
        "compiled_state": "toolkit.fleet.kernel.driver",
        "run": "toolkit.fleet.kernel.driver",
        "warm": "toolkit.fleet.kernel.driver",
        "eligibility": "toolkit.fleet.kernel.eligible",
    },
)
