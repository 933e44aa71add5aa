//! Skill nodes driving the simulated arm: a test-only run loop ticks the tree every 20 ms and
//! steps the simulator at 1 kHz in between (simulated clock throughout).
#![allow(clippy::unwrap_used)] // test helpers, outside `#[test]` functions

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use bt_engine::{Registry, Resources, SimClock, Status, TickMode, Tree, format};
use hoi_nodes::{RobotResource, SharedRobot, SkillLibrary, write_object_poses};
use hoi_robot::{Pose, Robot};
use hoi_sim::object_poses::NoisyPoseSource;
use hoi_sim::objects::ObjectMotion;
use hoi_sim::{CylinderSpec, SimConfig, SimWorld};
use nalgebra::Vector3;

/// Table top height (m).
const TABLE_TOP: f64 = 0.2;
/// The tick period of the test loop (ms).
const TICK_MS: u64 = 20;

fn skills_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../skills")
}

/// A world with a table and a solid bottle standing at `bottle_xy`.
fn world(bottle_xy: (f64, f64)) -> SimWorld {
    let mut w = SimWorld::new(SimConfig::default());
    w.add_table(Vector3::new(0.0, 0.0, -0.05), Vector3::new(3.0, 3.0, 0.05));
    w.add_table(
        Vector3::new(0.6, 0.0, TABLE_TOP / 2.0),
        Vector3::new(0.3, 0.5, TABLE_TOP / 2.0),
    );
    w.add_object(
        "bottle",
        Vector3::new(bottle_xy.0, bottle_xy.1, TABLE_TOP),
        CylinderSpec::bottle(),
        ObjectMotion::Dynamic,
    )
    .unwrap();
    w
}

struct Rig {
    tree: Tree,
    clock: SimClock,
    sim: Arc<Mutex<SimWorld>>,
}

impl Rig {
    fn new(xml_body: &str, sim: SimWorld) -> Self {
        let xml = format!(
            r#"<root BTCPP_format="4" main_tree_to_execute="Main">
                 <BehaviorTree ID="Main">{xml_body}</BehaviorTree>
               </root>"#
        );
        let set = format::load_text("test.xml", None, &xml).unwrap();
        let sim = Arc::new(Mutex::new(sim));
        let shared: SharedRobot = sim.clone();
        let mut res = Resources::new();
        res.insert(RobotResource::new(shared));
        res.insert(SkillLibrary::new(skills_dir()));
        let mut registry = Registry::with_builtins();
        registry.add_plugin(hoi_nodes::plugin).unwrap();
        let clock = SimClock::new();
        let tree = Tree::builder(Arc::new(registry))
            .resources(res)
            .clock(Arc::new(clock.clone()))
            .build(set)
            .unwrap_or_else(|d| panic!("{}", d.to_plain()));
        Rig { tree, clock, sim }
    }

    /// Publishes the objects' (noisy) poses, ticks, then steps the sim for one tick period.
    fn tick(&mut self, poses: &mut NoisyPoseSource) -> Status {
        let seen = poses.observe(&self.sim.lock().unwrap());
        write_object_poses(
            &mut self.tree,
            seen.iter().map(|d| (d.instance.as_str(), d.pose)),
        )
        .unwrap();
        let status = self.tree.tick(TickMode::ExactlyOnce).unwrap();
        self.step(TICK_MS);
        status
    }

    fn step(&mut self, ms: u64) {
        let mut sim = self.sim.lock().unwrap();
        for _ in 0..ms {
            sim.step();
        }
        drop(sim);
        self.clock.advance(Duration::from_millis(ms));
    }

    /// Ticks until the root is not RUNNING or `max_s` of simulated time pass.
    fn run(&mut self, poses: &mut NoisyPoseSource, max_s: f64) -> Status {
        let ticks = (max_s * 1000.0 / TICK_MS as f64) as usize;
        for _ in 0..ticks {
            let s = self.tick(poses);
            if s != Status::Running {
                return s;
            }
        }
        Status::Running
    }

    fn state(&self) -> hoi_robot::RobotState {
        self.sim.lock().unwrap().state()
    }

    fn bottle(&self) -> Pose {
        self.sim.lock().unwrap().object_pose("bottle").unwrap()
    }
}

