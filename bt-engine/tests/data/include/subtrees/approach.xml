<?xml version="1.0"?>
<root BTCPP_format="4">
  <BehaviorTree ID="Approach">
    <TestAction id="approach" running="1"/>
  </BehaviorTree>
</root>
