name: 05_cross90_5mm
description: Right-angle crossing, 25 Hz, 5 mm / 20 mrad (beyond every margin so far).
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.005, heading_bound: 0.02, seed: 5}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.0, -1.0, 90]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
