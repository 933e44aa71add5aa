# Conformance: SubTree — transparency, blackboard scoping and remapping.
# Follows BehaviorTree.CPP tests/gtest_subtree.cpp (SubTree.SiblingPorts_Issue_72,
# SubTree.GoodRemapping, SubTree.SubtreePlusA, SubTree.SubtreePlusB, SubTree.SubtreePlusD,
# SubTree.SubtreeNav2_Issue563, SubTree.SubtreeNav2_Issue724, SubTree.SubtreeModels,
# SubTree.PrivateAutoRemapping) and src/xml_parsing.cpp recursivelyCreateSubtree (a new
# blackboard per SubTree instance; `{x}` values -> addSubtreeRemapping, other values are
# literals set in the subtree's own blackboard with auto-remapping disabled; the
# <TreeNodesModel> defaults are applied only when the port is not remapped and
# _autoremap is false), src/decorators/subtree_node.cpp (status forwarded unchanged),
# src/blackboard.cpp (autoremap skips keys starting with '_'; '@' prefix = root blackboard).
cases:
  - name: subtree_is_transparent_for_running_and_result
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestAction id="a" running="1" result="FAILURE"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
      - expect_status: FAILURE
        expect_counters: { a_ticks: 2, a_starts: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_starts: 2 }

  - name: subtree_halt_reaches_the_running_action_inside
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <Sequence>
            <TestAction id="before"/>
            <SubTree ID="Sub"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Sub"><TestAction id="a" running="-1"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 1, before_halts: 0 }
      - expect_status: RUNNING
        expect_counters: { before_ticks: 2, a_starts: 2 }

  - name: subtree_reactive_parent_halts_the_subtree_when_condition_flips
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <ReactiveSequence>
            <TestCondition id="c" value="{go}"/>
            <SubTree ID="Sub"/>
          </ReactiveSequence>
        </BehaviorTree>
        <BehaviorTree ID="Sub"><TestAction id="a" running="-1"/></BehaviorTree>
      </root>
    setup: { go: true }
    ticks:
      - expect_status: RUNNING
      - set: { go: false }
        expect_status: FAILURE
        expect_counters: { a_halts: 1, c_ticks: 2 }

  - name: subtree_without_remapping_does_not_see_the_parent_blackboard
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: true }
    ticks:
      - expect_status: FAILURE
        expect_counters: { c_ticks: 1 }

  - name: subtree_remapped_port_reads_the_outer_key_lazily
    # GoodRemapping / SiblingPorts_Issue_72: param="{myParam}".
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" flag="{outer}"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { outer: true }
    ticks:
      - expect_status: SUCCESS
      - set: { outer: false }
        expect_status: FAILURE
        expect_counters: { c_ticks: 2 }
        expect_absent: [flag]

  - name: subtree_remapped_key_absent_outside_reads_as_missing
    # BadRemapping: the remapped outer entry does not exist -> the condition's key is missing.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" flag="{outer}"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    ticks:
      # (BT.CPP creates an empty `outer` entry at instantiation — createEntryImpl follows the
      # remap — so only `flag` is checked for absence.)
      - expect_status: FAILURE
        expect_absent: [flag]
      - set: { outer: true }
        expect_status: SUCCESS

  - name: subtree_literal_is_stored_in_the_subtree_only
    # SubtreePlusA: param="World" is a literal in the subtree's blackboard; the caller's
    # entry of the same name is neither read nor changed.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" flag="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: false }
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { flag: false }

  - name: subtree_literal_does_not_leak_into_the_caller
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" flag="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_absent: [flag]

  - name: subtree_remap_shorthand_equals_sign_means_same_key
    # recursivelyCreateSubtree: attr_value "{=}" becomes "{attr_name}".
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" flag="{=}"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS
      - set: { flag: false }
        expect_status: FAILURE

  - name: subtree_two_instances_have_separate_blackboards
    # SiblingPorts_Issue_72 / SubtreePlusA: the same subtree instantiated with different
    # remaps/literals.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <Fallback>
            <SubTree ID="Sub" flag="false"/>
            <SubTree ID="Sub" flag="{yes}"/>
          </Fallback>
        </BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { yes: true }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 2 }
      - set: { yes: false }
        mode: exactly_once
        expect_status: FAILURE
        expect_counters: { c_ticks: 4 }

  - name: subtree_autoremap_reads_the_same_key_outside
    # SubtreePlusA third instance / SubtreePlusD: _autoremap="1".
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS
      - set: { flag: false }
        expect_status: FAILURE

  - name: subtree_autoremap_skips_private_underscore_keys
    # PrivateAutoRemapping: keys starting with '_' are not autoremapped.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Sub">
          <Sequence>
            <TestCondition id="pub" value="{flag}"/>
            <TestCondition id="priv" value="{_flag}"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: { flag: true, _flag: true }
    ticks:
      - expect_status: FAILURE
        expect_counters: { pub_ticks: 1, priv_ticks: 1 }

  - name: subtree_autoremap_explicit_remap_and_literal_win
    # SubtreePlusB: _autoremap="1" param1="{myParam}" param2="Straight Talking".
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <SubTree ID="Sub" _autoremap="true" p1="{other}" p2="true"/>
        </BehaviorTree>
        <BehaviorTree ID="Sub">
          <Sequence>
            <TestCondition id="c1" value="{p1}"/>
            <TestCondition id="c2" value="{p2}"/>
            <TestCondition id="c3" value="{p3}"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: { p1: false, other: true, p2: false, p3: true }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { c1_ticks: 1, c2_ticks: 1, c3_ticks: 1 }

  - name: subtree_autoremap_chains_through_nested_subtrees
    # SubtreeNav2_Issue563: Tree1 -> Tree2 -> Tree3 -> Talker, all _autoremap.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Tree1">
        <BehaviorTree ID="Tree1"><SubTree ID="Tree2" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Tree2"><SubTree ID="Tree3" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Tree3"><SubTree ID="Talker" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Talker"><TestCondition id="c" value="{the_message}"/></BehaviorTree>
      </root>
    setup: { the_message: true }
    ticks:
      - expect_status: SUCCESS

  - name: subtree_explicit_remaps_chain_through_nested_subtrees
    # SubtreeNav2_Issue724: ros_node="{ros_node}" at every level.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Tree1">
        <BehaviorTree ID="Tree1"><SubTree ID="Tree2" x="{outer}"/></BehaviorTree>
        <BehaviorTree ID="Tree2"><SubTree ID="Tree3" y="{x}"/></BehaviorTree>
        <BehaviorTree ID="Tree3"><TestAction id="a" result="{y}"/></BehaviorTree>
      </root>
    setup: { outer: FAILURE }
    ticks:
      - expect_status: FAILURE
      - set: { outer: SUCCESS }
        expect_status: SUCCESS
        expect_counters: { a_ticks: 2 }

  - name: subtree_root_key_with_at_prefix_bypasses_scoping
    # '{@key}' resolves in the root blackboard from any depth (Blackboard::getEntry '@').
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="A"/></BehaviorTree>
        <BehaviorTree ID="A">
          <Sequence>
            <TestCondition id="in_a" value="{@flag}"/>
            <SubTree ID="B"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="B"><TestCondition id="in_b" value="{@flag}"/></BehaviorTree>
      </root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { in_a_ticks: 1, in_b_ticks: 1 }
      - set: { flag: false }
        expect_status: FAILURE
        expect_counters: { in_a_ticks: 2, in_b_ticks: 1 }

  - name: subtree_model_default_literal_applies_when_not_remapped
    # SubtreeModels: <input_port name="in_value" default="42"/>.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag" default="true"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: false }
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { flag: false }

  - name: subtree_model_default_remap_applies_when_not_remapped
    # SubtreeModels: <output_port name="out_result" default="{output}"/>.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag" default="{outer}"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { outer: true }
    ticks:
      - expect_status: SUCCESS
      - set: { outer: false }
        expect_status: FAILURE

  - name: subtree_model_default_yields_to_an_explicit_remap
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag" default="true"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub" flag="{outer}"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { outer: false }
    ticks:
      - expect_status: FAILURE

  - name: subtree_model_mandatory_port_satisfied_by_remap
    # SubtreeModels: in_name (no default) remapped with in_name="{my_name}".
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub" flag="{outer}"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { outer: true }
    ticks:
      - expect_status: SUCCESS

  - name: subtree_model_mandatory_port_satisfied_by_autoremap
    # xml_parsing.cpp: the mandatory-port check is skipped when do_autoremap.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS

  - name: subtree_yield_inside_propagates_exactly_once
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
        <BehaviorTree ID="Sub">
          <AsyncSequence><TestAction id="a"/><TestAction id="b"/></AsyncSequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { b_ticks: 1 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 2, b_ticks: 2 }

  - name: subtree_numeric_literal_feeds_a_typed_port
    # Literal "2" stored in the subtree blackboard (4.10: as a number,
    # gtest_subtree.cpp LiteralNumericPortsPreserveType) and read by Repeat's int port.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" n="2"/></BehaviorTree>
        <BehaviorTree ID="Sub"><Repeat num_cycles="{n}"><TestAction id="a"/></Repeat></BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 2 }

  - name: subtree_name_attribute_is_not_a_remapping
    # recursivelyCreateSubtree skips attributes for which IsAllowedPortName() is false
    # ("name", "ID", "_autoremap", ...).
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" name="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{name}"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { c_ticks: 1 }

  - name: subtree_autoremap_false_is_like_no_autoremap
    # SubtreeIssue592: _autoremap="false" with an explicit remap.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <Sequence>
            <SubTree ID="Sub" _autoremap="false" flag="{outer}"/>
            <SubTree ID="Other" _autoremap="false"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
        <BehaviorTree ID="Other"><TestCondition id="d" value="{flag}"/></BehaviorTree>
      </root>
    setup: { outer: true, flag: true }
    ticks:
      - expect_status: FAILURE
        expect_counters: { c_ticks: 1, d_ticks: 1 }

  - name: subtree_model_does_not_restrict_other_remappings
    # createNodeFromXML looks up the manifest by the subtree ID (none registered), so no
    # "not in the providedPorts()" check applies to <SubTree> attributes.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel><SubTree ID="Sub"><input_port name="flag" default="true"/></SubTree></TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub" extra="1"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS

  - name: main_tree_case_field_overrides_main_tree_to_execute
    # XMLParser::instantiateTree: a main_tree_ID passed to createTree() wins over the attribute.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="A">
        <BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
        <BehaviorTree ID="B"><AlwaysFailure/></BehaviorTree>
      </root>
    main_tree: B
    ticks:
      - expect_status: FAILURE

  - name: single_tree_without_an_id_is_the_main_tree
    # VerifyXML: ID is mandatory only with more than one <BehaviorTree>.
    xml: |
      <root BTCPP_format="4"><BehaviorTree><TestAction id="a"/></BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }

  - name: main_tree_case_field_selects_the_tree
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="First"><AlwaysFailure/></BehaviorTree>
        <BehaviorTree ID="Second"><SubTree ID="First"/></BehaviorTree>
      </root>
    main_tree: Second
    ticks:
      - expect_status: FAILURE

  - name: main_tree_to_execute_attribute_selects_the_tree
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Second">
        <BehaviorTree ID="First"><TestAction id="first"/></BehaviorTree>
        <BehaviorTree ID="Second"><TestAction id="second"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { first_ticks: 0, second_ticks: 1 }

  - name: single_tree_without_main_tree_to_execute_is_the_main_tree
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Only"><TestAction id="a"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }
