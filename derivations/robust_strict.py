"""Claims of the strict robust tube (:mod:`toolkit.verify.robust_strict`), ``U = V + mu y_e theta_e``.

* ``robust-strict-identity``: dU/dt along (4) with the perturbed input, exactly (SymPy, the law as written);
* ``robust-strict-terms``: the elementary inequalities that bound each term on the box B (``0 <= theta sin theta
  <= theta^2``, sinc decreasing on ``[0, pi]``, ``sigma(z)/z`` non-increasing on ``z > 0``, ``root - 1 =
  q / (root + 1)``, ``sqrt(2 p)|y theta| <= p y^2 + theta^2 / 2``);
* ``robust-strict-matrix``: ``b'z - z'Nz = b'N^-1 b / 4 - (z - N^-1 b/2)' N (z - N^-1 b/2)`` and the Schur
  complement of ``[[N, I], [I, Q]]`` (the exact Sylvester decision then shows ``N > 0`` and ``Q >= N^-1``);
* ``robust-strict-comparison``: ``U' <= -lambda U + gamma`` solved on each sample, the V growth at rest, the
  switches with ``(1 -/+ kappa)`` and the first exit from B (a statement, with its float64 assumption).
"""

from __future__ import annotations

import sympy as sp

from toolkit.model.ops import SYMPY
from toolkit.model.unicycle import error_dynamics

from .engine import ASSUMED, FAILS, HOLDS, SYM, Claim, Stopwatch, exact_controller, is_identically_zero

__all__ = ["strict_claims", "claim_strict_identity", "claim_strict_terms", "claim_strict_matrix"]


def _verdict(ok):
    return HOLDS if ok else FAILS


def claim_strict_identity(controller, subject: str) -> Claim:
    """dU/dt for ``U = V + mu y_e theta_e`` under the perturbed input, exactly, on the law as written."""
    ctrl = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        dv, dw = sp.symbols("Delta_v Delta_omega", real=True)
        mu = sp.Symbol("mu", positive=True)
        U = ctrl.lyapunov(x, y, th, ops=SYMPY) + mu * y * th
        v, om = ctrl(x, y, th, v_r, w_r, ops=SYMPY)
        rates = error_dynamics(x, y, th, v + dv, om + dw, v_r, w_r, ops=SYMPY)
        dU = sum(sp.diff(U, e) * r for e, r in zip(SYM.errors, rates))
        root = sp.sqrt(1 + (ctrl.k_xy * x) ** 2 + (ctrl.k_xy * y) ** 2)
        _, k_t = ctrl.gains(v_r, w_r, SYMPY)
        phi_t = ctrl.saturation_theta(k_t, ctrl.c_theta * th, SYMPY)
        minus_W = sp.Add(*[t.value() for t in ctrl.dissipation(x, y, th, v_r, w_r, ops=SYMPY)])
        omega = om + dw  # the applied angular velocity
        cross = v_r * th * sp.sin(th) - ctrl.k_y * ctrl.k_xy * v_r * y**2 * sp.sinc(th) / root - y * phi_t
        cross = cross - omega * x * th
        claimed = minus_W + mu * cross - ctrl.k_y * ctrl.k_xy * x / root * dv - (th + mu * y) * dw
        ok, residual = is_identically_zero(dU - claimed, at_zero=(th,))
    return Claim(
        id=f"{subject}/robust-strict-identity",
        equation="(4), (15), (19), (20)",
        subject=subject,
        title="dU/dt, U = V + mu y_e theta_e, under a perturbed input: exactly",
        statement=(
            r"\dot U = -W + \mu\left[v_{ref}\theta_e\sin\theta_e - \frac{k_y k_{xy} v_{ref} y_e^2\,\mathrm{sinc}\,"
            r"\theta_e}{\sqrt{1 + k_{xy}^2|e_{xy}|^2}} - y_e\phi_\theta - \omega x_e\theta_e\right] - "
            r"\frac{k_y k_{xy} x_e}{\sqrt{1 + k_{xy}^2|e_{xy}|^2}}\Delta v - (\theta_e + \mu y_e)\Delta\omega"
        ),
        hypotheses=(r"\omega = \omega^*(e, r) + \Delta\omega \text{ (the applied input)}",),
        verdict=_verdict(ok),
        formula=sp.Eq(sp.Symbol("dU/dt"), claimed),
        residual=None if ok else residual,
        note=(
            "The cross term gives -mu k_y k_xy v_ref y_e^2 sinc/root: U is strict in y_e while v_ref >= v_lo > 0; "
            "at rest that term vanishes and the V growth bound is used instead."
        ),
        seconds=w.seconds,
    )


