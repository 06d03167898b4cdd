"""The robust step of the planned check (issue 35): the declared sensing as a bound, the robust certificate, its gaps.

``certified`` (:mod:`toolkit.verify.safety`) needs, after the continuous-time certificate, the robust certificate
of the plan (:func:`toolkit.verify.robust_fleet.robust_certificate`) for the scenario's T and its sensing:

- **Bounded noise** (``sensing.position_bound`` [m], ``heading_bound`` [rad], :class:`BoundedSensor`): the bound
  itself, a hard bound.
- **Gaussian noise** given as a std (``position_noise`` per coordinate, ``heading_noise``): covered at
  ``K_SIGMA = 6`` standard deviations, ``eps_p = 6 sigma_p`` for the Euclidean error of the isotropic 2-D Gaussian
  and ``eps_theta = 6 sigma_theta`` (:func:`toolkit.verify.robust.gaussian_bound`). The certificate is then
  *conditional* on every capture of the run being within that bound; the union bound over the run's captures
  (robots x samples) gives the probability stated, ``P >= 1 - N (exp(-18) + erfc(6 / sqrt 2))``. Both declared:
  the bound plus 6 sigma.
- **Latency**: ``d`` = the largest declared latency [samples].
- Per robot values: the fleet's largest of each (the certificate takes one bound for the fleet; sound, it may be
  conservative for the others).
- **No sensing declared**: the bound 0, 0, d = 0. The robust certificate still covers the sampled-data loop at T
  (the ZOH drift within a sample and the reference's change enter the deviation bounds of
  :mod:`toolkit.verify.robust`), which the continuous-time certificate does not.

What it does not cover, and says so by name: a fault (``stop``, ``blind``, ``slow``: the tube assumes the law's
input is applied, with the measurement of the bound, all the time), an actuator model (lag, deadband, wheel
limits), a sensor that is neither of the two above, a law other than (15). With any of these the verdict is never
``certified``, and the reason lists each.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from toolkit.errors import ParameterError
from toolkit.verify.robust import MeasurementBound, gaussian_bound
from toolkit.verify.robust_fleet import RobustStatus, robust_certificate

__all__ = ["K_SIGMA", "SensingBound", "RobustStep", "sensing_bound", "uncovered", "robust_step"]

#: Standard deviations at which a Gaussian camera is covered (per component: the position's Euclidean error
#: and the heading's).
K_SIGMA = 6.0


@dataclass(frozen=True)
class SensingBound:
    """The measurement bound the robust certificate is computed for, and where it comes from.

    Attributes
    ----------
    bound : MeasurementBound
        ``eps_p`` [m], ``eps_theta`` [rad], ``delay`` [samples].
    source : str
        In words: the declared bounds, the Gaussian std at K_SIGMA, or no sensing declared.
    probability : float
        A lower bound of the probability that every capture of the run is within ``bound`` (1 for a hard bound).
    conditional : bool
        True when a Gaussian part is covered at K_SIGMA: the certificate holds on that event only.
    """

    bound: MeasurementBound
    source: str
    probability: float = 1.0
    conditional: bool = False

    def describe(self) -> str:
        b = self.bound
        head = (
            f"|dp| <= {b.eps_p * 1e3:.4g} mm, |dtheta| <= {b.eps_theta * 1e3:.4g} mrad, latency {b.delay} "
            f"sample{'' if b.delay == 1 else 's'} ({self.source})"
        )
        if self.conditional:
            head += f"; conditional on every capture within the bound, P >= {self.probability:.10f} (union bound)"
        return head

    def to_dict(self) -> dict:
        b = self.bound
        return {
            "eps_p": b.eps_p,
            "eps_theta": b.eps_theta,
            "delay": int(b.delay),
            "source": self.source,
            "conditional": self.conditional,
            "probability": self.probability,
            "k_sigma": K_SIGMA if self.conditional else None,
        }


def _top(sensor, name):
    return float(np.max(np.atleast_1d(np.asarray(getattr(sensor, name, 0.0), dtype=float))))


def sensing_bound(sensor, n: int, samples: int) -> SensingBound | None:
    """The bound of a sensor (module docstring), or None for a sensor the certificate does not model.

    Parameters
    ----------
    sensor : Sensor or None
        The setup's measure stage.
    n : int
        Robots.
    samples : int
        Samples of the run (``K + 1``): with ``n`` they count the captures of the union bound.
    """
    from toolkit.fleet.stages.sensing import BoundedSensor, CameraSensor, PerfectSensor

    if sensor is None or type(sensor) is PerfectSensor:
        return SensingBound(MeasurementBound(), "no sensing declared: exact pose, no latency")
    if type(sensor) not in (CameraSensor, BoundedSensor):
        return None
    s_p, s_th = _top(sensor, "position_noise"), _top(sensor, "heading_noise")
    b_p, b_th = _top(sensor, "position_bound"), _top(sensor, "heading_bound")
    d = int(np.max(np.atleast_1d(sensor.latency)))
    g_p, g_th, prob = gaussian_bound(s_p, s_th, K_SIGMA, n * samples)
    gauss = s_p > 0 or s_th > 0
    parts = []
    if b_p > 0 or b_th > 0:
        parts.append("the declared bounds")
    if gauss:
        parts.append(f"{K_SIGMA:g} sigma of the Gaussian noise")
    source = " plus ".join(parts) or "no noise declared"
    return SensingBound(MeasurementBound(b_p + g_p, b_th + g_th, d), source, prob if gauss else 1.0, gauss)


def uncovered(setup) -> list:
    """What the robust certificate does not cover in this setup, each in words (empty: it covers the setup)."""
    out = []
    names = setup.references.names
    from toolkit.controllers.kostic2009 import Kostic2009

    if not isinstance(setup.controller, Kostic2009):
        out.append(f"the law {type(setup.controller).__name__}: the robust certificate covers law (15) only")
    K = int(round(float(setup.duration) / float(setup.sample_time)))
    if sensing_bound(setup.sensor, len(names), K + 1) is None:
        out.append(f"the sensor {type(setup.sensor).__name__}: no bound of its error is declared")
    act = setup.actuator
    if act is not None and not getattr(act, "exact", False):
        out.append("the actuator model (lag, deadband, wheel limits) of every robot: the tube takes the input applied")
    words = {
        "stop": "stops for good from t = {at:g} s (a stop fault: the law's input is not applied)",
        "blind": "pose measurement frozen from t = {at:g} s for {dur:g} s (a blind fault: beyond the bound's latency)",
        "slow": "actuators deliver {frac:g} of the input from t = {at:g} s (a slow fault: the input is not applied)",
    }
    for f in () if setup.faults is None else setup.faults.faults:
        out.append(f"robot {names[f.robot]}: " + words[f.kind].format(at=f.at, dur=f.duration, frac=f.fraction))
    return out


@dataclass(frozen=True)
class RobustStep:
    """The robust step of a planned check.

    Attributes
    ----------
    certified : bool
        The robust certificate holds and covers everything the setup declares.
    reason : str
        Why, in words: the broken margin (robot or pair, time, term) or each item not covered.
    sensing : SensingBound or None
        The bound certified against (None: the sensor is not modelled).
    certificate : toolkit.verify.robust_fleet.RobustCertificate or None
        The certificate (None when it could not be computed: a law other than (15), a sensor not modelled).
    funnel : toolkit.verify.funnel_fleet.FunnelCertificate or None
        The second tier, the funnels around the nominal run (computed when the tubes do not certify and the
        setup is covered).
    not_covered : tuple of str
        :func:`uncovered`.
    sample_time : float
        T [s].
    seconds : float
        Wall time of the step [s].
    """

    certified: bool
    reason: str
    sensing: SensingBound | None
    certificate: object
    not_covered: tuple
    sample_time: float
    seconds: float = 0.0
    funnel: object = None

    @property
    def by(self) -> str:
        """Which certificate proved it: ``"tubes"`` (Lyapunov tubes around the references), ``"funnel"``, or ``""``."""
        if not self.certified:
            return ""
        return "funnel" if self.funnel is not None and self.funnel.certified else "tubes"

    def to_dict(self) -> dict:
        c = self.certificate
        d = {
            "certified": self.certified,
            "reason": self.reason,
            "sample_time": self.sample_time,
            "sensing": None if self.sensing is None else self.sensing.to_dict(),
            "not_covered": list(self.not_covered),
            "seconds": round(self.seconds, 4),
        }
        if c is not None:
            cd = c.to_dict()
            d.update(status=cd["status"], message=cd["message"], horizon=cd["horizon"])
            d.update(tubes=cd["tubes"], smallest_margin=cd["smallest_margin"], margins=cd["margins"])
        if self.funnel is not None:
            d["funnel"] = self.funnel.to_dict()
            if self.funnel.certified:
                d.update(smallest_margin=self.funnel.smallest_margin, margins=self.funnel.margins)
        d["certified_by"] = self.by
        return d

    def lines(self) -> list:
        c = self.certificate
        word = "CERTIFIED" if self.certified else "NOT CERTIFIED"
        out = [f"robust certificate (sampled-data loop at T = {self.sample_time:g} s): {word}"]
        if self.sensing is not None:
            out.append(f"  measurement bound: {self.sensing.describe()}")
        if c is not None:
            for n in c.rho_max:
                v, r, th = c.V_bar_max[n], c.rho_max[n], c.theta_bar_max[n]
                out.append(
                    f"  robust tube of robot {n}: V_bar max {v:.3g}, rho max {r:.4f} m, theta_bar max "
                    f"{np.degrees(th):.2f} deg"
                    if np.isfinite(v)
                    else f"  robust tube of robot {n}: no bound on the horizon"
                )
            m, none = c.margins, "none (not certified at 0)"
            out.append(
                "  margins (largest still certified, the plan and the other two fixed): eps_p "
                f"{_margin(m['eps_p'], 1e3, 'mm', none)}, eps_theta {_margin(m['eps_theta'], 1e3, 'mrad', none)}, "
                f"latency {_margin(m['delay'], 1, 'samples', none)}; largest T: not computed (a new plan per T)"
            )
            if c.smallest_margin is not None:
                out.append(
                    f"  smallest pair margin |p_ref,i - p_ref,j| - (D + rho_i + rho_j) = {c.smallest_margin:.4f} m"
                )
        f = self.funnel
        if f is not None:
            out.append(
                "  funnel around the nominal run (second tier): "
                + ("CERTIFIED" if f.certified else f"NOT CERTIFIED: {f.reason}")
            )
            for n in f.radius_max:
                r, th = f.radius_max[n], f.heading_max[n]
                if np.isfinite(r):
                    out.append(
                        f"    funnel of robot {n}: |p - p*| <= {r * 1e3:.3f} mm, |theta - theta*| <= {th:.4f} rad"
                    )
            if f.certified:
                m = f.margins
                out.append(
                    "    funnel margins (certified, so at least these; the plan and the other two fixed): eps_p >= "
                    f"{_margin(m['eps_p'], 1e3, 'mm')}, eps_theta >= {_margin(m['eps_theta'], 1e3, 'mrad')}, "
                    + (
                        f"latency >= {_margin(m['delay'], 1, 'samples')}"
                        if "delay_per_robot" not in m
                        else "latency >= " + ", ".join(f"{k} {v}" for k, v in m["delay_per_robot"].items()) + " samples"
                    )
                )
                if f.smallest_margin is not None:
                    out.append(f"    smallest pair margin |p*_i - p*_j| - (D + r_i + r_j) = {f.smallest_margin:.4f} m")
        out += [f"  not covered: {w}" for w in self.not_covered]
        return out


def _margin(v, scale, unit, none="none"):
    """A margin as printed: ``v * scale`` in ``unit`` (a latency [samples] as the integer it is), or ``none``."""
    if v is None:
        return none
    return f"{v} {unit}" if unit == "samples" else f"{v * scale:.4g} {unit}"


def robust_step(setup, dry) -> RobustStep:
    """The robust certificate of a planned setup's dry run for its declared sensing (module docstring).

    Parameters
    ----------
    setup : FleetSetup
        A planned fleet.
    dry : DryRun
        Its planned dry run.

    Returns
    -------
    RobustStep
    """
    t0 = time.perf_counter()
    T = float(setup.sample_time)
    gaps = tuple(uncovered(setup))
    sb = sensing_bound(setup.sensor, len(setup.references.names), dry.rates.shape[0] + 1)
    cert = None
    if sb is not None:
        try:
            cert = robust_certificate(setup, dry, sb.bound)
        except ParameterError as exc:  # a law other than (15): already named in gaps
            if not gaps:
                gaps = (str(exc),)
    ok = cert is not None and cert.status is RobustStatus.CERTIFIED
    funnel = None
    if cert is not None and not ok and not gaps:  # the second tier: funnels around the nominal run
        from toolkit.verify.funnel_fleet import funnel_certificate

        funnel = funnel_certificate(setup, dry, sb.bound)
    why = []
    if cert is not None and not ok:
        b = sb.bound
        at = (
            f"eps_p = {b.eps_p * 1e3:.4g} mm, eps_theta = {b.eps_theta * 1e3:.4g} mrad, "
            f"latency {b.delay} sample{'' if b.delay == 1 else 's'}"
        )
        if funnel is not None and funnel.certified:
            why.append(
                f"certified by the funnel around the nominal run at {at} (the robust tubes around the references "
                f"break: {cert.reason})"
            )
        else:
            why.append(f"the robust tubes at {at} break: {cert.reason}")
            if funnel is not None:
                why.append(f"the funnel around the nominal run breaks: {funnel.reason}")
    if gaps:
        why.append("the robust certificate does not cover " + "; ".join(gaps))
    ok = ok or (funnel is not None and funnel.certified)
    return RobustStep(ok and not gaps, "; ".join(why), sb, cert, gaps, T, time.perf_counter() - t0, funnel)
