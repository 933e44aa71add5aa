//! Pouring the particle liquid into a cup (issue 5; notes §5).

// Helpers outside test functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_sim::pour::{PourSetup, run_pour};
use hoi_sim::{CylinderSpec, LiquidSpec, ObjectMotion, SimConfig, SimWorld};
use nalgebra::{UnitQuaternion, Vector3};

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
fn the_liquid_sleeps_while_its_bottle_is_carried_upright_and_wakes_when_it_tilts() {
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
    // Lifted 10 cm and tilted 20°: the frozen balls ride along inside.
    let start = world.object_pose("bottle").unwrap();
    let mut pose = start;
    for k in 1..=200 {
        let s = f64::from(k) / 200.0;
        pose.position = start.position + Vector3::new(0.0, 0.0, 0.1 * s);
        pose.orientation =
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians() * s);
        world.set_object_pose("bottle", &pose).unwrap();
        world.step();
    }
    assert_eq!(world.particle_counts(), (100, 100));
    assert_eq!(world.particles_inside("bottle").unwrap(), 100);
    // Past 30° the liquid flows.
    for k in 1..=100 {
        let angle = 20f64 + 20.0 * f64::from(k) / 100.0;
        pose.orientation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle.to_radians());
        world.set_object_pose("bottle", &pose).unwrap();
        world.step();
    }
    assert_eq!(world.particle_counts(), (100, 0));
    assert_eq!(world.particles_inside("bottle").unwrap(), 100);
    // Upright (in 0.3 s) and still again: the balls come to rest and freeze where they lie.
    for k in 1..=300 {
        let angle = 40.0 * (1.0 - f64::from(k) / 300.0);
        pose.orientation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle.to_radians());
        world.set_object_pose("bottle", &pose).unwrap();
        world.step();
    }
    world.run_for(2.0);
    assert_eq!(world.particle_counts(), (100, 100));
    assert_eq!(world.particles_inside("bottle").unwrap(), 100);
    assert!(matches!(
        world.fill_with_liquid("bottle", liquid, 0.0),
        Err(hoi_sim::SimError::AlreadyFilled(_))
    ));
}