const GRASP_OFFSET: &str = "0;0;0.065;0.353553;0.612372;0.612372;-0.353553";

#[test]
fn a_tree_grasps_the_bottle_moves_it_and_places_it() {
    let place = "0.55;0.05;0.285;1;0;0;0";
    let body = format!(
        r#"<Sequence>
             <Gripper action="open"/>
             <DmpSkill skill="grab_bottle" goal="{{bottle#1_pose}}" offset="{GRASP_OFFSET}" duration="2.5"/>
             <Gripper action="grasp" width="0.066" grasped="{{held}}"/>
             <Holding object="bottle" grasped="{{in_hand}}"/>
             <DmpSkill skill="place_bottle" goal="{place}" offset="{GRASP_OFFSET}" duration="3" hold="0.2" outcome="{{placed}}"/>
             <Gripper action="open"/>
             <Inverter><Holding object="bottle"/></Inverter>
             <ImpedanceMove goal="0.45;0.05;0.5;0;1;0;0" duration="1"/>
           </Sequence>"#
    );
    let mut rig = Rig::new(&body, world((0.5, 0.2)));
    let mut poses = NoisyPoseSource::new(3, 0.005);
    let status = rig.run(&mut poses, 16.0);
    if status != Status::Success {
        let stats = rig.tree.stats();
        for (info, st) in rig.tree.nodes().iter().zip(stats) {
            eprintln!("{info:?}: {:?} ticks {}", st.last_status, st.ticks);
        }
        let s = rig.state();
        eprintln!(
            "tcp {:?} width {} grasped {:?} bottle {:?}",
            s.tcp,
            s.gripper_width,
            s.grasped,
            rig.bottle()
        );
    }
    assert_eq!(status, Status::Success);
    let bottle = rig.bottle();
    let target = Vector3::new(0.55, 0.05, 0.285);
    let err = (bottle.position - target).norm();
    let tilt = (bottle.orientation * Vector3::z()).angle(&Vector3::z());
    assert!(
        err < 0.02,
        "bottle at {:?}, {err} m from the place",
        bottle.position
    );
    assert!(tilt < 0.1, "bottle tilted {tilt} rad");
    assert!(rig.state().grasped.is_none());
    // `Holding` read the robot's grasp; the place reached its goal and held it 0.2 s.
    let entry = |k: &str| {
        rig.tree
            .blackboard()
            .get(bt_engine::ScopeId::ROOT, k)
            .map(|v| v.to_literal())
    };
    assert_eq!(entry("in_hand").as_deref(), Some("bottle"));
    assert_eq!(entry("placed").as_deref(), Some("reached"));
}

/// A ReactiveFallback whose first branch runs `grab_bottle` while `{go}` holds; `second` runs
/// when `{go}` turns false (the reactive node starts it before halting the skill).
fn halting_tree(second: &str) -> String {
    format!(
        r#"<ReactiveFallback>
             <ReactiveSequence>
               <ScriptCondition code="go == true"/>
               <DmpSkill skill="grab_bottle" goal="0.5;0.2;0.285;1;0;0;0" offset="{GRASP_OFFSET}" duration="2.5"/>
             </ReactiveSequence>
             {second}
           </ReactiveFallback>"#
    )
}

/// Runs the skill for 0.8 s, then turns `{go}` false; returns the TCP speed then.
fn interrupt(rig: &mut Rig, poses: &mut NoisyPoseSource) -> f64 {
    rig.tree
        .set_entry("go", bt_engine::Value::Bool(true))
        .unwrap();
    for _ in 0..40 {
        assert_eq!(rig.tick(poses), Status::Running);
    }
    let speed = rig.state().tcp_twist.fixed_rows::<3>(0).norm();
    rig.tree
        .set_entry("go", bt_engine::Value::Bool(false))
        .unwrap();
    speed
}

