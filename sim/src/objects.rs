//! Passive objects of the scene: a table and upright cylinders (bottles, cups as solid
//! cylinders for now).

use std::f32::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;

use crate::convert::{pose_from_rapier, to_glam};

/// A solid upright cylinder: its body frame is at its centre with z along its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderSpec {
    /// Outer radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
    /// Mass (kg).
    pub mass: f64,
}

impl CylinderSpec {
    /// The notes' bottle: 3 cm inner radius and 3 mm wall, 17 cm tall, 0.6 kg when filled.
    pub fn bottle() -> Self {
        Self {
            radius: 0.033,
            height: 0.17,
            mass: 0.6,
        }
    }
}

/// A named graspable object in the world.
#[derive(Debug, Clone)]
pub struct SimObject {
    /// Unique name (e.g. `bottle`, `cup#2`).
    pub name: String,
    /// Its rapier body.
    pub body: RigidBodyHandle,
    /// Its shape and mass.
    pub spec: CylinderSpec,
}

/// Inserts a fixed box (a table) centred at `center` with the given half extents.
pub fn insert_table(
    world: &mut PhysicsWorld,
    center: &Vector3<f64>,
    half_extents: &Vector3<f64>,
) -> RigidBodyHandle {
    let body = world.insert_body(RigidBodyBuilder::fixed().translation(to_glam(center)));
    let h = to_glam(half_extents);
    world.insert_collider(ColliderBuilder::cuboid(h.x, h.y, h.z), Some(body));
    body
}

/// Inserts an upright dynamic cylinder standing with its bottom centre at `bottom`.
pub fn insert_cylinder(
    world: &mut PhysicsWorld,
    bottom: &Vector3<f64>,
    spec: &CylinderSpec,
) -> RigidBodyHandle {
    let center = bottom + Vector3::new(0.0, 0.0, spec.height / 2.0);
    let body = world.insert_body(RigidBodyBuilder::dynamic().translation(to_glam(&center)));
    // rapier's cylinders stand along y; turn them so the axis is the body's z.
    let collider = ColliderBuilder::cylinder((spec.height / 2.0) as f32, spec.radius as f32)
        .rotation(Vector::X * FRAC_PI_2)
        .mass(spec.mass as f32);
    world.insert_collider(collider, Some(body));
    body
}

/// World pose of a body.
pub fn body_pose(world: &PhysicsWorld, body: RigidBodyHandle) -> Option<Isometry3<f64>> {
    world
        .bodies
        .get(body)
        .map(|rb| pose_from_rapier(rb.position()))
}
