"""Design checks in CI: assertions for pytest and the pytest plugin.

:mod:`~toolkit.testing.assertions` gives ``assert_theorem1``, ``assert_scenario`` and ``assert_profile``;
:mod:`~toolkit.testing.plugin` is registered as a pytest plugin by the package's entry point, and
turns ``*.cftc.yaml`` scenarios and the laws listed under ``[tool.cftc]`` into test items.
"""

from toolkit.testing.assertions import (
    Check,
    DesignReport,
    assert_profile,
    assert_scenario,
    assert_theorem1,
    profile_checks,
    scenario_checks,
    theorem1_checks,
)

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
