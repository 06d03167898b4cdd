"""Design checks as assertions: Theorem 1 for a controller, a scenario's hypotheses, a profile's limits.

Each ``assert_*`` function raises :class:`AssertionError` whose message is the failing claim with its
counterexample, and returns a :class:`DesignReport` when everything holds, so a test reads::

    from toolkit.testing.assertions import assert_theorem1, assert_scenario

    def test_my_law():
        assert_theorem1(my_controller)          # every claim of the proof, from the code

    def test_layout():
        assert_scenario("crossroad.cftc.yaml")  # Theorem 1's hypotheses on every robot's reference

A verdict says exactly what was shown: a claim ``holds`` when it is proved symbolically,
``holds under hypotheses`` when it is proved under a stated hypothesis; hypotheses of a scenario are *checked* on
the sampled references (and on the profiles' exact grids), which is numerical evidence, labelled so. The pytest
plugin (:mod:`toolkit.testing.plugin`) runs the same checks, one test item per claim.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path as FsPath

from toolkit.errors import ParameterError

__all__ = [
    "Check",
    "DesignReport",
    "theorem1_checks",
    "scenario_checks",
    "profile_checks",
    "model_checks",
    "scenario_check_ids",
    "controller_check_ids",
    "MODEL_CHECK_IDS",
    "assert_theorem1",
    "assert_scenario",
    "assert_profile",
]


def plural(n: int, word: str, words: str | None = None) -> str:
    """``1 hazard``, ``2 hazards``: a count with its noun in the right number."""
    return f"{n} {word if n == 1 else (words or word + 's')}"


@dataclass(frozen=True)
class Check:
    """One checked claim, hypothesis or hazard.

    Attributes
    ----------
    id : str
        Readable id, ``theorem1::robot-3::eq18b`` or ``theorem1::paper-32::eq20``.
    claim : str
        What is claimed, in words.
    verdict : str
        ``holds``, ``holds under assumptions``, ``checked numerically``, ``not applicable`` or ``fails``.
    message : str
        Why it fails, or why it does not apply (empty when it holds); never a repeat of ``claim``.
    counterexample : dict or None
        Where it fails: a point of the error space, or a robot, a time and a value.
    """

    id: str
    claim: str
    verdict: str
    message: str = ""
    counterexample: dict | None = None

    @property
    def ok(self) -> bool:
        """False only for a refuted check (``fails``)."""
        return self.verdict != "fails"

    @property
    def applies(self) -> bool:
        """False for a check that does not apply to the design (``not applicable``): never counted as a pass."""
        return self.verdict != "not applicable"

    def failure_text(self, with_id: bool = True) -> str:
        """The message an assertion shows: the claim, why it fails, the counterexample (each once)."""
        text = f"{self.id}: {self.claim}: FAILS" if with_id else f"{self.claim}: FAILS"
        if self.message and self.message != self.claim:
            text += f": {self.message}"
        if self.counterexample:
            text += f"; counterexample: {json.dumps(self.counterexample, sort_keys=True, default=str)[:400]}"
        return text


@dataclass(frozen=True)
class DesignReport:
    """The checks of one design (a controller, a scenario, a profile) and the object checked.

    Attributes
    ----------
    subject, kind : str
        The design's name and ``"controller"``, ``"scenario"`` or ``"profile"``.
    checks : tuple of Check
        Every check, in order; ``ok`` when none fails.
    result : object
        What was computed: the scenario's ``AssumptionReport``, the planned ``Profile``, or None.
    """

    subject: str
    kind: str
    checks: tuple
    result: object = field(default=None, repr=False, compare=False)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)

    @property
    def failures(self) -> list:
        return [c for c in self.checks if not c.ok]

    @property
    def skipped(self) -> list:
        """The checks that do not apply to this design (neither passed nor failed)."""
        return [c for c in self.checks if not c.applies]

    def _tally(self) -> str:
        bad, na = len(self.failures), len(self.skipped)
        if not bad and not na:
            return "all hold"
        parts = [f"{bad} FAIL"] if bad else ["all that apply hold"]
        if na:
            parts.append(f"{na} not applicable")
        return ", ".join(parts)

    def __repr__(self) -> str:
        return f"DesignReport({self.kind} {self.subject!r}: {plural(len(self.checks), 'check')}, {self._tally()})"

    def _repr_markdown_(self) -> str:
        rows = [
            f"**{self.kind} `{self.subject}`**: {plural(len(self.checks), 'check')}, {self._tally()}",
            "",
            "| check | verdict | detail |",
            "|---|---|---|",
        ]
        for c in self.checks:
            rows.append(f"| `{c.id}` | {c.verdict} | {c.message.replace('|', '/') or c.claim} |")
        return "\n".join(rows)

    def _repr_html_(self) -> str:
        import html

        body = "".join(
            f"<tr><td><code>{html.escape(c.id)}</code></td><td>{html.escape(c.verdict)}</td>"
            f"<td>{html.escape(c.message or c.claim)}</td></tr>"
            for c in self.checks
        )
        return (
            f"<p><b>{html.escape(self.kind)} <code>{html.escape(self.subject)}</code></b>: "
            f"{plural(len(self.checks), 'check')}, {html.escape(self._tally())}</p>"
            f"<table><tr><th>check</th><th>verdict</th><th>detail</th></tr>{body}</table>"
        )


def _raise_if_failed(report: DesignReport) -> DesignReport:
    if not report.ok:
        lines = [c.failure_text() for c in report.failures]
        raise AssertionError(
            f"{report.kind} {report.subject!r}: {len(lines)} of {plural(len(report.checks), 'check')} "
            f"{'fails' if len(lines) == 1 else 'fail'}\n" + "\n".join(lines)
        )
    return report


# ---------------------------------------------------------------- Theorem 1
# The ids are known before anything is computed (the pytest plugin collects them without SymPy);
# tests/test_pytest_plugin.py checks them against what the derivations produce.
MODEL_CHECK_IDS = ("eq4", "eq5", "eq16", "eq17", "eq12", "eq10a", "eq10b")
_CONTROLLER_CHECK_IDS = (
    "hypotheses",
    "eq19",
    "eq20",
    "eq20-sign",
    "eq25",
    "eq27",
    "eq22-24",
    "eq18-14",
    "worst-case",
    "eq14",
    "zero-set",
    "backends",
)
# The form-free claims, and the claim of the form (15) that decides the same hypothesis instead.
_FORM_FREE = {"eq14": "eq18-14", "zero-set": "eq22-24"}


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", text).strip("-").lower() or "check"


def controller_check_ids(name: str) -> list:
    """The ids of :func:`theorem1_checks` for one controller (without the model's), computed from nothing."""
    return [f"theorem1::{_slug(name)}::{c}" for c in (*_CONTROLLER_CHECK_IDS, "shapes", "verdict")]


def _claim_check(c, cid: str) -> Check:
    import sympy as sp

    verdict = str(getattr(c.verdict, "value", c.verdict))
    claim = f"{c.equation} {c.title}".strip()
    msg = ""
    if verdict == "fails":
        msg = "refuted"
        if c.residual is not None:
            msg = f"residual {sp.sstr(c.residual)[:300]} (should be 0)"
        elif c.note:
            msg = " ".join(c.note.split())[:300]
    elif verdict == "not applicable":
        msg = " ".join((c.note or "the claim does not apply to this law").split())
    return Check(cid, claim, verdict, msg, c.counterexample if verdict == "fails" else None)


_SHAPES_SEEN: dict = {}  # S-membership decided per expression: shared by every controller of a session


def model_checks() -> list:
    """The claims about the model and the built-in shaping functions (the same for every controller)."""
    import derivations
    from derivations.theorem1 import functions, kinematics

    claims = [f() for f in kinematics.CLAIMS + functions.CLAIMS]
    built_in = {}
    claims += derivations.shape_claims([], built_in)
    _SHAPES_SEEN.update(built_in)
    return [_claim_check(c, f"theorem1::model::{_slug(c.id)}") for c in claims]


def _controller_checks(controller, name: str) -> list:
    import derivations

    seen = dict(_SHAPES_SEEN)
    if not seen:
        derivations.shape_claims([], seen)
        _SHAPES_SEEN.update(seen)
    try:
        from derivations.engine.forms import exact_controller
        from derivations.theorem1 import bounds

        bounds.unit_shapes(exact_controller(controller))
        readable = ""
    except Exception as exc:  # noqa: BLE001 - the shapes cannot be decided: that check fails, with the reason
        readable = f"the law's unit shapes cannot be read ({type(exc).__name__}: {' '.join(str(exc).split())[:200]})"
    used: dict = {}
    shapes = derivations.shape_claims([(name, controller)], seen, used=used)
    claims = derivations.controller_claims(controller, name)
    by_key = {c.id.split("/", 1)[1] if "/" in c.id else c.id: c for c in claims}
    out = []
    for key in _CONTROLLER_CHECK_IDS:
        cid = f"theorem1::{_slug(name)}::{key}"
        if key in by_key:
            out.append(_claim_check(by_key[key], cid))
        elif key in _FORM_FREE:
            # a law of the form (15): the hypothesis is decided by its own claim, so this item does not apply
            out.append(Check(cid, key, "not applicable", f"decided by {_FORM_FREE[key]} for a law of the form (15)"))
        else:
            out.append(Check(cid, key, "fails", "the derivations produced no such claim for this law"))
    cid = f"theorem1::{_slug(name)}::shapes"
    claim = "every other unit shape of the dissipation terms is in S (9)"
    if readable:
        out.append(Check(cid, claim, "fails", readable))
    elif not shapes:
        out.append(Check(cid, claim, "not applicable", "the law uses only the built-in shapes (10a), (10b)"))
    else:
        parts = [_claim_check(c, c.id) for c in shapes]
        bad = [c for c in parts if not c.ok]
        from derivations.engine.claim import combine

        verdict = str(combine(*(c.verdict for c in parts)))
        msg = "; ".join(f"{c.id}: {c.message}" for c in bad) if bad else ", ".join(c.id for c in parts)
        out.append(Check(cid, claim, verdict, msg, bad[0].counterexample if bad else None))
    out.append(_verdict_check(name, claims, list(seen.values()), used.get(name, [])))
    return out


def _verdict_check(name: str, claims, shapes, shape_ids) -> Check:
    """Theorem 1 as a whole for the law: passes only when established (every hypothesis proved).

    A refuted law fails with the failing claims; a law that is not established (some hypothesis only
    checked numerically, or not applicable with no form-free replacement) fails too, saying that
    nothing was refuted, so a CI gate never passes what is not proved.
    """
    from derivations.theorem1.verdict import ESTABLISHED, REFUTED, overall

    v = overall([*shapes, *claims], name, shape_ids)
    cid = f"theorem1::{_slug(name)}::verdict"
    claim = "Theorem 1 established for the law (every hypothesis proved)"
    if v.verdict == ESTABLISHED:
        msg = "under assumptions on the references: " + "; ".join(v.assumptions) if v.assumptions else ""
        return Check(cid, claim, "holds under assumptions" if v.assumptions else "holds", msg)
    if v.verdict == REFUTED:
        return Check(cid, claim, "fails", "refuted by " + ", ".join(v.failed))
    return Check(cid, claim, "fails", "not established (nothing refuted): " + "; ".join(v.missing)[:600])


def theorem1_checks(controller, name: str = "user", model: bool = True) -> DesignReport:
    """Every claim of Theorem 1's proof for ``controller`` (the derivations run on its own code).

    Parameters
    ----------
    controller : Kostic2009-like
        The law with its proof data.
    name : str
        Subject name in the ids, ``theorem1::<name>::eq20``.
    model : bool
        Also the claims about the model and the built-in shapes, ``theorem1::model::eq4`` (the same for
        every controller: the pytest plugin collects them once).

    Returns
    -------
    DesignReport
        Kind ``"controller"``, one check per claim; ``result`` is None.
    """
    checks = (model_checks() if model else []) + _controller_checks(controller, name)
    return DesignReport(name, "controller", tuple(checks), None)


def assert_theorem1(controller, name: str = "user") -> DesignReport:
    """Assert every claim of Theorem 1 for ``controller``; return the report.

    Parameters
    ----------
    controller : Kostic2009-like
        An object with the call and the proof data (``lyapunov``, ``dissipation``),
        or a zero-argument factory of one.
    name : str
        Subject name in the claim ids.

    Returns
    -------
    DesignReport
        The report of :func:`theorem1_checks` (model claims included), when no check fails.

    Raises
    ------
    AssertionError
        One line per failing claim: its equation, the residual, the counterexample.
    """
    if callable(controller) and not hasattr(controller, "lyapunov"):
        controller = controller()
    return _raise_if_failed(theorem1_checks(controller, name))


# ---------------------------------------------------------------- scenarios
_HYPOTHESES = (
    ("eq14-v", "|v_ref| < v_max"),
    ("eq14-omega", "|omega_ref| < omega_max"),
    ("eq18b", "k_x(t) > 0 and |v_ref| + k_x <= v_max (18b)"),
    ("eq18c", "k_theta(t) > 0 and |omega_ref| + k_y |v_ref| + k_theta <= omega_max (18c)"),
    ("uniform-continuity", "v_ref uniformly continuous (|dv_ref/dt| <= a_ref_max)"),
)


def _hypothesis_slug(hyp: str) -> str:
    if "(18b)" in hyp:
        return "eq18b"
    if "(18c)" in hyp:
        return "eq18c"
    if "uniformly" in hyp:
        return "uniform-continuity"
    if "omega_max" in hyp:
        return "eq14-omega"
    if "v_max" in hyp:
        return "eq14-v"
    return _slug(hyp)


def _load(scenario):
    from toolkit.scenarios.schema import Scenario, load_scenario

    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, FsPath)):
        return load_scenario(str(scenario))
    raise ParameterError(f"scenario: must be a Scenario, a file or a built-in name, got {type(scenario).__name__}")


