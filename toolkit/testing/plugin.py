"""A pytest plugin: design files become tests, one item per claim, hypothesis and hazard.

Installed with the toolkit (entry point ``pytest11``), it collects

- scenario files named ``*.cftc.yaml`` under the test paths: one item per robot
  and hypothesis of Theorem 1 (``crossroad.cftc.yaml::theorem1::robot-3::eq18b``),
  the overlap at t = 0 (``::hazards::initial-overlap``), the dry run's blocking
  hazards (``::hazards::predicted``) and the safety verdict (``::safety::verdict``: passes on ``no hazard
  predicted (not a proof)``, labelled numerical evidence; with ``--cftc-require certified`` or the ini option
  ``cftc_require = certified`` it passes only on ``certified``);
- controllers named in the ``[tool.cftc]`` table of the project's
  ``pyproject.toml`` (collected when pytest walks the project root, or when the
  file is named on the command line)::

      [tool.cftc]
      controllers = ["my_law.py:my_controller", "package.module:NAME"]

  one item per claim of Theorem 1's proof (``pyproject.toml::theorem1::my_controller::eq20``),
  and the claims about the model, the same for every law, once (``pyproject.toml::theorem1::model::eq4``).

Collection reads only the file names and the robots' names: the item ids are known
before anything is computed, so ``--collect-only``, ``-k``, ``-x`` and ``pytest-xdist``
are cheap. The work happens when an item runs, once per design (its items share it).
A claim that does not apply to the design is SKIPPED with its reason. A failing item shows
the claim, its reason and its counterexample, never a SymPy traceback;
``pytest --junitxml=report.xml`` gives CI its usual report. A design file that cannot be
loaded fails one item naming the file and field; the design's other items are skipped.
"""

from __future__ import annotations

import pytest

__all__ = ["DesignItem", "ScenarioFile", "ControllerTable", "pytest_addoption", "pytest_collect_file"]


def pytest_addoption(parser):
    """``--cftc-require certified`` (and the ini option ``cftc_require``): the safety items demand ``certified``."""
    parser.addoption(
        "--cftc-require",
        choices=["certified"],
        default=None,
        help="cftc: a scenario's ::safety::verdict item passes only when the verdict is certified",
    )
    parser.addini("cftc_require", "cftc: 'certified' makes every ::safety::verdict item demand certified", default="")


def _require_certified(config) -> bool:
    return config.getoption("cftc_require", None) == "certified" or config.getini("cftc_require") == "certified"


def _skip(reason):
    """Skip the running item; the report names the item (its design file), not this module."""
    try:
        exc = pytest.skip.Exception(reason, _use_item_location=True)
    except TypeError:  # an older pytest
        exc = pytest.skip.Exception(reason)
    raise exc


class DesignCheckFailed(Exception):
    """Raised by an item whose check fails; shown as its message alone."""


class DesignItem(pytest.Item):
    """One claim, hypothesis or hazard of a design."""

    def __init__(self, *, check_id, design, **kw):
        super().__init__(**kw)
        self.check_id = check_id
        self._design = design

    def runtest(self):
        check = self._design.check(self.check_id, self.nodeid)
        if not check.applies:
            _skip(f"not applicable: {check.message}" if check.message else "not applicable")
        if not check.ok:
            raise DesignCheckFailed(check.failure_text(with_id=False))

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, DesignCheckFailed):
            return str(excinfo.value)
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, 0, f"{self.parent.name}::{self.name}"


class _LoadError(pytest.Item):
    """A design file whose items cannot even be named: one failing item with the one-line reason."""

    def __init__(self, *, error=None, design=None, **kw):
        super().__init__(**kw)
        self.error, self._design = error, design

    def runtest(self):
        if self._design is not None:
            self._design.report()  # raises the loader's one-line error
        raise DesignCheckFailed(self.error or "the design file cannot be read")

    def repr_failure(self, excinfo, style=None):
        from toolkit.errors import ToolkitError

        if isinstance(excinfo.value, (DesignCheckFailed, ToolkitError)):
            return str(excinfo.value)
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, 0, self.name


