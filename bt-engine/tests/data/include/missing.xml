<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="M">
  <include path="nowhere/none.xml"/>
  <BehaviorTree ID="M"><AlwaysSuccess/></BehaviorTree>
</root>
