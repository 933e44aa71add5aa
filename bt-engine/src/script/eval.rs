//! Evaluation: a port of the `evaluate` methods of BehaviorTree.CPP 4.10's
//! `include/behaviortree_cpp/scripting/operators.hpp`, with `BT::Any`'s conversion rules
//! (`utils/safe_any.hpp`, `utils/convert_impl.hpp`).
//!
//! BT.CPP's `Any` may be empty (an entry that exists without a value); here that is
//! `None`. Numbers are `Bool` (an integer 0/1 in BT.CPP), `Int` and `Double`.

use std::sync::Arc;

use super::ast::{AssignOp, BinaryOp, CompareOp, Expr, ExprKind, SourceRange, UnaryOp};
use super::{ScriptEnv, ScriptError};
use crate::value::Value;

/// A possibly empty value (BT.CPP's `BT::Any`).
pub(crate) type MaybeValue = Option<Value>;

fn error(range: SourceRange, message: impl Into<String>) -> ScriptError {
    ScriptError {
        message: message.into(),
        offset: range.offset,
        len: range.len,
    }
}

fn not_initialized(side: &str, op: &str) -> String {
    format!("The {side} operand of the operator [{op}] is not initialized")
}

/// Whether BT.CPP's `Any::isNumber` holds (bools are stored as integers).
pub(crate) fn is_number(value: &Value) -> bool {
    matches!(value, Value::Bool(_) | Value::Int(_) | Value::Double(_))
}

fn no_conversion(value: &Value, target: &str) -> String {
    format!(
        "[Any::convert]: no known safe conversion between [{}] and [{target}]",
        value.type_name()
    )
}

/// Largest integer magnitude a double holds exactly (`convert_impl.hpp:checkTruncation`).
const MAX_EXACT_INT: u64 = (1 << f64::MANTISSA_DIGITS) - 1;

/// `Any::cast<double>()`.
pub(crate) fn cast_f64(value: &Value) -> Result<f64, String> {
    match value {
        Value::Bool(b) => Ok(if *b { 1.0 } else { 0.0 }),
        Value::Int(i) => {
            if i.unsigned_abs() > MAX_EXACT_INT {
                Err(format!(
                    "Loss of precision when converting a large integer number to floating point:{i}"
                ))
            } else {
                Ok(*i as f64)
            }
        }
        Value::Double(d) => Ok(*d),
        Value::Str(s) => string_to_number(s),
        Value::Custom(_) => Err(no_conversion(value, "double")),
    }
}

/// `Any::cast<int64_t>()`.
pub(crate) fn cast_i64(value: &Value) -> Result<i64, String> {
    match value {
        Value::Bool(b) => Ok(i64::from(*b)),
        Value::Int(i) => Ok(*i),
        Value::Double(d) => {
            let d = *d;
            if d > i64::MAX as f64 || d < i64::MIN as f64 || d != d.round_ties_even() {
                Err("Invalid floating point to integer conversion".to_string())
            } else {
                Ok(d as i64)
            }
        }
        Value::Str(_) | Value::Custom(_) => Err(no_conversion(value, "long")),
    }
}

/// `Any::cast<bool>()`: doubles are true when non-zero, integers must be 0 or 1, strings
/// do not convert.
pub(crate) fn cast_bool(value: &Value) -> Result<bool, String> {
    match value {
        Value::Bool(b) => Ok(*b),
        Value::Int(0) => Ok(false),
        Value::Int(1) => Ok(true),
        Value::Int(_) => Err("Implicit casting to bool is not allowed".to_string()),
        Value::Double(d) => Ok(*d != 0.0),
        Value::Str(_) | Value::Custom(_) => Err(no_conversion(value, "bool")),
    }
}

/// `Any::cast<std::string>()`: integers as `%lld`, doubles as `%f` (`std::to_string`).
pub(crate) fn cast_string(value: &Value) -> Result<String, String> {
    match value {
        Value::Str(s) => Ok(s.to_string()),
        Value::Bool(b) => Ok(if *b { "1" } else { "0" }.to_string()),
        Value::Int(i) => Ok(i.to_string()),
        Value::Double(d) => Ok(double_to_string(*d)),
        Value::Custom(_) => Err(no_conversion(value, "std::string")),
    }
}

