//! The simulated world behind `hoi-bt run`: a [`SimWorld`] built from a scenario, a perception
//! source, the object-pose detector and the episode's bookkeeping, stepped by the run loop
//! through [`WorldStepper`].
//!
//! One simulated clock drives everything. Between two tree ticks the world is stepped at
//! 1 kHz (physics and the impedance controller), the tree's [`SimClock`] advancing with it
//! millisecond by millisecond; the perception source is stepped at its own rate
//! (`--perception-hz`, default 10 Hz) at the exact millisecond it is due, and its frame lands
//! in the [`PerceptionState`] resource. Before every tick the object poses are measured
//! (σ = 5 mm, [`NoisyPoseSource`]) and published as `{<class>#<n>_pose}` entries and as the
//! tracked objects of [`PerceptionState`], so `HoiCondition`'s `pose` output has them.
//!
//! Latency: the `sim-oracle` source observes the world as it was `latency_s` (default 0.1 s)
//! before each step (its own model); the `sim-model` source gets a camera frame
//! ([`PinholeCamera::default_view`], the view `hoi-bt sim --record` records) at every
//! perception step and scores it `model_latency_s` (default 0.1 s, `--model-latency`) later —
//! its compute latency on the simulated clock, fixed so runs stay deterministic (the wall-clock
//! time of its calls is reported beside it); `stream` and `replay` predictions carry whatever
//! delay their producer had, stamped when a step receives them.
//!
//! The `sim-oracle` needs the state at t + τ for its horizons τ > 0: it gets the world's own
//! ground-truth labels for times already simulated (a 10 ms history) and, for later times, a
//! kinematic forecast of the humans' scripts ([`hoi_sim::labels::forecast_labels`]) made at
//! each perception step. Only humans within [`SCENE_RADIUS_M`] of the table are in the scene
//! (the camera's view); a human who walked away has no pairs at all.
//!
//! Safe hold: when the tree ends (SUCCESS, FAILURE, a node error, quit, a limit) or the
//! perception source is lost, the tree is halted (each motion decelerates), and after
//! [`HALT_DECELERATION_S`] the robot's remaining arm command is stopped so it holds its pose;
//! a `log` event says why and the `robot` events say `"safety":"hold"`. A lost source resumes
//! the tree when it is back.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use bt_engine::event::LogLevel;
use bt_engine::{SimClock, Status, Tree};
use hoi_nodes::motion::HALT_DECELERATION_S;
use hoi_nodes::{PerceptionState, RobotResource, SharedRobot, SkillLibrary, write_object_poses};
use hoi_perception::model::record::Observation as ModelObservation;
use hoi_perception::model::weights::WeightsError;
use hoi_perception::sim_model::{ComputeStats, DEFAULT_WEIGHTS_PATH, SimModelSource};
use hoi_perception::wire::prediction_to_json;
use hoi_perception::{
    GroundTruth, Health, Interaction, Label, ObjectInstance, ObjectPose, OracleConfig,
    OracleSource, Perception, ReplaySource, SourceStats, StreamAddr, StreamSource, TrackId,
    TrackedObject,
};
use hoi_robot::Robot;
use hoi_sim::CylinderSpec;
use hoi_sim::camera::PinholeCamera;
use hoi_sim::labels::{HoiLabel, forecast_labels};
use hoi_sim::object_poses::{
    DEFAULT_POSE_NOISE_M, DetectedObject, NoisyPoseSource, StaticPoseAverager,
};
use hoi_sim::scenario::{ObjectKind, Scenario};
use hoi_sim::world::{SimConfig, human_track_id};
use hoi_sim::{SIM_DT, SimError, SimWorld};
use serde::Serialize;
use serde_json::{Map, Value, json};

use crate::run_loop::{End, Gate, WorldStepper};

/// Humans farther than this from the table's centre (horizontally, m) are out of the scene.
pub const SCENE_RADIUS_M: f64 = 2.5;
/// How long the ground-truth history reaches back (s).
const HISTORY_S: f64 = 10.0;
/// Period of the ground-truth history samples (ms).
const HISTORY_MS: u64 = 10;
/// Sample period of the humans' forecast (s).
const FORECAST_SAMPLE_S: f64 = 0.05;
/// Simulated time the liquid settles after the run before the pour is judged (s).
const SETTLE_S: f64 = 0.5;
/// The `sim-model`'s default latency (s): a frame's predictions are published this long
/// after the frame, as the oracle's default latency.
pub const DEFAULT_MODEL_LATENCY_S: f64 = 0.1;

/// Which perception source feeds the tree.
#[derive(Debug, Clone, PartialEq)]
pub enum PerceptionSpec {
    /// The HOI4ABOT model over the simulator's camera observations, with the weights file
    /// (`None`: [`DEFAULT_WEIGHTS_PATH`]).
    SimModel(Option<PathBuf>),
    /// The simulator's ground truth through the oracle's noise model.
    SimOracle,
    /// Newline-delimited JSON from a socket or stdin (`docs/perception-stream.md`).
    Stream(StreamAddr),
    /// A prediction log (a trace's `prediction` events, or logged stream messages).
    Replay(PathBuf),
}

