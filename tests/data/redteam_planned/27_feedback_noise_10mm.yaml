name: 27_feedback_noise_10mm
description: >
  Feedback (paper's) coordination, two robots on parallel lanes 0.6 m apart (never within gamma),
  camera noise 10 mm / 0.05 rad. Noise voids Theorem 1's exact-pose hypothesis.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: feedback, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
sensing: {position_noise: 0.01, heading_noise: 0.05, latency: 0, seed: 7}
robots:
  - name: A
    path: {start: [-0.9, -0.3, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [0.9, 0.3, 180.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