#[test]
fn a_halted_skill_brings_the_tcp_below_1_cm_per_s_within_1_s() {
    let mut rig = Rig::new(
        &halting_tree(r#"<Sleep msec="100000"/>"#),
        world((0.5, 0.2)),
    );
    let mut poses = NoisyPoseSource::new(1, 0.0);
    let moving = interrupt(&mut rig, &mut poses);
    assert!(moving > 0.05, "the skill should be moving, at {moving} m/s");
    // Ticks go on (the Sleep runs); find the last moment the TCP was at 1 cm/s or faster.
    let mut last_fast_ms = 0;
    for tick in 0..100 {
        assert_eq!(rig.tick(&mut poses), Status::Running);
        if rig.state().tcp_twist.fixed_rows::<3>(0).norm() >= 0.01 {
            last_fast_ms = (tick + 1) * TICK_MS;
        }
    }
    eprintln!("halted at {moving:.3} m/s; below 1 cm/s after {last_fast_ms} ms");
    assert!(
        last_fast_ms <= 1000,
        "still at ≥ 1 cm/s {last_fast_ms} ms after the halt"
    );
}

#[test]
fn the_skill_after_a_halted_one_starts_from_the_current_pose() {
    let next = r#"<ImpedanceMove goal="0.35;-0.1;0.45;0;1;0;0" duration="2"/>"#;
    let mut rig = Rig::new(&halting_tree(next), world((0.5, 0.2)));
    let mut poses = NoisyPoseSource::new(1, 0.0);
    interrupt(&mut rig, &mut poses);
    rig.sim.lock().unwrap().drain_safety_events();
    let at_switch = rig.state().tcp.position;
    let speed = rig.state().tcp_twist.fixed_rows::<3>(0).norm();
    // The switching tick starts the move (from the TCP's pose now), then halts the skill; the
    // halt must not stop the move it was replaced by. In that tick the TCP coasts on its
    // speed; a setpoint jump would add to it.
    assert_eq!(rig.tick(&mut poses), Status::Running);
    let after_one_tick = rig.state().tcp.position;
    let coast = speed * TICK_MS as f64 / 1000.0;
    assert!(
        (after_one_tick - at_switch).norm() < coast + 0.005,
        "the TCP jumped {} m at the switch (coasting at {speed:.3} m/s: {coast:.4} m)",
        (after_one_tick - at_switch).norm()
    );
    let mut max_speed: f64 = 0.0;
    let mut status = Status::Running;
    for _ in 0..200 {
        status = rig.tick(&mut poses);
        max_speed = max_speed.max(rig.state().tcp_twist.fixed_rows::<3>(0).norm());
        if status != Status::Running {
            break;
        }
    }
    assert_eq!(status, Status::Success);
    // While the arm still coasts out of the halted skill, a direct setpoint may be refused
    // as a jump and is then sent through the controller's filter (the motion's fallback);
    // any other refusal is a failure.
    let refusals: Vec<_> = rig.sim.lock().unwrap().drain_safety_events();
    assert!(
        !refusals.iter().any(|e| matches!(
            e,
            hoi_robot::SafetyEvent::Refused(r)
                if !matches!(r, hoi_robot::CommandRefused::SetpointJump { .. })
        )),
        "{refusals:?}"
    );
    assert!(max_speed < 0.6, "peak TCP speed {max_speed} m/s");
    let goal = Vector3::new(0.35, -0.1, 0.45);
    assert!((rig.state().tcp.position - goal).norm() < 0.01);
}

#[test]
fn a_safety_refusal_fails_the_skill() {
    // Outside the workspace box (x ≤ 0.9 m): refused, FAILURE, the arm never moves there.
    let body = r#"<DmpSkill skill="grab_bottle" goal="1.5;0;0.3;0;1;0;0" outcome="{why}"/>"#;
    let mut rig = Rig::new(body, world((0.5, 0.2)));
    let start = rig.state().tcp.position;
    let mut poses = NoisyPoseSource::new(1, 0.0);
    assert_eq!(rig.tick(&mut poses), Status::Failure);
    assert!((rig.state().tcp.position - start).norm() < 0.005);
    let why = rig
        .tree
        .blackboard()
        .get(bt_engine::ScopeId::ROOT, "why")
        .map(|v| v.to_literal());
    assert_eq!(why.as_deref(), Some("goal unreachable"));
}

#[test]
fn a_grasp_on_nothing_fails() {
    let body = r#"<Gripper action="close"/>"#;
    let mut rig = Rig::new(body, world((0.5, 0.2)));
    let mut poses = NoisyPoseSource::new(1, 0.0);
    assert_eq!(rig.run(&mut poses, 2.0), Status::Failure);
}
