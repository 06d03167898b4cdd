"""Benchmarks that print ratios measured side by side in one run (not timed tests): the profile solvers, the fleet
loops against pyrvo, one robot's closed loop against python-control's ``input_output_response`` (campaigns:
:mod:`toolkit.bench.campaign`)."""

from __future__ import annotations

import math
import time

import numpy as np

from toolkit.controllers import Kostic2009
from toolkit.model.unicycle import tracking_error, zoh_step
from toolkit.paths.chain import Arc, Line, Path
from toolkit.paths.profiles import ProfileLimits, knot_grid
from toolkit.paths.profiles.nlp import PathDomainNLP
from toolkit.paths.profiles.sweep import sweep

__all__ = [
    "profile_benchmark",
    "fleet_benchmark",
    "random_fleet",
    "closed_loop_comparison",
    "CompiledLoop",
    "scalar_update",
]


def _best(f, repeat):
    best = math.inf
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def profile_benchmark(sizes=(100, 500, 2000), repeat: int = 5):
    """The exact sweep, the CasADi NLP (build, cold, warm and jerk-limited solves) and toppra on a line-arc-line path.

    Parameters
    ----------
    sizes : sequence of int
        Target grid sizes (points of :func:`~toolkit.paths.profiles.knot_grid`).
    repeat : int
        Each time is the best of ``repeat`` runs (of ``max(2, repeat // 2)`` for the NLP solves and toppra).

    Returns
    -------
    list of dict
        One row per size: ``N``, the times ``sweep_s``, ``nlp_build_s``, ``nlp_solve_s``, ``nlp_warm_solve_s``,
        ``nlp_jerk_solve_s``, ``toppra_s`` [s], the traversal times ``T_sweep``, ``T_nlp``, ``T_toppra`` [s] and
        ``nlp_status``.
    """
    from toolkit.paths.profiles.toppra_ref import toppra_profile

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
        rows.append(
            {
                "N": g.n,
                "sweep_s": t_sweep,
                "nlp_build_s": t_build,
                "nlp_solve_s": t_solve,
                "nlp_warm_solve_s": t_warm,
                "nlp_jerk_solve_s": t_jerk,
                "toppra_s": t_top,
                "T_sweep": prof.traversal_time,
                "T_nlp": T_nlp,
                "T_toppra": T_top,
                "nlp_status": status,
            }
        )
    return rows


def random_fleet(n: int, seed: int = 0, duration: float = 60.0, speed: float = 0.05, record: str = "full"):
    """A random fleet of ``n`` robots on straight lanes in a square of density ~0.7 robot/m^2.

    Returns a :class:`~toolkit.fleet.setup.FleetSetup` with explicit priorities (robot index).
    """
    from toolkit.fleet import FleetSetup
    from toolkit.fleet.references import FleetReferences, RobotReference
    from toolkit.paths.profiles import plan_profile

    rng = np.random.default_rng(seed)
    side = math.sqrt(n / 0.7)
    x0, y0 = rng.uniform(0, side, n), rng.uniform(0, side, n)
    th0 = rng.uniform(-math.pi, math.pi, n)
    length = speed * duration * 1.1
    lim = ProfileLimits(v_max=speed, omega_max=1e9, m_x=0.0, a_max=0.05)
    prof = plan_profile(Path((0, 0, 0), [Line(length)]), lim, grid=12)  # same shape for every lane
    robots = [RobotReference(str(i), Path((x0[i], y0[i], th0[i]), [Line(length)]), prof, 0.0) for i in range(n)]
    refs = FleetReferences(robots)
    return FleetSetup(
        references=refs,
        controller=Kostic2009.paper_experiment(),
        diameter=0.07,
        sample_time=0.04,
        duration=duration,
        initial_pose=(x0 + 0.01, y0 - 0.01, th0 + 0.05),
        coordination=True,
        gamma=0.1,
        ranks=np.arange(n),
        record_pairs=False,
        record=record,
    )


