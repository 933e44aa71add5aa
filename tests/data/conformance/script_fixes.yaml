# Cases that first failed against hoi-bt's engine and are fixed now (regression guards).
# The comments describe what hoi-bt did before each fix.
# Script and pre/post-condition cases; each names the BT.CPP source that fixes the expectation.
cases:
  - name: numeric_string_into_an_integer_entry_stores_a_double
    # operators.hpp ExprAssignment: string into a number entry without a converter ->
    # `*dst_ptr = Any(StringToDouble(value, env))`, so the entry becomes a double.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="n := 1; n = '7'; s := 'n=' .. n"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { n: 7, s: "n=7.000000" }

  - name: halt_tree_runs_on_halted_of_every_node
    # BT.CPP src/bt_factory.cpp Tree::haltTree(): `rootNode()->haltNode();` then
    # `auto visitor = [](BT::TreeNode* node) { node->haltNode(); };
    #  BT::applyRecursiveVisitor(rootNode(), visitor);` — haltNode() is called on EVERY node,
    # and src/tree_node.cpp TreeNode::haltNode() is `halt();` + the ON_HALTED script with no
    # status check. So after haltTree() the `_onHalted` of the completed node `a` and of the
    # never-ticked node `c` run as well. hoi-bt runs `_onHalted` only for RUNNING nodes
    # (tree.rs halt_slot: `if me.status == Status::Running`), so ha/hc stay absent.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence _onHalted="hs := 1">
          <TestAction id="a" _onHalted="ha := 1"/>
          <TestAction id="b" running="-1" _onHalted="hb := 1"/>
          <TestAction id="c" _onHalted="hc := 1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: RUNNING
      - mode: halt
        expect_status: IDLE
        expect_blackboard: { hs: 1, ha: 1, hb: 1, hc: 1 }
        expect_counters: { b_halts: 1, a_halts: 0, c_ticks: 0 }

  # ---- Script / ScriptCondition / Precondition read their script when constructed ----------
  # BT.CPP actions/script_node.h, conditions/script_condition.h and
  # decorators/script_precondition.h: the constructor calls loadExecutor(), which does
  #   if(!getInput("code", script)) throw RuntimeError("Missing port [code] in Script");
  #   auto executor = ParseScript(script); if(!executor) throw RuntimeError(executor.error());
  # (Precondition: "Missing parameter [if] in Precondition"). The node is constructed inside
  # createTree, with the blackboard that `setup:` fills, so a missing port, a `{key}` that is not
  # on the blackboard yet, or a `{key}` holding a bad script fails the LOAD. hoi-bt loads these
  # trees and reports the problem only when the node is ticked (a node error).
  - name: script_without_code_fails_the_load
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Script/></BehaviorTree></root>
    expect_load_error: true

  - name: script_condition_without_code_fails_the_load
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><ScriptCondition/></BehaviorTree></root>
    expect_load_error: true

  - name: precondition_without_if_fails_the_load
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Precondition><AlwaysSuccess/></Precondition>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_code_key_missing_at_build_fails_the_load
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Script code="{c}"/></BehaviorTree></root>
    expect_load_error: true

  - name: script_code_key_holding_a_syntax_error_at_build_fails_the_load
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Script code="{c}"/></BehaviorTree></root>
    setup: { c: "x := (1 + " }
    expect_load_error: true

  - name: script_condition_code_key_holding_a_syntax_error_at_build_fails_the_load
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><ScriptCondition code="{c}"/></BehaviorTree></root>
    setup: { c: "a == " }
    expect_load_error: true

  - name: precondition_if_key_holding_a_syntax_error_at_build_fails_the_load
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Precondition if="{c}"><AlwaysSuccess/></Precondition>
      </BehaviorTree></root>
    setup: { c: "(a" }
    expect_load_error: true