def scenario_check_ids(names) -> list:
    """The ids of :func:`scenario_checks` for robots ``names``, computed from the names alone."""
    ids = [f"theorem1::robot-{_slug(str(n))}::{slug}" for n in names for slug, _ in _HYPOTHESES]
    return ids + ["hazards::initial-overlap", "hazards::predicted", "safety::verdict"]


def scenario_checks(scenario, certified: bool = False) -> DesignReport:
    """Theorem 1's hypotheses on each robot's desired reference, the overlap at t = 0, and the safety analysis.

    Parameters
    ----------
    scenario : Scenario, str or os.PathLike
        A scenario, a scenario file or a built-in name.
    certified : bool
        Demand the safety analysis's verdict ``certified``, not only no predicted hazard.

    Returns
    -------
    DesignReport
        Checks with the ids :func:`scenario_check_ids` of the robots' names: five hypotheses per robot, then
        ``hazards::initial-overlap``, ``hazards::predicted`` (the dry run's blocking hazards, each named in the
        message as ``hazards::<kind>::<robots>``) and ``safety::verdict``. When robots overlap at t = 0 the last
        two are ``not applicable``: that one failure is the cause of every other. ``result``: the
        ``AssumptionReport`` of the desired references (violations with their times [s]).
    """
    from toolkit.verify.check import desired_check, initial_overlaps

    sc = _load(scenario)
    rep = desired_check(sc)
    checks = []
    text = dict(_HYPOTHESES)
    for r in rep.robots:
        by = {}
        for v in r.violations:
            by.setdefault(_hypothesis_slug(v.hypothesis), []).append(v)
        extra = sorted(set(by) - set(text))
        for slug, _ in _HYPOTHESES:
            vs = by.get(slug, [])
            if slug == "eq14-v":  # a hypothesis outside the five (none for the kostic2009 law) is not lost
                vs = vs + [v for e in extra for v in by[e]]
            cid = f"theorem1::robot-{_slug(r.robot)}::{slug}"
            if not vs:
                checks.append(Check(cid, text[slug], "checked numerically"))
                continue
            v = min(vs, key=lambda v: v.time)
            checks.append(
                Check(
                    cid,
                    text[slug],
                    "fails",
                    "; ".join(str(w) for w in vs[:3]) + (f"; and {len(vs) - 3} more" if len(vs) > 3 else ""),
                    {"robot": v.robot, "time": v.time, "value": v.value, "limit": v.limit},
                )
            )
    setup = sc.setup()
    hits = initial_overlaps(sc.names, setup.initial_pose[0], setup.initial_pose[1], sc.diameter)
    claim = f"no two robots closer than D = {sc.diameter:g} m at t = 0"
    if hits:
        a, b, d = hits[0]
        pairs = ", ".join(f"{x}-{y}" for x, y, _ in hits)
        checks.append(
            Check(
                "hazards::initial-overlap",
                claim,
                "fails",
                f"robots {pairs} overlap at t = 0",
                {"robots": [a, b], "distance": d, "diameter": sc.diameter},
            )
        )
        why = f"robots {pairs} overlap at t = 0 (hazards::initial-overlap): the analysis starts from a collision"
        checks.append(Check("hazards::predicted", _PREDICTED, "not applicable", why))
        checks.append(Check("safety::verdict", _verdict_claim(sc.method, certified), "not applicable", why))
    else:
        checks.append(Check("hazards::initial-overlap", claim, "holds"))
        checks += _safety_checks(sc, setup, certified)
    return DesignReport(sc.name, "scenario", tuple(checks), rep)


