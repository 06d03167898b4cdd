name: 16_turn_crossing_w15
description: >
  A planned crossing with a turn on the spot at 1.5 rad/s: A drives east on y = 0.3, turns 90 deg
  right on the spot at (-0.3, 0.3) (outside the crossing) and drives south across B's lane y = 0; B
  drives east on y = 0.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.9, 0.3, 0.0], segments: [{line: 0.6}, {turn: {angle: -90}}, {line: 0.9}]}
    profile: {constant: 0.05, a_max: 0.05, m_theta: 0.5, alpha_max: 2.0}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
