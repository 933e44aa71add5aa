//! The terminal inspector (`hoi-bt run TREE`): the run loop ticks the tree on its own thread;
//! this thread owns the terminal and draws snapshots and events at a fixed frame rate, and
//! steers the loop through its control channel. Breakpoints block the tree's thread in the
//! break handler until the user continues.
//!
//! While the inspector owns the terminal, `log`, `reload` and `reload_nodes` events go to a log
//! file.

pub mod panels;
pub mod replay;
pub mod state;
pub mod view;
pub mod world;

use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use bt_engine::event::NodeInfo;
use bt_engine::hooks::{BreakHandler, Resume};
use bt_engine::{Event, EventSink, Speed, Status, Tree, TreeSnapshot};
use ratatui::crossterm::event::{self, Event as TermEvent, KeyCode, KeyEventKind, KeyModifiers};

use crate::run_loop::{Control, End, LoopState, RunLoop, StopSignal};
use state::{Feed, FeedSink, InspectorState, RunView, should_record};

/// How often the inspector redraws.
pub const FRAME: Duration = Duration::from_millis(50);

/// The speeds `+` and `-` step through.
pub const SPEEDS: [Speed; 7] = [
    Speed::Factor(0.25),
    Speed::Factor(0.5),
    Speed::Factor(1.0),
    Speed::Factor(2.0),
    Speed::Factor(4.0),
    Speed::Factor(8.0),
    Speed::Max,
];

