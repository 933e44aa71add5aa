//! What the inspector draws: the latest [`TreeSnapshot`], a bounded feed of events (it may
//! drop some and resyncs from the next snapshot), and the view's own state (selection,
//! collapsed nodes, tab, search).

use std::collections::{BTreeSet, VecDeque};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use bt_engine::event::LogLevel;
use bt_engine::{Event, EventSink, Speed, Status, TreeSnapshot, Value};

use super::world::{WORLD_KINDS, WorldState};

/// The HOI view's threshold when the blackboard has no `threshold` entry.
pub const DEFAULT_THRESHOLD: f64 = 0.5;

/// How many event lines the inspector keeps.
pub const FEED_CAPACITY: usize = 500;

/// The kind of an event line (it picks the colour).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// A status change.
    Status(Status),
    /// A successful reload.
    Reloaded,
    /// A rejected reload (the line holds the diagnostic).
    ReloadFailed,
    /// A `log` event.
    Log(LogLevel),
}

/// One line of the events view.
#[derive(Debug, Clone, PartialEq)]
pub struct EventLine {
    /// The tick it happened in.
    pub tick: u64,
    /// What it is.
    pub kind: EventKind,
    /// The text (may span several lines: a diagnostic).
    pub text: String,
}

/// Events from the running tree, bounded: the oldest are dropped first.
#[derive(Debug, Default)]
pub struct Feed {
    /// The lines, oldest first.
    pub lines: VecDeque<EventLine>,
    /// How many lines were dropped.
    pub dropped: u64,
    /// The diagnostic of the last rejected reload, until a reload succeeds.
    pub reload_error: Option<String>,
    /// The last reload attempt: its tick and whether it was applied.
    pub last_reload: Option<(u64, bool)>,
    /// The latest `robot`, `scene` and `prediction` events.
    pub world: WorldState,
    /// Events a sampled sink skipped (fast ticking).
    pub skipped: u64,
    /// Bumped at every change, so readers copy only when something changed.
    pub version: u64,
    /// Lines pushed so far (dropped ones included), so readers copy only the new ones.
    pub pushed: u64,
}

impl Feed {
    /// Adds a line, dropping the oldest when full.
    pub fn push(&mut self, line: EventLine) {
        self.pushed += 1;
        if self.lines.len() >= FEED_CAPACITY {
            self.lines.pop_front();
            self.dropped += 1;
        }
        self.lines.push_back(line);
    }

    /// Turns an engine event into a line (status changes, reloads, logs; not blackboard
    /// writes or tick ends, which the snapshot shows).
    pub fn record(&mut self, event: &Event<'_>) {
        self.version += 1;
        match event {
            Event::Status {
                tick,
                node,
                status,
                prev,
                ..
            } => self.push(EventLine {
                tick: *tick,
                kind: EventKind::Status(*status),
                text: format!(
                    "{} {prev} → {status}",
                    node.path.rsplit('/').next().unwrap_or(&node.path)
                ),
            }),
            Event::Reload {
                tick,
                ok,
                file,
                diagnostic,
            } => {
                self.last_reload = Some((*tick, *ok));
                if *ok {
                    self.reload_error = None;
                    self.push(EventLine {
                        tick: *tick,
                        kind: EventKind::Reloaded,
                        text: format!("reloaded {file}"),
                    });
                } else {
                    let d = diagnostic.unwrap_or("invalid tree").to_string();
                    self.reload_error = Some(d.clone());
                    self.push(EventLine {
                        tick: *tick,
                        kind: EventKind::ReloadFailed,
                        text: format!("reload of {file} rejected; the old tree runs on\n{d}"),
                    });
                }
            }
            Event::Log {
                tick,
                level,
                message,
                path,
                ..
            } => self.push(EventLine {
                tick: *tick,
                kind: EventKind::Log(*level),
                text: match path {
                    Some(p) => format!("{p}: {message}"),
                    None => message.to_string(),
                },
            }),
            Event::ReloadNodes {
                tick, kept, halted, ..
            } => {
                let list = |v: &[String]| {
                    if v.is_empty() {
                        "none".to_string()
                    } else {
                        v.iter()
                            .map(|p| p.rsplit('/').next().unwrap_or(p))
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                };
                self.push(EventLine {
                    tick: *tick,
                    kind: EventKind::Reloaded,
                    text: format!("kept running: {}\nhalted: {}", list(kept), list(halted)),
                });
            }
            Event::Custom {
                kind,
                tick,
                time,
                fields,
            } if !self.world.record(kind, *tick, time.as_secs_f64(), fields) => {
                let why = self.world.last_error.clone().unwrap_or_default();
                self.push(EventLine {
                    tick: *tick,
                    kind: EventKind::Log(LogLevel::Warn),
                    text: format!("ignored {why}"),
                });
            }
            _ => {}
        }
    }
}

/// An [`EventSink`] that fills a shared [`Feed`].
///
/// With [`FeedSink::gated`], a tick's status changes and world events are recorded only when
/// the gate was opened before the tick began (the first event of a tick closes it again): the
/// inspector opens it at most every [`RECORD_EVERY`] of wall time, and whenever it pauses or
/// steps, so ticking as fast as the CPU allows it shows a sample and counts the rest as skipped
/// (DESIGN.md: the inspector may drop events and resync from snapshots — the tree and
/// blackboard views come from snapshots, so they stay exact). Paced at ×1, every tick of 20 ms
/// is recorded. `reload` and `log` events are always recorded.
#[derive(Debug, Clone, Default)]
pub struct FeedSink {
    /// The feed the inspector reads.
    pub feed: Arc<Mutex<Feed>>,
    gate: Option<Arc<AtomicBool>>,
    tick: Option<u64>,
    recording: bool,
    skipped: u64,
}

/// How much wall time the inspector leaves between recorded ticks.
pub const RECORD_EVERY: Duration = Duration::from_millis(5);

/// Whether a tick starting at `now` is recorded, the last recorded one having started at
/// `last`.
pub fn should_record(last: Option<Instant>, now: Instant, every: Duration) -> bool {
    last.is_none_or(|l| now.saturating_duration_since(l) >= every)
}

impl FeedSink {
    /// A sink that records every event (tests, replays).
    pub fn new() -> Self {
        FeedSink::default()
    }

