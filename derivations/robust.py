"""Claims of the robust tube of the sampled-data loop (:mod:`toolkit.verify.robust`), each step of its argument.

``robust_claims(controller, subject)`` returns, in order:

* ``robust-identity``: with ``u = u*(e, r) + (dv, dw)`` along (4), ``dV/dt = -W - (k_y k_xy x_e/root) dv -
  theta_e dw``, ``-W`` the right side of (20) as the controller's own ``dissipation`` states it (SymPy, exact);
* ``robust-drift``: the closed-loop rates (4) with the perturbed input, exactly, that bound the drift in a sample;
* ``robust-saturation``: ``0 <= sigma' <= 1`` and ``sigma'' <= 0`` on ``[0, inf)`` for the law's families
  (Lipschitz bound and concavity, the chord bound of the sup);
* ``robust-G``: ``G = k_xy y_e / root`` has ``|G| <= 1``, ``|grad G| <= k_xy`` and ``|dG/dx_e| <= k_xy h(q)``,
  ``h(q) = q / (2 (1 + q)^{3/2}) <= 1/(3 sqrt 3)``, ``q = k_xy^2 |e_xy|^2 <= 2``;
* ``robust-sinc``: ``sinc'(theta) = -int_0^1 s sin(s theta) ds``, hence ``|sinc'| <= 1/2`` (from (16));
* ``robust-lipschitz``: the law's partial derivatives in ``(x_e, theta_e, v_ref, omega_ref)`` against the bounds
  :func:`toolkit.verify.robust.deviation_bounds` uses;
* ``robust-measurement``: ``e_hat - e = R(-theta_hat)(p - p_hat) + (R(theta - theta_hat) - I) e_xy`` and
  ``|R(phi) e - e|^2 = (2 - 2 cos phi)|e|^2 <= phi^2 |e|^2``;
* ``robust-comparison``: the comparison lemma with the first-exit argument (a statement in words, with its
  numerical assumption: float64 sums).
"""

from __future__ import annotations

import sympy as sp

from toolkit.model.ops import SYMPY
from toolkit.model.unicycle import error_dynamics

from .engine import ASSUMED, FAILS, HOLDS, SYM, Claim, Stopwatch, exact_controller, is_identically_zero

__all__ = ["robust_claims", "claim_identity", "claim_saturation", "claim_G", "claim_sinc", "claim_measurement"]


def _verdict(ok):
    return HOLDS if ok else FAILS


def claim_identity(controller, subject: str) -> Claim:
    """dV/dt with the perturbed input equals the (20) right side minus the two input terms, exactly."""
    ctrl = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        dv, dw = sp.symbols("Delta_v Delta_omega", real=True)
        V = ctrl.lyapunov(x, y, th, ops=SYMPY)
        v, om = ctrl(x, y, th, v_r, w_r, ops=SYMPY)
        rates = error_dynamics(x, y, th, v + dv, om + dw, v_r, w_r, ops=SYMPY)
        dV = sum(sp.diff(V, e) * r for e, r in zip(SYM.errors, rates))
        root = sp.sqrt(1 + (ctrl.k_xy * x) ** 2 + (ctrl.k_xy * y) ** 2)
        minus_W = sp.Add(*[t.value() for t in ctrl.dissipation(x, y, th, v_r, w_r, ops=SYMPY)])
        claimed = minus_W - ctrl.k_y * ctrl.k_xy * x / root * dv - th * dw
        ok, residual = is_identically_zero(dV - claimed, at_zero=(th,))
    return Claim(
        id=f"{subject}/robust-identity",
        equation="(4), (15), (19), (20)",
        subject=subject,
        title="dV/dt under a perturbed input: (20) minus the input deviations, exactly",
        statement=(
            r"u = u^*(e, r) + (\Delta v, \Delta\omega) \Rightarrow \dot V = -W(e, r) - "
            r"\frac{k_y k_{xy} x_e}{\sqrt{1 + k_{xy}^2 (x_e^2 + y_e^2)}}\Delta v - \theta_e \Delta\omega"
        ),
        hypotheses=(r"\text{property (5)}",),
        verdict=_verdict(ok),
        formula=sp.Eq(sp.Symbol("dV/dt"), claimed),
        residual=None if ok else residual,
        note="dV/dt is affine in (v, omega): the deviation enters through the gradient of V times B(e) of (4).",
        seconds=w.seconds,
    )


