//! One trial of the sweep: the pour tree at one (τ, θ) over one seeded scenario, run headless
//! on the episode's world ([`hoi_episode::SimEpisode`], assembled by
//! [`hoi_episode::EpisodeBuilder`] as `hoi-bt run` assembles it), and what the study measures
//! of it.
//!
//! A [`Recorder`] wraps the [`SimEpisode`] as the run loop's world stepper: it passes every call
//! through and, after each tick's world steps, samples what the episode's report does not
//! keep — the humans' positions (the task window's start and the human leaving), the robot's
//! TCP (home or not), the nodes that started (grabs) and the bottle's pose. When the task
//! window has closed it asks the run loop to stop, so a trial simulates no longer than its
//! window (plus the episode's safe-hold settling).
//!
//! # Activity
//!
//! The simulator logs, at 1 kHz, one activity per agent ([`hoi_sim::human::Activity`]); the
//! study counts as *active*:
//!
//! | agent | sim activity | counts as |
//! |---|---|---|
//! | human | `walking` (approach, walk_to) | active |
//! | human | `reaching` (reach, retract: the hand moving, with or without the cup) | active |
//! | human | `waiting` (holding the cup, waiting to be served) | idle |
//! | human | `idle` (standing: wait, grab and release are instants) | idle |
//! | human | `done` (the script is over) | idle |
//! | robot | `moving` (executing a motion: TCP faster than 1 cm/s) | active |
//! | robot | `idle` (holding still, gripper actions included) | idle |
//!
//! The scenarios have no drinking; a human's script ends when they walk off.
//!
//! # Task window
//!
//! Start: the first moment a human is in the scene (within [`SCENE_RADIUS_M`] of the table,
//! as the episode's camera sees them). End: when the drink was served (the `pour` node
//! started; the serve node, `pour` by default), the first moment after that the robot is home — its TCP within [`HOME_TOLERANCE_M`]
//! of where it started and slower than [`HOME_SPEED`]; when it was not, the first moment the
//! robot is home at or after the last human left the scene. A window that has not closed by
//! the scenario's `duration_s` ends there (`window_closed` false).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::Sender;
use std::time::Duration;

use bt_engine::{Registry, SimClock, Status, Tree, TreeSet, Value};
use hoi_episode::sim::SCENE_RADIUS_M;
use hoi_episode::sim::judge::node_status_is;
use hoi_episode::{
    Control, End, EpisodeBuilder, EpisodeConfig, Gate, PerceptionSpec, PourResult, RunConfig,
    ServeNodes, SimEpisode, WorldStepper,
};
use hoi_metrics::{ActivityLog, FluencyMetrics, fluency};
use hoi_perception::OracleConfig;
use hoi_robot::Robot;
use hoi_sim::human::{Activity, ActivityInterval, HumanAction};
use hoi_sim::scenario::Scenario;
use nalgebra::{Vector2, Vector3};

/// The robot is home when its TCP is this close to where it started (m).
pub const HOME_TOLERANCE_M: f64 = 0.03;
/// … and slower than this (m/s).
pub const HOME_SPEED: f64 = 0.02;
/// The bottle is back when it stands this close (horizontally, m) to where it started …
pub const BOTTLE_RETURN_TOLERANCE_M: f64 = 0.03;
/// … tilted less than this (rad), and the gripper no longer holds it.
pub const BOTTLE_RETURN_TILT_RAD: f64 = 0.2;
/// Simulated time between ticks.
pub const TICK: Duration = Duration::from_millis(20);
/// The grab the trial counts (the name in `trees/pour.xml`); the pour is the serve node.
pub const DEFAULT_GRAB_NODE: &str = "grab_bottle";

/// Which trial: a cell of the sweep and a seeded scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSpec {
    /// Anticipation horizon τ (s); the tree's `horizon`.
    pub tau_s: f64,
    /// Confidence threshold θ; the tree's `threshold`.
    pub threshold: f64,
    /// Index into the sweep's scenarios.
    pub scenario: usize,
    /// Seed of the placements and the noise.
    pub seed: u64,
}

