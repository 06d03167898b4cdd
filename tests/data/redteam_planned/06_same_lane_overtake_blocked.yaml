name: 06_same_lane_overtake_blocked
description: >
  Same lane y = 0, same direction: A (0.03 m/s) starts at x = -0.5 and parks at 0.3; B (0.09 m/s)
  starts behind at -0.9 and must reach 0.9, i.e. pass A's parking place. Overtaking on one lane is
  impossible, so B can only wait behind A: the conflict cannot be planned.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 100
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.5, 0.0, 0.0], segments: [{line: 0.8}]}
    profile: {constant: 0.03, a_max: 0.05}
    start_time: 0.0
    offset: [0.0, 0.0, 0.0]
  - name: B
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.09, a_max: 0.05}
    start_time: 0.0
    offset: [0.0, 0.0, 0.0]
