<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <TestCondition id="gate" value="{gate}"/>
      <TestAction id="work" running="2"/>
    </Sequence>
  </BehaviorTree>
</root>
