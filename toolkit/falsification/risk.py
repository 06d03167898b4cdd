"""The probability of a violation under a distribution of the uncertain inputs: subset simulation, crude MC.

The inputs are uniform in their box by default: ``z = Phi(u)`` with ``u`` standard normal in ``R^d`` (and, with
noise seeds, one more coordinate mapped to the seed). The event is ``g(u) <= 0`` with ``g`` the robustness.

Subset simulation (Au & Beck 2001) writes ``P(g <= 0)`` as a product of conditional probabilities
``P(g <= b_1) P(g <= b_2 | g <= b_1) ...`` with intermediate thresholds ``b_j`` chosen as the ``p0``-quantile
of each level's ``N`` samples, and samples each level by Markov chains started from the ``N p0`` samples below
the threshold. The chains move by the preconditioned Crank-Nicolson proposal ``u' = sqrt(1 - s^2) u + s xi``,
which leaves the standard normal invariant, so a proposal is accepted exactly when it stays in the level
(adaptive conditional sampling: ``s`` is tuned per level towards an acceptance rate of 0.44, Papaioannou et
al. 2015). Every step of all chains at once is one batch of the simulator. The coefficient of variation is
Au & Beck's estimate ``delta^2 = sum_j (1 - P_j) / (N P_j) (1 + gamma_j)`` with ``gamma_j`` from the
correlation of the failure indicator along the chains (levels taken as uncorrelated, as usual). The 95 %
interval is that of a log-normal estimate whose c.o.v. takes the levels as fully correlated, ``sum_j delta_j``
(an upper bound): on three analytic events (Gaussian tails of 1e-3 and 1e-5, a uniform corner of 1.7e-4) it
covered the true value in 60 of 60 seeds each, the Au & Beck c.o.v. in 55-56 of 60.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from toolkit.errors import ParameterError, fmt
from toolkit.falsification.inputs import SEED_RANGE
from toolkit.falsification.simulator import Problem, evaluate_on

__all__ = ["RiskStatus", "RiskResult", "subset_simulation", "crude_monte_carlo", "risk"]

Z95 = 1.959963984540054


class RiskStatus(str, Enum):
    """How the estimate ended; the value is the user's message."""

    ESTIMATED = "estimated"
    NOT_REACHED = "the event was not reached within the levels allowed: the estimate is an upper bound"
    NONE_SEEN = "no violation in any run: the interval is the binomial one for zero events"
    INTERRUPTED = "interrupted"


@dataclass(frozen=True)
class RiskResult:
    """An estimate of ``P(violation)``.

    Attributes
    ----------
    status : RiskStatus
    probability : float
    ci95 : tuple of 2 floats
    simulations : int
    cov : float
        Estimated coefficient of variation of the estimate (NaN when not estimable).
    cov_bound : float
        The c.o.v. with the levels fully correlated (an upper bound), which sets the subset interval.
    method : str
        ``subset`` or ``mc``.
    levels : tuple of dict
        Subset simulation: per level the threshold ``b``, the conditional probability ``p``, ``gamma`` and the
        acceptance rate.
    property : str
    seconds : float
    """

    status: RiskStatus
    probability: float
    ci95: tuple
    simulations: int
    cov: float
    method: str
    levels: tuple = ()
    cov_bound: float = math.nan
    property: str = ""
    seconds: float = 0.0
    stats: dict = field(default_factory=dict)

    def message(self) -> str:
        lo, hi = self.ci95
        head = f"{self.property}: " if self.property else ""
        return (
            f"{head}P(violation) = {self.probability:.3g}, 95 % interval [{lo:.3g}, {hi:.3g}], c.o.v. "
            f"{self.cov:.2f}, {self.simulations} simulations ({self.method}; {self.status.value})"
        )

    def __repr__(self) -> str:
        return f"RiskResult({self.message()})"


def _lognormal_ci(p, cov):
    if not (p > 0 and math.isfinite(cov)):
        return (math.nan, math.nan)
    s = math.sqrt(math.log1p(cov * cov))
    return (p * math.exp(-Z95 * s), min(1.0, p * math.exp(Z95 * s)))


