# trees/pour.xml in the YAML form (`hoi-bt convert trees/pour.xml trees/pour.yaml`); its
# comments there say what the tree does. A test asserts both files are the same TreeDef.
main_tree: Pour
include: [pour-skills.xml]
trees:
  Pour:
    Sequence:
      name: bartender
      children:
        - RunOnce:
            name: setup_once
            children:
              - Fallback:
                  name: set_up_before
                  children:
                    - WasEntryUpdated: { name: setup_done_given, entry: setup_done }
                    - Sequence:
                        name: setup
                        children:
                          - Fallback:
                              name: horizon_given
                              children:
                                - WasEntryUpdated: { entry: horizon }
                                - Script: { name: default_horizon, code: "horizon := 3.0" }
                          - Fallback:
                              name: threshold_given
                              children:
                                - WasEntryUpdated: { entry: threshold }
                                - Script: { name: default_threshold, code: "threshold := 0.5" }
                          - Fallback:
                              name: serve_forever_given
                              children:
                                - WasEntryUpdated: { entry: serve_forever }
                                - Script: { name: default_serve_forever, code: "serve_forever := false" }
                          - Script: { name: init_flags, code: "poured := false; served := ''; failed := ''; served_count := 0; failed_count := 0; attempts := 0; attempt_cup := ''; cup_left := false; handled := ''; grab_failures := 0; grab_failure := ''; bottle_home_known := false; setup_done := true" }
        - Fallback:
            name: serve
            children:
              - KeepRunningUntilFailure:
                  name: repeat_forever
                  children:
                    - ReactiveSequence:
                        name: every_tick
                        children:
                          - ForgetReleased: { name: forget_put_down_cups, list: "{handled}", interaction: hold, threshold: "{threshold}", after: 2 }
                          - Sequence:
                              name: serve_one
                              children:
                                - ScriptCondition: { name: bottle_graspable, code: grab_failures < 3 }
                                - Inverter:
                                    name: check_not_served
                                    children:
                                      - Sequence:
                                          name: all_served
                                          children:
                                            - ScriptCondition: { name: not_serving_forever, code: serve_forever == false }
                                            - ScriptCondition: { name: a_cup_was_handled, code: served_count + failed_count > 0 }
                                            - Inverter:
                                                name: bottle_put_away
                                                children:
                                                  - Holding: { name: bottle_in_hand, object: bottle }
                                            - Inverter:
                                                name: no_one_else_waits
                                                children:
                                                  - HoiCondition: { name: another_hold, object: cup, interaction: hold, horizon: 0, threshold: "{threshold}", exclude: "{handled}" }
                                - Fallback:
                                    name: main_selector
                                    children:
                                      - Sequence:
                                          name: pour_branch
                                          children:
                                            - Holding: { name: bottle_grabbed, object: bottle }
                                            - HoiCondition: { name: hold_detected, object: cup, interaction: hold, horizon: 0, threshold: "{threshold}", dwell: 0.3, still: 0.03, exclude: "{handled}", pick: earliest, instance: "{cup}", pose: "{cup_pose}" }
                                            - Script: { name: count_attempt, code: "attempts := cup == attempt_cup ? attempts + 1 : 1; attempt_cup := cup; poured := false; cup_left := false" }
                                            - Fallback:
                                                name: pour_or_put_back
                                                children:
                                                  - Sequence:
                                                      name: pour_and_return
                                                      children:
                                                        - SubTree: { name: to_the_cup, ID: MoveToCup, cup_pose: "{cup_pose}", cup: "{cup}", avoid: cup, failure: "{pour_failure}" }
                                                        - SetBlackboard: { name: cup_seen_where_aimed, output_key: cup_pose_now, value: "{cup_pose}" }
                                                        - Fallback:
                                                            name: cup_still_waits
                                                            children:
                                                              - RetryUntilSuccessful:
                                                                  name: hold_confirmed
                                                                  num_attempts: 4
                                                                  children:
                                                                    - Fallback:
                                                                        name: held_or_look_again
                                                                        children:
                                                                          - Sequence:
                                                                              name: held_where_it_was
                                                                              children:
                                                                                - HoiCondition: { name: still_held, object: "{cup}", interaction: hold, horizon: 0, threshold: "{threshold}", pose: "{cup_pose_now}" }
                                                                                - NearPose: { name: cup_not_moved, pose: "{cup_pose_now}", reference: "{cup_pose}", tolerance: 0.03 }
                                                                          - Sequence:
                                                                              name: look_again
                                                                              children:
                                                                                - Sleep: { name: wait_for_evidence, msec: 250 }
                                                                                - AlwaysFailure: { name: not_yet }
                                                              - ForceFailure:
                                                                  name: cup_put_down
                                                                  children:
                                                                    - Script: { name: note_the_cup_left, code: "cup_left := true; pour_failure := 'the cup was put down or moved'" }
                                                        - SubTree: { name: pour_into_cup, ID: TiltIntoCup, cup_pose: "{cup_pose}", cup: "{cup}", avoid: cup, tilted: "{poured}", failure: "{pour_failure}" }
                                                        - AppendInstance: { name: mark_served, list: "{served}", instance: "{cup}", count: "{served_count}" }
                                                        - AppendInstance: { name: not_again_while_held, list: "{handled}", instance: "{cup}" }
                                                        - Script: { name: next_cup_starts_afresh, code: "attempt_cup := ''" }
                                                        - SubTree: { name: return_and_home, ID: ReturnBottle, bottle_pose: "{bottle_home_pose}", cup: "{cup}", avoid: cup }
                                                  - Sequence:
                                                      name: pour_failed
                                                      children:
                                                        - Fallback:
                                                            name: record_the_attempt
                                                            children:
                                                              - Sequence:
                                                                  name: no_longer_wanted
                                                                  children:
                                                                    - ScriptCondition: { name: cup_was_put_down, code: cup_left == true }
                                                                    - Script: { name: not_an_attempt, code: "attempts := attempts - 1; cup_left := false" }
                                                              - Sequence:
                                                                  name: tilted_before_the_failure
                                                                  children:
                                                                    - ScriptCondition: { name: was_poured, code: poured == true }
                                                                    - AppendInstance: { name: mark_served_anyway, list: "{served}", instance: "{cup}", count: "{served_count}" }
                                                                    - AppendInstance: { name: not_again_while_held_anyway, list: "{handled}", instance: "{cup}" }
                                                              - Sequence:
                                                                  name: give_up_on_the_cup
                                                                  children:
                                                                    - ScriptCondition: { name: second_attempt, code: attempts >= 2 }
                                                                    - AppendInstance: { name: mark_failed, list: "{failed}", instance: "{cup}", reason: "{pour_failure}", count: "{failed_count}" }
                                                                    - AppendInstance: { name: not_again_while_held_failed, list: "{handled}", instance: "{cup}" }
                                                              - AlwaysSuccess: { name: try_again }
                                                        - Fallback:
                                                            name: put_the_bottle_back
                                                            children:
                                                              - Sequence:
                                                                  name: while_held
                                                                  children:
                                                                    - Holding: { name: bottle_still_held, object: bottle }
                                                                    - SubTree: { name: return_after_failure, ID: ReturnBottle, bottle_pose: "{bottle_home_pose}", cup: "{cup}", avoid: cup }
                                                              - DmpSkill: { name: home_after_failure, skill: go_home, goal: 0.307;0;0.487;0;1;0;0, duration: 2.5 }
                                                        - AlwaysFailure: { name: the_pour_failed }
                                      - Sequence:
                                          name: approach_branch
                                          children:
                                            - Inverter:
                                                name: bottle_not_grabbed
                                                children:
                                                  - Holding: { name: bottle_held, object: bottle }
                                            - HoiCondition: { name: approach_expected, object: cup, interaction: next_to, horizon: "{horizon}", threshold: "{threshold}", dwell: 0.3, exclude: "{handled}" }
                                            - SetBlackboard: { name: where_the_bottle_is, output_key: bottle_grab_pose, value: "{bottle#1_pose}" }
                                            - Fallback:
                                                name: bottle_home_known
                                                children:
                                                  - ScriptCondition: { name: home_remembered, code: bottle_home_known == true }
                                                  - Sequence:
                                                      name: remember_bottle_home
                                                      children:
                                                        - SetBlackboard: { name: bottle_home, output_key: bottle_home_pose, value: "{bottle#1_pose}" }
                                                        - Script: { name: home_is_known, code: "bottle_home_known := true" }
                                            - Fallback:
                                                name: grab_or_count_the_failure
                                                children:
                                                  - SubTree: { name: grab, ID: GrabBottle, bottle_pose: "{bottle_grab_pose}", avoid: cup, failure: "{grab_failure}" }
                                                  - Sequence:
                                                      name: grab_failed
                                                      children:
                                                        - Script: { name: count_grab_failure, code: "grab_failures := grab_failures + 1" }
                                                        - Fallback:
                                                            name: give_up_on_the_bottle
                                                            children:
                                                              - ScriptCondition: { name: grab_may_be_retried, code: grab_failures < 3 }
                                                              - Sequence:
                                                                  name: give_up
                                                                  children:
                                                                    - Script: { name: why_the_grab_failed, code: "bottle_failure := 'not grabbed in 3 tries: ' .. (grab_failure == 'reached' ? 'the gripper closed on nothing' : grab_failure)" }
                                                                    - AppendInstance: { name: mark_bottle_failed, list: "{failed}", instance: bottle#1, reason: "{bottle_failure}", count: "{failed_count}" }
                                                        - AlwaysFailure: { name: the_grab_failed }
                                            - Script: { name: grab_worked, code: "grab_failures := 0" }
                                      - Sequence:
                                          name: move_away_branch
                                          children:
                                            - Holding: { name: still_grabbed, object: bottle }
                                            - Fallback:
                                                name: no_cup_to_pour_into
                                                children:
                                                  - HoiCondition: { name: approach_withdrawn, object: cup, interaction: next_to, horizon: "{horizon}", threshold: "{threshold}", compare: below, dwell: 1.0, exclude: "{handled}" }
                                                  - Sequence:
                                                      name: carried_off
                                                      children:
                                                        - HoiCondition: { name: cup_carried_off, object: cup, interaction: hold, horizon: 0, threshold: "{threshold}", dwell: 1.5, exclude: "{handled}", instance: "{carried_cup}" }
                                                        - AppendInstance: { name: not_while_carried, list: "{handled}", instance: "{carried_cup}" }
                                            - DmpSkill: { name: put_back, skill: place_bottle, goal: "{bottle_home_pose}", offset: 0;0;0.065;0.353553;0.612372;0.612372;-0.353553, duration: 3, tolerance: 0.02, angle_tolerance: 0.2, avoid: cup }
                                            - Gripper: { name: let_go, action: open }
                                            - ImpedanceMove: { name: back_off, goal: "{bottle_home_pose}", offset: 0;0.038971;0.0875;0.353553;0.612372;0.612372;-0.353553, duration: 1, tolerance: 0.01, angle_tolerance: 0.1 }
                                            - DmpSkill: { name: back_home, skill: go_home, goal: 0.307;0;0.487;0;1;0;0, duration: 2.5 }
                                      - AlwaysSuccess: { name: idle }
              - ScriptCondition: { name: every_cup_served, code: failed_count == 0 && served_count > 0 }
