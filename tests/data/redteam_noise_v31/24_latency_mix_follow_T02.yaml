name: 24_latency_mix_follow_T02
description: 10 deg crossing, a first (priorities), b follows through the long zone; a has latency 0, b latency
  3 (per robot), T = 0.2 s, 0.3 mm / 2 mrad. The check bounds latency by the fleet largest (3), so its funnel is
  around a nominal in which a lags 3 samples; the real a (latency 0) drives 3 v T behind that nominal, toward b.
robot: {diameter: 0.07, v_max: 0.1, omega_max: 2.0}
sample_time: 0.2
duration: 50
coordination:
  enabled: true
  method: planned
  gamma: 0.1
  priorities: [a, b]
sensing: {position_bound: 0.0003, heading_bound: 0.002, seed: 24}
robots:
- name: a
  path:
    start: [-1.0, 0.0, 0]
    segments:
    - {line: 2.0}
  profile: {constant: 0.09, a_max: 0.05}
- name: b
  path:
    start: [-0.984808, -0.173648, 10]
    segments:
    - {line: 2.0}
  profile: {constant: 0.09, a_max: 0.05}
  sensing: {latency: 3}
