"""The fleet: references, coordination and the sampled-data loop, vectorised over robots.

:mod:`~toolkit.fleet.references` packs every robot's path and profile for vectorised lookup, and
:mod:`~toolkit.fleet.assumptions` checks Theorem 1's hypotheses on them before a run (the harness
refuses to run on a violation) and online; :mod:`~toolkit.fleet.coordination` (distances (29),
priorities, penalties (30)-(31)) and :mod:`~toolkit.fleet.planned` (the planned mode) coordinate
them; :mod:`~toolkit.fleet.loop` is the one loop, a ``FleetState`` and a pure ``step()`` whose
stages (sensing, actuation, faults, collisions, recorders) plug in; :mod:`~toolkit.fleet.harness`
turns a ``FleetSetup`` into a ``FleetResult``. The batched and compiled loops serve campaigns and
single robots.
"""
