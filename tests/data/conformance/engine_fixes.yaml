# Conformance cases that first failed against hoi-bt's engine (each a bug, now fixed; they
# guard against regressions). Expectations follow BehaviorTree.CPP 4.x; each case names the
# BT.CPP code that fixes it. The comments describe what hoi-bt did before each fix.
#
# Sources: src/xml_parsing.cpp at 2ed6d496 (XMLParser::PImpl::recursivelyCreateSubtree,
# createNodeFromXML), src/blackboard.cpp at c4b93cfd (Blackboard::getEntry),
# src/decorators/repeat_node.cpp at c4b93cfd (RepeatNode::tick),
# tests/gtest_reactive.cpp (Reactive.TwoAsyncNodesInReactiveSequence).
cases:
  # --- subtree.yaml ------------------------------------------------------------------------
  - name: subtree_autoremap_literal_stays_in_the_subtree_blackboard
    # recursivelyCreateSubtree, literal branch:
    #   // IMPORTANT: this must not be autoremapped!!!
    #   new_bb->enableAutoRemapping(false);
    #   new_bb->set(attr_name, static_cast<std::string>(attr_value));
    #   new_bb->enableAutoRemapping(do_autoremap);
    # The caller's entry of the same name is untouched. hoi-bt writes the literal through the
    # autoremap into the caller's (root) blackboard: root `flag` becomes true.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" _autoremap="true" flag="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: false }
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { flag: false }

  - name: subtree_autoremap_literal_does_not_create_a_caller_entry
    # Same code as above; hoi-bt creates root `flag` = true.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="Sub" _autoremap="true" flag="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_absent: [flag]

  - name: subtree_model_default_ignored_under_autoremap
    # recursivelyCreateSubtree: `if(it == subtree_remapping.end() && !do_autoremap)` — with
    # _autoremap the <TreeNodesModel> default is NOT inserted; `flag` is autoremapped to the
    # caller's entry (false) -> FAILURE. hoi-bt applies the default "true" -> SUCCESS (and
    # also writes it into the root blackboard, see the next case).
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag" default="true"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    setup: { flag: false }
    ticks:
      - expect_status: FAILURE
        expect_blackboard: { flag: false }

  - name: subtree_model_default_not_applied_under_autoremap_without_caller_entry
    # Same line; with no caller entry the key has no value -> FAILURE. hoi-bt: SUCCESS, and it
    # writes root `flag` = true. (Absence is not asserted: BT.CPP's createNodeFromXML creates
    # an empty `flag` entry in the root through the autoremap at instantiation.)
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <TreeNodesModel>
          <SubTree ID="Sub"><input_port name="flag" default="true"/></SubTree>
        </TreeNodesModel>
        <BehaviorTree ID="Main"><SubTree ID="Sub" _autoremap="true"/></BehaviorTree>
        <BehaviorTree ID="Sub"><TestCondition id="c" value="{flag}"/></BehaviorTree>
      </root>
    ticks:
      - expect_status: FAILURE

  - name: subtree_remap_to_a_root_key
    # `inner="{@flag}"` -> addSubtreeRemapping("inner", "@flag"); Blackboard::getEntry("inner")
    # follows internal_to_external_ to parent->getEntry("@flag"), and getEntry's
    #   // special syntax: "@" will always refer to the root BB
    #   if(StartWith(key, '@')) return rootBlackboard()->getEntry(key.substr(1, ...));
    # resolves it in the root. hoi-bt: the condition reads nothing -> FAILURE.
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="A"/></BehaviorTree>
        <BehaviorTree ID="A"><SubTree ID="B" inner="{@flag}"/></BehaviorTree>
        <BehaviorTree ID="B"><TestCondition id="c" value="{inner}"/></BehaviorTree>
      </root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS
      - set: { flag: false }
        expect_status: FAILURE

  - name: subtree_remap_to_a_root_key_from_the_main_tree
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main"><SubTree ID="B" inner="{@flag}"/></BehaviorTree>
        <BehaviorTree ID="B"><TestCondition id="c" value="{inner}"/></BehaviorTree>
      </root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS

  # --- load_errors.yaml --------------------------------------------------------------------
  - name: reactive_sequence_with_two_async_sequences_is_a_load_error
    # src/xml_parsing.cpp VerifyXML (ReactiveSequence branch): "A ReactiveSequence cannot have
    # more than one async child." — tests/gtest_reactive.cpp Reactive.TwoAsyncNodesInReactiveSequence:
    #   EXPECT_ANY_THROW(auto tree = factory.createTreeFromText(reactive_xml_text));
    # (bt-semantics.md 1.1.1: "ReactiveSequence may not have more than one AsyncSequence
    # child"). hoi-bt loads the tree.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="MainTree">
        <ReactiveSequence>
          <AsyncSequence name="first">
            <TestAction id="a"/><TestAction id="b"/><TestAction id="c"/>
          </AsyncSequence>
          <AsyncSequence name="second">
            <TestAction id="d"/><TestAction id="e"/><TestAction id="f"/>
          </AsyncSequence>
        </ReactiveSequence>
      </BehaviorTree></root>
    expect_load_error: true

  # --- decorators.yaml ---------------------------------------------------------------------
  - name: repeat_without_num_cycles_loads_and_errors_at_tick
    # createNodeFromXML has no check for absent input ports without default (it only fills in
    # defaults: "use default value if available for empty ports"), so the tree loads; then
    # RepeatNode::tick: `if(!getInput(NUM_CYCLES, num_cycles_)) throw RuntimeError("Missing
    # parameter [", NUM_CYCLES, "] in RepeatNode");`. hoi-bt rejects the tree at load time
    # ("`Repeat` is missing its required port `num_cycles`") — possibly a deliberate
    # stricter choice; the lead decides.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_counters: { a_ticks: 0 }

  - name: repeat_num_cycles_from_a_non_numeric_string_entry_is_a_tick_error
    # A std::string entry is a "universal donor": createNodeFromXML only rejects a type clash
    # when `port_type_mismatch && !string_input` (string_input = prev_info->type() ==
    # typeid(std::string)), so the tree loads; at tick, getInputStamped's parseString<int>("three")
    # throws inside its try/catch -> getInput fails -> RepeatNode::tick throws "Missing parameter
    # [num_cycles] in RepeatNode". hoi-bt refuses to build the tree: "blackboard entry `n` has
    # type `int`; cannot store string `three`".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="{n}"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    setup: { n: three }
    ticks:
      - expect_status: ERROR
        expect_counters: { a_ticks: 0 }
