# SkipUnlessUpdated, WaitValueUpdate and WasEntryUpdated, following BehaviorTree.CPP 4.10's
# tests/gtest_updates.cpp and src/decorators/updated_decorator.cpp / src/actions/updated_action.cpp:
# each node remembers the entry's sequence id from its last look; the first look at an entry that
# was ever written counts as an update, a missing (or never written) entry does not; a RUNNING
# child is ticked on without looking at the entry. Neither node yields: both tick modes agree.
cases:
  - name: skip_unless_updated_first_look_counts__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
      - mode: once
        set: {"x": 2}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_first_look_counts__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        set: {"x": 2}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_same_value_written_counts__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: SUCCESS
      - mode: once
        set: {"x": 1}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_same_value_written_counts__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        set: {"x": 1}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_bare_key__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="x">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": "hello"}
    ticks:
      - mode: once
        expect_status: SUCCESS
      - mode: once
        expect_status: SKIPPED
      - mode: once
        set: {"x": "again"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_bare_key__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="x">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": "hello"}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        expect_status: SKIPPED
      - mode: exactly_once
        set: {"x": "again"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_missing_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="missing">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 0}
      - mode: once
        set: {"missing": 3}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: skip_unless_updated_missing_entry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="missing">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        set: {"missing": 3}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: skip_unless_updated_never_written_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 0}
  - name: skip_unless_updated_never_written_entry__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 0}
  - name: skip_unless_updated_running_child_continues__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a" running="2"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 3}
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 3}
  - name: skip_unless_updated_running_child_continues__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a" running="2"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 3}
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 3}
  - name: skip_unless_updated_halt__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a" running="-1"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
  - name: skip_unless_updated_halt__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SkipUnlessUpdated entry="{x}">
            <TestAction id="a" running="-1"/>
          </SkipUnlessUpdated>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_counters: {"a_halts": 1}
      - mode: exactly_once
        expect_status: SKIPPED
        expect_counters: {"a_ticks": 1}
  - name: skip_unless_updated_in_sequence_with_writer__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="x" value="1"/>
            <SkipUnlessUpdated entry="x">
              <TestAction id="a"/>
            </SkipUnlessUpdated>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_in_sequence_with_writer__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SetBlackboard output_key="x" value="1"/>
            <SkipUnlessUpdated entry="x">
              <TestAction id="a"/>
            </SkipUnlessUpdated>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2}
  - name: skip_unless_updated_skipped_in_sequence_passes__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SkipUnlessUpdated entry="{x}">
              <TestAction id="a"/>
            </SkipUnlessUpdated>
            <TestAction id="b"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
  - name: skip_unless_updated_skipped_in_sequence_passes__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <SkipUnlessUpdated entry="{x}">
              <TestAction id="a"/>
            </SkipUnlessUpdated>
            <TestAction id="b"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
  - name: wait_value_update_waits__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WaitValueUpdate entry="{x}">
            <TestAction id="a"/>
          </WaitValueUpdate>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: once
        set: {"x": 5}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: wait_value_update_waits__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WaitValueUpdate entry="{x}">
            <TestAction id="a"/>
          </WaitValueUpdate>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
      - mode: exactly_once
        set: {"x": 5}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: wait_value_update_first_look_counts__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WaitValueUpdate entry="{x}">
            <TestAction id="a"/>
          </WaitValueUpdate>
        </BehaviorTree>
      </root>
    setup: {"x": 0}
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: wait_value_update_first_look_counts__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WaitValueUpdate entry="{x}">
            <TestAction id="a"/>
          </WaitValueUpdate>
        </BehaviorTree>
      </root>
    setup: {"x": 0}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1}
  - name: wait_value_update_halt__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WaitValueUpdate entry="{x}">
            <TestAction id="a"/>
          </WaitValueUpdate>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
  - name: wait_value_update_halt__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WaitValueUpdate entry="{x}">
            <TestAction id="a"/>
          </WaitValueUpdate>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 0}
  - name: was_entry_updated__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WasEntryUpdated entry="{x}"/>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: SUCCESS
      - mode: once
        expect_status: FAILURE
      - mode: once
        set: {"x": 2}
        expect_status: SUCCESS
      - mode: once
        expect_status: FAILURE
  - name: was_entry_updated__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WasEntryUpdated entry="{x}"/>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        expect_status: FAILURE
      - mode: exactly_once
        set: {"x": 2}
        expect_status: SUCCESS
      - mode: exactly_once
        expect_status: FAILURE
  - name: was_entry_updated_missing__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WasEntryUpdated entry="missing"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
      - mode: once
        set: {"missing": true}
        expect_status: SUCCESS
  - name: was_entry_updated_missing__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WasEntryUpdated entry="missing"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
      - mode: exactly_once
        set: {"missing": true}
        expect_status: SUCCESS
  - name: was_entry_updated_never_written__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WasEntryUpdated entry="{x}"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: FAILURE
  - name: was_entry_updated_never_written__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <WasEntryUpdated entry="{x}"/>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: FAILURE
  - name: two_watchers_track_separately__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <ForceSuccess><WasEntryUpdated entry="x"/></ForceSuccess>
            <WasEntryUpdated entry="x"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: once
        expect_status: SUCCESS
      - mode: once
        expect_status: FAILURE
  - name: two_watchers_track_separately__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence>
            <ForceSuccess><WasEntryUpdated entry="x"/></ForceSuccess>
            <WasEntryUpdated entry="x"/>
          </Sequence>
        </BehaviorTree>
      </root>
    setup: {"x": 1}
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
      - mode: exactly_once
        expect_status: FAILURE
  - name: entry_updates_no_entry__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence><SubTree ID="Check" _autoremap="true"/></Sequence>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
  - name: entry_updates_no_entry__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence><SubTree ID="Check" _autoremap="true"/></Sequence>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
  - name: entry_updates_initialized__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence><SetBlackboard output_key="A" value="1"/><SubTree ID="Check" _autoremap="true"/></Sequence>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 0, "b_ticks": 1}
  - name: entry_updates_initialized__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence><SetBlackboard output_key="A" value="1"/><SubTree ID="Check" _autoremap="true"/></Sequence>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 0, "b_ticks": 1}
  - name: entry_updates_update_once__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence><SetBlackboard output_key="A" value="1"/><Repeat num_cycles="2"><SubTree ID="Check" _autoremap="true"/></Repeat></Sequence>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
  - name: entry_updates_update_once__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Sequence><SetBlackboard output_key="A" value="1"/><Repeat num_cycles="2"><SubTree ID="Check" _autoremap="true"/></Repeat></Sequence>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
  - name: entry_updates_update_twice__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Repeat num_cycles="2"><Sequence><SetBlackboard output_key="A" value="1"/><SubTree ID="Check" _autoremap="true"/></Sequence></Repeat>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 0, "b_ticks": 2}
  - name: entry_updates_update_twice__while_running
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Repeat num_cycles="2"><Sequence><SetBlackboard output_key="A" value="1"/><SubTree ID="Check" _autoremap="true"/></Sequence></Repeat>
          </BehaviorTree>
          <BehaviorTree ID="Check">
            <Sequence>
              <Fallback>
                <WasEntryUpdated entry="A"/>
                <TestAction id="a"/>
              </Fallback>
              <SkipUnlessUpdated entry="A">
                <TestAction id="b"/>
              </SkipUnlessUpdated>
            </Sequence>
        </BehaviorTree>
      </root>
    main_tree: Main
    ticks:
      - mode: while_running
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 0, "b_ticks": 2}