    /// A sink that records a tick's status and world events only when `gate` was opened
    /// (set to `true`) before the tick.
    pub fn gated(gate: Arc<AtomicBool>) -> Self {
        FeedSink {
            gate: Some(gate),
            ..FeedSink::default()
        }
    }

    fn tick_recorded(&mut self, tick: u64) -> bool {
        let Some(gate) = &self.gate else {
            return true;
        };
        if self.tick != Some(tick) {
            self.tick = Some(tick);
            self.recording = gate.swap(false, Ordering::Relaxed);
        }
        self.recording
    }

    /// World events do not close the gate (the run loop may emit them between ticks): they are
    /// recorded with their tick's status changes, or while the gate is open.
    fn world_recorded(&self, tick: u64) -> bool {
        match &self.gate {
            None => true,
            Some(_) if self.tick == Some(tick) && self.recording => true,
            Some(gate) => gate.load(Ordering::Relaxed),
        }
    }
}

impl EventSink for FeedSink {
    fn event(&mut self, event: &Event<'_>) {
        let wanted = match event {
            Event::Reload { .. } | Event::ReloadNodes { .. } | Event::Log { .. } => true,
            Event::Status { tick, .. } => self.tick_recorded(*tick),
            Event::Custom { kind, tick, .. } => {
                WORLD_KINDS.contains(kind) && self.world_recorded(*tick)
            }
            _ => false,
        };
        if wanted {
            if let Ok(mut f) = self.feed.lock() {
                if self.skipped > 0 {
                    f.skipped += std::mem::take(&mut self.skipped);
                }
                f.record(event);
            }
        } else if matches!(event, Event::Status { .. } | Event::Custom { .. }) {
            self.skipped += 1;
        }
    }
}

/// The run loop's state as the inspector shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunView {
    /// Ticking is paused.
    pub paused: bool,
    /// The speed.
    pub speed: Speed,
    /// The root completed with this status (the inspector waits for `q`).
    pub finished: Option<Status>,
    /// Paused at a breakpoint before this node (path) in this tick.
    pub at_breakpoint: Option<(String, u64)>,
    /// The run ended (limit, node error) with this description.
    pub ended: Option<String>,
}

impl Default for RunView {
    fn default() -> Self {
        RunView {
            paused: false,
            speed: Speed::Factor(1.0),
            finished: None,
            at_breakpoint: None,
            ended: None,
        }
    }
}

