name: 02_headon_shared_stretch
description: >
  Head-on on a shared stretch of one lane: A drives east along y = 0 from x = -0.9 to 0.9; B comes
  down from the north, joins the lane westward on x in [-0.2, 0.2] and leaves to the south (arcs of
  0.3 m). Both start and end well away from the other's path, so one waits outside the stretch.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 90
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [0.5, 0.7, -90.0], segments: [{line: 0.4}, {arc: {radius: 0.3, angle: -90}}, {line: 0.4}, {arc: {radius: 0.3, angle: 90}}, {line: 0.4}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
