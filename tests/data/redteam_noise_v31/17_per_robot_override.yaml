name: 17_per_robot_override
description: Right-angle crossing; fleet 0.3 mm / 3 mrad, robot b declares 2 mm / 20 mrad and latency 1 on its own.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0003, heading_bound: 0.003, seed: 17}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0.0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [0.0, -1.0, 90.0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
  sensing: {position_bound: 0.002, heading_bound: 0.02, latency: 1}
