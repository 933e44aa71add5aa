# Parallel and ParallelAll, following BehaviorTree.CPP 4.10's tests/gtest_parallel.cpp
# (SimpleParallelTest.ConditionsTrue/Threshold_3/Threshold_1/ConditionsFalse/ParallelAll,
# Parallel.FailingParallel, Parallel.Issue593/Issue819) and the code of
# src/controls/parallel_node.cpp / parallel_all_node.cpp: thresholds are checked after *each*
# child, completed children are not ticked again, negative thresholds count from the end,
# SKIPPED children count toward a negative success_count (so all-SKIPPED children with the
# default -1 succeed) and all-SKIPPED gives SKIPPED only with a non-negative success_count.
# Neither control yields, so both tick modes give the same results.
cases:
  - name: default_thresholds_wait_for_all__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <TestAction id="a" running="1"/>
            <TestAction id="b" running="2"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "b_ticks": 2}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 3, "a_halts": 0, "b_halts": 0}
  - name: default_thresholds_wait_for_all__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <TestAction id="a" running="1"/>
            <TestAction id="b" running="2"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "b_ticks": 2}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 3, "a_halts": 0, "b_halts": 0}
  - name: first_failure_fails_before_later_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 0, "c_ticks": 0}
  - name: first_failure_fails_before_later_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 0, "c_ticks": 0}
  - name: success_count_1_halts_running_siblings__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="1">
            <TestAction id="a" running="-1"/>
            <TestAction id="b" running="1"/>
            <TestAction id="c" running="-1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 2, "c_ticks": 1, "a_halts": 1, "c_halts": 1}
  - name: success_count_1_halts_running_siblings__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="1">
            <TestAction id="a" running="-1"/>
            <TestAction id="b" running="1"/>
            <TestAction id="c" running="-1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 2, "c_ticks": 1, "a_halts": 1, "c_halts": 1}
  - name: failure_count_2_of_3__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="1" failure_count="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="FAILURE"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
  - name: failure_count_2_of_3__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="1" failure_count="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="FAILURE"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
  - name: one_failure_tolerated_with_failure_count_2__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2" failure_count="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="1"/>
            <TestAction id="c" running="1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2, "c_ticks": 2}
  - name: one_failure_tolerated_with_failure_count_2__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2" failure_count="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="1"/>
            <TestAction id="c" running="1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2, "c_ticks": 2}
  - name: cannot_succeed_any_more_fails_early__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="3" failure_count="3">
            <TestAction id="a" running="-1"/>
            <TestAction id="b" result="FAILURE"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0, "a_halts": 1}
  - name: cannot_succeed_any_more_fails_early__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="3" failure_count="3">
            <TestAction id="a" running="-1"/>
            <TestAction id="b" result="FAILURE"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0, "a_halts": 1}
  - name: negative_success_count_from_the_end__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="-2">
            <TestAction id="a"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
  - name: negative_success_count_from_the_end__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="-2">
            <TestAction id="a"/>
            <TestAction id="b"/>
            <TestAction id="c"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
  - name: negative_failure_count_all_must_fail__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="1" failure_count="-1">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="FAILURE" running="1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
  - name: negative_failure_count_all_must_fail__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="1" failure_count="-1">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="FAILURE" running="1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
  - name: skipped_child_counts_toward_negative_success_count__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a" running="1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: skipped_child_counts_toward_negative_success_count__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a" running="1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: all_skipped_default_thresholds_succeed__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: all_skipped_default_thresholds_succeed__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: all_skipped_positive_success_count_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2">
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
      - mode: once
        expect_status: SKIPPED
  - name: all_skipped_positive_success_count_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2">
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
      - mode: exactly_once
        expect_status: SKIPPED
  - name: skipped_child_does_not_count_toward_positive_success_count__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2">
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: skipped_child_does_not_count_toward_positive_success_count__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2">
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: halt_clears_counters_and_halts_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2">
            <TestAction id="a"/>
            <TestAction id="b" running="-1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"b_halts": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "a_starts": 2, "b_starts": 2}
  - name: halt_clears_counters_and_halts_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2">
            <TestAction id="a"/>
            <TestAction id="b" running="-1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"b_halts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "a_starts": 2, "b_starts": 2}
  - name: repeated_activation_starts_fresh__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <TestAction id="a"/>
            <TestAction id="b" result="{res}"/>
          </Parallel>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: once
        set: {"res": "SUCCESS"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 2}
  - name: repeated_activation_starts_fresh__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel>
            <TestAction id="a"/>
            <TestAction id="b" result="{res}"/>
          </Parallel>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: exactly_once
        set: {"res": "SUCCESS"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 2}
  - name: threshold_from_blackboard_too_large_is_a_tick_error
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="{n}">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    setup: {"n": 3}
    ticks:
      - expect_status: ERROR
  - name: threshold_from_blackboard
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="{n}">
            <TestAction id="a"/>
            <TestAction id="b" running="-1"/>
          </Parallel>
        </BehaviorTree>
      </root>
    setup: {"n": 1}
    ticks:
      - expect_status: SUCCESS
        expect_counters: {"b_ticks": 0}
  - name: parallel_all_waits_for_all_then_fails__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="1"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
  - name: parallel_all_waits_for_all_then_fails__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="1"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
  - name: parallel_all_max_failures_2_tolerates_one__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="1"/>
            <TestAction id="c"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2, "c_ticks": 1}
  - name: parallel_all_max_failures_2_tolerates_one__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="1"/>
            <TestAction id="c"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2, "c_ticks": 1}
  - name: parallel_all_max_failures_reached_exactly_fails__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="FAILURE"/>
            <TestAction id="c"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1}
  - name: parallel_all_max_failures_reached_exactly_fails__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="2">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="FAILURE"/>
            <TestAction id="c"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1}
  - name: parallel_all_negative_max_failures__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="-1">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="{res}"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: once
        expect_status: SUCCESS
      - mode: once
        set: {"res": "FAILURE"}
        expect_status: FAILURE
  - name: parallel_all_negative_max_failures__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="-1">
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" result="{res}"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        set: {"res": "FAILURE"}
        expect_status: FAILURE
  - name: parallel_all_all_skipped_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
  - name: parallel_all_all_skipped_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
  - name: parallel_all_skipped_children_do_not_block_completion__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: parallel_all_skipped_children_do_not_block_completion__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: parallel_all_halt_clears__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="-1"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"b_halts": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "b_starts": 2}
  - name: parallel_all_halt_clears__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll>
            <TestAction id="a" result="FAILURE"/>
            <TestAction id="b" running="-1"/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"b_halts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "b_starts": 2}
