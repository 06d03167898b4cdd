"""An independent oracle for the planned certificate, and a test that every term of its margin is needed.

The oracle does not reuse the analysis' margin computation. For a planned fleet it

- (A) solves the level set ``V(e, theta_e) = V0`` of the controller's own Lyapunov function (19) by
  root finding and checks that the reported tubes contain it (``rho`` and the theta bound);
- integrates the plan's clock table densely (16 points per sample, the loop's own recurrence
  ``tau = tau_k + rate_k clip(t - start, 0, t - t_k)``) and evaluates the exact reference poses on the paths;
- (B) checks that the reported smallest margin is a lower bound of the dense one;
- (C) places every robot anywhere in its tube, adversarially (towards the other robot), at every dense
  instant: no two robots come closer than D;
- (D) a plan without an unplannable conflict has no collision or contact hazard (the plan's promise);
- (E) the zones' contract: outside its intervals a path keeps ``D + rho_i + rho_j + h + (v_i + v_j) T / 2``
  from the other path (what keeps the sampled margin of a robot waiting at its hold point positive),
  and every hold point lies at least ``R_ij - h / 2`` from the other path (the last sample outside ``R_ij``);
- (F) the coordinated references brake within twice the profile's acceleration (its own deceleration plus
  the penalty's, ``2 v^2 / gamma_Z <= a``).

Hypothesis draws the fleets (derandomized). The deletion tests remove one term at a time through the
function that holds it and see the oracle fail.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq
from scipy.spatial import cKDTree

from toolkit.fleet.planning import planned as planned_mod
from toolkit.fleet.planning import zones as zones_mod
from toolkit.scenarios.schema import scenario_from_dict
from toolkit.verify import dryrun as dryrun_mod
from toolkit.verify import safety as safety_mod
from toolkit.verify.safety import analyse

CONTROLLER = {
    "law": "kostic2009",
    "k_y": 11,
    "k_xy": 20,
    "c_x": 20,
    "c_theta": 0.5,
    "saturation": "tanh",
    "k_x": "complement",
    "k_theta": "complement",
}
H = 0.01  # the plan's path sampling step [m] (its default)
SUB = 16  # dense points per sample


def fleet(lines, T=0.04, duration=90.0, priorities="rules"):
    """A planned fleet of straight lanes: ``lines`` = [(x0, y0, heading_deg, length, speed, start, offset)]."""
    robots = []
    for k, (x0, y0, th, L, v, t0, off) in enumerate(lines):
        robots.append(
            {
                "name": chr(ord("A") + k),
                "path": {"start": [x0, y0, th], "segments": [{"line": L}]},
                "profile": {"constant": v, "a_max": 0.05},
                "start_time": t0,
                "offset": list(off),
            }
        )
    d = {
        "name": "oracle",
        "robot": {"diameter": 0.07, "v_max": 0.1, "omega_max": 2.0},
        "controller": CONTROLLER,
        "sample_time": T,
        "duration": duration,
        "coordination": {"enabled": True, "method": "planned", "gamma": 0.1, "priorities": priorities},
        "robots": robots,
    }
    return scenario_from_dict(d, source="oracle")


def _level_set(ctrl, V0):
    """Largest |e_xy| and |theta_e| with V <= V0, by root finding on the controller's own V (19)."""
    if V0 <= 0:
        return 0.0, 0.0
    e = brentq(lambda r: float(ctrl.lyapunov(r, 0.0, 0.0)) - V0, 0.0, 10.0, xtol=1e-15)
    th = brentq(lambda a: float(ctrl.lyapunov(0.0, 0.0, a)) - V0, 0.0, 100.0, xtol=1e-15)
    return e, th


def _dense_clocks(setup, rates):
    K, n = rates.shape
    T = float(setup.sample_time)
    start = setup.references.start_time
    tau = np.zeros(n)
    u = np.arange(SUB) / SUB
    rows = []
    for k in range(K):
        t = k * T + u[:, None] * T
        run = np.clip(t - start[None, :], 0.0, u[:, None] * T)
        rows.append(tau[None, :] + rates[k][None, :] * run)
        tau = tau + rates[k] * np.clip(k * T + T - start, 0.0, T)
    rows.append(tau[None, :])
    return np.vstack(rows)


