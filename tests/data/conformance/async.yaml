# Conformance: AsyncSequence and AsyncFallback — the hidden wake-up "yield".
# Follows src/controls/sequence_node.cpp and src/controls/fallback_node.cpp at 689fb9f1:
#   if(asynch_ && requiresWakeUp() && prev_status == NodeStatus::IDLE &&
#      current_child_idx_ < children_count) { emitWakeUpSignal(); return NodeStatus::RUNNING; }
# i.e. a yield after each child that started from IDLE and completed synchronously (SUCCESS
# for the sequence, FAILURE for the fallback), never after the last child, never after a
# child that had been RUNNING. tickOnce() re-ticks while a wake-up is pending
# (src/bt_factory.cpp Tree::tickRoot), tickExactlyOnce() does not.
# Tests: tests/gtest_reactive.cpp Reactive.RunningChildren (see reactive.yaml),
# docs/migration.md "Asynchronous Control Nodes", issue #395.
cases:
  - name: async_sequence_exactly_once_yields_between_synchronous_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence>
          <TestAction id="a"/>
          <TestAction id="b"/>
          <TestAction id="c"/>
        </AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 1 }

  - name: async_sequence_once_mode_completes_in_one_step
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence>
          <TestAction id="a"/>
          <TestAction id="b"/>
          <TestAction id="c"/>
        </AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 1 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 2, b_ticks: 2, c_ticks: 2 }

  - name: async_sequence_single_child_does_not_yield
    # current_child_idx_ < children_count is false after the last child.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence><TestAction id="a"/></AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }

  - name: async_sequence_no_yield_after_a_child_that_was_running
    # prev_status == RUNNING: the sequence goes on to the next child in the same tick.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence>
          <TestAction id="a" running="1"/>
          <TestAction id="b"/>
          <TestAction id="c"/>
        </AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_ticks: 1, c_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c_ticks: 1 }

  - name: async_sequence_failure_returns_without_yield
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence>
          <TestAction id="a"/>
          <TestAction id="b" result="FAILURE"/>
          <TestAction id="c"/>
        </AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 0 }
      - expect_status: FAILURE
        expect_counters: { a_ticks: 2, b_ticks: 2, c_ticks: 0 }

  - name: async_sequence_halt_between_yields_restarts_from_child_0
    # SequenceNode::halt resets current_child_idx_; the completed child is not RUNNING, so no
    # halt is counted.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence>
          <TestAction id="a"/>
          <TestAction id="b"/>
        </AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 0, b_ticks: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 2, b_ticks: 1 }

  - name: async_sequence_halt_halts_a_running_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence>
          <TestAction id="a"/>
          <TestAction id="b" running="-1"/>
        </AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_starts: 1 }
      - mode: halt
        expect_status: IDLE
        expect_counters: { b_halts: 1 }

  - name: async_sequence_is_interruptible_by_a_reactive_parent
    # The yield lets the ReactiveSequence re-check its condition between the children.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="{flag}"/>
          <AsyncSequence>
            <TestAction id="a"/>
            <TestAction id="b"/>
          </AsyncSequence>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c_ticks: 1, a_ticks: 1, b_ticks: 0 }
      - set: { flag: false }
        mode: exactly_once
        expect_status: FAILURE
        expect_counters: { c_ticks: 2, a_ticks: 1, b_ticks: 0 }
      - set: { flag: true }
        mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c_ticks: 3, a_ticks: 2, b_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c_ticks: 4, a_ticks: 2, b_ticks: 1 }

  - name: async_sequence_while_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncSequence>
          <TestAction id="a"/>
          <TestAction id="b" running="2"/>
          <TestAction id="c"/>
        </AsyncSequence>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 3, c_ticks: 1 }

  - name: async_fallback_exactly_once_yields_after_each_synchronous_failure
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncFallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" result="FAILURE"/>
          <TestAction id="c"/>
        </AsyncFallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 1 }

  - name: async_fallback_once_mode_completes_in_one_step
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncFallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" result="FAILURE"/>
          <TestAction id="c"/>
        </AsyncFallback>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 1 }

  - name: async_fallback_success_of_first_child_returns_at_once
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncFallback>
          <TestAction id="a"/>
          <TestAction id="b"/>
        </AsyncFallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 0 }

  - name: async_fallback_all_fail_no_yield_after_the_last
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncFallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" result="FAILURE"/>
        </AsyncFallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 1, b_ticks: 1 }
      - expect_status: FAILURE
        expect_counters: { a_ticks: 2, b_ticks: 2 }

  - name: async_fallback_no_yield_after_a_child_that_was_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncFallback>
          <TestAction id="a" running="1" result="FAILURE"/>
          <TestAction id="b" result="FAILURE"/>
          <TestAction id="c"/>
        </AsyncFallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_ticks: 1, c_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c_ticks: 1 }

  - name: async_fallback_halt_between_yields_restarts_from_child_0
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncFallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" running="-1"/>
        </AsyncFallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { b_starts: 1 }
      - mode: halt
        expect_status: IDLE
        expect_counters: { b_halts: 1, a_halts: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_starts: 1 }

  - name: async_fallback_while_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AsyncFallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" running="1" result="FAILURE"/>
          <TestAction id="c" result="FAILURE"/>
        </AsyncFallback>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: FAILURE
        expect_counters: { a_ticks: 1, b_ticks: 2, c_ticks: 1 }

  - name: wake_up_left_pending_by_exactly_once_makes_the_next_once_step_retick
    # include/behaviortree_cpp/utils/wakeup_signal.hpp: emitSignal() sets ready_, only
    # waitFor() clears it, and tickRoot(EXACTLY_ONCE) never calls waitFor. So the yield of step
    # 1 is still pending in step 2: tickOnce() ticks (Repeat done, b starts RUNNING), sees the
    # stale signal, and ticks once more (b_ticks 2).
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Repeat num_cycles="2"><TestAction id="a"/></Repeat>
          <TestAction id="b" running="-1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_ticks: 2 }
      - expect_status: RUNNING
        expect_counters: { b_ticks: 3 }

  - name: wake_up_is_consumed_by_a_once_step
    # The same tree ticked with tickOnce() from the start: the yield is consumed by the inner
    # waitFor(0) loop, so the next step ticks exactly once.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Repeat num_cycles="2"><TestAction id="a"/></Repeat>
          <TestAction id="b" running="-1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_ticks: 1 }
      - expect_status: RUNNING
        expect_counters: { b_ticks: 2 }
