# Switch2..Switch6, following BehaviorTree.CPP 4.10's tests/gtest_switch.cpp (SwitchTest.DefaultCase,
# Case1, Case2, CaseNone, CaseSwitchToDefault, CaseSwitchToAction2, ActionFailure) and the code of
# include/behaviortree_cpp/controls/switch_node.h: `variable` is read on every tick, a new match
# halts the previously running case, the last child is the default, equality is exact string,
# else both parse fully as int, else as real (float epsilon). A SKIPPED case makes the Switch
# SKIPPED. No yields: both tick modes agree.
cases:
  - name: unset_variable_goes_to_default__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: unset_variable_goes_to_default__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: case_1_matches__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "1"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "a2_ticks": 0, "d_ticks": 0}
  - name: case_1_matches__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "1"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "a2_ticks": 0, "d_ticks": 0}
  - name: case_2_matches__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "42"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: case_2_matches__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "42"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: integer_entry_matches_its_text__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": 42}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: integer_entry_matches_its_text__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": 42}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: no_match_goes_to_default__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "666"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: no_match_goes_to_default__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "666"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: leading_zeros_compare_as_integers__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "042"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: leading_zeros_compare_as_integers__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "042"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: real_text_equal_to_integer_case__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "1.0"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "a2_ticks": 0, "d_ticks": 0}
  - name: real_text_equal_to_integer_case__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "1.0"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "a2_ticks": 0, "d_ticks": 0}
  - name: trailing_characters_do_not_match__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "1x"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: trailing_characters_do_not_match__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "1x"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: leading_plus_does_not_parse__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "+1"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: leading_plus_does_not_parse__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": "+1"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: whitespace_does_not_parse__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": " 1"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: whitespace_does_not_parse__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": " 1"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 0, "d_ticks": 1}
  - name: double_entry_matches_integer_case__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": 42.0}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: double_entry_matches_integer_case__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"r": 0, "var": 42.0}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 0, "a2_ticks": 1, "d_ticks": 0}
  - name: real_cases_compare_within_float_epsilon__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="0.1" case_2="2.5">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "0.10000001"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "d_ticks": 0}
  - name: real_cases_compare_within_float_epsilon__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="0.1" case_2="2.5">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "0.10000001"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "d_ticks": 0}
  - name: case_from_blackboard__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="{c1}" case_2="x">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "go", "c1": "go"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1}
  - name: case_from_blackboard__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="{c1}" case_2="x">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "go", "c1": "go"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1}
  - name: switch_to_another_case_halts_the_running_one__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "1", "r": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a1_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a1_ticks": 2}
      - mode: once
        set: {"var": "42"}
        expect_status: RUNNING
        expect_counters: {"a1_halts": 1, "a2_ticks": 1}
  - name: switch_to_another_case_halts_the_running_one__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "1", "r": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a1_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a1_ticks": 2}
      - mode: exactly_once
        set: {"var": "42"}
        expect_status: RUNNING
        expect_counters: {"a1_halts": 1, "a2_ticks": 1}
  - name: switch_to_default_halts_the_running_case__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "42", "r": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a2_ticks": 1}
      - mode: once
        set: {"var": "nothing"}
        expect_status: RUNNING
        expect_counters: {"a2_halts": 1, "d_ticks": 1}
  - name: switch_to_default_halts_the_running_case__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "42", "r": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a2_ticks": 1}
      - mode: exactly_once
        set: {"var": "nothing"}
        expect_status: RUNNING
        expect_counters: {"a2_halts": 1, "d_ticks": 1}
  - name: failing_case_fails__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" result="FAILURE"/>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": 1}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_counters: {"a1_ticks": 1, "d_ticks": 0}
  - name: failing_case_fails__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" result="FAILURE"/>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": 1}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_counters: {"a1_ticks": 1, "d_ticks": 0}
  - name: skipped_case_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <SkipUnlessUpdated entry="never_written"><TestAction id="a1"/></SkipUnlessUpdated>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "1"}
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a1_ticks": 0, "d_ticks": 0}
  - name: skipped_case_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <SkipUnlessUpdated entry="never_written"><TestAction id="a1"/></SkipUnlessUpdated>
            <TestAction id="a2"/>
            <TestAction id="d"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "1"}
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a1_ticks": 0, "d_ticks": 0}
  - name: first_matching_case_wins__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch3 variable="{var}" case_1="7" case_2="7.0" case_3="7">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="d"/>
          </Switch3>
        </BehaviorTree>
      </root>
    setup: {"var": "7.0"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "a2_ticks": 0}
  - name: first_matching_case_wins__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch3 variable="{var}" case_1="7" case_2="7.0" case_3="7">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="d"/>
          </Switch3>
        </BehaviorTree>
      </root>
    setup: {"var": "7.0"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a1_ticks": 1, "a2_ticks": 0}
  - name: switch4_last_case__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="d"/>
          </Switch4>
        </BehaviorTree>
      </root>
    setup: {"var": "c4"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a4_ticks": 1, "d_ticks": 0}
  - name: switch4_last_case__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="d"/>
          </Switch4>
        </BehaviorTree>
      </root>
    setup: {"var": "c4"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a4_ticks": 1, "d_ticks": 0}
  - name: switch4_default__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="d"/>
          </Switch4>
        </BehaviorTree>
      </root>
    setup: {"var": "none"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"d_ticks": 1}
  - name: switch4_default__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch4 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="d"/>
          </Switch4>
        </BehaviorTree>
      </root>
    setup: {"var": "none"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"d_ticks": 1}
  - name: switch5_last_case__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="d"/>
          </Switch5>
        </BehaviorTree>
      </root>
    setup: {"var": "c5"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a5_ticks": 1, "d_ticks": 0}
  - name: switch5_last_case__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="d"/>
          </Switch5>
        </BehaviorTree>
      </root>
    setup: {"var": "c5"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a5_ticks": 1, "d_ticks": 0}
  - name: switch5_default__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="d"/>
          </Switch5>
        </BehaviorTree>
      </root>
    setup: {"var": "none"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"d_ticks": 1}
  - name: switch5_default__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch5 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="d"/>
          </Switch5>
        </BehaviorTree>
      </root>
    setup: {"var": "none"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"d_ticks": 1}
  - name: switch6_last_case__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5" case_6="c6">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="a6"/>
            <TestAction id="d"/>
          </Switch6>
        </BehaviorTree>
      </root>
    setup: {"var": "c6"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a6_ticks": 1, "d_ticks": 0}
  - name: switch6_last_case__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5" case_6="c6">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="a6"/>
            <TestAction id="d"/>
          </Switch6>
        </BehaviorTree>
      </root>
    setup: {"var": "c6"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a6_ticks": 1, "d_ticks": 0}
  - name: switch6_default__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5" case_6="c6">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="a6"/>
            <TestAction id="d"/>
          </Switch6>
        </BehaviorTree>
      </root>
    setup: {"var": "none"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"d_ticks": 1}
  - name: switch6_default__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch6 variable="{var}" case_1="c1" case_2="c2" case_3="c3" case_4="c4" case_5="c5" case_6="c6">
            <TestAction id="a1"/>
            <TestAction id="a2"/>
            <TestAction id="a3"/>
            <TestAction id="a4"/>
            <TestAction id="a5"/>
            <TestAction id="a6"/>
            <TestAction id="d"/>
          </Switch6>
        </BehaviorTree>
      </root>
    setup: {"var": "none"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"d_ticks": 1}
  - name: halt_forgets_the_running_case__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "1", "r": -1}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a1_halts": 1}
      - mode: once
        set: {"var": "42"}
        expect_status: RUNNING
        expect_counters: {"a1_halts": 1, "a2_ticks": 1}
  - name: halt_forgets_the_running_case__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Switch2 variable="{var}" case_1="1" case_2="42">
            <TestAction id="a1" running="{r}"/>
            <TestAction id="a2" running="{r}"/>
            <TestAction id="d" running="{r}"/>
          </Switch2>
        </BehaviorTree>
      </root>
    setup: {"var": "1", "r": -1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a1_halts": 1}
      - mode: exactly_once
        set: {"var": "42"}
        expect_status: RUNNING
        expect_counters: {"a1_halts": 1, "a2_ticks": 1}
