name: 15_turns_w15
description: >
  Turns on the spot at omega_ref up to 1.5 rad/s (m_theta = 0.5, alpha_max = 2 rad/s^2): A drives
  0.4 m east, turns 90 deg left on the spot and drives 0.4 m north; B drives 0.4 m west, turns 180
  deg and drives back 0.4 m. Separate areas, no conflict.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.8, -0.5, 0.0], segments: [{line: 0.4}, {turn: {angle: 90}}, {line: 0.4}]}
    profile: {constant: 0.05, a_max: 0.05, m_theta: 0.5, alpha_max: 2.0}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [0.8, 0.5, 180.0], segments: [{line: 0.4}, {turn: {angle: 180}}, {line: 0.4}]}
    profile: {constant: 0.05, a_max: 0.05, m_theta: 0.5, alpha_max: 2.0}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
