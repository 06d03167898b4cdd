name: 26_sample_time_05s
description: >
  The crossing of 07 at 0.05 m/s sampled at T = 0.5 s: at rest x_e+ = (1 - 0.5 * 2) x_e = 0
  (deadbeat); on the lines at 0.05 m/s the spectral radius is about 0.84. T* is about 1 s.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.5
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
