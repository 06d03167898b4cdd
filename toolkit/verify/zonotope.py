"""The zonotope of a funnel's deviations, advanced sample by sample and resumable (:mod:`toolkit.verify.funnel`).

The set of the stacked deviations ``(delta_k, ..., delta_k-d)`` of every robot, ``c + G b`` with ``|b|_inf <= 1``
(the centre is the nominal run: 0), under ``delta_{k+1} = A_k delta_k + Bd_k delta_j(k) + NG_k w + [-E_k, E_k]``.
The linear images are exact (the matrix products' rounding is covered by the callers' ``1e-14 |J|`` allowance in
``E`` and by the ``1e-12`` relative enlargement of every bound); the generators of the last :data:`KEEP` samples
are kept exactly, and every :data:`KEEP` / 2 samples the older half and the accumulated part are replaced by
:func:`reduce_generators` (a box in their principal axes that contains them). The hull and the octagon radius of
the position part are read from the support function in the directions of :data:`P5`.

Written once, used twice: the global induction's one-pass propagation (:func:`toolkit.verify.funnel.propagate`)
and the causal induction's windows (:mod:`toolkit.verify.funnel_causal`, which copies and resumes it).
"""

from __future__ import annotations

import numpy as np

__all__ = ["KEEP", "P5", "Zonotope", "reduce_generators", "box_bounds"]

#: Samples whose zonotope generators are kept exactly (older ones are reduced, :func:`reduce_generators`).
KEEP = 320
#: The support directions read: x_e, y_e, theta_e, and x_e +- y_e (the octagon of the position part's radius).
P5 = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -1, 0]], dtype=float)


def box_bounds(h3, diag_sum):
    """Rounded-up hull and octagon radius from the support values (shapes ``(..., 3)`` and ``(...)``).

    Parameters
    ----------
    h3 : ndarray, shape (..., 3)
        Support values in the directions x_e, y_e, theta_e [m, m, rad].
    diag_sum : ndarray, shape (...)
        The larger support value in the directions ``x_e +- y_e`` (not normalised) [m].

    Returns
    -------
    hull : ndarray, shape (..., 3)
        Half-widths of the interval hull, rounded up.
    radius : ndarray, shape (...)
        A bound of the position part's Euclidean norm: the octagon's support / ``cos(pi / 8)`` [m].
    """
    hull = h3 * (1.0 + 1e-12)
    diag = diag_sum * ((1.0 + 1e-12) / np.sqrt(2.0))
    radius = np.maximum(np.maximum(hull[..., 0], hull[..., 1]), diag) * ((1.0 + 1e-12) / np.cos(np.pi / 8))
    return hull, radius


def reduce_generators(Gc):
    """``2 N`` generators (n, N, 2 N) whose zonotope contains the one of ``Gc`` (n, N, c): a box in principal axes.

    ``U`` the left singular vectors of ``Gc`` (the eigenvectors of ``Gc Gc^T``; any float matrix would do: only what is
    computed below is used), ``Z = U^T Gc``
    and the residual ``Rs = Gc - U Z`` (float). ``Gc b = U Z b + Rs b``, ``|Z b| <= sum |Z|`` and ``|Rs b| <=
    sum |Rs|``, each sum and product rounded up by the allowance ``(c + N + 4) u`` of their magnitudes: the generators
    ``U diag(sum |Z|)`` and ``diag(sum |Rs| + allowance)``. For the elongated sets of a contracting loop this is much
    tighter than the axis-aligned box (the wrapping effect).
    """
    n, N, c = Gc.shape
    # the principal axes from the N x N Gram matrix (its eigenvectors are the left singular vectors of Gc, at a
    # fraction of the SVD's cost on N x c); NaN/inf entries (an unbounded set) give the identity
    gram = Gc @ np.transpose(Gc, (0, 2, 1))
    ok = np.isfinite(gram).all(axis=(1, 2))
    U = np.broadcast_to(np.eye(N), (n, N, N)).copy()
    if ok.any():
        U[ok] = np.linalg.eigh(gram[ok])[1]
    Ut = np.transpose(U, (0, 2, 1))
    Z = Ut @ Gc
    Rs = Gc - U @ Z
    u = (c + N + 4) * np.finfo(float).eps
    aZ = np.abs(Z).sum(axis=2) * (1.0 + u) + u * (np.abs(Ut) @ np.abs(Gc)).sum(axis=2)
    aR = np.abs(Rs).sum(axis=2) + u * (np.abs(Gc) + np.abs(U) @ np.abs(Z)).sum(axis=2)
    out = np.concatenate([U * aZ[:, None, :], aR[:, :, None] * np.eye(N)], axis=2)
    # the float product U * aZ is rounded: enlarge the residual box by its bound
    out[:, :, N:] += (u * np.abs(U) @ aZ[:, :, None])[..., 0][:, :, None] * np.eye(N)
    return out


