"""Package faces that import a name's module on first use, so that ``import toolkit`` costs almost nothing.

A package's ``__init__.py`` re-exports its public names explicitly (its ``__all__``); with
:func:`lazy_exports` each name is bound to the module that defines it, and that module is imported the
first time the name is read (``toolkit.check``, ``from toolkit.fleet import simulate``), not when the
package is. A command then pays only for the modules it uses: ``cftc check`` never loads SymPy, SciPy's
optimisers or the compiled kernel. The import runs with SIGINT held (:func:`toolkit.startup.sigint_deferred`).
"""

from __future__ import annotations

import importlib
import sys

from toolkit.startup import sigint_deferred

__all__ = ["lazy_exports"]


def lazy_exports(package: str, table: dict):
    """The module-level ``__getattr__`` and ``__dir__`` of a lazy package face (PEP 562).

    Parameters
    ----------
    package : str
        The package's dotted name (``__name__`` of its ``__init__``).
    table : dict
        ``{public name: dotted name of the module that defines it}``.

    Returns
    -------
    tuple of callable
        ``(__getattr__, __dir__)``: the first imports the defining module of a name on first access and binds
        the name in the package (later reads are plain attribute reads); the second lists the loaded attributes
        and every lazy name.
    """

    def __getattr__(name):
        where = table.get(name)
        if where is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        with sigint_deferred():
            value = getattr(importlib.import_module(where), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__():
        # The face's own helper is how the package is built, not a name of its API.
        return sorted((set(vars(sys.modules[package])) - {"lazy_exports"}) | set(table))

    return __getattr__, __dir__
