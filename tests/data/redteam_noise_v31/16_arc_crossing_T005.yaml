name: 16_arc_crossing_T005
description: An arc lane (r 0.4 m, 90 deg) crossing a line at a shallow angle; T = 0.05 s; 1 mm / 10 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.05
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.001, heading_bound: 0.01, seed: 16}
robots:
- name: a
  path:
    start: [-0.8, 0.0, 0.0]
    segments:
    - {line: 1.6}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.4, -0.1, 0.0]
    segments:
    - arc: {radius: 0.4, angle: 90}
  profile: {constant: 0.05, a_max: 0.05}
