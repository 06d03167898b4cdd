"""A scenario's pre-run checks and runs, shared by ``check``, ``simulate`` and ``reproduce``."""

from __future__ import annotations

from toolkit.cli.common import _progress
from toolkit.errors import ParameterError

__all__ = []


def _check(scenario):
    from toolkit.fleet.assumptions import check_desired_references

    return check_desired_references(
        scenario.references(), scenario.controller, scenario.sample_time, scenario.duration, scenario.a_ref_max
    )


def _print_check(rep, out):
    out(f"Theorem 1 hypotheses on the {rep.label}: {'HOLD' if rep.holds else 'BROKEN'}")
    for r in rep.robots:
        out(
            f"  robot {r.robot}: max|v_ref| {r.max_abs_v_ref:.4g} m/s, max|omega_ref| {r.max_abs_omega_ref:.4g} rad/s, "
            f"min k_x {r.min_k_x:.4g}, min k_theta {r.min_k_theta:.4g}, Lipschitz(v_ref) {r.lipschitz_v_ref:.3g} m/s^2"
        )
        for c in r.intervals:
            out(f"      {c.describe()}")
        for v in r.violations:
            out(f"    VIOLATION {v}")


def _safety(sc):
    from toolkit.verify.safety import analyse

    return analyse(sc.setup(), sc.method)


def _fault_check(sc, saf=None):
    """The guarantees the scenario's faults and models void; with ``saf`` (a planned analysis) on the planned timing."""
    from toolkit.fleet.stages.faults import scenario_consequences

    planned = saf is not None and saf.plan is not None
    return scenario_consequences(sc, saf.dry if planned else None)


def _print_faults(cons, out):
    if cons:
        out("Guarantees voided by the scenario's sensing, actuation and faults (predicted from the references):")
        for c in cons:
            out(f"  {c.describe()}")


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
