name: 12_start_inside_zone_mutual
description: >
  Both robots start inside the conflict zone, each blocking the other: A at (0, -0.06) heading north
  on x = 0, B at (-0.06, 0) heading east on y = 0 (centres 8.5 cm apart, D = 7 cm). Whichever moves
  first passes 6 cm from the other's centre, less than D: no forward plan exists.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [0.0, -0.06, 90.0], segments: [{line: 0.9}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.0, 0.0, 0.0]
  - name: B
    path: {start: [-0.06, 0.0, 0.0], segments: [{line: 0.9}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.0, 0.0, 0.0]
