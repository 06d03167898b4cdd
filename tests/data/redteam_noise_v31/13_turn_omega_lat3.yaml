name: 13_turn_omega_lat3
description: Turn on the spot at up to 1.5 rad/s next to a passing robot (lane 0.1 m away); 50 Hz, latency 3, 0.5
  mm / 2 mrad.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.02
duration: 50
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.0005, heading_bound: 0.002, latency: 3, seed: 13}
robots:
- name: a
  path:
    start: [-0.4, 0.0, 0.0]
    segments:
    - {line: 0.4}
    - turn: {angle: 90}
    - {line: 0.4}
  profile: {constant: 0.05, a_max: 0.05}
- name: b
  path:
    start: [-0.6, 0.6, 0.0]
    segments:
    - {line: 1.2}
  profile: {constant: 0.05, a_max: 0.05}