/// The inspector's tabs (at 80×24 one of them shows beside the tree).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tab {
    /// Blackboard entries.
    #[default]
    Blackboard,
    /// Event lines.
    Events,
    /// The arm: active skill, TCP, gripper, safety.
    Robot,
    /// HOI predictions.
    Hoi,
    /// The top-down scene.
    Scene,
}

impl Tab {
    /// Every tab, in order (keys `1`…`5`).
    pub const ALL: [Tab; 5] = [
        Tab::Blackboard,
        Tab::Events,
        Tab::Robot,
        Tab::Hoi,
        Tab::Scene,
    ];

    /// The tab's title in the tab bar (short: five fit beside the tree at 80 columns).
    pub fn title(self) -> &'static str {
        match self {
            Tab::Blackboard => "BB",
            Tab::Events => "Events",
            Tab::Robot => "Robot",
            Tab::Hoi => "HOI",
            Tab::Scene => "Scene",
        }
    }

    /// The next tab.
    pub fn next(self) -> Tab {
        let i = Tab::ALL.iter().position(|t| *t == self).unwrap_or(0);
        Tab::ALL[(i + 1) % Tab::ALL.len()]
    }

    /// The tab a digit key picks (`1` = the first).
    pub fn by_number(n: u32) -> Option<Tab> {
        (n as usize)
            .checked_sub(1)
            .and_then(|i| Tab::ALL.get(i))
            .copied()
    }
}

/// Everything the inspector draws, in one value (the snapshot tests build it by hand).
#[derive(Debug, Clone)]
pub struct InspectorState {
    /// The tree file's name.
    pub file: String,
    /// The latest snapshot.
    pub snapshot: Option<TreeSnapshot>,
    /// The event lines, oldest first.
    pub events: Vec<EventLine>,
    /// Event lines dropped so far.
    pub dropped: u64,
    /// Events the sampled sink skipped while ticking fast.
    pub skipped: u64,
    /// The feed version last copied.
    pub feed_version: Option<u64>,
    /// The feed's [`Feed::pushed`] when it was last copied.
    pub feed_pushed: u64,
    /// The diagnostic of the last rejected reload, until fixed.
    pub reload_error: Option<String>,
    /// The last reload attempt (tick, applied), shown in the header: the events scroll by fast.
    pub last_reload: Option<(u64, bool)>,
    /// The run loop's state.
    pub run: RunView,
    /// The selected node's uid.
    pub selected: u32,
    /// Nodes whose children are hidden.
    pub collapsed: BTreeSet<u32>,
    /// Keep the selection on the deepest running node.
    pub follow: bool,
    /// The tab beside the tree at small sizes.
    pub tab: Tab,
    /// The search being typed (`Some` while the prompt is open).
    pub search_input: Option<String>,
    /// The last search.
    pub search: String,
    /// Show the keys.
    pub show_help: bool,
    /// Colours on (`NO_COLOR` unset).
    pub color: bool,
    /// Breakpoints set, by path.
    pub breakpoints: BTreeSet<String>,
    /// A one-line message for the footer.
    pub message: Option<String>,
    /// The latest robot, scene and prediction events.
    pub world: WorldState,
    /// Show each node's tick count (a replayed trace does not record them).
    pub tick_counts: bool,
    /// Where playback stands, when replaying a trace.
    pub replay: Option<super::replay::ReplayView>,
    /// The publisher being watched, in `hoi-bt monitor`.
    pub remote: Option<RemoteView>,
}

/// The connection of `hoi-bt monitor` as the header shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct RemoteView {
    /// `tcp://HOST:PORT`.
    pub endpoint: String,
    /// The last request was answered.
    pub connected: bool,
    /// Why the last request failed, or what could not be read.
    pub error: Option<String>,
}

impl InspectorState {
    /// Applies a key to the search line while one is being typed (live and in replay);
    /// `false` when no search is being typed and the key is the caller's.
    pub fn search_key(&mut self, code: ratatui::crossterm::event::KeyCode) -> bool {
        use ratatui::crossterm::event::KeyCode;
        let Some(input) = &mut self.search_input else {
            return false;
        };
        match code {
            KeyCode::Esc => self.search_input = None,
            KeyCode::Enter => {
                self.search = input.clone();
                self.search_input = None;
                let q = self.search.clone();
                self.message = Some(if self.find_next() {
                    format!("found `{q}` (n: next)")
                } else {
                    format!("no node matches `{q}`")
                });
            }
            KeyCode::Backspace => {
                input.pop();
            }
            KeyCode::Char(c) => input.push(c),
            _ => {}
        }
        true
    }

