name: 04_headon_two_pairs_stretches
description: >
  Two head-on pairs on shared stretches: A east on y = 0.4, B joins it westward on x in [-0.2, 0.2]
  from the north and leaves south; C west on y = -0.4, D joins it eastward on x in [-0.2, 0.2] from
  the south and leaves north (arcs of 0.25 m). Every robot starts and ends outside the other's path:
  plannable.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 80
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.9, 0.4, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [0.45, 0.95, -90.0], segments: [{line: 0.3}, {arc: {radius: 0.25, angle: -90}}, {line: 0.4}, {arc: {radius: 0.25, angle: 90}}, {line: 0.1}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
  - name: C
    path: {start: [0.9, -0.4, 180.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: D
    path: {start: [-0.45, -0.95, 90.0], segments: [{line: 0.3}, {arc: {radius: 0.25, angle: -90}}, {line: 0.4}, {arc: {radius: 0.25, angle: 90}}, {line: 0.1}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
