name: 15_parallel_lanes_T01_lat2
description: Parallel lanes 0.1 m apart, opposite directions, T = 0.1 s, latency 2, 0.5 mm / 2 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.1
duration: 30
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.002, latency: 2, seed: 15}
robots:
- name: a
  path:
    start: [-0.5, 0.0, 0.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [0.5, 0.1, 180.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.05, a_max: 0.05}