def _gamma(chains_ind, p):
    """Au & Beck's correlation factor of a level from the failure indicator of its chains, shape (Ns, Nc)."""
    Ns, Nc = chains_ind.shape
    N = Ns * Nc
    if Ns < 2 or p <= 0 or p >= 1:
        return 0.0
    I = chains_ind.astype(float)
    R0 = p * (1 - p)
    g = 0.0
    for k in range(1, Ns):
        Rk = float(np.sum(I[: Ns - k] * I[k:])) / (N - k * Nc) - p * p
        g += 2 * (1 - k * Nc / N) * Rk / R0
    return max(g, 0.0)


def subset_simulation(g, d: int, n: int = 1400, p0: float = 0.2, seed: int = 1, max_levels: int = 12, progress=None):
    """Subset simulation of ``P(g(U) <= 0)``, ``U`` standard normal in ``R^d``.

    Parameters
    ----------
    g : callable
        ``g(U)`` for a batch ``U`` of shape (m, d) returns shape (m,).
    d : int
    n : int
        Samples per level N (``n p0`` chains of ``1 / p0`` states).
    p0 : float
        Conditional probability of each intermediate level (``1 / p0`` a whole number).
    seed : int
    max_levels : int
        At most this many levels (the estimate is then an upper bound ``p0^max_levels``-ish, status NOT_REACHED).
    progress : callable, optional
        ``progress(simulations, level)`` after each batch.

    Returns
    -------
    RiskResult
    """
    ns = round(1 / p0)
    if not (0 < p0 < 1 and abs(ns * p0 - 1) < 1e-9):
        raise ParameterError(f"p0: must be 1/k for a whole k >= 2, got {fmt(p0)}")
    nc = n // ns
    if nc < 2 or nc * ns != n:
        raise ParameterError(f"n: must be a multiple of 1/p0 = {ns} with at least 2 chains, got {fmt(n)}")
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    U = rng.standard_normal((n, d))
    G = np.asarray(g(U), dtype=float)
    sims = n
    if progress:
        progress(sims, 0)
    levels, p, d2, dsum = [], 1.0, 0.0, 0.0
    status = RiskStatus.ESTIMATED
    gamma_prev = 0.0
    s = 0.6  # pCN step, adapted per level
    try:
        for lev in range(max_levels + 1):
            order = np.argsort(G, kind="stable")
            b = float(G[order[nc - 1]])
            if b <= 0 or lev == max_levels:
                Pj = float(np.mean(G <= 0))
                if lev == max_levels and b > 0:
                    status = RiskStatus.NOT_REACHED
                    Pj = max(Pj, p0)
                p *= Pj
                if Pj > 0:
                    dj2 = (1 - Pj) / (n * Pj) * (1 + gamma_prev)
                    d2, dsum = d2 + dj2, dsum + math.sqrt(dj2)
                else:
                    d2 = dsum = math.nan
                levels.append({"b": 0.0, "p": Pj, "gamma": gamma_prev})
                break
            p *= p0
            dj2 = (1 - p0) / (n * p0) * (1 + gamma_prev)
            d2, dsum = d2 + dj2, dsum + math.sqrt(dj2)
            gamma_used = gamma_prev
            # chains from the nc samples below b (the threshold is their largest value: exactly p0 of the level)
            cu, cg = U[order[:nc]].copy(), G[order[:nc]].copy()
            newU, newG = [cu.copy()], [cg.copy()]
            acc_total = 0
            for _step in range(1, ns):
                prop = math.sqrt(1 - s * s) * cu + s * rng.standard_normal(cu.shape)
                gp = np.asarray(g(prop), dtype=float)
                sims += nc
                ok = gp <= b
                cu[ok], cg[ok] = prop[ok], gp[ok]
                rate = float(np.mean(ok))
                acc_total += int(ok.sum())
                s = float(np.clip(s * math.exp((rate - 0.44) / math.sqrt(_step + 1)), 0.05, 0.99))
                newU.append(cu.copy())
                newG.append(cg.copy())
                if progress:
                    progress(sims, lev + 1)
            U = np.concatenate(newU)
            G = np.concatenate(newG)
            chains = np.stack(newG)  # (ns, nc): state k of every chain
            nxt = float(np.sort(G)[nc - 1])
            gamma_prev = _gamma(chains <= max(nxt, 0.0), max(float(np.mean(G <= max(nxt, 0.0))), 1e-300))
            levels.append({"b": b, "p": p0, "gamma": gamma_used, "acceptance": acc_total / (nc * (ns - 1))})
    except KeyboardInterrupt:
        status = RiskStatus.INTERRUPTED
    cov = math.sqrt(d2) if math.isfinite(d2) else math.nan
    return RiskResult(
        status=status,
        probability=p,
        ci95=_lognormal_ci(p, dsum),
        simulations=sims,
        cov=cov,
        method="subset",
        levels=tuple(levels),
        cov_bound=dsum,
        seconds=time.perf_counter() - t0,
    )


