name: paper-exp2
description: >
  Warehouse-like layout of the paper's Section V with coordination on: four E-puck robots on
  one-way lanes. Robot 1 drives east, turns left and drives north through the crossing at
  (0.7, 0.6); robot 2 drives west along y = 0.6 through the same crossing and turns south;
  robot 4 follows robot 1 on its lane, faster, and stops short of robot 1's end; robot 3
  drives north on its own lane through robot 2's lane and turns west. Different start times and desired speeds, initial poses off the reference,
  controller (32), v_max 0.1 m/s, omega_max 2 rad/s, 25 Hz. Priorities from the paper's rules.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 75
coordination: {enabled: true, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: "1"
    path:
      start: [-0.2, 0.0, 0.0]
      segments:
        - line: 0.6
        - arc: {radius: 0.3, angle: 90}
        - line: 0.9
    profile: {constant: 0.05, a_max: 0.05}
    start_time: 0.0
    offset: [-0.02, 0.03, 10.0]
  - name: "2"
    path:
      start: [1.4, 0.6, 180.0]
      segments:
        - line: 1.2
        - arc: {radius: 0.2, angle: 90}
        - line: 0.15
    profile: {constant: 0.04, a_max: 0.05}
    start_time: 10.0
    offset: [0.02, -0.03, -8.0]
  - name: "3"
    path:
      start: [1.15, -0.3, 90.0]
      segments:
        - line: 1.2
        - arc: {radius: 0.25, angle: 90}
    profile: {optimal: {v_max: 0.03, a_max: 0.05}}
    start_time: 2.0
    offset: [0.03, 0.0, 15.0]
  - name: "4"
    path:
      start: [-0.6, 0.0, 0.0]
      segments:
        - line: 1.0
        - arc: {radius: 0.3, angle: 90}
        - line: 0.5
    profile: {constant: 0.06, a_max: 0.05}
    start_time: 5.0
    offset: [0.0, -0.03, -12.0]
