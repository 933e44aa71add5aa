<?xml version="1.0" encoding="UTF-8"?>
<!-- Constructs of BT.CPP examples/t01_build_your_first_tree.cpp and t02_basic_ports.cpp:
     the explicit <Action ID=".."/> / <Control ID=".."> form next to the compact form,
     comments between nodes, BTCPP_format, and a single tree without main_tree_to_execute. -->
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Control ID="Sequence" name="root_sequence">
      <!-- explicit form -->
      <Action ID="Script" code="step := 1" name="first"/>
      <Condition ID="ScriptCondition" code="step == 1"/>
      <Decorator ID="Inverter">
        <Action ID="AlwaysFailure"/>
      </Decorator>
      <!-- compact form -->
      <Script code="step := step + 1"/>
      <SetBlackboard output_key="message" value="hello"/>
      <Action ID="SetBlackboard" output_key="copy" value="{message}"/>
      <AlwaysSuccess name="done"/>
    </Control>
  </BehaviorTree>
</root>
