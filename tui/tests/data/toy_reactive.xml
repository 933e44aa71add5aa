<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveSequence name="root">
      <AlwaysSuccess name="check"/>
      <Sequence name="job">
        <TestAction id="work" running="-1"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
</root>
