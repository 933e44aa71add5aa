<?xml version="1.0" encoding="UTF-8"?>
<!--
  The pouring skills with their parameters, in one place: trees/pour.xml (the bartender) and
  `hoi-bt skill eval` (its evaluation tree) both include this file. docs/skills.md gives the
  geometry behind the offsets (side grasp from +y; pour toward -y, tilted 120° about world x,
  the mouth 3 cm upstream of the cup axis and 4.8 cm above its rim), which
  scripts/make_skill_demos.py computes.

  Ports (remapped by the <SubTree> that uses them):
    GrabBottle   bottle_pose (in): the bottle's pose; opens the gripper, grabs and grasps it.
    PourIntoCup  cup_pose (in): the cup's pose; tilted (out): set true right after the tilt,
                 even one that ended off its goal (ForceSuccess), so that a caller can tell the
                 drink was poured; then the liquid flows for 1.5 s and the bottle tilts back.
    ReturnBottle bottle_pose (in): where to put the bottle; places it, lets go, goes home.
-->
<root BTCPP_format="4">
  <BehaviorTree ID="GrabBottle">
    <Sequence name="grab">
      <Gripper name="open_gripper" action="open"/>
      <DmpSkill name="grab_bottle" skill="grab_bottle" goal="{bottle_pose}" offset="0;0;0.065;0.353553;0.612372;0.612372;-0.353553" duration="3" tolerance="0.004"/>
      <Gripper name="grasp" action="grasp" width="0.066" force="30"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="PourIntoCup">
    <Sequence name="pour_into_cup">
      <DmpSkill name="move_to_cup" skill="move_to_cup" goal="{cup_pose}" offset="0;0.11;0.1305;0.353553;0.612372;0.612372;-0.353553" duration="3.5" tolerance="0.02"/>
      <ForceSuccess name="tilt_done">
        <DmpSkill name="pour" skill="pour" goal="{cup_pose}" offset="0;0.0469;0.1027;0.353553;-0.612372;-0.612372;-0.353553" duration="2" tolerance="0.02" angle_tolerance="0.3" rotational_stiffness="30"/>
      </ForceSuccess>
      <Script name="mark_tilted" code="tilted := true"/>
      <Sleep name="let_it_flow" msec="2000"/>
      <DmpSkill name="tilt_back" skill="tilt_back" goal="{cup_pose}" offset="0;0.11;0.1305;0.353553;0.612372;0.612372;-0.353553" duration="2" tolerance="0.02" angle_tolerance="0.2" rotational_stiffness="30"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="ReturnBottle">
    <Sequence name="return">
      <DmpSkill name="return_bottle" skill="place_bottle" goal="{bottle_pose}" offset="0;0;0.065;0.353553;0.612372;0.612372;-0.353553" duration="4" tolerance="0.02" angle_tolerance="0.2"/>
      <Gripper name="release_bottle" action="open"/>
      <DmpSkill name="go_home" skill="go_home" goal="0.307;0;0.487;0;1;0;0" duration="2.5"/>
    </Sequence>
  </BehaviorTree>
</root>
