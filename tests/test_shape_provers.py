"""The provers added for issue 30's conservative cases: each proves its class and refuses its near misses.

- switch shapes (Heaviside, sign, Min, Max, Piecewise) decided branch by branch over R
  (:mod:`derivations.theorem1.shape_branches`);
- a bounded wobble: the triangle bound, the dominant-term sector, structural Lipschitz continuity
  (:mod:`derivations.theorem1.shape_signs`);
- signs on R: ``Abs`` of a saturation level that is positive on D in the form SymPy evaluates it to, ``Abs`` of a
  one-parameter rational function resolved by Sturm, branches on the references decided face by face
  (:mod:`derivations.engine.regions`);
- the walker collects terms with the same state part (:func:`derivations.theorem1.bounds.abs_bound`).
"""

import sympy as sp

from derivations.engine.regions import Region, positive_on_D
from derivations.theorem1.bounds import abs_bound
from derivations.theorem1.shape_branches import switch_checks
from derivations.theorem1.shape_signs import _Z as z
from derivations.theorem1.shape_signs import _dominant_sector, _lipschitz, _triangle_bound
from toolkit.controllers.hypotheses import OMEGA_REF, V_REF, Hypothesis

R = sp.Rational
A = 3 * sp.pi / 2
SGN = sp.Piecewise((1, z > 0), (-1, True))


def _h(u):
    return sp.Heaviside(u, R(1, 2))


def _all_proved(checks):
    return checks is not None and all(v is True for v in checks.values())


def test_switch_shapes_in_S_are_proved():
    clip = sp.Max(-1, sp.Min(1, R(3, 2) * sp.tanh(z)))
    heav = sp.tanh(z) * (1 - _h(sp.Abs(z) - A)) + SGN * sp.tanh(A) * _h(sp.Abs(z) - A)
    assert _all_proved(switch_checks(clip, z))
    assert _all_proved(switch_checks(heav, z))


def test_switch_shapes_outside_S_are_not_proved():
    over = sp.Max(-1, sp.Min(R(6, 5), R(3, 2) * sp.tanh(z)))  # reaches 6/5
    jump = sp.tanh(z) * (1 - _h(sp.Abs(z) - A)) + SGN * R(99, 100) * _h(sp.Abs(z) - A)  # a jump at |z| = a
    high = sp.tanh(z) * (1 - _h(sp.Abs(z) - A)) + SGN * 2 * _h(sp.Abs(z) - A)  # 2 beyond a
    neg = sp.Min(sp.tanh(z), sp.tanh(150 - z))  # negative for z > 150
    half = sp.tanh(z) * (1 - _h(sp.Abs(z) - A)) + SGN * _h(sp.Abs(z) - A) / 2  # H(0) value off the branches
    for e in (over, jump, high, neg, half):
        assert not _all_proved(switch_checks(e, z)), e


def test_heaviside_value_at_the_join_counts():
    # equal one-sided limits but H(0) = 1 gives a different value at the join point: not continuous
    e = sp.tanh(z) * (1 - sp.Heaviside(sp.Abs(z) - A, 0)) + SGN * sp.tanh(A) * sp.Heaviside(sp.Abs(z) - A, 0)
    assert _all_proved(switch_checks(e, z))  # H(0) = 0: the value is tanh(a) from the inside branch
    e2 = sp.tanh(z) * (1 - sp.Heaviside(sp.Abs(z) - A, 0)) + SGN * sp.Heaviside(sp.Abs(z) - A, 0) * sp.tanh(A) / 2
    assert not _all_proved(switch_checks(e2, z))


def test_wobble_provers():
    good = R(4, 5) * sp.tanh(z) + R(1, 10) * sp.sin(z)
    assert _triangle_bound(good, z) and _dominant_sector(good, z) and _lipschitz(good, z)
    assert not _triangle_bound(sp.tanh(z) + R(1, 10) * sp.sin(z), z)  # sup 1.1
    assert not _dominant_sector(R(2, 5) * sp.tanh(z) + R(3, 5) * sp.sin(z), z)  # negative near 3 pi / 2
    assert not _dominant_sector(R(4, 5) * sp.tanh(z) + R(1, 10) * sp.cos(z), z)  # not odd
    assert not _lipschitz(sp.sin(z**2), z)


def test_abs_of_a_positive_level_in_sympys_form():
    C = 2 - sp.Abs(OMEGA_REF) - 11 * sp.Abs(V_REF)
    k = C / (1 + sp.Abs(C))
    B = sp.Abs(OMEGA_REF) + 11 * sp.Abs(V_REF) + sp.Abs(k)  # SymPy splits |k| into |C|/(1 + |C|)
    assert sp.expand(positive_on_D(B, [k]) - (sp.Abs(OMEGA_REF) + 11 * sp.Abs(V_REF) + k)) == 0
    k5 = (2 - sp.Abs(OMEGA_REF) - 5 * sp.Abs(V_REF)) / (3 - sp.Abs(OMEGA_REF) - 5 * sp.Abs(V_REF))
    assert not positive_on_D(sp.Abs(-k5), [k5]).has(sp.Abs(-k5))


def test_branches_on_the_references_and_abs_by_sturm():
    reg = Region(R(1, 10), 2)
    where = sp.Piecewise((OMEGA_REF, OMEGA_REF >= 0), (-OMEGA_REF, True))
    assert reg.decide(sp.Abs(OMEGA_REF) - where)[0] == "proved"
    assert reg.decide(where - sp.Abs(OMEGA_REF) - R(1, 100))[0] != "proved"
    wrong = sp.Piecewise((OMEGA_REF, OMEGA_REF >= 0), (OMEGA_REF, True))  # omega_ref, not |omega_ref|
    assert reg.decide(wrong - sp.Abs(OMEGA_REF))[0] != "proved"
    D = Region(R(1, 10), 2, [Hypothesis("declared", sp.Le(sp.Abs(V_REF), R(7, 100)))])
    w = 1 - 200 * V_REF**2
    assert D.decide(R(1, 10) - sp.Abs(V_REF) - sp.Abs(w) * (R(1, 10) - sp.Abs(V_REF)))[0] == "proved"
    assert reg.decide(R(1, 10) - sp.Abs(V_REF) - sp.Abs(w) * (R(1, 10) - sp.Abs(V_REF)))[0] != "proved"


def test_the_walker_collects_terms_with_the_same_state_part():
    x = sp.Symbol("x_e", real=True)
    s_ = sp.Symbol("s", real=True)
    e = V_REF * sp.cos(x) + (R(1, 10) - sp.Abs(V_REF)) * s_ - 200 * V_REF**2 * (R(1, 10) - sp.Abs(V_REF)) * s_
    B = abs_bound(e, states={x}, bounded=[s_])
    assert sp.simplify(B - (sp.Abs(V_REF) + sp.Abs((R(1, 10) - sp.Abs(V_REF)) * (1 - 200 * V_REF**2)))) == 0
