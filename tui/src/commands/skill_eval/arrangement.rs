//! The world of one `skill eval` arrangement: its scene, and the world stepper that measures
//! what [`super::ArrangementResult`] reports while the run loop ticks the skill tree.

use std::io::Write;
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use bt_engine::{SimClock, Status, Tree};
use hoi_episode::robot_lock::lock_robot;
use hoi_episode::sim::ObjectPoseFeed;
use hoi_episode::{Control, End, Gate, WorldStepper};
use hoi_sim::objects::ObjectMotion;
use hoi_sim::pour::shipped_bottle_enters_cup;
use hoi_sim::{CylinderSpec, LiquidSpec, SimConfig, SimWorld};
use nalgebra::{UnitQuaternion, Vector3};

use super::{GRASP_NODE, HOLD_NODE, POUR_NODE, TABLE_TOP_Z, TICK_MS, TILT_BACK_NODE};

/// The world of one arrangement, stepped by the run loop: the object-pose feed before each
/// tick, [`TICK_MS`] steps after it with the measurements of [`ArrangementResult`].
pub(super) struct ArrangementWorld {
    pub(super) sim: Arc<Mutex<SimWorld>>,
    pub(super) objects: ObjectPoseFeed,
    pub(super) controls: Option<Sender<Control>>,
    pub(super) pour_only: bool,
    nodes: Option<WatchedNodes>,
    pub(super) trace: Option<std::io::BufWriter<std::fs::File>>,
    pub(super) cup_start: Vector3<f64>,
    pub(super) last_seen_cup: Option<(Vector3<f64>, Vector3<f64>)>,
    pub(super) pour_max_orientation_error_rad: f64,
    pub(super) mouth_from_rim_m: Option<[f64; 3]>,
    pub(super) bottle_tilt_rad: Option<f64>,
    pub(super) bottle_in_hand: Option<[f64; 4]>,
    pub(super) cup_pose_error_m: Option<[f64; 2]>,
    pub(super) pour_goal_error_m: Option<f64>,
    pub(super) cup_impulse: [f64; 4],
    pub(super) grasped: bool,
    pub(super) cup_moved_at_s: Option<f64>,
    pub(super) cup_hit: bool,
    /// The distractor cups' names in the simulator.
    distractors: Vec<String>,
    /// Contact impulse on the distractors over the run, by source: arm, other objects (the
    /// bottle, the target cup), liquid (N·s).
    pub(super) distractor_impulse: [f64; 3],
    /// The closest approach of the arm and the bottle to a distractor (m).
    pub(super) min_clearance_m: Option<f64>,
    /// The first error of a measurement (a missing object, a trace write).
    pub(super) error: Option<String>,
    /// The root's status after the last tick.
    pub(super) root_status: Status,
}

/// The uids of the nodes of [`SKILLS_TREE_FILE`] the evaluation watches.
#[derive(Debug, Clone, Copy)]
struct WatchedNodes {
    grasp: u32,
    pour: u32,
    /// The node that holds the tilt (a `Sleep` after the pour in older trees); `None` when the
    /// pour skill holds its goal itself (`DmpSkill hold=`): the pour node's last ticks are then
    /// the hold, and the measurements below keep their last values from them.
    hold: Option<u32>,
    tilt_back: u32,
}

impl WatchedNodes {
    fn find(tree: &Tree) -> Result<Self, String> {
        let uid = |name: &str| {
            tree.nodes()
                .iter()
                .find(|n| n.name == name)
                .map(|n| n.uid)
                .ok_or_else(|| format!("no node named `{name}`"))
        };
        Ok(WatchedNodes {
            grasp: uid(GRASP_NODE)?,
            pour: uid(POUR_NODE)?,
            hold: uid(HOLD_NODE).ok(),
            tilt_back: uid(TILT_BACK_NODE)?,
        })
    }
}

fn last_status_is(tree: &Tree, uid: u32, status: Status) -> bool {
    tree.stats()
        .get(uid as usize)
        .is_some_and(|s| s.last_status == status)
}

