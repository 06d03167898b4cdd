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

import re
from pathlib import Path as FsPath

from toolkit.errors import ParameterError
from toolkit.testing.design import Check, DesignReport, plural
from toolkit.testing.design import raise_if_failed as _raise_if_failed
from toolkit.testing.profiles import assert_profile, profile_checks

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
        f"safety analysis ({method} coordination): certified collision-free (the sampled-data loop at T with the "
        "declared measurement bounds and latency)"
        if certified
        else f"safety analysis ({method} coordination): no hazard predicted (not a proof unless certified)"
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
    else:  # no hazard predicted (not a proof): numerical evidence, and the reason says why it is no proof
        out.append(Check("safety::verdict", claim, "checked numerically", f"{saf.verdict.value}: {reason}"))
    return out


def assert_scenario(scenario_or_file, certified: bool = False) -> DesignReport:
    """Assert Theorem 1's hypotheses on every robot of a scenario (and no overlap at t = 0); return the report.

    Parameters
    ----------
    scenario_or_file : Scenario, str or os.PathLike
        A scenario, a scenario file or a built-in name.
    certified : bool
        Also demand the verdict ``certified`` of the safety analysis (planned coordination, every tube margin
        positive, Theorem 1's hypotheses on the coordinated references, and the robust certificate of the
        sampled-data loop at T with the declared sensing bounds and latency, covering every declared fault and
        model); ``no hazard predicted (not a proof)`` then fails, with the margin or the fault that broke it.

    Returns
    -------
    DesignReport
        The report of :func:`scenario_checks`, when no check fails.
    """
    return _raise_if_failed(scenario_checks(scenario_or_file, certified))
