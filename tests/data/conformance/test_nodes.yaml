# Conformance: the test nodes (TestAction, TestCondition) and the constant leaves.
# TestAction/TestCondition are hoi-bt's own testing aids; their contract is
# reference/tree-tests.md ("Test nodes"). They model BehaviorTree.CPP's StatefulActionNode
# (src/action_node.cpp: onStart from IDLE, onRunning while RUNNING, onHalted only when
# halted while RUNNING) and ConditionNode, and play the role of the mocks in
# tests/src/action_test_node.cpp / condition_test_node.cpp.
# AlwaysSuccess/AlwaysFailure: src/actions/always_success_node.h, always_failure_node.h.
# Root reset after completion: src/bt_factory.cpp Tree::tickRoot (isStatusCompleted ->
# rootNode()->resetStatus()).
cases:
  - name: action_defaults_succeed_on_the_first_tick_in_both_modes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, a_starts: 1, a_halts: 0, never_touched_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 2, a_starts: 2, a_halts: 0 }

  - name: action_result_failure_without_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" result="FAILURE"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 1, a_starts: 1 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 2, a_starts: 2 }

  - name: action_running_2_is_running_on_two_ticks_then_completes_once_mode
    # RUNNING on exactly N ticks, the starting tick included; a StatefulActionNode emits no
    # wake-up, so tickOnce() does not re-tick it.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="2" result="FAILURE"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1, a_starts: 1 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 2, a_starts: 1 }
      - expect_status: FAILURE
        expect_counters: { a_ticks: 3, a_starts: 1, a_halts: 0 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 4, a_starts: 2 }

  - name: action_running_2_is_running_on_two_ticks_then_completes_exactly_once_mode
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="2"/>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, a_starts: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 3, a_starts: 1 }

  - name: action_result_is_read_when_it_completes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="1" result="{res}"/>
      </BehaviorTree></root>
    setup: { res: SUCCESS }
    ticks:
      - expect_status: RUNNING
      - set: { res: FAILURE }
        expect_status: FAILURE
        expect_counters: { a_ticks: 2, a_starts: 1 }

  - name: action_running_forever_until_halted_then_restarts
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="-1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
      - expect_status: RUNNING
        expect_counters: { a_ticks: 3, a_starts: 1, a_halts: 0 }
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_ticks: 3, a_halts: 1 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 4, a_starts: 2, a_halts: 1 }

  - name: action_halted_when_not_running_counts_no_halt
    # StatefulActionNode::halt calls onHalted only if status()==RUNNING (src/action_node.cpp).
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 0, a_ticks: 1 }

  - name: action_while_running_ticks_until_completion
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="3"/>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: { a_ticks: 4, a_starts: 1 }

  - name: condition_follows_its_blackboard_value_each_tick
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestCondition id="c" value="{flag}"/>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 1 }
      - set: { flag: false }
        mode: exactly_once
        expect_status: FAILURE
        expect_counters: { c_ticks: 2 }
      - set: { flag: true }
        mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c_ticks: 3 }

  - name: condition_on_a_missing_key_fails
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestCondition id="c" value="{nowhere}"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { c_ticks: 1 }

  - name: condition_literal_true_and_false
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestCondition id="t" value="true"/>
          <TestCondition id="f" value="false"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { t_ticks: 1, f_ticks: 1 }

  - name: always_success_and_always_failure_in_both_modes
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <Sequence>
            <AlwaysSuccess/>
            <Inverter><AlwaysFailure/></Inverter>
            <TestAction id="after"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { after_ticks: 1 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { after_ticks: 2 }

  - name: always_failure_as_root_in_both_modes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><AlwaysFailure/></BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
      - mode: exactly_once
        expect_status: FAILURE
      - mode: while_running
        expect_status: FAILURE

  - name: explicit_action_condition_control_elements_work_like_compact_ones
    # xml_parsing.cpp createNodeFromXML: <Action ID="..."/>, <Condition ID>, <Control ID> are
    # the explicit form of the same nodes.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Control ID="Sequence">
          <Action ID="TestAction" id="a"/>
          <Condition ID="TestCondition" id="c" value="true"/>
          <Decorator ID="Inverter"><Action ID="AlwaysFailure"/></Decorator>
        </Control>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, c_ticks: 1 }
