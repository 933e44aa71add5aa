# Conformance: the pre-/post-condition attributes and the Precondition decorator.
# Follows BehaviorTree.CPP 4.x src/tree_node.cpp (executeTick: checkPreConditions overrides
# tick(); checkPostConditions only for a completed status; a SKIPPED result is returned but
# not stored, so the node stays IDLE; checkPreConditions: _failureIf, _successIf, _skipIf,
# _while in that order, only while IDLE/SKIPPED, except _while which, false while RUNNING,
# calls haltNode() and returns SKIPPED; checkPostConditions: _onSuccess / _onFailure, then
# _post; haltNode(): halt() then _onHalted), src/controls/*.cpp (resetChildren halts only
# RUNNING children; Sequence/Fallback/Reactive*: SKIPPED children count as passed, all
# skipped -> SKIPPED), include/behaviortree_cpp/decorators/script_precondition.h
# (`_children_running || (...)`: `if` is checked once per child run), tests
# gtest_preconditions.cpp (PreconditionsDecorator.Integers, .ChecksConditionOnce,
# .CanRunChildrenMultipleTimes; Preconditions.Basic, .Issue533, .Issue585,
# .Issue615_NoSkipWhenRunning_A/_B, .Remapping, .WhileCallsOnHalt, .SkippedSequence),
# gtest_postconditions.cpp (PostConditions.BasicTest, .Issue539, .Issue601 — `_post` is NOT
# run on halt, only `_onHalted`: doc-vs-code, docs/pre_postconditions.md says otherwise),
# gtest_skipping.cpp (SkippingLogic.Sequence, .SkipAll).
# KeepRunning / CoroTest / Sleep / RetryUntilSuccessful / ForceSuccess / Parallel of the BT.CPP
# tests are played by TestAction running="-1", Repeat, Inverter and ReactiveSequence.
cases:
  - name: success_if_and_failure_if_skip_the_tick_preconditions_basic
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:=1"/>
          <TestAction id="a" _successIf="A==1"/>
          <TestAction id="b" _successIf="A==2"/>
          <Fallback>
            <TestAction id="c" _failureIf="A==1"/>
            <TestAction id="d" _failureIf="A!=1"/>
          </Fallback>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0, b_ticks: 1, c_ticks: 0, d_ticks: 1 }

  - name: post_conditions_basic_test
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:=1; B:=1; C:=1; D:=1"/>
          <AlwaysSuccess _onSuccess="B=42"/>
          <Inverter>
            <AlwaysSuccess _failureIf="A!=0" _onFailure="C=42"/>
          </Inverter>
          <Inverter>
            <AlwaysFailure _onFailure="D=42"/>
          </Inverter>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { B: 42, C: 42, D: 42 }

  - name: on_success_and_on_failure_fire_only_for_their_status_post_for_both
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="s := 0; f := 0; p := 0"/>
          <AlwaysSuccess _onSuccess="s += 1" _onFailure="f += 1" _post="p += 1"/>
          <Inverter>
            <AlwaysFailure _onSuccess="s += 10" _onFailure="f += 10" _post="p += 10"/>
          </Inverter>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { s: 1, f: 10, p: 11 }

  - name: on_success_runs_before_post
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="o := ''"/>
          <AlwaysSuccess _post="o = o .. 'p'" _onSuccess="o = o .. 's'"/>
          <Inverter><AlwaysFailure _post="o = o .. 'P'" _onFailure="o = o .. 'F'"/></Inverter>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { o: "spFP" }

  - name: precondition_outcomes_run_the_post_conditions
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="s := 0; f := 0; p := 0"/>
          <TestAction id="a" _successIf="true" _onSuccess="s += 1" _post="p += 1"/>
          <Inverter>
            <TestAction id="b" _failureIf="true" _onFailure="f += 1" _post="p += 1"/>
          </Inverter>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { s: 1, f: 1, p: 2 }
        expect_counters: { a_ticks: 0, b_ticks: 0 }

  - name: skipped_node_runs_no_post_condition
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <AlwaysSuccess _skipIf="true" _post="p := 1" _onSuccess="s := 1" _onFailure="f := 1"/>
          <AlwaysSuccess/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_absent: [p, s, f]

  - name: post_not_run_while_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="1" _post="p := 1"/>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_absent: [p]
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: { p: 1 }

  - name: evaluation_order_failure_if_first
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" _skipIf="true" _successIf="true" _failureIf="true" _while="false"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 0 }

  - name: evaluation_order_success_if_before_skip_if
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" _while="false" _skipIf="true" _successIf="true"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0 }

  - name: evaluation_order_all_four_scripts_run_in_order_when_none_fires
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="o := ''"/>
          <TestAction id="a" _while="o = o .. 'w'; true" _skipIf="o = o .. 'k'; false" _successIf="o = o .. 's'; false" _failureIf="o = o .. 'f'; false"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { o: "fskw" }
        expect_counters: { a_ticks: 1 }

  - name: evaluation_order_stops_at_the_first_that_fires
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="o := ''"/>
          <Inverter>
            <TestAction id="a" _while="o = o .. 'w'; true" _skipIf="o = o .. 'k'; true" _successIf="o = o .. 's'; true" _failureIf="o = o .. 'f'; false"/>
          </Inverter>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_blackboard: { o: "fs" }
        expect_counters: { a_ticks: 0 }

  - name: skipping_logic_sequence
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:=1"/>
          <TestAction id="a" _successIf="A==2" _failureIf="A!=1" _skipIf="A==1"/>
          <TestAction id="b"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0, b_ticks: 1 }

  - name: skip_all_children_of_a_sequence_gives_skipped
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a" _skipIf="A==1"/>
          <TestAction id="b" _skipIf="A&lt;2"/>
          <TestAction id="c" _skipIf="A&gt;0"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { A: 1 }
    ticks:
      - expect_status: SKIPPED
        expect_counters: { a_ticks: 0, b_ticks: 0, c_ticks: 0 }

  - name: skipped_node_stays_idle_and_is_re_evaluated_skipped_sequence
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence><AlwaysSuccess _skipIf="skip"/></Sequence>
      </BehaviorTree></root>
    setup: { skip: true }
    ticks:
      - mode: while_running
        expect_status: SKIPPED
      - set: { skip: false }
        mode: while_running
        expect_status: SUCCESS
      - set: { skip: true }
        mode: while_running
        expect_status: SKIPPED
      - set: { skip: false }
        mode: while_running
        expect_status: SUCCESS

  - name: skipped_root_leaf_reports_skipped
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" _skipIf="true"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SKIPPED
        expect_counters: { a_ticks: 0 }
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: { a_ticks: 0 }

  - name: skip_if_on_an_action_that_would_run_issue585
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:=1"/>
          <TestAction id="coro" running="10" _skipIf="A==1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: { coro_ticks: 0 }

  - name: skip_if_ignored_while_running_control_issue615_a
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence _skipIf="check == true">
          <TestAction id="a" running="-1"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { check: false }
    ticks:
      - expect_status: RUNNING
      - set: { check: true }
        expect_status: RUNNING
        expect_counters: { a_ticks: 2, a_halts: 0 }

  - name: skip_if_ignored_while_running_leaf_issue615_b
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="keep" running="-1" _skipIf="check==false"/>
      </BehaviorTree></root>
    setup: { check: false }
    ticks:
      - expect_status: SKIPPED
        expect_counters: { keep_ticks: 0 }
      - set: { check: true }
        expect_status: RUNNING
      - set: { check: false }
        expect_status: RUNNING
        expect_counters: { keep_ticks: 2, keep_starts: 1 }

  - name: success_if_and_failure_if_ignored_while_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="2" _successIf="done" _failureIf="bad"/>
      </BehaviorTree></root>
    setup: { done: false, bad: false }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - set: { done: true, bad: true }
        mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 3 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 3 }

  - name: skip_if_issue533_chain_of_on_success
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a" _skipIf="A!=1"/>
          <TestAction id="b" _skipIf="A!=2" _onSuccess="A=1"/>
          <TestAction id="c" _skipIf="A!=3" _onSuccess="A=2"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { A: 3 }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0, b_ticks: 0, c_ticks: 1 }
        expect_blackboard: { A: 2 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0, b_ticks: 1, c_ticks: 1 }
        expect_blackboard: { A: 1 }
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 1, c_ticks: 1 }

  - name: skip_if_on_subtrees_with_remapped_ports_preconditions_remapping
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <Sequence>
            <Script code="param := true; value := true"/>
            <SubTree ID="Sub1" param="{param}"/>
            <SubTree ID="Sub1" param="{value}"/>
            <SubTree ID="Sub1" param="true"/>
            <SubTree ID="Sub1" param="false"/>
            <TestAction id="a"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Sub1">
          <Sequence>
            <SubTree ID="Sub2" _skipIf="param != true"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Sub2">
          <TestAction id="b"/>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 3 }

  - name: fallback_skipped_children_are_passed_over
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestAction id="a" _skipIf="true"/>
          <TestAction id="b" result="FAILURE"/>
          <TestAction id="c" _skipIf="true"/>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 0, b_ticks: 1, c_ticks: 0 }

  - name: fallback_all_children_skipped_gives_skipped
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <TestAction id="a" _skipIf="true"/>
          <TestAction id="b" _while="false"/>
        </Fallback>
      </BehaviorTree></root>
    ticks:
      - expect_status: SKIPPED
        expect_counters: { a_ticks: 0, b_ticks: 0 }

  - name: reactive_sequence_all_children_skipped_gives_skipped
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="c" value="{go}" _skipIf="true"/>
          <TestAction id="a" _skipIf="true"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: SKIPPED
        expect_counters: { c_ticks: 0, a_ticks: 0 }

  - name: reactive_fallback_all_children_skipped_gives_skipped
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="c" value="{go}" _skipIf="true"/>
          <TestAction id="a" _skipIf="true"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: SKIPPED
        expect_counters: { c_ticks: 0, a_ticks: 0 }

  - name: reactive_fallback_skipped_then_failure_gives_failure
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveFallback>
          <TestCondition id="c" value="{go}" _skipIf="true"/>
          <TestAction id="a" result="FAILURE"/>
        </ReactiveFallback>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: FAILURE
        expect_counters: { c_ticks: 0, a_ticks: 1 }

  - name: reactive_sequence_re_evaluates_a_skipped_child_each_tick
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestAction id="a" _skipIf="skip"/>
          <TestAction id="b" running="-1"/>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { skip: true }
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 0, b_ticks: 1 }
      - set: { skip: false }
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 2, b_starts: 1 }
      - set: { skip: true }
        expect_status: RUNNING
        expect_counters: { a_ticks: 1, b_ticks: 3 }

  - name: skipped_inner_sequence_counts_as_passed_in_the_outer_one
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Sequence>
            <TestAction id="a" _skipIf="true"/>
            <TestAction id="b" _skipIf="true"/>
          </Sequence>
          <TestAction id="c"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0, b_ticks: 0, c_ticks: 1 }

  - name: inverter_passes_skipped_through
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Inverter><TestAction id="a" _skipIf="true"/></Inverter>
      </BehaviorTree></root>
    ticks:
      - expect_status: SKIPPED
        expect_counters: { a_ticks: 0 }

  - name: repeat_passes_skipped_through
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Repeat num_cycles="3"><TestAction id="a" _skipIf="true"/></Repeat>
      </BehaviorTree></root>
    ticks:
      - expect_status: SKIPPED
        expect_counters: { a_ticks: 0 }

  - name: failure_if_on_a_control_node_ticks_no_child
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence _failureIf="stop" _onFailure="why := 'stopped'">
          <TestAction id="a"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { stop: true }
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 0 }
        expect_blackboard: { why: stopped }
      - set: { stop: false }
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }

  - name: on_success_of_a_control_node_runs_once_when_it_completes
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="n := 0"/>
          <Sequence _onSuccess="n += 1">
            <TestAction id="a" running="1"/>
            <TestAction id="b"/>
          </Sequence>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: { n: 0 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: { n: 1 }

  - name: while_false_when_idle_skips
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" running="-1" _while="go"/>
      </BehaviorTree></root>
    setup: { go: false }
    ticks:
      - expect_status: SKIPPED
        expect_counters: { a_ticks: 0 }
      - set: { go: true }
        expect_status: RUNNING
        expect_counters: { a_ticks: 1 }

  - name: while_false_while_running_halts_and_calls_on_halted
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="keep" running="-1" _while="A==1" _onHalted="B=69" _post="P := 1"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { A: 1, B: 0 }
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { B: 0 }
      - expect_status: RUNNING
        expect_counters: { keep_ticks: 2 }
      - set: { A: 0 }
        expect_status: SKIPPED
        expect_blackboard: { B: 69 }
        expect_counters: { keep_halts: 1, keep_ticks: 2 }
        expect_absent: [P]
      - expect_status: SKIPPED
        expect_counters: { keep_starts: 1, keep_halts: 1 }
      - set: { A: 1 }
        expect_status: RUNNING
        expect_counters: { keep_starts: 2 }

  - name: while_false_while_running_exactly_once
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="keep" running="-1" _while="go" _onHalted="h := 1"/>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_absent: [h]
      - set: { go: false }
        mode: exactly_once
        expect_status: SKIPPED
        expect_blackboard: { h: 1 }
        expect_counters: { keep_halts: 1, keep_ticks: 1 }

  - name: while_halting_a_child_lets_the_sequence_go_on
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a" running="-1" _while="go"/>
          <TestAction id="b"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: RUNNING
        expect_counters: { b_ticks: 0 }
      - set: { go: false }
        expect_status: SUCCESS
        expect_counters: { a_halts: 1, b_ticks: 1 }

  - name: while_on_a_control_node_halts_its_running_children
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence _while="go" _onHalted="h := 'seq'">
          <TestAction id="a"/>
          <TestAction id="b" running="-1" _onHalted="hb := 'b'"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: RUNNING
      - set: { go: false }
        expect_status: SKIPPED
        expect_blackboard: { h: seq, hb: b }
        expect_counters: { a_ticks: 1, b_halts: 1 }

  - name: doc_vs_code_on_halted_not_post_when_a_reactive_parent_halts_issue601
    # doc-vs-code: docs/pre_postconditions.md says _post runs on HALTED too; TreeNode::haltNode
    # runs only _onHalted, and PostConditions.Issue601 asserts test == "halted".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="test := 'start'"/>
          <ReactiveSequence>
            <TestCondition id="c" value="{go}"/>
            <TestAction id="a" running="-1" _onHalted="test = 'halted'" _post="test = 'post'"/>
          </ReactiveSequence>
        </Sequence>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { test: start }
      - set: { go: false }
        expect_status: FAILURE
        expect_blackboard: { test: halted }
        expect_counters: { a_halts: 1 }

  - name: on_halted_not_post_when_the_tree_is_halted
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a" running="-1" _onHalted="h := 1" _post="p := 1" _onFailure="f := 1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_blackboard: { h: 1 }
        expect_absent: [p, f]
        expect_counters: { a_halts: 1 }

  - name: on_halted_only_for_nodes_that_were_running_when_a_parent_halts
    # ControlNode::resetChildren / haltChild: haltNode() only for a RUNNING child, the
    # others are just reset (no _onHalted).
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ReactiveSequence>
          <TestCondition id="go" value="{go}"/>
          <Sequence _onHalted="hs := 1">
            <TestAction id="a" _onHalted="ha := 1"/>
            <TestAction id="b" running="-1" _onHalted="hb := 1"/>
            <TestAction id="c" _onHalted="hc := 1"/>
          </Sequence>
        </ReactiveSequence>
      </BehaviorTree></root>
    setup: { go: true }
    ticks:
      - expect_status: RUNNING
      - set: { go: false }
        expect_status: FAILURE
        expect_blackboard: { hs: 1, hb: 1 }
        expect_absent: [ha, hc]
        expect_counters: { b_halts: 1, c_ticks: 0 }

  - name: post_conditions_run_on_every_retry_issue539
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="x:=0; y:=0"/>
          <Repeat num_cycles="5">
            <AlwaysSuccess _onSuccess="x  += 1" _post="y  += 1"/>
          </Repeat>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { x: 5, y: 5 }

  - name: post_conditions_per_cycle_with_exactly_once
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="x:=0; y:=0"/>
          <Repeat num_cycles="3">
            <AlwaysSuccess _onSuccess="x += 1" _post="y += 1"/>
          </Repeat>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: { x: 1, y: 1 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_blackboard: { x: 2, y: 2 }
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: { x: 3, y: 3 }

  - name: precondition_default_else_is_failure
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Precondition if="ok"><TestAction id="a"/></Precondition>
      </BehaviorTree></root>
    setup: { ok: false }
    ticks:
      - expect_status: FAILURE
        expect_counters: { a_ticks: 0 }
      - set: { ok: true }
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }

  - name: precondition_else_running
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Precondition if="ok" else="RUNNING"><TestAction id="a"/></Precondition>
      </BehaviorTree></root>
    setup: { ok: false }
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 0 }
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: { a_ticks: 0 }
      - set: { ok: true }
        expect_status: SUCCESS
        expect_counters: { a_ticks: 1 }

  - name: precondition_else_success_lets_a_sequence_continue
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Precondition if="false" else="SUCCESS"><TestAction id="a"/></Precondition>
          <TestAction id="b"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0, b_ticks: 1 }

  - name: precondition_else_skipped_propagates
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Precondition if="false" else="SKIPPED"><TestAction id="a"/></Precondition>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SKIPPED
        expect_counters: { a_ticks: 0 }

  - name: doc_vs_code_precondition_checks_condition_once
    # doc-vs-code: the docs say `if` is re-checked every tick while the child runs;
    # script_precondition.h (`_children_running || ...`) and the BT.CPP test check it once.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:=0"/>
          <Script code="B:=0"/>
          <Precondition if=" A==0 " else="FAILURE">
            <TestAction id="keep" running="-1" _while="B==0"/>
          </Precondition>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - set: { A: 1 }
        expect_status: RUNNING
        expect_counters: { keep_ticks: 2, keep_halts: 0 }
      - set: { B: 1 }
        expect_status: SUCCESS
        expect_counters: { keep_halts: 1 }

  - name: precondition_checks_condition_once_exactly_once
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Precondition if="ok" else="FAILURE">
          <TestAction id="a" running="2"/>
        </Precondition>
      </BehaviorTree></root>
    setup: { ok: true }
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - set: { ok: false }
        mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: { a_ticks: 3 }
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: { a_ticks: 3 }

  - name: precondition_can_run_children_multiple_times
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:=0"/>
          <Script code="B:=0"/>
          <Script code="C:=1"/>
          <Repeat num_cycles="3">
            <Sequence>
              <Precondition if=" A==0 " else="SUCCESS">
                <TestAction id="a"/>
              </Precondition>
              <TestAction id="k1" running="-1" _while="C==0"/>
              <TestAction id="k2" running="-1" _while="B==0"/>
            </Sequence>
          </Repeat>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
        expect_counters: { a_ticks: 1 }
      - set: { A: 1, B: 1, C: 0 }
        expect_status: RUNNING
        expect_counters: { a_ticks: 1 }
      - set: { A: 0, C: 1 }
        expect_status: SUCCESS
        expect_counters: { a_ticks: 2 }

  - name: precondition_script_runtime_error_is_a_node_error
    # checkPreConditions runs the executor inside executeTick; its RuntimeError propagates.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <TestAction id="a" _skipIf="ghost == 1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_counters: { a_ticks: 0 }
      - set: { ghost: 1 }
        expect_status: SKIPPED
        expect_counters: { a_ticks: 0 }

  - name: post_condition_script_runtime_error_is_a_node_error
    # checkPostConditions: `ghost = 1` on a missing entry throws "doesn't exist, yet".
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" _onSuccess="ghost = 1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_counters: { a_ticks: 1 }
        expect_absent: [ghost]
