<root BTCPP_format="4">
  <BehaviorTree ID="Inner">
    <Sequenc/>
  </BehaviorTree>
</root>
