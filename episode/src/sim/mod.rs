//! The simulated world of an episode: a [`SimWorld`] built from a scenario, stepped by the run
//! loop through [`WorldStepper`]. Split by responsibility: [`perception_feed`] (the source,
//! the oracle's ground truth, the model's camera), [`object_poses`] (the pose detector),
//! [`safe_hold`], [`judge`] (the judge of a served drink) and [`report`] (the summary).
//!
//! One simulated clock drives everything. Between two tree ticks the world is stepped at
//! 1 kHz (physics and the impedance controller), the tree's [`SimClock`] advancing with it
//! millisecond by millisecond; the perception source is stepped at its own rate
//! (`--perception-hz`, default 10 Hz) at the exact millisecond it is due, and its frame lands
//! in the [`PerceptionState`] resource. Before every tick the object poses are measured
//! (σ = 5 mm, [`hoi_sim::object_poses::NoisyPoseSource`]) and published as `{<class>#<n>_pose}` entries and as the
//! tracked objects of [`PerceptionState`], so `HoiCondition`'s `pose` output has them.
//!
//! Latency: the `sim-oracle` source observes the world as it was `latency_s` (default 0.1 s)
//! before each step (its own model); the `sim-model` source gets a camera frame
//! ([`hoi_sim::camera::PinholeCamera::default_view`], the view `hoi-bt sim --record` records) at every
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

pub mod judge;
pub mod object_poses;
pub mod perception_feed;
pub mod report;
pub mod safe_hold;

use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use bt_engine::event::LogLevel;
use bt_engine::{SimClock, Status, Tree};
use hoi_nodes::motion::HALT_DECELERATION_S;
use hoi_nodes::{PerceptionState, RobotResource, SharedRobot, SkillLibrary};
use hoi_perception::{
    Health, OracleConfig, OracleSource, Perception, ReplaySource, SourceStats, StreamSource,
};
use hoi_robot::Robot;
use hoi_sim::names::SceneNames;
use hoi_sim::object_poses::DEFAULT_POSE_NOISE_M;
use hoi_sim::scenario::{ObjectKind, Scenario};
use hoi_sim::world::SimConfig;
use hoi_sim::{SIM_DT, SimError, SimWorld};

pub use judge::{PourResult, ServeJudge, ServeNodes};
pub use object_poses::{ObjectPoseFeed, TRACK_JUMP_M, pose_noise_seed};
pub use perception_feed::{PerceptionFeed, SCENE_RADIUS_M};
pub use report::{EpisodeReport, summary_lines};
pub use safe_hold::SafeHold;

use crate::perception::{DEFAULT_MODEL_LATENCY_S, PerceptionSpec};
use crate::robot_lock::lock_robot;
use crate::run_loop::{End, Gate, WorldStepper};
use crate::trace::{
    self, Liquid, RobotCommand, RobotEvent, SceneEvent, SceneHuman, SceneObject, Table, pose7,
};
use perception_feed::{CameraFeed, SceneLayout, TruthLog};

/// Simulated time the liquid settles after the run before the pour is judged (s).
pub const SETTLE_S: f64 = 0.5;

/// The `kind` of a `robot` event's command by the owning node's type, as the shipped nodes
/// name them; any other owner's command is `hold`.
pub fn default_command_kinds() -> Vec<(String, String)> {
    [
        ("DmpSkill", "dmp"),
        ("ImpedanceMove", "impedance"),
        ("Gripper", "gripper"),
    ]
    .map(|(t, k)| (t.to_string(), k.to_string()))
    .to_vec()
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
    /// The node names the judge of a served drink watches (`--serve-node`).
    pub serve_nodes: ServeNodes,
    /// The `kind` a `robot` event gives a command, by the owning node's type.
    pub command_kinds: Vec<(String, String)>,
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
            serve_nodes: ServeNodes::default(),
            command_kinds: default_command_kinds(),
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
    #[cfg(feature = "model")]
    #[error("{}: cannot load the model weights: {source}", path.display())]
    Weights {
        /// The weights file.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: hoi_perception::model::weights::WeightsError,
    },
    /// This build has no `sim-model` source.
    #[cfg(not(feature = "model"))]
    #[error("this build has no `sim-model` source (hoi-episode's `model` feature)")]
    NoModel,
    /// The model latency is not a non-negative number.
    #[error("--model-latency must be a non-negative number of seconds")]
    Latency,
}

