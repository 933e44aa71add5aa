# Tree tests of trees/pour.xml without the simulator (`hoi-bt test trees/pour.test.yaml`):
# the skills are stand-ins (each DMP motion RUNNING for one tick, then SUCCESS, or done at
# once where `running: 0`; the straight back-off after a release and the gripper succeed at
# once) and the predictions are given per step,
# 100 ms apart. Whether the bottle is held is the robot's state (`Holding`): here a root
# entry `holding`, which the grasp sets and the releases clear.
#
# Predictions used below (human 1, cup#2; τ in s):
#   near3: next_to at τ = 3 (anticipated), 0.8      near0: next_to at τ = 0 (detected), 0.8
#   hold:  hold at τ = 0 (detected), 0.9            far3: next_to at τ = 3, 0.1
cases:
  - name: anticipation_grabs_the_bottle_and_a_detected_hold_pours_once
    file: pour.xml
    substitute: &motions_take_a_tick
      "**/grasp": { Script: { code: "@holding := true" } }
      "**/let_go": { Script: { code: "@holding := false" } }
      "**/release_bottle": { Script: { code: "@holding := false" } }
      Gripper: AlwaysSuccess
      Holding: { TestCondition: { value: "{@holding}" } }
      DmpSkill: { TestAction: { running: 1, result: SUCCESS } }
      ImpedanceMove: { TestAction: { running: 0, result: SUCCESS } }
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { horizon: 3, threshold: 0.5, serve_forever: 0, poured: 0, served: "", served_count: 0 }
        expect_absent: [holding]
      - &near3
        advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 0 }
      - *near3
      - *near3
      # 0.3 s of anticipation (the dwell): the approach branch starts.
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
        expect_absent: [holding]
      - advance_ms: 100
        expect_blackboard: { holding: 1 }
        expect_counters: { pour_starts: 0 }
      # An anticipated hold does not pour: pouring waits for a detected one.
      - &anticipated_hold
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 3, confidence: 0.9 }
        expect_counters: { move_to_cup_starts: 0 }
      - *anticipated_hold
      - *anticipated_hold
      - *anticipated_hold
      - &hold
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { move_to_cup_starts: 0 }
      - *hold
      - *hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { move_to_cup_starts: 1, pour_starts: 0 }
        expect_blackboard: { cup: "cup#2" }
      - advance_ms: 100
        expect_counters: { pour_starts: 1 }
      # The tilt reached its pose and held it (the pour skill's SUCCESS, its 2 s hold
      # included): only then is the cup served; the bottle tilts back, goes back, the arm home.
      - advance_ms: 100
        expect_counters: { pour_ticks: 2, tilt_back_starts: 1 }
        expect_blackboard: { poured: 1, served_count: 0, attempts: 1 }
      - advance_ms: 100
        expect_counters: { return_bottle_starts: 1 }
        expect_blackboard: { served: "cup#2", served_count: 1 }
      - advance_ms: 100
        expect_counters: { go_home_starts: 1 }
        expect_blackboard: { holding: 0 }
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_status: RUNNING
        expect_counters: { go_home_ticks: 2 }
      # Served (poured, bottle back, arm home): the tree ends with SUCCESS, one pour only.
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_status: SUCCESS
        expect_blackboard: { poured: 1, holding: 0, served: "cup#2", failed: "" }
        expect_counters: { pour_starts: 1, grab_bottle_starts: 1, put_back_starts: 0 }

  - name: with_horizon_zero_only_a_detected_next_to_grabs
    file: pour.xml
    substitute: *motions_take_a_tick
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0", horizon: 0 }
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { horizon: 0 }
      - &near3_only
        advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.95 } ]
        expect_counters: { grab_bottle_starts: 0 }
      - *near3_only
      - *near3_only
      - *near3_only
      - *near3_only
      - &near0
        advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 0, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 0 }
      - *near0
      - *near0
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 0, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }

  - name: a_threshold_from_the_blackboard_is_used
    file: pour.xml
    substitute: *motions_take_a_tick
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0", threshold: 0.85 }
    ticks:
      - expect_blackboard: { threshold: 0.85, horizon: 3 }
      - *near3
      - *near3
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 0 }

  - name: a_withdrawn_approach_puts_the_bottle_back_and_goes_home
    file: pour.xml
    substitute: *motions_take_a_tick
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
      - advance_ms: 100
        expect_blackboard: { holding: 1 }
      # The human turns away: anticipation below the threshold for 1 s (the dwell).
      - &far3
        advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.1 } ]
        expect_counters: { put_back_starts: 0 }
      - *far3
      - *far3
      - *far3
      - *far3
      - *far3
      - *far3
      - *far3
      - *far3
      - *far3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.1 } ]
        expect_counters: { put_back_starts: 1 }
      - advance_ms: 100
        expect_counters: { back_home_starts: 1 }
      - advance_ms: 100
        expect_blackboard: { holding: 0, poured: 0 }
        expect_counters: { pour_starts: 0 }
        expect_status: RUNNING

  - name: a_stale_hold_never_starts_the_pour
    file: pour.xml
    substitute: *motions_take_a_tick
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
      - advance_ms: 100
        expect_blackboard: { holding: 1 }
      # One detected hold, then the source goes quiet: after max_age (0.5 s) it is no evidence.
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 } ]
        expect_counters: { move_to_cup_starts: 0 }
      - { advance_ms: 600, expect_counters: { move_to_cup_starts: 0 } }
      - { advance_ms: 200, expect_counters: { move_to_cup_starts: 0 } }
      - { advance_ms: 200, expect_counters: { move_to_cup_starts: 0 } }
      - advance_ms: 200
        expect_status: RUNNING
        expect_counters: { move_to_cup_starts: 0, pour_starts: 0, put_back_starts: 0 }

  # The person puts the cup back while the bottle is brought to it: the tilt never starts
  # (only a cup that is held and stays held is poured into), the bottle goes back, and it is no
  # failed attempt: nothing is served or given up on, and the tree does not end.
  - name: a_cup_put_down_before_the_tilt_is_not_poured_into
    file: pour.xml
    substitute: *motions_take_a_tick
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
      - advance_ms: 100
        expect_blackboard: { holding: 1 }
      - *hold
      - *hold
      - *hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { move_to_cup_starts: 1, pour_starts: 0 }
        expect_blackboard: { cup: "cup#2", attempts: 1 }
      # The bottle stands beside the cup, but the cup is no longer held: the robot looks
      # again for 1 s (4 looks, 0.25 s apart), then gives up on this pour.
      - &put_down
        advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 0, confidence: 0.9 } ]
        expect_counters: { pour_starts: 0, return_bottle_starts: 0 }
      - { advance_ms: 250, expect_counters: { pour_starts: 0, return_bottle_starts: 0 } }
      - { advance_ms: 250, expect_counters: { pour_starts: 0, return_bottle_starts: 0 } }
      - { advance_ms: 250, expect_counters: { pour_starts: 0, return_bottle_starts: 0 } }
      - advance_ms: 250
        expect_counters: { pour_starts: 0, return_bottle_starts: 1 }
        expect_blackboard: { attempts: 0, served_count: 0, failed_count: 0, pour_failure: "the cup was put down or moved" }
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 0, confidence: 0.9 } ]
        expect_counters: { pour_starts: 0, go_home_starts: 1 }
        expect_blackboard: { holding: 0 }
      - &gone
        advance_ms: 100
        predictions: []
        expect_status: RUNNING
        expect_counters: { pour_starts: 0, tilt_back_starts: 0 }
        expect_blackboard: { served: "", failed: "", poured: 0 }
      - *gone
      - *gone
      - *gone

  # A perception source misses the hold for a moment when the bottle arrives: the robot looks
  # again 0.25 s later, sees the cup still held, and pours.
  - name: a_moment_without_the_hold_does_not_stop_the_pour
    file: pour.xml
    substitute: *motions_take_a_tick
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
      - advance_ms: 100
        expect_blackboard: { holding: 1 }
      - *hold
      - *hold
      - *hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { move_to_cup_starts: 1, pour_starts: 0 }
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.3 }
        expect_counters: { pour_starts: 0, return_bottle_starts: 0 }
      - advance_ms: 250
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { pour_starts: 1, return_bottle_starts: 0 }
      - advance_ms: 100
        expect_counters: { tilt_back_starts: 1 }
        expect_blackboard: { poured: 1, attempts: 1 }

  # Two people hold cups at the same time: both are served, one pour each, in the order their
  # holds were detected (human 2's hold of cup#3 began first, though human 1's is more
  # confident); a served cup is never poured into again, even when held again later.
  - name: two_holds_at_once_are_served_in_hold_order_one_pour_each
    file: pour.xml
    substitute: &motions_at_once
      "**/grasp": { Script: { code: "@holding := true" } }
      "**/let_go": { Script: { code: "@holding := false" } }
      "**/release_bottle": { Script: { code: "@holding := false" } }
      Gripper: AlwaysSuccess
      Holding: { TestCondition: { value: "{@holding}" } }
      DmpSkill: { TestAction: { running: 0, result: SUCCESS } }
      ImpedanceMove: { TestAction: { running: 0, result: SUCCESS } }
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0", serve_forever: true }
    ticks:
      - expect_status: RUNNING
      - &both_near
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
        expect_status: RUNNING
      - *both_near
      - *both_near
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
        expect_counters: { grab_bottle_starts: 1 }
        expect_blackboard: { holding: 1 }
      # Human 2 takes hold of cup#3; 0.1 s later human 1 of cup#2, more confidently.
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_counters: { pour_starts: 0 }
      - &both_hold
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
      - *both_hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_counters: { pour_starts: 1, return_bottle_starts: 1 }
        expect_blackboard: { cup: "cup#3", served: "cup#3", served_count: 1, holding: 0 }
      # Nobody left: the robot takes the bottle again for the next held, unserved cup.
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_counters: { grab_bottle_starts: 2, pour_starts: 1 }
        expect_blackboard: { holding: 1 }
      - *both_hold
      - *both_hold
      - *both_hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
        expect_counters: { pour_starts: 2, grab_bottle_starts: 2 }
        expect_blackboard: { cup: "cup#2", served: "cup#3;cup#2", served_count: 2, holding: 0 }
      # Both still hold their served cups: no third grab, no third pour.
      - &both_hold_served
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
        expect_counters: { pour_starts: 2, grab_bottle_starts: 2 }
      - *both_hold_served
      - *both_hold_served
      - *both_hold_served
      - *both_hold_served
      # Human 1's hold of cup#2 is missed for a moment (under the 2 s a put-down takes to
      # count, `forget_put_down_cups`): it stays served, no third pour.
      - { advance_ms: 1000, predictions: [], expect_status: RUNNING }
      - *both_hold_served
      - *both_hold_served
      - *both_hold_served
      - *both_hold_served
      - *both_hold_served
      # Human 2 puts cup#3 down and steps back (still in view: the pair is reported, not
      # held). Once nobody has held it for 2 s it is a new request: human 3 takes it and is
      # served with a third pour (a stream of guests).
      - &only_cup2_held
        advance_ms: 400
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.05 }
        expect_counters: { pour_starts: 2, grab_bottle_starts: 2 }
      - *only_cup2_held
      - *only_cup2_held
      - *only_cup2_held
      - *only_cup2_held
      - advance_ms: 400
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.05 }
        expect_blackboard: { handled: "cup#2", served: "cup#3;cup#2" }
      - &human3_takes_cup3
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 3, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 3, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_status: RUNNING
      - *human3_takes_cup3
      - *human3_takes_cup3
      - *human3_takes_cup3
      - *human3_takes_cup3
      - *human3_takes_cup3
      - *human3_takes_cup3
      - *human3_takes_cup3
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 3, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 3, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { pour_starts: 3, grab_bottle_starts: 3 }
        expect_blackboard: { cup: "cup#3", handled: "cup#2;cup#3", served: "cup#3;cup#2" }
      - *human3_takes_cup3
      - *human3_takes_cup3
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 3, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 3, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { pour_starts: 3, grab_bottle_starts: 3 }

  # A bottle that cannot be grabbed (knocked over, out of reach) is tried three times in a
  # row, then given up: no fourth reach, the tree ends with FAILURE and `failed` says why.
  - name: three_failed_grabs_give_up_on_the_bottle
    file: pour.xml
    substitute:
      "**/grab_bottle": { ScriptCondition: { code: "failure := 'goal unreachable'; false" } }
      "**/grasp": { Script: { code: "@holding := true" } }
      Gripper: AlwaysSuccess
      Holding: { TestCondition: { value: "{@holding}" } }
      DmpSkill: { TestAction: { running: 0, result: SUCCESS } }
      ImpedanceMove: { TestAction: { running: 0, result: SUCCESS } }
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", serve_forever: true }
    ticks:
      - expect_status: RUNNING
      - &near3_for_grabs
        advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_status: RUNNING
        expect_blackboard: { grab_failures: 0 }
      - *near3_for_grabs
      - *near3_for_grabs
      # The approach is expected (0.3 s): one reach a tick, each refused.
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_blackboard: { grab_failures: 1, failed: "", grab_failure: "goal unreachable" }
        expect_status: RUNNING
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_blackboard: { grab_failures: 2, failed: "" }
        expect_status: RUNNING
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_blackboard: { grab_failures: 3, failed_count: 1, failed: "bottle#1:not grabbed in 3 tries: goal unreachable" }
        expect_absent: [holding]
      # The next cycle ends the tree (even serving forever): no fourth reach.
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_blackboard: { grab_failures: 3 }
        expect_status: FAILURE

  # Without serve_forever the tree serves every cup held at the time, then ends with SUCCESS.
  - name: without_serve_forever_both_held_cups_are_served_then_success
    file: pour.xml
    substitute: *motions_at_once
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
      - *both_near
      - *both_near
      - *both_near
      - *both_near
      - *both_hold
      - *both_hold
      - *both_hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
        expect_counters: { pour_starts: 1 }
      - *both_hold
      - *both_hold
      - *both_hold
      - *both_hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_counters: { pour_starts: 2 }
        expect_blackboard: { served: "cup#2;cup#3" }
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: SUCCESS
        expect_counters: { pour_starts: 2, grab_bottle_starts: 2 }

  # A tilt that fails (here: the pour skill's FAILURE, its reason in {pour_failure}) is no
  # pour: the bottle goes back; the second failed attempt for the same cup ends in FAILURE.
  - name: a_failed_tilt_puts_the_bottle_back_and_the_second_ends_in_failure
    file: pour.xml
    substitute: &the_tilt_fails
      "**/pour": { TestAction: { running: 0, result: "{@pour_result}" } }
      "**/grasp": { Script: { code: "@holding := true" } }
      "**/let_go": { Script: { code: "@holding := false" } }
      "**/release_bottle": { Script: { code: "@holding := false" } }
      Gripper: AlwaysSuccess
      Holding: { TestCondition: { value: "{@holding}" } }
      DmpSkill: { TestAction: { running: 0, result: SUCCESS } }
      ImpedanceMove: { TestAction: { running: 0, result: SUCCESS } }
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0", pour_result: FAILURE, pour_failure: "goal unreachable" }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
      - *hold
      - *hold
      - *hold
      # First attempt: the tilt fails, nothing is served, the bottle goes back; the human
      # still waits, so the robot takes it again.
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_status: RUNNING
        expect_counters: { pour_starts: 1, return_bottle_starts: 1, grab_bottle_starts: 2, tilt_back_starts: 0 }
        expect_blackboard: { poured: 0, attempts: 1, served_count: 0, failed_count: 0 }
      # Second attempt fails too: the cup is given up on, with the reason.
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_counters: { pour_starts: 2, return_bottle_starts: 2, grab_bottle_starts: 2 }
        expect_blackboard: { attempts: 2, failed: "cup#2:goal unreachable", failed_count: 1, holding: 0 }
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_status: FAILURE
        expect_blackboard: { served: "", poured: 0 }
        expect_counters: { pour_starts: 2, grab_bottle_starts: 2, tilt_back_starts: 0 }

  # Under serve_forever the cup given up on is marked failed and the next held cup is served.
  - name: under_serve_forever_a_failed_cup_is_marked_and_the_next_is_served
    file: pour.xml
    substitute: *the_tilt_fails
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", cup_pose: "0.5;-0.2;0.245;1;0;0;0", serve_forever: true, pour_result: FAILURE, pour_failure: "goal unreachable" }
    ticks:
      - expect_status: RUNNING
      - *both_near
      - *both_near
      - *both_near
      - *both_near
      # Human 1's hold of cup#2 begins first.
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_counters: { pour_starts: 0 }
      - *both_hold
      - *both_hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_counters: { pour_starts: 1, return_bottle_starts: 1 }
        expect_blackboard: { cup: "cup#2", attempts: 1 }
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
        expect_counters: { pour_starts: 2, return_bottle_starts: 2 }
        expect_blackboard: { failed: "cup#2:goal unreachable", failed_count: 1 }
      # The tilt works again from now on: cup#3 is served, cup#2 is not tried again.
      - set: { pour_result: SUCCESS }
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
      - *both_hold
      - *both_hold
      - *both_hold
      - *both_hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
        expect_counters: { pour_starts: 3 }
        expect_blackboard: { cup: "cup#3", served: "cup#3", failed: "cup#2:goal unreachable" }
      # Both cups handled: the robot waits; neither is tried again.
      - &all_handled
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 2, object: "cup#3", interaction: next_to, horizon_s: 3, confidence: 0.8 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.95 }
          - { human: 2, object: "cup#3", interaction: hold, horizon_s: 0, confidence: 0.8 }
        expect_status: RUNNING
        expect_counters: { pour_starts: 3, grab_bottle_starts: 3 }
      - *all_handled
      - *all_handled
      - *all_handled

  # A halt and a new tick from the root (perception lost and back, the inspector's run-again)
  # keeps what was given and what was done: the setup (`setup_once`) ran once.
  - name: a_halt_and_a_new_start_keep_the_given_values_and_the_served_list
    file: pour.xml
    substitute: *motions_take_a_tick
    setup:
      "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0"
      cup_pose: "0.5;-0.2;0.245;1;0;0;0"
      threshold: 0.7
      serve_forever: true
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { horizon: 3, threshold: 0.7, serve_forever: 1, served: "", served_count: 0 }
      - advance_ms: 100
        set: { served: "cup#2", served_count: 1 }
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
      - advance_ms: 100
        expect_status: RUNNING
        expect_blackboard: { horizon: 3, threshold: 0.7, serve_forever: 1, served: "cup#2", served_count: 1 }

  # A reload while the tree is halted (a save during a perception loss) builds new node
  # instances, `setup_once` among them: the setup still does not run again, since the
  # blackboard, which a reload keeps, says it ran (`setup_done`).
  - name: a_reload_while_halted_keeps_the_given_values_and_the_served_list
    file: pour.xml
    substitute: *motions_take_a_tick
    setup:
      "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0"
      cup_pose: "0.5;-0.2;0.245;1;0;0;0"
      threshold: 0.7
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { threshold: 0.7, serve_forever: 0, served: "", served_count: 0 }
      - advance_ms: 100
        set: { served: "cup#2", served_count: 1, serve_forever: true }
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
      - mode: reload
        expect_status: IDLE
      - advance_ms: 100
        expect_status: RUNNING
        expect_blackboard: { horizon: 3, threshold: 0.7, serve_forever: 1, served: "cup#2", served_count: 1 }
