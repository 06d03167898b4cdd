name: 30_turn_fast_lines_w15
description: >
  Fast lines and a fast turn in one robot: A drives 0.6 m east at 0.08 m/s, stops, turns 180 deg on
  the spot at up to 1.5 rad/s and drives 0.6 m back at 0.08 m/s; B drives the same pattern on y =
  0.5 with a 90 deg turn. The references never combine v_ref = 0.08 with omega_ref = 1.5 (the turn
  is at v_ref = 0), so the sample-time bound must not be taken at that corner.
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
    profile: {constant: 0.08, a_max: 0.05, m_theta: 0.5, alpha_max: 2.0}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [-0.6, 0.5, 0.0], segments: [{line: 0.6}, {turn: {angle: -90}}, {line: 0.6}]}
    profile: {constant: 0.08, a_max: 0.05, m_theta: 0.5, alpha_max: 2.0}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
