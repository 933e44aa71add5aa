<?xml version="1.0" encoding="UTF-8"?>
<!-- BT.CPP examples/t11_groot_howto.cpp and Groot2 exports: _description, a
     <BehaviorTree ID="Report">
    <Script code="out := goal"/>
  </BehaviorTree>

  <TreeNodesModel>
    <SubTree ID="Report">
      <input_port name="goal" default="home"/>
      <output_port name="out"/>
    </SubTree> with input_port/output_port/inout_port and MetadataFields. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree" _description="The main tree">
    <Sequence _description="does the work">
      <SubTree ID="Work" goal="{goal}" out="{out}"/>
      <Script code="after := out" _description="reads the output"/>
      <SubTree ID="Report" out="{where}"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="Work">
    <Script code="out := 'done'"/>
  </BehaviorTree>

  <BehaviorTree ID="Report">
    <Script code="out := goal"/>
  </BehaviorTree>

  <TreeNodesModel>
    <SubTree ID="Report">
      <input_port name="goal" default="home"/>
      <output_port name="out"/>
    </SubTree>
    <SubTree ID="Work">
      <input_port name="goal" default="home">where to go</input_port>
      <output_port name="out"/>
      <MetadataFields>
        <Metadata subcategory="demo"/>
        <Metadata author="hoi-bt"/>
      </MetadataFields>
    </SubTree>
    <Action ID="Script">
      <input_port name="code" type="std::string">the script</input_port>
    </Action>
    <Action ID="SetBlackboard">
      <inout_port name="output_key"/>
      <input_port name="value"/>
    </Action>
  </TreeNodesModel>
</root>
