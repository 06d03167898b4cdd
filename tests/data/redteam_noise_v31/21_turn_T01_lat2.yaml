name: 21_turn_T01_lat2
description: 'Turn on the spot (m_theta = 0.3: omega_ref up to 1.7 rad/s) at T = 0.1 s with latency 2, beside a
  robot passing 0.12 m away; 0.5 mm / 2 mrad.'
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.1
duration: 40
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.002, latency: 2, seed: 21}
robots:
- name: a
  path:
    start: [-0.4, 0.0, 0.0]
    segments:
    - {line: 0.4}
    - turn: {angle: 135}
    - {line: 0.3}
  profile: {constant: 0.05, a_max: 0.05, m_theta: 0.3, alpha_max: 4.0}
- name: b
  path:
    start: [-0.6, -0.12, 0.0]
    segments:
    - {line: 1.2}
  profile: {constant: 0.05, a_max: 0.05}
