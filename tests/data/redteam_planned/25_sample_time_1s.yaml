name: 25_sample_time_1s
description: >
  The crossing of 07 at 0.05 m/s sampled at T = 1 s. At rest the x_e loop of (32) is x_e+ = (1 - T
  k_x c_x) x_e = -x_e (k_x c_x = 2 /s): eigenvalue -1, not asymptotically stable.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 1.0
duration: 80
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: E
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: N
    path: {start: [0.0, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
