<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <AlwaysSuccess _skipIf="x == ) 1"/>
    </Sequence>
  </BehaviorTree>
</root>
