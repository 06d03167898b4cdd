name: 18_start_time_hold
description: b starts 15 s late and holds at rest beside a's lane (0.09 m away) before driving away; 25 Hz, 0.5
  mm / 20 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.02, seed: 18}
robots:
- name: a
  path:
    start: [-0.8, 0.0, 0.0]
    segments:
    - {line: 1.6}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [0.0, -0.09, -90.0]
    segments:
    - {line: 0.5}
  profile: {constant: 0.05, a_max: 0.05}
  start_time: 15.0