def claim_strict_terms() -> Claim:
    """The elementary inequalities behind M, P_hi and kappa on the box B."""
    with Stopwatch() as w:
        t = sp.Symbol("theta", real=True)
        z = sp.Symbol("z", positive=True)
        q, p = sp.symbols("q p", positive=True)
        yy, tt = sp.symbols("y theta_e", real=True)
        checks = []
        # 0 <= theta sin theta <= theta^2 on [-pi, pi]: theta^2 - theta sin theta = theta (theta - sin theta), and
        # d(theta - sin theta) = 1 - cos theta >= 0, zero at 0: theta - sin theta has the sign of theta
        checks.append(sp.expand(t**2 - t * sp.sin(t) - t * (t - sp.sin(t))) == 0)
        checks.append(sp.diff(t - sp.sin(t), t) == 1 - sp.cos(t))
        # sinc decreasing on (0, pi]: sinc' = h / theta^2, h = theta cos theta - sin theta, h(0) = 0, h' = -theta sin
        h = t * sp.cos(t) - sp.sin(t)
        checks.append(sp.simplify(sp.diff(sp.sin(t) / t, t) - h / t**2) == 0)
        checks.append(sp.simplify(sp.diff(h, t) + t * sp.sin(t)) == 0 and h.subs(t, 0) == 0)
        # sigma(z)/z non-increasing for a concave sigma with sigma(0) = 0: d(sigma/z) = k / z^2, k = z sigma' - sigma,
        # k(0) = 0, k' = z sigma'' <= 0 (claim robust-saturation-*)
        sig = sp.Function("sigma")
        k = z * sp.diff(sig(z), z) - sig(z)
        checks.append(sp.simplify(sp.diff(sig(z) / z, z) - k / z**2) == 0)
        checks.append(sp.simplify(sp.diff(k, z) - z * sp.diff(sig(z), z, 2)) == 0)
        # root - 1 = q / (root + 1), q = k_xy^2 |e_xy|^2: V_xy between k_y k_xy |e|^2 / (R + 1) and k_y k_xy |e|^2 / 2
        root = sp.sqrt(1 + q)
        checks.append(sp.expand((root - 1) * (root + 1) - q) == 0)
        # sqrt(2 p)|y theta| <= p y^2 + theta^2 / 2 (a square): |y theta| <= V / sqrt(2 p_lo) on B
        sq = (sp.sqrt(p) * yy - tt / sp.sqrt(2)) ** 2
        checks.append(sp.expand(p * yy**2 + tt**2 / 2 - sp.sqrt(2 * p) * yy * tt - sq) == 0)
    return Claim(
        id="robust-strict-terms",
        equation="(19), (15)",
        title="the term bounds of dU/dt and of U on B = {|e_xy| <= r, |theta_e| <= theta_m < pi}",
        statement=(
            r"0 \le \theta\sin\theta \le \theta^2,\ \mathrm{sinc}\,\theta \ge \mathrm{sinc}\,\theta_m,\ "
            r"\frac{\sigma(z)}{z} \ge \frac{\sigma(z_m)}{z_m},\ |\sigma(z)| \le |z|,\ 1 \le \mathrm{root} \le R,\ "
            r"\frac{k_y k_{xy}|e_{xy}|^2}{R+1} \le \frac{k_y}{k_{xy}}(\mathrm{root}-1) \le "
            r"\frac{k_y k_{xy}|e_{xy}|^2}{2},\ |\mu y_e\theta_e| \le \kappa V,\ \kappa = \mu/\sqrt{2 p_{lo}}"
        ),
        hypotheses=(r"\sigma \text{ concave on } [0,\infty),\ 0 \le \sigma' \le 1 \text{ (robust-saturation)}",),
        verdict=_verdict(all(bool(c) for c in checks)),
        note=(
            "With them, on B and the moving samples' ranges: dU/dt <= -z'Mz + b'z, z = (|x_e|, |y_e|, |theta_e|), "
            "b = (k_y k_xy dv_bar, mu dw_bar, dw_bar); (1 - kappa) V <= U <= (1 + kappa) V and U <= z'P_hi z. "
            "The applied |omega| in the term mu omega x_e theta_e is bounded on B, not by (14): "
            "|omega_k| <= |omega_ref,k| + k_y |v_ref,k| min(1, k_xy (r + meas_y)) + k_theta min(1, c_theta (theta_m + "
            "meas_theta)) (|k_xy y / root| <= min(1, k_xy |y|), |sinc| <= 1, |sigma(z)| <= min(1, |z|)); the ranges "
            "are taken per speed band of the moving samples (one U, a matrix M, lambda and Q per band). "
            "tests/test_robust_strict.py checks the inequality by brute force and breaks it with each term dropped."
        ),
        seconds=w.seconds,
    )


