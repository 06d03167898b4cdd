"""Paths and velocity profiles: the first stage of the pipeline, geometry to v_des(s).

:mod:`~toolkit.paths.segments` is the one segment protocol (lines, arcs, clothoids, turns on the
spot) with the one pose closed form; :mod:`~toolkit.paths.chain` chains segments by arc length
(pose, curvature, knots, the YAML format); :mod:`~toolkit.paths.trajectory` accepts time-stamped
trajectories; :mod:`~toolkit.paths.profiles` computes the fastest v_des(s) within v_max, omega_max,
Theorem 1's headroom and the acceleration limits (an exact sweep and a CasADi path-domain NLP).
"""

from toolkit.faces import lazy_exports

__all__ = [
    "Segment",
    "Line",
    "Arc",
    "Clothoid",
    "Turn",
    "Path",
    "SegmentTable",
    "load_path",
    "smooth_junctions",
    "segment_from_dict",
    "Trajectory",
    "trajectory_from_velocities",
    "trajectory_from_poses",
    "load_trajectory_csv",
    "Profile",
    "ProfileLimits",
    "plan_profile",
    "knot_grid",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "Arc": "toolkit.paths.chain",
        "Clothoid": "toolkit.paths.chain",
        "Line": "toolkit.paths.chain",
        "Path": "toolkit.paths.chain",
        "SegmentTable": "toolkit.paths.chain",
        "Turn": "toolkit.paths.chain",
        "load_path": "toolkit.paths.chain",
        "smooth_junctions": "toolkit.paths.chain",
        "Profile": "toolkit.paths.profiles",
        "ProfileLimits": "toolkit.paths.profiles",
        "knot_grid": "toolkit.paths.profiles",
        "plan_profile": "toolkit.paths.profiles",
        "Segment": "toolkit.paths.segments",
        "segment_from_dict": "toolkit.paths.segments",
        "Trajectory": "toolkit.paths.trajectory",
        "load_trajectory_csv": "toolkit.paths.trajectory",
        "trajectory_from_poses": "toolkit.paths.trajectory",
        "trajectory_from_velocities": "toolkit.paths.trajectory",
    },
)
