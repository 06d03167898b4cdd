"""A scenario's run with the CLI's progress bar, and its metrics document, shared by ``simulate`` and
``reproduce`` (the checks before a run are :mod:`toolkit.verify.check`)."""

from __future__ import annotations

from toolkit.cli.common import _progress
from toolkit.errors import ParameterError

__all__ = []


def _run(sc, coordination=None, duration=None, stop=False, label="run"):
    from toolkit.fleet import simulate

    over = {}
    if duration is not None:
        if not duration > 0:
            raise ParameterError(f"--duration: must be > 0, got {duration}")
        over["duration"] = duration
    if stop:
        over["stop_on_collision"] = True
    return simulate(sc.setup(coordination=coordination, **over), progress=_progress(label))


def _metrics(sc, res, desired) -> dict:
    m = res.metrics()
    m["scenario"] = sc.name
    m["theorem1_desired"] = desired.to_dict()
    m["limits"] = {
        "v_max": float(sc.controller.v_max),
        "omega_max": float(sc.controller.omega_max),
        "diameter": sc.diameter,
        "gamma": sc.gamma,
        "sample_time": sc.sample_time,
    }
    m["stats"] = {k: v for k, v in m["stats"].items() if "second" not in k and "per_s" not in k}  # deterministic
    return m
