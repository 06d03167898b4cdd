"""Theorem 1's hypotheses on the references, written once as data.

A controller's hypotheses are SymPy relations in the reference velocities
``v_ref``, ``omega_ref`` (and its own constants). The same objects serve three
readers: the derivations (``derivations/bounds.py`` proves each one from the
declared domain or lists it as an unproved assumption), the pre-run check
(:func:`toolkit.fleet.assumptions.check_references`) and the online check
(:class:`toolkit.fleet.assumptions.OnlineCheck`), which evaluate them on sampled
references. A user law with other hypotheses is then checked in a fleet
without editing the harness.

Vocabulary. A hypothesis is either a SymPy relation (``sympy.Ge(V_REF, 0)``)
in :data:`V_REF`, :data:`OMEGA_REF` and constants, or one of the strings of
:data:`VOCABULARY`. Free text is refused (:class:`~toolkit.errors.ParameterError`).

For a law of the form (15) (the :class:`~toolkit.controllers.base.Form15`
protocol) :func:`theorem1_hypotheses` gives, with ``k_x``, ``k_theta`` the
law's own schedules evaluated symbolically:

- ``|v_ref| < v_max``, ``|omega_ref| < omega_max`` (Theorem 1's own conditions, the set R);
- ``k_x(t) > 0`` and ``k_theta(t) > 0`` (the saturation levels of (15) must be positive);
- (18b) ``k_x(t) <= v_max - |v_ref|`` and (18c) ``k_theta(t) <= omega_max - |omega_ref| - k_y |v_ref|``;
- the hypotheses the law's dissipation terms declare (e.g. ``v_ref >= 0`` for Kanayama's law).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from toolkit.errors import ParameterError

__all__ = [
    "V_REF",
    "OMEGA_REF",
    "VOCABULARY",
    "Hypothesis",
    "as_relation",
    "theorem1_hypotheses",
    "violations",
    "law_hypotheses",
    "tex",
]

V_REF = sp.Symbol("v_ref", real=True)
OMEGA_REF = sp.Symbol("omega_ref", real=True)

#: The closed vocabulary of hypotheses that may be written as strings.
VOCABULARY = {
    "v_ref >= 0": sp.Ge(V_REF, 0),
    "v_ref > 0": sp.Gt(V_REF, 0),
    "v_ref <= 0": sp.Le(V_REF, 0),
    "v_ref < 0": sp.Lt(V_REF, 0),
    "omega_ref >= 0": sp.Ge(OMEGA_REF, 0),
    "omega_ref > 0": sp.Gt(OMEGA_REF, 0),
    "omega_ref <= 0": sp.Le(OMEGA_REF, 0),
    "omega_ref < 0": sp.Lt(OMEGA_REF, 0),
}

_FUNCS: dict = {}


def tex(expr) -> str:
    """LaTeX with the paper's names (``v_{\\mathrm{ref}}``, ``\\omega_{\\max}``) and ``\\ge``, ``\\le``."""
    names = {V_REF: r"v_{\mathrm{ref}}", OMEGA_REF: r"\omega_{\mathrm{ref}}"}
    for s_ in getattr(expr, "free_symbols", ()):
        if s_.name in ("v_max", "omega_max"):
            names[s_] = r"v_{\max}" if s_.name == "v_max" else r"\omega_{\max}"
    out = sp.latex(expr, symbol_names=names)
    return out.replace(r"\geq", r"\ge").replace(r"\leq", r"\le")


def as_relation(h, field: str = "hypothesis"):
    """A hypothesis as a SymPy relation (or ``sympy.true``/``false``); free text raises ParameterError."""
    if isinstance(h, Hypothesis):
        return h.relation
    if isinstance(h, str):
        key = " ".join(
            h.replace(r"\mathrm{ref}", "ref")
            .replace("{", "")
            .replace("}", "")
            .replace(r"\ge", ">=")
            .replace(r"\le", "<=")
            .split()
        )
        if key in VOCABULARY:
            return VOCABULARY[key]
        raise ParameterError(
            f"{field}: {h!r} is not a SymPy relation nor one of the vocabulary {', '.join(repr(k) for k in VOCABULARY)}"
        )
    if isinstance(h, (sp.core.relational.Relational, sp.logic.boolalg.BooleanAtom)):
        return h
    raise ParameterError(f"{field}: must be a SymPy relation or a vocabulary string, got {type(h).__name__}")


