name: 10_convoy3_headway9cm
description: Three robots on one lane, 0.09 m apart (D + 2 cm), same speed 0.05. 25 Hz, 0.5 mm / 3 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 40
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.003, seed: 10}
robots:
- name: l
  path:
    start: [-0.5, 0.0, 0.0]
    segments:
    - {line: 1.2}
  profile: {constant: 0.05, a_max: 0.05}
- name: m
  path:
    start: [-0.59, 0.0, 0.0]
    segments:
    - {line: 1.2}
  profile: {constant: 0.05, a_max: 0.05}
- name: f
  path:
    start: [-0.68, 0.0, 0.0]
    segments:
    - {line: 1.2}
  profile: {constant: 0.05, a_max: 0.05}
