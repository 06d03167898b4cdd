name: 01_headon_one_lane_blocked
description: >
  One lane y = 0 shared head-on over its whole length: A drives east from x = -0.8 to 0.8, B west
  from 0.8 to -0.8. Each robot starts and ends inside the other's path, so no order of the conflict
  zone exists (forward motion only, no passing place): the conflict cannot be planned.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 60
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: A
    path: {start: [-0.8, 0.0, 0.0], segments: [{line: 1.6}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.0, 0.0, 0.0]
  - name: B
    path: {start: [0.8, 0.0, 180.0], segments: [{line: 1.6}]}
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [0.0, 0.0, 0.0]
