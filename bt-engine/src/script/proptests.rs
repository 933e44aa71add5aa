//! Property tests: the parser never panics, and printed trees parse back to themselves.

use proptest::prelude::*;

use super::*;

/// An environment where every name exists and holds a value that depends on the name,
/// so random scripts reach every evaluation path.
struct AnyEnv;

impl ScriptEnv for AnyEnv {
    fn get(&self, key: &str) -> Option<Value> {
        match key.len() % 5 {
            0 => None,
            1 => Some(Value::Int(key.len() as i64)),
            2 => Some(Value::Double(0.5)),
            3 => Some(Value::str(key)),
            _ => Some(Value::Bool(true)),
        }
    }
    fn exists(&self, key: &str) -> bool {
        !key.starts_with('z')
    }
    fn set(&mut self, _key: &str, _value: Value) -> Result<(), String> {
        Ok(())
    }
    fn enum_value(&self, name: &str) -> Option<i64> {
        (name == "RED").then_some(1)
    }
}

fn check_no_panic(src: &str) {
    if let Ok(script) = Script::parse(src) {
        let _ = script.eval(&mut AnyEnv);
        let printed = script.to_source();
        assert_eq!(
            Script::parse(&printed).ok(),
            Some(script),
            "{src:?} -> {printed:?}"
        );
    }
}

fn name() -> impl Strategy<Value = String> {
    "@?[a-zA-Z_][a-zA-Z0-9_]{0,6}"
        .prop_filter("keywords are not names", |n| n != "true" && n != "false")
}

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        (0..=i64::MAX).prop_map(ExprKind::Int),
        any::<f64>()
            .prop_filter("finite", |r| r.is_finite())
            .prop_map(|r| ExprKind::Real(r.abs())),
        any::<bool>().prop_map(ExprKind::Bool),
        "[a-z ;:=()]{0,6}".prop_map(ExprKind::Str),
        name().prop_map(ExprKind::Name),
    ]
    .prop_map(Expr::new)
}

fn unary_op() -> impl Strategy<Value = UnaryOp> {
    prop_oneof![
        Just(UnaryOp::Negate),
        Just(UnaryOp::Complement),
        Just(UnaryOp::Not)
    ]
}

fn binary_op() -> impl Strategy<Value = BinaryOp> {
    use BinaryOp::*;
    prop::sample::select(vec![
        Plus, Minus, Times, Divide, Concat, BitAnd, BitOr, BitXor, And, Or,
    ])
}

fn compare_op() -> impl Strategy<Value = CompareOp> {
    use CompareOp::*;
    prop::sample::select(vec![
        Equal,
        NotEqual,
        Less,
        Greater,
        LessEqual,
        GreaterEqual,
    ])
}

fn assign_op() -> impl Strategy<Value = AssignOp> {
    use AssignOp::*;
    prop::sample::select(vec![Create, Existing, Plus, Minus, Times, Divide])
}

fn expr() -> impl Strategy<Value = Expr> {
    leaf().prop_recursive(5, 48, 4, |inner| {
        let boxed = inner.clone().prop_map(Box::new);
        prop_oneof![
            (unary_op(), boxed.clone()).prop_map(|(op, e)| ExprKind::Unary(op, e)),
            (
                boxed.clone(),
                binary_op(),
                prop::collection::vec((any::<bool>(), inner.clone()), 1..4)
            )
                .prop_map(|(first, op, rest)| {
                    // One chain shares one binding power: `+ -` or `* /`, or one operator.
                    let twin = match op {
                        BinaryOp::Plus => BinaryOp::Minus,
                        BinaryOp::Times => BinaryOp::Divide,
                        other => other,
                    };
                    let rest: Vec<(BinaryOp, Expr)> = rest
                        .into_iter()
                        .map(|(flip, e)| (if flip { twin } else { op }, e))
                        .collect();
                    // A same-power chain on the left is this chain (left associativity).
                    match first.kind {
                        ExprKind::Binary(f, mut r)
                            if r.first()
                                .is_some_and(|(o, _)| o.binding_power() == op.binding_power()) =>
                        {
                            r.extend(rest);
                            ExprKind::Binary(f, r)
                        }
                        kind => ExprKind::Binary(Box::new(Expr::new(kind)), rest),
                    }
                }),
            (
                boxed.clone(),
                prop::collection::vec((compare_op(), inner.clone()), 1..4)
            )
                .prop_map(|(first, rest)| ExprKind::Compare(first, rest)),
            (boxed.clone(), boxed.clone(), boxed.clone())
                .prop_map(|(c, t, o)| ExprKind::Ternary(c, t, o)),
            (assign_op(), boxed.clone(), boxed)
                .prop_map(|(op, target, value)| ExprKind::Assign(op, target, value)),
        ]
        .prop_map(Expr::new)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..64)) {
        check_no_panic(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_script_text_never_panics(src in "[a-z0-9_@'().;:=<>!&|^~?+*/ eExX-]{0,48}") {
        check_no_panic(&src);
    }

    #[test]
    fn printed_trees_parse_back(statements in prop::collection::vec(expr(), 1..4)) {
        let script = Script::from_statements(statements).unwrap();
        let printed = script.to_source();
        let reparsed = Script::parse(&printed);
        prop_assert_eq!(reparsed.as_ref().ok(), Some(&script), "printed: {}", printed);
        // Printing is idempotent.
        prop_assert_eq!(reparsed.unwrap().to_source(), printed);
        let _ = script.eval(&mut AnyEnv);
    }
}

/// Scripts from BT.CPP's tests and docs round-trip through the printer.
#[test]
fn corpus_round_trips() {
    let corpus = [
        "x:= 3; y:=5; x+y",
        "A:='hello'; B:=' '; C:='world'; A+B+C",
        "A= '   right'; B= ' center '; C= 'left    '  ",
        "y == x ? 'T' : 'F'",
        " v2 = !v2 ",
        "(y == x) && (x == 3)",
        " y == x  ||  x == 3 ",
        " par1:='3'; par2:=3; par1==par2",
        "A:=THE_ANSWER; color1:=RED; color2:=BLUE; color3:=GREEN",
        " deviceA:=BATT; deviceB:=CONTROLLER; battery_level:=30 ",
        "!isLowBattery",
        "find_enemy==0",
        "5 - 2 + 1",
        "12 / 3 * 2",
        "A .. ' ' .. B",
        "A:=0; A!=-1",
        "A:=5;\nB:=6",
        "A:='65'; B:='66'; A..B",
        "1 < 2 < 3",
        "5 == 5 != 3",
        "6 | 3 & 5",
        "false && true || true",
        "2 * (3 + 4)",
        "!!true",
        "~0",
        "-(3 + 2)",
        "10 + -3",
        "true ? 2 + 3 : 10",
        "3 > 2 ? 'yes' : 'no'",
        "a:=1;;; b:=2;;",
        "msg := (value < 0) ? 'negative' : 'positive'",
        "@counter += 1",
        "0xFF & mask",
        "3.14e-2 * radius",
        "a ? b ? c : d : e ? f : g",
        "r := s := t := 1",
    ];
    for src in corpus {
        let script = Script::parse(src).unwrap();
        let printed = script.to_source();
        assert_eq!(
            Script::parse(&printed).unwrap(),
            script,
            "{src} -> {printed}"
        );
        assert_eq!(Script::parse(&printed).unwrap().to_source(), printed);
    }
}