/// C's `%f` (`std::to_string(double)`).
fn double_to_string(d: f64) -> String {
    if d.is_nan() {
        if d.is_sign_negative() { "-nan" } else { "nan" }.to_string()
    } else if d.is_infinite() {
        if d < 0.0 { "-inf" } else { "inf" }.to_string()
    } else {
        format!("{d:.6}")
    }
}

/// `std::from_chars(first, last, double)` as `Any::stringToNumber<double>` uses it: the
/// longest numeric prefix counts, trailing text is ignored; no prefix (or a value out of
/// range) fails.
fn string_to_number(text: &str) -> Result<f64, String> {
    const FAILED: &str = "Any failed string to number conversion";
    let bytes = text.as_bytes();
    let mut i = 0;
    if bytes.first() == Some(&b'-') {
        i = 1;
    }
    let rest = &text[i..];
    let lower: String = rest
        .chars()
        .take(8)
        .collect::<String>()
        .to_ascii_lowercase();
    if lower.starts_with("inf") || lower.starts_with("nan") {
        let magnitude = if lower.starts_with("inf") {
            f64::INFINITY
        } else {
            f64::NAN
        };
        return Ok(if i == 1 { -magnitude } else { magnitude });
    }
    let mut digits = 0;
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        i += 1;
        digits += 1;
    }
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
            digits += 1;
        }
    }
    if digits == 0 {
        return Err(FAILED.to_string());
    }
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        if j < bytes.len() && bytes[j].is_ascii_digit() {
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    super::parser::parse_real(&text[..i]).ok_or_else(|| FAILED.to_string())
}

/// `Ast::StringToDouble`: `true`/`false`, then enum names, then a number.
fn string_to_double(text: &str, env: &dyn ScriptEnv) -> Result<f64, String> {
    match text {
        "true" => Ok(1.0),
        "false" => Ok(0.0),
        _ => match env.enum_value(text) {
            Some(number) => Ok(number as f64),
            None => string_to_number(text),
        },
    }
}

fn double(value: bool) -> Value {
    Value::Double(if value { 1.0 } else { 0.0 })
}

/// Evaluates one expression.
pub(crate) fn evaluate(expr: &Expr, env: &mut dyn ScriptEnv) -> Result<MaybeValue, ScriptError> {
    let range = expr.range;
    match &expr.kind {
        ExprKind::Int(i) => Ok(Some(Value::Int(*i))),
        ExprKind::Real(r) => Ok(Some(Value::Double(*r))),
        ExprKind::Bool(b) => Ok(Some(double(*b))),
        ExprKind::Str(s) => Ok(Some(Value::Str(Arc::from(s.as_str())))),
        ExprKind::Name(name) => {
            if let Some(number) = env.enum_value(name) {
                return Ok(Some(Value::Double(number as f64)));
            }
            match env.get(name) {
                Some(value) => Ok(Some(value)),
                None if env.exists(name) => Ok(None),
                None => Err(error(range, format!("Variable not found: {name}"))),
            }
        }
        ExprKind::Unary(op, operand) => {
            let value = evaluate(operand, env)?;
            evaluate_unary(*op, value).map_err(|message| error(range, message))
        }
        ExprKind::Binary(first, rest) => {
            // Left to right, as the left-nested tree BT.CPP builds; a failing link reports
            // the range of the chain up to it.
            let mut left = evaluate(first, env)?;
            for (op, operand) in rest {
                let right = evaluate(operand, env)?;
                left = evaluate_binary(*op, left, right)
                    .map_err(|message| error(first.range.to(operand.range), message))?;
            }
            Ok(left)
        }
        ExprKind::Compare(first, rest) => evaluate_comparison(first, rest, env, range),
        ExprKind::Ternary(condition, then, otherwise) => {
            let value = evaluate(condition, env)?;
            // BT.CPP's `ExprIf`: its string test (`isType<SimpleString>`) never holds, so
            // the condition is always `cast<double>() != 0.0`.
            let number = match &value {
                None => Err("Any::cast failed because it is empty".to_string()),
                Some(v) => cast_f64(v),
            }
            .map_err(|message| error(condition.range, message))?;
            if number != 0.0 {
                evaluate(then, env)
            } else {
                evaluate(otherwise, env)
            }
        }
        ExprKind::Assign(op, target, value) => evaluate_assignment(*op, target, value, env, range),
    }
}