impl ArrangementWorld {
    /// The world of `sim` before its first tick: the pose feed after the look phase, the
    /// cup where it started, the per-tick CSV when asked for.
    pub(super) fn new(
        sim: Arc<Mutex<SimWorld>>,
        objects: ObjectPoseFeed,
        pour_only: bool,
        trace: Option<std::io::BufWriter<std::fs::File>>,
        cup_start: Vector3<f64>,
        distractors: Vec<String>,
    ) -> Self {
        ArrangementWorld {
            sim,
            objects,
            controls: None,
            pour_only,
            nodes: None,
            trace,
            cup_start,
            last_seen_cup: None,
            pour_max_orientation_error_rad: 0.0,
            mouth_from_rim_m: None,
            bottle_tilt_rad: None,
            bottle_in_hand: None,
            cup_pose_error_m: None,
            pour_goal_error_m: None,
            cup_impulse: [0.0; 4],
            grasped: false,
            cup_moved_at_s: None,
            cup_hit: false,
            distractors,
            distractor_impulse: [0.0; 3],
            min_clearance_m: None,
            error: None,
            root_status: Status::Idle,
        }
    }

    /// The tick just made, then its [`TICK_MS`] world steps and the clock.
    fn step_tick(&mut self, tree: &Tree, clock: &SimClock) -> Result<(), String> {
        let nodes = match self.nodes {
            Some(n) => n,
            None => *self.nodes.insert(WatchedNodes::find(tree)?),
        };
        self.root_status = tree.root_status();
        if last_status_is(tree, nodes.grasp, Status::Success) {
            if !self.grasped {
                let w = lock_robot(&self.sim);
                if let Some(b) = w.object_pose("bottle") {
                    let tcp = w.tcp_pose().to_isometry();
                    let rel = tcp.inverse() * b.to_isometry();
                    let designed = UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
                        0.353553, 0.612372, 0.612372, -0.353553,
                    ));
                    let axis = rel.rotation * Vector3::z();
                    let want = designed.inverse() * Vector3::z();
                    let t = rel.translation.vector;
                    self.bottle_in_hand = Some([t.x, t.y, t.z, axis.angle(&want)]);
                }
            }
            self.grasped = true;
        }
        let running = |uid: u32| last_status_is(tree, uid, Status::Running);
        let holding = running(nodes.hold.unwrap_or(nodes.pour));
        let pouring = running(nodes.pour) || holding;
        if self.cup_pose_error_m.is_none()
            && running(nodes.pour)
            && let Some((seen, truth)) = self.last_seen_cup
        {
            self.cup_pose_error_m = Some([seen.x - truth.x, seen.y - truth.y]);
        }
        let e = |e: hoi_sim::SimError| e.to_string();
        let mut tick_impulse = [0.0f64; 4];
        // This tick's contacts on the distractors (arm, objects) and which objects, and the
        // tick's least clearance: the trace's last columns.
        let mut tick_distractor = [0.0f64; 2];
        let mut tick_touching: Vec<String> = Vec::new();
        let mut tick_clearance = f64::INFINITY;
        let mut w = lock_robot(&self.sim);
        for _ in 0..TICK_MS {
            w.step();
            let c = w.contact_impulses("cup#1").map_err(e)?;
            let bottle: f64 = c
                .objects
                .iter()
                .filter(|(n, _)| n == "bottle")
                .map(|(_, v)| v)
                .sum();
            for (acc, v) in tick_impulse
                .iter_mut()
                .zip([c.arm, bottle, c.liquid, c.fixed])
            {
                *acc += v;
            }
            for name in &self.distractors {
                let c = w.contact_impulses(name).map_err(e)?;
                let objects: f64 = c.objects.iter().map(|(_, v)| v).sum();
                for (acc, v) in self
                    .distractor_impulse
                    .iter_mut()
                    .zip([c.arm, objects, c.liquid])
                {
                    *acc += v;
                }
                tick_distractor[0] += c.arm;
                tick_distractor[1] += objects;
                for (n, v) in &c.objects {
                    if *v > 0.0 && !tick_touching.iter().any(|t| t == n) {
                        tick_touching.push(n.clone());
                    }
                }
                if c.arm > 0.0 && !tick_touching.iter().any(|t| t == "arm") {
                    tick_touching.push("arm".to_string());
                }
                let d = w.clearance_from_arm_and(name, &["bottle"]).map_err(e)?;
                tick_clearance = tick_clearance.min(d);
                self.min_clearance_m = Some(self.min_clearance_m.map_or(d, |m| m.min(d)));
            }
        }
        for (acc, v) in self.cup_impulse.iter_mut().zip(tick_impulse) {
            *acc += v;
        }
        let tcp = w.tcp_pose();
        let commanded = w.controller().filtered_target();
        let angle_err = tcp.angle_to(&commanded);
        if pouring {
            self.pour_max_orientation_error_rad =
                self.pour_max_orientation_error_rad.max(angle_err);
        }
        if holding {
            // The pour holds its goal as a direct setpoint while the hold runs.
            self.pour_goal_error_m = Some((tcp.position - commanded.position).norm());
            if let (Some(b), Some(c)) = (w.object_pose("bottle"), w.object_pose("cup#1")) {
                let spec_b = CylinderSpec::liquid_bottle();
                let spec_c = CylinderSpec::cup();
                let mouth = b.to_isometry() * nalgebra::Point3::new(0.0, 0.0, spec_b.height / 2.0);
                let rim = c.position + Vector3::new(0.0, 0.0, spec_c.height / 2.0);
                let d = mouth.coords - rim;
                self.mouth_from_rim_m = Some([d.x, d.y, d.z]);
                self.bottle_tilt_rad = Some((b.orientation * Vector3::z()).angle(&Vector3::z()));
            }
        }
        if let Some(f) = self.trace.as_mut() {
            let leaf = tree
                .nodes()
                .iter()
                .zip(tree.stats())
                .find(|(n, s)| n.children.is_empty() && s.last_status == Status::Running)
                .map_or("-", |(n, _)| n.name.as_str());
            let cup = w.object_pose("cup#1").ok_or("no cup")?.position - self.cup_start;
            let tilt = (tcp.orientation * Vector3::z()).angle(&(-Vector3::z()));
            writeln!(
                f,
                "{:.3},{leaf},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.4},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{},{},{:.4},{},{:.5},{:.5},{},{}",
                w.time_s(),
                tcp.position.x,
                tcp.position.y,
                tcp.position.z,
                commanded.position.x,
                commanded.position.y,
                commanded.position.z,
                angle_err,
                tilt,
                cup.x,
                cup.y,
                tick_impulse[0],
                tick_impulse[1],
                tick_impulse[2],
                tick_impulse[3],
                w.particles_inside("bottle").map_err(e)?,
                w.particles_inside("cup#1").map_err(e)?,
                w.object_pose("bottle")
                    .map_or(f64::NAN, |b| (b.orientation * Vector3::z()).angle(&Vector3::z())),
                {
                    let (q, _) = w.joint_state();
                    let tau = w.controller().last_torque();
                    q.iter()
                        .chain(tau.iter())
                        .map(|v| format!("{v:.4}"))
                        .collect::<Vec<_>>()
                        .join(",")
                },
                tick_distractor[0],
                tick_distractor[1],
                if tick_touching.is_empty() {
                    "-".to_string()
                } else {
                    tick_touching.join("+")
                },
                if tick_clearance.is_finite() {
                    format!("{tick_clearance:.4}")
                } else {
                    String::new()
                },
            )
            .map_err(|e| e.to_string())?;
        }
        if let (Some(b), Some(c)) = (w.object_pose("bottle"), w.object_pose("cup#1"))
            && shipped_bottle_enters_cup(&b, &c)
        {
            self.cup_hit = true;
        }
        if self.cup_moved_at_s.is_none()
            && w.object_pose("cup#1")
                .is_some_and(|p| (p.position - self.cup_start).norm() > 0.005)
        {
            self.cup_moved_at_s = Some(w.time_s());
        }
        drop(w);
        clock.advance(Duration::from_millis(TICK_MS));
        if self.pour_only && last_status_is(tree, nodes.tilt_back, Status::Success) {
            // The pour's outcome is decided: stop before the next tick.
            if let Some(c) = self.controls.take() {
                let _ = c.send(Control::Quit);
            }
        }
        Ok(())
    }

    fn record(&mut self, result: Result<(), String>) {
        if let Err(e) = result {
            self.error.get_or_insert(e);
            if let Some(c) = self.controls.take() {
                let _ = c.send(Control::Quit);
            }
        }
    }
}

