<?xml version="1.0" encoding="UTF-8"?>
<!--
  The pouring skills with their parameters, in one place: trees/pour.xml (the bartender) and
  `hoi-bt skill eval` (its evaluation tree) both include this file. docs/skills.md gives the
  geometry behind the offsets (side grasp from +y; pour toward -y, tilted 120° about world x,
  the mouth 3 cm upstream of the cup axis and 4.8 cm above its rim), which
  scripts/make_skill_demos.py computes.

  Ports (remapped by the <SubTree> that uses them):
    GrabBottle   bottle_pose (in): the bottle's pose; opens the gripper, grabs and grasps it.
                 failure (out): how the reach for the bottle ended, as below.
    PourIntoCup  MoveToCup then TiltIntoCup (a caller may check the cup between the two).
    MoveToCup    cup_pose (in): brings the bottle upright beside the cup (the pre-pour pose);
                 failure (out) as below.
    TiltIntoCup  cup_pose (in): the cup's pose; tilted (out): set true only once the tilt
                 reached its goal pose within tolerance and held it there for the 2 s the
                 liquid flows (`pour`'s hold): evidence that the drink was poured; then the
                 bottle tilts back. failure (out): how the last motion ended (`reached`, or
                 why it failed: `goal unreachable`, `timed out`, `left the goal`, …), for a
                 caller that reports why a pour failed. A tilt that fails fails the subtree
                 with tilted unset.
    ReturnBottle bottle_pose (in): where to put the bottle; places it, lets go, backs off
                 4.5 cm along the hand's approach axis in a straight line (the pre-grasp
                 pose), then goes home. go_home alone, started from a grasp pose other than
                 its demonstration's, first moves sideways through the bottle (an unscaled
                 DMP's start pulls it toward the goal) and knocked it over in scenes with the
                 bottle at (0.44, 0.245).

  Keeping clear (optional): avoid (in) the tracked objects to keep 2 cm clear of with the
  bottle (a class such as `cup`), except the instance cup (in), the target, while the bottle
  goes to it and pours. The keep-out is the TCP's (capsules 15 cm tall cover the bottle
  hanging below the hand). Tilted 120°, the bottle's bottom swings 15 cm from the hand and
  can touch a cup the TCP passes; `DmpSkill avoid_body` keeps points on the bottle clear too,
  but pushing the tilted bottle moves its mouth off the pouring point (docs/skills.md), so
  these subtrees do not use it yet. ReturnBottle keeps clear of the target too: the drink is poured and
  the bottle's bottom, 15 cm below the grasp, passes below the filled cup's rim on its way
  back. Unset (`hoi-bt skill eval` without distractors), the paths are the skills' own.
-->
<root BTCPP_format="4">
  <BehaviorTree ID="GrabBottle">
    <Sequence name="grab">
      <Gripper name="open_gripper" action="open"/>
      <DmpSkill name="grab_bottle" skill="grab_bottle" goal="{bottle_pose}" offset="0;0;0.065;0.353553;0.612372;0.612372;-0.353553" duration="3" tolerance="0.004" avoid="{avoid}" avoid_except="{cup}" outcome="{failure}"/>
      <Gripper name="grasp" action="grasp" width="0.066" force="30"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="PourIntoCup">
    <Sequence name="pour_into_cup">
      <SubTree ID="MoveToCup" name="to_the_cup" cup_pose="{cup_pose}" cup="{cup}" avoid="{avoid}" failure="{failure}"/>
      <SubTree ID="TiltIntoCup" name="tilt_into_the_cup" cup_pose="{cup_pose}" cup="{cup}" avoid="{avoid}" tilted="{tilted}" failure="{failure}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="MoveToCup">
    <DmpSkill name="move_to_cup" skill="move_to_cup" goal="{cup_pose}" offset="0;0.11;0.1305;0.353553;0.612372;0.612372;-0.353553" duration="3.5" tolerance="0.02" avoid="{avoid}" avoid_except="{cup}" outcome="{failure}"/>
  </BehaviorTree>
  <BehaviorTree ID="TiltIntoCup">
    <Sequence name="tilt_into_cup">
      <DmpSkill name="pour" skill="pour" goal="{cup_pose}" offset="0;0.0469;0.1027;0.353553;-0.612372;-0.612372;-0.353553" duration="2" tolerance="0.02" angle_tolerance="0.3" rotational_stiffness="30" hold="2" avoid="{avoid}" avoid_except="{cup}" outcome="{failure}"/>
      <Script name="mark_tilted" code="tilted := true"/>
      <DmpSkill name="tilt_back" skill="tilt_back" goal="{cup_pose}" offset="0;0.11;0.1305;0.353553;0.612372;0.612372;-0.353553" duration="2" tolerance="0.02" angle_tolerance="0.2" rotational_stiffness="30" avoid="{avoid}" avoid_except="{cup}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="ReturnBottle">
    <Sequence name="return">
      <DmpSkill name="return_bottle" skill="place_bottle" goal="{bottle_pose}" offset="0;0;0.065;0.353553;0.612372;0.612372;-0.353553" duration="4" tolerance="0.02" angle_tolerance="0.2" avoid="{avoid}"/>
      <Gripper name="release_bottle" action="open"/>
      <ImpedanceMove name="back_off" goal="{bottle_pose}" offset="0;0.038971;0.0875;0.353553;0.612372;0.612372;-0.353553" duration="1" tolerance="0.01" angle_tolerance="0.1"/>
      <DmpSkill name="go_home" skill="go_home" goal="0.307;0;0.487;0;1;0;0" duration="2.5"/>
    </Sequence>
  </BehaviorTree>
</root>