impl PerceptionSpec {
    /// The default source: `sim-model` when the shipped weights ([`DEFAULT_WEIGHTS_PATH`],
    /// relative to the working directory) are present, else `sim-oracle`; the second value is
    /// the line to log about the choice.
    pub fn default_source() -> (PerceptionSpec, String) {
        if Path::new(DEFAULT_WEIGHTS_PATH).is_file() {
            (
                PerceptionSpec::SimModel(None),
                format!("perception: sim-model (weights {DEFAULT_WEIGHTS_PATH})"),
            )
        } else {
            (
                PerceptionSpec::SimOracle,
                format!(
                    "perception: no model weights at {DEFAULT_WEIGHTS_PATH}; using sim-oracle \
                     (give --perception sim-model:FILE for other weights)"
                ),
            )
        }
    }

    /// The source's kind: `sim-model`, `sim-oracle`, `stream` or `replay`.
    pub fn kind(&self) -> &'static str {
        match self {
            PerceptionSpec::SimModel(_) => "sim-model",
            PerceptionSpec::SimOracle => "sim-oracle",
            PerceptionSpec::Stream(_) => "stream",
            PerceptionSpec::Replay(_) => "replay",
        }
    }

    /// The weights file of a `sim-model` source.
    pub fn weights(&self) -> Option<PathBuf> {
        match self {
            PerceptionSpec::SimModel(p) => Some(
                p.clone()
                    .unwrap_or_else(|| PathBuf::from(DEFAULT_WEIGHTS_PATH)),
            ),
            _ => None,
        }
    }
}

impl std::str::FromStr for PerceptionSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        if t == "sim-oracle" {
            return Ok(PerceptionSpec::SimOracle);
        }
        if t == "sim-model" {
            return Ok(PerceptionSpec::SimModel(None));
        }
        if let Some(f) = t.strip_prefix("sim-model:") {
            if f.is_empty() {
                return Err("`sim-model:` needs a weights file: sim-model:FILE".into());
            }
            return Ok(PerceptionSpec::SimModel(Some(PathBuf::from(f))));
        }
        if let Some(a) = t.strip_prefix("stream:") {
            return a
                .parse::<StreamAddr>()
                .map(PerceptionSpec::Stream)
                .map_err(|e| e.to_string());
        }
        if let Some(f) = t.strip_prefix("replay:") {
            if f.is_empty() {
                return Err("`replay:` needs a file: replay:FILE".into());
            }
            return Ok(PerceptionSpec::Replay(PathBuf::from(f)));
        }
        Err(format!(
            "`{s}` is not a perception source (expected sim-model[:WEIGHTS], sim-oracle, \
             stream:ADDR or replay:FILE)"
        ))
    }
}

/// How an episode is set up.
#[derive(Debug, Clone)]
pub struct EpisodeConfig {
    /// The scene and its humans.
    pub scenario: Scenario,
    /// Seed of the placements, the oracle's noise and the pose noise.
    pub seed: u64,
    /// The perception source.
    pub perception: PerceptionSpec,
    /// Perception steps per simulated second.
    pub perception_hz: f64,
    /// `scene` events per simulated second.
    pub scene_hz: f64,
    /// The oracle's noise model (its seed is replaced by `seed`).
    pub oracle: OracleConfig,
    /// `sim-model`: how long after a camera frame its predictions are published (s): the
    /// model's compute latency on the simulated clock.
    pub model_latency_s: f64,
    /// Object-pose noise, σ per axis (m).
    pub pose_noise_m: f64,
    /// Where the skills are.
    pub skills: PathBuf,
}

impl EpisodeConfig {
    /// Defaults for `scenario`: seed 0, sim-oracle at 10 Hz, scenes at 10 Hz, σ 5 mm, `skills/`.
    pub fn new(scenario: Scenario) -> Self {
        EpisodeConfig {
            scenario,
            seed: 0,
            perception: PerceptionSpec::SimOracle,
            perception_hz: 10.0,
            scene_hz: 10.0,
            oracle: OracleConfig::default(),
            model_latency_s: DEFAULT_MODEL_LATENCY_S,
            pose_noise_m: DEFAULT_POSE_NOISE_M,
            skills: PathBuf::from("skills"),
        }
    }
}

