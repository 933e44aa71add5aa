# IfThenElse and WhileDoElse, following BehaviorTree.CPP 4.10's tests/gtest_if_then_else.cpp and
# tests/gtest_while_do_else.cpp and the code of src/controls/if_then_else_node.cpp /
# while_do_else_node.cpp: IfThenElse evaluates its condition once per activation and remembers
# the branch; WhileDoElse re-ticks the condition every tick and halts the branch it leaves.
# Deliberate change (documented on both nodes): a SKIPPED condition makes the node SKIPPED
# where BehaviorTree.CPP throws. Neither control yields, so both tick modes agree.
cases:
  - name: ite_condition_true_runs_then__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 0, "er": 0, "tres": "SUCCESS", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "t_ticks": 1, "e_ticks": 0}
  - name: ite_condition_true_runs_then__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 0, "er": 0, "tres": "SUCCESS", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "t_ticks": 1, "e_ticks": 0}
  - name: ite_condition_false_runs_else__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 0, "er": 0, "tres": "SUCCESS", "eres": "FAILURE", "flag": false}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1, "t_ticks": 0, "e_ticks": 1}
  - name: ite_condition_false_runs_else__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 0, "er": 0, "tres": "SUCCESS", "eres": "FAILURE", "flag": false}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1, "t_ticks": 0, "e_ticks": 1}
  - name: ite_two_children_condition_false_fails__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1, "t_ticks": 0}
  - name: ite_two_children_condition_false_fails__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"c_ticks": 1, "t_ticks": 0}
  - name: ite_branch_returns_its_status__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 0, "er": 0, "tres": "FAILURE", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"t_ticks": 1}
  - name: ite_branch_returns_its_status__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 0, "er": 0, "tres": "FAILURE", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"t_ticks": 1}
  - name: ite_condition_evaluated_once_per_activation__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 2, "er": 0, "tres": "SUCCESS", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 1}
      - mode: once
        set: {"flag": false}
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 2, "e_ticks": 0}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "t_ticks": 3, "e_ticks": 0}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 2, "t_ticks": 3, "e_ticks": 1}
  - name: ite_condition_evaluated_once_per_activation__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": 2, "er": 0, "tres": "SUCCESS", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 1}
      - mode: exactly_once
        set: {"flag": false}
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 2, "e_ticks": 0}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "t_ticks": 3, "e_ticks": 0}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 2, "t_ticks": 3, "e_ticks": 1}
  - name: ite_running_condition__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestAction id="c" running="1"/>
            <TestAction id="t"/>
            <TestAction id="e"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 0}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 2, "t_ticks": 1, "e_ticks": 0}
  - name: ite_running_condition__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestAction id="c" running="1"/>
            <TestAction id="t"/>
            <TestAction id="e"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 0}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 2, "t_ticks": 1, "e_ticks": 0}
  - name: ite_halt_forgets_the_branch__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": -1, "er": 0, "tres": "SUCCESS", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"t_halts": 1}
      - mode: once
        set: {"flag": false}
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 2, "t_ticks": 1, "e_ticks": 1}
  - name: ite_halt_forgets_the_branch__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="t" running="{tr}" result="{tres}"/>
            <TestAction id="e" running="{er}" result="{eres}"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    setup: {"tr": -1, "er": 0, "tres": "SUCCESS", "eres": "SUCCESS", "flag": true}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "t_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"t_halts": 1}
      - mode: exactly_once
        set: {"flag": false}
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 2, "t_ticks": 1, "e_ticks": 1}
  - name: ite_skipped_condition_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="t"/>
            <TestAction id="e"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"t_ticks": 0, "e_ticks": 0}
  - name: ite_skipped_condition_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="t"/>
            <TestAction id="e"/>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"t_ticks": 0, "e_ticks": 0}
  - name: ite_skipped_branch_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
  - name: ite_skipped_branch_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <IfThenElse>
            <AlwaysSuccess/>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
          </IfThenElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
  - name: wde_condition_true_runs_do__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true, "dr": 0, "er": 0}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "d_ticks": 1, "e_ticks": 0}
  - name: wde_condition_true_runs_do__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true, "dr": 0, "er": 0}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "d_ticks": 1, "e_ticks": 0}
  - name: wde_condition_false_runs_else__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false, "dr": 0, "er": 0}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "d_ticks": 0, "e_ticks": 1}
  - name: wde_condition_false_runs_else__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false, "dr": 0, "er": 0}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"c_ticks": 1, "d_ticks": 0, "e_ticks": 1}
  - name: wde_two_children_condition_false_fails__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"d_ticks": 0}
  - name: wde_two_children_condition_false_fails__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"d_ticks": 0}
  - name: wde_condition_reticked_every_tick__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true, "dr": -1, "er": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "d_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 2, "d_ticks": 2}
  - name: wde_condition_reticked_every_tick__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true, "dr": -1, "er": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 1, "d_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"c_ticks": 2, "d_ticks": 2}
  - name: wde_switching_to_else_halts_do__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true, "dr": -1, "er": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"d_ticks": 1}
      - mode: once
        set: {"flag": false}
        expect_status: RUNNING
        expect_counters: {"c_ticks": 2, "d_halts": 1, "e_ticks": 1}
      - mode: once
        set: {"flag": true}
        expect_status: RUNNING
        expect_counters: {"c_ticks": 3, "e_halts": 1, "d_starts": 2}
  - name: wde_switching_to_else_halts_do__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true, "dr": -1, "er": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"d_ticks": 1}
      - mode: exactly_once
        set: {"flag": false}
        expect_status: RUNNING
        expect_counters: {"c_ticks": 2, "d_halts": 1, "e_ticks": 1}
      - mode: exactly_once
        set: {"flag": true}
        expect_status: RUNNING
        expect_counters: {"c_ticks": 3, "e_halts": 1, "d_starts": 2}
  - name: wde_condition_false_two_children_halts_do__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="-1"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: once
        set: {"flag": false}
        expect_status: FAILURE
        expect_counters: {"d_halts": 1}
  - name: wde_condition_false_two_children_halts_do__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="-1"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": true}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: exactly_once
        set: {"flag": false}
        expect_status: FAILURE
        expect_counters: {"d_halts": 1}
  - name: wde_skipped_condition_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="d"/>
            <TestAction id="e"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"d_ticks": 0, "e_ticks": 0}
  - name: wde_skipped_condition_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="d"/>
            <TestAction id="e"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"d_ticks": 0, "e_ticks": 0}
  - name: wde_halt_halts_the_running_branch__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false, "dr": -1, "er": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"e_halts": 1, "d_halts": 0}
  - name: wde_halt_halts_the_running_branch__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WhileDoElse>
            <TestCondition id="c" value="{flag}"/>
            <TestAction id="d" running="{dr}"/>
            <TestAction id="e" running="{er}"/>
          </WhileDoElse>
        </BehaviorTree>
      </root>
    setup: {"flag": false, "dr": -1, "er": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"e_halts": 1, "d_halts": 0}
