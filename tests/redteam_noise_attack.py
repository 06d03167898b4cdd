"""Attack driver of the v31 noise red team: every strategy of tests/redteam_noise_sim.py against one fleet.

Reads only the scenario, the ``cftc check --json`` document (``robust``: the funnel's ``radius_max`` and
``heading_max`` per robot, or the tubes' ``V_bar_max``, ``rho_max``, ``theta_bar_max``) and a noise-free
``cftc simulate`` series (the planned references).  No ``toolkit`` import.
"""

from __future__ import annotations

import importlib.util
import pathlib
import sys

import numpy as np

_spec = importlib.util.spec_from_file_location("rt31_sim", pathlib.Path(__file__).with_name("redteam_noise_sim.py"))
S = importlib.util.module_from_spec(_spec)
sys.modules["rt31_sim"] = S
_spec.loader.exec_module(S)


def tube_ratio(robot, poses, nominal, g, robust, name):
    """Largest excursion ratio per run (B,): > 1 means outside the tube the check reports.

    Funnel: max(|p - p*| / radius_max, |theta - theta*| / heading_max) at the samples; tubes:
    max(V / V_bar_max, |e_xy| / rho_max, |theta_e| / theta_bar_max) of the true error (3), (19).
    """
    if robust.get("certified_by") == "funnel":
        f = robust["funnel"]
        dp = np.linalg.norm(poses[..., :2] - nominal[..., :2], axis=-1) / f["radius_max"][name]
        dt = np.abs(S.wrap(poses[..., 2] - nominal[..., 2])) / f["heading_max"][name]
        return np.maximum(dp, dt).max(axis=-1)
    t = robust["tubes"]
    v, exy, te = S.lyap(poses, robot.ref, g)
    r = np.maximum(v / t["V_bar_max"][name], exy / t["rho_max"][name])
    return np.maximum(r, np.abs(te) / t["theta_bar_max"][name]).max(axis=-1)


def _batch(robot, n, eps_p, eps_t, n_random, seed):
    parts = [S.constant_attacks(robot, eps_p, eps_t), S.square_attacks(robot, eps_p, eps_t)]
    if n_random:
        parts += [S.random_attacks(n, eps_p, eps_t, n_random, seed), S.random_attacks(n, eps_p, eps_t, 8, seed, False)]
    return np.concatenate(parts)


