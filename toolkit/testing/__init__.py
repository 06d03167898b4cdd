"""Design checks in CI: assertions for pytest and the pytest plugin.

:mod:`~toolkit.testing.assertions` gives ``assert_theorem1``, ``assert_scenario`` and ``assert_profile``;
:mod:`~toolkit.testing.plugin` is registered as a pytest plugin by the package's entry point, and
turns ``*.cftc.yaml`` scenarios and the laws listed under ``[tool.cftc]`` into test items.
"""

from toolkit.faces import lazy_exports

__all__ = [
    "Check",
    "DesignReport",
    "assert_theorem1",
    "assert_scenario",
    "assert_profile",
    "theorem1_checks",
    "scenario_checks",
    "profile_checks",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "Check": "toolkit.testing.assertions",
        "DesignReport": "toolkit.testing.assertions",
        "assert_profile": "toolkit.testing.assertions",
        "assert_scenario": "toolkit.testing.assertions",
        "assert_theorem1": "toolkit.testing.assertions",
        "profile_checks": "toolkit.testing.assertions",
        "scenario_checks": "toolkit.testing.assertions",
        "theorem1_checks": "toolkit.testing.assertions",
    },
)
