name: 22_per_robot_latency
description: Shallow 10 deg crossing; the fleet declares latency 0, robot b alone latency 2 (the check must use
  d = 2); 0.3 mm / 2 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0003, heading_bound: 0.002, seed: 22}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.984808, -0.173648, 10]
    segments:
    - {line: 2.0}
  profile: {constant: 0.05, a_max: 0.05}
  sensing: {latency: 2}