    /// Applies a key of the tree and tab views shared by the live inspector and replay (search,
    /// selection, collapse, follow, tabs); `false` when the key is not one of them.
    pub fn view_key(&mut self, code: ratatui::crossterm::event::KeyCode) -> bool {
        use ratatui::crossterm::event::KeyCode;
        match code {
            KeyCode::Char('/') => self.search_input = Some(String::new()),
            KeyCode::Char('n') => {
                if !self.find_next() {
                    self.message = Some("no match".to_string());
                }
            }
            KeyCode::Up | KeyCode::Char('k') => self.move_selection(-1),
            KeyCode::Down | KeyCode::Char('j') => self.move_selection(1),
            KeyCode::Char('h') => self.set_collapsed(true),
            KeyCode::Char('l') | KeyCode::Enter => self.set_collapsed(false),
            KeyCode::Char('a') => {
                self.follow = !self.follow;
                if self.follow {
                    self.follow_running();
                }
            }
            KeyCode::Tab => self.tab = self.tab.next(),
            KeyCode::Char(d @ '1'..='9') => {
                if let Some(t) = d.to_digit(10).and_then(Tab::by_number) {
                    self.tab = t;
                }
            }
            _ => return false,
        }
        true
    }

    /// An empty state for `file`.
    pub fn new(file: impl Into<String>, color: bool) -> Self {
        InspectorState {
            file: file.into(),
            snapshot: None,
            events: Vec::new(),
            dropped: 0,
            skipped: 0,
            feed_version: None,
            feed_pushed: 0,
            reload_error: None,
            last_reload: None,
            run: RunView::default(),
            selected: 0,
            collapsed: BTreeSet::new(),
            follow: true,
            tab: Tab::default(),
            search_input: None,
            search: String::new(),
            show_help: false,
            color,
            breakpoints: BTreeSet::new(),
            message: None,
            world: WorldState::default(),
            tick_counts: true,
            replay: None,
            remote: None,
        }
    }

    /// Takes a new snapshot (the structure may have changed after a reload).
    pub fn set_snapshot(&mut self, snapshot: TreeSnapshot) {
        let n = snapshot.nodes.len() as u32;
        if self.selected >= n {
            self.selected = 0;
        }
        self.collapsed.retain(|u| *u < n);
        self.snapshot = Some(snapshot);
        if self.follow {
            self.follow_running();
        }
    }

    /// Copies what changed in the feed: the lines pushed since the last copy (all of them
    /// when the feed is another one, e.g. rebuilt after a seek), the counters, the world.
    pub fn set_feed(&mut self, feed: &Feed) {
        if self.feed_version == Some(feed.version) && self.feed_pushed == feed.pushed {
            return;
        }
        self.feed_version = Some(feed.version);
        self.skipped = feed.skipped;
        let new = feed.pushed.wrapping_sub(self.feed_pushed);
        if feed.pushed < self.feed_pushed || new >= feed.lines.len() as u64 {
            self.events.clear();
            self.events.extend(feed.lines.iter().cloned());
        } else if new > 0 {
            let from = feed.lines.len() - new as usize;
            self.events.extend(feed.lines.range(from..).cloned());
            let over = self.events.len().saturating_sub(FEED_CAPACITY);
            self.events.drain(..over);
        }
        self.feed_pushed = feed.pushed;
        self.dropped = feed.dropped;
        self.reload_error = feed.reload_error.clone();
        self.last_reload = feed.last_reload;
        if self.world != feed.world {
            self.world = feed.world.clone();
        }
    }

    /// The confidence threshold the HOI view marks: the root blackboard entry `threshold`
    /// when it holds a number, else 0.5.
    pub fn threshold(&self) -> f64 {
        self.snapshot
            .as_ref()
            .and_then(|s| {
                s.blackboard
                    .iter()
                    .find(|e| e.scope.is_empty() && e.key == "threshold")
            })
            .and_then(|e| match &e.value {
                Some(Value::Double(d)) if d.is_finite() => Some(*d),
                Some(Value::Int(i)) => Some(*i as f64),
                Some(Value::Str(s)) => s.trim().parse::<f64>().ok().filter(|d| d.is_finite()),
                _ => None,
            })
            .unwrap_or(DEFAULT_THRESHOLD)
    }

