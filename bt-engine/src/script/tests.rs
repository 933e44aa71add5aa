//! Unit tests. Expectations come from BehaviorTree.CPP 4.10's `tests/script_parser_test.cpp`
//! (test names cited) and from reading `operators.hpp`/`safe_any.hpp`.

use std::collections::HashMap;

use super::*;

/// A blackboard over a map: `None` = an entry that exists without a value.
#[derive(Default)]
struct MapEnv {
    entries: HashMap<String, Option<Value>>,
    enums: HashMap<String, i64>,
}

impl MapEnv {
    fn with_enums(enums: &[(&str, i64)]) -> MapEnv {
        MapEnv {
            enums: enums.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
            ..MapEnv::default()
        }
    }
    fn value(&self, key: &str) -> Option<Value> {
        self.entries.get(key).cloned().flatten()
    }
}

impl ScriptEnv for MapEnv {
    fn get(&self, key: &str) -> Option<Value> {
        self.value(key)
    }
    fn exists(&self, key: &str) -> bool {
        self.entries.contains_key(key)
    }
    fn set(&mut self, key: &str, value: Value) -> Result<(), String> {
        self.entries.insert(key.to_string(), Some(value));
        Ok(())
    }
    fn enum_value(&self, name: &str) -> Option<i64> {
        self.enums.get(name).copied()
    }
}

fn run(env: &mut MapEnv, src: &str) -> Result<Value, ScriptError> {
    Script::parse(src)?.eval(env)
}

fn ok(env: &mut MapEnv, src: &str) -> Value {
    match run(env, src) {
        Ok(v) => v,
        Err(e) => panic!("script {src:?} failed: {}", e.message),
    }
}

fn err(env: &mut MapEnv, src: &str) -> ScriptError {
    match run(env, src) {
        Ok(v) => panic!("script {src:?} should fail, gave {v:?}"),
        Err(e) => e,
    }
}

fn eval_fresh(src: &str) -> Value {
    ok(&mut MapEnv::default(), src)
}