/// The world stepper of an episode over the simulator (see the module documentation).
pub struct SimEpisode {
    sim: Arc<Mutex<SimWorld>>,
    /// The robot the nodes command: the simulated arm, or an `App`'s driver.
    robot: SharedRobot,
    perception: PerceptionFeed,
    objects: ObjectPoseFeed,
    judge: ServeJudge,
    hold: SafeHold,
    perception_period: Duration,
    next_perception: Duration,
    scene_period: Duration,
    next_scene: Duration,
    next_history: Duration,
    bottle: Option<String>,
    cups: Vec<String>,
    /// Object names in track order.
    names: Vec<String>,
    /// The names the scene's entities go by outside the simulator (`cup#1`, human ids).
    scene_names: SceneNames,
    table_top_z: f64,
    total_particles: usize,
    /// Where the bottle stood at the start (x, y).
    bottle_start: Option<[f64; 2]>,
    /// What the robot's gripper held after the last step.
    robot_grasped: Option<String>,
    held_by_humans: Vec<Option<usize>>,
    perception_lost: bool,
    last_safety: Option<String>,
    command_kinds: Vec<(String, String)>,
    report: EpisodeReport,
}

impl std::fmt::Debug for SimEpisode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimEpisode")
            .field("report", &self.report)
            .finish_non_exhaustive()
    }
}

/// A perception source with what feeds it: the source, the `sim-model`'s camera, the
/// oracle's ground truth, the longest horizon the oracle forecasts (s).
type SourceParts = (
    Box<dyn Perception>,
    Option<CameraFeed>,
    Option<Arc<Mutex<TruthLog>>>,
    f64,
);

/// Builds the perception source of `config`.
fn perception_source(config: &EpisodeConfig) -> Result<SourceParts, EpisodeError> {
    Ok(match &config.perception {
        #[cfg(feature = "model")]
        PerceptionSpec::SimModel(path) => {
            use hoi_perception::sim_model::{DEFAULT_WEIGHTS_PATH, SimModelSource};
            let latency = config.model_latency_s;
            if !(latency.is_finite() && latency >= 0.0) {
                return Err(EpisodeError::Latency);
            }
            let path = path
                .clone()
                .unwrap_or_else(|| PathBuf::from(DEFAULT_WEIGHTS_PATH));
            let camera_view = hoi_sim::camera::PinholeCamera::default_view();
            // The scene the oracle has pairs for (humans within SCENE_RADIUS_M of the table),
            // as the calibrated camera sees it.
            let (table, _) = hoi_sim::world::work_table(config.scenario.table_top_z);
            let k = &camera_view.intrinsics;
            let scene = hoi_perception::sim_model::SceneRegion {
                world_from_camera: camera_view.world_from_camera,
                intrinsics: [k.fx, k.fy, k.cx, k.cy],
                image_height: f64::from(k.height),
                centre: [table.x, table.y],
                radius_m: SCENE_RADIUS_M,
            };
            let model =
                SimModelSource::from_weights(&path, hoi_perception::HealthThresholds::default())
                    .map_err(|source| EpisodeError::Weights {
                        path: path.clone(),
                        source,
                    })?
                    .with_scene(scene);
            let model = Arc::new(Mutex::new(model));
            let camera = CameraFeed {
                model: Arc::clone(&model),
                camera: camera_view,
                pending: std::collections::VecDeque::new(),
                latency: Duration::from_secs_f64(latency),
            };
            (
                Box::new(perception_feed::SharedModel(model)),
                Some(camera),
                None,
                0.0,
            )
        }
        #[cfg(not(feature = "model"))]
        PerceptionSpec::SimModel(_) => return Err(EpisodeError::NoModel),
        PerceptionSpec::SimOracle => {
            let log = Arc::new(Mutex::new(TruthLog::default()));
            let oracle = OracleConfig {
                seed: config.seed,
                ..config.oracle.clone()
            };
            let horizons_max_s = oracle.horizons_s.iter().copied().fold(0.0, f64::max);
            let source = OracleSource::new(perception_feed::SharedTruth(Arc::clone(&log)), oracle)?;
            (Box::new(source), None, Some(log), horizons_max_s)
        }
        PerceptionSpec::Stream(addr) => (
            Box::new(StreamSource::connect(
                addr.clone(),
                hoi_perception::stream::StreamConfig::default(),
            )),
            None,
            None,
            0.0,
        ),
        PerceptionSpec::Replay(path) => (
            Box::new(ReplaySource::from_path(
                path,
                0.0,
                hoi_perception::HealthThresholds::default(),
            )?),
            None,
            None,
            0.0,
        ),
    })
}

