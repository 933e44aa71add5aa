//! `hoi-bt replay TRACE`: the inspector over a recorded JSON-lines trace (the engine's
//! [`bt_engine::TraceWriter`] format). The trace is read and checked whole first — a bad line is
//! an error naming its line number — then every view is rebuilt from it: the `tree` event gives
//! the structure, `status` and `blackboard` events the tree and blackboard views, `reload`,
//! `log` and `status` the events view, and `robot`, `scene`, `prediction` the world panels.
//!
//! Playback moves between *positions*: the start (the structure and the entries written before
//! the first tick), the end of every tick (`tick_end`), and the end of the trace. Seeking to a
//! time goes to the last position at or before it; going back rebuilds from the start.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use bt_engine::event::{EntrySnapshot, NodeStats};
use bt_engine::{Event, NodeInfo, Speed, Status, TreeSnapshot};

use ratatui::crossterm::event::{self, Event as TermEvent, KeyCode, KeyEventKind, KeyModifiers};
use std::io::IsTerminal;

use super::InspectorError;
use super::state::{Feed, InspectorState};

mod trace;

pub use trace::{Record, Trace, TraceError};

/// The views' state rebuilt from records.
#[derive(Debug, Default)]
struct Rebuilt {
    tick: u64,
    time: Duration,
    nodes: Vec<NodeInfo>,
    stats: Vec<NodeStats>,
    blackboard: BTreeMap<(String, String), EntrySnapshot>,
    feed: Feed,
}

impl Rebuilt {
    fn apply(&mut self, r: &Record) {
        match r {
            Record::Tree(nodes) => {
                self.stats = vec![NodeStats::default(); nodes.len()];
                self.nodes = nodes.clone();
            }
            Record::Status {
                tick,
                time,
                uid,
                status,
                prev,
            } => {
                if let Some(s) = self.stats.get_mut(*uid as usize) {
                    s.status = *status;
                    s.changed_at = *tick;
                    if *status != Status::Idle {
                        s.last_status = *status;
                    }
                }
                if let Some(node) = self.nodes.get(*uid as usize) {
                    self.feed.record(&Event::Status {
                        tick: *tick,
                        time: *time,
                        node,
                        status: *status,
                        prev: *prev,
                    });
                }
            }
            Record::Blackboard {
                tick,
                scope,
                key,
                value,
                type_name,
                writer,
            } => {
                self.blackboard.insert(
                    (scope.clone(), key.clone()),
                    EntrySnapshot {
                        scope: scope.clone(),
                        key: key.clone(),
                        type_name: type_name.clone(),
                        value: Some(bt_engine::event::value_from_trace(value, type_name)),
                        writer: writer.clone(),
                        tick: *tick,
                    },
                );
            }
            Record::TickEnd { tick, time } => {
                self.tick = *tick;
                self.time = *time;
            }
            Record::Reload {
                tick,
                ok,
                file,
                diagnostic,
            } => self.feed.record(&Event::Reload {
                tick: *tick,
                ok: *ok,
                file,
                diagnostic: diagnostic.as_deref(),
            }),
            Record::ReloadNodes {
                tick,
                file,
                kept,
                restarted,
                halted,
            } => self.feed.record(&Event::ReloadNodes {
                tick: *tick,
                file,
                kept,
                restarted,
                halted,
            }),
            Record::Log {
                tick,
                time,
                level,
                message,
                path,
            } => self.feed.record(&Event::Log {
                tick: *tick,
                time: *time,
                level: *level,
                message,
                path: path.as_deref(),
            }),
            Record::Custom {
                kind,
                tick,
                time,
                fields,
            } => self.feed.record(&Event::Custom {
                kind,
                tick: *tick,
                time: *time,
                fields,
            }),
        }
    }

    fn snapshot(&self) -> TreeSnapshot {
        TreeSnapshot {
            tick: self.tick,
            time: self.time,
            nodes: self.nodes.clone(),
            stats: self.stats.clone(),
            blackboard: self.blackboard.values().cloned().collect(),
        }
    }
}

/// Where playback stands, as the header shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayView {
    /// Simulated time of the current position.
    pub at: Duration,
    /// The trace's length in simulated time.
    pub end: Duration,
    /// Playing (else paused).
    pub playing: bool,
}

/// Plays a [`Trace`]: the current position, play/pause, speed, seek and step.
#[derive(Debug)]
pub struct Player {
    trace: Trace,
    /// The current position (index into the trace's positions).
    position: usize,
    applied: usize,
    rebuilt: Rebuilt,
    playing: bool,
    speed: Speed,
    /// Wall-clock anchor of playback: (wall instant, simulated time there).
    anchor: Option<(Instant, Duration)>,
}

/// How many simulated seconds per wall second `max` plays at in a replay.
pub const MAX_REPLAY_FACTOR: f64 = 64.0;

impl Player {
    /// A paused player at the trace's start.
    pub fn new(trace: Trace) -> Self {
        let mut p = Player {
            trace,
            position: 0,
            applied: 0,
            rebuilt: Rebuilt::default(),
            playing: false,
            speed: Speed::Factor(1.0),
            anchor: None,
        };
        p.go_to(0);
        p
    }

    /// The trace.
    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    /// The current position's index.
    pub fn position(&self) -> usize {
        self.position
    }

    /// Simulated time at the current position.
    pub fn time(&self) -> Duration {
        self.trace
            .positions
            .get(self.position)
            .map(|p| p.1)
            .unwrap_or_default()
    }

    /// Moves to position `index` (clamped), rebuilding from the start when going back.
    pub fn go_to(&mut self, index: usize) {
        let index = index.min(self.trace.positions.len().saturating_sub(1));
        let want = self.trace.positions.get(index).map(|p| p.0).unwrap_or(0);
        if want < self.applied {
            self.rebuilt = Rebuilt::default();
            self.applied = 0;
        }
        for r in &self.trace.records[self.applied..want] {
            self.rebuilt.apply(r);
        }
        self.applied = want;
        self.position = index;
        self.anchor = None;
    }

    /// Seeks to the last position at or before `t`.
    pub fn seek(&mut self, t: Duration) {
        let i = self.trace.position_at(t);
        self.go_to(i);
    }

    /// Seeks by `delta_s` simulated seconds (negative: back).
    pub fn seek_by(&mut self, delta_s: f64) {
        let t = (self.time().as_secs_f64() + delta_s).max(0.0);
        if delta_s > 0.0 {
            // Forward by at least one position.
            let i = self.trace.position_at(Duration::from_secs_f64(t));
            self.go_to(i.max(self.position + 1));
        } else {
            self.seek(Duration::from_secs_f64(t));
        }
    }

    /// One tick forward (`+1`) or back (`-1`); pauses.
    pub fn step(&mut self, forward: bool) {
        self.playing = false;
        if forward {
            self.go_to(self.position + 1);
        } else {
            self.go_to(self.position.saturating_sub(1));
        }
    }

    /// Play or pause; playing at the end starts again from the start.
    pub fn toggle(&mut self) {
        self.playing = !self.playing;
        if self.playing && self.position + 1 >= self.trace.positions.len() {
            self.go_to(0);
        }
        self.anchor = None;
    }

    /// Whether it is playing.
    pub fn playing(&self) -> bool {
        self.playing
    }

    /// The playback speed.
    pub fn speed(&self) -> Speed {
        self.speed
    }

    /// Sets the playback speed.
    pub fn set_speed(&mut self, s: Speed) {
        self.speed = s;
        self.anchor = None;
    }

    /// Advances playback to wall time `now` (call once a frame); stops at the end.
    pub fn advance(&mut self, now: Instant) {
        if !self.playing {
            return;
        }
        let (wall, sim) = *self.anchor.get_or_insert((now, self.time()));
        let factor = match self.speed {
            Speed::Max => MAX_REPLAY_FACTOR,
            Speed::Factor(f) => f,
        };
        let target = sim + now.saturating_duration_since(wall).mul_f64(factor.max(0.0));
        let i = self.trace.position_at(target).max(self.position);
        if i != self.position {
            let anchor = self.anchor;
            self.go_to(i);
            self.anchor = anchor;
        }
        if self.position + 1 >= self.trace.positions.len() {
            self.playing = false;
            self.anchor = None;
        }
    }

    /// Puts the current position into `ui` (snapshot, feed, world, header).
    pub fn show(&self, ui: &mut InspectorState) {
        ui.set_snapshot(self.rebuilt.snapshot());
        ui.set_feed(&self.rebuilt.feed);
        ui.run.paused = !self.playing;
        ui.run.speed = self.speed;
        ui.tick_counts = false;
        ui.replay = Some(ReplayView {
            at: self.time(),
            end: self.trace.duration(),
            playing: self.playing,
        });
    }
}

/// Applies one key in a replay; `true` to quit. Keys: see [`super::view::REPLAY_KEYS`].
pub fn handle_key(player: &mut Player, ui: &mut InspectorState, code: KeyCode) -> bool {
    if ui.search_key(code) {
        return false;
    }
    ui.message = None;
    match code {
        KeyCode::Char('q') => return true,
        KeyCode::Char('?') => ui.show_help = !ui.show_help,
        KeyCode::Esc => ui.show_help = false,
        KeyCode::Char(' ') | KeyCode::Char('p') => player.toggle(),
        KeyCode::Char('s') => player.step(true),
        KeyCode::Char('S') => player.step(false),
        KeyCode::Right => player.seek_by(1.0),
        KeyCode::Left => player.seek_by(-1.0),
        KeyCode::PageDown => player.seek_by(10.0),
        KeyCode::PageUp => player.seek_by(-10.0),
        KeyCode::Home => player.go_to(0),
        KeyCode::End => player.go_to(usize::MAX),
        KeyCode::Char('+') | KeyCode::Char('=') => {
            let i = super::speed_index(player.speed());
            player.set_speed(super::SPEEDS[(i + 1).min(super::SPEEDS.len() - 1)]);
        }
        KeyCode::Char('-') => {
            let i = super::speed_index(player.speed());
            player.set_speed(super::SPEEDS[i.saturating_sub(1)]);
        }
        other => {
            ui.view_key(other);
        }
    }
    false
}

