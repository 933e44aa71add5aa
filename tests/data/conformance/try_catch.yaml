# TryCatch, following BehaviorTree.CPP 4.x's tests/gtest_try_catch.cpp (AllTryChildrenSucceed,
# FirstChildFails_CatchExecuted, SecondChildFails_CatchExecuted, CatchReturnsFailure/Success_
# NodeStillReturnsFAILURE, TryChildRunning, CatchChildRunning, ReExecuteAfterSuccess/Failure,
# CatchOnHalt_Disabled/Enabled, CatchOnHalt_NotTriggeredWhenAlreadyInCatch,
# AsyncCatchCompletesInsideSequence, ManyTryChildren_ThirdFails) and src/controls/try_catch_node.cpp.
# The minimum-two-children check is in load_checks.yaml. No yields: both tick modes agree.
cases:
  - name: all_try_children_succeed__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
  - name: all_try_children_succeed__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
  - name: first_child_fails_catch_executed__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysFailure/>
            <TestAction id="a"/>
            <TestAction id="b"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0, "b_ticks": 1}
  - name: first_child_fails_catch_executed__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysFailure/>
            <TestAction id="a"/>
            <TestAction id="b"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0, "b_ticks": 1}
  - name: third_child_fails_catch_executed__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a"/>
            <TestAction id="b"/>
            <AlwaysFailure/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
  - name: third_child_fails_catch_executed__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a"/>
            <TestAction id="b"/>
            <AlwaysFailure/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
  - name: catch_failure_still_failure__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysFailure/>
            <AlwaysFailure/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
  - name: catch_failure_still_failure__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysFailure/>
            <AlwaysFailure/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
  - name: catch_success_still_failure__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysFailure/>
            <AlwaysSuccess/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
  - name: catch_success_still_failure__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysFailure/>
            <AlwaysSuccess/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
  - name: try_child_running_is_remembered__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a" running="1"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 1, "c_ticks": 0}
  - name: try_child_running_is_remembered__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a" running="1"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 1, "c_ticks": 0}
  - name: catch_child_running_until_done__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <TryCatch>
              <TestAction id="t" result="FAILURE"/>
              <TestAction id="c" running="5"/>
            </TryCatch>
            <TestAction id="after"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"t_ticks": 1, "c_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"t_ticks": 1, "c_ticks": 2}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 3}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 4}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 5}
      - mode: once
        expect_status: FAILURE
        expect_counters: {"t_ticks": 1, "c_ticks": 6, "after_ticks": 0}
  - name: catch_child_running_until_done__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <TryCatch>
              <TestAction id="t" result="FAILURE"/>
              <TestAction id="c" running="5"/>
            </TryCatch>
            <TestAction id="after"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"t_ticks": 1, "c_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"t_ticks": 1, "c_ticks": 2}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 3}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 4}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 5}
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"t_ticks": 1, "c_ticks": 6, "after_ticks": 0}
  - name: re_execute_after_success__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: halt
        expect_status: IDLE
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "c_ticks": 0}
  - name: re_execute_after_success__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: halt
        expect_status: IDLE
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "c_ticks": 0}
  - name: re_execute_after_failure__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a" result="{res}"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1}
      - mode: once
        set: {"res": "SUCCESS"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "c_ticks": 1}
  - name: re_execute_after_failure__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a" result="{res}"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1}
      - mode: exactly_once
        set: {"res": "SUCCESS"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "c_ticks": 1}
  - name: catch_on_halt_disabled_by_default__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a" running="-1"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1, "c_ticks": 0}
  - name: catch_on_halt_disabled_by_default__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <TestAction id="a" running="-1"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1, "c_ticks": 0}
  - name: catch_on_halt_enabled_ticks_catch_once__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch catch_on_halt="true">
            <TestAction id="a" running="-1"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1, "c_ticks": 1, "c_halts": 0}
  - name: catch_on_halt_enabled_ticks_catch_once__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch catch_on_halt="true">
            <TestAction id="a" running="-1"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1, "c_ticks": 1, "c_halts": 0}
  - name: catch_on_halt_running_catch_is_halted__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch catch_on_halt="true">
            <TestAction id="a" running="-1"/>
            <TestAction id="c" running="-1"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1, "c_ticks": 1, "c_halts": 1}
  - name: catch_on_halt_running_catch_is_halted__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch catch_on_halt="true">
            <TestAction id="a" running="-1"/>
            <TestAction id="c" running="-1"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1, "c_ticks": 1, "c_halts": 1}
  - name: catch_on_halt_not_triggered_when_already_in_catch__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch catch_on_halt="true">
            <AlwaysFailure/>
            <TestAction id="c" running="-1"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"c_ticks": 1, "c_halts": 1}
  - name: catch_on_halt_not_triggered_when_already_in_catch__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch catch_on_halt="true">
            <AlwaysFailure/>
            <TestAction id="c" running="-1"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"c_ticks": 1, "c_halts": 1}
  - name: all_try_children_skipped_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"c_ticks": 0}
  - name: all_try_children_skipped_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"c_ticks": 0}
  - name: some_try_children_skipped_succeeds__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "c_ticks": 0}
  - name: some_try_children_skipped_succeeds__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
            <TestAction id="c"/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "c_ticks": 0}
