name: 18_stop_in_crossing
description: >
  A (priority over B) drives east on y = 0 and stops dead at t = 20 s at about (0.025, 0), inside
  the crossing; B drives north on x = 0 and is held outside the crossing for A. A stopped robot
  remains an obstacle: B must wait for good (deadlock), never drive into A.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: [A, B]}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.95, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.0, 0.0, 0.0]
    faults:
      - {at: 20.0, stop: true}
  - name: B
    path: {start: [0.0, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
