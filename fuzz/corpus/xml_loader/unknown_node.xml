<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <Sequenc/>
    </Sequence>
  </BehaviorTree>
</root>
