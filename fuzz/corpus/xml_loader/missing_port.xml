<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <AlwaysSuccess/>
      <Repeat>
        <AlwaysSuccess/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
</root>