class CompiledLoop:
    """One robot's sampled-data closed loop over K samples as a CasADi ``mapaccum`` on CasADi's VM.

    Kept for callers of the earlier API; :class:`toolkit.fleet.tracking.compiled.CompiledLoop` is the same loop
    compiled to C (and falls back to this VM when no compiler is present).
    """

    def __init__(self, controller, K: int, T: float):
        from toolkit.fleet.tracking.compiled import CompiledLoop as _Loop

        t0 = time.perf_counter()
        self._impl = _Loop(controller, K, T, compiler=None)
        self.loop = self._impl.vm
        self.build_time = time.perf_counter() - t0

    def __call__(self, pose0, refs):
        """``refs`` of shape (5, K); returns poses (3, K) after each step and inputs (2, K)."""
        return self._impl(pose0, refs)


def _one_robot_refs(T=0.04, duration=60.0):
    from toolkit.fleet.references import RobotReference
    from toolkit.paths.profiles import plan_profile

    path = Path((0.0, 0.0, 0.0), [Line(1.0), Arc(0.3, math.pi / 2), Line(1.0), Arc(0.3, math.pi), Line(0.5)])
    prof = plan_profile(path, ProfileLimits(v_max=0.05, omega_max=1e9, m_x=0.0, a_max=0.05))
    ref = RobotReference("1", path, prof, 0.0)
    t = np.arange(int(round(duration / T))) * T
    s, v, w, x, y, th = ref.desired_at(t)
    return t, np.vstack([x, y, th, v, w])


def scalar_update(ctrl, T):
    """Controller (32) (tanh saturations, complement gains) and the exact ZOH in scalar ``math`` calls.

    This is the update a python-control user writes for one robot: the fair baseline. It is the
    same law as :class:`~toolkit.controllers.Kostic2009` (the benchmark checks the states agree).
    """
    k_y, k_xy, c_x, c_th = (float(ctrl.k_y), float(ctrl.k_xy), float(ctrl.c_x), float(ctrl.c_theta))
    v_max, w_max = float(ctrl.v_max), float(ctrl.omega_max)
    m_x, m_th = float(ctrl.k_x.margin), float(ctrl.k_theta.margin)
    sin, cos, tanh, sqrt, atan2 = math.sin, math.cos, math.tanh, math.sqrt, math.atan2

    def upd(t, z, u, params=None):
        x, y, th = z[0], z[1], z[2]
        x_r, y_r, th_r, v_r, w_r = u[0], u[1], u[2], u[3], u[4]
        c, s = cos(th), sin(th)
        dx, dy = x_r - x, y_r - y
        x_e, y_e = c * dx + s * dy, -s * dx + c * dy
        d = th_r - th
        th_e = atan2(sin(d), cos(d))
        k_x = v_max - abs(v_r) - m_x
        k_th = w_max - abs(w_r) - k_y * abs(v_r) - m_th
        v = v_r * cos(th_e) + k_x * tanh(c_x * x_e)
        sinc_e = sin(th_e) / th_e if th_e != 0.0 else 1.0
        w = (
            w_r
            + k_y * k_xy * y_e * v_r / sqrt(1.0 + (k_xy * x_e) ** 2 + (k_xy * y_e) ** 2) * sinc_e
            + k_th * tanh(c_th * th_e)
        )
        half = 0.5 * w * T
        chord = v * T * (sin(half) / half if half != 0.0 else 1.0)
        return [x + chord * cos(th + half), y + chord * sin(th + half), th + w * T]

    return upd


