# Conformance: trees that must fail to load (BehaviorTree.CPP throws at
# registerBehaviorTreeFromText / createTree).
# Follows src/xml_parsing.cpp (VerifyXML: root element, child counts of Decorator/Control/
# Action/Condition/SubTree and <BehaviorTree>; "Node not recognized"; ports not in
# providedPorts(); a literal that convertFromString cannot convert; undefined SubTree ID;
# "Recursive behavior tree cycle detected"; the <TreeNodesModel> "mandatory port ... you are
# not remapping it"; "[main_tree_to_execute] was not specified correctly"),
# tests/gtest_duplicate_tree.cpp (DuplicateBehaviorTreeId.DuplicateIdWithinSameText),
# tests/gtest_factory.cpp, tests/gtest_subtree.cpp (SubTree.SubtreeModels),
# tests/gtest_ports.cpp. `TestAction id` being required is hoi-bt's own contract
# (reference/tree-tests.md).
cases:
  - name: unknown_node_type
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Sequenc><AlwaysSuccess/></Sequenc></BehaviorTree></root>
    expect_load_error: true

  - name: unknown_node_nested_deep
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence><Inverter><Fallback><NoSuchNode/></Fallback></Inverter></Sequence>
      </BehaviorTree></root>
    expect_load_error: true

  - name: unknown_port_on_a_leaf
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><AlwaysSuccess foo="1"/></BehaviorTree></root>
    expect_load_error: true

  - name: unknown_port_on_test_action
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><TestAction id="a" runing="2"/></BehaviorTree></root>
    expect_load_error: true

  - name: unknown_port_on_a_control
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence num_cycles="2"><AlwaysSuccess/></Sequence>
      </BehaviorTree></root>
    expect_load_error: true

  - name: decorator_with_two_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Inverter><AlwaysSuccess/><AlwaysFailure/></Inverter>
      </BehaviorTree></root>
    expect_load_error: true

  - name: decorator_without_a_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Repeat num_cycles="2"/></BehaviorTree></root>
    expect_load_error: true

  - name: control_without_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence/></BehaviorTree></root>
    expect_load_error: true

  - name: reactive_fallback_without_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><ReactiveFallback/></BehaviorTree></root>
    expect_load_error: true

  - name: action_with_a_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess><AlwaysFailure/></AlwaysSuccess>
      </BehaviorTree></root>
    expect_load_error: true

  - name: condition_with_a_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestCondition id="c" value="true"><AlwaysFailure/></TestCondition>
      </BehaviorTree></root>
    expect_load_error: true

  - name: subtree_element_with_a_child
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub"><AlwaysSuccess/></SubTree></BehaviorTree>
        <BehaviorTree ID="Sub"><AlwaysSuccess/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: behavior_tree_with_two_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><AlwaysSuccess/><AlwaysFailure/></BehaviorTree></root>
    expect_load_error: true

  - name: test_action_without_id
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><TestAction running="1"/></BehaviorTree></root>
    expect_load_error: true

  - name: repeat_num_cycles_not_an_integer
    # "The port with name "num_cycles" and value "three" can not be converted to int".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="three"><AlwaysSuccess/></Repeat>
      </BehaviorTree></root>
    expect_load_error: true

  - name: test_action_running_not_an_integer
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><TestAction id="a" running="soon"/></BehaviorTree></root>
    expect_load_error: true

  - name: subtree_id_not_defined
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><SubTree ID="Missing"/></BehaviorTree></root>
    expect_load_error: true

  - name: subtree_includes_itself
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence><AlwaysSuccess/><SubTree ID="Main"/></Sequence>
      </BehaviorTree></root>
    expect_load_error: true

  - name: subtrees_include_each_other
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="A"/></BehaviorTree>
        <BehaviorTree ID="A"><Inverter><SubTree ID="B"/></Inverter></BehaviorTree>
        <BehaviorTree ID="B"><SubTree ID="A"/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: duplicate_behavior_tree_id_in_one_text
    # DuplicateBehaviorTreeId.DuplicateIdWithinSameText
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="foo">
        <BehaviorTree ID="foo"><AlwaysSuccess/></BehaviorTree>
        <BehaviorTree ID="foo"><AlwaysFailure/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: two_trees_and_no_main_tree
    # Tree::instantiateTree: no main_tree_to_execute and more than one tree.
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
        <BehaviorTree ID="B"><AlwaysFailure/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: main_tree_to_execute_names_no_tree
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Nope">
        <BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
        <BehaviorTree ID="B"><AlwaysFailure/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: subtree_model_mandatory_port_not_remapped
    # SubtreeModels / xml_parsing.cpp: "is defining a mandatory port called [flag], but you are
    # not remapping it".
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: subtree_model_mandatory_port_not_remapped_in_a_nested_instance
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main">
          <Sequence>
            <SubTree ID="Sub" flag="{x}"/>
            <SubTree ID="Sub"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: document_root_is_not_root
    xml: |
      <tree BTCPP_format="4"><BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree></tree>
    expect_load_error: true

  - name: compact_element_with_an_id_attribute
    # createNodeFromXML: "Attribute [ID] is not allowed in <Sequence>".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence ID="Sequence"><AlwaysSuccess/></Sequence>
      </BehaviorTree></root>
    expect_load_error: true

  - name: explicit_element_without_an_id_attribute
    # createNodeFromXML: "Attribute [ID] is mandatory in <Action>".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Action id="a"/></BehaviorTree></root>
    expect_load_error: true

  - name: tree_id_uses_a_registered_node_name
    # VerifyXML: "The attribute [ID] of tag <BehaviorTree> must not use the name of a
    # registered Node" (and the same for <SubTree ID>).
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Inverter"/></BehaviorTree>
        <BehaviorTree ID="Inverter"><AlwaysSuccess/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: subtree_without_an_id
    # VerifyXML: "The tag <SubTree> must have the attribute [ID]".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><SubTree/></BehaviorTree></root>
    expect_load_error: true

  - name: two_tree_nodes_models
    # VerifyXML: "Only a single node <TreeNodesModel> is supported".
    xml: |
      <root BTCPP_format="4">
        <TreeNodesModel><SubTree ID="Sub"/></TreeNodesModel>
        <TreeNodesModel><SubTree ID="Other"/></TreeNodesModel>
        <BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: two_trees_without_ids
    # VerifyXML: "The tag <BehaviorTree> must have the attribute [ID]" when there are several.
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree><AlwaysSuccess/></BehaviorTree>
        <BehaviorTree><AlwaysFailure/></BehaviorTree>
      </root>
    expect_load_error: true

  - name: missing_btcpp_format_is_only_a_warning
    # loadDocImpl: a missing BTCPP_format prints a warning; the tree loads.
    xml: |
      <root><BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