/// Everything the trials of one sweep share.
#[derive(Debug, Clone)]
pub struct TrialSetup {
    /// The node registry.
    pub registry: Arc<Registry>,
    /// The parsed tree file.
    pub tree: TreeSet,
    /// The scenarios, already with the liquid on or off.
    pub scenarios: Vec<Scenario>,
    /// The perception source.
    pub perception: PerceptionSpec,
    /// Every horizon the perception source must predict.
    pub horizons_s: Vec<f64>,
    /// Where the skills are.
    pub skills: PathBuf,
    /// Whether the bottle holds liquid (pour success is judged only then).
    pub liquid: bool,
    /// The node names the judge watches (`--serve-node`).
    pub serve_nodes: ServeNodes,
    /// The node whose starts count as grabs.
    pub grab_node: String,
}

/// What one trial measured.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    /// Which trial.
    pub spec: TrialSpec,
    /// The scenario's name.
    pub scenario: String,
    /// The robot started to pour after a human took the cup.
    pub served: bool,
    /// Human takes the cup → the pour starts (s), when served.
    pub serving_time_s: Option<f64>,
    /// The fluency metrics over the task window (none when no human ever entered the scene).
    pub fluency: Option<FluencyMetrics>,
    /// The task window (s), when a human entered the scene.
    pub task: Option<[f64; 2]>,
    /// Whether the window closed before the scenario's time ran out.
    pub window_closed: bool,
    /// The pour landed in the cup (liquid on and poured only).
    pub pour_success: Option<bool>,
    /// Times the robot started to grab the bottle.
    pub grabs: u32,
    /// The bottle stands where it started and is released at the end (when it was grabbed).
    pub bottle_returned: Option<bool>,
    /// Grabs in a trial where no human ever took the cup.
    pub unneeded_grabs: u32,
    /// Whether a human took the cup.
    pub human_took_cup: bool,
    /// Simulated seconds the trial ran.
    pub sim_s: f64,
    /// The pour as the episode judged it (liquid on and poured only).
    pub pour: Option<PourResult>,
}

/// A scenario for the sweep: with `liquid` off the bottle is empty and each `wait_until_filled`
/// becomes a wait of its timeout (an empty cup never fills: the human holds it until then).
pub fn prepare_scenario(mut scenario: Scenario, liquid: bool) -> Scenario {
    if liquid {
        return scenario;
    }
    for o in &mut scenario.objects {
        o.liquid = 0;
    }
    for h in &mut scenario.humans {
        for a in &mut h.script {
            if let HumanAction::WaitUntilFilled { timeout_s, .. } = a {
                *a = HumanAction::Wait {
                    seconds: *timeout_s,
                };
            }
        }
    }
    scenario
}

/// Whether an activity of the simulator counts as active (the module's table).
pub fn is_active(activity: Activity) -> bool {
    match activity {
        Activity::Walking | Activity::Reaching | Activity::Moving => true,
        Activity::Idle | Activity::Waiting | Activity::Done => false,
    }
}

fn active_intervals(intervals: &[ActivityInterval]) -> Vec<[f64; 2]> {
    intervals
        .iter()
        .filter(|i| is_active(i.activity))
        .map(|i| [i.start_s, i.end_s])
        .collect()
}

/// The world stepper of a trial: the episode, watched (see the module documentation).
struct Recorder {
    episode: SimEpisode,
    serve_node: String,
    grab_node: String,
    controls: Sender<Control>,
    centre: Vector2<f64>,
    home: Option<Vector3<f64>>,
    bottle: Option<(String, Vector3<f64>)>,
    entered_s: Option<f64>,
    left_s: Option<f64>,
    pour_starts_s: Vec<f64>,
    grab_starts_s: Vec<f64>,
    pour_running: bool,
    grab_running: bool,
    closed_s: Option<f64>,
    quit_sent: bool,
}

impl Recorder {
    fn new(
        episode: SimEpisode,
        controls: Sender<Control>,
        bottle: Option<String>,
        setup: &TrialSetup,
    ) -> Self {
        let c = episode.table_centre();
        let (home, bottle) = {
            let w = episode.world();
            let home = w.state().tcp.position;
            let bottle = bottle.and_then(|b| w.object_pose(&b).map(|p| (b, p.position)));
            (home, bottle)
        };
        Recorder {
            episode,
            serve_node: setup.serve_nodes.serve.clone(),
            grab_node: setup.grab_node.clone(),
            controls,
            centre: Vector2::new(c[0], c[1]),
            home: Some(home),
            bottle,
            entered_s: None,
            left_s: None,
            pour_starts_s: Vec::new(),
            grab_starts_s: Vec::new(),
            pour_running: false,
            grab_running: false,
            closed_s: None,
            quit_sent: false,
        }
    }

