"""Theorem 1's hypotheses on the references, written once as data.

A controller's hypotheses are relations in the reference velocities
``v_ref``, ``omega_ref`` (and its own constants). The same objects serve three
readers: the derivations (``derivations/theorem1/bounds.py`` proves each one from the
declared domain or lists it as an unproved assumption), the pre-run check
(:func:`toolkit.fleet.assumptions.check_references`) and the online check
(:class:`toolkit.fleet.online.OnlineCheck`), which evaluate them on sampled
references. A user law with other hypotheses is then checked in a fleet
without editing the harness. The toolkit's own hypotheses are :class:`Comparison` s, each side written
once against a math namespace (:mod:`toolkit.model.ops`): NumPy evaluates them on the samples (no SymPy
on the check's path), SymPy gives the relation the derivations prove (``Hypothesis.relation``).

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

import functools
from dataclasses import dataclass

import numpy as np

from toolkit.errors import ParameterError
from toolkit.model.ops import NUMPY, SYMPY

__all__ = [
    "V_REF",  # noqa: F822 - SymPy, made on first use (the module's __getattr__)
    "OMEGA_REF",  # noqa: F822 - SymPy, made on first use (the module's __getattr__)
    "T",  # noqa: F822 - SymPy, made on first use (the module's __getattr__)
    "V_REF_DOT",  # noqa: F822 - SymPy, made on first use (the module's __getattr__)
    "OMEGA_REF_DOT",  # noqa: F822 - SymPy, made on first use (the module's __getattr__)
    "EXTRA_SYMBOLS",  # noqa: F822 - SymPy, made on first use (the module's __getattr__)
    "VOCABULARY",  # noqa: F822 - SymPy, made on first use (the module's __getattr__)
    "Comparison",
    "Hypothesis",
    "as_relation",
    "theorem1_hypotheses",
    "violations",
    "law_hypotheses",
    "tex",
    "HypothesisSet",
    "reduce_hypotheses",
    "STATE_NAMES",
]


@functools.cache
def _symbols() -> dict:
    """The SymPy symbols of this module, made on first use (SymPy is imported only by its symbolic readers)."""
    import sympy as sp

    out = {
        "V_REF": sp.Symbol("v_ref", real=True),
        "OMEGA_REF": sp.Symbol("omega_ref", real=True),
        #: The time [s] and the reference accelerations [m/s^2, rad/s^2], for laws that take them (issue 30).
        "T": sp.Symbol("t", nonnegative=True),
        "V_REF_DOT": sp.Symbol("v_ref_dot", real=True),
        "OMEGA_REF_DOT": sp.Symbol("omega_ref_dot", real=True),
    }
    out["EXTRA_SYMBOLS"] = {"t": out["T"], "v_ref_dot": out["V_REF_DOT"], "omega_ref_dot": out["OMEGA_REF_DOT"]}
    return out


@functools.cache
def _vocabulary() -> dict:
    """:data:`VOCABULARY`: the vocabulary's comparisons as SymPy relations."""
    return {k: c.relation() for k, c in _VOCABULARY.items()}


def __getattr__(name):
    """``V_REF``, ``OMEGA_REF``, ``T``, ``V_REF_DOT``, ``OMEGA_REF_DOT``, ``EXTRA_SYMBOLS``, ``VOCABULARY`` (SymPy)."""
    if name == "VOCABULARY":
        return _vocabulary()
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return _symbols()[name]


_LAZY = frozenset({"V_REF", "OMEGA_REF", "T", "V_REF_DOT", "OMEGA_REF_DOT", "EXTRA_SYMBOLS", "VOCABULARY"})

_COMPARE = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal}


