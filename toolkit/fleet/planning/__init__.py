"""The planned mode (beyond the paper): a schedule of the reference clocks computed before the run.

:func:`~toolkit.fleet.planning.planned.plan` finds the conflict zones of the paths
(:mod:`~toolkit.fleet.planning.zones`), orders the robots through each (:mod:`~toolkit.fleet.planning.ordering`,
:mod:`~toolkit.fleet.planning.precedence`) and turns the order into a table of clock rates
(:mod:`~toolkit.fleet.planning.clock`) that the loop reads in place of the feedback penalty, so that the
coordinated references are fixed, and Theorem 1's hypotheses checked on them, before the fleet moves.
"""

from toolkit.faces import lazy_exports

__all__ = ["plan", "Plan", "ZoneDecision", "ConflictZone", "conflict_zones", "improve_order", "planned_clock_rates"]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "planned_clock_rates": "toolkit.fleet.planning.clock",
        "improve_order": "toolkit.fleet.planning.ordering",
        "Plan": "toolkit.fleet.planning.planned",
        "ZoneDecision": "toolkit.fleet.planning.planned",
        "plan": "toolkit.fleet.planning.planned",
        "ConflictZone": "toolkit.fleet.planning.zones",
        "conflict_zones": "toolkit.fleet.planning.zones",
    },
)