/// The episode could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum EpisodeError {
    /// The scene could not be built.
    #[error("cannot build the scene: {0}")]
    Scene(#[from] SimError),
    /// The oracle's settings are out of range.
    #[error("{0}")]
    Oracle(#[from] hoi_perception::oracle::OracleConfigError),
    /// The replay log could not be read.
    #[error("{0}")]
    Replay(#[from] hoi_perception::replay::ReplayError),
    /// A rate is not a positive number.
    #[error("{0}")]
    Rate(String),
    /// The `sim-model` weights could not be loaded.
    #[error("{}: cannot load the model weights: {source}", path.display())]
    Weights {
        /// The weights file.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: WeightsError,
    },
    /// The model latency is not a non-negative number.
    #[error("--model-latency must be a non-negative number of seconds")]
    Latency,
}

/// The `sim-model` source with its camera: a frame is taken at every perception step and
/// handed to the model once the model latency has passed on the simulated clock.
struct CameraFeed {
    model: Arc<Mutex<SimModelSource>>,
    camera: PinholeCamera,
    /// Frames taken and not yet handed to the model, oldest first, with their times.
    pending: VecDeque<(Duration, ModelObservation)>,
    latency: Duration,
}

impl CameraFeed {
    /// Takes a frame of `world` at `now` and hands the model every frame whose latency has
    /// passed.
    fn capture(&mut self, world: &SimWorld, now: Duration) -> Result<(), String> {
        let seen = world.observe(&self.camera);
        // The simulator's and perception's observations have the same fields.
        let mut frame: ModelObservation = serde_json::to_value(&seen)
            .and_then(serde_json::from_value)
            .map_err(|e| format!("camera frame at {:.3} s: {e}", now.as_secs_f64()))?;
        frame.time_s = now.as_secs_f64();
        self.pending.push_back((now, frame));
        let mut model = lock(&self.model);
        while self
            .pending
            .front()
            .is_some_and(|(t, _)| *t + self.latency <= now)
        {
            if let Some((_, f)) = self.pending.pop_front() {
                model.observe(f, Vec::new());
            }
        }
        Ok(())
    }

    fn compute(&self) -> ComputeStats {
        lock(&self.model).compute_stats()
    }
}

/// The shared `sim-model` source as the episode's [`Perception`].
struct SharedModel(Arc<Mutex<SimModelSource>>);

impl Perception for SharedModel {
    fn name(&self) -> String {
        lock(&self.0).name()
    }

    fn step(&mut self, now: Duration) -> hoi_perception::PerceptionFrame {
        lock(&self.0).step(now)
    }

    fn health(&self, now: Duration) -> Health {
        lock(&self.0).health(now)
    }

    fn stats(&self) -> SourceStats {
        lock(&self.0).stats()
    }
}

/// Ground truth shared between the world stepper (which records it) and the oracle.
#[derive(Debug, Default)]
struct TruthLog {
    /// `(time, labels)` every [`HISTORY_MS`], oldest first.
    history: VecDeque<(Duration, Vec<Label>)>,
    /// The forecast made at `forecast_at`.
    forecast: Vec<(Duration, Vec<Label>)>,
    /// Pairs in the scene, per history sample time (the latest).
    pairs: Vec<(TrackId, ObjectInstance)>,
}

/// The oracle's view of [`TruthLog`].
#[derive(Debug, Clone)]
struct SharedTruth(Arc<Mutex<TruthLog>>);

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A poisoned lock only means a panic elsewhere while it was held; the data is plain.
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl GroundTruth for SharedTruth {
    fn labels_at(&self, t: Duration) -> Vec<Label> {
        let log = lock(&self.0);
        let recorded = log.history.back().map(|(at, _)| *at);
        if recorded.is_some_and(|r| t <= r) {
            // The last sample at or before t.
            let i = log.history.partition_point(|(at, _)| *at <= t);
            return i
                .checked_sub(1)
                .map(|i| log.history[i].1.clone())
                .unwrap_or_default();
        }
        let i = log.forecast.partition_point(|(at, _)| *at <= t);
        match i.checked_sub(1) {
            Some(i) => log.forecast[i].1.clone(),
            None => log
                .history
                .back()
                .map(|(_, l)| l.clone())
                .unwrap_or_default(),
        }
    }

    fn pairs_at(&self, _t: Duration) -> Vec<(TrackId, ObjectInstance)> {
        lock(&self.0).pairs.clone()
    }
}

fn to_label(l: &HoiLabel) -> Label {
    Label {
        human: TrackId(l.human),
        object: ObjectInstance::new(l.object_class.clone(), l.object),
        interaction: Interaction::from_name(&l.interaction),
    }
}

/// One pour judged by the robotics-notes §5 rule (as `hoi-bt skill eval` judges it).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PourResult {
    /// Balls in the bottle at the start.
    pub total: usize,
    /// Balls that left the bottle.
    pub poured: usize,
    /// Balls in the cups at the end, per cup instance.
    pub in_cups: Vec<(String, usize)>,
    /// Balls in all cups together.
    pub in_cup: usize,
    /// The bottle entered a cup's outer envelope at some tick.
    pub cup_hit: bool,
    /// Balls in all cups when the node named `tilt_back` first succeeded (the bottle upright
    /// again after pouring), if it did: what the pour delivered, before the human moved the
    /// cup.
    pub in_cup_after_pour: Option<usize>,
    /// At least 10 % of the fill left the bottle, at least 90 % of that is in the cups, no hit.
    pub success: bool,
}

/// What the episode recorded, for the summary.
#[derive(Debug, Clone, Default, Serialize)]
pub struct EpisodeReport {
    /// The scenario's name.
    pub scenario: String,
    /// The seed.
    pub seed: u64,
    /// The perception source's name.
    pub perception: String,
    /// `sim-model`: the weights file.
    pub perception_weights: Option<String>,
    /// `sim-model`: the latency its predictions are published with (simulated s).
    pub model_latency_s: Option<f64>,
    /// `sim-model`: calls of the model.
    pub model_calls: u64,
    /// `sim-model`: mean wall-clock time per call (ms; varies from run to run).
    pub model_compute_ms_mean: f64,
    /// `sim-model`: the longest call (wall-clock ms).
    pub model_compute_ms_max: f64,
    /// Every ground-truth label's onsets: `(human track, instance, predicate, s)`, at 10 ms.
    pub label_onsets: Vec<(u32, String, String, f64)>,
    /// Ground-truth moments a human's hand took an object: `(human track, instance, s)`.
    pub hold_onsets: Vec<(u32, String, f64)>,
    /// Simulated times the node named `pour` started (went RUNNING), in s.
    pub pour_starts_s: Vec<f64>,
    /// For each pour start, the time since the latest hold onset before it (s).
    pub serving_times_s: Vec<f64>,
    /// The pour, judged at the end.
    pub pour: PourResult,
    /// The source's counters.
    pub messages: u64,
    /// Malformed lines the source skipped.
    pub malformed: u64,
    /// Disconnects the source saw.
    pub disconnects: u64,
    /// Times the run held the robot because perception was lost.
    pub perception_losses: u32,
    /// Why the robot was last brought to a safe hold.
    pub safe_hold: Option<String>,
}

/// The world stepper of an episode (see the module documentation).
pub struct Episode {
    sim: Arc<Mutex<SimWorld>>,
    /// The robot the nodes command: the simulated arm, or an `App`'s driver.
    robot: SharedRobot,
    source: Box<dyn Perception>,
    /// The `sim-model`'s camera, when that is the source.
    camera: Option<CameraFeed>,
    truth: Option<Arc<Mutex<TruthLog>>>,
    horizons_max_s: f64,
    poses: NoisyPoseSource,
    /// The detector's tracker: still objects' positions averaged over their frames (as
    /// `hoi-bt skill eval` does; a single σ = 5 mm frame misses the gripper's capture range).
    tracker: StaticPoseAverager,
    detected: Vec<DetectedObject>,
    perception_period: Duration,
    next_perception: Duration,
    scene_period: Duration,
    next_scene: Duration,
    next_history: Duration,
    bottle: Option<String>,
    cups: Vec<String>,
    /// Object names in track order.
    names: Vec<String>,
    table: (f64, [f64; 3]),
    total_particles: usize,
    cup_hit: bool,
    held_by_humans: Vec<Option<usize>>,
    pour_running: bool,
    tilt_back_done: bool,
    in_cup_after_pour: Option<usize>,
    ever_fresh: bool,
    perception_lost: bool,
    /// The robot is held; `Some(t)`: the hold is applied at `t` (after the deceleration).
    hold: Option<(Option<Duration>, String)>,
    last_safety: Option<String>,
    last_labels: Vec<HoiLabel>,
    report: EpisodeReport,
}

impl std::fmt::Debug for Episode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Episode")
            .field("report", &self.report)
            .finish_non_exhaustive()
    }
}

