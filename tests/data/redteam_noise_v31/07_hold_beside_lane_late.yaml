name: 07_hold_beside_lane_late
description: a (slow, 0.03) drives east on y = 0; b arrives first and parks 0.074 m south of the lane (D + 4 mm),
  a passes it. 50 Hz, 0.5 mm / 2 mrad, latency 2.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.02
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.002, latency: 2, seed: 7}
robots:
- name: a
  path:
    start: [-0.6, 0.0, 0.0]
    segments:
    - {line: 1.2}
  profile: {constant: 0.03, a_max: 0.05}
- name: b
  path:
    start: [0.0, -0.3, 90.0]
    segments:
    - {line: 0.226}
  profile: {constant: 0.05, a_max: 0.05}