class Comparison:
    """``lhs(v_ref, omega_ref) <op> rhs(v_ref, omega_ref)``, each side written once against a math namespace.

    NumPy evaluates it on sampled references (the pre-run and online checks, without SymPy); SymPy gives the
    relation the derivations prove (:meth:`relation`, floats replaced by the exact binary values they hold).

    Parameters
    ----------
    op : {"<", "<=", ">", ">="}
        The comparison.
    lhs, rhs : callable or number
        ``side(v_ref, omega_ref, ops)`` in the references [m/s, rad/s] and the namespace ``ops``
        (:mod:`toolkit.model.ops`), or a constant.
    """

    __slots__ = ("op", "lhs", "rhs")

    def __init__(self, op: str, lhs, rhs):
        if op not in _COMPARE:
            raise ParameterError(f"comparison: op must be one of {', '.join(_COMPARE)}, got {op!r}")
        self.op, self.lhs, self.rhs = op, lhs, rhs

    @staticmethod
    def _side(f, v_ref, omega_ref, ops):
        return f(v_ref, omega_ref, ops) if callable(f) else f

    def sides(self, v_ref, omega_ref):
        """Both sides evaluated by NumPy on the references (float arrays, unbroadcast).

        Parameters
        ----------
        v_ref, omega_ref : array_like
            Reference velocities [m/s, rad/s].

        Returns
        -------
        tuple of ndarray
            ``(lhs, rhs)``; raises TypeError or ValueError when a side is not a number (a symbolic constant).
        """
        with np.errstate(all="ignore"):
            a = np.asarray(self._side(self.lhs, v_ref, omega_ref, NUMPY), dtype=float)
            b = np.asarray(self._side(self.rhs, v_ref, omega_ref, NUMPY), dtype=float)
        return a, b

    def relation(self):
        """The SymPy relation in :data:`V_REF`, :data:`OMEGA_REF` (``sympy.true``/``false`` when SymPy decides it).

        Returns
        -------
        sympy relation or sympy boolean
        """
        import sympy as sp

        sym = _symbols()
        v, w = sym["V_REF"], sym["OMEGA_REF"]
        a = _exact(self._side(self.lhs, v, w, SYMPY))
        b = _exact(self._side(self.rhs, v, w, SYMPY))
        return {"<": sp.Lt, "<=": sp.Le, ">": sp.Gt, ">=": sp.Ge}[self.op](a, b)


#: The closed vocabulary of hypotheses that may be written as strings (as SymPy relations: :data:`VOCABULARY`).
_VOCABULARY = {
    f"{name} {op} 0": Comparison(op, (lambda v, w, ops: v) if name == "v_ref" else (lambda v, w, ops: w), 0)
    for name in ("v_ref", "omega_ref")
    for op in (">=", ">", "<=", "<")
}


def tex(expr) -> str:
    """LaTeX with the paper's names (``v_{\\mathrm{ref}}``, ``\\omega_{\\max}``) and ``\\ge``, ``\\le``."""
    import sympy as sp

    sym = _symbols()
    names = {sym["V_REF"]: r"v_{\mathrm{ref}}", sym["OMEGA_REF"]: r"\omega_{\mathrm{ref}}"}
    for s_ in getattr(expr, "free_symbols", ()):
        if s_.name in ("v_max", "omega_max"):
            names[s_] = r"v_{\max}" if s_.name == "v_max" else r"\omega_{\max}"
    out = sp.latex(expr, symbol_names=names)
    return out.replace(r"\geq", r"\ge").replace(r"\leq", r"\le")


def _vocabulary_key(h: str) -> str:
    return " ".join(
        h.replace(r"\mathrm{ref}", "ref")
        .replace("{", "")
        .replace("}", "")
        .replace(r"\ge", ">=")
        .replace(r"\le", "<=")
        .split()
    )


def as_relation(h, field: str = "hypothesis"):
    """A hypothesis as a SymPy relation (or ``sympy.true``/``false``); free text raises ParameterError."""
    import sympy as sp

    if isinstance(h, Hypothesis):
        return h.relation
    if isinstance(h, str):
        key = _vocabulary_key(h)
        if key in _VOCABULARY:
            return _vocabulary()[key]
        words = ", ".join(repr(k) for k in _VOCABULARY)
        raise ParameterError(f"{field}: {h!r} is not a SymPy relation nor one of the vocabulary {words}")
    if isinstance(h, (sp.core.relational.Relational, sp.logic.boolalg.BooleanAtom)):
        return h
    if isinstance(h, sp.And) and all(isinstance(a, sp.core.relational.Relational) for a in h.args):
        return h  # a conjunction of relations: split by law_hypotheses
    raise ParameterError(f"{field}: must be a SymPy relation or a vocabulary string, got {type(h).__name__}")


