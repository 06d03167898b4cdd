name: sample-time
description: >
  One robot under controller (32) tracking a line-arc-line path at 0.05 m/s, then resting at its end,
  sampled at T from 0.04 to 2 s with the inputs held (exact ZOH). Tracking is counted as achieved when
  the reference reached the end and the final position error is below 1 cm. The breakdown is compared
  with the sample-time bound of the exact discrete-time linearisation (toolkit.sampling), which at rest
  is T* = 2 / (k_x c_x) = 1 s. Beyond it the error ends on the period-2 orbit of the rest loop,
  2 x = k_x T tanh(c_x x). settle_time includes the stop at the path's end (about 41 s), where the sampled
  loop's lag exceeds 5 mm from T = 0.4 s on. Full size: seeds 200 and a grid step of 0.02 s.
scenario:
  name: one-robot
  robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
  sample_time: 0.04
  duration: 60
  coordination: {enabled: false}
  robots:
    - name: "1"
      path:
        start: [0.0, 0.0, 0.0]
        segments:
          - line: 1.0
          - arc: {radius: 1.0, angle: 30}
          - line: 0.5
      profile: {constant: 0.05, a_max: 0.05}
      offset: [0.0, 0.02, 5.0]
vary:
  sample_time: [0.04, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8,
                1.9, 2.0]
seeds: 4
seed: 2009
perturb: {initial_pose: [0.01, 0.01, 5.0]}
engine: fleet
metrics: [completed, final_error, rms_error, settle_time, max_abs_v, max_abs_omega]