/// A tick or event rate as a period; `Err` names the flag.
fn period(name: &str, hz: f64) -> Result<Duration, EpisodeError> {
    if hz.is_finite() && hz > 0.0 && hz <= 1.0 / SIM_DT {
        Ok(Duration::from_millis(((1000.0 / hz).round() as u64).max(1)))
    } else {
        Err(EpisodeError::Rate(format!(
            "{name} must be a positive rate in Hz, at most 1000"
        )))
    }
}

impl SimEpisode {
    /// Builds the world of `config.scenario` and the perception source.
    pub fn new(config: &EpisodeConfig) -> Result<Self, EpisodeError> {
        let perception_period = period("--perception-hz", config.perception_hz)?;
        let scene_period = period("--scene-hz", config.scene_hz)?;
        let world = build_world(&config.scenario, config.seed)?;
        let names: Vec<String> = world.object_names().iter().map(|s| s.to_string()).collect();
        let scene_names = world.scene_names();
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
        let bottle_start = bottle
            .as_deref()
            .and_then(|b| world.object_pose(b).map(|p| [p.position.x, p.position.y]));
        let (source, camera, truth, horizons_max_s) = perception_source(config)?;
        let humans = world.humans().len();
        let sim = Arc::new(Mutex::new(world));
        Ok(SimEpisode {
            robot: sim.clone(),
            sim,
            report: EpisodeReport {
                scenario: config.scenario.name.clone(),
                seed: config.seed,
                perception: source.name(),
                perception_weights: config.perception.weights().map(|p| p.display().to_string()),
                model_latency_s: camera.as_ref().map(|c| c.latency.as_secs_f64()),
                serve_node: config.serve_nodes.serve.clone(),
                ..EpisodeReport::default()
            },
            perception: PerceptionFeed::new(source, camera, truth, horizons_max_s),
            objects: ObjectPoseFeed::new(config.seed, config.pose_noise_m),
            judge: ServeJudge::new(config.serve_nodes.clone()),
            hold: SafeHold::default(),
            perception_period,
            next_perception: Duration::ZERO,
            scene_period,
            next_scene: Duration::ZERO,
            next_history: Duration::ZERO,
            bottle,
            cups,
            names,
            scene_names,
            table_top_z: config.scenario.table_top_z,
            total_particles,
            bottle_start,
            robot_grasped: None,
            held_by_humans: vec![None; humans],
            perception_lost: false,
            last_safety: None,
            command_kinds: config.command_kinds.clone(),
        })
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
        self.perception.replace_source(source);
        self
    }

    /// Puts the perception source behind `wrap`: the camera, the oracle's ground truth and the
    /// model keep feeding it (`hoi-bt soak` schedules perception dropouts this way).
    pub fn wrap_perception(
        mut self,
        wrap: impl FnOnce(Box<dyn Perception>) -> Box<dyn Perception>,
    ) -> Self {
        self.perception.wrap_source(wrap);
        self
    }

