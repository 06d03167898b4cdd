"""Backend agreement: the NumPy law (what the simulator runs), the lambdified SymPy law (what the proofs
read) and the CasADi law (what the NLPs use) give the same (v, omega).

Checked on a deterministic set of states and admissible references: random ones (seed 0), theta_e = 0,
+-pi and beyond pi (4, -7, 20: theta_e is not wrapped), tiny (1e-9) and large (1e3) errors, to 1e-12
relative (relative to the larger of the two values and the limit v_max or omega_max, so that values near 0
are compared at the limit's scale). A law that takes ``t``, ``v_ref_dot`` or ``omega_ref_dot`` gets the same
sampled values of them in the three backends (:func:`derivations.engine.extras.sample_arrays`).
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from toolkit.controllers.base import law_arguments
from toolkit.controllers.hypotheses import EXTRA_SYMBOLS, OMEGA_REF, V_REF
from toolkit.model.ops import CASADI, NUMPY, SYMPY

from ..engine.claim import FAILS, HOLDS, SKIPPED, Claim, Stopwatch
from ..engine.extras import sample_arrays
from ..engine.forms import SYM

__all__ = ["claim_backends", "sample_points", "RTOL"]

RTOL = 1e-12


def sample_points(v_max: float, omega_max: float, seed: int = 0):
    """``(x_e, y_e, theta_e, v_ref, omega_ref)`` arrays: random, special angles, tiny and large errors."""
    rng = np.random.default_rng(seed)
    n = 64
    x = rng.normal(scale=0.5, size=n)
    y = rng.normal(scale=0.5, size=n)
    th = rng.uniform(-math.pi, math.pi, size=n)
    # theta_e lives in R (the error is not wrapped): angles beyond pi too, where a wrapped branch differs
    special_th = np.array([0.0, math.pi, -math.pi, 1e-9, -1e-9, 4.0, -7.0, 20.0])
    special_xy = np.array([1e-9, 1e-9, -1e-9, 1e3, -1e3, 1e3, 0.0, 0.0])
    x = np.concatenate([x, special_xy, -special_xy[::-1]])
    y = np.concatenate([y, special_xy[::-1], special_xy])
    th = np.concatenate([th, special_th, special_th[::-1]])
    m = x.size
    v_r = rng.uniform(-0.95, 0.95, size=m) * v_max
    w_r = rng.uniform(-0.95, 0.95, size=m) * omega_max
    v_r[n : n + 4] = 0.0
    return x, y, th, v_r, w_r


def claim_backends(controller, subject: str) -> Claim:
    """NumPy, lambdified SymPy and CasADi evaluations of the law agree to 1e-12 relative.

    Parameters
    ----------
    controller : controller
        The law: any object with the controller protocol (``__call__``, ``lyapunov``, ``dissipation``,
        ``v_max``, ``omega_max``), with numbers or SymPy symbols for its gains.
    subject : str
        The name the claim's id starts with.

    Returns
    -------
    Claim
        Id ``"<subject>/backends"``; verdict ``holds``, ``fails`` (with the first point beyond 1e-12) or
        ``not applicable`` (symbolic gains: the numeric subjects run the same code).
    """
    from toolkit.controllers.base import Form15

    cid = f"{subject}/backends"
    eq = "(15)" if isinstance(controller, Form15) else "the law"  # not (15) for a law of another form
    names = [n for n in ("t", "v_ref_dot", "omega_ref_dot") if n in law_arguments(controller)]
    try:
        vm, wm = float(controller.v_max), float(controller.omega_max)
        x, y, th, v_r, w_r = sample_points(vm, wm)
        extra = sample_arrays(names, x.shape)  # the same values for the three backends
        with np.errstate(all="ignore"):  # a NaN or an overflow is what the claim reports, not a warning line
            out = controller(x, y, th, v_r, w_r, ops=NUMPY, **extra)
        v_np, w_np = (np.broadcast_to(np.asarray(a, dtype=float), x.shape) for a in out)
    except TypeError:
        return Claim(
            id=cid,
            equation=eq,
            subject=subject,
            title="NumPy, SymPy and CasADi agree",
            statement="",
            verdict=SKIPPED,
            note="symbolic parameters: the backends are compared on the "
            "numeric subjects (a numeric instance runs the same code)",
        )
    import casadi as ca

    with Stopwatch() as w:
        xs, ys, ts = SYM.errors
        syms = [EXTRA_SYMBOLS[n] for n in names]
        v_s, w_s = controller(xs, ys, ts, V_REF, OMEGA_REF, ops=SYMPY, **dict(zip(names, syms)))
        f = sp.lambdify([xs, ys, ts, V_REF, OMEGA_REF, *syms], [v_s, w_s], ["scipy", "numpy"])
        cols = [extra[n] for n in names]
        with np.errstate(all="ignore"):
            v_sp, w_sp = (np.broadcast_to(np.asarray(a, dtype=float), x.shape) for a in f(x, y, th, v_r, w_r, *cols))
        e = ca.SX.sym("e", 5 + len(names))
        v_c, w_c = controller(e[0], e[1], e[2], e[3], e[4], ops=CASADI, **{n: e[5 + i] for i, n in enumerate(names)})
        F = ca.Function("law", [e], [v_c, w_c])
        out = F.map(x.size)(np.vstack([x, y, th, v_r, w_r, *cols]))
        v_ca, w_ca = np.asarray(out[0]).ravel(), np.asarray(out[1]).ravel()
        worst = {}
        bad = None
        for name, ref, lim, others in (
            ("v", v_np, vm, {"sympy": v_sp, "casadi": v_ca}),
            ("omega", w_np, wm, {"sympy": w_sp, "casadi": w_ca}),
        ):
            for bname, val in others.items():
                with np.errstate(all="ignore"):  # inf - inf: not finite, made inf on the next line
                    scale = np.maximum(np.maximum(np.abs(ref), np.abs(val)), lim)
                    err = np.abs(val - ref) / scale
                err = np.where(np.isfinite(val) & np.isfinite(ref), err, np.inf)
                i = int(np.argmax(err))
                worst[f"{name}: numpy vs {bname}"] = float(err[i])
                if err[i] > RTOL and bad is None:
                    bad = {
                        "input": name,
                        "backend": bname,
                        "x_e": float(x[i]),
                        "y_e": float(y[i]),
                        "theta_e": float(th[i]),
                        "v_ref": float(v_r[i]),
                        "omega_ref": float(w_r[i]),
                        **{n: float(extra[n][i]) for n in names},
                        "numpy": float(ref[i]),
                        bname: float(val[i]),
                        "relative_error": float(err[i]),
                    }
    ok = bad is None
    return Claim(
        id=cid,
        equation=eq,
        subject=subject,
        title="The NumPy law (simulated), the SymPy law (proved) and the CasADi law (optimised) agree",
        statement=r"|u_{\mathrm{numpy}} - u_{\mathrm{sympy}}|,\ |u_{\mathrm{numpy}} - u_{\mathrm{casadi}}| \le "
        r"10^{-12} \max(|u|, u_{\max})",
        verdict=HOLDS if ok else FAILS,
        counterexample=bad,
        numbers={"n_points": int(x.size), "worst_relative_error": {k: float(f"{v:.3g}") for k, v in worst.items()}},
        note=(
            f"{x.size} points (seed 0): random states and admissible references, theta_e = 0, +-pi, 4, -7 and 20, "
            "errors of 1e-9 and 1e3, v_ref = 0. A finite check over these points (the proofs read the SymPy branch: "
            "this claim ties it to the branch the simulator runs)." + ("" if ok else " The backends disagree.")
        ),
        seconds=w.seconds,
    )
