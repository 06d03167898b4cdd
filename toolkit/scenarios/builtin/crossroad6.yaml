name: crossroad6
description: >
  Six-robot crossroad at the paper's limits: three one-way horizontal lanes (y = -0.25, 0, 0.25; east, west,
  east) cross three one-way vertical lanes (x = -0.25, 0, 0.25; north, south, north) in a 2 m square, depots
  off the lanes, every robot at 0.08-0.09 m/s (v_max 0.1 m/s), all arriving at the crossing within a few
  seconds. Controller (32), 25 Hz, gamma = 0.1 m, the paper's feedback coordination (set coordination.method:
  planned for the certified mode).
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 90
coordination: {enabled: true, method: feedback, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: E1
    path: {start: [-1.0, -0.25, 0.0], segments: [{line: 2.0}]}
    profile: {constant: 0.09, a_max: 0.05}
    start_time: 0.0
    offset: [-0.02, 0.02, 8.0]
  - name: W2
    path: {start: [1.0, 0.0, 180.0], segments: [{line: 2.0}]}
    profile: {constant: 0.08, a_max: 0.05}
    start_time: 0.5
    offset: [0.02, -0.02, -8.0]
  - name: E3
    path: {start: [-1.0, 0.25, 0.0], segments: [{line: 2.0}]}
    profile: {constant: 0.085, a_max: 0.05}
    start_time: 1.0
    offset: [0.0, -0.03, 10.0]
  - name: N4
    path: {start: [-0.25, -1.0, 90.0], segments: [{line: 2.0}]}
    profile: {constant: 0.09, a_max: 0.05}
    start_time: 0.0
    offset: [0.03, 0.0, -10.0]
  - name: S5
    path: {start: [0.0, 1.0, -90.0], segments: [{line: 2.0}]}
    profile: {constant: 0.08, a_max: 0.05}
    start_time: 0.5
    offset: [-0.02, 0.02, 6.0]
  - name: N6
    path: {start: [0.25, -1.0, 90.0], segments: [{line: 2.0}]}
    profile: {constant: 0.085, a_max: 0.05}
    start_time: 1.0
    offset: [0.02, 0.02, 12.0]