    /// Node starts of the tick just made.
    fn watch_nodes(&mut self, tree: &Tree, now_s: f64) {
        let running = |name: &str| node_status_is(tree, name, Status::Running, false);
        let pour = running(&self.serve_node);
        if pour && !self.pour_running {
            self.pour_starts_s.push(now_s);
        }
        self.pour_running = pour;
        let grab = running(&self.grab_node);
        if grab && !self.grab_running {
            self.grab_starts_s.push(now_s);
        }
        self.grab_running = grab;
    }

    /// Samples the world after its steps: the humans in the scene, the robot home (at the
    /// tree's end, `settling`: the last motion may still be converging, so only its position
    /// counts).
    fn sample(&mut self, settling: bool) {
        if self.closed_s.is_some() {
            return;
        }
        let w = self.episode.world();
        let t = w.time_s();
        let in_scene = w
            .humans()
            .iter()
            .any(|h| (h.position - self.centre).norm() <= SCENE_RADIUS_M);
        let state = w.state();
        drop(w);
        if in_scene {
            self.entered_s.get_or_insert(t);
            self.left_s = None;
        } else if self.entered_s.is_some() && self.left_s.is_none() {
            self.left_s = Some(t);
        }
        let home = self.home.is_some_and(|h| {
            (state.tcp.position - h).norm() <= HOME_TOLERANCE_M
                && (settling || state.tcp_twist.fixed_rows::<3>(0).norm() <= HOME_SPEED)
        });
        let served = self.pour_starts_s.last().is_some_and(|p| *p < t);
        if home && (served || self.left_s.is_some()) {
            self.closed_s = Some(t);
        }
    }
}

impl WorldStepper for Recorder {
    fn before_tick(&mut self, tree: &mut Tree) -> Gate {
        self.episode.before_tick(tree)
    }

    fn advance(&mut self, tree: &mut Tree, clock: &SimClock, dt: Duration) {
        self.watch_nodes(tree, clock.now_duration().as_secs_f64());
        self.episode.advance(tree, clock, dt);
        self.sample(false);
        if self.closed_s.is_some() && !self.quit_sent {
            self.quit_sent = true;
            // The loop reads it before the next tick; a closed channel only means it ended.
            let _ = self.controls.send(Control::Quit);
        }
    }

    fn on_end(&mut self, tree: &mut Tree, clock: &SimClock, end: &End) {
        self.sample(true);
        self.episode.on_end(tree, clock, end);
    }

    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}

/// Runs one trial; `Err` says why it could not be set up.
pub fn run_trial(setup: &TrialSetup, spec: &TrialSpec) -> Result<TrialResult, String> {
    let scenario = setup
        .scenarios
        .get(spec.scenario)
        .ok_or_else(|| format!("no scenario {}", spec.scenario))?
        .clone();
    let name = scenario.name.clone();
    let duration = Duration::from_secs_f64(scenario.duration_s);
    let bottle = scenario
        .objects
        .iter()
        .find(|o| o.kind == hoi_sim::scenario::ObjectKind::LiquidBottle)
        .map(|o| o.name.clone());
    let mut config = EpisodeConfig::new(scenario);
    config.seed = spec.seed;
    config.perception = setup.perception.clone();
    config.skills = setup.skills.clone();
    config.serve_nodes = setup.serve_nodes.clone();
    config.oracle = OracleConfig {
        horizons_s: setup.horizons_s.clone(),
        ..OracleConfig::default()
    };
    let episode = SimEpisode::new(&config).map_err(|e| format!("{name}: {e}"))?;
    let mut run_loop = EpisodeBuilder::new(
        Arc::clone(&setup.registry),
        setup.tree.clone(),
        RunConfig::headless(TICK, Some(duration)),
    )
    .sim(episode, config.skills.clone())
    .entry("horizon", Value::Double(spec.tau_s))
    .entry("threshold", Value::Double(spec.threshold))
    .build_wrapped(|episode, controls| Box::new(Recorder::new(episode, controls, bottle, setup)))
    .map_err(|d| format!("the tree does not build: {d}"))?;
    // A stop signal halts the trial (the robot held); its cut-short numbers are no result.
    let subscription = crate::signals::subscribe(run_loop.controls());
    let end = run_loop.run(&mut |_, _| {});
    drop(subscription);
    if let hoi_episode::End::Signal(signal) = end {
        return Err(format!("stopped by {}", signal.name()));
    }
    let sim_s = run_loop.clock().now_duration().as_secs_f64();
    let recorder = run_loop
        .take_world()
        .and_then(|w| w.into_any().downcast::<Recorder>().ok())
        .ok_or("the trial's world stepper went missing")?;
    Ok(measure(setup, spec, name, &recorder, sim_s))
}