def crude_monte_carlo(g, d: int, n: int, seed: int = 1, batch: int = 2000, progress=None) -> RiskResult:
    """Crude Monte Carlo of ``P(g(U) <= 0)``: ``n`` independent samples, the Wilson 95 % interval."""
    from toolkit.campaign.summary import wilson_interval

    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    hits = done = 0
    status = RiskStatus.ESTIMATED
    try:
        while done < n:
            m = min(batch, n - done)
            hits += int(np.sum(np.asarray(g(rng.standard_normal((m, d)))) <= 0))
            done += m
            if progress:
                progress(done, 0)
    except KeyboardInterrupt:
        status = RiskStatus.INTERRUPTED
    p = hits / done if done else math.nan
    if hits == 0 and status is RiskStatus.ESTIMATED:
        status = RiskStatus.NONE_SEEN
    cov = math.sqrt((1 - p) / (done * p)) if hits else math.nan
    ci = wilson_interval(hits, done)
    return RiskResult(status, p, ci, done, cov, "mc", cov_bound=cov, seconds=time.perf_counter() - t0)


def _g_of(problem: Problem, client):
    """``g(U)``: the robustness of the points ``Phi(U)`` (the last coordinate is the noise seed, if any)."""
    from scipy.special import ndtr

    d = problem.d

    def g(U):
        Z = ndtr(U)
        seeds = None
        if problem.space.noise_seed:
            seeds = [int(v) for v in np.minimum(np.floor(Z[:, d] * SEED_RANGE), SEED_RANGE - 1)]
        return evaluate_on(client, problem, Z[:, :d], seeds)

    return g, d + int(problem.space.noise_seed)


def risk(
    scenario,
    inputs=None,
    objective="collision",
    *,
    initial_pose=None,
    deadline=None,
    method: str = "subset",
    n: int = 1400,
    p0: float = 0.2,
    seed: int = 1,
    max_levels: int = 12,
    client=None,
    progress=None,
    threads: int = 1,
) -> RiskResult:
    """Estimate the probability of a violation with the inputs uniform in their box.

    Parameters
    ----------
    scenario, inputs, objective, initial_pose, deadline
        As :func:`toolkit.falsification.search.falsify` (or a ready :class:`~toolkit.falsification.simulator.Problem`).
    method : {"subset", "mc"}
        Subset simulation, or crude Monte Carlo with ``n`` runs.
    n : int
        Samples per level (subset) or runs (mc).
    p0 : float
        Conditional level probability of subset simulation.
    seed : int
    max_levels : int
    client : distributed.Client, optional
    progress : callable, optional
        ``progress(simulations, level)``.

    Returns
    -------
    RiskResult
        ``probability``, ``ci95``, ``simulations``, ``cov``.
    """
    from toolkit.falsification.search import problem_of

    if method not in ("subset", "mc"):
        raise ParameterError(f"method: must be subset or mc, got {fmt(method)}")
    for name, v, lo in (("n", n, 1), ("seed", seed, 1), ("max_levels", max_levels, 1)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise ParameterError(f"{name}: must be a whole number >= {lo}, got {fmt(v)}")
    if isinstance(scenario, Problem):
        problem = scenario
    else:
        problem = problem_of(scenario, inputs, objective, initial_pose=initial_pose, deadline=deadline, threads=threads)
    g, d = _g_of(problem, client)
    if method == "mc":
        res = crude_monte_carlo(g, d, int(n), seed=int(seed), progress=progress)
    else:
        res = subset_simulation(g, d, int(n), p0, int(seed), int(max_levels), progress)
    from dataclasses import replace

    return replace(res, property=problem.objective.describe())
