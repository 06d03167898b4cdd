name: 19_stop_in_crossing_queue
description: >
  As 18, with a queue: A stops dead at t = 20 s in the crossing at about (0.025, 0); B (north on x =
  0 from y = -0.6) waits for A; C follows B on the same lane from y = -0.95 and ends at y = 0.35
  beyond the crossing, so it is held behind B. Deadlock of B and C, no collision.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 80
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: [A, B, C]}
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
    path: {start: [0.0, -0.6, 90.0], segments: [{line: 1.5}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
  - name: C
    path: {start: [0.0, -0.95, 90.0], segments: [{line: 1.3}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
