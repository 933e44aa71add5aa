//! Port declarations: what a node reads and writes, with its type, default, unit and help.

use std::borrow::Cow;
use std::fmt;
use std::sync::Arc;

use crate::status::Status;
use crate::value::Value;

/// Whether a port is read, written, or both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PortDirection {
    /// Read by the node (`InputPort`).
    Input,
    /// Written by the node (`OutputPort`).
    Output,
    /// Read and written (`BidirectionalPort`).
    InOut,
}

impl PortDirection {
    /// `input`, `output` or `inout`, as the YAML form and `hoi-bt nodes` spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            PortDirection::Input => "input",
            PortDirection::Output => "output",
            PortDirection::InOut => "inout",
        }
    }

    /// Whether the node reads this port.
    pub fn reads(self) -> bool {
        !matches!(self, PortDirection::Output)
    }
}

/// A Rust type that can travel through a port: parsed from a literal, converted from a
/// blackboard value, and stored back as one.
pub trait PortValue: Sized + 'static {
    /// The type name as declared in models and shown by `hoi-bt nodes` (`int`, `double`, …).
    const TYPE_NAME: &'static str;
    /// Parses a port literal (an XML attribute or a string on the blackboard).
    fn parse(s: &str) -> Result<Self, String>;
    /// Converts a blackboard value; strings are parsed with [`PortValue::parse`].
    fn from_value(v: &Value) -> Result<Self, String>;
    /// The value to store on the blackboard.
    fn into_value(self) -> Value;
}

fn type_error(expected: &str, v: &Value) -> String {
    format!(
        "expected {expected}, found {} `{}`",
        v.type_name(),
        v.to_literal()
    )
}

/// Parses a boolean the way BehaviorTree.CPP does (`true/false/TRUE/FALSE/True/False/1/0`).
pub fn parse_bool(s: &str) -> Result<bool, String> {
    match s.trim() {
        "true" | "TRUE" | "True" | "1" => Ok(true),
        "false" | "FALSE" | "False" | "0" => Ok(false),
        other => Err(format!(
            "`{other}` is not a boolean (expected true or false)"
        )),
    }
}

/// Parses an integer: decimal or `0x` hexadecimal, with an optional sign.
pub fn parse_int(s: &str) -> Result<i64, String> {
    let t = s.trim();
    let (neg, body) = match t.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    let parsed = if let Some(hex) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        i64::from_str_radix(hex, 16)
    } else {
        body.parse::<i64>()
    };
    parsed
        .map(|v| if neg { -v } else { v })
        .map_err(|_| format!("`{t}` is not an integer"))
}

/// Parses a real number (integers are accepted: numbers widen).
pub fn parse_double(s: &str) -> Result<f64, String> {
    let t = s.trim();
    if let Ok(i) = parse_int(t) {
        return Ok(i as f64);
    }
    t.parse::<f64>()
        .map_err(|_| format!("`{t}` is not a number"))
}

impl PortValue for bool {
    const TYPE_NAME: &'static str = "bool";
    fn parse(s: &str) -> Result<Self, String> {
        parse_bool(s)
    }
    fn from_value(v: &Value) -> Result<Self, String> {
        match v {
            Value::Bool(b) => Ok(*b),
            Value::Int(i) => Ok(*i != 0),
            Value::Double(d) => Ok(*d != 0.0),
            Value::Str(s) => parse_bool(s),
            other => Err(type_error("bool", other)),
        }
    }
    fn into_value(self) -> Value {
        Value::Bool(self)
    }
}

impl PortValue for i64 {
    const TYPE_NAME: &'static str = "int";
    fn parse(s: &str) -> Result<Self, String> {
        parse_int(s)
    }
    fn from_value(v: &Value) -> Result<Self, String> {
        match v {
            Value::Int(i) => Ok(*i),
            Value::Bool(b) => Ok(i64::from(*b)),
            Value::Double(d) if d.fract() == 0.0 && d.is_finite() => Ok(*d as i64),
            Value::Str(s) => parse_int(s),
            other => Err(type_error("int", other)),
        }
    }
    fn into_value(self) -> Value {
        Value::Int(self)
    }
}