/// The trial's numbers from what the recorder and the episode saw.
fn measure(
    setup: &TrialSetup,
    spec: &TrialSpec,
    scenario: String,
    r: &Recorder,
    sim_s: f64,
) -> TrialResult {
    let report = r.episode.report();
    let (humans, robot, bottle_back) = {
        let w = r.episode.world();
        let (humans, robot) = w.activity_intervals();
        let state = w.state();
        let bottle_back = r.bottle.as_ref().map(|(name, start)| {
            let released = state.grasped.as_deref() != Some(name.as_str());
            w.object_pose(name).is_some_and(|p| {
                let moved = Vector2::new(p.position.x - start.x, p.position.y - start.y).norm();
                let tilt = p
                    .orientation
                    .angle_to(&nalgebra::UnitQuaternion::identity());
                released && moved <= BOTTLE_RETURN_TOLERANCE_M && tilt <= BOTTLE_RETURN_TILT_RAD
            })
        });
        (humans, robot, bottle_back)
    };
    let human: Vec<[f64; 2]> = humans
        .iter()
        .flat_map(|(_, i)| active_intervals(i))
        .collect();
    let robot = active_intervals(&robot);
    let task = r
        .entered_s
        .map(|t0| [t0, r.closed_s.unwrap_or(sim_s).max(t0)]);
    let fluency = task.and_then(|task| {
        fluency(&ActivityLog {
            task,
            human: human.clone(),
            robot: robot.clone(),
        })
        .ok()
    });
    let serving_time_s = report.serving_times_s.first().copied();
    let served = serving_time_s.is_some();
    let human_took_cup = !report.hold_onsets.is_empty();
    let grabs = u32::try_from(r.grab_starts_s.len()).unwrap_or(u32::MAX);
    TrialResult {
        spec: spec.clone(),
        scenario,
        served,
        serving_time_s,
        fluency,
        task,
        window_closed: r.closed_s.is_some(),
        pour_success: (setup.liquid && !report.pour_starts_s.is_empty())
            .then_some(report.pour.success),
        grabs,
        bottle_returned: (grabs > 0).then(|| bottle_back.unwrap_or(false)),
        unneeded_grabs: if human_took_cup { 0 } else { grabs },
        human_took_cup,
        sim_s,
        pour: (setup.liquid && !report.pour_starts_s.is_empty()).then(|| report.pour.clone()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn activity_table() {
        for (a, active) in [
            (Activity::Walking, true),
            (Activity::Reaching, true),
            (Activity::Moving, true),
            (Activity::Waiting, false),
            (Activity::Idle, false),
            (Activity::Done, false),
        ] {
            assert_eq!(is_active(a), active, "{a:?}");
        }
    }

    #[test]
    fn liquid_off_empties_the_bottle_and_waits_out_the_timeout() {
        let s = Scenario::builtin("approach-grab")
            .expect("built-in")
            .expect("parses");
        let off = prepare_scenario(s.clone(), false);
        assert!(off.objects.iter().all(|o| o.liquid == 0));
        let waits: Vec<&HumanAction> = off.humans[0]
            .script
            .iter()
            .filter(|a| matches!(a, HumanAction::Wait { seconds } if *seconds == 25.0))
            .collect();
        assert_eq!(waits.len(), 1);
        assert!(
            !off.humans[0]
                .script
                .iter()
                .any(|a| matches!(a, HumanAction::WaitUntilFilled { .. }))
        );
        assert_eq!(prepare_scenario(s.clone(), true).objects, s.objects);
    }
}
