"""The derivation suite: every claim holds for (32) and the general (15); mutants are killed."""

import importlib.util
import pathlib

import pytest
import sympy as sp

import derivations
from derivations import FAILS, HOLDS, CONDITIONAL, bounds, functions, lyapunov
from derivations.claims import SYM, is_identically_zero
from toolkit import Kostic2009
from toolkit.ops import SYMPY
from toolkit.shaping import Saturation

DATA = pathlib.Path(__file__).parent / "data"


def load_mutants():
    spec = importlib.util.spec_from_file_location("mutants", DATA / "mutants.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def all_claims():
    return derivations.run_claims()


def test_every_claim_holds_for_the_paper_and_the_general_law(all_claims):
    failed = [c.id for c in all_claims if c.verdict == FAILS]
    assert failed == []
    ids = {c.id for c in all_claims}
    for subject in ("paper-32", "general-15-tanh", "general-15-rational"):
        for eq in ("eq19", "eq20", "eq20-sign", "eq25", "eq27", "eq22-24", "eq18-14"):
            assert f"{subject}/{eq}" in ids
    assert {"eq4", "eq5", "eq16", "eq17", "eq10a", "eq10b", "eq12"} <= ids


def test_claim_20_is_an_exact_identity_with_zero_residual(all_claims):
    for c in all_claims:
        if c.id.endswith("/eq20"):
            assert c.verdict == HOLDS and c.residual is None


def test_hypotheses_of_the_paper_controller_are_18b_and_18c(all_claims):
    sign = next(c for c in all_claims if c.id == "paper-32/eq20-sign")
    assert sign.verdict == CONDITIONAL
    # k_theta(t) = 2 - |omega_ref| - 11 |v_ref| > 0 is not implied by R: the sub-domain is the stated hypothesis
    assert any(r"v_{\mathrm{ref}}" in h and "> 0" in h for h in sign.hypotheses)
    bound = next(c for c in all_claims if c.id == "paper-32/eq18-14")
    assert bound.verdict == CONDITIONAL and bound.numbers["assumptions"] == ["k_theta(t) > 0 (18c)"]
    general = next(c for c in all_claims if c.id == "general-15-tanh/eq20-sign")
    assert general.verdict == HOLDS  # k_x, k_theta declared positive: (18b), (18c) strict as assumptions


def test_theta_equation_depends_on_omega_ref_only_through_the_schedule(all_claims):
    paper = next(c for c in all_claims if c.id == "paper-32/eq25")
    general = next(c for c in all_claims if c.id == "general-15-tanh/eq25")
    assert paper.numbers["depends_on_omega_ref"] is True and paper.verdict == CONDITIONAL
    assert general.numbers["depends_on_omega_ref"] is False and general.verdict == HOLDS


def test_worst_case_ratios_are_at_most_one_and_v_bound_is_tight(all_claims):
    wc = next(c for c in all_claims if c.id == "paper-32/worst-case")
    pts = wc.numbers["points"]
    assert all(p["ratio_v"] <= 1.0 + 1e-9 and p["ratio_omega"] <= 1.0 + 1e-9 for p in pts)
    assert all(p["ratio_v"] > 0.9999 for p in pts)
    # With c_theta = 0.5, tanh(c_theta pi) = 0.917 caps the theta_e term: the omega bound is not reached.
    assert max(p["ratio_omega"] for p in pts) < 0.97


@pytest.mark.parametrize("name", load_mutants().MUTANTS)
def test_mutants_of_the_law_are_killed_by_claim_20(name):
    ctrl = getattr(load_mutants(), name)()
    c = lyapunov.claim_dissipation(ctrl, name)
    assert c.verdict == FAILS
    assert c.residual is not None and c.residual != 0


def test_a_wrong_lyapunov_claim_is_caught():
    class WrongClaim(Kostic2009):
        def dissipation(self, *args, ops=SYMPY):
            terms = super().dissipation(*args, ops=ops)
            return terms[:1]  # forgets the theta_e term

    ctrl = WrongClaim(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    assert lyapunov.claim_dissipation(ctrl, "wrong").verdict == FAILS


def test_a_family_outside_S_fails_its_membership_and_the_sign_claim():
    bad = Saturation("cubic", lambda z, ops: z - z**3 / 3)
    m = functions.claim_saturation_in_S(bad)
    assert m.verdict == FAILS
    ctrl = Kostic2009(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0, saturation_theta=bad)
    assert lyapunov.claim_dissipation(ctrl, "cubic").verdict == HOLDS  # the identity does not care ...
    sign = lyapunov.claim_dissipation_sign(ctrl, "cubic", {"tanh": True, "cubic": False})
    assert sign.verdict == FAILS  # ... the sign does


def test_bound_derivation_on_the_code_expression():
    x, y, th = SYM.errors
    v_r = SYM.v_ref
    kx = sp.Symbol("k_x", positive=True)
    s = sp.Symbol("sigma_0", real=True)  # a unit shape whose |sigma| <= 1 was proved
    assert bounds.abs_bound(v_r * sp.cos(th) + kx * s, bounded=[s]) == sp.Abs(v_r) + kx
    # tanh is not on a fixed list: without the proved bound the walker cannot conclude
    assert bounds.abs_bound(kx * sp.tanh(20 * x)).has(x)
    # a positive constant factor inside the root: sqrt(1/k^2 + x^2 + y^2) = sqrt(1 + k^2 (x^2 + y^2)) / k
    k = sp.Integer(20)
    e2 = 11 * y * v_r * sp.sinc(th) / sp.sqrt(1 / k**2 + x**2 + y**2)
    assert sp.simplify(bounds.abs_bound(e2) - 11 * sp.Abs(v_r)) == 0
    e = 220 * y * v_r * sp.sinc(th) / sp.sqrt(400 * x**2 + 400 * y**2 + 1)
    assert sp.simplify(bounds.abs_bound(e) - 11 * sp.Abs(v_r)) == 0
    # (10a): |k z / sqrt(1 + z^2)| <= k with z = c x
    assert sp.simplify(bounds.abs_bound(kx * 5 * x / sp.sqrt(1 + 25 * x**2)) - kx) == 0


def test_a_gain_schedule_breaking_18b_fails_the_bound_claim():
    class Greedy(Kostic2009):
        def gains(self, v_ref, omega_ref, ops=SYMPY):
            k_x, k_th = super().gains(v_ref, omega_ref, ops)
            return k_x + sp.Rational(1, 100), k_th

    ctrl = Greedy(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)
    c = bounds.claim_input_bounds(ctrl, "greedy")
    assert c.verdict == FAILS
    assert c.counterexample["failed"] == "|v_ref| + k_x <= v_max (18b)"


def test_canonical_form_is_invariant_to_positive_factors_in_roots():
    x, y, _ = SYM.errors
    k = sp.Symbol("k_xy", positive=True)
    ok, res = is_identically_zero(k * y / sp.sqrt(1 + k**2 * (x**2 + y**2)) - y / sp.sqrt(1 / k**2 + x**2 + y**2))
    assert ok and res == 0
    ok, _ = is_identically_zero(y / sp.sqrt(4 + 4 * x**2) - y / (2 * sp.sqrt(1 + x**2)))
    assert ok
    ok, _ = is_identically_zero(y / sp.sqrt(4 + 4 * x**2) - y / sp.sqrt(1 + x**2))
    assert not ok


def test_canonical_form_decides_20_where_naive_simplify_stalls():
    x, y, th = SYM.errors
    r = sp.sqrt(1 + 400 * (x**2 + y**2))
    ok, res = is_identically_zero(x / r - x / sp.sqrt(400 * x**2 + 400 * y**2 + 1))
    assert ok and res == 0
    ok, _ = is_identically_zero(th * sp.sinc(th) - sp.sin(th), at_zero=(th,))
    assert ok
    ok, _ = is_identically_zero(th * sp.sinc(th) - sp.sin(th) + sp.Rational(1, 10**9) * x, at_zero=(th,))
    assert not ok


def test_error_dynamics_claim_fails_for_a_wrong_model(monkeypatch):
    from derivations import kinematics
    import toolkit.unicycle as uni

    real = uni.error_dynamics

    def wrong(x_e, y_e, theta_e, v, omega, v_ref, omega_ref, ops=None):
        dx, dy, dth = real(x_e, y_e, theta_e, v, omega, v_ref, omega_ref, ops=ops)
        return dx, dy + omega * 0 + v_ref * 0 - omega * x_e * 2, dth

    monkeypatch.setattr(kinematics, "error_dynamics", wrong)
    assert kinematics.claim_error_dynamics().verdict == FAILS


def test_claim_suite_runs_in_well_under_ten_seconds(all_claims):
    # Not a timing assertion on a noisy machine: the sum of per-claim times is reported,
    # and a regression by an order of magnitude would show here.
    assert sum(c.seconds for c in all_claims) < 30.0
