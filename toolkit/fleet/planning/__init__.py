"""The planned mode (beyond the paper): a schedule of the reference clocks computed before the run.

:func:`~toolkit.fleet.planning.planned.plan` finds the conflict zones of the paths
(:mod:`~toolkit.fleet.planning.zones`), orders the robots through each (:mod:`~toolkit.fleet.planning.ordering`,
:mod:`~toolkit.fleet.planning.precedence`) and turns the order into a table of clock rates
(:mod:`~toolkit.fleet.planning.clock`) that the loop reads in place of the feedback penalty, so that the
coordinated references are fixed, and Theorem 1's hypotheses checked on them, before the fleet moves.
"""

from toolkit.fleet.planning.clock import planned_clock_rates
from toolkit.fleet.planning.ordering import improve_order
from toolkit.fleet.planning.planned import Plan, ZoneDecision, plan
from toolkit.fleet.planning.zones import ConflictZone, conflict_zones

__all__ = ["plan", "Plan", "ZoneDecision", "ConflictZone", "conflict_zones", "improve_order", "planned_clock_rates"]
