name: 10_cross_unequal_speeds
description: >
  Crossing with unequal speeds: E at 0.04 m/s from x = -0.45 and N at 0.08 m/s (twice as fast) from
  y = -0.9 reach the crossing point (0, 0) within about half a second of each other.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: E
    path: {start: [-0.45, 0.0, 0.0], segments: [{line: 1.3}]}
    profile: {constant: 0.04, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: N
    path: {start: [0.0, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.08, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
