<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Parallel success_count="3" failure_count="1">
      <AlwaysSuccess/>
      <AlwaysSuccess/>
    </Parallel>
  </BehaviorTree>
</root>
