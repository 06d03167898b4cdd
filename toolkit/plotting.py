"""Figures of result objects. matplotlib is imported here only, and lazily.

Every function takes result objects and returns a ``matplotlib.figure.Figure``;
the CLI saves it. The Agg backend is used, so no display is needed.
"""

from __future__ import annotations

import numpy as np

__all__ = ["profile_figure"]


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    plt.rcParams.update({"figure.dpi": 110, "axes.grid": True, "grid.alpha": 0.3, "font.size": 9,
                         "svg.hashsalt": "cftc", "path.simplify": False})
    return plt


_CAP_STYLE = {
    "v_max": ("v_max - m_x", "tab:red"),
    "omega_max": ("omega_max / |kappa|", "tab:orange"),
    "headroom_18c": ("(18c): (omega_max - m_theta) / (|kappa| + k_y)", "tab:purple"),
    "a_lat": ("sqrt(a_lat / |kappa|)", "tab:brown"),
    "wheel": ("v_wheel / (1 + W|kappa|/2)", "tab:gray"),
}


def profile_figure(profile, path, title: str = ""):
    """v_des(s) with every speed cap, and the turn-rate budget of (18c).

    Parameters
    ----------
    profile : Profile
    path : Path
        The path the profile is for (its curvature draws the caps).
    title : str
        Figure title.
    """
    from .profiles.limits import CAP_NAMES

    plt = _plt()
    lim = profile.limits
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 6.0), sharex=True, constrained_layout=True)
    s_d, v_d, _ = profile.dense(8)
    eps = 1e-9 * max(path.length, 1.0)
    s_c = np.sort(np.concatenate([np.linspace(0, path.length, 2000), path.knots[1:-1] - eps, path.knots[1:-1] + eps]))
    caps = lim.speed_caps(path.curvature(s_c))
    for i, name in enumerate(CAP_NAMES):
        c = caps[i]
        if not np.any(np.isfinite(c)):
            continue
        label, color = _CAP_STYLE[name]
        cc = np.where(np.isfinite(c), c, np.nan)
        ax1.plot(s_c, cc, "--", color=color, lw=1.2, label=f"cap: {label}")
    ax1.plot(s_d, v_d, color="tab:blue", lw=2.0, label=f"v_des(s), {profile.solver}: T = {profile.traversal_time:.3f} s")
    for k in path.knots[1:-1]:
        ax1.axvline(k, color="k", lw=0.6, alpha=0.4)
        ax2.axvline(k, color="k", lw=0.6, alpha=0.4)
    top = min(lim.v_max * 1.35, np.nanmax(np.where(np.isfinite(caps), caps, np.nan)) * 1.05)
    ax1.set_ylim(0, max(top, float(np.max(v_d)) * 1.1))
    ax1.set_ylabel("speed [m/s]")
    ax1.legend(loc="lower center", fontsize=7, ncol=2)
    ax1.set_title(title or "Velocity profile v_des(s) and its caps (knots: thin vertical lines)")

    kap = np.abs(path.curvature(s_d))
    omega = kap * v_d
    ax2.plot(s_d, omega, color="tab:green", lw=1.5, label="|omega_ref| = |kappa| v")
    if lim.k_y > 0:
        ax2.plot(s_d, omega + lim.k_y * v_d, color="tab:purple", lw=1.5, label="|omega_ref| + k_y v  (18c)")
    ax2.axhline(lim.omega_max, color="tab:red", ls="--", lw=1.2, label="omega_max")
    if lim.m_theta > 0:
        ax2.axhline(lim.omega_max - lim.m_theta, color="tab:purple", ls=":", lw=1.2, label="omega_max - m_theta")
    ax2.set_ylabel("turn rate [rad/s]")
    ax2.set_xlabel("arc length s [m]")
    ax2.set_ylim(0, lim.omega_max * 1.15)
    ax2.legend(loc="lower center", fontsize=7, ncol=2)
    return fig
