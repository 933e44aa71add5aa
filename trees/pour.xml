<?xml version="1.0" encoding="UTF-8"?>
<!--
  The HOI4ABOT bartender (paper appendix "Task Planning: Behavior Tree"), with DESIGN.md §1's
  semantics pinned:

  Repeat(∞) → Sequence[CollectMessages, CheckNotServed, MainSelector],
  MainSelector = Fallback[PourBranch, ApproachBranch, MoveAwayBranch, Idle].

  - CollectMessages is the run loop's: predictions and object poses are collected before
    every tick, also while a branch runs (`hoi-bt run` fills PerceptionState and the
    `{<class>#<n>_pose}` entries).
  - Repeat(∞) is KeepRunningUntilFailure: one cycle per tick. (BT.CPP's Repeat re-ticks a
    child that succeeded synchronously in the same tick, which spins when Idle succeeds.)
  - MainSelector is a plain (non-reactive) Fallback of plain Sequences: a branch, once
    started, runs its motions to the end; a safety stop fails the running skill and with it
    the branch. The next cycle chooses again.
  - Whether the bottle is grabbed is the gripper's state (`Holding`), not a flag: a tree
    restarted or reloaded with the bottle in the hand never opens the gripper on it.
  - The approach branch fires on next_to at horizon `{horizon}` (τ = 0: detected; τ > 0:
    anticipated); pouring always waits for a *detected* hold (horizon 0).
  - Serving: every human who holds a cup that has not been served is served once, in the
    order their holds were detected (`pick="earliest"`); the cups served are the instance
    list `{served}`, the cups given up on `{failed}` (each with its reason). Both also go
    into `{handled}`, which every condition ignores (`exclude`): a cup is not poured into
    again while it stays held, and nobody has to leave before the next held, unserved cup
    is served. A mark belongs to one hold: once nobody has held a handled cup for 2 s
    (`forget_put_down_cups`, ticked every tick by the ReactiveSequence; a missed detection
    is shorter) it leaves `{handled}`, and whoever takes it next is a new request (a stream
    of guests sharing the cups). `{served}` keeps every cup ever served.
  - The bottle's home is where it stood at the first grab (`bottle_home_pose`, kept for the
    run): every return puts it there, so the places' few-mm errors do not add up over a
    stream of guests (re-reading it at each grab moved it 3 cm in four returns). Each grab
    reaches for where the bottle stands now (`bottle_grab_pose`).
  - The bottle: a grab that fails (the bottle out of reach, knocked over) is retried; the
    third failure in a row gives up: `bottle#1` goes into `{failed}` with the reason, and the
    tree ends with FAILURE (also with `serve_forever`: there is nothing left to pour with).
  - Only a cup held where it stands is a pour target: the detected hold must last 0.3 s with
    the cup within 3 cm of where it was (`still`), so a cup taken and carried off at once is
    not chased with the bottle. With the bottle in the hand, a cup held for 1.5 s that the
    pour branch did not take (it is moving: carried off) puts the bottle back
    (`cup_carried_off`): its carrier stays next to it, so the approach never reads withdrawn.
    That cup goes into `{handled}` until it is put down (no new grab for it meanwhile).
  - Only a cup that is held and stays held is poured into: once the bottle stands beside it
    (MoveToCup), the tilt starts only if that cup is still held and within 3 cm of where the
    bottle was brought (`still_held`, `cup_not_moved`), looking again every 0.25 s for up to
    1 s (a perception source misses a hold now and then: the oracle's misses, a model's
    flicker). A cup put down or moved away is not poured into: the bottle goes back, and it
    is no failed attempt (the person changed their mind); the cup is served later if it is
    held again.
  - Served is evidence: a cup counts as served only once the tilt reached its goal pose
    within tolerance and held it (TiltIntoCup's `tilted`). A failed or unreachable tilt
    fails the pour branch and the bottle is put back; the second failed attempt for the same
    cup gives it up (`{failed}`, with the skill's reason in `{pour_failure}`).
  - The end (without `serve_forever`): once something was served or given up on, the bottle
    is back and no other unserved cup is held, the tree returns SUCCESS if every cup it
    tried was served and FAILURE if one was given up on (`hoi-bt run` exits 1). With
    `serve_forever` it never ends: it waits for the next held, unserved cup.
  - The skills and their parameters are the subtrees of pour-skills.xml (GrabBottle,
    MoveToCup and TiltIntoCup — PourIntoCup is the two —, ReturnBottle), which `hoi-bt skill
    eval` runs too. Here every bottle-moving motion (and `put_back`) keeps 2 cm clear of
    every tracked cup but the target (`avoid="cup"`, `cup`). After letting go of the bottle
    the hand backs off along its approach axis in a straight line (`back_off`) before going
    home: go_home from a grasp pose away from its demonstration's start swept the fingers
    through the bottle and knocked it over.

  Blackboard inputs (hoi-bt run trees/pour.xml, bb horizon=0, bb threshold=0.7):
    horizon (s, default 3), threshold (default 0.5), serve_forever (default false).
  The defaults are written only when the entry was not given (WasEntryUpdated fails on an
  entry never written). The defaults and the flags are set once per blackboard
  (`setup_once`): a tree halted and ticked again from its root — perception lost and back,
  the inspector's run-again — keeps the values it was given (`bb`), its `served` and `failed`
  lists and its counts, so a served cup is not served again. RunOnce remembers for its own
  instance; a reload while the tree is halted builds new instances, and then `setup_done`
  on the blackboard (which a reload keeps; WasEntryUpdated's first look at a written entry
  succeeds) says the setup ran.
  Outputs a run summary reads: served (InstanceList: the cups poured into, in order),
  failed (InstanceList: the cups given up on, each `cup#n:reason`, and `bottle#1:reason` when
  the bottle could not be grabbed), handled (the cups not to pour into while held), cup / cup_pose (the cup
  of the current or last pour), poured (the current cup's tilt was done), attempts.
-->
<root BTCPP_format="4" main_tree_to_execute="Pour">
  <include path="pour-skills.xml"/>
  <BehaviorTree ID="Pour">
    <Sequence name="bartender">
      <RunOnce name="setup_once">
        <Fallback name="set_up_before">
          <WasEntryUpdated name="setup_done_given" entry="setup_done"/>
          <Sequence name="setup">
            <Fallback name="horizon_given">
              <WasEntryUpdated entry="horizon"/>
              <Script name="default_horizon" code="horizon := 3.0"/>
            </Fallback>
            <Fallback name="threshold_given">
              <WasEntryUpdated entry="threshold"/>
              <Script name="default_threshold" code="threshold := 0.5"/>
            </Fallback>
            <Fallback name="serve_forever_given">
              <WasEntryUpdated entry="serve_forever"/>
              <Script name="default_serve_forever" code="serve_forever := false"/>
            </Fallback>
            <Script name="init_flags" code="poured := false; served := ''; failed := ''; served_count := 0; failed_count := 0; attempts := 0; attempt_cup := ''; cup_left := false; handled := ''; grab_failures := 0; grab_failure := ''; bottle_home_known := false; setup_done := true"/>
          </Sequence>
        </Fallback>
      </RunOnce>
      <Fallback name="serve">
        <KeepRunningUntilFailure name="repeat_forever">
          <ReactiveSequence name="every_tick">
          <ForgetReleased name="forget_put_down_cups" list="{handled}" interaction="hold" threshold="{threshold}" after="2"/>
          <Sequence name="serve_one">
            <ScriptCondition name="bottle_graspable" code="grab_failures &lt; 3"/>
            <Inverter name="check_not_served">
              <Sequence name="all_served">
                <ScriptCondition name="not_serving_forever" code="serve_forever == false"/>
                <ScriptCondition name="a_cup_was_handled" code="served_count + failed_count &gt; 0"/>
                <Inverter name="bottle_put_away">
                  <Holding name="bottle_in_hand" object="bottle"/>
                </Inverter>
                <Inverter name="no_one_else_waits">
                  <HoiCondition name="another_hold" object="cup" interaction="hold" horizon="0" threshold="{threshold}" exclude="{handled}"/>
                </Inverter>
              </Sequence>
            </Inverter>
            <Fallback name="main_selector">
              <Sequence name="pour_branch">
                <Holding name="bottle_grabbed" object="bottle"/>
                <HoiCondition name="hold_detected" object="cup" interaction="hold" horizon="0" threshold="{threshold}" dwell="0.3" still="0.03" exclude="{handled}" pick="earliest" instance="{cup}" pose="{cup_pose}"/>
                <Script name="count_attempt" code="attempts := cup == attempt_cup ? attempts + 1 : 1; attempt_cup := cup; poured := false; cup_left := false"/>
                <Fallback name="pour_or_put_back">
                  <Sequence name="pour_and_return">
                    <SubTree ID="MoveToCup" name="to_the_cup" cup_pose="{cup_pose}" cup="{cup}" avoid="cup" failure="{pour_failure}"/>
                    <SetBlackboard name="cup_seen_where_aimed" output_key="cup_pose_now" value="{cup_pose}"/>
                    <Fallback name="cup_still_waits">
                      <RetryUntilSuccessful name="hold_confirmed" num_attempts="4">
                        <Fallback name="held_or_look_again">
                          <Sequence name="held_where_it_was">
                            <HoiCondition name="still_held" object="{cup}" interaction="hold" horizon="0" threshold="{threshold}" pose="{cup_pose_now}"/>
                            <NearPose name="cup_not_moved" pose="{cup_pose_now}" reference="{cup_pose}" tolerance="0.03"/>
                          </Sequence>
                          <Sequence name="look_again">
                            <Sleep name="wait_for_evidence" msec="250"/>
                            <AlwaysFailure name="not_yet"/>
                          </Sequence>
                        </Fallback>
                      </RetryUntilSuccessful>
                      <ForceFailure name="cup_put_down">
                        <Script name="note_the_cup_left" code="cup_left := true; pour_failure := 'the cup was put down or moved'"/>
                      </ForceFailure>
                    </Fallback>
                    <SubTree ID="TiltIntoCup" name="pour_into_cup" cup_pose="{cup_pose}" cup="{cup}" avoid="cup" tilted="{poured}" failure="{pour_failure}"/>
                    <AppendInstance name="mark_served" list="{served}" instance="{cup}" count="{served_count}"/>
                    <AppendInstance name="not_again_while_held" list="{handled}" instance="{cup}"/>
                    <Script name="next_cup_starts_afresh" code="attempt_cup := ''"/>
                    <SubTree ID="ReturnBottle" name="return_and_home" bottle_pose="{bottle_home_pose}" cup="{cup}" avoid="cup"/>
                  </Sequence>
                  <Sequence name="pour_failed">
                    <Fallback name="record_the_attempt">
                      <Sequence name="no_longer_wanted">
                        <ScriptCondition name="cup_was_put_down" code="cup_left == true"/>
                        <Script name="not_an_attempt" code="attempts := attempts - 1; cup_left := false"/>
                      </Sequence>
                      <Sequence name="tilted_before_the_failure">
                        <ScriptCondition name="was_poured" code="poured == true"/>
                        <AppendInstance name="mark_served_anyway" list="{served}" instance="{cup}" count="{served_count}"/>
                        <AppendInstance name="not_again_while_held_anyway" list="{handled}" instance="{cup}"/>
                      </Sequence>
                      <Sequence name="give_up_on_the_cup">
                        <ScriptCondition name="second_attempt" code="attempts &gt;= 2"/>
                        <AppendInstance name="mark_failed" list="{failed}" instance="{cup}" reason="{pour_failure}" count="{failed_count}"/>
                        <AppendInstance name="not_again_while_held_failed" list="{handled}" instance="{cup}"/>
                      </Sequence>
                      <AlwaysSuccess name="try_again"/>
                    </Fallback>
                    <Fallback name="put_the_bottle_back">
                      <Sequence name="while_held">
                        <Holding name="bottle_still_held" object="bottle"/>
                        <SubTree ID="ReturnBottle" name="return_after_failure" bottle_pose="{bottle_home_pose}" cup="{cup}" avoid="cup"/>
                      </Sequence>
                      <DmpSkill name="home_after_failure" skill="go_home" goal="0.307;0;0.487;0;1;0;0" duration="2.5"/>
                    </Fallback>
                    <AlwaysFailure name="the_pour_failed"/>
                  </Sequence>
                </Fallback>
              </Sequence>
              <Sequence name="approach_branch">
                <Inverter name="bottle_not_grabbed">
                  <Holding name="bottle_held" object="bottle"/>
                </Inverter>
                <HoiCondition name="approach_expected" object="cup" interaction="next_to" horizon="{horizon}" threshold="{threshold}" dwell="0.3" exclude="{handled}"/>
                <SetBlackboard name="where_the_bottle_is" output_key="bottle_grab_pose" value="{bottle#1_pose}"/>
                <Fallback name="bottle_home_known">
                  <ScriptCondition name="home_remembered" code="bottle_home_known == true"/>
                  <Sequence name="remember_bottle_home">
                    <SetBlackboard name="bottle_home" output_key="bottle_home_pose" value="{bottle#1_pose}"/>
                    <Script name="home_is_known" code="bottle_home_known := true"/>
                  </Sequence>
                </Fallback>
                <Fallback name="grab_or_count_the_failure">
                  <SubTree ID="GrabBottle" name="grab" bottle_pose="{bottle_grab_pose}" avoid="cup" failure="{grab_failure}"/>
                  <Sequence name="grab_failed">
                    <Script name="count_grab_failure" code="grab_failures := grab_failures + 1"/>
                    <Fallback name="give_up_on_the_bottle">
                      <ScriptCondition name="grab_may_be_retried" code="grab_failures &lt; 3"/>
                      <Sequence name="give_up">
                        <Script name="why_the_grab_failed" code="bottle_failure := 'not grabbed in 3 tries: ' .. (grab_failure == 'reached' ? 'the gripper closed on nothing' : grab_failure)"/>
                        <AppendInstance name="mark_bottle_failed" list="{failed}" instance="bottle#1" reason="{bottle_failure}" count="{failed_count}"/>
                      </Sequence>
                    </Fallback>
                    <AlwaysFailure name="the_grab_failed"/>
                  </Sequence>
                </Fallback>
                <Script name="grab_worked" code="grab_failures := 0"/>
              </Sequence>
              <Sequence name="move_away_branch">
                <Holding name="still_grabbed" object="bottle"/>
                <Fallback name="no_cup_to_pour_into">
                  <HoiCondition name="approach_withdrawn" object="cup" interaction="next_to" horizon="{horizon}" threshold="{threshold}" compare="below" dwell="1.0" exclude="{handled}"/>
                  <Sequence name="carried_off">
                    <HoiCondition name="cup_carried_off" object="cup" interaction="hold" horizon="0" threshold="{threshold}" dwell="1.5" exclude="{handled}" instance="{carried_cup}"/>
                    <AppendInstance name="not_while_carried" list="{handled}" instance="{carried_cup}"/>
                  </Sequence>
                </Fallback>
                <DmpSkill name="put_back" skill="place_bottle" goal="{bottle_home_pose}" offset="0;0;0.065;0.353553;0.612372;0.612372;-0.353553" duration="3" tolerance="0.02" angle_tolerance="0.2" avoid="cup"/>
                <Gripper name="let_go" action="open"/>
                <ImpedanceMove name="back_off" goal="{bottle_home_pose}" offset="0;0.038971;0.0875;0.353553;0.612372;0.612372;-0.353553" duration="1" tolerance="0.01" angle_tolerance="0.1"/>
                <DmpSkill name="back_home" skill="go_home" goal="0.307;0;0.487;0;1;0;0" duration="2.5"/>
              </Sequence>
              <AlwaysSuccess name="idle"/>
            </Fallback>
          </Sequence>
          </ReactiveSequence>
        </KeepRunningUntilFailure>
        <ScriptCondition name="every_cup_served" code="failed_count == 0 &amp;&amp; served_count &gt; 0"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
</root>
