"""Fixtures that read like the paper's setting."""

from __future__ import annotations

import math
import os
import pathlib

import numpy as np
import pytest
from hypothesis import settings

# CI runs the property tests with a fixed seed sequence (reproducible); locally they explore.
settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

from toolkit import Arc, Kostic2009, Line, Path, ProfileLimits

#: The root of the tree under test (the folder holding ``toolkit/``).
TREE = pathlib.Path(__file__).resolve().parents[1]


def tree_environment(base=None) -> dict:
    """``os.environ`` (or ``base``) with the tree under test first on ``PYTHONPATH``.

    A test that starts a new Python process must run this tree's code, not the installed package's (a
    mutation run works on a copy of the tree; an editable install points elsewhere).
    """
    env = dict(os.environ if base is None else base)
    rest = env.get("PYTHONPATH", "")
    env["PYTHONPATH"] = str(TREE) + (os.pathsep + rest if rest else "")
    return env


#: Pure memo caches of the library (a value computed from its key only), as ``(module, name)``: a dict is
#: cleared, an ``lru_cache`` function has its cache cleared. Not the symbol registries (``derivations.engine.
#: canonical._ROOTS``, ``ROOT_BASES``): their symbols live in expressions built at import, which must keep meaning
#: them.
MEMO_CACHES = (
    ("derivations.theorem1.functions", "_MEMBERSHIP"),
    ("toolkit.controllers.hypotheses", "_FUNCS"),
    ("toolkit.verify.linearisation", "_jacobian_function"),
    ("toolkit.verify.linearisation", "_mapped"),
    ("toolkit.verify.linearisation", "_DUAL_UNSUPPORTED"),
    ("toolkit.fleet.tracking.compiled", "_CACHE"),
    ("toolkit.fleet.backends", "_CAMPAIGNS"),
    ("toolkit.paths.profiles.nlp", "_CACHE"),
)


def pytest_sessionstart(session):
    """Every session starts with empty memo caches.

    A mutation run (mutmut 3) runs the clean suite in its parent process and forks each mutant's run from it:
    a memo filled by the clean run would answer a mutant with the clean value. In an ordinary run nothing is
    cached yet at session start, so this costs nothing there. Only modules already imported are touched.
    """
    import sys

    for module, name in MEMO_CACHES:
        cache = getattr(sys.modules.get(module), name, None)
        if isinstance(cache, dict):
            cache.clear()
        elif hasattr(cache, "cache_clear"):
            cache.cache_clear()


@pytest.fixture
def tree_env() -> dict:
    """The environment for ``subprocess.run(..., env=tree_env)``: see :func:`tree_environment`."""
    return tree_environment()


@pytest.fixture
def paper_controller() -> Kostic2009:
    """Controller (32): v_max 0.1 m/s, omega_max 2 rad/s, c_x = k_xy = 20, k_y = 11, c_theta = 0.5."""
    return Kostic2009.paper_experiment()


@pytest.fixture
def line_arc_line_path() -> Path:
    """0.5 m line, a 90 degree left arc of radius 0.2 m, 0.5 m line."""
    return Path((0.0, 0.0, 0.0), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.5)])


@pytest.fixture
def paper_limits() -> ProfileLimits:
    """The paper's limits with the headroom of (18c) for k_y = 11 and a_max 0.5 m/s^2 (no margins m_x, m_theta)."""
    return ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.5, m_x=0.0, m_theta=0.0)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20091215)
