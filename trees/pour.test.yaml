# Tree tests of trees/pour.xml without the simulator (`hoi-bt test trees/pour.test.yaml`):
# the skills are stand-ins (each motion RUNNING for one tick, then SUCCESS; the gripper
# succeeds at once) and the predictions are given per step, 100 ms apart.
#
# Predictions used below (human 1, cup#2; τ in s):
#   near3: next_to at τ = 3 (anticipated), 0.8      near0: next_to at τ = 0 (detected), 0.8
#   hold:  hold at τ = 0 (detected), 0.9            far3: next_to at τ = 3, 0.1
cases:
  - name: anticipation_grabs_the_bottle_and_a_detected_hold_pours_once
    file: pour.xml
    substitute:
      DmpSkill: { TestAction: { running: 1, result: SUCCESS } }
      Gripper: AlwaysSuccess
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { horizon: 3, threshold: 0.5, serve_forever: 0, grabbed: 0, poured: 0 }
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
        expect_blackboard: { grabbed: 0 }
      - advance_ms: 100
        expect_blackboard: { grabbed: 1 }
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
      - advance_ms: 100
        expect_counters: { pour_ticks: 2, tilt_back_starts: 0 }
      # The bottle is held over the cup for 2 s, then tilted back, returned, and the arm goes home.
      - advance_ms: 2000
        expect_counters: { tilt_back_starts: 1 }
      - advance_ms: 100
        expect_counters: { return_bottle_starts: 1 }
      - advance_ms: 100
        expect_counters: { go_home_starts: 1 }
      # Served (poured, bottle back, arm home): the tree ends with SUCCESS, one pour only.
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_status: SUCCESS
        expect_blackboard: { poured: 1, grabbed: 0 }
        expect_counters: { pour_starts: 1, grab_bottle_starts: 1, put_back_starts: 0 }

  - name: with_horizon_zero_only_a_detected_next_to_grabs
    file: pour.xml
    substitute:
      DmpSkill: { TestAction: { running: 1, result: SUCCESS } }
      Gripper: AlwaysSuccess
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", horizon: 0 }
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
    substitute:
      DmpSkill: { TestAction: { running: 1, result: SUCCESS } }
      Gripper: AlwaysSuccess
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", threshold: 0.85 }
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
    substitute:
      DmpSkill: { TestAction: { running: 1, result: SUCCESS } }
      Gripper: AlwaysSuccess
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
      - advance_ms: 100
        expect_blackboard: { grabbed: 1 }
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
        expect_blackboard: { grabbed: 0, poured: 0 }
        expect_counters: { pour_starts: 0 }
        expect_status: RUNNING

  - name: a_stale_hold_never_starts_the_pour
    file: pour.xml
    substitute:
      DmpSkill: { TestAction: { running: 1, result: SUCCESS } }
      Gripper: AlwaysSuccess
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0" }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_counters: { grab_bottle_starts: 1 }
      - advance_ms: 100
        expect_blackboard: { grabbed: 1 }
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

  - name: serve_forever_resets_the_flags_once_nobody_is_at_a_cup
    file: pour.xml
    substitute:
      DmpSkill: { TestAction: { running: 0, result: SUCCESS } }
      Gripper: AlwaysSuccess
      Sleep: AlwaysSuccess
    setup: { "bottle#1_pose": "0.45;0.15;0.285;1;0;0;0", serve_forever: true }
    ticks:
      - expect_status: RUNNING
      - *near3
      - *near3
      - *near3
      - advance_ms: 100
        predictions: [ { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.8 } ]
        expect_blackboard: { grabbed: 1 }
      - *hold
      - *hold
      - *hold
      - advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_blackboard: { poured: 1, grabbed: 0 }
        expect_counters: { pour_starts: 1 }
      # Still holding the cup next to it: the robot waits, it does not end or pour again.
      - &still_there
        advance_ms: 100
        predictions:
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 0, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: next_to, horizon_s: 3, confidence: 0.9 }
          - { human: 1, object: "cup#2", interaction: hold, horizon_s: 0, confidence: 0.9 }
        expect_status: RUNNING
        expect_blackboard: { poured: 1 }
        expect_counters: { pour_starts: 1, grab_bottle_starts: 1 }
      - *still_there
      - *still_there
      # The human has left the scene (a fresh source without their pairs) for 1 s: flags reset.
      - &gone
        advance_ms: 100
        predictions: []
        expect_status: RUNNING
      - *gone
      - *gone
      - *gone
      - *gone
      - *gone
      - *gone
      - *gone
      - *gone
      - *gone
      - advance_ms: 100
        predictions: []
        expect_status: RUNNING
        expect_blackboard: { poured: 0, grabbed: 0 }
        expect_counters: { pour_starts: 1 }