class Hypothesis:
    """One hypothesis on the references: a name (the paper's label) and a relation.

    Parameters
    ----------
    name : str
        E.g. ``"(18b)"``, ``"|v_ref| < v_max"``.
    relation : sympy relation, optional
        In :data:`V_REF`, :data:`OMEGA_REF` and the law's constants (a law's own SymPy hypothesis).
    comparison : Comparison, optional
        The same written once against a math namespace (the toolkit's own hypotheses): NumPy evaluates it
        without SymPy, and :attr:`relation` is its SymPy form, built on first use.

    Attributes
    ----------
    relation : sympy relation
        The relation (or ``sympy.true``/``false``).
    """

    __slots__ = ("name", "_relation", "comparison")

    def __init__(self, name: str, relation=None, comparison: Comparison | None = None):
        if relation is None and comparison is None:
            raise ParameterError(f"hypothesis {name}: give a relation or a comparison")
        self.name, self._relation, self.comparison = name, relation, comparison

    @property
    def relation(self):
        if self._relation is None:
            self._relation = self.comparison.relation()
        return self._relation

    def __eq__(self, other):
        if not isinstance(other, Hypothesis):
            return NotImplemented
        return self.name == other.name and self.relation == other.relation

    def __hash__(self):
        return hash(self.name)

    def __repr__(self) -> str:
        return f"Hypothesis(name={self.name!r}, relation={self.relation!r})"

    def latex(self) -> str:
        return tex(self.relation)

    def _sides(self, v_ref, omega_ref):
        """NumPy's ``(lhs, rhs)`` of the comparison, or None (a SymPy relation, or a symbolic constant)."""
        if self.comparison is None:
            return None
        try:
            return self.comparison.sides(v_ref, omega_ref)
        except (TypeError, ValueError):  # a symbolic constant: the SymPy path says which
            return None

    def holds_at(self, v_ref, omega_ref) -> np.ndarray:
        """Boolean array: where the sampled references satisfy the relation (shape of the broadcast inputs)."""
        v_ref, omega_ref = np.asarray(v_ref, dtype=float), np.asarray(omega_ref, dtype=float)
        shape = np.broadcast_shapes(v_ref.shape, omega_ref.shape)
        ab = self._sides(v_ref, omega_ref)
        if ab is not None:
            return np.broadcast_to(_COMPARE[self.comparison.op](*ab), shape)
        import sympy as sp

        sym = _symbols()
        V_REF, OMEGA_REF = sym["V_REF"], sym["OMEGA_REF"]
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
        v_ref, omega_ref = np.asarray(v_ref, dtype=float), np.asarray(omega_ref, dtype=float)
        shape = np.broadcast_shapes(v_ref.shape, omega_ref.shape)
        ab = self._sides(v_ref, omega_ref)
        if ab is not None:
            a, b = ab
            with np.errstate(all="ignore"):
                gap = b - a if self.comparison.op in ("<", "<=") else a - b
            return np.broadcast_to(gap, shape)
        import sympy as sp

        sym = _symbols()
        rel = self.relation
        if not isinstance(rel, sp.core.relational.Relational):
            return np.full(shape, np.inf if rel else -np.inf)
        gap = rel.gts - rel.lts  # the greater side minus the lesser: >= 0 where the relation holds
        key = "m" + sp.srepr(gap)
        f = _FUNCS.get(key)
        if f is None:
            f = _FUNCS[key] = sp.lambdify([sym["V_REF"], sym["OMEGA_REF"]], gap, ["scipy", "numpy"])
        return np.broadcast_to(np.asarray(f(v_ref, omega_ref), dtype=float), shape)


_FUNCS: dict = {}