impl Episode {
    /// Builds the world of `config.scenario` and the perception source.
    pub fn new(config: &EpisodeConfig) -> Result<Self, EpisodeError> {
        let rate = |name: &str, hz: f64| {
            if hz.is_finite() && hz > 0.0 && hz <= 1.0 / SIM_DT {
                Ok(Duration::from_millis(((1000.0 / hz).round() as u64).max(1)))
            } else {
                Err(EpisodeError::Rate(format!(
                    "{name} must be a positive rate in Hz, at most 1000"
                )))
            }
        };
        let perception_period = rate("--perception-hz", config.perception_hz)?;
        let scene_period = rate("--scene-hz", config.scene_hz)?;
        let world = SimWorld::from_scenario(
            &config.scenario,
            SimConfig {
                seed: config.seed,
                ..SimConfig::default()
            },
        )?;
        let names: Vec<String> = world.object_names().iter().map(|s| s.to_string()).collect();
        let bottle = config
            .scenario
            .objects
            .iter()
            .find(|o| o.kind == ObjectKind::LiquidBottle)
            .map(|o| o.name.clone());
        let cups = config
            .scenario
            .objects
            .iter()
            .filter(|o| o.kind == ObjectKind::Cup)
            .map(|o| o.name.clone())
            .collect();
        let total_particles = bottle
            .as_deref()
            .and_then(|b| world.particles_inside(b).ok())
            .unwrap_or(0);
        let top = config.scenario.table_top_z;
        let mut truth = None;
        let mut camera = None;
        let mut horizons_max_s: f64 = 0.0;
        let source: Box<dyn Perception> = match &config.perception {
            PerceptionSpec::SimModel(path) => {
                let latency = config.model_latency_s;
                if !(latency.is_finite() && latency >= 0.0) {
                    return Err(EpisodeError::Latency);
                }
                let path = path
                    .clone()
                    .unwrap_or_else(|| PathBuf::from(DEFAULT_WEIGHTS_PATH));
                let model = SimModelSource::from_weights(
                    &path,
                    hoi_perception::HealthThresholds::default(),
                )
                .map_err(|source| EpisodeError::Weights {
                    path: path.clone(),
                    source,
                })?;
                let model = Arc::new(Mutex::new(model));
                camera = Some(CameraFeed {
                    model: Arc::clone(&model),
                    camera: PinholeCamera::default_view(),
                    pending: VecDeque::new(),
                    latency: Duration::from_secs_f64(latency),
                });
                Box::new(SharedModel(model))
            }
            PerceptionSpec::SimOracle => {
                let log = Arc::new(Mutex::new(TruthLog::default()));
                truth = Some(Arc::clone(&log));
                let oracle = OracleConfig {
                    seed: config.seed,
                    ..config.oracle.clone()
                };
                horizons_max_s = oracle.horizons_s.iter().copied().fold(0.0, f64::max);
                Box::new(OracleSource::new(SharedTruth(log), oracle)?)
            }
            PerceptionSpec::Stream(addr) => Box::new(StreamSource::connect(
                addr.clone(),
                hoi_perception::stream::StreamConfig::default(),
            )),
            PerceptionSpec::Replay(path) => Box::new(ReplaySource::from_path(
                path,
                0.0,
                hoi_perception::HealthThresholds::default(),
            )?),
        };
        let humans = world.humans().len();
        let sim = Arc::new(Mutex::new(world));
        let episode = Episode {
            robot: sim.clone(),
            sim,
            report: EpisodeReport {
                scenario: config.scenario.name.clone(),
                seed: config.seed,
                perception: source.name(),
                perception_weights: config.perception.weights().map(|p| p.display().to_string()),
                model_latency_s: camera.as_ref().map(|c| c.latency.as_secs_f64()),
                ..EpisodeReport::default()
            },
            source,
            camera,
            truth,
            horizons_max_s,
            poses: NoisyPoseSource::new(config.seed ^ 0x5eed, config.pose_noise_m),
            tracker: StaticPoseAverager::new(crate::commands::skill_eval::TRACK_JUMP_M),
            detected: Vec::new(),
            perception_period,
            next_perception: Duration::ZERO,
            scene_period,
            next_scene: Duration::ZERO,
            next_history: Duration::ZERO,
            bottle,
            cups,
            names,
            table: (top, [0.6, 0.0, top / 2.0]),
            total_particles,
            cup_hit: false,
            held_by_humans: vec![None; humans],
            pour_running: false,
            tilt_back_done: false,
            in_cup_after_pour: None,
            ever_fresh: false,
            perception_lost: false,
            hold: None,
            last_safety: None,
            last_labels: Vec::new(),
        };
        Ok(episode)
    }

