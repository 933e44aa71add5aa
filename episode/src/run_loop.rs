//! The run loop shared by every episode (`hoi-bt run --headless`, the inspector, `experiment`,
//! `skill eval`): one simulated clock,
//! ticks paced against the wall clock by a [`Speed`], tick and time limits, hot reloads, and a
//! control channel (pause/resume, step one tick, change speed, reload now, quit).
//!
//! The loop owns the [`Tree`]. Whatever ends the run, the tree is halted safely before
//! [`RunLoop::run`] returns, so nothing is left running.
//!
//! With a [`WorldStepper`] (`hoi-bt run` over the simulator) the loop calls it before every
//! tick (collect object poses and predictions; it may skip the tick while perception is
//! lost) and after every tick (step the world at 1 kHz by one tick period, advancing the
//! clock with it), and once at the end (bring the robot to a safe hold).

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, TryRecvError, channel};
use std::time::{Duration, Instant};

use bt_engine::event::LogLevel;
use bt_engine::hooks::{HookAction, HookId, NodeSelector};
use bt_engine::{SimClock, Speed, Status, TickMode, Tree};

use crate::reload::{ReloadOutcome, Reloader};

/// The line the loop logs when it halts a tree that was still running at the end of the run.
pub const RUN_ENDED_LOG: &str = "run ended; halting the tree";

/// A signal that stops a run: the tree is halted, the robot decelerates and is held, the trace
/// and the summary are flushed, and the process exits 130 (SIGINT) or 143 (SIGTERM).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopSignal {
    /// SIGINT (Ctrl-C, in a terminal or in the inspector).
    Interrupt,
    /// SIGTERM.
    Terminate,
}

impl StopSignal {
    /// The signal's name, as the log and stderr say it (`SIGINT`).
    pub fn name(self) -> &'static str {
        match self {
            StopSignal::Interrupt => "SIGINT",
            StopSignal::Terminate => "SIGTERM",
        }
    }

    /// The exit status after it: 128 + the signal's number, as shells report it.
    pub fn exit_code(self) -> u8 {
        match self {
            StopSignal::Interrupt => 130,
            StopSignal::Terminate => 143,
        }
    }
}

/// Set by a second stop signal while the first one's deceleration runs: the world ends its
/// settling at once (holding the robot where it is) so the process can flush and exit.
static HURRY: AtomicBool = AtomicBool::new(false);

/// Asks every running world to end its post-halt settling now (a second stop signal).
pub fn request_hurry() {
    HURRY.store(true, Ordering::SeqCst);
}

/// Whether a second stop signal asked the settling to end now.
pub fn hurry_requested() -> bool {
    HURRY.load(Ordering::SeqCst)
}

/// A request to the run loop, sent over its control channel.
#[derive(Debug, Clone, PartialEq)]
pub enum Control {
    /// Stop ticking until [`Control::Resume`].
    Pause,
    /// Tick again at the current speed.
    Resume,
    /// Pause if running, resume if paused.
    TogglePause,
    /// Tick exactly once, then stay paused.
    Step,
    /// Pace simulated time at this speed from now on.
    SetSpeed(Speed),
    /// Re-load the tree file now (as if it had been saved).
    ReloadNow,
    /// One of the watched files changed on disk (sent by the file watcher).
    FilesChanged,
    /// Pause before this node's next tick (a breakpoint hook).
    AddBreakpoint(u32),
    /// Remove every breakpoint installed through [`Control::AddBreakpoint`].
    ClearBreakpoints,
    /// Make this node's next tick return this status instead of ticking it (logged).
    ForceNext(u32, Status),
    /// Stop: halt the tree safely and return [`End::Quit`].
    Quit,
    /// A stop signal arrived: halt the tree safely and return [`End::Signal`].
    Signal(StopSignal),
    /// An output the run must keep (the trace) can no longer be written: halt the tree
    /// safely and return [`End::OutputLost`].
    OutputLost(String),
}

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// The root returned SUCCESS or FAILURE.
    Finished(Status),
    /// `--ticks` was reached.
    TickLimit,
    /// `--seconds` of simulated time passed.
    TimeLimit,
    /// A node error stopped the tick.
    NodeError(String),
    /// The user quit (or the control channel closed).
    Quit,
    /// A stop signal (SIGINT, SIGTERM) stopped the run.
    Signal(StopSignal),
    /// The trace could not be written (exit 2: the run's record is lost).
    OutputLost(String),
}

