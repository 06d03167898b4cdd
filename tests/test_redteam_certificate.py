"""Red team of the robust certificate of ``cftc check``: unseen fleets, and the worst sensors within the bound.

The claim (docs/coordination.md, "The robust tube of the sampled-data loop"): a fleet ``certified`` under a declared
sensing bound (``|delta_p| <= eps_p``, ``|delta_theta| <= eps_theta``, latency d samples, sample time T) never
collides and keeps every robot's true tracking error (3) inside its robust tube, for *every* error sequence within
the bound. For a certificate the red team is an adversary: each fleet of tests/data/redteam_certificate.py is
checked; a certified one is run in the real loop (:func:`toolkit.fleet.build_loop`, :func:`toolkit.fleet.step`,
the true poses) under every adversary of the module, and

- no pair comes closer than D along the exact arcs, and not closer than ``D + robust.smallest_margin`` (the margin
  is the slack of the reference gap over ``D + rho_i(t) + rho_j(t)``, so the true gap keeps it while the tubes hold);
- every robot's ``|e_xy|``, ``|theta_e|`` and V (19) stay within ``rho_max``, ``theta_bar_max``, ``V_bar_max`` of its
  robust tube, at the samples and in the middle of each sample;

a collision or an exit under a certified verdict is a false certificate, and the test fails naming the fleet, the
adversary, the time and the distance. A verdict other than certified must name its reason. The fleets whose
verdict the mathematics demands carry it (hard), or a soft expectation (xfail, strict=False: a failure to prove is
not a false certificate). The certificate's own margins (the largest eps_p, eps_theta, d still certified, the plan
fixed) are declared back: there the verdict must be certified and the adversaries run again, where the tubes are
widest.
"""

from __future__ import annotations

import copy
import functools
import importlib.util
import math
import pathlib
import sys
from dataclasses import dataclass, replace

import numpy as np
import pytest

from toolkit.fleet import build_loop, step
from toolkit.fleet.stages.collisions import min_distance_between_samples
from toolkit.model.unicycle import tracking_error, zoh_step
from toolkit.scenarios.schema import scenario_from_dict
from toolkit.verify.check import check

DATA = pathlib.Path(__file__).parent / "data"


