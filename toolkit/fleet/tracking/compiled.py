"""A compiled single-robot closed loop: controller (15) + exact ZOH over K samples, in C.

The step ``(pose_k, ref_k) -> (pose_{k+1}, (v_k, omega_k))`` is built from the toolkit's own
controller, error transform (3) and ZOH step with the CasADi backend (the same code the NumPy
harness runs), accumulated over K samples with ``mapaccum``, emitted as C by CasADi's code
generator and compiled once with the system C compiler. The shared object is cached under a hash
of the generated source, so a second process (a Dask worker) loads it without compiling. Without
a compiler, or when compilation fails, the same CasADi function runs on CasADi's virtual machine.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path as FsPath

import numpy as np

from toolkit.model.ops import CASADI
from toolkit.model.unicycle import tracking_error, zoh_step

__all__ = ["CompiledLoop", "cache_dir", "compiled_tracker"]

_CFLAGS = ("-O2", "-fPIC", "-shared")  # no -ffast-math: the loop must agree with NumPy to round-off


def cache_dir() -> FsPath:
    """Where compiled loops are kept: ``$CFTC_CACHE`` or ``$XDG_CACHE_HOME/cftc`` (default ``~/.cache/cftc``)."""
    env = os.environ.get("CFTC_CACHE")
    if env:
        return FsPath(env)
    return FsPath(os.environ.get("XDG_CACHE_HOME", FsPath.home() / ".cache")) / "cftc"


def _step_function(controller, T):
    import casadi as ca

    z = ca.SX.sym("z", 3)
    r = ca.SX.sym("r", 5)
    e = tracking_error(z[0], z[1], z[2], r[0], r[1], r[2], ops=CASADI)
    v, w = controller(*e, r[3], r[4], ops=CASADI)
    nxt = zoh_step(z[0], z[1], z[2], v, w, T, ops=CASADI)
    return ca.Function("step", [z, r], [ca.vertcat(*nxt), ca.vertcat(v, w)])


class CompiledLoop:
    """One robot's sampled-data loop over K samples of length T, compiled to C when possible.

    Parameters
    ----------
    controller : Kostic2009-like
        Called with ``ops=CASADI``; its gains are baked into the code.
    K : int
        Samples.
    T : float
        Sample time [s].
    compiler : str or None
        C compiler command (default ``$CC`` or ``gcc``); ``None`` forces the CasADi VM.
    cache : path, optional
        Directory of compiled objects (default :func:`cache_dir`).

    Attributes
    ----------
    backend : str
        ``"C (<compiler>)"`` or ``"CasADi VM"``.
    build_time : float
        Seconds spent building (code generation, compilation or loading) [s].
    fallback_reason : str
        Why the VM is used (empty when compiled).
    """

    def __init__(self, controller, K: int, T: float, compiler: str | None = "default", cache=None):
        import casadi as ca

        t0 = time.perf_counter()
        self.K, self.T = int(K), float(T)
        self.vm = _step_function(controller, self.T).mapaccum("cftc_loop", self.K)
        self.fallback_reason = ""
        fn = None
        if compiler == "default":
            compiler = os.environ.get("CC", "gcc")
        if compiler is None:
            self.fallback_reason = "no compiler requested"
        elif shutil.which(compiler) is None:
            self.fallback_reason = f"compiler {compiler!r} not found"
        else:
            try:
                fn = self._compile(ca, compiler, FsPath(cache) if cache is not None else cache_dir())
            except (OSError, subprocess.CalledProcessError, RuntimeError) as exc:
                self.fallback_reason = f"compilation failed ({type(exc).__name__})"
        self.loop = fn if fn is not None else self.vm
        self.backend = f"C ({compiler})" if fn is not None else "CasADi VM"
        self.build_time = time.perf_counter() - t0

    def _compile(self, ca, compiler, cache: FsPath):
        with tempfile.TemporaryDirectory() as tmp:
            cg = ca.CodeGenerator("cftc_loop.c", {"with_header": False})
            cg.add(self.vm)
            cg.generate(tmp + os.sep)
            src = (FsPath(tmp) / "cftc_loop.c").read_text()
        digest = hashlib.sha256((src + compiler + " ".join(_CFLAGS) + ca.__version__).encode()).hexdigest()[:20]
        so = cache / f"cftc_loop_{digest}.so"
        self.cached = so.is_file()
        if not self.cached:
            cache.mkdir(parents=True, exist_ok=True)
            # Compile to a private name, then rename: concurrent workers never load a half-written object.
            fd, tmp_c = tempfile.mkstemp(dir=cache, suffix=".c")
            with os.fdopen(fd, "w") as fh:
                fh.write(src)
            tmp_so = tmp_c[:-2] + ".so"
            try:
                subprocess.run([compiler, *_CFLAGS, tmp_c, "-o", tmp_so, "-lm"], check=True, capture_output=True)
                os.replace(tmp_so, so)
            finally:
                for p in (tmp_c, tmp_so):
                    if os.path.exists(p):
                        os.unlink(p)
        self.library = so
        return _CLoop(so)

    def __call__(self, pose0, refs):
        """Run the loop.

        Parameters
        ----------
        pose0 : array_like, shape (3,)
            Initial pose ``(x, y, theta)`` [m, m, rad].
        refs : ndarray, shape (5, K)
            ``(x_ref, y_ref, theta_ref, v_ref, omega_ref)`` at the samples.

        Returns
        -------
        poses : ndarray, shape (3, K)
            Pose after each sample (theta not wrapped).
        inputs : ndarray, shape (2, K)
            Held ``(v, omega)`` of each sample.
        """
        if isinstance(self.loop, _CLoop):
            return self.loop(pose0, refs)
        x, u = self.loop(np.asarray(pose0, dtype=float), refs)
        return np.asarray(x), np.asarray(u)


class _CLoop:
    """The generated C function called through ctypes on NumPy buffers (no conversion to CasADi matrices).

    CasADi's generated entry point is ``int f(const double **arg, double **res, long long *iw,
    double *w, int mem)`` with column-major dense arguments; a (5, K) column-major matrix is a
    C-contiguous (K, 5) array, so the references are passed transposed without copying.
    """

    def __init__(self, so):
        import ctypes

        self._lib = lib = ctypes.CDLL(str(so))
        ci = ctypes.c_longlong
        sz = [ci() for _ in range(4)]
        lib.cftc_loop_work(*(ctypes.byref(v) for v in sz))
        n_arg, n_res, n_iw, n_w = (max(int(v.value), 1) for v in sz)
        self._iw = np.zeros(n_iw, dtype=np.int64)
        self._w = np.zeros(n_w)
        self._arg = (ctypes.c_void_p * n_arg)()
        self._res = (ctypes.c_void_p * n_res)()
        self._f = lib.cftc_loop
        self._f.restype = ctypes.c_int
        vp = ctypes.c_void_p
        self._f.argtypes = [vp, vp, vp, vp, ctypes.c_int]  # pointers must not be narrowed to C int
        self._mem = lib.cftc_loop_checkout()

    def __call__(self, pose0, refs):
        z0 = np.ascontiguousarray(pose0, dtype=float)
        r = np.ascontiguousarray(np.asarray(refs, dtype=float).T)  # (K, 5) C order = (5, K) column-major
        K = r.shape[0]
        x = np.empty((K, 3))
        u = np.empty((K, 2))
        self._arg[0], self._arg[1] = z0.ctypes.data, r.ctypes.data
        self._res[0], self._res[1] = x.ctypes.data, u.ctypes.data
        if self._f(self._arg, self._res, self._iw.ctypes.data, self._w.ctypes.data, self._mem) != 0:
            raise RuntimeError("compiled loop returned an error")
        return x.T, u.T


_CACHE: dict = {}
_CACHE_MAX = 32


def compiled_tracker(controller, K: int, T: float):
    """The cached CasADi-VM :class:`CompiledLoop` of ``(controller, K, T)`` for ``fleet.track``, or None.

    The VM form needs no compiler and builds in milliseconds, so ``track`` of a few robots (where the
    NumPy loop pays its per-call overhead at every sample) uses it for any K; None when the controller has
    no CasADi form, and the caller runs the NumPy loop, which is the reference implementation.
    """
    try:
        key = (controller, int(K), float(T))
        hash(key)
    except TypeError:
        return None
    if key in _CACHE:
        return _CACHE[key]
    try:
        loop = CompiledLoop(controller, K, T, compiler=None)
    except Exception:  # noqa: BLE001 - no CasADi form of this controller: the NumPy loop runs instead (remembered)
        loop = None
    if len(_CACHE) >= _CACHE_MAX:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = loop
    return loop
