<root BTCPP_format="4" main_tree_to_execute = "Parent">
  <!-- BT.CPP tests/trees/parent_include_child_include_child.xml: an include path relative to
       this file, whose target includes another file relative to itself. -->
  <include path="child/child.xml" />

  <BehaviorTree ID="Parent">
    <Sequence>
      <SubTree ID="Child" _autoremap="true"/>
      <Script code="parent_done := true"/>
    </Sequence>
  </BehaviorTree>
</root>
