<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <TestAction iid="3"/>
  </BehaviorTree>
</root>