impl End {
    /// `run`'s exit status: 0 for SUCCESS, a limit or quit; 1 for FAILURE or a node error; 2
    /// when the trace was lost; 130/143 after SIGINT/SIGTERM.
    pub fn exit_code(&self) -> u8 {
        match self {
            End::Finished(Status::Success) | End::TickLimit | End::TimeLimit | End::Quit => 0,
            End::Finished(_) | End::NodeError(_) => 1,
            End::OutputLost(_) => 2,
            End::Signal(s) => s.exit_code(),
        }
    }

    /// A phrase for the run's summary line (`returned SUCCESS`, `reached the tick limit`).
    pub fn describe(&self) -> String {
        match self {
            End::Finished(s) => format!("returned {s}"),
            End::TickLimit => "reached the tick limit".to_string(),
            End::TimeLimit => "reached the time limit".to_string(),
            End::NodeError(e) => format!("stopped on a node error: {e}"),
            End::Quit => "was quit by the user".to_string(),
            End::Signal(s) => format!("was stopped by {}", s.name()),
            End::OutputLost(e) => format!("was stopped: {e}"),
        }
    }
}

/// Whether the tree ticks now (a [`WorldStepper`]'s answer before each tick).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gate {
    /// Tick the tree.
    Tick,
    /// Do not tick (e.g. the robot is held while perception is lost); time still passes.
    Skip,
}

/// A world the loop steps between ticks (the simulator behind `hoi-bt run`): it owns the
/// passing of simulated time when present, advancing the loop's clock with its own steps.
pub trait WorldStepper: Send {
    /// Before each tick: collect what the tree reads (object poses, perception) and say
    /// whether the tree ticks.
    fn before_tick(&mut self, tree: &mut Tree) -> Gate;
    /// After each tick (or skipped tick): step the world by `dt`, advancing `clock` with it.
    fn advance(&mut self, tree: &mut Tree, clock: &SimClock, dt: Duration);
    /// Once the run ended (the tree already halted), or the root completed while the
    /// inspector waits: bring the robot to a safe hold. A later tick (the inspector runs the
    /// tree again) lets the tree command the robot again.
    fn on_end(&mut self, tree: &mut Tree, clock: &SimClock, end: &End);
    /// The stepper as `Any`, to read its concrete state after the run.
    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any>;
}

/// How the loop runs.
#[derive(Debug, Clone)]
pub struct RunConfig {
    /// Simulated time between ticks.
    pub tick: Duration,
    /// Pacing against the wall clock.
    pub speed: Speed,
    /// Stop after this many ticks.
    pub max_ticks: Option<u64>,
    /// Stop after this much simulated time.
    pub max_time: Option<Duration>,
    /// Start paused (the inspector may want to look first).
    pub start_paused: bool,
    /// Keep running when the root completes (the inspector shows the result and waits for
    /// `q`); headless runs stop.
    pub stay_after_finish: bool,
    /// How each tick runs the tree: [`TickMode::Once`] (`run`, `experiment`) or
    /// [`TickMode::ExactlyOnce`] (`skill eval`).
    pub tick_mode: TickMode,
}

impl RunConfig {
    /// Headless at full speed, ticking every `tick`, stopping after `max_time` when given.
    pub fn headless(tick: Duration, max_time: Option<Duration>) -> Self {
        RunConfig {
            tick,
            speed: Speed::Max,
            max_ticks: None,
            max_time,
            start_paused: false,
            stay_after_finish: false,
            tick_mode: TickMode::Once,
        }
    }
}

/// What the loop tells its observer after every tick and every control it handled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopState {
    /// Whether ticking is paused.
    pub paused: bool,
    /// The current speed.
    pub speed: Speed,
    /// The root's last result, once it completed (with `stay_after_finish`).
    pub finished: Option<Status>,
}

/// The run loop: a tree, its simulated clock, and the channel that steers it.
pub struct RunLoop {
    tree: Tree,
    clock: SimClock,
    config: RunConfig,
    reloader: Option<Reloader>,
    controls: Receiver<Control>,
    sender: Sender<Control>,
    breakpoints: Vec<HookId>,
    world: Option<Box<dyn WorldStepper>>,
    after_tick: Vec<AfterTick>,
}

impl std::fmt::Debug for RunLoop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunLoop")
            .field("tree", &self.tree)
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