class Zonotope:
    """The zonotope of ``(delta_k, ..., delta_k-d)`` of every robot, advanced step by step (resumable).

    The same set and the same reduction schedule as :func:`toolkit.verify.funnel.propagate` (generators of the
    last ``KEEP`` samples exact, older ones reduced to a box in their principal axes), with the state kept between
    calls so that a window's propagation resumes where the proven prefix ends.

    Parameters
    ----------
    start : ndarray, shape (n, 3)
        Half-widths of the box of ``delta_0`` (every delayed copy is ``delta_0``).
    d : int
        Latency [samples].
    per : int
        Generators added per step (the noise's and the box's 3).
    """

    def __init__(self, start, d: int, per: int):
        n = start.shape[0]
        self.d, self.N, self.per = int(d), 3 * (int(d) + 1), int(per)
        self.L = 2 * self.N
        self.cap = self.L + self.per * KEEP
        self.G = np.zeros((n, self.N, self.cap))
        for b in range(self.d + 1):
            self.G[:, 3 * b : 3 * b + 3, :3] = start[:, :, None] * np.eye(3)
        self.g, self.k = self.L, 0

    def copy(self) -> Zonotope:
        """An independent copy (the generators copied)."""
        z = object.__new__(type(self))
        z.__dict__.update(self.__dict__)
        z.G = self.G.copy()
        return z

    def advance(self, A, Bd, NG, E):
        """Steps ``k .. k + W - 1``: ``delta_{k+1} = A delta_k + Bd delta_j(k) + NG w + [-E, E]``.

        Parameters
        ----------
        A, Bd : ndarray, shape (W, n, 3, 3)
        NG : ndarray, shape (W, n, 3, q)
        E : ndarray, shape (W, n, 3)

        Returns
        -------
        hull : ndarray, shape (W, n, 3)
            Half-widths of the hulls of ``delta_k+1 .. delta_k+W`` (rounded up).
        radius : ndarray, shape (W, n)
            Bounds of the position part's Euclidean norm (the octagon's support function / cos(pi / 8)).
        """
        W, n = A.shape[:2]
        d, N = self.d, self.N
        gens = np.concatenate([NG, E[..., None] * np.eye(3)], axis=3)
        gens_abs = np.abs(P5 @ gens).sum(axis=3)
        h5 = np.empty((W, n, 5))
        M = np.zeros((n, 3, N))
        for i in range(W):
            if self.g + self.per > self.cap:
                cut = self.L + self.per * (KEEP // 2)
                red, rest = reduce_generators(self.G[:, :, :cut]), self.G[:, :, cut : self.g].copy()
                self.G[:, :, : self.L] = red
                self.G[:, :, self.L : self.L + rest.shape[2]] = rest
                self.G[:, :, self.L + rest.shape[2] : self.g] = 0.0
                self.g = self.L + rest.shape[2]
            b = self.k % (d + 1)
            nb = (b + 1) % (d + 1)
            M[:] = 0.0
            M[:, :, 3 * b : 3 * b + 3] += A[i]
            M[:, :, 3 * nb : 3 * nb + 3] += Bd[i]
            top = np.matmul(P5 @ M, self.G[:, :, : self.g])
            self.G[:, 3 * nb : 3 * nb + 3, : self.g] = top[:, :3]
            self.G[:, 3 * nb : 3 * nb + 3, self.g : self.g + self.per] = gens[i]
            h5[i] = np.abs(top, out=top).sum(axis=2) + gens_abs[i]
            self.g += self.per
            self.k += 1
        return box_bounds(h5[..., :3], np.maximum(h5[..., 3], h5[..., 4]))
