//! Camera observations of the scene: what is in view, stable track ids, occlusion (issue 5).

// Helpers outside test functions are test code too.
#![allow(clippy::unwrap_used)]

use hoi_robot::Pose;
use hoi_sim::camera::PinholeCamera;
use hoi_sim::{CylinderSpec, ObjectMotion, SimConfig, SimWorld};
use nalgebra::Vector3;

fn scene() -> SimWorld {
    let mut world = SimWorld::new(SimConfig::default());
    world.add_table(Vector3::new(0.6, 0.0, 0.1), Vector3::new(0.3, 0.5, 0.1));
    world
        .add_cylinder(
            "bottle",
            Vector3::new(0.45, 0.1, 0.2),
            CylinderSpec::bottle(),
        )
        .unwrap();
    world
        .add_object(
            "cup#1",
            Vector3::new(0.6, -0.15, 0.2),
            CylinderSpec::cup(),
            ObjectMotion::Fixed,
        )
        .unwrap();
    world.step();
    world
}

#[test]
fn objects_in_view_are_observed_with_stable_ids_and_classes() {
    let mut world = scene();
    let camera = PinholeCamera::default_view();
    let first = world.observe(&camera);
    let classes: Vec<_> = first
        .entities
        .iter()
        .map(|e| (e.track_id, e.class.as_str()))
        .collect();
    assert_eq!(classes, vec![(1, "bottle"), (2, "cup")]);
    for e in &first.entities {
        assert!(e.bbox.area() > 100.0, "{e:?}");
    }
    world.run_for(0.1);
    let later = world.observe(&camera);
    let ids: Vec<_> = later
        .entities
        .iter()
        .map(|e| (e.track_id, e.appearance_id))
        .collect();
    let ids_before: Vec<_> = first
        .entities
        .iter()
        .map(|e| (e.track_id, e.appearance_id))
        .collect();
    assert_eq!(ids, ids_before);
    assert!(later.time_s > first.time_s);
}

#[test]
fn an_object_out_of_view_is_absent() {
    let mut world = scene();
    // Behind the camera.
    world
        .add_object(
            "cup#2",
            Vector3::new(-1.5, 0.0, 0.0),
            CylinderSpec::cup(),
            ObjectMotion::Fixed,
        )
        .unwrap();
    world.step();
    let seen: Vec<_> = world
        .observe(&PinholeCamera::default_view())
        .entities
        .iter()
        .map(|e| e.track_id)
        .collect();
    assert_eq!(seen, vec![1, 2]);
}

#[test]
fn an_occluded_object_disappears_and_returns_with_its_track_id() {
    let mut world = scene();
    let camera = PinholeCamera::default_view();
    // A kinematic screen close in front of the camera, across the cup's line of sight, above the arm.
    let screen = CylinderSpec {
        radius: 0.2,
        height: 0.5,
        mass: 1.0,
        hollow: None,
    };
    world
        .add_object(
            "screen",
            Vector3::new(-0.3, -0.04, 1.0),
            screen,
            ObjectMotion::Kinematic,
        )
        .unwrap();
    world.step();
    let occluded: Vec<_> = world
        .observe(&camera)
        .entities
        .iter()
        .map(|e| e.class.clone())
        .collect();
    assert!(!occluded.contains(&"cup".to_owned()), "{occluded:?}");
    assert!(occluded.contains(&"screen".to_owned()));
    let away = Pose::new(
        Vector3::new(-0.3, 3.0, 1.25),
        nalgebra::UnitQuaternion::identity(),
    );
    world.set_object_pose("screen", &away).unwrap();
    world.step();
    world.step();
    let back = world.observe(&camera);
    let cup = back.entities.iter().find(|e| e.class == "cup").unwrap();
    assert_eq!(cup.track_id, 2);
}
