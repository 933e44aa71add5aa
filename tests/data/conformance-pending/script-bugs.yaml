# Pending: script/pre-post-condition cases where hoi-bt differs from BehaviorTree.CPP 4.10.
# Not run by `cargo test` (only tests/data/conformance/ is). Each case names the BT.CPP source
# that fixes the expectation; move it back into tests/data/conformance/ once the engine is fixed.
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
