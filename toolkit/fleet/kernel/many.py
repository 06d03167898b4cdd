"""Many fleets of one configuration at once on the compiled kernel: :func:`advance_many`.

:func:`advance_many` runs :func:`toolkit.fleet.kernel.step.advance` for independent fleets in parallel
(``prange`` over fleets; no floating-point reduction crosses fleets, so any thread count gives the same
bytes). :func:`toolkit.fleet.kernel.batched.simulate_many` drives it.
"""

from __future__ import annotations

from numba import njit, prange

from toolkit.fleet.kernel.step import STOPPED, advance

__all__ = ["advance_many"]

# numba's cache of ``advance_many`` is keyed by this file's bytes only, not by its callee: the digest of the
# callee's source is written here (``tests/test_kernel.py`` checks it), so that a change of ``advance`` changes
# this file.
CALLEES = {"step.py": "fe1397b37ca7476b"}


@njit(cache=True, parallel=True)
def advance_many(ip, fp, P, C, SS, EE, BB, OO, k0, k1, codes):
    """:func:`advance` for many fleets of one configuration at once, threads over fleets (``prange``).

    ``SS``, ``EE``, ``BB``, ``OO`` are tuples of arrays with a leading fleet axis; ``codes`` (F, 2) gets
    each fleet's ``(code, k)``. Fleets never share a floating-point reduction: any thread count, same bytes.
    """
    F = codes.shape[0]
    for f in prange(F):
        if codes[f, 0] == STOPPED:  # stopped at a collision in an earlier call: stays where it is
            continue
        S = (SS[0][f], SS[1][f], SS[2][f], SS[3][f], SS[4][f], SS[5][f], SS[6][f], SS[7][f], SS[8][f])
        E = (EE[0][f], EE[1][f], EE[2][f], EE[3][f], EE[4][f], EE[5][f], EE[6][f], EE[7][f], EE[8][f])
        B = (
            (
                BB[0][f],
                BB[1][f],
                BB[2][f],
                BB[3][f],
                BB[4][f],
                BB[5][f],
                BB[6][f],
                BB[7][f],
                BB[8][f],
                BB[9][f],
                BB[10][f],
                BB[11][f],
                BB[12][f],
                BB[13][f],
                BB[14][f],
                BB[15][f],
            ),
            BB[16][f],
        )
        O = (OO[0][f], OO[1][f], OO[2][f], OO[3][f], OO[4][f], OO[5][f], OO[6][f])
        code, kk = advance(ip, fp, P, C, S, E, B, O, k0, k1)
        codes[f, 0], codes[f, 1] = code, kk
