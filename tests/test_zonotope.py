"""The funnel's zonotope (toolkit.verify.zonotope) against a brute-force propagation that keeps every generator.

The reference below stores each deviation ``delta_i`` as its own generator matrix over one global list of
coefficients (the start box's three, then each step's noise and box columns), with no rotating blocks and no
reduction: ``delta_{k+1} = A_k delta_k + Bd_k delta_j(k) + [NG_k, diag E_k]``, ``j(k) = max(k - d, 0)``. Its hull
is the exact one of the set; the zonotope's must equal it while no generator has been reduced, contain it after,
and stay close to it for a contracting loop (the wrapping effect kept small).
"""

import numpy as np
import pytest

from toolkit.verify.funnel import propagate
from toolkit.verify.zonotope import KEEP, Zonotope, box_bounds, reduce_generators


def _system(K, n, d, q=5, seed=0):
    """Random contracting Jacobians, noise generators and boxes of the shapes the funnel uses."""
    rng = np.random.default_rng(seed)
    rot = rng.normal(size=(K, n, 3, 3)) * 0.05
    A = 0.93 * np.eye(3) + rot
    Bd = rng.normal(size=(K, n, 3, 3)) * 0.03
    NG = rng.normal(size=(K, n, 3, q)) * 1e-3
    E = rng.uniform(0.0, 1e-4, size=(K, n, 3))
    start = rng.uniform(1e-4, 1e-3, size=(n, 3))
    return A, Bd, NG, E, start


def _brute_force_hull(A, Bd, NG, E, start, d):
    """Exact hull half-widths of ``delta_1 .. delta_K`` (K, n, 3): every generator kept, plain loops."""
    K, n = A.shape[:2]
    out = np.zeros((K, n, 3))
    for r in range(n):
        deltas = [np.diag(start[r])]  # delta_0 over the coefficients seen so far
        for k in range(K):
            j = max(k - d, 0)
            cols = deltas[-1].shape[1]
            now, cap = (np.pad(deltas[i], ((0, 0), (0, cols - deltas[i].shape[1]))) for i in (k, j))
            new = np.hstack([A[k, r] @ now + Bd[k, r] @ cap, NG[k, r], np.diag(E[k, r])])
            deltas.append(new)
            out[k, r] = np.abs(new).sum(axis=1)
    return out


@pytest.mark.parametrize("d", [0, 1, 3])
def test_without_reduction_the_hull_is_the_exact_one(d):
    sysm = _system(60, 3, d, seed=d)
    hull, radius = Zonotope(sysm[-1], d, sysm[2].shape[3] + 3).advance(*sysm[:4])
    exact = _brute_force_hull(*sysm, d)
    assert np.all(hull >= exact) and np.allclose(hull, exact, rtol=1e-11, atol=0)
    # the octagon bound of the position part is at least the box's largest side and at most its diagonal / cos(pi/8)
    assert np.all(radius >= np.max(exact[..., :2], axis=-1))
    assert np.all(radius <= np.hypot(hull[..., 0], hull[..., 1]) / np.cos(np.pi / 8) * (1 + 1e-9))


def test_after_reduction_the_hull_contains_the_exact_one_and_stays_close_to_it():
    d = 1
    sysm = _system(KEEP + KEEP // 2 + 40, 2, d, seed=7)  # two reductions
    hull, _ = Zonotope(sysm[-1], d, sysm[2].shape[3] + 3).advance(*sysm[:4])
    exact = _brute_force_hull(*sysm, d)
    assert np.all(hull >= exact)
    ratio = np.max(hull / exact)
    assert 1.0 < ratio < 1.5, ratio  # reduced (not exact) and the wrapping effect small


def test_advancing_by_windows_with_discarded_trials_is_one_pass():
    d = 1
    A, Bd, NG, E, start = _system(2 * KEEP + 17, 2, d, seed=3)
    one, r_one = Zonotope(start, d, NG.shape[3] + 3).advance(A, Bd, NG, E)
    z = Zonotope(start, d, NG.shape[3] + 3)
    got = []
    for k0 in range(0, A.shape[0], 137):
        sl = slice(k0, k0 + 137)
        z.copy().advance(A[sl], Bd[sl], NG[sl], 10 * E[sl])  # a trial, discarded: the copy leaves z alone
        got.append(z.advance(A[sl], Bd[sl], NG[sl], E[sl]))
    assert np.array_equal(np.concatenate([g[0] for g in got]), one)
    assert np.array_equal(np.concatenate([g[1] for g in got]), r_one)


def test_propagate_is_the_zonotope_with_the_start_box_in_front():
    d = 2
    A, Bd, NG, E, start = _system(50, 2, d, seed=5)
    hull, radius = propagate(A, Bd, NG, E, start, d)
    h, r = Zonotope(start, d, NG.shape[3] + 3).advance(A, Bd, NG, E)
    assert np.array_equal(hull[1:], h) and np.array_equal(radius[1:], r)
    h0, r0 = box_bounds(start, start[:, 0] + start[:, 1])
    assert np.array_equal(hull[0], h0) and np.array_equal(radius[0], r0) and np.all(hull[0] >= start)


def test_the_reduced_generators_contain_the_zonotope_in_every_direction():
    """Containment ``Z subset Z_red`` read through support functions ``h(c) = sum_i |c . g_i|`` in many directions
    (the principal axes, the coordinate axes and random ones), for a set elongated as a contracted loop's is."""
    rng = np.random.default_rng(11)
    Gc = rng.normal(size=(2, 6, 40)) * np.logspace(0, -3, 6)[None, :, None]
    Gc[1] = np.linalg.qr(rng.normal(size=(6, 6)))[0] @ Gc[1]  # rotated: not axis-aligned
    red = reduce_generators(Gc)
    assert red.shape == (2, 6, 12)
    for r in range(2):
        dirs = np.vstack([np.eye(6), np.linalg.svd(Gc[r])[0].T, rng.normal(size=(500, 6))])
        h_z = np.abs(dirs @ Gc[r]).sum(axis=1)
        h_red = np.abs(dirs @ red[r]).sum(axis=1)
        assert np.all(h_z <= h_red * (1 + 1e-12))
        assert np.max(h_red / h_z) < 3.0  # a box in the principal axes: not the axis box of a rotated set
