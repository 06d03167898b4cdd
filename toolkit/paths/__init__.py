"""Paths and velocity profiles: the first stage of the pipeline, geometry to v_des(s).

:mod:`~toolkit.paths.segments` is the one segment protocol (lines, arcs, clothoids, turns on the
spot) with the one pose closed form; :mod:`~toolkit.paths.chain` chains segments by arc length
(pose, curvature, knots, the YAML format); :mod:`~toolkit.paths.trajectory` accepts time-stamped
trajectories; :mod:`~toolkit.paths.profiles` computes the fastest v_des(s) within v_max, omega_max,
Theorem 1's headroom and the acceleration limits (an exact sweep and a CasADi path-domain NLP).
"""

from toolkit.paths.chain import Arc, Clothoid, Line, Path, SegmentTable, Turn, load_path, smooth_junctions
from toolkit.paths.profiles import Profile, ProfileLimits, knot_grid, plan_profile
from toolkit.paths.segments import Segment, segment_from_dict
from toolkit.paths.trajectory import Trajectory, load_trajectory_csv, trajectory_from_poses, trajectory_from_velocities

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
