name: 09_cross6
description: >
  Crossroad of six (the built-in crossroad6 layout in planned mode, shortened to 1.8 m lanes): three
  horizontal lanes (y = -0.25, 0, 0.25; east, west, east) cross three vertical lanes (x = -0.25, 0,
  0.25; north, south, north), 0.08-0.09 m/s, start times 0-1 s.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 120
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: E1
    path: {start: [-0.9, -0.25, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.09, a_max: 0.05}
    start_time: 0.0
    offset: [-0.02, 0.02, 8.0]
  - name: W2
    path: {start: [0.9, 0.0, 180.0], segments: [{line: 1.8}]}
    profile: {constant: 0.08, a_max: 0.05}
    start_time: 0.5
    offset: [0.02, -0.02, -8.0]
  - name: E3
    path: {start: [-0.9, 0.25, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.085, a_max: 0.05}
    start_time: 1.0
    offset: [0.0, -0.03, 10.0]
  - name: N4
    path: {start: [-0.25, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.09, a_max: 0.05}
    start_time: 0.0
    offset: [0.03, 0.0, -10.0]
  - name: S5
    path: {start: [0.0, 0.9, -90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.08, a_max: 0.05}
    start_time: 0.5
    offset: [-0.02, 0.02, 6.0]
  - name: N6
    path: {start: [0.25, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.085, a_max: 0.05}
    start_time: 1.0
    offset: [0.02, 0.02, 12.0]
