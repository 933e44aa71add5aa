<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <SubTree ID="Grap"/>
  </BehaviorTree>
  <BehaviorTree ID="Grasp">
    <AlwaysSuccess/>
  </BehaviorTree>
</root>
