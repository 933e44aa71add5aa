# Conformance: Sequence (memory: remembers the running child, never re-ticks earlier children).
# Follows BehaviorTree.CPP tests/gtest_sequence.cpp (SimpleSequenceTest.ConditionTrue,
# SimpleSequenceTest.ConditionTurnToFalse, SequenceTripleActionTest.TripleAction,
# ComplexSequence2ActionsTest.ConditionsTrue) and src/controls/sequence_node.cpp
# (SequenceNode::tick / halt; plain Sequence has asynch_=false, so it never yields),
# src/control_node.cpp (resetChildren halts only RUNNING children).
cases:
  - name: sequence_all_children_succeed_in_one_tick_in_both_modes
    # asynch_ == false: no wake-up yield between children, even with tickExactlyOnce().
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a"/>
          <TestAction id="b"/>
          <TestAction id="c"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 1 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 2, b_ticks: 2, c_ticks: 2 }

  - name: sequence_stops_at_the_first_failure_and_restarts_from_child_0
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a"/>
          <TestAction id="b" result="FAILURE"/>
          <TestAction id="c"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 0 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 2, b_ticks: 2, c_ticks: 0 }

  - name: sequence_condition_true_action_running
    # SimpleSequenceTest.ConditionTrue
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a" running="-1"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - expect_status: RUNNING
        expect_counters: { c_ticks: 1, a_starts: 1 }

  - name: sequence_condition_false_fails_without_ticking_the_action
    # SimpleSequenceTest.ConditionTurnToFalse
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a" running="-1"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { flag: false }
    ticks:
      - expect_status: FAILURE
        expect_counters: { c_ticks: 1, a_ticks: 0 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { c_ticks: 2, a_ticks: 0 }

  - name: sequence_memory_does_not_retick_completed_children_triple_action_once
    # SequenceTripleActionTest.TripleAction: the condition and every action are ticked
    # only while they are the current child (condition.tickCount() == 1).
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a1" running="2"/>
          <TestAction id="a2"/>
          <TestAction id="a3" running="2"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - expect_status: RUNNING
        expect_counters: { c_ticks: 1, a1_ticks: 1, a2_ticks: 0 }
      - expect_status: RUNNING
        expect_counters: { c_ticks: 1, a1_ticks: 2 }
      - expect_status: RUNNING
        expect_counters: { c_ticks: 1, a1_ticks: 3, a2_ticks: 1, a3_ticks: 1 }
      - expect_status: RUNNING
        expect_counters: { c_ticks: 1, a3_ticks: 2 }
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 1, a1_ticks: 3, a2_ticks: 1, a3_ticks: 3, a1_starts: 1, a3_starts: 1 }

  - name: sequence_memory_triple_action_exactly_once_same_ticks
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a1" running="2"/>
          <TestAction id="a2"/>
          <TestAction id="a3" running="2"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - { mode: exactly_once, expect_status: RUNNING }
      - { mode: exactly_once, expect_status: RUNNING }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a2_ticks: 1, a3_ticks: 1 }
      - { mode: exactly_once, expect_status: RUNNING }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c_ticks: 1, a1_ticks: 3, a2_ticks: 1, a3_ticks: 3 }

  - name: sequence_ignores_condition_flip_while_a_later_child_runs
    # Memory: the condition already succeeded, so turning it false does not stop the action.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a" running="2"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - expect_status: RUNNING
      - set: { flag: false }
        expect_status: RUNNING
        expect_counters: { c_ticks: 1, a_halts: 0 }
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 1, a_ticks: 3, a_halts: 0 }

  - name: sequence_running_child_failing_resets_and_next_tick_restarts_at_child_0
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a"/>
          <TestAction id="b" running="1" result="{res}"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { res: FAILURE }
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 1 }
      - expect_status: FAILURE
        expect_counters: { a_ticks: 1, b_ticks: 2, b_halts: 0 }
      - set: { res: SUCCESS }
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_starts: 2 }

  - name: nested_sequences_run_one_after_the_other
    # ComplexSequence2ActionsTest.ConditionsTrue: seq_2 starts only once seq_1 succeeded.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Sequence>
            <TestCondition id="c1" value="true"/>
            <TestAction id="a1" running="1"/>
          </Sequence>
          <Sequence>
            <TestCondition id="c2" value="true"/>
            <TestAction id="a2" running="1"/>
          </Sequence>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { c1_ticks: 1, a1_ticks: 1, c2_ticks: 0 }
      - expect_status: RUNNING
        expect_counters: { c1_ticks: 1, a1_ticks: 2, c2_ticks: 1, a2_ticks: 1 }
      - expect_status: SUCCESS
        expect_counters: { c1_ticks: 1, c2_ticks: 1, a2_ticks: 2 }

  - name: sequence_halt_halts_the_running_child_and_resets_the_index
    # SequenceNode::halt: current_child_idx_ = 0; ControlNode::halt -> resetChildren.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a"/>
          <TestAction id="b" running="-1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_starts: 1 }
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 0, b_halts: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_starts: 2, b_halts: 1 }

  - name: sequence_halt_of_an_idle_tree_halts_nothing
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a"/>
          <TestAction id="b"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 0, b_halts: 0, a_ticks: 0 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1 }

  - name: sequence_while_running_completes_all_running_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a" running="2"/>
          <TestAction id="b" running="1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: { a_ticks: 3, b_ticks: 2, a_starts: 1, b_starts: 1 }

  - name: sequence_while_running_stops_at_failure
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a" running="1"/>
          <TestAction id="b" running="1" result="FAILURE"/>
          <TestAction id="c"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: FAILURE
        expect_counters: { a_ticks: 2, b_ticks: 2, c_ticks: 0 }