fn parse_error(src: &str) -> ScriptError {
    match Script::parse(src) {
        Ok(s) => panic!("{src:?} should not parse, gave {:?}", s.statements()),
        Err(e) => e,
    }
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn is_double(v: &Value, expected: f64) -> bool {
    matches!(v, Value::Double(d) if *d == expected)
}

// ---------------------------------------------------------------- literals

/// `ParserTest.AnyTypes`.
#[test]
#[allow(clippy::approx_constant)] // 3.14 is the literal under test, not π.
fn literals_any_types() {
    assert!(matches!(eval_fresh("628"), Value::Int(628)));
    assert_eq!(num(&eval_fresh("-628")), -628.0);
    assert!(matches!(eval_fresh("0x100"), Value::Int(256)));
    assert!(matches!(eval_fresh("0X100"), Value::Int(256)));
    assert!(is_double(&eval_fresh("3.14"), 3.14));
    assert!(is_double(&eval_fresh("-3.14"), -3.14));
    assert!(is_double(&eval_fresh("3.14e2"), 314.0));
    assert!(is_double(&eval_fresh("3.14e-2"), 0.0314));
    assert!(is_double(&eval_fresh("3e2"), 300.0));
    assert!(is_double(&eval_fresh("3e-2"), 0.03));
    assert!(is_double(&eval_fresh("3E+2"), 300.0));
    assert_eq!(eval_fresh("'hello world '").as_str(), Some("hello world "));
    // Booleans are the doubles 1.0 / 0.0 (`ExprLiteral(Any(double))` in parsePrefix).
    assert!(is_double(&eval_fresh("true"), 1.0));
    assert!(is_double(&eval_fresh("false"), 0.0));
    // Integers out of int64's range: std::from_chars fails and leaves 0.
    assert!(matches!(eval_fresh("99999999999999999999"), Value::Int(0)));
    assert!(matches!(
        eval_fresh("0x7FFFFFFFFFFFFFFF"),
        Value::Int(i64::MAX)
    ));
    // A string keeps everything between the quotes, `;` and `"` included (no escapes).
    assert_eq!(eval_fresh("'a;b\"c'").as_str(), Some("a;b\"c"));
}

/// `ParserTest.AnyTypes_Failing` and `ParserTest.TokenizerEdgeCases`.
#[test]
fn malformed_literals_are_syntax_errors() {
    for src in [
        "0X100g", "0X100.", "3foo", "65.", "65.43foo", "'hello", "0x", "0xG", "3e", "3e+", "1.5e",
        ".5", "65.x", "1e5x", "0x1.5",
    ] {
        let e = parse_error(src);
        assert!(
            e.message.starts_with("Invalid token"),
            "{src}: {}",
            e.message
        );
        assert_eq!(e.offset, src.find(|c: char| c != ' ').unwrap_or(0), "{src}");
    }
    assert_eq!(
        parse_error("3foo").message,
        "Invalid token '3foo' at position 0"
    );
    assert_eq!(
        parse_error("x := 65.").message,
        "Invalid token '65.' at position 5"
    );
    let unterminated = parse_error("a := 'hello");
    assert_eq!(unterminated.message, "Invalid token ''hello' at position 5");
    assert_eq!((unterminated.offset, unterminated.len), (5, 6));
    // "foo" parses; it fails only when evaluated with no such entry.
    assert!(Script::parse("foo").is_ok());
    assert_eq!(
        err(&mut MapEnv::default(), "foo").message,
        "Variable not found: foo"
    );
}

/// `ParserTest.TokenizerEdgeCases`: empty scripts; `65..66`-style concatenation.
#[test]
fn empty_scripts_and_dotdot_after_integer() {
    for src in ["", "   ", "\t\n\r"] {
        assert_eq!(parse_error(src).message, "Empty Script");
    }
    let mut env = MapEnv::default();
    assert_eq!(
        ok(&mut env, "A:='65'; B:='66'; A..B").as_str(),
        Some("6566")
    );
    // "65..66": Integer(65) DotDot Integer(66); two numbers concatenate to an empty value.
    let script = Script::parse("65..66").unwrap();
    assert_eq!(script.eval_maybe_empty(&mut env), Ok(None));
    assert_eq!(
        script.eval(&mut env).unwrap_err().message,
        "Any::cast failed because it is empty"
    );
}

#[test]
fn syntax_error_messages_and_ranges() {
    let e = parse_error("(1 + 2");
    assert_eq!(
        e.message,
        "Parse error at position 6: expected ')' (got '')"
    );
    assert_eq!((e.offset, e.len), (6, 0));
    let e = parse_error("a ? 1 ; 2");
    assert_eq!(
        e.message,
        "Parse error at position 6: expected ':' in ternary expression (got ';')"
    );
    let e = parse_error("a := ");
    assert_eq!(e.message, "Expected operand at position 5 (got '')");
    let e = parse_error("1 + * 2");
    assert_eq!(e.message, "Expected operand at position 4 (got '*')");
    assert_eq!((e.offset, e.len), (4, 1));
    // A leading `;` is not an operand (BT.CPP's parseAll only skips `;` after a statement).
    assert_eq!(
        parse_error(";a:=1").message,
        "Expected operand at position 0 (got ';')"
    );
    assert_eq!(
        parse_error("a $ b").message,
        "Invalid token '$' at position 2"
    );
    assert_eq!(
        parse_error("a := \"x\"").message,
        "Invalid token '\"' at position 5"
    );
    // Non-ASCII outside strings: one invalid token covering the whole character.
    let e = parse_error("é");
    assert_eq!((e.offset, e.len), (0, 2));
    // Non-associative ternary and assignment: the leftovers are not operands.
    assert!(Script::parse("a ? b : c := 3").is_err());
    assert!(Script::parse("1 2").is_ok(), "statements need no separator");
    assert_eq!(Script::parse("a:=1 b:=2").unwrap().statements().len(), 2);
    // `a@b` is two identifiers, `a` and `@b`.
    assert_eq!(Script::parse("a@b").unwrap().statements().len(), 2);
    // Nesting is bounded instead of overflowing the stack.
    assert!(Script::parse(&"(".repeat(100_000)).is_err());
    assert!(Script::parse(&"-".repeat(100_000)).is_err());
    // A flat chain is not nesting (issue 23 #11): any length parses.
    assert!(Script::parse(&"1+".repeat(100_000).add_one()).is_ok());
    assert!(Script::parse(&"1+(".repeat(100_000).add_one()).is_err());
}

trait AddOne {
    fn add_one(self) -> String;
}
impl AddOne for String {
    fn add_one(mut self) -> String {
        self.push('1');
        self
    }
}

// ---------------------------------------------------------------- equations

/// `ParserTest.Equations`.
#[test]
fn equations() {
    let mut env = MapEnv::default();
    assert_eq!(num(&ok(&mut env, "x:= 3; y:=5; x+y")), 8.0);
    assert_eq!(env.entries.len(), 2);
    assert!(matches!(env.value("x"), Some(Value::Int(3))));
    assert!(matches!(env.value("y"), Some(Value::Int(5))));

    for (src, expected) in [
        ("x+=1", 4.0),
        ("x += 1", 5.0),
        ("x-=1", 4.0),
        ("x -= 1", 3.0),
        ("x*=2", 6.0),
    ] {
        assert_eq!(num(&ok(&mut env, src)), expected, "{src}");
        assert_eq!(env.value("x").as_ref().map(num), Some(expected));
    }
    assert!(is_double(&ok(&mut env, "-x"), -6.0));
    assert_eq!(num(&ok(&mut env, "x/=2")), 3.0);
    // The type lock: x stays an integer through compound assignments.
    assert!(matches!(env.value("x"), Some(Value::Int(3))));

    assert_eq!(num(&ok(&mut env, "y")), 5.0);
    assert!(is_double(&ok(&mut env, "y/2"), 2.5));
    assert!(is_double(&ok(&mut env, "y*2"), 10.0));
    assert!(is_double(&ok(&mut env, "y-x"), 2.0));
    assert!(is_double(&ok(&mut env, "y & x"), f64::from(5 & 3)));
    assert!(is_double(&ok(&mut env, "y | x"), f64::from(5 | 3)));
    assert!(is_double(&ok(&mut env, "y ^ x"), f64::from(5 ^ 3)));
    assert_eq!(
        err(&mut env, "y ^ 5.1").message,
        "Binary operators are not allowed if one of the operands is not an integer"
    );

    // String variables.
    assert_eq!(
        ok(&mut env, "A:='hello'; B:=' '; C:='world'; A+B+C").as_str(),
        Some("hello world")
    );
    assert_eq!(env.entries.len(), 5);
    ok(&mut env, "A= '   right'; B= ' center '; C= 'left    '  ");
    assert_eq!(env.entries.len(), 5);
    assert_eq!(env.value("A").unwrap().as_str(), Some("   right"));
    assert_eq!(env.value("B").unwrap().as_str(), Some(" center "));
    assert_eq!(env.value("C").unwrap().as_str(), Some("left    "));

    // Can't change the type once created.
    assert_eq!(
        err(&mut env, "x=A").message,
        "Any failed string to number conversion"
    );
    assert_eq!(
        err(&mut env, "x='msg'").message,
        "Any failed string to number conversion"
    );
    assert_eq!(
        err(&mut env, "A=1.0").message,
        "Error assigning a value to entry [A] with type [string]. \nThe right operand has \
         type [double] and can't be converted to [string]"
    );

    // Invalid assignments.
    for src in [" 'hello' = 'world' ", " 'hello' = 2.0 ", " 3.0 = 2.0 "] {
        let e = err(&mut env, src);
        assert_eq!(e.message, "Assignment left operand not a blackboard entry");
    }
    let before = env.entries.len();
    let e = err(&mut env, "new_var=69");
    assert_eq!(
        e.message,
        "The blackboard entry [new_var] doesn't exist, yet.\nIf you want to create a new one, \
         use the operator [:=] instead of [=]"
    );
    assert_eq!((e.offset, e.len), (0, 7));
    assert_eq!(env.entries.len(), before);

    // Comparisons.
    for (src, expected) in [
        ("x < y", 1.0),
        ("y > x", 1.0),
        ("y != x", 1.0),
        ("y == x", 0.0),
        (" 'hello' == 'hello'", 1.0),
        (" 'hello' != 'world'", 1.0),
        (" 'hello' < 'world'", 1.0),
        (" 'hello' > 'world'", 0.0),
        ("x > y", 0.0),
        ("y < x", 0.0),
        ("y == 5", 1.0),
        ("x == 3", 1.0),
    ] {
        assert!(is_double(&ok(&mut env, src), expected), "{src}");
    }
    assert_eq!(ok(&mut env, "y == x ? 'T' : 'F'").as_str(), Some("F"));
    assert_eq!(ok(&mut env, "y != x ? 'T' : 'F'").as_str(), Some("T"));
    assert!(is_double(&ok(&mut env, " true "), 1.0));
    assert_eq!(ok(&mut env, " 'true' ").as_str(), Some("true"));

    // Booleans.
    ok(&mut env, "v1:= true; v2:= false");
    assert!(matches!(env.value("v1"), Some(Value::Double(1.0))));
    assert!(matches!(env.value("v2"), Some(Value::Double(0.0))));
    assert!(is_double(&ok(&mut env, " v2 = true "), 1.0));
    assert!(is_double(&ok(&mut env, " v2 = !false "), 1.0));
    assert!(is_double(&ok(&mut env, " v2 = !v2 "), 0.0));
    assert!(is_double(&ok(&mut env, "v1 && v2"), 0.0));
    assert!(is_double(&ok(&mut env, "v1 || v2"), 1.0));
    assert!(is_double(&ok(&mut env, "(y == x) && (x == 3)"), 0.0));
    assert!(is_double(&ok(&mut env, "(y == x) || (x == 3)"), 1.0));
    assert!(is_double(&ok(&mut env, " y == x  &&  x == 3 "), 0.0));
    assert!(is_double(&ok(&mut env, " y == x  ||  x == 3 "), 1.0));

    // Strings compared with numbers are converted.
    assert!(is_double(
        &ok(&mut env, " par1:='3'; par2:=3; par1==par2"),
        1.0
    ));
    assert!(is_double(
        &ok(&mut env, " par1:='3'; par2:=4; par1!=par2"),
        1.0
    ));
}

/// `ParserTest.NotInitializedComparison`: an entry that exists without a value.
#[test]
fn not_initialized_operands() {
    let mut env = MapEnv::default();
    env.entries.insert("x".into(), None);
    for (src, op) in [
        ("x < 0", "<"),
        ("x == 0", "=="),
        ("x > 0", ">"),
        ("x + 1", "+"),
    ] {
        assert_eq!(
            err(&mut env, src).message,
            format!("The left operand of the operator [{op}] is not initialized")
        );
    }
    assert_eq!(
        err(&mut env, "0 < x").message,
        "The right operand of the operator [<] is not initialized"
    );
    assert_eq!(
        err(&mut env, "x += 1").message,
        "The left operand of the operator [+=] is not initialized"
    );
    assert_eq!(
        err(&mut env, "y := x").message,
        "The right operand of the operator [:=] is not initialized"
    );
    // `x := x` on a missing entry: BT.CPP creates the entry before evaluating the right side.
    let mut fresh = MapEnv::default();
    assert_eq!(
        err(&mut fresh, "z := z").message,
        "The right operand of the operator [:=] is not initialized"
    );
    // `=` on an existing entry without a value stores any type.
    assert!(matches!(ok(&mut env, "x = 'now a string'"), Value::Str(_)));
    assert_eq!(err(&mut env, "-w").message, "Variable not found: w");
    env.entries.insert("e".into(), None);
    assert_eq!(
        err(&mut env, "-e").message,
        "ExprUnaryArithmetic: undefined"
    );
    assert_eq!(
        err(&mut env, "e ? 1 : 2").message,
        "Any::cast failed because it is empty"
    );
}

// ---------------------------------------------------------------- enums

/// `ParserTest.EnumsBasic` and `ParserTest.EnumsXML` (enums evaluate to doubles:
/// `ExprName::evaluate` returns `Any(double(enum))`).
#[test]
fn enums() {
    let mut env = MapEnv::with_enums(&[("RED", 1), ("BLUE", 3), ("GREEN", 5), ("THE_ANSWER", 42)]);
    ok(&mut env, "A:=RED");
    ok(&mut env, "B:=RED");
    ok(&mut env, "C:=BLUE");
    assert!(is_double(&ok(&mut env, "A==B"), 1.0));
    assert!(is_double(&ok(&mut env, "A!=C"), 1.0));
    assert_eq!(num(&ok(&mut env, "A")), 1.0);
    assert_eq!(num(&ok(&mut env, "C")), 3.0);
    ok(&mut env, "D:=THE_ANSWER; color3:=GREEN");
    assert_eq!(env.value("D").as_ref().map(num), Some(42.0));
    assert_eq!(env.value("color3").as_ref().map(num), Some(5.0));
    // Enum names win over blackboard keys, and strings naming enums compare as numbers.
    env.entries.insert("RED".into(), Some(Value::Int(100)));
    assert_eq!(num(&ok(&mut env, "RED")), 1.0);
    assert!(is_double(&ok(&mut env, "'BLUE' == 3"), 1.0));
    assert!(is_double(&ok(&mut env, "C == 'BLUE'"), 1.0));
    // Assigning an enum name as a string to a numeric entry converts it (to a double:
    // BT.CPP's ExprAssignment stores `Any(StringToDouble(..))`).
    ok(&mut env, "n := 0; n = 'GREEN'");
    assert!(matches!(env.value("n"), Some(Value::Double(5.0))));
    // `Enums_Issue_523`: `deviceA:=BATT; deviceB:=CONTROLLER; battery_level:=30`.
    let mut env = MapEnv::with_enums(&[("BATT", 1), ("CONTROLLER", 2)]);
    ok(
        &mut env,
        " deviceA:=BATT; deviceB:=CONTROLLER; battery_level:=30 ",
    );
    assert_eq!(env.value("deviceA").as_ref().map(num), Some(1.0));
    assert_eq!(env.value("deviceB").as_ref().map(num), Some(2.0));
    assert!(matches!(env.value("battery_level"), Some(Value::Int(30))));
}

/// `Enums.SubtreeRemapping` (`gtest_enums.cpp`): `fault_status = trigger_fault_status`
/// where the right side is the string `LOW_BATTERY` (a SubTree port literal) and the entry
/// holds the enum `NO_FAULT`: the string converts through the enum table.
#[test]
fn enum_name_string_assigned_to_enum_entry() {
    let mut env = MapEnv::with_enums(&[("NO_FAULT", 0), ("LOW_BATTERY", 1)]);
    ok(&mut env, " fault_status := NO_FAULT ");
    assert!(matches!(
        env.value("fault_status"),
        Some(Value::Double(0.0))
    ));
    env.entries.insert(
        "trigger_fault_status".into(),
        Some(Value::str("LOW_BATTERY")),
    );
    ok(&mut env, "fault_status = trigger_fault_status");
    assert!(matches!(
        env.value("fault_status"),
        Some(Value::Double(1.0))
    ));
    // `Enums.StrintToEnum` / `SwitchNodeWithEnum`: `my_color := Blue` stores the number.
    let mut env = MapEnv::with_enums(&[("Red", 0), ("Blue", 1), ("Green", 2)]);
    ok(&mut env, " my_color := Blue ");
    assert_eq!(env.value("my_color").as_ref().map(num), Some(1.0));
}

/// `ParserTest.Issue595`: `find_enemy==0` with a value written by a node (an integer).
#[test]
fn compare_node_output_with_zero() {
    let mut env = MapEnv::default();
    env.entries.insert("find_enemy".into(), Some(Value::Int(0)));
    assert!(try_truthy(&ok(&mut env, "find_enemy==0")).unwrap());
    // A Bool written by a node is a number.
    env.entries.insert("flag".into(), Some(Value::Bool(true)));
    assert!(is_double(&ok(&mut env, "flag == 1"), 1.0));
    assert!(is_double(&ok(&mut env, "!flag"), 0.0));
    assert!(is_double(&ok(&mut env, "flag + 1"), 2.0));
    assert!(matches!(ok(&mut env, "flag = 0"), Value::Bool(false)));
    assert!(
        err(&mut env, "flag = 2")
            .message
            .contains("can't be converted")
    );
    assert_eq!(ok(&mut env, "'f'..flag").as_str(), Some("f0"));
}

// ---------------------------------------------------------------- precedence

/// `ParserTest.OperatorAssociativity_Issue1029`.
#[test]
fn left_associativity() {
    let mut env = MapEnv::default();
    for (src, expected) in [
        ("5 - 2 + 1", 4.0),
        ("10 - 3 - 2", 5.0),
        ("2 + 3 - 1", 4.0),
        ("12 / 3 / 2", 2.0),
        ("12 / 3 * 2", 8.0),
        ("2 + 3 * 4 - 1", 13.0),
    ] {
        assert!(is_double(&ok(&mut env, src), expected), "{src}");
    }
    assert_eq!(
        ok(&mut env, "A:='hello'; B:=' world'; A .. B").as_str(),
        Some("hello world")
    );
    assert_eq!(ok(&mut env, "A .. ' ' .. B").as_str(), Some("hello  world"));
}

/// `ParserTest.OperatorPrecedence`, plus one case per binding-power level.
#[test]
fn precedence_levels() {
    let mut env = MapEnv::default();
    for (src, expected) in [
        ("6 | 3 & 5", 7.0),
        ("true && (6 | 0)", 1.0),
        ("false || true && true", 1.0),
        ("false && true || true", 1.0),
        ("(2 + 3) * 4", 20.0),
        ("2 * (3 + 4)", 14.0),
        // prefix (20) over * (18): (-2) * 3
        ("-2 * 3", -6.0),
        // * over +
        ("1 + 2 * 3", 7.0),
        // + over &: (1 + 2) & 3 = 3
        ("1 + 2 & 3", 3.0),
        // & over | and ^: 1 | (2 & 3) = 3 ; 1 ^ (3 & 1) = 0
        ("1 | 2 & 3", 3.0),
        ("1 ^ 3 & 1", 0.0),
        // | and ^ at one level, left-assoc: (1 | 2) ^ 3 = 0
        ("1 | 2 ^ 3", 0.0),
        // | over comparisons: (1 | 2) == 3
        ("1 | 2 == 3", 1.0),
        // comparisons over &&: (1 < 2) && (3 < 4)
        ("1 < 2 && 3 < 4", 1.0),
        // && over ||
        ("1 || 0 && 0", 1.0),
        // ternary below ||: (0 || 0) ? 5 : 6
        ("0 || 0 ? 5 : 6", 6.0),
        // ! binds tighter than ==: (!1) == 0
        ("!1 == 0", 1.0),
        ("!(1 == 0)", 1.0),
        ("~5 + 1", -5.0),
        ("- -3", 3.0),
        ("--3", 3.0),
        ("!!2", 1.0),
    ] {
        assert_eq!(num(&ok(&mut env, src)), expected, "{src}");
    }
    // Assignment takes the whole right side, ternary included.
    assert!(is_double(&ok(&mut env, "r := 1 < 2 ? 10 + 1 : 20"), 11.0));
    assert!(is_double(&ok(&mut env, "r2 := 1 + 2 * 3"), 7.0));
    // Right-nested assignments and ternaries.
    assert!(matches!(ok(&mut env, "p := q := 4"), Value::Int(4)));
    assert!(matches!(env.value("q"), Some(Value::Int(4))));
    assert!(matches!(ok(&mut env, "0 ? 1 : 0 ? 2 : 3"), Value::Int(3)));
    assert!(matches!(ok(&mut env, "1 ? 0 ? 7 : 8 : 9"), Value::Int(8)));
    // An assignment inside the then-branch (parsed with minimum binding power 0).
    assert!(matches!(ok(&mut env, "1 ? t := 5 : 6"), Value::Int(5)));
    // `a + b := 3` parses (the target is `a + b`) and fails when evaluated.
    assert_eq!(
        err(&mut env, "p + q := 3").message,
        "Assignment left operand not a blackboard entry"
    );
}

/// `ParserTest.ChainedComparisons`.
#[test]
fn chained_comparisons() {
    let mut env = MapEnv::default();
    for (src, expected) in [
        ("1 < 2 < 3", 1.0),
        ("3 > 2 > 1", 1.0),
        ("1 < 2 > 3", 0.0),
        ("5 == 5 == 5", 1.0),
        ("5 == 5 != 3", 1.0),
        ("1 <= 2 <= 3", 1.0),
        ("3 >= 2 >= 1", 1.0),
        // Not ((3 > 2) > 1) = (1 > 1) = 0: the chain compares neighbours.
        ("(3 > 2) > 1", 0.0),
        ("1 + 1 == 2 == 4 / 2", 1.0),
    ] {
        assert!(is_double(&ok(&mut env, src), expected), "{src}");
    }
    // The chain stops at the first false link: later operands are not evaluated.
    assert!(is_double(&ok(&mut env, "2 < 1 < undefined_name"), 0.0));
    assert_eq!(
        err(&mut env, "1 < 2 < undefined_name").message,
        "Variable not found: undefined_name"
    );
    // Equality of doubles is within float epsilon (`IsSame`).
    assert!(is_double(&ok(&mut env, "0.1 + 0.2 == 0.3"), 1.0));
    assert!(is_double(&ok(&mut env, "1 == 1.0000001"), 1.0));
    assert!(is_double(&ok(&mut env, "1 == 1.001"), 0.0));
    // Strings compare lexicographically.
    assert!(is_double(&ok(&mut env, "'a' < 'b' < 'c'"), 1.0));
    assert!(is_double(&ok(&mut env, "'abc' < 'abd'"), 1.0));
    assert!(is_double(&ok(&mut env, "'ab' < 'abc'"), 1.0));
}

/// `ParserTest.CompareWithNegativeNumber_Issue832`.
#[test]
fn compare_with_negative_numbers() {
    let mut env = MapEnv::default();
    for (src, expected) in [
        ("A:=0; A!=-1", 1.0),
        ("A:=-1; A!=-1", 0.0),
        ("A:=0; A==-1", 0.0),
        ("A:=0; A>-1", 1.0),
        ("A:=0; A<-1", 0.0),
    ] {
        assert!(is_double(&ok(&mut env, src), expected), "{src}");
    }
}

/// Number-vs-string comparisons convert the string (`StringToDouble`).
#[test]
fn number_string_comparisons() {
    let mut env = MapEnv::default();
    assert!(is_double(&ok(&mut env, "'3' == 3"), 1.0));
    assert!(is_double(&ok(&mut env, "3 == '3.0'"), 1.0));
    assert!(is_double(&ok(&mut env, "'true' == 1"), 1.0));
    assert!(is_double(&ok(&mut env, "0 == 'false'"), 1.0));
    // from_chars takes the longest numeric prefix.
    assert!(is_double(&ok(&mut env, "'3abc' == 3"), 1.0));
    assert!(is_double(&ok(&mut env, "'-2.5e1' < -20"), 1.0));
    assert_eq!(
        err(&mut env, "'abc' == 3").message,
        "Any failed string to number conversion"
    );
    assert_eq!(
        err(&mut env, "' 3' == 3").message,
        "Any failed string to number conversion"
    );
    // Other mixes cannot be compared.
    env.entries.insert(
        "j".into(),
        Some(Value::from_json(&serde_json::json!([1, 2]))),
    );
    assert_eq!(
        err(&mut env, "j == 1").message,
        "Can't mix different types in Comparison. Left operand [json] right operand [int]"
    );
}

// ---------------------------------------------------------------- unary, ternary, statements

/// `ParserTest.UnaryOperators`.
#[test]
fn unary_operators() {
    let mut env = MapEnv::default();
    assert!(is_double(&ok(&mut env, "!true"), 0.0));
    assert!(is_double(&ok(&mut env, "!false"), 1.0));
    assert!(is_double(&ok(&mut env, "!!true"), 1.0));
    assert!(is_double(&ok(&mut env, "~0"), -1.0));
    assert!(
        is_double(&ok(&mut env, "~5.7"), -6.0),
        "complement truncates"
    );
    assert!(is_double(&ok(&mut env, "-(3 + 2)"), -5.0));
    assert!(is_double(&ok(&mut env, "10 + -3"), 7.0));
    assert_eq!(
        err(&mut env, "-'a'").message,
        "Invalid operator for std::string"
    );
    assert_eq!(
        err(&mut env, "!'a'").message,
        "Invalid operator for std::string"
    );
    assert_eq!(
        err(&mut env, "~1e300").message,
        "Number out of range for bitwise operation"
    );
}

/// `ParserTest.TernaryExpressions`.
#[test]
fn ternary_expressions() {
    let mut env = MapEnv::default();
    assert!(matches!(ok(&mut env, "true ? 1 : 2"), Value::Int(1)));
    assert!(matches!(ok(&mut env, "false ? 1 : 2"), Value::Int(2)));
    assert!(is_double(&ok(&mut env, "true ? 2 + 3 : 10"), 5.0));
    assert!(is_double(&ok(&mut env, "false ? 10 : 2 + 3"), 5.0));
    assert_eq!(ok(&mut env, "3 > 2 ? 'yes' : 'no'").as_str(), Some("yes"));
    assert_eq!(ok(&mut env, "3 < 2 ? 'yes' : 'no'").as_str(), Some("no"));
    // Only the chosen branch is evaluated.
    assert!(matches!(ok(&mut env, "1 ? 1 : missing"), Value::Int(1)));
    // The condition is `cast<double>() != 0`: numeric strings work, others fail.
    assert!(matches!(ok(&mut env, "'2' ? 1 : 2"), Value::Int(1)));
    assert!(matches!(ok(&mut env, "'0' ? 1 : 2"), Value::Int(2)));
    assert_eq!(
        err(&mut env, "'yes' ? 1 : 2").message,
        "Any failed string to number conversion"
    );
}

/// `ParserTest.MultipleStatements` and `ParserTest.NewLine`.
#[test]
fn multiple_statements() {
    let mut env = MapEnv::default();
    ok(&mut env, "a:=1;;; b:=2;;");
    assert_eq!(env.value("a").as_ref().map(num), Some(1.0));
    assert_eq!(env.value("b").as_ref().map(num), Some(2.0));
    assert!(is_double(&ok(&mut env, "a:=10; b:=20; a+b"), 30.0));
    ok(&mut env, "A:=5;\nB:=6");
    assert!(matches!(env.value("A"), Some(Value::Int(5))));
    assert!(matches!(env.value("B"), Some(Value::Int(6))));
    // An error stops the script; earlier statements have run.
    let e = err(&mut env, "c := 1; d = 2; e := 3");
    assert_eq!((e.offset, e.len), (8, 1));
    assert!(env.exists("c") && !env.exists("e"));
}

// ---------------------------------------------------------------- assignments and types

#[test]
fn create_vs_existing_assignment() {
    let mut env = MapEnv::default();
    assert!(matches!(ok(&mut env, "x := 1"), Value::Int(1)));
    // `:=` on an existing entry is the same as `=` (type lock included).
    assert!(matches!(ok(&mut env, "x := 2.0"), Value::Int(2)));
    assert!(matches!(ok(&mut env, "x = 3"), Value::Int(3)));
    assert!(
        err(&mut env, "x := 2.5")
            .message
            .contains("can't be converted to [int]")
    );
    for op in ["+=", "-=", "*=", "/="] {
        let e = err(&mut env, &format!("missing {op} 1"));
        assert!(
            e.message
                .starts_with("The blackboard entry [missing] doesn't exist"),
            "{op}"
        );
    }
    // Doubles stay doubles.
    ok(&mut env, "d := 1.5; d = 2");
    assert!(matches!(env.value("d"), Some(Value::Double(2.0))));
    // Strings assigned to numbers are converted, to doubles (ExprAssignment's
    // `Any(StringToDouble(value, env))` when the entry has no converter).
    ok(&mut env, "x = '7'");
    assert!(matches!(env.value("x"), Some(Value::Double(7.0))));
    ok(&mut env, "d = 'true'");
    assert!(matches!(env.value("d"), Some(Value::Double(1.0))));
    // What a script stores.
    ok(
        &mut env,
        "t := true; c := 1 < 2; s := 'a'..3; f := 'a'..(1+2); n := -1",
    );
    assert!(matches!(env.value("t"), Some(Value::Double(1.0))));
    assert!(matches!(env.value("c"), Some(Value::Double(1.0))));
    assert_eq!(env.value("s").unwrap().as_str(), Some("a3"));
    assert_eq!(env.value("f").unwrap().as_str(), Some("a3.000000"));
    assert!(matches!(env.value("n"), Some(Value::Double(-1.0))));
    // An empty right side cannot be stored.
    assert_eq!(
        err(&mut env, "e := 1..2").message,
        "The right operand of the operator [:=] is not initialized"
    );
}

/// "b:=5; b*=2 stays an integer 10" (bt-semantics.md §1.1.5) and the other compound ops.
#[test]
fn compound_assignments_keep_the_type() {
    let mut env = MapEnv::default();
    assert!(matches!(ok(&mut env, "b:=5; b*=2"), Value::Int(10)));
    assert!(matches!(ok(&mut env, "b-=4"), Value::Int(6)));
    assert!(matches!(ok(&mut env, "b/=2"), Value::Int(3)));
    assert!(matches!(ok(&mut env, "b+=0.0"), Value::Int(3)));
    assert_eq!(
        err(&mut env, "b/=2").message,
        "Invalid floating point to integer conversion"
    );
    assert!(
        matches!(env.value("b"), Some(Value::Int(3))),
        "failed assignment stores nothing"
    );
    ok(&mut env, "r := 1.0; r /= 4");
    assert!(matches!(env.value("r"), Some(Value::Double(0.25))));
    // Strings: only += (concatenation).
    assert_eq!(ok(&mut env, "s := 'ab'; s += 'cd'").as_str(), Some("abcd"));
    assert_eq!(
        err(&mut env, "s -= 'c'").message,
        "Operator not supported for strings"
    );
    assert_eq!(
        err(&mut env, "s += 1").message,
        "This Assignment operator can't be used with a non-numeric type"
    );
    assert_eq!(err(&mut env, "b += 'x'").message, "Any::copyInto fails");
}

#[test]
fn strings_and_concatenation() {
    let mut env = MapEnv::default();
    assert_eq!(ok(&mut env, "'a' + 'b'").as_str(), Some("ab"));
    assert_eq!(ok(&mut env, "'a' .. 'b'").as_str(), Some("ab"));
    assert_eq!(ok(&mut env, "'n=' .. 42").as_str(), Some("n=42"));
    assert_eq!(ok(&mut env, "42 .. '!'").as_str(), Some("42!"));
    assert_eq!(ok(&mut env, "'x' .. 0.5").as_str(), Some("x0.500000"));
    assert_eq!(ok(&mut env, "'x' .. true").as_str(), Some("x1.000000"));
    assert_eq!(ok(&mut env, "'' .. ''").as_str(), Some(""));
    for src in [
        "'a' + 1",
        "1 + 'a'",
        "'a' - 'b'",
        "'a' * 2",
        "'a' && 1",
        "'a' & 'b'",
    ] {
        assert_eq!(
            err(&mut env, src).message,
            "Operation not permitted",
            "{src}"
        );
    }
}

#[test]
fn bitwise_and_logic_conversions() {
    let mut env = MapEnv::default();
    assert!(is_double(&ok(&mut env, "0xF0 | 0x0F"), 255.0));
    assert!(
        is_double(&ok(&mut env, "6.0 & 3"), 2.0),
        "integral doubles are integers"
    );
    // Logic: doubles are true when non-zero; integers must be 0 or 1.
    assert!(is_double(&ok(&mut env, "2.5 && 1"), 1.0));
    assert_eq!(
        err(&mut env, "2 && 1").message,
        "Logic operators are not allowed if one of the operands is not castable to bool"
    );
    // Both sides are always evaluated (no short circuit in BT.CPP).
    assert_eq!(
        err(&mut env, "0 && missing").message,
        "Variable not found: missing"
    );
    ok(&mut env, "0 && (side := 1)");
    assert!(env.exists("side"));
    // Integers beyond 2^53 do not convert to double.
    assert!(
        err(&mut env, "9007199254740993 + 0")
            .message
            .starts_with("Loss of precision")
    );
    assert!(is_double(&ok(&mut env, "1 / 0"), f64::INFINITY));
}

#[test]
fn root_keys() {
    let mut env = MapEnv::default();
    ok(&mut env, "@counter := 1; @counter += 1");
    assert!(matches!(env.value("@counter"), Some(Value::Int(2))));
    assert!(is_double(&ok(&mut env, "@counter * 2"), 4.0));
}

#[test]
fn truthiness() {
    assert_eq!(try_truthy(&Value::Double(2.0)), Ok(true));
    assert_eq!(try_truthy(&Value::Double(0.0)), Ok(false));
    assert_eq!(try_truthy(&Value::Int(1)), Ok(true));
    assert_eq!(try_truthy(&Value::Int(0)), Ok(false));
    assert!(try_truthy(&Value::Int(2)).is_err());
    assert_eq!(try_truthy(&Value::Bool(true)), Ok(true));
    assert!(try_truthy(&Value::str("true")).is_err());
    assert!(!truthy(&Value::str("true")));
    assert!(truthy(&eval_fresh("1 < 2")));
}

// ---------------------------------------------------------------- spans, printer, keys

#[test]
fn runtime_error_ranges() {
    let mut env = MapEnv::default();
    let e = err(&mut env, "x := 1 + missing");
    assert_eq!((e.offset, e.len), (9, 7));
    let e = err(&mut env, "a := 'x' - 1");
    assert_eq!((e.offset, e.len), (5, 7));
    let e = err(&mut env, "(1 < 'z')");
    assert_eq!((e.offset, e.len), (0, 9));
}

#[test]
fn printer_is_canonical() {
    for (src, printed) in [
        ("x:=3;y:=5;x+y", "x := 3; y := 5; x + y"),
        ("(1+2)*3", "(1 + 2) * 3"),
        ("1+(2*3)", "1 + 2 * 3"),
        ("1-(2-3)", "1 - (2 - 3)"),
        ("(1-2)-3", "1 - 2 - 3"),
        ("-(a+b)", "-(a + b)"),
        ("(1<2)<3", "(1 < 2) < 3"),
        ("1<2<3", "1 < 2 < 3"),
        ("(a?b:c)?d:e", "(a ? b : c) ? d : e"),
        ("a?b:(c?d:e)", "a ? b : c ? d : e"),
        ("a:=(b:=1)", "a := b := 1"),
        ("a ? (b := 1) : (c := 2)", "a ? b := 1 : (c := 2)"),
        ("0x10 .. 'a'", "16 .. 'a'"),
        ("3.0e2", "300.0"),
        ("true&&!false", "true && !false"),
        ("@k+=1", "@k += 1"),
    ] {
        let script = Script::parse(src).unwrap();
        assert_eq!(script.to_source(), printed, "{src}");
        assert_eq!(Script::parse(printed).unwrap(), script, "{src}");
        assert_eq!(script.source(), src);
    }
}

#[test]
fn referenced_keys() {
    let script = Script::parse("a := b + 1; c += RED; 'x' == d ? e : 2").unwrap();
    let keys: Vec<(String, KeyAccess)> = script
        .referenced_keys()
        .into_iter()
        .map(|k| (k.key, k.access))
        .collect();
    use KeyAccess::{Read, Write};
    assert_eq!(
        keys,
        vec![
            ("a".into(), Write),
            ("b".into(), Read),
            ("c".into(), Read),
            ("c".into(), Write),
            ("RED".into(), Read),
            ("d".into(), Read),
            ("e".into(), Read),
        ]
    );
}

/// `ParserTest.ValidateScriptLargeError_Issue923`: a large garbage script fails cleanly.
#[test]
fn large_invalid_script() {
    let mut script = String::new();
    for _ in 0..10 {
        script += "+6e66>6666.6+66\r6>6;6e62=6+6e66>66666'; en';o';o'; en'; ";
        script += "\u{7f}n\u{7f}r;6.6+66.H>6+6\u{80}6\u{1e};@e66";
    }
    assert!(Script::parse(&script).is_err());
}

/// Scripts of `gtest_preconditions.cpp`, evaluated as the conditions would be (`cast<bool>`).
#[test]
fn precondition_scripts() {
    let condition = |env: &mut MapEnv, src: &str| try_truthy(&ok(env, src));
    // `PreconditionsDecorator.Integers`
    let mut env = MapEnv::default();
    ok(&mut env, "A:=1; B:=1; C:=3");
    assert_eq!(condition(&mut env, "A==B"), Ok(true));
    assert_eq!(condition(&mut env, "A==C"), Ok(false));
    assert_eq!(condition(&mut env, "A!=C"), Ok(true));
    // `PreconditionsDecorator.DoubleEquals`
    // Re-using the integer entries fails: 1.1 is not an integer (type lock).
    assert!(
        err(&mut env, " A:=1.1; B:=(1.0+0.1); C:= 2.0 ")
            .message
            .contains("[int]")
    );
    assert!(matches!(env.value("A"), Some(Value::Int(1))));
    let mut env = MapEnv::default();
    ok(&mut env, " A:=1.1; B:=(1.0+0.1); C:= 2.0 ");
    assert_eq!(condition(&mut env, "A==B"), Ok(true));
    assert_eq!(condition(&mut env, "A==C"), Ok(false));
    assert_eq!(condition(&mut env, "A!=C"), Ok(true));
    // `PreconditionsDecorator.StringEquals`
    ok(&mut env, "S1:='hello'; S2:='world'; S3:='world'");
    assert_eq!(condition(&mut env, " S1==S2 "), Ok(false));
    assert_eq!(condition(&mut env, " S2==S3 "), Ok(true));
    // `Preconditions.Remapping`: a bool output, a script `true`, and the string "true".
    let mut env = MapEnv::default();
    env.entries.insert("param".into(), Some(Value::Bool(true)));
    assert_eq!(condition(&mut env, "param != true"), Ok(false));
    ok(&mut env, "value:=true");
    env.entries.insert("param".into(), env.value("value"));
    assert_eq!(condition(&mut env, "param != true"), Ok(false));
    env.entries.insert("param".into(), Some(Value::str("true")));
    assert_eq!(condition(&mut env, "param != true"), Ok(false));
    // `Preconditions.Issue615_NoSkipWhenRunning_A` / `SkippedSequence`
    env.entries.insert("check".into(), Some(Value::Bool(false)));
    assert_eq!(condition(&mut env, "check == true"), Ok(false));
    env.entries.insert("skip".into(), Some(Value::Bool(true)));
    assert_eq!(condition(&mut env, "skip"), Ok(true));
    // `Preconditions.WhileCallsOnHalt`: `B=69` on an integer set by the application.
    env.entries.insert("B".into(), Some(Value::Int(0)));
    ok(&mut env, "B=69");
    assert!(matches!(env.value("B"), Some(Value::Int(69))));
    // `Preconditions.Issue533`: `A=1` with A an integer.
    env.entries.insert("A".into(), Some(Value::Int(3)));
    assert_eq!(condition(&mut env, "A!=3"), Ok(false));
    ok(&mut env, "A=2");
    assert!(matches!(env.value("A"), Some(Value::Int(2))));
}

#[test]
fn invalid_assignment_targets() {
    let script = Script::parse("a := 1; 3 = 2; x ? (b + c := 1) : 0").unwrap();
    let ranges = script.invalid_assignment_targets();
    assert_eq!(
        ranges,
        vec![
            SourceRange { offset: 8, len: 1 },
            SourceRange { offset: 20, len: 5 },
        ]
    );
    assert!(
        Script::parse("a := b := 1")
            .unwrap()
            .invalid_assignment_targets()
            .is_empty()
    );
}

/// The deepest accepted nesting parses and evaluates within a test thread's stack.
#[test]
fn deepest_accepted_nesting_evaluates() {
    let mut env = MapEnv::default();
    let parens = format!("{}1{}", "(".repeat(500), ")".repeat(500));
    assert!(matches!(ok(&mut env, &parens), Value::Int(1)));
    let negations = format!("{}1", "-".repeat(500));
    assert!(is_double(&ok(&mut env, &negations), 1.0));
    let sum = format!("{}1", "1+".repeat(500));
    assert!(is_double(&ok(&mut env, &sum), 501.0));
    let chain = format!("{}1", "v := ".repeat(500));
    assert!(matches!(ok(&mut env, &chain), Value::Int(1)));
    let ternaries = format!("{}3", "0 ? 1 : ".repeat(500));
    assert!(matches!(ok(&mut env, &ternaries), Value::Int(3)));
    let printed = Script::parse(&sum).unwrap().to_source();
    assert_eq!(
        Script::parse(&printed).unwrap(),
        Script::parse(&sum).unwrap()
    );
}

/// More tokenizer edge cases (`script_tokenizer.cpp`).
#[test]
fn tokenizer_edge_cases() {
    // `3@`: the malformed number stops before `@` (not an identifier character).
    assert_eq!(parse_error("3@").message, "Invalid token '3' at position 0");
    assert_eq!(
        parse_error("0x1g").message,
        "Invalid token '0x1g' at position 0"
    );
    assert_eq!(
        parse_error("65.e5").message,
        "Invalid token '65.e5' at position 0"
    );
    // `1.5.3`: Real(1.5) then an invalid `.`.
    assert_eq!(
        parse_error("1.5.3").message,
        "Invalid token '.' at position 3"
    );
    // `@` alone is an identifier; `a..b` is a concatenation.
    assert!(matches!(
        Script::parse("@").unwrap().statements()[0].kind,
        ExprKind::Name(ref n) if n == "@"
    ));
    let mut env = MapEnv::default();
    assert_eq!(ok(&mut env, "a:='x'; b:='y'; a..b").as_str(), Some("xy"));
    // Whitespace is only space, tab, newline and carriage return.
    assert!(Script::parse("a:=1;\u{b}b:=2").is_err());
    // `trueish` and `false_` are identifiers, not booleans.
    assert!(matches!(
        Script::parse("trueish").unwrap().statements()[0].kind,
        ExprKind::Name(_)
    ));
    // Operators need no spaces: `a:=-1`, `a<=-b`, `!a==b`.
    assert!(is_double(&ok(&mut env, "c:=-1;c<=-1"), 1.0));
    assert!(is_double(&ok(&mut env, "c:=1;c+=-2;c==-1"), 1.0));
}

/// A flat left-associative chain is one level, however long (issue 23 #11): 513 terms and
/// 100k terms parse and evaluate; mixed precedences stay shallow too.
#[test]
fn long_flat_chains_are_not_nesting() {
    let mut env = MapEnv::default();
    let sum = format!("{}1", "1+".repeat(512));
    assert!(is_double(&ok(&mut env, &sum), 513.0));
    let long = format!("{}1", "1+".repeat(100_000));
    assert!(is_double(&ok(&mut env, &long), 100_001.0));
    // 6 - 2*3 - 2*3 - …: 50,000 products, each a chain inside one chain of differences.
    let mixed = format!("6{}", "-2*3".repeat(50_000));
    assert!(is_double(&ok(&mut env, &mixed), 6.0 - 300_000.0));
    let logic = format!("{}true", "true && false || ".repeat(20_000));
    assert!(is_double(&ok(&mut env, &logic), 1.0));
    // Printing keeps it flat and reads back as the same tree.
    let script = Script::parse(&long).unwrap();
    assert_eq!(Script::parse(&script.to_source()).unwrap(), script);
    // `(a + b) + c` is the same left-associative chain.
    let nested = Script::parse("(a + b) + c").unwrap();
    assert_eq!(nested.to_source(), "a + b + c");
    assert_eq!(nested, Script::parse("a + b + c").unwrap());
}

/// Real nesting keeps its limit, and deep input is an error, not a stack overflow.
#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    for deep in [
        format!("{}1{}", "(".repeat(100_000), ")".repeat(100_000)),
        format!("{}1", "-".repeat(100_000)),
        format!("{}1", "!".repeat(100_000)),
        format!("{}1", "v := ".repeat(100_000)),
        format!("{}3", "0 ? 1 : ".repeat(100_000)),
        format!("{}1", "1+(".repeat(100_000)),
        format!("{}1", "1*2+".repeat(100_000)),
    ] {
        match Script::parse(&deep) {
            Err(e) => assert!(
                e.message.contains("nested deeper than 512 levels"),
                "{}",
                e.message
            ),
            // Only the flat ones parse.
            Ok(s) => assert!(deep.starts_with("1*2+"), "{}", &s.source()[..20]),
        }
    }
    assert!(Script::parse(&format!("{}1{}", "(".repeat(513), ")".repeat(513))).is_err());
}
