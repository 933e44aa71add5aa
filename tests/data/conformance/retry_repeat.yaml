# RetryUntilSuccessful (and the wake-up yield it shares with Repeat), following BehaviorTree.CPP
# 4.10's tests/gtest_retry.cpp, tests/gtest_decorator.cpp (RetryTest.RetryTestA,
# RetryTest.RetryTestNumAttemptsChangedInChild-style re-read of num_attempts) and
# tests/gtest_wakeup.cpp, and src/decorators/retry_node.cpp: after a failed attempt that
# completed synchronously from IDLE the decorator returns RUNNING and emits a wake-up, so
# `once` (tickOnce) retries at once while `exactly_once` needs one tick per attempt; an attempt
# that was RUNNING before failing does not yield. A halt resets the count; a SKIPPED child
# makes it SKIPPED.
cases:
  - name: gives_up_after_three_attempts__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <TestAction id="a" result="{res}"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: FAILURE
        expect_counters: {"a_ticks": 3, "a_starts": 3}
      - set: {"res": "SUCCESS"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 4}
  - name: gives_up_after_three_attempts__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <TestAction id="a" result="{res}"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 2}
      - expect_status: FAILURE
        mode: exactly_once
        expect_counters: {"a_ticks": 3}
  - name: gives_up_after_three_attempts__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <TestAction id="a" result="{res}"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: FAILURE
        mode: while_running
        expect_counters: {"a_ticks": 3}
  - name: succeeds_on_second_attempt__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <TestAction id="a" result="{res}"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        set: {"res": "SUCCESS"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        set: {"res": "FAILURE"}
        expect_status: RUNNING
        expect_counters: {"a_ticks": 3}
  - name: immediate_success__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <TestAction id="a" result="{res}"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: immediate_success__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <TestAction id="a" result="{res}"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: one_attempt_no_yield__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="1">
            <TestAction id="a" result="FAILURE"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: one_attempt_no_yield__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="1">
            <TestAction id="a" result="FAILURE"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: zero_attempts_fails_without_ticking__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="0">
            <TestAction id="a"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0}
  - name: zero_attempts_fails_without_ticking__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="0">
            <TestAction id="a"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0}
  - name: async_attempt_does_not_yield__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="2">
            <TestAction id="a" running="1" result="FAILURE"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "a_starts": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 3, "a_starts": 2}
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 4, "a_starts": 2}
  - name: async_attempt_does_not_yield__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="2">
            <TestAction id="a" running="1" result="FAILURE"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "a_starts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 3, "a_starts": 2}
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 4, "a_starts": 2}
  - name: forever_yields_every_attempt__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="-1">
            <TestAction id="a" result="FAILURE"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 2}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 3}
  - name: num_attempts_reread_after_failure__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="{n}">
            <Sequence>
              <SetBlackboard output_key="n" value="1"/>
              <TestAction id="a" result="FAILURE"/>
            </Sequence>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"n": 5}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
        expect_blackboard: {"n": 1}
  - name: num_attempts_reread_after_failure__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="{n}">
            <Sequence>
              <SetBlackboard output_key="n" value="1"/>
              <TestAction id="a" result="FAILURE"/>
            </Sequence>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"n": 5}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
        expect_blackboard: {"n": 1}
  - name: skipped_child_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <SkipUnlessUpdated entry="never_written"><TestAction id="a"/></SkipUnlessUpdated>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 0}
  - name: skipped_child_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <SkipUnlessUpdated entry="never_written"><TestAction id="a"/></SkipUnlessUpdated>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 0}
  - name: halt_resets_the_count__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="3">
            <TestAction id="a" result="{res}"/>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 2}
      - mode: halt
        expect_status: IDLE
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 3}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 4}
      - expect_status: FAILURE
        mode: exactly_once
        expect_counters: {"a_ticks": 5}
  - name: inside_sequence_yield_is_invisible_in_once_mode
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <RetryUntilSuccessful num_attempts="2">
              <TestAction id="a" result="{res}"/>
            </RetryUntilSuccessful>
            <TestAction id="b"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: FAILURE
        expect_counters: {"a_ticks": 2, "b_ticks": 0}
  - name: repeat_three_cycles__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Repeat num_cycles="3">
            <TestAction id="a"/>
          </Repeat>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: {"a_ticks": 3}
  - name: repeat_three_cycles__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Repeat num_cycles="3">
            <TestAction id="a"/>
          </Repeat>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 2}
      - expect_status: SUCCESS
        mode: exactly_once
        expect_counters: {"a_ticks": 3}
  - name: retry_of_repeat_of_failure__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="2">
            <Repeat num_cycles="2">
              <TestAction id="a" result="FAILURE"/>
            </Repeat>
          </RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: FAILURE
        expect_counters: {"a_ticks": 2}
