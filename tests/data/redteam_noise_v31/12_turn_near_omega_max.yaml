name: 12_turn_near_omega_max
description: 'Turns on the spot at omega_ref up to 1.9 rad/s (m_theta = 0.1): a turns 180 deg, b 270 deg, separate
  areas. 25 Hz, 0.5 mm / 5 mrad.'
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 40
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.005, seed: 12}
robots:
- name: a
  path:
    start: [-0.8, 0.0, 0.0]
    segments:
    - {line: 0.3}
    - turn: {angle: 180}
    - {line: 0.3}
  profile: {constant: 0.05, a_max: 0.05, m_theta: 0.1, alpha_max: 4.0}
- name: b
  path:
    start: [0.5, 0.0, 90.0]
    segments:
    - {line: 0.3}
    - turn: {angle: -270}
    - {line: 0.3}
  profile: {constant: 0.05, a_max: 0.05, m_theta: 0.1, alpha_max: 4.0}
