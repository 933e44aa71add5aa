# Conformance: ReactiveSequence and ReactiveFallback (no memory: restart from child 0 every
# tick; a RUNNING child makes them halt every other child; a completion resets all children).
# Follows BehaviorTree.CPP tests/gtest_reactive.cpp (Reactive.RunningChildren,
# Reactive.TwoAsyncNodesInReactiveSequence is in load_errors.yaml), tests/gtest_sequence.cpp
# (ComplexSequenceTest.ComplexSequenceConditionsTrue, .ComplexSequenceConditions1ToFalse,
# .ComplexSequenceConditions2ToFalse), tests/gtest_fallback.cpp (ReactiveFallbackTest.Condition1ToTrue,
# .Condition2ToTrue) and src/controls/reactive_sequence.cpp, src/controls/reactive_fallback.cpp
# (at 97a434d7): RUNNING -> haltChild(i) for every i != index ("new first": the new child is
# ticked before the others are halted); FAILURE/SUCCESS -> resetChildren().
cases:
  - name: reactive_running_children_exactly_once_needs_three_ticks
    # Reactive.RunningChildren, ticked with tickExactlyOnce(): the AsyncSequence yields after
    # TestD and TestE, so the (synchronous) first Sequence is re-ticked 3 times.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="MainTree">
        <ReactiveSequence>
          <Sequence name="first">
            <TestAction id="a"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </Sequence>
          <AsyncSequence name="second">
            <TestAction id="d"/>
            <TestAction id="e"/>
            <TestAction id="f"/>
          </AsyncSequence>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, d_ticks: 1, e_ticks: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, d_ticks: 1, e_ticks: 1, f_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 3, b_ticks: 3, c_ticks: 3, d_ticks: 1, e_ticks: 1, f_ticks: 1 }

  - name: reactive_running_children_once_completes_in_one_step_with_same_counts
    # Same tree with tickOnce(): the wake-ups make tickRoot re-tick at once (bt_factory.cpp
    # Tree::tickRoot inner loop), so the counters are those of three root ticks.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="MainTree">
        <ReactiveSequence>
          <Sequence name="first">
            <TestAction id="a"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </Sequence>
          <AsyncSequence name="second">
            <TestAction id="d"/>
            <TestAction id="e"/>
            <TestAction id="f"/>
          </AsyncSequence>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 3, b_ticks: 3, c_ticks: 3, d_ticks: 1, e_ticks: 1, f_ticks: 1 }

  - name: reactive_sequence_reticks_the_condition_every_tick
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a" running="2"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - expect_status: RUNNING
        expect_counters: { c_ticks: 1, a_ticks: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c_ticks: 2, a_ticks: 2, a_starts: 1 }
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 3, a_ticks: 3, a_starts: 1, a_halts: 0 }

  - name: reactive_sequence_condition_flip_halts_the_running_action_and_restarts_later
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - expect_status: RUNNING
      - expect_status: RUNNING
        expect_counters: { c_ticks: 2, a_starts: 1 }
      - set: { flag: false }
        expect_status: FAILURE
        expect_counters: { c_ticks: 3, a_ticks: 2, a_halts: 1 }
      - expect_status: FAILURE
        expect_counters: { c_ticks: 4, a_ticks: 2, a_halts: 1 }
      - set: { flag: true }
        mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c_ticks: 5, a_ticks: 3, a_starts: 2, a_halts: 1 }

  - name: reactive_sequence_nested_conditions_true_action_running
    # ComplexSequenceTest.ComplexSequenceConditionsTrue
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <Sequence>
            <TestCondition id="c1" value="{f1}"/>
            <TestCondition id="c2" value="{f2}"/>
          </Sequence>
          <TestAction id="a" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { f1: true, f2: true }
    ticks:
      - expect_status: RUNNING
        expect_counters: { c1_ticks: 1, c2_ticks: 1, a_starts: 1 }
      - expect_status: RUNNING
        expect_counters: { c1_ticks: 2, c2_ticks: 2, a_ticks: 2, a_starts: 1 }

  - name: reactive_sequence_nested_condition_1_to_false_halts_action
    # ComplexSequenceTest.ComplexSequenceConditions1ToFalse
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <Sequence>
            <TestCondition id="c1" value="{f1}"/>
            <TestCondition id="c2" value="{f2}"/>
          </Sequence>
          <TestAction id="a" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { f1: true, f2: true }
    ticks:
      - expect_status: RUNNING
      - set: { f1: false }
        expect_status: FAILURE
        expect_counters: { c1_ticks: 2, c2_ticks: 1, a_ticks: 1, a_halts: 1 }

  - name: reactive_sequence_nested_condition_2_to_false_halts_action
    # ComplexSequenceTest.ComplexSequenceConditions2ToFalse
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <Sequence>
            <TestCondition id="c1" value="{f1}"/>
            <TestCondition id="c2" value="{f2}"/>
          </Sequence>
          <TestAction id="a" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { f1: true, f2: true }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - set: { f2: false }
        mode: exactly_once
        expect_status: FAILURE
        expect_counters: { c1_ticks: 2, c2_ticks: 2, a_ticks: 1, a_halts: 1 }

  - name: reactive_sequence_alternating_running_children_restart_and_halt
    # When child 1 runs, child 0 is reset; next tick child 0 starts again (RUNNING) and then
    # child 1 is halted. ReactiveSequence::throw_if_multiple_running is false by default.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestAction id="a" running="1"/>
          <TestAction id="b" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_starts: 1, b_starts: 0 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 2, a_starts: 1, b_starts: 1, a_halts: 0 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 3, a_starts: 2, b_ticks: 1, b_halts: 1 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 4, b_starts: 2, b_halts: 1, a_halts: 0 }

  - name: reactive_sequence_synchronous_children_complete_in_one_exactly_once_tick
    # Reactive nodes never yield.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="true"/>
          <AlwaysSuccess/>
          <TestAction id="a"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c_ticks: 1, a_ticks: 1 }
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 2, a_ticks: 2 }

  - name: reactive_sequence_failure_of_a_later_child_fails_and_restarts_from_child_0
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="true"/>
          <TestAction id="a" running="1" result="FAILURE"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - expect_status: FAILURE
        expect_counters: { c_ticks: 2, a_ticks: 2, a_halts: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c_ticks: 3, a_starts: 2 }

  - name: reactive_sequence_halt_step_halts_the_running_child
    # ReactiveSequence::halt: running_child_ = -1; ControlNode::halt.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="true"/>
          <TestAction id="a" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 1 }
      - expect_status: RUNNING
        expect_counters: { c_ticks: 2, a_starts: 2 }

  - name: reactive_sequence_while_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="true"/>
          <TestAction id="a" running="3"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: { c_ticks: 4, a_ticks: 4, a_starts: 1 }

  - name: reactive_fallback_condition_1_to_true_halts_the_action
    # ReactiveFallbackTest.Condition1ToTrue
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="c1" value="{f1}"/>
          <TestCondition id="c2" value="{f2}"/>
          <TestAction id="a" running="-1"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    setup: { f1: false, f2: false }
    ticks:
      - expect_status: RUNNING
        expect_counters: { c1_ticks: 1, c2_ticks: 1, a_starts: 1 }
      - set: { f1: true }
        expect_status: SUCCESS
        expect_counters: { c1_ticks: 2, c2_ticks: 1, a_ticks: 1, a_halts: 1 }

  - name: reactive_fallback_condition_2_to_true_halts_the_action
    # ReactiveFallbackTest.Condition2ToTrue
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="c1" value="{f1}"/>
          <TestCondition id="c2" value="{f2}"/>
          <TestAction id="a" running="-1"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    setup: { f1: false, f2: false }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c1_ticks: 2, c2_ticks: 2, a_ticks: 2, a_starts: 1 }
      - set: { f2: true }
        mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c1_ticks: 3, c2_ticks: 3, a_ticks: 2, a_halts: 1 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c1_ticks: 4, c2_ticks: 4, a_ticks: 2, a_starts: 1 }

  - name: reactive_fallback_all_children_fail
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="c" value="false"/>
          <TestAction id="a" running="1" result="FAILURE"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - expect_status: FAILURE
        expect_counters: { c_ticks: 2, a_ticks: 2, a_starts: 1 }
      - expect_status: RUNNING
        expect_counters: { c_ticks: 3, a_starts: 2 }

  - name: reactive_fallback_halt_step_halts_the_running_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="c" value="false"/>
          <TestAction id="a" running="-1"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 1, c_ticks: 1 }

  - name: reactive_fallback_while_running_until_action_succeeds
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="c" value="false"/>
          <TestAction id="a" running="2"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: { c_ticks: 3, a_ticks: 3 }

  - name: reactive_fallback_running_earlier_child_halts_a_later_running_child
    # Child 0 starts RUNNING again after child 1 was running: child 1 is halted (haltChild(i)
    # for i != index).
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestAction id="a" running="{ra}" result="FAILURE"/>
          <TestAction id="b" running="-1"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    setup: { ra: 0 }
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_starts: 1 }
      - set: { ra: 1 }
        expect_status: RUNNING
        expect_counters: { a_starts: 2, b_ticks: 1, b_halts: 1 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 3, a_starts: 2, b_starts: 2, b_halts: 1 }

  - name: reactive_fallback_halt_propagates_through_a_running_sequence
    # resetChildren -> haltNode on the RUNNING Sequence -> SequenceNode::halt -> resetChildren
    # halts its RUNNING grandchild; the Sequence's index is reset, so `a` runs again later.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="done" value="{done}"/>
          <Sequence>
            <TestAction id="a"/>
            <TestAction id="b" running="-1"/>
          </Sequence>
        </ReactiveFallback>
      </BehaviorTree></root>
    setup: { done: false }
    ticks:
      - expect_status: RUNNING
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 2 }
      - set: { done: true }
        expect_status: SUCCESS
        expect_counters: { b_halts: 1, a_halts: 0, a_ticks: 1 }
      - set: { done: false }
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_starts: 2 }

  - name: reactive_sequence_running_first_child_blocks_later_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestAction id="a" running="1"/>
          <TestCondition id="c" value="false"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1, c_ticks: 0 }
      - expect_status: FAILURE
        expect_counters: { a_ticks: 2, c_ticks: 1, a_halts: 0 }
