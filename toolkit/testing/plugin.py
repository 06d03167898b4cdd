"""A pytest plugin: design files become tests, one item per claim, hypothesis and hazard.

Installed with the toolkit (entry point ``pytest11``), it collects

- scenario files named ``*.cftc.yaml`` under the test paths: one item per robot
  and hypothesis of Theorem 1 (``crossroad.cftc.yaml::theorem1::robot-3::eq18b``)
  and one per hazard (``crossroad.cftc.yaml::hazards::initial-overlap``);
- controllers named in the ``[tool.cftc]`` table of the project's
  ``pyproject.toml`` (collected when pytest walks the project root, or when the
  file is named on the command line)::

      [tool.cftc]
      controllers = ["my_law.py:my_controller", "package.module:NAME"]

  one item per claim of Theorem 1's proof (``pyproject.toml::theorem1::my_controller::eq20``).

A failing item shows the claim, its message and its counterexample, never a
SymPy traceback; ``pytest --junitxml=report.xml`` gives CI its usual report.
A design file that cannot be loaded is one failing item naming the file and field.
"""

from __future__ import annotations

import pytest

__all__ = ["DesignItem", "ScenarioFile", "ControllerTable"]


class DesignCheckFailed(Exception):
    """Raised by an item whose check fails; shown as its message alone."""


class DesignItem(pytest.Item):
    """One claim, hypothesis or hazard of a design."""

    def __init__(self, *, check_id, compute, **kw):
        super().__init__(**kw)
        self.check_id = check_id
        self._compute = compute

    def runtest(self):
        check = self._compute(self.check_id)
        if not check.ok:
            raise DesignCheckFailed(check.failure_text())

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, DesignCheckFailed):
            return str(excinfo.value)
        from toolkit.errors import ToolkitError

        if isinstance(excinfo.value, ToolkitError):
            return f"bad design file: {excinfo.value}"
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, None, f"{self.parent.name}::{self.name}"


class _LoadError(pytest.Item):
    """A design file that cannot be read: one failing item with the one-line reason."""

    def __init__(self, *, error, **kw):
        super().__init__(**kw)
        self.error = error

    def runtest(self):
        raise DesignCheckFailed(self.error)

    def repr_failure(self, excinfo, style=None):
        return str(excinfo.value)

    def reportinfo(self):
        return self.path, None, self.name


class _Cached:
    """Computes a design's report once, on first use by any of its items."""

    def __init__(self, make):
        self._make, self._report = make, None

    def report(self):
        if self._report is None:
            self._report = self._make()
        return self._report

    def check(self, check_id):
        for c in self.report().checks:
            if c.id == check_id:
                return c
        raise DesignCheckFailed(f"{check_id}: no longer produced by the design")


class ScenarioFile(pytest.File):
    """A ``*.cftc.yaml`` scenario file."""

    def collect(self):
        from toolkit.errors import ToolkitError
        from toolkit.testing.assertions import scenario_checks

        cache = _Cached(lambda: scenario_checks(str(self.path)))
        try:
            report = cache.report()
        except ToolkitError as exc:
            yield _LoadError.from_parent(self, name="load", error=str(exc))
            return
        for c in report.checks:
            yield DesignItem.from_parent(self, name=c.id, check_id=c.id, compute=cache.check)


class ControllerTable(pytest.File):
    """The ``[tool.cftc]`` table of a ``pyproject.toml``: controllers whose proof is checked."""

    def collect(self):
        import os
        import tomllib

        from toolkit.errors import ToolkitError
        from toolkit.testing.assertions import theorem1_checks

        try:
            table = tomllib.loads(self.path.read_text(encoding="utf-8")).get("tool", {}).get("cftc", {})
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            yield _LoadError.from_parent(self, name="load", error=f"{self.path.name}: cannot read [tool.cftc]: {exc}")
            return
        specs = table.get("controllers", [])
        if not isinstance(specs, list) or not all(isinstance(s, str) for s in specs):
            yield _LoadError.from_parent(
                self,
                name="load",
                error=f"{self.path.name}: tool.cftc.controllers: must be a list of "
                f"'FILE.py:NAME' strings, got {specs!r}",
            )
            return
        from toolkit.cli.claims import _load_controller

        for spec in specs:
            name = spec.rsplit(":", 1)[-1]
            where = spec.rsplit(":", 1)[0]
            if where.endswith(".py") and not os.path.isabs(where):
                spec = f"{self.path.parent / where}:{name}"
            try:
                ctrl = _load_controller(spec)
            except ToolkitError as exc:
                yield _LoadError.from_parent(self, name=f"theorem1::{name}::load", error=f"{self.path.name}: {exc}")
                continue
            cache = _Cached(lambda c=ctrl, n=name: theorem1_checks(c, n))
            try:
                report = cache.report()
            except Exception as exc:  # proof data SymPy cannot evaluate: one line, not a traceback
                yield _LoadError.from_parent(
                    self,
                    name=f"theorem1::{name}::load",
                    error=f"{spec}: the proof data cannot be evaluated symbolically "
                    f"({type(exc).__name__}: {' '.join(str(exc).split())[:200]})",
                )
                continue
            for c in report.checks:
                yield DesignItem.from_parent(self, name=c.id, check_id=c.id, compute=cache.check)


def _has_cftc_table(path) -> bool:
    try:
        return "[tool.cftc]" in path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return False


def pytest_collect_file(file_path, parent):
    """Collect ``*.cftc.yaml`` scenarios and a ``pyproject.toml`` with a ``[tool.cftc]`` table."""
    if file_path.name.endswith(".cftc.yaml"):
        return ScenarioFile.from_parent(parent, path=file_path)
    if file_path.name == "pyproject.toml" and _has_cftc_table(file_path):
        return ControllerTable.from_parent(parent, path=file_path)
    return None
