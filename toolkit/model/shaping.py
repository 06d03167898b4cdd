"""Saturation functions (8)-(10) and penalty functions (11)-(12), with membership checks.

A saturation family is a unit shape ``sigma`` with ``|sigma| <= 1`` and
``z sigma(z) > 0`` for ``z != 0``; its member is ``phi_{r,k}(k x) = r sigma(k x)``.
The two families of the paper are (10a), ``sigma(z) = z / sqrt(1 + z^2)``, and
(10b), ``sigma(z) = tanh z``. The penalty (12) lives in ``P_gamma`` (11).

The membership checks accept any user callable and test the defining
conditions on a dense, deterministic sample of the real line. A sampled check
can refute membership exactly (it gives the point) but can only support it;
the symbolic membership proofs for (10a), (10b) and (12) are in
``derivations/theorem1/functions.py``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from toolkit._validate import positive
from toolkit.errors import ParameterError, fmt
from toolkit.model.ops import NUMPY, Ops

__all__ = [
    "Saturation",
    "RATIONAL",
    "TANH",
    "saturation_family",
    "penalty",
    "Condition",
    "Membership",
    "check_saturation",
    "check_penalty",
]


@dataclass(frozen=True)
class Saturation:
    """A saturation family ``phi_{r,k}(k x) = r sigma(k x)`` of the set S (9).

    Parameters
    ----------
    name : str
        Short name used in reports and files (``"tanh"``, ``"rational"``).
    sigma : callable
        Unit shape ``sigma(z, ops)``, written against an :class:`~toolkit.model.ops.Ops`
        namespace so that it runs in NumPy, SymPy and CasADi.
    equation : str
        The paper's equation number, for reports.
    """

    name: str
    sigma: Callable
    equation: str = ""

    def __call__(self, r, z, ops: Ops = NUMPY):
        """Evaluate ``r sigma(z)``; ``z`` is the scaled argument ``k x``."""
        return r * self.sigma(z, ops)


def _rational(z, ops):
    return z / ops.sqrt(1 + z * z)


def _tanh(z, ops):
    return ops.tanh(z)


RATIONAL = Saturation("rational", _rational, "(10a)")
TANH = Saturation("tanh", _tanh, "(10b)")
_FAMILIES = {"rational": RATIONAL, "tanh": TANH}


def saturation_family(name: str, field: str = "saturation") -> Saturation:
    """Look up a built-in family by name (``tanh`` or ``rational``).

    Parameters
    ----------
    name : str
        ``"tanh"`` (10b) or ``"rational"`` (10a).
    field : str
        The input field named in the error message.

    Returns
    -------
    Saturation
        :data:`TANH` or :data:`RATIONAL`.

    Raises
    ------
    ParameterError
        When ``name`` is not a built-in family.
    """
    try:
        return _FAMILIES[name]
    except (KeyError, TypeError):
        raise ParameterError(f"{field}: must be one of {', '.join(sorted(_FAMILIES))}, got {fmt(name)}") from None


def penalty(x, gamma, ops: Ops = NUMPY):
    """The penalty function (12), a member of ``P_gamma`` (11).

    ``delta_gamma(x) = 0`` for ``x < 0``, ``(x - gamma sin(2 pi x / gamma) / (2 pi)) / gamma``
    on ``[0, gamma]`` and ``1`` for ``x > gamma``. It is C^1 (slope 0 at both joins),
    nondecreasing, with maximum slope ``2 / gamma`` at ``x = gamma / 2``.

    Parameters
    ----------
    x : array_like
        Distance to collision (29) [m].
    gamma : float
        Threshold [m], > 0.
    ops : Ops
        Math namespace.

    Returns
    -------
    array_like, shape like ``x``
        ``delta_gamma(x)``, dimensionless, in ``[0, 1]``.
    """
    inner = (x - gamma * ops.sin(2 * ops.pi * x / gamma) / (2 * ops.pi)) / gamma
    return ops.where(x < 0, 0 * x, ops.where(x > gamma, 0 * x + 1, inner))


# --------------------------------------------------------------------------- checks


@dataclass(frozen=True)
class Condition:
    """One defining condition of a function set and whether the sample satisfies it.

    Attributes
    ----------
    name : str
        E.g. ``"bounded by r"``, ``"sector: s phi(k s) > 0"``.
    holds : bool
        Verdict on the sample.
    where : float or None
        A point where it fails (the worst one), else ``None``.
    detail : str
        The measured value behind the verdict.
    """

    name: str
    holds: bool
    where: float | None = None
    detail: str = ""


@dataclass(frozen=True)
class Membership:
    """Result of a membership check: a verdict per defining condition.

    Attributes
    ----------
    set_name : str
        The function set checked, e.g. ``"S_{r,k} (9)"`` or ``"P_gamma (11)"``.
    conditions : tuple of Condition
        One verdict per defining condition of the set, in the order checked.
    """

    set_name: str
    conditions: tuple[Condition, ...] = field(default_factory=tuple)

    @property
    def holds(self) -> bool:
        """True when every condition holds on the sample."""
        return all(c.holds for c in self.conditions)

    @property
    def failed(self) -> tuple[Condition, ...]:
        """The conditions that failed."""
        return tuple(c for c in self.conditions if not c.holds)

    def summary(self) -> str:
        """One line: the set and either 'holds' or the first failure with its point."""
        if self.holds:
            return f"member of {self.set_name}: all {len(self.conditions)} conditions hold"
        c = self.failed[0]
        at = "" if c.where is None else f" at {c.where:.6g}"
        return f"not a member of {self.set_name}: '{c.name}' fails{at} ({c.detail})"


def _real_line_sample(span: float) -> np.ndarray:
    """Deterministic sample of [-span, span]: log-spaced tails, a dense core, no zero."""
    tails = np.geomspace(1e-9, span, 4001)
    core = np.linspace(-3.0, 3.0, 60001)
    core = core[core != 0.0]
    pos = np.union1d(tails, np.abs(core))
    return np.concatenate([-pos[::-1], pos])


def _as_array_function(fn: Callable) -> Callable:
    def g(x):
        y = np.asarray(fn(np.asarray(x, dtype=float)), dtype=float)
        if y.shape != np.shape(x):
            y = np.broadcast_to(y, np.shape(x))
        return y

    return g


def check_saturation(phi: Callable, r: float, k: float, span: float = 1e6) -> Membership:
    """Check that ``phi`` is in ``S_{r,k}`` (9) on a dense sample.

    Parameters
    ----------
    phi : callable
        The saturation as a function of its scaled argument: ``phi(k s)``
        is evaluated (e.g. ``lambda z: TANH(r, z)``). It must accept arrays.
    r : float
        Bound, > 0.
    k : float
        Argument scale, > 0.
    span : float
        Half-width of the sampled interval of ``s``.

    Returns
    -------
    Membership
        Conditions: finite, bounded by r (8), ``phi(0) = 0``, sector
        ``s phi(k s) > 0`` for ``s != 0`` (9), uniform continuity (the sampled
        modulus of continuity shrinks with the step).
    """
    r = positive("r", r)
    k = positive("k", k)
    f = _as_array_function(phi)
    s = _real_line_sample(span)
    y = f(k * s)
    conds = []

    bad = ~np.isfinite(y)
    conds.append(
        Condition(
            "finite", not bad.any(), float(s[bad][0]) if bad.any() else None, f"{int(bad.sum())} non-finite values"
        )
    )
    yf = np.where(bad, 0.0, y)
    excess = np.abs(yf) - r
    i = int(np.argmax(excess))
    tol = 1e-12 * max(1.0, r)
    conds.append(
        Condition(
            "bounded by r: |phi(k s)| <= r",
            bool(excess[i] <= tol),
            None if excess[i] <= tol else float(s[i]),
            f"max |phi| - r = {excess[i]:.3g}",
        )
    )
    y0 = float(f(np.array([0.0]))[0])
    conds.append(Condition("phi(0) = 0", y0 == 0.0, None if y0 == 0.0 else 0.0, f"phi(0) = {y0:.3g}"))
    prod = s * yf
    j = int(np.argmin(prod))
    conds.append(
        Condition(
            "sector: s phi(k s) > 0 for s != 0",
            bool(prod[j] > 0),
            None if prod[j] > 0 else float(s[j]),
            f"min s phi(k s) = {prod[j]:.3g}",
        )
    )
    conds.append(_uniform_continuity(lambda x: f(k * x), np.linspace(-10.0 / k, 10.0 / k, 200001), scale=r))
    return Membership("S_{r,k} (9)", tuple(conds))


def _uniform_continuity(f, x, scale: float) -> Condition:
    """Look for a jump: refine the largest step between neighbouring samples by bisection.

    A continuous function's increment vanishes as the bracket shrinks; a jump's
    stays at the jump's size. 60 halvings take a 1e-3 bracket below 1e-20.
    """
    y = f(x)
    d = np.abs(np.diff(y))
    i = int(np.nanargmax(d))
    a, b = float(x[i]), float(x[i + 1])
    fa, fb = float(y[i]), float(y[i + 1])
    for _ in range(60):
        m = 0.5 * (a + b)
        if m in (a, b):
            break
        fm = float(f(np.array([m]))[0])
        if abs(fm - fa) >= abs(fb - fm):
            b, fb = m, fm
        else:
            a, fa = m, fm
    gap = abs(fb - fa)
    ok = bool(np.isfinite(gap) and gap <= 1e-6 * scale)
    return Condition(
        "uniformly continuous (no jump under bisection)",
        ok,
        None if ok else a,
        f"largest sample step {d[i]:.3g}, {gap:.3g} across a bracket of {b - a:.3g}",
    )


def check_penalty(delta: Callable, gamma: float) -> Membership:
    """Check that ``delta`` is in ``P_gamma`` (11) on a dense sample.

    Parameters
    ----------
    delta : callable
        Candidate penalty ``delta(x)``, accepting arrays.
    gamma : float
        Threshold, > 0.

    Returns
    -------
    Membership
        Conditions: ``delta = 0`` on ``x < 0``, ``delta = 1`` on ``x > gamma``,
        ``0 <= delta <= 1`` on ``[0, gamma]``, monotone, continuous.
    """
    gamma = positive("gamma", gamma)
    f = _as_array_function(delta)
    x = np.concatenate(
        [
            -np.geomspace(1e6, 1e-12, 2001) * gamma,
            np.linspace(0.0, gamma, 100001),
            gamma + np.geomspace(1e-12, 1e6, 2001) * gamma,
        ]
    )
    y = f(x)
    conds = []
    neg, mid, big = x < 0, (x >= 0) & (x <= gamma), x > gamma

    def worst(mask, err, name, limit=1e-12):
        e = np.where(mask, err, -np.inf)
        i = int(np.argmax(e))
        ok = bool(e[i] <= limit) and bool(np.all(np.isfinite(y[mask])))
        return Condition(name, ok, None if ok else float(x[i]), f"max violation {e[i]:.3g}")

    conds.append(worst(neg, np.abs(y), "delta(x) = 0 for x < 0"))
    conds.append(worst(big, np.abs(y - 1.0), "delta(x) = 1 for x > gamma"))
    conds.append(worst(mid, np.maximum(-y, y - 1.0), "0 <= delta(x) <= 1 on [0, gamma]"))
    dec = -(np.diff(y))
    i = int(np.argmax(dec))
    conds.append(
        Condition(
            "monotone (nondecreasing)",
            bool(dec[i] <= 1e-12),
            None if dec[i] <= 1e-12 else float(x[i]),
            f"largest decrease {dec[i]:.3g}",
        )
    )
    xs = np.linspace(-gamma, 2 * gamma, 300001)
    conds.append(_uniform_continuity(f, xs, scale=1.0))
    return Membership("P_gamma (11)", tuple(conds))
