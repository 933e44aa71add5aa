# SequenceWithMemory, following BehaviorTree.CPP 4.10's tests/gtest_sequence.cpp
# (SequenceWithMemoryTest / ComplexSequenceWithMemoryTest: ConditionsTrue, Conditions1ToFalse,
# Action1DoneSeq, Action2FailureSeq, Action2HaltSeq) and src/controls/sequence_with_memory_node.cpp:
# a failure or a halt keeps the index (the next activation restarts at that child, Nav2 #3258),
# and after a child that completed synchronously from IDLE it yields RUNNING with a wake-up
# (invisible in `once` mode, one tick per child in `exactly_once`).
cases:
  - name: sync_children__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a"/>
            <TestAction id="b" result="{res}"/>
            <TestAction id="c"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
  - name: sync_children_yield__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a"/>
            <TestAction id="b" result="{res}"/>
            <TestAction id="c"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    setup: {"res": "SUCCESS"}
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
      - expect_status: SUCCESS
        mode: exactly_once
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 1}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 2}
  - name: failure_keeps_the_index__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a"/>
            <TestAction id="b" result="{res}"/>
            <TestAction id="c"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 1, "c_ticks": 0}
      - expect_status: FAILURE
        expect_counters: {"a_ticks": 1, "b_ticks": 2, "c_ticks": 0}
      - set: {"res": "SUCCESS"}
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1, "b_ticks": 3, "c_ticks": 1}
      - expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 4, "c_ticks": 2}
  - name: failure_keeps_the_index__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a"/>
            <TestAction id="b" result="{res}"/>
            <TestAction id="c"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    setup: {"res": "FAILURE"}
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1}
      - expect_status: FAILURE
        mode: exactly_once
        expect_counters: {"b_ticks": 1}
      - mode: exactly_once
        set: {"res": "SUCCESS"}
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 2}
      - expect_status: SUCCESS
        mode: exactly_once
        expect_counters: {"a_ticks": 1, "c_ticks": 1}
  - name: halt_keeps_the_index__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a"/>
            <TestAction id="b" running="-1"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"b_halts": 1}
      - expect_status: RUNNING
        mode: exactly_once
        expect_counters: {"a_ticks": 1, "b_starts": 2}
  - name: halt_keeps_the_index__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a"/>
            <TestAction id="b" running="-1"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 1}
      - mode: halt
        expect_status: IDLE
        expect_counters: {"b_halts": 1}
      - expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_starts": 2}
  - name: running_child_remembered__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a" running="1"/>
            <TestAction id="b" running="1"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
      - mode: once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "b_ticks": 1}
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 2}
  - name: running_child_remembered__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <TestAction id="a" running="1"/>
            <TestAction id="b" running="1"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 1, "b_ticks": 0}
      - mode: exactly_once
        expect_status: RUNNING
        expect_counters: {"a_ticks": 2, "b_ticks": 1}
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 2, "b_ticks": 2}
  - name: all_skipped_is_skipped__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory><SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated><SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated></SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SKIPPED
  - name: all_skipped_is_skipped__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory><SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated><SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated></SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SKIPPED
  - name: skipped_child_passes__once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - mode: once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
  - name: skipped_child_passes__exactly_once
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <SequenceWithMemory>
            <SkipUnlessUpdated entry="never_written"><AlwaysSuccess/></SkipUnlessUpdated>
            <TestAction id="a"/>
          </SequenceWithMemory>
        </BehaviorTree>
      </root>
    ticks:
      - mode: exactly_once
        expect_status: SUCCESS
        expect_counters: {"a_ticks": 1}
