name: gamma-noise
description: >
  Feedback coordination (the paper's priority penalties (29)-(31)) against planned coordination
  (toolkit.planned: clock rates planned on the nominal references) on the paper's layout (paper-exp2),
  over the penalty threshold gamma and the camera's position noise (std per coordinate; the noise
  seed of run k is the replicate's derived seed, so replicate k sees the same noise in every
  combination), with random initial poses around the scenario's offsets. The duration is raised
  from 75 s to 85 s to leave room for the plan's delays (with a fixed hold point the plan held robot 4
  until 76-78 s; behind a moving one it finishes at 55.7 s, with the feedback runs). Built-in size: 2 seeds per combination (48 runs, about 15 s in-process) so that
  `cftc reproduce` stays under a minute; the rates are therefore coarse (a Wilson interval of 0/2 is
  [0, 0.66]). Full size: `seeds: 50` (1200 runs), e.g. `cftc campaign FILE -o DIR --workers 2`.
scenario: paper-exp2
vary:
  coordination.gamma: [0.05, 0.1, 0.15, 0.2]
  coordination.method: [feedback, planned]
  sensing.position_noise: [0.0, 0.003, 0.01]
  duration: [85]
seeds: 2
seed: 2009
perturb: {initial_pose: [0.01, 0.01, 5.0]}
metrics: [collisions, min_distance, completed, makespan, rms_error, settle_time, theorem1, outcome, run_status]
