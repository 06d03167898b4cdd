name: 19_small_offset_cross
description: Right-angle crossing with initial offsets of 2 mm / 1 deg; 25 Hz, 0.5 mm / 3 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.003, seed: 19}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0.0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
  offset: [0.002, -0.002, 1.0]
- name: b
  path:
    start: [0.0, -1.0, 90.0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
  offset: [-0.002, 0.002, -1.0]
