name: warehouse-turns
description: >
  Theorem 1's case 2 exercised. Three E-puck robots drive to their stations, stop, turn on the spot
  (v_ref = 0, omega_ref ramping at alpha_max = 2 rad/s^2 to omega_max - m_theta = 1 rad/s and back) and
  leave along lanes whose line/arc junctions are smoothed by 0.1 m clothoids, so that omega_ref is
  continuous everywhere. Controller (32), v_max 0.1 m/s, omega_max 2 rad/s, 25 Hz, coordination on,
  initial poses off the reference.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
controller: {law: kostic2009, k_y: 11, k_xy: 20, c_x: 20, c_theta: 0.5, saturation: tanh,
             k_x: complement, k_theta: complement}
sample_time: 0.04
duration: 45
coordination: {enabled: true, gamma: 0.1, priorities: rules}
check: {a_ref_max: 1.0}
robots:
  - name: "1"
    path:
      start: [0.0, 0.0, 0.0]
      segments:
        - line: 0.4
        - turn: {angle: 90}
        - line: 0.3
        - arc: {radius: 0.2, angle: -90}
        - line: 0.4
      smooth: 0.1
    profile: {constant: 0.05, a_max: 0.05, m_theta: 1.0, alpha_max: 2.0}
    start_time: 0.0
    offset: [-0.02, 0.02, 8.0]
  - name: "2"
    path:
      start: [1.6, 0.0, 180.0]
      segments:
        - line: 0.4
        - turn: {angle: -90}
        - line: 0.6
        - arc: {radius: 0.2, angle: 90}
        - line: 0.4
      smooth: 0.1
    profile: {constant: 0.05, a_max: 0.05, m_theta: 1.0, alpha_max: 2.0}
    start_time: 2.0
    offset: [0.02, -0.02, -8.0]
  - name: "3"
    path:
      start: [0.8, 1.4, -90.0]
      segments:
        - line: 0.3
        - turn: {angle: 90}
        - line: 0.2
        - arc: {radius: 0.2, angle: 90}
        - line: 0.2
      smooth: 0.1
    profile: {optimal: {a_max: 0.05, v_max: 0.06, m_theta: 1.0, alpha_max: 2.0}}
    start_time: 4.0
    offset: [0.0, 0.02, 5.0]