impl WorldStepper for ArrangementWorld {
    fn before_tick(&mut self, tree: &mut Tree) -> Gate {
        let now = tree.clock().now();
        let w = lock_robot(&self.sim);
        let cup = self
            .objects
            .measure(&w)
            .iter()
            .find(|d| d.instance == "cup#1")
            .map(|d| d.pose.position);
        self.last_seen_cup = cup.zip(w.object_pose("cup#1").map(|p| p.position));
        drop(w);
        self.objects.publish(tree, now);
        Gate::Tick
    }

    fn advance(&mut self, tree: &mut Tree, clock: &SimClock, _dt: Duration) {
        let r = self.step_tick(tree, clock);
        self.record(r);
    }

    fn on_end(&mut self, tree: &mut Tree, clock: &SimClock, end: &End) {
        if matches!(end, End::Finished(_)) {
            // The loop ends on the tick that completed the tree, before its world steps.
            let r = self.step_tick(tree, clock);
            self.record(r);
        }
        if let End::Signal(signal) = end {
            // The halted skills decelerate; then the arm holds its pose (a second signal
            // holds it at once).
            tree.log(
                bt_engine::event::LogLevel::Warn,
                &format!("robot brought to a safe hold: {}", signal.name()),
            );
            if !hoi_episode::run_loop::hurry_requested() {
                lock_robot(&self.sim).run_for(hoi_nodes::motion::HALT_DECELERATION_S);
            }
            hoi_episode::sim::safe_hold::hold_pose(&mut *lock_robot(&self.sim));
            return;
        }
        // Let the liquid settle in the cup.
        lock_robot(&self.sim).run_for(0.5);
    }

    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}

