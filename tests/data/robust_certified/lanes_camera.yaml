name: lanes_camera
description: >
  Two robots on parallel lanes 0.1 m apart (centre to centre), planned, started on their references, with
  bounded (or Gaussian, covered at 6 sigma) measurement noise inside the robust certificate's margins: certified
  for the sampled-data loop (issue 35). The adversary of tests/data/redteam_robust.py attacks it.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.04
duration: 30
coordination: {enabled: true, method: planned, gamma: 0.1, priorities: rules}
sensing: {position_noise: 0.0001, heading_noise: 0.001, seed: 2}
robots:
  - name: a
    path: {start: [-0.5, 0.0, 0.0], segments: [{line: 1.0}]}
    profile: {constant: 0.05, a_max: 0.05}
  - name: b
    path: {start: [-0.5, 0.1, 0.0], segments: [{line: 1.0}]}
    profile: {constant: 0.05, a_max: 0.05}
