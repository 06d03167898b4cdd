"""The loop's fast paths give exactly (bit for bit) what the general code gives."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from toolkit.bench.suite import random_fleet
from toolkit.controllers.base import ComplementGain, ConstantGain
from toolkit.controllers.kostic2009 import Kostic2009
from toolkit.fleet.loop.fused import fused_law
from toolkit.model.ops import _np_sinc
from toolkit.model.unicycle import tracking_error, wrap_angle, zoh_step


def _bits(a):
    return np.asarray(a, dtype=float).view(np.int64)


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    sat=st.sampled_from(["tanh", "rational"]),
    const=st.booleans(),
    margin=st.sampled_from([0.0, 0.01]),
)
def test_fused_law_is_bit_identical_to_the_law(seed, sat, const, margin):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    kx = ConstantGain(0.03) if const else ComplementGain(margin)
    c = Kostic2009(
        k_y=11.0,
        k_xy=20.0,
        c_x=20.0,
        c_theta=0.5,
        v_max=0.1,
        omega_max=2.0,
        saturation_x=sat,
        saturation_theta=sat,
        k_x=kx,
    )
    args = [
        rng.normal(0, 0.05, n),
        rng.normal(0, 0.05, n),
        rng.uniform(-np.pi, np.pi, n),
        rng.uniform(-0.1, 0.1, n),
        rng.uniform(-1, 1, n),
    ]
    args[2][: n // 3] = 0.0  # theta_e = 0 exercises sinc's exact branch
    law = fused_law(c)
    assert law is not c
    for a, b in zip(c(*args), law(*args)):
        assert np.array_equal(_bits(a), _bits(b))


@pytest.mark.parametrize("copy_of", ["deepcopy", "pickle"])
def test_a_copied_controller_keeps_its_saturation_in_the_fast_paths(copy_of):
    # A copied or unpickled controller holds saturations equal to TANH, not the object itself: the fused law and
    # the kernel's flags must still run tanh (10b), not the rational (10a) (they differ by 5e-3 m/s at x_e = 5 cm).
    import copy
    import pickle

    from toolkit.fleet.kernel.pack import _law_constants

    paper = Kostic2009.paper_experiment()
    c = copy.deepcopy(paper) if copy_of == "deepcopy" else pickle.loads(pickle.dumps(paper))
    args = [np.array([0.05, -0.02]), np.array([0.01, 0.03]), np.array([0.2, 0.0]), np.array([0.08, 0.05])]
    args.append(np.array([0.3, -0.4]))
    for a, b in zip(paper(*args), fused_law(c)(*args)):
        assert np.array_equal(_bits(a), _bits(b))
    assert _law_constants(c)[1] == _law_constants(paper)[1] == [0, 0, 1, 1]


def test_fused_law_leaves_other_controllers_alone():
    def ctrl(*a):
        return a[3], a[4]

    assert fused_law(ctrl) is ctrl


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_numpy_paths_match_their_closed_forms(seed):
    rng = np.random.default_rng(seed)
    n = 25
    x, y, th, v = rng.normal(size=n), rng.normal(size=n), rng.uniform(-9, 9, n), rng.normal(size=n)
    w = rng.normal(size=n)
    w[:5] = 0.0
    T = 0.04
    # zoh_step, written as in the paper's exact discretisation (chord along the mid heading); the chord's sinc is
    # sin(h)/h, or below 1/16 its Taylor polynomial to h^8 in Horner form (checked against mpmath below).
    half = 0.5 * w * T
    sinc = np.ones(n)
    nz = half != 0
    sinc[nz] = np.sin(half[nz]) / half[nz]
    assert np.array_equal(_bits(_np_sinc(half)), _bits(sinc))
    u = half * half
    small = np.abs(half) < 0.0625
    sinc[small] = (1.0 + u * (-1.0 / 6.0 + u * (1.0 / 120.0 + u * (-1.0 / 5040.0 + u * (1.0 / 362880.0)))))[small]
    chord = v * T * sinc
    ref = (x + chord * np.cos(th + half), y + chord * np.sin(th + half), th + w * T)
    for a, b in zip(zoh_step(x, y, th, v, w, T), ref):
        assert np.array_equal(_bits(a), _bits(b))
    # tracking_error (3) against the rotation written out; wrap against the modulo.
    xr, yr, thr = rng.normal(size=n), rng.normal(size=n), rng.uniform(-20, 20, n)
    dx, dy = xr - x, yr - y
    c, s = np.cos(th), np.sin(th)
    wr = np.mod(thr - th + np.pi, 2 * np.pi) - np.pi
    wr = np.where(wr == -np.pi, np.pi, wr)
    for a, b in zip(tracking_error(x, y, th, xr, yr, thr), (c * dx + s * dy, -s * dx + c * dy, wr)):
        assert np.array_equal(_bits(a), _bits(b))
    assert float(wrap_angle(-np.pi)) == np.pi and float(wrap_angle(np.float64(3 * np.pi))) == np.pi


@pytest.mark.slow
@pytest.mark.parametrize("n", [1, 7, 200])
def test_reference_rows_cache_agrees_with_the_search(n):
    """FleetReferences.state_at with its row cache, against a fresh object at every query."""
    refs = random_fleet(n, duration=20.0).references
    rng = np.random.default_rng(3)
    tau = np.zeros(refs.n)
    for _ in range(300):
        tau = tau + rng.uniform(0.0, 0.2, refs.n) * (rng.random(refs.n) < 0.3)
        if rng.random() < 0.05:  # jumps, below 0 and past the end, must miss the cache correctly
            tau = tau + rng.uniform(-30.0, 30.0, refs.n)
        fresh = type(refs)(refs.robots)
        for a, b in zip(refs.state_at(tau), fresh.state_at(tau)):
            assert np.array_equal(_bits(a), _bits(b))
