//! `hoi-bt skill eval`: the pouring skill set in randomized arrangements (issue 6).
//!
//! Each arrangement is a fresh simulated world — floor, table (top at z = 0.20 m, x 0.3–0.9 m,
//! y −0.5–0.5 m), the notes' liquid bottle (§5) with `--particles` balls and the notes' cup —
//! with the bottle's bottom centre drawn uniformly in x ∈ [0.40, 0.60] m, y ∈ [0.10, 0.30] m and
//! the cup's in x ∈ [0.40, 0.60] m, y ∈ [−0.30, −0.10] m (base coordinates; two 20 × 20 cm
//! areas), from the arrangement's seed. A tree of the shipped skills runs: the subtrees of
//! `trees/pour-skills.xml`, which `trees/pour.xml` includes too (grab bottle, grasp, move to
//! cup, pour, hold 1.5 s, tilt back, place the bottle where it was seen, open, go home). It runs
//! on the harness's run loop ([`hoi_episode::EpisodeBuilder`]): object poses published as
//! `{<class>#<n>_pose}` with seeded Gaussian noise (`--noise`, default σ = 5 mm), the tree
//! ticked every 20 ms (`ExactlyOnce`), the world stepped at 1 kHz in between.
//!
//! Grasp success: the gripper holds the bottle after the grasp. Pour success (robotics-notes
//! §5): at least 10 % of the fill left the bottle, at least 90 % of what left is in the cup, and
//! no bottle–cup collision: neither a point of the bottle's surface inside the cup's outer
//! cylinder at any tick (as `sim/src/pour.rs` checks) nor any contact between the two that the
//! physics reports (a contact impulse on the cup from the bottle).
//!
//! SIGINT or SIGTERM stops the evaluation: no arrangement starts, the running ones are halted
//! (each robot brought to a safe hold) and left out, the summary covers the finished ones with
//! `"partial": true` and `"stopped_by"`, and the exit status is 130 or 143.
//!
//! With `--distractor-cups K`, K more cups stand around the target (see [`place_distractors`]);
//! every bottle-moving skill keeps clear of them (`avoid="cup"`, the target excepted until the
//! pour is done: the obstacle term of `hoi_robot::dmp::obstacle`). Any contact of the arm, the bottle or the
//! target cup with a distractor that the physics reports fails the pour, and the closest
//! approach of the arm's links and the bottle to a distractor (on the physics' shapes) is
//! reported as `min_clearance_m`.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::Duration;

mod arrangement;

use bt_engine::{PortValue, Registry, Resources, SimClock, Status, TickMode, format};
use hoi_episode::robot_lock::lock_robot;
use hoi_episode::sim::ObjectPoseFeed;
use hoi_episode::{End, EpisodeBuilder, RunConfig};
use hoi_nodes::{PerceptionState, PoseValue, RobotResource, SharedRobot, SkillLibrary};
use hoi_sim::object_poses::DEFAULT_POSE_NOISE_M;
use hoi_sim::pour::pour_succeeded;

use arrangement::{ArrangementWorld, arrangement_scene, distractor_names};
use hoi_sim::scenario::SplitMix64;
use miette::miette;
use serde::Serialize;

/// Table top height (m).
pub const TABLE_TOP_Z: f64 = 0.2;
/// The bottle's area (x range, y range; m, base frame).
pub const BOTTLE_AREA: ([f64; 2], [f64; 2]) = ([0.40, 0.60], [0.10, 0.30]);
/// The cup's area (x range, y range; m, base frame).
pub const CUP_AREA: ([f64; 2], [f64; 2]) = ([0.40, 0.60], [-0.30, -0.10]);
/// Tick period of the tree (ms).
pub const TICK_MS: u64 = 20;
/// Frames (one per tick) the robot looks at the still scene before it starts.
pub const LOOK_FRAMES: usize = 25;

/// The file of the skill subtrees (in `--trees`), which `trees/pour.xml` includes too.
pub const SKILLS_TREE_FILE: &str = "pour-skills.xml";