/// Opens the inspector over `player` in the terminal until `q`, Ctrl-C (noted as SIGINT) or a
/// stop signal ([`crate::signals::received`]).
pub fn run_terminal(mut player: Player, name: &str) -> Result<(), InspectorError> {
    if !std::io::stdout().is_terminal() {
        return Err(InspectorError::NotATerminal);
    }
    let mut terminal = ratatui::try_init()?;
    let mut ui = InspectorState::new(name, super::color_wanted());
    let result = (|| -> Result<(), InspectorError> {
        loop {
            // SIGINT/SIGTERM (the command listens): leave the terminal.
            if crate::signals::received().is_some() {
                return Ok(());
            }
            player.advance(Instant::now());
            player.show(&mut ui);
            terminal.draw(|frame| super::view::draw(frame, &ui))?;
            let deadline = Instant::now() + super::FRAME;
            while let Some(left) = deadline.checked_duration_since(Instant::now()) {
                if !event::poll(left)? {
                    break;
                }
                if let TermEvent::Key(key) = event::read()? {
                    if key.kind != KeyEventKind::Press {
                        continue;
                    }
                    let ctrl_c = key.modifiers.contains(KeyModifiers::CONTROL)
                        && key.code == KeyCode::Char('c');
                    if ctrl_c {
                        // Ctrl-C leaves as SIGINT does (exit 130), not as `q` (exit 0).
                        crate::signals::note(hoi_episode::run_loop::StopSignal::Interrupt);
                        return Ok(());
                    }
                    if handle_key(&mut player, &mut ui, key.code) {
                        return Ok(());
                    }
                    player.show(&mut ui);
                }
            }
        }
    })();
    ratatui::restore();
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRACE: &str = r#"{"event":"tree","nodes":[{"uid":1,"path":"Main/Sequence[0]","type":"Sequence","name":"job","parent":null,"kind":"Control"},{"uid":2,"path":"Main/job/work","type":"TestAction","name":"work","parent":1,"kind":"Action"}]}
{"event":"blackboard","tick":0,"time_s":0.0,"key":"threshold","value":0.6,"type":"double","writer":null}
{"event":"status","tick":1,"time_s":0.0,"uid":1,"path":"Main/job","type":"Sequence","name":"job","status":"RUNNING","prev":"IDLE"}
{"event":"status","tick":1,"time_s":0.0,"uid":2,"path":"Main/job/work","type":"TestAction","name":"work","status":"RUNNING","prev":"IDLE"}
{"event":"tick_end","tick":1,"time_s":0.0,"status":"RUNNING"}

{"event":"robot","tick":2,"time_s":0.02,"tcp":[0.4,0,0.3,1,0,0,0],"gripper_width":0.08,"grasped":null,"command":null,"safety":"ok","q":[]}
{"event":"tick_end","tick":2,"time_s":0.02,"status":"RUNNING"}
{"event":"status","tick":3,"time_s":0.04,"uid":2,"path":"Main/job/work","type":"TestAction","name":"work","status":"SUCCESS","prev":"RUNNING"}
{"event":"status","tick":3,"time_s":0.04,"uid":1,"path":"Main/job","type":"Sequence","name":"job","status":"SUCCESS","prev":"RUNNING"}
{"event":"tick_end","tick":3,"time_s":1.04,"status":"SUCCESS"}
"#;

    #[test]
    fn positions_are_the_start_every_tick_end_and_the_end() {
        let t = Trace::parse(TRACE).unwrap();
        assert_eq!(t.records.len(), 10);
        let times: Vec<f64> = t.positions.iter().map(|p| p.1.as_secs_f64()).collect();
        assert_eq!(times, vec![0.0, 0.0, 0.02, 1.04]);
        assert_eq!(t.positions[0].0, 2); // tree + the entry written before tick 1
        assert_eq!(t.position_at(Duration::from_millis(500)), 2);
    }

    #[test]
    fn seeking_back_and_forth_rebuilds_the_same_views() {
        let mut p = Player::new(Trace::parse(TRACE).unwrap());
        let mut ui = InspectorState::new("t.jsonl", false);
        p.show(&mut ui);
        assert_eq!(ui.status(1), Status::Idle);
        assert_eq!(ui.threshold(), 0.6);
        p.seek(Duration::from_secs(5));
        p.show(&mut ui);
        assert_eq!(ui.status(0), Status::Success);
        assert!(ui.world.robot.is_some());
        p.step(false);
        p.show(&mut ui);
        assert_eq!(ui.status(1), Status::Running);
        assert_eq!(ui.snapshot.as_ref().map(|s| s.tick), Some(2));
        p.go_to(0);
        p.show(&mut ui);
        assert!(ui.world.robot.is_none());
        assert_eq!(ui.status(0), Status::Idle);
    }

    #[test]
    fn playing_follows_the_wall_clock_and_stops_at_the_end() {
        let mut p = Player::new(Trace::parse(TRACE).unwrap());
        let t0 = Instant::now();
        p.toggle();
        p.advance(t0);
        p.advance(t0 + Duration::from_millis(30));
        assert_eq!(p.position(), 2);
        p.advance(t0 + Duration::from_secs(2));
        assert_eq!(p.position(), 3);
        assert!(!p.playing());
    }

    #[test]
    fn bad_lines_name_their_line_number() {
        let cases = [
            ("{\"event\":\"tree\",\"nodes\":[]}\nnot json", 2, "not JSON"),
            ("[1,2]", 1, "not a JSON object"),
            ("{\"tick\":1}", 1, "no `event`"),
            (
                "{\"event\":\"status\",\"tick\":1,\"uid\":0,\"status\":\"RUNNING\"}",
                1,
                "before the `tree`",
            ),
            (
                "{\"event\":\"tree\",\"nodes\":[{\"uid\":1,\"path\":\"M/a\",\"type\":\"A\",\"parent\":null}]}\n\n{\"event\":\"status\",\"tick\":1,\"uid\":4,\"status\":\"RUNNING\"}",
                3,
                "the tree has 1 nodes",
            ),
            (
                "{\"event\":\"tree\",\"nodes\":[{\"uid\":1,\"path\":\"M/a\",\"type\":\"A\",\"parent\":null}]}\n{\"event\":\"status\",\"tick\":1,\"uid\":1,\"status\":\"RUNING\"}",
                2,
                "not a node status",
            ),
            (
                "{\"event\":\"tick_end\",\"tick\":-1}",
                1,
                "non-negative integer",
            ),
            (
                "{\"event\":\"tree\",\"nodes\":[{\"uid\":1,\"path\":\"M/a\",\"type\":\"A\",\"parent\":3}]}",
                1,
                "not before it",
            ),
            ("", 1, "no `tree` event"),
        ];
        for (text, line, what) in cases {
            let e = Trace::parse(text).unwrap_err();
            assert_eq!(e.line, line, "{text}: {e}");
            assert!(e.to_string().contains(what), "{text}: {e}");
        }
    }
}