    /// The robot as the skill nodes' resource.
    pub fn robot_resource(&self) -> RobotResource {
        RobotResource::new(Arc::clone(&self.robot))
    }

    /// Replaces the perception source (an `App`'s): the oracle's ground-truth feed is dropped.
    pub fn with_perception(mut self, source: Box<dyn Perception>) -> Self {
        self.report.perception = source.name();
        self.report.perception_weights = None;
        self.report.model_latency_s = None;
        self.source = source;
        self.camera = None;
        self.truth = None;
        self.horizons_max_s = 0.0;
        self
    }

    /// Replaces the robot the nodes command (an `App`'s driver); the `robot` trace events and
    /// the safe hold then use it. The simulated scene keeps stepping.
    pub fn with_robot(mut self, robot: SharedRobot) -> Self {
        self.robot = robot;
        self
    }

    fn lock_robot(&self) -> MutexGuard<'_, dyn Robot + Send + 'static> {
        self.robot
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The resources a tree over this episode needs: the robot, the skills, perception.
    pub fn resources(&self, skills: &std::path::Path) -> bt_engine::Resources {
        let mut r = bt_engine::Resources::new();
        r.insert(self.robot_resource());
        r.insert(SkillLibrary::new(skills));
        r.insert(PerceptionState::new());
        r
    }

    /// The table's centre (m): the point [`SCENE_RADIUS_M`] is measured from.
    pub fn table_centre(&self) -> [f64; 3] {
        self.table.1
    }

    /// The world (locked).
    pub fn world(&self) -> MutexGuard<'_, SimWorld> {
        lock(&self.sim)
    }

    /// What was recorded so far, with the pour judged now.
    pub fn report(&self) -> EpisodeReport {
        let mut r = self.report.clone();
        let stats: SourceStats = self.source.stats();
        r.messages = stats.messages;
        r.malformed = stats.malformed;
        r.disconnects = stats.disconnects;
        if let Some(feed) = &self.camera {
            let c = feed.compute();
            r.model_calls = c.calls;
            r.model_compute_ms_mean = c.mean_ms();
            r.model_compute_ms_max = c.max.as_secs_f64() * 1000.0;
        }
        r.pour = self.pour_result();
        r
    }

    fn instance_of(&self, name: &str) -> String {
        let track = self.names.iter().position(|n| n == name).unwrap_or(0) + 1;
        format!("{}#{track}", hoi_sim::camera::class_of(name))
    }

    fn pour_result(&self) -> PourResult {
        let w = lock(&self.sim);
        let left = self
            .bottle
            .as_deref()
            .and_then(|b| w.particles_inside(b).ok())
            .unwrap_or(0);
        let in_cups: Vec<(String, usize)> = self
            .cups
            .iter()
            .map(|c| (self.instance_of(c), w.particles_inside(c).unwrap_or(0)))
            .collect();
        let in_cup: usize = in_cups.iter().map(|(_, n)| n).sum();
        let total = self.total_particles;
        let poured = total.saturating_sub(left);
        PourResult {
            total,
            poured,
            in_cups,
            in_cup,
            cup_hit: self.cup_hit,
            in_cup_after_pour: self.in_cup_after_pour,
            success: total > 0
                && poured as f64 >= 0.1 * total as f64
                && in_cup as f64 >= 0.9 * poured as f64
                && !self.cup_hit,
        }
    }