/// The evaluated tree: the skill subtrees of [`SKILLS_TREE_FILE`] in a row (`bottle#1`, `cup#1`:
/// the instances the pose source names them), each keeping clear of every tracked cup but the
/// target — the return keeps clear of the target too —, as `trees/pour.xml` runs them. Without
/// distractors the grasp, the way to the cup and the pour are the skills' own paths, sample for
/// sample.
pub const POUR_TREE: &str = r#"<root BTCPP_format="4" main_tree_to_execute="Eval">
  <include path="pour-skills.xml"/>
  <BehaviorTree ID="Eval">
    <Sequence>
      <SubTree ID="GrabBottle" bottle_pose="{bottle_home_pose}" avoid="cup" cup="cup#1"/>
      <SubTree ID="PourIntoCup" cup_pose="{cup#1_pose}" tilted="{poured}" avoid="cup" cup="cup#1"/>
      <SubTree ID="ReturnBottle" bottle_pose="{bottle_home_pose}" avoid="cup" cup="cup#1"/>
    </Sequence>
  </BehaviorTree>
</root>"#;

/// Where distractor cups stand (x range, m, base frame); in y they span from
/// [`DISTRACTOR_DOWNSTREAM_M`] past the target cup to [`DISTRACTOR_UPSTREAM_M`] toward the bottle,
/// within the table.
pub const DISTRACTOR_X: [f64; 2] = [0.35, 0.70];
/// How far past the target cup (−y) distractors may stand (m).
pub const DISTRACTOR_DOWNSTREAM_M: f64 = 0.15;
/// How far toward the bottle (+y) from the target cup distractors may stand (m).
pub const DISTRACTOR_UPSTREAM_M: f64 = 0.30;
/// The table's usable y range for a cup's centre (m): the work table spans −0.5–0.5 m.
const TABLE_Y: [f64; 2] = [-0.45, 0.45];
/// Smallest distance between two cups' centres (m): 3.4 cm between their walls.
pub const CUP_SPACING_M: f64 = 0.12;
/// Smallest distance from a distractor's centre to the bottle's and to where the skills stand
/// the bottle beside the target (m): 3.4 cm between the walls.
pub const BOTTLE_SPACING_M: f64 = 0.11;
/// Where `move_to_cup` stands the bottle, relative to the target cup (m; the pre-pour offset).
const PRE_POUR_XY: [f64; 2] = [0.0, 0.11];
/// Where the hand comes from to grasp the bottle, relative to it (m: the side grasp from +y).
const PRE_GRASP_XY: [f64; 2] = [0.0, 0.08];
/// The first distractor stands within this horizontal distance (m) of the transfer path (the
/// segment from the bottle to the pre-pour stand): inside the obstacle term's reach (avoid
/// radius 8 cm + clearance 2 cm + influence 6 cm), so each arrangement exercises the avoidance.
pub const NEAR_PATH_M: f64 = 0.16;

