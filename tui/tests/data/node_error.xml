<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Repeat num_cycles="{n}"><AlwaysSuccess/></Repeat>
  </BehaviorTree>
</root>