    /// Records the ground truth at `now`: its changes as `log` events (`ground truth: human
    /// 101 next_to cup#2 begins`), and the history the oracle reads.
    fn record_truth(&mut self, tree: &mut Tree, now: Duration) {
        let current = lock(&self.sim).labels();
        for l in current.iter().filter(|l| !self.last_labels.contains(l)) {
            let instance = format!("{}#{}", l.object_class, l.object);
            tree.log(
                LogLevel::Info,
                &format!(
                    "ground truth: human {} {} {instance} begins",
                    l.human, l.interaction
                ),
            );
            self.report.label_onsets.push((
                l.human,
                instance,
                l.interaction.clone(),
                now.as_secs_f64(),
            ));
        }
        for l in self.last_labels.iter().filter(|l| !current.contains(l)) {
            tree.log(
                LogLevel::Info,
                &format!(
                    "ground truth: human {} {} {}#{} ends",
                    l.human, l.interaction, l.object_class, l.object
                ),
            );
        }
        self.last_labels = current;
        let Some(log) = &self.truth else {
            return;
        };
        let w = lock(&self.sim);
        let labels: Vec<Label> = self.last_labels.iter().map(to_label).collect();
        let centre = nalgebra::Vector2::new(self.table.1[0], self.table.1[1]);
        let mut pairs = Vec::new();
        for h in w.humans() {
            if (h.position - centre).norm() > SCENE_RADIUS_M {
                continue;
            }
            for (i, name) in self.names.iter().enumerate() {
                pairs.push((
                    TrackId(human_track_id(h.id)),
                    ObjectInstance::new(hoi_sim::camera::class_of(name), i as u32 + 1),
                ));
            }
        }
        drop(w);
        let mut log = lock(log);
        log.history.push_back((now, labels));
        let keep = Duration::from_secs_f64(HISTORY_S);
        while log
            .history
            .front()
            .is_some_and(|(t, _)| now.saturating_sub(*t) > keep)
        {
            log.history.pop_front();
        }
        log.pairs = pairs;
    }

    /// The humans' forecast from now, for the oracle's horizons.
    fn record_forecast(&mut self, now: Duration) {
        let Some(log) = &self.truth else {
            return;
        };
        if self.horizons_max_s <= 0.0 {
            return;
        }
        let w = lock(&self.sim);
        let forecast = forecast_labels(&w, self.horizons_max_s + 0.2, FORECAST_SAMPLE_S);
        drop(w);
        let forecast = forecast
            .into_iter()
            .map(|(t, l)| {
                let at = now + Duration::from_secs_f64((t - now.as_secs_f64()).max(0.0));
                (at, l.iter().map(to_label).collect())
            })
            .collect();
        lock(log).forecast = forecast;
    }

    /// One perception step at `now`: the source's frame into `PerceptionState`, a `prediction`
    /// event into the trace.
    fn perceive(&mut self, tree: &mut Tree, now: Duration) {
        self.record_truth(tree, now);
        self.record_forecast(now);
        if let Some(feed) = &mut self.camera {
            let captured = feed.capture(&lock(&self.sim), now);
            if let Err(e) = captured {
                tree.log(LogLevel::Error, &e);
            }
        }
        let frame = self.source.step(now);
        let health = self.source.health(now);
        if health == Health::Fresh {
            self.ever_fresh = true;
        }
        let mut fields = Map::new();
        fields.insert("source".into(), json!(source_kind(&self.source.name())));
        fields.insert("health".into(), json!(health.as_str()));
        let predictions: Vec<Value> = frame
            .predictions
            .iter()
            .map(|p| {
                let mut o = prediction_to_json(p);
                o.insert("object_class".into(), json!(p.object_class));
                o.insert("time".into(), json!(p.time.as_secs_f64()));
                Value::Object(o)
            })
            .collect();
        fields.insert("predictions".into(), Value::Array(predictions));
        tree.emit_custom("prediction", &fields);
        if let Some(state) = tree.resources_mut().get_mut::<PerceptionState>() {
            state.update(frame, health);
            merge_detected(state, &self.detected, now);
        }
    }

    fn safety_text(&mut self) -> String {
        if self.hold.is_some() {
            return "hold".into();
        }
        self.last_safety.take().unwrap_or_else(|| "ok".into())
    }

    fn emit_robot(&mut self, tree: &mut Tree) {
        let safety = self.safety_text();
        let state = self.lock_robot().state();
        let p = &state.tcp;
        let command = state.active_arm_command.map(|h| {
            let uid = u32::try_from(h.owner.0).unwrap_or(u32::MAX);
            let node = tree.nodes().get(uid as usize);
            let kind = match node.map(|n| n.type_name.as_str()) {
                Some("DmpSkill") => "dmp",
                Some("ImpedanceMove") => "impedance",
                Some("Gripper") => "gripper",
                _ => "hold",
            };
            json!({
                "owner": uid,
                "node": node.map(|n| n.path.clone()),
                "kind": kind,
                "progress": Value::Null,
            })
        });
        let mut f = Map::new();
        f.insert("tcp".into(), pose_array(p));
        f.insert(
            "tcp_speed".into(),
            json!(state.tcp_twist.fixed_rows::<3>(0).norm()),
        );
        f.insert("gripper_width".into(), json!(state.gripper_width));
        f.insert(
            "grasped".into(),
            json!(state.grasped.as_deref().map(|g| self.instance_of(g))),
        );
        f.insert("command".into(), command.unwrap_or(Value::Null));
        f.insert("safety".into(), json!(safety));
        f.insert(
            "q".into(),
            json!(state.q.iter().copied().collect::<Vec<_>>()),
        );
        tree.emit_custom("robot", &f);
    }

