<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence name="main">
      <Script name="count" code="counter := 5567"/>
      <SubTree ID="Grasp" name="grasp"/>
      <Fallback name="recover">
        <SubTree ID="Grasp"/>
        <AlwaysSuccess name="done"/>
      </Fallback>
      <KeepRunningUntilFailure name="forever">
        <Sleep name="wait_a_bit" msec="200"/>
      </KeepRunningUntilFailure>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Grasp">
    <Sequence name="grasp_seq">
      <Script name="aim" code="target := 'mug'"/>
      <AlwaysSuccess name="close"/>
    </Sequence>
  </BehaviorTree>
</root>
