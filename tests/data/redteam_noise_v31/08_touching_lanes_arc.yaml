name: 08_touching_lanes_arc
description: a east on y = 0; b on an arc of radius 0.5 m whose nearest point is 0.074 m (D + 4 mm) above a's lane
  at x = 0; both there together. 25 Hz, 0.5 mm / 3 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.003, seed: 8}
robots:
- name: a
  path:
    start: [-0.8, 0.0, 0.0]
    segments:
    - {line: 1.6}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.433013, 0.324, -60.0]
    segments:
    - arc: {radius: 0.5, angle: 120}
  profile: {constant: 0.05, a_max: 0.05}