/// Why the inspector could not run.
#[derive(Debug, thiserror::Error)]
pub enum InspectorError {
    /// The terminal could not be set up or drawn to.
    #[error("the terminal failed: {0}")]
    Terminal(#[from] std::io::Error),
    /// The log file could not be created.
    #[error("cannot create the inspector's log file `{path}`: {source}")]
    LogFile {
        /// The path.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// Standard output is not a terminal.
    #[error("the inspector needs a terminal; pass --headless to run without one")]
    NotATerminal,
    /// The thread running the tree panicked.
    #[error("the thread running the tree stopped unexpectedly")]
    RunThread,
}

/// What the tree's thread publishes for the terminal's thread.
#[derive(Debug, Default)]
struct Shared {
    snapshot: Option<TreeSnapshot>,
    run: RunView,
}

/// Pauses the tree's thread at a breakpoint until the inspector sends a [`Resume`].
struct InspectorBreaks {
    shared: Arc<Mutex<Shared>>,
    resume: Receiver<Resume>,
}

impl BreakHandler for InspectorBreaks {
    fn on_break(&mut self, node: &NodeInfo, tick: u64) -> Resume {
        if let Ok(mut s) = self.shared.lock() {
            s.run.at_breakpoint = Some((node.path.clone(), tick));
        }
        let answer = self.resume.recv().unwrap_or(Resume::Continue);
        if let Ok(mut s) = self.shared.lock() {
            s.run.at_breakpoint = None;
        }
        answer
    }
}

/// Writes `log` and `reload` events to the log file as JSON lines.
struct LogFileSink {
    out: BufWriter<std::fs::File>,
}

impl EventSink for LogFileSink {
    fn event(&mut self, event: &Event<'_>) {
        if matches!(
            event,
            Event::Log { .. } | Event::Reload { .. } | Event::ReloadNodes { .. }
        ) {
            let _ = writeln!(self.out, "{}", event.to_json());
            let _ = self.out.flush();
        }
    }
    fn finish(&mut self) -> Result<(), String> {
        self.out.flush().map_err(|e| e.to_string())
    }
}

/// Whether colours are wanted (`NO_COLOR` unset or empty).
pub fn color_wanted() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
}

/// Runs `run_loop` under the inspector until the user quits; returns how the run ended and
/// the loop (for the summary).
pub fn run(mut run_loop: RunLoop, log: &Path) -> Result<(End, RunLoop), InspectorError> {
    if !std::io::stdout().is_terminal() {
        return Err(InspectorError::NotATerminal);
    }
    let file = std::fs::File::create(log).map_err(|source| InspectorError::LogFile {
        path: log.to_path_buf(),
        source,
    })?;
    let shared = Arc::new(Mutex::new(Shared::default()));
    // Opened by the tree's thread below: which ticks the feed records.
    let gate = Arc::new(AtomicBool::new(true));
    let feed = FeedSink::gated(gate.clone());
    let feed_handle = feed.feed.clone();
    let (resume_tx, resume_rx) = channel::<Resume>();
    {
        let tree = run_loop.tree_mut();
        tree.add_sink(Box::new(LogFileSink {
            out: BufWriter::new(file),
        }));
        tree.add_sink(Box::new(feed));
        tree.set_break_handler(Box::new(InspectorBreaks {
            shared: shared.clone(),
            resume: resume_rx,
        }));
    }
    let controls = run_loop.controls();
    let rejected = run_loop.rejected_reload();
    let name = run_loop
        .tree()
        .definition()
        .main_doc()
        .and_then(|d| run_loop.tree().definition().sources.get(d.file))
        .map(|f| f.name.clone())
        .unwrap_or_default();
    let mut terminal = ratatui::try_init()?;
    let publish = shared.clone();
    let spawned = std::thread::Builder::new()
        .name("hoi-bt-tree".into())
        .spawn(move || {
            let mut last = Instant::now() - FRAME;
            let mut last_state: Option<LoopState> = None;
            // Reading the wall clock after every tick costs as much as a small tree's tick, so
            // at speed it is read every `stride` ticks, the stride doubling while reads come
            // less than 1 ms apart and halving when more than 4 ms.
            let mut stride: u32 = 1;
            let mut countdown: u32 = 1;
            let mut last_check = Instant::now();
            let mut last_record: Option<Instant> = None;
            let end = run_loop.run(&mut |tree: &Tree, ls: LoopState| {
                let changed = last_state != Some(ls);
                countdown = countdown.saturating_sub(1);
                if !(changed || ls.paused || countdown == 0) {
                    return;
                }
                let now = Instant::now();
                if countdown == 0 {
                    let gap = now.saturating_duration_since(last_check);
                    if gap < Duration::from_millis(1) {
                        stride = (stride * 2).min(1024);
                    } else if gap > Duration::from_millis(4) {
                        stride = (stride / 2).max(1);
                    }
                }
                countdown = stride;
                last_check = now;
                if changed || ls.paused || should_record(last_record, now, state::RECORD_EVERY) {
                    gate.store(true, Ordering::Relaxed);
                    last_record = Some(now);
                }
                // While running, a new snapshot only once the last one was taken: one per
                // frame drawn, none built for nobody.
                let due = now.saturating_duration_since(last) >= FRAME / 2
                    && publish.lock().map_or(true, |s| s.snapshot.is_none());
                if changed || ls.paused || due {
                    last = now;
                    last_state = Some(ls);
                    let snap = tree.snapshot();
                    if let Ok(mut s) = publish.lock() {
                        s.snapshot = Some(snap);
                        s.run.paused = ls.paused;
                        s.run.speed = ls.speed;
                        s.run.finished = ls.finished;
                    }
                }
            });
            if let Ok(mut s) = publish.lock() {
                s.snapshot = Some(run_loop.tree().snapshot());
                s.run.ended = Some(end.describe());
            }
            (end, run_loop)
        });
    let runner = match spawned {
        Ok(r) => r,
        Err(e) => {
            ratatui::restore();
            return Err(InspectorError::Terminal(e));
        }
    };
    let mut ui = InspectorState::new(name, color_wanted());
    let sources = Sources {
        shared: &shared,
        feed: &feed_handle,
        rejected: rejected.as_ref(),
    };
    let result = ui_loop(&mut terminal, &mut ui, &sources, &controls, &resume_tx);
    ratatui::restore();
    // Quit whatever happened to the terminal, and let a waiting breakpoint go.
    let _ = controls.send(Control::Quit);
    let _ = resume_tx.send(Resume::Continue);
    drop(resume_tx);
    let joined = runner.join().map_err(|_| InspectorError::RunThread)?;
    result?;
    Ok(joined)
}

/// Where the terminal's thread reads the run from.
struct Sources<'a> {
    shared: &'a Arc<Mutex<Shared>>,
    feed: &'a Arc<Mutex<Feed>>,
    rejected: Option<&'a Arc<Mutex<Option<String>>>>,
}

