<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="subtrees/grasp.xml"/>
  <BehaviorTree ID="Main">
    <Sequence>
      <SubTree ID="Grasp" target="{cup}"/>
      <TestAction id="after"/>
    </Sequence>
  </BehaviorTree>
</root>
