name: 06_hold_beside_lane
description: b drives north and stops for good 0.075 m (D + 5 mm) south of a's lane y = 0; a drives east past it.
  25 Hz, 0.5 mm / 3 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.003, seed: 6}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0.0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [0.0, -0.6, 90.0]
    segments:
    - {line: 0.525}
  profile: {constant: 0.05, a_max: 0.05}