class _Design:
    """A design's report, computed once, on first use by any of its items.

    If computing it raises, the first item fails with the one-line reason and the others are
    skipped, naming that item. Checks the design produces that were not collected fail the
    first item too: a gate never passes what it did not show.
    """

    def __init__(self, make, what, expected=()):
        self._make, self._what, self._expected = make, what, list(expected)
        self._report, self._error, self._failed_in, self._extra_reported = None, None, None, False

    def report(self):
        if self._report is None and self._error is None:
            try:
                self._report = self._make()
            except Exception as exc:  # noqa: BLE001 - recorded and reported by the items
                self._error = exc
        if self._error is not None:
            raise self._error
        return self._report

    def check(self, check_id, nodeid=""):
        from toolkit.errors import ToolkitError

        try:
            report = self.report()
        except ToolkitError as exc:
            if self._failed_in is None:
                self._failed_in = nodeid
                raise DesignCheckFailed(f"bad design file: {exc}") from None
            _skip(f"{self._what} does not load (reported by {self._failed_in})")
        except Exception as exc:  # noqa: BLE001 - proof data SymPy cannot evaluate: one line, not a traceback
            if self._failed_in is None:
                self._failed_in = nodeid
                raise DesignCheckFailed(
                    f"{self._what} cannot be checked ({type(exc).__name__}: {' '.join(str(exc).split())[:200]})"
                ) from None
            _skip(f"{self._what} cannot be checked (reported by {self._failed_in})")
        extra = [c for c in report.checks if c.id not in self._expected and not c.ok]
        if extra and not self._extra_reported:
            self._extra_reported = True
            raise DesignCheckFailed("checks not collected fail: " + "; ".join(c.failure_text() for c in extra))
        for c in report.checks:
            if c.id == check_id:
                return c
        raise DesignCheckFailed(f"{check_id}: no longer produced by the design")


def _robot_names(path):
    """The robots' names of a scenario file from its YAML alone, or None when they cannot be read so."""
    from toolkit.errors import FileFormatError
    from toolkit.yamlio import loads, read_text

    try:  # a FIFO, a device or a huge file is refused before it is read (it would block or fill memory)
        data = loads(read_text(path, "scenario file"), source=str(path))
    except FileFormatError:
        return None
    robots = data.get("robots") if isinstance(data, dict) else None
    if not isinstance(robots, list) or not robots:
        return None
    names = []
    for r in robots:
        name = r.get("name") if isinstance(r, dict) else None
        if isinstance(name, bool) or not isinstance(name, (str, int)):
            return None
        names.append(str(name))
    return names if len(set(names)) == len(names) else None


class ScenarioFile(pytest.File):
    """A ``*.cftc.yaml`` scenario file."""

    def collect(self):
        from toolkit.testing.assertions import scenario_check_ids

        certified = _require_certified(self.config)

        def make(p=str(self.path)):
            from toolkit.testing.assertions import scenario_checks

            return scenario_checks(p, certified)

        names = _robot_names(self.path)
        if names is None:  # the loader gives the precise reason when the item runs
            yield _LoadError.from_parent(self, name="load", design=_Design(make, self.path.name))
            return
        ids = scenario_check_ids(names)
        design = _Design(make, self.path.name, ids)
        for cid in ids:
            yield DesignItem.from_parent(self, name=cid, check_id=cid, design=design)


class ControllerTable(pytest.File):
    """The ``[tool.cftc]`` table of a ``pyproject.toml``: controllers whose proof is checked."""

    def collect(self):
        import os
        import tomllib

        from toolkit.testing.assertions import MODEL_CHECK_IDS, controller_check_ids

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
        if specs:  # the model's claims do not depend on the law: once per project
            ids = [f"theorem1::model::{c}" for c in MODEL_CHECK_IDS]
            model = _Design(_model_report, "the model's claims", ids)
            for cid in ids:
                yield DesignItem.from_parent(self, name=cid, check_id=cid, design=model)
        for spec in specs:
            name = spec.rsplit(":", 1)[-1]
            where = spec.rsplit(":", 1)[0]
            if where.endswith(".py") and not os.path.isabs(where):
                spec = f"{self.path.parent / where}:{name}"
            ids = controller_check_ids(name)
            design = _Design(lambda s=spec, n=name: _controller_report(s, n), f"{self.path.name}: {spec}", ids)
            for cid in ids:
                yield DesignItem.from_parent(self, name=cid, check_id=cid, design=design)


def _model_report():
    from toolkit.testing.assertions import DesignReport, model_checks

    return DesignReport("model", "model", tuple(model_checks()))


def _controller_report(spec, name):
    from toolkit.controllers.loading import load_law
    from toolkit.testing.assertions import theorem1_checks

    return theorem1_checks(load_law(spec), name, model=False)


def _has_cftc_table(path) -> bool:
    from toolkit.errors import FileFormatError
    from toolkit.yamlio import read_text

    try:
        return "[tool.cftc]" in read_text(path, "pyproject.toml")
    except FileFormatError:
        return False


def pytest_collect_file(file_path, parent):
    """Collect ``*.cftc.yaml`` scenarios and a ``pyproject.toml`` with a ``[tool.cftc]`` table."""
    if file_path.name.endswith(".cftc.yaml"):
        return ScenarioFile.from_parent(parent, path=file_path)
    if file_path.name == "pyproject.toml" and _has_cftc_table(file_path):
        return ControllerTable.from_parent(parent, path=file_path)
    return None