macro_rules! narrow_int_port {
    ($t:ty, $name:literal) => {
        impl PortValue for $t {
            const TYPE_NAME: &'static str = $name;
            fn parse(s: &str) -> Result<Self, String> {
                let v = parse_int(s)?;
                <$t>::try_from(v).map_err(|_| format!("`{v}` is out of range for {}", $name))
            }
            fn from_value(v: &Value) -> Result<Self, String> {
                let i = i64::from_value(v)?;
                <$t>::try_from(i).map_err(|_| format!("`{i}` is out of range for {}", $name))
            }
            fn into_value(self) -> Value {
                Value::Int(self as i64)
            }
        }
    };
}
narrow_int_port!(i32, "int");
narrow_int_port!(u32, "unsigned");
narrow_int_port!(u64, "unsigned");
narrow_int_port!(usize, "unsigned");

impl PortValue for f64 {
    const TYPE_NAME: &'static str = "double";
    fn parse(s: &str) -> Result<Self, String> {
        parse_double(s)
    }
    fn from_value(v: &Value) -> Result<Self, String> {
        match v {
            Value::Double(d) => Ok(*d),
            Value::Int(i) => Ok(*i as f64),
            Value::Bool(b) => Ok(if *b { 1.0 } else { 0.0 }),
            Value::Str(s) => parse_double(s),
            other => Err(type_error("double", other)),
        }
    }
    fn into_value(self) -> Value {
        Value::Double(self)
    }
}

impl PortValue for String {
    const TYPE_NAME: &'static str = "string";
    fn parse(s: &str) -> Result<Self, String> {
        Ok(s.to_string())
    }
    fn from_value(v: &Value) -> Result<Self, String> {
        Ok(v.to_literal())
    }
    fn into_value(self) -> Value {
        Value::from(self)
    }
}

impl PortValue for Status {
    const TYPE_NAME: &'static str = "NodeStatus";
    fn parse(s: &str) -> Result<Self, String> {
        s.parse::<Status>().map_err(|e| e.to_string())
    }
    fn from_value(v: &Value) -> Result<Self, String> {
        match v {
            Value::Str(s) => Self::parse(s),
            other => Err(type_error("NodeStatus", other)),
        }
    }
    fn into_value(self) -> Value {
        Value::from(self)
    }
}

impl PortValue for Value {
    const TYPE_NAME: &'static str = "any";
    fn parse(s: &str) -> Result<Self, String> {
        Ok(Value::str(s))
    }
    fn from_value(v: &Value) -> Result<Self, String> {
        Ok(v.clone())
    }
    fn into_value(self) -> Value {
        self
    }
}

/// The parser a port type uses for literals.
pub type ParseFn = fn(&str) -> Result<Value, String>;

fn parse_as<T: PortValue>(s: &str) -> Result<Value, String> {
    T::parse(s).map(T::into_value)
}

/// A port's type: its name and the parser that turns a literal into a [`Value`].
#[derive(Clone)]
pub struct PortType {
    name: Cow<'static, str>,
    parse: ParseFn,
    any: bool,
}

impl PortType {
    /// The type of `T`.
    pub fn of<T: PortValue>() -> Self {
        PortType {
            name: Cow::Borrowed(T::TYPE_NAME),
            parse: parse_as::<T>,
            any: T::TYPE_NAME == "any",
        }
    }

    /// An untyped port (BehaviorTree.CPP's `AnyTypeAllowed`): accepts every value.
    pub fn any() -> Self {
        Self::of::<Value>()
    }

    /// A named type with its own parser (for types declared only in a model).
    pub fn custom(name: impl Into<Cow<'static, str>>, parse: ParseFn) -> Self {
        PortType {
            name: name.into(),
            parse,
            any: false,
        }
    }

    /// The type's name (`int`, `double`, `Pose`, `any`, …).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Whether this port accepts values of every type.
    pub fn is_any(&self) -> bool {
        self.any
    }

    /// Whether entries of this type accept any written value (`any` and `string` entries).
    pub fn is_universal(&self) -> bool {
        self.any || self.name == "string"
    }

    /// Parses a literal of this type.
    pub fn parse(&self, s: &str) -> Result<Value, String> {
        (self.parse)(s)
    }
}

impl fmt::Debug for PortType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "PortType({})", self.name)
    }
}

