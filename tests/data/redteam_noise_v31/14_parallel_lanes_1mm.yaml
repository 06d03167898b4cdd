name: 14_parallel_lanes_1mm
description: Parallel lanes 0.1 m apart, 25 Hz, 1 mm / 5 mrad (lanes_bounded at 0.7 mm / 5 mrad is certified).
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 30
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.001, heading_bound: 0.005, seed: 14}
robots:
- name: a
  path:
    start: [-0.5, 0.0, 0.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.5, 0.1, 0.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.05, a_max: 0.05}