/// A callback after every tick, with the tree (a transport publishing statuses, say).
pub type AfterTick = Box<dyn FnMut(&mut Tree) + Send>;

/// Anchors simulated time to the wall clock; re-anchored on pause, resume and speed changes.
struct Pacer {
    speed: Speed,
    wall: Instant,
    sim: Duration,
}

impl Pacer {
    fn new(speed: Speed, sim: Duration) -> Self {
        Pacer {
            speed,
            wall: Instant::now(),
            sim,
        }
    }

    fn reanchor(&mut self, sim: Duration) {
        self.wall = Instant::now();
        self.sim = sim;
    }

    /// When the tick at simulated time `sim` is due, `None` for as soon as possible.
    fn due(&self, sim: Duration) -> Option<Instant> {
        self.speed
            .wall_time_for(sim.saturating_sub(self.sim))
            .map(|w| self.wall + w)
    }
}

impl RunLoop {
    /// A loop over `tree`, whose clock must be `clock`.
    pub fn new(tree: Tree, clock: SimClock, config: RunConfig) -> Self {
        let (sender, controls) = channel();
        RunLoop {
            tree,
            clock,
            config,
            reloader: None,
            controls,
            sender,
            breakpoints: Vec::new(),
            world: None,
            after_tick: Vec::new(),
        }
    }

    /// Steps `world` between ticks: it collects the tree's inputs before each tick and owns
    /// the passing of simulated time (see [`WorldStepper`]).
    /// Calls `f` after every tick (and the world's step after it), with the tree: how a
    /// transport beside the loop (the Groot2 server) publishes the tree's state and applies
    /// what it was asked.
    pub fn with_after_tick(mut self, f: impl FnMut(&mut Tree) + Send + 'static) -> Self {
        self.after_tick.push(Box::new(f));
        self
    }

    pub fn with_world(mut self, world: Box<dyn WorldStepper>) -> Self {
        self.world = Some(world);
        self
    }

    /// The world stepper, if any.
    pub fn world(&self) -> Option<&dyn WorldStepper> {
        self.world.as_deref()
    }

    /// Takes the world stepper out (after the run, to read its report).
    pub fn take_world(&mut self) -> Option<Box<dyn WorldStepper>> {
        self.world.take()
    }

    /// Re-loads from `file` on [`Control::ReloadNow`] and, with `watch`, whenever the file or
    /// one of its includes is saved.
    pub fn with_reload(
        mut self,
        file: PathBuf,
        watch: bool,
    ) -> Result<Self, crate::reload::ReloadError> {
        let mut reloader = Reloader::new(file);
        if watch {
            reloader.watch(self.sender.clone(), self.tree.definition())?;
        }
        self.reloader = Some(reloader);
        Ok(self)
    }

    /// The last rejected reload's full diagnostic (see [`Reloader::rejected`]), when the
    /// loop reloads at all.
    pub fn rejected_reload(&self) -> Option<std::sync::Arc<std::sync::Mutex<Option<String>>>> {
        self.reloader.as_ref().map(Reloader::rejected)
    }

    /// A sender for the control channel (clone it freely).
    pub fn controls(&self) -> Sender<Control> {
        self.sender.clone()
    }

    /// The tree (before or after the run).
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// The tree, mutably (to add sinks and hooks before the run).
    pub fn tree_mut(&mut self) -> &mut Tree {
        &mut self.tree
    }

    /// The simulated clock.
    pub fn clock(&self) -> &SimClock {
        &self.clock
    }

