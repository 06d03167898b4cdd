name: 31_turn_fastest_lines_w15
description: >
  As 30 at 0.09 m/s on the lines (T* of a 0.09 m/s line alone is about 0.55 s) with 180 and 90 deg
  turns on the spot at up to 1.5 rad/s. The pair (v_ref = 0.09, omega_ref = 1.5) would give k_theta
  = 2 - 1.5 - 0.99 < 0 but no reference visits it.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.6, -0.4, 0.0], segments: [{line: 0.6}, {turn: {angle: 180}}, {line: 0.6}]}
    profile: {constant: 0.09, a_max: 0.05, m_theta: 0.5, alpha_max: 2.0}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [-0.6, 0.5, 0.0], segments: [{line: 0.6}, {turn: {angle: -90}}, {line: 0.6}]}
    profile: {constant: 0.09, a_max: 0.05, m_theta: 0.5, alpha_max: 2.0}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
