name: 09_touching_lanes_lines
description: a east on y = 0; b on a V whose apex is 0.073 m above a's lane at x = 0 (two lines at +-15 deg). 25
  Hz, 0.5 mm / 2 mrad, latency 1.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 70
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.002, latency: 1, seed: 9}
robots:
- name: a
  path:
    start: [-0.8, 0.0, 0.0]
    segments:
    - {line: 1.6}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.579555, 0.228291, -15.0]
    segments:
    - {line: 0.6}
    - turn: {angle: 30}
    - {line: 0.6}
  profile: {constant: 0.05, a_max: 0.05}
