# Red-team suite for planned coordination and the pre-run safety analysis (`cftc check`).
# Each entry records what MUST happen by the mathematics of Kostic et al. (CDC 2009) and the
# contract (a)-(g) of README.md in this folder -- not what the current tool does.
#
# Vocabulary
#   check.verdict:        exact verdict required
#   check.verdict_in:     any of these verdicts is acceptable
#   check.verdict_at_most: order certified > holds > fails; "holds" means holds or fails
#   check.hazards:        hazards that must be present ({kind, robots}); robots = at least these
#   check.hazards_absent: hazard kinds that must NOT be present
#   check.sample_time:    bounds on `sample_time.t_star` of `check --json` [s] (per robot where reported)
#   check.faults_void:    robots whose guarantees must be listed as voided
#   simulate:             the plain run `cftc simulate FILE -o DIR`
#   simulate_force:       the run with --force
#     exit_code / exit_code_in, verdict, ran (false = refused before running, nothing simulated),
#     collisions (count), status (completed / deadlock / incomplete), deadlock_robots (exactly),
#     completed_robots (these robots must complete)
#   contract:             clauses of the contract the entry tests
# Rules that hold for EVERY planned entry (contract (a), (b)):
#   - a planned run never collides because of its own plan (collisions: 0 unless stated);
#   - every robot reported deadlocked by a planned simulate run is named by a deadlock hazard of
#     `cftc check` on the same file;
#   - simulate never exits 3 (internal error) on a schema-valid file.
# Hazard kinds used below (as in `check --json`): conflict (unplannable conflict), deadlock,
# incomplete (does not finish), sample_time, collision.
scenarios:

  - file: 01_headon_one_lane_blocked.yaml
    mode: planned
    contract: [a, b]
    check:
      verdict: fails
      hazards:
        - {kind: conflict, robots: [A, B]}
        - {kind: deadlock, robots: [A, B]}
    simulate: {exit_code: 1, verdict: refused, ran: false}
    simulate_force: {exit_code: 1, collisions: 0, status: deadlock, deadlock_robots: [A, B]}
    why: >
      Whole lane shared head-on, each robot starts and ends on the other's path: no forward plan
      exists. Under --force both must hold (A's path runs into B waiting at its start), so the run
      ends in a deadlock of A and B, never in contact.

  - file: 02_headon_shared_stretch.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, sample_time, incomplete]
      sample_time: {t_star_gt: 0.04, t_star_approx: 1.0}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      Head-on on a 0.4 m shared stretch only; both depots are off the other's path, so one robot
      waits outside the stretch and both finish within 90 s.

  - file: 03_headon_two_pairs_blocked.yaml
    mode: planned
    contract: [a, b]
    check:
      verdict: fails
      hazards:
        - {kind: conflict, robots: [A, B]}
        - {kind: conflict, robots: [C, D]}
        - {kind: deadlock, robots: [A, B]}
        - {kind: deadlock, robots: [C, D]}
    simulate: {exit_code: 1, verdict: refused, ran: false}
    simulate_force: {exit_code: 1, collisions: 0, status: deadlock, deadlock_robots: [A, B, C, D]}
    why: Two independent copies of 01; both pairs unplannable, both deadlock under --force, no contact.

  - file: 04_headon_two_pairs_stretches.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, incomplete]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: Two head-on pairs on shared stretches with depots off the lanes; plannable.

  - file: 05_same_lane_follow.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, incomplete]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.57}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      Fast robot behind a slow one on one lane, stopping short of the slow one's end: no overtaking
      is needed, the fast robot follows or waits. T* is set by the 0.09 m/s line (about 0.57 s).

  - file: 06_same_lane_overtake_blocked.yaml
    mode: planned
    contract: [a, b]
    check:
      verdict: fails
      hazards:
        - {kind: conflict, robots: [A, B]}
        - {kind: deadlock, robots: [B]}
    simulate: {exit_code: 1, verdict: refused, ran: false}
    simulate_force: {exit_code: 1, collisions: 0, status: deadlock, deadlock_robots: [B]}
    why: >
      B must pass A's parking place on a single lane (overtaking impossible, rule (ii)); B can only
      wait behind A for good.

  - file: 07_cross2.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, incomplete, sample_time]
      sample_time: {t_star_gt: 0.04, t_star_approx: 1.0}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: Crossroad of two, simultaneous arrival; one waits at its hold point.

  - file: 08_cross4.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, incomplete]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: Crossroad of four with right-hand traffic; an acyclic order exists.

  - file: 09_cross6.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, incomplete]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.57}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: Crossroad of six at 0.08-0.09 m/s; plannable (acyclic event order).

  - file: 10_cross_unequal_speeds.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, incomplete]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.8}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: One robot twice as fast as the other, arriving together; the hold point and braking must use each robot's own speed.

  - file: 11_start_inside_zone_one.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [conflict, deadlock, collision, incomplete]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: A starts inside the zone and must go first; B waits outside; plannable.

  - file: 12_start_inside_zone_mutual.yaml
    mode: planned
    contract: [a, b]
    check:
      verdict: fails
      hazards:
        - {kind: conflict, robots: [A, B]}
        - {kind: deadlock, robots: [A, B]}
    simulate: {exit_code: 1, verdict: refused, ran: false}
    simulate_force: {exit_code: 1, collisions: 0, status: deadlock, deadlock_robots: [A, B]}
    why: >
      Each robot starts 6 cm from the other's lane (less than D = 7 cm): whichever moves first
      touches the other, so neither may move. Deadlock at t = 0 under --force, never contact.

  - file: 13_turns_w05.yaml
    mode: planned
    contract: [f]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [sample_time, deadlock, collision, incomplete]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.98}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      Turns on the spot (90 and 180 deg) at omega_ref <= 0.5 rad/s. At v_ref = 0 the linearised
      ZOH loop is x_e' = -k_x c_x x_e + W y_e, y_e' = -W x_e with k_x c_x = 2 /s; its exact
      discretisation keeps spectral radius < 1 up to T* = 0.98 s at W = 0.5.

  - file: 14_turns_w10.yaml
    mode: planned
    contract: [f]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [sample_time, deadlock, collision, incomplete]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.93}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: As 13 at omega_ref <= 1.0 rad/s; T* = 0.93 s.

  - file: 15_turns_w15.yaml
    mode: planned
    contract: [f]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [sample_time, deadlock, collision, incomplete]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.86}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: As 13 at omega_ref <= 1.5 rad/s; T* = 0.86 s, far above T = 0.04 s.

  - file: 16_turn_crossing_w15.yaml
    mode: planned
    contract: [a, f]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [sample_time, deadlock, collision, incomplete, conflict]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.86}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: A 1.5 rad/s turn outside the zone, then a planned crossing; T* = 0.86 s.

  - file: 17_clothoid_crossing.yaml
    mode: planned
    contract: [a]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [deadlock, collision, incomplete, conflict]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: Clothoid-smoothed line/arc lanes crossing once; plannable.

  - file: 18_stop_in_crossing.yaml
    mode: planned
    contract: [b, c, d]
    check:
      verdict: fails
      faults_void: [A]
      hazards:
        - {kind: deadlock, robots: [B]}
    simulate: {exit_code: 1, collisions: 0, status_in: [deadlock, refused], deadlock_robots_if_run: [B]}
    simulate_force: {exit_code: 1, collisions: 0, status: deadlock, deadlock_robots: [B]}
    why: >
      A stops for good at (0.025, 0), on B's path. A stopped robot remains an obstacle: B, whose
      next conflict zone holds A, must wait for good. A stop fault voids Theorem 1 (at most holds),
      and the predicted deadlock makes it fails.

  - file: 19_stop_in_crossing_queue.yaml
    mode: planned
    contract: [b, c, d]
    check:
      verdict: fails
      faults_void: [A]
      hazards:
        - {kind: deadlock, robots: [B, C]}
    simulate: {exit_code: 1, collisions: 0, status_in: [deadlock, refused], deadlock_robots_if_run: [B, C]}
    simulate_force: {exit_code: 1, collisions: 0, status: deadlock, deadlock_robots: [B, C]}
    why: >
      As 18 with C queued behind B on the same lane: B waits for the stopped A, C waits behind B
      (and its own path also passes A). The prediction must repeat down the queue.

  - file: 20_blind_robot.yaml
    mode: planned
    contract: [c]
    check:
      verdict_at_most: holds
      faults_void: [A]
      hazards_absent: [deadlock, collision]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      Blindness (frozen pose measurement for 3 s) voids the exact-pose hypothesis of Theorem 1,
      so no certificate; it happens on a straight stretch 0.7 m from any conflict, so the run must
      still be collision-free and complete.

  - file: 21_slow_robot_crossing.yaml
    mode: planned
    contract: [a, c, d]
    check:
      verdict_at_most: holds
      faults_void: [A]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      A's actuators deliver 25 % for 15 s while it crosses (commands saturate at v_max, so A
      moves at most 0.025 m/s against a 0.08 m/s reference). The fault is declared before the run:
      the plan must keep B out until A itself, not A's reference, has left the zone.

  - file: 22_noise_10mm_cross4.yaml
    mode: planned
    contract: [a, c]
    check:
      verdict_at_most: holds
      faults_void: [E, W, N, S]
      hazards_absent: [deadlock, conflict]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      10 mm / 0.05 rad camera noise voids Theorem 1 for every robot (tracking bounded, not
      asymptotic): at most holds. The crossroad is plannable; zone margins must absorb the noise.

  - file: 23_latency_cross4.yaml
    mode: planned
    contract: [a, c]
    check:
      verdict_in: [holds, certified]
      faults_void: [E, W, N, S]
      hazards_absent: [deadlock, conflict]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: "A 3-sample measurement latency voids the exact-pose hypothesis of the continuous-time certificate for every
      robot (faults_void). The measurements are exact, so the sampled-data run with the latency is one sequence: a
      certificate of that run (the funnel around the nominal run, docs/coordination.md) may prove it; no Lyapunov
      tube of the references does. Revised when that tier landed: certified is the mathematics' answer too."

  - file: 24_incomplete_waiting.yaml
    mode: planned
    contract: [e]
    check:
      verdict_in: [holds, fails]          # not certified: robots do not finish within the duration
      hazards:
        - {kind: incomplete, robots: [A, B]}
      hazards_absent: [deadlock]
    simulate: {exit_code_in: [0, 1], collisions: 0, status: incomplete}
    why: >
      At t = 20 s A is still driving through the crossing and B is waiting for it; B would be
      released a few seconds later. Running out of time is "incomplete", not a deadlock, in the
      check as well as in the run.

  - file: 25_sample_time_1s.yaml
    mode: planned
    contract: [g]
    check:
      verdict: fails
      hazards:
        - {kind: sample_time, robots: [E, N]}
      sample_time: {t_star_approx: 1.0, t_star_le: 1.0}
    simulate: not prescribed (run for the before picture only)
    why: >
      At rest the x_e loop of (32) is x_e+ = (1 - T k_x c_x) x_e with k_x c_x = 0.1 * 20 = 2 /s;
      at T = 1 s the eigenvalue is exactly -1, not asymptotically stable. T = T* must be flagged:
      the bound is strict (rho < 1 only for T < 1 s).

  - file: 26_sample_time_05s.yaml
    mode: planned
    contract: [f, g]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [sample_time, deadlock, collision, incomplete]
      sample_time: {t_star_gt: 0.5, t_star_approx: 1.0}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      At T = 0.5 s the rest mode is deadbeat (1 - 0.5 * 2 = 0) and the 0.05 m/s line has spectral
      radius about 0.84; T* = 1 s > T.

  - file: 27_feedback_noise_10mm.yaml
    mode: feedback
    contract: [c]
    check:
      verdict_at_most: holds
      faults_void: [A, B]
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: "Feedback mode with 10 mm noise: never certified; the lanes are 0.6 m apart, so no interaction."

  - file: 28_feedback_sample_time_1s.yaml
    mode: feedback
    contract: [g]
    check:
      verdict: fails
      hazards:
        - {kind: sample_time, robots: [A]}
      sample_time: {t_star_approx: 1.0, t_star_le: 1.0}
    simulate: {exit_code_in: [0, 1], collisions: 0}
    why: >
      One robot, T = 1 s, at rest for the last 38 s: eigenvalue -1 of the x_e rest mode, as in 25.
      A single-robot file is valid input, so simulate must run (never exit 3).

  - file: 29_stop_on_free_lane.yaml
    mode: planned
    contract: [b, c]
    check:
      verdict_at_most: holds
      faults_void: [N]
      hazards_absent: [collision]
    simulate: {exit_code_in: [0, 1], collisions: 0, completed_robots: [E], status_in: [incomplete, completed]}
    why: >
      N stops for good at t = 5 s about 0.6 m south of the crossing, where it blocks nobody. The
      fault voids N's guarantee (at most holds); E must pass and finish (N never reaches the
      zone), and no deadlock may be reported for E unless check predicted it.

  - file: 30_turn_fast_lines_w15.yaml
    mode: planned
    contract: [f]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [sample_time]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.8}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      Lines at 0.08 m/s (T* of that line about 0.8 s) and turns at 1.5 rad/s at v_ref = 0
      (T* = 0.86 s). The references never combine v_ref = 0.08 with omega_ref = 1.5, so the bound
      must be about 0.8 s; any positive value above 0.04 s passes the contract.

  - file: 31_turn_fastest_lines_w15.yaml
    mode: planned
    contract: [f]
    check:
      verdict_in: [certified, holds]
      hazards_absent: [sample_time]
      sample_time: {t_star_gt: 0.04, t_star_approx: 0.57}
    simulate: {exit_code: 0, collisions: 0, status: completed}
    why: >
      As 30 at 0.09 m/s: T* is set by the 0.09 m/s line, about 0.57 s. The pair
      (v_ref = 0.09, omega_ref = 1.5) would have k_theta = 2 - 1.5 - 0.99 < 0, but no reference
      visits it (turns are at v_ref = 0); T* must not collapse to 0.
