"""Benchmarks that print ratios measured side by side in one run (not timed tests).

``profile_benchmark``: the exact sweep, the CasADi NLP (build and re-solve) and
toppra on a line-arc path at several grid sizes. ``fleet_benchmark``:
robot-steps per second of the coordinated harness for random fleets, peak
memory, and one robot's closed loop against python-control's
``input_output_response`` of the same sampled-data loop.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .controllers import Kostic2009
from .ops import CASADI
from .paths import Arc, Line, Path
from .profiles import ProfileLimits, knot_grid
from .profiles.nlp import PathDomainNLP
from .profiles.sweep import sweep
from .compiled import CompiledLoop
from .unicycle import tracking_error, zoh_step

__all__ = ["profile_benchmark", "fleet_benchmark", "random_fleet", "closed_loop_comparison", "CompiledLoop"]


def _best(f, repeat):
    best = math.inf
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def profile_benchmark(sizes=(100, 500, 2000), repeat: int = 5):
    """Rows ``{N, sweep_s, nlp_build_s, nlp_solve_s, toppra_s, T_*}`` on a line-arc-line path."""
    from .profiles.toppra_ref import toppra_profile

    path = Path((0.0, 0.0, 0.0), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.5)])
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.5)
    rows = []
    for n in sizes:
        g = knot_grid(path, n)
        t_sweep, prof = _best(lambda: sweep(g, lim), repeat)
        t0 = time.perf_counter()
        nlp = PathDomainNLP(g.n, jerk=False, warm=True)
        t_build = time.perf_counter() - t0
        cold = PathDomainNLP(g.n, jerk=False, warm=False)
        warm = prof.v[1:-1] ** 2
        t_solve, _ = _best(lambda: cold.solve(g, lim, warm=None), max(2, repeat // 2))
        t_warm, (b, status, _) = _best(lambda: nlp.solve(g, lim, warm=warm), max(2, repeat // 2))
        jl = ProfileLimits(**{**lim.to_dict(), "jerk_max": 0.5})
        jerk_nlp = PathDomainNLP(g.n, jerk=True, warm=False)
        jw = sweep(g, lim).v[1:-1] ** 2
        t_jerk, _ = _best(lambda: jerk_nlp.solve(g, jl, warm=jw), max(2, repeat // 2))
        v_nlp = np.sqrt(np.maximum(b, 0))
        T_nlp = float(np.sum(2 * np.diff(g.s) / (v_nlp[:-1] + v_nlp[1:])))
        t_top, (T_top, _, _) = _best(lambda: toppra_profile(g, lim), max(2, repeat // 2))
        rows.append({"N": g.n, "sweep_s": t_sweep, "nlp_build_s": t_build, "nlp_solve_s": t_solve,
                     "nlp_warm_solve_s": t_warm, "nlp_jerk_solve_s": t_jerk, "toppra_s": t_top, "T_sweep": prof.traversal_time,
                     "T_nlp": T_nlp, "T_toppra": T_top, "nlp_status": status})
    return rows


def random_fleet(n: int, seed: int = 0, duration: float = 60.0, speed: float = 0.05, record: str = "full"):
    """A random fleet of ``n`` robots on straight lanes in a square of density ~0.7 robot/m^2.

    Returns a :class:`~toolkit.fleet.FleetSetup` with explicit priorities (robot index).
    """
    from .fleet import FleetSetup
    from .profiles import plan_profile
    from .references import FleetReferences, RobotReference

    rng = np.random.default_rng(seed)
    side = math.sqrt(n / 0.7)
    x0, y0 = rng.uniform(0, side, n), rng.uniform(0, side, n)
    th0 = rng.uniform(-math.pi, math.pi, n)
    length = speed * duration * 1.1
    lim = ProfileLimits(v_max=speed, omega_max=1e9, a_max=0.05)
    prof = plan_profile(Path((0, 0, 0), [Line(length)]), lim, grid=12)  # same shape for every lane
    robots = [RobotReference(str(i), Path((x0[i], y0[i], th0[i]), [Line(length)]), prof, 0.0) for i in range(n)]
    refs = FleetReferences(robots)
    return FleetSetup(references=refs, controller=Kostic2009.paper_experiment(), diameter=0.07, sample_time=0.04,
                      duration=duration, initial_pose=(x0 + 0.01, y0 - 0.01, th0 + 0.05), coordination=True,
                      gamma=0.1, ranks=np.arange(n), record_pairs=False, record=record)


def _one_robot_refs(T=0.04, duration=60.0):
    from .profiles import plan_profile
    from .references import RobotReference

    path = Path((0.0, 0.0, 0.0), [Line(1.0), Arc(0.3, math.pi / 2), Line(1.0), Arc(0.3, math.pi), Line(0.5)])
    prof = plan_profile(path, ProfileLimits(v_max=0.05, omega_max=1e9, a_max=0.05))
    ref = RobotReference("1", path, prof, 0.0)
    t = np.arange(int(round(duration / T))) * T
    s, v, w, x, y, th = ref.desired_at(t)
    return t, np.vstack([x, y, th, v, w])


def closed_loop_comparison(batch: int = 1000, repeat: int = 3):
    """One robot, 60 s at 25 Hz: python-control against this toolkit, same loop, same numbers."""
    import control as ct

    from .fleet import track

    T = 0.04
    ctrl = Kostic2009.paper_experiment()
    t, R = _one_robot_refs(T)
    K = R.shape[1]
    pose0 = np.array([0.02, -0.03, 0.1])

    def upd(tk, z, u, params=None):
        e = tracking_error(z[0], z[1], z[2], u[0], u[1], u[2])
        v, w = ctrl(*e, u[3], u[4])
        return np.array(zoh_step(z[0], z[1], z[2], v, w, T))

    sys_d = ct.nlsys(upd, None, states=3, inputs=5, outputs=3, dt=T, name="unicycle_kostic")
    t_ct, resp = _best(lambda: ct.input_output_response(sys_d, t, R, pose0), repeat)
    x_ct = np.asarray(resp.states)

    t_build0 = time.perf_counter()
    loop = CompiledLoop(ctrl, K, T)
    build = time.perf_counter() - t_build0
    t_ca, (x_ca, _) = _best(lambda: loop(pose0, R), max(repeat, 5))
    # python-control's states[:, k] is the state at t_k (before the k-th update).
    agree_ca = float(np.max(np.abs(x_ca[:, :-1] - x_ct[:, 1:])))

    one = [R[i][:, None] for i in range(5)]
    p1 = tuple(np.array([p]) for p in pose0)
    t_np1, ((X, Y, TH), _) = _best(lambda: track(ctrl, *one, p1, T, compiled=False), repeat)
    agree_np = float(np.max(np.abs(np.vstack([X[:, 0], Y[:, 0], TH[:, 0]])[:, :K] - x_ct)))
    t_first = time.perf_counter()
    from .compiled import _CACHE

    _CACHE.clear()  # the first call of track() builds the compiled loop: measured apart
    track(ctrl, *one, p1, T)
    t_first = time.perf_counter() - t_first
    t_c1, ((Xc, Yc, THc), _) = _best(lambda: track(ctrl, *one, p1, T), max(repeat, 5))
    agree_c1 = float(np.max(np.abs(np.vstack([Xc[:, 0], Yc[:, 0], THc[:, 0]])[:, :K] - x_ct)))

    Rb = [np.repeat(R[i][:, None], batch, axis=1) for i in range(5)]
    rng = np.random.default_rng(1)
    p0 = (rng.normal(0.0, 0.03, batch), rng.normal(0.0, 0.03, batch), rng.normal(0.0, 0.2, batch))
    t_batch, _ = _best(lambda: track(ctrl, *Rb, p0, T, compiled=False), 1)
    return {
        "samples": K,
        "python_control_nlsys_s": t_ct,
        "casadi_loop_s": t_ca, "casadi_build_s": build, "casadi_vs_nlsys": t_ct / t_ca,
        "numpy_single_s": t_np1, "numpy_single_vs_nlsys": t_ct / t_np1,
        "track_single_s": t_c1, "track_single_vs_nlsys": t_ct / t_c1, "track_first_call_s": t_first,
        "max_state_difference_track": agree_c1,
        "batch": batch, "numpy_batch_s": t_batch, "numpy_batch_per_traj_s": t_batch / batch,
        "batch_per_traj_vs_nlsys": t_ct / (t_batch / batch),
        "max_state_difference_casadi": agree_ca, "max_state_difference_numpy": agree_np,
    }


def pyrvo_rate(n: int, seed: int = 0, duration: float = 60.0, speed: float = 0.05, T: float = 0.04):
    """Agent-steps per second of pyrvo (ORCA, C++) on the random fleet's start poses, or None without pyrvo.

    Same density and lanes as :func:`random_fleet`; the preferred velocities (along each lane at ``speed``)
    are set from Python every step, as a user of pyrvo driving it from a planner would.
    """
    try:
        import pyrvo
    except ImportError:
        return None
    rng = np.random.default_rng(seed)
    side = math.sqrt(n / 0.7)
    x0, y0 = rng.uniform(0, side, n), rng.uniform(0, side, n)
    th0 = rng.uniform(-math.pi, math.pi, n)
    # timeStep, neighborDist, maxNeighbors, timeHorizon, timeHorizonObst, radius, maxSpeed
    sim = pyrvo.RVOSimulator(T, 0.25, 10, 2.0, 2.0, 0.035, 0.1)
    for i in range(n):
        sim.add_agent((float(x0[i]), float(y0[i])))
    pref = [(speed * math.cos(a), speed * math.sin(a)) for a in th0]
    K = int(round(duration / T))
    t0 = time.perf_counter()
    for _ in range(K):
        for i in range(n):
            sim.set_agent_pref_velocity(i, pref[i])
        sim.do_step()
    return n * K / (time.perf_counter() - t0)


def peak_memory_mib(n: int, duration: float = 60.0) -> float:
    """Peak resident memory [MiB] of a fresh process that builds and runs a random fleet of n robots."""
    import subprocess
    import sys

    code = ("import resource; from toolkit.bench import random_fleet; from toolkit.fleet import simulate; "
            f"r = simulate(random_fleet({n}, duration={duration})); "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return int(out.stdout.split()[-1]) / 1024.0  # ru_maxrss is in KiB on Linux


def fleet_benchmark(sizes=(10, 100, 1000, 10000), duration: float = 60.0, memory_for: int | None = 10000,
                    repeat: int = 5, pyrvo: bool = True):
    """Robot-steps per second with coordination on, real-time factor, and peak memory (own process)."""
    from .fleet import simulate

    simulate(random_fleet(10, duration=1.0))  # warm imports and caches out of the measurement
    rows = []
    for n in sizes:
        setup = random_fleet(n, duration=duration, record="summary")
        from dataclasses import replace

        from .sensing import CameraSensor

        noisy_setup = replace(setup, sensor=CameraSensor(0.003, 0.03, 2, seed=1))
        runs, ratios = [], []
        # Clean and noisy runs interleaved, so a change of machine load hits both: the median of the ratios.
        for _ in range(repeat if n <= 1000 else 1):
            t0 = time.perf_counter()
            res = simulate(setup)
            runs.append((res.stats["seconds"], time.perf_counter() - t0))
            ratios.append(simulate(noisy_setup).stats["seconds"] / res.stats["seconds"])
        runs.sort()
        loop_s, el = runs[len(runs) // 2]
        peak = peak_memory_mib(n, duration) if n == memory_for else None
        steps = res.stats["steps"]
        loop = loop_s
        slowdown = sorted(ratios)[len(ratios) // 2]
        rvo = pyrvo_rate(n, duration=duration if n <= 1000 else 10.0) if pyrvo else None
        rows.append({"n": n, "steps": steps, "loop_s": loop, "total_s": el, "robot_steps_per_s": n * steps / loop,
                     "real_time_factor": duration / loop, "real_time_factor_total": duration / el, "peak_memory_MiB": peak,
                     "collisions": len(res.collisions), "neighbour_rebuilds": res.stats["neighbour_rebuilds"],
                     "noisy_slowdown": slowdown,
                     "pyrvo_steps_per_s": rvo, "vs_pyrvo": None if rvo is None else n * steps / loop / rvo})
    return rows


def clothoid_profile_benchmark(sizes=(100, 500, 2000), repeat: int = 5, alpha_max: float = 0.5):
    """Rows on a clothoid-smoothed line-arc-line path where ``alpha_max`` binds (``kappa' v^2 + kappa a``).

    The sweep bounds the coupled angular acceleration conservatively, the NLP and toppra
    impose it exactly (the NLP at both ends of every interval, toppra at the start: collocation),
    so ``T_sweep - T_nlp`` is the sweep's gap and ``T_toppra - T_nlp`` shrinks with the grid.
    """
    from .paths import smooth_junctions
    from .profiles import solve_nlp
    from .profiles.toppra_ref import toppra_profile

    path = smooth_junctions(Path((0.0, 0.0, 0.0), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.5)]), 0.1)
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.5, alpha_max=alpha_max)
    rows = []
    for n in sizes:
        g = knot_grid(path, n)
        t_sweep, prof = _best(lambda: sweep(g, lim), repeat)
        solve_nlp(g, lim)  # build once per grid size: what follows is the re-solve
        t_nlp, nlp = _best(lambda: solve_nlp(g, lim), max(2, repeat // 2))
        t_top, (T_top, _, _) = _best(lambda: toppra_profile(g, lim), max(2, repeat // 2))
        rows.append({"N": g.n, "sweep_s": t_sweep, "nlp_resolve_s": t_nlp, "toppra_s": t_top,
                     "T_sweep": prof.traversal_time, "T_nlp": nlp.traversal_time, "T_toppra": T_top})
    return rows
