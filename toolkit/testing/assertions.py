"""Design checks as assertions: Theorem 1 for a controller, a scenario's hypotheses, a profile's limits.

Each ``assert_*`` function raises :class:`AssertionError` whose message is the
failing claim with its counterexample, and returns a :class:`DesignReport`
when everything holds, so a test reads::

    from toolkit.testing.assertions import assert_theorem1, assert_scenario

    def test_my_law():
        assert_theorem1(my_controller)          # every claim of the proof, from the code

    def test_layout():
        assert_scenario("crossroad.cftc.yaml")  # Theorem 1's hypotheses on every robot's reference

A verdict says exactly what was shown: a claim ``holds`` when it is proved
symbolically, ``holds under hypotheses`` when it is proved under a stated
hypothesis; hypotheses of a scenario are *checked* on the sampled references
(and on the profiles' exact grids), which is numerical evidence, labelled so.
The pytest plugin (:mod:`toolkit.testing.plugin`) runs the same checks, one
test item per claim.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path as FsPath

import numpy as np

from toolkit.errors import ParameterError

__all__ = [
    "Check",
    "DesignReport",
    "theorem1_checks",
    "scenario_checks",
    "profile_checks",
    "assert_theorem1",
    "assert_scenario",
    "assert_profile",
]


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
        ``holds``, ``holds under hypotheses``, ``checked numerically``, ``not applicable`` or ``fails``.
    message : str
        The reason of a failure (empty when it holds).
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
        return self.verdict != "fails"

    def failure_text(self) -> str:
        """The message an assertion shows: the claim, why it fails, the counterexample."""
        text = f"{self.id}: {self.claim}: FAILS"
        if self.message:
            text += f": {self.message}"
        if self.counterexample:
            text += f"; counterexample: {json.dumps(self.counterexample, sort_keys=True, default=str)[:400]}"
        return text


@dataclass(frozen=True)
class DesignReport:
    """The checks of one design (a controller, a scenario, a profile) and the object checked."""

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

    def __repr__(self) -> str:
        bad = len(self.failures)
        return (
            f"DesignReport({self.kind} {self.subject!r}: {len(self.checks)} checks, "
            f"{'all hold' if not bad else f'{bad} FAIL'})"
        )

    def _repr_markdown_(self) -> str:
        rows = [
            f"**{self.kind} `{self.subject}`**: {len(self.checks)} checks, "
            f"{'all hold' if self.ok else f'{len(self.failures)} fail'}",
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
            f"{len(self.checks)} checks, {'all hold' if self.ok else f'{len(self.failures)} fail'}</p>"
            f"<table><tr><th>check</th><th>verdict</th><th>detail</th></tr>{body}</table>"
        )


def _raise_if_failed(report: DesignReport) -> DesignReport:
    if not report.ok:
        lines = [c.failure_text() for c in report.failures]
        raise AssertionError(
            f"{report.kind} {report.subject!r}: {len(lines)} of {len(report.checks)} checks fail\n" + "\n".join(lines)
        )
    return report


# ---------------------------------------------------------------- Theorem 1
def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", text).strip("-").lower() or "check"


def theorem1_checks(controller, name: str = "user") -> DesignReport:
    """Every claim of Theorem 1's proof for ``controller`` (the derivations run on its own code)."""
    import sympy as sp

    import derivations

    claims = derivations.run_claims([(name, controller)])
    checks = []
    for c in claims:
        verdict = str(getattr(c.verdict, "value", c.verdict))
        short = c.id.split("/", 1)[1] if "/" in c.id else c.id
        subject = c.subject or "model"
        msg = ""
        if verdict == "fails":
            msg = f"{c.equation} {c.title}"
            if c.residual is not None:
                msg += f"; residual {sp.sstr(c.residual)[:300]} (should be 0)"
        checks.append(
            Check(
                f"theorem1::{_slug(subject)}::{_slug(short)}",
                f"{c.equation} {c.title}",
                verdict,
                msg,
                c.counterexample if verdict == "fails" else None,
            )
        )
    return DesignReport(name, "controller", tuple(checks), claims)


