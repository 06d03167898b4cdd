"""The ``cftc`` command line: the only package that prints or writes files.

Dependency direction (acyclic, tested): the command modules (``derive``, ``profile``, ``fleet``,
``reproduce``, ``compare``, ``bench``, ``campaign``, ``schema``) import the shared modules
(``common``, ``staging``, ``claims``, ``scenario``, ``guard``); :mod:`toolkit.cli.app` builds the
parser from the commands and dispatches; only this module imports ``app``.
"""

from __future__ import annotations

from toolkit.cli.app import build_parser, main
from toolkit.cli.common import EXIT_CHECK, EXIT_INPUT, EXIT_INTERNAL, EXIT_OK, check_out_dir
from toolkit.cli.staging import Staging

__all__ = ["main", "build_parser", "Staging", "check_out_dir", "EXIT_OK", "EXIT_CHECK", "EXIT_INPUT", "EXIT_INTERNAL"]