    fn emit_scene(&mut self, tree: &mut Tree) {
        let w = lock(&self.sim);
        let objects: Vec<Value> = self
            .names
            .iter()
            .filter_map(|n| {
                let p = w.object_pose(n)?;
                Some(json!({
                    "name": self.instance_of(n),
                    "class": hoi_sim::camera::class_of(n),
                    "pose": pose_array(&p),
                }))
            })
            .collect();
        let humans: Vec<Value> = w
            .humans()
            .iter()
            .map(|h| {
                json!({
                    "id": human_track_id(h.id),
                    "position": [h.position.x, h.position.y, 0.0],
                    "heading": h.heading,
                    "hand": [h.hand.x, h.hand.y, h.hand.z],
                    "holding": h.held.and_then(|(i, _)| self.names.get(i)).map(|n| self.instance_of(n)),
                })
            })
            .collect();
        let liquid = self.bottle.as_deref().map(|b| {
            let in_bottle = w.particles_inside(b).unwrap_or(0);
            let mut in_cup = Map::new();
            let mut cups = 0;
            for c in &self.cups {
                let n = w.particles_inside(c).unwrap_or(0);
                cups += n;
                in_cup.insert(self.instance_of(c), json!(n));
            }
            json!({
                "in_bottle": in_bottle,
                "in_cup": in_cup,
                "spilled": self.total_particles.saturating_sub(in_bottle + cups),
            })
        });
        drop(w);
        let (top, centre) = self.table;
        let mut f = Map::new();
        f.insert("objects".into(), Value::Array(objects));
        f.insert("humans".into(), Value::Array(humans));
        f.insert("liquid".into(), liquid.unwrap_or(Value::Null));
        f.insert(
            "table".into(),
            json!({"center": centre, "half_extents": [0.3, 0.5, top / 2.0]}),
        );
        tree.emit_custom("scene", &f);
    }

    /// Stops the robot's active arm command so it holds its current pose.
    fn apply_hold(&mut self) {
        let mut w = self.lock_robot();
        if let Some(h) = w.state().active_arm_command {
            w.stop(h);
        }
    }

    fn start_hold(&mut self, tree: &mut Tree, now: Duration, reason: String) {
        if self.hold.is_some() {
            return;
        }
        tree.log(
            LogLevel::Warn,
            &format!("robot brought to a safe hold: {reason}"),
        );
        self.report.safe_hold = Some(reason.clone());
        let at = now + Duration::from_secs_f64(HALT_DECELERATION_S);
        self.hold = Some((Some(at), reason));
    }

    /// Steps the world one millisecond and the clock with it; perception and history as due.
    fn step_ms(&mut self, tree: &mut Tree, clock: &SimClock) {
        {
            let mut w = lock(&self.sim);
            w.step();
            for e in w.drain_safety_events() {
                self.last_safety = Some(format!("{e:?}"));
            }
            if let (Some(b), true) = (self.bottle.as_deref(), !self.cup_hit) {
                if let Some(bp) = w.object_pose(b) {
                    self.cup_hit = self.cups.iter().any(|c| {
                        w.object_pose(c)
                            .is_some_and(|cp| bottle_enters_cup(&bp, &cp))
                    });
                }
            }
            let held: Vec<Option<usize>> =
                w.humans().iter().map(|h| h.held.map(|(i, _)| i)).collect();
            for (k, now_held) in held.iter().enumerate() {
                if let (Some(i), None) = (now_held, self.held_by_humans.get(k).copied().flatten()) {
                    let human = human_track_id(w.humans()[k].id);
                    let name = self.names.get(*i).cloned().unwrap_or_default();
                    let instance = self.instance_of(&name);
                    record_hold_onset(&mut self.report, human, instance, w.time_s());
                }
            }
            self.held_by_humans = held;
        }
        clock.advance(Duration::from_millis(1));
        let now = clock.now_duration();
        if let Some((Some(at), reason)) = &self.hold {
            if now >= *at {
                let reason = reason.clone();
                self.apply_hold();
                self.hold = Some((None, reason));
            }
        }
        if now >= self.next_history {
            self.next_history = now + Duration::from_millis(HISTORY_MS);
            if now < self.next_perception {
                self.record_truth(tree, now);
            }
        }
        if now >= self.next_perception {
            self.next_perception = now + self.perception_period;
            self.perceive(tree, now);
        }
        if now >= self.next_scene {
            self.next_scene = now + self.scene_period;
            self.emit_scene(tree);
        }
    }
}

/// Records a ground-truth hold onset.
fn record_hold_onset(report: &mut EpisodeReport, human: u32, instance: String, t: f64) {
    report.hold_onsets.push((human, instance, t));
}

fn source_kind(name: &str) -> &str {
    name.split(':').next().unwrap_or(name)
}

fn pose_array(p: &hoi_robot::Pose) -> Value {
    json!([
        p.position.x,
        p.position.y,
        p.position.z,
        p.orientation.w,
        p.orientation.i,
        p.orientation.j,
        p.orientation.k
    ])
}

/// Adds the detector's poses to the tracked objects the source did not report.
fn merge_detected(state: &mut PerceptionState, detected: &[DetectedObject], now: Duration) {
    for d in detected {
        let Ok(instance) = d.instance.parse::<ObjectInstance>() else {
            continue;
        };
        let tracked = TrackedObject {
            instance: instance.clone(),
            pose: ObjectPose::new(d.pose.position, d.pose.orientation),
            time: now,
        };
        match state.objects.iter_mut().find(|o| o.instance == instance) {
            Some(o) if o.time <= now => *o = tracked,
            Some(_) => {}
            None => state.objects.push(tracked),
        }
    }
}

/// The pour's collision rule ([`hoi_sim::pour::bottle_enters_cup`]) for the shipped bottle
/// and cup.
pub fn bottle_enters_cup(bottle: &hoi_robot::Pose, cup: &hoi_robot::Pose) -> bool {
    hoi_sim::pour::bottle_enters_cup(
        bottle,
        &CylinderSpec::liquid_bottle(),
        cup,
        &CylinderSpec::cup(),
    )
}

