<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Switch2 variable="{v}" case_1="a" case_2="b">
      <AlwaysSuccess/>
      <AlwaysSuccess/>
    </Switch2>
  </BehaviorTree>
</root>
