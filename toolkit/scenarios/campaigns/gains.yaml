name: gains
description: >
  Settling time and peak |omega| of the paper's layout (paper-exp2, coordination on) over gains of
  controller (15) with the complement schedules of (32), so (18b) holds by construction and (18c)
  holds while omega_max - |omega_ref| - k_y |v_ref| > 0 (the theorem1 column checks it on the
  coordinated references of every run). Full size: seeds 50 and a finer gain grid.
scenario: paper-exp2
vary:
  controller.k_y: [5, 11, 20]
  controller.c_theta: [0.5, 1.0, 2.0]
seeds: 2
seed: 2009
perturb: {initial_pose: [0.01, 0.01, 5.0]}
metrics: [settle_time, max_abs_omega, rms_error, collisions, completed, theorem1]