    /// Runs until the tree completes, a limit is hit, or [`Control::Quit`]; then halts the
    /// tree if it is still running. `observe` sees the tree after every tick and control.
    pub fn run(&mut self, observe: &mut dyn FnMut(&Tree, LoopState)) -> End {
        let mut paused = self.config.start_paused;
        let mut finished: Option<Status> = None;
        let mut pacer = Pacer::new(self.config.speed, self.clock.now_duration());
        let mut step = false;
        let end = 'run: loop {
            // Handle every waiting control without blocking; a step gets its tick before
            // the controls after it are read.
            loop {
                if step {
                    break;
                }
                match self.controls.try_recv() {
                    Ok(c) => {
                        if let Some(end) =
                            self.handle(c, &mut paused, &mut step, &mut pacer, &mut finished)
                        {
                            break 'run end;
                        }
                        observe(&self.tree, self.state(paused, &pacer, finished));
                    }
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => break,
                }
            }
            if let Some(max) = self.config.max_ticks {
                if self.tree.tick_number() >= max {
                    break End::TickLimit;
                }
            }
            if let Some(l) = self.config.max_time {
                if self.clock.now_duration() >= l {
                    break End::TimeLimit;
                }
            }
            if (paused || finished.is_some()) && !step {
                // Wait for a control; the file watcher also sends through this channel.
                match self.controls.recv() {
                    Ok(c) => {
                        if let Some(end) =
                            self.handle(c, &mut paused, &mut step, &mut pacer, &mut finished)
                        {
                            break end;
                        }
                        observe(&self.tree, self.state(paused, &pacer, finished));
                        continue;
                    }
                    Err(_) => break End::Quit,
                }
            }
            step = false;
            let gate = match &mut self.world {
                Some(w) => w.before_tick(&mut self.tree),
                None => Gate::Tick,
            };
            if gate == Gate::Tick {
                match self.tree.tick(self.config.tick_mode) {
                    Ok(s) if s.is_completed() => {
                        if self.config.stay_after_finish {
                            finished = Some(s);
                            // The inspector waits; the robot is held meanwhile.
                            if let Some(w) = &mut self.world {
                                w.on_end(&mut self.tree, &self.clock, &End::Finished(s));
                            }
                        } else {
                            observe(&self.tree, self.state(paused, &pacer, finished));
                            break End::Finished(s);
                        }
                    }
                    Ok(_) => {}
                    Err(e) => {
                        observe(&self.tree, self.state(paused, &pacer, finished));
                        break End::NodeError(e.to_string());
                    }
                }
            }
            match &mut self.world {
                Some(w) => w.advance(&mut self.tree, &self.clock, self.config.tick),
                None => self.clock.advance(self.config.tick),
            }
            for f in &mut self.after_tick {
                f(&mut self.tree);
            }
            observe(&self.tree, self.state(paused, &pacer, finished));
            // Pace: sleep until the next tick is due, waking for controls.
            if paused || finished.is_some() {
                continue;
            }
            if let Some(due) = pacer.due(self.clock.now_duration()) {
                loop {
                    let now = Instant::now();
                    if now >= due {
                        break;
                    }
                    match self.controls.recv_timeout(due - now) {
                        Ok(c) => {
                            if let Some(end) =
                                self.handle(c, &mut paused, &mut step, &mut pacer, &mut finished)
                            {
                                break 'run end;
                            }
                            observe(&self.tree, self.state(paused, &pacer, finished));
                            if paused || pacer.speed != self.config.speed {
                                break;
                            }
                        }
                        Err(RecvTimeoutError::Timeout) => break,
                        Err(RecvTimeoutError::Disconnected) => {
                            std::thread::sleep(due.saturating_duration_since(Instant::now()));
                            break;
                        }
                    }
                }
            }
        };
        // Whatever ended the run, nothing is left running.
        if self.tree.root_status() == Status::Running {
            self.tree.log(LogLevel::Info, RUN_ENDED_LOG);
            self.tree.halt();
        }
        if let Some(w) = &mut self.world {
            w.on_end(&mut self.tree, &self.clock, &end);
        }
        observe(&self.tree, self.state(paused, &pacer, finished));
        end
    }

    fn state(&self, paused: bool, pacer: &Pacer, finished: Option<Status>) -> LoopState {
        LoopState {
            paused,
            speed: pacer.speed,
            finished,
        }
    }

    /// Applies one control; `Some(End::Quit)` to stop. After the root completed (with
    /// `stay_after_finish`), resume and step run it again.
    fn handle(
        &mut self,
        control: Control,
        paused: &mut bool,
        step: &mut bool,
        pacer: &mut Pacer,
        finished: &mut Option<Status>,
    ) -> Option<End> {
        let sim = self.clock.now_duration();
        match control {
            Control::Pause => *paused = true,
            Control::Resume => {
                *paused = false;
                *finished = None;
                pacer.reanchor(sim);
            }
            Control::TogglePause => {
                // After the root completed, pause/resume runs the tree again.
                *paused = finished.is_none() && !*paused;
                *finished = None;
                pacer.reanchor(sim);
            }
            Control::Step => {
                *paused = true;
                *step = true;
                *finished = None;
            }
            Control::SetSpeed(s) => {
                pacer.speed = s;
                self.config.speed = s;
                pacer.reanchor(sim);
            }
            Control::ReloadNow | Control::FilesChanged => {
                if let Some(r) = &mut self.reloader {
                    // On `Rejected` the old tree runs on; the `reload` event carries the
                    // diagnostic.
                    let _outcome: ReloadOutcome = r.reload(&mut self.tree);
                }
            }
            Control::AddBreakpoint(uid) => {
                let id = self
                    .tree
                    .add_hook(NodeSelector::Uid(uid), HookAction::Breakpoint);
                self.breakpoints.push(id);
                let path = self.node_path(uid);
                self.tree
                    .log(LogLevel::Warn, &format!("breakpoint set on {path}"));
            }
            Control::ClearBreakpoints => {
                for id in self.breakpoints.drain(..) {
                    self.tree.remove_hook(id);
                }
                self.tree.log(LogLevel::Info, "breakpoints cleared");
            }
            Control::ForceNext(uid, status) => {
                self.tree.add_hook(
                    NodeSelector::Uid(uid),
                    HookAction::Force { status, once: true },
                );
                let path = self.node_path(uid);
                self.tree.log(
                    LogLevel::Warn,
                    &format!("the next tick of {path} is forced to {status}"),
                );
            }
            Control::Quit => return Some(End::Quit),
            Control::Signal(s) => return Some(End::Signal(s)),
            Control::OutputLost(e) => return Some(End::OutputLost(e)),
        }
        None
    }

    fn node_path(&self, uid: u32) -> String {
        self.tree
            .nodes()
            .get(uid as usize)
            .map(|n| n.path.clone())
            .unwrap_or_else(|| format!("node {uid}"))
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use bt_engine::event::EventLog;

    use super::*;

    const TREE: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="job">
      <TestAction id="work" running="-1"/>
    </Sequence>
  </BehaviorTree>
</root>"#;

    fn run_loop(config: RunConfig) -> (RunLoop, EventLog) {
        let registry = Arc::new(bt_engine::Registry::with_builtins());
        let set = bt_engine::format::load_text("t.xml", None, TREE).unwrap();
        let clock = SimClock::new();
        let mut tree = Tree::builder(registry)
            .clock(Arc::new(clock.clone()))
            .build(set)
            .unwrap();
        let log = EventLog::default();
        tree.add_sink(Box::new(log.clone()));
        (RunLoop::new(tree, clock, config), log)
    }

    fn config() -> RunConfig {
        RunConfig {
            tick: Duration::from_millis(20),
            speed: Speed::Max,
            max_ticks: None,
            max_time: None,
            start_paused: true,
            stay_after_finish: false,
            tick_mode: TickMode::Once,
        }
    }

    #[test]
    fn steps_tick_exactly_once_and_quit_halts_safely() {
        let (mut rl, log) = run_loop(config());
        let c = rl.controls();
        for _ in 0..3 {
            c.send(Control::Step).unwrap();
        }
        c.send(Control::Quit).unwrap();
        let end = rl.run(&mut |_, _| {});
        assert_eq!(end, End::Quit);
        assert_eq!(end.exit_code(), 0);
        assert_eq!(rl.tree().tick_number(), 3);
        assert_eq!(rl.clock().now_duration(), Duration::from_millis(60));
        // Nothing is left running: the action was halted.
        assert_eq!(rl.tree().root_status(), Status::Idle);
        let events = log.snapshot();
        assert!(
            events
                .iter()
                .any(|e| e["event"] == "status" && e["status"] == "IDLE" && e["prev"] == "RUNNING")
        );
    }

    #[test]
    fn limits_end_the_run() {
        let mut cfg = config();
        cfg.start_paused = false;
        cfg.max_ticks = Some(7);
        let (mut rl, _) = run_loop(cfg.clone());
        assert_eq!(rl.run(&mut |_, _| {}), End::TickLimit);
        assert_eq!(rl.tree().tick_number(), 7);
        cfg.max_ticks = None;
        cfg.max_time = Some(Duration::from_millis(100));
        let (mut rl, _) = run_loop(cfg);
        assert_eq!(rl.run(&mut |_, _| {}), End::TimeLimit);
        assert_eq!(rl.tree().tick_number(), 5);
    }

    #[test]
    fn observer_sees_pause_and_speed_changes() {
        let (mut rl, _) = run_loop(config());
        let c = rl.controls();
        c.send(Control::SetSpeed(Speed::Factor(0.25))).unwrap();
        c.send(Control::Step).unwrap();
        c.send(Control::Quit).unwrap();
        let mut seen = Vec::new();
        rl.run(&mut |_, s| seen.push(s));
        assert!(
            seen.iter()
                .any(|s| s.speed == Speed::Factor(0.25) && s.paused)
        );
    }

    #[test]
    fn reload_now_of_a_broken_file_reports_and_keeps_running() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("t.xml");
        std::fs::write(&file, TREE.replace("TestAction", "TestActoin")).unwrap();
        let (rl, log) = run_loop(config());
        let mut rl = rl.with_reload(file, false).unwrap();
        let c = rl.controls();
        c.send(Control::Step).unwrap();
        c.send(Control::ReloadNow).unwrap();
        c.send(Control::Step).unwrap();
        c.send(Control::Quit).unwrap();
        rl.run(&mut |_, _| {});
        assert_eq!(rl.tree().tick_number(), 2);
        let events = log.snapshot();
        let reload = events.iter().find(|e| e["event"] == "reload").unwrap();
        assert_eq!(reload["ok"], false);
        assert!(
            reload["diagnostic"]
                .as_str()
                .unwrap()
                .contains("TestActoin")
        );
    }

    #[test]
    fn reload_now_of_a_valid_file_swaps_at_the_next_tick() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("t.xml");
        std::fs::write(&file, TREE.replace("name=\"job\"", "name=\"job2\"")).unwrap();
        let (rl, log) = run_loop(config());
        let mut rl = rl.with_reload(file, false).unwrap();
        let c = rl.controls();
        c.send(Control::Step).unwrap();
        c.send(Control::ReloadNow).unwrap();
        c.send(Control::Step).unwrap();
        c.send(Control::Quit).unwrap();
        rl.run(&mut |_, _| {});
        let events = log.snapshot();
        let reload = events.iter().find(|e| e["event"] == "reload").unwrap();
        assert_eq!(reload["ok"], true);
        assert_eq!(reload["tick"], 2);
        assert!(rl.tree().node_by_path("Main/job2").is_some());
    }

    #[test]
    fn a_finished_tree_waits_and_runs_again_on_step() {
        let registry = Arc::new(bt_engine::Registry::with_builtins());
        let text = TREE.replace(r#"running="-1""#, r#"running="1""#);
        let set = bt_engine::format::load_text("t.xml", None, &text).unwrap();
        let clock = SimClock::new();
        let tree = Tree::builder(registry)
            .clock(Arc::new(clock.clone()))
            .build(set)
            .unwrap();
        let mut cfg = config();
        cfg.start_paused = false;
        cfg.stay_after_finish = true;
        let mut rl = RunLoop::new(tree, clock, cfg);
        let c = rl.controls();
        let mut finished_seen = false;
        let end = rl.run(&mut |tree, s| {
            if s.finished == Some(Status::Success) && !finished_seen {
                // The loop waits here; a step runs the tree again.
                finished_seen = true;
                c.send(Control::Step).unwrap();
            } else if finished_seen && tree.tick_number() == 3 {
                c.send(Control::Quit).unwrap();
            }
        });
        assert!(finished_seen);
        assert_eq!(end, End::Quit);
        // Two ticks finish the tree; the step ran it once more.
        assert_eq!(rl.tree().tick_number(), 3);
    }

    #[test]
    fn a_forced_result_replaces_the_next_tick_and_is_logged() {
        let mut cfg = config();
        cfg.start_paused = false;
        let (mut rl, log) = run_loop(cfg);
        let uid = rl
            .tree()
            .node_by_path("Main/job/TestAction[0]")
            .map(|n| n.uid)
            .unwrap();
        let c = rl.controls();
        let mut sent = false;
        let end = rl.run(&mut |tree, _| {
            if tree.tick_number() == 2 && !sent {
                sent = true;
                c.send(Control::ForceNext(uid, Status::Failure)).unwrap();
            }
        });
        assert_eq!(end, End::Finished(Status::Failure));
        assert_eq!(end.exit_code(), 1);
        assert_eq!(rl.tree().tick_number(), 3);
        let logs: Vec<String> = log
            .snapshot()
            .iter()
            .filter(|e| e["event"] == "log")
            .map(|e| e["message"].to_string())
            .collect();
        assert!(logs.iter().any(|m| m.contains("forced")), "{logs:?}");
    }
}
