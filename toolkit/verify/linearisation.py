"""The exact one-sample linearisation ``A_d(T) = dF_T/de`` at zero error of the sampled ZOH loop.

``F_T(e) = tracking_error(zoh(0, u(e), T), zoh(e, (v_ref, omega_ref), T))`` with ``u(e) = controller(e, v_ref,
omega_ref)`` (15), see :mod:`toolkit.verify.sampling`. Both ways below differentiate the toolkit's own
controller, ZOH step and error transform (each written once, against an ``ops`` namespace), exactly to round-off:

- :func:`dual_jacobians`, forward mode in NumPy (:data:`toolkit.model.dual.DUAL`), vectorised over the
  operating points: what the sample-time search runs;
- :func:`casadi_jacobians`, CasADi's algorithmic differentiation of the symbolic graph: the reference (the
  tests compare the two), and the fallback for a law the dual namespace cannot run.

:func:`jacobians` takes the first and falls back to the second for a law that raises under the dual namespace,
returns something else than duals, or whose dual values differ from its NumPy values (a law that branches on
its namespace).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from toolkit.model.dual import DUAL, Dual, seeds
from toolkit.model.ops import CASADI, NUMPY
from toolkit.model.unicycle import tracking_error, zoh_step

__all__ = [
    "discrete_linearisation",
    "jacobians",
    "Linearisation",
    "dual_jacobians",
    "casadi_jacobians",
    "DualUnsupported",
    "BLOCK",
]


@lru_cache(maxsize=16)
def _jacobian_function(controller):
    """CasADi Function ``(v_ref, omega_ref, T) -> A_d`` (3x3), built once per controller."""
    import casadi as ca

    e = ca.SX.sym("e", 3)
    vr, wr, T = ca.SX.sym("v_ref"), ca.SX.sym("omega_ref"), ca.SX.sym("T")
    v, w = controller(e[0], e[1], e[2], vr, wr, ops=CASADI)
    zero = ca.SX(0.0)
    x1, y1, th1 = zoh_step(zero, zero, zero, v, w, T, ops=CASADI)  # the robot, from the origin
    xr1, yr1, thr1 = zoh_step(e[0], e[1], e[2], vr, wr, T, ops=CASADI)  # the reference, from pose e
    e1 = ca.vertcat(*tracking_error(x1, y1, th1, xr1, yr1, thr1, ops=CASADI))
    # densify: a law whose Jacobian has structural zeros (Kanayama's, Jiang's) would otherwise fill only its
    # nonzeros into the buffer of casadi_jacobians
    jac = ca.densify(ca.substitute(ca.jacobian(e1, e), e, ca.DM.zeros(3)))
    return ca.Function("A_d", [vr, wr, T], [jac])


@lru_cache(maxsize=64)
def _mapped(controller, n: int):
    return _jacobian_function(controller).map(n)


def casadi_jacobians(controller, v, w, T) -> np.ndarray:
    """``A_d`` at the points ``(v[k], w[k], T[k])`` by CasADi: shape (m, 3, 3).

    The mapped CasADi function evaluated into NumPy's memory (``Function.buffer``): the same numbers as
    ``np.asarray(f(v, w, T))``, without the conversion of a DM through a list of Python floats.

    Parameters
    ----------
    controller : Kostic2009-like
        Callable with ``ops=CASADI``; hashable (a frozen dataclass).
    v, w, T : array_like, shape (m,)
        References [m/s, rad/s] and sample times [s].

    Returns
    -------
    ndarray, shape (m, 3, 3)
    """
    m = len(v)
    f = _mapped(controller, m)
    args = [np.ascontiguousarray(a, dtype=float) for a in (v, w, T)]
    if not hasattr(f, "buffer"):  # pragma: no cover - CasADi before 3.6
        raw = np.asarray(f(*(a[None] for a in args)))
    else:
        out = np.empty(9 * m)
        buf, run = f.buffer()
        for i, a in enumerate(args):
            buf.set_arg(i, memoryview(a))
        buf.set_res(0, memoryview(out))
        run()
        raw = out.reshape(3 * m, 3).T  # CasADi stores column by column
    return raw.reshape(3, m, 3).transpose(1, 0, 2)


class DualUnsupported(TypeError):
    """The law cannot be differentiated by the dual namespace (it is then left to CasADi)."""


#: Operating points per block of the dual evaluation: arrays of a few hundred kB stay in cache, and the Python
#: overhead of a block (about 150 NumPy calls) stays small beside its arithmetic.
BLOCK = 16384


def _law_duals(controller, v, w):
    """The law (15) and its derivatives w.r.t. the error at ``e = 0``, at the points ``(v[k], w[k])``.

    Returns
    -------
    tuple of ndarray
        ``(v_cmd, dv_cmd/de, omega_cmd, domega_cmd/de)``: values shape (m,), derivatives shape (3, m).

    Raises
    ------
    DualUnsupported
        When the law does not run on duals, or its dual values at zero error are not its NumPy values.
    """
    m = len(v)
    e = seeds((m,), 3)
    try:
        with np.errstate(all="ignore"):
            out = controller(e[0], e[1], e[2], v, w, ops=DUAL)
            zero = np.zeros(m)
            want = controller(zero, zero, zero, v, w, ops=NUMPY)
    except Exception as exc:  # noqa: BLE001 - any failure of the law on duals: the CasADi path decides
        raise DualUnsupported(f"{type(exc).__name__}: {exc}") from exc
    parts = []
    for got, ref in zip(out, want):
        val, grad = (got.val, got.grad) if isinstance(got, Dual) else (got, 0.0)
        val, ref, grad = np.asarray(val), np.asarray(ref), np.asarray(grad)
        if val.dtype.kind != "f" or ref.dtype.kind != "f" or val.shape != ref.shape or val.shape != (m,):
            raise DualUnsupported("the law's dual values are not float arrays of the points' shape")
        if not np.allclose(val, ref, rtol=1e-12, atol=1e-300, equal_nan=True):
            raise DualUnsupported("the law's dual values differ from its NumPy values")
        if grad.ndim == 0:
            grad = np.zeros((3, m))
        if grad.dtype.kind != "f" or grad.shape != (3, m):
            raise DualUnsupported(f"the law's derivatives have shape {grad.shape}, not (3, {m})")
        parts += [val, grad]
    return tuple(parts)


def _step_jacobians(uv, duv, uw, duw, v, w, T) -> np.ndarray:
    """``A_d`` from the law's values and derivatives at ``e = 0``: the ZOH steps and the error transform by duals.

    The error (3) is taken without the wrap of ``theta_e`` (``tracking_error(..., wrap=False)``): the wrap adds a
    multiple of 2 pi, locally constant, so the derivative is the same; CasADi differentiates the wrap's
    ``atan2(sin, cos)`` form, the identity to round-off.

    Returns
    -------
    ndarray, shape (3, 3, m)
        ``out[i, j, k]`` is ``A_d[i, j]`` at point k (component-major: each entry contiguous over the points).
    """
    m = len(v)
    e = seeds((m,), 3)
    with np.errstate(all="ignore"):
        x1, y1, th1 = zoh_step(0.0, 0.0, 0.0, Dual(uv, duv), Dual(uw, duw), T, ops=DUAL)  # the robot
        xr1, yr1, thr1 = zoh_step(e[0], e[1], e[2], v, w, T, ops=DUAL)  # the reference, from pose e
        rows = tracking_error(x1, y1, th1, xr1, yr1, thr1, ops=DUAL, wrap=False)
    out = np.empty((3, 3, m))
    for i, r in enumerate(rows):
        out[i] = r.grad if isinstance(r, Dual) else 0.0
    return out


class Linearisation:
    """``A_d(T)`` at operating points ``(V[k], W[k])``, the law's part evaluated once for all sample times.

    The law's value and derivative at ``e = 0`` do not depend on T: they are taken by duals once per distinct
    point (:func:`_law_duals`); each :meth:`matrices` then runs only the ZOH steps and the error transform. A law the
    dual namespace cannot run is left to :func:`casadi_jacobians` (the same matrices, to round-off). The
    search of :mod:`toolkit.verify.sampling` builds one for all its points and asks it for each batch.

    Parameters
    ----------
    controller : Kostic2009-like
    V, W : ndarray, shape (n,)
        The operating points [m/s, rad/s] (repeats allowed).
    """

    def __init__(self, controller, V, W):
        self.controller = controller
        self.V = np.asarray(V, dtype=float) + 0.0  # -0.0 and 0.0 are one point
        self.W = np.asarray(W, dtype=float) + 0.0
        n = len(self.V)
        order = np.lexsort((self.W, self.V))
        new = np.ones(n, dtype=bool)
        sv, sw = self.V[order], self.W[order]
        new[1:] = (sv[1:] != sv[:-1]) | (sw[1:] != sw[:-1])
        self.key = np.empty(n, dtype=np.intp)  # the distinct point of each entry
        self.key[order] = np.cumsum(new) - 1
        self.kv, self.kw = sv[new], sw[new]
        self.law = None
        self.reason = _DUAL_UNSUPPORTED.get(_memo_key(controller))
        if self.reason is None:
            try:
                blocks = [
                    _law_duals(controller, self.kv[a : a + BLOCK], self.kw[a : a + BLOCK])
                    for a in range(0, len(self.kv), BLOCK)
                ]
                self.law = tuple(np.concatenate(p, axis=-1) for p in zip(*blocks)) if blocks else None
            except DualUnsupported as exc:
                self.reason = str(exc)
                _remember(controller, self.reason)
        self.dual = self.reason is None

    def distinct(self, idx, T):
        """The distinct ``(point, T)`` among entries ``idx`` with sample times ``T`` [s] (arrays of one length).

        Returns
        -------
        keys : ndarray of int, shape (m,)
            The distinct points (indices into ``kv``, ``kw``), sorted by point then T.
        times : ndarray, shape (m,)
            Their sample times [s].
        inverse : ndarray of int, shape (len(idx),)
            The distinct pair of each entry.
        first : ndarray of int, shape (m,)
            The first entry (a position in ``idx``) of each distinct pair.
        """
        idx = np.asarray(idx, dtype=np.intp)
        T = np.broadcast_to(np.asarray(T, dtype=float), idx.shape) + 0.0
        n = len(idx)
        k = self.key[idx]
        if n and T[0] == T.min() == T.max():  # one T (the ladder): the distinct points, by a table, no sort
            seen = np.zeros(len(self.kv), dtype=bool)
            seen[k] = True
            keys = np.flatnonzero(seen)
            slot = np.cumsum(seen) - 1
            first = np.full(len(self.kv), n, dtype=np.intp)
            np.minimum.at(first, k, np.arange(n, dtype=np.intp))  # the first entry of each point
            return keys, np.full(len(keys), T[0]), slot[k], first[keys]
        order = np.lexsort((T, k))  # stable: the first of equal pairs comes first
        sk, st = k[order], T[order]
        new = np.ones(n, dtype=bool)
        new[1:] = (sk[1:] != sk[:-1]) | (st[1:] != st[:-1])
        inverse = np.empty(n, dtype=np.intp)
        inverse[order] = np.cumsum(new) - 1
        return sk[new], st[new], inverse, order[new]

    def matrices(self, keys, times) -> np.ndarray:
        """``A_d`` at the distinct points ``keys`` and sample times ``times`` [s]: shape (3, 3, m).

        ``out[i, j, k]`` is ``A_d[i, j]`` at pair k (component-major).
        """
        m = len(keys)
        if not self.dual:
            return casadi_jacobians(self.controller, self.kv[keys], self.kw[keys], times).transpose(1, 2, 0)
        uv, duv, uw, duw = self.law
        out = np.empty((3, 3, m))
        for a in range(0, m, BLOCK):
            kk = keys[a : a + BLOCK]
            out[:, :, a : a + BLOCK] = _step_jacobians(
                uv[kk], duv[:, kk], uw[kk], duw[:, kk], self.kv[kk], self.kw[kk], times[a : a + BLOCK]
            )
        return out


_DUAL_UNSUPPORTED: dict = {}  # controller -> reason: laws left to CasADi (a pure memo, see tests/conftest.py)


def _memo_key(controller):
    try:
        hash(controller)
    except TypeError:
        return None
    return controller


def _remember(controller, reason):
    key = _memo_key(controller)
    if key is not None:
        _DUAL_UNSUPPORTED[key] = reason


def dual_jacobians(controller, v, w, T) -> np.ndarray:
    """``A_d`` at the points ``(v[k], w[k], T[k])`` by forward-mode duals in NumPy: shape (m, 3, 3).

    Parameters
    ----------
    controller : Kostic2009-like
        Callable with ``ops=DUAL`` (any law written against its ``ops`` argument).
    v, w, T : array_like, shape (m,)
        References [m/s, rad/s] and sample times [s].

    Returns
    -------
    ndarray, shape (m, 3, 3)
        Rows and columns ordered ``(x_e, y_e, theta_e)``.

    Raises
    ------
    DualUnsupported
        When the law does not run on duals, or its dual values at zero error are not its NumPy values.
    """
    v, w, T = (np.ascontiguousarray(a, dtype=float) for a in (v, w, T))
    law = _law_duals(controller, v, w)
    return _step_jacobians(*law, v, w, T).transpose(2, 0, 1)


def jacobians(controller, v, w, T) -> np.ndarray:
    """``A_d`` at the points ``(v[k], w[k], T[k])``: by duals (:class:`Linearisation`), else by CasADi.

    Parameters
    ----------
    controller : Kostic2009-like
    v, w, T : array_like, shape (m,)
        References [m/s, rad/s] and sample times [s].

    Returns
    -------
    ndarray, shape (m, 3, 3)
    """
    lin = Linearisation(controller, v, w)
    keys, times, inverse, _ = lin.distinct(np.arange(len(lin.V)), T)
    return lin.matrices(keys, times)[:, :, inverse].transpose(2, 0, 1)


def discrete_linearisation(controller, v_ref: float, omega_ref: float, T: float) -> np.ndarray:
    """``A_d = dF_T/de`` at zero error: the exact one-sample linearisation of the ZOH loop.

    Parameters
    ----------
    controller : Kostic2009-like
        A law written against its ``ops`` argument (:func:`jacobians`).
    v_ref, omega_ref : float
        Constant references [m/s, rad/s].
    T : float
        Sample time [s].

    Returns
    -------
    ndarray, shape (3, 3)
        Rows and columns ordered ``(x_e, y_e, theta_e)``.
    """
    return jacobians(controller, [float(v_ref)], [float(omega_ref)], [float(T)])[0]