    /// Replaces the robot the nodes command (an `App`'s driver); the `robot` trace events and
    /// the safe hold then use it. The simulated scene keeps stepping.
    pub fn with_robot(mut self, robot: SharedRobot) -> Self {
        self.robot = robot;
        self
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
        let (centre, _) = hoi_sim::world::work_table(self.table_top_z);
        [centre.x, centre.y, centre.z]
    }

    /// The world (locked).
    pub fn world(&self) -> MutexGuard<'_, SimWorld> {
        lock_robot(&self.sim)
    }

    /// What was recorded so far, with the pour judged now.
    pub fn report(&self) -> EpisodeReport {
        let mut r = self.report.clone();
        let stats: SourceStats = self.perception.stats();
        r.messages = stats.messages;
        r.malformed = stats.malformed;
        r.disconnects = stats.disconnects;
        #[cfg(feature = "model")]
        if let Some(feed) = &self.perception.camera {
            let c = feed.compute();
            r.model_calls = c.calls;
            r.model_compute_ms_mean = c.mean_ms();
            r.model_compute_ms_max = c.max.as_secs_f64() * 1000.0;
        }
        r.pour = self.pour_result();
        let w = lock_robot(&self.sim);
        let grasped = w.state().grasped;
        r.bottle_home = match (self.bottle.as_deref(), self.bottle_start) {
            (Some(b), Some(start)) => Some(w.object_pose(b).is_some_and(|p| {
                let moved =
                    nalgebra::Vector2::new(p.position.x - start[0], p.position.y - start[1]).norm();
                let tilt = (p.orientation * nalgebra::Vector3::z()).angle(&nalgebra::Vector3::z());
                grasped.as_deref() != Some(b)
                    && moved <= report::BOTTLE_HOME_TOLERANCE_M
                    && tilt <= report::BOTTLE_HOME_TILT_RAD
            })),
            _ => None,
        };
        drop(w);
        r.grasped_at_end = grasped.as_deref().map(|g| self.instance_of(g));
        r.humans = judge::human_services(
            &r.hold_onsets,
            &r.hold_ends,
            &r.pour_starts_s,
            &r.pour,
            &r.tree_claims,
        );
        r
    }

    /// The scene instance (`cup#1`) of the object named `name` in the world.
    fn instance_of(&self, name: &str) -> String {
        self.names
            .iter()
            .position(|n| n == name)
            .and_then(|i| self.scene_names.instance(i))
            .unwrap_or_else(|| name.to_owned())
    }

    fn balls_in_cups(&self, w: &SimWorld) -> Vec<(String, usize)> {
        self.cups
            .iter()
            .map(|c| (self.instance_of(c), w.particles_inside(c).unwrap_or(0)))
            .collect()
    }

    fn pour_result(&self) -> PourResult {
        let w = lock_robot(&self.sim);
        let left = self
            .bottle
            .as_deref()
            .and_then(|b| w.particles_inside(b).ok())
            .unwrap_or(0);
        self.judge
            .judge(self.total_particles, left, self.balls_in_cups(&w))
    }

    fn safety_text(&mut self) -> String {
        if self.hold.is_held() {
            return "hold".into();
        }
        self.last_safety.take().unwrap_or_else(|| "ok".into())
    }

    fn emit_robot(&mut self, tree: &mut Tree) {
        let safety = self.safety_text();
        let state = lock_robot(&*self.robot).state();
        let command = state.active_arm_command.map(|h| {
            let uid = u32::try_from(h.owner.0).unwrap_or(u32::MAX);
            let node = tree.nodes().get(uid as usize);
            let type_name = node.map(|n| n.type_name.as_str());
            let kind = self
                .command_kinds
                .iter()
                .find(|(t, _)| Some(t.as_str()) == type_name)
                .map_or("hold", |(_, k)| k.as_str());
            RobotCommand {
                owner: Some(uid.saturating_add(1)),
                node: node.map(|n| n.path.clone()).unwrap_or_default(),
                kind: kind.to_string(),
                progress: None,
            }
        });
        let event = RobotEvent {
            tcp: pose7(&state.tcp),
            tcp_speed: state.tcp_twist.fixed_rows::<3>(0).norm(),
            gripper_width: state.gripper_width,
            grasped: state.grasped.as_deref().map(|g| self.instance_of(g)),
            command,
            safety,
            q: state.q.iter().copied().collect(),
        };
        trace::emit(tree, &event);
    }

    fn emit_scene(&mut self, tree: &mut Tree) {
        let w = lock_robot(&self.sim);
        let objects = self
            .names
            .iter()
            .filter_map(|n| {
                let p = w.object_pose(n)?;
                Some(SceneObject {
                    name: self.instance_of(n),
                    class: hoi_sim::camera::class_of(n).to_string(),
                    pose: pose7(&p),
                })
            })
            .collect();
        let humans = w
            .humans()
            .iter()
            .map(|h| SceneHuman {
                id: h.id,
                position: [h.position.x, h.position.y, 0.0],
                heading: h.heading,
                hand: Some([h.hand.x, h.hand.y, h.hand.z]),
                holding: h
                    .held
                    .and_then(|(i, _)| self.names.get(i))
                    .map(|n| self.instance_of(n)),
            })
            .collect();
        let liquid = self.bottle.as_deref().map(|b| {
            let in_bottle = w.particles_inside(b).unwrap_or(0);
            let in_cups = self.balls_in_cups(&w);
            let cups: usize = in_cups.iter().map(|(_, n)| n).sum();
            Liquid {
                in_bottle: in_bottle as f64,
                in_cup: in_cups.into_iter().map(|(c, n)| (c, n as f64)).collect(),
                spilled: self.total_particles.saturating_sub(in_bottle + cups) as f64,
            }
        });
        drop(w);
        let (centre, half) = hoi_sim::world::work_table(self.table_top_z);
        let event = SceneEvent {
            objects,
            humans,
            liquid,
            table: Some(Table {
                center: [centre.x, centre.y, centre.z],
                half_extents: [half.x, half.y, half.z],
            }),
        };
        trace::emit(tree, &event);
    }

    fn apply_hold(&mut self) {
        safe_hold::hold_pose(&mut *lock_robot(&*self.robot));
    }

    fn start_hold(&mut self, tree: &mut Tree, now: Duration, reason: String) {
        if self.hold.is_held() {
            return;
        }
        tree.log(
            LogLevel::Warn,
            &format!("robot brought to a safe hold: {reason}"),
        );
        self.report.safe_hold = Some(reason.clone());
        self.hold.start(now, reason);
    }

    /// Steps the world one millisecond and the clock with it; perception and history as due.
    fn step_ms(&mut self, tree: &mut Tree, clock: &SimClock) {
        {
            let mut w = lock_robot(&self.sim);
            w.step();
            for e in w.drain_safety_events() {
                self.last_safety = Some(format!("{e:?}"));
            }
            self.judge
                .after_step(&w, self.bottle.as_deref(), &self.cups);
            let grasped = w.grasped_object().map(str::to_owned);
            if grasped.is_some() && grasped != self.robot_grasped {
                let instance = grasped.as_deref().map(|g| self.instance_of(g));
                if let Some(i) = instance {
                    self.report.robot_grasps.push((i, w.time_s()));
                }
            }
            self.robot_grasped = grasped;
            let held: Vec<Option<usize>> =
                w.humans().iter().map(|h| h.held.map(|(i, _)| i)).collect();
            for (k, now_held) in held.iter().enumerate() {
                let before = self.held_by_humans.get(k).copied().flatten();
                // A hand that took something (onset) or let it go (end).
                let (i, onset) = match (*now_held, before) {
                    (Some(i), None) => (i, true),
                    (None, Some(i)) => (i, false),
                    _ => continue,
                };
                let name = self.names.get(i).cloned().unwrap_or_default();
                let record = (w.humans()[k].id, self.instance_of(&name), w.time_s());
                if onset {
                    self.report.hold_onsets.push(record);
                } else {
                    self.report.hold_ends.push(record);
                }
            }
            self.held_by_humans = held;
        }
        clock.advance(Duration::from_millis(1));
        let now = clock.now_duration();
        if self.hold.take_due(now) {
            self.apply_hold();
        }
        if now >= self.next_history {
            self.next_history = now + Duration::from_millis(perception_feed::HISTORY_MS);
            if now < self.next_perception {
                let scene = SceneLayout {
                    centre: self.table_centre(),
                    names: &self.scene_names,
                };
                self.perception
                    .record_truth(tree, &self.sim, &scene, &mut self.report, now);
            }
        }
        if now >= self.next_perception {
            self.next_perception = now + self.perception_period;
            let scene = SceneLayout {
                centre: self.table_centre(),
                names: &self.scene_names,
            };
            self.perception.perceive(
                tree,
                &self.sim,
                &scene,
                &self.objects,
                &mut self.report,
                now,
            );
        }
        if now >= self.next_scene {
            self.next_scene = now + self.scene_period;
            self.emit_scene(tree);
        }
    }
}

