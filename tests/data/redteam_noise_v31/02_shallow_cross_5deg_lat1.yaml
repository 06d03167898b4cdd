name: 02_shallow_cross_5deg_lat1
description: Lanes crossing at 5 deg; 50 Hz; 0.5 mm / 2 mrad; latency 1.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.02
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.002, latency: 1, seed: 2}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.996195, -0.087156, 5]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