def oracle(sc) -> list:
    """The claims (A)-(F) that fail for scenario ``sc`` (empty: the certificate's claims hold)."""
    setup = sc.setup()
    rep = analyse(setup, "planned")
    plan = rep.plan
    if plan.conflicts:
        return []  # not plannable: simulate refuses it (test_redteam_planned)
    refs, ctrl = setup.references, setup.controller
    D, T = float(setup.diameter), float(setup.sample_time)
    n = refs.n
    bad = []
    # (A) the tubes contain the level set of V0 (the initial error)
    e_max, th_max = np.zeros(n), np.zeros(n)
    xr, yr, thr = refs.start_poses()
    x0, y0, th0 = setup.initial_pose
    for r in range(n):
        c, s = math.cos(thr[r]), math.sin(thr[r])
        dx, dy = x0[r] - xr[r], y0[r] - yr[r]
        V0 = float(ctrl.lyapunov(c * dx + s * dy, -s * dx + c * dy, math.remainder(th0[r] - thr[r], 2 * math.pi)))
        e_max[r], th_max[r] = _level_set(ctrl, V0)
        # V grows with |e_xy| and |theta_e|: the tube holds the level set iff V at its bounds is >= V0 (the
        # comparison in V, not in e, keeps V's own round-off at tiny errors out of it).
        tol = 1e-7 * V0 + 1e-15
        if (
            float(ctrl.lyapunov(rep.rho[r], 0.0, 0.0)) < V0 - tol
            or float(ctrl.lyapunov(0.0, 0.0, rep.theta_bound[r])) < V0 - tol
        ):
            bad.append(f"A: tube of {refs.names[r]} misses the level set V = V0")
    # dense references of the plan's clock table
    tau = _dense_clocks(setup, plan.clock_rates)
    _, x, y, _, _, _ = refs.state_at(tau)
    pairs = sorted({(z.i, z.j) for z in plan.zones})
    dense_margin = math.inf
    for i, j in itertools.combinations(range(n), 2):
        d = np.hypot(x[:, i] - x[:, j], y[:, i] - y[:, j])
        if float(np.min(d - e_max[i] - e_max[j])) < D - 1e-12:
            bad.append(f"C: robots {refs.names[i]}, {refs.names[j]} can come closer than D inside their tubes")
        if (i, j) in pairs:
            dense_margin = min(dense_margin, float(np.min(d)) - D - rep.rho[i] - rep.rho[j])
    # (B) the reported margin is a lower bound of the dense one
    m = rep.smallest_margin["margin"]
    if m is not None and m > dense_margin + 1e-9:
        bad.append(f"B: reported margin {m:.6g} m above the dense margin {dense_margin:.6g} m")
    # (D) a plannable fleet has no collision or contact hazard
    if any(h.kind.name in ("COLLISION", "CONTACT") for h in rep.hazards):
        bad.append("D: collision or contact hazard on a plannable fleet")
    # (E) the zones' contract, on densely sampled paths
    v_top = np.array([float(np.max(r.profile.v)) for r in refs.robots])
    c_own = float(np.max(v_top)) * T + 0.002  # the documented clearance: the fastest robot's travel in one sample
    for i, j in pairs:
        zs = [z for z in plan.zones if (z.i, z.j) == (i, j)]
        for a, b in ((i, j), (j, i)):
            sa = np.linspace(0.0, refs.length[a], int(refs.length[a] / (H / 8)) + 2)
            sb = np.linspace(0.0, refs.length[b], int(refs.length[b] / (H / 8)) + 2)
            pa = np.column_stack(refs.robots[a].path.pose(sa)[:2])
            pb = np.column_stack(refs.robots[b].path.pose(sb)[:2])
            dist = cKDTree(pb).query(pa)[0]
            inside = np.zeros(len(sa), dtype=bool)
            for z in zs:
                lo, hi = (z.a_i, z.b_i) if a == z.i else (z.a_j, z.b_j)
                inside |= (sa >= lo) & (sa <= hi)
            need = D + rep.rho[a] + rep.rho[b] + H + 0.5 * (v_top[a] + v_top[b]) * T
            if np.any(~inside) and float(np.min(dist[~inside])) < need - 1e-9:
                bad.append(f"E: path of {refs.names[a]} outside its zones comes within {need:.4f} m of {refs.names[b]}")
            R = D + rep.rho[a] + rep.rho[b] + 2 * H + c_own
            for z in zs:
                hold = z.a_i if a == z.i else z.a_j
                if hold >= 0:
                    ph = np.column_stack(refs.robots[a].path.pose(np.array([hold]))[:2])
                    if float(cKDTree(pb).query(ph)[0][0]) < R - H / 2 - 1e-9:
                        bad.append(f"E: hold point of {refs.names[a]} at {hold:.3f} m closer than R - h/2")
    # (F) braking within twice the profile's acceleration
    K = plan.clock_rates.shape[0]
    t = np.arange(K) * T
    tk = tau[::SUB][:K]
    _, v_des, _ = refs.profile_at(tk)
    v_ref = np.where(t[:, None] >= refs.start_time[None, :], v_des * plan.clock_rates, 0.0)
    acc = np.maximum(-np.diff(v_ref, axis=0), 0.0) / T  # braking (the release ramp may be short near a path's end)
    a_prof = np.array([float(np.max(np.abs(r.profile.a))) for r in refs.robots])
    if np.any(acc > 2 * a_prof[None, :] + 1e-9):
        r = int(np.argmax(np.max(acc - 2 * a_prof[None, :], axis=0)))
        bad.append(f"F: {refs.names[r]} brakes at {float(np.max(acc[:, r])):.3g} m/s^2 > 2 a_max")
    return bad


