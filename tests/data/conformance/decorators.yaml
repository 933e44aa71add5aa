# Conformance: Inverter and Repeat.
# Inverter follows src/decorators/inverter_node.cpp (SUCCESS<->FAILURE, RUNNING forwarded) and
# src/decorator_node.cpp (DecoratorNode::halt -> resetChild halts a RUNNING child).
# Repeat follows tests/gtest_decorator.cpp (RepeatTest.RepeatTestA, RepeatTestAsync.RepeatTestAsync)
# and src/decorators/repeat_node.cpp at c4b93cfd: the loop yields (emitWakeUpSignal + RUNNING)
# only when the child started from IDLE (prev_status == IDLE), completed SUCCESS, and more
# cycles remain; FAILURE resets repeat_count_; halt() resets repeat_count_; num_cycles -1 is
# forever; 0 cycles -> SUCCESS without ticking the child (do_loop false).
cases:
  - name: inverter_turns_success_into_failure_in_both_modes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Inverter><TestAction id="a"/></Inverter>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 1 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 2, a_starts: 2 }

  - name: inverter_turns_failure_into_success_in_both_modes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Inverter><TestCondition id="c" value="{flag}"/></Inverter>
      </BehaviorTree></root>
    setup: { flag: false }
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
      - set: { flag: true }
        expect_status: FAILURE
        expect_counters: { c_ticks: 2 }

  - name: inverter_forwards_running_then_inverts_the_result
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Inverter><TestAction id="a" running="1" result="FAILURE"/></Inverter>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 2, a_starts: 1 }

  - name: inverter_halt_halts_the_running_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Inverter><TestAction id="a" running="-1"/></Inverter>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 1 }
      - expect_status: RUNNING
        expect_counters: { a_starts: 2 }

  - name: inverted_condition_in_reactive_sequence_stops_the_action
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <Inverter><TestCondition id="stop" value="{stop}"/></Inverter>
          <TestAction id="a" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { stop: false }
    ticks:
      - expect_status: RUNNING
      - set: { stop: true }
        expect_status: FAILURE
        expect_counters: { stop_ticks: 2, a_halts: 1 }

  - name: repeat_test_a_failure_stops_then_three_successes
    # RepeatTest.RepeatTestA: FAILURE after 1 tick; SUCCESS after 3 ticks of the child.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a" result="{res}"/></Repeat>
      </BehaviorTree></root>
    setup: { res: FAILURE }
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 1 }
      - set: { res: SUCCESS }
        expect_status: SUCCESS
        expect_counters: { a_ticks: 4 }

  - name: repeat_exactly_once_yields_after_each_synchronous_cycle
    # prev_status == IDLE && do_loop -> emitWakeUpSignal(); return RUNNING. No yield after the
    # last cycle.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 3, a_starts: 3 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 4 }

  - name: repeat_once_mode_runs_all_synchronous_cycles_in_one_step
    # tickOnce() re-ticks while the wake-up is pending.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 3, a_starts: 3 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 6 }

  - name: repeat_async_child_does_not_yield_after_a_running_cycle_exactly_once
    # RepeatTestAsync.RepeatTestAsync: a child that was RUNNING and then succeeds has
    # prev_status RUNNING, so Repeat loops on and restarts it in the same tick.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a" running="1"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, a_starts: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 3, a_starts: 2 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 5, a_starts: 3 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 6, a_starts: 3 }

  - name: repeat_async_child_once_mode_same_steps
    # No wake-up is emitted, so tickOnce() behaves like tickExactlyOnce() here.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a" running="1"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - expect_status: RUNNING
        expect_counters: { a_ticks: 3 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 5 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 6, a_starts: 3 }

  - name: repeat_async_child_failure_stops_at_once
    # RepeatTestAsync second half: failureCount 1, successCount 0.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a" running="1" result="FAILURE"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: FAILURE
        expect_counters: { a_ticks: 2, a_starts: 1 }

  - name: repeat_zero_cycles_succeeds_without_ticking_the_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="0"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 0 }

  - name: repeat_one_cycle_does_not_yield
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="1"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }

  - name: repeat_failure_resets_the_cycle_counter
    # case FAILURE: repeat_count_ = 0. Without the reset the 4th step would already succeed.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a" result="{res}"/></Repeat>
      </BehaviorTree></root>
    setup: { res: SUCCESS }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - set: { res: FAILURE }
        mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 2 }
      - set: { res: SUCCESS }
        mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 4 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 5 }

  - name: repeat_halt_resets_the_cycle_counter
    # RepeatNode::halt: repeat_count_ = 0. Without the reset the 4th step would succeed.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2 }
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 3 }
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 5 }

  - name: repeat_halt_halts_a_running_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="2"><TestAction id="a" running="-1"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 1 }

  - name: repeat_forever_exactly_once_yields_every_cycle
    # num_cycles == -1: do_loop stays true. (With tickOnce() this would never return.)
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="-1"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - { mode: exactly_once, expect_status: RUNNING, expect_counters: { a_ticks: 1 } }
      - { mode: exactly_once, expect_status: RUNNING, expect_counters: { a_ticks: 2 } }
      - { mode: exactly_once, expect_status: RUNNING, expect_counters: { a_ticks: 3 } }

  - name: repeat_forever_with_running_child_once_mode_restarts_it
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="-1"><TestAction id="a" running="1"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_starts: 1 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 3, a_starts: 2 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 5, a_starts: 3 }

  - name: repeat_num_cycles_from_the_blackboard
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="{n}"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    setup: { n: 2 }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 2 }

  - name: repeat_yield_propagates_through_a_plain_sequence
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Repeat num_cycles="2"><TestAction id="a"/></Repeat>
          <TestAction id="b"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 2, b_ticks: 1 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 4, b_ticks: 2 }

  - name: repeat_while_running_completes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a" running="1"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: { a_ticks: 6, a_starts: 3 }

  - name: repeat_of_inverter_counts_inverted_successes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="2"><Inverter><AlwaysFailure/></Inverter></Repeat>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS

  - name: repeat_under_reactive_sequence_once_mode_rechecks_the_condition_each_cycle
    # tickOnce() re-ticks the ROOT on a wake-up, so the reactive condition runs once per cycle.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="{go}"/>
          <Repeat num_cycles="3"><TestAction id="a"/></Repeat>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 3, a_ticks: 3 }

  - name: repeat_under_reactive_sequence_exactly_once_interrupted_between_cycles
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="{go}"/>
          <Repeat num_cycles="3"><TestAction id="a"/></Repeat>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c_ticks: 1, a_ticks: 1 }
      - set: { go: false }
        mode: exactly_once
        expect_status: FAILURE
        expect_counters: { c_ticks: 2, a_ticks: 1 }
      # The halt reset the Repeat's counter: three more cycles are needed.
      - set: { go: true }
        mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2 }
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { c_ticks: 5, a_ticks: 4 }

  - name: repeat_rereads_num_cycles_on_every_tick
    # RepeatNode::tick calls getInput(NUM_CYCLES, num_cycles_) on every tick: after one cycle,
    # num_cycles 1 makes do_loop false, so Repeat succeeds without ticking the child again.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="{n}"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    setup: { n: 3 }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1 }
      - set: { n: 1 }
        mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }

  - name: repeat_forever_stops_on_child_failure
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="-1"><TestAction id="a" result="{r}"/></Repeat>
      </BehaviorTree></root>
    setup: { r: SUCCESS }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - set: { r: FAILURE }
        mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 2 }

  - name: repeat_num_cycles_from_a_string_entry_is_parsed
    # tree_node.h getInputStamped: `if(!std::is_same_v<T, std::string> && any_value.isString())
    # destination = parseString<T>(...)` — a string entry "2" feeds the int port.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="{n}"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    setup: { n: "2" }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 2 }

  - name: repeat_num_cycles_entry_missing_is_a_tick_error
    # getInputStamped: "getInput() failed because it was unable to find the key [num_cycles]
    # ..." -> RepeatNode::tick throws "Missing parameter [num_cycles] in RepeatNode".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="{n}"><TestAction id="a"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_counters: { a_ticks: 0 }
      - set: { n: 1 }
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }
