//! What a running tree reports: [`Event`]s, the lossless JSON-lines [`TraceWriter`], and
//! [`TreeSnapshot`]s an inspector can resync from.

use std::io::Write;
use std::time::Duration;

use serde_json::{Map, Value as Json, json};

use crate::def::NodeKind;
use crate::status::Status;
use crate::value::Value;

/// A node's uid as traces (and Groot2) number it: BehaviorTree.CPP's creation order from 1,
/// which is the engine's pre-order index plus one.
pub fn trace_uid(engine_uid: u32) -> u64 {
    u64::from(engine_uid) + 1
}

/// Static facts about one node of a built tree.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeInfo {
    /// Pre-order index; also the node's position in the tree's arrays.
    pub uid: u32,
    /// `Main/Sequence[0]/pour`: the tree ID, then each node as its name or `Type[index]`.
    pub path: String,
    /// The registered type.
    pub type_name: String,
    /// The instance name (the type name when none was given).
    pub name: String,
    /// The parent's uid.
    pub parent: Option<u32>,
    /// The children's uids, in order.
    pub children: Vec<u32>,
    /// The node's kind.
    pub kind: NodeKind,
    /// Where the node was written.
    pub span: crate::def::Span,
    /// A hash of the node's definition and everything below it (hot reload compares it).
    pub def_hash: u64,
}

/// Severity of a `log` event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogLevel {
    /// Informational.
    Info,
    /// Something the user should know (a forced result, a breakpoint).
    Warn,
    /// A node error or a caught panic.
    Error,
}

impl LogLevel {
    /// `info`, `warn` or `error`.
    pub fn as_str(self) -> &'static str {
        match self {
            LogLevel::Info => "info",
            LogLevel::Warn => "warn",
            LogLevel::Error => "error",
        }
    }
}

/// One observation of a running tree. Borrowed, so emitting costs nothing when no sink listens.
#[derive(Debug, Clone)]
pub enum Event<'a> {
    /// The tree's structure (first event of a trace, and after every successful reload).
    Tree {
        /// Every node, in uid order.
        nodes: &'a [NodeInfo],
    },
    /// A node changed status.
    Status {
        /// Tick number.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// The node.
        node: &'a NodeInfo,
        /// The new status.
        status: Status,
        /// The previous status.
        prev: Status,
    },
    /// A blackboard write.
    Blackboard {
        /// Tick number.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// The key, in its scope.
        key: &'a str,
        /// The scope's SubTree path (empty for the root).
        scope: &'a str,
        /// The value written.
        value: &'a Value,
        /// The entry's type name.
        type_name: &'a str,
        /// The writing node's path (`None` for writes from outside the tree).
        writer: Option<&'a str>,
    },
    /// The end of one tick.
    TickEnd {
        /// Tick number.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// The root's status, or `ERROR`.
        status: &'a str,
    },
    /// A hot reload was attempted.
    Reload {
        /// Tick number.
        tick: u64,
        /// Whether the new tree replaced the old one.
        ok: bool,
        /// The file that changed.
        file: &'a str,
        /// The diagnostic, when it did not.
        diagnostic: Option<&'a str>,
    },
    /// After a successful reload (its `reload`, `tree` and `status` events): which of the nodes
    /// that were RUNNING kept running through the swap, which were restarted, and which were
    /// halted.
    ReloadNodes {
        /// Tick number.
        tick: u64,
        /// The file named by the `reload` event.
        file: &'a str,
        /// Paths (in the new tree) of the nodes that kept running: unchanged, or rebuilt
        /// ancestors that resume the current pass where it was.
        kept: &'a [String],
        /// Paths (in the new tree) of the running leaves whose definition changed: halted,
        /// and ticked afresh by their resumed parent.
        restarted: &'a [String],
        /// Paths (in the old tree) of the running nodes that were halted (removed, or of
        /// another type now).
        halted: &'a [String],
    },
    /// A message: node errors, caught panics, forced results, breakpoints.
    Log {
        /// Tick number.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// Severity.
        level: LogLevel,
        /// The message.
        message: &'a str,
        /// The node it concerns.
        path: Option<&'a str>,
    },
    /// An event kind defined outside the engine (`robot`, `prediction`, `scene`, …).
    Custom {
        /// The `event` field.
        kind: &'a str,
        /// Tick number.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// The remaining fields.
        fields: &'a Map<String, Json>,
    },
}

