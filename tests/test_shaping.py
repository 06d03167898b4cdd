"""Saturation (10a,b) and penalty (12) families, and the membership checks (8)-(11)."""

import numpy as np
import pytest

from toolkit.errors import ParameterError
from toolkit.model.shaping import RATIONAL, TANH, check_penalty, check_saturation, penalty


@pytest.mark.parametrize("family", [TANH, RATIONAL], ids=["tanh", "rational"])
@pytest.mark.parametrize("r, k", [(0.1, 20.0), (1.5, 0.5), (3.0, 1e3)])
def test_paper_saturations_are_in_S(family, r, k):
    m = check_saturation(lambda z: family(r, z), r, k)
    assert m.holds, m.summary()


def test_penalty_12_is_in_P_gamma():
    for gamma in (0.01, 0.05, 1.0):
        m = check_penalty(lambda x: penalty(x, gamma), gamma)
        assert m.holds, m.summary()


def test_penalty_closed_form_values():
    g = 0.05
    x = np.array([-1.0, 0.0, g / 4, g / 2, 3 * g / 4, g, 2 * g])
    expect = [0.0, 0.0, 0.25 - 1 / (2 * np.pi), 0.5, 0.75 + 1 / (2 * np.pi), 1.0, 1.0]
    assert np.max(np.abs(penalty(x, g) - expect)) < 1e-15


@pytest.mark.parametrize(
    "phi, failing",
    [
        (lambda z: 0.2 * np.tanh(z), "bounded by r"),
        (lambda z: 0.1 * np.tanh(z) + 1e-3, "phi(0) = 0"),
        (lambda z: -0.1 * np.tanh(z), "sector"),
        (lambda z: 0.1 * np.tanh(z) * (np.abs(z) < 50), "sector"),
        (lambda z: 0.1 * np.sign(z), "uniformly continuous"),
        (
            lambda z: 0.1 * np.sin(z * z) * np.sign(z) * 0 + 0.1 * np.tanh(z) * np.where(np.abs(z) > 1e5, np.nan, 1),
            "finite",
        ),
    ],
    ids=["unbounded-by-r", "offset", "wrong-sign", "dead-tail", "jump", "nan"],
)
def test_saturation_check_rejects_each_broken_condition(phi, failing):
    m = check_saturation(phi, 0.1, 20.0)
    assert not m.holds
    assert any(failing in c.name for c in m.failed), m.summary()
    assert "not a member" in m.summary()


@pytest.mark.parametrize(
    "delta, failing",
    [
        (lambda x: np.clip(x / 0.05, 0, 1) + 0.01 * (x < 0), "= 0 for x < 0"),
        (lambda x: 0.9 * np.clip(x / 0.05, 0, 1), "= 1 for x > gamma"),
        (lambda x: np.clip(x / 0.05, 0, 1) + 0.5 * np.sin(np.pi * np.clip(x / 0.05, 0, 1)), "0 <= delta"),
        (lambda x: np.clip(x / 0.05, 0, 1) - 0.3 * np.sin(2 * np.pi * np.clip(x / 0.05, 0, 1)), "monotone"),
        (lambda x: np.where(x < 0.025, 0.0, 1.0) * (x > 0), "continuous"),
    ],
    ids=["nonzero-below", "not-one-above", "overshoot", "not-monotone", "jump"],
)
def test_penalty_check_rejects_each_broken_condition(delta, failing):
    m = check_penalty(delta, 0.05)
    assert not m.holds
    assert any(failing in c.name for c in m.failed), m.summary()


def test_checks_validate_their_parameters():
    with pytest.raises(ParameterError, match="r: must be > 0, got -1"):
        check_saturation(np.tanh, -1, 1)
    with pytest.raises(ParameterError, match="gamma: must be > 0, got 0"):
        check_penalty(np.tanh, 0)