def attack_fleet(scenario, check, series, n_random=16, greedy=True, adjoint=24, seed=0):
    """Attack every robot of a certified fleet.

    Returns
    -------
    dict
        ``ratio`` {robot: worst tube excursion ratio}, ``ratio_noise`` {robot: (N, 3) noise of it},
        ``dist`` {(a, b): smallest centre distance [m] over the attacked runs}, ``dist_noise``
        {(a, b): (noise_a, noise_b)}, ``nominal_dist`` {(a, b): [m]}, ``D`` [m], ``eps`` (eps_p, eps_t, d).
    """
    g, T, eps_p, eps_t, _, D = S.load_scenario(scenario)
    lat = S.robot_latencies(scenario)  # each robot at its own latency, as the loop runs it
    robots = S.load_series(series)
    robust = check["robust"]
    names = list(robots)
    nom, runs = {}, {}
    out = {
        "ratio": {},
        "ratio_noise": {},
        "dist": {},
        "dist_noise": {},
        "nominal_dist": {},
        "D": D,
        "eps": (eps_p, eps_t, max(lat.values())),
    }
    for nm, r in robots.items():
        n, d = r.ref.shape[0], lat[nm]
        p0, f0, _ = S.simulate(r, g, T, d, np.zeros((n, 3)))
        nom[nm] = (p0, f0)
    for nm, r in robots.items():
        n, d = r.ref.shape[0], lat[nm]
        noise = _batch(r, n, eps_p, eps_t, n_random, seed)
        poses, fine, noise = S.simulate(r, g, T, d, noise)
        if greedy:
            pn = nom[nm][0][0]
            objs = []
            if robust.get("certified_by") == "funnel":
                f = robust["funnel"]
                rad, hd = f["radius_max"][nm], f["heading_max"][nm]
                objs.append(lambda m, p: np.linalg.norm(p[..., :2] - pn[m, :2], axis=-1) / rad)
                objs.append(lambda m, p: np.abs(S.wrap(p[..., 2] - pn[m, 2])) / hd)
            else:
                objs.append(lambda m, p: S.lyap(p, r.ref[m], g)[0])
                objs.append(lambda m, p: S.lyap(p, r.ref[m], g)[1])
            for other in names:
                if other == nm:
                    continue
                po = nom[other][0][0]
                k = int(np.argmin(np.linalg.norm(pn[:, :2] - po[: len(pn), :2], axis=-1)))
                u = po[k, :2] - pn[k, :2]
                u = u / (np.linalg.norm(u) or 1.0)
                objs.append(lambda m, p, u=u: (p[..., :2] - pn[m, :2]) @ u)
                objs.append(lambda m, p, po=po: -np.linalg.norm(p[..., :2] - po[min(m, len(po) - 1), :2], axis=-1))
            for ob in objs:
                pol = S.greedy_policy(r, g, T, d, eps_p, eps_t, ob)
                gp, gf, gn = S.simulate(r, g, T, d, np.zeros((1, n, 3)), policy=pol)
                poses, fine, noise = (np.concatenate([a, b]) for a, b in ((poses, gp), (fine, gf), (noise, gn)))
        if adjoint:
            pn = nom[nm][0][0]
            a, b = S.jacobians(r, g, T, d, pn)
            ks = np.unique(np.linspace(n // 20, n - 1, adjoint).astype(int))
            cs = [np.array([np.cos(x), np.sin(x), 0.0]) for x in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
            cs += [np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])]
            seqs = [S.adjoint_attack(a, b, d, K, c, eps_p, eps_t) for K in ks for c in cs]
            for other in names:
                if other != nm:
                    po = nom[other][0][0]
                    m = min(len(pn), len(po))
                    K = int(np.argmin(np.linalg.norm(pn[:m, :2] - po[:m, :2], axis=-1)))
                    u = po[K, :2] - pn[K, :2]
                    u = np.append(u / (np.linalg.norm(u) or 1.0), 0.0)
                    seqs += [S.adjoint_attack(a, b, d, max(K + dk, 1), u, eps_p, eps_t) for dk in (-5, 0, 5)]
            ap, af, an = S.simulate(r, g, T, d, np.array(seqs))
            poses, fine, noise = (np.concatenate([x, y]) for x, y in ((poses, ap), (fine, af), (noise, an)))
        ratio = tube_ratio(r, poses, nom[nm][0][0], g, robust, nm)
        i = int(np.argmax(ratio))
        out["ratio"][nm], out["ratio_noise"][nm] = float(ratio[i]), noise[i]
        runs[nm] = (poses, fine, noise)
    for a_i, a in enumerate(names):
        for b in names[a_i + 1 :]:
            n = min(runs[a][0].shape[1], runs[b][0].shape[1])
            out["nominal_dist"][(a, b)] = float(
                S.min_distance(nom[a][1][:, : n - 1], nom[b][1][:, : n - 1], nom[a][0][:, :n], nom[b][0][:, :n])[0]
            )

            def near(x, y):  # each run of x against y's nominal
                fx, fy = runs[x][1][:, : n - 1, :, :2], nom[y][1][:, : n - 1, :, :2]
                return np.linalg.norm(fx - fy, axis=-1).min(axis=(1, 2))

            ia, ib = np.argsort(near(a, b))[:8], np.argsort(near(b, a))[:8]
            best = (np.inf, None)
            for i in ia:
                for j in ib:
                    dd = S.min_distance(
                        runs[a][1][i : i + 1, : n - 1],
                        runs[b][1][j : j + 1, : n - 1],
                        runs[a][0][i : i + 1, :n],
                        runs[b][0][j : j + 1, :n],
                    )[0]
                    if dd < best[0]:
                        best = (dd, (runs[a][2][i], runs[b][2][j]))
            out["dist"][(a, b)], out["dist_noise"][(a, b)] = float(best[0]), best[1]
    return out