def _load():
    spec = importlib.util.spec_from_file_location("cftc_redteam_certificate", DATA / "redteam_certificate.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_redteam_certificate"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


RC = _load()
FLEET = {f.name: f for f in RC.FLEETS}
# The certified fleets whose margins are declared back (a variant per margin); the rest keep the runtime down.
MARGIN_BASES = ("cross90-tiny", "cross135-wrap", "park-beside-exact", "convoy-faster-follower", "cross90-gains")
# The variants attacked by every adversary: where the tubes are widest or the pair gap binds (park-beside: 30 um).
SHARP = ("park-beside-exact@eps_p",)
MARGIN_KEYS = {"eps_p": "position_bound", "eps_theta": "heading_bound", "delay": "latency"}
SHRINK = 1.0 - 1e-6  # the margins are printed rounded to 1e-9: declare a hair below


# ------------------------------------------------------------------ the real loop
@dataclass
class RunRecord:
    """What one adversarial run did, on the true poses.

    Attributes
    ----------
    adversary : str
    min_distance : float
        Smallest centre distance of any pair, along the exact arcs between samples [m].
    pair : tuple of str
    time : float
        Start of the sample where it is attained [s].
    ratio_rho, ratio_theta, ratio_V : float
        Largest ``|e_xy| / rho_max``, ``|theta_e| / theta_bar_max``, ``V / V_bar_max`` over robots and times (the
        samples and the middle of each sample); NaN without tubes.
    worst : tuple
        ``(robot, time [s], |e_xy| [m], rho_max [m])`` of the largest ``ratio_rho``.
    """

    adversary: str
    min_distance: float = math.inf
    pair: tuple = ()
    time: float = math.nan
    ratio_rho: float = math.nan
    ratio_theta: float = math.nan
    ratio_V: float = math.nan
    worst: tuple = ()


def run(setup, adversary, tubes=None, poses=None) -> RunRecord:
    """Run ``setup`` with ``adversary`` as its sensor on the NumPy loop; distances and tubes on the true poses.

    Parameters
    ----------
    setup : toolkit.fleet.FleetSetup
        The scenario's setup (planned clock rates included).
    adversary : Adversary
    tubes : dict or None
        ``check --json``'s ``robust.tubes`` (``rho_max``, ``theta_bar_max``, ``V_bar_max`` by robot name).
    poses : list or None
        When given, the true poses ``(x, y, theta)`` at every sample are appended to it.
    """
    setup = replace(setup, sensor=adversary)
    lp, K, st = build_loop(setup)
    adversary.ctx = (setup, lp)
    refs, ctrl, T = setup.references, setup.controller, lp.T
    names, n = refs.names, refs.n
    ii, jj = np.triu_indices(n, k=1)
    rec = RunRecord(adversary.name)
    if tubes:
        rho, thb, vb = (
            np.array([tubes[key][m] for m in names], float) for key in ("rho_max", "theta_bar_max", "V_bar_max")
        )
        rec.ratio_rho = rec.ratio_theta = rec.ratio_V = 0.0
    for _ in range(K):
        adversary.tau = st.tau
        st, smp = step(st, lp)
        if poses is not None:
            poses.append((smp.x.copy(), smp.y.copy(), smp.th.copy()))
        if len(ii):
            # Within a sample a pair's distance drops by at most (|v_i| + |v_j|) T: only the pairs that could beat
            # the record are minimised along their exact arcs.
            gap = np.hypot(smp.x[ii] - smp.x[jj], smp.y[ii] - smp.y[jj])
            near = np.flatnonzero(gap - (np.abs(smp.va[ii]) + np.abs(smp.va[jj])) * T <= rec.min_distance)
            if len(near):
                dist, _ = min_distance_between_samples(smp.x, smp.y, smp.th, smp.va, smp.wa, ii[near], jj[near], T)
                dist = np.minimum(dist, gap[near])
                m = int(np.argmin(dist))
                if dist[m] < rec.min_distance:
                    p = near[m]
                    rec.min_distance, rec.pair, rec.time = float(dist[m]), (names[ii[p]], names[jj[p]]), smp.t
        if tubes:
            run_ = np.clip(smp.t + T - refs.start_time, 0.0, T)
            for h in (0.0, 0.5):  # the sample, and the middle of the sample on the exact arc and the moving clock
                x, y, th = zoh_step(smp.x, smp.y, smp.th, smp.va, smp.wa, h * T) if h else (smp.x, smp.y, smp.th)
                _, xr, yr, thr, _, _ = refs.state_at(smp.tau + smp.factor * np.minimum(run_, h * T))
                xe, ye, te = tracking_error(x, y, th, xr, yr, thr)
                r_rho, r_th, r_v = np.hypot(xe, ye) / rho, np.abs(te) / thb, ctrl.lyapunov(xe, ye, te) / vb
                w = int(np.argmax(r_rho))
                if r_rho[w] > rec.ratio_rho:
                    rec.worst = (names[w], smp.t + h * T, float(np.hypot(xe[w], ye[w])), float(rho[w]))
                rec.ratio_rho = max(rec.ratio_rho, float(r_rho.max()))
                rec.ratio_theta = max(rec.ratio_theta, float(r_th.max()))
                rec.ratio_V = max(rec.ratio_V, float(r_v.max()))
    return rec


# ------------------------------------------------------------------ fleets, their checks, their variants
def _data(name) -> dict:
    """The scenario mapping of a fleet, or of a variant ``BASE@KEY`` (``KEY`` a margin, ``above-KEY`` 1.25 x it)."""
    if "@" not in name:
        return FLEET[name].data
    base, key = name.split("@")
    doc = _checked(base)[1]
    margin = doc["robust"]["margins"][key.removeprefix("above-")]
    data = copy.deepcopy(FLEET[base].data)
    sensing = data.setdefault("sensing", {})
    field = MARGIN_KEYS[key.removeprefix("above-")]
    if key == "delay":
        sensing[field] = int(margin)
    elif key == "above-delay":
        sensing[field] = int(margin) + 1
    else:
        sensing[field] = float(margin) * (1.25 if key.startswith("above-") else SHRINK)
    for r in data["robots"]:  # a per-robot value would override the declared margin
        r.get("sensing", {}).pop(field, None)
    return data


@functools.cache
def _checked(name):
    """``(scenario, check --json document)`` of a fleet or variant (computed once per session)."""
    sc = scenario_from_dict(_data(name), source=name)
    return sc, check(sc).to_dict()


def _certified(doc) -> bool:
    return doc["safety"] == "certified"


def _reasons(doc) -> list:
    out = list(doc.get("reasons") or []) + [h["line"] for h in doc.get("hazards") or []]
    rb = doc.get("robust") or {}
    return out + ([rb["reason"]] if rb.get("reason") else [])


def _variants():
    out = [f"{b}@eps_p" for b in MARGIN_BASES] + [f"{MARGIN_BASES[0]}@eps_theta"]
    return out + ["cross90-T0.01-lat1@eps_p", "cross90-T0.01-lat1@delay"]


def _param(name):
    quick = "@" not in name and FLEET[name].quick
    return pytest.param(name, id=name, marks=() if quick else pytest.mark.slow)


# ------------------------------------------------------------------ verdicts
@pytest.mark.parametrize("name", [_param(f.name) for f in RC.FLEETS] + [_param(v) for v in _variants()])
def test_verdict_is_certified_or_names_its_reason(name):
    sc, doc = _checked(name)
    assert doc["safety"] in ("certified", "unproven", "fails")
    if not _certified(doc):
        assert _reasons(doc), f"{name}: verdict {doc['safety']} without a reason"
        return
    rb = doc["robust"]
    assert rb["certified"] and not rb["not_covered"], f"{name}: certified while robust says {rb}"
    assert doc["method"] == "planned", f"{name}: certified in {doc['method']} coordination"
    if rb.get("certified_by") == "funnel":  # the funnel around the nominal run (docs/coordination.md) proved it
        for key in ("radius_max", "heading_max"):
            fun = rb["funnel"][key]
            assert all(fun[r.name] is not None and fun[r.name] >= 0 for r in sc.robots), f"{name}: {key} {fun}"
    else:
        for key in ("rho_max", "theta_bar_max", "V_bar_max"):
            tubes = rb["tubes"][key]
            assert all(tubes[r.name] is not None and tubes[r.name] >= 0 for r in sc.robots), f"{name}: {key} {tubes}"
    eps_p, eps_th, lat = RC.declared_bound(sc)
    s = rb["sensing"]  # the certificate covers at least what is declared
    assert s["eps_p"] >= eps_p.max() - 1e-12 and s["eps_theta"] >= eps_th.max() - 1e-12 and s["delay"] >= lat.max()


def _expect_params():
    out = []
    for f in RC.FLEETS:
        if f.expect is None:
            continue
        marks = [] if f.quick else [pytest.mark.slow]
        if not f.hard:
            marks.append(pytest.mark.xfail(strict=False, reason=f"soft: {f.why}"))
        out.append(pytest.param(f.name, id=f.name, marks=marks))
    return out


@pytest.mark.parametrize("name", _expect_params())
def test_verdict_the_mathematics_demands(name):
    f = FLEET[name]
    doc = _checked(name)[1]
    if f.expect == "certified":
        assert _certified(doc), f"{name}: {doc['safety']}: {_reasons(doc)}"
    else:
        assert not _certified(doc), f"{name}: certified, but {f.why}"


@pytest.mark.slow
@pytest.mark.parametrize("name", [v for v in _variants()])
def test_the_margins_are_certified_when_declared(name):
    """The margins are "the largest eps_p, eps_theta and d at which the fleet is still certified" (the plan fixed)."""
    base = name.split("@")[0]
    if not _certified(_checked(base)[1]):
        pytest.skip(f"{base} is not certified: no margins to declare")
    doc = _checked(name)[1]
    assert _certified(doc), f"{name}: declared at its own margin, verdict {doc['safety']}: {_reasons(doc)}"


@pytest.mark.slow
@pytest.mark.xfail(strict=False, reason="soft: the margins are a bisection's lower end; above them a proof may remain")
@pytest.mark.parametrize("name", [f"{b}@above-eps_p" for b in MARGIN_BASES[:3]])
def test_above_the_margin_is_not_certified(name):
    assert not _certified(_checked(name)[1])


# ------------------------------------------------------------------ the adversaries
def _attack(name, level):
    """Every adversary against a certified fleet; the list of violations (empty: the certificate held)."""
    sc, doc = _checked(name)
    if not _certified(doc):
        pytest.skip(f"{name}: {doc['safety']} (nothing certified to attack)")
    rb = doc["robust"]
    setup, D = sc.setup(), sc.diameter
    margin = rb.get("smallest_margin")
    bad, records = [], []
    funnel = rb["funnel"] if rb.get("certified_by") == "funnel" else None
    if funnel is not None:
        # The funnel's claim (docs/coordination.md): |p_k - p*_k| <= r and |theta_k - theta*_k| <= the heading bound
        # at every sample, p* the noise-free run with the declared latency; that run is the zero-error adversary.
        eps_p, eps_th, lat = RC.declared_bound(sc)
        zero = RC.Adversary(
            "nominal", lambda adv, k, cap, now: (0.0 * cap[0], 0.0 * cap[0], 0.0 * cap[0]), eps_p, eps_th, lat
        )
        nominal = []
        run(setup, zero, None, nominal)
        names = setup.references.names
        r_max = np.array([funnel["radius_max"][m] for m in names], float)
        h_max = np.array([funnel["heading_max"][m] for m in names], float)
    for adv in RC.adversaries(sc, level):
        got = [] if funnel is not None else None
        r = run(setup, adv, None if funnel is not None else rb["tubes"], got)
        records.append(r)
        if funnel is not None:
            dp = max(float(np.max(np.hypot(a[0] - b[0], a[1] - b[1]) / (r_max + 1e-12))) for a, b in zip(got, nominal))
            dth = max(float(np.max(np.abs(a[2] - b[2]) / (h_max + 1e-12))) for a, b in zip(got, nominal))
            r.ratio_rho, r.ratio_theta, r.ratio_V = dp, dth, 0.0
        where = f"{name} / {adv.name}: {r.pair} at t = {r.time:.2f} s, distance {r.min_distance:.5f} m"
        if r.min_distance < D:
            bad.append(f"FALSE CERTIFICATE (collision, D = {D}): {where}")
        elif margin is not None and r.min_distance < D + margin - 1e-9:
            bad.append(f"clearance below the certified smallest margin {margin:.5f} m: {where}")
        for key, ratio in (("rho_max", r.ratio_rho), ("theta_bar_max", r.ratio_theta), ("V_bar_max", r.ratio_V)):
            if not ratio <= 1.0:
                bad.append(f"FALSE CERTIFICATE (out of the tube, {key} x {ratio:.4f}): {name} / {adv.name} {r.worst}")
    RECORDS[name] = records
    return bad


RECORDS: dict = {}  # fleet -> its RunRecords (read by a report script; the tests assert)


@pytest.mark.parametrize("name", ["cross90-tiny"])
def test_adversaries_quick(name):
    assert _attack(name, "quick") == []


@pytest.mark.slow
@pytest.mark.parametrize("name", [f.name for f in RC.FLEETS if f.name != "cross90-tiny"] + _variants())
def test_adversaries_cannot_break_a_certificate(name):
    assert _attack(name, "full" if name in SHARP else "margin" if "@" in name else "base") == []


@pytest.mark.slow
@pytest.mark.parametrize(("name", "collides"), [("park-beside-eaten", True), ("park-beside-spared", False)])
def test_the_demanded_refusal_is_backed_by_a_collision(name, collides):
    """2.5 cm between the discs of the references; constant world-frame biases squeeze the two robots together.

    With 1.4 cm declared per robot they collide, so the mathematics demands that the fleet is not certified; with
    1.1 cm they stay apart (by about 3 mm), and the verdict is not demanded either way.
    """
    sc, doc = _checked(name)
    eps_p, eps_th, lat = RC.declared_bound(sc)
    # a (east on y = 0.5) measured south of its pose drifts north; b (parked north of it) measured north moves south
    r = run(sc.setup(), RC.Adversary("squeeze", RC.per_robot([-90.0, 90.0]), eps_p, eps_th, lat))
    assert (r.min_distance < sc.diameter) == collides, f"{name}: {r}"
    if collides:
        assert not _certified(doc), f"FALSE CERTIFICATE: {name}: {r}"


def test_adversaries_stay_in_the_bound():
    """Every adversary's every measurement is within the declared bound of its capture d samples ago."""
    sc = scenario_from_dict(FLEET["cross90-per-robot"].data)
    eps_p, eps_th, lat = RC.declared_bound(sc)
    assert list(lat) == [0, 1] and eps_p[1] > eps_p[0]
    x = [np.array([0.01 * k, 0.5]) for k in range(6)]
    setup = sc.setup()
    ctx = (setup, build_loop(setup)[0])
    for adv in RC.adversaries(sc):
        adv.ctx, adv.tau = ctx, np.zeros(2)
        mem = adv.start(2, None)
        for k in range(6):
            th = np.array([0.1 * k, math.pi - 0.01])
            mem, (xm, ym, thm) = adv.measure(mem, k, x[k], x[k][::-1].copy(), th)
            cap = [max(k - d, 0) for d in lat]
            cx, cy = (
                np.array([x[c][i] for i, c in enumerate(cap)]),
                np.array([x[c][::-1][i] for i, c in enumerate(cap)]),
            )
            cth = np.array([0.1 * c if i == 0 else math.pi - 0.01 for i, c in enumerate(cap)])
            assert np.all(np.hypot(xm - cx, ym - cy) <= eps_p) and np.all(np.abs(thm - cth) <= eps_th), adv.name