/// The names of `k` distractor cups: `cup#2`, `cup#3`, … (the target is `cup#1`; the scene's
/// names are the ones perception, poses and summaries use).
pub(super) fn distractor_names(k: usize) -> Vec<String> {
    (2..=k + 1).map(|i| format!("cup#{i}")).collect()
}

/// The world of an arrangement: floor, table, bottle with `particles` balls, cup, and the
/// distractor cups at `distractors_xy` (added after the cup, so their tracks follow its).
pub(super) fn arrangement_scene(
    seed: u64,
    bottle_xy: [f64; 2],
    cup_xy: [f64; 2],
    distractors_xy: &[[f64; 2]],
    particles: usize,
) -> Result<SimWorld, hoi_sim::SimError> {
    let mut world = SimWorld::new(SimConfig {
        seed,
        ..SimConfig::default()
    });
    world.add_table(Vector3::new(0.0, 0.0, -0.05), Vector3::new(3.0, 3.0, 0.05));
    world.add_work_table(TABLE_TOP_Z);
    world.add_object(
        "bottle",
        Vector3::new(bottle_xy[0], bottle_xy[1], TABLE_TOP_Z),
        CylinderSpec::liquid_bottle(),
        ObjectMotion::Dynamic,
    )?;
    world.add_object(
        "cup#1",
        Vector3::new(cup_xy[0], cup_xy[1], TABLE_TOP_Z),
        CylinderSpec::cup(),
        ObjectMotion::Dynamic,
    )?;
    for (name, xy) in distractor_names(distractors_xy.len())
        .iter()
        .zip(distractors_xy)
    {
        world.add_object(
            name,
            Vector3::new(xy[0], xy[1], TABLE_TOP_Z),
            CylinderSpec::cup(),
            ObjectMotion::Dynamic,
        )?;
    }
    if particles > 0 {
        let liquid = LiquidSpec {
            count: particles,
            ..LiquidSpec::default()
        };
        world.fill_with_liquid("bottle", liquid, hoi_sim::world::LIQUID_SETTLE_S)?;
    }
    Ok(world)
}
