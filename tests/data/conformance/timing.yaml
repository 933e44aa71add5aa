# Delay, Timeout and Sleep on the injected clock (`advance_ms`), following BehaviorTree.CPP 4.10's
# tests/gtest_decorator.cpp (DeadlineTest.DeadlineTriggeredTest / DeadlineNotTriggeredTest,
# TimeoutAndRetry), tests/gtest_wakeup.cpp and the code of src/decorators/delay_node.cpp,
# timeout_node.cpp and src/actions/sleep_node.cpp. Timers emit a wake-up when they expire, so in
# `once` mode a tick right after the deadline proceeds at once; `delay_msec="0"` still returns
# RUNNING on its first tick (BehaviorTree.CPP's timer fires from its thread after that tick) and the
# wake-up re-ticks at once in `once` mode. A timed-out child is halted before it would be ticked.
cases:
  - name: delay_waits_then_ticks_child__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="100">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: once
        expect_status: RUNNING
        advance_ms: 50
        expect_counters: {"a_ticks": 0}
      - mode: once
        expect_status: RUNNING
        advance_ms: 49
        expect_counters: {"a_ticks": 0}
      - mode: once
        expect_status: SUCCESS
        advance_ms: 1
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: delay_waits_then_ticks_child__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="100">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 50
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 49
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 1
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: delay_zero__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="0">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: delay_zero__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="0">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 0}
      - expect_status: SUCCESS
        mode: exactly_once
        expect_counters: {"a_ticks": 1}
  - name: delay_then_running_child__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="10">
            <TestAction id="a" running="1" result="FAILURE"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
      - expect_status: FAILURE
        advance_ms: 10
        expect_counters: {"a_ticks": 2}
  - name: delay_then_running_child__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="10">
            <TestAction id="a" running="1" result="FAILURE"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
      - expect_status: RUNNING
        mode: exactly_once
        advance_ms: 10
        expect_counters: {"a_ticks": 1}
      - expect_status: FAILURE
        mode: exactly_once
        expect_counters: {"a_ticks": 2}
  - name: delay_halt_restarts_the_wait__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="100">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: RUNNING
        advance_ms: 60
      - mode: halt
        expect_status: IDLE
      - mode: once
        expect_status: RUNNING
        advance_ms: 60
        expect_counters: {"a_ticks": 0}
      - mode: once
        expect_status: RUNNING
        advance_ms: 60
        expect_counters: {"a_ticks": 0}
      - mode: once
        expect_status: SUCCESS
        advance_ms: 40
        expect_counters: {"a_ticks": 1}
  - name: delay_halt_restarts_the_wait__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="100">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 60
      - mode: halt
        expect_status: IDLE
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 60
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 60
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 40
        expect_counters: {"a_ticks": 1}
  - name: delay_from_blackboard__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="{d}">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    setup: {"d": 20}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: SUCCESS
        advance_ms: 20
  - name: delay_from_blackboard__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="{d}">
            <TestAction id="a"/>
          </Delay>
        </BehaviorTree>
      </root>
    setup: {"d": 20}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 20
  - name: timeout_not_triggered__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": 1}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: SUCCESS
        advance_ms: 50
        expect_counters: {"a_ticks": 2, "a_halts": 0}
  - name: timeout_not_triggered__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": 1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 50
        expect_counters: {"a_ticks": 2, "a_halts": 0}
  - name: timeout_triggered_halts_child__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        advance_ms: 99
        expect_counters: {"a_ticks": 2}
      - mode: once
        expect_status: FAILURE
        advance_ms: 1
        expect_counters: {"a_ticks": 2, "a_halts": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_starts": 2}
  - name: timeout_triggered_halts_child__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 99
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        expect_status: FAILURE
        advance_ms: 1
        expect_counters: {"a_ticks": 2, "a_halts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_starts": 2}
  - name: timeout_child_completing_in_time_resets_deadline__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": 1}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: SUCCESS
        advance_ms: 90
      - mode: once
        set: {"r": -1}
        advance_ms: 5
        expect_status: RUNNING
      - mode: once
        expect_status: RUNNING
        advance_ms: 90
        expect_counters: {"a_halts": 0}
      - mode: once
        expect_status: FAILURE
        advance_ms: 10
        expect_counters: {"a_halts": 1}
  - name: timeout_child_completing_in_time_resets_deadline__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": 1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 90
      - mode: exactly_once
        set: {"r": -1}
        advance_ms: 5
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 90
        expect_counters: {"a_halts": 0}
      - mode: exactly_once
        expect_status: FAILURE
        advance_ms: 10
        expect_counters: {"a_halts": 1}
  - name: timeout_zero_never_times_out__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="0">
            <TestAction id="a" running="-1"/>
          </Timeout>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: RUNNING
        advance_ms: 100000
        expect_counters: {"a_halts": 0}
  - name: timeout_zero_never_times_out__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="0">
            <TestAction id="a" running="-1"/>
          </Timeout>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 100000
        expect_counters: {"a_halts": 0}
  - name: timeout_halt_cancels__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: RUNNING
        advance_ms: 80
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: once
        expect_status: RUNNING
        advance_ms: 80
      - mode: once
        expect_status: RUNNING
        advance_ms: 80
        expect_counters: {"a_halts": 1}
      - mode: once
        expect_status: FAILURE
        advance_ms: 20
        expect_counters: {"a_halts": 2}
  - name: timeout_halt_cancels__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="100">
            <TestAction id="a" running="{r}"/>
          </Timeout>
        </BehaviorTree>
      </root>
    setup: {"r": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 80
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 80
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 80
        expect_counters: {"a_halts": 1}
      - mode: exactly_once
        expect_status: FAILURE
        advance_ms: 20
        expect_counters: {"a_halts": 2}
  - name: timeout_and_retry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="2">
            <Timeout msec="100">
              <TestAction id="a" running="-1"/>
            </Timeout>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_starts": 1}
      - mode: once
        expect_status: RUNNING
        advance_ms: 100
        expect_counters: {"a_halts": 1, "a_starts": 2}
      - mode: once
        expect_status: RUNNING
        advance_ms: 50
        expect_counters: {"a_halts": 1}
      - mode: once
        expect_status: FAILURE
        advance_ms: 50
        expect_counters: {"a_halts": 2, "a_starts": 2}
  - name: timeout_and_retry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="2">
            <Timeout msec="100">
              <TestAction id="a" running="-1"/>
            </Timeout>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_starts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 100
        expect_counters: {"a_halts": 1, "a_starts": 2}
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 50
        expect_counters: {"a_halts": 1}
      - mode: exactly_once
        expect_status: FAILURE
        advance_ms: 50
        expect_counters: {"a_halts": 2, "a_starts": 2}
  - name: timeout_over_sleep__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="50">
            <Sleep msec="100"/>
          </Timeout>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: FAILURE
        advance_ms: 50
  - name: timeout_over_sleep__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="50">
            <Sleep msec="100"/>
          </Timeout>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: FAILURE
        advance_ms: 50
  - name: sleep_over_timeout_succeeds__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="150">
            <Sleep msec="100"/>
          </Timeout>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: SUCCESS
        advance_ms: 100
  - name: sleep_over_timeout_succeeds__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout msec="150">
            <Sleep msec="100"/>
          </Timeout>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 100
  - name: sleep_waits__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sleep msec="100"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: RUNNING
        advance_ms: 99
      - mode: once
        expect_status: SUCCESS
        advance_ms: 1
      - mode: once
        expect_status: RUNNING
  - name: sleep_waits__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sleep msec="100"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 99
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 1
      - mode: exactly_once
        expect_status: RUNNING
  - name: sleep_zero_succeeds_at_once__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sleep msec="0"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: sleep_zero_succeeds_at_once__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sleep msec="0"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: sleep_in_sequence__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <Sleep msec="50"/>
            <TestAction id="a"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: once
        expect_status: SUCCESS
        advance_ms: 50
        expect_counters: {"a_ticks": 1}
  - name: sleep_in_sequence__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <Sleep msec="50"/>
            <TestAction id="a"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 50
        expect_counters: {"a_ticks": 1}
  - name: sleep_halt_restarts__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sleep msec="100"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: RUNNING
        advance_ms: 60
      - mode: halt
        expect_status: IDLE
      - mode: once
        expect_status: RUNNING
        advance_ms: 60
      - mode: once
        expect_status: RUNNING
        advance_ms: 60
      - mode: once
        expect_status: SUCCESS
        advance_ms: 40
  - name: sleep_halt_restarts__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sleep msec="100"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 60
      - mode: halt
        expect_status: IDLE
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 60
      - mode: exactly_once
        expect_status: RUNNING
        advance_ms: 60
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 40
  - name: reactive_sequence_halts_sleep__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ReactiveSequence>
            <TestCondition id="c" value="{ok}"/>
            <Sleep msec="100"/>
          </ReactiveSequence>
        </BehaviorTree>
      </root>
    setup: {"ok": true}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        set: {"ok": false}
        advance_ms: 50
        expect_status: FAILURE
      - mode: once
        set: {"ok": true}
        advance_ms: 60
        expect_status: RUNNING
      - mode: once
        expect_status: SUCCESS
        advance_ms: 100
  - name: reactive_sequence_halts_sleep__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ReactiveSequence>
            <TestCondition id="c" value="{ok}"/>
            <Sleep msec="100"/>
          </ReactiveSequence>
        </BehaviorTree>
      </root>
    setup: {"ok": true}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        set: {"ok": false}
        advance_ms: 50
        expect_status: FAILURE
      - mode: exactly_once
        set: {"ok": true}
        advance_ms: 60
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        advance_ms: 100