def claim_drift(controller, subject: str) -> Claim:
    """The closed-loop rates with the perturbed input, that bound the drift of e within a sample."""
    ctrl = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        dv, dw = sp.symbols("Delta_v Delta_omega", real=True)
        v, om = ctrl(x, y, th, v_r, w_r, ops=SYMPY)
        rx, ry, rt = error_dynamics(x, y, th, v + dv, om + dw, v_r, w_r, ops=SYMPY)
        k_x, k_t = ctrl.gains(v_r, w_r, SYMPY)
        phi_x = ctrl.saturation_x(k_x, ctrl.c_x * x, SYMPY)
        phi_t = ctrl.saturation_theta(k_t, ctrl.c_theta * th, SYMPY)
        root = sp.sqrt(1 + (ctrl.k_xy * x) ** 2 + (ctrl.k_xy * y) ** 2)
        want_x = (om + dw) * y - phi_x - dv
        want_t = -ctrl.k_y * ctrl.k_xy * y * v_r / root * sp.sinc(th) - phi_t - dw
        ok_x, r1 = is_identically_zero(rx - want_x, at_zero=(th,))
        ok_t, r2 = is_identically_zero(rt - want_t, at_zero=(th,))
        ok_y, r3 = is_identically_zero(ry - (-(om + dw) * x + v_r * sp.sin(th)), at_zero=(th,))
    ok = ok_x and ok_t and ok_y
    return Claim(
        id=f"{subject}/robust-drift",
        equation="(4), (15)",
        subject=subject,
        title="the error rates under the held input: what bounds the drift of e within a sample",
        statement=(
            r"\dot x_e = \omega y_e - \phi_{k_x,c_x}(c_x x_e) - \Delta v,\ "
            r"\dot y_e = -\omega x_e + v_{ref}\sin\theta_e,"
            r"\ \dot\theta_e = -k_y v_{ref} G\,\mathrm{sinc}\,\theta_e - \phi_{k_\theta,c_\theta}(c_\theta\theta_e) - "
            r"\Delta\omega"
        ),
        verdict=_verdict(ok),
        residual=None if ok else (r1 if not ok_x else r2 if not ok_t else r3),
        note="With |omega| bounded by the law and e in {V <= C}, T times these bound |e(t) - e_k| on a sample.",
        seconds=w.seconds,
    )


def claim_saturation(family) -> Claim:
    """``0 <= sigma'(s) <= 1`` on R and ``sigma''(s) <= 0`` on ``[0, inf)`` for a saturation family."""
    with Stopwatch() as w:
        s = sp.Symbol("s", real=True)
        p = sp.Symbol("s", positive=True)
        sig = family.sigma(s, SYMPY)
        d1 = sp.simplify(sp.diff(sig, s))
        # 1 - sigma' and sigma' as sums/products SymPy decides; sigma'' at a positive argument
        low = sp.simplify(d1).is_nonnegative
        high = sp.simplify(1 - d1.rewrite(sp.tanh)).is_nonnegative
        if high is not True:
            high = sp.simplify(sp.factor(1 - d1)).is_nonnegative
        if high is not True and family.name == "rational":
            # 1 - (1 + s^2)^(-3/2) >= 0 <=> (1 + s^2)^(3/2) >= 1: base >= 1 and positive exponent
            high = bool(sp.simplify(d1 - (1 + s**2) ** sp.Rational(-3, 2)) == 0)
        d2 = sp.simplify(sp.diff(sig, s, 2).subs(s, p))
        conc = (-d2).is_nonnegative
        if conc is not True:
            conc = sp.simplify(-d2.rewrite(sp.exp)).is_nonnegative
    ok = bool(low) and bool(high) and bool(conc)
    return Claim(
        id=f"robust-saturation-{family.name}",
        equation="(10), (9)",
        title=f"{family.name}: 0 <= sigma' <= 1 on R, sigma concave on [0, inf)",
        statement=r"0 \le \sigma'(s) \le 1,\ \sigma''(s) \le 0\ (s \ge 0)",
        verdict=_verdict(ok),
        formula=sp.Eq(sp.Symbol("sigma'"), d1),
        note=(
            "Lipschitz: |r sigma(c z) - r sigma(c z')| <= r c |z - z'|. Concave with sigma(0) = 0: "
            "sigma(s) >= sigma(s*) s / s* on [0, s*], the chord bound of the sup of step 3."
        ),
        seconds=w.seconds,
    )


def claim_G() -> Claim:
    """Bounds of ``G = k y / sqrt(1 + k^2 (x^2 + y^2))`` and its gradient."""
    with Stopwatch() as w:
        x, y = SYM.x_e, SYM.y_e
        k = sp.Symbol("k_xy", positive=True)
        R = sp.Symbol("R", positive=True)  # the root, R^2 = 1 + k^2 (x^2 + y^2)
        a, b = k * x, k * y
        R2 = 1 + a**2 + b**2
        root = sp.sqrt(R2)
        G = k * y / root
        gx, gy = sp.diff(G, x), sp.diff(G, y)
        # |G| <= 1: R^2 - b^2 = 1 + a^2 > 0
        g1 = sp.expand(R2 - b**2).is_positive
        # |grad G|^2 R^6 / k^2 = (1 + a^2)^2 + a^2 b^2 <= R^4
        grad2 = sp.simplify((gx**2 + gy**2) * R2**3 / k**2)
        g2 = sp.expand(R2**2 - grad2)
        g2_ok = all(t.is_nonnegative for t in sp.Add.make_args(g2))
        g2_ok = g2_ok and sp.expand(grad2 - ((1 + a**2) ** 2 + a**2 * b**2)) == 0
        # dG/dx = -k a b / R^3; |a b| <= q / 2 with q = a^2 + b^2; q / (2 (1 + q)^(3/2)) peaks at q = 2
        q = sp.Symbol("q", nonnegative=True)
        gx_form = sp.simplify(gx + k * a * b / R2 ** sp.Rational(3, 2)) == 0
        h = q / (2 * (1 + q) ** sp.Rational(3, 2))
        hd = sp.simplify(sp.diff(h, q) * 4 * (1 + q) ** sp.Rational(5, 2))  # = 2 - q: h increases to q = 2
        g3 = sp.expand(hd - (2 - q)) == 0 and sp.nsimplify(h.subs(q, 2)) == 1 / (3 * sp.sqrt(3))
        _ = R
    ok = bool(g1) and bool(g2_ok) and bool(gx_form) and bool(g3)
    return Claim(
        id="robust-G",
        equation="(15b)",
        title="G = k_xy y_e / root: |G| <= 1, |grad G| <= k_xy, |dG/dx_e| <= k_xy h(min(q, 2)) <= k_xy / (3 sqrt 3)",
        statement=(
            r"|G| \le 1,\ |\nabla G| \le \frac{k_{xy}}{\sqrt{1 + k_{xy}^2|e_{xy}|^2}},\ "
            r"|\partial_{x_e} G| \le k_{xy}\frac{q}{2(1+q)^{3/2}},\ q = k_{xy}^2 |e_{xy}|^2"
        ),
        verdict=_verdict(ok),
        formula=sp.Eq(sp.Symbol("|grad G|^2 R^6 / k_xy^2"), (1 + a**2) ** 2 + a**2 * b**2),
        note="h(q) increases on [0, 2] (h' has the sign of 2 - q) and decreases after: h <= h(min(q, 2)).",
        seconds=w.seconds,
    )


def claim_sinc() -> Claim:
    """``sinc'(t) = -int_0^1 s sin(s t) ds`` (from (16)), so ``|sinc'| <= 1/2``."""
    with Stopwatch() as w:
        t = sp.Symbol("theta_e", real=True, nonzero=True)  # t = 0 apart: both sides are 0 there (sinc even)
        s = sp.Symbol("s", real=True)
        lhs = sp.diff(sp.sin(t) / t, t)
        rhs = -sp.integrate(s * sp.sin(s * t), (s, 0, 1), conds="none")
        ok = sp.simplify(lhs - rhs) == 0 and sp.limit(sp.diff(sp.sin(t) / t, t), t, 0) == 0
        bound = sp.integrate(s, (s, 0, 1))
    return Claim(
        id="robust-sinc",
        equation="(16)",
        title="|d sinc/d theta_e| <= 1/2 (differentiate (16) under the integral)",
        statement=(
            r"\mathrm{sinc}'(\theta) = -\int_0^1 s \sin(s\theta)\,ds,\ "
            r"|\mathrm{sinc}'| \le \int_0^1 s\,ds = \tfrac12"
        ),
        verdict=_verdict(bool(ok) and bound == sp.Rational(1, 2)),
        formula=sp.Eq(sp.Symbol("sinc'"), lhs),
        seconds=w.seconds,
    )