impl WorldStepper for Episode {
    fn before_tick(&mut self, tree: &mut Tree) -> Gate {
        let now = tree.clock().now();
        let seen = {
            let w = lock(&self.sim);
            self.poses.observe(&w)
        };
        self.detected = self.tracker.update(&seen);
        let write = write_object_poses(
            tree,
            self.detected.iter().map(|d| (d.instance.as_str(), d.pose)),
        );
        if let Err(e) = write {
            tree.log(
                LogLevel::Error,
                &format!("cannot publish object poses: {e}"),
            );
        }
        if let Some(state) = tree.resources_mut().get_mut::<PerceptionState>() {
            merge_detected(state, &self.detected, now);
        }
        let health = self.source.health(now);
        if health == Health::Lost && self.ever_fresh {
            if !self.perception_lost {
                self.perception_lost = true;
                self.report.perception_losses += 1;
                if tree.root_status() == Status::Running {
                    tree.halt();
                }
                let name = self.source.name();
                self.start_hold(tree, now, format!("perception lost ({name})"));
            }
            return Gate::Skip;
        }
        if self.hold.is_some() && !self.perception_lost {
            // The tree runs again after a finished run (the inspector): it commands the robot.
            self.hold = None;
        }
        if self.perception_lost {
            self.perception_lost = false;
            self.hold = None;
            tree.log(LogLevel::Info, "perception is back; the tree runs again");
        }
        Gate::Tick
    }

    fn advance(&mut self, tree: &mut Tree, clock: &SimClock, dt: Duration) {
        // The tick just made: did the node named `pour` start?
        let now = clock.now_duration();
        let pour_running = tree
            .nodes()
            .iter()
            .zip(tree.stats())
            .any(|(n, s)| n.name == "pour" && s.status == Status::Running);
        if pour_running && !self.pour_running {
            let t = now.as_secs_f64();
            self.report.pour_starts_s.push(t);
            let onset = self
                .report
                .hold_onsets
                .iter()
                .filter(|(_, _, o)| *o <= t + 1e-9)
                .map(|(_, _, o)| *o)
                .fold(None, |a: Option<f64>, o| Some(a.map_or(o, |a| a.max(o))));
            if let Some(o) = onset {
                self.report.serving_times_s.push(t - o);
            }
        }
        self.pour_running = pour_running;
        let tilt_back_done = tree
            .nodes()
            .iter()
            .zip(tree.stats())
            .any(|(n, s)| n.name == "tilt_back" && s.last_status == Status::Success);
        if tilt_back_done && !self.tilt_back_done {
            let w = lock(&self.sim);
            self.in_cup_after_pour = Some(
                self.cups
                    .iter()
                    .map(|c| w.particles_inside(c).unwrap_or(0))
                    .sum(),
            );
        }
        self.tilt_back_done = tilt_back_done;
        let ms = dt.as_millis().max(1);
        for _ in 0..ms {
            self.step_ms(tree, clock);
        }
        self.emit_robot(tree);
    }

    fn on_end(&mut self, tree: &mut Tree, clock: &SimClock, end: &End) {
        let now = clock.now_duration();
        self.start_hold(tree, now, format!("the tree {}", end.describe()));
        let settle = HALT_DECELERATION_S + SETTLE_S;
        let ms = (settle * 1000.0).round() as u64;
        for _ in 0..ms {
            self.step_ms(tree, clock);
        }
        if let Some((Some(_), reason)) = &self.hold {
            let reason = reason.clone();
            self.apply_hold();
            self.hold = Some((None, reason));
        }
        self.emit_robot(tree);
        self.emit_scene(tree);
    }

    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}

/// Applies `particles` to the scenario's liquid containers (scaling each human's
/// `wait_until_filled` count in proportion), for quick runs with a small liquid.
pub fn with_liquid(mut scenario: Scenario, particles: usize) -> Scenario {
    let before: usize = scenario.objects.iter().map(|o| o.liquid).max().unwrap_or(0);
    for o in scenario.objects.iter_mut().filter(|o| o.liquid > 0) {
        o.liquid = particles;
    }
    if before > 0 {
        for h in &mut scenario.humans {
            for a in &mut h.script {
                if let hoi_sim::human::HumanAction::WaitUntilFilled { particles: p, .. } = a {
                    *p = (*p * particles).div_ceil(before);
                }
            }
        }
    }
    scenario
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perception_specs_parse_with_and_without_model_weights() {
        assert_eq!("sim-model".parse(), Ok(PerceptionSpec::SimModel(None)));
        assert_eq!(
            "sim-model:w/x.safetensors".parse(),
            Ok(PerceptionSpec::SimModel(Some(PathBuf::from(
                "w/x.safetensors"
            ))))
        );
        assert_eq!(" sim-oracle ".parse(), Ok(PerceptionSpec::SimOracle));
        assert!("sim-model:".parse::<PerceptionSpec>().is_err());
        let e = "model".parse::<PerceptionSpec>().unwrap_err();
        assert!(e.contains("sim-model[:WEIGHTS]"), "{e}");
        let spec = PerceptionSpec::SimModel(None);
        assert_eq!(spec.kind(), "sim-model");
        assert_eq!(spec.weights(), Some(PathBuf::from(DEFAULT_WEIGHTS_PATH)));
        assert_eq!(PerceptionSpec::SimOracle.weights(), None);
    }
}