fn evaluate_unary(op: UnaryOp, value: MaybeValue) -> Result<MaybeValue, String> {
    match value {
        Some(v) if is_number(&v) => {
            let number = cast_f64(&v)?;
            Ok(Some(match op {
                UnaryOp::Negate => Value::Double(-number),
                UnaryOp::Complement => {
                    if number > i64::MAX as f64 || number < i64::MIN as f64 {
                        return Err("Number out of range for bitwise operation".to_string());
                    }
                    Value::Double(!(number as i64) as f64)
                }
                UnaryOp::Not => double(number == 0.0),
            }))
        }
        Some(Value::Str(_)) => Err("Invalid operator for std::string".to_string()),
        _ => Err("ExprUnaryArithmetic: undefined".to_string()),
    }
}

fn evaluate_binary(
    op: BinaryOp,
    left: MaybeValue,
    right: MaybeValue,
) -> Result<MaybeValue, String> {
    let Some(left) = left else {
        return Err(not_initialized("left", op.symbol()));
    };
    let Some(right) = right else {
        return Err(not_initialized("right", op.symbol()));
    };
    let is_string = |v: &Value| matches!(v, Value::Str(_));
    if is_number(&left) && is_number(&right) {
        let lv = cast_f64(&left)?;
        let rv = cast_f64(&right)?;
        return Ok(match op {
            BinaryOp::Plus => Some(Value::Double(lv + rv)),
            BinaryOp::Minus => Some(Value::Double(lv - rv)),
            BinaryOp::Times => Some(Value::Double(lv * rv)),
            BinaryOp::Divide => Some(Value::Double(lv / rv)),
            BinaryOp::BitAnd | BinaryOp::BitOr | BinaryOp::BitXor => {
                let (Ok(li), Ok(ri)) = (cast_i64(&left), cast_i64(&right)) else {
                    return Err(
                        "Binary operators are not allowed if one of the operands is \
                                not an integer"
                            .to_string(),
                    );
                };
                let result = match op {
                    BinaryOp::BitAnd => li & ri,
                    BinaryOp::BitOr => li | ri,
                    _ => li ^ ri,
                };
                Some(Value::Double(result as f64))
            }
            BinaryOp::And | BinaryOp::Or => {
                let (Ok(lb), Ok(rb)) = (cast_bool(&left), cast_bool(&right)) else {
                    return Err("Logic operators are not allowed if one of the operands is \
                                not castable to bool"
                        .to_string());
                };
                Some(double(if op == BinaryOp::And {
                    lb && rb
                } else {
                    lb || rb
                }))
            }
            // BT.CPP falls through to `return {}`: `1..2` is an empty value.
            BinaryOp::Concat => None,
        });
    }
    if is_string(&left) && is_string(&right) && op == BinaryOp::Plus {
        return Ok(Some(Value::str(
            cast_string(&left)? + &cast_string(&right)?,
        )));
    }
    if op == BinaryOp::Concat
        && (is_string(&left) || is_number(&left))
        && (is_string(&right) || is_number(&right))
    {
        return Ok(Some(Value::str(
            cast_string(&left)? + &cast_string(&right)?,
        )));
    }
    Err("Operation not permitted".to_string())
}

