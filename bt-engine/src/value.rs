//! Values stored on the blackboard and passed through ports.

use std::any::Any;
use std::fmt;
use std::sync::Arc;

use crate::status::Status;

/// A value a node type defines itself (a pose, a trajectory, …), stored behind an `Arc`.
///
/// The engine only needs to print it, serialise it to the trace and compare it; nodes
/// downcast it back with [`Value::downcast_ref`].
pub trait CustomValue: Any + fmt::Debug + Send + Sync {
    /// The type's name as ports and traces spell it (e.g. `Pose`).
    fn type_name(&self) -> &str;
    /// The value as JSON, for traces and the inspector.
    fn to_json(&self) -> serde_json::Value;
    /// The value as its port literal (what `parse` of its port type accepts back).
    fn to_literal(&self) -> String;
    /// Equality with another custom value (of any type).
    fn eq_dyn(&self, other: &dyn CustomValue) -> bool;
    /// `self` as `Any`, for downcasting.
    fn as_any(&self) -> &dyn Any;
}

/// A JSON document stored as a value (what `--bb key='[1,2]'` gives for arrays and objects).
#[derive(Debug, Clone, PartialEq)]
pub struct JsonValue(pub serde_json::Value);

impl CustomValue for JsonValue {
    fn type_name(&self) -> &str {
        "json"
    }
    fn to_json(&self) -> serde_json::Value {
        self.0.clone()
    }
    fn to_literal(&self) -> String {
        format!("json:{}", self.0)
    }
    fn eq_dyn(&self, other: &dyn CustomValue) -> bool {
        other
            .as_any()
            .downcast_ref::<JsonValue>()
            .is_some_and(|o| o == self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// A blackboard value: the scalar types scripts understand plus node-defined custom types.
#[derive(Clone, Debug)]
pub enum Value {
    /// `true` / `false`.
    Bool(bool),
    /// A 64-bit integer (integer literals, counters).
    Int(i64),
    /// A 64-bit float (script arithmetic, SI quantities).
    Double(f64),
    /// A string; also the "universal donor": a port of any type parses it on read.
    Str(Arc<str>),
    /// A node-defined type.
    Custom(Arc<dyn CustomValue>),
}

impl Value {
    /// A string value.
    pub fn str(s: impl AsRef<str>) -> Self {
        Value::Str(Arc::from(s.as_ref()))
    }

    /// The type name used in traces and type checks: `bool`, `int`, `double`, `string` or the
    /// custom type's name.
    pub fn type_name(&self) -> &str {
        match self {
            Value::Bool(_) => "bool",
            Value::Int(_) => "int",
            Value::Double(_) => "double",
            Value::Str(_) => "string",
            Value::Custom(c) => c.type_name(),
        }
    }

    /// The value as a number, if it is one (booleans count as 1 and 0, as in scripts).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Bool(b) => Some(if *b { 1.0 } else { 0.0 }),
            Value::Int(i) => Some(*i as f64),
            Value::Double(d) => Some(*d),
            _ => None,
        }
    }

    /// The string, if this is a string value.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::Str(s) => Some(s),
            _ => None,
        }
    }

    /// Downcasts a custom value to its concrete type.
    pub fn downcast_ref<T: CustomValue>(&self) -> Option<&T> {
        match self {
            Value::Custom(c) => c.as_any().downcast_ref::<T>(),
            _ => None,
        }
    }

    /// The value as JSON (non-finite floats become `null`, as JSON has no spelling for them).
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Value::Bool(b) => serde_json::Value::Bool(*b),
            Value::Int(i) => serde_json::Value::from(*i),
            Value::Double(d) => serde_json::Number::from_f64(*d)
                .map(serde_json::Value::Number)
                .unwrap_or(serde_json::Value::Null),
            Value::Str(s) => serde_json::Value::String(s.to_string()),
            Value::Custom(c) => c.to_json(),
        }
    }

    /// A value from JSON: numbers, booleans and strings map to scalars; `null`, arrays and
    /// objects are kept as [`JsonValue`].
    pub fn from_json(v: &serde_json::Value) -> Self {
        match v {
            serde_json::Value::Bool(b) => Value::Bool(*b),
            serde_json::Value::Number(n) => match n.as_i64() {
                Some(i) => Value::Int(i),
                None => Value::Double(n.as_f64().unwrap_or(f64::NAN)),
            },
            serde_json::Value::String(s) => Value::str(s),
            other => Value::Custom(Arc::new(JsonValue(other.clone()))),
        }
    }

    /// Parses a command-line value: JSON when it parses as JSON, else the string itself.
    pub fn from_cli(s: &str) -> Self {
        match serde_json::from_str::<serde_json::Value>(s) {
            Ok(v) => Value::from_json(&v),
            Err(_) => Value::str(s),
        }
    }

    /// The literal a port would be written with (`true`, `3`, `0.5`, the string itself, …).
    pub fn to_literal(&self) -> String {
        match self {
            Value::Str(s) => s.to_string(),
            Value::Custom(c) => c.to_literal(),
            other => other.to_string(),
        }
    }
}

impl PartialEq for Value {
    /// Numbers compare numerically across `Int`/`Double`; other kinds compare by value.
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Value::Bool(a), Value::Bool(b)) => a == b,
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Int(_) | Value::Double(_), Value::Int(_) | Value::Double(_)) => {
                self.as_f64() == other.as_f64()
            }
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::Custom(a), Value::Custom(b)) => a.eq_dyn(b.as_ref()),
            _ => false,
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Double(d) => write!(f, "{d}"),
            Value::Str(s) => f.write_str(s),
            Value::Custom(c) => f.write_str(&c.to_literal()),
        }
    }
}

impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}
impl From<i64> for Value {
    fn from(v: i64) -> Self {
        Value::Int(v)
    }
}
impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Double(v)
    }
}
impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::str(v)
    }
}
impl From<String> for Value {
    fn from(v: String) -> Self {
        Value::Str(Arc::from(v))
    }
}
impl From<Status> for Value {
    fn from(v: Status) -> Self {
        Value::str(v.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cli_values_parse_as_json_when_they_can() {
        assert_eq!(Value::from_cli("3"), Value::Int(3));
        assert_eq!(Value::from_cli("0.5"), Value::Double(0.5));
        assert_eq!(Value::from_cli("true"), Value::Bool(true));
        assert_eq!(Value::from_cli("\"x\""), Value::str("x"));
        assert_eq!(Value::from_cli("hello"), Value::str("hello"));
        assert_eq!(Value::from_cli("[1,2]").type_name(), "json");
    }

    #[test]
    fn numbers_compare_across_kinds() {
        assert_eq!(Value::Int(1), Value::Double(1.0));
        assert_ne!(Value::Int(1), Value::str("1"));
    }
}