def _declared(controller, ops, args):
    """The ``hypothesis`` attributes of the law's dissipation terms called with ``args`` in ``ops``: (label, h)."""
    out = []
    for t in controller.dissipation(*args, ops=ops):
        h = getattr(t, "hypothesis", "")
        if h is None or (isinstance(h, str) and not h):
            continue
        out += [(t.label, one) for one in (h if isinstance(h, (tuple, list)) else (h,))]
    return out


def law_hypotheses(controller, invalid: str = "raise") -> tuple:
    """The hypotheses a law's dissipation terms declare, as :class:`Hypothesis`.

    ``invalid="raise"``: free text raises ParameterError (the pre-run check); ``"skip"``: it is left out
    (the derivations, whose claim eq20-sign fails on it with the reason). A law whose terms declare only
    vocabulary strings is read without SymPy (its terms evaluated by NumPy at a sample point); a law that
    declares SymPy relations, or whose terms NumPy cannot evaluate, symbolically.
    """
    try:
        with np.errstate(all="ignore"):
            # Arrays, not scalars: a law with extra arguments (t, reference accelerations) viewed by the claims then
            # gets them sampled, and this reading of its metadata is not logged as a call that held them fixed.
            declared = _declared(controller, NUMPY, tuple(np.full(1, 0.5) for _ in range(5)))
        numeric = all(isinstance(h, str) for _, h in declared)
    except Exception:  # a law NumPy cannot evaluate at that point: read its terms symbolically
        numeric = False
    if not numeric:
        import sympy as sp

        sym = _symbols()
        x, y, th = sp.symbols("x_e y_e theta_e", real=True)
        declared = _declared(controller, SYMPY, (x, y, th, sym["V_REF"], sym["OMEGA_REF"]))
    out = []
    for label, one in declared:
        if isinstance(one, str) and _vocabulary_key(one) in _VOCABULARY:
            out.append(Hypothesis(f"{label}: weight >= 0", comparison=_VOCABULARY[_vocabulary_key(one)]))
            continue
        try:
            rel = as_relation(one, f"{label}.hypothesis")
        except ParameterError:
            if invalid == "raise":
                raise
            continue
        import sympy as sp

        for part in rel.args if isinstance(rel, sp.And) else (rel,):
            out.append(Hypothesis(f"{label}: weight >= 0", part))
    return tuple(out)


STATE_NAMES = ("x_e", "y_e", "theta_e")


@dataclass(frozen=True)
class HypothesisSet:
    """The conjunction of a law's hypotheses on the references, reduced as a set.

    Attributes
    ----------
    status : str
        ``"positive measure"`` (a point of D strictly inside every relation was found, or the set is
        proved to contain an open set), ``"empty"``, ``"null"`` (measure zero in R: a point or a line),
        ``"state"`` (a hypothesis restricts the state: refused, Theorem 1 is global) or ``"undecided"``.
    reason : str
        One line: why.
    intervals : dict
        ``{"v_ref": Interval, "omega_ref": Interval}``: the conjunction of the one-reference relations.
    witness : tuple or None
        ``(v_ref, omega_ref)`` strictly inside D (for ``"positive measure"``).
    """

    status: str
    reason: str
    intervals: dict
    witness: tuple | None = None

    @property
    def refuted(self) -> bool:
        return self.status in ("empty", "null", "state")