/// Builds the simulated world of `scenario` for the episode of `seed`: the one place a
/// scenario's world is made (the episode, `train --generate`).
pub fn build_world(scenario: &Scenario, seed: u64) -> Result<SimWorld, SimError> {
    SimWorld::from_scenario(
        scenario,
        SimConfig {
            seed,
            ..SimConfig::default()
        },
    )
}

impl WorldStepper for SimEpisode {
    fn before_tick(&mut self, tree: &mut Tree) -> Gate {
        let now = tree.clock().now();
        {
            let w = lock_robot(&self.sim);
            self.objects.measure(&w);
        }
        self.objects.publish(tree, now);
        let health = self.perception.health(now);
        if health == Health::Lost && self.perception.ever_fresh {
            if !self.perception_lost {
                self.perception_lost = true;
                self.report.perception_losses += 1;
                if tree.root_status() == Status::Running {
                    tree.halt();
                }
                let name = self.perception.name();
                self.start_hold(tree, now, format!("perception lost ({name})"));
            }
            return Gate::Skip;
        }
        if self.hold.is_held() && !self.perception_lost {
            // The tree runs again after a finished run (the inspector): it commands the robot.
            self.hold.release();
        }
        if self.perception_lost {
            self.perception_lost = false;
            self.hold.release();
            tree.log(LogLevel::Info, "perception is back; the tree runs again");
        }
        Gate::Tick
    }

