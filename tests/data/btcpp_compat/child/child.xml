<root BTCPP_format="4" main_tree_to_execute = "Child">
  <include path="child/grandchild.xml" />

  <BehaviorTree ID="Child">
    <Sequence>
      <SubTree ID="Grandchild" _autoremap="1"/>
      <Script code="child_done := true"/>
    </Sequence>
  </BehaviorTree>
</root>
