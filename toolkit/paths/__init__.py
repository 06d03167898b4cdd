"""Paths and velocity profiles: the first stage of the pipeline, geometry to v_des(s).

:mod:`~toolkit.paths.segments` is the one segment protocol (lines, arcs, clothoids, turns on the
spot) with the one pose closed form; :mod:`~toolkit.paths.chain` chains segments by arc length
(pose, curvature, knots, the YAML format); :mod:`~toolkit.paths.trajectory` accepts time-stamped
trajectories; :mod:`~toolkit.paths.profiles` computes the fastest v_des(s) within v_max, omega_max,
Theorem 1's headroom and the acceleration limits (an exact sweep and a CasADi path-domain NLP).
"""
