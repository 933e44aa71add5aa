# ForceSuccess, ForceFailure, KeepRunningUntilFailure and RunOnce, following BehaviorTree.CPP 4.10's
# tests/gtest_decorator.cpp and tests/gtest_skipping.cpp, and the code of
# include/behaviortree_cpp/decorators/force_success_node.h, force_failure_node.h,
# keep_running_until_failure_node.h and run_once_node.h. Deliberate change (documented on the
# node): KeepRunningUntilFailure over a SKIPPED child is SKIPPED (BehaviorTree.CPP: RUNNING
# forever). None of these yield: both tick modes agree.
cases:
  - name: forcesuccess_over_success__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" result="SUCCESS"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: forcesuccess_over_success__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" result="SUCCESS"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: forcesuccess_over_failure__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" result="FAILURE"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: forcesuccess_over_failure__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" result="FAILURE"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: forcesuccess_forwards_running__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" running="1" result="FAILURE"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: forcesuccess_forwards_running__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" running="1" result="FAILURE"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: forcesuccess_forwards_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess><SkipUnlessUpdated entry="never_written"><TestAction id="s"/></SkipUnlessUpdated></ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
  - name: forcesuccess_forwards_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess><SkipUnlessUpdated entry="never_written"><TestAction id="s"/></SkipUnlessUpdated></ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
  - name: forcesuccess_halt_halts_child__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" running="-1"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
  - name: forcesuccess_halt_halts_child__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess>
            <TestAction id="a" running="-1"/>
          </ForceSuccess>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
  - name: forcefailure_over_success__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" result="SUCCESS"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: forcefailure_over_success__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" result="SUCCESS"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: forcefailure_over_failure__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" result="FAILURE"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: forcefailure_over_failure__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" result="FAILURE"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: forcefailure_forwards_running__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" running="1" result="FAILURE"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 2}
  - name: forcefailure_forwards_running__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" running="1" result="FAILURE"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 2}
  - name: forcefailure_forwards_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure><SkipUnlessUpdated entry="never_written"><TestAction id="s"/></SkipUnlessUpdated></ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
  - name: forcefailure_forwards_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure><SkipUnlessUpdated entry="never_written"><TestAction id="s"/></SkipUnlessUpdated></ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
  - name: forcefailure_halt_halts_child__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" running="-1"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
  - name: forcefailure_halt_halts_child__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceFailure>
            <TestAction id="a" running="-1"/>
          </ForceFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
  - name: keep_running_restarts_a_succeeding_child_once_per_tick__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure>
            <TestAction id="a" result="{res}"/>
          </KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "a_starts": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "a_starts": 2}
      - mode: once
        set: {"res": "FAILURE"}
        expect_status: FAILURE
        expect_counters: {"a_ticks": 3}
  - name: keep_running_restarts_a_succeeding_child_once_per_tick__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure>
            <TestAction id="a" result="{res}"/>
          </KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "a_starts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "a_starts": 2}
      - mode: exactly_once
        set: {"res": "FAILURE"}
        expect_status: FAILURE
        expect_counters: {"a_ticks": 3}
  - name: keep_running_forwards_running__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure>
            <TestAction id="a" running="1" result="FAILURE"/>
          </KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 2}
  - name: keep_running_forwards_running__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure>
            <TestAction id="a" running="1" result="FAILURE"/>
          </KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 2}
  - name: keep_running_over_skipped_child_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure><SkipUnlessUpdated entry="never_written"><TestAction id="s"/></SkipUnlessUpdated></KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"s_ticks": 0}
  - name: keep_running_over_skipped_child_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure><SkipUnlessUpdated entry="never_written"><TestAction id="s"/></SkipUnlessUpdated></KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"s_ticks": 0}
  - name: keep_running_halt__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure>
            <TestAction id="a" result="{res}"/>
          </KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2}
  - name: keep_running_halt__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <KeepRunningUntilFailure>
            <TestAction id="a" result="{res}"/>
          </KeepRunningUntilFailure>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2}
  - name: run_once_then_skips__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <RunOnce>
              <TestAction id="a"/>
            </RunOnce>
            <TestAction id="b"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 3}
  - name: run_once_then_skips__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <RunOnce>
              <TestAction id="a"/>
            </RunOnce>
            <TestAction id="b"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 3}
  - name: run_once_at_root_is_skipped_afterwards__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce>
            <TestAction id="a" result="FAILURE"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
  - name: run_once_at_root_is_skipped_afterwards__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce>
            <TestAction id="a" result="FAILURE"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
  - name: run_once_then_skip_false_repeats_the_status__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce then_skip="false">
            <TestAction id="a" result="FAILURE"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: run_once_then_skip_false_repeats_the_status__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce then_skip="false">
            <TestAction id="a" result="FAILURE"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1}
  - name: run_once_waits_for_a_running_child__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce>
            <TestAction id="a" running="1"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 2}
  - name: run_once_waits_for_a_running_child__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce>
            <TestAction id="a" running="1"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 2}
  - name: run_once_halted_while_running_runs_again__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce>
            <TestAction id="a" running="1"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_starts": 2}
      - mode: once
        expect_status: SUCCESS
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_starts": 2}
  - name: run_once_halted_while_running_runs_again__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce>
            <TestAction id="a" running="1"/>
          </RunOnce>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_starts": 2}
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_starts": 2}
  - name: run_once_memory_survives_halt__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <RunOnce>
              <TestAction id="a"/>
            </RunOnce>
            <TestAction id="b" running="-1"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: halt
        expect_status: IDLE
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_starts": 2}
  - name: run_once_memory_survives_halt__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <RunOnce>
              <TestAction id="a"/>
            </RunOnce>
            <TestAction id="b" running="-1"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: halt
        expect_status: IDLE
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_starts": 2}
