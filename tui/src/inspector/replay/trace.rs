//! A recorded JSON-lines trace, read and checked whole: every line a [`Record`], the
//! playback positions (the start, the end of every tick, the end). The world events' fields
//! are the harness's typed schema (docs/trace.md).

use std::time::Duration;

use bt_engine::def::{NodeKind, Span};
use bt_engine::event::LogLevel;
use bt_engine::{NodeInfo, Status};
use serde_json::{Map, Value as Json};
/// A trace line that is not a valid event.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct TraceError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong with it.
    pub message: String,
}

/// One checked trace line.
#[derive(Debug, Clone)]
pub enum Record {
    /// The structure (first event, and after every successful reload).
    Tree(Vec<NodeInfo>),
    /// A status change.
    Status {
        /// Tick.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// Node uid (checked against the last `tree`).
        uid: u32,
        /// New status.
        status: Status,
        /// Previous status.
        prev: Status,
    },
    /// A blackboard write.
    Blackboard {
        /// Tick.
        tick: u64,
        /// Scope (empty for the root).
        scope: String,
        /// Key.
        key: String,
        /// The value written.
        value: Json,
        /// The entry's type name.
        type_name: String,
        /// The writer's path.
        writer: Option<String>,
    },
    /// The end of a tick.
    TickEnd {
        /// Tick.
        tick: u64,
        /// Simulated time.
        time: Duration,
    },
    /// A reload attempt.
    Reload {
        /// Tick.
        tick: u64,
        /// Accepted?
        ok: bool,
        /// The file that changed.
        file: String,
        /// The diagnostic of a rejected one.
        diagnostic: Option<String>,
    },
    /// Which running nodes a successful reload kept and halted.
    ReloadNodes {
        /// Tick.
        tick: u64,
        /// The file named.
        file: String,
        /// Kept running.
        kept: Vec<String>,
        /// Restarted.
        restarted: Vec<String>,
        /// Halted.
        halted: Vec<String>,
    },
    /// A `log` event.
    Log {
        /// Tick.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// Severity.
        level: LogLevel,
        /// Message.
        message: String,
        /// The node's path.
        path: Option<String>,
    },
    /// Any other kind (`robot`, `scene`, `prediction`, …): its fields without `event`,
    /// `tick` and `time_s`.
    Custom {
        /// The `event` field.
        kind: String,
        /// Tick.
        tick: u64,
        /// Simulated time.
        time: Duration,
        /// The other fields.
        fields: Map<String, Json>,
    },
}

/// A whole trace, checked.
#[derive(Debug, Clone)]
pub struct Trace {
    /// The records, in order.
    pub records: Vec<Record>,
    /// Playback positions: how many records are applied at each, and its simulated time.
    pub positions: Vec<(usize, Duration)>,
}

fn err(line: usize, message: impl Into<String>) -> TraceError {
    TraceError {
        line,
        message: message.into(),
    }
}

fn field_u64(o: &Map<String, Json>, k: &str, kind: &str, line: usize) -> Result<u64, TraceError> {
    match o.get(k) {
        Some(v) => v.as_u64().ok_or_else(|| {
            err(
                line,
                format!("`{kind}` event: `{k}` must be a non-negative integer, not {v}"),
            )
        }),
        None => Err(err(line, format!("`{kind}` event without `{k}`"))),
    }
}

fn field_str<'a>(
    o: &'a Map<String, Json>,
    k: &str,
    kind: &str,
    line: usize,
) -> Result<&'a str, TraceError> {
    match o.get(k) {
        Some(Json::String(s)) => Ok(s),
        Some(v) => Err(err(
            line,
            format!("`{kind}` event: `{k}` must be a string, not {v}"),
        )),
        None => Err(err(line, format!("`{kind}` event without `{k}`"))),
    }
}

fn opt_str(o: &Map<String, Json>, k: &str) -> Option<String> {
    o.get(k).and_then(Json::as_str).map(str::to_string)
}

/// `time_s` (optional: a missing one is 0; a bad one an error).
fn field_time(o: &Map<String, Json>, kind: &str, line: usize) -> Result<Duration, TraceError> {
    match o.get("time_s") {
        None | Some(Json::Null) => Ok(Duration::ZERO),
        Some(v) => v
            .as_f64()
            .filter(|t| t.is_finite() && *t >= 0.0)
            .map(Duration::from_secs_f64)
            .ok_or_else(|| {
                err(
                    line,
                    format!("`{kind}` event: `time_s` must be a non-negative number, not {v}"),
                )
            }),
    }
}