def claim_lipschitz(controller, subject: str) -> Claim:
    """The partial derivatives of (15) that :func:`toolkit.verify.robust.deviation_bounds` bounds, exactly."""
    ctrl = exact_controller(controller)
    with Stopwatch() as w:
        x, y, th = SYM.errors
        v_r, w_r = SYM.refs
        v, om = ctrl(x, y, th, v_r, w_r, ops=SYMPY)
        k_x, k_t = ctrl.gains(v_r, w_r, SYMPY)
        root = sp.sqrt(1 + (ctrl.k_xy * x) ** 2 + (ctrl.k_xy * y) ** 2)
        G = ctrl.k_xy * y / root
        sx, st = ctrl.saturation_x, ctrl.saturation_theta
        z = sp.Symbol("z", real=True)
        dsx = sp.diff(sx.sigma(z, SYMPY), z).subs(z, ctrl.c_x * x)
        dst = sp.diff(st.sigma(z, SYMPY), z).subs(z, ctrl.c_theta * th)
        checks = [
            # dv/dx_e = k_x c_x sigma'   (|.| <= k_x c_x)
            sp.diff(v, x) - k_x * ctrl.c_x * dsx,
            # dv/dtheta_e = -v_ref sin theta_e   (|.| <= |v_ref|)
            sp.diff(v, th) + v_r * sp.sin(th),
            # domega/dtheta_e = k_y v_ref G sinc' + k_theta c_theta sigma' (|.| <= k_y |v_ref| |G|/2 + k_theta c_theta)
            sp.diff(om, th) - (ctrl.k_y * v_r * G * sp.diff(sp.sinc(th), th) + k_t * ctrl.c_theta * dst),
            # domega/d(x_e, y_e) = k_y v_ref sinc grad G   (|.| <= k_y |v_ref| |grad G|)
            sp.diff(om, y) - ctrl.k_y * v_r * sp.sinc(th) * sp.diff(G, y),
            sp.diff(om, x) - ctrl.k_y * v_r * sp.sinc(th) * sp.diff(G, x),
        ]
        ok = all(is_identically_zero(c, at_zero=(th,))[0] for c in checks)
    return Claim(
        id=f"{subject}/robust-lipschitz",
        equation="(15)",
        subject=subject,
        title="the law's partial derivatives, exactly, against the bounds of the deviation",
        statement=(
            r"|\partial_{x_e} v| \le k_x c_x,\ |\partial_{\theta_e} v| \le |v_{ref}|,\ "
            r"|\partial_{\theta_e}\omega| \le \tfrac12 k_y |v_{ref}||G| + k_\theta c_\theta,\ "
            r"|\partial_{e_{xy}}\omega| \le k_y |v_{ref}| |\nabla G|"
        ),
        hypotheses=(r"|\sigma'| \le 1", r"|\mathrm{sinc}| \le 1", r"|\mathrm{sinc}'| \le \tfrac12"),
        verdict=_verdict(ok),
        note=(
            "In the references (complement gains (32)): |dk_x| <= |dv_ref|, |dk_theta| <= |domega_ref| + k_y |dv_ref|, "
            "so |dv| <= |dv_ref|(1 + |sigma_x|) and |domega| <= |domega_ref|(1 + |sigma_theta|) + k_y |dv_ref| "
            "(|G| + |sigma_theta|); the two legs e_hat -> e at r_k and r_k -> r(t) at e add (triangle inequality)."
        ),
        seconds=w.seconds,
    )


