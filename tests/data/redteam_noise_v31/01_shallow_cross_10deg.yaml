name: 01_shallow_cross_10deg
description: Two 2 m lanes crossing at 10 deg at the origin, arriving together; 25 Hz; 0.5 mm / 3 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.003, seed: 1}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.984808, -0.173648, 10]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