def reduce_hypotheses(hypotheses, v_max, omega_max) -> HypothesisSet:
    """Reduce the conjunction of ``hypotheses`` with R = {|v_ref| < v_max, |omega_ref| < omega_max} as a set.

    One-reference relations are intersected exactly as intervals (``as_set``); the relations in both
    references are then decided on that box: a point strictly inside all of them (a grid of 81 x 81, the
    relations continuous, so a neighbourhood is inside: positive measure), or emptiness proved by SymPy's
    assumptions with each reference parametrised over its interval. A relation in the state is refused.
    """
    import sympy as sp

    sym = _symbols()
    V_REF, OMEGA_REF = sym["V_REF"], sym["OMEGA_REF"]
    v_max, omega_max = _exact(v_max), _exact(omega_max)
    if not (v_max.is_number and omega_max.is_number):
        return HypothesisSet("undecided", "the limits v_max, omega_max are symbolic constants", {})
    rels = []
    for h in hypotheses:
        rel = h.relation if isinstance(h, Hypothesis) else h
        name = h.name if isinstance(h, Hypothesis) else str(h)
        if rel is sp.true or rel is True:
            continue
        if rel is sp.false or rel is False:
            return HypothesisSet("empty", f"the hypothesis {name} is false", {})
        states = sorted(s_.name for s_ in rel.free_symbols if s_.name in STATE_NAMES)
        if states:
            return HypothesisSet(
                "state",
                f"the hypothesis {sp.sstr(rel)} restricts the state ({', '.join(states)}): refused, Theorem 1 is "
                "global, so hypotheses may restrict the references only",
                {},
            )
        others = sorted(s_.name for s_ in rel.free_symbols - {V_REF, OMEGA_REF})
        if others:
            return HypothesisSet("undecided", f"the hypothesis {sp.sstr(rel)} has symbolic constants {others}", {})
        rels.append(_exact(rel))
    box = {
        V_REF: sp.Interval.open(-v_max, v_max),
        OMEGA_REF: sp.Interval.open(-omega_max, omega_max),
    }
    multi = []
    for rel in rels:
        fs = rel.free_symbols & {V_REF, OMEGA_REF}
        if isinstance(rel, sp.Eq):
            return HypothesisSet(
                "null", f"the hypothesis {sp.sstr(rel)} is an equality: a set of measure zero in R", {}
            )
        if len(fs) == 1:
            (s_,) = fs
            try:
                st = rel.as_set()
            except Exception:  # not reducible to intervals: decided on the grid with the others
                multi.append(rel)
                continue
            box[s_] = sp.Intersection(box[s_], st)
        elif fs:
            multi.append(rel)
    names = {V_REF: "v_ref", OMEGA_REF: "omega_ref"}
    for s_, st in box.items():
        if st is sp.EmptySet:
            return HypothesisSet("empty", f"the hypotheses leave no {names[s_]} in R (empty intersection)", box)
        if st.measure == 0:
            return HypothesisSet(
                "null", f"the hypotheses leave only {names[s_]} in {sp.sstr(st)}: a set of measure zero in R", box
            )
    # a point strictly inside every relation, on a grid of the box
    import numpy as np

    def grid(st, n=81):
        lo, hi = float(st.inf), float(st.sup)
        return np.linspace(lo, hi, n)[1:-1] if hi > lo else np.array([])

    vv, ww = np.meshgrid(grid(box[V_REF]), grid(box[OMEGA_REF]), indexing="ij")
    vv, ww = vv.ravel(), ww.ravel()
    keep = np.ones(vv.shape, bool)
    for s_, st in box.items():  # the open interior of each interval (its end points have measure zero)
        pts = vv if s_ is V_REF else ww
        keep &= (pts > float(st.inf)) & (pts < float(st.sup))
    for rel in multi + [r for r in rels if r not in multi]:
        gap = rel.gts - rel.lts
        f = sp.lambdify([V_REF, OMEGA_REF], gap, ["scipy", "numpy"])
        with np.errstate(all="ignore"):
            keep &= np.broadcast_to(np.asarray(f(vv, ww), dtype=float), vv.shape) > 1e-12
    if keep.any():
        i = int(np.flatnonzero(keep)[keep.sum() // 2])
        return HypothesisSet(
            "positive measure",
            f"the conjunction holds strictly at (v_ref, omega_ref) = ({vv[i]:.6g}, {ww[i]:.6g}), hence on a "
            "neighbourhood: a set of positive measure",
            box,
            (float(vv[i]), float(ww[i])),
        )
    # no interior point on the grid: try to prove emptiness exactly
    p, q = sp.Symbol("p_", nonnegative=True), sp.Symbol("q_", nonnegative=True)
    sub = {}
    for s_, t in ((V_REF, p), (OMEGA_REF, q)):
        st = box[s_]
        if isinstance(st, sp.Interval):
            sub[s_] = st.inf + (st.sup - st.inf) * t / (1 + t)
    for rel in multi:
        gap = rel.gts - rel.lts
        g = sp.factor(sp.together(gap.xreplace(sub)))
        strict = isinstance(rel, (sp.StrictGreaterThan, sp.StrictLessThan))
        if (g.is_nonpositive if strict else g.is_negative) is True:
            return HypothesisSet(
                "empty",
                f"the hypothesis {sp.sstr(rel)} fails on the whole box "
                + ", ".join(f"{names[k]} in {sp.sstr(v)}" for k, v in box.items())
                + " left by the others (empty intersection)",
                box,
            )
    return HypothesisSet(
        "undecided", "no point strictly inside the conjunction was found and emptiness is not proved", box
    )


def theorem1_hypotheses(controller, invalid: str = "raise") -> tuple:
    """Theorem 1's hypotheses on the references for ``controller`` (see the module docstring).

    Each is a :class:`Comparison` written once in the law's own ``gains`` and limits: NumPy evaluates it (the
    pre-run and online checks), SymPy proves it (``Hypothesis.relation``).

    Returns
    -------
    tuple of Hypothesis
        In the order: the set R, positivity of the saturation levels, (18b), (18c), the law's own.
    """
    from toolkit.controllers.base import Form15

    law = float_law(controller)

    def const(name):  # SymPy reads the (exact) field of the view it was given; NumPy the law's own float
        exact, number = getattr(controller, name), getattr(law, name)
        return lambda v, w, ops: exact if getattr(ops, "name", None) == "sympy" else number

    v_max, w_max = const("v_max"), const("omega_max")
    out = [
        Hypothesis("|v_ref| < v_max", comparison=Comparison("<", lambda v, w, ops: ops.abs(v), v_max)),
        Hypothesis("|omega_ref| < omega_max", comparison=Comparison("<", lambda v, w, ops: ops.abs(w), w_max)),
    ]
    if isinstance(controller, Form15):
        k_y = const("k_y")

        def k_x(v, w, ops):
            return controller.gains(v, w, ops=ops)[0]

        def k_th(v, w, ops):
            return controller.gains(v, w, ops=ops)[1]

        out += [
            Hypothesis("k_x(t) > 0 (18b)", comparison=Comparison(">", k_x, 0)),
            Hypothesis("k_theta(t) > 0 (18c)", comparison=Comparison(">", k_th, 0)),
            Hypothesis(
                "|v_ref| + k_x <= v_max (18b)",
                comparison=Comparison("<=", k_x, lambda v, w, ops: v_max(v, w, ops) - ops.abs(v)),
            ),
            Hypothesis(
                "|omega_ref| + k_y |v_ref| + k_theta <= omega_max (18c)",
                comparison=Comparison(
                    "<=", k_th, lambda v, w, ops: w_max(v, w, ops) - ops.abs(w) - k_y(v, w, ops) * ops.abs(v)
                ),
            ),
        ]
    out += list(law_hypotheses(controller, invalid))
    return tuple(out)


#: The attribute of an exact view of a law (the derivations' ``exact_controller``) holding the law it was made from.
FLOAT_LAW = "__cftc_float_law__"


def float_law(controller):
    """The law an exact view was made from (what NumPy and CasADi evaluate), else ``controller`` itself."""
    return getattr(controller, "__dict__", {}).get(FLOAT_LAW, controller)


def _exact(x):
    import sympy as sp

    x = sp.sympify(x)
    floats = x.atoms(sp.Float)
    # the exact binary value of each double (a float in a law means the double it holds)
    return x.xreplace({f: sp.Rational(f) for f in floats if f.is_finite}) if floats else x


def violations(hypotheses, v_ref, omega_ref):
    """``[(hypothesis, mask)]`` for each hypothesis with the samples where it is violated (True = violated)."""
    return [(h, ~h.holds_at(v_ref, omega_ref)) for h in hypotheses]