def claim_strict_matrix() -> Claim:
    """The completed square of ``b'z - z'Nz`` and the Schur complement behind ``Q >= N^-1``."""
    with Stopwatch() as w:
        a, b_, c = sp.symbols("n_11 n_12 n_22", real=True)
        b1, b2, z1, z2 = sp.symbols("b_1 b_2 z_1 z_2", real=True)
        N = sp.Matrix([[a, b_], [b_, c]])
        bv, zv = sp.Matrix([b1, b2]), sp.Matrix([z1, z2])
        Ni = N.inv()
        s = zv - Ni * bv / 2
        lhs = (bv.T * zv - zv.T * N * zv)[0]
        rhs = (bv.T * Ni * bv)[0] / 4 - (s.T * N * s)[0]
        ok1 = sp.simplify(sp.together(lhs - rhs)) == 0
        # [[N, I], [I, Q]] = L diag(N, Q - N^-1) L' with L = [[I, 0], [N^-1, I]]: congruent, so PD iff both are
        q1, q2, q3 = sp.symbols("q_11 q_12 q_22", real=True)
        Q = sp.Matrix([[q1, q2], [q2, q3]])
        big = sp.BlockMatrix([[N, sp.eye(2)], [sp.eye(2), Q]]).as_explicit()
        L = sp.BlockMatrix([[sp.eye(2), sp.zeros(2)], [Ni, sp.eye(2)]]).as_explicit()
        D = sp.diag(N, Q - Ni)
        ok2 = all(sp.simplify(sp.together(e)) == 0 for e in (L * D * L.T - big))
    return Claim(
        id="robust-strict-matrix",
        equation="(20)",
        title="M - lambda P_hi = N > 0 and Q >= N^-1, decided exactly: dU/dt <= -lambda U + b'Qb/4",
        statement=(
            r"b^\top z - z^\top N z = \tfrac14 b^\top N^{-1} b - (z - \tfrac12 N^{-1}b)^\top N "
            r"(z - \tfrac12 N^{-1}b),\ \begin{bmatrix}N & I\\ I & Q\end{bmatrix} \succ 0 \iff N \succ 0,\ "
            r"Q - N^{-1} \succ 0"
        ),
        hypotheses=(r"\text{Sylvester's criterion in rational arithmetic on the float entries, rounded outward}",),
        verdict=_verdict(bool(ok1) and bool(ok2)),
        note=(
            "Shown for 2 x 2 blocks symbolically; the algebra is the same for 3 x 3. The decision per robot "
            "(toolkit.verify.robust_strict.positive_definite) is exact: the float entries are the rationals they "
            "are, and the pivots of fraction Gaussian elimination are the ratios of the leading minors."
        ),
        seconds=w.seconds,
    )


def claim_strict_comparison() -> Claim:
    """The strict comparison, its switches and the first exit from B, in words."""
    return Claim(
        id="robust-strict-comparison",
        equation="(19), (20)",
        title="comparison with the strict U: bounded, forgetting the initial error while the reference moves",
        statement=(
            r"\dot U \le -\lambda U + \gamma_k \Rightarrow U(t) \le U_k e^{-\lambda(t-t_k)} + "
            r"\frac{\gamma_k}{\lambda}(1 - e^{-\lambda(t-t_k)});\ \dot V \le g_k \text{ on every sample};\ "
            r"\bar V_{k+1} = \min(\bar V_k + T g_k, \bar U_{k+1}/(1-\kappa)),\ "
            r"\bar U_{k+1} = \min(\bar U_{k+1}, (1+\kappa)\bar V_{k+1})"
        ),
        hypotheses=(
            r"e(t) \in B \text{ while the bounds are used (checked: the tube stays strictly inside } B)",
            r"\text{float64 sums (no directed rounding); matrix entries rounded outward by } 10^{-12}",
        ),
        verdict=ASSUMED,
        note=(
            "First exit: if e left B at a first time t*, every bound held on [0, t*], so V(t*) is below the tube, "
            "which lies strictly inside B: a contradiction. Between samples the U-bound is monotone from U_k "
            "towards gamma_k/lambda, so max(U_k, U_k+1) bounds it on the sample. Both bounds are carried on every "
            "sample (g_k bounds dV/dt on the box whether the reference moves or not; the U-bound where it moves), "
            "each the smaller of its own and the other's converted with kappa, both valid on B. Refinement: the "
            "deviation bounds of sample k are taken again on the box of the previous pass's tube at k (a bound "
            "already shown on [0, t*]), and the per-interval minimum of the passes is kept; only the final tube "
            "needs to lie inside B for the first-exit argument."
        ),
    )


def strict_claims(controller, subject: str) -> list:
    """The claims of the strict tube for ``controller`` (law (15)), in the order of the argument."""
    return [claim_strict_identity(controller, subject), claim_strict_terms(), claim_strict_matrix()] + [
        claim_strict_comparison()
    ]
