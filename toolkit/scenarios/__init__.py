"""Scenario files of fleets: the strict schema, validation with field paths, the built-in scenarios.

The entry of the pipeline for a design: :mod:`~toolkit.scenarios.schema` turns a YAML file (or a
mapping) into a validated scenario (robots with paths, profiles and initial poses, the controller,
coordination, sensing, actuation and faults); every error names the file, the field path and the
value. :mod:`~toolkit.scenarios.keys` holds every key of the file formats once (the validators' allowed
keys), and :mod:`~toolkit.scenarios.formats` generates ``cftc schema``'s annotated examples and JSON
Schemas from it. The built-in scenarios (``paper-exp1``, ``paper-exp2``, ``crossroad6``,
``warehouse-turns``) and campaign files ship as package data.
"""

from toolkit.faces import lazy_exports

__all__ = [
    "Scenario",
    "RobotSpec",
    "load_scenario",
    "scenario_from_dict",
    "builtin_names",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "RobotSpec": "toolkit.scenarios.schema",
        "Scenario": "toolkit.scenarios.schema",
        "builtin_names": "toolkit.scenarios.schema",
        "load_scenario": "toolkit.scenarios.schema",
        "scenario_from_dict": "toolkit.scenarios.schema",
    },
)
