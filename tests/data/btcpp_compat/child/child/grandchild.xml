<root BTCPP_format="4">
  <BehaviorTree ID="Grandchild">
    <SetBlackboard output_key="grandchild_done" value="true"/>
  </BehaviorTree>
</root>
