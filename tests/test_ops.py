"""The three math namespaces agree, and sinc is exact at 0 in each."""

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from toolkit.errors import ParameterError
from toolkit.model.ops import CASADI, NUMPY, SYMPY, backend


def test_sinc_is_exactly_one_at_zero_in_every_backend():
    assert NUMPY.sinc(0.0) == 1.0
    assert SYMPY.sinc(sp.Integer(0)) == 1
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [CASADI.sinc(x)])
    assert float(f(0.0)) == 1.0


@pytest.mark.parametrize("x", [0.0, 1e-300, 1e-12, 1e-6, 9.99e-3, 1e-2, 1.01e-2, 0.3, 2.0, np.pi - 1e-9, -3.0])
def test_sinc_backends_agree_with_mpmath(x):
    import mpmath

    exact = float(mpmath.sinc(mpmath.mpf(x))) if x != 0 else 1.0
    z = ca.SX.sym("z")
    f = ca.Function("f", [z], [CASADI.sinc(z)])
    assert abs(float(NUMPY.sinc(x)) - exact) <= 2e-16
    assert abs(float(f(x)) - exact) <= 2e-16
    assert abs(float(SYMPY.sinc(sp.Float(x, 30))) - exact) <= 2e-16


def test_casadi_sinc_derivative_is_finite_and_right_at_zero():
    z = ca.SX.sym("z")
    e = CASADI.sinc(z)
    d1 = ca.Function("d", [z], [ca.jacobian(e, z)])
    d2 = ca.Function("d", [z], [ca.hessian(e, z)[0]])
    assert float(d1(0.0)) == 0.0
    assert abs(float(d2(0.0)) + 1.0 / 3.0) < 1e-15  # sinc'' (0) = -1/3


def test_where_in_each_backend():
    assert NUMPY.where(np.array([1.0, -1.0]) > 0, 1.0, 2.0).tolist() == [1.0, 2.0]
    x = sp.Symbol("x", real=True)
    assert SYMPY.where(x > 0, 1, 2).subs(x, -1) == 2
    z = ca.SX.sym("z")
    assert float(ca.Function("f", [z], [CASADI.where(z > 0, 1.0, 2.0)])(-1.0)) == 2.0


def test_unknown_backend_names_the_value():
    with pytest.raises(ParameterError, match="backend: .* got 'jax'"):
        backend("jax")