/// `IsSame` + the operator, for two doubles (equality within `float` epsilon).
fn compare_f64(op: CompareOp, lv: f64, rv: f64) -> bool {
    const EPS: f64 = f32::EPSILON as f64;
    let same = (lv - rv).abs() <= EPS;
    match op {
        CompareOp::Equal => same,
        CompareOp::NotEqual => !same,
        CompareOp::Less => lv < rv,
        CompareOp::Greater => lv > rv,
        CompareOp::LessEqual => lv <= rv,
        CompareOp::GreaterEqual => lv >= rv,
    }
}

fn compare_str(op: CompareOp, lv: &str, rv: &str) -> bool {
    match op {
        CompareOp::Equal => lv == rv,
        CompareOp::NotEqual => lv != rv,
        CompareOp::Less => lv < rv,
        CompareOp::Greater => lv > rv,
        CompareOp::LessEqual => lv <= rv,
        CompareOp::GreaterEqual => lv >= rv,
    }
}

fn evaluate_comparison(
    first: &Expr,
    rest: &[(CompareOp, Expr)],
    env: &mut dyn ScriptEnv,
    range: SourceRange,
) -> Result<MaybeValue, ScriptError> {
    let mut left = evaluate(first, env)?;
    for (op, operand) in rest {
        let right = evaluate(operand, env)?;
        let (Some(lv), Some(rv)) = (&left, &right) else {
            let side = if left.is_none() { "left" } else { "right" };
            return Err(error(range, not_initialized(side, op.symbol())));
        };
        let holds = match (lv, rv) {
            (Value::Str(l), Value::Str(r)) => compare_str(*op, l, r),
            (Value::Str(l), r) if is_number(r) => {
                let l = string_to_double(l, env).map_err(|m| error(range, m))?;
                let r = cast_f64(r).map_err(|m| error(range, m))?;
                compare_f64(*op, l, r)
            }
            (l, Value::Str(r)) if is_number(l) => {
                let l = cast_f64(l).map_err(|m| error(range, m))?;
                let r = string_to_double(r, env).map_err(|m| error(range, m))?;
                compare_f64(*op, l, r)
            }
            (l, r) if is_number(l) && is_number(r) => {
                let l = cast_f64(l).map_err(|m| error(range, m))?;
                let r = cast_f64(r).map_err(|m| error(range, m))?;
                compare_f64(*op, l, r)
            }
            (l, r) => {
                return Err(error(
                    range,
                    format!(
                        "Can't mix different types in Comparison. Left operand [{}] right \
                         operand [{}]",
                        l.type_name(),
                        r.type_name()
                    ),
                ));
            }
        };
        if !holds {
            return Ok(Some(Value::Double(0.0)));
        }
        left = right;
    }
    Ok(Some(Value::Double(1.0)))
}

/// `Any::copyInto`: `value` converted into the type of `destination`.
fn copy_into(value: &Value, destination: &Value) -> Result<Value, String> {
    const FAILS: &str = "Any::copyInto fails";
    match (destination, value) {
        (Value::Str(_), Value::Str(_)) => Ok(value.clone()),
        (Value::Int(_), v) if is_number(v) => Ok(Value::Int(cast_i64(v)?)),
        (Value::Double(_), v) if is_number(v) => Ok(Value::Double(cast_f64(v)?)),
        // BT.CPP stores bools as integers: the integer must be 0 or 1 to stay a bool.
        (Value::Bool(_), v) if is_number(v) => match cast_i64(v)? {
            0 => Ok(Value::Bool(false)),
            1 => Ok(Value::Bool(true)),
            _ => Err("Implicit casting to bool is not allowed".to_string()),
        },
        (Value::Custom(d), Value::Custom(v)) if d.type_name() == v.type_name() => Ok(value.clone()),
        _ => Err(FAILS.to_string()),
    }
}

