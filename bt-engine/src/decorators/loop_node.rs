//! `LoopInt`, `LoopBool`, `LoopDouble` and `LoopString` (BehaviorTree.CPP's
//! `decorators/loop_node.h`).

use std::collections::VecDeque;

use crate::node::{Decorator, NodeError, NodeResult};
use crate::port::{PortValue, parse_bool, parse_double, parse_int};
use crate::status::Status;
use crate::tree::Ctx;
use crate::value::{JsonValue, Value};

/// The element type of a loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoopKind {
    /// `LoopInt`.
    Int,
    /// `LoopBool`.
    Bool,
    /// `LoopDouble`.
    Double,
    /// `LoopString`.
    Str,
}

impl LoopKind {
    fn parse(self, s: &str) -> Result<Value, String> {
        Ok(match self {
            LoopKind::Int => Value::Int(parse_int(s)?),
            LoopKind::Bool => Value::Bool(parse_bool(s)?),
            LoopKind::Double => Value::Double(parse_double(s)?),
            LoopKind::Str => Value::str(s),
        })
    }

    fn convert(self, v: &Value) -> Result<Value, String> {
        match self {
            LoopKind::Int => i64::from_value(v).map(Value::Int),
            LoopKind::Bool => bool::from_value(v).map(Value::Bool),
            LoopKind::Double => f64::from_value(v).map(Value::Double),
            LoopKind::Str => Ok(Value::str(v.to_literal())),
        }
    }

    /// Parses a queue written as `"1;2;3"` (an empty string is an empty queue).
    pub fn parse_queue(self, s: &str) -> Result<VecDeque<Value>, String> {
        if s.is_empty() {
            return Ok(VecDeque::new());
        }
        s.split(';').map(|p| self.parse(p)).collect()
    }
}

/// Load-time check: a literal `queue` must convert to the loop's element type (for
/// `LoopInt` etc., `K` is the [`LoopKind`] as `0..=3`).
pub(crate) fn check_loop<const K: u8>(
    def: &crate::def::NodeDef,
) -> Vec<crate::diagnostic::Diagnostic> {
    let kind = match K {
        0 => LoopKind::Int,
        1 => LoopKind::Bool,
        2 => LoopKind::Double,
        _ => LoopKind::Str,
    };
    let Some(a) = def.attributes.iter().find(|a| a.name == "queue") else {
        return Vec::new();
    };
    if crate::registry::is_blackboard_ref(&a.value) {
        return Vec::new();
    }
    match kind.parse_queue(&a.value) {
        Ok(_) => Vec::new(),
        Err(e) => vec![
            crate::diagnostic::Diagnostic::at(
                a.value_span,
                format!(
                    "the queue `{}` of `{}` does not convert: {e}",
                    a.value, def.type_name
                ),
                "not a `;`-separated list of the loop's element type",
            )
            .with_help("write the elements separated by `;`, e.g. queue=\"1;2;3\""),
        ],
    }
}

/// Pops one element of `queue` per iteration into the output `value` and ticks the child;
/// returns RUNNING after each child SUCCESS (no wake-up: one element per root tick), FAILURE
/// as soon as the child fails, and `if_empty` (default SUCCESS) when there is nothing left to
/// pop and the child is not running.
///
/// `queue` is a literal `"1;2;3"` (parsed at load time; every activation starts from the
/// full list) or a `{key}` whose entry holds a `;`-separated string or a JSON array (the
/// `std::vector<T>` of BehaviorTree.CPP #969). As in BehaviorTree.CPP 4.10, an entry is
/// converted into the node's private queue on first read only: once that queue is used up
/// it is not read again, so a later activation returns `if_empty` at once. An entry that
/// holds no value yet counts as an empty queue.
#[derive(Debug)]
pub struct LoopNode {
    kind: LoopKind,
    static_queue: Option<VecDeque<Value>>,
    current: Option<VecDeque<Value>>,
    child_running: bool,
}

impl LoopNode {
    /// A loop over `kind` elements; `static_queue` is the parsed literal, if `queue` is one.
    pub fn new(kind: LoopKind, static_queue: Option<VecDeque<Value>>) -> Self {
        LoopNode {
            kind,
            static_queue,
            current: None,
            child_running: false,
        }
    }

    fn read_entry(&mut self, ctx: &Ctx<'_>) -> Result<(), NodeError> {
        if self.current.is_some() {
            return Ok(());
        }
        let Some(v) = ctx.input_value("queue")? else {
            return Ok(());
        };
        let err = |e: String| NodeError::new(format!("LoopNode: port `queue`: {e}"));
        let q = match &v {
            Value::Str(s) => self.kind.parse_queue(s).map_err(err)?,
            Value::Custom(_) => match v.downcast_ref::<JsonValue>().map(|j| &j.0) {
                Some(serde_json::Value::Array(items)) => items
                    .iter()
                    .map(|i| self.kind.convert(&Value::from_json(i)))
                    .collect::<Result<_, _>>()
                    .map_err(err)?,
                _ => return Err(err(queue_type_error())),
            },
            _ => return Err(err(queue_type_error())),
        };
        self.current = Some(q);
        Ok(())
    }
}

fn queue_type_error() -> String {
    "must contain either a list or a string".to_string()
}

impl Decorator for LoopNode {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let mut popped = false;
        if ctx.status() == Status::Idle {
            self.child_running = false;
            if let Some(q) = &self.static_queue {
                self.current = Some(q.clone());
            }
        }
        if !self.child_running {
            if self.static_queue.is_none() {
                self.read_entry(ctx)?;
            }
            if let Some(v) = self.current.as_mut().and_then(VecDeque::pop_front) {
                popped = true;
                ctx.set_output("value", v)?;
            }
        }
        if !popped && !self.child_running {
            return ctx.input::<Status>("if_empty");
        }
        if ctx.status() == Status::Idle {
            ctx.set_running();
        }
        let s = ctx.tick_child(0)?;
        self.child_running = s == Status::Running;
        match s {
            Status::Failure => Ok(Status::Failure),
            Status::Idle => Err(NodeError::new("the child returned IDLE")),
            _ => Ok(Status::Running),
        }
    }

    fn resume(&mut self) {
        // Kept running across a hot reload: finish the current element first. (The rest of
        // the queue was in the old instance; a static queue continues empty.)
        self.child_running = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_queues() {
        assert_eq!(LoopKind::Int.parse_queue("1;2;3").unwrap().len(), 3);
        assert!(LoopKind::Int.parse_queue("1;x").is_err());
        assert!(LoopKind::Bool.parse_queue("true;0").is_ok());
        assert_eq!(LoopKind::Str.parse_queue("").unwrap().len(), 0);
        assert_eq!(
            LoopKind::Double.parse_queue("0.5").unwrap()[0],
            Value::Double(0.5)
        );
    }
}