@dataclass(frozen=True)
class Hypothesis:
    """One hypothesis on the references: a name (the paper's label) and a SymPy relation.

    Attributes
    ----------
    name : str
        E.g. ``"(18b)"``, ``"|v_ref| < v_max"``.
    relation : sympy relation
        In :data:`V_REF`, :data:`OMEGA_REF` and the law's constants.
    """

    name: str
    relation: object

    def latex(self) -> str:
        return tex(self.relation)

    def holds_at(self, v_ref, omega_ref) -> np.ndarray:
        """Boolean array: where the sampled references satisfy the relation (shape of the broadcast inputs)."""
        v_ref, omega_ref = np.asarray(v_ref, dtype=float), np.asarray(omega_ref, dtype=float)
        shape = np.broadcast_shapes(v_ref.shape, omega_ref.shape)
        rel = self.relation
        if rel is sp.true or rel is True:
            return np.ones(shape, bool)
        if rel is sp.false or rel is False:
            return np.zeros(shape, bool)
        if rel.free_symbols - {V_REF, OMEGA_REF}:
            raise ParameterError(
                f"hypothesis {self.name}: has symbolic constants "
                f"{sorted(map(str, rel.free_symbols - {V_REF, OMEGA_REF}))}, cannot be evaluated"
            )
        key = sp.srepr(rel)
        f = _FUNCS.get(key)
        if f is None:
            # lhs - rhs compared in NumPy: lambdify of a relation gives the same comparison
            f = _FUNCS[key] = sp.lambdify([V_REF, OMEGA_REF], rel, ["scipy", "numpy"])
        return np.broadcast_to(np.asarray(f(v_ref, omega_ref), bool), shape)

    def margin(self, v_ref, omega_ref) -> np.ndarray:
        """``rhs - lhs`` (for ``<``, ``<=``) or ``lhs - rhs`` (for ``>``, ``>=``): how far inside, per sample."""
        rel = self.relation
        v_ref, omega_ref = np.asarray(v_ref, dtype=float), np.asarray(omega_ref, dtype=float)
        shape = np.broadcast_shapes(v_ref.shape, omega_ref.shape)
        if not isinstance(rel, sp.core.relational.Relational):
            return np.full(shape, np.inf if rel else -np.inf)
        gap = rel.gts - rel.lts  # the greater side minus the lesser: >= 0 where the relation holds
        key = "m" + sp.srepr(gap)
        f = _FUNCS.get(key)
        if f is None:
            f = _FUNCS[key] = sp.lambdify([V_REF, OMEGA_REF], gap, ["scipy", "numpy"])
        return np.broadcast_to(np.asarray(f(v_ref, omega_ref), dtype=float), shape)


def law_hypotheses(controller, invalid: str = "raise") -> tuple:
    """The hypotheses a law's dissipation terms declare, as :class:`Hypothesis`.

    ``invalid="raise"``: free text raises ParameterError (the pre-run check); ``"skip"``: it is left out
    (the derivations, whose claim eq20-sign fails on it with the reason).
    """
    from toolkit.model.ops import SYMPY

    x, y, th = sp.symbols("x_e y_e theta_e", real=True)
    out = []
    for t in controller.dissipation(x, y, th, V_REF, OMEGA_REF, ops=SYMPY):
        h = getattr(t, "hypothesis", "")
        if h is None or (isinstance(h, str) and not h):
            continue
        for one in h if isinstance(h, (tuple, list)) else (h,):
            try:
                rel = as_relation(one, f"{t.label}.hypothesis")
            except ParameterError:
                if invalid == "raise":
                    raise
                continue
            out.append(Hypothesis(f"{t.label}: weight >= 0", rel))
    return tuple(out)


def theorem1_hypotheses(controller, invalid: str = "raise") -> tuple:
    """Theorem 1's hypotheses on the references for ``controller`` (see the module docstring).

    Returns
    -------
    tuple of Hypothesis
        In the order: the set R, positivity of the saturation levels, (18b), (18c), the law's own.
    """
    from toolkit.controllers.base import Form15
    from toolkit.model.ops import SYMPY

    v_max, w_max = controller.v_max, controller.omega_max
    out = [
        Hypothesis("|v_ref| < v_max", sp.Lt(sp.Abs(V_REF), _exact(v_max))),
        Hypothesis("|omega_ref| < omega_max", sp.Lt(sp.Abs(OMEGA_REF), _exact(w_max))),
    ]
    if isinstance(controller, Form15):
        k_x, k_th = (_exact(g) for g in controller.gains(V_REF, OMEGA_REF, ops=SYMPY))
        k_y = _exact(controller.k_y)
        out += [
            Hypothesis("k_x(t) > 0 (18b)", sp.Gt(k_x, 0)),
            Hypothesis("k_theta(t) > 0 (18c)", sp.Gt(k_th, 0)),
            Hypothesis("|v_ref| + k_x <= v_max (18b)", sp.Le(k_x, _exact(v_max) - sp.Abs(V_REF))),
            Hypothesis(
                "|omega_ref| + k_y |v_ref| + k_theta <= omega_max (18c)",
                sp.Le(k_th, _exact(w_max) - sp.Abs(OMEGA_REF) - k_y * sp.Abs(V_REF)),
            ),
        ]
    out += list(law_hypotheses(controller, invalid))
    return tuple(out)


def _exact(x):
    x = sp.sympify(x)
    floats = x.atoms(sp.Float)
    return x.xreplace({f: sp.Rational(f"{float(f):.15g}") for f in floats}) if floats else x


def violations(hypotheses, v_ref, omega_ref):
    """``[(hypothesis, mask)]`` for each hypothesis with the samples where it is violated (True = violated)."""
    return [(h, ~h.holds_at(v_ref, omega_ref)) for h in hypotheses]