impl PartialEq for PortType {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

/// One declared port of a node type.
#[derive(Debug, Clone, PartialEq)]
pub struct PortSpec {
    /// The attribute name (`num_cycles`, `threshold`, …).
    pub name: Cow<'static, str>,
    /// Read, written or both.
    pub direction: PortDirection,
    /// The value type and its parser.
    pub ty: PortType,
    /// The literal used when the attribute is absent (parsed like an attribute; may be `{key}`).
    pub default: Option<Cow<'static, str>>,
    /// Whether a tree must set this port (checked before the tree is built).
    pub required: bool,
    /// What the port means, for `hoi-bt nodes` and editors.
    pub description: Cow<'static, str>,
    /// The SI unit of the value, where it has one (`s`, `m`, `rad`, `N/m`, …).
    pub unit: Option<Cow<'static, str>>,
}

impl PortSpec {
    fn new<T: PortValue>(name: impl Into<Cow<'static, str>>, direction: PortDirection) -> Self {
        PortSpec {
            name: name.into(),
            direction,
            ty: PortType::of::<T>(),
            default: None,
            required: false,
            description: Cow::Borrowed(""),
            unit: None,
        }
    }

    /// An input port of type `T`.
    pub fn input<T: PortValue>(name: impl Into<Cow<'static, str>>) -> Self {
        Self::new::<T>(name, PortDirection::Input)
    }

    /// An output port of type `T`.
    pub fn output<T: PortValue>(name: impl Into<Cow<'static, str>>) -> Self {
        Self::new::<T>(name, PortDirection::Output)
    }

    /// A bidirectional port of type `T`.
    pub fn inout<T: PortValue>(name: impl Into<Cow<'static, str>>) -> Self {
        Self::new::<T>(name, PortDirection::InOut)
    }

    /// Sets the type (for ports whose type has no Rust counterpart here).
    pub fn with_type(mut self, ty: PortType) -> Self {
        self.ty = ty;
        self
    }

    /// Sets the default literal.
    pub fn default(mut self, literal: impl Into<Cow<'static, str>>) -> Self {
        self.default = Some(literal.into());
        self
    }

    /// Marks the port as one every use of the node must set.
    pub fn required(mut self) -> Self {
        self.required = true;
        self
    }

    /// Sets the description.
    pub fn description(mut self, text: impl Into<Cow<'static, str>>) -> Self {
        self.description = text.into();
        self
    }

    /// Sets the unit.
    pub fn unit(mut self, unit: impl Into<Cow<'static, str>>) -> Self {
        self.unit = Some(unit.into());
        self
    }
}

/// Attribute names every node may carry that are not ports.
pub const RESERVED_ATTRIBUTES: &[&str] = &[
    "ID",
    "name",
    "_description",
    "_skipIf",
    "_successIf",
    "_failureIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_onHalted",
    "_post",
    "_autoremap",
    "__shared_blackboard",
    "_uid",
    "_fullpath",
];

/// Checks a port or model name against BehaviorTree.CPP's naming rules.
pub fn check_port_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("a port name must not be empty".into());
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) {
        return Err(format!("port name `{name}` must not start with a digit"));
    }
    if let Some(c) = name
        .chars()
        .find(|c| c.is_whitespace() || c.is_control() || "<>&\"'/\\:*?|.".contains(*c))
    {
        return Err(format!(
            "port name `{name}` contains the forbidden character {c:?}"
        ));
    }
    if RESERVED_ATTRIBUTES.contains(&name) {
        return Err(format!("`{name}` is a reserved attribute, not a port name"));
    }
    Ok(())
}

/// A shared, cheap-to-clone list of ports.
pub type PortList = Arc<[PortSpec]>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_parse_by_type_and_numbers_widen() {
        assert_eq!(PortType::of::<f64>().parse("3"), Ok(Value::Double(3.0)));
        assert_eq!(PortType::of::<i64>().parse("0x10"), Ok(Value::Int(16)));
        assert!(PortType::of::<i64>().parse("three").is_err());
        assert_eq!(PortType::of::<bool>().parse("1"), Ok(Value::Bool(true)));
        assert!(PortType::of::<Status>().parse("SUCCESS").is_ok());
    }

    #[test]
    fn port_names_follow_btcpp_rules() {
        assert!(check_port_name("goal_pose").is_ok());
        assert!(check_port_name("1goal").is_err());
        assert!(check_port_name("a.b").is_err());
        assert!(check_port_name("name").is_err());
    }

    #[test]
    fn narrow_ints_reject_out_of_range() {
        assert!(u32::parse("-1").is_err());
        assert_eq!(u32::parse("7"), Ok(7));
    }
}
