<?xml version="1.0" encoding="UTF-8"?>
<!--
  Serving with several cups on the island (scenarios/two-cups.yaml): the robot pours into the
  cup the human holds. pour.xml already does so: its conditions match the class `cup`, and
  the detected hold writes the held instance to {cup} and its pose to {cup_pose}, which every
  pouring motion takes as its goal, while every motion keeps clear of the other cups. Several
  people holding cups are served one after the other in the order their holds began; the
  cups served and given up on are {served} and {failed} (instance lists). This file runs that
  tree as a SubTree, so {cup}, {cup_pose}, {served} and {failed} are visible here
  (auto-remapped) for a caller that wants them.

  hoi-bt run trees/pour-two-cups.xml, scenario scenarios/two-cups.yaml
-->
<root BTCPP_format="4" main_tree_to_execute="PourTwoCups">
  <include path="pour.xml"/>
  <BehaviorTree ID="PourTwoCups">
    <SubTree ID="Pour" name="serve_the_held_cup" _autoremap="true"/>
  </BehaviorTree>
</root>