fn status_of(o: &Map<String, Json>, k: &str, line: usize) -> Result<Status, TraceError> {
    let s = field_str(o, k, "status", line)?;
    s.parse::<Status>()
        .map_err(|e| err(line, format!("`status` event: {e}")))
}

fn parse_tree(o: &Map<String, Json>, line: usize) -> Result<Vec<NodeInfo>, TraceError> {
    let Some(Json::Array(items)) = o.get("nodes") else {
        return Err(err(line, "`tree` event without a `nodes` array"));
    };
    let mut nodes: Vec<NodeInfo> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let Json::Object(n) = item else {
            return Err(err(
                line,
                format!("`tree` event: node {i} is not an object"),
            ));
        };
        // Traces number nodes from 1 (BehaviorTree.CPP's and Groot2's uids); the index is one less.
        let written = field_u64(n, "uid", "tree", line)?;
        if written != i as u64 + 1 {
            return Err(err(
                line,
                format!(
                    "`tree` event: node {i} has uid {written} (nodes must be in uid order, from 1)"
                ),
            ));
        }
        let uid = written - 1;
        let parent = match n.get("parent") {
            None | Some(Json::Null) => None,
            Some(p) => match p.as_u64() {
                Some(p) if p >= 1 && p < written => Some((p - 1) as u32),
                _ => {
                    return Err(err(
                        line,
                        format!(
                            "`tree` event: node {written} has parent {p}, which is not before it"
                        ),
                    ));
                }
            },
        };
        let type_name = field_str(n, "type", "tree", line)?.to_string();
        let kind = n
            .get("kind")
            .and_then(Json::as_str)
            .and_then(NodeKind::from_element)
            .unwrap_or(NodeKind::Action);
        nodes.push(NodeInfo {
            uid: uid as u32,
            path: field_str(n, "path", "tree", line)?.to_string(),
            name: opt_str(n, "name").unwrap_or_else(|| type_name.clone()),
            type_name,
            parent,
            children: Vec::new(),
            kind,
            span: Span::default(),
            def_hash: 0,
        });
        if let Some(p) = parent {
            nodes[p as usize].children.push(uid as u32);
        }
    }
    Ok(nodes)
}