fn ui_loop(
    terminal: &mut ratatui::DefaultTerminal,
    ui: &mut InspectorState,
    sources: &Sources<'_>,
    controls: &Sender<Control>,
    resume: &Sender<Resume>,
) -> Result<(), InspectorError> {
    let Sources {
        shared,
        feed,
        rejected,
    } = sources;
    // Drawn when something changed (a snapshot, the feed, the run's state, a key, a resize):
    // paused or finished, the inspector costs next to nothing.
    let mut dirty = true;
    loop {
        // SIGINT/SIGTERM reached the run loop (the signal thread sent it): leave the terminal.
        if crate::signals::received().is_some() {
            return Ok(());
        }
        if let Ok(mut s) = shared.lock() {
            if let Some(snap) = s.snapshot.take() {
                ui.set_snapshot(snap);
                dirty = true;
            }
            if ui.run != s.run {
                ui.run = RunView {
                    paused: s.run.paused,
                    speed: s.run.speed,
                    finished: s.run.finished,
                    at_breakpoint: s.run.at_breakpoint.clone(),
                    ended: s.run.ended.clone(),
                };
                dirty = true;
            }
        }
        if let Ok(f) = feed.lock() {
            let seen = (ui.feed_version, ui.feed_pushed);
            ui.set_feed(&f);
            dirty |= seen != (ui.feed_version, ui.feed_pushed);
        }
        // The full diagnostic (with its snippet) replaces the event's one-line form.
        if let Some(full) = rejected.and_then(|r| r.lock().ok().and_then(|g| g.clone())) {
            if ui.reload_error.is_some() && ui.reload_error.as_ref() != Some(&full) {
                ui.reload_error = Some(full);
                dirty = true;
            }
        }
        if dirty {
            terminal.draw(|frame| view::draw(frame, ui))?;
            dirty = false;
        }
        let deadline = Instant::now() + FRAME;
        while let Some(left) = deadline.checked_duration_since(Instant::now()) {
            if !event::poll(left)? {
                break;
            }
            let key = match event::read()? {
                TermEvent::Key(key) => key,
                TermEvent::Resize(..) => {
                    dirty = true;
                    continue;
                }
                _ => continue,
            };
            if key.kind != KeyEventKind::Press {
                continue;
            }
            dirty = true;
            let ctrl_c =
                key.modifiers.contains(KeyModifiers::CONTROL) && key.code == KeyCode::Char('c');
            if ctrl_c {
                // Ctrl-C stops the run as SIGINT does (exit 130), not as `q` (exit 0).
                if crate::signals::note(StopSignal::Interrupt) {
                    let _ = controls.send(Control::Signal(StopSignal::Interrupt));
                }
                return Ok(());
            }
            if handle_key(ui, key.code, controls, resume) == KeyResult::Quit {
                return Ok(());
            }
        }
    }
}

/// What a key asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyResult {
    /// Keep going.
    Continue,
    /// Leave the inspector.
    Quit,
}

/// Applies one key to the view state and the run loop.
pub fn handle_key(
    ui: &mut InspectorState,
    code: KeyCode,
    controls: &Sender<Control>,
    resume: &Sender<Resume>,
) -> KeyResult {
    if ui.search_key(code) {
        return KeyResult::Continue;
    }
    let at_break = ui.run.at_breakpoint.is_some();
    let send = |c: Control| {
        let _ = controls.send(c);
    };
    ui.message = None;
    match code {
        KeyCode::Char('q') => return KeyResult::Quit,
        KeyCode::Char('?') => ui.show_help = !ui.show_help,
        KeyCode::Esc => ui.show_help = false,
        KeyCode::Char(' ') | KeyCode::Char('p') => {
            if at_break {
                let _ = resume.send(Resume::Continue);
            } else {
                send(Control::TogglePause);
            }
        }
        KeyCode::Char('s') => {
            if at_break {
                send(Control::Pause);
                let _ = resume.send(Resume::Continue);
            } else {
                send(Control::Step);
            }
        }
        KeyCode::Char('c') if at_break => {
            let _ = resume.send(Resume::Continue);
        }
        KeyCode::Char('+') | KeyCode::Char('=') => {
            let i = speed_index(ui.run.speed);
            let next = SPEEDS[(i + 1).min(SPEEDS.len() - 1)];
            ui.run.speed = next;
            send(Control::SetSpeed(next));
        }
        KeyCode::Char('-') => {
            let i = speed_index(ui.run.speed);
            let next = SPEEDS[i.saturating_sub(1)];
            ui.run.speed = next;
            send(Control::SetSpeed(next));
        }
        KeyCode::Char('r') => {
            send(Control::ReloadNow);
            ui.message = Some("reloading the tree file".to_string());
        }
        KeyCode::Char('b') => {
            if let Some(p) = ui.selected_path().map(str::to_string) {
                send(Control::AddBreakpoint(ui.selected));
                ui.message = Some(format!("breakpoint before {p}"));
                ui.breakpoints.insert(p);
            }
        }
        KeyCode::Char('B') => {
            send(Control::ClearBreakpoints);
            ui.breakpoints.clear();
            ui.message = Some("breakpoints cleared".to_string());
        }
        KeyCode::Char('f') | KeyCode::Char('F') => {
            let status = if code == KeyCode::Char('f') {
                Status::Success
            } else {
                Status::Failure
            };
            if let Some(p) = ui.selected_path().map(str::to_string) {
                send(Control::ForceNext(ui.selected, status));
                ui.message = Some(format!("next tick of {p} forced to {status}"));
            }
        }
        // Arrows collapse/expand here; in replay they seek.
        KeyCode::Left => ui.set_collapsed(true),
        KeyCode::Right => ui.set_collapsed(false),
        other => {
            ui.view_key(other);
        }
    }
    KeyResult::Continue
}

/// The index in [`SPEEDS`] of the first speed at least `s`.
pub fn speed_index(s: Speed) -> usize {
    match s {
        Speed::Max => SPEEDS.len() - 1,
        Speed::Factor(x) => SPEEDS
            .iter()
            .position(|p| matches!(p, Speed::Factor(y) if *y >= x))
            .unwrap_or(SPEEDS.len() - 1),
    }
}

#[cfg(test)]
mod tests;
