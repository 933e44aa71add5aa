# trees/pour.xml in the YAML form (`hoi-bt convert trees/pour.xml trees/pour.yaml`); its
# comments there say what the tree does. A test asserts both files are the same TreeDef.
main_tree: Pour
include: [pour-skills.xml]
trees:
  Pour:
    Sequence:
      name: bartender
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
        - Script: { name: init_flags, code: "poured := false; grabbed := false" }
        - Fallback:
            name: serve
            children:
              - KeepRunningUntilFailure:
                  name: repeat_forever
                  children:
                    - Fallback:
                        name: cycle
                        children:
                          - Sequence:
                              name: serve_one
                              children:
                                - ScriptCondition: { name: check_not_poured, code: poured == false }
                                - Fallback:
                                    name: main_selector
                                    children:
                                      - Sequence:
                                          name: pour_branch
                                          children:
                                            - ScriptCondition: { name: bottle_grabbed, code: grabbed == true }
                                            - HoiCondition: { name: hold_detected, object: cup, interaction: hold, horizon: 0, threshold: "{threshold}", dwell: 0.3, instance: "{cup}", pose: "{cup_pose}" }
                                            - SubTree: { name: pour_into_cup, ID: PourIntoCup, cup_pose: "{cup_pose}", tilted: "{poured}" }
                                            - SubTree: { name: return_and_home, ID: ReturnBottle, bottle_pose: "{bottle_home_pose}" }
                                            - Script: { name: mark_served, code: "grabbed := false" }
                                      - Sequence:
                                          name: approach_branch
                                          children:
                                            - ScriptCondition: { name: bottle_not_grabbed, code: grabbed == false }
                                            - HoiCondition: { name: approach_expected, object: cup, interaction: next_to, horizon: "{horizon}", threshold: "{threshold}", dwell: 0.3 }
                                            - SetBlackboard: { name: remember_bottle_home, output_key: bottle_home_pose, value: "{bottle#1_pose}" }
                                            - SubTree: { name: grab, ID: GrabBottle, bottle_pose: "{bottle_home_pose}" }
                                            - Script: { name: mark_grabbed, code: "grabbed := true" }
                                      - Sequence:
                                          name: move_away_branch
                                          children:
                                            - ScriptCondition: { name: still_grabbed, code: grabbed == true }
                                            - HoiCondition: { name: approach_withdrawn, object: cup, interaction: next_to, horizon: "{horizon}", threshold: "{threshold}", compare: below, dwell: 1.0 }
                                            - DmpSkill: { name: put_back, skill: place_bottle, goal: "{bottle_home_pose}", offset: 0;0;0.065;0.353553;0.612372;0.612372;-0.353553, duration: 3, tolerance: 0.02, angle_tolerance: 0.2 }
                                            - Gripper: { name: let_go, action: open }
                                            - DmpSkill: { name: back_home, skill: go_home, goal: 0.307;0;0.487;0;1;0;0, duration: 2.5 }
                                            - Script: { name: mark_released, code: "grabbed := false" }
                                      - AlwaysSuccess: { name: idle }
                          - Sequence:
                              name: return_after_pour
                              children:
                                - ScriptCondition: { name: poured_but_holding, code: poured == true && grabbed == true }
                                - DmpSkill: { name: return_bottle_after_pour, skill: place_bottle, goal: "{bottle_home_pose}", offset: 0;0;0.065;0.353553;0.612372;0.612372;-0.353553, duration: 4, tolerance: 0.02, angle_tolerance: 0.2 }
                                - Gripper: { name: release_after_pour, action: open }
                                - DmpSkill: { name: home_after_pour, skill: go_home, goal: 0.307;0;0.487;0;1;0;0, duration: 2.5 }
                                - Script: { name: mark_returned, code: "grabbed := false" }
                          - Sequence:
                              name: next_human
                              children:
                                - ScriptCondition: { name: serving_forever, code: serve_forever == true }
                                - Fallback:
                                    name: wait_until_left
                                    children:
                                      - Sequence:
                                          name: human_left
                                          children:
                                            - HoiCondition: { name: nobody_at_a_cup, object: cup, interaction: next_to, horizon: 0, threshold: "{threshold}", compare: below, dwell: 1.0 }
                                            - Script: { name: reset_flags, code: "poured := false; grabbed := false" }
                                      - AlwaysSuccess: { name: wait }
              - ScriptCondition: { name: served, code: poured == true && grabbed == false }
