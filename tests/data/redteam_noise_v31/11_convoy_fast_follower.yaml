name: 11_convoy_fast_follower
description: 'Convoy 0.09 m apart: slow leader 0.03 m/s, fast follower 0.08 m/s catching up. 50 Hz, 0.5 mm / 2 mrad,
  latency 1.'
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.02
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.002, latency: 1, seed: 11}
robots:
- name: l
  path:
    start: [-0.5, 0.0, 0.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.03, a_max: 0.05}
- name: f
  path:
    start: [-0.59, 0.0, 0.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.08, a_max: 0.05}