_PREDICTED = "the dry run under perfect tracking predicts no blocking hazard"


def _verdict_claim(method, certified):
    return (
        f"safety analysis ({method} coordination): certified collision-free"
        if certified
        else f"safety analysis ({method} coordination): no hazard predicted"
    )


def _safety_checks(sc, setup, certified: bool) -> list:
    """The safety analysis (:mod:`toolkit.verify.safety`): the predicted hazards, and its verdict."""
    from toolkit.verify.safety import Verdict, analyse

    saf = analyse(setup, sc.method)  # the same analysis as toolkit.verify.check.safety_analysis, on this setup
    named = []
    seen: dict = {}
    for h in saf.hazards:
        slug = f"hazards::{h.kind.name.lower().replace('_', '-')}::{'-'.join(_slug(r) for r in h.robots)}"
        seen[slug] = seen.get(slug, 0) + 1
        named.append((slug if seen[slug] == 1 else f"{slug}::{seen[slug]}", h))
    blocking = [(cid, h) for cid, h in named if h.blocking]
    if blocking:
        first = blocking[0][1]
        out = [
            Check(
                "hazards::predicted",
                _PREDICTED,
                "fails",
                f"{plural(len(blocking), 'blocking hazard')} predicted: "
                + "; ".join(f"{cid}: {h.describe()}" for cid, h in blocking),
                {
                    "robots": list(first.robots),
                    "time": first.time,
                    "where": None if first.where is None else list(first.where),
                },
            )
        ]
    else:
        others = ", ".join(cid for cid, _ in named)
        out = [
            Check(
                "hazards::predicted",
                _PREDICTED,
                "checked numerically",
                f"non-blocking: {others}" if others else "",
            )
        ]
    claim = _verdict_claim(saf.method, certified)
    reason = " ".join(saf.reasons)
    if saf.verdict is Verdict.FAILS:
        n = len(blocking) or len(saf.hazards)
        out.append(Check("safety::verdict", claim, "fails", f"verdict fails ({plural(n, 'hazard')} predicted)"))
    elif certified and saf.verdict is not Verdict.CERTIFIED:
        out.append(Check("safety::verdict", claim, "fails", f"verdict {saf.verdict.value}, not certified: {reason}"))
    elif saf.verdict is Verdict.CERTIFIED:
        out.append(Check("safety::verdict", claim, "holds under assumptions", reason))
    else:
        out.append(Check("safety::verdict", claim, "checked numerically", reason))
    return out


