<?xml version="1.0" encoding="UTF-8"?>
<!--
  The HOI4ABOT bartender (paper appendix "Task Planning: Behavior Tree"), with DESIGN.md §1's
  semantics pinned:

  Repeat(∞) → Sequence[CollectMessages, CheckNotPoured, MainSelector],
  MainSelector = Fallback[PourBranch, ApproachBranch, MoveAwayBranch, Idle].

  - CollectMessages is the run loop's: predictions and object poses are collected before
    every tick, also while a branch runs (`hoi-bt run` fills PerceptionState and the
    `{<class>#<n>_pose}` entries).
  - Repeat(∞) is KeepRunningUntilFailure: one cycle per tick. (BT.CPP's Repeat re-ticks a
    child that succeeded synchronously in the same tick, which spins when Idle succeeds.)
  - MainSelector is a plain (non-reactive) Fallback of plain Sequences: a branch, once
    started, runs its motions to the end; a safety stop fails the running skill and with it
    the branch. The next cycle chooses again.
  - The approach branch fires on next_to at horizon `{horizon}` (τ = 0: detected; τ > 0:
    anticipated); pouring always waits for a *detected* hold (horizon 0).
  - The skills and their parameters are the subtrees of pour-skills.xml (GrabBottle,
    PourIntoCup, ReturnBottle), which `hoi-bt skill eval` runs too.
  - Once the bottle was tilted over the cup the drink counts as poured (PourIntoCup sets
    `poured` right after the tilt, even one that ends off its goal: ForceSuccess), so it is never tilted
    over a cup a second time; if a later motion of the pour branch fails (a safety stop),
    `return_after_pour` puts the bottle back and sends the arm home.
  - Served (poured, bottle back, arm home: `poured` and not `grabbed`): the cycle fails and
    the tree returns SUCCESS; with
    `serve_forever` it instead waits until no human is next to a cup, resets the flags and
    waits for the next human.

  Blackboard inputs (hoi-bt run trees/pour.xml, bb horizon=0, bb threshold=0.7):
    horizon (s, default 3), threshold (default 0.5), serve_forever (default false).
  The defaults are written only when the entry was not given (WasEntryUpdated fails on an
  entry never written).
-->
<root BTCPP_format="4" main_tree_to_execute="Pour">
  <include path="pour-skills.xml"/>
  <BehaviorTree ID="Pour">
    <Sequence name="bartender">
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
      <Script name="init_flags" code="poured := false; grabbed := false"/>
      <Fallback name="serve">
        <KeepRunningUntilFailure name="repeat_forever">
          <Fallback name="cycle">
            <Sequence name="serve_one">
              <ScriptCondition name="check_not_poured" code="poured == false"/>
              <Fallback name="main_selector">
                <Sequence name="pour_branch">
                  <ScriptCondition name="bottle_grabbed" code="grabbed == true"/>
                  <HoiCondition name="hold_detected" object="cup" interaction="hold" horizon="0" threshold="{threshold}" dwell="0.3" instance="{cup}" pose="{cup_pose}"/>
                  <SubTree ID="PourIntoCup" name="pour_into_cup" cup_pose="{cup_pose}" tilted="{poured}"/>
                  <SubTree ID="ReturnBottle" name="return_and_home" bottle_pose="{bottle_home_pose}"/>
                  <Script name="mark_served" code="grabbed := false"/>
                </Sequence>
                <Sequence name="approach_branch">
                  <ScriptCondition name="bottle_not_grabbed" code="grabbed == false"/>
                  <HoiCondition name="approach_expected" object="cup" interaction="next_to" horizon="{horizon}" threshold="{threshold}" dwell="0.3"/>
                  <SetBlackboard name="remember_bottle_home" output_key="bottle_home_pose" value="{bottle#1_pose}"/>
                  <SubTree ID="GrabBottle" name="grab" bottle_pose="{bottle_home_pose}"/>
                  <Script name="mark_grabbed" code="grabbed := true"/>
                </Sequence>
                <Sequence name="move_away_branch">
                  <ScriptCondition name="still_grabbed" code="grabbed == true"/>
                  <HoiCondition name="approach_withdrawn" object="cup" interaction="next_to" horizon="{horizon}" threshold="{threshold}" compare="below" dwell="1.0"/>
                  <DmpSkill name="put_back" skill="place_bottle" goal="{bottle_home_pose}" offset="0;0;0.065;0.353553;0.612372;0.612372;-0.353553" duration="3" tolerance="0.02" angle_tolerance="0.2"/>
                  <Gripper name="let_go" action="open"/>
                  <DmpSkill name="back_home" skill="go_home" goal="0.307;0;0.487;0;1;0;0" duration="2.5"/>
                  <Script name="mark_released" code="grabbed := false"/>
                </Sequence>
                <AlwaysSuccess name="idle"/>
              </Fallback>
            </Sequence>
            <Sequence name="return_after_pour">
              <ScriptCondition name="poured_but_holding" code="poured == true &amp;&amp; grabbed == true"/>
              <DmpSkill name="return_bottle_after_pour" skill="place_bottle" goal="{bottle_home_pose}" offset="0;0;0.065;0.353553;0.612372;0.612372;-0.353553" duration="4" tolerance="0.02" angle_tolerance="0.2"/>
              <Gripper name="release_after_pour" action="open"/>
              <DmpSkill name="home_after_pour" skill="go_home" goal="0.307;0;0.487;0;1;0;0" duration="2.5"/>
              <Script name="mark_returned" code="grabbed := false"/>
            </Sequence>
            <Sequence name="next_human">
              <ScriptCondition name="serving_forever" code="serve_forever == true"/>
              <Fallback name="wait_until_left">
                <Sequence name="human_left">
                  <HoiCondition name="nobody_at_a_cup" object="cup" interaction="next_to" horizon="0" threshold="{threshold}" compare="below" dwell="1.0"/>
                  <Script name="reset_flags" code="poured := false; grabbed := false"/>
                </Sequence>
                <AlwaysSuccess name="wait"/>
              </Fallback>
            </Sequence>
          </Fallback>
        </KeepRunningUntilFailure>
        <ScriptCondition name="served" code="poured == true &amp;&amp; grabbed == false"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
</root>
