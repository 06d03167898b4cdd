"""A user's control law loaded by name: ``FILE.py:NAME`` or ``package.module:NAME``.

One loader for every front end (``cftc derive --controller``, ``cftc profile``, the pytest plugin's
``[tool.cftc]`` table), so a law is found, built and refused the same way wherever it is named.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from pathlib import Path as FsPath

from toolkit.controllers.base import TrackingLaw
from toolkit.errors import FileFormatError, ParameterError, ToolkitError, fmt

__all__ = ["load_law", "resolve_law", "scenario_law", "LAW_GROUP"]

# The entry-point group of installed packages of laws: `[project.entry-points."cftc.laws"] mylaw = "pkg.mod:LAW"`.
LAW_GROUP = "cftc.laws"


def load_law(spec: str):
    """Load a user's control law from ``FILE.py:NAME`` or ``package.module:NAME``.

    The file is executed (it is the user's code: see the trust boundary in the docs). ``NAME`` may be a
    controller object or a zero-argument factory of one.

    Parameters
    ----------
    spec : str
        ``FILE.py:NAME`` or ``package.module:NAME``.

    Returns
    -------
    toolkit.controllers.base.TrackingLaw
        The controller.

    Raises
    ------
    toolkit.errors.ParameterError, toolkit.errors.FileFormatError
        One line naming ``--controller`` and the value, for a spec that does not name a controller.
    """
    if ":" not in spec:
        raise ParameterError(f"--controller: expected FILE.py:NAME or module:NAME, got {fmt(spec)}")
    where, name = spec.rsplit(":", 1)
    if not where.endswith(".py") and ("/" in where or os.sep in where or FsPath(where).is_file()):
        raise ParameterError(f"--controller: expected a .py file or a dotted module name, got {fmt(where)}")
    try:
        if where.endswith(".py"):
            p = FsPath(where)
            if not p.is_file():
                raise FileFormatError(f"--controller: no such file {fmt(where)}")
            modname = f"_cftc_user_{p.stem}"
            mspec = importlib.util.spec_from_file_location(modname, p)
            mod = importlib.util.module_from_spec(mspec)
            # registered before it runs: dataclasses under `from __future__ import annotations` look it up
            sys.modules[modname] = mod
            try:
                mspec.loader.exec_module(mod)
            except BaseException:
                sys.modules.pop(modname, None)
                raise
        else:
            mod = importlib.import_module(where)
    except ToolkitError:
        raise
    except Exception as exc:  # the user's module failed to import: say so in one line
        raise ParameterError(f"--controller: cannot import {fmt(where)}: {type(exc).__name__}: {exc}") from None
    if not hasattr(mod, name):
        raise ParameterError(f"--controller: {fmt(where)} has no attribute {fmt(name)}")
    obj = getattr(mod, name)

    def is_controller(o):
        return isinstance(o, TrackingLaw) and not isinstance(o, type)

    if not is_controller(obj) and callable(obj):
        try:
            obj = obj()
        except ToolkitError:
            raise
        except Exception as exc:
            raise ParameterError(f"--controller: {name}() failed: {type(exc).__name__}: {exc}") from None
    if not is_controller(obj):
        raise ParameterError(
            f"--controller: {fmt(name)} is not a controller (the protocol toolkit.controllers.base.TrackingLaw "
            f"needs __call__, lyapunov, dissipation, v_max, omega_max), "
            f"got {type(obj).__name__}"
        )
    return obj


def resolve_law(name: str, base=None, field: str = "controller.law"):
    """A law named in a scenario: ``FILE.py:NAME`` (relative to the scenario's directory), ``module:NAME``, or the
    name of an installed law (the entry-point group ``cftc.laws``).

    Parameters
    ----------
    name : str
        The value of ``controller.law`` (not ``kostic2009``, which the scenario schema builds itself).
    base : pathlib.Path or None
        The scenario file's directory (None: the working directory).
    field : str
        The field named in messages.

    Returns
    -------
    toolkit.controllers.base.TrackingLaw
        The controller.

    Raises
    ------
    toolkit.errors.ParameterError
        One line naming ``field`` and the value.
    """
    from importlib.metadata import entry_points

    if ":" not in name:
        eps = {ep.name: ep for ep in entry_points(group=LAW_GROUP)}
        if name not in eps:
            known = ", ".join(sorted(eps)) or "none installed"
            raise ParameterError(
                f"{field}: expected 'kostic2009', FILE.py:NAME, module:NAME or an installed law ({known}), "
                f"got {fmt(name)}"
            )
        name = eps[name].value
    where, attr = name.rsplit(":", 1)
    if where.endswith(".py") and base is not None and not FsPath(where).is_absolute():
        where = str(FsPath(base) / where)
    try:
        return load_law(f"{where}:{attr}")
    except ToolkitError as exc:
        raise ParameterError(f"{field}: {str(exc).removeprefix('--controller: ')}") from None


def scenario_law(law, other_keys, v_max: float, omega_max: float, base=None):
    """The controller of a scenario whose ``controller.law`` names an own law (:func:`resolve_law`).

    Parameters
    ----------
    law : str
        The value of ``controller.law``.
    other_keys : list of str
        The other keys of the ``controller`` mapping: an own law carries its own gains, so none is accepted.
    v_max, omega_max : float
        The robots' limits [m/s, rad/s]; the law's must be the same.
    base : pathlib.Path or None
        The scenario file's directory.

    Returns
    -------
    toolkit.controllers.base.TrackingLaw

    Raises
    ------
    toolkit.errors.ParameterError
        One line naming the field (``controller.law`` or ``controller.KEY``) and the value.
    """
    if not isinstance(law, str):
        raise ParameterError(f"controller.law: expected a string, got {fmt(law)}")
    if other_keys:
        key = other_keys[0] if isinstance(other_keys[0], str) and len(other_keys[0]) <= 40 else fmt(other_keys[0])
        raise ParameterError(f"controller.{key}: an own law ({fmt(law)}) carries its own gains: remove this key")
    ctrl = resolve_law(law, base)
    if abs(float(ctrl.v_max) - v_max) > 1e-12 or abs(float(ctrl.omega_max) - omega_max) > 1e-12:
        raise ParameterError(
            f"controller.law: {fmt(law)} has v_max, omega_max = {float(ctrl.v_max):g}, {float(ctrl.omega_max):g}; "
            f"the robots' are {v_max:g}, {omega_max:g}"
        )
    return ctrl