def closed_loop_comparison(batch: int = 1000, repeat: int = 3):
    """One robot, 60 s at 25 Hz: the fair python-control baseline first, then the toolkit's loops as ratios.

    Parameters
    ----------
    batch : int
        Robots run at once by the batched NumPy loops (one of them the anchor's start pose).
    repeat : int
        Each time is the best of about ``repeat`` runs.

    Returns
    -------
    dict
        Times [s], best of ``repeat``: python-control ``nlsys`` + ``input_output_response`` with the update in
        scalar ``math`` (``fair_python_control_s``, the anchor); the same update in a plain Python loop; python-control
        with the toolkit's NumPy law called on scalars; the compiled C loop (``compiled_build_s`` to build it);
        the CasADi VM loop; the NumPy harness on one robot and on ``batch`` robots at once (per trajectory),
        storing every sample and (``toolkit.fleet.batched``) summaries only. ``ratio``: the anchor's time over
        each; ``max_state_difference``: each loop's largest state difference from the anchor [m, rad].
    """
    import control as ct

    from toolkit.fleet import track
    from toolkit.fleet.tracking.compiled import CompiledLoop as CLoop

    T = 0.04
    ctrl = Kostic2009.paper_experiment()
    t, R = _one_robot_refs(T)
    K = R.shape[1]
    pose0 = np.array([0.02, -0.03, 0.1])
    upd = scalar_update(ctrl, T)
    sys_fair = ct.nlsys(upd, None, states=3, inputs=5, outputs=3, dt=T, name="unicycle_fair")
    t_fair, resp = _best(lambda: ct.input_output_response(sys_fair, t, R, pose0), repeat)
    x_ct = np.asarray(resp.states)

    def plain():
        z = [float(v) for v in pose0]
        cols = R.T.tolist()
        out = [z]
        for k in range(K):
            z = upd(0.0, z, cols[k])
            out.append(z)
        return np.array(out).T

    t_plain, x_plain = _best(plain, repeat)

    def upd_np(tk, z, u, params=None):
        e = tracking_error(z[0], z[1], z[2], u[0], u[1], u[2])
        v, w = ctrl(*e, u[3], u[4])
        return np.array(zoh_step(z[0], z[1], z[2], v, w, T))

    sys_np = ct.nlsys(upd_np, None, states=3, inputs=5, outputs=3, dt=T, name="unicycle_numpy_law")
    t_nplaw, resp_np = _best(lambda: ct.input_output_response(sys_np, t, R, pose0), max(1, repeat - 1))

    t0 = time.perf_counter()
    cl = CLoop(ctrl, K, T)
    build = time.perf_counter() - t0
    t_c, (x_c, _) = _best(lambda: cl(pose0, R), max(repeat, 20))
    vm = CLoop(ctrl, K, T, compiler=None)
    t_vm, (x_vm, _) = _best(lambda: vm(pose0, R), max(repeat, 5))

    t_np1, ((X, Y, TH), _) = _best(
        lambda: track(ctrl, *(R[i][:, None] for i in range(5)), tuple(np.array([p]) for p in pose0), T, compiled=False),
        repeat,
    )
    Rb = [np.repeat(R[i][:, None], batch, axis=1) for i in range(5)]
    rng = np.random.default_rng(1)
    p0 = (rng.normal(0.0, 0.03, batch), rng.normal(0.0, 0.03, batch), rng.normal(0.0, 0.2, batch))
    p0[0][0], p0[1][0], p0[2][0] = pose0
    t_batch, ((XB, YB, THB), _) = _best(lambda: track(ctrl, *Rb, p0, T, compiled=False), 1)
    from toolkit.fleet import track_summary

    t_summ, summ = _best(lambda: track_summary(ctrl, R, p0, T), max(1, repeat - 1))
    # python-control's states[:, k] is the state at t_k (before the k-th update); the C loop returns after.
    diff = {
        "plain_python": float(np.max(np.abs(x_plain[:, :K] - x_ct))),
        "python_control_numpy_law": float(np.max(np.abs(np.asarray(resp_np.states) - x_ct))),
        "compiled": float(np.max(np.abs(x_c[:, :-1] - x_ct[:, 1:]))),
        "casadi_vm": float(np.max(np.abs(x_vm[:, :-1] - x_ct[:, 1:]))),
        "numpy_single": float(np.max(np.abs(np.vstack([X[:, 0], Y[:, 0], TH[:, 0]])[:, :K] - x_ct))),
        "numpy_batch": float(np.max(np.abs(np.vstack([XB[:, 0], YB[:, 0], THB[:, 0]])[:, :K] - x_ct))),
        # The summary loop keeps only the final pose: compare it with the anchor's last state after one more step.
        "numpy_summary": float(np.max(np.abs(np.array([summ.x[0], summ.y[0], summ.theta[0]]) - x_c[:, -1]))),
    }
    return {
        "samples": K,
        "batch": batch,
        "fair_python_control_s": t_fair,
        "plain_python_s": t_plain,
        "python_control_numpy_law_s": t_nplaw,
        "compiled_s": t_c,
        "compiled_backend": cl.backend,
        "compiled_build_s": build,
        "casadi_vm_s": t_vm,
        "numpy_single_s": t_np1,
        "numpy_batch_s": t_batch,
        "numpy_batch_per_traj_s": t_batch / batch,
        "numpy_summary_per_traj_s": t_summ / batch,
        "ratio": {
            "plain_python": t_fair / t_plain,
            "python_control_numpy_law": t_fair / t_nplaw,
            "compiled": t_fair / t_c,
            "casadi_vm": t_fair / t_vm,
            "numpy_single": t_fair / t_np1,
            "numpy_batch_per_traj": t_fair / (t_batch / batch),
            "numpy_summary_per_traj": t_fair / (t_summ / batch),
        },
        "max_state_difference": diff,
    }


