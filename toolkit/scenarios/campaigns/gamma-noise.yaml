name: gamma-noise
description: >
  The paper's layout (paper-exp2) with the priority penalties on and off, over the penalty threshold
  gamma, with random initial poses around the scenario's offsets. At integration with the fleet-loop
  and coordination branches, add the keys of INTERFACES item 7 to vary:
  sensing.position_noise: [0.0, 0.003, 0.01] and coordination.method: [feedback, planned]
  (feedback against planned coordination under measurement noise). Full size: seeds 200.
scenario: paper-exp2
vary:
  coordination.enabled: [true, false]
  coordination.gamma: [0.05, 0.1, 0.15, 0.2]
seeds: 3
seed: 2009
perturb: {initial_pose: [0.01, 0.01, 5.0]}
metrics: [collisions, min_distance, completed, makespan, rms_error, settle_time, verdict, outcome]