# ---------------------------------------------------------------- fleets
def crossing(T=0.25, angle=90.0, v=(0.09, 0.09), t0=(0.0, 0.0), shift=0.0):
    """Two lanes crossing at the origin at ``angle``, arriving together."""
    a = math.radians(angle)
    return fleet(
        [
            (-0.8, 0.0, 0.0, 1.6, v[0], t0[0], (0.01, -0.01, 5.0)),
            (-0.8 * math.cos(a) + shift, -0.8 * math.sin(a), angle, 1.6, v[1], t0[1], (-0.01, 0.01, -5.0)),
        ],
        T=T,
    )


def start_inside():
    """A starts 4 cm from B's lane and must go first; by the explicit priorities B would go first."""
    return fleet(
        [
            (-0.04, -0.04, 90.0, 0.8, 0.05, 0.0, (0.0, 0.0, 0.0)),
            (-0.8, 0.0, 0.0, 1.6, 0.05, 0.0, (0.005, 0.0, 2.0)),
        ],
        T=0.04,
        priorities=["B", "A"],
    )


FLEETS = {
    # B arrives while the slow A is in the crossing: B must brake to its hold point and wait (the search
    # keeps that order, since A, the last to finish, would lose more by waiting for B).
    "cross90_wait": lambda: crossing(T=0.04, v=(0.03, 0.09), t0=(0.0, 19.0)),
    "cross90_T025": lambda: crossing(),
    "cross60_T025": lambda: crossing(angle=60.0, shift=0.013),
    "cross90_T004": lambda: crossing(T=0.04, v=(0.05, 0.08)),
    "start_inside": start_inside,
}


@pytest.mark.parametrize("name", sorted(FLEETS))
@pytest.mark.slow
def test_the_intact_certificate_passes_the_oracle(name):
    assert oracle(FLEETS[name]()) == []


@st.composite
def fleets(draw):
    n = draw(st.integers(2, 3))
    T = draw(st.sampled_from([0.04, 0.1, 0.25]))
    lines = []
    for _ in range(n):
        th = draw(st.floats(0.0, 359.0))
        r0 = draw(st.floats(0.6, 0.9))
        a = math.radians(th)
        cx, cy = draw(st.floats(-0.15, 0.15)), draw(st.floats(-0.15, 0.15))
        lines.append(
            (
                round(cx - r0 * math.cos(a), 4),
                round(cy - r0 * math.sin(a), 4),
                round(th, 2),
                round(2 * r0, 4),
                draw(st.floats(0.03, 0.09)),
                draw(st.floats(0.0, 3.0)),
                (draw(st.floats(-0.02, 0.02)), draw(st.floats(-0.02, 0.02)), draw(st.floats(-10.0, 10.0))),
            )
        )
    return fleet(lines, T=T)


@pytest.mark.slow
@settings(max_examples=25, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(fleets())
def test_oracle_on_drawn_planned_fleets(sc):
    assert oracle(sc) == []


# ---------------------------------------------------------------- every term is needed
def _zero_between(v_i, v_j, T):
    return 0.0 * (np.asarray(v_i) + np.asarray(v_j))


DELETIONS = {
    # term: (module, attribute, replacement, fleets where the oracle must fail, the claim that fails)
    "between-sample (v_i + v_j) T": (safety_mod, "between_samples", _zero_between, ["cross90_T025"], "B"),
    "v T clearance of the zones": (zones_mod, "zone_clearance", lambda v, T: 0.0, ["cross90_T025"], "E"),
    "2 h reach of the zones": (zones_mod, "zone_reach", lambda D, h, c: D + c, ["cross90_T004"], "E"),
    "hold point one sample inward": (
        zones_mod,
        "hold_point",
        lambda first, step: float(first * step),
        ["cross90_T004", "cross60_T025"],
        "E",
    ),
    "gamma_Z stopping distance": (
        planned_mod,
        "stopping_length",
        lambda g, v, a: np.maximum(g, planned_mod.PENALTY_BRAKE * np.asarray(v) ** 2 / np.asarray(a)) / 4,
        ["cross90_wait"],
        "F",
    ),
    "_starts_inside": (planned_mod, "_starts_inside", lambda z, r: False, ["start_inside"], "C"),
    "theta tube sqrt(2 V0)": (dryrun_mod, "theta_tube", lambda V0: np.sqrt(np.asarray(V0)), ["cross90_T004"], "A"),
}


@pytest.mark.parametrize("term", sorted(DELETIONS))
@pytest.mark.slow
def test_deleting_a_term_of_the_margin_fails_the_oracle(term, monkeypatch):
    module, attr, replacement, names, claim = DELETIONS[term]
    monkeypatch.setattr(module, attr, replacement)
    if attr == "zone_clearance":  # imported by name where it is used
        monkeypatch.setattr(safety_mod, "zone_clearance", replacement)
        monkeypatch.setattr(planned_mod, "zone_clearance", replacement)
    failures = [f for name in names for f in oracle(FLEETS[name]())]
    assert any(f.startswith(claim + ":") for f in failures), failures
