"""Design checks of a velocity profile: the limits of :class:`~toolkit.paths.profiles.ProfileLimits` on the
profile's grid, as a :class:`~toolkit.testing.design.DesignReport` or an assertion."""

from __future__ import annotations

import math

from toolkit.testing.design import Check, DesignReport, raise_if_failed

__all__ = ["profile_checks", "assert_profile"]


def profile_checks(path, limits, tol: float = 1e-9, **plan) -> DesignReport:
    """Plan the profile and check every limit at every grid point, independently of the planner.

    Parameters
    ----------
    path, limits, **plan
        As for :func:`assert_profile`.
    tol : float
        Relative and absolute slack of each limit (a value fails above ``limit (1 + tol) + tol``).

    Returns
    -------
    DesignReport
        Kind ``"profile"``: ``profile::feasible``, then ``v-max`` [m/s], ``omega-max`` and ``eq18c`` [rad/s],
        ``a-max`` and ``a-lat`` [m/s^2] when limited, ``v-start`` and ``v-end``; a failure names ``s`` [m].
        ``result``: the planned ``Profile`` (None when infeasible).
    """
    import numpy as np

    from toolkit.errors import InfeasibleError
    from toolkit.paths.chain import Path, load_path
    from toolkit.paths.profiles import ProfileLimits, plan_profile

    p = path if isinstance(path, Path) else load_path(path)
    lim = limits if isinstance(limits, ProfileLimits) else ProfileLimits(**dict(limits))
    subject = getattr(path, "name", None) or str(path) if not isinstance(path, Path) else repr(p)
    try:
        prof = plan_profile(p, lim, **plan)
    except InfeasibleError as exc:
        ce = None if exc.s is None else {"s": exc.s}
        return DesignReport(
            str(subject),
            "profile",
            (Check("profile::feasible", "a profile within the limits exists", "fails", str(exc), ce),),
            None,
        )
    s, v = prof.s, prof.v
    kappa = p.curvature(s, side="max")
    caps = [
        ("v-max", "v <= v_max - m_x (18b)", v, lim.v_max - lim.m_x),
        ("omega-max", "|kappa| v <= omega_max (14)", np.abs(kappa) * v, lim.omega_max),
        (
            "eq18c",
            "(|kappa| + k_y) v <= omega_max - m_theta (18c)",
            (np.abs(kappa) + lim.k_y) * v,
            lim.omega_max - lim.m_theta,
        ),
    ]
    if lim.a_max is not None:
        caps.append(("a-max", "|a| <= a_max", np.abs(np.append(prof.a, 0.0)), lim.a_max))
    if lim.a_lat is not None:
        caps.append(("a-lat", "|kappa| v^2 <= a_lat", np.abs(kappa) * v**2, lim.a_lat))
    checks = [Check("profile::feasible", "a profile within the limits exists", "holds")]
    for cid, claim, val, limit in caps:
        over = np.flatnonzero(val > limit * (1 + tol) + tol)
        if len(over):
            k = int(over[np.argmax(val[over] - limit)])
            checks.append(
                Check(
                    f"profile::{cid}",
                    claim,
                    "fails",
                    f"{val[k]:.6g} > {limit:.6g} at s = {s[k]:.6g} m",
                    {"s": float(s[k]), "value": float(val[k]), "limit": float(limit)},
                )
            )
        else:
            checks.append(Check(f"profile::{cid}", claim, "checked numerically"))
    for cid, claim, got, want in (
        ("v-start", "v(0) = v_start", v[0], lim.v_start),
        ("v-end", "v(L) = v_end", v[-1], lim.v_end),
    ):
        ok = math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12)
        checks.append(
            Check(
                f"profile::{cid}",
                claim,
                "checked numerically" if ok else "fails",
                "" if ok else f"{got:.6g} != {want:.6g}",
                None if ok else {"value": float(got)},
            )
        )
    return DesignReport(str(subject), "profile", tuple(checks), prof)


def assert_profile(path, limits, **plan) -> DesignReport:
    """Assert that the fastest profile along ``path`` exists and stays within ``limits``; return the report.

    Parameters
    ----------
    path : Path, str or os.PathLike
        A path or a path YAML file.
    limits : ProfileLimits or mapping
        The limits (a mapping is passed to :class:`~toolkit.paths.profiles.ProfileLimits`).
    **plan
        ``solver``, ``grid``, ``smooth`` of :func:`~toolkit.paths.profiles.plan_profile`.

    Returns
    -------
    DesignReport
        The report of :func:`profile_checks`, when no check fails.
    """
    return raise_if_failed(profile_checks(path, limits, **plan))
