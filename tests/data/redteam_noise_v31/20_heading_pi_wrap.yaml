name: 20_heading_pi_wrap
description: Robots heading west (theta = 180 deg, where a measured heading wraps), parallel lanes 0.1 m apart;
  25 Hz, 0.3 mm / 5 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 30
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0003, heading_bound: 0.005, seed: 20}
robots:
- name: a
  path:
    start: [0.5, 0.0, 180.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [0.5, 0.1, 180.0]
    segments:
    - {line: 1.0}
  profile: {constant: 0.05, a_max: 0.05}
