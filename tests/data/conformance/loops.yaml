# LoopInt, LoopBool, LoopDouble and LoopString, following BehaviorTree.CPP 4.10's tests/gtest_loop.cpp
# and include/behaviortree_cpp/decorators/loop_node.h: one element is popped into `value` per
# iteration, RUNNING is returned after each child SUCCESS *without* a wake-up (one element per
# root tick in both modes), a child FAILURE stops the loop, `if_empty` (default SUCCESS) is
# returned when nothing is left. A static queue restarts full on every activation; a `{key}`
# queue (a `;`-string or a list, #969/#1065) is converted on first read only, so once used up a
# later activation returns `if_empty` at once.
cases:
  - name: loop_int_static_queue__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2;3" value="{v}">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 2}
        expect_counters: {"a_ticks": 2}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 3}
        expect_counters: {"a_ticks": 3}
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"v": 3}
        expect_counters: {"a_ticks": 3}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
        expect_counters: {"a_ticks": 4}
  - name: loop_int_static_queue__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2;3" value="{v}">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 2}
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 3}
        expect_counters: {"a_ticks": 3}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"v": 3}
        expect_counters: {"a_ticks": 3}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
        expect_counters: {"a_ticks": 4}
  - name: loop_empty_static_queue_if_empty__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="" value="{v}" if_empty="FAILURE">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0}
        expect_absent: []
  - name: loop_empty_static_queue_if_empty__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="" value="{v}" if_empty="FAILURE">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0}
        expect_absent: []
  - name: loop_if_empty_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <LoopString queue="" value="{v}" if_empty="SKIPPED">
              <TestAction id="a"/>
            </LoopString>
            <TestAction id="b"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 0, "b_ticks": 1}
  - name: loop_if_empty_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <LoopString queue="" value="{v}" if_empty="SKIPPED">
              <TestAction id="a"/>
            </LoopString>
            <TestAction id="b"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 0, "b_ticks": 1}
  - name: loop_child_failure_stops_and_restarts_full__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2;3" value="{v}">
            <TestAction id="a" result="{res}"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
      - mode: once
        set: {"res": "FAILURE"}
        expect_status: FAILURE
        expect_blackboard: {"v": 2}
      - mode: once
        set: {"res": "SUCCESS"}
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
  - name: loop_child_failure_stops_and_restarts_full__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2;3" value="{v}">
            <TestAction id="a" result="{res}"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
      - mode: exactly_once
        set: {"res": "FAILURE"}
        expect_status: FAILURE
        expect_blackboard: {"v": 2}
      - mode: exactly_once
        set: {"res": "SUCCESS"}
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
  - name: loop_running_child_keeps_the_element__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="5;6" value="{v}">
            <TestAction id="a" running="1"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 5}
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 5}
        expect_counters: {"a_ticks": 2}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 6}
        expect_counters: {"a_ticks": 3}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 6}
        expect_counters: {"a_ticks": 4}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 4}
  - name: loop_running_child_keeps_the_element__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="5;6" value="{v}">
            <TestAction id="a" running="1"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 5}
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 5}
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 6}
        expect_counters: {"a_ticks": 3}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 6}
        expect_counters: {"a_ticks": 4}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 4}
  - name: loop_string__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopString queue="red;green" value="{v}">
            <AlwaysSuccess/>
          </LoopString>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": "red"}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": "green"}
      - mode: once
        expect_status: SUCCESS
  - name: loop_string__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopString queue="red;green" value="{v}">
            <AlwaysSuccess/>
          </LoopString>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": "red"}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": "green"}
      - mode: exactly_once
        expect_status: SUCCESS
  - name: loop_double__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopDouble queue="0.5;1.25" value="{v}">
            <AlwaysSuccess/>
          </LoopDouble>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 0.5}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 1.25}
      - mode: once
        expect_status: SUCCESS
  - name: loop_double__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopDouble queue="0.5;1.25" value="{v}">
            <AlwaysSuccess/>
          </LoopDouble>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 0.5}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 1.25}
      - mode: exactly_once
        expect_status: SUCCESS
  - name: loop_bool__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopBool queue="true;false" value="{v}">
            <AlwaysSuccess/>
          </LoopBool>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": true}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": false}
      - mode: once
        expect_status: SUCCESS
  - name: loop_bool__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopBool queue="true;false" value="{v}">
            <AlwaysSuccess/>
          </LoopBool>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": true}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": false}
      - mode: exactly_once
        expect_status: SUCCESS
  - name: loop_value_drives_the_child__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopBool queue="true;false" value="{flag}">
            <TestCondition id="c" value="{flag}"/>
          </LoopBool>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1}
      - mode: once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 2}
  - name: loop_value_drives_the_child__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopBool queue="true;false" value="{flag}">
            <TestCondition id="c" value="{flag}"/>
          </LoopBool>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1}
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 2}
  - name: loop_queue_from_string_entry_is_read_once__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="{q}" value="{v}">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    setup: {"q": "4;5"}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 4, "q": "4;5"}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 5}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: loop_queue_from_string_entry_is_read_once__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="{q}" value="{v}">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    setup: {"q": "4;5"}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 4, "q": "4;5"}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 5}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: loop_queue_from_list_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopDouble queue="{q}" value="{v}">
            <TestAction id="a"/>
          </LoopDouble>
        </BehaviorTree>
      </root>
    setup: {"q": [7, 8.5]}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 7}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 8.5}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: loop_queue_from_list_entry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopDouble queue="{q}" value="{v}">
            <TestAction id="a"/>
          </LoopDouble>
        </BehaviorTree>
      </root>
    setup: {"q": [7, 8.5]}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 7}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 8.5}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: loop_unset_queue_entry_is_empty__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="{q}" value="{v}" if_empty="FAILURE">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0}
  - name: loop_unset_queue_entry_is_empty__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="{q}" value="{v}" if_empty="FAILURE">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a_ticks": 0}
  - name: loop_bad_element_in_entry_is_a_tick_error__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="{q}" value="{v}">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    setup: {"q": "1;two"}
    ticks:
      - mode: once
        expect_status: ERROR
  - name: loop_bad_element_in_entry_is_a_tick_error__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="{q}" value="{v}">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    setup: {"q": "1;two"}
    ticks:
      - mode: exactly_once
        expect_status: ERROR
  - name: loop_halt_restarts_static_queue__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2;3" value="{v}">
            <TestAction id="a" running="-1"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
        expect_counters: {"a_starts": 2}
  - name: loop_halt_restarts_static_queue__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2;3" value="{v}">
            <TestAction id="a" running="-1"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: {"v": 1}
        expect_counters: {"a_starts": 2}
  - name: loop_static_int_queue__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;2;3;4;5" value="{val}">
            <TestCondition id="c" value="{val}"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        mode: while_running
        expect_blackboard: {"val": 5}
        expect_counters: {"c_ticks": 5}
      - mode: halt
        expect_status: IDLE
      - expect_status: SUCCESS
        mode: while_running
        expect_counters: {"c_ticks": 10}
  - name: loop_child_failure_stops_loop__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;1;0;1;1" value="{val}">
            <TestCondition id="c" value="{val}"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: FAILURE
        mode: while_running
        expect_blackboard: {"val": 0}
        expect_counters: {"c_ticks": 3}
  - name: loop_empty_queue_skipped__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="" if_empty="SKIPPED" value="{val}">
            <TestAction id="a"/>
          </LoopInt>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: SKIPPED
        mode: while_running
        expect_counters: {"a_ticks": 0}
  - name: loop_bad_static_element_is_a_load_error
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <LoopInt queue="1;x" value="{v}">
            <AlwaysSuccess/>
          </LoopInt>
        </BehaviorTree>
      </root>
    expect_load_error: true
