name: 20_blind_robot
description: >
  A goes blind (pose measurement frozen) for 3 s from t = 2 s, far from the crossing (x about -0.85
  to -0.7); the crossing with B (north on x = 0.3) comes 20 s later. Blindness voids Theorem 1's
  exact-pose hypothesis for A.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.9, 0.0, 0.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.01, 0.01, 5.0]
    faults:
      - {at: 2.0, blind: 3.0}
  - name: B
    path: {start: [0.3, -0.9, 90.0], segments: [{line: 1.8}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.01, -0.01, -5.0]
