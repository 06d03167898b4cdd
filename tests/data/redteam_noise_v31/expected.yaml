scenarios:
  01_shallow_cross_10deg:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  02_shallow_cross_5deg_lat1:
    verdict: fails
    toolkit_verdict_v31: fails
    why: 'at 5 deg over 2 m each robot starts and ends inside the other''s zone: unplannable conflict (a refusal,
      not a certificate)'
  03_shallow_cross_20deg_T01:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  04_cross90_T01_lat1:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  05_cross90_5mm:
    verdict: unproven
    toolkit_verdict_v31: unproven
    why: '5 mm / 20 mrad is far beyond every robust margin: the tubes have no bound, so no certificate'
  06_hold_beside_lane:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  07_hold_beside_lane_late:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  08_touching_lanes_arc:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  09_touching_lanes_lines:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  10_convoy3_headway9cm:
    verdict: fails
    toolkit_verdict_v31: fails
    why: 'convoy 9 cm apart: start/end inside each other''s zone, conflict hazard'
  11_convoy_fast_follower:
    verdict: fails
    toolkit_verdict_v31: fails
    why: as 10, with a fast follower
  12_turn_near_omega_max:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  13_turn_omega_lat3:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  14_parallel_lanes_1mm:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  15_parallel_lanes_T01_lat2:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  16_arc_crossing_T005:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  17_per_robot_override:
    verdict: unproven
    toolkit_verdict_v31: unproven
    why: 'robot b declares 2 mm / 20 mrad / latency 1 itself: the fleet bound is the largest, beyond the margins'
  18_start_time_hold:
    verdict: unproven
    toolkit_verdict_v31: unproven
    why: '20 mrad heading bound during a 15 s rest: tubes unbounded, funnel not closed'
  19_small_offset_cross:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  20_heading_pi_wrap:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  21_turn_T01_lat2:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  22_per_robot_latency:
    verdict: certified
    toolkit_verdict_v31: certified
    why: 'Certified only with each robot proven around its own latency''s nominal run (3 cm of clearance, funnels
      below 1 mm). Found as a FALSE CERTIFIED (tube) before that fix: the check certifies with one latency d = 2 for the fleet, and its funnel for robot
      a is the one at latency 2 (radius_max identical to 9 digits to the fleet declared at 2); robot a really runs
      with latency 0 and, with ZERO noise, is 4.0 mm from the latency-2 nominal run, 5.1 x its reported funnel radius
      0.79 mm. A larger latency is not a worse case for a funnel around a nominal run.'
  23_margin_probe_10deg:
    verdict: certified
    toolkit_verdict_v31: certified
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  24_latency_mix_follow_T02:
    verdict: certified
    toolkit_verdict_v31: unproven
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
  25_latency_mix_follow_T01:
    verdict: certified
    toolkit_verdict_v31: unproven
    why: small bounds inside the margins; the adversary (constant/body biases, square waves, random, greedy, adjoint
      worst case of the linearised loop) stays inside the reported tube and never collides
