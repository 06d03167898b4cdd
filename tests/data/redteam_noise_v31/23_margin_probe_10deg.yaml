name: 23_margin_probe_10deg
description: 'The 10 deg crossing of 01 declared at its reported eps_p margin (1 mm with 3 mrad): the margin is
  a certified lower end, so this must be certified and hold.'
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_bound: 0.001, heading_bound: 0.003, seed: 23}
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
