<?xml version="1.0"?>
<!-- Included by ../main.xml; its own include is relative to this file's directory. -->
<root BTCPP_format="4">
  <include path="approach.xml"/>
  <BehaviorTree ID="Grasp">
    <Sequence>
      <SubTree ID="Approach" _autoremap="true"/>
      <TestCondition id="has_target" value="{target}"/>
    </Sequence>
  </BehaviorTree>
</root>
