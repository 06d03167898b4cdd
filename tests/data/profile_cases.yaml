# Awkward profile requests, in the spirit of toppra's suite of nasty cases.
# Each: a path, limits, and either the expected traversal time [s] (closed form) or the error it must raise.
- name: tiny segments between long ones
  path: {start: [0, 0, 0], segments: [{line: 0.5}, {line: 0.0001}, {arc: {radius: 0.3, angle: 0.01}}, {line: 0.5}]}
  limits: {v_max: 0.1, omega_max: 2.0, k_y: 11.0}
  feasible: true
- name: arc so tight the (18c) headroom caps the speed far below v_max
  path: {start: [0, 0, 0], segments: [{arc: {radius: 0.01, angle: 180}}]}
  limits: {v_max: 0.1, omega_max: 2.0, k_y: 11.0, v_start: 0.018018018018018018, v_end: 0.018018018018018018}
  time: 1.7435839227423353   # pi * 0.01 / (2 / (100 + 11))
- name: start exactly at the cap
  path: {start: [0, 0, 0], segments: [{line: 1.0}]}
  limits: {v_max: 0.1, omega_max: 2.0, v_start: 0.1, v_end: 0.1}
  time: 10.0
- name: start a hair above the cap
  path: {start: [0, 0, 0], segments: [{line: 1.0}]}
  limits: {v_max: 0.1, omega_max: 2.0, v_start: 0.1000001}
  error: "v_start = 0.1 m/s exceeds the cap 0.1 m/s"
- name: end speed out of reach with a weak motor
  path: {start: [0, 0, 0], segments: [{line: 0.01}]}
  limits: {v_max: 0.1, omega_max: 2.0, a_max: 0.01, v_end: 0.1}
  error: "v_end = 0.1 m/s cannot be reached at s = 0.01 m"
- name: a full turn on the spot-like circle
  path: {start: [0, 0, 0], segments: [{arc: {radius: 0.05, angle: 360}}]}
  limits: {v_max: 0.1, omega_max: 2.0, k_y: 11.0, m_theta: 0.5}
  feasible: true
- name: right and left turns back to back (curvature jumps by twice 1/R)
  path: {start: [0, 0, 0], segments: [{arc: {radius: 0.2, angle: -90}}, {arc: {radius: 0.2, angle: 90}}]}
  limits: {v_max: 0.1, omega_max: 2.0, k_y: 11.0, a_max: 0.1}
  feasible: true