/// Places `k` distractor cups for an arrangement (seeded by `rng`): on the table, each cup
/// [`CUP_SPACING_M`] from every other cup (the target included), [`BOTTLE_SPACING_M`] from the
/// bottle, from where the hand approaches it and from where the skills stand it beside the
/// target — places no skill can avoid, since its goal is there; the first within
/// [`NEAR_PATH_M`] of the transfer path, the others anywhere in the area. Rejection sampling;
/// an error if 10 000 draws found no place.
pub fn place_distractors(
    rng: &mut SplitMix64,
    bottle_xy: [f64; 2],
    cup_xy: [f64; 2],
    k: usize,
) -> Result<Vec<[f64; 2]>, String> {
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let plus = |a: [f64; 2], d: [f64; 2]| [a[0] + d[0], a[1] + d[1]];
    let pre_pour = plus(cup_xy, PRE_POUR_XY);
    let to_segment = |p: [f64; 2]| {
        let (a, b) = (bottle_xy, pre_pour);
        let ab = [b[0] - a[0], b[1] - a[1]];
        let len2 = ab[0] * ab[0] + ab[1] * ab[1];
        let t = if len2 > 0.0 {
            (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        dist(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
    };
    let y_range = [
        (cup_xy[1] - DISTRACTOR_DOWNSTREAM_M).max(TABLE_Y[0]),
        (cup_xy[1] + DISTRACTOR_UPSTREAM_M).min(TABLE_Y[1]),
    ];
    let mut placed: Vec<[f64; 2]> = Vec::with_capacity(k);
    for i in 0..k {
        let mut found = None;
        for _ in 0..10_000 {
            let p = [
                rng.uniform(DISTRACTOR_X[0], DISTRACTOR_X[1]),
                rng.uniform(y_range[0], y_range[1]),
            ];
            let clear = dist(p, cup_xy) >= CUP_SPACING_M
                && placed.iter().all(|q| dist(p, *q) >= CUP_SPACING_M)
                && dist(p, bottle_xy) >= BOTTLE_SPACING_M
                && dist(p, plus(bottle_xy, PRE_GRASP_XY)) >= BOTTLE_SPACING_M
                && dist(p, pre_pour) >= BOTTLE_SPACING_M
                && (i > 0 || to_segment(p) <= NEAR_PATH_M);
            if clear {
                found = Some(p);
                break;
            }
        }
        placed.push(found.ok_or_else(|| {
            format!(
                "no place for distractor cup {} of {k} beside the cup at {cup_xy:?}",
                i + 1
            )
        })?);
    }
    Ok(placed)
}

/// Names of the nodes of [`SKILLS_TREE_FILE`] the evaluation watches.
const GRASP_NODE: &str = "grasp";
const POUR_NODE: &str = "pour";
const HOLD_NODE: &str = "let_it_flow";
const TILT_BACK_NODE: &str = "tilt_back";

/// `hoi-bt skill eval`.
#[derive(Debug, Clone, clap::Args)]
pub struct EvalArgs {
    /// Number of random arrangements.
    #[arg(long, default_value_t = 60)]
    pub arrangements: u32,
    /// Index of the first arrangement: `--first 13 --arrangements 1` reruns arrangement 13 of
    /// a larger run alone (an arrangement depends only on `--seed` and its index).
    #[arg(long, default_value_t = 0)]
    pub first: u32,
    /// Seed of the arrangements and the pose noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Pose noise, σ per axis (m).
    #[arg(long, default_value_t = DEFAULT_POSE_NOISE_M)]
    pub noise: f64,
    /// Liquid balls in the bottle (the notes' 400; fewer for quick checks).
    #[arg(long, default_value_t = 400)]
    pub particles: usize,
    /// Other cups placed around the target in each arrangement (seeded, on the table, apart
    /// from each other, the bottle and the skills' goals; the first near the transfer path),
    /// which the skills keep clear of. Any contact with one fails the pour.
    #[arg(long, default_value_t = 0)]
    pub distractor_cups: usize,
    /// Directory of the skills.
    #[arg(long, default_value = "skills")]
    pub skills: PathBuf,
    /// Directory of the trees: the skill subtrees (`pour-skills.xml`, with the skills'
    /// parameters) are included from there.
    #[arg(long, default_value = "trees")]
    pub trees: PathBuf,
    /// Arrangements run in parallel (each is deterministic on its own).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// End each arrangement once `tilt_back` has succeeded (the pour's outcome is decided then;
    /// placing the bottle and going home are skipped). Halves the time of a 400-ball run.
    #[arg(long)]
    pub pour_only: bool,
    /// Append each arrangement's result to this file as one JSON line as soon as it is done.
    #[arg(long)]
    pub progress: Option<PathBuf>,
    /// Directory for one CSV per arrangement (`arrangement-N.csv`), a row per tree tick: the
    /// running leaf, TCP and commanded pose, their orientation error, cup displacement, the
    /// contact impulses on the cup by source, the balls in the bottle and the cup, the joints
    /// and torques, and the contacts on the distractors (by the arm, by objects, which ones)
    /// with the tick's least clearance from them.
    #[arg(long)]
    pub trace_dir: Option<PathBuf>,
}

/// One arrangement's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct ArrangementResult {
    /// Index from 0.
    pub index: u32,
    /// Bottle bottom centre (x, y) (m).
    pub bottle_xy: [f64; 2],
    /// Cup bottom centre (x, y) (m).
    pub cup_xy: [f64; 2],
    /// The distractor cups' bottom centres (x, y) (m), `--distractor-cups` of them.
    pub distractors_xy: Vec<[f64; 2]>,
    /// The physics reported a contact between a distractor cup and the arm, the bottle or the
    /// target cup at some step (a contact impulse on the distractor from one of them).
    pub distractor_contact: bool,
    /// Contact impulse the distractors received from the arm's links over the run (N·s).
    pub distractor_impulse_arm: f64,
    /// … from the bottle and the target cup (N·s).
    pub distractor_impulse_objects: f64,
    /// … from the liquid (N·s; spilled balls, not the robot).
    pub distractor_impulse_liquid: f64,
    /// The closest approach of the arm's links (the hand included) and the bottle to any
    /// distractor cup over the run, on the physics' shapes, checked every 1 ms step (m; `None`
    /// without distractors). The gripper's fingers are not colliders in the simulator.
    pub min_clearance_m: Option<f64>,
    /// The bottle was held after the grasp.
    pub grasped: bool,
    /// Balls in the bottle at the start.
    pub total: usize,
    /// Balls that left the bottle.
    pub poured: usize,
    /// Balls in the cup at the end.
    pub in_cup: usize,
    /// The bottle entered the cup's outer envelope at some tick (the sampled-surface check of
    /// [`hoi_sim::pour::bottle_enters_cup`]).
    pub cup_hit: bool,
    /// The physics reported a contact between the bottle and the cup at some step (the cup
    /// received a contact impulse from the bottle; the sampled check misses shallow contacts).
    pub bottle_touched_cup: bool,
    /// How far the cup moved in the end (m; liquid landing on it pushes it too).
    pub cup_moved_m: f64,
    /// When the cup first was 5 mm from where it stood (s), if it moved.
    pub cup_moved_at_s: Option<f64>,
    /// Largest angle between the TCP and the commanded orientation while `pour` ran or its
    /// goal was held (rad).
    pub pour_max_orientation_error_rad: f64,
    /// TCP distance from the pour goal at the end of the hold (m).
    pub pour_goal_error_m: Option<f64>,
    /// The bottle's mouth centre relative to the cup's rim centre at the end of the hold, in
    /// base axes (m): x across the pour, y along it (negative is past the cup axis), z above
    /// the rim.
    pub mouth_from_rim_m: Option<[f64; 3]>,
    /// The bottle's tilt (its axis from vertical) at the end of the hold (rad); the skills
    /// command 120°, less means the bottle turned in the hand or the hand lags.
    pub bottle_tilt_rad: Option<f64>,
    /// The bottle's centre in the TCP frame right after the grasp (m) and the angle between
    /// its axis and the designed one (rad): how the bottle sits in the hand.
    pub bottle_in_hand: Option<[f64; 4]>,
    /// Perceived minus true cup position (x, y) when the pour started (m): the pose noise the
    /// skill acted on.
    pub cup_pose_error_m: Option<[f64; 2]>,
    /// Contact impulse the cup received from the arm's links over the run (N·s).
    pub cup_impulse_arm: f64,
    /// … from the bottle (N·s).
    pub cup_impulse_bottle: f64,
    /// … from the liquid (N·s).
    pub cup_impulse_liquid: f64,
    /// The §5 rule.
    pub pour_success: bool,
    /// The tree's final status.
    pub tree_status: String,
    /// The leaf that failed, if the tree failed.
    pub failed_node: Option<String>,
    /// Warnings the nodes logged (e.g. why a skill failed).
    pub warnings: Vec<String>,
    /// Simulated seconds.
    pub sim_s: f64,
}

/// The whole evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct EvalSummary {
    /// Arrangements run.
    pub arrangements: u32,
    /// The seed.
    pub seed: u64,
    /// σ of the pose noise (m).
    pub noise_m: f64,
    /// Balls per bottle.
    pub particles: usize,
    /// Distractor cups per arrangement.
    pub distractor_cups: usize,
    /// Arrangements with any contact between a distractor and the arm, the bottle or the
    /// target cup.
    pub distractor_contacts: u32,
    /// The smallest `min_clearance_m` over all arrangements (m; `None` without distractors).
    pub min_clearance_m: Option<f64>,
    /// Successful grasps.
    pub grasp_successes: u32,
    /// Successful pours.
    pub pour_successes: u32,
    /// Grasp success rate.
    pub grasp_rate: f64,
    /// Pour success rate.
    pub pour_rate: f64,
    /// Per arrangement.
    pub results: Vec<ArrangementResult>,
    /// Whether a stop signal cut the evaluation short (the rates are then over the finished
    /// arrangements, `results`).
    pub partial: bool,
    /// The stop signal that did (`SIGINT`, `SIGTERM`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_by: Option<&'static str>,
}

/// Collects the nodes' log messages.
struct WarningSink(Arc<Mutex<Vec<String>>>);

impl bt_engine::EventSink for WarningSink {
    fn event(&mut self, event: &bt_engine::Event<'_>) {
        // The run loop's own line at a stop (`--pour-only`) is not a node's.
        if let bt_engine::Event::Log { time, message, .. } = event
            && *message != hoi_episode::run_loop::RUN_ENDED_LOG
            && let Ok(mut w) = self.0.lock()
        {
            w.push(format!("{:.2} s: {message}", time.as_secs_f64()));
        }
    }
}

fn arrangement_seed(seed: u64, index: u32) -> u64 {
    let mut rng = SplitMix64::new(seed ^ (u64::from(index) << 32));
    rng.next_u64()
}

/// Runs one arrangement: parse → build (the scene, then the episode with
/// [`EpisodeBuilder`]) → run → measure.
pub fn run_arrangement(args: &EvalArgs, index: u32) -> Result<ArrangementResult, String> {
    let seed = arrangement_seed(args.seed, index);
    let mut rng = SplitMix64::new(seed);
    let bottle_xy = [
        rng.uniform(BOTTLE_AREA.0[0], BOTTLE_AREA.0[1]),
        rng.uniform(BOTTLE_AREA.1[0], BOTTLE_AREA.1[1]),
    ];
    let cup_xy = [
        rng.uniform(CUP_AREA.0[0], CUP_AREA.0[1]),
        rng.uniform(CUP_AREA.1[0], CUP_AREA.1[1]),
    ];
    let distractors_xy = place_distractors(&mut rng, bottle_xy, cup_xy, args.distractor_cups)?;
    let world = arrangement_scene(seed, bottle_xy, cup_xy, &distractors_xy, args.particles)
        .map_err(|e| e.to_string())?;
    let cup_start = world.object_pose("cup#1").ok_or("no cup")?.position;
    let total = world
        .particles_inside("bottle")
        .map_err(|e| e.to_string())?;
    let sim = Arc::new(Mutex::new(world));
    let clock_before = SimClock::new();
    // The robot looks at the scene for LOOK_FRAMES frames (one per tick, the arm still)
    // before it moves; the tracker averages the frames of objects that stay still.
    let mut objects = ObjectPoseFeed::new(seed, args.noise);
    let mut estimates = Vec::new();
    for _ in 0..LOOK_FRAMES {
        let mut w = lock_robot(&sim);
        estimates = objects.measure(&w).to_vec();
        for _ in 0..TICK_MS {
            w.step();
        }
        drop(w);
        clock_before.advance(Duration::from_millis(TICK_MS));
    }
    // Where the bottle is first estimated: where it is put back.
    let home = estimates
        .iter()
        .find(|d| d.instance == "bottle#1")
        .map(|d| d.pose)
        .ok_or("bottle not seen")?;

    let shared: SharedRobot = sim.clone();
    let mut resources = Resources::new();
    resources.insert(RobotResource::new(shared));
    // The tracked objects the skills keep clear of (`avoid`), filled by the pose feed.
    resources.insert(PerceptionState::new());
    resources.insert(SkillLibrary::new(args.skills.clone()));
    let mut registry = Registry::with_builtins();
    registry
        .add_plugin(hoi_nodes::plugin)
        .map_err(|e| e.to_string())?;
    let set = format::load_text("skill-eval.xml", Some(&args.trees), POUR_TREE)
        .map_err(|d| d.to_plain())?;
    let trace = match &args.trace_dir {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let path = dir.join(format!("arrangement-{index}.csv"));
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?,
            );
            writeln!(
                f,
                "t,leaf,x,y,z,xd,yd,zd,angle_err,tilt,cup_dx,cup_dy,imp_arm,imp_bottle,imp_liquid,imp_fixed,in_bottle,in_cup,bottle_tilt,q1,q2,q3,q4,q5,q6,q7,tau1,tau2,tau3,tau4,tau5,tau6,tau7,distractor_imp_arm,distractor_imp_objects,distractor_touched_by,distractor_clearance"
            )
            .map_err(|e| e.to_string())?;
            Some(f)
        }
        None => None,
    };
    let world = ArrangementWorld::new(
        Arc::clone(&sim),
        objects,
        args.pour_only,
        trace,
        cup_start,
        distractor_names(distractors_xy.len()),
    );
    let run = RunConfig {
        max_ticks: Some(40_000 / TICK_MS),
        tick_mode: TickMode::ExactlyOnce,
        ..RunConfig::headless(Duration::from_millis(TICK_MS), None)
    };
    let mut run_loop = EpisodeBuilder::new(Arc::new(registry), set, run)
        .custom(Box::new(world), resources)
        .entry("bottle_home_pose", PoseValue(home).into_value())
        .build()
        .map_err(|d| d.to_plain())?;
    // The look phase's simulated time.
    run_loop.clock().advance(clock_before.now_duration());
    // The world stops the loop (`--pour-only`, a failed measurement) through its controls.
    let mut world = run_loop
        .take_world()
        .and_then(|w| w.into_any().downcast::<ArrangementWorld>().ok())
        .ok_or("the arrangement's world went missing")?;
    world.controls = Some(run_loop.controls());
    let mut run_loop = run_loop.with_world(world);
    let warnings = Arc::new(Mutex::new(Vec::new()));
    run_loop
        .tree_mut()
        .add_sink(Box::new(WarningSink(Arc::clone(&warnings))));
    // A stop signal halts the arrangement (the robot held); cut short, it is no result.
    let subscription = crate::signals::subscribe(run_loop.controls());
    let end = run_loop.run(&mut |_, _| {});
    drop(subscription);
    if let End::NodeError(e) = &end {
        return Err(e.clone());
    }
    if let End::Signal(signal) = &end {
        return Err(format!("arrangement {index}: stopped by {}", signal.name()));
    }
    let tree = run_loop.tree();
    let failed_node = tree
        .nodes()
        .iter()
        .zip(tree.stats())
        .find(|(n, s)| n.children.is_empty() && s.last_status == Status::Failure)
        .map(|(n, _)| n.path.clone());
    let m = run_loop
        .take_world()
        .and_then(|w| w.into_any().downcast::<ArrangementWorld>().ok())
        .ok_or("the arrangement's world went missing")?;
    if let Some(e) = m.error {
        return Err(e);
    }
    let status = match &end {
        End::Finished(s) => *s,
        // Stopped (`--pour-only`, the tick limit): the last tick's result.
        _ => m.root_status,
    };
    let w = lock_robot(&sim);
    let e = |e: hoi_sim::SimError| e.to_string();
    let left = w.particles_inside("bottle").map_err(e)?;
    let in_cup = w.particles_inside("cup#1").map_err(e)?;
    let cup_end = w.object_pose("cup#1").ok_or("no cup")?.position;
    let poured = total.saturating_sub(left);
    let cup_moved_m = (cup_end - cup_start).norm();
    let bottle_touched_cup = m.cup_impulse[1] > 0.0;
    let distractor_contact = m.distractor_impulse[0] > 0.0 || m.distractor_impulse[1] > 0.0;
    let pour_success = pour_succeeded(
        total,
        poured,
        in_cup,
        m.cup_hit || bottle_touched_cup || distractor_contact,
    );
    Ok(ArrangementResult {
        index,
        bottle_xy,
        cup_xy,
        distractors_xy,
        distractor_contact,
        distractor_impulse_arm: m.distractor_impulse[0],
        distractor_impulse_objects: m.distractor_impulse[1],
        distractor_impulse_liquid: m.distractor_impulse[2],
        min_clearance_m: m.min_clearance_m,
        grasped: m.grasped,
        total,
        poured,
        in_cup,
        cup_hit: m.cup_hit,
        bottle_touched_cup,
        cup_moved_m,
        cup_moved_at_s: m.cup_moved_at_s,
        pour_max_orientation_error_rad: m.pour_max_orientation_error_rad,
        pour_goal_error_m: m.pour_goal_error_m,
        mouth_from_rim_m: m.mouth_from_rim_m,
        bottle_tilt_rad: m.bottle_tilt_rad,
        bottle_in_hand: m.bottle_in_hand,
        cup_pose_error_m: m.cup_pose_error_m,
        cup_impulse_arm: m.cup_impulse[0],
        cup_impulse_bottle: m.cup_impulse[1],
        cup_impulse_liquid: m.cup_impulse[2],
        pour_success,
        tree_status: format!("{status:?}"),
        failed_node,
        warnings: warnings.lock().map(|w| w.clone()).unwrap_or_default(),
        sim_s: w.time_s(),
    })
}

