<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Sequenc/>
      <Repeat num_cycles="three"><AlwaysSuccess/></Repeat>
    </Sequence>
  </BehaviorTree>
</root>