def assert_scenario(scenario_or_file, certified: bool = False) -> DesignReport:
    """Assert Theorem 1's hypotheses on every robot of a scenario (and no overlap at t = 0); return the report.

    Parameters
    ----------
    scenario_or_file : Scenario, str or os.PathLike
        A scenario, a scenario file or a built-in name.
    certified : bool
        Also demand the verdict ``certified`` of the safety analysis (planned coordination, every tube margin
        positive, Theorem 1's hypotheses on the coordinated references).

    Returns
    -------
    DesignReport
        The report of :func:`scenario_checks`, when no check fails.
    """
    return _raise_if_failed(scenario_checks(scenario_or_file, certified))


# ---------------------------------------------------------------- profiles
def profile_checks(path, limits, tol: float = 1e-9, **plan) -> DesignReport:
    """Plan the profile and check every limit at every grid point, independently of the planner.

    Parameters
    ----------
    path, limits, **plan
        As for :func:`assert_profile`.
    tol : float
        Relative and absolute slack of each limit (a value fails above ``limit (1 + tol) + tol``).

    Returns
    -------
    DesignReport
        Kind ``"profile"``: ``profile::feasible``, then ``v-max`` [m/s], ``omega-max`` and ``eq18c`` [rad/s],
        ``a-max`` and ``a-lat`` [m/s^2] when limited, ``v-start`` and ``v-end``; a failure names ``s`` [m].
        ``result``: the planned ``Profile`` (None when infeasible).
    """
    import numpy as np

    from toolkit.errors import InfeasibleError
    from toolkit.paths.chain import Path, load_path
    from toolkit.paths.profiles import ProfileLimits, plan_profile

    p = path if isinstance(path, Path) else load_path(path)
    lim = limits if isinstance(limits, ProfileLimits) else ProfileLimits(**dict(limits))
    subject = getattr(path, "name", None) or str(path) if not isinstance(path, Path) else repr(p)
    try:
        prof = plan_profile(p, lim, **plan)
    except InfeasibleError as exc:
        ce = None if exc.s is None else {"s": exc.s}
        return DesignReport(
            str(subject),
            "profile",
            (Check("profile::feasible", "a profile within the limits exists", "fails", str(exc), ce),),
            None,
        )
    s, v = prof.s, prof.v
    kappa = p.curvature(s, side="max")
    caps = [
        ("v-max", "v <= v_max - m_x (18b)", v, lim.v_max - lim.m_x),
        ("omega-max", "|kappa| v <= omega_max (14)", np.abs(kappa) * v, lim.omega_max),
        (
            "eq18c",
            "(|kappa| + k_y) v <= omega_max - m_theta (18c)",
            (np.abs(kappa) + lim.k_y) * v,
            lim.omega_max - lim.m_theta,
        ),
    ]
    if lim.a_max is not None:
        caps.append(("a-max", "|a| <= a_max", np.abs(np.append(prof.a, 0.0)), lim.a_max))
    if lim.a_lat is not None:
        caps.append(("a-lat", "|kappa| v^2 <= a_lat", np.abs(kappa) * v**2, lim.a_lat))
    checks = [Check("profile::feasible", "a profile within the limits exists", "holds")]
    for cid, claim, val, limit in caps:
        over = np.flatnonzero(val > limit * (1 + tol) + tol)
        if len(over):
            k = int(over[np.argmax(val[over] - limit)])
            checks.append(
                Check(
                    f"profile::{cid}",
                    claim,
                    "fails",
                    f"{val[k]:.6g} > {limit:.6g} at s = {s[k]:.6g} m",
                    {"s": float(s[k]), "value": float(val[k]), "limit": float(limit)},
                )
            )
        else:
            checks.append(Check(f"profile::{cid}", claim, "checked numerically"))
    for cid, claim, got, want in (
        ("v-start", "v(0) = v_start", v[0], lim.v_start),
        ("v-end", "v(L) = v_end", v[-1], lim.v_end),
    ):
        ok = math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12)
        checks.append(
            Check(
                f"profile::{cid}",
                claim,
                "checked numerically" if ok else "fails",
                "" if ok else f"{got:.6g} != {want:.6g}",
                None if ok else {"value": float(got)},
            )
        )
    return DesignReport(str(subject), "profile", tuple(checks), prof)


def assert_profile(path, limits, **plan) -> DesignReport:
    """Assert that the fastest profile along ``path`` exists and stays within ``limits``; return the report.

    Parameters
    ----------
    path : Path, str or os.PathLike
        A path or a path YAML file.
    limits : ProfileLimits or mapping
        The limits (a mapping is passed to :class:`~toolkit.paths.profiles.ProfileLimits`).
    **plan
        ``solver``, ``grid``, ``smooth`` of :func:`~toolkit.paths.profiles.plan_profile`.

    Returns
    -------
    DesignReport
        The report of :func:`profile_checks`, when no check fails.
    """
    return _raise_if_failed(profile_checks(path, limits, **plan))