impl Trace {
    /// Reads and checks a JSON-lines trace. Blank lines are skipped.
    pub fn parse(text: &str) -> Result<Trace, TraceError> {
        let mut records = Vec::new();
        let mut nodes_now: Option<usize> = None;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            if raw.trim().is_empty() {
                continue;
            }
            let json: Json =
                serde_json::from_str(raw).map_err(|e| err(line, format!("not JSON: {e}")))?;
            let Json::Object(o) = json else {
                return Err(err(line, "not a JSON object"));
            };
            let kind = match o.get("event") {
                Some(Json::String(k)) => k.clone(),
                _ => return Err(err(line, "no `event` field naming the event's kind")),
            };
            let record = match kind.as_str() {
                "tree" => {
                    let nodes = parse_tree(&o, line)?;
                    nodes_now = Some(nodes.len());
                    Record::Tree(nodes)
                }
                "status" => {
                    let written = field_u64(&o, "uid", "status", line)?;
                    match nodes_now {
                        None => {
                            return Err(err(line, "a `status` event before the `tree` event"));
                        }
                        Some(n) if written == 0 || written > n as u64 => {
                            return Err(err(
                                line,
                                format!(
                                    "`status` event for node {written}; the tree has {n} nodes \
                                     (uids 1 to {n})"
                                ),
                            ));
                        }
                        Some(_) => {}
                    }
                    let uid = written - 1;
                    Record::Status {
                        tick: field_u64(&o, "tick", "status", line)?,
                        time: field_time(&o, "status", line)?,
                        uid: uid as u32,
                        status: status_of(&o, "status", line)?,
                        prev: if o.contains_key("prev") {
                            status_of(&o, "prev", line)?
                        } else {
                            Status::Idle
                        },
                    }
                }
                "blackboard" => Record::Blackboard {
                    tick: field_u64(&o, "tick", "blackboard", line)?,
                    scope: opt_str(&o, "scope").unwrap_or_default(),
                    key: field_str(&o, "key", "blackboard", line)?.to_string(),
                    value: o.get("value").cloned().unwrap_or(Json::Null),
                    type_name: opt_str(&o, "type").unwrap_or_default(),
                    writer: opt_str(&o, "writer"),
                },
                "tick_end" => Record::TickEnd {
                    tick: field_u64(&o, "tick", "tick_end", line)?,
                    time: field_time(&o, "tick_end", line)?,
                },
                "reload" => Record::Reload {
                    tick: field_u64(&o, "tick", "reload", line)?,
                    ok: match o.get("ok") {
                        Some(Json::Bool(b)) => *b,
                        _ => return Err(err(line, "`reload` event without a boolean `ok`")),
                    },
                    file: opt_str(&o, "file").unwrap_or_default(),
                    diagnostic: opt_str(&o, "diagnostic"),
                },
                "reload_nodes" => {
                    let list = |k: &str| -> Result<Vec<String>, TraceError> {
                        match o.get(k) {
                            None => Ok(Vec::new()),
                            Some(Json::Array(a)) => a
                                .iter()
                                .map(|v| {
                                    v.as_str().map(str::to_string).ok_or_else(|| {
                                        err(
                                            line,
                                            format!(
                                                "`reload_nodes` event: `{k}` holds {v}, not a path"
                                            ),
                                        )
                                    })
                                })
                                .collect(),
                            Some(v) => Err(err(
                                line,
                                format!("`reload_nodes` event: `{k}` must be a list, not {v}"),
                            )),
                        }
                    };
                    Record::ReloadNodes {
                        tick: field_u64(&o, "tick", "reload_nodes", line)?,
                        file: opt_str(&o, "file").unwrap_or_default(),
                        kept: list("kept")?,
                        restarted: list("restarted")?,
                        halted: list("halted")?,
                    }
                }
                "log" => {
                    let log: hoi_episode::trace::LogEvent = hoi_episode::trace::parse(&o)
                        .map_err(|e| err(line, format!("`log` event: {e}")))?;
                    Record::Log {
                        tick: field_u64(&o, "tick", "log", line)?,
                        time: field_time(&o, "log", line)?,
                        level: match log.level.as_str() {
                            "warn" => LogLevel::Warn,
                            "error" => LogLevel::Error,
                            _ => LogLevel::Info,
                        },
                        message: log.message,
                        path: log.path,
                    }
                }
                _ => {
                    let tick = match o.get("tick") {
                        Some(_) => field_u64(&o, "tick", &kind, line)?,
                        None => 0,
                    };
                    let time = field_time(&o, &kind, line)?;
                    let mut fields = o;
                    for k in ["event", "tick", "time_s"] {
                        fields.remove(k);
                    }
                    Record::Custom {
                        kind,
                        tick,
                        time,
                        fields,
                    }
                }
            };
            records.push(record);
        }
        if !records.iter().any(|r| matches!(r, Record::Tree(_))) {
            return Err(err(
                text.lines().count().max(1),
                "the trace has no `tree` event (a trace starts with one)",
            ));
        }
        let positions = positions_of(&records);
        Ok(Trace { records, positions })
    }

    /// The simulated time of the last position.
    pub fn duration(&self) -> Duration {
        self.positions.last().map(|p| p.1).unwrap_or_default()
    }

    /// The last position at or before `t`.
    pub fn position_at(&self, t: Duration) -> usize {
        self.positions.iter().rposition(|p| p.1 <= t).unwrap_or(0)
    }
}

fn record_tick(r: &Record) -> Option<u64> {
    match r {
        Record::Tree(_) => None,
        Record::Status { tick, .. }
        | Record::Blackboard { tick, .. }
        | Record::TickEnd { tick, .. }
        | Record::Reload { tick, .. }
        | Record::ReloadNodes { tick, .. }
        | Record::Log { tick, .. }
        | Record::Custom { tick, .. } => Some(*tick),
    }
}

fn positions_of(records: &[Record]) -> Vec<(usize, Duration)> {
    // The start: everything before the first tick's events.
    let start = records
        .iter()
        .position(|r| record_tick(r).is_some_and(|t| t > 0) || matches!(r, Record::TickEnd { .. }))
        .unwrap_or(records.len());
    let mut positions = vec![(start, Duration::ZERO)];
    let mut last_time = Duration::ZERO;
    for (i, r) in records.iter().enumerate() {
        if let Record::TickEnd { time, .. } = r {
            last_time = *time;
            positions.push((i + 1, *time));
        }
    }
    if positions.last().map(|p| p.0) != Some(records.len()) {
        positions.push((records.len(), last_time));
    }
    positions
}
