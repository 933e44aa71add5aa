# Conformance: the script language inside trees (Script, ScriptCondition, Precondition `if`).
# Follows BehaviorTree.CPP 4.x tests/script_parser_test.cpp (ParserTest.Equations,
# ParserTest.AnyTypes, ParserTest.NotInitializedComparison, ParserTest.NewLine,
# ParserTest.TokenizerEdgeCases, ParserTest.ChainedComparisons, ParserTest.OperatorPrecedence,
# ParserTest.UnaryOperators, ParserTest.TernaryExpressions, ParserTest.MultipleStatements,
# ParserTest.OperatorAssociativity_Issue1029, ParserTest.CompareWithNegativeNumber_Issue832),
# tests/gtest_preconditions.cpp (PreconditionsDecorator.DoubleEquals / StringEquals),
# tests/gtest_blackboard.cpp (BlackboardTest.RootBlackboard: `@` keys from nested SubTrees),
# include/behaviortree_cpp/scripting/operators.hpp (ExprBinaryArithmetic: `..` concatenates
# string..string / string..number, two numbers give an empty Any; bitwise operators throw on
# non-integers; ExprComparison: string vs number converts the string; ExprAssignment: `=` on a
# missing entry throws "doesn't exist, yet", a string into a non-numeric-string number entry
# throws, compound results are copyInto()'d back into the entry's type, an empty right side
# throws "not initialized"; ExprName: "Variable not found"), actions/script_node.h (always
# SUCCESS; the `code` port is re-parsed at tick when it changes, a bad script then throws) and
# conditions/script_condition.h (SUCCESS iff the value casts to true).
# Numbers compare numerically in expect_blackboard (true == 1), so where the int-vs-double
# distinction matters the case renders the value through `..` (std::to_string: "%ld" / "%f").
cases:
  - name: colon_assign_creates_an_integer_entry
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><Script code="x := 5"/></BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { x: 5 }

  - name: arithmetic_precedence_and_left_associativity
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="a := 2 + 3 * 4 - 1; b := (2 + 3) * 4; c := 12 / 3 / 2; d := 12 / 3 * 2; e := 10 - 3 - 2; f := 5 - 2 + 1; g := 2 * (3 + 4)"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 13, b: 20, c: 2, d: 8, e: 5, f: 4, g: 14 }

  - name: division_is_done_in_double
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="y := 5; h := y / 2; t := y * 2; m := y - 3"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { h: 2.5, t: 10, m: 2 }

  - name: unary_minus_not_and_complement
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="a := -(3 + 2); b := 10 + -3; c := !true; d := !false; e := !!true; f := ~0; x := 6; g := -x"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: -5, b: 7, c: 0, d: 1, e: 1, f: -1, g: -6 }

  - name: bitwise_operators_on_integers
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="y := 5; x := 3; a := y &amp; x; o := y | x; e := y ^ x; p := 6 | 3 &amp; 5"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 1, o: 7, e: 6, p: 7 }

  - name: bitwise_operator_on_a_real_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="y := 5; z := y ^ 5.1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_absent: [z]

  - name: logic_and_binds_tighter_than_or
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="a := false || true &amp;&amp; true; b := false &amp;&amp; true || true; c := true &amp;&amp; (6 | 0); d := false &amp;&amp; false || false"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 1, b: 1, c: 1, d: 0 }

  - name: comparisons_return_one_or_zero
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 3; y := 5; lt := x &lt; y; gt := y &gt; x; ne := y != x; eq := y == x; le := x &lt;= 3; ge := x &gt;= 4; e5 := y == 5"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { lt: 1, gt: 1, ne: 1, eq: 0, le: 1, ge: 0, e5: 1 }

  - name: comparison_binds_tighter_than_logic
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 3; y := 5; a := y == x &amp;&amp; x == 3; b := y == x || x == 3; c := (y == x) &amp;&amp; (x == 3)"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 0, b: 1, c: 0 }

  - name: chained_comparisons
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="a := 1 &lt; 2 &lt; 3; b := 3 &gt; 2 &gt; 1; c := 1 &lt; 2 &gt; 3; d := 5 == 5 == 5; e := 5 == 5 != 3; f := 1 &lt;= 2 &lt;= 3; g := 3 &gt;= 2 &gt;= 1; h := 3 &gt; 2 &gt; 2"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 1, b: 1, c: 0, d: 1, e: 1, f: 1, g: 1, h: 0 }

  - name: compare_with_negative_literal_issue832
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="A := 0; a := A!=-1; b := A==-1; c := A&gt;-1; d := A&lt;-1; B := -1; e := B!=-1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 1, b: 0, c: 1, d: 0, e: 0 }

  - name: failure_if_with_negative_literal_issue832
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code=" A:=0 "/>
          <AlwaysSuccess _failureIf="A!=-1"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE

  - name: string_comparisons_are_lexicographic
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="a := 'hello' == 'hello'; b := 'hello' != 'world'; c := 'hello' &lt; 'world'; d := 'hello' &gt; 'world'"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 1, b: 1, c: 1, d: 0 }

  - name: string_compared_with_number_is_converted
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="par1 := '3'; par2 := 3; par3 := 4; a := par1 == par2; b := par1 != par3; c := par3 &gt; par1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 1, b: 1, c: 1 }

  - name: doubles_compare_with_float_epsilon
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code=" A:=1.1; B:=(1.0+0.1); C:= 2.0 "/>
          <Script code="ab := A == B; ac := A == C; nac := A != C"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { ab: 1, ac: 0, nac: 1 }

  - name: literals_hex_real_exponent_and_booleans
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="h := 0x100; H := 0X100; r := 3.14; e1 := 3.14e2; e2 := 3e-2; t := true; f := false"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { h: 256, H: 256, r: 3.14, e1: 314, e2: 0.03, t: 1, f: 0 }

  - name: compound_assignments_on_an_integer_keep_it_an_integer
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 3; x += 1; a := 'x=' .. x; x -= 2; x *= 3; x /= 2; b := 'x=' .. x"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { x: 3, a: "x=4", b: "x=3" }

  - name: compound_division_truncating_an_integer_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="b := 5"/>
          <Script code="b /= 2"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_blackboard: { b: 5 }

  - name: arithmetic_result_is_a_double
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="c := 1 + 2; s := 'v' .. c; n := 7; t := 'n=' .. n"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { c: 3, s: "v3.000000", t: "n=7" }

  - name: plus_concatenates_two_strings
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="A:='hello'; B:=' '; C:='world'; D := A+B+C"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { A: hello, B: " ", C: world, D: "hello world" }

  - name: plus_string_and_number_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="A := 'a'; D := A + 1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_absent: [D]

  - name: dotdot_concatenates_and_is_left_associative
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="A:='hello'; B:=' world'; C := A .. B; D := A .. ' ' .. B; E := '65'; F := '66'; G := E..F"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { C: "hello world", D: "hello  world", G: "6566" }

  - name: dotdot_between_two_numbers_is_empty_and_cannot_be_assigned
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 1..2"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR

  - name: plus_assign_appends_to_a_string
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="s := 'ab'; s += 'cd'"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { s: abcd }

  - name: minus_assign_on_a_string_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="s := 'ab'"/>
          <Script code="s -= 'b'"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_blackboard: { s: ab }

  - name: string_whitespace_is_preserved
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="A:= '   right'; B:= ' center '; C:= 'left    '  "/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { A: "   right", B: " center ", C: "left    " }

  - name: ternary_picks_a_branch
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="x := 3; y := 5; a := y == x ? 'T' : 'F'; b := y != x ? 'T' : 'F'; c := true ? 2 + 3 : 10; d := false ? 10 : 2 + 3; e := 3 &gt; 2 ? 'yes' : 'no'; f := 3 &lt; 2 ? 'yes' : 'no'"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: F, b: T, c: 5, d: 5, e: "yes", f: "no" }

  - name: ternary_evaluates_only_the_chosen_branch
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="k := 1; r := k == 1 ? 'one' : missing_key"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { r: one }

  - name: assign_existing_to_a_missing_key_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="new_var = 69"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_absent: [new_var]

  - name: assign_existing_overwrites_a_present_key
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="x := 1; x = 2"/>
          <Script code="y = 42"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { y: 7 }
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { x: 2, y: 42 }

  - name: compound_assign_to_a_missing_key_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="counter += 1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_absent: [counter]

  - name: type_lock_number_rejects_a_non_numeric_string
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="x := 3"/>
          <Script code="x = 'msg'"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_blackboard: { x: 3 }

  - name: type_lock_number_rejects_a_string_variable
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="x := 3; A := 'hello'"/>
          <Script code="x = A"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_blackboard: { x: 3, A: hello }

  - name: type_lock_string_rejects_a_number
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A := 'hello'"/>
          <Script code="A = 1.0"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_blackboard: { A: hello }

  - name: type_lock_colon_assign_on_an_existing_entry_is_checked_too
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A := 'hello'"/>
          <Script code="A := 2"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_blackboard: { A: hello }

  - name: number_entry_accepts_a_numeric_string
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="n := 1; n = '7'"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { n: 7 }

  - name: booleans_are_numbers
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="v1 := true; v2 := false"/>
          <Script code="a := v1 &amp;&amp; v2; o := v1 || v2; v2 = !v2"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { v1: 1, v2: 1, a: 0, o: 1 }

  - name: repeated_semicolons_and_newlines_separate_statements
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="a:=1;;; b:=2;;"/>
          <Script code="A:=5;&#10;B:=6"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { a: 1, b: 2, A: 5, B: 6 }

  - name: script_is_success_whatever_its_value
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="1 == 2"/>
          <Script code="false"/>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS

  - name: reading_a_missing_variable_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="y := nothing_here + 1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_absent: [y]

  - name: statements_before_an_error_have_run
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="first := 1; oops = 2; never := 3"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR
        expect_blackboard: { first: 1 }
        expect_absent: [oops, never]

  - name: script_condition_follows_the_blackboard
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ScriptCondition code="x &gt; 2"/>
      </BehaviorTree></root>
    setup: { x: 3 }
    ticks:
      - expect_status: SUCCESS
      - set: { x: 1 }
        expect_status: FAILURE
      - set: { x: 4 }
        expect_status: SUCCESS

  - name: script_condition_uses_the_last_statement
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ScriptCondition code="a := 1; a == 2"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: FAILURE
        expect_blackboard: { a: 1 }

  - name: script_condition_on_a_missing_variable_is_an_error
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <ScriptCondition code="ghost == 1"/>
      </BehaviorTree></root>
    ticks:
      - expect_status: ERROR

  - name: script_condition_inside_a_fallback
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Fallback>
          <ScriptCondition code="mode == 'auto'"/>
          <TestAction id="manual"/>
        </Fallback>
      </BehaviorTree></root>
    setup: { mode: auto }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { manual_ticks: 0 }
      - set: { mode: manual }
        expect_status: SUCCESS
        expect_counters: { manual_ticks: 1 }

  - name: script_code_read_from_the_blackboard
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="{c}"/>
      </BehaviorTree></root>
    setup: { c: "x := 9" }
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { x: 9 }
      - set: { c: "x += 1" }
        expect_status: SUCCESS
        expect_blackboard: { x: 10 }

  - name: script_code_changed_to_a_syntax_error_fails_at_tick
    # script_node.h: tick() calls loadExecutor(), which re-parses a changed `code` and throws.
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Script code="{c}"/>
      </BehaviorTree></root>
    setup: { c: "x := 1" }
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { x: 1 }
      - set: { c: "x := (1 + " }
        expect_status: ERROR
        expect_blackboard: { x: 1 }

  - name: root_keys_with_at_from_nested_subtrees
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="SubA">
          <Sequence>
            <SubTree ID="SubB"/>
            <Script code="@var3:=3; local_a := 1"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="SubB">
          <Sequence>
            <ScriptCondition code="@msg == 'hello'"/>
            <Script code="@var4:=4; @msg = @msg .. '!'"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Main">
          <Sequence>
            <Script code="msg:='hello'"/>
            <SubTree ID="SubA"/>
            <Script code="var1:=1"/>
            <Script code="@var2:=2"/>
          </Sequence>
        </BehaviorTree>
      </root>
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { var1: 1, var2: 2, var3: 3, var4: 4, msg: "hello!" }
        expect_absent: [local_a]

  - name: plain_key_inside_a_subtree_is_local
    xml: |
      <root BTCPP_format="4" main_tree_to_execute="Main">
        <BehaviorTree ID="Sub">
          <Sequence>
            <Script code="x := 5"/>
            <ScriptCondition code="x == 5 &amp;&amp; @x == 1"/>
          </Sequence>
        </BehaviorTree>
        <BehaviorTree ID="Main"><SubTree ID="Sub"/></BehaviorTree>
      </root>
    setup: { x: 1 }
    ticks:
      - expect_status: SUCCESS
        expect_blackboard: { x: 1 }

  - name: precondition_integers
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:=1; B:=1; C:=3"/>
          <Precondition if="A==B" else="FAILURE"><TestAction id="a"/></Precondition>
          <Precondition if="A==C" else="SUCCESS"><TestAction id="b"/></Precondition>
          <Precondition if="A!=C" else="FAILURE"><TestAction id="c"/></Precondition>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 1, b_ticks: 0, c_ticks: 1 }

  - name: precondition_string_equals
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <Script code="A:='hello'"/>
          <Script code="B:='world'"/>
          <Script code="C:='world'"/>
          <Precondition if=" A==B " else="SUCCESS"><TestAction id="a"/></Precondition>
          <Precondition if=" B==C " else="FAILURE"><TestAction id="b"/></Precondition>
        </Sequence>
      </BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 0, b_ticks: 1 }