def pyrvo_rate(n: int, seed: int = 0, duration: float = 60.0, speed: float = 0.05, T: float = 0.04, set_once=True):
    """Agent-steps per second of pyrvo (ORCA, C++) on the random fleet's start poses, or None without pyrvo.

    Same density and lanes as :func:`random_fleet`; ``set_once``: each agent's preferred velocity (along
    its lane at ``speed``) is set once and the loop calls only ``do_step`` (pyrvo's fastest use); else it is
    set from Python every step, as a user driving pyrvo from a planner would.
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
    if set_once:
        for i in range(n):
            sim.set_agent_pref_velocity(i, pref[i])
    t0 = time.process_time()  # CPU time, as the kernel's and the NumPy loop's (a shared machine's load cancels)
    for _ in range(K):
        if not set_once:
            for i in range(n):
                sim.set_agent_pref_velocity(i, pref[i])
        sim.do_step()
    return n * K / (time.process_time() - t0)


def peak_memory_mib(n: int, duration: float = 60.0) -> float:
    """Peak resident memory [MiB] of a fresh process that builds and runs a random fleet of n robots."""
    import subprocess
    import sys

    code = (
        "import resource; from toolkit.bench.suite import random_fleet; from toolkit.fleet import simulate; "
        f"r = simulate(random_fleet({n}, duration={duration})); "
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return int(out.stdout.split()[-1]) / 1024.0  # ru_maxrss is in KiB on Linux


def _agreement(a, b) -> float:
    """Largest pose difference [m, rad] between two results of one setup (first and last pose in summary mode)."""
    return float(max(np.max(np.abs(a.x - b.x)), np.max(np.abs(a.y - b.y)), np.max(np.abs(a.theta - b.theta))))


def _same_outcomes(a, b) -> bool:
    return (
        a.status == b.status
        and [c.robots for c in a.collisions] == [c.robots for c in b.collisions]
        and all(abs(c.time - d.time) <= 1e-12 for c, d in zip(a.collisions, b.collisions))
        and a.min_distance_pair == b.min_distance_pair
        and a.finish_time == b.finish_time
        and a.stats["neighbour_rebuilds"] == b.stats["neighbour_rebuilds"]
    )


def fleet_benchmark(
    sizes=(10, 100, 1000, 10000),
    duration: float = 60.0,
    memory_for: int | None = 10000,
    repeat: int = 3,
    pyrvo: bool = True,
):
    """The compiled kernel, the NumPy loop and pyrvo on random coordinated fleets, side by side in one run.

    Parameters
    ----------
    sizes : sequence of int
        Fleet sizes ``n`` (robots of :func:`random_fleet`).
    duration : float
        Simulated time per run [s]; from n = 10 000 on at most 10 s (the NumPy loop would take minutes).
    memory_for : int or None
        The size whose peak resident memory is measured in a fresh process; None for none.
    repeat : int
        Runs per size of the kernel (and of pyrvo, and of the NumPy loop below n = 1000; one run above).
    pyrvo : bool
        Also time pyrvo (ORCA), when it is installed.

    Returns
    -------
    list of dict
        One row per ``n``: robot-steps per second as ``(min, max)`` over the runs, CPU time of the loop, of the
        kernel, the NumPy loop and pyrvo (preferred velocities set once, only ``do_step`` in the loop), their
        ratios, the kernel's real-time factor, ``agreement`` (largest pose difference between the kernel and the
        NumPy loop [m, rad]), ``same_outcomes``, ``peak_memory_MiB`` and ``kernel_load_s`` [s].
    """
    from toolkit.fleet import kernel, simulate

    t0 = time.perf_counter()
    kernel.warm()
    load_s = time.perf_counter() - t0
    simulate(random_fleet(10, duration=1.0), backend="numpy")  # warm imports and caches out of the measurement
    # ... and the summary path's once-per-process work (Theorem 1's hypotheses lambdified and analysed), above the
    # neighbour list's brute-force bound (the grid's compiled rebuild loaded too)
    simulate(random_fleet(70, duration=1.0, record="summary"), backend="kernel")
    rows = []
    for n in sizes:
        dur = duration if n < 10000 else min(duration, 10.0)
        setup = random_fleet(n, duration=dur, record="summary")
        ks, ns, rv = [], [], []
        simulate(setup, backend="kernel")  # untimed: the first run of a size touches fresh pages (10 % at n = 10)
        for q in range(repeat):
            kr = simulate(setup, backend="kernel")
            ks.append(n * kr.stats["steps"] / kr.stats["cpu_seconds"])
            if q == 0 or n < 1000:
                nr = simulate(setup, backend="numpy")
                ns.append(n * nr.stats["steps"] / nr.stats["cpu_seconds"])
            if pyrvo:
                r = pyrvo_rate(n, duration=dur)
                if r is not None:
                    rv.append(r)
        peak = peak_memory_mib(n, duration) if n == memory_for else None
        k_lo, k_hi = min(ks), max(ks)
        rows.append(
            {
                "n": n,
                "duration": dur,
                "steps": kr.stats["steps"],
                "kernel_steps_per_s": (k_lo, k_hi),
                "numpy_steps_per_s": (min(ns), max(ns)),
                "pyrvo_steps_per_s": (min(rv), max(rv)) if rv else None,
                "kernel_vs_pyrvo": (k_lo / max(rv), k_hi / min(rv)) if rv else None,
                "kernel_vs_numpy": (k_lo / max(ns), k_hi / min(ns)),
                "real_time_factor": (k_lo / n * 0.04, k_hi / n * 0.04),
                "agreement": _agreement(kr, nr),
                "same_outcomes": _same_outcomes(kr, nr),
                "collisions": len(kr.collisions),
                "neighbour_rebuilds": kr.stats["neighbour_rebuilds"],
                "peak_memory_MiB": peak,
                "kernel_load_s": load_s,
            }
        )
    return rows


def clothoid_profile_benchmark(sizes=(100, 500, 2000), repeat: int = 5, alpha_max: float = 0.5):
    """Rows on a clothoid-smoothed line-arc-line path where ``alpha_max`` binds (``kappa' v^2 + kappa a``).

    The sweep bounds the coupled angular acceleration conservatively, the NLP and toppra
    impose it exactly (the NLP at both ends of every interval, toppra at the start: collocation),
    so ``T_sweep - T_nlp`` is the sweep's gap and ``T_toppra - T_nlp`` shrinks with the grid.
    """
    from toolkit.paths.chain import smooth_junctions
    from toolkit.paths.profiles import solve_nlp
    from toolkit.paths.profiles.toppra_ref import toppra_profile

    path = smooth_junctions(Path((0.0, 0.0, 0.0), [Line(0.5), Arc(0.2, math.pi / 2), Line(0.5)]), 0.1)
    lim = ProfileLimits(v_max=0.1, omega_max=2.0, k_y=11.0, a_max=0.5, alpha_max=alpha_max)
    rows = []
    for n in sizes:
        g = knot_grid(path, n)
        t_sweep, prof = _best(lambda: sweep(g, lim), repeat)
        solve_nlp(g, lim)  # build once per grid size: what follows is the re-solve
        t_nlp, nlp = _best(lambda: solve_nlp(g, lim), max(2, repeat // 2))
        t_top, (T_top, _, _) = _best(lambda: toppra_profile(g, lim), max(2, repeat // 2))
        rows.append(
            {
                "N": g.n,
                "sweep_s": t_sweep,
                "nlp_resolve_s": t_nlp,
                "toppra_s": t_top,
                "T_sweep": prof.traversal_time,
                "T_nlp": nlp.traversal_time,
                "T_toppra": T_top,
            }
        )
    return rows