def assert_theorem1(controller, name: str = "user") -> DesignReport:
    """Assert every claim of Theorem 1 for ``controller``; return the report.

    Parameters
    ----------
    controller : Kostic2009-like
        An object with the call and the proof data (``lyapunov``, ``dissipation``),
        or a zero-argument factory of one.
    name : str
        Subject name in the claim ids.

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


def scenario_checks(scenario, certified: bool = False) -> DesignReport:
    """Theorem 1's hypotheses on each robot's desired reference, and the hazard of overlap at t = 0."""
    from toolkit.cli.guard import initial_overlaps
    from toolkit.fleet.assumptions import check_desired_references

    sc = _load(scenario)
    rep = check_desired_references(sc.references(), sc.controller, sc.sample_time, sc.duration, sc.a_ref_max)
    checks = []
    for r in rep.robots:
        by = {}
        for v in r.violations:
            by.setdefault(_hypothesis_slug(v.hypothesis), v)
        slugs = [s for s, _ in _HYPOTHESES] + sorted(set(by) - {s for s, _ in _HYPOTHESES})
        text = dict(_HYPOTHESES)
        for slug in slugs:
            v = by.get(slug)
            cid = f"theorem1::robot-{_slug(r.robot)}::{slug}"
            claim = text.get(slug, v.hypothesis if v else slug)
            if v is None:
                checks.append(Check(cid, claim, "checked numerically"))
            else:
                checks.append(
                    Check(
                        cid,
                        claim,
                        "fails",
                        str(v),
                        {"robot": v.robot, "time": v.time, "value": v.value, "limit": v.limit},
                    )
                )
    setup = sc.setup()
    hits = initial_overlaps(sc.names, setup.initial_pose[0], setup.initial_pose[1], sc.diameter)
    claim = f"no two robots closer than D = {sc.diameter:g} m at t = 0"
    if hits:
        a, b, d = hits[0]
        checks.append(
            Check(
                "hazards::initial-overlap",
                claim,
                "fails",
                f"robots {', '.join(f'{x}-{y}' for x, y, _ in hits)} overlap at t = 0",
                {"robots": [a, b], "distance": d, "diameter": sc.diameter},
            )
        )
    else:
        checks.append(Check("hazards::initial-overlap", claim, "holds"))
        checks += _safety_checks(sc, setup, certified)
    return DesignReport(sc.name, "scenario", tuple(checks), rep)


def _safety_checks(sc, setup, certified: bool) -> list:
    """One item per hazard the safety analysis predicts (:mod:`toolkit.verify.safety`), and its verdict.

    Skipped when robots overlap at t = 0: that one failure is the cause of every other.
    """
    from toolkit.verify.safety import Verdict, analyse

    saf = analyse(setup, sc.method)
    out = []
    seen: dict = {}
    for h in saf.hazards:
        slug = f"hazards::{h.kind.name.lower().replace('_', '-')}::{'-'.join(_slug(r) for r in h.robots)}"
        seen[slug] = seen.get(slug, 0) + 1
        cid = slug if seen[slug] == 1 else f"{slug}::{seen[slug]}"
        where = {"robots": list(h.robots), "time": h.time, "where": None if h.where is None else list(h.where)}
        out.append(
            Check(
                cid,
                h.kind.value,
                "fails" if h.blocking else "checked numerically",
                h.describe() if h.blocking else "",
                where if h.blocking else None,
            )
        )
    if not saf.hazards:
        out.append(
            Check("hazards::none", "the dry run under perfect tracking predicts no hazard", "checked numerically")
        )
    claim = (
        f"safety analysis ({saf.method} coordination): certified collision-free"
        if certified
        else f"safety analysis ({saf.method} coordination): no hazard predicted"
    )
    reason = " ".join(saf.reasons)
    if saf.verdict is Verdict.FAILS:
        out.append(Check("safety::verdict", claim, "fails", f"verdict fails ({len(saf.hazards)} hazards predicted)"))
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
    """
    return _raise_if_failed(scenario_checks(scenario_or_file, certified))


# ---------------------------------------------------------------- profiles
def profile_checks(path, limits, tol: float = 1e-9, **plan) -> DesignReport:
    """Plan the profile and check every limit at every grid point, independently of the planner."""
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
    """
    return _raise_if_failed(profile_checks(path, limits, **plan))