/// How the trace spells a non-finite number (docs/trace.md, "Non-finite numbers"): JSON has
/// none, so NaN and the infinities are the strings `"NaN"`, `"Infinity"` and `"-Infinity"`;
/// a finite number is a JSON number.
pub fn encode_f64(x: f64) -> Json {
    match serde_json::Number::from_f64(x) {
        Some(n) => Json::Number(n),
        None if x.is_nan() => Json::from("NaN"),
        None if x > 0.0 => Json::from("Infinity"),
        None => Json::from("-Infinity"),
    }
}

/// Reads a number written by [`encode_f64`]: a JSON number, or one of the three strings.
pub fn decode_f64(v: &Json) -> Option<f64> {
    match v {
        Json::Number(n) => n.as_f64(),
        Json::String(s) => match s.as_str() {
            "NaN" => Some(f64::NAN),
            "Infinity" => Some(f64::INFINITY),
            "-Infinity" => Some(f64::NEG_INFINITY),
            _ => None,
        },
        _ => None,
    }
}

/// A blackboard value as the trace writes it: [`Value::to_json`], except that a non-finite
/// `double` is spelled by [`encode_f64`] instead of `null`.
pub fn trace_value(value: &Value) -> Json {
    match value {
        Value::Double(d) => encode_f64(*d),
        other => other.to_json(),
    }
}

/// The inverse of [`trace_value`] for a `blackboard` event: its `value` and `type` fields.
/// A `double` written as `"NaN"`, `"Infinity"` or `"-Infinity"` reads back as that number.
pub fn value_from_trace(value: &Json, type_name: &str) -> Value {
    match (type_name, value) {
        ("double", Json::String(_)) => match decode_f64(value) {
            Some(d) => Value::Double(d),
            None => Value::from_json(value),
        },
        _ => Value::from_json(value),
    }
}

fn round_time(t: Duration) -> Json {
    // Microsecond resolution keeps traces readable and exact for 1 kHz steps.
    let us = t.as_micros() as f64 / 1e6;
    json!(us)
}

impl Event<'_> {
    /// The event's `event` field.
    pub fn kind(&self) -> &str {
        match self {
            Event::Tree { .. } => "tree",
            Event::Status { .. } => "status",
            Event::Blackboard { .. } => "blackboard",
            Event::TickEnd { .. } => "tick_end",
            Event::Reload { .. } => "reload",
            Event::ReloadNodes { .. } => "reload_nodes",
            Event::Log { .. } => "log",
            Event::Custom { kind, .. } => kind,
        }
    }

    /// The event as the JSON object a trace line holds. Node uids are written in
    /// BehaviorTree.CPP's numbering ([`trace_uid`]: from 1, the `_uid` Groot2 shows).
    pub fn to_json(&self) -> Json {
        match self {
            Event::Tree { nodes } => json!({
                "event": "tree",
                "nodes": nodes.iter().map(|n| json!({
                    "uid": trace_uid(n.uid),
                    "path": n.path,
                    "type": n.type_name,
                    "name": n.name,
                    "parent": n.parent.map(trace_uid),
                    "kind": n.kind.as_str(),
                })).collect::<Vec<_>>(),
            }),
            Event::Status {
                tick,
                time,
                node,
                status,
                prev,
            } => json!({
                "event": "status",
                "tick": tick,
                "time_s": round_time(*time),
                "uid": trace_uid(node.uid),
                "path": node.path,
                "type": node.type_name,
                "name": node.name,
                "status": status.as_str(),
                "prev": prev.as_str(),
            }),
            Event::Blackboard {
                tick,
                time,
                key,
                scope,
                value,
                type_name,
                writer,
            } => {
                let mut o = json!({
                    "event": "blackboard",
                    "tick": tick,
                    "time_s": round_time(*time),
                    "key": key,
                    "value": trace_value(value),
                    "type": type_name,
                    "writer": writer,
                });
                if !scope.is_empty() {
                    o["scope"] = json!(scope);
                }
                o
            }
            Event::TickEnd { tick, time, status } => json!({
                "event": "tick_end",
                "tick": tick,
                "time_s": round_time(*time),
                "status": status,
            }),
            Event::Reload {
                tick,
                ok,
                file,
                diagnostic,
            } => {
                let mut o = json!({"event": "reload", "tick": tick, "ok": ok, "file": file});
                if let Some(d) = diagnostic {
                    o["diagnostic"] = json!(d);
                }
                o
            }
            Event::ReloadNodes {
                tick,
                file,
                kept,
                restarted,
                halted,
            } => json!({
                "event": "reload_nodes",
                "tick": tick,
                "file": file,
                "kept": kept,
                "restarted": restarted,
                "halted": halted,
            }),
            Event::Log {
                tick,
                time,
                level,
                message,
                path,
            } => {
                let mut o = json!({
                    "event": "log",
                    "tick": tick,
                    "time_s": round_time(*time),
                    "level": level.as_str(),
                    "message": message,
                });
                if let Some(p) = path {
                    o["path"] = json!(p);
                }
                o
            }
            Event::Custom {
                kind,
                tick,
                time,
                fields,
            } => {
                let mut o = Map::new();
                o.insert("event".into(), json!(kind));
                o.insert("tick".into(), json!(tick));
                o.insert("time_s".into(), round_time(*time));
                for (k, v) in fields.iter() {
                    o.insert(k.clone(), v.clone());
                }
                Json::Object(o)
            }
        }
    }
}