    fn advance(&mut self, tree: &mut Tree, clock: &SimClock, dt: Duration) {
        // The tick just made: did serving start, is the bottle upright again?
        let now = clock.now_duration();
        let sim = Arc::clone(&self.sim);
        let event = self.judge.after_tick(tree, || {
            let w = lock_robot(&sim);
            self.cups
                .iter()
                .map(|c| w.particles_inside(c).unwrap_or(0))
                .sum()
        });
        if event == judge::ServeEvent::Started {
            let t = now.as_secs_f64();
            self.report.pour_starts_s.push(t);
            if let Some(s) = judge::serving_time(&self.report.hold_onsets, t) {
                self.report.serving_times_s.push(s);
            }
        }
        let ms = dt.as_millis().max(1);
        for _ in 0..ms {
            self.step_ms(tree, clock);
        }
        self.emit_robot(tree);
    }

    fn on_end(&mut self, tree: &mut Tree, clock: &SimClock, end: &End) {
        let now = clock.now_duration();
        let reason = match end {
            End::Signal(s) => s.name().to_string(),
            _ => format!("the tree {}", end.describe()),
        };
        self.start_hold(tree, now, reason);
        let settle = HALT_DECELERATION_S + SETTLE_S;
        let ms = (settle * 1000.0).round() as u64;
        let mut stepped = 0;
        // A second stop signal ends the settling here: the arm is held where it is.
        while stepped < ms && !crate::run_loop::hurry_requested() {
            self.step_ms(tree, clock);
            stepped += 1;
        }
        self.report.settle_s += stepped as f64 / 1000.0;
        self.report.tree_claims = judge::TreeClaims::read(tree);
        if self.hold.take_pending() {
            self.apply_hold();
        }
        self.emit_robot(tree);
        self.emit_scene(tree);
    }

    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}
