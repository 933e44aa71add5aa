//! `TestCondition`: a condition for tree tests.

use crate::actions::TestCounters;
use crate::node::{Condition, NodeResult};
use crate::port::parse_bool;
use crate::status::Status;
use crate::tree::Ctx;
use crate::value::Value;

/// Counts a tick under `<id>_ticks` and succeeds iff `value` reads as true (a missing entry
/// or value fails).
#[derive(Debug)]
pub struct TestCondition {
    id: String,
}

impl TestCondition {
    /// A test condition counting under `id`.
    pub fn new(id: impl Into<String>) -> Self {
        TestCondition { id: id.into() }
    }
}

/// Whether a value reads as true: `true`, a non-zero number, or a true-string (`true`, `1`).
pub fn truthy(v: &Value) -> bool {
    match v {
        Value::Bool(b) => *b,
        Value::Int(i) => *i != 0,
        Value::Double(d) => *d != 0.0,
        Value::Str(s) => parse_bool(s).unwrap_or(false),
        Value::Custom(_) => false,
    }
}

impl Condition for TestCondition {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        ctx.require_mut::<TestCounters>()?
            .bump(format!("{}_ticks", self.id));
        let v = ctx.input_value("value")?;
        Ok(if v.as_ref().is_some_and(truthy) {
            Status::Success
        } else {
            Status::Failure
        })
    }
}
