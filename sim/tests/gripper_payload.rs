//! The gripper holds the bottle only when its fingers enclose it, and the payload feed-forward
//! cancels the bottle's weight (issue 5).

// Helpers outside `#[test]` functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_robot::{CommandOwner, GripperCommand, ImpedanceTarget, Pose, Robot};
use hoi_sim::{CylinderSpec, SimConfig, SimWorld};
use nalgebra::Vector3;

const ARM: CommandOwner = CommandOwner(1);
const HAND: CommandOwner = CommandOwner(2);
const BOTTLE_BOTTOM: Vector3<f64> = Vector3::new(0.45, 0.0, 0.2);

fn scene(payload_feed_forward: bool) -> SimWorld {
    let mut world = SimWorld::new(SimConfig {
        payload_feed_forward,
        ..SimConfig::default()
    });
    world.add_table(Vector3::new(0.6, 0.0, 0.1), Vector3::new(0.3, 0.5, 0.1));
    world
        .add_cylinder("bottle", BOTTLE_BOTTOM, CylinderSpec::bottle())
        .unwrap();
    world.run_for(1.0);
    world
}

fn move_to(world: &mut SimWorld, position: Vector3<f64>, seconds: f64) -> Pose {
    let mut target = world.tcp_pose();
    target.orientation = world
        .kinematics()
        .forward(&hoi_robot::panda_home())
        .orientation;
    target.position = position;
    world
        .command_arm(ARM, ImpedanceTarget::pose(target))
        .unwrap();
    world.run_for(seconds);
    target
}

/// Approaches the bottle top from above at `offset` from its axis, closes (or, with
/// `grasp == false`, leaves the fingers open), lifts 10 cm; returns the lift target.
fn lift(world: &mut SimWorld, offset: Vector3<f64>, grasp: bool) -> Pose {
    let x = BOTTLE_BOTTOM.x + offset.x;
    let y = BOTTLE_BOTTOM.y + offset.y;
    move_to(world, Vector3::new(x, y, 0.45), 2.5);
    move_to(world, Vector3::new(x, y, 0.355), 2.0);
    if grasp {
        world
            .command_gripper(
                HAND,
                GripperCommand::Grasp {
                    width: 0.066,
                    force: 20.0,
                },
            )
            .unwrap();
    }
    world.run_for(0.3);
    move_to(world, Vector3::new(x, y, 0.455), 3.5)
}

fn grasp_and_lift(world: &mut SimWorld, offset: Vector3<f64>) -> Pose {
    lift(world, offset, true)
}

/// The TCP height after the same motion with nothing held: the controller's own steady error
/// (the nullspace projector's leak, ≈ 0.6 mm here) is not sag.
fn unloaded_tcp_height() -> f64 {
    let mut world = scene(true);
    lift(&mut world, Vector3::zeros(), false);
    assert_eq!(world.state().grasped, None);
    world.tcp_pose().position.z
}

#[test]
fn a_bottle_between_the_fingers_is_held_and_lifted_then_released_on_open() {
    let mut world = scene(true);
    grasp_and_lift(&mut world, Vector3::zeros());
    let state = world.state();
    assert_eq!(state.grasped.as_deref(), Some("bottle"));
    assert!(
        (state.gripper_width - 0.066).abs() < 1e-9,
        "{}",
        state.gripper_width
    );
    let bottle = world.object_pose("bottle").unwrap();
    assert!(
        bottle.position.z > 0.285 + 0.09,
        "bottle not lifted: {}",
        bottle.position.z
    );
    let sag = unloaded_tcp_height() - world.tcp_pose().position.z;
    eprintln!("sag with feed-forward {:.3} mm", sag * 1e3);
    assert!(sag.abs() <= 0.5e-3);

    world
        .command_gripper(HAND, GripperCommand::Open { width: 0.08 })
        .unwrap();
    world.run_for(0.6);
    assert_eq!(world.state().grasped, None);
    let fallen = world.object_pose("bottle").unwrap();
    assert!(
        fallen.position.z < 0.30,
        "released bottle did not fall: {}",
        fallen.position.z
    );
}

#[test]
fn without_feed_forward_the_bottle_sags_the_tcp_by_m_g_over_k() {
    let mut world = scene(false);
    grasp_and_lift(&mut world, Vector3::zeros());
    assert_eq!(world.state().grasped.as_deref(), Some("bottle"));
    let sag = unloaded_tcp_height() - world.tcp_pose().position.z;
    eprintln!("sag without feed-forward {:.2} mm", sag * 1e3);
    assert!((sag - 0.029).abs() <= 0.003);
}

#[test]
fn closing_beside_the_bottle_holds_nothing() {
    let mut world = scene(true);
    grasp_and_lift(&mut world, Vector3::new(0.0, 0.15, 0.0));
    let state = world.state();
    assert_eq!(state.grasped, None);
    assert!(
        state.gripper_width < 1e-9,
        "fingers should close fully: {}",
        state.gripper_width
    );
    let bottle = world.object_pose("bottle").unwrap();
    assert!((bottle.position - (BOTTLE_BOTTOM + Vector3::new(0.0, 0.0, 0.085))).norm() < 1e-3);
}

#[test]
fn a_grasp_expecting_another_width_holds_nothing() {
    let mut world = scene(true);
    move_to(&mut world, Vector3::new(0.45, 0.0, 0.45), 2.5);
    move_to(&mut world, Vector3::new(0.45, 0.0, 0.355), 2.0);
    world
        .command_gripper(
            HAND,
            GripperCommand::Grasp {
                width: 0.03,
                force: 20.0,
            },
        )
        .unwrap();
    world.run_for(0.3);
    let state = world.state();
    assert_eq!(state.grasped, None);
    // The fingers stopped on the bottle.
    assert!((state.gripper_width - 0.066).abs() < 1e-9);
}
