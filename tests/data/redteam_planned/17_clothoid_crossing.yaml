name: 17_clothoid_crossing
description: >
  Line/arc lanes smoothed by 0.1 m clothoids crossing once: A east on y = -0.6, left arc (0.3 m) to
  north on x = -0.2; B south from (0.6, 0.9), right arc to west on y = 0.3, right arc to north. They
  cross at (-0.2, 0.3).
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 70
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.9, -0.6, 0.0], segments: [{line: 0.4}, {arc: {radius: 0.3, angle: 90}}, {line: 1.0}], smooth: 0.1}
    profile: {constant: 0.06, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [0.6, 0.9, -90.0], segments: [{line: 0.3}, {arc: {radius: 0.3, angle: -90}}, {line: 0.8}, {arc: {radius: 0.3, angle: -90}}], smooth: 0.1}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