def claim_measurement() -> Claim:
    """The measured error minus the true one, in the robot frame, and the rotation bound."""
    with Stopwatch() as w:
        th, thh, phi = sp.symbols("theta theta_hat phi", real=True)
        px, py, hx, hy, rx, ry = sp.symbols("p_x p_y hat_p_x hat_p_y r_x r_y", real=True)

        def R(a):
            return sp.Matrix([[sp.cos(a), -sp.sin(a)], [sp.sin(a), sp.cos(a)]])

        p, ph, r = sp.Matrix([px, py]), sp.Matrix([hx, hy]), sp.Matrix([rx, ry])
        e, eh = R(-th) * (r - p), R(-thh) * (r - ph)
        rhs = R(-thh) * (p - ph) + (R(th - thh) - sp.eye(2)) * e
        ok1 = all(sp.simplify(sp.expand(sp.expand_trig(c))) == 0 for c in (eh - e - rhs))
        ex, ey = sp.symbols("e_x e_y", real=True)
        ev = sp.Matrix([ex, ey])
        d = (R(phi) - sp.eye(2)) * ev
        ok2 = sp.simplify(sp.expand(d.dot(d) - (2 - 2 * sp.cos(phi)) * (ex**2 + ey**2))) == 0
        # 2 - 2 cos phi <= phi^2: f = phi^2 - 2 + 2 cos phi, f(0) = f'(0) = 0, f'' = 2 - 2 cos phi >= 0
        f = phi**2 - 2 + 2 * sp.cos(phi)
        ok3 = f.subs(phi, 0) == 0 and sp.diff(f, phi).subs(phi, 0) == 0
        ok3 = ok3 and sp.expand(sp.diff(f, phi, 2) - (2 - 2 * sp.cos(phi))) == 0
    ok = bool(ok1) and bool(ok2) and bool(ok3)
    return Claim(
        id="robust-measurement",
        equation="(3)",
        title="measured minus true error: the pose error in the measured frame plus a rotation of e_xy",
        statement=(
            r"\hat e_{xy} - e_{xy} = R(-\hat\theta)(p - \hat p) + (R(\theta - \hat\theta) - I) e_{xy},\ "
            r"|(R(\varphi) - I)e| \le |\varphi||e|"
        ),
        verdict=_verdict(ok),
        note=(
            "p - p_hat = (p(t_k) - p(t_{k-d})) - delta_p: the robot's motion since the capture (length <= sum |v_j| T, "
            "lateral part in the measured frame <= that times min(1, eps_theta + sum |omega_j| T)) and the noise "
            "(<= eps_p); theta - theta_hat <= eps_theta + sum |omega_j| T."
        ),
        seconds=w.seconds,
    )


def claim_comparison() -> Claim:
    """The comparison lemma of step 4 (first exit), in words."""
    return Claim(
        id="robust-comparison",
        equation="(19), (20)",
        title="comparison: V(t) <= V_bar(t) with V_bar' = g_k(C_k), V_bar(0) = V(0)",
        statement=(
            r"V \le C_k \text{ on } [t_k, t_{k+1}] \Rightarrow \dot V \le g_k(C_k) \Rightarrow "
            r"V(t) \le V(t_k) + (t - t_k) g_k(C_k)"
        ),
        hypotheses=(
            r"\text{a level } C: V(0) + T\sum_k g_k(C) < C",
            r"\text{float64 sums (no directed rounding)}",
        ),
        verdict=ASSUMED,
        note=(
            "First exit: if V reached C at a first time t*, then on [0, t*] V <= C, so V(t*) <= V(0) + int g < C, "
            "a contradiction. Each refinement pass uses the previous bound at the end of each sample as C_k "
            "(the bound is non-decreasing, so it holds on the whole sample). g_k(C) is non-decreasing in C."
        ),
    )


def robust_claims(controller, subject: str) -> list:
    """Every claim of the robust argument for ``controller`` (law (15)), in the order of the argument."""
    from toolkit.model.shaping import RATIONAL, TANH

    fams = {s.name for s in (controller.saturation_x, controller.saturation_theta)}
    out = [claim_identity(controller, subject), claim_drift(controller, subject), claim_lipschitz(controller, subject)]
    out += [claim_saturation(f) for f in (TANH, RATIONAL) if f.name in fams]
    out += [claim_G(), claim_sinc(), claim_measurement(), claim_comparison()]
    from .robust_strict import strict_claims  # the strict U (toolkit.verify.robust_strict)

    return out + strict_claims(controller, subject)
