"""Baseline laws and saturation wrappers: formulas, their own Lyapunov claims, (14) under the wrappers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations import CONDITIONAL, FAILS, HOLDS
from derivations.theorem1 import candidate, dissipation
from toolkit import SYMPY
from toolkit.controllers import JLN2001, Clipped, Jiang1997, Kanayama1990, Scaled
from toolkit.errors import ParameterError


@pytest.fixture
def kanayama():
    return Kanayama1990(K_x=1.0, K_y=220.0, K_theta=14.5)


def test_kanayama_formula(kanayama):
    v, w = kanayama(0.1, -0.2, 0.3, 0.05, 0.1)
    assert v == pytest.approx(0.05 * np.cos(0.3) + 0.1, abs=1e-16)
    assert w == pytest.approx(0.1 + 0.05 * (220 * -0.2 + 14.5 * np.sin(0.3)), abs=1e-15)


def test_jiang_formula_is_finite_at_theta_zero():
    c = Jiang1997(c_1=0.7, c_2=1.0, gamma=220.0)
    v, w = c(0.0, 0.1, 0.0, 0.05, 0.0)
    assert w == pytest.approx(220 * 0.05 * 0.1, abs=1e-15)


def test_jln_y_term_peaks_at_unit_lateral_error():
    c = JLN2001(l=22.0, r_x=0.05, c_x=20.0, r_theta=1.45, c_theta=0.5)
    y = np.linspace(0, 5, 5001)
    _, w = c(np.zeros_like(y), y, np.zeros_like(y), 0.05, 0.0)
    assert abs(y[np.argmax(w)] - 1.0) < 1e-3  # not monotone: the weakness the paper's (i) addresses


@pytest.mark.parametrize(
    "law",
    [Kanayama1990(1.0, 220.0, 14.5), Jiang1997(0.725, 1.0, 220.0), JLN2001(22.0, 0.05, 20.0, 1.45, 0.5)],
    ids=lambda c: c.name,
)
def test_each_baseline_passes_its_own_lyapunov_claims(law):
    # their own (local) statement: theta_e in (-pi, pi]; on theta_e in R, 1 - cos has a second zero at 2 pi
    assert candidate.claim_lyapunov_candidate(law, law.name, theta_domain="circle").verdict == HOLDS
    assert dissipation.claim_dissipation(law, law.name).verdict == HOLDS
    sign = dissipation.claim_dissipation_sign(law, law.name, {"tanh": True})
    assert sign.verdict in (HOLDS, CONDITIONAL)


def test_kanayama_needs_v_ref_nonnegative(kanayama):
    sign = dissipation.claim_dissipation_sign(kanayama, "k", {})
    assert sign.verdict == CONDITIONAL and any("v_{\\mathrm{ref}} \\ge 0" in h for h in sign.hypotheses)


def test_a_baseline_with_a_wrong_term_fails_its_claim():
    class Wrong(Kanayama1990):
        def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=SYMPY):
            v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
            return v, w + 0.1 * y_e  # an extra term Kanayama's V does not dissipate

    assert dissipation.claim_dissipation(Wrong(1.0, 220.0, 14.5), "wrong").verdict == FAILS


finite = dict(allow_nan=False, allow_infinity=False)


@settings(max_examples=200, deadline=None)
@given(
    x=st.floats(-10, 10, **finite),
    y=st.floats(-10, 10, **finite),
    th=st.floats(-3.14, 3.14, **finite),
    vr=st.floats(0, 0.1, **finite),
    wr=st.floats(-2, 2, **finite),
    wrap=st.sampled_from([Clipped, Scaled]),
)
def test_wrappers_respect_14(x, y, th, vr, wr, wrap):
    c = wrap(Kanayama1990(1.0, 220.0, 14.5))
    v, w = c(x, y, th, vr, wr)
    assert abs(v) <= 0.1 + 1e-15 and abs(w) <= 2.0 + 1e-15


def test_scaling_keeps_the_curvature_clipping_does_not(kanayama):
    raw_v, raw_w = kanayama(0.5, 0.5, 0.0, 0.05, 0.0)
    sv, sw = Scaled(kanayama)(0.5, 0.5, 0.0, 0.05, 0.0)
    cv, cw = Clipped(kanayama)(0.5, 0.5, 0.0, 0.05, 0.0)
    assert sw / sv == pytest.approx(raw_w / raw_v, rel=1e-12)
    assert abs(cw / cv - raw_w / raw_v) > 1.0


def test_wrappers_pass_through_inside_the_limits(kanayama):
    assert Clipped(kanayama)(0.001, 0.0001, 0.01, 0.05, 0.1) == kanayama(0.001, 0.0001, 0.01, 0.05, 0.1)
    assert Scaled(kanayama)(0.001, 0.0001, 0.01, 0.05, 0.1) == pytest.approx(kanayama(0.001, 0.0001, 0.01, 0.05, 0.1))


def test_bad_baseline_gains_are_named():
    with pytest.raises(ParameterError, match="K_y: must be > 0, got -1"):
        Kanayama1990(1.0, -1, 1.0)
    with pytest.raises(ParameterError, match="gamma: must be > 0, got 0"):
        Jiang1997(1.0, 1.0, 0)
