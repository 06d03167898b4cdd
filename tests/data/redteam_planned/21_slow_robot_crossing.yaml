name: 21_slow_robot_crossing
description: >
  A (priority over B, 0.08 m/s east on y = 0) has its actuators deliver a quarter of the commanded
  rates from t = 7 s for 15 s, just before and while it crosses B's lane; B (0.05 m/s north on x =
  0) waits for A. A slowed robot lags its reference by up to ~0.4 m: a plan that releases B on A's
  reference clock sends B into A.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 80
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: [A, B]}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.08, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
    faults:
      - {at: 7.0, slow: 0.25, for: 15.0}
  - name: B
    path: {start: [0.0, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