/// Runs every arrangement (`jobs` at a time) and summarises them.
pub fn evaluate(args: &EvalArgs) -> Result<EvalSummary, String> {
    let jobs = args.jobs.clamp(1, 64);
    let next = Mutex::new(0u32);
    let results = Mutex::new(Vec::new());
    let failure = Mutex::new(None::<String>);
    let progress = crate::progress::Progress::with_log_lines(
        "skill eval",
        u64::from(args.arrangements),
        "arrangements",
    );
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                loop {
                    let index = {
                        let Ok(mut n) = next.lock() else { return };
                        if *n >= args.arrangements || crate::signals::received().is_some() {
                            return;
                        }
                        *n += 1;
                        *n - 1
                    };
                    let Some(index) = args.first.checked_add(index) else {
                        return;
                    };
                    match run_arrangement(args, index) {
                        Ok(r) => {
                            progress.println(&format!(
                                "arrangement {index}: grasped {} poured {}/{} in cup {} hit {} touched {}{} → {}",
                                r.grasped,
                                r.poured,
                                r.total,
                                r.in_cup,
                                r.cup_hit,
                                r.bottle_touched_cup,
                                r.min_clearance_m.map_or(String::new(), |c| format!(
                                    " distractor contact {} clearance {:.4} m",
                                    r.distractor_contact, c
                                )),
                                r.pour_success
                            ));
                            progress.inc();
                            if let Some(path) = &args.progress
                                && let Ok(line) = serde_json::to_string(&r)
                                && let Ok(mut f) = std::fs::OpenOptions::new()
                                    .create(true)
                                    .append(true)
                                    .open(path)
                            {
                                let _ = writeln!(f, "{line}");
                            }
                            if let Ok(mut v) = results.lock() {
                                v.push(r);
                            }
                        }
                        // Halted by a stop signal: left out, not a failure.
                        Err(e) if crate::signals::received().is_some() => {
                            progress.println(&format!("{e}; robot brought to a safe hold, left out"));
                            return;
                        }
                        Err(e) => {
                            if let Ok(mut f) = failure.lock() {
                                *f = Some(e);
                            }
                            return;
                        }
                    }
                }
            });
        }
    });
    progress.finish();
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut results = results.into_inner().map_err(|_| "poisoned".to_owned())?;
    results.sort_by_key(|r| r.index);
    let grasp_successes = results.iter().filter(|r| r.grasped).count() as u32;
    let pour_successes = results.iter().filter(|r| r.pour_success).count() as u32;
    let stopped = crate::signals::received();
    let distractor_contacts = results.iter().filter(|r| r.distractor_contact).count() as u32;
    let min_clearance_m = results
        .iter()
        .filter_map(|r| r.min_clearance_m)
        .reduce(f64::min);
    let n = (results.len().max(1)) as f64;
    Ok(EvalSummary {
        arrangements: results.len() as u32,
        seed: args.seed,
        noise_m: args.noise,
        particles: args.particles,
        distractor_cups: args.distractor_cups,
        distractor_contacts,
        min_clearance_m,
        grasp_successes,
        pour_successes,
        grasp_rate: f64::from(grasp_successes) / n,
        pour_rate: f64::from(pour_successes) / n,
        results,
        partial: stopped.is_some(),
        stopped_by: stopped.map(hoi_episode::run_loop::StopSignal::name),
    })
}

/// Runs `hoi-bt skill eval`: prints the summary as one JSON object. Exit 0 when it ran.
pub fn run_eval(args: &EvalArgs) -> miette::Result<ExitCode> {
    if !(args.noise.is_finite() && args.noise >= 0.0) {
        return Err(miette!(
            "--noise {}: expected a finite σ ≥ 0 in m",
            args.noise
        ));
    }
    let signals = crate::signals::StopSignals::listen(crate::signals::SecondSignal::Hurry)
        .map_err(|e| miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;
    let summary = evaluate(args).map_err(|e| miette!("{e}"))?;
    drop(signals);
    let text = serde_json::to_string_pretty(&summary).map_err(|e| miette!("{e}"))?;
    println!("{text}");
    if let Some(signal) = crate::signals::received() {
        crate::signals::eprint_stopped(
            signal,
            &format!(
                "{} of {} arrangements evaluated (a partial summary)",
                summary.arrangements, args.arrangements
            ),
        );
        return Ok(ExitCode::from(signal.exit_code()));
    }
    Ok(ExitCode::SUCCESS)
}
