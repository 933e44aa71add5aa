# Conformance: script syntax errors are load-time errors (createTree throws).
# Follows BehaviorTree.CPP 4.x tests/script_parser_test.cpp (ParserTest.TokenizerEdgeCases:
# ValidateScript rejects "'hello", "0x", "0xG", "3e", "3e+", "", "   ", "\t\n\r";
# ParserTest.AnyTypes_Failing: "3foo", "65."), src/script_tokenizer.cpp / src/script_parser.cpp
# (missing operands, unbalanced parentheses, `?` without `:`), actions/script_node.h,
# conditions/script_condition.h, decorators/script_precondition.h (their constructors call
# loadExecutor(), which throws RuntimeError(ParseScript(...).error())), and the factory's
# parsing of the `_failureIf _successIf _skipIf _while _onSuccess _onFailure _post _onHalted`
# attributes when the node is instantiated (ParseScript error -> throw), so a bad script fails
# the load even in a branch or SubTree that is never ticked.
cases:
  - name: script_missing_operand_after_assign
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := "/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_missing_operand_after_binary_operator
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 1 +"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_leading_binary_operator
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := * 2"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_unclosed_parenthesis
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := (1 + 2"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_extra_closing_parenthesis
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 1 + 2)"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_unterminated_string
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 'hello"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_number_followed_by_letters
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 3foo"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_real_without_fraction_digits
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 65."/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_hex_without_digits
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 0x"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_hex_with_a_non_hex_digit
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 0xG"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_exponent_without_digits
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 3e"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_exponent_sign_without_digits
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 3e+"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_empty_code
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code=""/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_whitespace_only_code
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="   "/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_tab_newline_only_code
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="&#9;&#10;&#13;"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_ternary_without_colon
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := true ? 1"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_assignment_without_target
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code=":= 5"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: script_condition_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ScriptCondition code="a == "/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: precondition_if_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Precondition if="(a" else="FAILURE"><AlwaysSuccess/></Precondition>
      </BehaviorTree></root>
    expect_load_error: true

  - name: failure_if_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess _failureIf="a =="/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: success_if_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess _successIf="(a"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: skip_if_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess _skipIf="a &lt;"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: while_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess _while="'open"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: on_success_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess _onSuccess="x := "/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: on_failure_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysFailure _onFailure="x := 3foo"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: post_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess _post="x := 1 +"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: on_halted_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <TestAction id="a" _onHalted="x := )"/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: skip_if_empty_script
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <AlwaysSuccess _skipIf=""/>
      </BehaviorTree></root>
    expect_load_error: true

  - name: attribute_on_a_control_node_syntax_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence _skipIf="a ==="><AlwaysSuccess/></Sequence>
      </BehaviorTree></root>
    expect_load_error: true

  - name: syntax_error_in_a_branch_that_is_never_ticked
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <AlwaysSuccess/>
          <Script code="x := (1"/>
        </Fallback>
      </BehaviorTree></root>
    expect_load_error: true

  - name: syntax_error_inside_a_subtree
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Main">
          <Sequence><AlwaysFailure/><SubTree ID="Sub"/></Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Sub">
          <AlwaysSuccess _onSuccess="done := "/>
        </BehaviorTree>
      </root>
    expect_load_error: true

  - name: valid_scripts_in_every_attribute_load_and_run
    # The control case: the same attributes with valid scripts load (so the cases above fail
    # for their syntax error, not for the attribute).
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="a := 1;; b := 'x'"/>
          <ScriptCondition code="a == 1"/>
          <Precondition if="(a)" else="FAILURE"><AlwaysSuccess/></Precondition>
          <AlwaysSuccess _failureIf="a == 2" _successIf="(a == 3)" _skipIf="a &lt; 0" _while="true"
                         _onSuccess="c := 1" _onFailure="d := 3" _post="e := 1 + 2" _onHalted="f := 0"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { c: 1, e: 3 }
        expect_absent: [d, f]
