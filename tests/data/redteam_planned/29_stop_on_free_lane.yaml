name: 29_stop_on_free_lane
description: >
  A robot stops dead where it blocks nobody: in the crossing of 07, N stops at t = 5 s at about (0,
  -0.68), far south of the crossing, while E passes and finishes. No deadlock may be reported for E;
  the fault still voids Theorem 1 for N, and N never finishes.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: E
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.06, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: N
    path: {start: [0.0, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.06, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
    faults:
      - {at: 5.0, stop: true}
