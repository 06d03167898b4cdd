name: 28_feedback_sample_time_1s
description: >
  Feedback mode, one robot, a 1 m line at 0.05 m/s and then at rest, sampled at T = 1 s: the rest
  mode of the x_e loop sits at eigenvalue -1.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 1.0
duration: 60
coordination: {enabled: true, method: feedback, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.5, 0.0, 0.0], segments: [{line: 1.0}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
