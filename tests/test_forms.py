"""The exact view of a law (derivations.engine.forms.exact_controller): exact for SymPy, the law itself for NumPy.

The derivations prove the law with every float replaced by the exact binary value it holds; the numeric parts of the
same claims (the grid of D, the backends' comparison) must evaluate the code that runs: the law's own floats, in
float arithmetic. An exact field leaking into NumPy made object arrays of SymPy numbers (seconds per claim, and not the
arithmetic the loop does).
"""

import numpy as np
import sympy as sp

from derivations.engine.forms import exact_controller
from toolkit.controllers.hypotheses import OMEGA_REF, V_REF, float_law, theorem1_hypotheses
from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.model.ops import SYMPY


def test_numpy_calls_of_the_exact_view_are_the_laws_own_floats_bit_for_bit():
    law = Kostic2009.paper_experiment()
    view = exact_controller(law)
    assert isinstance(view.v_max, sp.Rational) and float_law(view) is law and float_law(law) is law
    rng = np.random.default_rng(3)
    x, y, th = rng.normal(0, 0.2, (3, 200))
    vr, wr = rng.uniform(-0.09, 0.09, 200), rng.uniform(-0.8, 0.8, 200)
    for a, b in zip(view(x, y, th, vr, wr), law(x, y, th, vr, wr)):
        assert a.dtype == float and np.array_equal(a, b)
    for a, b in zip(view.gains(vr, wr), law.gains(vr, wr)):
        assert np.asarray(a).dtype == float and np.array_equal(a, b)


def test_theorem1_hypotheses_of_the_view_are_exact_for_sympy_and_float_for_numpy():
    law = Kostic2009.paper_experiment()
    view = exact_controller(law)
    hv, hl = theorem1_hypotheses(view), theorem1_hypotheses(law)
    assert [h.relation for h in hv] == [h.relation for h in hl]  # the floats of the law are exact in both
    # (18c) with the exact constants: 2 - |omega_ref| - 11 |v_ref| >= k_theta, no Float left
    assert not hv[5].relation.atoms(sp.Float) and hv[5].relation.free_symbols <= {V_REF, OMEGA_REF}
    g = np.linspace(-0.099, 0.099, 41)
    vv, ww = np.meshgrid(g, 20 * g)
    for a, b in zip(hv, hl):
        sa, sb = a.comparison.sides(vv, ww), b.comparison.sides(vv, ww)
        assert all(np.array_equal(p, q) for p, q in zip(sa, sb)), a.name
        assert np.array_equal(a.holds_at(vv, ww), b.holds_at(vv, ww)), a.name
    # the SymPy side of the view still reads its exact fields
    k_x, _ = view.gains(V_REF, OMEGA_REF, ops=SYMPY)
    assert not sp.sympify(k_x).atoms(sp.Float)
