//! Pouring the particle liquid into a cup (issue 5; notes §5).

// Helpers outside test functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_robot::Pose;
use hoi_sim::pour::{PourSetup, run_pour};
use hoi_sim::{CylinderSpec, LiquidSpec, ObjectMotion, SimConfig, SimWorld};
use nalgebra::Vector3;

#[test]
fn pouring_at_120_degrees_from_the_best_offset_fills_the_cup() {
    let r = run_pour(&PourSetup::default()).unwrap();
    eprintln!(
        "{r:?}: poured {}, in cup {:.1} %",
        r.poured(),
        100.0 * r.in_cup_share()
    );
    assert_eq!(r.total, 400);
    assert_eq!(
        r.asleep_before_tilt, 400,
        "the settled liquid sleeps until the bottle moves"
    );
    assert!(r.poured() >= 200);
    assert!(r.in_cup_share() >= 0.95);
}

#[test]
fn pouring_8_cm_upstream_misses_the_cup() {
    let r = run_pour(&PourSetup {
        offset_m: -0.08,
        ..PourSetup::default()
    })
    .unwrap();
    eprintln!(
        "{r:?}: poured {}, in cup {:.1} %",
        r.poured(),
        100.0 * r.in_cup_share()
    );
    assert!(
        r.poured() >= 100,
        "the liquid must flow for the share to mean anything"
    );
    assert!(r.in_cup_share() <= 0.30);
}

#[test]
fn the_liquid_sleeps_while_its_bottle_stands_and_wakes_when_it_moves() {
    let mut world = SimWorld::new(SimConfig::default());
    world.add_table(Vector3::new(0.6, 0.0, 0.1), Vector3::new(0.3, 0.5, 0.1));
    let bottle = CylinderSpec::liquid_bottle();
    world
        .add_object(
            "bottle",
            Vector3::new(0.5, 0.0, 0.2),
            bottle,
            ObjectMotion::Kinematic,
        )
        .unwrap();
    let liquid = LiquidSpec {
        count: 100,
        ..LiquidSpec::default()
    };
    world.fill_with_liquid("bottle", liquid, 0.3).unwrap();
    world.run_for(0.3);
    assert_eq!(world.particle_counts(), (100, 100));
    assert_eq!(world.particles_inside("bottle").unwrap(), 100);
    let mut moved = world.object_pose("bottle").unwrap();
    moved.position.z += 0.002;
    world.set_object_pose("bottle", &Pose { ..moved }).unwrap();
    world.step();
    assert_eq!(world.particle_counts(), (100, 0));
    assert!(matches!(
        world.fill_with_liquid("bottle", liquid, 0.0),
        Err(hoi_sim::SimError::AlreadyFilled(_))
    ));
}
