<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="A">
  <include path="cycle_b.xml"/>
  <BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
</root>