/// Receives a tree's events.
pub trait EventSink: Send {
    /// Called for every event, in order.
    fn event(&mut self, event: &Event<'_>);
    /// Called when the run ends; reports an error the sink met (e.g. a full disk).
    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// Called once when a trace write first fails, with the error.
pub type WriteErrorFn = Box<dyn FnMut(&str) + Send>;

/// Writes every event as one JSON line, flushing at every `tick_end`.
pub struct TraceWriter<W: Write + Send> {
    out: W,
    error: Option<String>,
    on_error: Option<WriteErrorFn>,
}

impl<W: Write + Send> TraceWriter<W> {
    /// A writer over `out` (a `BufWriter<File>`, stdout, …).
    pub fn new(out: W) -> Self {
        TraceWriter {
            out,
            error: None,
            on_error: None,
        }
    }

    /// Calls `f` once, with the error, when a write first fails (the run can then stop
    /// instead of going on with a trace that is lost).
    pub fn on_error(mut self, f: impl FnMut(&str) + Send + 'static) -> Self {
        self.on_error = Some(Box::new(f));
        self
    }
}

impl<W: Write + Send> EventSink for TraceWriter<W> {
    fn event(&mut self, event: &Event<'_>) {
        if self.error.is_some() {
            return;
        }
        let line = event.to_json();
        let result = serde_json::to_writer(&mut self.out, &line)
            .map_err(|e| e.to_string())
            .and_then(|_| self.out.write_all(b"\n").map_err(|e| e.to_string()))
            .and_then(|_| {
                if matches!(event, Event::TickEnd { .. }) {
                    self.out.flush().map_err(|e| e.to_string())
                } else {
                    Ok(())
                }
            });
        if let Err(e) = result {
            if let Some(f) = &mut self.on_error {
                f(&e);
            }
            self.error = Some(e);
        }
    }

    fn finish(&mut self) -> Result<(), String> {
        if let Err(e) = self.out.flush() {
            self.error.get_or_insert(e.to_string());
        }
        match self.error.take() {
            Some(e) => Err(format!("writing the trace failed: {e}")),
            None => Ok(()),
        }
    }
}

/// Collects events as JSON objects in memory (tests, the inspector's event view).
#[derive(Debug, Default, Clone)]
pub struct EventLog {
    /// The events, in order.
    pub events: std::sync::Arc<std::sync::Mutex<Vec<Json>>>,
}

impl EventLog {
    /// A copy of the events so far.
    pub fn snapshot(&self) -> Vec<Json> {
        self.events.lock().map(|v| v.clone()).unwrap_or_default()
    }
}

impl EventSink for EventLog {
    fn event(&mut self, event: &Event<'_>) {
        if let Ok(mut v) = self.events.lock() {
            v.push(event.to_json());
        }
    }
}

/// The dynamic state of one node, for snapshots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NodeStats {
    /// Current status.
    pub status: Status,
    /// How many times the node was ticked.
    pub ticks: u64,
    /// The tick of the last status change.
    pub changed_at: u64,
    /// The last status other than IDLE (the inspector's "ghost").
    pub last_status: Status,
}

/// One blackboard entry in a snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct EntrySnapshot {
    /// The scope's SubTree path (empty for the root).
    pub scope: String,
    /// The key.
    pub key: String,
    /// The type name.
    pub type_name: String,
    /// The value, if written.
    pub value: Option<Value>,
    /// The last writer's path.
    pub writer: Option<String>,
    /// The tick of the last write.
    pub tick: u64,
}

/// Everything an inspector needs to redraw from scratch.
#[derive(Debug, Clone)]
pub struct TreeSnapshot {
    /// The last tick number.
    pub tick: u64,
    /// Simulated time.
    pub time: Duration,
    /// Structure.
    pub nodes: Vec<NodeInfo>,
    /// Per-node state, by uid.
    pub stats: Vec<NodeStats>,
    /// The blackboard.
    pub blackboard: Vec<EntrySnapshot>,
}