fn evaluate_assignment(
    op: AssignOp,
    target: &Expr,
    value_expr: &Expr,
    env: &mut dyn ScriptEnv,
    range: SourceRange,
) -> Result<MaybeValue, ScriptError> {
    let ExprKind::Name(key) = &target.kind else {
        return Err(error(
            target.range,
            "Assignment left operand not a blackboard entry",
        ));
    };
    if op != AssignOp::Create && !env.exists(key) {
        return Err(error(
            target.range,
            format!(
                "The blackboard entry [{key}] doesn't exist, yet.\nIf you want to create a new \
                 one, use the operator [:=] instead of [=]"
            ),
        ));
    }
    // BT.CPP creates the entry (without a value) before evaluating the right side.
    let value = if op == AssignOp::Create && !env.exists(key) {
        let mut pending = PendingEntry { inner: env, key };
        evaluate(value_expr, &mut pending)?
    } else {
        evaluate(value_expr, env)?
    };
    let Some(value) = value else {
        return Err(error(range, not_initialized("right", op.symbol())));
    };
    let destination = env.get(key);
    let stored = match op {
        AssignOp::Create | AssignOp::Existing => {
            assign_value(key, value, destination, env).map_err(|m| error(range, m))?
        }
        _ => {
            let Some(destination) = destination else {
                return Err(error(range, not_initialized("left", op.symbol())));
            };
            compound_value(op, &value, &destination).map_err(|m| error(range, m))?
        }
    };
    env.set(key, stored.clone()).map_err(|m| error(range, m))?;
    Ok(Some(stored))
}

/// `:=` and `=`: the first value of an entry may have any type; later ones are converted
/// into the entry's type (the type lock).
fn assign_value(
    key: &str,
    value: Value,
    destination: Option<Value>,
    env: &dyn ScriptEnv,
) -> Result<Value, String> {
    let Some(destination) = destination else {
        return Ok(value);
    };
    let prefix = format!(
        "Error assigning a value to entry [{key}] with type [{}]. ",
        destination.type_name()
    );
    match (&value, &destination) {
        (Value::Str(_), Value::Str(_)) => Ok(value),
        // BT.CPP's ExprAssignment: a string into a number entry without a converter stores
        // `Any(StringToDouble(..))` — a double. (An entry a typed port declared has a
        // converter; the environment's `set` parses into the port's type then.)
        (Value::Str(text), d) if is_number(d) => Ok(Value::Double(string_to_double(text, env)?)),
        // A custom-typed entry: BT.CPP parses the string with the entry's converter; the
        // environment's `set` does that here.
        (Value::Str(_), Value::Custom(_)) => Ok(value),
        _ => copy_into(&value, &destination).map_err(|_| {
            format!(
                "{prefix}\nThe right operand has type [{}] and can't be converted to [{}]",
                value.type_name(),
                destination.type_name()
            )
        }),
    }
}

/// `+=`, `-=`, `*=`, `/=`: computed in double, converted back into the entry's type.
fn compound_value(op: AssignOp, value: &Value, destination: &Value) -> Result<Value, String> {
    let result = if is_number(value) {
        if !is_number(destination) {
            return Err("This Assignment operator can't be used with a non-numeric type".into());
        }
        let lv = cast_f64(destination)?;
        let rv = cast_f64(value)?;
        Value::Double(match op {
            AssignOp::Plus => lv + rv,
            AssignOp::Minus => lv - rv,
            AssignOp::Times => lv * rv,
            _ => lv / rv,
        })
    } else if let Value::Str(text) = value {
        if op != AssignOp::Plus {
            return Err("Operator not supported for strings".to_string());
        }
        Value::str(cast_string(destination)? + text)
    } else {
        destination.clone()
    };
    copy_into(&result, destination)
}

/// The environment seen by the right side of `key := …` while `key` is being created:
/// `key` exists, without a value.
struct PendingEntry<'a> {
    inner: &'a mut dyn ScriptEnv,
    key: &'a str,
}

impl ScriptEnv for PendingEntry<'_> {
    fn get(&self, key: &str) -> Option<Value> {
        self.inner.get(key)
    }
    fn exists(&self, key: &str) -> bool {
        key == self.key || self.inner.exists(key)
    }
    fn set(&mut self, key: &str, value: Value) -> Result<(), String> {
        self.inner.set(key, value)
    }
    fn enum_value(&self, name: &str) -> Option<i64> {
        self.inner.enum_value(name)
    }
}
