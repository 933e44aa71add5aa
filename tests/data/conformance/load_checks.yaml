# Load-time checks for what BehaviorTree.CPP 4.10 only detects when ticking (or, for
# TryCatch/ReactiveSequence, while parsing): child counts of IfThenElse and WhileDoElse (2-3),
# SwitchN (N+1), TryCatch (>= 2); Parallel/ParallelAll thresholds written as literals that can
# never be met ("Number of children is less than threshold", parallel_node.cpp,
# parallel_all_node.cpp); more than one AsyncSequence child of a ReactiveSequence
# (xml_parsing.cpp); a static Loop queue that does not convert (loop_node.h constructor). Each
# rejected tree is paired with an accepted neighbour that runs. Follows
# tests/gtest_try_catch.cpp (MinimumTwoChildren_ParseTimeValidation), tests/gtest_parallel.cpp,
# tests/gtest_switch.cpp and tests/gtest_reactive.cpp.
cases:
  - name: ifthenelse_with_one_child
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: ifthenelse_with_four_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: ifthenelse_with_two_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: ifthenelse_with_two_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: ifthenelse_with_three_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: ifthenelse_with_three_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: whiledoelse_with_one_child
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <AlwaysSuccess/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: whiledoelse_with_four_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: whiledoelse_with_two_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: whiledoelse_with_two_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: whiledoelse_with_three_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: whiledoelse_with_three_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: switch2_with_2_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="x" case_1="1" case_2="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch2>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch2_with_4_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="x" case_1="1" case_2="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch2>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch2_with_3_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="x" case_1="1" case_2="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch2>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: switch2_with_3_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="x" case_1="1" case_2="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch2>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: switch3_with_3_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch3 variable="x" case_1="1" case_2="2" case_3="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch3>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch3_with_5_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch3 variable="x" case_1="1" case_2="2" case_3="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch3>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch3_with_4_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch3 variable="x" case_1="1" case_2="2" case_3="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch3>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: switch3_with_4_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch3 variable="x" case_1="1" case_2="2" case_3="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch3>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: switch4_with_4_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="x" case_1="1" case_2="2" case_3="3" case_4="4">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch4>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch4_with_6_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="x" case_1="1" case_2="2" case_3="3" case_4="4">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch4>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch4_with_5_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="x" case_1="1" case_2="2" case_3="3" case_4="4">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch4>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: switch4_with_5_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="x" case_1="1" case_2="2" case_3="3" case_4="4">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch4>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: switch5_with_5_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch5>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch5_with_7_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch5>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch5_with_6_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch5>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: switch5_with_6_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch5>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: switch6_with_6_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5" case_6="6">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch6>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch6_with_8_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5" case_6="6">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch6>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: switch6_with_7_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5" case_6="6">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch6>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: switch6_with_7_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="x" case_1="1" case_2="2" case_3="3" case_4="4" case_5="5" case_6="6">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch6>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: switch2_unknown_case_port
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="x" case_1="1" case_2="2" case_3="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Switch2>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: try_catch_with_one_child
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysSuccess/>
          </TryCatch>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: try_catch_with_no_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch/>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: try_catch_with_two_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: try_catch_with_two_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch>
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </TryCatch>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: parallel_success_count_above_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: parallel_failure_count_above_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel failure_count="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: parallel_with_no_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="0"/>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: parallel_threshold_not_an_int
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="two">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: parallel_success_count_equal_to_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2" failure_count="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: parallel_success_count_equal_to_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="2" failure_count="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: parallel_very_negative_threshold_is_zero__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="-5">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: parallel_very_negative_threshold_is_zero__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="-5">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: parallel_threshold_from_blackboard_not_checked__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="{n}">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: ERROR
  - name: parallel_threshold_from_blackboard_not_checked__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Parallel success_count="{n}">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </Parallel>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: ERROR
  - name: parallel_all_max_failures_above_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="3">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: parallel_all_max_failures_equal_to_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: parallel_all_max_failures_equal_to_children__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ParallelAll max_failures="2">
            <AlwaysSuccess/>
            <AlwaysSuccess/>
          </ParallelAll>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: reactive_sequence_two_async_sequences
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ReactiveSequence>
            <AsyncSequence><AlwaysSuccess/></AsyncSequence>
            <AsyncSequence><AlwaysSuccess/></AsyncSequence>
          </ReactiveSequence>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: reactive_sequence_one_async_sequence__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ReactiveSequence>
            <AsyncSequence><AlwaysSuccess/></AsyncSequence>
            <Sequence><AlwaysSuccess/></Sequence>
          </ReactiveSequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: reactive_sequence_one_async_sequence__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ReactiveSequence>
            <AsyncSequence><AlwaysSuccess/></AsyncSequence>
            <Sequence><AlwaysSuccess/></Sequence>
          </ReactiveSequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: reactive_fallback_two_async_sequences_allowed__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ReactiveFallback>
            <AsyncSequence><AlwaysFailure/></AsyncSequence>
            <AsyncSequence><AlwaysSuccess/></AsyncSequence>
          </ReactiveFallback>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: reactive_fallback_two_async_sequences_allowed__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ReactiveFallback>
            <AsyncSequence><AlwaysFailure/></AsyncSequence>
            <AsyncSequence><AlwaysSuccess/></AsyncSequence>
          </ReactiveFallback>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: loop_int_bad_static_queue
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2.5" value="{v}"><AlwaysSuccess/></LoopInt>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: loop_bool_bad_static_queue
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopBool queue="yes" value="{v}"><AlwaysSuccess/></LoopBool>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: loop_without_queue
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt value="{v}"><AlwaysSuccess/></LoopInt>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: loop_if_empty_not_a_status
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1" value="{v}" if_empty="MAYBE"><AlwaysSuccess/></LoopInt>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: delay_without_delay_msec
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay><AlwaysSuccess/></Delay>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: delay_negative_msec
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Delay delay_msec="-5"><AlwaysSuccess/></Delay>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: timeout_without_msec
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Timeout><AlwaysSuccess/></Timeout>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: sleep_without_msec
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sleep/>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: retry_without_num_attempts
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful><AlwaysSuccess/></RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: retry_num_attempts_not_an_int
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RetryUntilSuccessful num_attempts="x"><AlwaysSuccess/></RetryUntilSuccessful>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: set_blackboard_without_output_key
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard value="1"/>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: unset_blackboard_without_key
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <UnsetBlackboard/>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: skip_unless_updated_without_entry
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated><AlwaysSuccess/></SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: was_entry_updated_without_entry
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WasEntryUpdated/>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: force_success_with_two_children
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <ForceSuccess><AlwaysSuccess/><AlwaysSuccess/></ForceSuccess>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: run_once_then_skip_not_a_bool
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <RunOnce then_skip="maybe"><AlwaysSuccess/></RunOnce>
        </BehaviorTree>
      </root>
    expect_load_error: true
  - name: try_catch_catch_on_halt_not_a_bool
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <TryCatch catch_on_halt="sometimes"><AlwaysSuccess/><AlwaysSuccess/></TryCatch>
        </BehaviorTree>
      </root>
    expect_load_error: true
