<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <!-- BT.CPP examples/t06_subtree_port_remapping.cpp and tests/gtest_subtree.cpp:
       several trees, SubTree port remapping (literal and {key}), {=}, _autoremap,
       and {@key} (the root blackboard) from inside a nested SubTree. -->
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code=" move_goal := 'kitchen'; counter := 0; cycles := 2; reps := 0 "/>
      <SubTree ID="MoveRobot" target="{move_goal}" result="{move_result}" mode="fast"/>
      <SubTree ID="Shared" counter="{=}"/>
      <SubTree ID="Auto" _autoremap="true"/>
      <SubTree ID="Isolated"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="MoveRobot">
    <Sequence>
      <ScriptCondition code="target == 'kitchen' &amp;&amp; mode == 'fast'"/>
      <SetBlackboard output_key="result" value="arrived"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="Shared">
    <Script code="counter += 1"/>
  </BehaviorTree>

  <BehaviorTree ID="Auto">
    <Sequence>
      <Script code="counter += 10"/>
      <SetBlackboard output_key="auto_written" value="yes"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="Isolated">
    <Sequence>
      <Script code="counter := 100"/>
      <SubTree ID="Deep"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="Deep">
    <Sequence>
      <Script code=" @from_deep := 'root'; @counter += 1000 "/>
      <Repeat num_cycles="{@cycles}">
        <Script code="@reps += 1"/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
</root>
