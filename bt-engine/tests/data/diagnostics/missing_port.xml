<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <AlwaysSuccess/>
      <TestAction running="2"/>
    </Sequence>
  </BehaviorTree>
</root>
