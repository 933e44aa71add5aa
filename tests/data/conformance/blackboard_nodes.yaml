# SetBlackboard and UnsetBlackboard, following BehaviorTree.CPP 4.10's tests/gtest_blackboard.cpp
# (BlackboardTest.SetOutputFromText, SetBlackboard_Issue725, SetBlackboard_Upd_Ts_SeqId,
# SetBlackboard_WithPortRemapping, BlackboardTest.Unset...) and
# include/behaviortree_cpp/actions/set_blackboard_node.h / unset_blackboard_node.h:
# `output_key` names the entry without braces, a literal value is written as a string and
# converted to the destination's type if it has one, `{src}` copies the source value with its type,
# every write bumps the sequence id. Leaves: both tick modes agree.
cases:
  - name: set_literal_string__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="x" value="hello"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"x": "hello"}
  - name: set_literal_string__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="x" value="hello"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"x": "hello"}
  - name: set_literal_into_typed_entry_converts__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="n" value="7"/>
            <TestCondition id="c" value="{n}"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"n": 5}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"n": 7}
  - name: set_literal_into_typed_entry_converts__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="n" value="7"/>
            <TestCondition id="c" value="{n}"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"n": 5}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"n": 7}
  - name: set_copies_from_source_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="dst" value="{src}"/>
        </BehaviorTree>
      </root>
    setup: {"src": 42}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"dst": 42, "src": 42}
  - name: set_copies_from_source_entry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="dst" value="{src}"/>
        </BehaviorTree>
      </root>
    setup: {"src": 42}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"dst": 42, "src": 42}
  - name: set_copies_bool__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="flag" value="{src}"/>
            <TestCondition id="c" value="{flag}"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"src": true}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"flag": true}
        expect_counters: {"c_ticks": 1}
  - name: set_copies_bool__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="flag" value="{src}"/>
            <TestCondition id="c" value="{flag}"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"src": true}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"flag": true}
        expect_counters: {"c_ticks": 1}
  - name: set_from_unset_source_fails__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="dst" value="{nothing}"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_absent: ["dst"]
  - name: set_from_unset_source_fails__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="dst" value="{nothing}"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_absent: ["dst"]
  - name: set_overwrites__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="x" value="first"/>
            <SetBlackboard output_key="x" value="second"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"x": "second"}
  - name: set_overwrites__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="x" value="first"/>
            <SetBlackboard output_key="x" value="second"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"x": "second"}
  - name: set_output_key_from_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="{k}" value="v"/>
        </BehaviorTree>
      </root>
    setup: {"k": "target"}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"target": "v", "k": "target"}
  - name: set_output_key_from_entry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SetBlackboard output_key="{k}" value="v"/>
        </BehaviorTree>
      </root>
    setup: {"k": "target"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"target": "v", "k": "target"}
  - name: set_bumps_sequence_id_every_time__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="x" value="same"/>
            <WasEntryUpdated entry="x"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
      - mode: once
        expect_status: SUCCESS
      - mode: once
        expect_status: SUCCESS
  - name: set_bumps_sequence_id_every_time__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="x" value="same"/>
            <WasEntryUpdated entry="x"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        expect_status: SUCCESS
  - name: set_in_subtree_writes_remapped_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SubTree ID="Writer" target="{out}"/>
          </BehaviorTree>
          <BehaviorTree ID="Writer">
            <SetBlackboard output_key="target" value="from_sub"/>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_blackboard: {"out": "from_sub"}
  - name: set_in_subtree_writes_remapped_entry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SubTree ID="Writer" target="{out}"/>
          </BehaviorTree>
          <BehaviorTree ID="Writer">
            <SetBlackboard output_key="target" value="from_sub"/>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_blackboard: {"out": "from_sub"}
  - name: unset_removes_the_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <UnsetBlackboard key="x"/>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_absent: ["x"]
  - name: unset_removes_the_entry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <UnsetBlackboard key="x"/>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_absent: ["x"]
  - name: unset_missing_entry_succeeds__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <UnsetBlackboard key="nothing"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
  - name: unset_missing_entry_succeeds__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <UnsetBlackboard key="nothing"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
  - name: unset_then_updated_check_fails__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <UnsetBlackboard key="x"/>
            <WasEntryUpdated entry="x"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: FAILURE
        expect_absent: ["x"]
  - name: unset_then_updated_check_fails__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <UnsetBlackboard key="x"/>
            <WasEntryUpdated entry="x"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
        expect_absent: ["x"]
  - name: set_then_unset__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="tmp" value="1"/>
            <UnsetBlackboard key="tmp"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_absent: ["tmp"]
  - name: set_then_unset__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="tmp" value="1"/>
            <UnsetBlackboard key="tmp"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_absent: ["tmp"]
