<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Repeat num_cycle="3">
      <AlwaysSuccess/>
    </Repeat>
  </BehaviorTree>
</root>
