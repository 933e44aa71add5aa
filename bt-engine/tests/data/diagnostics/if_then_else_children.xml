<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <IfThenElse>
        <AlwaysSuccess/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>
</root>