    /// Simulated time now, s: the newest of the snapshot and the world events.
    pub fn now_s(&self) -> f64 {
        let snap = self.snapshot.as_ref().map(|s| s.time.as_secs_f64());
        let world = [
            self.world.robot.as_ref().map(|r| r.time),
            self.world.scene.as_ref().map(|r| r.time),
            self.world.prediction.as_ref().map(|r| r.time),
        ];
        world
            .into_iter()
            .chain(std::iter::once(snap))
            .flatten()
            .fold(0.0, f64::max)
    }

    /// The status of node `uid`.
    pub fn status(&self, uid: u32) -> Status {
        self.snapshot
            .as_ref()
            .and_then(|s| s.stats.get(uid as usize))
            .map(|s| s.status)
            .unwrap_or(Status::Idle)
    }

    /// The visible rows: uids in pre-order, children of collapsed nodes hidden, with depth.
    pub fn visible_rows(&self) -> Vec<(u32, usize)> {
        let mut rows = Vec::new();
        let Some(snap) = &self.snapshot else {
            return rows;
        };
        // Roots: nodes without a parent (normally uid 0).
        let mut stack: Vec<(u32, usize)> = snap
            .nodes
            .iter()
            .filter(|n| n.parent.is_none())
            .map(|n| (n.uid, 0))
            .rev()
            .collect();
        while let Some((uid, depth)) = stack.pop() {
            rows.push((uid, depth));
            if self.collapsed.contains(&uid) {
                continue;
            }
            if let Some(n) = snap.nodes.get(uid as usize) {
                for c in n.children.iter().rev() {
                    stack.push((*c, depth + 1));
                }
            }
        }
        rows
    }

    /// Selects the deepest running node and expands its ancestors.
    pub fn follow_running(&mut self) {
        let Some(snap) = &self.snapshot else { return };
        let deepest = snap
            .nodes
            .iter()
            .filter(|n| snap.stats.get(n.uid as usize).map(|s| s.status) == Some(Status::Running))
            .filter(|n| {
                !n.children
                    .iter()
                    .any(|c| snap.stats.get(*c as usize).map(|s| s.status) == Some(Status::Running))
            })
            .map(|n| n.uid)
            .next_back();
        if let Some(uid) = deepest {
            self.selected = uid;
            let mut p = snap.nodes.get(uid as usize).and_then(|n| n.parent);
            while let Some(x) = p {
                self.collapsed.remove(&x);
                p = snap.nodes.get(x as usize).and_then(|n| n.parent);
            }
        }
    }

    /// Moves the selection by `delta` visible rows (and stops following).
    pub fn move_selection(&mut self, delta: i64) {
        let rows = self.visible_rows();
        if rows.is_empty() {
            return;
        }
        let at = rows
            .iter()
            .position(|(u, _)| *u == self.selected)
            .unwrap_or(0) as i64;
        let to = (at + delta).clamp(0, rows.len() as i64 - 1) as usize;
        self.selected = rows[to].0;
        self.follow = false;
    }

    /// Collapses (`true`) or expands the selected node.
    pub fn set_collapsed(&mut self, collapse: bool) {
        if collapse {
            self.collapsed.insert(self.selected);
        } else {
            self.collapsed.remove(&self.selected);
        }
    }

    /// Selects the next node after the selection whose name, type or path contains the
    /// search (case-insensitive), expanding its ancestors; `false` if none matches.
    pub fn find_next(&mut self) -> bool {
        let Some(snap) = &self.snapshot else {
            return false;
        };
        let q = self.search.to_lowercase();
        if q.is_empty() {
            return false;
        }
        let n = snap.nodes.len();
        let start = self.selected as usize;
        let hit = (1..=n)
            .map(|k| (start + k) % n)
            .find(|&i| {
                let node = &snap.nodes[i];
                node.name.to_lowercase().contains(&q) || node.type_name.to_lowercase().contains(&q)
            })
            .map(|i| i as u32);
        match hit {
            Some(uid) => {
                self.selected = uid;
                self.follow = false;
                let mut p = snap.nodes.get(uid as usize).and_then(|x| x.parent);
                while let Some(x) = p {
                    self.collapsed.remove(&x);
                    p = snap.nodes.get(x as usize).and_then(|y| y.parent);
                }
                true
            }
            None => false,
        }
    }

    /// The selected node's path.
    pub fn selected_path(&self) -> Option<&str> {
        self.snapshot
            .as_ref()
            .and_then(|s| s.nodes.get(self.selected as usize))
            .map(|n| n.path.as_str())
    }
}
