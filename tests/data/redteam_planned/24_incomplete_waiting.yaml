name: 24_incomplete_waiting
description: >
  Duration too short: A (priority) drives east on y = 0 from x = -0.9 and is still approaching or
  crossing x = 0 at t = 20 s; B drives north on x = 0 from y = -0.5, reaches its hold point after a
  few seconds and is still waiting for A when the run ends at 20 s. Nothing is blocked for good.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 20
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: [A, B]}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
  - name: B
    path: {start: [0.0, -0.5, 90.0], segments: [{line: 1.4}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
