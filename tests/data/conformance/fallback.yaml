# Conformance: Fallback (memory) and nested fallbacks.
# Follows BehaviorTree.CPP tests/gtest_fallback.cpp (SimpleFallbackTest.ConditionTrue,
# SimpleFallbackTest.ConditionChangeWhileRunning, SimpleFallbackWithMemoryTest.ConditionFalse,
# SimpleFallbackWithMemoryTest.ConditionTurnToTrue, ComplexFallbackWithMemoryTest.ConditionsTrue,
# .Condition1False, .ConditionsFalse, .Conditions1ToTrue, .Action1Failed) and
# src/controls/fallback_node.cpp (FallbackNode::tick / halt; asynch_=false never yields).
cases:
  - name: fallback_first_success_wins_and_later_children_are_not_ticked
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b"/>
          <TestAction id="c"/>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 2, b_ticks: 2, c_ticks: 0 }

  - name: fallback_all_fail_in_one_tick_in_both_modes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" result="FAILURE"/>
          <AlwaysFailure/>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 1, b_ticks: 1 }
      - expect_status: FAILURE
        expect_counters: { a_ticks: 2, b_ticks: 2 }

  - name: fallback_condition_true_skips_the_action
    # SimpleFallbackTest.ConditionTrue
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a" running="-1"/>
        </Fallback>
      </BehaviorTree></root>
    setup: { flag: true }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 1, a_ticks: 0 }

  - name: fallback_memory_ignores_condition_turning_true_while_action_runs
    # SimpleFallbackTest.ConditionChangeWhileRunning / SimpleFallbackWithMemoryTest.ConditionTurnToTrue:
    # the failed condition is not re-ticked, the action keeps running.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestCondition id="c" value="{flag}"/>
          <TestAction id="a" running="2"/>
        </Fallback>
      </BehaviorTree></root>
    setup: { flag: false }
    ticks:
      - expect_status: RUNNING
        expect_counters: { c_ticks: 1, a_ticks: 1 }
      - set: { flag: true }
        mode: exactly_once
        expect_status: RUNNING
        expect_counters: { c_ticks: 1, a_ticks: 2, a_halts: 0 }
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 1, a_ticks: 3 }
      - expect_status: SUCCESS
        expect_counters: { c_ticks: 2, a_ticks: 3 }

  - name: nested_fallbacks_conditions_true
    # ComplexFallbackWithMemoryTest.ConditionsTrue / Condition1False
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <Fallback>
            <TestCondition id="c1" value="{f1}"/>
            <TestCondition id="c2" value="{f2}"/>
          </Fallback>
          <Fallback>
            <TestAction id="a1" running="1"/>
            <TestAction id="a2" running="1"/>
          </Fallback>
        </Fallback>
      </BehaviorTree></root>
    setup: { f1: false, f2: true }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { c1_ticks: 1, c2_ticks: 1, a1_ticks: 0 }

  - name: nested_fallbacks_conditions_false_then_true_keeps_the_action
    # ComplexFallbackWithMemoryTest.ConditionsFalse / Conditions1ToTrue / Conditions2ToTrue
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <Fallback>
            <TestCondition id="c1" value="{f1}"/>
            <TestCondition id="c2" value="{f2}"/>
          </Fallback>
          <Fallback>
            <TestAction id="a1" running="2"/>
            <TestAction id="a2" running="1"/>
          </Fallback>
        </Fallback>
      </BehaviorTree></root>
    setup: { f1: false, f2: false }
    ticks:
      - expect_status: RUNNING
        expect_counters: { c1_ticks: 1, c2_ticks: 1, a1_starts: 1 }
      - set: { f1: true, f2: true }
        expect_status: RUNNING
        expect_counters: { c1_ticks: 1, c2_ticks: 1, a1_ticks: 2, a2_ticks: 0 }
      - expect_status: SUCCESS
        expect_counters: { a1_ticks: 3, a2_ticks: 0 }

  - name: nested_fallbacks_action1_failed_moves_to_action2
    # ComplexFallbackWithMemoryTest.Action1Failed: the failing running action hands over to
    # the next child within the same tick.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <Fallback>
            <TestCondition id="c1" value="false"/>
            <TestCondition id="c2" value="false"/>
          </Fallback>
          <Fallback>
            <TestAction id="a1" running="1" result="FAILURE"/>
            <TestAction id="a2" running="2"/>
          </Fallback>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a1_ticks: 1, a2_ticks: 0 }
      - expect_status: RUNNING
        expect_counters: { a1_ticks: 2, a2_ticks: 1, a2_starts: 1 }
      - expect_status: RUNNING
        expect_counters: { c1_ticks: 1, c2_ticks: 1, a1_ticks: 2, a2_ticks: 2 }
      - expect_status: SUCCESS
        expect_counters: { a2_ticks: 3 }

  - name: fallback_success_resets_so_next_tick_starts_at_child_0
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" running="1"/>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 1 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 2 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_starts: 2 }

  - name: fallback_halt_halts_the_running_child_and_resets_the_index
    # FallbackNode::halt: current_child_idx_ = 0; ControlNode::halt.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestAction id="a" result="FAILURE"/>
          <TestAction id="b" running="-1"/>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: { a_halts: 0, b_halts: 1 }
      - expect_status: RUNNING
        expect_counters: { a_ticks: 2, b_starts: 2 }

  - name: fallback_while_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestAction id="a" running="2" result="FAILURE"/>
          <TestAction id="b" running="1" result="FAILURE"/>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: FAILURE
        expect_counters: { a_ticks: 3, b_ticks: 2 }
