"""The claims quantify over the law's extra arguments t, v_ref_dot, omega_ref_dot (issue 30, "law signature").

A law that takes them is evaluated by every claim through :func:`derivations.theorem1.signature.quantified`:
SymPy sees the symbols (t >= 0, accelerations real), NumPy on arrays sampled values, and a claim that held
the extras at their defaults is never a proof (:func:`derivations.theorem1.run.guard_extras`).
"""

import importlib.util
import pathlib
import sys

import numpy as np
import sympy as sp

from derivations.engine.claim import HOLDS, NUMERIC, Claim
from derivations.engine.extras import bounded_forms, sample_arrays
from derivations.engine.regions import fast_sign
from derivations.theorem1.bounds import claim_input_bounds
from derivations.theorem1.run import guard_extras
from derivations.theorem1.signature import fixed_calls, quantified, reset_log
from toolkit.controllers import Kostic2009
from toolkit.controllers.hypotheses import OMEGA_REF_DOT, V_REF_DOT, T
from toolkit.model.ops import CASADI, NUMPY, SYMPY

DATA = pathlib.Path(__file__).resolve().parent / "data"


def _corpus():
    spec = importlib.util.spec_from_file_location("cftc_redteam_v30", DATA / "redteam_v30.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["cftc_redteam_v30"] = mod
    spec.loader.exec_module(mod)
    return mod


RT = _corpus()


def test_a_law_without_extras_is_its_own_view():
    law = Kostic2009.paper_experiment()
    assert quantified(law) is law


def test_the_view_passes_symbols_to_sympy_and_samples_to_numpy():
    law = quantified(RT.law_t_kth_sin_over())
    _, k_th = law.gains(sp.Symbol("v_ref", real=True), sp.Symbol("omega_ref", real=True), ops=SYMPY)
    assert T in sp.sympify(k_th).free_symbols
    _, w = law(*(sp.Symbol(n, real=True) for n in ("x_e", "y_e", "theta_e", "v_ref", "omega_ref")), ops=SYMPY)
    assert T in sp.sympify(w).free_symbols
    x = np.zeros(40)
    reset_log(law)
    _, w = law(x, x, np.full(40, 40.0), x, x, ops=NUMPY)
    t = sample_arrays(["t"], (40,))["t"]
    assert np.allclose(w, 2.0 * (1 + 0.2 * np.sin(t)) * np.tanh(20.0))  # the sampled t, not t = 0
    assert len(np.unique(t)) > 5 and t.max() > 100
    assert fixed_calls(law) == []


def test_scalar_and_casadi_calls_are_logged_as_fixed():
    law = quantified(RT.law_t_acc_kx_plus_tanh())
    reset_log(law)
    law(0.1, 0.2, 0.3, 0.0, 0.0, ops=NUMPY)
    assert fixed_calls(law) == [("__call__", "fixed")]
    import casadi as ca

    reset_log(law)
    e = ca.SX.sym("e", 5)
    law(e[0], e[1], e[2], e[3], e[4], ops=CASADI)
    assert fixed_calls(law)
    reset_log(law)
    law(0.1, 0.2, 0.3, 0.0, 0.0, ops=NUMPY, t=2.0, v_ref_dot=1.0, omega_ref_dot=0.0)  # the caller's own values
    assert fixed_calls(law) == []


def test_a_claim_that_held_the_extras_fixed_is_not_a_proof():
    raw = RT.law_t_kx_cos()
    view = quantified(raw)
    c = Claim(id="u/x", equation="(x)", title="", statement="", verdict=HOLDS, subject="u")
    assert guard_extras(c, raw, view).verdict == HOLDS
    reset_log(view)
    view(0.1, 0.2, 0.3, 0.0, 0.0, ops=NUMPY)
    assert guard_extras(c, raw, view).verdict == NUMERIC
    assert guard_extras(c, raw, raw).verdict == NUMERIC  # not viewed at all: never a proof
    paper = Kostic2009.paper_experiment()
    assert guard_extras(c, paper, paper).verdict == HOLDS  # no extras: nothing to quantify


def test_bounded_forms_cover_the_range_of_each_bounded_function():
    forms = bounded_forms(1 + sp.Rational(1, 5) * sp.sin(T) - sp.tanh(V_REF_DOT) / 2)
    assert forms is not None and len(forms) == 4
    assert all(not ({T, V_REF_DOT, OMEGA_REF_DOT} & f.free_symbols) for f in forms)
    assert all(fast_sign(f, "is_positive") is True for f in forms)  # every vertex of the box is positive
    assert bounded_forms(T**2) == [T**2]


def test_18_fails_at_some_t_and_the_counterexample_names_it():
    law = quantified(RT.law_t_kth_sin_over())
    c = claim_input_bounds(law, "u")
    assert c.verdict.value == "fails", c.note
    cex = c.counterexample
    assert "t" in cex and np.sin(cex["t"]) > 0
    st = cex["state"]
    _, w = RT.law_t_kth_sin_over()(st["x_e"], st["y_e"], st["theta_e"], cex["v_ref"], cex["omega_ref"], t=cex["t"])
    assert abs(float(w)) > 2.0  # the law that runs exceeds omega_max there


def test_18b_fails_for_a_positive_acceleration():
    c = claim_input_bounds(quantified(RT.law_t_acc_kx_plus_tanh()), "u")
    assert c.verdict.value == "fails", c.note
    assert c.counterexample.get("v_ref_dot", 0) > 0


def test_a_schedule_bounded_for_every_t_is_proved():
    c = claim_input_bounds(quantified(RT.law_t_kx_cos()), "u")
    assert c.verdict.value == "holds under assumptions", c.note
    assert all("t" not in str(h) for h in c.numbers["assumptions"] if "k_theta" not in str(h))
